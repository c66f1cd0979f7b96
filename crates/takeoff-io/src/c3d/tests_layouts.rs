//! Synthetic files of every processor format (Intel, DEC, SGI/MIPS), integer and floating
//! point (signed and unsigned), and every plate type takeoff reads (1 to 4), read back to 1e-3 N of the values
//! the file holds, computed by hand from its stored channels; and the layouts of the
//! c3d.org suite that c3dio could not read (parameters after block 2, an analog-only file
//! with a frame rate of 0, counts stored as bytes).

use std::path::Path;

use super::raw::Processor;
use super::testfile::{
    cal_matrix, channel_scale, channels, contact, dorn_corners, file_bytes, FileLayout, PlateSpec,
};
use super::*;

const RATE: f64 = 1000.0;

/// An idle plate and one with a take-off (Dorn geometry: R = diag(−1, 1, −1), travel +Y).
fn plates(plate_type: u8) -> Vec<PlateSpec> {
    let origin = if plate_type == 3 {
        // Kistler sensor offsets a = 120 mm, b = 200 mm, az0 = −50 mm.
        [120.0, 200.0, -50.0]
    } else {
        [4.0, -6.0, 69.0]
    };
    let (grf, cop) = contact(RATE, 0.05, 0.15, 0.05, [0.0, 1.0, 0.0], [0.33, -3.257, 0.0]);
    let idle = PlateSpec {
        plate_type,
        corners: dorn_corners(902.0),
        origin,
        grf_lab: vec![[0.0; 3]; grf.len()],
        cop_lab: vec![[0.3, -2.255, 0.0]; grf.len()],
        tz: 0.0,
        sign: 1.0,
    };
    let active = PlateSpec {
        plate_type,
        corners: dorn_corners(0.0),
        origin,
        grf_lab: grf,
        cop_lab: cop,
        tz: 1.5,
        sign: 1.0,
    };
    vec![idle, active]
}

/// The layout of an integer or float file in `processor`'s format, with scales that keep
/// every channel of `plate_type` within 16 bits.
fn layout(processor: Processor, float: bool, plate_type: u8) -> FileLayout {
    let (force_scale, other_scale) = match (float, plate_type) {
        (true, _) => (1.0, 1.0),
        (false, 1) => (0.125, 0.0625),
        (false, 4) => (4e-4, 4e-4),
        (false, _) => (0.125, 64.0),
    };
    FileLayout {
        processor,
        float,
        force_scale,
        other_scale,
        ..FileLayout::default()
    }
}

/// The force in plate axes from the channels as stored, by the type's formula.
fn plate_force(plate_type: u8, ch: &[f64]) -> [f64; 3] {
    match plate_type {
        3 => [ch[0] + ch[1], ch[2] + ch[3], ch[4] + ch[5] + ch[6] + ch[7]],
        4 => {
            let c = cal_matrix();
            std::array::from_fn(|r| (0..6).map(|j| c[r][j] * ch[j]).sum())
        }
        _ => [ch[0], ch[1], ch[2]],
    }
}

fn read(bytes: &[u8]) -> Result<Trial, IoError> {
    parse_trial_c3d(Path::new("synthetic.c3d"), bytes, &C3dOptions::default())
}

/// Largest |difference| of fx, fy, fz from the hand values of the stored channels, and
/// from the forces the file was made from.
fn errors(trial: &Trial, layout: &FileLayout, plate: &PlateSpec) -> (f64, f64) {
    let fz = trial.channel("fz_N").unwrap();
    let (mut stored, mut truth) = (0.0f64, 0.0f64);
    for (i, &fz_i) in fz.iter().enumerate() {
        let ch: Vec<f64> = channels(plate, i)
            .iter()
            .enumerate()
            .map(|(j, &v)| layout.stored(v, channel_scale(layout, plate.plate_type, j)))
            .collect();
        let f = plate_force(plate.plate_type, &ch);
        // Plate to lab: diag(−1, 1, −1); travel +Y, up +Z, right +X.
        let (fx, fy, fzz) = (f[1], -f[2], -f[0]);
        stored = stored
            .max((trial.fx_n[i] - fx).abs())
            .max((trial.fy_n[i] - fy).abs())
            .max((fz_i - fzz).abs());
        let g = plate.grf_lab[i];
        truth = truth
            .max((trial.fx_n[i] - g[1]).abs())
            .max((trial.fy_n[i] - g[2]).abs())
            .max((fz_i - g[0]).abs());
    }
    (stored, truth)
}

