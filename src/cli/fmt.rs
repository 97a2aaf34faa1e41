//! `skelc fmt`: canonical formatting of .skel files.
//!
//! In place (atomically, and only files that change), `--check` (list the
//! unformatted files, exit 1, change nothing) or `--diff` (print what would
//! change as a unified diff, exit 1 when something would, change nothing).
//! A file with syntax errors is never formatted: its diagnostics are
//! printed and the run exits 1.

use std::path::PathBuf;

use clap::Args;

use super::Outcome;
use crate::source::SourceMap;

#[derive(Debug, Args)]
pub struct FmtArgs {
    /// The .skel files to format in place.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// List the files that are not formatted and exit 1; change nothing.
    #[arg(long)]
    pub check: bool,
    /// Show the changes formatting would make; change nothing.
    #[arg(long)]
    pub diff: bool,
}

pub fn run(args: FmtArgs) -> miette::Result<Outcome> {
    let mut problems = false;
    for path in &args.files {
        let mut sources = SourceMap::new();
        let file = match super::inputs::read_source(path, &mut sources)? {
            Ok(file) => file,
            Err(diagnostic) => {
                super::report(&[diagnostic], &sources);
                problems = true;
                continue;
            }
        };
        let text = sources.text(file).to_string();
        let (ast, diagnostics) = crate::syntax::parse(file, &text);
        if diagnostics.iter().any(|d| d.is_error()) {
            super::report(&diagnostics, &sources);
            eprintln!(
                "error: `{}` was not formatted because it has syntax errors",
                path.display()
            );
            problems = true;
            continue;
        }
        let formatted = crate::format::format_file(&ast);
        if formatted == text {
            continue;
        }
        if args.check || args.diff {
            problems = true;
            if args.check {
                println!("{}", path.display());
            }
            if args.diff {
                let name = path.display().to_string();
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
