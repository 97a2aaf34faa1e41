//! The project file's text into a [`Project`]: pure, a function of the
//! text. Every problem is reported, each with its label in the TOML file.

use std::ops::Range;
use std::path::Path;

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use super::Project;
use crate::diagnostics::{codes, Diagnostic};
use crate::eval::{CaptureUp, MayaUp};
use crate::resolve::suggest;
use crate::source::{FileId, Span};
use crate::syntax::ast::{Axis, Unit};

/// Every key of `skelc.toml`, in the order the documentation lists them.
pub const KEYS: &[&str] = &[
    "trc",
    "allow",
    "deny",
    "scene-unit",
    "maya-up",
    "capture-up",
    "fps",
    "keep-zeros",
];

/// The frame rates `--fps` accepts.
const FPS: Range<u32> = 1..100_001;

/// Reads a project file's text. `path` is the file as users see it (its
/// folder is where `trc` is resolved from), `file` its text in the source
/// map. `Err` holds every problem found; [`super::load`] also checks that
/// the capture exists, which this does not (it reads no file).
pub fn parse(path: &Path, file: FileId, text: &str) -> Result<Project, Vec<Diagnostic>> {
    let (project, problems) = parse_all(path, file, text);
    if problems.is_empty() {
        Ok(project)
    } else {
        Err(problems)
    }
}

/// What [`parse`] read, with every problem: the project holds the keys
/// that were clean, so that [`super::load`] still checks its capture.
pub(super) fn parse_all(path: &Path, file: FileId, text: &str) -> (Project, Vec<Diagnostic>) {
    let mut reader = Reader {
        file,
        problems: Vec::new(),
    };
    let (table, errors) = DeTable::parse_recoverable(text);
    for error in &errors {
        reader.syntax_error(error, text);
    }
    let mut project = Project {
        path: path.to_path_buf(),
        file,
        trc: None,
        trc_span: None,
        allow: Vec::new(),
        deny: Vec::new(),
        scene_unit: None,
        maya_up: None,
        capture_up: None,
        fps: None,
        keep_zeros: None,
    };
    // The table is sorted by key; diagnostics follow the file's order.
    let mut entries: Vec<_> = table.get_ref().iter().collect();
    entries.sort_by_key(|(key, _)| key.span().start);
    for (key, value) in entries {
        reader.entry(&mut project, key, value);
    }
    (project, reader.problems)
}

struct Reader {
    file: FileId,
    problems: Vec<Diagnostic>,
}

impl Reader {
    fn span(&self, range: Range<usize>) -> Span {
        Span::new(self.file, range)
    }

    fn syntax_error(&mut self, error: &toml::de::Error, text: &str) {
        // The parser's messages are short phrases ("invalid key", "missing
        // assignment between key-value pairs, expected `=`"); its span is
        // the unexpected text, or the end of the file.
        let mut range = error.span().unwrap_or(text.len()..text.len());
        range.end = range.end.min(text.len());
        range.start = range.start.min(range.end);
        while !text.is_char_boundary(range.start) {
            range.start -= 1;
        }
        while !text.is_char_boundary(range.end) {
            range.end += 1;
        }
        let message = error.message().lines().next().unwrap_or("").trim();
        self.problems.push(
            Diagnostic::new(
                &codes::CONFIG_SYNTAX,
                format!("the project file is not valid TOML: {message}"),
            )
            .with_primary(self.span(range), "not valid TOML here")
            .with_help(
                "write each setting as `key = value`, e.g. `trc = \"takes/calibration.trc\"`",
            ),
        );
    }

    fn entry(
        &mut self,
        project: &mut Project,
        key: &Spanned<std::borrow::Cow<'_, str>>,
        value: &Spanned<DeValue<'_>>,
    ) {
        match key.get_ref().as_ref() {
            "trc" => {
                if let Some(text) = self.string(
                    key,
                    value,
                    "the path of a capture",
                    "trc = \"takes/calibration.trc\"",
                ) {
                    if text.trim().is_empty() {
                        self.problems.push(
                            Diagnostic::new(&codes::INVALID_CONFIG_VALUE, "`trc` is empty")
                                .with_primary(self.span(value.span()), "no path")
                                .with_help("name the capture, e.g. `trc = \"takes/calibration.trc\"`, or remove `trc`"),
                        );
                    } else {
                        let folder = project.path.parent().unwrap_or(Path::new(""));
                        project.trc = Some(folder.join(text));
                        project.trc_span = Some(self.span(value.span()));
                    }
                }
            }
            "allow" => {
                for (name, span) in self.list(key, value, "unused_marker") {
                    if self.lint(&name, span) {
                        project.allow.push(name);
                    }
                }
            }
            "deny" => {
                for (name, span) in self.list(key, value, "warnings") {
                    if name == "warnings" {
                        project.deny.push(name);
                    } else {
                        self.not_warnings(&name, span);
                    }
                }
            }
            "scene-unit" => {
                let choices = [("mm", Unit::Mm), ("cm", Unit::Cm), ("m", Unit::M)];
                project.scene_unit = self.choice(key, value, "scene unit", &choices, "cm");
            }
            "maya-up" => {
                let choices = [("y", MayaUp::Y), ("z", MayaUp::Z)];
                project.maya_up = self.choice(key, value, "Maya up axis", &choices, "y");
            }
            "capture-up" => {
                let choices = [("x", Axis::X), ("y", Axis::Y), ("z", Axis::Z)];
                let axis = self.choice(key, value, "capture axis", &choices, "z");
                project.capture_up = axis.map(|axis| CaptureUp {
                    axis,
                    key: Some(self.span(value.span())),
                });
            }
            "fps" => project.fps = self.fps(key, value),
            "keep-zeros" => match value.get_ref() {
                DeValue::Boolean(b) => project.keep_zeros = Some(*b),
                other => {
                    self.wrong_type(key, value, "`true` or `false`", other, "keep-zeros = true")
                }
            },
            unknown => self.unknown_key(unknown, key.span()),
        }
    }

