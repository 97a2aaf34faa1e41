//! The values of a skeleton's subject parameters (`param NAME: TYPE`),
//! gathered at the edge from, highest precedence first: `--param
//! NAME=VALUE`, `--params FILE` (a Vicon `.vsk` or a Nexus `.mp`), the
//! project file's `[params]` table, the project file's `params = "FILE"`,
//! and else the parameter's default (which `eval` evaluates). The eval
//! stage gets them as data ([`ParamValues`]).
//!
//! A file's 0 for a parameter that has a default is Vicon's "not
//! measured": that file gives no value for it, and when the default ends up
//! applying, the build says so once on stderr.

use std::path::{Path, PathBuf};

use clap::Args;
use miette::miette;

use crate::config::{Project, TableParam, TableValue};
use crate::diagnostics::{codes, Diagnostic};
use crate::eval::params::{GivenParam, ParamSource, ParamValues};
use crate::import::params::{self as files, Entry, NumberProblem};
use crate::resolve::ir::{self, ParamType};
use crate::resolve::suggest;
use crate::source::{FileId, SourceMap};

/// The flags that give parameters values (`build`, `check`, `tree`).
#[derive(Debug, Clone, Args, Default)]
pub struct ParamArgs {
    /// Give the parameter NAME a value (repeatable); a Length needs its
    /// unit: `--param LeftLegLength=940mm`, a Number may be in degrees
    /// (`28.6deg`). Wins over every file.
    #[arg(long = "param", value_name = "NAME=VALUE")]
    pub param: Vec<String>,
    /// Read the parameters from a Vicon subject file (.vsk) or a Nexus .mp
    /// file (millimetres and radians); wins over skelc.toml's `params`.
    #[arg(long = "params", value_name = "FILE")]
    pub params: Option<PathBuf>,
}

/// One `--param NAME=VALUE`, split.
#[derive(Debug, Clone, PartialEq)]
struct Flag<'a> {
    name: &'a str,
    value: &'a str,
}

impl ParamArgs {
    /// Every `--param`, split at its `=`; a usage error (exit 2) when one
    /// has none.
    fn flags(&self) -> miette::Result<Vec<Flag<'_>>> {
        self.param
            .iter()
            .map(|given| match given.split_once('=') {
                Some((name, value)) if !name.trim().is_empty() => Ok(Flag {
                    name: name.trim(),
                    value: value.trim(),
                }),
                _ => Err(miette!(
                    help = "write the name, `=` and the value, e.g. `--param LeftLegLength=940mm`",
                    "`--param {}` is not `NAME=VALUE`",
                    given.escape_debug()
                )),
            })
            .collect()
    }
}

/// The sources of values read for a run: the files read once, each
/// skeleton's values taken from them by [`Inputs::values`].
pub struct Inputs<'a> {
    flags: Vec<Flag<'a>>,
    /// `--params FILE`: the file as named and its entries.
    file: Option<(String, Vec<Entry>)>,
    /// The project file: its path as shown, its table.
    table: Option<(String, &'a [TableParam])>,
    /// The project file's `params = "FILE"`: as shown, and its entries.
    project_file: Option<(String, Vec<Entry>)>,
    /// The files' own problems (a file that does not parse).
    pub diagnostics: Vec<Diagnostic>,
}

/// The values of one skeleton's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Gathered {
    pub values: ParamValues,
    /// The problems with the values this skeleton uses.
    pub diagnostics: Vec<Diagnostic>,
    /// The note for stderr when a file's 0 left a parameter at its
    /// default (said once per build).
    pub unmeasured: Option<String>,
}

/// Reads `--params FILE` and the project file's `params = "FILE"` into
/// `sources`, once for a run. `Err` when a file cannot be read at all.
pub fn read<'a>(
    args: &'a ParamArgs,
    project: Option<&'a Project>,
    sources: &mut SourceMap,
) -> miette::Result<Inputs<'a>> {
    let mut inputs = Inputs {
        flags: args.flags()?,
        file: None,
        table: project.map(|p| (p.path.display().to_string(), p.params.as_slice())),
        project_file: None,
        diagnostics: Vec::new(),
    };
    if let Some(path) = &args.params {
        inputs.file = read_file(path, sources, &mut inputs.diagnostics)?;
    }
    if let Some(path) = project.and_then(|p| p.params_file.as_ref()) {
        inputs.project_file = read_file(path, sources, &mut inputs.diagnostics)?;
    }
    Ok(inputs)
}

