//! The fused evaluation of models built only from the built-in effects.
//!
//! The generic path (`Dynamics::evaluate` over the effects' hooks) pays for
//! the effects being trait objects: a snapshot struct, an `Own` per call, a
//! virtual call per hook, slot loops and bounds checks. When every effect of a
//! model is a built-in of a known kind ([`crate::Effect::builtin_kind`]) and energy is
//! not tracked, [`Fused`] holds their parameters in plain fields and
//! [`Fused::evaluate`] does the same arithmetic in the same order, through the
//! very functions the hooks call, so the two agree bit for bit. The
//! integrator's hot path for the two-mass preset's shape,
//! [`Fused::two_mass_plain`], is the same equations reduced by hand and
//! ordered for latency; it agrees with the others to rounding (the tests in
//! `tests/fused.rs` compare the paths over every preset and combination, to
//! 1e-11).

use super::{point, Eval, Slot};
use crate::effect::{BuiltinKind, Hooks, Leg, Pivot, RestLength, Setup};
use crate::effects::cop_shift::shift_pivot;
use crate::effects::leg_lengthening::{eps_per_rad, lengthen};
use crate::effects::swing_mass::{coupling_forces, swing_force};
use crate::vec2::{leg_angle, leg_angle_from_vertical, Vec2};

/// The hooks of the built-ins that only apply forces.
const FORCES: Hooks = Hooks {
    forces: true,
    ..Hooks::NONE
};

/// One contribution to the force along the leg, in model order.
#[derive(Debug, Clone, Copy, PartialEq)]
enum LegTerm {
    /// Nothing (padding).
    None,
    /// Linear spring k (ℓ − r).
    Spring(f64),
    /// Damper b d(ℓ − r)/dt.
    Damping(f64),
    /// Stiffening k2 (ℓ − r)² while compressed.
    Stiffening(f64),
}

/// The swing mass's constants.
#[derive(Debug, Clone, Copy)]
pub(super) struct Swing {
    /// Attachment distance λ r1(t0) (m).
    a0: f64,
    c: f64,
    d: f64,
    nu: f64,
    /// 1 / m2 (1/kg).
    inv_mass: f64,
    /// m2 (kg).
    mass: f64,
}

/// A model of built-in effects, resolved into plain numbers.
#[derive(Debug, Clone, Copy)]
pub(super) struct Fused {
    /// Centre-of-pressure shift (s, τ).
    cop: Option<(f64, f64)>,
    /// Leg lengthening ε (m/rad).
    eps: Option<f64>,
    /// The leg-force terms in model order (their sum's rounding depends on it).
    terms: [LegTerm; 3],
    /// The leg spring's k when it is the only leg-force term (the presets).
    spring_only: Option<f64>,
    swing: Option<Swing>,
    leg0: f64,
    angle0: f64,
    gravity: f64,
    inv_body_mass: f64,
    body_mass: f64,
}

