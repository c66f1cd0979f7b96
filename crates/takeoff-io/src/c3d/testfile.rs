//! Small synthetic C3D files with known forces, written byte by byte for the tests: every
//! processor format (Intel, DEC, SGI/MIPS), integer or floating point, plate types 1 to 4,
//! the parameter section at any block, analog-only files.

use super::plate::{cross, plate_axes, V3};
use super::raw::{Data, Header, Param, Processor, Raw};

/// One synthetic plate.
#[derive(Clone)]
pub(crate) struct PlateSpec {
    /// 1 to 4 (any other number is written as it is, for an unsupported plate).
    pub plate_type: u8,
    /// Corners in mm.
    pub corners: [V3; 4],
    /// ORIGIN as stored, mm (type 3: the sensor offsets a, b and az0).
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

/// The channel values of a plate at sample `i`: type 1 N, mm, N·mm; type 2 N and N·mm;
/// type 3 the eight Kistler forces, N; type 4 volts (N·m through the calibration).
pub(crate) fn channels(p: &PlateSpec, i: usize) -> Vec<f64> {
    let axes = plate_axes(&p.corners).expect("test corners span a plane");
    let dot = |a: V3, b: V3| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let to_plate = |v: V3| [dot(axes[0], v), dot(axes[1], v), dot(axes[2], v)];
    let g = p.grf_lab[i];
    let f = to_plate([p.sign * g[0], p.sign * g[1], p.sign * g[2]]);
    // Surface centre relative to the transducer origin (plate axes, m), as the reader has it.
    let o = p.origin;
    let mut offset = [o[0] / 1000.0, o[1] / 1000.0, o[2] / 1000.0];
    if p.plate_type == 3 {
        offset = [0.0, 0.0, -offset[2].abs()];
    } else if offset[2] > 0.0 {
        offset = [-offset[0], -offset[1], -offset[2]];
    }
    let centre: V3 = std::array::from_fn(|k| p.corners.iter().map(|c| c[k]).sum::<f64>() / 4000.0);
    let c = p.cop_lab[i];
    let rel = to_plate([c[0] - centre[0], c[1] - centre[1], c[2] - centre[2]]);
    let at = [offset[0] + rel[0], offset[1] + rel[1], offset[2]];
    let m = cross(at, f);
    let m = [m[0], m[1], m[2] + p.tz];
    match p.plate_type {
        1 => vec![
            f[0],
            f[1],
            f[2],
            rel[0] * 1000.0,
            rel[1] * 1000.0,
            p.tz * 1000.0,
        ],
        3 => {
            // One of the eight-channel loads with this force and moment (see
            // `plate::kistler`): fy14 = fy23, and fz1 − fz2 + fz3 − fz4 = 0.
            let (a, b) = (o[0].abs() / 1000.0, o[1].abs() / 1000.0);
            let (x, y) = (m[0] / b, m[1] / a);
            vec![
                f[0] / 2.0 - m[2] / (2.0 * b),
                f[0] / 2.0 + m[2] / (2.0 * b),
                f[1] / 2.0,
                f[1] / 2.0,
                (f[2] + x - y) / 4.0,
                (f[2] + x + y) / 4.0,
                (f[2] - x + y) / 4.0,
                (f[2] - x - y) / 4.0,
            ]
        }
        // Type 4 moments are in N·(POINT:UNITS) = N·m here.
        4 => solve_upper(&cal_matrix(), [f[0], f[1], f[2], m[0], m[1], m[2]]).to_vec(),
        _ => vec![
            f[0],
            f[1],
            f[2],
            m[0] * 1000.0,
            m[1] * 1000.0,
            m[2] * 1000.0,
        ],
    }
}

/// How a synthetic file is laid out.
#[derive(Clone, Debug)]
pub(crate) struct FileLayout {
    pub processor: Processor,
    /// Floating point (else 16-bit integers).
    pub float: bool,
    /// Block of the parameter section (2 in most files; more puts empty blocks before it).
    pub param_block: u8,
    /// A frame rate of 0 in the header and in POINT:RATE: an analog-only file.
    pub no_frame_rate: bool,
    /// Write the counts (`USED`, `CHANNEL`, `TYPE`) as bytes, not 16-bit integers.
    pub counts_as_bytes: bool,
    /// ANALOG:SCALE of force (and type-3, type-4) channels; integer files need one that
    /// keeps the values in range.
    pub force_scale: f64,
    /// ANALOG:SCALE of moment and COP channels.
    pub other_scale: f64,
    /// Integer samples unsigned (`ANALOG:FORMAT` `UNSIGNED`, `OFFSET` 32768).
    pub unsigned: bool,
    /// Rows of `FORCE_PLATFORM:CHANNEL` (8, the widest type's, in most files;
    /// fewer writes the plates' channels numbered 1 to rows × plates in order,
    /// as some exporters do).
    pub channel_rows: usize,
    /// `FORCE_PLATFORM:CORNERS` and `ORIGIN` as 16-bit integers (the mm values rounded),
    /// not floats, as some exporters store them (legal in C3D: any numeric type). Only for
    /// files in mm (no type-4 plate, whose file is in m).
    pub geometry_as_int: bool,
    /// Parameters written after all the others, `(group, name, dims, data)`, so that each
    /// is the one [`Raw::get`] finds (the last of its name): a parameter the writer does
    /// not write (a new group is declared for it), or another value for one it writes.
    pub extra: Vec<(&'static str, &'static str, Vec<u8>, Data)>,
}

impl Default for FileLayout {
    fn default() -> Self {
        FileLayout {
            processor: Processor::Intel,
            float: true,
            param_block: 2,
            no_frame_rate: false,
            counts_as_bytes: false,
            force_scale: 1.0,
            other_scale: 1.0,
            unsigned: false,
            channel_rows: 8,
            geometry_as_int: false,
            extra: Vec::new(),
        }
    }
}

impl FileLayout {
    fn u16(&self, v: u16) -> [u8; 2] {
        match self.processor {
            Processor::Mips => v.to_be_bytes(),
            _ => v.to_le_bytes(),
        }
    }

