//! tvsmc: the specialized controller generated at build time, and the command line around it.
//!
//! Pipeline (docs/architecture.md): model (`tvsmc-core`) → tracer/graph/emitter
//! (`tvsmc-codegen`, run by `build.rs`) → generated code ([`generated`]) → runtime
//! (`tvsmc-runtime`: laws, simulator) → CLI ([`cli`]).

pub mod cli;
pub mod generated;
