//! `discovered-…`: a force along the leg made from a dependence the
//! diagnosis found in a fit's residual (`takeoff_fit::discover`): an
//! amplitude times one shape of one state variable.
//!
//! F = A · g(z) along the leg on the body mass (+ pushes it away from the
//! foot), with z one of time since touch-down, leg compression Δr = ℓ − r,
//! its rate d(ℓ − r)/dt, the leg angle past the vertical α − 90°, or the
//! product Δr · d(ℓ − r)/dt, and g one of
//!
//! * `bump`: exp(−½((z − c)/w)²), centre c and width w free (time: an
//!   activation);
//! * `linear`: z;
//! * `square`: z|z| (signed; for the leg angle z², even);
//! * `hinge`: max(0, z − z₀), threshold z₀ free (a stop).
//!
//! Energy: it stores none in this bookkeeping; its power on the body mass,
//! F · ṙ, is reported as non-conservative, so the energy balance holds
//! whichever shape it has.

use crate::effect::{Effect, EnergyTerms, Hooks, Own, Snapshot};
use crate::param::{ParamSpec, Scale};
use crate::vec2::Vec2;
use serde::{Deserialize, Serialize};

/// The state variable a discovered force follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Variable {
    /// Time since touch-down (s).
    Time,
    /// Leg compression Δr = ℓ − r (m).
    LegCompression,
    /// Its rate d(ℓ − r)/dt (m/s).
    LegCompressionRate,
    /// The leg angle past the vertical, α − 90° (rad).
    LegAngle,
    /// Δr · d(ℓ − r)/dt (m²/s): Hunt–Crossley contact damping.
    #[serde(rename = "leg_compression*leg_compression_rate")]
    CompressionTimesRate,
}

impl Variable {
    /// The name the JSON uses.
    pub fn name(self) -> &'static str {
        match self {
            Variable::Time => "time",
            Variable::LegCompression => "leg_compression",
            Variable::LegCompressionRate => "leg_compression_rate",
            Variable::LegAngle => "leg_angle",
            Variable::CompressionTimesRate => "leg_compression*leg_compression_rate",
        }
    }

    /// The variable named `name` ([`Variable::name`]).
    pub fn from_name(name: &str) -> Option<Variable> {
        [
            Variable::Time,
            Variable::LegCompression,
            Variable::LegCompressionRate,
            Variable::LegAngle,
            Variable::CompressionTimesRate,
        ]
        .into_iter()
        .find(|v| v.name() == name)
    }

    /// Its SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Variable::Time => "s",
            Variable::LegCompression => "m",
            Variable::LegCompressionRate => "m/s",
            Variable::LegAngle => "rad",
            Variable::CompressionTimesRate => "m^2/s",
        }
    }

    /// The effect's name for a force that follows this variable.
    pub fn effect_name(self) -> &'static str {
        match self {
            Variable::Time => "discovered-time",
            Variable::LegCompression => "discovered-leg-compression",
            Variable::LegCompressionRate => "discovered-leg-compression-rate",
            Variable::LegAngle => "discovered-leg-angle",
            Variable::CompressionTimesRate => "discovered-hunt-crossley",
        }
    }

    /// The parameter names: amplitude, a bump's centre and width, a hinge's
    /// threshold.
    fn param_names(self) -> [&'static str; 4] {
        match self {
            Variable::Time => ["dt_amp", "dt_centre_s", "dt_width_s", "dt_threshold_s"],
            Variable::LegCompression => ["dc_amp", "dc_centre_m", "dc_width_m", "dc_threshold_m"],
            Variable::LegCompressionRate => [
                "dr_amp",
                "dr_centre_m_s",
                "dr_width_m_s",
                "dr_threshold_m_s",
            ],
            Variable::LegAngle => [
                "da_amp",
                "da_centre_rad",
                "da_width_rad",
                "da_threshold_rad",
            ],
            Variable::CompressionTimesRate => ["dh_amp", "dh_centre", "dh_width", "dh_threshold"],
        }
    }

    /// The variable's value at `snap`.
    pub fn value(self, snap: &Snapshot<'_>) -> f64 {
        self.value_of(
            snap.t,
            snap.shortening(),
            snap.shortening_rate(),
            snap.leg.angle,
        )
    }

    /// The variable's value from time `t` (s), compression `dr` (m), its rate
    /// `rate` (m/s) and the leg angle `alpha` (rad).
    pub fn value_of(self, t: f64, dr: f64, rate: f64, alpha: f64) -> f64 {
        match self {
            Variable::Time => t,
            Variable::LegCompression => dr,
            Variable::LegCompressionRate => rate,
            Variable::LegAngle => alpha - std::f64::consts::FRAC_PI_2,
            Variable::CompressionTimesRate => dr * rate,
        }
    }
}

