//! The JSON formats c3c writes and reads, as serde types that do both (see `docs/formats.md`).
//! This layer depends on nothing of c3c: the types here are the documents, not the engine's
//! own structures, so a format changes only when its version does.

pub mod run;
pub mod unknown;
