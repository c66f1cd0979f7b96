//! Writes the licence-clean real-data fixtures in `fixtures/real/fukuchi2017/`.
//!
//! Source: Fukuchi RK, Fukuchi CA, Duarte M (2017), PeerJ 5:e3298, doi:10.7717/peerj.3298,
//! CC BY 4.0, as copied to `shared/realdata/fukuchi2017-treadmill/` (see its SOURCE.md).
//! For each chosen stance, the rows of the original `RBDS*forces.txt` from 9 samples
//! (30 ms at 300 Hz) before the stance window of `*_stances_summary.csv` to 9 samples after
//! it are written unchanged (real flight samples, no synthetic padding) as a takeoff trial
//! CSV (`time_s = (frame − 1)/300`, `fx_N = Fx`, `fy_N = Fy`, `fz_N = Fz`), with a sidecar.
//! Also the first [`EXCERPT_FRAMES`] frames of `RBDS008runT35forces.txt` as they are (the
//! header line and the rows byte for byte: tab-separated, frame numbers for time), as
//! `RBDS008runT35forces_excerpt.txt` with a sidecar, for reading the raw layout with
//! `--columns time=Time:frame,fx=Fx,fy=Fy --rate 300`.
//!
//! With a third argument FORMATS_DIR, stance 1 of RBDS008 is also written as other labs write
//! it (the same numbers, for the readers' examples in docs/formats.md): tab-separated with the
//! takeoff names (`.tsv`), a European spreadsheet export (`_excel.csv`: byte-order mark,
//! semicolons, decimal commas, CRLF, a trailing separator, the names `Zeit;Fx;Fy;Fz`), and an
//! OpenSim `.mot` (the stance on plate `L_`, zeros on `R_`), each with the stance's sidecar.
//!
//! Usage: `cargo run --release -p takeoff-io --example make_fukuchi_fixtures -- REALDATA_DIR OUT_DIR [FORMATS_DIR]`
//! (existing files are not replaced: delete OUT_DIR's trials first to regenerate).

use std::path::{Path, PathBuf};

use takeoff_io::{write_sidecar, write_trial_csv, Channel, Trial, TrialMeta};

/// Flight samples kept before and after each stance window.
const PAD: usize = 9;
const RATE_HZ: f64 = 300.0;
/// Frames of the raw excerpt: 3.03 s, the first 8 stances of RBDS008 (the 8th ends at
/// frame 892, so 18 flight samples follow it).
const EXCERPT_FRAMES: usize = 910;

struct Subject {
    file: &'static str,
    summary: &'static str,
    code: &'static str,
    label: &'static str,
    stances: &'static [usize],
    mass_kg: f64,
    height_m: f64,
    speed_m_s: f64,
    leg_length_m: f64,
}

const SUBJECTS: [Subject; 2] = [
    Subject {
        file: "RBDS008runT35forces.txt",
        summary: "RBDS008_run3.5ms_rearfoot_stances_summary.csv",
        code: "RBDS008",
        label: "rearfoot",
        stances: &[1, 3, 5, 19, 39, 59, 79],
        mass_kg: 69.0,
        height_m: 1.80,
        speed_m_s: 3.5,
        leg_length_m: 0.95,
    },
    Subject {
        file: "RBDS002runT45forces.txt",
        summary: "RBDS002_run4.5ms_forefoot_stances_summary.csv",
        code: "RBDS002",
        label: "forefoot",
        stances: &[1, 2, 19, 39, 59, 79],
        mass_kg: 80.0,
        height_m: 1.83,
        speed_m_s: 4.5,
        leg_length_m: 0.97,
    },
];

