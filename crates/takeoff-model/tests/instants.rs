//! What a simulation reports about its instants, its summary and a sweep's
//! grid, held to the spring–mass model's analytic identities: its ground
//! force lies along the leg and equals k Δr (paper Eq. 5), so every
//! stiffness computed from it (Eq. 3, Eq. 4) is k itself.

use takeoff_model::{sweep, Axis, Model, SimSettings, SweepGrid};

fn spring_mass(k: f64) -> takeoff_model::Simulation {
    let model = Model::preset("spring-mass").unwrap();
    let mut p = model.defaults();
    model.set(&mut p, "k", k).unwrap();
    model.simulate(&p, &SimSettings::PRECISE).unwrap()
}

#[test]
fn the_dynamic_stiffness_of_a_linear_spring_is_k_wherever_the_leg_is_compressed() {
    // Source: Eq. 5, |F_G| = k Δr, so k_dyn = |F_G|/Δr (Eq. 4) = k. It is
    // reported where Δr > 0.1 mm, and not at touch-down (Δr = 0).
    let k = 22_000.0;
    let sim = spring_mass(k);
    let end = sim.takeoff_time().unwrap();
    assert_eq!(sim.instant(0.0).k_dyn_n_per_m, None);
    let mut reported = 0;
    for i in 1..50 {
        let inst = sim.instant(end * i as f64 / 50.0);
        match inst.k_dyn_n_per_m {
            Some(kd) => {
                assert!(inst.shortening_m > 1e-4);
                assert!(
                    (kd / k - 1.0).abs() < 1e-9,
                    "k_dyn {kd} at {} s",
                    inst.time_s
                );
                reported += 1;
            }
            None => assert!(inst.shortening_m <= 1e-4, "{inst:?}"),
        }
    }
    assert!(
        reported >= 45,
        "k_dyn reported at {reported} of 49 instants"
    );
}

#[test]
fn a_time_series_samples_the_stance_every_dt_from_touch_down() {
    let sim = spring_mass(22_000.0);
    let end = sim.takeoff_time().unwrap();
    let dt = 0.002;
    let series = sim.time_series(dt);
    // floor(end/dt) + 1 instants at 0, dt, 2 dt, ...
    assert_eq!(series.len(), (end / dt).floor() as usize + 1);
    for (i, inst) in series.iter().enumerate() {
        assert!(
            (inst.time_s - i as f64 * dt).abs() < 1e-15,
            "{i}: {}",
            inst.time_s
        );
        assert_eq!(inst.fy_n, sim.instant(i as f64 * dt).fy_n);
    }
}

#[test]
fn the_maximum_shortening_is_the_largest_on_the_stance_and_eq3_gives_k() {
    // Source: the scan of a fine time series (the summary's maximum is
    // refined between its samples, so it is at least the series' largest
    // and within the curvature of one sample of it); Eq. 3 (F_max/Δr_max
    // at the instant of Δr_max) is k for the linear spring.
    let k = 22_000.0;
    let sim = spring_mass(k);
    let (t, dr) = sim.max_shortening();
    let series = sim.time_series(1e-4);
    let best = series
        .iter()
        .max_by(|a, b| a.shortening_m.total_cmp(&b.shortening_m))
        .unwrap();
    assert!(
        dr >= best.shortening_m - 1e-12,
        "{dr} vs {}",
        best.shortening_m
    );
    assert!(
        dr - best.shortening_m < 1e-6,
        "{dr} vs {}",
        best.shortening_m
    );
    assert!((t - best.time_s).abs() <= 1e-4, "{t} vs {}", best.time_s);
    assert!(dr > 0.05 && dr < 0.5, "Δr_MAX {dr} m");
    let s = sim.summary();
    assert_eq!(s.dr_max_m, dr);
    assert_eq!(s.dr_max_time_s, t);
    assert!(
        (s.stiffness_eq3_n_per_m / k - 1.0).abs() < 1e-9,
        "Eq. 3 stiffness {}",
        s.stiffness_eq3_n_per_m
    );
}

#[test]
fn a_sweep_cell_is_the_simulation_of_its_two_values() {
    // A 3 × 4 grid, not square, so that rows and columns cannot be confused.
    let model = Model::preset("spring-mass").unwrap();
    let base = model.defaults();
    let x = Axis::new("angle_of_attack_deg", 55.0, 65.0, 3);
    let y = Axis::new("k", 15_000.0, 30_000.0, 4);
    let grid = sweep(&model, &base, &x, &y, &SimSettings::DEFAULT, &|| {}).unwrap();
    assert_eq!(grid.x_values, [55.0, 60.0, 65.0]);
    assert_eq!(grid.y_values, [15_000.0, 20_000.0, 25_000.0, 30_000.0]);
    for (i, &alpha) in grid.x_values.iter().enumerate() {
        for (j, &k) in grid.y_values.iter().enumerate() {
            let mut p = base.clone();
            model.set(&mut p, "angle_of_attack_deg", alpha).unwrap();
            model.set(&mut p, "k", k).unwrap();
            let sim = model.simulate(&p, &SimSettings::DEFAULT).unwrap();
            let jump = SweepGrid::at(&grid.x_jump_m, y.n, i, j);
            assert_eq!(
                jump,
                sim.jump_distance(),
                "cell ({i}, {j}): α0 {alpha}°, k {k}"
            );
            assert_eq!(
                SweepGrid::at(&grid.contact_time_s, y.n, i, j),
                sim.takeoff_time(),
                "cell ({i}, {j})"
            );
        }
    }
}