    fn f32(&self, v: f32) -> [u8; 4] {
        match self.processor {
            Processor::Intel => v.to_le_bytes(),
            Processor::Mips => v.to_be_bytes(),
            Processor::Dec => {
                let l = (v * 4.0).to_le_bytes();
                [l[2], l[3], l[0], l[1]]
            }
        }
    }

    /// The value a channel holds after storage: f32, or the nearest multiple of `scale`.
    pub(crate) fn stored(&self, v: f64, scale: f64) -> f64 {
        if self.float {
            f64::from((v / scale) as f32) * scale
        } else {
            (v / scale).round().clamp(-32768.0, 32767.0) * scale
        }
    }
}

/// A parameter value to write.
enum Value {
    Int(Vec<i16>),
    Byte(Vec<u8>),
    Float(Vec<f32>),
    /// Strings padded to a common width.
    Text(Vec<String>),
}

struct Params {
    layout: FileLayout,
    bytes: Vec<u8>,
}

impl Params {
    fn group(&mut self, id: i8, name: &str) {
        self.bytes.push(name.len() as u8);
        self.bytes.push((-id) as u8);
        self.bytes.extend(name.as_bytes());
        self.bytes.extend(self.layout.u16(3));
        self.bytes.push(0);
    }

    fn param(&mut self, id: i8, name: &str, dims: &[u8], value: Value) {
        let (ty, data): (i8, Vec<u8>) = match value {
            Value::Int(v) => (
                2,
                v.iter().flat_map(|&x| self.layout.u16(x as u16)).collect(),
            ),
            Value::Byte(v) => (1, v),
            Value::Float(v) => (4, v.iter().flat_map(|&x| self.layout.f32(x)).collect()),
            Value::Text(v) => {
                let w = usize::from(dims[0]);
                (
                    -1,
                    v.iter()
                        .flat_map(|s| format!("{s:w$}").into_bytes().into_iter().take(w))
                        .collect(),
                )
            }
        };
        self.bytes.push(name.len() as u8);
        self.bytes.push(id as u8);
        self.bytes.extend(name.as_bytes());
        let off = 2 + 1 + 1 + dims.len() + data.len() + 1;
        self.bytes.extend(self.layout.u16(off as u16));
        self.bytes.push(ty as u8);
        self.bytes.push(dims.len() as u8);
        self.bytes.extend(dims);
        self.bytes.extend(data);
        self.bytes.push(0);
    }

    /// A parameter of any stored type, its data as [`Data`] holds it.
    fn data(&mut self, id: i8, name: &str, dims: &[u8], data: &Data) {
        let (ty, bytes): (i8, Vec<u8>) = match data {
            Data::Char(v) => (-1, v.clone()),
            Data::Byte(v) => (1, v.clone()),
            Data::Int(v) => (
                2,
                v.iter().flat_map(|&x| self.layout.u16(x as u16)).collect(),
            ),
            Data::Float(v) => (4, v.iter().flat_map(|&x| self.layout.f32(x)).collect()),
        };
        self.bytes.push(name.len() as u8);
        self.bytes.push(id as u8);
        self.bytes.extend(name.as_bytes());
        let off = 2 + 1 + 1 + dims.len() + bytes.len() + 1;
        self.bytes.extend(self.layout.u16(off as u16));
        self.bytes.push(ty as u8);
        self.bytes.push(dims.len() as u8);
        self.bytes.extend(dims);
        self.bytes.extend(bytes);
        self.bytes.push(0);
    }