/// The shape g of the variable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Shape {
    /// exp(−½((z − centre)/width)²).
    Bump {
        /// Centre (the variable's unit).
        centre: f64,
        /// Width, the Gaussian's standard deviation (the variable's unit).
        width: f64,
    },
    /// z.
    Linear,
    /// z|z| (z² for the leg angle).
    Square,
    /// max(0, z − threshold).
    Hinge {
        /// Threshold (the variable's unit).
        threshold: f64,
    },
}

impl Shape {
    /// g(z) for `variable` with the shape's parameters `q` (centre, width,
    /// or threshold; ignored where the shape has none).
    pub fn eval(self, variable: Variable, z: f64, q: &[f64]) -> f64 {
        match self {
            Shape::Bump { .. } => {
                let w = q.get(1).copied().unwrap_or(1.0).abs().max(1e-12);
                (-0.5 * ((z - q.first().copied().unwrap_or(0.0)) / w).powi(2)).exp()
            }
            Shape::Linear => z,
            Shape::Square if variable == Variable::LegAngle => z * z,
            Shape::Square => z * z.abs(),
            Shape::Hinge { .. } => (z - q.first().copied().unwrap_or(0.0)).max(0.0),
        }
    }

    /// The shape's own parameters as declared (centre and width, or
    /// threshold), in the order of the effect's parameters after the
    /// amplitude.
    pub fn own(self) -> Vec<f64> {
        match self {
            Shape::Bump { centre, width } => vec![centre, width],
            Shape::Hinge { threshold } => vec![threshold],
            Shape::Linear | Shape::Square => vec![],
        }
    }
}

/// A discovered force as a file holds it (`--effects …,discovered:FILE.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DiscoveredSpec {
    /// What it follows.
    pub variable: Variable,
    /// Its shape, with the shape's parameters where they were found.
    pub shape: Shape,
    /// The amplitude found (N per unit of g), the fit's start.
    pub amplitude: f64,
    /// Largest |amplitude| the fit may reach.
    pub amplitude_limit: f64,
    /// Where it was found and what it explained, for the user (free text).
    #[serde(default)]
    pub note: String,
}

impl DiscoveredSpec {
    /// The unit of the amplitude: N per unit of g.
    pub fn amplitude_unit(&self) -> &'static str {
        match (self.shape, self.variable) {
            (Shape::Bump { .. }, _) => "N",
            (Shape::Square, Variable::LegAngle) => "N/rad^2",
            (Shape::Square, Variable::LegCompression) => "N/m^2",
            (Shape::Square, Variable::LegCompressionRate) => "N s^2/m^2",
            (Shape::Square, Variable::Time) => "N/s^2",
            (Shape::Square, Variable::CompressionTimesRate) => "N s^2/m^4",
            (_, Variable::Time) => "N/s",
            (_, Variable::LegCompression) => "N/m",
            (_, Variable::LegCompressionRate) => "N s/m",
            (_, Variable::LegAngle) => "N/rad",
            (_, Variable::CompressionTimesRate) => "N s/m^2",
        }
    }

    /// The formula, e.g. `A · exp(−½((time − c)/w)²)`.
    pub fn formula(&self) -> String {
        let z = self.variable.name();
        match self.shape {
            Shape::Bump { .. } => format!("A * exp(-0.5 * (({z} - c) / w)^2)"),
            Shape::Linear => format!("A * {z}"),
            Shape::Square if self.variable == Variable::LegAngle => format!("A * {z}^2"),
            Shape::Square => format!("A * {z} * |{z}|"),
            Shape::Hinge { .. } => format!("A * max(0, {z} - z0)"),
        }
    }
}

/// The effect of a [`DiscoveredSpec`].
#[derive(Debug, Clone)]
pub struct Discovered {
    spec: DiscoveredSpec,
    params: Vec<ParamSpec>,
}

