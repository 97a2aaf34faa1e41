//! The output name of a batch build: `-o out/{stem}.mel` names one output
//! per capture. A template is parsed once, before anything is read, so that
//! a misspelt placeholder or two captures that would write the same file
//! stop the run before any work (E0610 to E0613).

use std::path::{Component, Path, PathBuf};

use miette::miette;

/// The placeholders a template may hold, in the order the help lists them.
pub const PLACEHOLDERS: [&str; 4] = ["stem", "skeleton", "ext", "subject"];

/// One piece of a template.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Piece {
    Text(String),
    /// `{stem}`: the capture's file name without its extension.
    Stem,
    /// `{skeleton}`: the name of the skeleton built.
    Skeleton,
    /// `{ext}`: the extension of what `--emit` writes (`mel`, `json`, ...).
    Ext,
    /// `{subject}`: the subject built (`--subject`), empty without one.
    Subject,
}

/// A parsed `-o` value.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Template {
    /// The value as the user wrote it, for messages.
    written: String,
    pieces: Vec<Piece>,
}

/// What a template is filled with for one capture.
#[derive(Debug, Clone, Copy)]
pub struct Values<'a> {
    pub capture: &'a Path,
    /// `None` before the skeleton is known: `{skeleton}` stays as written.
    pub skeleton: Option<&'a str>,
    pub ext: &'a str,
    /// The subject of `--subject` built from the capture, if any.
    pub subject: Option<&'a str>,
}

impl Template {
    /// Parses an `-o` value: text, `{stem}`, `{skeleton}` and `{ext}`;
    /// `{{` and `}}` are a literal brace. An unknown placeholder is E0612,
    /// a lone or unclosed brace E0613 (failures to run: the argument is
    /// wrong).
    pub fn parse(output: &Path) -> miette::Result<Template> {
        let written = output.to_string_lossy().into_owned();
        let mut pieces = Vec::new();
        let mut text = String::new();
        let mut chars = written.char_indices().peekable();
        while let Some((at, c)) = chars.next() {
            match c {
                '{' if chars.peek().is_some_and(|&(_, n)| n == '{') => {
                    chars.next();
                    text.push('{');
                }
                '}' if chars.peek().is_some_and(|&(_, n)| n == '}') => {
                    chars.next();
                    text.push('}');
                }
                '{' => {
                    let rest = &written[at + 1..];
                    let Some(close) = rest
                        .find(['}', '{'])
                        .filter(|&i| rest[i..].starts_with('}'))
                    else {
                        return Err(malformed(
                            &written,
                            format!(
                                "the `{{` at character {} is never closed",
                                char_number(&written, at)
                            ),
                            "close the placeholder (`{stem}`), or write a literal brace as `{{`",
                        ));
                    };
                    let name = &rest[..close];
                    let piece = match name {
                        "stem" => Piece::Stem,
                        "skeleton" => Piece::Skeleton,
                        "ext" => Piece::Ext,
                        "subject" => Piece::Subject,
                        "" => {
                            return Err(malformed(
                                &written,
                                "`{}` names no placeholder".to_string(),
                                "write a placeholder inside the braces (`{stem}`, `{skeleton}`, `{ext}` or `{subject}`)",
                            ))
                        }
                        other => return Err(unknown_placeholder(&written, other)),
                    };
                    if !text.is_empty() {
                        pieces.push(Piece::Text(std::mem::take(&mut text)));
                    }
                    pieces.push(piece);
                    // Skip the name and its `}`.
                    for _ in 0..name.chars().count() + 1 {
                        chars.next();
                    }
                }
                '}' => {
                    return Err(malformed(
                        &written,
                        format!(
                            "the `}}` at character {} closes no placeholder",
                            char_number(&written, at)
                        ),
                        "write a literal brace as `}}`, or open the placeholder (`{stem}`)",
                    ))
                }
                c => text.push(c),
            }
        }
        if !text.is_empty() {
            pieces.push(Piece::Text(text));
        }
        Ok(Template { written, pieces })
    }

    /// Whether the output differs from capture to capture: it holds
    /// `{stem}` (`{skeleton}` and `{ext}` are the same for the whole run).
    pub fn varies_by_capture(&self) -> bool {
        self.pieces.contains(&Piece::Stem)
    }

    /// Whether the output differs from subject to subject: it holds
    /// `{subject}`.
    pub fn varies_by_subject(&self) -> bool {
        self.pieces.contains(&Piece::Subject)
    }

