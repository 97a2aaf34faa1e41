//! One document through the library's stages, as `skelc check` runs them:
//! parse (`.skel` or `.xml`), resolve with its imports, the capture checks
//! when the project names a capture, and the lint levels.
//!
//! Imports come from the editor's open documents first (unsaved text is
//! what the user sees), then from the file system.

use std::path::{Component, Path, PathBuf};

use crate::capture::{CaptureSummary, TrcHeader};
use crate::cli::inputs::FsLoader;
use crate::diagnostics::{Diagnostic, LintLevels};
use crate::resolve::{ir, Loaded, Loader};
use crate::source::{FileId, SourceMap};
use crate::syntax::ast;

/// What the project says about checking a file (the capture, the lint
/// levels), from [`super::project`].
#[derive(Debug, Clone, Default)]
pub struct Settings {
    /// The capture to check against (`skelc check --trc`).
    pub capture: Option<PathBuf>,
    pub levels: LintLevels,
    pub keep_zeros: bool,
    /// `capture-up` of the project file.
    pub capture_up: Option<crate::eval::CaptureUp>,
    /// The project file, for its subject parameters (`params`,
    /// `[params]`), which the capture checks evaluate with.
    pub project: Option<crate::config::Project>,
}

/// A document after the front end (and the capture checks).
pub struct Analysis {
    pub sources: SourceMap,
    pub root: FileId,
    pub ast: ast::File,
    pub program: ir::Program,
    /// Every problem, lint levels applied: what `skelc check` prints.
    pub diagnostics: Vec<Diagnostic>,
    /// The files read through `use` (canonical paths, when on disk).
    pub loaded: Vec<PathBuf>,
    /// The files `0..skeleton_files` of `sources` are skeleton files (the
    /// root and its imports); later ones are the capture's.
    pub skeleton_files: usize,
    /// Why the capture could not be read, when it could not.
    pub capture_failure: Option<String>,
    /// Each skeleton's parameter values from the project file (`[params]`,
    /// `params = "FILE"`), in the order of `program.skeletons`.
    pub params: Vec<crate::eval::params::ParamValues>,
}

impl Analysis {
    /// The syntax trees of the imported skeleton files, parsed again from
    /// the texts the resolver read (for navigation across files).
    pub fn imported_trees(&self) -> Vec<ast::File> {
        (0..self.skeleton_files as u32)
            .map(FileId)
            .filter(|&id| id != self.root)
            .filter(|&id| !super::is_xml_name(self.sources.name(id)))
            .map(|id| crate::syntax::parse(id, self.sources.text(id)).0)
            .collect()
    }
}

/// The texts of the editor's open documents, by path.
pub trait OpenFiles {
    fn text_of(&self, path: &Path) -> Option<String>;
}

/// Checks `text`, the document named `name` (its path), with the
/// project's settings over `client`'s (`None`: no project file and no
/// capture, for a rename's look at the workspace).
pub fn analyze(
    name: &str,
    text: &str,
    open: &dyn OpenFiles,
    client: Option<&super::project::ClientOptions>,
) -> Analysis {
    let mut sources = SourceMap::new();
    let root = sources.add(name, text);
    let (settings, project_problems) = match client {
        Some(client) => super::project::settings_for(Some(Path::new(name)), client, &mut sources),
        None => (Settings::default(), Vec::new()),
    };
    let (ast, mut diagnostics) = if super::is_xml_name(name) {
        crate::xml::parse(root, text, None)
    } else {
        crate::syntax::parse(root, text)
    };
    let mut loader = WorkspaceLoader {
        open,
        fs: FsLoader::default(),
        loaded: Vec::new(),
    };
    let (program, found) = crate::resolve::resolve(&ast, &mut sources, &mut loader);
    diagnostics.extend(found);
    let skeleton_files = sources.len();
    let mut capture_failure = None;
    // The project file's parameter values, as `skelc check` takes them
    // (with or without a capture); a parameter file that cannot be read
    // leaves the defaults.
    let params = crate::cli::params::for_programs(
        &crate::cli::params::ParamArgs::default(),
        settings.project.as_ref(),
        std::slice::from_ref(&program),
        false,
        &mut sources,
    );
    let (params, problems) = params.unwrap_or_default();
    diagnostics.extend(problems);
    if let Some(capture) = &settings.capture {
        let reading = crate::cli::check::Reading {
            keep_zeros: settings.keep_zeros,
            unit: None,
            capture_up: settings.capture_up,
            subject: None,
        };
        match crate::cli::check::check_capture(
            capture,
            &reading,
            std::slice::from_ref(&program),
            &params,
            &mut sources,
        ) {
            Ok((found, _frames)) => diagnostics.extend(found),
            Err(report) => capture_failure = Some(report.to_string()),
        }
    }
    // As `skelc check`: the project file's problems first, then the
    // file's, lint levels applied.
    let mut all = project_problems;
    all.extend(settings.levels.apply(diagnostics));
    Analysis {
        diagnostics: all,
        sources,
        root,
        ast,
        program,
        loaded: loader.loaded,
        skeleton_files,
        capture_failure,
        params: params.into_iter().next().unwrap_or_default(),
    }
}

/// A capture's header and what a pass over its frames found, for hover
/// and completion.
pub struct CaptureFacts {
    pub path: PathBuf,
    pub sources: SourceMap,
    pub header: TrcHeader,
    pub summary: CaptureSummary,
}

/// Reads a capture's header and summary; `None` when it cannot be read
/// (its problems are the diagnostics' business).
pub fn read_capture(path: &Path, keep_zeros: bool) -> Option<CaptureFacts> {
    let mut sources = SourceMap::new();
    let file = crate::cli::inputs::open_capture(path).ok()?;
    let name = path.display().to_string();
    let (reader, _) =
        crate::cli::inputs::read_capture_header(&name, file, &mut sources, None, None).ok()?;
    let header = reader.header().clone();
    let (summary, _) = reader.keep_zeros(keep_zeros).summarize(&mut sources);
    Some(CaptureFacts {
        path: path.to_path_buf(),
        sources,
        header,
        summary,
    })
}

/// `use` over the open documents, then the file system.
struct WorkspaceLoader<'a> {
    open: &'a dyn OpenFiles,
    fs: FsLoader,
    loaded: Vec<PathBuf>,
}

impl Loader for WorkspaceLoader<'_> {
    fn load(&mut self, from: &str, path: &str) -> Result<Loaded, String> {
        let base = Path::new(from).parent().unwrap_or(Path::new(""));
        let mut full = normalize(&base.join(path));
        if full.extension().is_none() {
            full.set_extension("skel");
        }
        if let Some(text) = self.open.text_of(&full) {
            let key = std::fs::canonicalize(&full).unwrap_or_else(|_| full.clone());
            self.loaded.push(key.clone());
            return Ok(Loaded {
                name: full.display().to_string(),
                key: key.display().to_string(),
                text,
            });
        }
        let loaded = self.fs.load(from, path)?;
        self.loaded.push(PathBuf::from(&loaded.key));
        Ok(loaded)
    }
}

/// `a/./b/../c` as `a/c`, without asking the file system.
pub fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for component in path.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    out.push("..");
                }
            }
            other => out.push(other),
        }
    }
    out
}
