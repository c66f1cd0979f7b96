//! Force-plate maths: plate axes from the corners, calibration, moments and centre of
//! pressure.
//!
//! Conventions follow the C3D User Guide (c3d.org) and ezc3d's `ForcePlatforms.cpp`:
//!
//! * **Plate axes.** With the corners c1..c4 in lab coordinates (as stored, clockwise from
//!   the plate's +x,+y quadrant), the plate's unit axes in the lab are
//!   x̂ = (c1 − c2)/|c1 − c2|, ẑ = x̂ × (c1 − c4) normalised, ŷ = ẑ × x̂. The rotation
//!   R = [x̂ ŷ ẑ] maps plate to lab: `v_lab = R · v_plate`.
//! * **Type 1.** The six channels are Fx, Fy, Fz, the centre of pressure (x, y) relative to
//!   the centre of the plate's surface, in plate axes, and the free moment Tz.
//! * **Type 3** (Kistler, eight channels fx12, fx34, fy14, fy23, fz1, fz2, fz3, fz4; ORIGIN
//!   holds the sensor offsets a, b and az0, the depth of the sensor plane below the
//!   surface): F = (fx12 + fx34, fy14 + fy23, fz1 + fz2 + fz3 + fz4) and, about the centre of
//!   the sensor plane, Mx = b·(fz1 + fz2 − fz3 − fz4), My = a·(−fz1 + fz2 + fz3 − fz4),
//!   Mz = b·(−fx12 + fx34) + a·(fy14 − fy23) (Kistler's formulae, as in ezc3d). The surface
//!   centre lies at (0, 0, −|az0|) from that point, which gives Kistler's
//!   COP = ((Fx·az0 − My)/Fz, (Fy·az0 + Mx)/Fz) through the formula below.
//! * **Calibration.** Type 2: the six channels are Fx, Fy, Fz, Mx, My, Mz in plate axes.
//!   Type 4: the six channels are multiplied by the 6×6 `FORCE_PLATFORM:CAL_MATRIX`
//!   (stored first index fastest, so element (row i, column j) is value `6·j + i`).
//! * **Origin.** `FORCE_PLATFORM:ORIGIN` (a, b, c) locates the plate's working-surface
//!   centre relative to the transducer origin, in plate axes. Files disagree on its sign;
//!   as ezc3d does, it is negated when c > 0, so that the surface lies at c < 0 (plate z
//!   points down into the plate).
//! * **Centre of pressure.** A force F applied at the surface point P = (px, py, c) with a
//!   free moment Tz about the vertical gives, at the origin, M = P × F + (0, 0, Tz). With
//!   the moment moved to the surface centre, Ms = M + F × (a, b, c), the COP relative to the
//!   surface centre is (px − a, py − b) = (−Ms_y / Fz, Ms_x / Fz), and in the lab
//!   COP = R · (px − a, py − b, 0) + mean(c1..c4).

/// A 3-vector.
pub(crate) type V3 = [f64; 3];

pub(crate) fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

fn unit(a: V3) -> Option<V3> {
    let n = norm(a);
    (n > 0.0 && n.is_finite()).then(|| [a[0] / n, a[1] / n, a[2] / n])
}

/// Plate axes in the lab: columns x̂, ŷ, ẑ, stored as `axes[k]` = k-th axis. `None` if the
/// corners do not span a plane.
pub(crate) fn plate_axes(corners: &[V3; 4]) -> Option<[V3; 3]> {
    let x = unit(sub(corners[0], corners[1]))?;
    let y0 = sub(corners[0], corners[3]);
    let z = unit(cross(x, y0))?;
    let y = cross(z, x);
    Some([x, y, z])
}

/// `R · v` for R given by its columns.
pub(crate) fn to_lab(axes: &[V3; 3], v: V3) -> V3 {
    let mut out = [0.0; 3];
    for (k, axis) in axes.iter().enumerate() {
        for i in 0..3 {
            out[i] += axis[i] * v[k];
        }
    }
    out
}

