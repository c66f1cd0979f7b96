//! # takeoff-model
//!
//! Long-jump take-off models after Seyfarth, Friedrichs, Wank & Blickhan
//! (1999), *Dynamics of the long jump*, J. Biomech. 32:1259–1267, built from
//! composable physical **effects**:
//!
//! | effect | paper | parameters |
//! |---|---|---|
//! | [`LegSpring`] | Eq. 5, linear leg spring | `k` (N/m) |
//! | [`LegLengthening`] | Eq. 2, ℓ(α) = ℓ0 + ε(α − α0) | `eps` (m/deg) |
//! | [`SwingMass`] | Eqs. 6–9, distal mass with nonlinear visco-elastic coupling | `mu`, `lambda`, `c`, `d`, `nu`, `v2`, `v2_angle_deg` |
//!
//! | [`CopShift`] | Sec. 3.5, the centre of pressure rolls heel to ball | `cop_shift_m`, `cop_shift_time_s` |
//! | [`LegDamping`] | viscous element parallel to the leg spring | `b` (N s/m) |
//! | [`StiffeningSpring`] | stiffness grows with compression | `k2` (N/m²) |
//!
//! and the presets `spring-mass`, `spring-mass-lengthening` and `two-mass`
//! ([`PRESETS`]). A [`Model`] is a list of effects; its parameter vector is
//! the touch-down state ([`TOUCHDOWN_PARAMS`]) followed by every effect's
//! declared parameters ([`ParamSpec`]). [`Model::simulate`] integrates one
//! stance from touch-down to take-off (or to whatever else ends it, an
//! [`Outcome`]) and returns a [`Simulation`] with dense output: ground
//! reaction forces at any instant, the c.g. path, leg length and shortening,
//! and the paper's summary numbers (contact time, x_JUMP, Δr_MAX, F_MAX, the
//! passive share of the vertical impulse). [`sweep()`] maps them over two
//! parameters in parallel (the paper's Fig. 5).
//!
//! The equations are derived in `docs/physics.md` (Newton in absolute
//! coordinates, equivalent to the paper's Eqs. 8a–d with two corrections).
//! This crate does no file IO and knows nothing of fitting.
//!
//! ## Example
//!
//! ```
//! use takeoff_model::{Model, SimSettings};
//!
//! let model = Model::preset("two-mass").unwrap();
//! let mut p = model.defaults(); // the paper's mean values
//! model.set(&mut p, "k", 15_000.0).unwrap();
//! let sim = model.simulate(&p, &SimSettings::DEFAULT).unwrap();
//! let s = sim.summary();
//! assert!(s.took_off);
//! let t_c = s.contact_time_s.unwrap();
//! assert!(t_c > 0.08 && t_c < 0.2);
//! // The GRF at any force-plate instant, here 1 kHz:
//! let times: Vec<f64> = (0..100).map(|i| i as f64 * 1e-3).collect();
//! let mut grf = vec![takeoff_model::Vec2::ZERO; times.len()];
//! sim.sample_grf(&times, &mut grf);
//! assert!(grf[50].y > 1000.0);
//! ```
//!
//! ## Writing an effect
//!
//! Implement [`Effect`]: declare parameters, override the hooks you need
//! (`forces`, `rest_length`, `pivot`, `body`, `state_derivatives`, `energy`),
//! and build a model with [`Model::new`] or register the effect in a
//! [`Registry`]. See `examples/custom_effect.rs`.

mod decoded;
pub mod dynamics;
pub mod effect;
pub mod effects;
mod error;
mod fastmath;
pub mod integrate;
mod model;
mod outcome;
pub mod param;
mod registry;
pub mod signal;
mod simulate;
mod summary;
pub mod sweep;
mod touchdown;
mod vec2;

pub use dynamics::{Dynamics, GRAVITY};
pub use effect::{
    BodySpec, Effect, EnergyTerms, Hooks, Leg, Own, Pivot, Point, RestLength, Setup, Snapshot,
};
pub use effects::{
    CopShift, Discovered, DiscoveredSpec, LegDamping, LegLengthening, LegSpring, StiffeningSpring,
    SwingMass,
};
pub use error::{DeclarationError, ModelError, SettingsError};
pub use integrate::{Limits, Method};
pub use model::{canonical_name, canonical_order, Model, MAX_BODIES};
pub use outcome::{Collapse, Divergence, Outcome, TakeOff};
pub use param::{ParamSpec, Scale};
pub use registry::{preset_effects, Registry, PRESETS};
pub use simulate::{step_record_share, Instant, SimSettings, Simulation};
pub use summary::Summary;
pub use sweep::{sweep, Axis, SweepGrid};
pub use touchdown::{TouchDown, TOUCHDOWN_LEN, TOUCHDOWN_PARAMS};
pub use vec2::Vec2;
