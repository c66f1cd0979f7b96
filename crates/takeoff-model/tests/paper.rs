//! The paper's numbers and findings (Seyfarth et al. 1999), checked with its
//! mean values: m = 75 kg, r0 = 1.19 m, vx = 8.2 m/s, vy = 0, α0 = 65°,
//! k = 15 kN/m, Table 1 means for the rest (ν = 3, c = 0).

mod common;

use common::simulate;
use takeoff_model::{sweep, Axis, Model, SimSettings, SweepGrid};

#[test]
fn two_mass_take_off_is_plausible_against_the_paper() {
    let sim = simulate("two-mass", &[], &SimSettings::DEFAULT);
    let s = sim.summary();
    assert!(s.took_off);
    // Contact: long-jump take-offs last 0.10–0.16 s (Sec. 2; Fig. 3).
    let tc = s.contact_time_s.unwrap();
    assert!((0.10..=0.16).contains(&tc), "contact {tc} s");
    // A passive peak inside the first 40 ms (Sec. 3.5).
    let tp = s
        .passive_peak_time_s
        .expect("two-mass force has a passive peak");
    assert!(tp < 0.040, "passive peak at {tp} s");
    // Passive impact ≈ 25% of the vertical momentum (Sec. 1, 4.1).
    let share = s.passive_impulse_share.unwrap();
    assert!((0.15..=0.35).contains(&share), "passive share {share}");
    // Jump distance of the squad: 5.49 ± 0.86 m (Sec. 2.1); the model 5–8 m.
    let x = s.x_jump_m.unwrap();
    assert!((5.0..=8.0).contains(&x), "x_jump {x} m");
    // Leg shortening about 15% of r0 (Sec. 4.1): 10–20%.
    let dr = s.dr_max_m / 1.19;
    assert!((0.10..=0.20).contains(&dr), "dr_max/r0 {dr}");
}

#[test]
fn spring_mass_has_no_passive_peak_and_lengthening_lengthens_contact() {
    // Sec. 3.1–3.2 and Fig. 4: the spring–mass force lacks the passive peak;
    // leg lengthening gives longer contact times.
    let a = simulate("spring-mass", &[], &SimSettings::DEFAULT).summary();
    let b = simulate("spring-mass-lengthening", &[], &SimSettings::DEFAULT).summary();
    assert!(a.passive_peak_n.is_none() && b.passive_peak_n.is_none());
    assert!(b.contact_time_s.unwrap() > a.contact_time_s.unwrap() + 0.01);
    // Without lengthening the leg leaves at its touch-down length (r_E = r0).
    assert!((a.takeoff_leg_length_m.unwrap() - 1.19).abs() < 1e-6);
}

/// The Fig. 5 grid over α0 = 40–85° (2.5° steps) × k = 5–50 kN/m (5 kN/m steps).
fn fig5_grid(preset: &str, overrides: &[(&str, f64)]) -> SweepGrid {
    let model = Model::preset(preset).unwrap();
    let mut p = model.defaults();
    for (n, v) in overrides {
        model.set(&mut p, n, *v).unwrap();
    }
    let alpha = Axis::new("angle_of_attack_deg", 40.0, 85.0, 19);
    let k = Axis::new("k", 5_000.0, 50_000.0, 10);
    sweep(&model, &p, &alpha, &k, &SimSettings::DEFAULT, &|| {}).unwrap()
}

#[test]
fn findings_1_to_3_hold_for_all_three_models() {
    for preset in ["spring-mass", "spring-mass-lengthening", "two-mass"] {
        let g = fig5_grid(preset, &[]);
        let best: Vec<(f64, f64)> = g.best_along_x().into_iter().map(|b| b.unwrap()).collect();
        let overall = best.iter().map(|b| b.1).fold(0.0, f64::max);
        // (1) "There is a minimum stiffness for optimum performance. Further
        // increase of the stiffness does not lead to longer jumps": the softest
        // leg falls short, and from the first k that reaches 95% of the best
        // distance on, every stiffer leg stays within 5% of it.
        assert!(
            best[0].1 < 0.95 * overall,
            "{preset}: soft leg {:?} vs {overall}",
            best[0]
        );
        let j_min = best.iter().position(|b| b.1 >= 0.95 * overall).unwrap();
        assert!(
            g.y_values[j_min] <= 20_000.0,
            "{preset}: minimum stiffness {}",
            g.y_values[j_min]
        );
        for (j, b) in best.iter().enumerate().skip(j_min) {
            assert!(
                b.1 >= 0.95 * overall,
                "{preset}: k = {} gives only {}",
                g.y_values[j],
                b.1
            );
        }
        // (2) "For any given stiffness there is always an optimum angle of
        // attack": for most stiffnesses it lies inside the 40–85° window.
        let inside = best.iter().filter(|b| b.0 > 40.0 && b.0 < 85.0).count();
        assert!(
            inside * 10 >= best.len() * 7,
            "{preset}: optimum inside for {inside}/{}",
            best.len()
        );
        // (3) "The same distance can be achieved by different techniques":
        // two cells at least 5° and 15 kN/m apart jump within 1% of each other.
        let n_y = g.y.n;
        let mut found = None;
        'outer: for (c1, d1) in g.x_jump_m.iter().enumerate() {
            for (c2, d2) in g.x_jump_m.iter().enumerate() {
                if let (Some(d1), Some(d2)) = (d1, d2) {
                    let (a1, k1) = (g.x_values[c1 / n_y], g.y_values[c1 % n_y]);
                    let (a2, k2) = (g.x_values[c2 / n_y], g.y_values[c2 % n_y]);
                    if (a1 - a2).abs() >= 5.0
                        && (k1 - k2).abs() >= 15_000.0
                        && *d1 > 0.9 * overall
                        && (d1 - d2).abs() < 0.01 * d1
                    {
                        found = Some(((a1, k1, *d1), (a2, k2, *d2)));
                        break 'outer;
                    }
                }
            }
        }
        assert!(
            found.is_some(),
            "{preset}: no two techniques reach the same distance"
        );
    }
}

#[test]
fn finding_4_larger_coupling_losses_do_not_shorten_the_jump() {
    // (4) "The losses due to deceleration of the supporting leg do not result
    // in reduced jumping distance": raising d from the Table 1 mean
    // (log d = 7.45) to 10× and 100× dissipates more energy in the coupling
    // but costs less than 1% of the distance.
    let run = |log_d: f64| {
        let sim = simulate(
            "two-mass",
            &[("d", 10f64.powf(log_d))],
            &SimSettings::PRECISE,
        );
        let te = sim.takeoff_time().unwrap();
        let (_, work) = sim.energy_balance(te).unwrap();
        (sim.jump_distance().unwrap(), work)
    };
    let (x0, w0) = run(7.45);
    for log_d in [8.45, 9.45] {
        let (x, w) = run(log_d);
        assert!(x >= 0.99 * x0, "log d {log_d}: x_jump {x} vs {x0}");
        // The net non-conservative work is the leg's input minus the losses;
        // it is smaller (more loss) with the stiffer coupling.
        assert!(w < w0, "log d {log_d}: work {w} vs {w0}");
    }
}
