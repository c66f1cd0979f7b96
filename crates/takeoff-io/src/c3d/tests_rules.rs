//! The C3D import's rules one by one, each at its threshold or in each of its cases, on
//! small synthetic files (`testfile`) or the reader's own functions, with the numbers
//! computed by hand: units, plate descriptions, the sign that faces the athlete, loads,
//! sample counts, ZERO windows, COP thresholds, the direction of travel, and the messages
//! that name what is wrong.

use std::path::Path;

use super::plate::V3;
use super::raw::{Data, Param};
use super::testfile::{
    dorn_corners, file_bytes, header, param, plates_raw, raw_of, two_plates, FileLayout, PlateSpec,
};
use super::*;

const RATE: f64 = 1000.0;

/// A type-2 plate of the Dorn geometry (R = diag(−1, 1, −1), centre (300, −3157, 0) mm,
/// ORIGIN 0), force on the athlete `grf` (lab, N), COP at the plate centre, no free moment.
fn dorn_plate(grf: Vec<V3>) -> PlateSpec {
    let n = grf.len();
    PlateSpec {
        plate_type: 2,
        corners: dorn_corners(0.0),
        origin: [0.0; 3],
        grf_lab: grf,
        cop_lab: vec![[0.3, -3.157, 0.0]; n],
        tz: 0.0,
        sign: 1.0,
    }
}

/// Lab forces straight up, N.
fn vertical(v: &[f64]) -> Vec<V3> {
    v.iter().map(|&f| [0.0, 0.0, f]).collect()
}

/// A float Intel file of `plates` at 1 kHz, one analog sample a frame, with `extra`
/// parameters (see [`FileLayout::extra`]).
fn bytes_of(
    plates: &[PlateSpec],
    extra: Vec<(&'static str, &'static str, Vec<u8>, Data)>,
) -> Vec<u8> {
    let layout = FileLayout {
        extra,
        ..FileLayout::default()
    };
    file_bytes(&layout, RATE, plates, None, true, 1)
}

/// [`two_plates`] (an idle plate, then one with a take-off) of type 2 at 1 kHz, 4 analog
/// samples a frame, with `extra` parameters.
fn two_plate_bytes(extra: Vec<(&'static str, &'static str, Vec<u8>, Data)>) -> Vec<u8> {
    let layout = FileLayout {
        extra,
        ..FileLayout::default()
    };
    file_bytes(&layout, RATE, &two_plates(RATE, 1.0, 2), None, true, 4)
}

fn read(bytes: &[u8], options: &C3dOptions) -> Result<Trial, IoError> {
    parse_trial_c3d(Path::new("rules.c3d"), bytes, options)
}

fn plate(p: usize) -> C3dOptions {
    C3dOptions {
        plate: Some(p),
        travel: None,
    }
}

fn contents(bytes: &[u8]) -> C3dContents {
    c3d_contents(Path::new("rules.c3d"), bytes).unwrap()
}

/// The byte of sample `i` of analog channel `c` (from 0) of a float file of `channels`
/// channels: after the parameters, channel fastest (any samples a frame, no markers).
fn sample_at(bytes: &[u8], channels: usize, i: usize, c: usize) -> usize {
    512 * (usize::from(bytes[16]) - 1) + 4 * (channels * i + c)
}

// ---------------------------------------------------------------- units

#[test]
fn each_moment_unit_spelling_has_its_scale() {
    // Rule: a moment channel's ANALOG:UNITS, spaces, dots, '*' and '·' removed and case
    // ignored, is N·mm (× 0.001 to N·m), N·m (× 1) or N·cm (× 0.01); anything else (volts
    // before a calibration, nothing) is N·(POINT:UNITS), here a length scale of 0.25 so that
    // no unit's own scale is mistaken for it.
    for (unit, scale) in [
        ("Nmm", 0.001),
        ("N.mm", 0.001),
        ("N mm", 0.001),
        ("N*mm", 0.001),
        ("N·mm", 0.001),
        ("NMM", 0.001),
        ("Nm", 1.0),
        ("N.m", 1.0),
        ("N·m", 1.0),
        ("Ncm", 0.01),
        ("N.cm", 0.01),
        ("N cm", 0.01),
        ("NCM", 0.01),
        ("V", 0.25),
        ("mV", 0.25),
        ("", 0.25),
    ] {
        assert_eq!(moment_scale(unit, 0.25), scale, "{unit:?}");
    }
}

#[test]
fn each_length_unit_has_its_scale() {
    // Rule: a type-1 COP channel's ANALOG:UNITS is mm (× 0.001 to m), cm (× 0.01) or m
    // (× 1), trimmed, any case; anything else is POINT:UNITS (0.25 here, to tell it).
    for (unit, scale) in [
        ("mm", 0.001),
        (" MM ", 0.001),
        ("cm", 0.01),
        ("CM", 0.01),
        ("m", 1.0),
        ("M", 1.0),
        ("in", 0.25),
        ("", 0.25),
    ] {
        assert_eq!(length_unit_scale(unit, 0.25), scale, "{unit:?}");
    }
    // POINT:UNITS: m, cm, mm, any case; missing or unknown is mm.
    let scale = |units: Option<&[u8]>| {
        let params = units
            .map(|u| {
                vec![param(
                    "POINT",
                    "UNITS",
                    &[u.len() as u8],
                    Data::Char(u.to_vec()),
                )]
            })
            .unwrap_or_default();
        length_scale(&raw_of(header(0, 0, 1, 100.0), params))
    };
    assert_eq!(scale(Some(b"m")), 1.0);
    assert_eq!(scale(Some(b"M ")), 1.0);
    assert_eq!(scale(Some(b"cm")), 0.01);
    assert_eq!(scale(Some(b"CM")), 0.01);
    assert_eq!(scale(Some(b"mm")), 0.001);
    assert_eq!(scale(Some(b"ft")), 0.001);
    assert_eq!(scale(None), 0.001);
}

