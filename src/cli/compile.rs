//! The front half of every command that reads a skeleton: read the file,
//! parse it (`.skel` or `.xml`), resolve and check it.

use std::path::{Path, PathBuf};

use crate::diagnostics::Diagnostic;
use crate::resolve::ir;
use crate::source::{FileId, SourceMap};
use crate::syntax::ast;

/// A skeleton file after the front end.
pub struct Compiled {
    pub sources: SourceMap,
    /// The input file, when it could be read as text.
    pub root: Option<FileId>,
    /// Its syntax tree, when it could be read as text.
    pub ast: Option<ast::File>,
    pub program: ir::Program,
    /// Every problem found, all stages together, in report order.
    pub diagnostics: Vec<Diagnostic>,
    /// The other files read: the `--rules` table of an XML skeleton and
    /// every file reached through `use` (an output must not replace them).
    pub inputs: Vec<PathBuf>,
}

/// Whether a path names an XML skeleton (by its extension).
pub fn is_xml(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xml"))
}

/// Reads, parses, resolves and checks one skeleton file. `rules` is the
/// `--rules FILE.skel[:SKELETON]` table for XML joints without rules.
/// `Err` only when the file cannot be read at all.
pub fn compile_file(path: &Path, rules: Option<&str>) -> miette::Result<Compiled> {
    compile_file_in(path, rules, SourceMap::new())
}

/// [`compile_file`] into a source map that already holds other texts
/// (`build`'s project file).
pub fn compile_file_in(
    path: &Path,
    rules: Option<&str>,
    mut sources: SourceMap,
) -> miette::Result<Compiled> {
    let ((root, ast, program, diagnostics), inputs) = front_end(path, rules, &mut sources)?;
    Ok(Compiled {
        sources,
        root,
        ast,
        program,
        diagnostics,
        inputs,
    })
}

/// What [`compile_into`] returns: the input file and its syntax tree (when
/// it could be read as text), the program and every diagnostic.
pub type FrontEnd = (
    Option<FileId>,
    Option<ast::File>,
    ir::Program,
    Vec<Diagnostic>,
);

/// Like [`compile_file`], adding the texts to a map shared with other
/// files, so that commands over several files (`check a.skel b.skel`)
/// render all their diagnostics together.
pub fn compile_into(
    path: &Path,
    rules: Option<&str>,
    sources: &mut SourceMap,
) -> miette::Result<FrontEnd> {
    front_end(path, rules, sources).map(|(front_end, _)| front_end)
}

/// [`compile_into`], with the other files read (see [`Compiled::inputs`]).
fn front_end(
    path: &Path,
    rules: Option<&str>,
    sources: &mut SourceMap,
) -> miette::Result<(FrontEnd, Vec<PathBuf>)> {
    let file = match super::inputs::read_source(path, sources)? {
        Ok(file) => file,
        Err(diagnostic) => {
            let nothing = (None, None, ir::Program::default(), vec![diagnostic]);
            return Ok((nothing, Vec::new()));
        }
    };
    let mut inputs = Vec::new();
    let text = sources.text(file).to_string();
    let (ast, mut diagnostics) = if is_xml(path) {
        let (table, mut table_diagnostics) = super::import::load_rule_table(rules, sources)?;
        if let Some(spec) = rules {
            inputs.push(PathBuf::from(super::import::split_rules_argument(spec).0));
        }
        let (ast, xml_diagnostics) = crate::xml::parse(file, &text, Some(&table));
        table_diagnostics.extend(xml_diagnostics);
        (ast, table_diagnostics)
    } else {
        crate::syntax::parse(file, &text)
    };
    let mut loader = super::inputs::FsLoader::default();
    let (program, resolve_diagnostics) = crate::resolve::resolve(&ast, sources, &mut loader);
    diagnostics.extend(resolve_diagnostics);
    inputs.extend(loader.files_read());
    Ok(((Some(file), Some(ast), program, diagnostics), inputs))
}