    fn unknown_key(&mut self, name: &str, range: Range<usize>) {
        let close = suggest::suggest(name, KEYS.iter().copied());
        let help = suggest::did_you_mean(&close)
            .unwrap_or_else(|| format!("the keys of `skelc.toml` are {}", suggest::list(KEYS)));
        self.problems.push(
            Diagnostic::new(
                &codes::UNKNOWN_CONFIG_KEY,
                format!("unknown key `{name}` in the project file"),
            )
            .with_primary(self.span(range), "not a key of `skelc.toml`")
            .with_help(help),
        );
    }

    /// E0703: `key`'s value is not of the type it takes.
    fn wrong_type(
        &mut self,
        key: &Spanned<std::borrow::Cow<'_, str>>,
        value: &Spanned<DeValue<'_>>,
        wanted: &str,
        found: &DeValue<'_>,
        example: &str,
    ) {
        let key = key.get_ref();
        self.problems.push(
            Diagnostic::new(
                &codes::CONFIG_WRONG_TYPE,
                format!("`{key}` takes {wanted}, not {}", type_name(found)),
            )
            .with_primary(self.span(value.span()), type_name(found))
            .with_help(format!("e.g. `{example}`")),
        );
    }

    /// A string value, or E0703.
    fn string<'v>(
        &mut self,
        key: &Spanned<std::borrow::Cow<'_, str>>,
        value: &'v Spanned<DeValue<'_>>,
        wanted: &str,
        example: &str,
    ) -> Option<&'v str> {
        match value.get_ref() {
            DeValue::String(text) => Some(text.as_ref()),
            other => {
                self.wrong_type(key, value, &format!("a string, {wanted}"), other, example);
                None
            }
        }
    }

    /// The strings of a list, each with its span; a lone string is E0703
    /// with the list form as the help (`allow = ["unused_marker"]`).
    fn list(
        &mut self,
        key: &Spanned<std::borrow::Cow<'_, str>>,
        value: &Spanned<DeValue<'_>>,
        example: &str,
    ) -> Vec<(String, Span)> {
        let name = key.get_ref();
        match value.get_ref() {
            DeValue::Array(items) => {
                let mut strings = Vec::new();
                for item in items.iter() {
                    match item.get_ref() {
                        DeValue::String(text) => {
                            strings.push((text.to_string(), self.span(item.span())))
                        }
                        other => self.problems.push(
                            Diagnostic::new(
                                &codes::CONFIG_WRONG_TYPE,
                                format!(
                                    "`{name}` takes a list of strings, and this item is {}",
                                    type_name(other)
                                ),
                            )
                            .with_primary(self.span(item.span()), type_name(other))
                            .with_help(format!("e.g. `{name} = [\"{example}\"]`")),
                        ),
                    }
                }
                strings
            }
            DeValue::String(text) => {
                self.problems.push(
                    Diagnostic::new(
                        &codes::CONFIG_WRONG_TYPE,
                        format!("`{name}` takes a list, not a string"),
                    )
                    .with_primary(self.span(value.span()), "a string")
                    .with_help(format!("write a list: `{name} = [{:?}]`", text.as_ref())),
                );
                Vec::new()
            }
            other => {
                self.wrong_type(
                    key,
                    value,
                    "a list of strings",
                    other,
                    &format!("{name} = [\"{example}\"]"),
                );
                Vec::new()
            }
        }
    }

    /// Whether `name` is a lint; E0706 when it is not.
    fn lint(&mut self, name: &str, span: Span) -> bool {
        if codes::lint_named(name).is_some() {
            return true;
        }
        let lints: Vec<&str> = codes::ALL
            .iter()
            .filter_map(|code| code.lint.map(|l| l.name))
            .collect();
        let help = suggest::did_you_mean(&suggest::suggest(name, lints.iter().copied()))
            .unwrap_or_else(|| {
                "`skelc explain CODE` names the lint of a warning (`W0001` is `unused_marker`)"
                    .into()
            });
        self.problems.push(
            Diagnostic::new(
                &codes::CONFIG_UNKNOWN_LINT,
                format!("there is no lint named `{name}`"),
            )
            .with_primary(span, "not a lint")
            .with_help(help),
        );
        false
    }

    /// E0704 for an entry of `deny` other than `warnings`.
    fn not_warnings(&mut self, name: &str, span: Span) {
        let help = if codes::lint_named(name).is_some() {
            "`deny` takes `warnings` (every warning), not one lint; write `deny = [\"warnings\"]` and `allow` the lints that may warn".to_string()
        } else {
            "write `deny = [\"warnings\"]` to fail on every warning".to_string()
        };
        self.problems.push(
            Diagnostic::new(
                &codes::INVALID_CONFIG_VALUE,
                format!("`deny` takes only `warnings`, not `{name}`"),
            )
            .with_primary(span, "not `warnings`")
            .with_help(help),
        );
    }

    /// One of a few words, or E0703 / E0704 with the closest.
    fn choice<T: Copy>(
        &mut self,
        key: &Spanned<std::borrow::Cow<'_, str>>,
        value: &Spanned<DeValue<'_>>,
        what: &str,
        choices: &[(&str, T)],
        default: &str,
    ) -> Option<T> {
        let names: Vec<&str> = choices.iter().map(|(n, _)| *n).collect();
        let example = format!("{} = \"{default}\"", key.get_ref());
        let text = self.string(key, value, &format!("the {what}"), &example)?;
        if let Some((_, choice)) = choices.iter().find(|(n, _)| *n == text) {
            return Some(*choice);
        }
        let listed = suggest::list(&names).replacen(" and ", " or ", 1);
        let help = suggest::did_you_mean(&suggest::suggest(text, names.iter().copied()))
            .unwrap_or_else(|| format!("write one of {listed}, e.g. `{example}`"));
        self.problems.push(
            Diagnostic::new(
                &codes::INVALID_CONFIG_VALUE,
                format!("`{text}` is not a {what}"),
            )
            .with_primary(self.span(value.span()), format!("not {listed}"))
            .with_help(help),
        );
        None
    }

    /// A whole number of frames per second in 1..=100000, or E0703 / E0704.
    fn fps(
        &mut self,
        key: &Spanned<std::borrow::Cow<'_, str>>,
        value: &Spanned<DeValue<'_>>,
    ) -> Option<u32> {
        let number = match value.get_ref() {
            DeValue::Integer(n) => i128::from_str_radix(n.as_str(), n.radix()).ok(),
            DeValue::Float(f) => {
                let whole = f.as_str().parse::<f64>().ok().filter(|f| f.fract() == 0.0);
                match whole {
                    Some(w) if w.abs() < 1e12 => Some(w as i128),
                    _ => {
                        self.problems.push(
                            Diagnostic::new(
                                &codes::INVALID_CONFIG_VALUE,
                                format!("`fps = {}` is not a whole number of frames per second", f.as_str()),
                            )
                            .with_primary(self.span(value.span()), "not a whole number")
                            .with_help("Maya's keys take a whole number of frames per second, e.g. `fps = 30`"),
                        );
                        return None;
                    }
                }
            }
            other => {
                self.wrong_type(
                    key,
                    value,
                    "a number of frames per second",
                    other,
                    "fps = 30",
                );
                return None;
            }
        };
        match number
            .and_then(|n| u32::try_from(n).ok())
            .filter(|n| FPS.contains(n))
        {
            Some(n) => Some(n),
            None => {
                let written = &value.get_ref();
                let shown = match written {
                    DeValue::Integer(n) => n.to_string(),
                    DeValue::Float(f) => f.as_str().to_string(),
                    _ => String::new(),
                };
                self.problems.push(
                    Diagnostic::new(
                        &codes::INVALID_CONFIG_VALUE,
                        format!("`fps = {shown}` is outside 1 to 100000 frames per second"),
                    )
                    .with_primary(self.span(value.span()), "not a frame rate")
                    .with_help("e.g. `fps = 30`"),
                );
                None
            }
        }
    }
}