/// Every skeleton's values for a run over several files (`check`): the
/// values per program and skeleton, in their order, and every problem
/// (the files', each skeleton's values', and the `--param` names none of
/// the skeletons declares).
///
/// Without `resolved` (some file had errors, so its skeletons are not in
/// `programs`), a `--param` no skeleton declares is not reported: it may
/// be one of the missing skeletons'.
pub fn for_programs(
    args: &ParamArgs,
    project: Option<&Project>,
    programs: &[ir::Program],
    resolved: bool,
    sources: &mut SourceMap,
) -> miette::Result<(Vec<Vec<ParamValues>>, Vec<Diagnostic>)> {
    let inputs = read(args, project, sources)?;
    let mut problems = inputs.diagnostics.clone();
    if resolved {
        problems.extend(inputs.unknown_flags(programs.iter().flat_map(|p| &p.skeletons)));
    }
    let values = programs
        .iter()
        .map(|program| {
            program
                .skeletons
                .iter()
                .map(|skeleton| {
                    let gathered = inputs.values(&skeleton.params);
                    problems.extend(gathered.diagnostics);
                    gathered.values
                })
                .collect()
        })
        .collect();
    // Skeletons that share a parameter (a base and the skeleton that
    // extends it) read the same value from the same place: one problem.
    let mut seen = Vec::new();
    problems.retain(|d| {
        let key = (d.code.id, d.message.clone(), d.primary().map(|l| l.span));
        let first = !seen.contains(&key);
        seen.push(key);
        first
    });
    Ok((values, problems))
}

