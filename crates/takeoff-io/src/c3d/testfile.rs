//! Small synthetic C3D files with known forces, written with c3dio, for the tests.

use c3dio::prelude::*;
use c3dio::{ForcePlatform, ForcePlatformCorners, ForcePlatformOrigin};

use super::plate::{cross, plate_axes, V3};

/// One synthetic plate.
#[derive(Clone)]
pub(crate) struct PlateSpec {
    /// 2 or 4 (or 1 for an unsupported plate).
    pub plate_type: u8,
    /// Corners in mm.
    pub corners: [V3; 4],
    /// ORIGIN as stored, mm.
    pub origin: V3,
    /// Ground-reaction force on the athlete in the lab, N, per sample.
    pub grf_lab: Vec<V3>,
    /// Centre of pressure in the lab, m, per sample (on the surface, z = surface height).
    pub cop_lab: Vec<V3>,
    /// Free moment about the vertical, N·m.
    pub tz: f64,
    /// +1: the channels hold R^T·GRF (as the Dorn files); −1: the force on the plate.
    pub sign: f64,
}

/// The Dorn et al. (2012) plate 1 geometry: 600 × 900 mm, R = diag(−1, 1, −1), centre
/// (300, −3157, 0) mm, ORIGIN (0, 0, 69) mm; shifted by `dy_mm` along Y.
pub(crate) fn dorn_corners(dy_mm: f64) -> [V3; 4] {
    [
        [0.0, -2707.0 + dy_mm, 0.0],
        [600.0, -2707.0 + dy_mm, 0.0],
        [600.0, -3607.0 + dy_mm, 0.0],
        [0.0, -3607.0 + dy_mm, 0.0],
    ]
}

/// A type-4 calibration: upper triangular with cross-talk, so that it is easy to invert.
pub(crate) fn cal_matrix() -> [[f64; 6]; 6] {
    let mut c = [[0.0; 6]; 6];
    let diag = [500.0, 510.0, 1000.0, 80.0, 75.0, 40.0];
    for (i, row) in c.iter_mut().enumerate() {
        row[i] = diag[i];
        for (j, v) in row.iter_mut().enumerate().skip(i + 1) {
            *v = 3.0 + (i * 6 + j) as f64 * 0.25;
        }
    }
    c
}

/// Solves C·x = b for upper-triangular C.
fn solve_upper(c: &[[f64; 6]; 6], b: [f64; 6]) -> [f64; 6] {
    let mut x = [0.0; 6];
    for i in (0..6).rev() {
        let s: f64 = (i + 1..6).map(|j| c[i][j] * x[j]).sum();
        x[i] = (b[i] - s) / c[i][i];
    }
    x
}

/// The six channel values of a plate at sample `i` (forces N, moments N·mm or, for type 4,
/// volts).
fn channels(p: &PlateSpec, i: usize) -> [f64; 6] {
    let axes = plate_axes(&p.corners).expect("test corners span a plane");
    let dot = |a: V3, b: V3| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let to_plate = |v: V3| [dot(axes[0], v), dot(axes[1], v), dot(axes[2], v)];
    let g = p.grf_lab[i];
    let f = to_plate([p.sign * g[0], p.sign * g[1], p.sign * g[2]]);
    // Surface centre relative to the transducer origin (plate axes, m), as the reader has it.
    let o = p.origin;
    let mut offset = [o[0] / 1000.0, o[1] / 1000.0, o[2] / 1000.0];
    if offset[2] > 0.0 {
        offset = [-offset[0], -offset[1], -offset[2]];
    }
    let centre: V3 = std::array::from_fn(|k| p.corners.iter().map(|c| c[k]).sum::<f64>() / 4000.0);
    let c = p.cop_lab[i];
    let rel = to_plate([c[0] - centre[0], c[1] - centre[1], c[2] - centre[2]]);
    let at = [offset[0] + rel[0], offset[1] + rel[1], offset[2]];
    let m = cross(at, f);
    let m = [m[0], m[1], m[2] + p.tz];
    let fm = [
        f[0],
        f[1],
        f[2],
        m[0] * 1000.0,
        m[1] * 1000.0,
        m[2] * 1000.0,
    ];
    if p.plate_type == 4 {
        // Type 4 moments are in N·(POINT:UNITS) = N·m here: undo the × 1000.
        let fm = [fm[0], fm[1], fm[2], m[0], m[1], m[2]];
        solve_upper(&cal_matrix(), fm)
    } else {
        fm
    }
}

/// Writes a C3D file. `scale` is ANALOG:SCALE for every channel; `body_mass` goes to
/// PROCESSING:BODYMASS.
pub(crate) fn write(
    path: &std::path::Path,
    rate: f64,
    plates: &[PlateSpec],
    scale: f32,
    body_mass: Option<f32>,
) {
    write_with(path, rate, plates, scale, body_mass, true);
}

/// As [`write`]; without `declare_plates` the channels are written but FORCE_PLATFORM is
/// empty.
pub(crate) fn write_with(
    path: &std::path::Path,
    rate: f64,
    plates: &[PlateSpec],
    scale: f32,
    body_mass: Option<f32>,
    declare_plates: bool,
) {
    write_frames(path, rate, plates, scale, body_mass, declare_plates, 4);
}

