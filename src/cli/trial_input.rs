//! The binary's side of reading a trial: the command-line options become the
//! io crate's [`ReadOptions`] (which [`takeoff_io::read_trial`] reads with),
//! and a [`LoadedTrial`] becomes the fit crate's [`Measurement`], in one place
//! ([`measurement`]).

use super::fit_args::FitArgs;
use takeoff_fit::Measurement;
use takeoff_io::{
    LoadedTrial, MetaOverrides, ReadOptions, TouchdownState, TrialMeta, ZeroThreshold,
};

/// The metadata overrides of a run: `base` (a manifest row's values, or
/// nothing) with the touch-down values among the `--set` pairs over it. The
/// other pairs are model parameters and are left to the model.
pub fn meta_overrides(sets: &[(String, f64)], base: &TrialMeta) -> MetaOverrides {
    let mut o = MetaOverrides {
        meta: base.clone(),
        ..MetaOverrides::default()
    };
    for (name, value) in sets {
        match name.as_str() {
            "mass_kg" => o.meta.mass_kg = Some(*value),
            "leg_length_m" => o.meta.leg_length_m = Some(*value),
            "angle_of_attack_deg" => o.meta.angle_of_attack_deg = Some(*value),
            "vx_m_s" => o.vx_m_s = Some(*value),
            "vy_m_s" => o.vy_m_s = Some(*value),
            _ => {}
        }
    }
    o
}

/// How to read a trial: `--plate` and `--travel` for a C3D file, `--contact`
/// and `--baseline`, and the overrides ([`meta_overrides`]).
pub fn read_options(
    fit_args: &FitArgs,
    sets: &[(String, f64)],
    base: &TrialMeta,
) -> anyhow::Result<ReadOptions> {
    Ok(ReadOptions {
        c3d: fit_args.c3d()?,
        text: fit_args.text()?,
        contact: fit_args.contact()?,
        overrides: meta_overrides(sets, base),
    })
}

/// The measurement to fit: the trial's forces on the time base of its
/// detected touch-down, with the contact time, the body mass and the file's
/// checksum. The one place a trial becomes the fit crate's input. Only the
/// contact's neighbourhood ([`LoadedTrial::window`]) is kept: in a record of
/// several stances the others are not the fit's flight.
pub fn measurement(loaded: &LoadedTrial) -> Measurement {
    measurement_at(loaded, loaded.contact.touchdown_s)
}

/// [`measurement`] on the time base of a touch-down at `touchdown_s` on the
/// file's clock: a report places the forces where the fit it draws saw them.
pub fn measurement_at(loaded: &LoadedTrial, touchdown_s: f64) -> Measurement {
    let w = loaded.window.clone();
    Measurement {
        time_s: loaded.trial.time_s[w.clone()]
            .iter()
            .map(|t| t - touchdown_s)
            .collect(),
        fx_n: loaded.trial.fx_n[w.clone()].to_vec(),
        fy_n: loaded.trial.fy_n[w].to_vec(),
        contact_time_s: loaded.contact.contact_time_s(),
        mass_kg: loaded.touchdown.mass_kg,
        checksum: loaded.trial.checksum.clone(),
    }
}

/// The clip levels of the trial's clipped (saturated) channels, as found by the reader
/// ([`takeoff_io::TrialWarning::Clipped`]): the fit censors the samples at them.
pub fn censoring(loaded: &LoadedTrial) -> takeoff_fit::Censoring {
    let mut c = takeoff_fit::Censoring::default();
    let fx_max = loaded
        .trial
        .fx_n
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    for w in &loaded.trial.warnings {
        if let takeoff_io::TrialWarning::Clipped {
            column, value_n, ..
        } = w
        {
            match column.as_str() {
                takeoff_io::trial::FY_COLUMN => c.fy_max_n = Some(*value_n),
                takeoff_io::trial::FX_COLUMN if *value_n == fx_max => c.fx_max_n = Some(*value_n),
                takeoff_io::trial::FX_COLUMN => c.fx_min_n = Some(*value_n),
                _ => {}
            }
        }
    }
    c
}

/// What a command says of a zero-thresholded plate.
pub fn zero_threshold_note(z: &ZeroThreshold) -> String {
    match z.threshold_n {
        Some(t) => format!(
            "zero-thresholded plate (exact zeros below {t:.1} N in {:.0}% of the {} flight samples)",
            z.zero_share * 100.0,
            z.flight_samples
        ),
        None => format!(
            "zero-thresholded plate ({:.0}% of the {} flight samples exactly 0: the threshold cannot be measured in flight)",
            z.zero_share * 100.0,
            z.flight_samples
        ),
    }
}

/// The touch-down state as the model's parameters, (name, value) pairs; the
/// names are also the `--set` keys of [`meta_overrides`].
pub fn touchdown_params(td: &TouchdownState) -> Vec<(String, f64)> {
    [
        ("mass_kg", td.mass_kg),
        ("vx_m_s", td.velocity_m_s[0]),
        ("vy_m_s", td.velocity_m_s[1]),
        ("leg_length_m", td.leg_length_m),
        ("angle_of_attack_deg", td.angle_of_attack_deg),
    ]
    .into_iter()
    .map(|(name, value)| (name.to_string(), value))
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sets(pairs: &[(&str, f64)]) -> Vec<(String, f64)> {
        pairs.iter().map(|(n, v)| (n.to_string(), *v)).collect()
    }

    #[test]
    fn set_gives_touchdown_overrides_over_the_manifest_row() {
        let row = TrialMeta {
            mass_kg: Some(70.0),
            touchdown_velocity_m_s: Some([9.0, -0.3]),
            athlete: Some("A".into()),
            ..TrialMeta::default()
        };
        let o = meta_overrides(
            &sets(&[("mass_kg", 72.5), ("vy_m_s", 0.1), ("k", 15000.0)]),
            &row,
        );
        assert_eq!(o.meta.mass_kg, Some(72.5));
        assert_eq!(o.meta.athlete.as_deref(), Some("A"));
        assert_eq!((o.vx_m_s, o.vy_m_s), (None, Some(0.1)));
        // The component given alone keeps the row's other component.
        let merged = o.apply(&TrialMeta::default());
        assert_eq!(merged.touchdown_velocity_m_s, Some([9.0, 0.1]));
    }

    #[test]
    fn touchdown_params_are_in_the_model_order() {
        let td = TouchdownState {
            mass_kg: 72.5,
            velocity_m_s: [9.6, -0.3],
            leg_length_m: 1.02,
            angle_of_attack_deg: 61.0,
        };
        let names: Vec<String> = touchdown_params(&td).into_iter().map(|p| p.0).collect();
        let model = takeoff_model::Model::preset("two-mass").unwrap();
        let expected: Vec<&str> = model.params()[..takeoff_model::TOUCHDOWN_LEN]
            .iter()
            .map(|s| s.name)
            .collect();
        assert_eq!(names, expected);
        assert_eq!(touchdown_params(&td)[2].1, -0.3);
    }
}