/// Reads one parameter file: its name and entries, `None` when it is not
/// acceptable text (the diagnostic is in `diagnostics`).
fn read_file(
    path: &Path,
    sources: &mut SourceMap,
    diagnostics: &mut Vec<Diagnostic>,
) -> miette::Result<Option<(String, Vec<Entry>)>> {
    let name = path.display().to_string();
    let metadata = std::fs::metadata(path).map_err(|e| super::inputs::cannot_read(&name, &e))?;
    if metadata.is_dir() {
        return Err(miette!(
            help = "pass the subject's .vsk or .mp file",
            "`{name}` is a directory, not a parameter file"
        ));
    }
    if metadata.len() > super::inputs::MAX_SOURCE_BYTES {
        return Err(miette!(
            help = "pass the subject's .vsk or .mp file",
            "`{name}` is {} bytes, more than the {} bytes skelc reads from a parameter file",
            metadata.len(),
            super::inputs::MAX_SOURCE_BYTES
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| super::inputs::cannot_read(&name, &e))?;
    let file: FileId = match super::inputs::add_text(name.clone(), bytes, sources) {
        Ok(file) => file,
        Err(diagnostic) => {
            diagnostics.push(diagnostic);
            return Ok(None);
        }
    };
    let (entries, problems) = files::read(file, sources.text(file));
    diagnostics.extend(problems);
    Ok(Some((name, entries)))
}

/// What one source says of one parameter.
enum Said {
    /// A value.
    Value(GivenParam),
    /// A file's 0 for a parameter with a default: not measured.
    NotMeasured,
}

impl Inputs<'_> {
    /// The `--param` names no skeleton of `skeletons` declares (E0719, with
    /// the closest names they do declare): checked once for a run over
    /// several skeletons.
    pub fn unknown_flags<'s>(
        &self,
        skeletons: impl IntoIterator<Item = &'s ir::Skeleton> + Clone,
    ) -> Vec<Diagnostic> {
        let declared: Vec<&str> = skeletons
            .clone()
            .into_iter()
            .flat_map(|s| s.params.iter().map(|p| p.name.as_str()))
            .collect();
        let mut found = Vec::new();
        for flag in &self.flags {
            if declared.contains(&flag.name) {
                continue;
            }
            let names: Vec<&str> = skeletons
                .clone()
                .into_iter()
                .map(|s| s.name.as_str())
                .collect();
            let which = match names.as_slice() {
                [one] => format!("the skeleton `{one}`"),
                _ => format!("the skeletons {}", suggest::list(&names)),
            };
            let help =
                suggest::did_you_mean(&suggest::suggest(flag.name, declared.iter().copied()))
                    .unwrap_or_else(|| {
                        if declared.is_empty() {
                            format!(
                                "{which} declares no parameters: remove `--param {}`",
                                flag.name
                            )
                        } else {
                            format!("its parameters are {}", suggest::list(&declared))
                        }
                    });
            found.push(
                Diagnostic::new(
                    &codes::UNKNOWN_PARAM,
                    format!(
                        "`--param {}`: {which} declares no parameter `{}`",
                        flag.name, flag.name
                    ),
                )
                .with_help(help),
            );
        }
        found
    }

    /// The values of `params` (a skeleton's, in order), each from the
    /// highest source that gives it.
    pub fn values(&self, params: &[ir::Param]) -> Gathered {
        let mut diagnostics = Vec::new();
        let mut unmeasured = Vec::new();
        let mut values = Vec::with_capacity(params.len());
        for param in params {
            let said = [
                self.flag_value(param, &mut diagnostics),
                self.file.as_ref().and_then(|(path, entries)| {
                    file_value(param, path, entries, false, &mut diagnostics)
                }),
                self.table_value(param, &mut diagnostics),
                self.project_file.as_ref().and_then(|(path, entries)| {
                    file_value(param, path, entries, true, &mut diagnostics)
                }),
            ];
            let mut not_measured = None;
            let mut value = None;
            for said in said.into_iter().flatten() {
                match said {
                    Said::Value(given) => {
                        value = Some(given);
                        break;
                    }
                    Said::NotMeasured => not_measured = Some(param.name.as_str()),
                }
            }
            if value.is_none() {
                unmeasured.extend(not_measured);
            }
            values.push(value);
        }
        let unmeasured = (!unmeasured.is_empty()).then(|| {
            let names: Vec<String> = unmeasured.iter().map(|n| format!("`{n}`")).collect();
            let applies = if names.len() == 1 {
                "its default applies"
            } else {
                "their defaults apply"
            };
            format!(
                "skelc: note: the parameter file gives 0 (Vicon's \"not measured\") for {}: {applies}",
                join(&names)
            )
        });
        Gathered {
            values: ParamValues(values),
            diagnostics,
            unmeasured,
        }
    }

    fn flag_value(&self, param: &ir::Param, diagnostics: &mut Vec<Diagnostic>) -> Option<Said> {
        // The last `--param` of a name wins, as flags given twice do.
        let flag = self.flags.iter().rev().find(|f| f.name == param.name)?;
        match with_unit(flag.value, param.ty) {
            Ok(value) => Some(Said::Value(GivenParam {
                value,
                source: ParamSource::Flag,
            })),
            Err(problem) => {
                let shown = format!("--param {}={}", flag.name, flag.value);
                let fix = format!("--param {}={}mm", flag.name, flag.value);
                diagnostics.push(problem.diagnostic(param, flag.value, &shown, &fix));
                None
            }
        }
    }

    fn table_value(&self, param: &ir::Param, diagnostics: &mut Vec<Diagnostic>) -> Option<Said> {
        let (path, table) = self.table.as_ref()?;
        let entry = table.iter().find(|e| e.name == param.name)?;
        let parsed = match &entry.value {
            TableValue::Text(text) => with_unit(text, param.ty).map_err(|p| (p, text.clone())),
            TableValue::Number(text) => match param.ty {
                ParamType::Length => Err((ValueProblem::NoUnit, text.clone())),
                ParamType::Number => with_unit(text, param.ty).map_err(|p| (p, text.clone())),
            },
            TableValue::Other(kind) => Err((ValueProblem::NotANumber, kind.to_string())),
        };
        match parsed {
            Ok(value) => Some(Said::Value(GivenParam {
                value,
                source: ParamSource::ProjectTable {
                    path: path.clone(),
                    span: Some(entry.value_span),
                },
            })),
            Err((problem, text)) => {
                let shown = format!("{} = {text}", param.name);
                let fix = format!("{} = \"{text}mm\"", param.name);
                diagnostics.push(
                    problem
                        .diagnostic(param, &text, &shown, &fix)
                        .with_primary(entry.value_span, problem.label()),
                );
                None
            }
        }
    }
}