const CITATION: &str = "Fukuchi RK, Fukuchi CA, Duarte M (2017). A public dataset of running biomechanics and the effects of running speed on lower extremity kinematics and kinetics. PeerJ 5:e3298. doi:10.7717/peerj.3298. Data: doi:10.6084/m9.figshare.4543435. Licence: CC BY 4.0.";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (realdata, out, formats) = match args.as_slice() {
        [r, o] => (r, o, None),
        [r, o, f] => (r, o, Some(PathBuf::from(f))),
        _ => return Err("usage: make_fukuchi_fixtures REALDATA_DIR OUT_DIR [FORMATS_DIR]".into()),
    };
    let dir = Path::new(realdata).join("fukuchi2017-treadmill");
    let out = PathBuf::from(out);
    std::fs::create_dir_all(&out)?;
    write_excerpt(&dir, &out)?;
    for s in &SUBJECTS {
        let rows = read_forces(&dir.join(s.file))?;
        let windows = read_windows(&dir.join(s.summary))?;
        for &k in s.stances {
            let (t_start, t_end) = windows[k - 1];
            // Frames are 1-based; time = (frame − 1)/300, so index = frame − 1.
            let first = (t_start * RATE_HZ).round() as usize - PAD;
            let last = (t_end * RATE_HZ).round() as usize + PAD;
            let cut = &rows[first..=last];
            let name = format!("{}_{}_stance{k:03}", s.code, s.label);
            let trial = Trial {
                path: out.join(format!("{name}.csv")),
                time_s: (first..=last).map(|i| i as f64 / RATE_HZ).collect(),
                fx_n: cut.iter().map(|r| r[0]).collect(),
                fy_n: cut.iter().map(|r| r[1]).collect(),
                extra: vec![Channel {
                    name: "fz_N".to_string(),
                    values: cut.iter().map(|r| r[2]).collect(),
                }],
                sample_rate_hz: RATE_HZ,
                meta: TrialMeta::default(),
                checksum: String::new(),
                warnings: Vec::new(),
            };
            let meta = TrialMeta {
                mass_kg: Some(s.mass_kg),
                touchdown_velocity_m_s: Some([s.speed_m_s, -0.4]),
                leg_length_m: Some(s.leg_length_m),
                angle_of_attack_deg: Some(68.0),
                athlete: Some(s.code.to_string()),
                trial: Some(format!("{} treadmill run {} m/s, {} strike, stance {k}", s.code, s.speed_m_s, s.label)),
                jump_distance_m: None,
                source: Some(format!(
                    "Treadmill running, not a long jump. Frames {}–{} of {} from the Fukuchi et al. (2017) dataset, \
                     unchanged: the stance window of {} stance {k} ({t_start}–{t_end} s) with {PAD} flight samples before and after. \
                     Measured: forces, mass ({} kg). Estimates, not measured: touchdown_velocity_m_s (the treadmill speed {} m/s as vx and \
                     -0.4 m/s as vy; a treadmill speed is not a centre-of-gravity velocity), leg_length_m (0.53 × body height {} m), \
                     angle_of_attack_deg (68°, typical of spring-mass running in the literature, 68–72°).",
                    first + 1, last + 1, s.file, s.summary, s.mass_kg, s.speed_m_s, s.height_m
                )),
                citation: Some(CITATION.to_string()),
            };
            write_trial_csv(&trial.path, &trial)?;
            write_sidecar(&trial.path.with_extension("json"), &meta)?;
            println!("wrote {}", trial.path.display());
            if let (Some(dir), "RBDS008", 1) = (&formats, s.code, k) {
                write_formats(dir, &trial, &meta)?;
            }
        }
    }
    Ok(())
}

