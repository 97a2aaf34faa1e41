//! The command line: the one edge of skelc that reads files, writes files
//! and prints. Each command is a thin driver over the library's stages.
//!
//! Exit codes: 0 success (warnings allowed), 1 problems found (errors, or
//! warnings under `--deny warnings`), 2 the tool could not run (bad
//! arguments, unreadable or unwritable files).

pub mod animate;
mod batch;
mod build;
pub(crate) mod check;
pub mod compile;
mod completions;
mod explain;
mod fmt;
mod gltf;
mod import;
pub mod inputs;
mod lsp;
mod markers;
pub mod output;
pub mod picture;
mod place;
mod project;
mod template;
mod tree;
mod usd;

use std::io::IsTerminal;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::diagnostics::render::{render, Format};
use crate::diagnostics::{Diagnostic, LintLevels, Tally};
use crate::source::SourceMap;

/// skelc: compile character skeletons (.skel, .xml) and motion captures
/// (.trc, .c3d) into Maya MEL, BVH, JSON, glTF and SVG.
#[derive(Debug, Parser)]
#[command(name = "skelc", version, about, max_term_width = 100)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    // Boxed: its options outweigh every other command's.
    /// Evaluate a skeleton on a capture and write the MEL that builds it.
    Build(Box<build::BuildArgs>),
    /// Run every static check (and capture checks with --trc).
    Check(check::CheckArgs),
    /// Translate an XML skeleton, a Vicon .vsk/.vst subject or an OpenSim .osim model into .skel.
    Import(import::ImportArgs),
    /// Format .skel files canonically.
    Fmt(fmt::FmtArgs),
    /// Print the long explanation of a diagnostic code.
    Explain(explain::ExplainArgs),
    /// Print the resolved joint tree of a skeleton.
    Tree(tree::TreeArgs),
    /// Show what a capture (.trc or .c3d) holds: markers, frames, rate, units, gaps.
    Markers(markers::MarkersArgs),
    /// Print the shell completion script (bash, zsh, fish, powershell).
    Completions(completions::CompletionsArgs),
    /// Run the language server for editors (on stdin and stdout).
    Lsp(lsp::LspArgs),
}

/// What `--deny` takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Deny {
    /// Turn every warning that is not allowed into an error.
    Warnings,
}

/// Lint options shared by the commands that check.
#[derive(Debug, Clone, Args, Default)]
pub struct LintArgs {
    /// Silence the lint NAME (repeatable), e.g. `--allow unused_marker`.
    #[arg(long = "allow", value_name = "NAME")]
    pub allow: Vec<String>,
    /// `--deny warnings`: fail (exit 1) on warnings too.
    #[arg(long = "deny", value_name = "WHAT")]
    pub deny: Option<Deny>,
}

impl LintArgs {
    /// The lint levels, after checking that every `--allow NAME` names a
    /// lint: a misspelt name would otherwise silence nothing, unnoticed.
    pub fn checked_levels(&self) -> miette::Result<LintLevels> {
        for name in &self.allow {
            if crate::diagnostics::codes::lint_named(name).is_none() {
                let lints: Vec<&str> = crate::diagnostics::codes::ALL
                    .iter()
                    .filter_map(|code| code.lint.map(|l| l.name))
                    .collect();
                // The same matcher as `allow NAME` in a skeleton (E0225).
                let suggest = crate::resolve::suggest::suggest;
                let help =
                    crate::resolve::suggest::did_you_mean(&suggest(name, lints.iter().copied()))
                        .unwrap_or_else(|| {
                            format!("the lints are {}", crate::resolve::suggest::list(&lints))
                        });
                return Err(miette::miette!(
                    help = help,
                    "`--allow {name}`: there is no lint named `{name}`"
                ));
            }
        }
        Ok(self.levels())
    }

    /// The lint levels as given, unchecked.
    pub fn levels(&self) -> LintLevels {
        LintLevels {
            allowed: self.allow.clone(),
            deny_warnings: self.deny == Some(Deny::Warnings),
            denied_by: None,
        }
    }
}

/// The outcome of a command that could run.
pub enum Outcome {
    /// Nothing failed.
    Success,
    /// Problems were found and reported (exit 1).
    ProblemsFound,
}

/// Runs the command line and returns the process exit code.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            let code = if err.use_stderr() { 2 } else { 0 };
            let _ = err.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(Outcome::Success) => ExitCode::SUCCESS,
        Ok(Outcome::ProblemsFound) => ExitCode::from(1),
        Err(report) => {
            eprint!(
                "{}",
                render_report(&report, stderr_is_terminal() && colour_allowed())
            );
            ExitCode::from(2)
        }
    }
}

/// Dispatches a parsed command line. `Err` means the tool could not run.
pub fn run(cli: Cli) -> miette::Result<Outcome> {
    match cli.command {
        Command::Build(args) => build::run(*args),
        Command::Check(args) => check::run(args),
        Command::Import(args) => import::run(args),
        Command::Fmt(args) => fmt::run(args),
        Command::Explain(args) => explain::run(args),
        Command::Tree(args) => tree::run(args),
        Command::Markers(args) => markers::run(args),
        Command::Completions(args) => completions::run(args),
        Command::Lsp(args) => lsp::run(args),
    }
}

