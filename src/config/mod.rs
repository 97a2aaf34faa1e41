//! The project file `skelc.toml`: settings shared by `check`, `build` and
//! `lsp`, found by walking up from the checked file's folder (like
//! `rustfmt.toml` or `ruff.toml`).
//!
//! ```toml
//! trc = "takes/calibration.trc"   # the capture to check against
//! allow = ["unpaired_joint"]
//! deny = ["warnings"]
//! scene-unit = "cm"
//! maya-up = "y"
//! fps = 30
//! keep-zeros = false
//! ```
//!
//! This module is an edge like `cli` (and the language server): [`find`],
//! [`load`] and [`discover`] read the file system, to find the file and to
//! see that its capture exists. [`parse`] is the pure part, a function of
//! the text, and the TOML file is a source of the [`SourceMap`] like a
//! `.skel`, so its problems are diagnostics with labels in it. Command-line
//! flags win over the file; the file never overrides a flag.

mod parse;

use std::ops::Range;
use std::path::{Path, PathBuf};

use crate::diagnostics::{codes, Diagnostic, LintLevels};
use crate::eval::{CaptureUp, MayaUp};
use crate::source::{plain_io_error, FileId, SourceMap, Span};
use crate::syntax::ast::Unit;

pub use parse::{parse, KEYS};

/// The project file's name.
pub const FILE_NAME: &str = "skelc.toml";

/// The largest project file skelc reads: a project file is a few lines.
pub const MAX_BYTES: u64 = 1024 * 1024;

/// A project file, read and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Project {
    /// The `skelc.toml`, relative to the current folder when it lies below
    /// it (as diagnostics name it), absolute otherwise.
    pub path: PathBuf,
    /// The file's text in the [`SourceMap`] it was loaded into.
    pub file: FileId,
    /// `trc`: the capture to check against, resolved relative to the
    /// folder of the `skelc.toml`.
    pub trc: Option<PathBuf>,
    /// Where `trc`'s value is written, for diagnostics about the capture.
    pub trc_span: Option<Span>,
    /// `allow`: lint names, each checked to name a lint.
    pub allow: Vec<String>,
    /// `deny`: `["warnings"]` or empty.
    pub deny: Vec<String>,
    /// `scene-unit`: Maya's scene unit for `build`.
    pub scene_unit: Option<Unit>,
    /// `maya-up`: Maya's up axis for `build`.
    pub maya_up: Option<MayaUp>,
    /// `capture-up`: the capture's vertical axis for `build` and `check`,
    /// over the skeleton's `up`.
    pub capture_up: Option<CaptureUp>,
    /// `fps`: Maya's frames per second for `build --animate` (a whole
    /// number from 1 to 100000, as `--fps` takes).
    pub fps: Option<u32>,
    /// `keep-zeros`: read an exact (0, 0, 0) marker as a position.
    pub keep_zeros: Option<bool>,
}

impl Project {
    /// Whether `deny = ["warnings"]`.
    pub fn deny_warnings(&self) -> bool {
        self.deny.iter().any(|d| d == "warnings")
    }

    /// The lint levels the file asks for, to be merged with the command
    /// line's with [`Project::merge_levels`].
    pub fn lint_levels(&self) -> LintLevels {
        self.merge_levels(LintLevels::default())
    }

    /// The command line's lint levels with the file's added: a lint allowed
    /// in either is allowed, and `deny = ["warnings"]` in the file denies
    /// warnings as `--deny warnings` does (the note of a denied warning
    /// names the file when the command line did not deny them too).
    pub fn merge_levels(&self, mut levels: LintLevels) -> LintLevels {
        for lint in &self.allow {
            if !levels.is_allowed(lint) {
                levels.allowed.push(lint.clone());
            }
        }
        if self.deny_warnings() && !levels.deny_warnings {
            levels.deny_warnings = true;
            levels.denied_by = Some(format!(
                "`deny = [\"warnings\"]` in `{}`",
                self.path.display()
            ));
        }
        levels
    }
}

/// Finds and loads the project file that applies to `start` (a checked
/// file, or its folder): the nearest `skelc.toml` in that folder or one of
/// the folders above it. `Ok(None)` when there is none. The file's text is
/// added to `sources`, so that its diagnostics render like any other's.
///
/// `Err` holds every problem of the file (it does not parse, unknown keys,
/// values of the wrong type, a capture that does not exist); the caller
/// reports them and goes on without the file's settings.
pub fn discover(start: &Path, sources: &mut SourceMap) -> Result<Option<Project>, Vec<Diagnostic>> {
    match find(start) {
        Some(path) => load(&path, sources).map(Some),
        None => Ok(None),
    }
}