/// As [`write_with`], with `per_frame` analog samples per point frame (the
/// sample count must be a multiple of it; 1 takes any count).
pub(crate) fn write_frames(
    path: &std::path::Path,
    rate: f64,
    plates: &[PlateSpec],
    scale: f32,
    body_mass: Option<f32>,
    declare_plates: bool,
    per_frame: usize,
) {
    let mut c = C3d::new();
    for g in [
        "POINT",
        "ANALOG",
        "FORCE_PLATFORM",
        "EVENT",
        "EVENT_CONTEXT",
        "MANUFACTURER",
        "SEG",
        "TRIAL",
    ] {
        c.parameters.insert_group(g, String::new());
    }
    if let Some(m) = body_mass {
        c.parameters
            .insert("PROCESSING", "BODYMASS", Parameter::float(m));
    }
    let n = plates.first().map_or(0, |p| p.grf_lab.len());
    assert_eq!(n % per_frame, 0);
    let type4 = plates.iter().any(|p| p.plate_type == 4);
    c.points.frame_rate = (rate / per_frame as f64) as f32;
    c.points.first_frame = 1;
    c.points.last_frame = (n / per_frame) as u16;
    c.points.scale_factor = 1.0;
    c.points.units = if type4 {
        ['m', ' ', ' ', ' ']
    } else {
        ['m', 'm', ' ', ' ']
    };
    let nch = 6 * plates.len();
    c.analog.rate = rate as f32;
    c.analog.samples_per_channel_per_frame = per_frame as u16;
    c.analog.samples_per_frame = (per_frame * nch) as u16;
    c.analog.labels = (0..nch).map(|i| format!("CH{i}")).collect();
    c.analog.descriptions = vec![String::new(); nch];
    c.analog.units = plates
        .iter()
        .flat_map(|p| {
            if p.plate_type == 4 {
                vec!["V"; 6]
            } else {
                vec!["N", "N", "N", "Nmm", "Nmm", "Nmm"]
            }
        })
        .map(str::to_string)
        .collect();
    c.analog.scales = vec![scale; nch];
    c.analog.gen_scale = 1.0;
    c.analog.offset = AnalogOffset::Signed(vec![0; nch]);
    c.analog.bits = 16;
    for i in 0..n {
        let row: Vec<f64> = plates.iter().flat_map(|p| channels(p, i)).collect();
        c.analog.push_row(row);
    }
    for (k, p) in plates.iter().enumerate().filter(|_| declare_plates) {
        let mut fp = ForcePlatform {
            plate_type: match p.plate_type {
                1 => ForcePlatformType::Type1,
                4 => ForcePlatformType::Type4,
                _ => ForcePlatformType::Type2,
            },
            ..ForcePlatform::default()
        };
        let mut corners = ForcePlatformCorners::new();
        let unit = if type4 { 0.001 } else { 1.0 };
        for j in 0..4 {
            corners[j] = p.corners[j].map(|v| (v * unit) as f32);
        }
        fp.corners = corners;
        let mut origin = ForcePlatformOrigin::new();
        for j in 0..3 {
            origin[j] = (p.origin[j] * unit) as f32;
        }
        fp.origin = origin;
        let base = (6 * k + 1) as u8;
        fp.channels = [base, base + 1, base + 2, base + 3, base + 4, base + 5, 0, 0];
        if type4 {
            // c3dio writes matrix[i] as values 6i..6i+5; C3D stores element (row r,
            // column j) at 6j + r: so matrix[j][r] = C[r][j].
            let cal = cal_matrix();
            let mut m = [[0.0f32; 6]; 6];
            for (j, row) in m.iter_mut().enumerate() {
                for (r, v) in row.iter_mut().enumerate() {
                    *v = if p.plate_type == 4 {
                        cal[r][j] as f32
                    } else if r == j {
                        1.0
                    } else {
                        0.0
                    };
                }
            }
            fp.cal_matrix = Some(m);
        }
        c.forces.force_platforms.push(fp);
    }
    c.write(path.to_str().expect("test paths are UTF-8"))
        .expect("c3dio writes the test file");
}

/// A take-off-like contact at `rate`: `pre` s flight, `tc` s contact, `post` s flight.
/// Lab: travel along `travel`, Z up; COP moving 0.2 m along travel from `cop0` (m).
pub(crate) fn contact(
    rate: f64,
    pre: f64,
    tc: f64,
    post: f64,
    travel: V3,
    cop0: V3,
) -> (Vec<V3>, Vec<V3>) {
    let n = ((pre + tc + post) * rate / 4.0).round() as usize * 4;
    let right = cross(travel, [0.0, 0.0, 1.0]);
    let mut grf = Vec::with_capacity(n);
    let mut cop = Vec::with_capacity(n);
    for i in 0..n {
        let t = i as f64 / rate;
        let tau = ((t - pre) / tc).clamp(0.0, 1.0);
        let on = t >= pre && t <= pre + tc;
        let s = if on {
            (std::f64::consts::PI * tau).sin()
        } else {
            0.0
        };
        let vertical = 2400.0 * s;
        // Braking then propulsion along travel, a little mediolateral force.
        let along = if on {
            -450.0 * (2.0 * std::f64::consts::PI * tau).sin() - 100.0 * s
        } else {
            0.0
        };
        let side = 40.0 * s;
        grf.push([
            along * travel[0] + side * right[0],
            along * travel[1] + side * right[1],
            vertical,
        ]);
        let d = 0.2 * tau;
        cop.push([cop0[0] + d * travel[0], cop0[1] + d * travel[1], cop0[2]]);
    }
    (grf, cop)
}