#[test]
fn every_plate_type_in_every_processor_format_to_1e_3_newton() {
    for plate_type in 1..=4u8 {
        let plates = plates(plate_type);
        for processor in [Processor::Intel, Processor::Dec, Processor::Mips] {
            for (float, unsigned) in [(true, false), (false, false), (false, true)] {
                let layout = FileLayout {
                    unsigned,
                    ..layout(processor, float, plate_type)
                };
                let bytes = file_bytes(&layout, RATE, &plates, Some(71.5), true, 4);
                let what = format!(
                    "TYPE {plate_type}, {} {}",
                    processor.name(),
                    match (float, unsigned) {
                        (true, _) => "float",
                        (false, false) => "signed integer",
                        (false, true) => "unsigned integer",
                    }
                );
                let trial = read(&bytes).unwrap_or_else(|e| panic!("{what}: {e}"));
                assert_eq!(trial.len(), plates[1].grf_lab.len(), "{what}");
                assert_eq!(trial.sample_rate_hz, RATE, "{what}");
                assert_eq!(trial.meta.mass_kg, Some(71.5), "{what}");
                let source = trial.meta.source.as_deref().unwrap();
                assert!(
                    source.contains(&format!("plate 2 of 2 (TYPE {plate_type}")),
                    "{what}: {source}"
                );
                let (stored, truth) = errors(&trial, &layout, &plates[1]);
                assert!(stored < 1e-3, "{what}: {stored} N from the stored channels");
                // Integers: ANALOG:SCALE's step (0.125 N; type 4: 4e-4 V through the matrix).
                let step = if float { 1e-3 } else { 0.5 };
                assert!(truth < step, "{what}: {truth} N from the forces written");
                // The centre of pressure, where the plate is loaded (types 1 to 4 alike).
                let cx = trial.channel("cop_x_m").unwrap();
                let cz = trial.channel("cop_z_m").unwrap();
                let mut cop: f64 = 0.0;
                for (i, g) in plates[1].grf_lab.iter().enumerate() {
                    if g[2] > 200.0 {
                        let c = plates[1].cop_lab[i];
                        cop = cop.max((cx[i] - c[1]).abs()).max((cz[i] - c[0]).abs());
                    }
                }
                let cop_tol = if float { 1e-4 } else { 2e-3 };
                assert!(cop < cop_tol, "{what}: COP error {cop} m");
            }
        }
    }
}

#[test]
fn a_type_3_plate_by_hand() {
    // Eight constant channels on a plate with R = diag(−1, 1, −1) (travel +Y, so fx_N is
    // the plate's y force): F_plate = (10 + 20, 30 + 40, 100 + 200 + 300 + 400) =
    // (30, 70, 1000) N, so fx_N = 70, fy_N = −(−1000)... the plate's z points down: the
    // force on the plate is 1000 N downwards, the force on the athlete 1000 N up (fy_N),
    // fz_N = −30 N; flipped as a whole (the impulse must be positive): fx_N = −70 N.
    let n = 40;
    let plate = PlateSpec {
        plate_type: 3,
        corners: dorn_corners(0.0),
        origin: [120.0, 200.0, -50.0],
        grf_lab: vec![[0.0; 3]; n],
        cop_lab: vec![[0.3, -3.157, 0.0]; n],
        tz: 0.0,
        sign: 1.0,
    };
    let layout = FileLayout::default();
    let mut bytes = file_bytes(&layout, RATE, std::slice::from_ref(&plate), None, true, 4);
    let data = 512 * (usize::from(bytes[16]) - 1);
    let ch = [10.0f32, 20.0, 30.0, 40.0, 100.0, 200.0, 300.0, 400.0];
    for i in 0..n {
        for (j, v) in ch.iter().enumerate() {
            let at = data + 4 * (8 * i + j);
            bytes[at..at + 4].copy_from_slice(&v.to_le_bytes());
        }
    }
    // A constant 1 kN is a plate that stays loaded: no contact, but the forces read.
    let trial = read(&bytes).unwrap();
    // R·F = (−30, 70, −1000); the vertical impulse is negative, so all three flip.
    assert!((trial.fy_n[0] - 1000.0).abs() < 1e-9, "{}", trial.fy_n[0]);
    assert!((trial.fx_n[0] + 70.0).abs() < 1e-9, "{}", trial.fx_n[0]);
    assert!((trial.channel("fz_N").unwrap()[0] - 30.0).abs() < 1e-9);
    // COP by Kistler's formula, a = 0.12, b = 0.2, az0 = −0.05 m: Mx = b·(100 + 200 − 300 −
    // 400) = −80, My = a·(−100 + 200 + 300 − 400) = 0; x = (Fx·az0 − My)/Fz = (30·−0.05)/1000
    // = −0.0015, y = (Fy·az0 + Mx)/Fz = (70·−0.05 − 80)/1000 = −0.0835 m (plate axes, from
    // the centre); in the lab y_lab = +y: −3.157 − 0.0835, x_lab = −x: 0.3 + 0.0015.
    let cx = trial.channel("cop_x_m").unwrap()[0];
    let cz = trial.channel("cop_z_m").unwrap()[0];
    assert!((cx - (-3.157 - 0.0835)).abs() < 1e-6, "{cx}");
    assert!((cz - (0.3 + 0.0015)).abs() < 1e-6, "{cz}");
}