/// What a `.vsk` or `.mp` file says of `param`.
fn file_value(
    param: &ir::Param,
    path: &str,
    entries: &[Entry],
    project: bool,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Said> {
    let entry = entries.iter().find(|e| e.name == param.name)?;
    match entry.number() {
        Ok(value) if value == 0.0 && param.default_span.is_some() => Some(Said::NotMeasured),
        Ok(value) => {
            let span = Some(entry.value_span);
            let path = path.to_string();
            Some(Said::Value(GivenParam {
                value,
                source: if project {
                    ParamSource::ProjectParamsFile { path, span }
                } else {
                    ParamSource::ParamsFile { path, span }
                },
            }))
        }
        Err(diagnostic) => {
            diagnostics.push(diagnostic);
            None
        }
    }
}

/// Why a value written with its unit (`940mm`, `28.6deg`, `0.5`) is not
/// a value of the parameter's type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ValueProblem {
    NotANumber,
    OutOfRange,
    /// A Length without a unit.
    NoUnit,
    /// A Number given as a length.
    LengthForNumber,
    /// A Length given in degrees.
    AngleForLength,
}

impl ValueProblem {
    /// The diagnostic for a value written `shown`; `fix` is the value with
    /// the unit a Length needs.
    fn diagnostic(self, param: &ir::Param, text: &str, shown: &str, fix: &str) -> Diagnostic {
        let name = &param.name;
        match self {
            ValueProblem::NotANumber => Diagnostic::new(
                &codes::PARAM_NOT_A_NUMBER,
                format!(
                    "the value of `{name}` is not a number: `{}`",
                    text.escape_debug()
                ),
            )
            .with_help(match param.ty {
                ParamType::Length => "write a length with its unit, e.g. `940mm`",
                ParamType::Number => "write a number, or an angle in degrees, e.g. `28.6deg`",
            }),
            ValueProblem::OutOfRange => files::out_of_range(name, text),
            ValueProblem::NoUnit => Diagnostic::new(
                &codes::PARAM_UNIT,
                format!("`{shown}`: `{name}` is a Length, and `{text}` has no unit"),
            )
            .with_help(format!("write its unit: `{fix}`")),
            ValueProblem::LengthForNumber => Diagnostic::new(
                &codes::PARAM_UNIT,
                format!("`{shown}`: `{name}` is a Number, and `{text}` is a length"),
            )
            .with_help("write a plain number (radians for an angle), or degrees with `deg`"),
            ValueProblem::AngleForLength => Diagnostic::new(
                &codes::PARAM_UNIT,
                format!("`{shown}`: `{name}` is a Length, and `{text}` is an angle"),
            )
            .with_help("write a length with its unit: `mm`, `cm` or `m`"),
        }
    }

    /// The label on a value written in a file.
    fn label(self) -> &'static str {
        match self {
            ValueProblem::NotANumber => "not a number",
            ValueProblem::OutOfRange => "out of range",
            ValueProblem::NoUnit => "a Length needs its unit",
            ValueProblem::LengthForNumber => "a length, for a Number",
            ValueProblem::AngleForLength => "an angle, for a Length",
        }
    }
}

/// A value as the command line and `[params]` write it: a Length with its
/// unit (`940mm`, `94cm`, `0.94m`) into millimetres, a Number plain or in
/// degrees (`28.6deg`) into radians.
fn with_unit(text: &str, ty: ParamType) -> Result<f64, ValueProblem> {
    let text = text.trim();
    let digits = text.trim_end_matches(|c: char| c.is_ascii_alphabetic());
    // `inf` and `NaN` are all letters: a number without a unit, out of
    // range.
    let (number, unit) = if digits.is_empty() {
        (text, "")
    } else {
        (digits, &text[digits.len()..])
    };
    let scale = match (unit, ty) {
        ("", ParamType::Length) => {
            files::number(number).map_err(problem)?;
            return Err(ValueProblem::NoUnit);
        }
        ("", ParamType::Number) => 1.0,
        ("deg", ParamType::Number) => std::f64::consts::PI / 180.0,
        ("deg", ParamType::Length) => return Err(ValueProblem::AngleForLength),
        ("mm" | "cm" | "m", ParamType::Number) => return Err(ValueProblem::LengthForNumber),
        ("mm", ParamType::Length) => 1.0,
        ("cm", ParamType::Length) => 10.0,
        ("m", ParamType::Length) => 1000.0,
        _ => return Err(ValueProblem::NotANumber),
    };
    let value = files::number(number).map_err(problem)?;
    let scaled = value * scale;
    if scaled.abs() > files::MAX_MAGNITUDE {
        return Err(ValueProblem::OutOfRange);
    }
    Ok(scaled)
}

