//! Benchmarks of the model crate: one take-off per preset, the accuracy of
//! the ground reaction force against the tolerance, and a 100 × 100 sweep.
//!
//! Run: `cargo bench -p takeoff-model` (everything), or with a filter:
//! `cargo bench -p takeoff-model -- sim` runs only the sections whose name
//! contains `sim` (`sim`, `eval`, `summary`, `accuracy`, `grid-accuracy`,
//! `sweep`).
//!
//! Timing is plain `std::time`: a warm-up, then the median over repeated
//! batches (the machine is shared, so the median, not the mean). For stable
//! instruction counts run one section under callgrind instead:
//! `valgrind --tool=callgrind target/release/deps/model-<hash> profile two-mass 200`
//! simulates the preset 200 times with the default settings and exits;
//! `model-<hash> profile-sweep 10` runs a 10 × 10 two-mass sweep on one thread.

use std::hint::black_box;
use std::time::{Duration, Instant};
use takeoff_model::integrate::OdeSystem;
use takeoff_model::{sweep, Axis, Method, Model, Registry, SimSettings, Simulation, Vec2, PRESETS};

/// The paper's means with k = 15 kN/m (as in the tests).
fn paper_params(model: &Model) -> Vec<f64> {
    let mut p = model.defaults();
    model.set(&mut p, "k", 15_000.0).unwrap();
    p
}

/// Time per call of `f`: the median and the fastest of `batches` batches,
/// each long enough to take about `target` (after a warm-up of about the same
/// length). On a shared machine the median is the honest figure and the
/// minimum the one least disturbed by other work.
struct Timing {
    median: Duration,
    min: Duration,
}

impl std::fmt::Display for Timing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:.1} (min {:.1})", us(self.median), us(self.min))
    }
}

fn time_per_call(mut f: impl FnMut(), target: Duration, batches: usize) -> Timing {
    // Warm-up, and the batch size that fills `target`.
    let mut n = 1usize;
    loop {
        let t = Instant::now();
        for _ in 0..n {
            f();
        }
        let e = t.elapsed();
        if e >= target || n >= 1 << 24 {
            break;
        }
        let grow = if e.is_zero() {
            16.0
        } else {
            (target.as_secs_f64() / e.as_secs_f64()).clamp(1.5, 16.0)
        };
        n = ((n as f64) * grow).ceil() as usize;
    }
    let mut per_call: Vec<f64> = (0..batches)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..n {
                f();
            }
            t.elapsed().as_secs_f64() / n as f64
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    Timing {
        median: Duration::from_secs_f64(per_call[per_call.len() / 2]),
        min: Duration::from_secs_f64(per_call[0]),
    }
}