#[test]
fn parameters_after_block_2_and_counts_as_bytes() {
    let plates = plates(2);
    let base = file_bytes(&FileLayout::default(), RATE, &plates, None, true, 4);
    let expected = read(&base).unwrap();
    for (param_block, counts_as_bytes) in [(3, false), (11, false), (2, true), (7, true)] {
        let layout = FileLayout {
            param_block,
            counts_as_bytes,
            ..FileLayout::default()
        };
        let bytes = file_bytes(&layout, RATE, &plates, None, true, 4);
        let trial = read(&bytes).unwrap();
        assert_eq!(trial.fy_n, expected.fy_n, "block {param_block}");
        assert_eq!(trial.fx_n, expected.fx_n, "block {param_block}");
    }
}

#[test]
fn an_analog_only_file_with_a_frame_rate_of_0() {
    let plates = plates(2);
    let layout = FileLayout {
        no_frame_rate: true,
        ..FileLayout::default()
    };
    let bytes = file_bytes(&layout, RATE, &plates, None, true, 4);
    let trial = read(&bytes).unwrap();
    assert_eq!(trial.len(), plates[1].grf_lab.len());
    assert_eq!(trial.sample_rate_hz, RATE);
    let contents = c3d_contents(Path::new("a.c3d"), &bytes).unwrap();
    assert_eq!(contents.frame_rate_hz, 0.0);
    assert_eq!(contents.analog_samples, trial.len());
}

#[test]
fn the_listing_names_types_loads_and_the_mass_source() {
    let mut plates = plates(2);
    plates.push(PlateSpec {
        plate_type: 6,
        ..plates[0].clone()
    });
    let bytes = file_bytes(&FileLayout::default(), RATE, &plates, Some(70.0), true, 4);
    let c = c3d_contents(Path::new("three.c3d"), &bytes).unwrap();
    assert_eq!(c.processor, "Intel");
    assert_eq!(c.plates.len(), 3);
    assert!(matches!(c.plates[0].load, PlateLoad::NoLoad { .. }));
    match &c.plates[1].load {
        PlateLoad::Carries { peak_vertical_n } => {
            assert!((peak_vertical_n - 2400.0).abs() < 0.1, "{peak_vertical_n}")
        }
        other => panic!("{other:?}"),
    }
    match &c.plates[2].load {
        PlateLoad::Unreadable { reason } => assert!(
            reason.starts_with(
                "plate 3 is of TYPE 6, which takeoff does not read (it reads types 1 to 4)"
            ),
            "{reason}"
        ),
        other => panic!("{other:?}"),
    }
    assert_eq!(c.plates[1].channels, vec![7, 8, 9, 10, 11, 12]);
    assert_eq!(c.plates[1].layout, "Fx, Fy, Fz, Mx, My, Mz");
    assert_eq!(
        c.body_mass,
        Some((70.0, "the C3D parameter PROCESSING:BODYMASS".to_string()))
    );
}

