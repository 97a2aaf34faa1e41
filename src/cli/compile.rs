//! The front half of every command that reads a skeleton: read the file,
//! parse it (`.skel` or `.xml`), resolve and check it.

use std::path::Path;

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
    let mut sources = SourceMap::new();
    compile_into(path, rules, &mut sources).map(|(root, ast, program, diagnostics)| Compiled {
        sources,
        root,
        ast,
        program,
        diagnostics,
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
    let file = match super::inputs::read_source(path, sources)? {
        Ok(file) => file,
        Err(diagnostic) => {
            return Ok((None, None, ir::Program::default(), vec![diagnostic]));
        }
    };
    let text = sources.text(file).to_string();
    let (ast, mut diagnostics) = if is_xml(path) {
        let (table, mut table_diagnostics) = super::import::load_rule_table(rules, sources)?;
        let (ast, xml_diagnostics) = crate::xml::parse(file, &text, Some(&table));
        table_diagnostics.extend(xml_diagnostics);
        (ast, table_diagnostics)
    } else {
        crate::syntax::parse(file, &text)
    };
    let (program, resolve_diagnostics) =
        crate::resolve::resolve(&ast, sources, &mut super::inputs::FsLoader);
    diagnostics.extend(resolve_diagnostics);
    Ok((Some(file), Some(ast), program, diagnostics))
}
