//! `skelc import`: translate an XML skeleton into .skel, and the loading of
//! `--rules FILE.skel[:SKELETON]` rule tables that every command reading
//! XML shares.

use std::path::{Path, PathBuf};

use clap::Args;
use miette::miette;

use super::Outcome;
use crate::diagnostics::render::Format;
use crate::diagnostics::{Diagnostic, Tally};
use crate::source::SourceMap;
use crate::xml::RuleTable;

#[derive(Debug, Args)]
pub struct ImportArgs {
    /// The XML skeleton, Vicon .vsk/.vst or OpenSim .osim file.
    pub file: PathBuf,
    /// Write the .skel here (atomically) instead of to stdout.
    #[arg(short = 'o', long = "output", value_name = "FILE.skel")]
    pub output: Option<PathBuf>,
    /// A rule table for joints without rules: FILE.skel[:SKELETON].
    #[arg(long, value_name = "FILE.skel[:SKELETON]")]
    pub rules: Option<String>,
    /// Draw each joint's rule only from the model's markers this capture
    /// (.trc or .c3d) has; the markers left out are named in comments.
    #[arg(long, visible_alias = "capture", value_name = "CAPTURE")]
    pub trc: Option<PathBuf>,
    /// How to print diagnostics (on stderr: stdout is the .skel).
    #[arg(long, value_enum, default_value = "human")]
    pub format: Format,
}

pub fn run(args: ImportArgs) -> miette::Result<Outcome> {
    if is_model(&args.file) {
        return import_model(args);
    }
    if let Some(capture) = &args.trc {
        return Err(miette!(
            help = "`--trc` chooses the markers of a Vicon or OpenSim model's rules; an XML skeleton's rules come from its rule table",
            "`--trc {}` does not apply to `{}`",
            capture.display(),
            args.file.display()
        ));
    }
    if !super::compile::is_xml(&args.file) {
        return Err(miette!(
            help = "`skelc import` translates .xml skeletons, Vicon .vsk/.vst and OpenSim .osim files; a .skel file needs no import",
            "`{}` is not an .xml file",
            args.file.display()
        ));
    }
    let compiled = super::compile::compile_file(&args.file, args.rules.as_deref())?;
    if let Some(output) = &args.output {
        let inputs = std::iter::once(&args.file).chain(&compiled.inputs);
        super::output::check_output(output, inputs)?;
    }
    let tally = super::print_diagnostics_on(
        super::Stream::Stderr,
        args.format,
        &compiled.diagnostics,
        &compiled.sources,
    );
    let Some(ast) = compiled.ast.as_ref().filter(|_| tally.errors == 0) else {
        // A machine format's stderr is the document alone.
        if !args.format.is_machine_readable() {
            eprintln!("{}", refused(tally));
        }
        return Ok(Outcome::ProblemsFound);
    };
    let skel = crate::format::format_file(ast);
    match &args.output {
        Some(output) => super::output::write_atomically(output, skel.as_bytes())?,
        None => print!("{skel}"),
    }
    Ok(Outcome::Success)
}

/// A Vicon or OpenSim model: by extension, or by its root element.
fn is_model(path: &Path) -> bool {
    let by_extension = path.extension().is_some_and(|e| {
        ["vsk", "vst", "osim"]
            .iter()
            .any(|known| e.eq_ignore_ascii_case(known))
    });
    by_extension
        || std::fs::read(path)
            .ok()
            .and_then(|bytes| {
                let head = &bytes[..bytes.len().min(4096)];
                let text = String::from_utf8_lossy(head);
                crate::import::detect(&text)
            })
            .is_some()
}