#[test]
fn an_unloaded_plate_beside_one_takeoff_cannot_read_says_both() {
    let mut plates = plates(2);
    plates[1].plate_type = 6;
    let bytes = file_bytes(&FileLayout::default(), RATE, &plates, None, true, 4);
    let err = read(&bytes).unwrap_err();
    assert!(
        matches!(err, IoError::C3dUnloadedPlate { plate: 1, .. }),
        "{err}"
    );
    let msg = err.to_string();
    assert!(
        msg.contains("none of the 1 plates takeoff can read of the 2 carries a load, and plate 2 cannot be read (plate 2 is of TYPE 6, which takeoff does not read (it reads types 1 to 4))"),
        "{msg}"
    );
}

#[test]
fn a_parameter_section_naming_no_processor_is_read_in_the_format_its_header_fits() {
    let plates = plates(2);
    for processor in [Processor::Intel, Processor::Dec, Processor::Mips] {
        let layout = FileLayout {
            processor,
            ..FileLayout::default()
        };
        let mut bytes = file_bytes(&layout, RATE, &plates, None, true, 4);
        let expected = read(&bytes).unwrap();
        bytes[512 + 3] = 0;
        let trial = read(&bytes).unwrap();
        assert_eq!(trial.fy_n, expected.fy_n, "{}", processor.name());
        let note = trial.warnings[0].to_string();
        assert_eq!(
            note,
            format!(
                "the parameter section names no processor (byte 0); read as {}, the format in which its header makes sense",
                processor.name()
            )
        );
    }
}

#[test]
fn each_plate_type_is_named_with_its_channels() {
    for (plate_type, words) in [
        (1, "Fx, Fy, Fz, COP x, COP y, Tz"),
        (2, "Fx, Fy, Fz, Mx, My, Mz"),
        (3, "Kistler fx12, fx34, fy14, fy23, fz1..fz4"),
        (4, "6 channels through CAL_MATRIX"),
        (5, "8 channels through CAL_MATRIX (not read)"),
        (6, "12 channels through CAL_MATRIX (not read)"),
        (7, "Kistler 8 channels through CAL_MATRIX (not read)"),
        (9, "a type the C3D format does not define (not read)"),
    ] {
        assert_eq!(
            super::contents::layout_words(plate_type),
            words,
            "TYPE {plate_type}"
        );
    }
}

#[test]
fn the_header_frame_rate_falls_back_to_point_rate() {
    // A header frame rate of 0 (some exporters write none) with POINT:RATE
    // given: the frame rate is POINT:RATE (RATE / 4 analog samples a frame).
    let mut bytes = file_bytes(&FileLayout::default(), RATE, &plates(2), None, true, 4);
    let raw = super::raw::parse(Path::new("h.c3d"), &bytes).unwrap();
    assert_eq!(raw.frame_rate(), RATE / 4.0);
    bytes[20..24].copy_from_slice(&0f32.to_le_bytes());
    let raw = super::raw::parse(Path::new("h.c3d"), &bytes).unwrap();
    assert_eq!(raw.header.frame_rate, 0.0);
    assert_eq!(raw.frame_rate(), RATE / 4.0);
}

#[test]
fn a_data_section_before_the_parameters_end_is_refused() {
    // The header's data block (word 9, bytes 16–17) moved onto the
    // parameter block: the samples would be read from the parameters.
    let mut bytes = file_bytes(&FileLayout::default(), RATE, &plates(2), None, true, 4);
    bytes[16..18].copy_from_slice(&2u16.to_le_bytes());
    let err = super::raw::parse(Path::new("early.c3d"), &bytes).unwrap_err();
    assert!(
        err.to_string()
            .contains("the data section starts in block 2, before the parameters end"),
        "{err}"
    );
}

