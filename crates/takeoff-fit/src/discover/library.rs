//! The candidate dependences of a missing leg force: shapes of one state
//! variable of the fitted model (or a product of two), each a column of
//! force along the leg per unit amplitude, and their scoring by how much of
//! the residual they remove once the fitted parameters may re-adjust.
//!
//! Along one stance every state variable is a function of time, so a flexible
//! enough function of any of them fits anything; what tells them apart is
//! which one does it with the simplest shape. The library therefore holds
//! few, physically meaningful shapes per variable (docs/discovery.md):
//!
//! * `time`: a Gaussian bump (centre and width on a grid: an activation) and
//!   a ramp;
//! * `leg_compression`: proportional, squared, and a stop engaging beyond a
//!   threshold (on a grid of the stance's compressions);
//! * `leg_compression_rate`: proportional (a linear damper) and signed
//!   square v|v| (drag);
//! * `leg_angle`: linear and squared in α − 90°;
//! * `swing_displacement`, `swing_velocity` (two-mass models): linear;
//! * `leg_compression*leg_compression_rate`: the Hunt–Crossley contact
//!   damping.
//!
//! Each shape is scored by ΔBIC at the residual's effective sample size,
//! its grid choices counted as parameters, after projecting it off the
//! fit's Jacobian (what the fitted parameters can absorb of it is not
//! evidence for it).

use nalgebra::{DMatrix, DVector};
use takeoff_model::effects::discovered::{Shape, Variable};

/// The state of the fitted model at the compared samples in the stance.
#[derive(Debug, Clone, Default)]
pub struct States {
    /// Time since touch-down (s).
    pub time: Vec<f64>,
    /// Leg shortening Δr = ℓ − r (m).
    pub compression: Vec<f64>,
    /// d(ℓ − r)/dt (m/s; + compressing).
    pub compression_rate: Vec<f64>,
    /// Leg angle α (rad).
    pub angle: Vec<f64>,
    /// The swing mass's displacement along the leg (m), when it has one.
    pub swing_displacement: Option<Vec<f64>>,
    /// Its rate (m/s).
    pub swing_velocity: Option<Vec<f64>>,
    /// The model's state at touch-down (time, compression, its rate, leg
    /// angle), when the frame has it: a term not zero there would start with
    /// a step, which the plate records through its box filter.
    pub touchdown: Option<[f64; 4]>,
    /// Per sample, the share of a touch-down step it records beyond its
    /// point value ([`takeoff_model::step_record_share`]); empty: none.
    pub touchdown_share: Vec<f64>,
}

/// One candidate shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// The variable it follows, as the JSON names it (`time`,
    /// `leg_compression`, …, or a product `a*b`).
    pub variable: &'static str,
    /// The term as written (`leg_compression^2`, `max(0, leg_compression -
    /// 0.052 m)`, `gauss(time; 80 ms, 12 ms)`).
    pub term: String,
    /// The shape in words.
    pub shape: String,
    /// Values per sample, per unit amplitude (the unit in `unit`).
    pub values: Vec<f64>,
    /// Unit of the amplitude (N per unit of the term).
    pub unit: String,
    /// Parameters chosen on a grid (they count in the information criterion).
    pub grid_parameters: usize,
    /// The term's grid parameters by name, SI units.
    pub settings: Vec<(&'static str, f64)>,
    /// The effect this term makes (`None` for the swing mass's variables,
    /// which a leg force of the body's state cannot follow).
    pub effect: Option<(Variable, Shape)>,
}