/// A TOML value's type in words, with its article.
fn type_name(value: &DeValue<'_>) -> &'static str {
    match value {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "a whole number",
        DeValue::Float(_) => "a number with a fraction",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date",
        DeValue::Array(_) => "a list",
        DeValue::Table(_) => "a table",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::SourceMap;

    fn read(text: &str) -> (SourceMap, Result<Project, Vec<Diagnostic>>) {
        let mut sources = SourceMap::new();
        let file = sources.add("rigs/skelc.toml", text);
        let result = parse(Path::new("rigs/skelc.toml"), file, sources.text(file));
        (sources, result)
    }

    fn problems(text: &str) -> Vec<(&'static str, String, String)> {
        let (sources, result) = read(text);
        result
            .expect_err("problems")
            .into_iter()
            .map(|d| {
                let label = d.primary().map(|l| sources.slice(l.span).to_string());
                (d.code.id, d.message, label.unwrap_or_default())
            })
            .collect()
    }

    #[test]
    fn every_key_is_read() {
        let (_, result) = read(
            "trc = \"takes/cal.trc\"\nallow = [\"unused_marker\", \"marker_gap\"]\ndeny = [\"warnings\"]\n\
             scene-unit = \"m\"\nmaya-up = \"z\"\nfps = 30\nkeep-zeros = true\n",
        );
        let project = result.expect("clean");
        assert_eq!(
            project.trc.as_deref(),
            Some(Path::new("rigs/takes/cal.trc"))
        );
        assert_eq!(project.allow, ["unused_marker", "marker_gap"]);
        assert!(project.deny_warnings());
        assert_eq!(project.scene_unit, Some(Unit::M));
        assert_eq!(project.maya_up, Some(MayaUp::Z));
        assert_eq!(project.fps, Some(30));
        assert_eq!(project.keep_zeros, Some(true));
        let (_, empty) = read("# nothing set\n");
        assert_eq!(empty.expect("clean").trc, None);
    }

    #[test]
    fn unknown_keys_suggest_the_known_ones_in_file_order() {
        assert_eq!(
            problems("zzz = 1\nkeep_zeros = true\n"),
            [
                (
                    "E0702",
                    "unknown key `zzz` in the project file".into(),
                    "zzz".into()
                ),
                (
                    "E0702",
                    "unknown key `keep_zeros` in the project file".into(),
                    "keep_zeros".into()
                ),
            ]
        );
    }

    #[test]
    fn wrong_types_are_labelled_on_the_value() {
        assert_eq!(
            problems("fps = \"30\"\nallow = \"unused_marker\"\nkeep-zeros = 1\ntrc = 3\n"),
            [
                (
                    "E0703",
                    "`fps` takes a number of frames per second, not a string".into(),
                    "\"30\"".into()
                ),
                (
                    "E0703",
                    "`allow` takes a list, not a string".into(),
                    "\"unused_marker\"".into()
                ),
                (
                    "E0703",
                    "`keep-zeros` takes `true` or `false`, not a whole number".into(),
                    "1".into()
                ),
                (
                    "E0703",
                    "`trc` takes a string, the path of a capture, not a whole number".into(),
                    "3".into()
                ),
            ]
        );
    }

    #[test]
    fn bad_values_and_lints() {
        assert_eq!(
            problems("scene-unit = \"km\"\nfps = 0\nallow = [\"unused_markers\"]\ndeny = [\"errors\"]\nfps2 = 1\n"),
            [
                ("E0704", "`km` is not a scene unit".into(), "\"km\"".into()),
                ("E0704", "`fps = 0` is outside 1 to 100000 frames per second".into(), "0".into()),
                ("E0706", "there is no lint named `unused_markers`".into(), "\"unused_markers\"".into()),
                ("E0704", "`deny` takes only `warnings`, not `errors`".into(), "\"errors\"".into()),
                ("E0702", "unknown key `fps2` in the project file".into(), "fps2".into()),
            ]
        );
        let (_, result) = read("fps = 24.0\n");
        assert_eq!(result.expect("a whole float").fps, Some(24));
        assert_eq!(problems("fps = 29.97\n")[0].0, "E0704");
        assert_eq!(problems("fps = 1e300\n")[0].0, "E0704");
        assert_eq!(problems("fps = 99999999999999999999999\n")[0].0, "E0704");
    }

    #[test]
    fn syntax_errors_are_labelled_inside_the_file() {
        for text in [
            "fps = \n",
            "trc = \"open\n",
            "[table\n",
            "a = 1\na = 2\n",
            "é = ",
            "x = \"é",
        ] {
            let (sources, result) = read(text);
            let problems = result.expect_err("not TOML");
            assert!(
                problems.iter().any(|d| d.code.id == "E0701"),
                "{text:?}: {problems:?}"
            );
            for d in &problems {
                for label in &d.labels {
                    assert!(label.span.end as usize <= text.len());
                    assert!(sources
                        .text(label.span.file)
                        .is_char_boundary(label.span.start as usize));
                    assert!(sources
                        .text(label.span.file)
                        .is_char_boundary(label.span.end as usize));
                }
            }
        }
    }
}