    fn count(&mut self, id: i8, name: &str, dims: &[u8], v: Vec<u16>) {
        if self.layout.counts_as_bytes {
            self.param(
                id,
                name,
                dims,
                Value::Byte(v.iter().map(|&x| x as u8).collect()),
            );
        } else {
            self.param(
                id,
                name,
                dims,
                Value::Int(v.iter().map(|&x| x as i16).collect()),
            );
        }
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
    let layout = FileLayout {
        force_scale: f64::from(scale),
        other_scale: f64::from(scale),
        ..FileLayout::default()
    };
    let bytes = file_bytes(&layout, rate, plates, body_mass, declare_plates, per_frame);
    std::fs::write(path, bytes).expect("the test file is written");
}

/// The ANALOG:SCALE of channel `j` of a plate of `plate_type`.
pub(crate) fn channel_scale(layout: &FileLayout, plate_type: u8, j: usize) -> f64 {
    if matches!(plate_type, 3 | 4) || j < 3 {
        layout.force_scale
    } else {
        layout.other_scale
    }
}

/// The bytes of a C3D file (see [`write_frames`]) laid out as `layout` says.
pub(crate) fn file_bytes(
    layout: &FileLayout,
    rate: f64,
    plates: &[PlateSpec],
    body_mass: Option<f32>,
    declare_plates: bool,
    per_frame: usize,
) -> Vec<u8> {
    let n = plates.first().map_or(0, |p| p.grf_lab.len());
    assert_eq!(n % per_frame, 0);
    let frames = n / per_frame;
    let widths: Vec<usize> = plates
        .iter()
        .map(|p| if p.plate_type == 3 { 8 } else { 6 })
        .collect();
    let nch: usize = widths.iter().sum();
    let type4 = plates.iter().any(|p| p.plate_type == 4);
    // Lengths in m when a type-4 plate's moments are in N·m, else mm.
    let unit = if type4 { 0.001 } else { 1.0 };
    let frame_rate = if layout.no_frame_rate {
        0.0
    } else {
        (rate / per_frame as f64) as f32
    };

    let mut p = Params {
        layout: layout.clone(),
        bytes: Vec::new(),
    };
    p.group(1, "POINT");
    p.group(2, "ANALOG");
    p.group(3, "FORCE_PLATFORM");
    p.group(4, "PROCESSING");
    p.count(1, "USED", &[], vec![0]);
    p.param(1, "SCALE", &[], Value::Float(vec![-1.0]));
    p.param(1, "RATE", &[], Value::Float(vec![frame_rate]));
    p.count(1, "FRAMES", &[], vec![frames as u16]);
    let units = if type4 { "m" } else { "mm" };
    p.param(1, "UNITS", &[2], Value::Text(vec![units.to_string()]));
    p.count(2, "USED", &[], vec![nch as u16]);
    p.param(2, "RATE", &[], Value::Float(vec![rate as f32]));
    p.param(2, "GEN_SCALE", &[], Value::Float(vec![1.0]));
    let mut scales = Vec::new();
    let mut ch_units = Vec::new();
    for pl in plates {
        for j in 0..if pl.plate_type == 3 { 8 } else { 6 } {
            scales.push(channel_scale(layout, pl.plate_type, j) as f32);
            ch_units.push(match (pl.plate_type, j) {
                (4, _) => "V",
                (3, _) | (_, 0..=2) => "N",
                (1, 3 | 4) => "mm",
                _ => "Nmm",
            });
        }
    }
    p.param(2, "SCALE", &[nch as u8], Value::Float(scales.clone()));
    let offset = if layout.unsigned && !layout.float {
        32768u16 as i16
    } else {
        0
    };
    p.param(2, "OFFSET", &[nch as u8], Value::Int(vec![offset; nch]));
    p.param(
        2,
        "UNITS",
        &[4, nch as u8],
        Value::Text(ch_units.iter().map(|s| s.to_string()).collect()),
    );
    p.param(
        2,
        "LABELS",
        &[4, nch as u8],
        Value::Text((0..nch).map(|i| format!("CH{i}")).collect()),
    );
    let format = if layout.unsigned {
        "UNSIGNED"
    } else {
        "SIGNED"
    };
    p.param(2, "FORMAT", &[8], Value::Text(vec![format.to_string()]));
    p.count(2, "BITS", &[], vec![16]);
    let np = if declare_plates { plates.len() } else { 0 };
    p.count(3, "USED", &[], vec![np as u16]);
    if np > 0 {
        p.count(
            3,
            "TYPE",
            &[np as u8],
            plates.iter().map(|pl| u16::from(pl.plate_type)).collect(),
        );
        let corners: Vec<f32> = plates
            .iter()
            .flat_map(|pl| pl.corners.iter().flatten().map(|v| (v * unit) as f32))
            .collect();
        let origin: Vec<f32> = plates
            .iter()
            .flat_map(|pl| pl.origin.iter().map(|v| (v * unit) as f32))
            .collect();
        let geometry = |v: Vec<f32>| {
            if layout.geometry_as_int {
                Value::Int(v.iter().map(|x| x.round() as i16).collect())
            } else {
                Value::Float(v)
            }
        };
        p.param(3, "CORNERS", &[3, 4, np as u8], geometry(corners));
        p.param(3, "ORIGIN", &[3, np as u8], geometry(origin));
        let mut channel = Vec::new();
        let rows = layout.channel_rows;
        if rows < 8 {
            channel = (1..=(rows * np) as u16).collect();
        } else {
            let mut next = 1u16;
            for w in &widths {
                for r in 0..8 {
                    channel.push(if r < *w { next + r as u16 } else { 0 });
                }
                next += *w as u16;
            }
        }
        p.count(3, "CHANNEL", &[rows as u8, np as u8], channel);
        p.count(3, "ZERO", &[2], vec![0, 0]);
        if type4 {
            // Element (row r, column j) of plate k at 36k + 6j + r.
            let cal = cal_matrix();
            let mut m = Vec::new();
            for pl in plates {
                for j in 0..6 {
                    for (r, row) in cal.iter().enumerate() {
                        m.push(if pl.plate_type == 4 {
                            row[j] as f32
                        } else if r == j {
                            1.0
                        } else {
                            0.0
                        });
                    }
                }
            }
            p.param(3, "CAL_MATRIX", &[6, 6, np as u8], Value::Float(m));
        }
    }
    if let Some(m) = body_mass {
        p.param(4, "BODYMASS", &[], Value::Float(vec![m]));
    }
    let mut groups: Vec<&str> = vec!["POINT", "ANALOG", "FORCE_PLATFORM", "PROCESSING"];
    for (group, name, dims, data) in &layout.extra {
        let id = match groups.iter().position(|g| g == group) {
            Some(i) => i + 1,
            None => {
                groups.push(group);
                p.group(groups.len() as i8, group);
                groups.len()
            }
        };
        p.data(id as i8, name, dims, data);
    }
    let mut params = vec![0u8, 0, 0, 83 + processor_code(layout.processor)];
    params.extend(p.bytes);
    params.extend([0, 0]);
    let blocks = params.len().div_ceil(512);
    params[2] = blocks as u8;
    params.resize(blocks * 512, 0);

    let param_block = usize::from(layout.param_block);
    let data_block = param_block + blocks;
    let mut out = vec![0u8; 512];
    out[0] = layout.param_block;
    out[1] = 0x50;
    let words: [(usize, u16); 7] = [
        (2, 0),
        (4, (nch * per_frame) as u16),
        (6, 1),
        (8, frames as u16),
        (10, 0),
        (16, data_block as u16),
        (18, per_frame as u16),
    ];
    for (at, v) in words {
        out[at..at + 2].copy_from_slice(&layout.u16(v));
    }
    let point_scale = if layout.float { -1.0 } else { 1.0 };
    out[12..16].copy_from_slice(&layout.f32(point_scale));
    out[20..24].copy_from_slice(&layout.f32(frame_rate));
    out.resize(512 * (param_block - 1), 0);
    out.extend(params);
    for i in 0..n {
        for pl in plates {
            for (j, v) in channels(pl, i).into_iter().enumerate() {
                let s = channel_scale(layout, pl.plate_type, j);
                if layout.float {
                    out.extend(layout.f32((v / s) as f32));
                } else if layout.unsigned {
                    let q = ((v / s).round() + 32768.0).clamp(0.0, 65535.0) as u16;
                    out.extend(layout.u16(q));
                } else {
                    let q = (v / s).round().clamp(-32768.0, 32767.0) as i16;
                    out.extend(layout.u16(q as u16));
                }
            }
        }
    }
    let len = out.len().div_ceil(512) * 512;
    out.resize(len, 0);
    out
}

fn processor_code(p: Processor) -> u8 {
    match p {
        Processor::Intel => 1,
        Processor::Dec => 2,
        Processor::Mips => 3,
    }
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

/// A parameter `group:name` with `dims` and `data`, for a [`Raw`] built in memory (no
/// bytes behind it: `data_offset` 0).
pub(crate) fn param(group: &str, name: &str, dims: &[u8], data: Data) -> Param {
    Param {
        group: group.to_string(),
        name: name.to_string(),
        dims: dims.to_vec(),
        data,
        data_offset: 0,
    }
}

/// A header of `n_points` markers and `analog_per_frame` analog samples per frame,
/// frames 1 to `last_frame` at `frame_rate`, floating point (scale −1), the data section
/// in block 1 (so that `read_frames` reads the bytes it is given from their start).
pub(crate) fn header(
    n_points: u16,
    analog_per_frame: u16,
    last_frame: u16,
    frame_rate: f32,
) -> Header {
    Header {
        n_points,
        analog_per_frame,
        first_frame: 1,
        last_frame,
        scale: -1.0,
        data_block: 1,
        frame_rate,
    }
}

/// Header and parameters of a C3D file built in memory (Intel, no notes).
pub(crate) fn raw_of(header: Header, params: Vec<Param>) -> Raw {
    Raw {
        header,
        params,
        processor: Processor::Intel,
        notes: Vec::new(),
    }
}

/// A Dorn-like plate (R = diag(−1, 1, −1), travel +Y) with a take-off at
/// `rate` ([`contact`]: 50 ms flight, 150 ms contact, 50 ms flight) and an
/// idle plate beside it, both of `plate_type` with `sign`. A type-3 plate's
/// ORIGIN holds its sensors' offsets a, b, az0 (210, 260, −45 mm).
pub(crate) fn two_plates(rate: f64, sign: f64, plate_type: u8) -> Vec<PlateSpec> {
    let origin = |o: V3| {
        if plate_type == 3 {
            [210.0, 260.0, -45.0]
        } else {
            o
        }
    };
    let centre = [0.3, -3.157, 0.0];
    let (grf, cop) = contact(
        rate,
        0.05,
        0.15,
        0.05,
        [0.0, 1.0, 0.0],
        [centre[0] + 0.03, centre[1] - 0.1, 0.0],
    );
    let idle = PlateSpec {
        plate_type,
        corners: dorn_corners(902.0),
        origin: origin([0.0, 0.0, 69.0]),
        grf_lab: vec![[0.0; 3]; grf.len()],
        cop_lab: vec![[0.3, -2.255, 0.0]; grf.len()],
        tz: 0.0,
        sign,
    };
    let active = PlateSpec {
        plate_type,
        corners: dorn_corners(0.0),
        origin: origin([4.0, -6.0, 69.0]),
        grf_lab: grf,
        cop_lab: cop,
        tz: 1.5,
        sign,
    };
    vec![idle, active]
}

/// FORCE_PLATFORM for two type-2 plates with 12 analog channels: USED 2, TYPE, CORNERS
/// (the Dorn plates, mm), ORIGIN (1, 2, 3) and (4, 5, 6) mm and CHANNEL 1–6, 7–12 (6 × 2),
/// each replaced by the parameter of its group and name in `replace`, and left out if
/// its name is in `omit`.
pub(crate) fn plates_raw(replace: Vec<Param>, omit: &[&str]) -> Raw {
    let corners: Vec<f32> = [dorn_corners(902.0), dorn_corners(0.0)]
        .iter()
        .flatten()
        .flatten()
        .map(|&v| v as f32)
        .collect();
    let mut params = vec![
        param("ANALOG", "USED", &[], Data::Int(vec![12])),
        param("FORCE_PLATFORM", "USED", &[], Data::Int(vec![2])),
        param("FORCE_PLATFORM", "TYPE", &[2], Data::Int(vec![2, 2])),
        param(
            "FORCE_PLATFORM",
            "CORNERS",
            &[3, 4, 2],
            Data::Float(corners),
        ),
        param(
            "FORCE_PLATFORM",
            "ORIGIN",
            &[3, 2],
            Data::Float(vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]),
        ),
        param(
            "FORCE_PLATFORM",
            "CHANNEL",
            &[6, 2],
            Data::Int((1..=12).collect()),
        ),
    ];
    params.retain(|p| !omit.contains(&p.name.as_str()));
    for r in replace {
        params.retain(|p| (&p.group, &p.name) != (&r.group, &r.name));
        params.push(r);
    }
    raw_of(header(0, 12, 10, 250.0), params)
}