/// Values per unit amplitude of the effect `(variable, shape)` at the
/// samples of `s`, computed by the effect's own formula
/// ([`Variable::value_of`], [`Shape::eval`]), so that the column scored here
/// is exactly the force the proposed effect would add.
fn column(s: &States, variable: Variable, shape: Shape) -> Vec<f64> {
    let own = shape.own();
    let jump = s.touchdown.map_or(0.0, |[t, c, r, a]| {
        shape.eval(variable, variable.value_of(t, c, r, a), &own)
    });
    (0..s.time.len())
        .map(|i| {
            let z = variable.value_of(
                s.time[i],
                s.compression[i],
                s.compression_rate[i],
                s.angle[i],
            );
            // A term that is not zero at touch-down steps there, and is
            // recorded as the model's force is (`Simulation::sample_record`).
            let share = s.touchdown_share.get(i).copied().unwrap_or(0.0);
            shape.eval(variable, z, &own) + jump * share
        })
        .collect()
}

/// A term of the effect `(variable, shape)`, its values from [`column`].
fn effect_term(
    s: &States,
    (variable, shape): (Variable, Shape),
    term: String,
    words: String,
    unit: &str,
    settings: Vec<(&'static str, f64)>,
) -> Term {
    Term {
        variable: variable.name(),
        term,
        shape: words,
        values: column(s, variable, shape),
        unit: unit.into(),
        grid_parameters: settings.len(),
        settings,
        effect: Some((variable, shape)),
    }
}

/// The library of [`Term`]s for `s`.
pub fn terms(s: &States) -> Vec<Term> {
    let n = s.time.len();
    let mut out = Vec::new();
    if n == 0 {
        return out;
    }
    let t_end = s.time.iter().cloned().fold(0.0, f64::max);
    // time: bumps and a ramp.
    for &w in &[0.008, 0.012, 0.018, 0.025, 0.035] {
        let mut c = 0.005;
        while c < t_end {
            out.push(effect_term(
                s,
                (
                    Variable::Time,
                    Shape::Bump {
                        centre: c,
                        width: w,
                    },
                ),
                format!("gauss(time; {:.0} ms, {:.0} ms)", c * 1e3, w * 1e3),
                format!(
                    "a bump in time centred {:.0} ms after touch-down, {:.0} ms wide (sd)",
                    c * 1e3,
                    w * 1e3
                ),
                "N",
                vec![("centre_s", c), ("width_s", w)],
            ));
            c += 0.005;
        }
    }
    out.push(effect_term(
        s,
        (Variable::Time, Shape::Linear),
        "time".into(),
        "a force growing in proportion to the time since touch-down".into(),
        "N/s",
        vec![],
    ));
    // leg compression.
    out.push(effect_term(
        s,
        (Variable::LegCompression, Shape::Linear),
        "leg_compression".into(),
        "proportional to the leg's compression (a stiffer leg)".into(),
        "N/m",
        vec![],
    ));
    out.push(effect_term(
        s,
        (Variable::LegCompression, Shape::Square),
        "leg_compression^2".into(),
        "growing with the square of the leg's compression".into(),
        "N/m^2",
        vec![],
    ));
    let c_max = s.compression.iter().cloned().fold(0.0, f64::max);
    if c_max > 1e-3 {
        for q in [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9] {
            let rb = q * c_max;
            out.push(effect_term(
                s,
                (Variable::LegCompression, Shape::Hinge { threshold: rb }),
                format!("max(0, leg_compression - {:.3} m)", rb),
                format!(
                    "a stop that engages beyond {:.1} cm of compression (bottoming out)",
                    rb * 100.0
                ),
                "N/m",
                vec![("threshold_m", rb)],
            ));
        }
    }
    // compression rate.
    out.push(effect_term(
        s,
        (Variable::LegCompressionRate, Shape::Linear),
        "leg_compression_rate".into(),
        "proportional to the compression rate (a linear damper)".into(),
        "N s/m",
        vec![],
    ));
    out.push(effect_term(
        s,
        (Variable::LegCompressionRate, Shape::Square),
        "leg_compression_rate^2".into(),
        "growing with the square of the compression rate, signed v|v| (a drag-like damper)".into(),
        "N s^2/m^2",
        vec![],
    ));
    out.push(effect_term(
        s,
        (Variable::CompressionTimesRate, Shape::Linear),
        "leg_compression*leg_compression_rate".into(),
        "compression times compression rate (Hunt–Crossley contact damping)".into(),
        "N s/m^2",
        vec![],
    ));
    // leg angle about the vertical.
    out.push(effect_term(
        s,
        (Variable::LegAngle, Shape::Linear),
        "leg_angle - 90 deg".into(),
        "growing with the leg's rotation past the vertical".into(),
        "N/rad",
        vec![],
    ));
    out.push(effect_term(
        s,
        (Variable::LegAngle, Shape::Square),
        "(leg_angle - 90 deg)^2".into(),
        "growing with the square of the leg's angle from the vertical".into(),
        "N/rad^2",
        vec![],
    ));
    if let Some(d) = &s.swing_displacement {
        out.push(Term {
            variable: "swing_displacement",
            term: "swing_displacement".into(),
            shape: "proportional to the swing mass's displacement along the leg".into(),
            values: d.clone(),
            unit: "N/m".into(),
            grid_parameters: 0,
            settings: vec![],
            effect: None,
        });
    }
    if let Some(d) = &s.swing_velocity {
        out.push(Term {
            variable: "swing_velocity",
            term: "swing_velocity".into(),
            shape: "proportional to the swing mass's velocity along the leg".into(),
            values: d.clone(),
            unit: "N s/m".into(),
            grid_parameters: 0,
            settings: vec![],
            effect: None,
        });
    }
    out
}

/// A term scored against the residual.
#[derive(Debug, Clone)]
pub struct Scored {
    /// Index into the library.
    pub index: usize,
    /// Amplitude (the term's unit): the force along the leg is
    /// amplitude × term.
    pub amplitude: f64,
    /// Residual sum of squares after adding it (weighted units).
    pub ssr: f64,
    /// ΔBIC against the fit alone at the effective sample size.
    pub delta_bic: f64,
    /// The term's force in the residual's space after projection (weighted
    /// units, Fx samples then Fy).
    pub projected: DVector<f64>,
}

/// An orthonormal basis of the column space of `j` (SVD, relative rank
/// tolerance 1e-10), for [`score`].
pub fn basis(j: &DMatrix<f64>) -> DMatrix<f64> {
    if j.ncols() == 0 {
        return DMatrix::zeros(j.nrows(), 0);
    }
    let svd = j.clone().svd(true, false);
    let Some(u) = svd.u else {
        return DMatrix::zeros(j.nrows(), 0);
    };
    let smax = svd.singular_values.iter().cloned().fold(0.0, f64::max);
    let keep: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&k| svd.singular_values[k] > 1e-10 * smax)
        .collect();
    DMatrix::from_fn(j.nrows(), keep.len(), |r, c| u[(r, keep[c])])
}