#[test]
fn a_channel_table_too_short_for_the_types_but_numbered_in_order_is_read_in_order() {
    // FORCE_PLATFORM:CHANNEL with 4 rows for two 6-channel plates, numbered
    // 1 to 8: the plates' channels are 1–6 and 7–12 of the 12 analog
    // channels, read as the full table reads them, with a note.
    let plates = plates(2);
    let full = read(&file_bytes(
        &FileLayout::default(),
        RATE,
        &plates,
        None,
        true,
        4,
    ))
    .unwrap();
    let short = FileLayout {
        channel_rows: 4,
        ..FileLayout::default()
    };
    let bytes = file_bytes(&short, RATE, &plates, None, true, 4);
    let trial = read(&bytes).unwrap();
    assert_eq!(trial.fy_n, full.fy_n);
    assert_eq!(trial.fx_n, full.fx_n);
    let c = c3d_contents(Path::new("short.c3d"), &bytes).unwrap();
    assert_eq!(c.plates[0].channels, vec![1, 2, 3, 4, 5, 6]);
    assert_eq!(c.plates[1].channels, vec![7, 8, 9, 10, 11, 12]);
}

#[test]
fn a_force_platform_parameter_shorter_than_its_plates_is_refused_by_name() {
    // FORCE_PLATFORM:USED patched from 2 to 3: TYPE holds 2 values for the 3
    // plates.
    let mut bytes = file_bytes(&FileLayout::default(), RATE, &plates(2), None, true, 4);
    let raw = super::raw::parse(Path::new("used.c3d"), &bytes).unwrap();
    let at = raw.get("FORCE_PLATFORM", "USED").unwrap().data_offset;
    bytes[at..at + 2].copy_from_slice(&3u16.to_le_bytes());
    let err = read(&bytes).unwrap_err();
    assert!(
        err.to_string().contains(
            "FORCE_PLATFORM:TYPE has 2 values for the 3 plates of FORCE_PLATFORM:USED (3 needed)"
        ),
        "{err}"
    );
}