impl Fused {
    /// The fused form of `slots` (every effect, in model order), or `None`
    /// when an effect is not a built-in (or does not look like one) or the
    /// energy is tracked.
    pub(super) fn new(
        slots: &[Slot],
        setup: &Setup,
        masses: &[f64],
        track_energy: bool,
    ) -> Option<Fused> {
        if track_energy {
            return None;
        }
        let mut fused = Fused {
            cop: None,
            eps: None,
            terms: [LegTerm::None; 3],
            spring_only: None,
            swing: None,
            leg0: setup.leg0,
            angle0: setup.angle0,
            gravity: setup.gravity,
            inv_body_mass: 1.0 / setup.body_mass,
            body_mass: setup.body_mass,
        };
        let mut n_terms = 0;
        let mut seen = [false; 6];
        for slot in slots {
            let kind = slot.effect.builtin_kind()?;
            if std::mem::replace(&mut seen[kind as usize], true) {
                return None;
            }
            let e = &slot.effect;
            let p = &slot.params;
            // A guard against an effect that claims a kind it is not: the
            // declarations must be the built-in's.
            let (n_params, n_bodies, hooks) = match kind {
                BuiltinKind::LegSpring
                | BuiltinKind::LegDamping
                | BuiltinKind::StiffeningSpring => (1, 0, FORCES),
                BuiltinKind::LegLengthening => (
                    1,
                    0,
                    Hooks {
                        rest_length: true,
                        ..Hooks::NONE
                    },
                ),
                BuiltinKind::CopShift => (
                    2,
                    0,
                    Hooks {
                        pivot: true,
                        ..Hooks::NONE
                    },
                ),
                BuiltinKind::SwingMass => (7, 1, FORCES),
            };
            if p.len() != n_params
                || e.bodies() != n_bodies
                || slot.bodies.len() != n_bodies
                || e.states() != 0
                || e.hooks() != hooks
            {
                return None;
            }
            let term = match kind {
                BuiltinKind::LegSpring => LegTerm::Spring(p[0]),
                BuiltinKind::LegDamping => LegTerm::Damping(p[0]),
                BuiltinKind::StiffeningSpring => LegTerm::Stiffening(p[0]),
                BuiltinKind::LegLengthening => {
                    fused.eps = Some(eps_per_rad(p[0]));
                    LegTerm::None
                }
                BuiltinKind::CopShift => {
                    fused.cop = Some((p[0], p[1]));
                    LegTerm::None
                }
                BuiltinKind::SwingMass => {
                    fused.swing = Some(Swing {
                        a0: p[1] * setup.leg0,
                        c: p[2],
                        d: p[3],
                        nu: p[4],
                        inv_mass: 1.0 / masses[slot.bodies.start],
                        mass: masses[slot.bodies.start],
                    });
                    LegTerm::None
                }
            };
            if term != LegTerm::None {
                fused.terms[n_terms] = term;
                n_terms += 1;
            }
        }
        if let [LegTerm::Spring(k), LegTerm::None, LegTerm::None] = fused.terms {
            fused.spring_only = Some(k);
        }
        Some(fused)
    }

    /// The pivot at time `t`.
    #[inline(always)]
    pub(super) fn pivot(&self, t: f64) -> Pivot {
        let mut pivot = Pivot::default();
        if let Some((s, tau)) = self.cop {
            shift_pivot(s, tau, t, &mut pivot);
        }
        pivot
    }

    /// True when the model has the swing mass (one extra body).
    #[inline(always)]
    pub(super) fn has_swing(&self) -> bool {
        self.swing.is_some()
    }

    /// True when the pivot stays at the foot and the leg force is the
    /// spring's alone (the three presets, and any leg lengthening or swing
    /// mass added to the spring).
    #[inline(always)]
    pub(super) fn is_plain(&self) -> bool {
        self.cop.is_none() && self.spring_only.is_some()
    }

    /// Adds the leg-force terms to `leg_force`, in model order, as the
    /// effects' hooks add them.
    #[inline(always)]
    fn sum_terms(&self, rest: &RestLength, leg: &Leg, leg_force: &mut f64) {
        for term in self.terms {
            match term {
                LegTerm::None => break,
                LegTerm::Spring(k) => *leg_force += k * (rest.value - leg.length),
                LegTerm::Damping(b) => *leg_force += b * (rest.rate - leg.rate),
                LegTerm::Stiffening(k2) => {
                    let dr = rest.value - leg.length;
                    if dr > 0.0 {
                        *leg_force += k2 * dr * dr;
                    }
                }
            }
        }
    }