fn us(d: Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

/// 1 kHz sample times over a stance of length `end`.
fn khz_times(end: f64) -> Vec<f64> {
    let n = (end * 1e3).floor() as usize;
    (0..=n).map(|i| i as f64 * 1e-3).collect()
}

/// GRF accuracy of `sim` against `reference`: max over 1 kHz samples of
/// |GRF − reference| / peak |GRF reference|.
fn grf_error(sim: &Simulation, reference: &Simulation) -> f64 {
    let times = khz_times(reference.end_time().min(sim.end_time()));
    let mut a = vec![Vec2::ZERO; times.len()];
    let mut b = vec![Vec2::ZERO; times.len()];
    sim.sample_grf(&times, &mut a);
    reference.sample_grf(&times, &mut b);
    let peak = b.iter().map(|f| f.norm()).fold(0.0, f64::max);
    a.iter()
        .zip(&b)
        .map(|(x, y)| (*x - *y).norm())
        .fold(0.0, f64::max)
        / peak
}

fn describe(m: &Method) -> String {
    match *m {
        Method::DormandPrince { rtol, atol } => format!("DP5 rtol {rtol:.0e} atol {atol:.0e}"),
        Method::FixedDormandPrince { dt } => format!("DP5 fixed dt {dt:e}"),
        Method::Rk4 { dt } => format!("RK4 dt {dt:e}"),
    }
}

/// One simulation per preset at the default settings (no summary).
fn bench_sim() {
    println!(
        "## sim: one take-off per preset, {}",
        describe(&SimSettings::DEFAULT.method)
    );
    println!(
        "| preset | µs / simulation, median (min) | steps | evaluations | GRF error vs PRECISE |"
    );
    println!("|---|---:|---:|---:|---:|");
    for (name, _) in PRESETS {
        let model = Model::preset(name).unwrap();
        let p = paper_params(&model);
        let s = SimSettings::DEFAULT;
        let sim = model.simulate(&p, &s).unwrap();
        let reference = model.simulate(&p, &SimSettings::PRECISE).unwrap();
        let t = time_per_call(
            || {
                black_box(model.simulate(black_box(&p), &s).unwrap());
            },
            Duration::from_millis(40),
            21,
        );
        println!(
            "| {name} | {t} | {} | {} | {:.1e} |",
            sim.solution().steps(),
            sim.solution().evaluations(),
            grf_error(&sim, &reference)
        );
    }
    println!();
}

/// Latency of one evaluation of the equations of motion when each state is
/// computed from the previous derivative, as the integrator's stages are:
/// ns per evaluation (median and min of 9 batches of 200 000), for each
/// preset and for the two-mass model without leg lengthening (the leg angle's
/// share). An evaluation's latency, not its instruction count, sets the
/// stepper's pace.
fn bench_eval() {
    println!("## eval: dependent-chain latency of one evaluation at t = 50 ms");
    println!("| model | ns / evaluation, median (min) |");
    println!("|---|---:|");
    let reg = Registry::builtin();
    let mut models: Vec<Model> = PRESETS
        .iter()
        .map(|(n, _)| Model::preset(n).unwrap())
        .collect();
    models.push(
        Model::new(
            "two-mass without leg-lengthening",
            vec![
                reg.get("leg-spring").unwrap(),
                reg.get("swing-mass").unwrap(),
            ],
        )
        .unwrap(),
    );
    for model in &models {
        let p = paper_params(model);
        let sim = model.simulate(&p, &SimSettings::DEFAULT).unwrap();
        let dynamics = sim.dynamics();
        let y0 = sim.state_at(0.05);
        let n = y0.len();
        let mut y = y0.clone();
        let mut dy = vec![0.0; n];
        let t = time_per_call(
            || {
                dynamics.eval(0.05, black_box(&y), &mut dy);
                for j in 0..n {
                    y[j] = y0[j] + 1e-12 * dy[j];
                }
            },
            Duration::from_millis(30),
            9,
        );
        println!(
            "| {} | {:.1} (min {:.1}) |",
            model.name(),
            t.median.as_secs_f64() * 1e9,
            t.min.as_secs_f64() * 1e9
        );
    }
    println!();
}

/// Simulation plus summary (what a sweep cell costs).
fn bench_summary() {
    println!("## summary: simulate + summary() per preset, default settings");
    println!("| preset | µs / simulate, median (min) | µs / simulate + summary, median (min) |");
    println!("|---|---:|---:|");
    for (name, _) in PRESETS {
        let model = Model::preset(name).unwrap();
        let p = paper_params(&model);
        let s = SimSettings::DEFAULT;
        let t_sim = time_per_call(
            || {
                black_box(model.simulate(black_box(&p), &s).unwrap());
            },
            Duration::from_millis(40),
            15,
        );
        let t_all = time_per_call(
            || {
                let sim = model.simulate(black_box(&p), &s).unwrap();
                black_box(sim.summary());
            },
            Duration::from_millis(40),
            15,
        );
        println!("| {name} | {t_sim} | {t_all} |");
    }
    println!();
}

/// GRF accuracy and cost against the tolerance: relative (atol = rtol/100,
/// the old default's form) and absolute (rtol = 1e-8, the default's form).
fn bench_accuracy() {
    println!("## accuracy: GRF error vs tolerance, paper means, k = 15 kN/m");
    println!(
        "| preset | rtol | atol | steps | evaluations | µs / simulation, median (min) | GRF error vs PRECISE |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|");
    let relative = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10].map(|r| (r, r * 1e-2));
    let absolute = [1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8].map(|a| (1e-8, a));
    for (name, _) in PRESETS {
        let model = Model::preset(name).unwrap();
        let p = paper_params(&model);
        let reference = model.simulate(&p, &SimSettings::PRECISE).unwrap();
        for (rtol, atol) in relative.into_iter().chain(absolute) {
            let s = SimSettings {
                method: Method::DormandPrince { rtol, atol },
                ..SimSettings::DEFAULT
            };
            let sim = model.simulate(&p, &s).unwrap();
            let t = time_per_call(
                || {
                    black_box(model.simulate(black_box(&p), &s).unwrap());
                },
                Duration::from_millis(20),
                9,
            );
            println!(
                "| {name} | {rtol:.0e} | {atol:.0e} | {} | {} | {t} | {:.1e} |",
                sim.solution().steps(),
                sim.solution().evaluations(),
                grf_error(&sim, &reference)
            );
        }
    }
    println!();
}

fn sweep_axes() -> (Axis, Axis) {
    (
        Axis::new("angle_of_attack_deg", 40.0, 85.0, 100),
        Axis::new("k", 5_000.0, 50_000.0, 100),
    )
}