#[test]
fn moments_in_newton_centimetres_give_the_same_centre_of_pressure() {
    // Rule: a type-2 moment channel in N·cm (ANALOG:UNITS "Ncm", "N.cm", "N cm") is
    // × 0.01 to N·m.
    // Source: by hand: the take-off plate's moment channels (10 to 12) hold N·mm; read
    // with their ANALOG:SCALE 0.1 instead of 1 they are N·cm (the same moment, a tenth of
    // the number), and labelled so the centre of pressure is the N·mm file's to f32
    // rounding of 0.1 (1.5e-8 relative, < 1e-6 m); the forces (channels 7 to 9) are
    // unchanged. Read as N·mm they would move the COP by tens of mm.
    let mm = two_plate_bytes(Vec::new());
    let mut scale = vec![1.0f32; 12];
    scale[9..12].copy_from_slice(&[0.1; 3]);
    let units: Vec<u8> = ["N", "N", "N", "Nmm", "Nmm", "Nmm"]
        .into_iter()
        .chain(["N", "N", "N", "Ncm", "N.cm", "N cm"])
        .flat_map(|u| format!("{u:4}").into_bytes())
        .collect();
    let cm = two_plate_bytes(vec![
        ("ANALOG", "SCALE", vec![12], Data::Float(scale)),
        ("ANALOG", "UNITS", vec![4, 12], Data::Char(units)),
    ]);
    let (a, b) = (read(&mm, &plate(2)).unwrap(), read(&cm, &plate(2)).unwrap());
    assert_eq!(a.fy_n, b.fy_n);
    assert_eq!(a.fx_n, b.fx_n);
    for name in ["cop_x_m", "cop_z_m"] {
        let (ca, cb) = (a.channel(name).unwrap(), b.channel(name).unwrap());
        let worst = ca
            .iter()
            .zip(cb)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(worst < 1e-6, "{name}: {worst} m from the N·mm file");
    }
}

// ---------------------------------------------------------------- plates described

#[test]
fn corners_and_origin_stored_as_signed_integers_read_as_the_same_plate() {
    // Rule: FORCE_PLATFORM:CORNERS and ORIGIN are coordinates, read signed whatever their
    // stored type (only CHANNEL and TYPE, counts, are read unsigned).
    // Source: by hand: the two plates' corners (y from −2707 to −3607 mm and −1805 to
    // −2705 mm) and ORIGIN (4, −6, 69) mm are whole millimetres, so the file storing them
    // as 16-bit integers holds exactly the float file's values and reads the same forces
    // and COP; read unsigned, −2707 would be 62829 mm (62.8 m away) and −6 65530.
    let plates = two_plates(RATE, 1.0, 2);
    let float = file_bytes(&FileLayout::default(), RATE, &plates, None, true, 4);
    let layout = FileLayout {
        geometry_as_int: true,
        ..FileLayout::default()
    };
    let int = file_bytes(&layout, RATE, &plates, None, true, 4);
    let raw = raw::parse(Path::new("int.c3d"), &int).unwrap();
    assert!(
        matches!(&raw.get("FORCE_PLATFORM", "CORNERS").unwrap().data, Data::Int(v) if v.contains(&-3607)),
        "the premise: CORNERS stored as 16-bit integers, negative"
    );
    assert!(matches!(
        &raw.get("FORCE_PLATFORM", "ORIGIN").unwrap().data,
        Data::Int(v) if v[3..6] == [4, -6, 69]
    ));
    let (a, b) = (
        read(&float, &C3dOptions::default()).unwrap(),
        read(&int, &C3dOptions::default()).unwrap(),
    );
    assert_eq!(a.fx_n, b.fx_n);
    assert_eq!(a.fy_n, b.fy_n);
    assert_eq!(a.extra, b.extra, "fz and the COP");
    let c = contents(&int);
    assert_eq!(
        c.plates[1].corners_m[2],
        [600.0 * 0.001, -3607.0 * 0.001, 0.0],
        "corner 3 of plate 2 at (600, −3607, 0) mm"
    );
}

fn describe(raw: &Raw) -> Result<(Vec<PlateDesc>, Option<String>), IoError> {
    describe_plates(Path::new("p.c3d"), raw, 0.001)
}

fn fp(name: &str, dims: &[u8], data: Data) -> Param {
    param("FORCE_PLATFORM", name, dims, data)
}

#[test]
fn a_channel_table_is_as_many_rows_as_its_first_dimension_or_its_values_over_the_plates() {
    // Rule: FORCE_PLATFORM:CHANNEL has dims[0] rows per plate when it has two dimensions
    // (a table may have columns for more plates than USED declares), else its values
    // over the plates.
    // Source: by hand: a 6 × 3 table (18 values, a third plate unused) for 2 plates: rows
    // of 6, plate 2 channels 7–12 (not 18 / 2 = 9 rows, 10–18); a flat list of 12 values:
    // 12 / 2 = 6 rows.
    let channels = |p: Param| -> Vec<Vec<usize>> {
        describe(&plates_raw(vec![p], &[]))
            .unwrap()
            .0
            .into_iter()
            .map(|d| d.channels)
            .collect()
    };
    let table = fp("CHANNEL", &[6, 3], Data::Int((1..=18).collect()));
    assert_eq!(
        channels(table),
        vec![vec![1, 2, 3, 4, 5, 6], vec![7, 8, 9, 10, 11, 12]]
    );
    let flat = fp("CHANNEL", &[12], Data::Int((1..=12).collect()));
    assert_eq!(
        channels(flat),
        vec![vec![1, 2, 3, 4, 5, 6], vec![7, 8, 9, 10, 11, 12]]
    );
}

#[test]
fn a_channel_table_as_wide_as_the_types_is_not_repaired() {
    // Rule: the in-order repair applies only when a plate's type needs more channels than
    // the table's rows; 6 rows for type-2 plates (6 channels) are enough: no note.
    let (plates, note) = describe(&plates_raw(Vec::new(), &[])).unwrap();
    assert_eq!(note, None, "6 rows are what TYPE 2 needs");
    assert_eq!(plates[1].channels, vec![7, 8, 9, 10, 11, 12]);
    // 4 rows numbered 1 to 8: repaired, the note in full.
    let short = fp("CHANNEL", &[4, 2], Data::Int((1..=8).collect()));
    let (_, note) = describe(&plates_raw(vec![short], &[])).unwrap();
    assert_eq!(
        note.as_deref(),
        Some(
            "FORCE_PLATFORM:CHANNEL has 4 rows, fewer than the plates' types need, and numbers the channels 1 to 8: read as the plates' channels in order (plate 1: 1–6, plate 2: 7–12), 12 of the 12 of ANALOG:USED"
        ),
        "4 rows × 2 plates = channels 1 to 8"
    );
}

