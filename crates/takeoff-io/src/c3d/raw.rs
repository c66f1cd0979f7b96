//! The C3D reader: header, parameter section and data section, every read bounds-checked.
//!
//! **Why a reader of its own.** Until issue 17 takeoff parsed C3D files with c3dio 0.8. Run
//! over the 92 files of the c3d.org test suite (`scripts/c3d-suite.py`), c3dio refused files
//! that every other reader opens: parameters that do not start in block 2 (sample_08,
//! sample_23), a header scale factor that differs from `POINT:SCALE` (sample_06), a missing
//! `POINT:UNITS` or `ANALOG:RATE` (sample_16, sample_28), `FORCE_PLATFORM:CHANNEL` or `USED`
//! stored with another legal type than it expected (sample_11), a last data block a few
//! hundred bytes short (sample_13); it also lost `FORCE_PLATFORM:CAL_MATRIX`, panicked on
//! unchecked header fields, and its errors printed its internal data. Each would have needed
//! a change upstream, and the format is small: so takeoff reads it here, as the C3D User
//! Guide (c3d.org, "The C3D file format") describes it, tolerant where the suite's files
//! deviate and checked everywhere, so that no byte of a file can make it panic.
//!
//! Layout: 512-byte blocks. Block 1 is the header: byte 0 the first parameter block, byte 1
//! the key 0x50; then 16-bit words: 2 markers, 3 analog samples per frame (all channels),
//! 4 first frame, 5 last frame, 6 interpolation gap, 7–8 the scale (float; negative: the
//! data are floating point), 9 the first data block, 10 analog samples per channel per
//! frame, 11–12 the frame rate (float). The parameter section starts with 4 bytes
//! `[reserved, reserved, blocks, processor]` (processor 84 Intel, 85 DEC, 86 SGI/MIPS) and
//! then records: `name length (i8, < 0 = locked)`, `id (i8, < 0 = group, > 0 = parameter of
//! that group)`, the name, a 16-bit offset to the next record counted from the offset's own
//! position (0: the last record), and for a parameter: data type (−1 char, 1 byte, 2 int16,
//! 4 float), number of dimensions, the dimensions, the data (first dimension fastest), a
//! description length and the description. The data section holds, per frame, each
//! marker's x, y, z and a residual word, then the analog samples, channel fastest.
//!
//! Processor formats: Intel little-endian IEEE; SGI/MIPS big-endian IEEE; DEC
//! little-endian 16-bit integers and VAX F-floats (the two 16-bit halves of the IEEE word
//! swapped and the exponent biased by 2 more, i.e. IEEE value × 4).

use std::path::Path;

use crate::error::IoError;

/// Byte order and float format of a C3D file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Processor {
    Intel,
    Dec,
    Mips,
}

impl Processor {
    pub(crate) fn u16(self, b: [u8; 2]) -> u16 {
        match self {
            Processor::Intel | Processor::Dec => u16::from_le_bytes(b),
            Processor::Mips => u16::from_be_bytes(b),
        }
    }

    pub(crate) fn i16(self, b: [u8; 2]) -> i16 {
        self.u16(b) as i16
    }

    pub(crate) fn f32(self, b: [u8; 4]) -> f32 {
        match self {
            Processor::Intel => f32::from_le_bytes(b),
            Processor::Mips => f32::from_be_bytes(b),
            // DEC F-float: the two 16-bit words swapped relative to IEEE, and an exponent
            // bias larger by 2 (a factor of 4).
            Processor::Dec => f32::from_bits(u32::from_le_bytes([b[2], b[3], b[0], b[1]])) / 4.0,
        }
    }

    /// The processor's name as the C3D documentation gives it.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Processor::Intel => "Intel",
            Processor::Dec => "DEC",
            Processor::Mips => "SGI/MIPS",
        }
    }
}

/// A parameter's data.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Data {
    Char(Vec<u8>),
    Byte(Vec<u8>),
    Int(Vec<i16>),
    Float(Vec<f32>),
}

/// One parameter.
#[derive(Debug, Clone)]
pub(crate) struct Param {
    pub group: String,
    pub name: String,
    /// Dimensions as stored.
    pub dims: Vec<u8>,
    pub data: Data,
    /// Absolute byte offset of the data in the file.
    pub data_offset: usize,
}

