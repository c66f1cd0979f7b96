//! Writes the synthetic IO fixtures in `fixtures/io/`: one good trial with its sidecar, a
//! manifest, and one file per kind of bad input that `docs/reliability.md` lists (the
//! tests in `tests/io_fixtures.rs` check the message of each).
//!
//! The good trial is synthetic (no real data): 2 kHz; 50 ms flight, a 180 ms contact whose
//! vertical force is a passive peak (a 25 ms half sine of 2500 N) on an active half sine of
//! 3000 N, a braking-then-propulsive horizontal force, 50 ms flight; Gaussian noise of
//! sd 4 N from SplitMix64 with seed 2024.
//!
//! Usage: `cargo run --release -p takeoff-io --example make_io_fixtures -- OUT_DIR`
//! (existing files are not replaced).

use std::f64::consts::PI;
use std::path::Path;

use takeoff_io::{trial_csv_bytes, write_atomic, write_sidecar, Channel, Trial, TrialMeta};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (((z ^ (z >> 31)) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        (-2.0 * self.next().ln()).sqrt() * (2.0 * PI * self.next()).cos()
    }
}

fn round(v: f64, decimals: i32) -> f64 {
    let f = 10f64.powi(decimals);
    (v * f).round() / f
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .ok_or("usage: make_io_fixtures OUT_DIR")?;
    let out = Path::new(&out);
    std::fs::create_dir_all(out)?;
    let rate = 2000.0;
    let (pre, tc, post) = (0.05, 0.18, 0.05);
    let n = ((pre + tc + post) * rate) as usize + 1;
    let mut rng = Rng(2024);
    let mut time = Vec::with_capacity(n);
    let (mut fx, mut fy, mut fz) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        let t = i as f64 / rate;
        let tau = t - pre;
        let on = (0.0..=tc).contains(&tau);
        let active = if on {
            3000.0 * (PI * tau / tc).sin()
        } else {
            0.0
        };
        let passive = if (0.0..=0.025).contains(&tau) {
            2500.0 * (PI * tau / 0.025).sin()
        } else {
            0.0
        };
        let horizontal = if on {
            -900.0 * (2.0 * PI * tau / tc).sin() - 300.0 * (PI * tau / tc).sin()
        } else {
            0.0
        };
        time.push(round(t, 4));
        fy.push(round(active + passive + 4.0 * rng.normal(), 2));
        fx.push(round(horizontal + 4.0 * rng.normal(), 2));
        fz.push(round(
            if on {
                60.0 * (PI * tau / tc).sin()
            } else {
                0.0
            } + 4.0 * rng.normal(),
            2,
        ));
    }
    let good = Trial {
        path: out.join("takeoff_synthetic.csv"),
        time_s: time,
        fx_n: fx,
        fy_n: fy,
        extra: vec![Channel {
            name: "fz_N".into(),
            values: fz,
        }],
        sample_rate_hz: rate,
        meta: TrialMeta::default(),
        checksum: String::new(),
        warnings: Vec::new(),
    };
    let csv = String::from_utf8(trial_csv_bytes(&good))?;
    write_atomic(&good.path, csv.as_bytes(), false)?;
    write_sidecar(
        &out.join("takeoff_synthetic.json"),
        &TrialMeta {
            mass_kg: Some(72.0),
            touchdown_velocity_m_s: Some([9.6, -0.3]),
            leg_length_m: Some(1.02),
            angle_of_attack_deg: Some(61.0),
            athlete: Some("synthetic".into()),
            trial: Some("takeoff_synthetic".into()),
            jump_distance_m: None,
            source: Some("Synthetic, made by crates/takeoff-io/examples/make_io_fixtures.rs; not a measurement.".into()),
            citation: None,
        },
    )?;
    write_atomic(
        &out.join("manifest.csv"),
        b"trial,file,mass_kg,vx_m_s,vy_m_s,leg_length_m,angle_of_attack_deg\nsynthetic-1,takeoff_synthetic.csv,,,,,\nsynthetic-2,takeoff_synthetic.csv,75.5,9.8,-0.25,1.04,62\n",
        false,
    )?;

    // Bad inputs, each derived from the good CSV text.
    let lines: Vec<&str> = csv.lines().collect();
    let with = |f: &dyn Fn(usize, &str) -> String| -> String {
        lines
            .iter()
            .enumerate()
            .map(|(i, l)| f(i, l) + "\n")
            .collect()
    };
    let bad: Vec<(&str, String)> = vec![
        ("bad_empty.csv", String::new()),
        (
            "bad_header_misnamed.csv",
            with(&|i, l| {
                if i == 0 {
                    "time,fx_N,Fy,fz_N".into()
                } else {
                    l.into()
                }
            }),
        ),
        ("bad_semicolons.csv", with(&|_, l| l.replace(',', ";"))),
        // Line 214 (row index 213), column fy_N: a decimal comma in quotes.
        (
            "bad_decimal_comma.csv",
            with(&|i, l| {
                if i == 213 {
                    let c: Vec<&str> = l.split(',').collect();
                    format!("{},{},\"{}\",{}", c[0], c[1], c[2].replace('.', ","), c[3])
                } else {
                    l.into()
                }
            }),
        ),
        (
            "bad_nan.csv",
            with(&|i, l| {
                let c: Vec<&str> = l.split(',').collect();
                if i == 100 {
                    format!("{},NaN,{},{}", c[0], c[2], c[3])
                } else {
                    l.into()
                }
            }),
        ),
        // Line 52 repeats the time of line 51.
        (
            "bad_time_duplicated.csv",
            with(&|i, l| {
                let c: Vec<&str> = l.split(',').collect();
                let previous = lines[50].split(',').next().unwrap_or("");
                if i == 51 {
                    format!("{previous},{},{},{}", c[1], c[2], c[3])
                } else {
                    l.into()
                }
            }),
        ),
        // The sample of line 302 is missing.
        (
            "bad_time_gap.csv",
            with(&|i, l| if i == 301 { "#DROP".into() } else { l.into() }).replace("#DROP\n", ""),
        ),
        ("bad_too_short.csv", lines[..6].join("\n") + "\n"),
        (
            "bad_kilonewtons.csv",
            with(&|i, l| {
                if i == 0 {
                    l.into()
                } else {
                    let c: Vec<f64> = l.split(',').map(|x| x.parse().unwrap_or(0.0)).collect();
                    format!(
                        "{},{},{},{}",
                        c[0],
                        c[1] / 1000.0,
                        c[2] / 1000.0,
                        c[3] / 1000.0
                    )
                }
            }),
        ),
    ];
    for (name, text) in &bad {
        write_atomic(&out.join(name), text.as_bytes(), false)?;
    }
    // The kN file needs the mass to be detected.
    write_atomic(
        &out.join("bad_kilonewtons.json"),
        b"{\"mass_kg\": 72.0}\n",
        false,
    )?;
    write_atomic(&out.join("bad_sidecar_key.csv"), csv.as_bytes(), false)?;
    write_atomic(
        &out.join("bad_sidecar_key.json"),
        b"{\"mass\": 72.0}\n",
        false,
    )?;
    write_atomic(&out.join("bad_sidecar_type.csv"), csv.as_bytes(), false)?;
    write_atomic(
        &out.join("bad_sidecar_type.json"),
        b"{\"mass_kg\": \"72 kg\"}\n",
        false,
    )?;
    write_atomic(&out.join("bad_sidecar_syntax.csv"), csv.as_bytes(), false)?;
    write_atomic(
        &out.join("bad_sidecar_syntax.json"),
        b"{\n  \"mass_kg\": 72.0\n  \"leg_length_m\": 1.02\n}\n",
        false,
    )?;
    write_atomic(
        &out.join("bad_manifest.csv"),
        b"trial,file,mass\nsynthetic-1,takeoff_synthetic.csv,72\n",
        false,
    )?;
    println!("wrote the fixtures in {}", out.display());
    Ok(())
}
