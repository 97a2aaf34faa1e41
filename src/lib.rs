//! skelc: a compiler for character skeletons.
//!
//! The pipeline, one module per stage (see `ARCHITECTURE.md`):
//!
//! ```text
//!  .skel --syntax--+                         .trc --capture--> frames
//!                  +--> ast --resolve--> ir --+                  |
//!  .xml  --xml-----+                          +------eval--------+--> posed skeleton --emit--> MEL | JSON
//!  every stage --> Vec<Diagnostic> --diagnostics::render--> human | short | json | github | sarif
//! ```
//!
//! Nothing in the library touches the file system, stdout or stderr: the
//! `cli` module is the edge.

pub mod animate;
pub mod capture;
pub mod cli;
pub mod config;
pub mod diagnostics;
pub mod emit;
pub mod eval;
pub mod format;
pub mod import;
pub mod resolve;
pub mod source;
pub mod std_skeletons;
pub mod syntax;
pub mod xml;