#[test]
fn a_type_or_channel_that_is_not_a_whole_number_is_none() {
    // Rule: FORCE_PLATFORM:TYPE is a whole number from 1 to 255, else 0 (no type);
    // a CHANNEL that is not a whole number ≥ 0 is 0 (no channel).
    // Source: by hand: TYPE 2.5 and 256 (floats): 0 and 0; CHANNEL 2.5: 0.
    let types = fp("TYPE", &[2], Data::Float(vec![2.5, 256.0]));
    let (plates, _) = describe(&plates_raw(vec![types], &[])).unwrap();
    assert_eq!((plates[0].plate_type, plates[1].plate_type), (0, 0));
    let types = fp("TYPE", &[2], Data::Float(vec![1.0, 255.0]));
    let (plates, _) = describe(&plates_raw(vec![types], &[])).unwrap();
    assert_eq!((plates[0].plate_type, plates[1].plate_type), (1, 255));
    let mut ch: Vec<f32> = (1..=12).map(|c| c as f32).collect();
    ch[1] = 2.5;
    let channel = fp("CHANNEL", &[6, 2], Data::Float(ch));
    let (plates, _) = describe(&plates_raw(vec![channel], &[])).unwrap();
    assert_eq!(plates[0].channels, vec![1, 0, 3, 4, 5, 6]);
}

#[test]
fn an_origin_missing_or_too_short_is_zero_and_a_missing_type_corners_or_channel_an_error() {
    // Rule: FORCE_PLATFORM:ORIGIN is optional: missing, or with fewer than 3 values a
    // plate, every plate's is (0, 0, 0); TYPE, CORNERS and CHANNEL are required, each
    // named when missing.
    // Source: by hand: the full ORIGIN is (1, 2, 3) and (4, 5, 6) mm = (0.004, 0.005,
    // 0.006) m for plate 2.
    let (plates, _) = describe(&plates_raw(Vec::new(), &[])).unwrap();
    assert_eq!(plates[1].origin, [4.0 * 0.001, 5.0 * 0.001, 6.0 * 0.001]);
    let (plates, _) = describe(&plates_raw(Vec::new(), &["ORIGIN"])).unwrap();
    assert_eq!(plates[1].origin, [0.0; 3], "no ORIGIN");
    let short = fp("ORIGIN", &[3], Data::Float(vec![1.0, 2.0, 3.0]));
    let (plates, _) = describe(&plates_raw(vec![short], &[])).unwrap();
    assert_eq!(
        (plates[0].origin, plates[1].origin),
        ([0.0; 3], [0.0; 3]),
        "3 values for 2 plates"
    );
    for name in ["TYPE", "CORNERS", "CHANNEL"] {
        let err = describe(&plates_raw(Vec::new(), &[name])).unwrap_err();
        assert!(
            err.to_string().contains(&format!(
                "FORCE_PLATFORM:USED declares 2 plates but FORCE_PLATFORM:{name} is missing"
            )),
            "{err}"
        );
    }
}

// ---------------------------------------------------------------- sign and load

#[test]
fn a_plate_whose_vertical_impulse_is_exactly_0_keeps_its_sign() {
    // Rule: the force is turned round (to the force on the athlete) only when its vertical
    // impulse is below 0; an impulse of exactly 0 keeps it.
    // Source: by hand: the vertical lab force 200, −100, −100 N four times (exact in f32):
    // Σ = 0, impulse 0 N·s: kept, so the listing's peak is +200 N and the trial's vertical
    // force the samples as written (turned round: −200, +100, +100 N, peak 100 N).
    let v: Vec<f64> = [200.0, -100.0, -100.0].repeat(4);
    let bytes = bytes_of(&[dorn_plate(vertical(&v))], Vec::new());
    assert_eq!(
        contents(&bytes).plates[0].load,
        PlateLoad::Carries {
            peak_vertical_n: 200.0
        }
    );
    let trial = read(&bytes, &C3dOptions::default()).unwrap();
    assert_eq!(trial.fy_n, v);
}

#[test]
fn a_plate_carries_a_load_from_100_newtons_on() {
    // Rule: a plate whose largest |force| is below UNLOADED_MAX_N = 100 N carries no load;
    // 100 N itself is a load.
    // Source: by hand: 12 samples of a constant vertical 100 N, and of 99.5 N (exact in
    // f32), horizontal 0.
    let at = |f: f64| bytes_of(&[dorn_plate(vertical(&[f; 12]))], Vec::new());
    assert_eq!(
        contents(&at(100.0)).plates[0].load,
        PlateLoad::Carries {
            peak_vertical_n: 100.0
        }
    );
    assert_eq!(
        contents(&at(99.5)).plates[0].load,
        PlateLoad::NoLoad { peak_n: 99.5 }
    );
    let trial = read(&at(100.0), &C3dOptions::default()).unwrap();
    assert_eq!(trial.fy_n, vec![100.0; 12]);
    let err = read(&at(99.5), &C3dOptions::default()).unwrap_err();
    assert!(
        matches!(err, IoError::C3dUnloadedPlate { plate: 1, peak_n, .. } if peak_n == 99.5),
        "{err}"
    );
    assert!(
        err.to_string().contains(
            "the file's only plate carries no load: check that the take-off is on this plate"
        ),
        "{err}"
    );
}

#[test]
fn two_readable_plates_without_a_load_are_both_named() {
    // Rule: when no plate was asked for and every plate can be read but none carries a
    // load, the message says so of all of them (no plate is unreadable).
    // Source: by hand: two_plates with the take-off removed: two idle plates.
    let mut plates = two_plates(RATE, 1.0, 2);
    plates[1].grf_lab.iter_mut().for_each(|g| *g = [0.0; 3]);
    plates[1].tz = 0.0;
    let bytes = file_bytes(&FileLayout::default(), RATE, &plates, None, true, 4);
    let err = read(&bytes, &C3dOptions::default()).unwrap_err();
    assert!(
        err.to_string().contains(
            "none of the 2 plates carries a load: check that the force-plate channels were recorded and exported"
        ),
        "{err}"
    );
}