/// The default settings' GRF accuracy over a coarse version of the sweep grid
/// (every cell that takes off), so the claim does not rest on one point.
fn bench_grid_accuracy() {
    let mut s = SimSettings::DEFAULT;
    // `grid-accuracy RTOL ATOL` measures another tolerance (how the default
    // was chosen).
    let args: Vec<f64> = std::env::args()
        .skip(2)
        .filter_map(|a| a.parse().ok())
        .collect();
    if let [rtol, atol] = args[..] {
        s.method = Method::DormandPrince { rtol, atol };
    }
    println!(
        "## grid-accuracy: GRF error of {} over a 12 × 12 grid (angle 40–85°, k 5–50 kN/m)",
        describe(&s.method)
    );
    println!("| preset | cells taken off | median error | max error | at (angle, k) |");
    println!("|---|---:|---:|---:|---|");
    for (name, _) in PRESETS {
        let model = Model::preset(name).unwrap();
        let base = model.defaults();
        let ia = model.index_of("angle_of_attack_deg").unwrap();
        let ik = model.index_of("k").unwrap();
        let mut errs = Vec::new();
        let mut worst = (0.0, 0.0, 0.0);
        for a in Axis::new("a", 40.0, 85.0, 12).values() {
            for k in Axis::new("k", 5_000.0, 50_000.0, 12).values() {
                let mut p = base.clone();
                p[ia] = a;
                p[ik] = k;
                let reference = model.simulate(&p, &SimSettings::PRECISE).unwrap();
                let sim = model.simulate(&p, &s).unwrap();
                if !(reference.took_off() && sim.took_off()) {
                    continue;
                }
                let e = grf_error(&sim, &reference);
                if e > worst.0 {
                    worst = (e, a, k);
                }
                errs.push(e);
            }
        }
        errs.sort_by(f64::total_cmp);
        println!(
            "| {name} | {} | {:.1e} | {:.1e} | ({:.1}°, {:.0} N/m) |",
            errs.len(),
            errs[errs.len() / 2],
            worst.0,
            worst.1,
            worst.2
        );
    }
    println!();
}

/// The 100 × 100 two-mass sweep at 1 and 2 threads.
fn bench_sweep() {
    let s = SimSettings::DEFAULT;
    println!(
        "## sweep: 100 × 100 two-mass sweep (angle 40–85°, k 5–50 kN/m), {}",
        describe(&s.method)
    );
    println!("| threads | seconds, median of 5 (min) | cells taken off |");
    println!("|---:|---:|---:|");
    let model = Model::preset("two-mass").unwrap();
    let base = model.defaults();
    let (x, y) = sweep_axes();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut times = Vec::new();
        let mut took_off = 0;
        for _ in 0..6 {
            let t = Instant::now();
            let g = pool.install(|| sweep(&model, &base, &x, &y, &s, &|| {}).unwrap());
            times.push(t.elapsed().as_secs_f64());
            took_off = g.outcome.iter().filter(|o| *o == "took-off").count();
        }
        times.remove(0); // warm-up
        times.sort_by(f64::total_cmp);
        println!(
            "| {threads} | {:.3} (min {:.3}) | {took_off} |",
            times[times.len() / 2],
            times[0]
        );
    }
    println!();
}

/// `profile <preset> <count> [sim|summary] [rtol atol]`: simulate `count`
/// times (and summarise each), for callgrind. Without tolerances, the
/// default settings.
fn profile(args: &[String]) {
    let preset = args.first().map(String::as_str).unwrap_or("two-mass");
    let count: usize = args.get(1).and_then(|c| c.parse().ok()).unwrap_or(100);
    let summary = args.get(2).is_some_and(|s| s == "summary");
    let tol = |i: usize| args.get(i).and_then(|c| c.parse::<f64>().ok());
    let settings = match (tol(3), tol(4)) {
        (Some(rtol), Some(atol)) => SimSettings {
            method: Method::DormandPrince { rtol, atol },
            ..SimSettings::DEFAULT
        },
        _ => SimSettings::DEFAULT,
    };
    let model = Model::preset(preset).unwrap();
    let p = paper_params(&model);
    let mut evals = 0;
    for _ in 0..count {
        let sim = model.simulate(black_box(&p), &settings).unwrap();
        evals += sim.solution().evaluations();
        if summary {
            black_box(sim.summary());
        }
    }
    println!("{preset}: {count} simulations, {evals} evaluations");
}

/// `profile-sweep <n>`: an n × n two-mass sweep over the bench's axes, on one
/// thread, default settings, for callgrind (per cell = (count for n − count
/// for 0) / n²).
fn profile_sweep(args: &[String]) {
    let n: usize = args.first().and_then(|c| c.parse().ok()).unwrap_or(10);
    let model = Model::preset("two-mass").unwrap();
    let base = model.defaults();
    let (x, y) = sweep_axes();
    let (x, y) = (
        Axis::new(&x.name, x.from, x.to, n),
        Axis::new(&y.name, y.from, y.to, n),
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    if n > 0 {
        let g =
            pool.install(|| sweep(&model, &base, &x, &y, &SimSettings::DEFAULT, &|| {}).unwrap());
        black_box(&g);
    }
    println!("sweep: {n} × {n} cells");
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    if args.first().is_some_and(|a| a == "profile") {
        profile(&args[1..]);
        return;
    }
    if args.first().is_some_and(|a| a == "profile-sweep") {
        profile_sweep(&args[1..]);
        return;
    }
    let filter = args.first().cloned().unwrap_or_default();
    let sections: [(&str, fn()); 6] = [
        ("sim", bench_sim),
        ("eval", bench_eval),
        ("summary", bench_summary),
        ("accuracy", bench_accuracy),
        ("grid-accuracy", bench_grid_accuracy),
        ("sweep", bench_sweep),
    ];
    println!(
        "takeoff-model benchmarks ({} threads available)\n",
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    for (name, run) in sections {
        if name.contains(filter.as_str()) {
            run();
        }
    }
}