    /// The derivative and the leg force of a plain two-mass model (the
    /// `two-mass` preset: pivot fixed at the foot, spring leg force, any leg
    /// lengthening), the integrator's hot path.
    ///
    /// The same equations as [`Fused::evaluate`], with the swing mass's
    /// geometry reduced by hand: with e_r = (x1, y1)/r, e_t = (e_r.y, −e_r.x),
    /// P = p2·e_r and S = p2·e_t,
    /// - Δq = P − a0 and Δs = S (the attachment point a0 e_r has no e_t part,
    ///   and e_r·e_r = 1);
    /// - Δq̇ = v2·e_r + α̇ S and Δṡ = v2·e_t − α̇ P (the attachment's velocity
    ///   a0 α̇ e_t and the frame's rotation combined);
    /// - the coupling force's moment about the foot, p2 × (F_q e_r + F_s e_t),
    ///   is F_q S − F_s P, and the normal force that balances it on the
    ///   massless leg is that moment times 1/r.
    ///
    /// Its order of operations is chosen for latency, because each stage of
    /// the integrator waits for the previous evaluation
    /// (`cargo bench -p takeoff-model -- eval` measures it):
    /// - 1/r² is divided out while the square root is taken (1/r = r/r²,
    ///   α̇ = (v1 × p1)/r²), and the swing mass's projections are formed from
    ///   the unnormalised products, scaled by 1/r once;
    /// - the body mass's acceleration is assembled with the factors that do
    ///   not wait for anything (e_r/m1, e_t/(r m1)) multiplied out first, so
    ///   the coupling's moment and the leg angle each join it through one
    ///   product and one sum;
    /// - the leg lengthening's share of the leg force, k ε (α − α0), is split
    ///   into k ε (π/2 − α0), a constant, and k ε times the leg's angle from
    ///   the vertical, the longest chain, which joins last.
    ///
    /// The results differ from the general form only by rounding
    /// (`tests/fused.rs` holds the two to 1e-11).
    #[inline(always)]
    pub(super) fn two_mass_plain(&self, y: &[f64], dy: &mut [f64]) -> f64 {
        let s = self.swing.as_ref().expect("a two-mass model");
        let k = self.spring_only.unwrap_or(0.0);
        let [x1, y1, u1, w1, x2, y2, u2, w2] = *<&[f64; 8]>::try_from(&y[..8]).expect("8 states");
        let r2 = x1 * x1 + y1 * y1;
        let inv_r2 = 1.0 / r2;
        let r = r2.sqrt();
        let inv_r = r * inv_r2;
        let (ex, ey) = (x1 * inv_r, y1 * inv_r);
        let angle_rate = (u1 * y1 - w1 * x1) * inv_r2;
        // P = p2·e_r, S = p2·e_t and the rates, from the raw products.
        let (p_raw, s_raw) = (x2 * x1 + y2 * y1, x2 * y1 - y2 * x1);
        let p = p_raw * inv_r;
        let sq = s_raw * inv_r;
        let dq_dot = ((u2 * x1 + w2 * y1) + angle_rate * s_raw) * inv_r;
        let ds_dot = ((u2 * y1 - w2 * x1) - angle_rate * p_raw) * inv_r;
        let dq = p - s.a0;
        let (fq, fs) = if s.c == 0.0 && s.nu == 3.0 {
            // The presets' coupling (Table 1 gives no c; ν = 3): purely
            // viscous, −d ẋ |x|³, without the sign function.
            (
                -(s.d * dq_dot) * (dq * dq * dq.abs()),
                -(s.d * ds_dot) * (sq * sq * sq.abs()),
            )
        } else {
            coupling_forces(dq, sq, dq_dot, ds_dot, s.c, s.d, s.nu)
        };
        // The leg force: the spring at the touch-down rest length, plus the
        // lengthening k ε (α − α0) = k ε (π/2 − α0) + k ε (α − π/2).
        let mut leg_const = k * (self.leg0 - r);
        let mut lengthening = 0.0;
        let mut k_eps = 0.0;
        if let Some(eps) = self.eps {
            k_eps = k * eps;
            leg_const += k_eps * (std::f64::consts::FRAC_PI_2 - self.angle0);
            lengthening = leg_angle_from_vertical(Vec2::new(x1, y1));
        }
        // The moment of the coupling force about the foot, F_q S − F_s P; the
        // normal force that balances it is moment/r along e_t.
        let moment = fq * sq - fs * p;
        let inv_m1 = self.inv_body_mass;
        let (cx, cy) = (ex * inv_m1, ey * inv_m1);
        let (nx, ny) = (cy * inv_r, -(cx * inv_r));
        let (lx, ly) = (k_eps * cx, k_eps * cy);
        let g = self.gravity;
        let d = <&mut [f64; 8]>::try_from(&mut dy[..8]).expect("8 states");
        d[0] = u1;
        d[1] = w1;
        d[2] = (leg_const * cx + moment * nx) + lengthening * lx;
        d[3] = ((leg_const * cy - g) + moment * ny) + lengthening * ly;
        d[4] = u2;
        d[5] = w2;
        d[6] = (fq * ex + fs * ey) * s.inv_mass;
        d[7] = (fq * ey - fs * ex) * s.inv_mass - g;
        leg_const + k_eps * lengthening
    }

