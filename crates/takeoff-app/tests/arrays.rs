//! A trial from arrays is the trial of its file: the same fit document, byte for byte.

use takeoff_app::{fit, FitOptions, ReadSettings, Silent, Trial};
use takeoff_io::TrialArrays;

fn demo() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/trials/demo.csv")
}

/// A fit cheap enough for a test.
fn quick() -> FitOptions {
    FitOptions {
        bootstrap: 10,
        generations: 8,
        population: 24,
        starts: 2,
        ..FitOptions::default()
    }
}

#[test]
fn arrays_of_a_trial_file_give_its_fit_document() {
    let path = demo();
    let settings = ReadSettings::default();
    let from_file = fit(Trial::read(&path, &settings).unwrap(), &quick(), &Silent).unwrap();
    let file = takeoff_io::read_trial_file(&path, &Default::default()).unwrap();
    let arrays = TrialArrays {
        name: path.clone(),
        time_s: file.time_s.clone(),
        fx_n: file.fx_n.clone(),
        fy_n: file.fy_n.clone(),
        meta: file.meta.clone(),
    };
    let from_arrays = fit(
        Trial::from_arrays(&arrays, &settings).unwrap(),
        &quick(),
        &Silent,
    )
    .unwrap();
    let a = serde_json::to_string_pretty(&from_file.document()).unwrap();
    let b = serde_json::to_string_pretty(&from_arrays.document()).unwrap();
    assert_eq!(a, b);
    // The curves, too.
    assert_eq!(from_file.curves().to_csv(), from_arrays.curves().to_csv());
}

#[test]
fn arrays_are_checked_as_a_file_is() {
    let arrays = TrialArrays {
        name: "mine".into(),
        time_s: vec![0.0, 0.001, 0.002],
        fx_n: vec![0.0, 1.0],
        fy_n: vec![0.0, 1.0, 2.0],
        ..TrialArrays::default()
    };
    let e = Trial::from_arrays(&arrays, &ReadSettings::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("fx_N has 2 values but time_s has 3"), "{e}");
    let arrays = TrialArrays {
        fx_n: vec![0.0, f64::NAN, 0.0],
        ..arrays
    };
    let e = Trial::from_arrays(&arrays, &ReadSettings::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("not a finite number"), "{e}");
}

#[test]
fn a_cancelled_fit_stops_with_cancelled() {
    let flag = takeoff_app::CancelFlag::default();
    flag.cancel();
    let trial = Trial::read(&demo(), &ReadSettings::default()).unwrap();
    let e = fit(trial, &quick(), &flag).err().unwrap();
    assert!(e.is::<takeoff_app::Cancelled>(), "{e}");
    // Cancelled mid-way: after the third GA generation.
    let seen = std::sync::atomic::AtomicUsize::new(0);
    let m = takeoff_app::FnMonitor(
        |_p: takeoff_app::Progress<'_>| {
            seen.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        },
        || seen.load(std::sync::atomic::Ordering::SeqCst) >= 3,
    );
    let trial = Trial::read(&demo(), &ReadSettings::default()).unwrap();
    let e = fit(trial, &quick(), &m).err().unwrap();
    assert!(e.is::<takeoff_app::Cancelled>(), "{e}");
    assert_eq!(seen.load(std::sync::atomic::Ordering::SeqCst), 3);
}

#[test]
fn the_curves_columns_are_the_csv_columns() {
    let trial = Trial::read(&demo(), &ReadSettings::default()).unwrap();
    let f = fit(trial, &quick(), &Silent).unwrap();
    let c = f.curves();
    let cols = c.columns();
    let names: Vec<&str> = cols.iter().map(|(n, _)| *n).collect();
    let mut want: Vec<&str> = takeoff_app::curves::COLUMNS.to_vec();
    want.retain(|n| *n != "model");
    assert_eq!(names, want);
    let csv = c.to_csv();
    let second: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(second[1], "two-mass");
    assert_eq!(c.model_column()[0], "two-mass");
    for (k, (_, v)) in cols.iter().enumerate() {
        let cell = if k == 0 { second[0] } else { second[k + 1] };
        assert_eq!(cell.parse::<f64>().unwrap(), v[0], "{}", names[k]);
    }
}