    /// Whether the template holds `{skeleton}`.
    pub fn names_skeleton(&self) -> bool {
        self.pieces.contains(&Piece::Skeleton)
    }

    /// The value as written.
    pub fn written(&self) -> &str {
        &self.written
    }

    /// The output path for one capture.
    pub fn fill(&self, values: Values<'_>) -> PathBuf {
        let mut out = String::new();
        for piece in &self.pieces {
            match piece {
                Piece::Text(text) => out.push_str(text),
                Piece::Stem => out.push_str(&stem(values.capture)),
                Piece::Skeleton => match values.skeleton {
                    Some(name) => out.push_str(name),
                    None => out.push_str("{skeleton}"),
                },
                Piece::Ext => out.push_str(values.ext),
                Piece::Subject => out.push_str(values.subject.unwrap_or_default()),
            }
        }
        PathBuf::from(out)
    }
}

/// A capture's file name without its last extension (`walk` of
/// `takes/walk.trc`, `walk.2` of `walk.2.c3d`).
pub fn stem(capture: &Path) -> String {
    capture
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The 1-based character position of a byte offset, for messages.
fn char_number(text: &str, byte: usize) -> usize {
    text[..byte].chars().count() + 1
}

fn malformed(written: &str, what: String, help: &str) -> miette::Report {
    miette!(
        code = "E0613",
        help = help.to_string(),
        "the output template `-o {written}` is malformed: {what}"
    )
}

fn unknown_placeholder(written: &str, name: &str) -> miette::Report {
    let known: Vec<String> = PLACEHOLDERS.iter().map(|p| format!("{{{p}}}")).collect();
    let known: Vec<&str> = known.iter().map(String::as_str).collect();
    let wanted = format!("{{{name}}}");
    let close = crate::resolve::suggest::suggest(&wanted, known.iter().copied());
    let listed = crate::resolve::suggest::list(&known);
    let help = match crate::resolve::suggest::did_you_mean(&close) {
        Some(guess) => format!("{guess} (the placeholders are {listed})"),
        None => format!("the placeholders are {listed}"),
    };
    miette!(
        code = "E0612",
        help = help,
        "the output template `-o {written}` has an unknown placeholder `{wanted}`"
    )
}

/// The builds of a run: each capture, once per subject of `--subject`
/// (once, with no subject, without the flag), capture by capture.
pub fn takes<'a>(
    captures: &'a [PathBuf],
    subjects: &'a [String],
) -> Vec<(&'a Path, Option<&'a str>)> {
    captures
        .iter()
        .flat_map(|capture| {
            let subjects: Vec<Option<&str>> = match subjects {
                [] => vec![None],
                several => several.iter().map(|s| Some(s.as_str())).collect(),
            };
            subjects.into_iter().map(move |s| (capture.as_path(), s))
        })
        .collect()
}