/// Scores term `index` whose force along the leg, per unit amplitude, maps
/// into the residual's space as `column` (weighted units): projected off
/// `q` (orthonormal, [`basis`]), fitted to `residual` (model − data), with
/// ΔBIC = n_eff ln(SSR₁/SSR₀) + (1 + grid) ln n_eff.
pub fn score(
    index: usize,
    column: &DVector<f64>,
    q: &DMatrix<f64>,
    residual: &DVector<f64>,
    grid_parameters: usize,
    n_eff: f64,
) -> Option<Scored> {
    let projected = column - q * (q.transpose() * column);
    let pp = projected.norm_squared();
    // Nothing left after the projection (to rounding): the parameters
    // absorb the term entirely.
    if pp <= 1e-20 * column.norm_squared() || pp <= 1e-300 || !pp.is_finite() {
        return None;
    }
    // Minimise |r + a φ̃|².
    let a = -projected.dot(residual) / pp;
    let ssr0 = residual.norm_squared();
    let ssr = (residual + &projected * a).norm_squared().max(1e-300);
    let delta_bic =
        n_eff * (ssr / ssr0.max(1e-300)).ln() + (1 + grid_parameters) as f64 * n_eff.ln();
    Some(Scored {
        index,
        amplitude: a,
        ssr,
        delta_bic,
        projected: projected * a,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_term_not_zero_at_touch_down_adds_its_recorded_step() {
        // Source: the box filter's rule (`Simulation::sample_record`): a
        // sample records its point value plus the touch-down step times the
        // share of its window before the step. The compression rate starts
        // at 2 m/s: the first sample (share 0.4) gains 0.8, the others
        // nothing; without the touch-down state, no step.
        let mut s = States {
            time: vec![0.001, 0.002, 0.003],
            compression: vec![0.001, 0.003, 0.005],
            compression_rate: vec![2.0, 1.9, 1.8],
            angle: vec![1.2, 1.21, 1.22],
            swing_displacement: None,
            swing_velocity: None,
            touchdown: Some([0.0, 0.0, 2.0, 1.19]),
            touchdown_share: vec![0.4, 0.0, 0.0],
        };
        let col = column(&s, Variable::LegCompressionRate, Shape::Linear);
        assert_eq!(col, vec![2.0 + 0.4 * 2.0, 1.9, 1.8]);
        s.touchdown = None;
        let col = column(&s, Variable::LegCompressionRate, Shape::Linear);
        assert_eq!(col, vec![2.0, 1.9, 1.8]);
    }

    #[test]
    fn a_term_s_delta_bic_is_its_fit_s_deviance_plus_its_parameters_penalty() {
        // Source: the formula, by hand. The Jacobian spans (1, 1, 0, 0); the
        // term (0, 0, 1, 0) is orthogonal to it, the residual (0, 0, 2, 1):
        // amplitude −2 leaves SSR 1 of 5, so with n_eff = 10 and one grid
        // parameter ΔBIC = 10 ln(1/5) + 2 ln 10 = −11.489.
        let j = DMatrix::from_column_slice(4, 1, &[1.0, 1.0, 0.0, 0.0]);
        let q = basis(&j);
        let col = DVector::from_vec(vec![0.0, 0.0, 1.0, 0.0]);
        let r = DVector::from_vec(vec![0.0, 0.0, 2.0, 1.0]);
        let sc = score(3, &col, &q, &r, 1, 10.0).unwrap();
        assert_eq!(sc.index, 3);
        assert!((sc.amplitude + 2.0).abs() < 1e-12, "{}", sc.amplitude);
        assert!((sc.ssr - 1.0).abs() < 1e-12, "{}", sc.ssr);
        let want = 10.0 * 0.2f64.ln() + 2.0 * 10f64.ln();
        assert!((want + 11.489).abs() < 1e-3, "{want}");
        assert!((sc.delta_bic - want).abs() < 1e-9, "{}", sc.delta_bic);
    }

    #[test]
    fn a_term_the_jacobian_spans_scores_nothing() {
        // Source: algebra. The residual is orthogonal to J; a term equal to
        // J's column is absorbed by the parameters: no projection is left.
        let j = DMatrix::from_column_slice(4, 1, &[1.0, 1.0, 0.0, 0.0]);
        let q = basis(&j);
        let r = DVector::from_vec(vec![1.0, -1.0, 0.5, 0.0]);
        let col = DVector::from_vec(vec![2.0, 2.0, 0.0, 0.0]);
        assert!(score(0, &col, &q, &r, 0, 4.0).is_none());
        // A term along the residual's own direction removes it all.
        let col = DVector::from_vec(vec![-1.0, 1.0, -0.5, 0.0]);
        let s = score(1, &col, &q, &r, 0, 4.0).unwrap();
        assert!((s.amplitude - 1.0).abs() < 1e-12, "{}", s.amplitude);
        assert!(s.ssr < 1e-20);
    }
}
