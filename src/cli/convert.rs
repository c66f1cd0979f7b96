//! `takeoff convert`: what a C3D file holds (`--list`), and one plate of it as a CSV.
//!
//! The work is `takeoff_io::c3d_contents` and `takeoff_io::convert_c3d_plate`; this file
//! parses the arguments and prints.

use super::output::print_out;
use super::{Context, Status};
use std::fmt::Write as _;
use std::path::PathBuf;
use takeoff_io::{C3dContents, C3dOptions, PlateLoad, TravelDirection};

pub const EXAMPLES: &str = "\
Examples:
  takeoff convert trial.c3d --list
  takeoff convert trial.c3d --plate 2 --out plate2.csv
  takeoff convert trial.c3d --out plate.csv           # the plate with the largest vertical impulse
  takeoff convert trial.c3d --plate 1 --travel -x --out plate1.csv --force

--list shows the file's layout (processor, integer or floating point, markers, analog
channels and rates) and each force plate: its TYPE, corners, channels and whether it carries
a load. --out writes every analog sample of one plate, from the first, as the CSV columns
time_s, fx_N, fy_N, fz_N, cop_x_m, cop_z_m: the force on the athlete with fx along the
direction of travel, fy vertical up, fz lateral (+ to the athlete's right), and the centre of
pressure along travel and to the right (m, lab coordinates), as `takeoff fit` reads the plate.
Exit 2 when the file cannot be read (the message names the file and what to do).";

/// Options of `convert`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The C3D file.
    pub file: PathBuf,
    /// List the file's force plates (type, corners, channels, load) instead of converting.
    #[arg(long, conflicts_with = "out")]
    pub list: bool,
    /// The force plate to write, from 1 (default: the one with the largest vertical impulse).
    #[arg(long, value_name = "N")]
    pub plate: Option<usize>,
    /// The direction of travel in the lab (+x, -x, +y, -y; default: inferred).
    #[arg(long, value_name = "AXIS", allow_hyphen_values = true)]
    pub travel: Option<TravelDirection>,
    /// The CSV to write.
    #[arg(long, value_name = "FILE.csv", required_unless_present = "list")]
    pub out: Option<PathBuf>,
    /// Replace an existing output file.
    #[arg(long)]
    pub force: bool,
    /// Print the listing or the conversion's summary as JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(_ctx: &Context, a: Args) -> anyhow::Result<Status> {
    if a.list {
        let bytes = takeoff_io::file::read_input(&a.file, takeoff_io::file::FileRole::C3dTrial)?;
        let contents = takeoff_io::c3d_contents(&a.file, &bytes)?;
        if a.json {
            print_out(&(serde_json::to_string_pretty(&contents)? + "\n"))?;
        } else {
            print_out(&listing(&a.file.display().to_string(), &contents))?;
        }
        return Ok(Status::Ok);
    }
    let Some(out) = a.out.as_deref() else {
        anyhow::bail!("give --out FILE.csv to convert a plate, or --list to see the plates");
    };
    let options = C3dOptions {
        plate: a.plate,
        travel: a.travel,
    };
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        if !dir.is_dir() {
            anyhow::bail!(
                "{}: the folder {} does not exist; create it or give --out in an existing folder",
                out.display(),
                dir.display()
            );
        }
    }
    let done = takeoff_io::convert_c3d_plate(&a.file, &options, out, a.force)?;
    for w in &done.warnings {
        super::print_err(format!("warning: {}: {w}", a.file.display()));
    }
    if a.json {
        print_out(&(serde_json::to_string_pretty(&done)? + "\n"))?;
        return Ok(Status::Ok);
    }
    let contact = match (done.contact_s, &done.no_contact) {
        (Some([on, off]), _) => format!("contact {on:.3}–{off:.3} s ({:.1} ms)", (off - on) * 1e3),
        (None, Some(why)) => format!("no single contact ({why})"),
        (None, None) => "no contact".to_string(),
    };
    print_out(&format!(
        "wrote {}: plate {} (TYPE {}), {} samples at {} Hz; peak vertical force {:.1} N; {contact}\nsource: {}\n",
        out.display(),
        done.plate,
        done.plate_type,
        done.samples,
        done.rate_hz,
        done.peak_vertical_n,
        done.source
    ))?;
    Ok(Status::Ok)
}

/// The text of `--list`.
fn listing(name: &str, c: &C3dContents) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{name}: C3D, {} {}; {} markers at {} Hz, {} frames{}; {} analog channels at {} Hz, {} samples each",
        c.processor,
        c.storage,
        c.markers,
        c.frame_rate_hz,
        c.frames,
        if c.frames_missing > 0 {
            format!(" ({} missing)", c.frames_missing)
        } else {
            String::new()
        },
        c.analog_channels,
        c.analog_rate_hz,
        c.analog_samples
    );
    if let Some(m) = &c.manufacturer {
        let _ = writeln!(s, "made by: {m}");
    }
    if let Some((kg, from)) = &c.body_mass {
        let _ = writeln!(s, "body mass: {kg} kg, from {from}");
    }
    if c.plates.is_empty() {
        let _ = writeln!(
            s,
            "no force plate (FORCE_PLATFORM:USED is 0 or missing): no forces to convert"
        );
    }
    for p in &c.plates {
        let corners: Vec<String> = p
            .corners_m
            .iter()
            .map(|v| format!("({:.3}, {:.3}, {:.3})", v[0], v[1], v[2]))
            .collect();
        let channels: Vec<String> = p
            .channels
            .iter()
            .zip(&p.labels)
            .map(|(ch, l)| {
                if l.is_empty() {
                    ch.to_string()
                } else {
                    format!("{ch} {l}")
                }
            })
            .collect();
        let load = match &p.load {
            PlateLoad::Carries { peak_vertical_n } => {
                format!("carries a load: peak vertical force {peak_vertical_n:.1} N")
            }
            PlateLoad::NoLoad { peak_n } => {
                format!("carries no load (every force within {peak_n:.1} N)")
            }
            PlateLoad::Unreadable { reason } => format!("not read: {reason}"),
        };
        let _ = writeln!(
            s,
            "plate {}: TYPE {} ({}); channels {}; corners (m) {}; {load}",
            p.number,
            p.plate_type,
            p.layout,
            channels.join(", "),
            corners.join(" ")
        );
    }
    for w in &c.warnings {
        let _ = writeln!(s, "warning: {w}");
    }
    s
}
