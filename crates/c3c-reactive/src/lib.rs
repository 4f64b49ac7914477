//! The reactive layer: a vector-field controller whose guarantees are the global contracts
//! (see `docs/reactive.md`).
//!
//! * [`diffeo`]: the diffeomorphism `h` from a freespace component of a support onto
//!   a convex model world of disks.
//! * [`law`]: the sensor-based law of Arslan & Koditschek in the model world.
//! * [`conditioning`]: `|Dh|` and its condition number sampled over the freespace.
//! * [`controller`]: one control step ([`Controller`]), built for the freespace component the
//!   robot starts in (see `docs/reactive.md` for which freespace).

pub mod conditioning;
pub mod controller;
pub mod diffeo;
pub mod law;

pub use controller::{point_inputs, Controller, ReactiveParams};