/// Refuses, before anything is read, a run of several builds (captures,
/// or subjects of one capture, see [`takes`]) whose outputs cannot be told
/// apart: no `-o` (the outputs would all go to stdout), an `-o` without
/// `{stem}` for several captures or without `{subject}` for several
/// subjects (E0610), or two builds whose names give the same output
/// (E0611). Returns each build's output path, in the order of [`takes`]
/// (`{skeleton}` filled when `skeleton` is known, else left as written).
pub fn plan_outputs(
    template: Option<&Template>,
    captures: &[PathBuf],
    subjects: &[String],
    skeleton: Option<&str>,
    ext: &str,
) -> miette::Result<Vec<Option<PathBuf>>> {
    let takes = takes(captures, subjects);
    let Some(template) = template else {
        if takes.len() > 1 {
            let (what, placeholder) = if captures.len() > 1 {
                (format!("{} captures are built", captures.len()), "stem")
            } else {
                (format!("{} subjects are built", subjects.len()), "subject")
            };
            return Err(miette!(
                code = "E0610",
                help = format!(
                    "name the outputs with a template, e.g. `-o out/{{{placeholder}}}.{ext}` (one file per {})",
                    if placeholder == "stem" { "capture" } else { "subject" }
                ),
                "{what}, but there is no `-o`: their outputs cannot all go to stdout"
            ));
        }
        return Ok(vec![None; takes.len()]);
    };
    if captures.len() > 1 && !template.varies_by_capture() {
        return Err(miette!(
            code = "E0610",
            help = format!(
                "put `{{stem}}` (the capture's name) in the output, e.g. `-o {}`",
                suggested_template(template.written(), ext, "stem")
            ),
            "{} captures are built into the one output `{}`: each would replace the last",
            captures.len(),
            template.written()
        ));
    }
    if subjects.len() > 1 && !template.varies_by_subject() {
        return Err(miette!(
            code = "E0610",
            help = format!(
                "put `{{subject}}` (the subject's name) in the output, e.g. `-o {}`",
                suggested_template(template.written(), ext, "subject")
            ),
            "{} subjects are built into the one output `{}`: each would replace the last",
            subjects.len(),
            template.written()
        ));
    }
    let outputs: Vec<PathBuf> = takes
        .iter()
        .map(|&(capture, subject)| {
            template.fill(Values {
                capture,
                skeleton,
                ext,
                subject,
            })
        })
        .collect();
    for (later, output) in outputs.iter().enumerate() {
        let key = lexical(output);
        if let Some(first) = outputs[..later].iter().position(|o| lexical(o) == key) {
            let ((a, subject_a), (b, subject_b)) = (takes[first], takes[later]);
            let same_capture = lexical(a) == lexical(b);
            let (message, help) = if same_capture && subject_a == subject_b {
                let message = match (a == b, subject_a) {
                    (_, Some(subject)) if subjects.iter().filter(|s| *s == subject).count() > 1 => {
                        format!("the subject `{subject}` is given twice")
                    }
                    (true, _) => format!("the capture `{}` is given twice", a.display()),
                    (false, _) => format!(
                        "the capture `{}` is given twice (the second time as `{}`)",
                        a.display(),
                        b.display()
                    ),
                };
                (message, "give each capture and subject once".to_string())
            } else {
                (
                    format!(
                        "the captures `{}` and `{}` would both be written to `{}`",
                        a.display(),
                        b.display(),
                        output.display()
                    ),
                    "rename one of the captures, or build them in two runs with different `-o` folders"
                        .to_string(),
                )
            };
            return Err(miette!(code = "E0611", help = help, "{message}"));
        }
    }
    Ok(outputs.into_iter().map(Some).collect())
}

/// `-o out/rig.mel` with `{stem}` put before the extension
/// (`out/rig-{stem}.mel`), or `out/{stem}.EXT` for a folder-like value.
fn suggested_template(written: &str, ext: &str, placeholder: &str) -> String {
    let path = Path::new(written);
    let folder = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map(|p| format!("{}/", p.display()))
        .unwrap_or_default();
    match (path.file_stem(), path.extension()) {
        (Some(stem), Some(extension)) => format!(
            "{folder}{}-{{{placeholder}}}.{}",
            stem.to_string_lossy(),
            extension.to_string_lossy()
        ),
        (Some(stem), None) => format!("{folder}{}-{{{placeholder}}}.{ext}", stem.to_string_lossy()),
        _ => format!("{folder}{{{placeholder}}}.{ext}"),
    }
}

