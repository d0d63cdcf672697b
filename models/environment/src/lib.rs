//! Atmosphere and environment models for the aircraft FMUs.
//!
//! - [`isa`]: the International Standard Atmosphere, exact ([`ExactIsa`],
//!   layered, with kinks) and smooth ([`SmoothIsa`], C^∞, DESIGN.md §5, the
//!   default), behind the [`Atmosphere`] trait that yields an [`AirState`].
//! - [`air_data`]: isentropic (subsonic) air-data relations: Mach number,
//!   total temperature and pressure, impact pressure, calibrated and
//!   equivalent airspeed.
//! - [`smooth`]: numerically stable softplus and logistic functions.
//!
//! Std only, no global state: every function takes the air state it needs.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod air_data;
pub mod atmosphere;
pub mod isa;
pub mod smooth;

pub use atmosphere::{AirState, Atmosphere};
pub use isa::{geometric_altitude, geopotential_altitude, ExactIsa, SmoothIsa};
