//! Reading a trial for fitting: the file (CSV with sidecar, or C3D), its
//! metadata merged with `--set`, validated, and its contact detected.

use anyhow::Context as _;
use std::path::Path;
use takeoff_fit::Measurement;
use takeoff_io::{ContactOptions, Trial, TrialMeta};

/// A trial ready to fit.
pub struct Loaded {
    /// The trial as read.
    pub trial: Trial,
    /// Its metadata after overrides.
    pub meta: TrialMeta,
    /// The detected contact.
    pub contact: takeoff_io::Contact,
    /// The measurement on the touch-down time base.
    pub measurement: Measurement,
    /// Touch-down parameters from the metadata, as (name, value) pairs.
    pub touchdown: Vec<(String, f64)>,
}

/// Splits `--set` pairs into touch-down metadata and model parameters.
/// Touch-down values given with `--set` override the sidecar.
pub fn meta_overrides(sets: &[(String, f64)]) -> TrialMeta {
    let mut m = TrialMeta::default();
    let mut v: [Option<f64>; 2] = [None, None];
    for (name, value) in sets {
        match name.as_str() {
            "mass_kg" => m.mass_kg = Some(*value),
            "leg_length_m" => m.leg_length_m = Some(*value),
            "angle_of_attack_deg" => m.angle_of_attack_deg = Some(*value),
            "vx_m_s" => v[0] = Some(*value),
            "vy_m_s" => v[1] = Some(*value),
            _ => {}
        }
    }
    m.touchdown_velocity_m_s = match v {
        [None, None] => None,
        _ => Some([v[0].unwrap_or(f64::NAN), v[1].unwrap_or(f64::NAN)]),
    };
    m
}

/// Loads `path` (CSV with sidecar, or C3D read with `c3d`) with the
/// metadata overrides and contact options.
pub fn load(
    path: &Path,
    overrides: &TrialMeta,
    contact: &ContactOptions,
    c3d: &takeoff_io::C3dOptions,
) -> anyhow::Result<Loaded> {
    let is_c3d = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("c3d"));
    let trial = if is_c3d {
        takeoff_io::read_trial_c3d(path, c3d)?
    } else {
        takeoff_io::read_trial(path)?
    };
    let mut meta = trial.meta.clone();
    // A half-given velocity override keeps the other component of the sidecar.
    let mut o = overrides.clone();
    if let (Some(ov), Some(sv)) = (o.touchdown_velocity_m_s, meta.touchdown_velocity_m_s) {
        o.touchdown_velocity_m_s = Some([
            if ov[0].is_nan() { sv[0] } else { ov[0] },
            if ov[1].is_nan() { sv[1] } else { ov[1] },
        ]);
    }
    meta.merge(&o);
    let missing: Vec<&str> = [
        ("mass_kg", meta.mass_kg.is_none()),
        (
            "touchdown_velocity_m_s",
            meta.touchdown_velocity_m_s
                .is_none_or(|v| v.iter().any(|x| x.is_nan())),
        ),
        ("leg_length_m", meta.leg_length_m.is_none()),
        ("angle_of_attack_deg", meta.angle_of_attack_deg.is_none()),
    ]
    .iter()
    .filter(|(_, m)| *m)
    .map(|(n, _)| *n)
    .collect();
    if !missing.is_empty() {
        anyhow::bail!(
            "{}: the touch-down state is incomplete: {} missing. Put it in the sidecar {} or pass --set mass_kg=… --set vx_m_s=… --set vy_m_s=… --set leg_length_m=… --set angle_of_attack_deg=…",
            path.display(),
            missing.join(", "),
            takeoff_io::sidecar_path(path).display()
        );
    }
    takeoff_io::validate_meta(&meta, path)?;
    if meta.mass_kg.is_some() && trial.meta.mass_kg != meta.mass_kg {
        // The units check in read_trial ran with the sidecar's mass; run it
        // again with the mass that will be used.
        let mut t = trial.clone();
        t.meta = meta.clone();
        takeoff_io::check_force_units(&t)?;
    }
    let contact = trial.detect_contact(contact)?;
    let td = contact.touchdown_s;
    let v = meta.touchdown_velocity_m_s.context("velocity")?;
    let measurement = Measurement {
        time_s: trial.time_s.iter().map(|t| t - td).collect(),
        fx_n: trial.fx_n.clone(),
        fy_n: trial.fy_n.clone(),
        contact_time_s: contact.contact_time_s(),
        mass_kg: meta.mass_kg.context("mass")?,
        checksum: trial.checksum.clone(),
    };
    let touchdown = vec![
        ("mass_kg".to_string(), meta.mass_kg.unwrap_or_default()),
        ("vx_m_s".to_string(), v[0]),
        ("vy_m_s".to_string(), v[1]),
        (
            "leg_length_m".to_string(),
            meta.leg_length_m.unwrap_or_default(),
        ),
        (
            "angle_of_attack_deg".to_string(),
            meta.angle_of_attack_deg.unwrap_or_default(),
        ),
    ];
    Ok(Loaded {
        trial,
        meta,
        contact,
        measurement,
        touchdown,
    })
}