/// A path without `.` components and repeated separators, to compare two
/// outputs (or captures) as the file system would find them, without
/// touching it (the outputs need not exist yet).
fn lexical(path: &Path) -> PathBuf {
    path.components()
        .filter(|c| !matches!(c, Component::CurDir))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn filled(template: &str, capture: &str) -> String {
        Template::parse(Path::new(template))
            .expect("a valid template")
            .fill(Values {
                capture: Path::new(capture),
                skeleton: Some("hero"),
                ext: "mel",
                subject: Some("Anna"),
            })
            .display()
            .to_string()
    }

    #[test]
    fn placeholders_are_filled_and_double_braces_are_literal() {
        assert_eq!(filled("out/{stem}.mel", "takes/walk.trc"), "out/walk.mel");
        assert_eq!(
            filled("{skeleton}/{stem}.{ext}", "a/run.2.c3d"),
            "hero/run.2.mel"
        );
        assert_eq!(filled("out/{{x}}-{stem}", "w.trc"), "out/{x}-w");
        assert_eq!(filled("plain.mel", "w.trc"), "plain.mel");
        assert_eq!(
            filled("out/{stem}-{subject}.mel", "w.trc"),
            "out/w-Anna.mel"
        );
    }

    fn code_of(result: miette::Result<Template>) -> String {
        let report = result.expect_err("refused");
        report.code().map(|c| c.to_string()).unwrap_or_default()
    }

    #[test]
    fn unknown_and_malformed_placeholders_are_refused() {
        let unknown = Template::parse(Path::new("out/{stme}.mel")).expect_err("unknown");
        assert_eq!(
            unknown.to_string(),
            "the output template `-o out/{stme}.mel` has an unknown placeholder `{stme}`"
        );
        let help = unknown.help().map(|h| h.to_string()).unwrap_or_default();
        assert!(help.starts_with("did you mean `{stem}`?"), "{help}");
        assert_eq!(
            code_of(Template::parse(Path::new("out/{stem.mel"))),
            "E0613"
        );
        assert_eq!(
            code_of(Template::parse(Path::new("out/stem}.mel"))),
            "E0613"
        );
        assert_eq!(code_of(Template::parse(Path::new("out/{}.mel"))), "E0613");
        assert_eq!(
            code_of(Template::parse(Path::new("out/{a{stem}.mel"))),
            "E0613"
        );
    }

    #[test]
    fn several_captures_need_distinct_outputs() {
        let captures = [PathBuf::from("a/walk.trc"), PathBuf::from("b/walk.c3d")];
        let plain = Template::parse(Path::new("out.mel")).expect("valid");
        let err = plan_outputs(Some(&plain), &captures, &[], None, "mel").expect_err("one file");
        assert_eq!(err.code().map(|c| c.to_string()).as_deref(), Some("E0610"));
        let help = err.help().map(|h| h.to_string()).unwrap_or_default();
        assert!(help.contains("`-o out-{stem}.mel`"), "{help}");
        let err = plan_outputs(None, &captures, &[], None, "mel").expect_err("stdout");
        assert_eq!(err.code().map(|c| c.to_string()).as_deref(), Some("E0610"));
        let stem = Template::parse(Path::new("out/{stem}.mel")).expect("valid");
        let err = plan_outputs(Some(&stem), &captures, &[], None, "mel").expect_err("same name");
        assert_eq!(err.code().map(|c| c.to_string()).as_deref(), Some("E0611"));
        assert!(err.to_string().contains("`out/walk.mel`"), "{err}");
        let twice = [PathBuf::from("walk.trc"), PathBuf::from("./walk.trc")];
        let err = plan_outputs(Some(&stem), &twice, &[], None, "mel").expect_err("twice");
        assert_eq!(
            err.to_string(),
            "the capture `walk.trc` is given twice (the second time as `./walk.trc`)"
        );
        let distinct = [PathBuf::from("walk.trc"), PathBuf::from("run.trc")];
        let planned = plan_outputs(Some(&stem), &distinct, &[], None, "mel").expect("distinct");
        assert_eq!(
            planned,
            [
                Some(PathBuf::from("out/walk.mel")),
                Some(PathBuf::from("out/run.mel"))
            ]
        );
    }

    #[test]
    fn several_subjects_of_one_capture_need_distinct_outputs() {
        let capture = [PathBuf::from("takes/duet.c3d")];
        let subjects = ["Anna".to_string(), "Ben".to_string()];
        let stem = Template::parse(Path::new("out/{stem}.mel")).expect("valid");
        let err = plan_outputs(Some(&stem), &capture, &subjects, None, "mel").expect_err("one");
        assert_eq!(err.code().map(|c| c.to_string()).as_deref(), Some("E0610"));
        let help = err.help().map(|h| h.to_string()).unwrap_or_default();
        assert!(help.contains("`-o out/{stem}-{subject}.mel`"), "{help}");
        let err = plan_outputs(None, &capture, &subjects, None, "mel").expect_err("stdout");
        assert!(err.to_string().starts_with("2 subjects are built"), "{err}");
        let named = Template::parse(Path::new("out/{stem}-{subject}.mel")).expect("valid");
        let planned = plan_outputs(Some(&named), &capture, &subjects, None, "mel").expect("two");
        assert_eq!(
            planned,
            [
                Some(PathBuf::from("out/duet-Anna.mel")),
                Some(PathBuf::from("out/duet-Ben.mel"))
            ]
        );
        let twice = ["Anna".to_string(), "Anna".to_string()];
        let err = plan_outputs(Some(&named), &capture, &twice, None, "mel").expect_err("twice");
        assert_eq!(err.to_string(), "the subject `Anna` is given twice");
        // One subject of one capture is a single build, to stdout if need be.
        let one = plan_outputs(None, &capture, &subjects[..1], None, "mel").expect("one");
        assert_eq!(one, [None]);
    }
}