/// Whether stderr is a terminal (colour is used only there).
pub fn stderr_is_terminal() -> bool {
    std::io::stderr().is_terminal()
}

/// Whether stdout is a terminal.
pub fn stdout_is_terminal() -> bool {
    std::io::stdout().is_terminal()
}

/// Whether the user allows colour at all (<https://no-color.org>).
pub fn colour_allowed() -> bool {
    std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty())
}

/// Where a command prints its diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stream {
    Stdout,
    Stderr,
}

/// Prints diagnostics in `format` and returns their tally: the machine
/// formats (json, github, sarif) on stdout, where a pipeline reads them,
/// human and short on stderr, beside every other message to people.
/// Colour only on a terminal and when `NO_COLOR` is unset.
pub fn print_diagnostics(format: Format, diagnostics: &[Diagnostic], sources: &SourceMap) -> Tally {
    let stream = if format.is_machine_readable() {
        Stream::Stdout
    } else {
        Stream::Stderr
    };
    print_diagnostics_on(stream, format, diagnostics, sources)
}

/// Prints diagnostics in `format` on `stream`, for the commands whose
/// stdout carries their output (`build` writes the MEL there, so all its
/// diagnostics go to stderr, in every format), and returns their tally.
pub fn print_diagnostics_on(
    stream: Stream,
    format: Format,
    diagnostics: &[Diagnostic],
    sources: &SourceMap,
) -> Tally {
    let terminal = match stream {
        Stream::Stdout => stdout_is_terminal(),
        Stream::Stderr => stderr_is_terminal(),
    };
    let text = render(format, diagnostics, sources, terminal && colour_allowed());
    match stream {
        Stream::Stdout => print!("{text}"),
        Stream::Stderr => eprint!("{text}"),
    }
    Tally::of(diagnostics)
}

/// Prints diagnostics to stderr for people (the format of commands that
/// take no `--format`), and returns their tally.
pub fn report(diagnostics: &[Diagnostic], sources: &SourceMap) -> Tally {
    print_diagnostics(Format::Human, diagnostics, sources)
}

/// The format chosen for diagnostics, for commands that accept `--format`.
pub fn default_format() -> Format {
    Format::Human
}

/// Renders a failure to run (a miette report: unreadable file, bad
/// argument) in plain words with its help, and never a backtrace: miette's
/// graphical handler, drawn like the human diagnostics. A report that
/// carries a registered code (E0601) is drawn as the diagnostic of that
/// code, `error[E0601]: ...` with its help, as every other coded problem
/// is; miette would print the bare code on a line of its own above it.
pub fn render_report(report: &miette::Report, color: bool) -> String {
    let registered = report
        .code()
        .and_then(|code| crate::diagnostics::codes::lookup(&code.to_string()));
    if let Some(code) = registered {
        let mut diagnostic = Diagnostic::new(code, report.to_string());
        if let Some(help) = report.help() {
            diagnostic = diagnostic.with_help(help.to_string());
        }
        return crate::diagnostics::render::human(&diagnostic, &SourceMap::new(), color);
    }
    let theme = if color {
        miette::GraphicalTheme::unicode()
    } else {
        miette::GraphicalTheme::unicode_nocolor()
    };
    let handler = miette::GraphicalReportHandler::new_themed(theme).with_width(100);
    let mut out = String::new();
    if handler.render_report(&mut out, report.as_ref()).is_err() {
        out = format!("error: {report}\n");
    }
    out
}

/// Replaces Rust's panic message and backtrace with a short request for a
/// bug report, and exits with 101. A panic is always a bug in skelc: user
/// input must produce diagnostics.
pub fn install_panic_hook() {
    std::panic::set_hook(Box::new(|info| {
        let location = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!(
            "error: skelc crashed{location}; this is a bug in skelc, not in your files.\n\
             Please report it with the command line and the input files that caused it."
        );
        std::process::exit(101);
    }));
}

#[cfg(test)]
mod tests {
    use super::render_report;

    #[test]
    fn a_coded_failure_to_run_reads_like_a_diagnostic_of_its_code() {
        let report = miette::miette!(
            code = "E0601",
            help = "choose another output path with -o",
            "the output `a.skel` is the input `a.skel`: writing it would destroy the input"
        );
        assert_eq!(
            render_report(&report, false),
            "error[E0601]: the output `a.skel` is the input `a.skel`: writing it would destroy the input\n \
             = help: choose another output path with -o\n\n"
        );
    }

    #[test]
    fn an_uncoded_failure_to_run_keeps_its_message_and_help() {
        let report = miette::miette!(
            help = "pass a .trc file",
            "`x` is a directory, not a capture"
        );
        let text = render_report(&report, false);
        assert!(
            text.contains("× `x` is a directory, not a capture"),
            "{text}"
        );
        assert!(text.contains("help: pass a .trc file"), "{text}");
    }
}