fn problem(p: NumberProblem) -> ValueProblem {
    match p {
        NumberProblem::NotANumber => ValueProblem::NotANumber,
        NumberProblem::OutOfRange => ValueProblem::OutOfRange,
    }
}

/// `a`, `a and b`, `a, b and c`.
fn join(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The skeleton the resolver makes of `params` (lines `NAME: TYPE`
    /// or `NAME: TYPE = DEFAULT`), each used by the one joint.
    fn skeleton(sources: &mut SourceMap, params: &[&str]) -> ir::Skeleton {
        let declared: String = params.iter().map(|p| format!("    param {p}\n")).collect();
        let names: Vec<&str> = params.iter().filter_map(|p| p.split(':').next()).collect();
        let sum: Vec<String> = params
            .iter()
            .zip(&names)
            .map(|(p, n)| {
                if p.contains("Length") {
                    n.to_string()
                } else {
                    format!("{n} * 1mm")
                }
            })
            .collect();
        let text = format!(
            "skeleton s {{\n{declared}    joint root = local(frame(origin = LASI, x = RASI - LASI, y = LKNE - LASI), x = {})\n}}\n",
            sum.join(" + ")
        );
        let file = sources.add("s.skel", text.clone());
        let (tree, problems) = crate::syntax::parse(file, &text);
        assert!(problems.is_empty(), "{problems:?}");
        let (program, problems) =
            crate::resolve::resolve(&tree, sources, &mut crate::resolve::NoFiles);
        assert!(!problems.iter().any(Diagnostic::is_error), "{problems:?}");
        program.skeletons.into_iter().next().expect("the skeleton")
    }

    /// Which source a value came from, and the file it names.
    fn describe(source: &ParamSource) -> String {
        match source {
            ParamSource::Flag => "--param".to_string(),
            ParamSource::ParamsFile { path, .. } => format!("--params {path}"),
            ParamSource::ProjectTable { path, .. } => format!("[params] of {path}"),
            ParamSource::ProjectParamsFile { path, .. } => format!("params of {path}"),
            ParamSource::Default => "default".to_string(),
        }
    }

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, text).expect("write");
        path
    }

    fn project(dir: &Path, text: &str, sources: &mut SourceMap) -> Project {
        let path = write(dir, "skelc.toml", text);
        crate::config::load(&path, sources).expect("a clean project file")
    }

    #[test]
    fn a_flag_wins_over_the_file_the_file_over_the_project_the_project_over_the_default() {
        let dir = tempfile::tempdir().expect("a folder");
        let mut sources = SourceMap::new();
        let params = skeleton(
            &mut sources,
            &["A: Length", "B: Length", "C: Number", "D: Length = 10mm"],
        )
        .params;
        let file = write(dir.path(), "subject.mp", "$A = 1\n$B = 2\n$D = 0\n");
        let project = project(
            dir.path(),
            "[params]\nA = \"30mm\"\nB = \"3cm\"\nC = 28.5\n",
            &mut sources,
        );
        let args = ParamArgs {
            param: vec!["A=4m".into(), "A=5mm".into()],
            params: Some(file),
        };
        let inputs = read(&args, Some(&project), &mut sources).expect("readable");
        assert_eq!(inputs.diagnostics, vec![]);
        let gathered = inputs.values(&params);
        assert_eq!(gathered.diagnostics, vec![]);
        let values: Vec<Option<(f64, String)>> = gathered
            .values
            .0
            .iter()
            .map(|v| v.as_ref().map(|g| (g.value, describe(&g.source))))
            .collect();
        let toml = project.path.display().to_string();
        let mp = args.params.as_ref().expect("a file").display().to_string();
        assert_eq!(
            values,
            [
                Some((5.0, "--param".to_string())),
                Some((2.0, format!("--params {mp}"))),
                Some((28.5, format!("[params] of {toml}"))),
                None,
            ]
        );
        // The file's 0 is "not measured": D keeps its default, said once.
        let note = gathered.unmeasured.expect("a note");
        assert!(
            note.contains("`D`") && note.contains("its default applies"),
            "{note}"
        );
    }

    #[test]
    fn the_projects_parameter_file_is_below_its_table_and_relative_to_its_folder() {
        let dir = tempfile::tempdir().expect("a folder");
        std::fs::create_dir(dir.path().join("subjects")).expect("mkdir");
        write(
            &dir.path().join("subjects"),
            "s.vsk",
            r#"<KinematicModel><Parameters><StaticParameter NAME="A" VALUE="800"/><StaticParameter NAME="B" VALUE="0"/></Parameters></KinematicModel>"#,
        );
        let mut sources = SourceMap::new();
        let params = skeleton(&mut sources, &["A: Length", "B: Length"]).params;
        let project = project(dir.path(), "params = \"subjects/s.vsk\"\n", &mut sources);
        let args = ParamArgs::default();
        let inputs = read(&args, Some(&project), &mut sources).expect("readable");
        let gathered = inputs.values(&params);
        let values: Vec<Option<f64>> = gathered
            .values
            .0
            .iter()
            .map(|v| v.as_ref().map(|g| g.value))
            .collect();
        // Without a default, a 0 is a value.
        assert_eq!(values, [Some(800.0), Some(0.0)]);
        assert!(matches!(
            &gathered.values.0[0].as_ref().expect("a value").source,
            ParamSource::ProjectParamsFile { .. }
        ));
        assert_eq!(gathered.unmeasured, None);
    }

    #[test]
    fn a_length_needs_its_unit_and_a_number_takes_degrees() {
        assert_eq!(with_unit("940mm", ParamType::Length), Ok(940.0));
        assert_eq!(with_unit("94cm", ParamType::Length), Ok(940.0));
        assert_eq!(with_unit("0.94m", ParamType::Length), Ok(940.0));
        assert_eq!(
            with_unit("940", ParamType::Length),
            Err(ValueProblem::NoUnit)
        );
        assert_eq!(
            with_unit("tall", ParamType::Length),
            Err(ValueProblem::NotANumber)
        );
        assert_eq!(
            with_unit("5km", ParamType::Length),
            Err(ValueProblem::NotANumber)
        );
        assert_eq!(
            with_unit("2000m", ParamType::Length),
            Err(ValueProblem::OutOfRange)
        );
        assert_eq!(
            with_unit("inf", ParamType::Length),
            Err(ValueProblem::OutOfRange)
        );
        assert_eq!(
            with_unit("90deg", ParamType::Length),
            Err(ValueProblem::AngleForLength)
        );
        assert_eq!(with_unit("0.5", ParamType::Number), Ok(0.5));
        assert_eq!(with_unit("1e-3", ParamType::Number), Ok(0.001));
        assert_eq!(
            with_unit("180deg", ParamType::Number),
            Ok(std::f64::consts::PI)
        );
        assert_eq!(
            with_unit("5mm", ParamType::Number),
            Err(ValueProblem::LengthForNumber)
        );
        assert_eq!(
            with_unit("NaN", ParamType::Number),
            Err(ValueProblem::OutOfRange)
        );
    }

    #[test]
    fn an_undeclared_flag_suggests_the_closest_parameter() {
        let mut sources = SourceMap::new();
        let skeleton = skeleton(&mut sources, &["LeftLegLength: Length"]);
        let args = ParamArgs {
            param: vec!["LeftLegLenght=940mm".into(), "LeftLegLength=940mm".into()],
            params: None,
        };
        let inputs = read(&args, None, &mut sources).expect("readable");
        let found = inputs.unknown_flags([&skeleton]);
        assert_eq!(found.len(), 1);
        assert_eq!(found[0].code.id, "E0719");
        assert_eq!(
            found[0].help.as_deref(),
            Some("did you mean `LeftLegLength`?")
        );
        let bad = ParamArgs {
            param: vec!["LeftLegLength".into()],
            params: None,
        };
        assert!(read(&bad, None, &mut sources).is_err());
    }
}