/// The surface-centre offset (a, b, c) with c ≤ 0 (see the module docs).
pub(crate) fn surface_offset(origin: V3) -> V3 {
    if origin[2] > 0.0 {
        [-origin[0], -origin[1], -origin[2]]
    } else {
        origin
    }
}

/// COP relative to the surface centre, in plate axes (z = 0), from force and moment at the
/// transducer origin; `None` when |Fz| is too small for a defined COP.
pub(crate) fn cop_plate(f: V3, m: V3, offset: V3, min_fz: f64) -> Option<V3> {
    if f[2].abs() < min_fz {
        return None;
    }
    let ms = {
        let fx_o = cross(f, offset);
        [m[0] + fx_o[0], m[1] + fx_o[1], m[2] + fx_o[2]]
    };
    Some([-ms[1] / f[2], ms[0] / f[2], 0.0])
}

/// Force and moment (N, and N·(unit of a and b)) of a type-3 plate's eight channels
/// `[fx12, fx34, fy14, fy23, fz1, fz2, fz3, fz4]`, with sensor offsets `a` and `b`, about the
/// centre of the sensor plane.
pub(crate) fn kistler(ch: [f64; 8], a: f64, b: f64) -> (V3, V3) {
    let [fx12, fx34, fy14, fy23, fz1, fz2, fz3, fz4] = ch;
    (
        [fx12 + fx34, fy14 + fy23, fz1 + fz2 + fz3 + fz4],
        [
            b * (fz1 + fz2 - fz3 - fz4),
            a * (-fz1 + fz2 + fz3 - fz4),
            b * (-fx12 + fx34) + a * (fy14 - fy23),
        ],
    )
}