#[test]
fn the_listing_gives_the_peak_on_the_athlete_for_a_force_on_the_plate_file() {
    // Channels holding the force on the plate (sign −1): the lab force is downwards and
    // its impulse negative, so the listing turns it round: the take-off's peak is
    // +2400 N up (the half sine `contact` writes), not the 0 N of the flight.
    let mut plates = plates(2);
    for p in &mut plates {
        p.sign = -1.0;
    }
    let bytes = file_bytes(&FileLayout::default(), RATE, &plates, None, true, 4);
    let c = c3d_contents(Path::new("on-plate.c3d"), &bytes).unwrap();
    match &c.plates[1].load {
        PlateLoad::Carries { peak_vertical_n } => assert!(
            (peak_vertical_n - 2400.0).abs() < 0.1,
            "the peak on the athlete should be +2400 N, not {peak_vertical_n}"
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_listing_counts_the_frames_a_cut_file_lacks() {
    // plates(2) writes 252 samples, 4 a frame: 63 frames of 12 channels × 4 samples × 4
    // bytes = 192 bytes. Cut 3 frames and 92 bytes short: 60 frames read, 3 missing (not
    // 63 / 60); the whole file misses none.
    let bytes = file_bytes(&FileLayout::default(), RATE, &plates(2), None, true, 4);
    let whole = c3d_contents(Path::new("whole.c3d"), &bytes).unwrap();
    assert_eq!(
        (whole.frames, whole.frames_missing),
        (63, 0),
        "the whole file"
    );
    let data = 512 * (usize::from(bytes[16]) - 1);
    let cut = c3d_contents(Path::new("cut.c3d"), &bytes[..data + 192 * 60 + 100]).unwrap();
    assert_eq!(
        (cut.frames, cut.frames_missing),
        (60, 3),
        "60 of 63 frames read: 63 − 60 = 3 missing"
    );
}

#[test]
fn a_cut_file_without_a_frame_rate_gives_the_missing_frames_without_seconds() {
    // Rule: a truncated file's missing stretch in seconds is (frames missing) / (frame
    // rate), and none when the file gives no frame rate (0 in the header and POINT:RATE).
    // Source: by hand: plates(2) writes 63 frames of 12 channels × 4 samples × 4 bytes =
    // 192 bytes; cut 3 frames and 92 bytes short, 60 frames are read and 3 are missing;
    // with a frame rate of 0 there are no seconds to give (3 / 0 would be infinite).
    let layout = FileLayout {
        no_frame_rate: true,
        ..FileLayout::default()
    };
    let bytes = file_bytes(&layout, RATE, &plates(2), None, true, 4);
    let data = 512 * (usize::from(bytes[16]) - 1);
    let trial = read(&bytes[..data + 192 * 60 + 100]).unwrap();
    let cut: Vec<&TrialWarning> = trial
        .warnings
        .iter()
        .filter(|w| matches!(w, TrialWarning::C3dTruncated { .. }))
        .collect();
    assert_eq!(
        cut,
        vec![&TrialWarning::C3dTruncated {
            frames_read: 60,
            frames_expected: 63,
            missing_s: None,
        }],
        "60 of 63 frames read, and no missing seconds without a frame rate"
    );
    let text = cut[0].to_string();
    assert!(
        text.starts_with("the C3D file ends 3 frames before the 63 frames"),
        "without a frame rate the warning gives frames, not seconds: {text}"
    );
}

#[test]
fn an_analog_rate_of_0_without_a_frame_rate_is_refused_as_no_rate() {
    // Rule: ANALOG:RATE must resolve to more than 0 Hz. ANALOG:RATE 0 falls back to the
    // frame rate × analog samples per frame; with a frame rate of 0 too it stays 0 Hz,
    // which is no rate at all ("give ANALOG:RATE"), not a rate out of range.
    // Source: by hand: ANALOG:RATE 0, header and POINT:RATE 0: 0 × 4 = 0 Hz.
    let layout = FileLayout {
        no_frame_rate: true,
        ..FileLayout::default()
    };
    let mut bytes = file_bytes(&layout, RATE, &plates(2), None, true, 4);
    let raw = raw::parse(Path::new("synthetic.c3d"), &bytes).unwrap();
    let p = raw.get("ANALOG", "RATE").unwrap();
    assert!(
        matches!(p.data, raw::Data::Float(_)),
        "ANALOG:RATE is a float"
    );
    let at = p.data_offset;
    bytes[at..at + 4].copy_from_slice(&0.0f32.to_le_bytes());
    let err = read(&bytes).unwrap_err();
    assert!(
        matches!(err, IoError::C3dImplausible { ref parameter, .. } if parameter == "ANALOG:RATE"),
        "{err}"
    );
    let msg = err.to_string();
    assert!(
        msg.contains("ANALOG:RATE is 0 Hz; give ANALOG:RATE, the rate the plate was sampled at"),
        "an analog rate of 0 Hz is no rate (give one), not a rate out of range: {msg}"
    );
}

#[test]
fn a_parameter_section_of_several_blocks_is_read_whole_without_a_data_block() {
    // Rule: the parameter section is as long as byte 2 of its first block says (512
    // bytes a block), also when the header names no data block.
    // Source: by hand: file_bytes writes the section in as many blocks as byte 2 says (2
    // or more here, asserted); with the header's data block (word 9) and its analog
    // samples per frame set to 0, the file is parameters only, and every parameter is
    // still read.
    let mut bytes = file_bytes(&FileLayout::default(), RATE, &plates(2), None, true, 4);
    let whole = raw::parse(Path::new("p.c3d"), &bytes).unwrap();
    assert!(
        bytes[512 + 2] >= 2,
        "the test's premise: a section of 2 or more blocks"
    );
    bytes[16..18].copy_from_slice(&0u16.to_le_bytes());
    bytes[4..6].copy_from_slice(&0u16.to_le_bytes());
    let params_only = raw::parse(Path::new("p.c3d"), &bytes).unwrap();
    assert_eq!(
        params_only.params.len(),
        whole.params.len(),
        "every parameter of the {} blocks is read",
        bytes[514]
    );
}

#[test]
fn a_file_cut_before_its_first_frame_without_markers_names_the_data_section() {
    // Rule: a file that holds not one whole frame is truncated; without markers the
    // message names the data section, not marker data.
    // Source: by hand: plates(2) has 63 frames and no markers; cut 100 bytes into the
    // data section, no frame of 192 bytes is whole.
    let bytes = file_bytes(&FileLayout::default(), RATE, &plates(2), None, true, 4);
    let data = 512 * (usize::from(bytes[16]) - 1);
    let err = read(&bytes[..data + 100]).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("the data section (63 frames)") && !msg.contains("marker"),
        "a file without markers is cut in its data section, not its marker data: {msg}"
    );
}