/// `skelc import` of a Vicon `.vsk`/`.vst` or an OpenSim `.osim`: the
/// model's markers and segment tree as a starter `.skel` (src/import/).
fn import_model(args: ImportArgs) -> miette::Result<Outcome> {
    if args.rules.is_some() {
        return Err(miette!(
            help = "a model's joints take their rules from its markers; `--rules` is for XML skeletons",
            "`--rules` does not apply to `{}`",
            args.file.display()
        ));
    }
    if let Some(output) = &args.output {
        super::output::check_output(output, std::iter::once(&args.file).chain(&args.trc))?;
    }
    let mut sources = SourceMap::new();
    let header = match &args.trc {
        Some(path) => match capture_header(path, &mut sources)? {
            Ok(header) => Some(header),
            Err(errors) => {
                super::print_diagnostics_on(super::Stream::Stderr, args.format, &errors, &sources);
                return Ok(Outcome::ProblemsFound);
            }
        },
        None => None,
    };
    let capture_name = args
        .trc
        .as_ref()
        .and_then(|p| p.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let capture = header.as_ref().map(|header| crate::import::Capture {
        name: &capture_name,
        header,
    });
    // An OpenSim model whose free text is in Windows-1252 is read, with
    // a warning per place (`import::decode`).
    let mut decoded = None;
    let read = super::inputs::read_source_rereading(&args.file, &mut sources, |bytes| {
        use crate::import::decode::{decode, Refused};
        match decode(bytes) {
            Ok(text) => Ok(std::mem::take(&mut decoded.insert(text).text)),
            Err(Refused::OutsideFreeText { offset }) => Err(Some((
                offset,
                "an OpenSim model is read as Windows-1252 only in free text (`<credits>`, `<publications>`, comments), not here".to_string(),
            ))),
            Err(Refused::Plain) => Err(None),
        }
    })?;
    let (ast, diagnostics) = match read {
        Ok(file) => {
            let text = sources.text(file).to_string();
            let stem = args
                .file
                .file_stem()
                .map_or_else(|| "model".into(), |s| s.to_string_lossy());
            let mut diagnostics = decoded.map_or_else(Vec::new, |d| d.warnings(file));
            let (ast, read) = crate::import::parse_against(file, &text, &stem, capture);
            diagnostics.extend(read);
            (ast, diagnostics)
        }
        Err(diagnostic) => (None, vec![diagnostic]),
    };
    let tally =
        super::print_diagnostics_on(super::Stream::Stderr, args.format, &diagnostics, &sources);
    let Some(ast) = ast.filter(|_| tally.errors == 0) else {
        if !args.format.is_machine_readable() {
            eprintln!(
                "error: nothing written: the model has {}",
                crate::diagnostics::words::count(tally.errors.max(1), "error")
            );
        }
        return Ok(Outcome::ProblemsFound);
    };
    let skel = crate::format::format_file(&ast);
    match &args.output {
        Some(output) => super::output::write_atomically(output, skel.as_bytes())?,
        None => print!("{skel}"),
    }
    Ok(Outcome::Success)
}

/// The header of the capture of `import --trc` (TRC or C3D, by content).
/// Only its errors are kept: its warnings (a C3D's assumed unit, a
/// repeated label) are about building on it, and `check --trc` and
/// `build` give them where they matter.
fn capture_header(
    path: &Path,
    sources: &mut SourceMap,
) -> miette::Result<Result<crate::capture::TrcHeader, Vec<Diagnostic>>> {
    let file = super::inputs::open_capture(path)?;
    let name = path.display().to_string();
    Ok(
        match super::inputs::read_capture_header(&name, file, sources, None, None) {
            Ok((reader, _warnings)) => Ok(reader.header().clone()),
            Err(errors) => Err(errors),
        },
    )
}

fn refused(tally: Tally) -> String {
    format!(
        "error: nothing written: the XML has {}",
        crate::diagnostics::words::count(tally.errors, "error")
    )
}

/// Loads the rule table for an XML skeleton: the `--rules` argument
/// `FILE.skel[:SKELETON]` when given, else the paper's `std/human`. The
/// table file is added to `sources` (its rules are copied into the XML's
/// tree with their spans) and its syntax errors are returned.
pub fn load_rule_table(
    spec: Option<&str>,
    sources: &mut SourceMap,
) -> miette::Result<(RuleTable, Vec<Diagnostic>)> {
    let Some(spec) = spec else {
        return Ok(RuleTable::paper_human(sources));
    };
    let (path, skeleton) = split_rules_argument(spec);
    let file = match super::inputs::read_source(Path::new(path), sources)? {
        Ok(file) => file,
        Err(diagnostic) => {
            return Err(miette!(
                help = "pass a .skel file as `--rules FILE.skel[:SKELETON]`",
                "cannot use `{path}` as a rule table: {}",
                diagnostic.message
            ))
        }
    };
    let text = sources.text(file).to_string();
    let (ast, diagnostics) = crate::syntax::parse(file, &text);
    let table = RuleTable::new(&ast, path, skeleton).map_err(|error| {
        miette!(
            help = error.help.unwrap_or_else(|| {
                "`--rules FILE.skel:SKELETON` names the skeleton whose joints supply the rules"
                    .to_string()
            }),
            "bad `--rules`: {}",
            error.reason
        )
    })?;
    Ok((table, diagnostics))
}

/// Splits `FILE.skel:SKELETON` at its last `:` when what follows is a
/// skeleton name (so that `C:\rules.skel` stays a path).
pub(super) fn split_rules_argument(spec: &str) -> (&str, Option<&str>) {
    match spec.rsplit_once(':') {
        Some((path, name)) if !path.is_empty() && crate::syntax::is_plain_name(name) => {
            (path, Some(name))
        }
        _ => (spec, None),
    }
}

#[cfg(test)]
mod tests {
    use super::split_rules_argument;

    #[test]
    fn rules_argument_names_a_skeleton_after_the_last_colon() {
        assert_eq!(
            split_rules_argument("lab/rules.skel:human"),
            ("lab/rules.skel", Some("human"))
        );
        assert_eq!(split_rules_argument("rules.skel"), ("rules.skel", None));
        assert_eq!(
            split_rules_argument(r"C:\lab\rules.skel"),
            (r"C:\lab\rules.skel", None)
        );
        assert_eq!(
            split_rules_argument(r"C:\lab\rules.skel:one_arm"),
            (r"C:\lab\rules.skel", Some("one_arm"))
        );
    }
}