#[test]
fn a_trial_needs_min_rows_samples() {
    // Rule: a trial needs at least MIN_ROWS = 10 analog samples.
    // Source: by hand: 10 samples of 500 N are read; 9 are too few, named with the count.
    assert_eq!(MIN_ROWS, 10);
    let at = |n: usize| bytes_of(&[dorn_plate(vertical(&vec![500.0; n]))], Vec::new());
    assert_eq!(read(&at(10), &C3dOptions::default()).unwrap().len(), 10);
    let err = read(&at(9), &C3dOptions::default()).unwrap_err();
    assert!(
        matches!(
            err,
            IoError::TooFewRows {
                rows: 9,
                min: 10,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn a_file_of_no_frames_ending_with_its_parameter_section_is_listed() {
    // Rule: a file that ends exactly at the end of its parameter section is whole; with
    // 0 frames it has nothing to read, which is no truncation: it is listed (0 frames,
    // none missing, a plate unreadable for want of samples), and read as too few rows.
    // Source: by hand: one type-2 plate, 0 samples: the header and 2 parameter blocks
    // (1536 bytes); without FORCE_PLATFORM's plates its parameters fit one block: 1024
    // bytes, the header and the first parameter block exactly.
    let plates = [dorn_plate(Vec::new())];
    let bytes = file_bytes(&FileLayout::default(), RATE, &plates, None, true, 1);
    assert_eq!((bytes.len(), bytes[512 + 2]), (1536, 2), "the premise");
    let c = contents(&bytes);
    assert_eq!((c.frames, c.frames_missing), (0, 0));
    assert_eq!((c.analog_channels, c.analog_samples), (6, 0));
    assert_eq!(c.plates.len(), 1);
    assert_eq!(
        c.plates[0].load,
        PlateLoad::Unreadable {
            reason: format!(
                "only 0 data rows; a trial needs at least {MIN_ROWS} samples (a take-off at 300 Hz has about 40)"
            )
        }
    );
    let err = read(&bytes, &C3dOptions::default()).unwrap_err();
    assert!(matches!(err, IoError::TooFewRows { rows: 0, .. }), "{err}");
    let bytes = file_bytes(&FileLayout::default(), RATE, &plates, None, false, 1);
    assert_eq!(
        (bytes.len(), bytes[512 + 2]),
        (1024, 1),
        "the premise: the header and one parameter block"
    );
    let c = contents(&bytes);
    assert_eq!((c.frames, c.frames_missing, c.analog_channels), (0, 0, 6));
    assert!(c.plates.is_empty());
    let err = read(&bytes, &C3dOptions::default()).unwrap_err();
    assert!(matches!(err, IoError::C3dNoForcePlate { .. }), "{err}");
}

#[test]
fn a_parameter_section_longer_than_its_block_count_is_read_up_to_the_data() {
    // Rule: when byte 2 of the parameter section says fewer blocks (0 or 1) than the
    // parameters take, the section runs up to the data section the header names
    // (512 × (data block − 1)).
    // Source: by hand: two_plates' parameters take 2 or more blocks (asserted) and
    // PROCESSING:BODYMASS 72.5 kg is written last; with byte 2 set to 1 or 0, every
    // parameter is still read, without a note of damage, and the trial is the same.
    let bytes = file_bytes(
        &FileLayout::default(),
        RATE,
        &two_plates(RATE, 1.0, 2),
        Some(72.5),
        true,
        4,
    );
    assert!(
        bytes[514] >= 2,
        "the premise: a section of 2 or more blocks"
    );
    let whole = raw::parse(Path::new("b.c3d"), &bytes).unwrap();
    let expected = read(&bytes, &C3dOptions::default()).unwrap();
    for says in [1u8, 0] {
        let mut b = bytes.clone();
        b[514] = says;
        let raw = raw::parse(Path::new("b.c3d"), &b).unwrap();
        assert_eq!(raw.params.len(), whole.params.len(), "byte 2 = {says}");
        assert!(raw.notes.is_empty(), "{:?}", raw.notes);
        let trial = read(&b, &C3dOptions::default()).unwrap();
        assert_eq!(trial.fy_n, expected.fy_n);
        assert_eq!(trial.meta.mass_kg, Some(72.5), "byte 2 = {says}");
    }
}

#[test]
fn a_file_with_plates_but_no_analog_channels_says_so() {
    // Rule: FORCE_PLATFORM plates need analog samples; ANALOG:USED 0 is refused, naming
    // the plates (one plate, several plates) and both counts.
    // Source: by hand: ANALOG:USED set to 0 in files whose header holds 6 × 1 (one plate)
    // and 12 × 4 (two plates) analog samples a frame.
    let none = || vec![("ANALOG", "USED", Vec::new(), Data::Int(vec![0]))];
    let one = bytes_of(&[dorn_plate(vertical(&[500.0; 12]))], none());
    let err = read(&one, &C3dOptions::default()).unwrap_err();
    assert!(
        err.to_string().contains(
            "FORCE_PLATFORM describes 1 force plate but the file holds no analog samples (ANALOG:USED 0, 6 analog samples per frame in the header), so there are no forces to read"
        ),
        "{err}"
    );
    let err = read(&two_plate_bytes(none()), &C3dOptions::default()).unwrap_err();
    assert!(
        err.to_string().contains(
            "FORCE_PLATFORM describes 2 force plates but the file holds no analog samples (ANALOG:USED 0, 48 analog samples per frame"
        ),
        "{err}"
    );
}

#[test]
fn an_analog_rate_that_cannot_be_derived_is_named() {
    // Rule: ANALOG:RATE below 0 Hz with no frame rate to replace it is refused, naming its
    // value; a missing ANALOG:RATE without a frame rate is called missing.
    // Source: by hand: a file with a frame rate of 0 and ANALOG:RATE −5 Hz; the same with
    // ANALOG:RATE renamed (to RATX) in place.
    let layout = FileLayout {
        no_frame_rate: true,
        extra: vec![("ANALOG", "RATE", Vec::new(), Data::Float(vec![-5.0]))],
        ..FileLayout::default()
    };
    let bytes = file_bytes(&layout, RATE, &two_plates(RATE, 1.0, 2), None, true, 4);
    let err = read(&bytes, &C3dOptions::default()).unwrap_err();
    assert!(
        err.to_string()
            .contains("ANALOG:RATE is -5 Hz; give ANALOG:RATE, the rate the plate was sampled at"),
        "{err}"
    );
    let layout = FileLayout {
        no_frame_rate: true,
        ..FileLayout::default()
    };
    let mut bytes = file_bytes(&layout, RATE, &two_plates(RATE, 1.0, 2), None, true, 4);
    let raw = raw::parse(Path::new("r.c3d"), &bytes).unwrap();
    // The record: name length, id, "RATE", offset (2), type, 0 dimensions, the data.
    let name = raw.get("ANALOG", "RATE").unwrap().data_offset - 8;
    assert_eq!(&bytes[name..name + 4], b"RATE");
    bytes[name + 3] = b'X';
    let err = read(&bytes, &C3dOptions::default()).unwrap_err();
    assert!(
        err.to_string().contains(
            "ANALOG:RATE is missing and the header gives no frame rate to derive it from"
        ),
        "{err}"
    );
}

// ---------------------------------------------------------------- ZERO

/// The trial of one plate of vertical force `v` (N, 1 or 4 samples a frame) with
/// FORCE_PLATFORM:ZERO = `zero`.
fn zeroed(v: &[f64], per_frame: usize, zero: [i16; 2]) -> Trial {
    let layout = FileLayout {
        extra: vec![("FORCE_PLATFORM", "ZERO", vec![2], Data::Int(zero.to_vec()))],
        ..FileLayout::default()
    };
    let bytes = file_bytes(
        &layout,
        RATE,
        &[dorn_plate(vertical(v))],
        None,
        true,
        per_frame,
    );
    read(&bytes, &C3dOptions::default()).unwrap()
}

#[test]
fn force_platform_zero_counts_frames_from_1_and_may_be_one_frame() {
    // Rule: FORCE_PLATFORM:ZERO [first, last] names frames from 1; [1, 2] is the first
    // two frames, [3, 3] the third alone.
    // Source: by hand, one sample a frame: 40, 40, 60, then 1000 N (12 samples). [1, 2]:
    // baseline 40 N, the 1000 N read as 960; [3, 3]: baseline 60 N, read as 940.
    let mut v = vec![40.0, 40.0, 60.0];
    v.extend([1000.0; 9]);
    assert_eq!(zeroed(&v, 1, [1, 2]).fy_n[5], 960.0, "frames 1 and 2: 40 N");
    assert_eq!(zeroed(&v, 1, [3, 3]).fy_n[5], 940.0, "frame 3: 60 N");
    assert_eq!(
        zeroed(&v, 1, [3, 3]).fy_n[..3],
        [-20.0, -20.0, 0.0],
        "every sample less 60 N"
    );
}

#[test]
fn a_zero_window_at_half_the_peak_is_subtracted_and_above_it_is_not() {
    // Rule: ZERO's baseline is subtracted unless the plate carries more than half its
    // peak vertical force over the window (a standing athlete), noted with the plate,
    // the force and the frames.
    // Source: by hand, 4 samples a frame, 20 samples: frames 2 and 3 (samples 4 to 11) at
    // 500 N (exactly half the 1000 N elsewhere): subtracted, 1000 → 500 N; at 800 N:
    // kept, the note "plate 1 carries 800 N over … (2–3)".
    let with = |window: f64| {
        let mut v = vec![1000.0; 20];
        v[4..12].iter_mut().for_each(|f| *f = window);
        zeroed(&v, 4, [2, 3])
    };
    let half = with(500.0);
    let notes = |t: &Trial| -> Vec<TrialWarning> {
        t.warnings
            .iter()
            .filter(|w| matches!(w, TrialWarning::C3dNote { .. }))
            .cloned()
            .collect()
    };
    assert_eq!(half.fy_n[0], 500.0, "1000 − 500 N");
    assert_eq!(notes(&half), Vec::new());
    let loaded = with(800.0);
    assert_eq!(loaded.fy_n[0], 1000.0, "not zeroed");
    assert_eq!(
        notes(&loaded),
        vec![TrialWarning::C3dNote {
            note: "plate 1 carries 800 N over the frames FORCE_PLATFORM:ZERO names for its baseline (2–3), so that baseline is not subtracted".to_string()
        }]
    );
}

// ---------------------------------------------------------------- COP threshold

#[test]
fn the_centre_of_pressure_is_defined_from_10_newtons_on() {
    // Rule: the COP is defined where |Fz| ≥ COP_MIN_FZ_N = 10 N (type 1 from its COP
    // channels, type 2 from its moments), else the plate centre.
    // Source: by hand: the COP written 0.05 m along lab x and 0.1 m along lab y from the
    // centre (0.3, −3.157) m, at (0.35, −3.057) m; 10 samples of 500 N, then 10 N (COP
    // defined) and 9.5 N (the centre). Travel +Y: cop_x_m is lab y, cop_z_m lab x.
    for plate_type in [1u8, 2] {
        let mut v = vec![500.0; 10];
        v.extend([10.0, 9.5]);
        let mut p = dorn_plate(vertical(&v));
        p.plate_type = plate_type;
        p.cop_lab = vec![[0.35, -3.057, 0.0]; v.len()];
        let bytes = bytes_of(&[p], Vec::new());
        let options = C3dOptions {
            plate: None,
            travel: Some(TravelDirection::PlusY),
        };
        let t = read(&bytes, &options).unwrap();
        let (x, z) = (t.channel("cop_x_m").unwrap(), t.channel("cop_z_m").unwrap());
        assert!(
            (x[10] + 3.057).abs() < 1e-9 && (z[10] - 0.35).abs() < 1e-9,
            "TYPE {plate_type}: 10 N, the COP ({}, {})",
            x[10],
            z[10]
        );
        assert_eq!(
            (x[11], z[11]),
            (-3.157, 0.3),
            "TYPE {plate_type}: 9.5 N, the centre"
        );
    }
}

// ---------------------------------------------------------------- body mass

#[test]
fn a_body_mass_of_0_or_below_is_none() {
    // Rule: PROCESSING:BODYMASS is a mass only when finite and above 0 kg.
    for m in [0.0f32, -5.0, f32::INFINITY] {
        let bytes = file_bytes(
            &FileLayout::default(),
            RATE,
            &two_plates(RATE, 1.0, 2),
            Some(m),
            true,
            4,
        );
        let trial = read(&bytes, &C3dOptions::default()).unwrap();
        assert_eq!(trial.meta.mass_kg, None, "{m} kg");
        assert!(
            !trial.meta.source.as_deref().unwrap().contains("body mass"),
            "{m} kg"
        );
        assert_eq!(contents(&bytes).body_mass, None, "{m} kg");
    }
}

// ---------------------------------------------------------------- the listing

#[test]
fn the_listing_names_the_manufacturer_and_each_plates_channel_labels() {
    // Rule: the listing's manufacturer is "COMPANY, SOFTWARE" (MANUFACTURER), or the one
    // that is given and not empty; each plate lists ANALOG:LABELS of its channels.
    // Source: by hand: testfile labels channel c (from 1) "CH{c − 1}": plate 2's channels
    // 7 to 12 are CH6 to CH11.
    let text = |s: &str| Data::Char(s.as_bytes().to_vec());
    let c = contents(&two_plate_bytes(vec![
        ("MANUFACTURER", "COMPANY", vec![5], text("Vicon")),
        ("MANUFACTURER", "SOFTWARE", vec![10], text("Nexus 2.12")),
    ]));
    assert_eq!(c.manufacturer.as_deref(), Some("Vicon, Nexus 2.12"));
    assert_eq!(
        c.plates[1].labels,
        ["CH6", "CH7", "CH8", "CH9", "CH10", "CH11"]
    );
    let c = contents(&two_plate_bytes(vec![
        ("MANUFACTURER", "COMPANY", vec![1], text(" ")),
        ("MANUFACTURER", "SOFTWARE", vec![10], text("Nexus 2.12")),
    ]));
    assert_eq!(
        c.manufacturer.as_deref(),
        Some("Nexus 2.12"),
        "an empty COMPANY is none"
    );
    assert_eq!(contents(&two_plate_bytes(Vec::new())).manufacturer, None);
}

// ---------------------------------------------------------------- messages

#[test]
fn a_sample_that_is_not_a_number_is_named_by_sample_and_plate() {
    // Rule: a force sample that is not finite is refused, named by its sample (from 1)
    // and plate.
    // Source: by hand: plate 2's Fz (channel 9, index 8 of 12) at sample index 4 set to
    // NaN: "sample 5 of plate 2".
    let mut bytes = two_plate_bytes(Vec::new());
    let at = sample_at(&bytes, 12, 4, 8);
    bytes[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    let err = read(&bytes, &plate(2)).unwrap_err();
    assert!(
        err.to_string()
            .contains("sample 5 of plate 2 is not a finite number"),
        "{err}"
    );
}

#[test]
fn an_impossible_force_is_named_by_column_plate_sample_and_time() {
    // Rule: a force no plate measures is named by its column, plate and sample (from 1)
    // at index / rate seconds; above MAX_FORCE_N = 50 kN the fix points at the scales,
    // a spike below it keeps the general fix.
    // Source: by hand: plate 2's Fz channel at sample index 100 set to −60 kN (the plate's
    // z points down: +60 kN up on the athlete): "fy_N, plate 2, sample 101", at 100 / 1000
    // = 0.1 s; at sample index 10 of the flight (0 N around) −20 kN: a spike, not a scale.
    let mut bytes = two_plate_bytes(Vec::new());
    let at = sample_at(&bytes, 12, 100, 8);
    bytes[at..at + 4].copy_from_slice(&(-60_000.0f32).to_le_bytes());
    let msg = read(&bytes, &C3dOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("column fy_N, plate 2, sample 101: 60000.0 N at 0.1 s is above 50 kN"),
        "{msg}"
    );
    assert!(
        msg.contains("ANALOG:GEN_SCALE (here 1e0, usually 1)"),
        "{msg}"
    );
    let mut bytes = two_plate_bytes(Vec::new());
    let at = sample_at(&bytes, 12, 10, 8);
    bytes[at..at + 4].copy_from_slice(&(-20_000.0f32).to_le_bytes());
    let msg = read(&bytes, &C3dOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("column fy_N, plate 2, sample 11: 20000.0 N at 0.01 s is more than 50 times its neighbours"),
        "{msg}"
    );
    assert!(!msg.contains("GEN_SCALE"), "a spike is no scale: {msg}");
}

#[test]
fn corners_that_span_no_plane_are_named_by_plate() {
    // Rule: a plate whose CORNERS span no plane is refused by its number.
    // Source: by hand: plate 2's twelve corner coordinates set to 0.
    let corners: Vec<f32> = dorn_corners(902.0)
        .iter()
        .flatten()
        .map(|&v| v as f32)
        .chain([0.0; 12])
        .collect();
    let bytes = two_plate_bytes(vec![(
        "FORCE_PLATFORM",
        "CORNERS",
        vec![3, 4, 2],
        Data::Float(corners),
    )]);
    let err = read(&bytes, &plate(2)).unwrap_err();
    assert!(
        err.to_string()
            .contains("FORCE_PLATFORM:CORNERS of plate 2 do not span a plane"),
        "{err}"
    );
}

#[test]
fn a_plate_with_fewer_channels_than_its_type_is_named() {
    // Rule: a plate whose CHANNEL column is shorter than its type needs (and cannot be
    // read in order) is refused, naming the plate, its type and both counts.
    // Source: by hand: a 4-row CHANNEL table 1–4, 9–12 (not in order): plate 2 of TYPE 2
    // needs 6 channels and has 4.
    let bytes = two_plate_bytes(vec![(
        "FORCE_PLATFORM",
        "CHANNEL",
        vec![4, 2],
        Data::Int(vec![1, 2, 3, 4, 9, 10, 11, 12]),
    )]);
    let err = read(&bytes, &plate(2)).unwrap_err();
    assert!(
        err.to_string()
            .contains("plate 2 is TYPE 2 (6 channels) but FORCE_PLATFORM:CHANNEL gives it 4"),
        "{err}"
    );
}

// ---------------------------------------------------------------- travel

#[test]
fn each_travel_direction_reads_back_from_its_name() {
    // Rule: the six directions are written +X … −Z and parsed back (any case, "+"
    // optional); each is its lab axis (0, 1, 2) with its sign.
    use TravelDirection::*;
    for (d, name, axis, v) in [
        (PlusX, "+X", 0, [1.0, 0.0, 0.0]),
        (MinusX, "-X", 0, [-1.0, 0.0, 0.0]),
        (PlusY, "+Y", 1, [0.0, 1.0, 0.0]),
        (MinusY, "-Y", 1, [0.0, -1.0, 0.0]),
        (PlusZ, "+Z", 2, [0.0, 0.0, 1.0]),
        (MinusZ, "-Z", 2, [0.0, 0.0, -1.0]),
    ] {
        assert_eq!(d.to_string(), name);
        assert_eq!(name.parse::<TravelDirection>(), Ok(d), "{name}");
        assert_eq!(
            name.to_lowercase().parse::<TravelDirection>(),
            Ok(d),
            "{name}"
        );
        assert_eq!(d.axis(), axis, "{name}");
        assert_eq!(d.vector(), v, "{name}");
        assert_eq!(TravelDirection::from_axis(axis, v[axis] > 0.0), d);
    }
    assert_eq!("z".parse::<TravelDirection>(), Ok(PlusZ));
    assert_eq!(
        "w".parse::<TravelDirection>(),
        Err("\"w\" is not a lab direction; use +x, -x, +y, -y, +z or -z".to_string())
    );
}

/// The direction of travel the forces `force` (lab, Z up) tell.
fn travel_of(force: Vec<V3>) -> TravelDirection {
    let n = force.len();
    travel_from_forces(&PlateLab {
        force,
        cop: vec![None; n],
        centre: [0.0; 3],
        up: 2,
        zero_note: None,
    })
}

#[test]
fn the_contact_for_the_travel_is_above_a_fifth_of_the_peak_not_at_it() {
    // Rule: the contact is where F_up > 0.2 × its peak (strictly).
    // Source: by hand: peak 2000 N, 0.2 × 2000 = 400 N exactly (asserted). A first sample
    // at exactly 400 N up with 1000 N along +X, then 10 samples at 2000 N with −100 N
    // along Y for 5, +100 N for 5. Contact: the 10: Σ Y² = 1e5 N² > Σ X² = 0, the first
    // half brakes (−500 N): +Y. With the 400 N sample, Σ X² = 1e6 would win and its
    // first half push +X: −X.
    assert_eq!(0.2 * 2000.0, 400.0);
    let mut force = vec![[1000.0, 0.0, 400.0]];
    force.extend((0..10).map(|i| [0.0, if i < 5 { -100.0 } else { 100.0 }, 2000.0]));
    assert_eq!(travel_of(force), TravelDirection::PlusY);
}

#[test]
fn of_equal_horizontal_forces_the_first_axis_is_the_travel() {
    // Rule: the travel axis is the horizontal lab axis with the larger Σ F² over the
    // contact; of equals, the first (X of X and Y).
    // Source: by hand: 4 contact samples at 2000 N, X −300, −300, +300, +300 and Y +300,
    // +300, −300, −300 N: Σ X² = Σ Y² = 360 000 N²: X, braking first (−600 N): +X (Y
    // would give −Y).
    let x = [-300.0, -300.0, 300.0, 300.0];
    let force: Vec<V3> = x.iter().map(|&f| [f, -f, 2000.0]).collect();
    assert_eq!(travel_of(force), TravelDirection::PlusX);
}

#[test]
fn the_first_half_of_the_contact_tells_the_sign_of_the_travel() {
    // Rule: the travel is signed so that the first half of the contact (its first
    // len / 2 samples) brakes: Σ F ≤ 0 there is travel along +axis, Σ F > 0 along −axis.
    // Source: by hand, 4 contact samples at 2000 N along Y: +300, +300, −100, −100 N:
    // the first two sum +600 N, pushing +Y: the athlete runs −Y. +100, −100, +300, +300:
    // the first two sum exactly 0: +Y.
    let along_y = |y: [f64; 4]| travel_of(y.iter().map(|&f| [0.0, f, 2000.0]).collect());
    assert_eq!(
        along_y([300.0, 300.0, -100.0, -100.0]),
        TravelDirection::MinusY
    );
    assert_eq!(
        along_y([100.0, -100.0, 300.0, 300.0]),
        TravelDirection::PlusY,
        "a first half summing to exactly 0 N is no push: +Y"
    );
}

#[test]
fn the_markers_median_move_is_the_upper_middle_of_an_even_count() {
    // Rule: the markers' displacement along an axis is their median, m[len / 2] of the
    // sorted moves (for 4 markers the third).
    // Source: by hand: 4 markers moving 0.1, 0.2, 0.6 and 0.7 m along Y: median 0.6 m
    // ≥ 0.5 m: +Y (the first, 0.1 m, would tell nothing).
    let frames = Frames {
        analog: Vec::new(),
        analog_rate_hz: 0.0,
        per_frame: 0,
        frames_read: 0,
        frames_expected: 0,
        marker_moves: [0.7, 0.1, 0.6, 0.2]
            .iter()
            .map(|&y| Some([0.0, y, 0.0]))
            .collect(),
        notes: Vec::new(),
    };
    assert_eq!(
        travel_from_markers(&frames, 2, 1.0),
        Some(TravelDirection::PlusY)
    );
}

#[test]
fn the_vertical_impulse_is_the_sum_of_the_up_forces_times_the_sample_interval() {
    // Rule: ∫ F_up dt = Σ F_up / rate, N·s.
    // Source: by hand: 1000, 2000, 3000 N up (lab Y up here, with X and Z forces that do
    // not count) at 1000 Hz: 6000 / 1000 = 6 N·s.
    let lab = PlateLab {
        force: vec![
            [50.0, 1000.0, 7.0],
            [50.0, 2000.0, 7.0],
            [50.0, 3000.0, 7.0],
        ],
        cop: vec![None; 3],
        centre: [0.0; 3],
        up: 1,
        zero_note: None,
    };
    assert!((vertical_impulse(&lab, 1000.0) - 6.0).abs() < 1e-12);
}

#[test]
fn type_1_cop_channels_in_cm_or_m_are_read_in_their_own_unit() {
    // Rule: a type-1 plate's COP channels (4 and 5) are in their own ANALOG:UNITS (mm,
    // cm or m), whatever POINT:UNITS says (mm here).
    // Source: by hand: the take-off plate's COP channels (10 and 11) hold mm; read with
    // ANALOG:SCALE 0.1 they are cm, with 0.001 m (the same position, other numbers), and
    // labelled so the COP is the mm file's to the f32 rounding of the scale (< 1e-6 m);
    // read as N·(POINT:UNITS) or as mm they would be 10 or 1000 times too near the centre.
    let plates = two_plates(RATE, 1.0, 1);
    let layout = |extra| FileLayout {
        extra,
        ..FileLayout::default()
    };
    let mm = read(
        &file_bytes(&layout(Vec::new()), RATE, &plates, None, true, 4),
        &plate(2),
    )
    .unwrap();
    for (unit, scale) in [("cm", 0.1f32), ("m", 0.001)] {
        let mut scales = vec![1.0f32; 12];
        scales[9..11].copy_from_slice(&[scale; 2]);
        let units: Vec<u8> = [
            "N", "N", "N", "mm", "mm", "Nmm", "N", "N", "N", unit, unit, "Nmm",
        ]
        .into_iter()
        .flat_map(|u| format!("{u:4}").into_bytes())
        .collect();
        let extra = vec![
            ("ANALOG", "SCALE", vec![12], Data::Float(scales)),
            ("ANALOG", "UNITS", vec![4, 12], Data::Char(units)),
        ];
        let t = read(
            &file_bytes(&layout(extra), RATE, &plates, None, true, 4),
            &plate(2),
        )
        .unwrap();
        assert_eq!(t.fy_n, mm.fy_n, "{unit}");
        for name in ["cop_x_m", "cop_z_m"] {
            let worst = t
                .channel(name)
                .unwrap()
                .iter()
                .zip(mm.channel(name).unwrap())
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(worst < 1e-6, "{unit}: {name} {worst} m from the mm file");
        }
    }
}

#[test]
fn a_channel_table_in_order_only_in_part_is_not_repaired() {
    // Rule: the in-order repair needs every value of the table's rows × plates to be
    // 1, 2, 3, …
    // Source: by hand: a 4-row table for 2 plates (8 values) reading 1 to 6, then 9, 10:
    // the seventh is 9, not 7: no repair, the table as it is (the first 4 + 2 = 6 values
    // alone would look in order).
    let short = fp("CHANNEL", &[4, 2], Data::Int(vec![1, 2, 3, 4, 5, 6, 9, 10]));
    let (plates, note) = describe(&plates_raw(vec![short], &[])).unwrap();
    assert_eq!(note, None);
    assert_eq!(
        (plates[0].channels.clone(), plates[1].channels.clone()),
        (vec![1, 2, 3, 4], vec![5, 6, 9, 10])
    );
}

#[test]
fn a_converted_plate_reports_its_number_samples_peak_and_contact() {
    // Rule: `convert_c3d_plate` writes the chosen plate as a CSV and reports it: its
    // number (from 1) and type, the samples and rate, the largest vertical force on the
    // athlete and the contact; an existing CSV is replaced only when allowed.
    // Source: by hand: two_plates at 1 kHz: 252 samples, the take-off on plate 2 (the
    // largest impulse), a half sine peaking at 2400 N (its sample at 125 ms is the top,
    // exact in f32) over the 150 ms from 50 ms.
    let dir = tempfile::tempdir().unwrap();
    let c3d = dir.path().join("jump.c3d");
    std::fs::write(&c3d, two_plate_bytes(Vec::new())).unwrap();
    let out = dir.path().join("jump.csv");
    let done = convert_c3d_plate(&c3d, &C3dOptions::default(), &out, false).unwrap();
    assert_eq!((done.plate, done.plate_type), (2, 2));
    assert_eq!((done.samples, done.rate_hz), (252, RATE));
    assert!(
        (done.peak_vertical_n - 2400.0).abs() < 1e-3,
        "{}",
        done.peak_vertical_n
    );
    let [on, off] = done.contact_s.expect("a contact");
    assert!((off - on - 0.15).abs() < 2e-3, "{on} to {off} s");
    assert_eq!(done.no_contact, None);
    assert!(
        done.source
            .contains("plate 2 of 2 (TYPE 2, the largest vertical impulse)"),
        "{}",
        done.source
    );
    let csv = std::fs::read_to_string(&out).unwrap();
    assert_eq!(csv.lines().count(), 1 + 252, "a header and every sample");
    let err = convert_c3d_plate(&c3d, &plate(2), &out, false).unwrap_err();
    assert!(matches!(err, IoError::AlreadyExists { .. }), "{err}");
    let again = convert_c3d_plate(&c3d, &plate(2), &out, true).unwrap();
    assert_eq!(again.plate, 2, "replaced when allowed");
}

#[test]
fn a_plate_in_a_lab_with_y_up_gives_the_same_trial_as_with_z_up() {
    // Rule: the lab's vertical is the plate normal's largest component, whichever axis
    // it is, and the COP is placed at the plate's centre in all three lab coordinates.
    // Source: by hand: the same take-off written twice, once in a Z-up lab and once
    // turned by −90° about X, (x, y, z) → (x, z, −y) (a rotation: the same trial), so
    // that Y is up and the plate's centre lies at z = 3.157 m. Forces and COP along the
    // travel and to the right are the same (to the f32 storage, < 1e-3); placing the
    // COP without the centre's z would move it 2 × 3.157 m to the side.
    let turn = |v: V3| [v[0], v[2], -v[1]];
    let (grf, cop) =
        super::testfile::contact(RATE, 0.05, 0.15, 0.05, [1.0, 0.0, 0.0], [0.33, -3.157, 0.0]);
    let z_up = PlateSpec {
        plate_type: 2,
        corners: dorn_corners(0.0),
        origin: [4.0, -6.0, 69.0],
        grf_lab: grf,
        cop_lab: cop,
        tz: 0.0,
        sign: 1.0,
    };
    let y_up = PlateSpec {
        corners: z_up.corners.map(turn),
        grf_lab: z_up.grf_lab.iter().copied().map(turn).collect(),
        cop_lab: z_up.cop_lab.iter().copied().map(turn).collect(),
        ..z_up.clone()
    };
    let a = read(&bytes_of(&[z_up], Vec::new()), &C3dOptions::default()).unwrap();
    let b = read(&bytes_of(&[y_up], Vec::new()), &C3dOptions::default()).unwrap();
    for name in ["fx_N", "fy_N", "fz_N", "cop_x_m", "cop_z_m"] {
        let (u, v) = (a.channel(name).unwrap(), b.channel(name).unwrap());
        let worst = u
            .iter()
            .zip(v)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-3, "{name}: {worst}");
    }
    let lateral = b.channel("cop_z_m").unwrap();
    assert!(lateral.iter().all(|z| z.abs() > 3.0), "{:?}", &lateral[..3]);
}
