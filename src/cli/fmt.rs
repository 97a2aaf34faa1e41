//! `skelc fmt`: canonical formatting of .skel files.
//!
//! In place (atomically, and only files that change), `--check` (list the
//! unformatted files, exit 1, change nothing) or `--diff` (print what would
//! change as a unified diff, exit 1 when something would, change nothing).
//! `-` reads standard input and writes the formatted text to standard
//! output (an editor's format-on-save). A file with syntax errors is never
//! formatted: its diagnostics are printed on stderr, nothing on stdout, and
//! the run exits 1. A `std/NAME` file, inside the binary, can be checked
//! (`--check`, `--diff`) but not formatted in place.

use std::path::{Path, PathBuf};

use clap::Args;
use miette::miette;

use super::inputs::std_file;
use super::Outcome;
use crate::source::{FileId, SourceMap};

#[derive(Debug, Args)]
pub struct FmtArgs {
    /// The .skel files to format in place; `-` formats standard input to
    /// standard output.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// List the files that are not formatted and exit 1; change nothing.
    #[arg(long)]
    pub check: bool,
    /// Show the changes formatting would make; change nothing.
    #[arg(long)]
    pub diff: bool,
}

/// Whether a path argument is `-`, standard input.
fn is_stdin(path: &Path) -> bool {
    path == Path::new("-")
}

/// Refuses, before anything is read or written, the arguments `fmt` cannot
/// take: an XML skeleton (fmt formats `.skel`; `import` translates XML)
/// and, without `--check` or `--diff`, a std file (it lives inside skelc).
fn refuse_arguments(args: &FmtArgs) -> miette::Result<()> {
    for path in &args.files {
        if super::compile::is_xml(path) {
            let stem = path.with_extension("skel");
            return Err(miette!(
                help = format!(
                    "translate it with `skelc import {} -o {}`, then format the .skel",
                    path.display(),
                    stem.display()
                ),
                "`{}` is an XML skeleton: `skelc fmt` formats .skel files",
                path.display()
            ));
        }
        if let Some(name) = std_file(path) {
            if !(args.check || args.diff) {
                return Err(miette!(
                    help = format!("check it with `skelc fmt --check std/{name}`"),
                    "`std/{name}` is built into skelc: fmt cannot rewrite it"
                ));
            }
        }
    }
    Ok(())
}

pub fn run(args: FmtArgs) -> miette::Result<Outcome> {
    refuse_arguments(&args)?;
    let mut problems = false;
    for path in &args.files {
        let stdin = is_stdin(path);
        let mut sources = SourceMap::new();
        let read = if stdin {
            super::inputs::read_stdin(&mut sources)?
        } else {
            super::inputs::read_source(path, &mut sources)?
        };
        let file = match read {
            Ok(file) => file,
            Err(diagnostic) => {
                super::report(&[diagnostic], &sources);
                problems = true;
                continue;
            }
        };
        let Some((text, formatted)) = format_source(file, &sources) else {
            eprintln!(
                "error: `{}` was not formatted because it has syntax errors",
                sources.name(file)
            );
            problems = true;
            continue;
        };
        let name = sources.name(file).to_string();
        if stdin && !(args.check || args.diff) {
            // Always the whole text, changed or not: the editor replaces
            // its buffer with what it reads back.
            print!("{formatted}");
            continue;
        }
        if formatted == text {
            continue;
        }
        if args.check || args.diff {
            problems = true;
            if args.check {
                println!("{name}");
            }
            if args.diff {
                let diff = similar::TextDiff::from_lines(&text, &formatted);
                print!(
                    "{}",
                    diff.unified_diff()
                        .header(&name, &format!("{name} (formatted)"))
                );
            }
        } else {
            super::output::write_atomically(path, formatted.as_bytes())?;
        }
    }
    Ok(if problems {
        Outcome::ProblemsFound
    } else {
        Outcome::Success
    })
}

/// The text of `file` and its canonical form; `None`, with the syntax
/// errors reported on stderr, when it does not parse.
fn format_source(file: FileId, sources: &SourceMap) -> Option<(String, String)> {
    let text = sources.text(file).to_string();
    let (ast, diagnostics) = crate::syntax::parse(file, &text);
    if diagnostics.iter().any(|d| d.is_error()) {
        super::report(&diagnostics, sources);
        return None;
    }
    let formatted = crate::format::format_file(&ast);
    Some((text, formatted))
}