    /// The ground reaction force at state `y` by [`Fused::two_mass_plain`]:
    /// Σ mᵢ (aᵢ + g ŷ) from its accelerations, for [`Fused::is_plain`]
    /// two-mass models. The same force as `evaluate`'s (the leg's and the
    /// coupling's forces summed) to rounding; `dy` receives the derivative.
    #[inline]
    pub(super) fn two_mass_plain_grf(&self, y: &[f64], dy: &mut [f64]) -> Vec2 {
        let m2 = self.swing.as_ref().expect("a two-mass model").mass;
        self.two_mass_plain(y, dy);
        let (m1, g) = (self.body_mass, self.gravity);
        Vec2::new(m1 * dy[2] + m2 * dy[6], m1 * (dy[3] + g) + m2 * (dy[7] + g))
    }

    /// The equations of motion, as `Dynamics::evaluate` computes them. With
    /// `FULL = false` only the derivative and the leg force are meaningful
    /// (the leg angle is then computed only when leg lengthening reads it);
    /// `SWING` must equal [`Fused::has_swing`]; `PLAIN = true` only when
    /// [`Fused::is_plain`] (the pivot and the leg force then need no tests).
    #[inline(always)]
    pub(super) fn evaluate<const FULL: bool, const SWING: bool, const PLAIN: bool>(
        &self,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
    ) -> Eval {
        let g = self.gravity;
        let pivot = if PLAIN {
            Pivot::default()
        } else {
            self.pivot(t)
        };
        let body = point(y, 0);
        let rel = body.pos - pivot.pos;
        let vrel = body.vel - pivot.vel;
        let r = rel.norm();
        let inv_r = 1.0 / r;
        let e_r = inv_r * rel;
        let e_t = Vec2::new(e_r.y, -e_r.x);
        let leg = Leg {
            length: r,
            rate: vrel.dot(e_r),
            angle: if FULL || self.eps.is_some() {
                leg_angle(rel)
            } else {
                0.0
            },
            angle_rate: vrel.dot(e_t) * inv_r,
            e_r,
            e_t,
        };
        let mut rest = RestLength {
            value: self.leg0,
            rate: 0.0,
        };
        if let Some(eps) = self.eps {
            lengthen(eps, &leg, self.angle0, &mut rest);
        }
        let mut leg_force = 0.0;
        if PLAIN {
            let k = self.spring_only.unwrap_or(0.0);
            leg_force += k * (rest.value - leg.length);
        } else if let Some(k) = self.spring_only {
            leg_force += k * (rest.value - leg.length);
        } else {
            self.sum_terms(&rest, &leg, &mut leg_force);
        }
        let inv_m1 = self.inv_body_mass;
        let (normal, grf) = if SWING {
            let s = self.swing.as_ref().expect("SWING matches the model");
            let m2 = point(y, 4);
            let f2 = swing_force(s.a0, s.c, s.d, s.nu, &pivot, &leg, &m2);
            // Moment balance of the massless leg about the pivot.
            let mut moment = 0.0;
            moment += (m2.pos - pivot.pos).cross(f2);
            let normal = moment / leg.length;
            let f1 = leg_force * e_r + normal * e_t;
            let mut grf = f1;
            grf += f2;
            let d = <&mut [f64; 8]>::try_from(&mut dy[..8]).expect("two bodies");
            d[0] = body.vel.x;
            d[1] = body.vel.y;
            d[2] = f1.x * inv_m1;
            d[3] = f1.y * inv_m1 - g;
            d[4] = m2.vel.x;
            d[5] = m2.vel.y;
            d[6] = f2.x * s.inv_mass;
            d[7] = f2.y * s.inv_mass - g;
            (normal, grf)
        } else {
            let normal = 0.0;
            let f1 = leg_force * e_r + normal * e_t;
            let d = <&mut [f64; 4]>::try_from(&mut dy[..4]).expect("one body");
            d[0] = body.vel.x;
            d[1] = body.vel.y;
            d[2] = f1.x * inv_m1;
            d[3] = f1.y * inv_m1 - g;
            (normal, f1)
        };
        Eval {
            grf,
            leg_force,
            normal_force: normal,
            leg,
            rest,
            pivot,
        }
    }
}