/// `C · raw` for a 6×6 matrix stored first index fastest.
pub(crate) fn calibrate(cal: &[f64], raw: [f64; 6]) -> [f64; 6] {
    let mut out = [0.0; 6];
    for (i, o) in out.iter_mut().enumerate() {
        for (j, r) in raw.iter().enumerate() {
            *o += cal[6 * j + i] * r;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_unit_vector_needs_a_finite_length_above_zero() {
        // (3, 4, 0) has length 5; the zero vector and an infinite one have
        // no direction.
        assert_eq!(unit([3.0, 4.0, 0.0]), Some([0.6, 0.8, 0.0]));
        assert_eq!(unit([0.0; 3]), None);
        assert_eq!(unit([f64::INFINITY, 0.0, 0.0]), None);
    }

    #[test]
    fn dorn_plate_corners_give_diag_minus1_1_minus1() {
        // Plate 1 of JA1Gait35.c3d (corners in mm); SOURCE.md: GRF = diag(−1, +1, −1)·F.
        let c = [
            [0.0, -2707.0, 0.0],
            [600.0, -2707.0, 0.0],
            [600.0, -3607.0, 0.0],
            [0.0, -3607.0, 0.0],
        ];
        let axes = plate_axes(&c).unwrap();
        assert_eq!(axes, [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]);
        assert_eq!(to_lab(&axes, [1.0, 2.0, 3.0]), [-1.0, 2.0, -3.0]);
        assert!(plate_axes(&[[0.0; 3]; 4]).is_none());
    }

    #[test]
    fn cop_of_a_force_at_a_known_point() {
        // Surface 40 mm above the transducer (plate z down): offset (0.01, -0.02, -0.04).
        let offset = surface_offset([-0.01, 0.02, 0.04]);
        assert_eq!(offset, [0.01, -0.02, -0.04]);
        // Force F at P = offset + (0.1, 0.2, 0) with free moment 3 N·m.
        let p = [0.11, 0.18, -0.04];
        let f = [30.0, -50.0, -800.0];
        let pf = cross(p, f);
        let m = [pf[0], pf[1], pf[2] + 3.0];
        let cop = cop_plate(f, m, offset, 10.0).unwrap();
        assert!(
            (cop[0] - 0.1).abs() < 1e-12 && (cop[1] - 0.2).abs() < 1e-12,
            "{cop:?}"
        );
        assert!(cop_plate([0.0, 0.0, 5.0], m, offset, 10.0).is_none());
    }

    #[test]
    fn kistler_channels_by_hand() {
        // a = 0.12 m, b = 0.2 m, 1000 N on sensor 2 alone: Mx = b·1000 = 200 N·m,
        // My = a·1000 = 120 N·m; with az0 = 0 the COP is (−My/Fz, Mx/Fz) = (−0.12, 0.2) m,
        // the position of Kistler's sensor 2 (x towards sensors 1 and 4, y towards 1 and 2).
        let (f, m) = kistler([10.0, 20.0, 30.0, 40.0, 0.0, 1000.0, 0.0, 0.0], 0.12, 0.2);
        assert_eq!(f, [30.0, 70.0, 1000.0]);
        assert!((m[0] - 200.0).abs() < 1e-12 && (m[1] - 120.0).abs() < 1e-12);
        // Mz = b·(−10 + 20) + a·(30 − 40) = 2 − 1.2.
        assert!((m[2] - 0.8).abs() < 1e-12, "{m:?}");
        let cop = cop_plate(f, m, [0.0, 0.0, 0.0], 10.0).unwrap();
        assert!((cop[0] + 0.12).abs() < 1e-12 && (cop[1] - 0.2).abs() < 1e-12);
    }

    #[test]
    fn calibration_matrix_is_read_first_index_fastest() {
        // C(row 0, col 1) = 2 is stored at 6·1 + 0 = 6.
        let mut cal = vec![0.0; 36];
        for i in 0..6 {
            cal[7 * i] = 1.0;
        }
        cal[6] = 2.0;
        let out = calibrate(&cal, [1.0, 10.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(out, [21.0, 10.0, 0.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn a_raised_plate_has_the_axes_of_the_same_plate_on_the_floor() {
        // Rule: the plate's axes come from differences of its corners, so lifting every
        // corner by the same height changes nothing.
        // Source: by hand: the Dorn corners 100 mm up (z = 100 for all four): x̂ from
        // c1 − c2 = (−600, 0, 0), ŷ from c1 − c4 = (0, 900, 0), as on the floor:
        // diag(−1, 1, −1). (A sum in z, 200, would tilt x̂ to (−0.95, 0, 0.32).)
        let c = [
            [0.0, -2707.0, 100.0],
            [600.0, -2707.0, 100.0],
            [600.0, -3607.0, 100.0],
            [0.0, -3607.0, 100.0],
        ];
        assert_eq!(
            plate_axes(&c).unwrap(),
            [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]],
            "a plate 100 mm up is as level as on the floor"
        );
    }

    #[test]
    fn the_origin_is_turned_round_only_when_its_depth_is_positive() {
        // Rule: ORIGIN (a, b, c) is negated when c > 0 (as ezc3d does), so that the surface
        // lies at c ≤ 0; with c = 0 (transducer at the surface) or c < 0 it is as stored,
        // a and b included.
        // Source: by hand.
        assert_eq!(surface_offset([0.004, -0.006, 0.0]), [0.004, -0.006, 0.0]);
        assert_eq!(
            surface_offset([0.004, -0.006, -0.04]),
            [0.004, -0.006, -0.04]
        );
        assert_eq!(
            surface_offset([0.004, -0.006, 0.04]),
            [-0.004, 0.006, -0.04]
        );
    }

    #[test]
    fn the_cop_needs_a_vertical_force_of_at_least_the_threshold() {
        // Rule: the COP is defined where |Fz| ≥ min_fz (either sign), else None.
        // Source: by hand: M = (2, −3, 0) N·m at the surface centre (offset 0): the COP is
        // (−My/Fz, Mx/Fz) = (0.3, 0.2) m for Fz = 10 N, (−0.3, −0.2) for −10 N.
        let m = [2.0, -3.0, 0.0];
        assert_eq!(
            cop_plate([0.0, 0.0, 10.0], m, [0.0; 3], 10.0),
            Some([0.3, 0.2, 0.0])
        );
        assert_eq!(
            cop_plate([0.0, 0.0, -10.0], m, [0.0; 3], 10.0),
            Some([-0.3, -0.2, 0.0])
        );
        assert_eq!(cop_plate([0.0, 0.0, 9.99], m, [0.0; 3], 10.0), None);
    }
}
