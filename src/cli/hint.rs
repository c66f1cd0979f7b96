//! What the command line adds to a library error: the option that does what
//! the message asks for. The io crate says what is wrong and what to do in the
//! words of the data ("choose one by its number"); only the binary knows that
//! `--contact N` is how (and `--baseline 0` for a contact cut by the record).

use takeoff_io::{ContactError, IoError, LayoutRemedy};

/// The option that answers the first error in `err`'s chain it applies to.
pub fn for_error(err: &anyhow::Error) -> Option<String> {
    err.chain().find_map(|e| {
        if let Some(io) = e.downcast_ref::<IoError>() {
            for_io(io)
        } else {
            e.downcast_ref::<ContactError>().and_then(for_contact)
        }
    })
}

fn for_io(err: &IoError) -> Option<String> {
    match err {
        IoError::AlreadyExists { .. } => Some("use --force to replace it".to_string()),
        IoError::IncompleteTouchdown { missing, .. } => {
            let sets: Vec<&str> = missing
                .iter()
                .map(|key| match key.as_str() {
                    "touchdown_velocity_m_s" => "--set vx_m_s=… --set vy_m_s=…",
                    "mass_kg" => "--set mass_kg=…",
                    "leg_length_m" => "--set leg_length_m=…",
                    "angle_of_attack_deg" => "--set angle_of_attack_deg=…",
                    _ => "",
                })
                .filter(|s| !s.is_empty())
                .collect();
            (!sets.is_empty()).then(|| format!("pass {}", sets.join(" ")))
        }
        IoError::Contact { source, .. } => for_contact(source),
        IoError::C3dPlateOutOfRange { count, .. } => {
            Some(format!("choose the plate with --plate N (1 to {count})"))
        }
        IoError::C3dUnsupportedPlate { .. } => {
            Some("choose another plate with --plate N".to_string())
        }
        IoError::TextLayout { remedy, .. } => Some(match remedy {
            LayoutRemedy::Rate => "pass --rate HZ".to_string(),
            LayoutRemedy::DropRate => {
                "drop --rate, or write time=NAME:frame in --columns".to_string()
            }
            LayoutRemedy::Columns => {
                "pass --columns time=NAME,fx=NAME,fy=NAME (docs/formats.md)".to_string()
            }
            LayoutRemedy::Plate(n) => format!("choose the plate with --plate N (1 to {n})"),
        }),
        IoError::MissingColumn { path, found, .. } => {
            let text = path.extension().is_some_and(|e| {
                ["txt", "tsv", "csv"].contains(&e.to_string_lossy().to_ascii_lowercase().as_str())
            });
            text.then(|| {
                format!(
                    "or read the lab's names as they are: --columns time=NAME,fx=NAME,fy=NAME with names among {} (fx fore-aft, fy vertical; docs/formats.md)",
                    found.join(", ")
                )
            })
        }
        _ => None,
    }
}

fn for_contact(err: &ContactError) -> Option<String> {
    match err {
        ContactError::MultipleContacts { contacts } => Some(format!(
            "pass --contact N to choose one (1 to {})",
            contacts.len()
        )),
        ContactError::CutOff { .. } => Some(
            "for a plate zeroed unloaded before the trial, pass --baseline 0 to use the contact as recorded"
                .to_string(),
        ),
        ContactError::NoSuchContact { contacts, .. } => match contacts.len() {
            0 => None,
            1 => Some("pass --contact 1".to_string()),
            n => Some(format!("pass --contact 1 to {n}")),
        },
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn contact(source: ContactError) -> anyhow::Error {
        IoError::Contact {
            path: PathBuf::from("two.csv"),
            source,
        }
        .into()
    }

    #[test]
    fn layout_errors_name_the_reading_option() {
        let err = |remedy| -> anyhow::Error {
            IoError::TextLayout {
                path: PathBuf::from("RBDS008runT35forces.txt"),
                problem: "p".into(),
                fix: "f".into(),
                remedy,
            }
            .into()
        };
        assert_eq!(
            for_error(&err(LayoutRemedy::Rate)).as_deref(),
            Some("pass --rate HZ")
        );
        assert_eq!(
            for_error(&err(LayoutRemedy::Plate(2))).as_deref(),
            Some("choose the plate with --plate N (1 to 2)")
        );
        assert_eq!(
            for_error(&err(LayoutRemedy::Columns)).as_deref(),
            Some("pass --columns time=NAME,fx=NAME,fy=NAME (docs/formats.md)")
        );
        let missing: anyhow::Error = IoError::MissingColumn {
            path: PathBuf::from("RBDS008runT35forces.txt"),
            column: "time_s".into(),
            found: vec!["Time".into(), "Fx".into(), "Fy".into()],
            fix: "rename column \"Time\" to time_s".into(),
        }
        .into();
        assert_eq!(
            for_error(&missing).as_deref(),
            Some("or read the lab's names as they are: --columns time=NAME,fx=NAME,fy=NAME with names among Time, Fx, Fy (fx fore-aft, fy vertical; docs/formats.md)")
        );
    }

    #[test]
    fn contact_choices_name_the_option() {
        let two = vec![(0.05, 0.17), (0.3, 0.42)];
        let err = contact(ContactError::MultipleContacts {
            contacts: two.clone(),
        });
        assert_eq!(
            for_error(&err).as_deref(),
            Some("pass --contact N to choose one (1 to 2)")
        );
        let err = contact(ContactError::NoSuchContact {
            which: 3,
            contacts: two,
        });
        assert_eq!(for_error(&err).as_deref(), Some("pass --contact 1 to 2"));
        let err = contact(ContactError::NoSuchContact {
            which: 2,
            contacts: Vec::new(),
        });
        assert_eq!(for_error(&err), None, "no contact to choose");
    }

    #[test]
    fn a_contact_cut_by_the_record_names_the_baseline_flag() {
        let err = contact(ContactError::CutOff {
            at_start: true,
            time_s: 0.0,
            threshold_off_n: 27.2,
        });
        assert_eq!(
            for_error(&err).as_deref(),
            Some("for a plate zeroed unloaded before the trial, pass --baseline 0 to use the contact as recorded")
        );
    }

    #[test]
    fn an_incomplete_state_names_the_missing_values_and_force_replaces() {
        let err: anyhow::Error = IoError::IncompleteTouchdown {
            path: PathBuf::from("nometa.csv"),
            missing: vec!["mass_kg".into(), "touchdown_velocity_m_s".into()],
            sidecar: PathBuf::from("nometa.json"),
        }
        .into();
        assert_eq!(
            for_error(&err).as_deref(),
            Some("pass --set mass_kg=… --set vx_m_s=… --set vy_m_s=…")
        );
        // Found under a context, too.
        let err: anyhow::Error = anyhow::Error::from(IoError::AlreadyExists {
            path: PathBuf::from("fit.json"),
        })
        .context("writing the result");
        assert_eq!(
            for_error(&err).as_deref(),
            Some("use --force to replace it")
        );
        let err = anyhow::anyhow!("--weights 1: expected two numbers");
        assert_eq!(for_error(&err), None);
    }
}