/// The nearest `skelc.toml` for `start` (a file or a folder; a path that
/// does not exist, like `std/human`, starts at the current folder).
///
/// The walk goes up folder by folder and stops at the first `skelc.toml`
/// (files are not merged), or after the top folder of a repository (one
/// holding `.git`), so that a stray `skelc.toml` above a clone never
/// changes how the clone's files are checked, or at the file system's
/// root. The path is returned relative to the current folder when the file
/// lies below it.
pub fn find(start: &Path) -> Option<PathBuf> {
    let folder = if start.is_dir() {
        start
    } else {
        start.parent().unwrap_or(Path::new(""))
    };
    let folder = if folder.as_os_str().is_empty() {
        Path::new(".")
    } else {
        folder
    };
    let current = std::env::current_dir()
        .ok()
        .and_then(|c| std::fs::canonicalize(c).ok());
    let absolute = std::fs::canonicalize(folder).ok().or(current.clone())?;
    for above in absolute.ancestors() {
        let candidate = above.join(FILE_NAME);
        if candidate.is_file() {
            return Some(shown(candidate, current.as_deref()));
        }
        if above.join(".git").exists() {
            break;
        }
    }
    None
}

/// A path as users see it: relative to the current folder below it.
fn shown(path: PathBuf, current: Option<&Path>) -> PathBuf {
    match current.and_then(|c| path.strip_prefix(c).ok()) {
        Some(relative) => relative.to_path_buf(),
        None => path,
    }
}

/// Reads, parses and checks the project file at `path`, adding its text to
/// `sources`. Besides [`parse`]'s checks, the capture `trc` names must be
/// a file that exists.
pub fn load(path: &Path, sources: &mut SourceMap) -> Result<Project, Vec<Diagnostic>> {
    let name = path.display().to_string();
    let unreadable = |reason: String,
                      text: String,
                      range: Range<usize>,
                      label: &str,
                      sources: &mut SourceMap| {
        let file = sources.add(name.clone(), text);
        vec![Diagnostic::new(
            &codes::UNREADABLE_CONFIG,
            format!("cannot read the project file `{name}`: {reason}"),
        )
        .with_primary(Span::new(file, range), label)
        .with_help("save `skelc.toml` as UTF-8 text, or remove it")]
    };
    let bytes = read(path)
        .map_err(|reason| unreadable(reason, String::new(), 0..0, "this file", sources))?;
    let text = match crate::source::decode_utf8(bytes) {
        Ok(text) => text,
        Err(crate::source::NotUtf8 { lossy, bad }) => {
            let reason = format!(
                "it is not valid UTF-8 (invalid byte at byte offset {})",
                bad.start
            );
            return Err(unreadable(reason, lossy, bad, "not UTF-8", sources));
        }
    };
    let file = sources.add(name, text);
    let (project, mut problems) = parse::parse_all(path, file, sources.text(file));
    // A file that is not TOML may have kept a broken string as `trc`: its
    // syntax error is the one cause to report.
    if !problems.iter().any(|d| d.code == &codes::CONFIG_SYNTAX) {
        problems.extend(missing_capture(&project, sources));
    }
    // In the file's order, as a reader goes through it.
    problems.sort_by_key(|d| d.primary().map(|l| l.span.start));
    if problems.is_empty() {
        Ok(project)
    } else {
        Err(problems)
    }
}

/// The file's bytes, or why they cannot be read, in plain words.
fn read(path: &Path) -> Result<Vec<u8>, String> {
    let metadata = std::fs::metadata(path).map_err(|e| plain_io_error(&e))?;
    if metadata.len() > MAX_BYTES {
        return Err(format!(
            "it is {} bytes, more than the {MAX_BYTES} bytes skelc reads from a project file",
            metadata.len()
        ));
    }
    std::fs::read(path).map_err(|e| plain_io_error(&e))
}

