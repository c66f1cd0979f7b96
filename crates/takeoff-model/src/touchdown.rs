//! The touch-down state: the measured inputs of every simulation.
//!
//! These describe the whole body's centre of gravity at touch-down, as video
//! analysis measures it (paper Sec. 2.1 and 3.5: "calculated for given total
//! mass, its touch-down velocity, given initial leg length and angle of
//! attack"). They come first in every model's parameter list and are fixed
//! when fitting unless freed one by one.

use crate::param::{ParamSpec, Scale};
use serde::{Deserialize, Serialize};

/// Number of touch-down parameters at the head of every parameter vector.
pub const TOUCHDOWN_LEN: usize = 5;

/// Index of `mass_kg` in a parameter vector.
pub const MASS: usize = 0;
/// Index of `vx_m_s`.
pub const VX: usize = 1;
/// Index of `vy_m_s`.
pub const VY: usize = 2;
/// Index of `leg_length_m`.
pub const LEG_LENGTH: usize = 3;
/// Index of `angle_of_attack_deg`.
pub const ANGLE_OF_ATTACK: usize = 4;

/// Declarations of the touch-down parameters. The defaults are the paper's
/// mean values used for Fig. 5 (m = 75 kg, r0 = 1.19 m, v0 = 8.2 m/s) and the
/// angle of attack the paper's Fig. 5 optimum lies near (65°).
pub const TOUCHDOWN_PARAMS: [ParamSpec; TOUCHDOWN_LEN] = [
    ParamSpec {
        name: "mass_kg",
        unit: "kg",
        description: "body mass",
        default: 75.0,
        default_source: "paper Fig. 5 caption (m = 75 kg)",
        lower: 20.0,
        upper: 200.0,
        typical: (45.0, 110.0),
        scale: Scale::Linear,
        neutral: None,
    },
    ParamSpec {
        name: "vx_m_s",
        unit: "m/s",
        description: "horizontal c.g. velocity at touch-down (+ forward)",
        default: 8.2,
        default_source: "paper Fig. 5 caption (v0 = 8.2 m/s)",
        lower: 0.0,
        upper: 15.0,
        typical: (3.0, 11.0),
        scale: Scale::Linear,
        neutral: None,
    },
    ParamSpec {
        name: "vy_m_s",
        unit: "m/s",
        description: "vertical c.g. velocity at touch-down (+ up, so usually <= 0)",
        default: 0.0,
        default_source: "paper Sec. 3.1 (|v0y| < 1 m/s; 0)",
        lower: -5.0,
        upper: 5.0,
        typical: (-1.5, 0.5),
        scale: Scale::Linear,
        neutral: None,
    },
    ParamSpec {
        name: "leg_length_m",
        unit: "m",
        description: "distance from the ball of the foot to the c.g. at touch-down, r0",
        default: 1.19,
        default_source: "paper Fig. 5 caption (r0 = 1.19 m)",
        lower: 0.5,
        upper: 1.5,
        typical: (0.85, 1.3),
        scale: Scale::Linear,
        neutral: None,
    },
    ParamSpec {
        name: "angle_of_attack_deg",
        unit: "deg",
        description: "leg angle at touch-down, alpha0, between the ground ahead and the leg",
        default: 65.0,
        default_source: "near the paper's Fig. 5 optimum; 65 deg",
        lower: 30.0,
        upper: 90.0,
        typical: (50.0, 80.0),
        scale: Scale::Linear,
        neutral: None,
    },
];

/// A touch-down state in the units of the parameter list.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TouchDown {
    /// Body mass m (kg).
    pub mass_kg: f64,
    /// Horizontal c.g. velocity (m/s, + forward).
    pub vx_m_s: f64,
    /// Vertical c.g. velocity (m/s, + up).
    pub vy_m_s: f64,
    /// Leg length r0 from the ball of the foot to the c.g. (m).
    pub leg_length_m: f64,
    /// Angle of attack α0 (deg).
    pub angle_of_attack_deg: f64,
}

impl TouchDown {
    /// The paper's mean values for Fig. 5: m = 75 kg, r0 = 1.19 m,
    /// v0 = 8.2 m/s horizontal, α0 = 65°.
    pub const PAPER_MEAN: TouchDown = TouchDown {
        mass_kg: 75.0,
        vx_m_s: 8.2,
        vy_m_s: 0.0,
        leg_length_m: 1.19,
        angle_of_attack_deg: 65.0,
    };

    /// The values in parameter-vector order.
    pub fn to_array(&self) -> [f64; TOUCHDOWN_LEN] {
        [
            self.mass_kg,
            self.vx_m_s,
            self.vy_m_s,
            self.leg_length_m,
            self.angle_of_attack_deg,
        ]
    }

    /// Reads the head of a parameter vector.
    ///
    /// # Panics
    /// If `p` is shorter than [`TOUCHDOWN_LEN`].
    pub fn from_slice(p: &[f64]) -> TouchDown {
        TouchDown {
            mass_kg: p[MASS],
            vx_m_s: p[VX],
            vy_m_s: p[VY],
            leg_length_m: p[LEG_LENGTH],
            angle_of_attack_deg: p[ANGLE_OF_ATTACK],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_touch_down_state_is_in_parameter_vector_order() {
        // Source: TOUCHDOWN_PARAMS' order: mass, vx, vy, leg, angle; the
        // paper's means (Fig. 5).
        assert_eq!(
            TouchDown::PAPER_MEAN.to_array(),
            [75.0, 8.2, 0.0, 1.19, 65.0]
        );
        let names: Vec<&str> = TOUCHDOWN_PARAMS.iter().map(|p| p.name).collect();
        assert_eq!(
            names,
            [
                "mass_kg",
                "vx_m_s",
                "vy_m_s",
                "leg_length_m",
                "angle_of_attack_deg"
            ]
        );
    }

    #[test]
    fn the_touchdown_declarations_obey_the_declaration_rules() {
        // The touch-down state is declared like an effect's parameters but
        // belongs to no effect, so Model::new never checks it.
        crate::param::validate_specs(&TOUCHDOWN_PARAMS).unwrap();
        for p in &TOUCHDOWN_PARAMS {
            assert!(
                p.lower <= p.typical.0 && p.typical.0 < p.typical.1 && p.typical.1 <= p.upper,
                "{}: typical {:?} within [{}, {}]",
                p.name,
                p.typical,
                p.lower,
                p.upper
            );
        }
    }
}