impl Discovered {
    /// The effect of `spec`; an error in words when its numbers are not
    /// finite, its limit is not positive, or a width is not positive.
    pub fn new(spec: DiscoveredSpec) -> Result<Discovered, String> {
        let a = spec.amplitude;
        let lim = spec.amplitude_limit;
        if !a.is_finite() || !lim.is_finite() || lim <= 0.0 || a.abs() > lim {
            return Err(format!(
                "amplitude {a} and amplitude_limit {lim} must be finite, the limit positive and at least |amplitude|"
            ));
        }
        let names = spec.variable.param_names();
        let unit = spec.amplitude_unit();
        let mut params = vec![ParamSpec {
            name: names[0],
            unit,
            description: "amplitude of the discovered leg force",
            default: a,
            default_source: "found in a fit's residual (takeoff diagnose)",
            lower: -lim,
            upper: lim,
            typical: (-lim / 3.0, lim / 3.0),
            scale: Scale::Linear,
            neutral: Some(0.0),
        }];
        let vunit = spec.variable.unit();
        match spec.shape {
            Shape::Bump { centre, width } => {
                if !(centre.is_finite() && width.is_finite() && width > 0.0) {
                    return Err(format!(
                        "a bump needs a finite centre and a positive width (got {centre}, {width})"
                    ));
                }
                let span = 4.0 * width.abs().max(1e-9);
                params.push(ParamSpec {
                    name: names[1],
                    unit: vunit,
                    description: "centre of the discovered force's bump",
                    default: centre,
                    default_source: "found in a fit's residual (takeoff diagnose)",
                    lower: centre - span,
                    upper: centre + span,
                    typical: (centre - width, centre + width),
                    scale: Scale::Linear,
                    neutral: None,
                });
                params.push(ParamSpec {
                    name: names[2],
                    unit: vunit,
                    description: "width (standard deviation) of the discovered force's bump",
                    default: width,
                    default_source: "found in a fit's residual (takeoff diagnose)",
                    lower: width / 4.0,
                    upper: width * 4.0,
                    typical: (width / 2.0, width * 2.0),
                    scale: Scale::Log,
                    neutral: None,
                });
            }
            Shape::Hinge { threshold } => {
                if !threshold.is_finite() {
                    return Err(format!(
                        "a hinge needs a finite threshold (got {threshold})"
                    ));
                }
                let span = threshold.abs().max(1e-6);
                params.push(ParamSpec {
                    name: names[3],
                    unit: vunit,
                    description: "threshold beyond which the discovered force acts",
                    default: threshold,
                    default_source: "found in a fit's residual (takeoff diagnose)",
                    lower: threshold - span,
                    upper: threshold + span,
                    typical: (threshold - 0.5 * span, threshold + 0.5 * span),
                    scale: Scale::Linear,
                    neutral: None,
                });
            }
            Shape::Linear | Shape::Square => {}
        }
        Ok(Discovered { spec, params })
    }

    /// Its spec.
    pub fn spec(&self) -> &DiscoveredSpec {
        &self.spec
    }

    /// The force along the leg (N) for parameters `p` at the state (time,
    /// compression, its rate, leg angle).
    pub fn force(&self, p: &[f64], t: f64, dr: f64, rate: f64, alpha: f64) -> f64 {
        let z = self.spec.variable.value_of(t, dr, rate, alpha);
        p[0] * self.spec.shape.eval(self.spec.variable, z, &p[1..])
    }
}