/// E0705 when the file's `trc` names no file.
fn missing_capture(project: &Project, sources: &SourceMap) -> Option<Diagnostic> {
    let (trc, span) = (project.trc.as_ref()?, project.trc_span?);
    let what = match std::fs::metadata(trc) {
        Ok(m) if m.is_dir() => "is a folder, not a capture",
        Ok(_) => return None,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => "does not exist",
        // Unreadable for another reason: the capture reader says why when
        // a command opens it.
        Err(_) => return None,
    };
    let written = sources.slice(span).trim_matches(['"', '\'']).to_string();
    let mut diagnostic = Diagnostic::new(
        &codes::CONFIG_CAPTURE_MISSING,
        format!("the capture `{written}` of the project file {what}"),
    )
    .with_primary(span, format!("`{}` {what}", trc.display()));
    if trc.display().to_string() != written {
        diagnostic = diagnostic.with_note(format!(
            "paths in `{FILE_NAME}` are relative to the folder that holds it"
        ));
    }
    Some(diagnostic.with_help(
        "correct the path, or remove `trc` from the project file and pass `--trc CAPTURE`",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(path: &Path, text: &str) {
        std::fs::create_dir_all(path.parent().expect("a folder")).expect("mkdir");
        std::fs::write(path, text).expect("write");
    }

    #[test]
    fn discovery_walks_up_from_the_file_to_the_nearest_project_file() {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let top = dir.path();
        std::fs::create_dir(top.join(".git")).expect("mkdir");
        write(&top.join("skelc.toml"), "fps = 30\n");
        write(&top.join("rigs/deep/legs.skel"), "");
        write(&top.join("inner/skelc.toml"), "fps = 60\n");
        write(&top.join("inner/legs.skel"), "");

        let mut sources = SourceMap::new();
        let found = discover(&top.join("rigs/deep/legs.skel"), &mut sources)
            .expect("a clean file")
            .expect("a project file");
        assert_eq!(found.fps, Some(30));
        assert_eq!(
            std::fs::canonicalize(&found.path).expect("exists"),
            std::fs::canonicalize(top.join("skelc.toml")).expect("exists")
        );
        // The nearest one wins, and files are not merged.
        let inner = discover(&top.join("inner/legs.skel"), &mut sources)
            .expect("a clean file")
            .expect("a project file");
        assert_eq!(inner.fps, Some(60));
        // A folder is a start too.
        let from_folder = discover(&top.join("rigs"), &mut sources)
            .expect("a clean file")
            .expect("a project file");
        assert_eq!(from_folder.fps, Some(30));
    }

    #[test]
    fn discovery_stops_at_the_top_of_a_repository() {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let top = dir.path();
        write(&top.join("skelc.toml"), "fps = 30\n");
        std::fs::create_dir_all(top.join("clone/.git")).expect("mkdir");
        write(&top.join("clone/rigs/legs.skel"), "");
        assert_eq!(find(&top.join("clone/rigs/legs.skel")), None);
        let mut sources = SourceMap::new();
        assert_eq!(
            discover(&top.join("clone/rigs/legs.skel"), &mut sources),
            Ok(None)
        );
    }

    #[test]
    fn the_capture_is_relative_to_the_project_file_and_must_exist() {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let top = dir.path();
        std::fs::create_dir(top.join(".git")).expect("mkdir");
        write(&top.join("skelc.toml"), "trc = \"takes/cal.trc\"\n");
        write(&top.join("rigs/legs.skel"), "");
        let mut sources = SourceMap::new();
        let problems = discover(&top.join("rigs/legs.skel"), &mut sources)
            .expect_err("the capture is missing");
        assert_eq!(problems.len(), 1);
        assert_eq!(problems[0].code.id, "E0705");
        let label = problems[0].primary().expect("a label");
        assert_eq!(sources.slice(label.span), "\"takes/cal.trc\"");

        write(&top.join("takes/cal.trc"), "");
        let project = discover(&top.join("rigs/legs.skel"), &mut sources)
            .expect("clean")
            .expect("found");
        let trc = project.trc.expect("a capture");
        assert_eq!(
            std::fs::canonicalize(trc).expect("exists"),
            std::fs::canonicalize(top.join("takes/cal.trc")).expect("exists")
        );
    }

    #[test]
    fn a_file_that_is_not_utf8_is_e0707_on_the_file() {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let path = dir.path().join("skelc.toml");
        std::fs::write(&path, b"fps = \xff\n").expect("write");
        let mut sources = SourceMap::new();
        let problems = load(&path, &mut sources).expect_err("not UTF-8");
        assert_eq!(problems[0].code.id, "E0707");
        assert!(problems[0].message.contains("not valid UTF-8"));
    }

    #[test]
    fn the_file_adds_to_the_command_lines_lint_levels() {
        let mut sources = SourceMap::new();
        let file = sources.add(
            "skelc.toml",
            "allow = [\"unused_marker\"]\ndeny = [\"warnings\"]\n",
        );
        let project =
            parse(Path::new("skelc.toml"), file, sources.text(file)).expect("a clean file");
        let command_line = LintLevels {
            allowed: vec!["unpaired_joint".into()],
            ..LintLevels::default()
        };
        let merged = project.merge_levels(command_line);
        assert!(merged.is_allowed("unused_marker") && merged.is_allowed("unpaired_joint"));
        assert!(merged.deny_warnings);
        assert!(merged
            .denied_by
            .as_deref()
            .is_some_and(|d| d.contains("skelc.toml")));
        // `--deny warnings` on the command line keeps its own note.
        let denied = project.merge_levels(LintLevels {
            deny_warnings: true,
            ..LintLevels::default()
        });
        assert_eq!(denied.denied_by, None);
    }
}
