//! A bounds-checked reader of the C3D header and parameter section.
//!
//! c3dio 0.8 indexes the parameter bytes without bounds checks, loses
//! `FORCE_PLATFORM:CAL_MATRIX` (its `get_cal_matrix_vector` appends the matrices after `N`
//! empty entries, so every plate gets `None`) and drops `POINT:UNITS` when a file has no
//! markers. This module walks the same structure with every read checked, so that a damaged
//! file becomes an [`IoError`] before c3dio sees it, and gives the parameters takeoff needs.
//!
//! Layout (C3D User Guide, c3d.org, "The C3D file format"): 512-byte blocks; block 1 is the
//! header; the parameter section starts at the block named in header byte 1 (always 2 in
//! practice) with 4 bytes `[reserved, reserved, blocks, processor]` (processor 84 Intel,
//! 85 DEC, 86 MIPS) and then records. A record is `name length (i8, < 0 = locked)`,
//! `id (i8, < 0 = group, > 0 = parameter of that group)`, the name, a 16-bit offset to the
//! next record counted from the offset's own position, and for a parameter: data type
//! (−1 char, 1 byte, 2 int16, 4 float), number of dimensions, the dimensions, the data
//! (first dimension varying fastest), a description length and the description.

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
    /// The values as f64 (numbers only).
    pub fn numbers(&self) -> Option<Vec<f64>> {
        match &self.data {
            Data::Int(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Data::Float(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Data::Byte(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Data::Char(_) => None,
        }
    }

    /// The first value as f64.
    pub fn number(&self) -> Option<f64> {
        self.numbers()?.first().copied()
    }

    /// The text of a character parameter, trimmed (the first string of an array).
    pub fn text(&self) -> Option<String> {
        match &self.data {
            Data::Char(v) => {
                let first = self
                    .dims
                    .first()
                    .copied()
                    .map_or(v.len(), usize::from)
                    .min(v.len());
                Some(String::from_utf8_lossy(&v[..first]).trim().to_string())
            }
            _ => None,
        }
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
}

/// Header and parameters of a C3D file.
#[derive(Debug, Clone)]
pub(crate) struct Raw {
    pub header: Header,
    pub params: Vec<Param>,
}

impl Raw {
    /// The last parameter `group:name` (case-insensitive), as c3dio keeps the last.
    pub fn get(&self, group: &str, name: &str) -> Option<&Param> {
        self.params
            .iter()
            .rev()
            .find(|p| p.group.eq_ignore_ascii_case(group) && p.name.eq_ignore_ascii_case(name))
    }

    /// Bytes per frame of the data section.
    pub fn bytes_per_frame(&self) -> usize {
        let float = self.header.scale < 0.0;
        let word = if float { 4 } else { 2 };
        usize::from(self.header.n_points) * 4 * word
            + usize::from(self.header.analog_per_frame) * word
    }

    /// Frames as c3dio 0.8 counts them (`Points::calc_num_frames`), before it cuts the count
    /// to the data present.
    pub fn frames(&self) -> Result<usize, String> {
        let h = &self.header;
        let mut frames = usize::from(h.last_frame) - usize::from(h.first_frame) + 1;
        let point_frames = match self.get("POINT", "FRAMES").map(|p| &p.data) {
            Some(Data::Int(v)) => v.first().map_or(0, |&x| usize::from(x as u16)),
            Some(Data::Float(v)) => v.first().map_or(0, |&x| x.max(0.0) as usize),
            _ => 0,
        };
        if frames != point_frames {
            frames = point_frames;
        }
        let field = |name: &str| -> Option<usize> {
            match self.get("TRIAL", name).map(|p| &p.data) {
                Some(Data::Int(v)) if v.len() == 2 => {
                    Some(usize::from(v[0] as u16) + usize::from(v[1] as u16) * 65535)
                }
                _ => None,
            }
        };
        if let (Some(start), Some(end)) = (field("ACTUAL_START_FIELD"), field("ACTUAL_END_FIELD")) {
            if end < start {
                return Err("TRIAL:ACTUAL_END_FIELD is before TRIAL:ACTUAL_START_FIELD".to_string());
            }
            frames = end - start + 1;
        }
        let long = match self.get("POINT", "LONG_FRAMES").map(|p| &p.data) {
            Some(Data::Int(v)) => v.first().map(|&x| usize::from(x as u16)),
            Some(Data::Float(v)) => v.first().map(|&x| x.max(0.0) as usize),
            Some(_) => Some(0),
            None => None,
        };
        if let Some(long) = long {
            frames = frames.max(long);
        }
        Ok(frames)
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

/// Reads and checks header and parameters, and that the data section is complete.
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
    if param_block != 2 {
        return Err(invalid(
            path,
            format!(
                "the parameters start in block {param_block}; c3dio reads them only from block 2"
            ),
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
    let processor = match bytes[pstart + 3] {
        0x54 => Processor::Intel,
        0x55 => Processor::Dec,
        0x56 => Processor::Mips,
        other => {
            return Err(invalid(
                path,
                format!("unknown processor type {other} (84, 85 or 86 expected)"),
            ))
        }
    };
    let w = |i: usize| processor.u16([bytes[i], bytes[i + 1]]);
    let header = Header {
        n_points: w(2),
        analog_per_frame: w(4),
        first_frame: w(6),
        last_frame: w(8),
        scale: processor.f32([bytes[12], bytes[13], bytes[14], bytes[15]]),
        data_block: w(16),
    };
    if header.last_frame < header.first_frame {
        return Err(invalid(
            path,
            format!(
                "the header's last frame {} is before its first frame {}",
                header.last_frame, header.first_frame
            ),
        ));
    }
    let data_block = usize::from(header.data_block);
    if data_block <= param_block {
        return Err(invalid(
            path,
            format!("the data section starts in block {data_block}, before the parameters end"),
        ));
    }
    let data_start = 512 * (data_block - 1);
    if bytes.len() < 512 * data_block {
        return Err(truncated(
            path,
            "the parameter section",
            512 * data_block,
            bytes.len(),
        ));
    }
    let params = walk(path, &bytes[512..data_start], processor)?;
    let raw = Raw { header, params };
    check_for_c3dio(path, &raw)?;
    // c3dio sizes its marker grid from the header alone, before it looks at the data: a
    // header announcing more marker data than the file holds would make it allocate without
    // bound.
    let have = bytes.len() - data_start;
    let word = if raw.header.scale < 0.0 { 4 } else { 2 };
    let header_frames =
        usize::from(raw.header.last_frame) - usize::from(raw.header.first_frame) + 1;
    let marker_bytes = header_frames * usize::from(raw.header.n_points) * 4 * word;
    if marker_bytes > have {
        return Err(truncated(
            path,
            &format!(
                "the marker data the header announces ({header_frames} frames of {} markers)",
                raw.header.n_points
            ),
            data_start + marker_bytes,
            bytes.len(),
        ));
    }
    let frames = raw.frames().map_err(|p| invalid(path, p))?;
    let need = frames.saturating_mul(raw.bytes_per_frame());
    if have < need {
        return Err(truncated(
            path,
            &format!("the data section ({frames} frames)"),
            data_start.saturating_add(need),
            bytes.len(),
        ));
    }
    Ok(raw)
}

/// Walks the parameter records exactly as c3dio 0.8 does, checking every read.
fn walk(path: &Path, block: &[u8], p: Processor) -> Result<Vec<Param>, IoError> {
    let damaged = |at: usize| {
        invalid(
            path,
            format!("the parameter section is damaged at byte {}", 512 + at),
        )
    };
    let mut groups: Vec<(i8, String)> = Vec::new();
    let mut pending: Vec<(i8, Param)> = Vec::new();
    let mut index = 4;
    loop {
        if index + 1 >= block.len() {
            break;
        }
        let id = block[index + 1] as i8;
        if id == 0 {
            break;
        }
        let name_len = block[index] as i8;
        if name_len == i8::MIN {
            return Err(damaged(index));
        }
        let name_len = usize::from(name_len.unsigned_abs());
        let mut i = index + 2;
        let name = block.get(i..i + name_len).ok_or_else(|| damaged(index))?;
        let name = String::from_utf8_lossy(name).to_string();
        i += name_len;
        let off = block.get(i..i + 2).ok_or_else(|| damaged(index))?;
        let next = usize::from(p.u16([off[0], off[1]])) + i;
        i += 2;
        if id < 0 {
            let desc_len = usize::from(*block.get(i).ok_or_else(|| damaged(index))?);
            block
                .get(i + 1..i + 1 + desc_len)
                .ok_or_else(|| damaged(index))?;
            groups.push((id.wrapping_abs(), name));
        } else {
            let ty = *block.get(i).ok_or_else(|| damaged(index))? as i8;
            let size = match ty {
                -1 | 1 => 1,
                2 => 2,
                4 => 4,
                other => {
                    return Err(invalid(
                        path,
                        format!("parameter {name} has the unknown data type {other}"),
                    ))
                }
            };
            let ndims = usize::from(*block.get(i + 1).ok_or_else(|| damaged(index))?);
            let dims = block
                .get(i + 2..i + 2 + ndims)
                .ok_or_else(|| damaged(index))?
                .to_vec();
            // c3dio drops zero dimensions (and ones, except for characters) and reads
            // product(remaining) values, at least one.
            let count = dims
                .iter()
                .filter(|&&d| d != 0 && (ty == -1 || d != 1))
                .try_fold(1usize, |acc, &d| acc.checked_mul(usize::from(d)))
                .filter(|&c| c <= block.len())
                .ok_or_else(|| damaged(index))?;
            let start = i + 2 + ndims;
            let raw = block
                .get(start..start + count * size)
                .ok_or_else(|| damaged(index))?;
            let desc_at = start + count * size;
            let desc_len = usize::from(*block.get(desc_at).ok_or_else(|| damaged(index))?);
            block
                .get(desc_at + 1..desc_at + 1 + desc_len)
                .ok_or_else(|| damaged(index))?;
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
            pending.push((
                id,
                Param {
                    group: String::new(),
                    name: name.to_ascii_uppercase(),
                    dims,
                    data,
                    data_offset: 512 + start,
                },
            ));
        }
        if next <= index {
            return Err(damaged(index));
        }
        index = next;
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

/// Rejects parameter combinations on which c3dio 0.8 would panic instead of returning an
/// error.
fn check_for_c3dio(path: &Path, raw: &Raw) -> Result<(), IoError> {
    let analog = raw
        .get("ANALOG", "USED")
        .and_then(Param::number)
        .unwrap_or(0.0);
    if analog > 0.0 {
        let per_frame = f64::from(raw.header.analog_per_frame);
        let per_channel = per_frame / analog;
        if per_frame == 0.0 || per_channel.fract() != 0.0 {
            return Err(invalid(
                path,
                format!(
                    "the header has {per_frame} analog samples per frame, which is not a multiple of the {analog} channels of ANALOG:USED"
                ),
            ));
        }
    }
    let used = raw
        .get("FORCE_PLATFORM", "USED")
        .and_then(Param::number)
        .unwrap_or(0.0);
    if used > 0.0 {
        match raw.get("FORCE_PLATFORM", "CHANNEL") {
            None => return Err(invalid(path, "FORCE_PLATFORM:CHANNEL is missing")),
            Some(ch) => {
                let n = ch.numbers().map_or(0, |v| v.len());
                if n < used as usize * 6 {
                    return Err(invalid(
                        path,
                        format!("FORCE_PLATFORM:CHANNEL has {n} entries for {used} plates"),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Patches a copy of the file so that c3dio skips the events (takeoff does not use them):
/// c3dio 0.8 indexes the header with the event count from `EVENT:USED` unchecked.
pub(crate) fn without_events(raw: &Raw, bytes: &[u8]) -> Vec<u8> {
    let mut out = bytes.to_vec();
    // Header words 150 (key 12345 = events with labels) and 151 (event count).
    for b in &mut out[298..302] {
        *b = 0;
    }
    for p in raw
        .params
        .iter()
        .filter(|p| p.group.eq_ignore_ascii_case("EVENT") && p.name.eq_ignore_ascii_case("USED"))
    {
        let width = match p.data {
            Data::Int(_) => 2,
            Data::Float(_) => 4,
            _ => 1,
        };
        if let Some(slot) = out.get_mut(p.data_offset..p.data_offset + width) {
            // Zero is 0 in every format (int, IEEE and DEC float).
            slot.fill(0);
        }
    }
    out
}
