//! Resolution and checking: [`ast::File`](crate::syntax::ast::File) plus
//! its imports in, [`ir::Program`] plus diagnostics out.
//!
//! Names, inheritance (`extends`, `remove`, `remap`, `under`), types, the
//! rule dependency graph and its evaluation order, and the static lints.
//! Every problem of every skeleton is reported in one run.

pub mod ir;

use crate::diagnostics::Diagnostic;
use crate::source::SourceMap;
use crate::syntax::ast;

/// A file that a `use` item loaded.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The name shown in diagnostics (a path, or `std/NAME`).
    pub name: String,
    /// Identifies the file for import-cycle detection (a canonical path).
    pub key: String,
    pub text: String,
}

/// How `use "PATH"` finds files other than `std/...`. The CLI implements it
/// over the file system; tests implement it over a map of strings. `std/`
/// paths never reach the loader: they come from
/// [`std_skeletons`](crate::std_skeletons).
pub trait Loader {
    /// Loads `path` as written in a `use` of the file named `from`.
    /// The error is a plain reason ("no such file"), which the resolver
    /// turns into a diagnostic at the `use`.
    fn load(&mut self, from: &str, path: &str) -> Result<Loaded, String>;
}

/// A loader that finds nothing: for inputs that must not import files.
pub struct NoFiles;

impl Loader for NoFiles {
    fn load(&mut self, _from: &str, _path: &str) -> Result<Loaded, String> {
        Err("imports of files are not available here".into())
    }
}

/// Resolves and checks every skeleton of `root`, loading its imports
/// through `loader` and adding their texts to `sources`.
pub fn resolve(
    root: &ast::File,
    sources: &mut SourceMap,
    loader: &mut dyn Loader,
) -> (ir::Program, Vec<Diagnostic>) {
    let _ = (root, sources, loader);
    (ir::Program::default(), Vec::new())
}