impl Effect for Discovered {
    fn name(&self) -> &'static str {
        self.spec.variable.effect_name()
    }
    fn description(&self) -> &'static str {
        "A force along the leg found in a fit's residual: an amplitude times one shape \
         (bump, linear, signed square, hinge) of one state variable (time, compression, \
         compression rate, leg angle, or compression times its rate)."
    }
    fn signature(&self) -> &'static str {
        "the force the diagnosis found missing, with the dependence it found"
    }
    fn discovered_spec(&self) -> Option<&DiscoveredSpec> {
        Some(&self.spec)
    }
    fn params(&self) -> &[ParamSpec] {
        &self.params
    }
    fn hooks(&self) -> Hooks {
        Hooks {
            forces: true,
            ..Hooks::NONE
        }
    }
    fn forces(
        &self,
        p: &[f64],
        snap: &Snapshot<'_>,
        _own: &Own<'_>,
        leg_force: &mut f64,
        _b: &mut [Vec2],
    ) {
        let z = self.spec.variable.value(snap);
        *leg_force += p[0] * self.spec.shape.eval(self.spec.variable, z, &p[1..]);
    }
    fn energy(&self, p: &[f64], snap: &Snapshot<'_>, _own: &Own<'_>) -> EnergyTerms {
        let z = self.spec.variable.value(snap);
        EnergyTerms {
            stored: 0.0,
            power: p[0] * self.spec.shape.eval(self.spec.variable, z, &p[1..]) * snap.leg.rate,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shapes_give_their_formulas() {
        // Source: the formulas of the module docs.
        let v = Variable::Time;
        let b = Shape::Bump {
            centre: 0.08,
            width: 0.02,
        };
        assert!((b.eval(v, 0.08, &[0.08, 0.02]) - 1.0).abs() < 1e-15);
        assert!((b.eval(v, 0.10, &[0.08, 0.02]) - (-0.5f64).exp()).abs() < 1e-15);
        assert_eq!(
            Shape::Square.eval(Variable::LegCompressionRate, -2.0, &[]),
            -4.0
        );
        assert_eq!(Shape::Square.eval(Variable::LegAngle, -2.0, &[]), 4.0);
        let h = Shape::Hinge { threshold: 0.1 };
        assert_eq!(h.eval(Variable::LegCompression, 0.05, &[0.1]), 0.0);
        assert!((h.eval(Variable::LegCompression, 0.15, &[0.1]) - 0.05).abs() < 1e-15);
    }

    #[test]
    fn a_spec_round_trips_and_declares_its_parameters() {
        let spec = DiscoveredSpec {
            variable: Variable::Time,
            shape: Shape::Bump {
                centre: 0.08,
                width: 0.02,
            },
            amplitude: 450.0,
            amplitude_limit: 4500.0,
            note: String::new(),
        };
        let text = serde_json::to_string(&spec).unwrap();
        assert!(text.contains("\"variable\":\"time\""), "{text}");
        assert!(text.contains("\"kind\":\"bump\""), "{text}");
        let back: DiscoveredSpec = serde_json::from_str(&text).unwrap();
        assert_eq!(back, spec);
        let e = Discovered::new(spec).unwrap();
        assert_eq!(e.name(), "discovered-time");
        let names: Vec<&str> = e.params().iter().map(|p| p.name).collect();
        assert_eq!(names, ["dt_amp", "dt_centre_s", "dt_width_s"]);
        assert_eq!(e.params()[0].neutral, Some(0.0));
        // 450 N at the centre.
        assert!((e.force(&[450.0, 0.08, 0.02], 0.08, 0.0, 0.0, 1.0) - 450.0).abs() < 1e-12);
        let bad = DiscoveredSpec {
            amplitude_limit: 0.0,
            ..back
        };
        assert!(Discovered::new(bad).is_err());
    }

    #[test]
    fn each_variable_is_found_by_its_name_and_each_shape_writes_its_formula() {
        // Source: the names and formulas of the module docs; the leg angle's
        // square is z² (an angle past the vertical squares to the same
        // force), every other variable's is the signed z|z|.
        let all = [
            Variable::Time,
            Variable::LegCompression,
            Variable::LegCompressionRate,
            Variable::LegAngle,
            Variable::CompressionTimesRate,
        ];
        for v in all {
            assert_eq!(Variable::from_name(v.name()), Some(v), "{}", v.name());
        }
        assert_eq!(Variable::from_name("leg_speed"), None);
        assert_eq!(Variable::from_name(""), None);
        let formula = |v, shape| spec(v, shape).formula();
        assert_eq!(
            formula(Variable::LegAngle, Shape::Square),
            "A * leg_angle^2"
        );
        assert_eq!(
            formula(Variable::LegCompression, Shape::Square),
            "A * leg_compression * |leg_compression|"
        );
        assert_eq!(formula(Variable::Time, Shape::Linear), "A * time");
        assert_eq!(
            formula(Variable::LegCompression, Shape::Hinge { threshold: 0.01 }),
            "A * max(0, leg_compression - z0)"
        );
        assert_eq!(
            formula(
                Variable::Time,
                Shape::Bump {
                    centre: 0.05,
                    width: 0.01
                }
            ),
            "A * exp(-0.5 * ((time - c) / w)^2)"
        );
    }

    fn spec(variable: Variable, shape: Shape) -> DiscoveredSpec {
        DiscoveredSpec {
            variable,
            shape,
            amplitude: 1.0,
            amplitude_limit: 1e6,
            note: String::new(),
        }
    }

    #[test]
    fn each_variable_is_read_from_the_state_and_each_amplitude_has_its_unit() {
        // Source: the definitions by hand at t = 0.1 s, Δr = 0.05 m,
        // dΔr/dt = 2 m/s, α = 100°; units by dimensional analysis, N per
        // unit of the shape (a bump has none; a square z|z| the unit of z²).
        let (t, dr, rate, alpha) = (0.1, 0.05, 2.0, 100f64.to_radians());
        let value = |v: Variable| v.value_of(t, dr, rate, alpha);
        assert_eq!(value(Variable::Time), 0.1);
        assert_eq!(value(Variable::LegCompression), 0.05);
        assert_eq!(value(Variable::LegCompressionRate), 2.0);
        assert!((value(Variable::LegAngle) - 10f64.to_radians()).abs() < 1e-15);
        assert!((value(Variable::CompressionTimesRate) - 0.1).abs() < 1e-15);
        let units = [
            (Variable::Time, "N/s", "N/s^2"),
            (Variable::LegCompression, "N/m", "N/m^2"),
            (Variable::LegCompressionRate, "N s/m", "N s^2/m^2"),
            (Variable::LegAngle, "N/rad", "N/rad^2"),
            (Variable::CompressionTimesRate, "N s/m^2", "N s^2/m^4"),
        ];
        for (v, linear, square) in units {
            assert_eq!(spec(v, Shape::Linear).amplitude_unit(), linear, "{v:?}");
            let hinge = Shape::Hinge { threshold: 0.0 };
            assert_eq!(spec(v, hinge).amplitude_unit(), linear, "{v:?}");
            assert_eq!(spec(v, Shape::Square).amplitude_unit(), square, "{v:?}");
            let bump = Shape::Bump {
                centre: 0.0,
                width: 1.0,
            };
            assert_eq!(spec(v, bump).amplitude_unit(), "N", "{v:?}");
            // The amplitude parameter carries that unit.
            let e = Discovered::new(spec(v, Shape::Square)).unwrap();
            assert_eq!(e.params()[0].unit, square);
        }
        // Off its centre a bump is below 1, so the amplitude is a factor:
        // 450 N e^(−½) one width away.
        let bump = Discovered::new(DiscoveredSpec {
            amplitude: 450.0,
            ..spec(
                Variable::Time,
                Shape::Bump {
                    centre: 0.08,
                    width: 0.02,
                },
            )
        })
        .unwrap();
        let f = bump.force(&[450.0, 0.08, 0.02], 0.10, 0.0, 0.0, 1.0);
        assert!((f - 450.0 * (-0.5f64).exp()).abs() < 1e-12, "{f}");
    }

    #[test]
    fn a_discovered_force_linear_in_compression_is_a_stiffer_leg_spring() {
        // Source: Eq. 5. A leg force A Δr added to the spring k Δr is the
        // spring k + A: the same stance, to the integrator's tolerance.
        use crate::model::Model;
        use crate::registry::Registry;
        use crate::simulate::SimSettings;
        use std::sync::Arc;
        let spring = Registry::builtin().get("leg-spring").unwrap();
        let extra = Discovered::new(DiscoveredSpec {
            amplitude: 4_000.0,
            ..spec(Variable::LegCompression, Shape::Linear)
        })
        .unwrap();
        let with = Model::new("leg-spring+discovered", vec![spring, Arc::new(extra)]).unwrap();
        let mut p = with.defaults();
        with.set(&mut p, "k", 18_000.0).unwrap();
        let plain = Model::preset("spring-mass").unwrap();
        let mut q = plain.defaults();
        plain.set(&mut q, "k", 22_000.0).unwrap();
        let settings = SimSettings::PRECISE;
        let (a, b) = (
            with.simulate(&p, &settings).unwrap(),
            plain.simulate(&q, &settings).unwrap(),
        );
        let (ta, tb) = (a.takeoff_time().unwrap(), b.takeoff_time().unwrap());
        assert!((ta - tb).abs() < 1e-9, "take-off {ta} vs {tb} s");
        for i in 0..50 {
            let t = ta.min(tb) * i as f64 / 50.0;
            let (fa, fb) = (a.grf_at(t), b.grf_at(t));
            assert!((fa - fb).norm() < 1e-6, "t = {t}: {fa:?} vs {fb:?}");
        }
    }
}
