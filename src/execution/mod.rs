//! The execution backend: a simulated Minitaur running plans with the reactive and gait layers.

pub mod sensor;
