//! How a simulated stance ended: the [`Outcome`], and why a stance that
//! did not take off stopped ([`Collapse`], [`Divergence`]).
//!
//! The reasons are enums; their text (`Display`) is also their serialised
//! form, so that result files read the same sentence they always did.

use serde::{Deserialize, Serialize};
use std::fmt;

/// How a simulated stance ended. Only `TookOff` gives a jump.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Outcome {
    /// The foot left the ground: the take-off event of the criterion in
    /// force ([`TakeOff`]) crossed zero.
    TookOff {
        /// Take-off time after touch-down (s).
        time_s: f64,
    },
    /// The leg collapsed or the body reached the ground.
    Collapsed {
        /// When (s).
        time_s: f64,
        /// What happened.
        reason: Collapse,
    },
    /// The leg force never became positive: the body left the foot at once.
    NeverLoaded {
        /// When it was detected (s).
        time_s: f64,
    },
    /// The stance lasted longer than the limit.
    TimeLimit {
        /// Time reached (s).
        time_s: f64,
    },
    /// The integrator needed more steps than allowed.
    StepLimit {
        /// Time reached (s).
        time_s: f64,
    },
    /// The solution diverged (non-finite values or a vanishing step).
    Diverged {
        /// Time of the last good state (s).
        time_s: f64,
        /// What happened.
        reason: Divergence,
    },
}

impl Outcome {
    /// True for `TookOff`.
    pub fn took_off(&self) -> bool {
        matches!(self, Outcome::TookOff { .. })
    }
    /// The time at which the stance ended, whatever the reason (s).
    pub fn time_s(&self) -> f64 {
        match *self {
            Outcome::TookOff { time_s }
            | Outcome::Collapsed { time_s, .. }
            | Outcome::NeverLoaded { time_s }
            | Outcome::TimeLimit { time_s }
            | Outcome::StepLimit { time_s }
            | Outcome::Diverged { time_s, .. } => time_s,
        }
    }
    /// The outcome's name, as its serialised form tags it (`took-off`,
    /// `collapsed`, …).
    pub fn kind(&self) -> &'static str {
        match self {
            Outcome::TookOff { .. } => "took-off",
            Outcome::Collapsed { .. } => "collapsed",
            Outcome::NeverLoaded { .. } => "never-loaded",
            Outcome::TimeLimit { .. } => "time-limit",
            Outcome::StepLimit { .. } => "step-limit",
            Outcome::Diverged { .. } => "diverged",
        }
    }
    /// A short sentence for reports.
    pub fn describe(&self) -> String {
        match self {
            Outcome::TookOff { time_s } => format!("took off after {:.1} ms", time_s * 1e3),
            Outcome::Collapsed { time_s, reason } => format!("{reason} at {:.1} ms", time_s * 1e3),
            Outcome::NeverLoaded { .. } => {
                "the leg was never loaded: the body moved away from the foot at touch-down".into()
            }
            Outcome::TimeLimit { time_s } => format!("no take-off within {time_s:.2} s"),
            Outcome::StepLimit { time_s } => {
                format!("step limit reached at {:.1} ms", time_s * 1e3)
            }
            Outcome::Diverged { time_s, reason } => format!("{reason} at {:.1} ms", time_s * 1e3),
        }
    }
}

/// When the foot leaves the ground: the criterion of the take-off event
/// (derived in `docs/physics.md` §2.6).
///
/// The two differ only in models with an extra point mass (the swing mass):
/// with none, the ground reaction force is the leg force along the leg,
/// F_G = F_leg e_r, so its vertical part F_leg sin α vanishes when the leg
/// force does (0 < α < 180° while the body is above the ground).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TakeOff {
    /// The foot leaves when the ground can no longer push: the vertical
    /// ground reaction force returns to zero (the leg spring may then be in
    /// tension: the ground is the unilateral element). Fy falls continuously
    /// to zero and is never negative; Fx does not vanish with it (a pinned
    /// foot, no friction limit). A ground force that returns to zero while
    /// the leg is still being compressed is [`Collapse::FootLifted`]. The
    /// default: the foot is released by the ground, not by the leg.
    #[default]
    GroundForce,
    /// The paper's convention: take-off when the leg force returns to zero
    /// (Δr = 0, paper Sec. 2.1). With a swing mass the coupling may still
    /// carry load then, and the GRF drops to zero in one step (41–260 N at
    /// the end of a two-mass stance); the GRF may pull on the ground in
    /// mid-stance. Kept to reproduce the paper and results computed with it
    /// (docs/physics.md §2.6).
    LegForce,
}

impl TakeOff {
    /// The criterion's name, as it is serialised (`ground-force`, `leg-force`).
    pub fn as_str(self) -> &'static str {
        match self {
            TakeOff::GroundForce => "ground-force",
            TakeOff::LegForce => "leg-force",
        }
    }

    /// The criterion of results written before there was a choice: the
    /// paper's (for reading them back).
    pub(crate) const fn legacy() -> TakeOff {
        TakeOff::LegForce
    }
}