/// `trial` as a `.tsv`, a semicolon/decimal-comma `_excel.csv` and an OpenSim `.mot`, each
/// with `meta` as its sidecar.
fn write_formats(
    dir: &Path,
    trial: &Trial,
    meta: &TrialMeta,
) -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all(dir)?;
    let fz = &trial.extra[0].values;
    let n = trial.len();
    let comma = |v: f64| format!("{v}").replace('.', ",");
    let mut tsv = String::from("time_s\tfx_N\tfy_N\tfz_N\n");
    let mut excel = String::from("\u{feff}\"Zeit\";\"Fx\";\"Fy\";\"Fz\";\r\n");
    let mut mot = format!(
        "RBDS008_stance001_opensim.mot\nversion=1\nnRows={n}\nnColumns=7\ninDegrees=no\nendheader\n\
         time\tR_ground_force_vx\tR_ground_force_vy\tR_ground_force_vz\tL_ground_force_vx\tL_ground_force_vy\tL_ground_force_vz\n"
    );
    for (i, &z) in fz.iter().enumerate().take(n) {
        let (t, fx, fy) = (trial.time_s[i], trial.fx_n[i], trial.fy_n[i]);
        tsv += &format!("{t}\t{fx}\t{fy}\t{z}\n");
        excel += &format!("{};{};{};{};\r\n", comma(t), comma(fx), comma(fy), comma(z));
        mot += &format!("{t}\t0\t0\t0\t{fx}\t{fy}\t{z}\n");
    }
    for (name, text) in [
        ("RBDS008_stance001_tabs.tsv", tsv),
        ("RBDS008_stance001_excel.csv", excel),
        ("RBDS008_stance001_opensim.mot", mot),
    ] {
        let path = dir.join(name);
        takeoff_io::write_atomic(&path, text.as_bytes(), false)?;
        let mut meta = meta.clone();
        meta.source = meta.source.map(|s| {
            format!("{s} Rewritten by make_fukuchi_fixtures in another layout ({name}), the numbers unchanged.")
        });
        write_sidecar(&path.with_extension("json"), &meta)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// The header and the first [`EXCERPT_FRAMES`] rows of RBDS008's raw file, unchanged, with a
/// sidecar of the same values as the stance fixtures'.
fn write_excerpt(dir: &Path, out: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let s = &SUBJECTS[0];
    let bytes = std::fs::read(dir.join(s.file))?;
    let mut end = 0;
    for _ in 0..=EXCERPT_FRAMES {
        end += bytes[end..]
            .iter()
            .position(|b| *b == b'\n')
            .ok_or("the raw file is shorter than the excerpt")?
            + 1;
    }
    let path = out.join("RBDS008runT35forces_excerpt.txt");
    takeoff_io::write_atomic(&path, &bytes[..end], false)?;
    let meta = TrialMeta {
        mass_kg: Some(s.mass_kg),
        touchdown_velocity_m_s: Some([s.speed_m_s, -0.4]),
        leg_length_m: Some(s.leg_length_m),
        angle_of_attack_deg: Some(68.0),
        athlete: Some(s.code.to_string()),
        trial: Some(format!(
            "{} treadmill run {} m/s, {} strike, raw file, first {EXCERPT_FRAMES} frames",
            s.code, s.speed_m_s, s.label
        )),
        jump_distance_m: None,
        source: Some(format!(
            "Treadmill running, not a long jump. Frames 1–{EXCERPT_FRAMES} of {} from the Fukuchi et al. (2017) dataset, \
             the header and rows unchanged (tab-separated; Time is the frame number at 300 Hz, forces in N, COP in mm, \
             free moment in N·mm): 8 stances, read with --columns time=Time:frame,fx=Fx,fy=Fy --rate 300 and --contact N. \
             Measured: forces, mass ({} kg). Estimates, not measured: touchdown_velocity_m_s (the treadmill speed {} m/s as vx and \
             -0.4 m/s as vy; a treadmill speed is not a centre-of-gravity velocity), leg_length_m (0.53 × body height {} m), \
             angle_of_attack_deg (68°, typical of spring-mass running in the literature, 68–72°).",
            s.file, s.mass_kg, s.speed_m_s, s.height_m
        )),
        citation: Some(CITATION.to_string()),
    };
    write_sidecar(&path.with_extension("json"), &meta)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// Fx, Fy, Fz of every row of an `RBDS*forces.txt` (tab-separated, one header line).
fn read_forces(path: &Path) -> Result<Vec<[f64; 3]>, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(path)?;
    let mut rows = Vec::new();
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line
            .split('\t')
            .skip(1)
            .take(3)
            .map(str::parse)
            .collect::<Result<_, _>>()?;
        rows.push([v[0], v[1], v[2]]);
    }
    Ok(rows)
}

/// (t_start_s, t_end_s) of every stance in a summary CSV.
fn read_windows(path: &Path) -> Result<Vec<(f64, f64)>, Box<dyn std::error::Error>> {
    let mut reader = csv::Reader::from_path(path)?;
    let headers = reader.headers()?.clone();
    let col = |n: &str| {
        headers
            .iter()
            .position(|h| h == n)
            .ok_or(format!("no column {n}"))
    };
    let (a, b) = (col("t_start_s")?, col("t_end_s")?);
    let mut out = Vec::new();
    for r in reader.records() {
        let r = r?;
        out.push((r[a].parse()?, r[b].parse()?));
    }
    Ok(out)
}
