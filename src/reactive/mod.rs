//! The reactive layer: a vector-field controller whose guarantees are the global contracts.
//!
//! * [`diffeo`]: the diffeomorphism from the robot's freespace to a convex model world of disks.
//! * [`law`]: the sensor-based law of Arslan & Koditschek in the model world.

pub mod diffeo;
pub mod law;