/// Why the leg collapsed: the terminal conditions the equations of motion
/// check after every accepted step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
#[non_exhaustive]
pub enum Collapse {
    /// The body mass reached the ground (y ≤ 0).
    BodyOnGround,
    /// The leg became shorter than a fifth of its touch-down length.
    LegShortened,
    /// The vertical ground force returned to zero while the leg was still
    /// being compressed: the swing mass's rebound lifted the foot in
    /// mid-stance (under [`TakeOff::GroundForce`]).
    FootLifted,
}

/// Why the solution diverged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
#[non_exhaustive]
pub enum Divergence {
    /// The adaptive step fell below its minimum.
    StepTooSmall,
    /// A state or derivative became NaN or infinite.
    NonFinite,
}

impl Collapse {
    /// Every reason, for parsing.
    const ALL: [Collapse; 3] = [
        Collapse::BodyOnGround,
        Collapse::LegShortened,
        Collapse::FootLifted,
    ];

    /// The sentence that says what happened.
    pub fn as_str(self) -> &'static str {
        match self {
            Collapse::BodyOnGround => "the body mass reached the ground: the leg collapsed",
            Collapse::LegShortened => {
                "the leg shortened to less than 20% of its length: it collapsed"
            }
            Collapse::FootLifted => {
                "the ground force returned to zero while the leg was still being compressed: the swing mass lifted the foot before take-off"
            }
        }
    }
}

impl Divergence {
    /// Every reason, for parsing.
    const ALL: [Divergence; 2] = [Divergence::StepTooSmall, Divergence::NonFinite];

    /// The sentence that says what happened.
    pub fn as_str(self) -> &'static str {
        match self {
            Divergence::StepTooSmall => {
                "the step size fell below its minimum (stiff or singular dynamics)"
            }
            Divergence::NonFinite => "the state became NaN or infinite",
        }
    }
}

macro_rules! text_form {
    ($t:ty) => {
        impl fmt::Display for $t {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }
        impl From<$t> for String {
            fn from(r: $t) -> String {
                r.as_str().to_string()
            }
        }
        impl TryFrom<String> for $t {
            type Error = String;
            fn try_from(s: String) -> Result<$t, String> {
                <$t>::ALL
                    .into_iter()
                    .find(|r| r.as_str() == s)
                    .ok_or_else(|| format!("unknown reason `{s}`"))
            }
        }
    };
}
text_form!(Collapse);
text_form!(Divergence);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reasons_serialise_as_their_sentence_and_read_back() {
        // Source: the sentences result files held when the reasons were
        // strings (before issue 11); they must not change.
        let o = Outcome::Collapsed {
            time_s: 0.1,
            reason: Collapse::BodyOnGround,
        };
        let json = serde_json::to_string(&o).unwrap();
        assert_eq!(
            json,
            r#"{"kind":"collapsed","time_s":0.1,"reason":"the body mass reached the ground: the leg collapsed"}"#
        );
        assert_eq!(serde_json::from_str::<Outcome>(&json).unwrap(), o);
        for r in Divergence::ALL {
            let o = Outcome::Diverged {
                time_s: 0.0,
                reason: r,
            };
            let back: Outcome = serde_json::from_str(&serde_json::to_string(&o).unwrap()).unwrap();
            assert_eq!(back, o);
        }
        assert_eq!(
            Collapse::LegShortened.to_string(),
            "the leg shortened to less than 20% of its length: it collapsed"
        );
        assert!(serde_json::from_str::<Collapse>("\"no such reason\"").is_err());
    }

    #[test]
    fn the_kind_is_the_serialised_tag() {
        // Source: serde's own tag for each variant (the sweep grid and the
        // result files name outcomes by it).
        let all = [
            Outcome::TookOff { time_s: 0.1 },
            Outcome::Collapsed {
                time_s: 0.1,
                reason: Collapse::LegShortened,
            },
            Outcome::NeverLoaded { time_s: 0.0 },
            Outcome::TimeLimit { time_s: 1.0 },
            Outcome::StepLimit { time_s: 0.2 },
            Outcome::Diverged {
                time_s: 0.0,
                reason: Divergence::StepTooSmall,
            },
        ];
        for o in all {
            let v = serde_json::to_value(&o).unwrap();
            assert_eq!(v["kind"], o.kind(), "{o:?}");
        }
    }

    #[test]
    fn outcomes_describe_themselves_as_before() {
        // Source: `Outcome::describe`'s sentences before issue 11.
        let o = Outcome::Diverged {
            time_s: 0.0123,
            reason: Divergence::NonFinite,
        };
        assert_eq!(o.describe(), "the state became NaN or infinite at 12.3 ms");
    }
}