impl Param {
    /// The values as f64, whatever the stored type (16-bit integers signed).
    pub fn numbers(&self) -> Option<Vec<f64>> {
        match &self.data {
            Data::Int(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Data::Float(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Data::Byte(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Data::Char(_) => None,
        }
    }

    /// The values as f64, 16-bit integers read unsigned (counts, channel numbers, the
    /// offsets of unsigned analog data), bytes unsigned.
    pub fn counts(&self) -> Option<Vec<f64>> {
        match &self.data {
            Data::Int(v) => Some(v.iter().map(|&x| f64::from(x as u16)).collect()),
            _ => self.numbers(),
        }
    }

    /// The first value as f64.
    pub fn number(&self) -> Option<f64> {
        self.numbers()?.first().copied()
    }

    /// The first value as a count (see [`Param::counts`]).
    pub fn count(&self) -> Option<f64> {
        self.counts()?.first().copied()
    }

    /// The text of a character parameter, trimmed (the first string of an array).
    pub fn text(&self) -> Option<String> {
        self.strings()?.into_iter().next()
    }

    /// The strings of a character parameter, trimmed: `dims[0]` characters each.
    pub fn strings(&self) -> Option<Vec<String>> {
        let Data::Char(v) = &self.data else {
            return None;
        };
        let width = self.dims.first().map_or(v.len(), |&d| usize::from(d));
        if width == 0 || v.is_empty() {
            return Some(Vec::new());
        }
        Some(
            v.chunks(width)
                .map(|c| {
                    String::from_utf8_lossy(c)
                        .trim_matches(|ch: char| ch.is_whitespace() || ch == '\0')
                        .to_string()
                })
                .collect(),
        )
    }
}

/// The C3D header.
#[derive(Debug, Clone)]
pub(crate) struct Header {
    pub n_points: u16,
    pub analog_per_frame: u16,
    pub first_frame: u16,
    pub last_frame: u16,
    pub scale: f32,
    pub data_block: u16,
    pub frame_rate: f32,
}

/// Header and parameters of a C3D file.
#[derive(Debug, Clone)]
pub(crate) struct Raw {
    pub header: Header,
    pub params: Vec<Param>,
    pub processor: Processor,
    /// What the reader had to assume, for the user (a processor guessed, a parameter
    /// section that ends without its terminator).
    pub notes: Vec<String>,
}

/// The data section as read.
#[derive(Debug, Clone)]
pub(crate) struct Frames {
    /// Analog channels (as `ANALOG:USED`), scaled: `(value − OFFSET) · SCALE · GEN_SCALE`.
    pub analog: Vec<Vec<f64>>,
    /// Analog samples per second.
    pub analog_rate_hz: f64,
    /// Analog samples per channel per frame.
    pub per_frame: usize,
    /// Frames present in the file.
    pub frames_read: usize,
    /// Frames the header and parameters announce.
    pub frames_expected: usize,
    /// Per marker: last − first valid position, in `POINT:UNITS` (None: never valid).
    pub marker_moves: Vec<Option<[f64; 3]>>,
    /// What the data section made the reader assume (scales missing for some channels).
    pub notes: Vec<String>,
}

impl Raw {
    /// The last parameter `group:name` (case-insensitive).
    pub fn get(&self, group: &str, name: &str) -> Option<&Param> {
        self.params
            .iter()
            .rev()
            .find(|p| p.group.eq_ignore_ascii_case(group) && p.name.eq_ignore_ascii_case(name))
    }

    /// True when the data are stored as floats (negative scale).
    pub fn is_float(&self) -> bool {
        self.header.scale < 0.0
    }

    /// Bytes per data word.
    pub fn word(&self) -> usize {
        if self.is_float() {
            4
        } else {
            2
        }
    }

    /// Analog channels: `ANALOG:USED`, else the header's samples per frame over its
    /// samples per channel.
    pub fn analog_channels(&self) -> usize {
        match self.get("ANALOG", "USED").and_then(Param::count) {
            Some(n) if n >= 0.0 => n as usize,
            _ => 0,
        }
    }

    /// Bytes per frame of the data section.
    pub fn bytes_per_frame(&self) -> usize {
        usize::from(self.header.n_points) * 4 * self.word()
            + usize::from(self.header.analog_per_frame) * self.word()
    }

    /// The first block of the data section: the header's word 9, else `POINT:DATA_START`.
    pub fn data_block(&self) -> usize {
        let h = usize::from(self.header.data_block);
        if h > 0 {
            return h;
        }
        self.get("POINT", "DATA_START")
            .and_then(Param::count)
            .map_or(0, |d| d as usize)
    }

    /// Frames the file announces: the header's count, or the parameters' when they say
    /// more (`POINT:FRAMES` as an unsigned integer or a float, `POINT:LONG_FRAMES`,
    /// `TRIAL:ACTUAL_START_FIELD`/`END_FIELD`), as files with more than 65535 frames store
    /// it.
    pub fn frames(&self) -> usize {
        let h = &self.header;
        let mut frames =
            (usize::from(h.last_frame) + 1).saturating_sub(usize::from(h.first_frame).max(1));
        let as_count = |p: &Param| -> Option<usize> {
            match &p.data {
                Data::Float(v) => v
                    .first()
                    .filter(|x| x.is_finite() && **x >= 0.0)
                    .map(|&x| x as usize),
                _ => p.count().map(|x| x as usize),
            }
        };
        if let Some(n) = self.get("POINT", "FRAMES").and_then(as_count) {
            frames = frames.max(n);
        }
        if let Some(n) = self.get("POINT", "LONG_FRAMES").and_then(as_count) {
            frames = frames.max(n);
        }
        let field = |name: &str| -> Option<usize> {
            let v = self.get("TRIAL", name)?.counts()?;
            match v[..] {
                [lo, hi] => Some(lo as usize + hi as usize * 65536),
                [lo] => Some(lo as usize),
                _ => None,
            }
        };
        if let (Some(start), Some(end)) = (field("ACTUAL_START_FIELD"), field("ACTUAL_END_FIELD")) {
            if end >= start {
                frames = frames.max(end - start + 1);
            }
        }
        frames
    }

    /// The frame rate: the header's, else `POINT:RATE`.
    pub fn frame_rate(&self) -> f64 {
        let h = f64::from(self.header.frame_rate);
        if h > 0.0 && h.is_finite() {
            return h;
        }
        self.get("POINT", "RATE")
            .and_then(Param::number)
            .filter(|r| *r > 0.0 && r.is_finite())
            .unwrap_or(0.0)
    }
}

fn invalid(path: &Path, problem: impl Into<String>) -> IoError {
    IoError::C3dInvalid {
        path: path.to_path_buf(),
        problem: problem.into(),
        fix: "check that it is a C3D file and export it again from the motion-capture software"
            .to_string(),
    }
}

fn truncated(path: &Path, what: &str, expected: usize, found: usize) -> IoError {
    IoError::C3dTruncated {
        path: path.to_path_buf(),
        what: what.to_string(),
        expected_bytes: expected as u64,
        found_bytes: found as u64,
    }
}

/// The processor of a parameter section whose processor byte is none of 84, 85, 86 (some
/// writers leave it 0): the format in which the header's frame rate and scale read as
/// plausible numbers, Intel first.
fn guess_processor(bytes: &[u8]) -> Option<Processor> {
    [Processor::Intel, Processor::Dec, Processor::Mips]
        .into_iter()
        .find(|p| {
            let f = |at: usize| p.f32([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
            let (scale, rate) = (f(12), f(20));
            let points = p.u16([bytes[2], bytes[3]]);
            scale.is_finite()
                && scale != 0.0
                && scale.abs() < 1e6
                && scale.abs() > 1e-9
                && (0.0..1e6).contains(&rate)
                && points < 20000
        })
}

/// Reads and checks the header and the parameters.
pub(crate) fn parse(path: &Path, bytes: &[u8]) -> Result<Raw, IoError> {
    if bytes.len() < 512 {
        return Err(truncated(path, "the header block", 512, bytes.len()));
    }
    if bytes[1] != 0x50 {
        return Err(invalid(
            path,
            format!(
                "byte 2 of the header is {} instead of 80, the C3D key",
                bytes[1]
            ),
        ));
    }
    let param_block = usize::from(bytes[0]);
    if param_block < 2 {
        return Err(invalid(
            path,
            format!("the header places the parameters in block {param_block}, before block 2"),
        ));
    }
    let pstart = 512 * (param_block - 1);
    if bytes.len() < pstart + 512 {
        return Err(truncated(
            path,
            "the parameter section",
            pstart + 512,
            bytes.len(),
        ));
    }
    let mut notes = Vec::new();
    let processor = match bytes[pstart + 3] {
        0x54 => Processor::Intel,
        0x55 => Processor::Dec,
        0x56 => Processor::Mips,
        other => match guess_processor(bytes) {
            Some(p) => {
                notes.push(format!(
                    "the parameter section names no processor (byte {other}); read as {}, the format in which its header makes sense",
                    p.name()
                ));
                p
            }
            None => {
                return Err(invalid(
                    path,
                    format!(
                        "unknown processor type {other} (84 Intel, 85 DEC or 86 SGI/MIPS expected)"
                    ),
                ))
            }
        },
    };
    let w = |i: usize| processor.u16([bytes[i], bytes[i + 1]]);
    let f = |i: usize| processor.f32([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    let header = Header {
        n_points: w(2),
        analog_per_frame: w(4),
        first_frame: w(6),
        last_frame: w(8),
        scale: f(12),
        data_block: w(16),
        frame_rate: f(20),
    };
    // The section is as long as byte 2 of its first block says; files that say 0 or too
    // little are read up to the data section or the end of the file.
    let blocks = usize::from(bytes[pstart + 2]).max(1);
    let data_block = usize::from(header.data_block);
    let mut pend = pstart + 512 * blocks;
    if data_block > param_block {
        pend = pend.max(512 * (data_block - 1));
    }
    let pend = pend.min(bytes.len());
    let params = walk(&bytes[pstart..pend], pstart, processor, &mut notes)?;
    let raw = Raw {
        header,
        params,
        processor,
        notes,
    };
    if raw.data_block() <= param_block && raw.bytes_per_frame() > 0 {
        return Err(invalid(
            path,
            format!(
                "the data section starts in block {}, before the parameters end",
                raw.data_block()
            ),
        ));
    }
    Ok(raw)
}

/// Walks the parameter records. A record that runs past the section, or an offset that
/// points backwards, ends the walk (sample_18 of the c3d.org suite ends its section with an
/// empty group and a bad offset); the parameters read until then are kept, with a note.
fn walk(
    block: &[u8],
    base: usize,
    p: Processor,
    notes: &mut Vec<String>,
) -> Result<Vec<Param>, IoError> {
    let mut groups: Vec<(i8, String)> = Vec::new();
    let mut pending: Vec<(i8, Param)> = Vec::new();
    let mut index = 4;
    let mut ended_badly = None;
    while index + 1 < block.len() {
        let name_len = usize::from((block[index] as i8).unsigned_abs());
        let id = block[index + 1] as i8;
        if name_len == 0 || id == 0 {
            break;
        }
        let next = match record(block, index, name_len, id, p) {
            Some((next, Record::Group(name))) => {
                groups.push((id.wrapping_abs(), name));
                next
            }
            Some((next, Record::Param(mut param))) => {
                param.data_offset += base;
                pending.push((id, param));
                next
            }
            None => {
                ended_badly = Some(index);
                break;
            }
        };
        // The next record must lie further on; one pointing back (or at
        // itself) is a damaged section, read up to here.
        match next {
            Some(n) if n > index => index = n,
            Some(_) => {
                ended_badly = Some(index);
                break;
            }
            None => break,
        }
    }
    if let Some(at) = ended_badly {
        notes.push(format!(
            "the parameter section is damaged at byte {}: the parameters before it were read",
            base + at
        ));
    }
    Ok(pending
        .into_iter()
        .map(|(id, mut param)| {
            param.group = groups
                .iter()
                .rev()
                .find(|(g, _)| *g == id)
                .map_or_else(|| id.to_string(), |(_, n)| n.clone());
            param
        })
        .collect())
}

enum Record {
    Group(String),
    Param(Param),
}

/// One record at `index`: the index of the next (None: this was the last), and the record.
/// None when the record runs past the section.
fn record(
    block: &[u8],
    index: usize,
    name_len: usize,
    id: i8,
    p: Processor,
) -> Option<(Option<usize>, Record)> {
    let mut i = index + 2;
    let name = block.get(i..i + name_len)?;
    let name = String::from_utf8_lossy(name).trim().to_ascii_uppercase();
    i += name_len;
    let off = block.get(i..i + 2)?;
    let off = usize::from(p.u16([off[0], off[1]]));
    let next = (off != 0).then_some(i + off);
    i += 2;
    if id < 0 {
        return Some((next, Record::Group(name)));
    }
    let ty = *block.get(i)? as i8;
    let size = match ty {
        -1 | 1 => 1,
        2 => 2,
        4 => 4,
        _ => return None,
    };
    let ndims = usize::from(*block.get(i + 1)?);
    let dims = block.get(i + 2..i + 2 + ndims)?.to_vec();
    let count = dims
        .iter()
        .try_fold(1usize, |acc, &d| acc.checked_mul(usize::from(d)))?;
    let start = i + 2 + ndims;
    let raw = block.get(start..start.checked_add(count.checked_mul(size)?)?)?;
    let data = match ty {
        -1 => Data::Char(raw.to_vec()),
        1 => Data::Byte(raw.to_vec()),
        2 => Data::Int(raw.chunks_exact(2).map(|c| p.i16([c[0], c[1]])).collect()),
        _ => Data::Float(
            raw.chunks_exact(4)
                .map(|c| p.f32([c[0], c[1], c[2], c[3]]))
                .collect(),
        ),
    };
    Some((
        next,
        Record::Param(Param {
            group: String::new(),
            name,
            dims,
            data,
            data_offset: start,
        }),
    ))
}

fn n_points_any(raw: &Raw) -> bool {
    raw.header.n_points > 0
}

/// Reads the data section: every analog channel, scaled, and how far each marker moved.
/// A file that ends before the frames it announces is read as far as it goes
/// (`frames_read < frames_expected`); the caller warns.
pub(crate) fn read_frames(path: &Path, raw: &Raw, bytes: &[u8]) -> Result<Frames, IoError> {
    let h = &raw.header;
    let word = raw.word();
    let float = raw.is_float();
    let p = raw.processor;
    let channels = raw.analog_channels();
    let per_frame = usize::from(h.analog_per_frame);
    let per_channel = if channels == 0 {
        0
    } else if per_frame % channels != 0 {
        return Err(invalid(
            path,
            format!(
                "the header has {per_frame} analog samples per frame, which is not a multiple of the {channels} channels of ANALOG:USED"
            ),
        ));
    } else {
        per_frame / channels
    };
    let data_block = raw.data_block();
    if data_block == 0 {
        return Err(invalid(
            path,
            "neither the header nor POINT:DATA_START says where the data section starts",
        ));
    }
    let start = 512 * (data_block - 1);
    let frame_bytes = raw.bytes_per_frame();
    let expected = raw.frames();
    let have = bytes.len().saturating_sub(start);
    let frames_read = have
        .checked_div(frame_bytes)
        .map_or(0, |whole| expected.min(whole));
    if frames_read == 0 && expected > 0 && frame_bytes > 0 {
        let what = if n_points_any(raw) {
            format!(
                "the marker data the header announces ({expected} frames of {} markers)",
                h.n_points
            )
        } else {
            format!("the data section ({expected} frames)")
        };
        return Err(truncated(
            path,
            &what,
            start.saturating_add(expected.saturating_mul(frame_bytes)),
            bytes.len(),
        ));
    }

    // Analog scaling.
    let unsigned = raw
        .get("ANALOG", "FORMAT")
        .and_then(Param::text)
        .is_some_and(|f| f.eq_ignore_ascii_case("UNSIGNED"));
    let per_channel_values = |name: &str, default: f64, as_count: bool| -> Vec<f64> {
        let v = raw
            .get("ANALOG", name)
            .and_then(|p| if as_count { p.counts() } else { p.numbers() })
            .unwrap_or_default();
        (0..channels)
            .map(|c| v.get(c).copied().unwrap_or(default))
            .collect()
    };
    let mut notes = Vec::new();
    for (name, default) in [("SCALE", "1"), ("OFFSET", "0")] {
        let have = raw
            .get("ANALOG", name)
            .and_then(Param::numbers)
            .map_or(0, |v| v.len());
        if have < channels {
            notes.push(format!(
                "ANALOG:{name} has {have} values for the {channels} channels of ANALOG:USED: channels {} to {channels} are read with {name} {default}, so their values may not be in their units",
                have + 1
            ));
        }
    }
    let scale = per_channel_values("SCALE", 1.0, false);
    let offset = per_channel_values("OFFSET", 0.0, unsigned);
    let gen_scale = raw
        .get("ANALOG", "GEN_SCALE")
        .and_then(Param::number)
        .unwrap_or(1.0);
    let factor: Vec<f64> = scale.iter().map(|s| s * gen_scale).collect();

    let frame_rate = raw.frame_rate();
    let analog_rate_hz = match raw.get("ANALOG", "RATE").and_then(Param::number) {
        Some(r) if r > 0.0 => r,
        Some(r) if per_channel == 0 || frame_rate == 0.0 => r,
        _ => frame_rate * per_channel as f64,
    };

    let n_points = usize::from(h.n_points);
    let point_scale = if float { 1.0 } else { f64::from(h.scale).abs() };
    let mut first: Vec<Option<[f64; 3]>> = vec![None; n_points];
    let mut last: Vec<Option<[f64; 3]>> = vec![None; n_points];
    let mut analog: Vec<Vec<f64>> = (0..channels)
        .map(|_| Vec::with_capacity(frames_read * per_channel))
        .collect();

    let read = |at: usize| -> f64 {
        if float {
            f64::from(p.f32([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]))
        } else if unsigned {
            f64::from(p.u16([bytes[at], bytes[at + 1]]))
        } else {
            f64::from(p.i16([bytes[at], bytes[at + 1]]))
        }
    };
    let read_signed = |at: usize| -> f64 {
        if float {
            f64::from(p.f32([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]))
        } else {
            f64::from(p.i16([bytes[at], bytes[at + 1]]))
        }
    };
    for frame in 0..frames_read {
        let base = start + frame * frame_bytes;
        for m in 0..n_points {
            let at = base + m * 4 * word;
            let xyz = [
                read_signed(at) * point_scale,
                read_signed(at + word) * point_scale,
                read_signed(at + 2 * word) * point_scale,
            ];
            let residual = read_signed(at + 3 * word);
            let valid = residual >= 0.0 && xyz.iter().all(|v| v.is_finite()) && xyz != [0.0; 3];
            if valid {
                if first[m].is_none() {
                    first[m] = Some(xyz);
                }
                last[m] = Some(xyz);
            }
        }
        let abase = base + n_points * 4 * word;
        for s in 0..per_channel {
            for (c, values) in analog.iter_mut().enumerate() {
                let at = abase + (s * channels + c) * word;
                values.push((read(at) - offset[c]) * factor[c]);
            }
        }
    }
    let marker_moves = first
        .iter()
        .zip(&last)
        .map(|(a, b)| match (a, b) {
            (Some(a), Some(b)) => Some([b[0] - a[0], b[1] - a[1], b[2] - a[2]]),
            _ => None,
        })
        .collect();
    Ok(Frames {
        analog,
        analog_rate_hz,
        per_frame: per_channel,
        frames_read,
        frames_expected: expected,
        marker_moves,
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::c3d::testfile::{header, param, raw_of};

    /// Little-endian f32 words, as an Intel float file stores them.
    fn words(values: &[f32]) -> Vec<u8> {
        values.iter().flat_map(|v| v.to_le_bytes()).collect()
    }

    #[test]
    fn each_marker_moves_from_its_first_valid_position_to_its_last() {
        // Three markers over three frames, each point x, y, z and its residual word (C3D
        // User Guide: a negative residual marks the point invalid in that frame; writers
        // also write an unseen point as 0, 0, 0).
        // Marker 1: (100, 200, 300) → (600, 175, 300) → (1100, 150, 300): moved by hand
        // (1000, −50, 0). Marker 2: (10, 20, 30) → (40, 20, 30), then invalid (residual −1)
        // at (9999, 9999, 9999): moved (30, 0, 0). Marker 3: 0, 0, 0 throughout: never seen.
        let frames: [[[f32; 4]; 3]; 3] = [
            [
                [100.0, 200.0, 300.0, 0.0],
                [10.0, 20.0, 30.0, 0.0],
                [0.0; 4],
            ],
            [
                [600.0, 175.0, 300.0, 0.0],
                [40.0, 20.0, 30.0, 0.0],
                [0.0; 4],
            ],
            [
                [1100.0, 150.0, 300.0, 0.0],
                [9999.0, 9999.0, 9999.0, -1.0],
                [0.0; 4],
            ],
        ];
        let bytes: Vec<u8> = frames
            .iter()
            .flatten()
            .flat_map(|point| words(point))
            .collect();
        let raw = raw_of(
            header(3, 0, 3, 100.0),
            vec![param("ANALOG", "USED", &[], Data::Int(vec![0]))],
        );
        let f = read_frames(Path::new("m.c3d"), &raw, &bytes).unwrap();
        assert_eq!((f.frames_read, f.frames_expected), (3, 3));
        assert_eq!(
            f.marker_moves[0],
            Some([1000.0, -50.0, 0.0]),
            "marker 1 moves last − first along each axis"
        );
        assert_eq!(
            f.marker_moves[1],
            Some([30.0, 0.0, 0.0]),
            "marker 2's last valid position is frame 2: a negative residual is no position"
        );
        assert_eq!(
            f.marker_moves[2], None,
            "marker 3 is 0, 0, 0 in every frame: never seen, no movement"
        );
    }

    #[test]
    fn analog_channels_without_a_scale_or_a_rate_are_read_with_the_defaults_and_a_note() {
        // Two channels, 2 samples each per frame (4 a frame), 2 frames at 250 Hz.
        // ANALOG:SCALE holds 1 value for the 2 channels: channel 1 × 0.5, channel 2 × 1 (the
        // default) with a note; OFFSET holds both (no note). ANALOG:RATE is 0: the analog
        // rate is the frame rate × samples per frame, 250 × 2 = 500 Hz.
        let raw = raw_of(
            header(0, 4, 2, 250.0),
            vec![
                param("ANALOG", "USED", &[], Data::Int(vec![2])),
                param("ANALOG", "RATE", &[], Data::Float(vec![0.0])),
                param("ANALOG", "SCALE", &[1], Data::Float(vec![0.5])),
                param("ANALOG", "OFFSET", &[2], Data::Int(vec![0, 0])),
            ],
        );
        // Channel fastest: (c1, c2) of sample 1, then of sample 2, per frame.
        let bytes = words(&[10.0, 10.0, 20.0, 20.0, 30.0, 30.0, 40.0, 40.0]);
        let f = read_frames(Path::new("a.c3d"), &raw, &bytes).unwrap();
        assert_eq!(f.per_frame, 2);
        assert_eq!(
            f.analog[0],
            vec![5.0, 10.0, 15.0, 20.0],
            "channel 1 × SCALE 0.5"
        );
        assert_eq!(f.analog[1], vec![10.0, 20.0, 30.0, 40.0], "channel 2 × 1");
        assert_eq!(
            f.analog_rate_hz, 500.0,
            "ANALOG:RATE 0 falls back to 250 Hz × 2 samples per frame"
        );
        assert_eq!(
            f.notes,
            vec!["ANALOG:SCALE has 1 values for the 2 channels of ANALOG:USED: channels 2 to 2 are read with SCALE 1, so their values may not be in their units".to_string()],
            "one note, for SCALE (OFFSET has a value for each channel)"
        );
    }

    #[test]
    fn a_float_frame_count_above_the_headers_is_the_count() {
        // The header says frames 1 to 10; POINT:FRAMES stored as a float says 20 (as files
        // of more than 65535 frames store it): 20 frames. A negative float is no count.
        let frames = |v: f32| {
            raw_of(
                header(0, 0, 10, 100.0),
                vec![param("POINT", "FRAMES", &[], Data::Float(vec![v]))],
            )
            .frames()
        };
        assert_eq!(
            frames(20.0),
            20,
            "POINT:FRAMES 20.0 is more than the header's 10"
        );
        assert_eq!(
            frames(-5.0),
            10,
            "a negative POINT:FRAMES leaves the header's 10"
        );
    }

    #[test]
    fn integer_markers_are_read_as_16_bit_words_times_the_point_scale() {
        // Rule: an integer file's marker coordinates are signed 16-bit words (low byte
        // first on Intel) times |POINT:SCALE| from the header.
        // Source: by hand: scale 0.5; marker 1 at (100, 200, 300) then (140, 180, 300)
        // (residual 0): (50, 100, 150) mm then (70, 90, 150) mm, moved (20, −10, 0).
        let mut h = header(1, 0, 2, 100.0);
        h.scale = 0.5;
        let raw = raw_of(h, vec![param("ANALOG", "USED", &[], Data::Int(vec![0]))]);
        let bytes: Vec<u8> = [100i16, 200, 300, 0, 140, 180, 300, 0]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let f = read_frames(Path::new("i.c3d"), &raw, &bytes).unwrap();
        assert_eq!(
            f.marker_moves[0],
            Some([20.0, -10.0, 0.0]),
            "(140 − 100, 180 − 200, 0) × 0.5 = (20, −10, 0)"
        );
    }

    #[test]
    fn the_analog_samples_follow_the_markers_of_their_frame() {
        // Rule: a frame holds its markers (4 words each) and then its analog samples.
        // Source: by hand: 1 marker, 1 channel, 1 sample a frame, float: a frame is
        // 5 words, x, y, z, residual, sample; the samples are 7 and 8.
        let raw = raw_of(
            header(1, 1, 2, 100.0),
            vec![
                param("ANALOG", "USED", &[], Data::Int(vec![1])),
                param("ANALOG", "RATE", &[], Data::Float(vec![100.0])),
                param("ANALOG", "SCALE", &[1], Data::Float(vec![1.0])),
                param("ANALOG", "OFFSET", &[1], Data::Int(vec![0])),
            ],
        );
        let bytes = words(&[10.0, 20.0, 30.0, 0.0, 7.0, 11.0, 20.0, 30.0, 0.0, 8.0]);
        let f = read_frames(Path::new("m.c3d"), &raw, &bytes).unwrap();
        assert_eq!(
            f.analog[0],
            vec![7.0, 8.0],
            "the sample after the marker's 4 words"
        );
        assert_eq!(f.marker_moves[0], Some([1.0, 0.0, 0.0]));
    }

    #[test]
    fn trial_fields_count_frames_past_65535() {
        // Rule: TRIAL:ACTUAL_START_FIELD and END_FIELD are two 16-bit words, low + high ×
        // 65536, and the frames are end − start + 1.
        // Source: by hand: start [1, 0] = 1, end [4464, 1] = 4464 + 65536 = 70000:
        // 70000 frames.
        let raw = raw_of(
            header(0, 0, 1, 100.0),
            vec![
                param("TRIAL", "ACTUAL_START_FIELD", &[2], Data::Int(vec![1, 0])),
                param("TRIAL", "ACTUAL_END_FIELD", &[2], Data::Int(vec![4464, 1])),
            ],
        );
        assert_eq!(
            raw.frames(),
            70_000,
            "4464 + 1 × 65536 − 1 + 1 = 70000 frames"
        );
    }

    /// `v` with the low 16 bits of its IEEE pattern set: written little-endian, its first
    /// two bytes are 0xFF, so that read as SGI/MIPS (big-endian) or as a DEC F-float (whose
    /// high byte is byte 1) it is a NaN, which `guess_processor` never takes; read as Intel
    /// it is `v` to 1e-2 relative.
    fn nan_but_for_intel(v: f32) -> f32 {
        f32::from_bits(v.to_bits() | 0xFFFF)
    }

    /// A header block whose Intel reading holds `points` markers (word 2), the scale `scale`
    /// (bytes 12–15) and the frame rate `rate` (bytes 20–23).
    fn intel_header(points: u16, scale: f32, rate: f32) -> Vec<u8> {
        let mut h = vec![0u8; 512];
        h[2..4].copy_from_slice(&points.to_le_bytes());
        h[12..16].copy_from_slice(&scale.to_le_bytes());
        h[20..24].copy_from_slice(&rate.to_le_bytes());
        h
    }

    #[test]
    fn a_guessed_processor_needs_a_scale_between_1e_9_and_1e6_a_rate_below_1e6_and_fewer_than_20000_markers(
    ) {
        // Rule: a parameter section naming no processor is read in the first format (Intel,
        // DEC, SGI/MIPS) in which the header's scale is finite, non-zero, |scale| < 1e6 and
        // > 1e-9, the frame rate is in [0, 1e6) and the markers are fewer than 20000.
        // Source: by hand: each header below is plausible as Intel but for one field at
        // (or just inside) its bound, and its scale or rate is a NaN read as DEC or as
        // SGI/MIPS (`nan_but_for_intel`): so the guess is Intel when the field is inside,
        // and none at all when it is at the bound (1e6 and 1e-9 are exact f32 values, the
        // bounds themselves, excluded).
        let guess = |points: u16, scale: f32, rate: f32| {
            guess_processor(&intel_header(points, scale, rate))
        };
        let rate = nan_but_for_intel(250.0);
        let scale = nan_but_for_intel(-1.0);
        let below = |v: f32| f32::from_bits(v.to_bits() - 1);
        let above = |v: f32| f32::from_bits(v.to_bits() + 1);
        assert_eq!(guess(0, scale, rate), Some(Processor::Intel), "the premise");
        assert_eq!(guess(0, 1e6, rate), None, "|scale| 1e6 is too large");
        assert_eq!(guess(0, -1e6, rate), None, "|scale| 1e6 is too large");
        assert_eq!(
            guess(0, below(1e6), rate),
            Some(Processor::Intel),
            "|scale| just below 1e6"
        );
        assert_eq!(guess(0, 1e-9, rate), None, "|scale| 1e-9 is too small");
        assert_eq!(
            guess(0, above(1e-9), rate),
            Some(Processor::Intel),
            "|scale| just above 1e-9"
        );
        assert_eq!(guess(0, scale, -5.0), None, "a negative frame rate");
        assert_eq!(guess(0, scale, 1e6), None, "a frame rate of 1e6");
        assert_eq!(
            guess(0, scale, below(1e6)),
            Some(Processor::Intel),
            "a frame rate just below 1e6"
        );
        assert_eq!(
            guess(0, scale, 0.0),
            Some(Processor::Intel),
            "a frame rate of 0: an analog-only file"
        );
        assert_eq!(guess(20000, scale, rate), None, "20000 markers");
        assert_eq!(
            guess(19999, scale, rate),
            Some(Processor::Intel),
            "19999 markers"
        );
    }

    /// The first bytes of a parameter section (Intel) and a group `POINT` (id 1) whose
    /// record ends at byte 14, followed by `POINT:RATE` = 250.0 (a float, no dimensions)
    /// from byte 14 to byte 29, the next record's offset pointing at byte 29.
    fn point_rate_section() -> Vec<u8> {
        let mut s = vec![0, 0, 1, 0x54];
        // Group: name length 5, id −1, "POINT", offset 3 (from byte 11 to 14), no description.
        s.extend([5, 0xFF]);
        s.extend(b"POINT");
        s.extend(3u16.to_le_bytes());
        s.push(0);
        assert_eq!(s.len(), 14);
        // Parameter: name length 4, id 1, "RATE", offset 9 (from byte 20 to 29), type 4,
        // no dimensions, 250.0, no description.
        s.extend([4, 1]);
        s.extend(b"RATE");
        s.extend(9u16.to_le_bytes());
        s.extend([4, 0]);
        s.extend(250.0f32.to_le_bytes());
        s.push(0);
        assert_eq!(s.len(), 29);
        s
    }

    #[test]
    fn a_record_that_points_at_the_sections_last_byte_ends_the_walk() {
        // Rule: the walk reads a record only where at least its two leading bytes (name
        // length, id) lie in the section.
        // Source: by hand: the section is cut one byte after POINT:RATE, whose offset
        // points at byte 29, the section's last (length 30): one byte is no record, so the
        // walk ends there with POINT:RATE read (reading byte 30 would panic).
        let mut s = point_rate_section();
        s.push(7);
        let mut notes = Vec::new();
        let params = walk(&s, 512, Processor::Intel, &mut notes).unwrap();
        assert_eq!(params.len(), 1);
        assert_eq!(
            (params[0].group.as_str(), params[0].name.as_str()),
            ("POINT", "RATE")
        );
        assert_eq!(params[0].data, Data::Float(vec![250.0]));
        assert_eq!(
            params[0].data_offset,
            512 + 24,
            "the data at byte 24 of a section at 512"
        );
        assert!(notes.is_empty(), "{notes:?}");
    }

    #[test]
    fn a_record_of_id_0_or_of_no_name_ends_the_walk() {
        // Rule (C3D User Guide): a record with a name length of 0 or an id of 0 is the
        // end of the parameter section; nothing after it is read.
        // Source: by hand: after POINT:RATE a well-formed parameter record "JUNK" (one
        // float, 1.0) with id 0, or the same record with id 1 and a name length of 0: the
        // walk stops at it, one parameter read (read on, it would add a second).
        for (name_len, id) in [(4u8, 0u8), (0, 1)] {
            let mut s = point_rate_section();
            s.extend([name_len, id]);
            s.extend(&b"JUNK"[..usize::from(name_len)]);
            s.extend(9u16.to_le_bytes());
            s.extend([4, 0]);
            s.extend(1.0f32.to_le_bytes());
            s.push(0);
            s.extend([0, 0]);
            let mut notes = Vec::new();
            let params = walk(&s, 512, Processor::Intel, &mut notes).unwrap();
            assert_eq!(
                params.len(),
                1,
                "name length {name_len}, id {id}: the end of the section"
            );
            assert!(notes.is_empty(), "{notes:?}");
        }
    }

    #[test]
    fn a_record_that_runs_past_the_section_is_noted_at_its_byte_in_the_file() {
        // Rule: a record that runs past the section ends the walk; the parameters before
        // it are kept, and the note names the record's byte in the file (section start +
        // index).
        // Source: by hand: after POINT:RATE (bytes 14–28) a record at byte 29 declaring 10
        // floats (40 bytes) with only 4 present: damaged at 512 + 29 = 541.
        let mut s = point_rate_section();
        s.extend([4, 1]);
        s.extend(b"BAD!");
        s.extend(50u16.to_le_bytes());
        s.extend([4, 1, 10]);
        s.extend(1.0f32.to_le_bytes());
        let mut notes = Vec::new();
        let params = walk(&s, 512, Processor::Intel, &mut notes).unwrap();
        assert_eq!(params.len(), 1, "POINT:RATE, before the damage, is kept");
        assert_eq!(
            notes,
            vec![
                "the parameter section is damaged at byte 541: the parameters before it were read"
                    .to_string()
            ]
        );
    }

    #[test]
    fn the_data_section_starts_where_the_header_says_else_at_point_data_start() {
        // Rule: the data section's first block is the header's word 9 when it is not 0,
        // else POINT:DATA_START, else 0 (unknown).
        // Source: by hand: header 3 with DATA_START 7: 3; header 0 with DATA_START 7: 7;
        // header 0 without: 0.
        let with = |block: u16, params: Vec<Param>| {
            let mut h = header(0, 0, 1, 100.0);
            h.data_block = block;
            raw_of(h, params).data_block()
        };
        let start = || vec![param("POINT", "DATA_START", &[], Data::Int(vec![7]))];
        assert_eq!(with(3, start()), 3, "the header's word 9 first");
        assert_eq!(with(0, start()), 7, "word 9 is 0: POINT:DATA_START");
        assert_eq!(with(0, Vec::new()), 0, "neither");
    }

    #[test]
    fn frame_counts_from_the_parameters_beyond_the_headers() {
        // Rule: the frames are the most of the header's (last − first + 1), POINT:FRAMES
        // (16-bit unsigned, or a finite float ≥ 0), POINT:LONG_FRAMES and TRIAL's
        // ACTUAL_END_FIELD − ACTUAL_START_FIELD + 1 (one word each, or two: low + high ×
        // 65536) when the end is not before the start.
        // Source: by hand, header frames 1 to 10 (10 frames) unless said.
        let frames =
            |last: u16, params: Vec<Param>| raw_of(header(0, 0, last, 100.0), params).frames();
        let p = |group: &str, name: &str, data: Data| param(group, name, &[], data);
        assert_eq!(
            frames(
                10,
                vec![p("POINT", "FRAMES", Data::Float(vec![f32::INFINITY]))]
            ),
            10,
            "an infinite POINT:FRAMES is no count"
        );
        assert_eq!(
            frames(
                10,
                vec![p("POINT", "FRAMES", Data::Int(vec![40000u16 as i16]))]
            ),
            40_000,
            "POINT:FRAMES 40000 stored as a 16-bit word (−25536 signed) is unsigned"
        );
        assert_eq!(
            frames(
                10,
                vec![p("POINT", "LONG_FRAMES", Data::Float(vec![70000.0]))]
            ),
            70_000,
            "POINT:LONG_FRAMES 70000"
        );
        let trial = |start: Vec<i16>, end: Vec<i16>| {
            vec![
                p("TRIAL", "ACTUAL_START_FIELD", Data::Int(start)),
                p("TRIAL", "ACTUAL_END_FIELD", Data::Int(end)),
            ]
        };
        assert_eq!(
            frames(10, trial(vec![1], vec![200])),
            200,
            "single-word fields 1 to 200: 200 frames"
        );
        assert_eq!(
            frames(0, trial(vec![5], vec![5])),
            1,
            "fields 5 to 5 are one frame (the header's frames 1 to 0 are none)"
        );
        assert_eq!(
            frames(0, trial(vec![6], vec![5])),
            0,
            "an end before the start counts nothing"
        );
    }

    #[test]
    fn a_frame_rate_must_be_finite_and_above_0() {
        // Rule: the frame rate is the header's if finite and > 0, else POINT:RATE if finite
        // and > 0, else 0 (none).
        // Source: by hand.
        let rate = |header_rate: f32, point_rate: Option<f32>| {
            let params = point_rate
                .map(|r| vec![param("POINT", "RATE", &[], Data::Float(vec![r]))])
                .unwrap_or_default();
            raw_of(header(0, 0, 1, header_rate), params).frame_rate()
        };
        assert_eq!(
            rate(-100.0, Some(250.0)),
            250.0,
            "a negative header rate: POINT:RATE"
        );
        assert_eq!(
            rate(f32::INFINITY, Some(250.0)),
            250.0,
            "an infinite header rate"
        );
        assert_eq!(
            rate(0.0, Some(-100.0)),
            0.0,
            "a negative POINT:RATE is no rate"
        );
        assert_eq!(rate(0.0, Some(f32::INFINITY)), 0.0, "nor an infinite one");
        assert_eq!(rate(0.0, Some(0.0)), 0.0);
        assert_eq!(rate(0.0, None), 0.0);
        assert_eq!(rate(120.0, Some(250.0)), 120.0, "the header's first");
    }

    #[test]
    fn a_scale_of_0_is_an_integer_file() {
        // Rule (C3D User Guide): the data are floats only when the header's scale is
        // negative; a scale of 0 (written by some analog-only exporters) is an integer file
        // of 2-byte words.
        let mut h = header(0, 0, 1, 100.0);
        h.scale = 0.0;
        let raw = raw_of(h, Vec::new());
        assert!(!raw.is_float());
        assert_eq!(raw.word(), 2);
    }

    #[test]
    fn strings_of_width_0_are_none() {
        // Rule: a character parameter's strings are dims[0] characters wide; a width of 0
        // gives no strings (and never a zero-width split, which would panic).
        let p = param("ANALOG", "UNITS", &[0, 2], Data::Char(b"Nmm ".to_vec()));
        assert_eq!(p.strings(), Some(Vec::new()));
        let p = param(
            "ANALOG",
            "UNITS",
            &[4, 2],
            Data::Char(b"Nmm\0 V  ".to_vec()),
        );
        assert_eq!(
            p.strings(),
            Some(vec!["Nmm".to_string(), "V".to_string()]),
            "padding of spaces and NULs is trimmed"
        );
    }

    #[test]
    fn a_negative_analog_rate_is_kept_where_nothing_can_replace_it() {
        // Rule: ANALOG:RATE ≤ 0 is replaced by frame rate × samples per channel per frame,
        // but only when both are known; otherwise it is kept as it is (and refused later,
        // naming its value).
        // Source: by hand: ANALOG:RATE −5 with 2 samples a frame but a frame rate of 0:
        // −5 Hz (not 0 × 2 = 0); with a frame rate of 100 but no analog channel: −5 Hz
        // (not 100 × 0 = 0); with both, 100 × 2 = 200 Hz.
        let rate = |frame_rate: f32, used: i16| {
            let analog = if used == 0 { 0 } else { 2 };
            let raw = raw_of(
                header(0, analog, 2, frame_rate),
                vec![
                    param("ANALOG", "USED", &[], Data::Int(vec![used])),
                    param("ANALOG", "RATE", &[], Data::Float(vec![-5.0])),
                ],
            );
            read_frames(Path::new("r.c3d"), &raw, &words(&[1.0; 4]))
                .unwrap()
                .analog_rate_hz
        };
        assert_eq!(rate(0.0, 1), -5.0, "no frame rate to derive one from");
        assert_eq!(rate(100.0, 0), -5.0, "no analog samples per frame");
        assert_eq!(rate(100.0, 1), 200.0, "100 Hz × 2 samples a frame");
    }

    #[test]
    fn frames_without_any_data_are_not_a_truncated_file() {
        // Rule: a file is cut short only when its frames hold data; frames of 0 bytes (no
        // markers, no analog samples) are no truncation.
        // Source: by hand: frames 1 to 10, no markers, no analog samples, no data bytes.
        let raw = raw_of(
            header(0, 0, 10, 100.0),
            vec![param("ANALOG", "USED", &[], Data::Int(vec![0]))],
        );
        let f = read_frames(Path::new("empty.c3d"), &raw, &[]).unwrap();
        assert_eq!(f.frames_expected, 10);
        assert!(f.analog.is_empty());
    }

    #[test]
    fn analog_samples_per_frame_must_be_a_multiple_of_the_channels() {
        // Rule: the header's analog samples per frame are channels × samples per channel.
        // Source: by hand: 12 samples a frame for ANALOG:USED 5 is not a whole number.
        let raw = raw_of(
            header(0, 12, 1, 100.0),
            vec![param("ANALOG", "USED", &[], Data::Int(vec![5]))],
        );
        let err = read_frames(Path::new("m.c3d"), &raw, &[0; 48]).unwrap_err();
        assert!(
            err.to_string().contains(
                "the header has 12 analog samples per frame, which is not a multiple of the 5 channels of ANALOG:USED"
            ),
            "{err}"
        );
    }

    /// A header block (Intel key) placing the parameters in `block`.
    fn header_block(block: u8) -> Vec<u8> {
        let mut h = vec![0u8; 512];
        h[0] = block;
        h[1] = 0x50;
        h
    }

    #[test]
    fn a_file_must_hold_its_header_and_its_first_parameter_block() {
        // Rule: a C3D file holds at least its header block (512 bytes) and the first block
        // of its parameter section (512 bytes at 512 × (block − 1)); parameters start in
        // block 2 or later.
        // Source: by hand: 511 bytes: the header needs 512; the header alone (512 bytes)
        // or cut at 1023: the parameter section of block 2 needs 1024 bytes; block 1 is
        // the header's own.
        let cut = |bytes: &[u8]| match parse(Path::new("c.c3d"), bytes).unwrap_err() {
            IoError::C3dTruncated {
                what,
                expected_bytes,
                found_bytes,
                ..
            } => (what, expected_bytes, found_bytes),
            other => panic!("{other}"),
        };
        let mut bytes = header_block(2);
        assert_eq!(
            cut(&bytes[..511]),
            ("the header block".to_string(), 512, 511)
        );
        assert_eq!(
            cut(&bytes),
            ("the parameter section".to_string(), 1024, 512),
            "a header without parameters"
        );
        bytes.resize(1023, 0);
        assert_eq!(
            cut(&bytes),
            ("the parameter section".to_string(), 1024, 1023)
        );
        let mut early = header_block(1);
        early.resize(2048, 0);
        let err = parse(Path::new("c.c3d"), &early).unwrap_err();
        assert!(
            err.to_string()
                .contains("the header places the parameters in block 1, before block 2"),
            "{err}"
        );
    }
}
