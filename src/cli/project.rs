//! The project file (`skelc.toml`) for the commands: which one applies to
//! a checked file, and the command line's settings merged over it (a flag
//! always wins over the file).

use std::path::{Path, PathBuf};

use crate::config::{self, Project};
use crate::diagnostics::Diagnostic;
use crate::source::SourceMap;

/// Where the search for a checked file's project file starts: its folder,
/// or the current folder for a std file (`std/human`), which is no file on
/// disk.
fn start(file: &Path) -> &Path {
    if super::inputs::std_file(file).is_some() {
        Path::new(".")
    } else {
        file
    }
}

/// The project file of one checked file, loaded into `sources`: `Ok(None)`
/// without one, `Err` with its problems when it is broken.
pub fn for_file(file: &Path, sources: &mut SourceMap) -> Result<Option<Project>, Vec<Diagnostic>> {
    config::discover(start(file), sources)
}

/// Checked files that share a project file (or share having none).
pub struct Group<'f> {
    /// The project file, when there is one and it is clean.
    pub project: Option<Project>,
    /// Its problems, when it is broken (then `project` is `None`).
    pub problems: Vec<Diagnostic>,
    /// The files, in the order they were given.
    pub files: Vec<&'f PathBuf>,
}

/// Groups files by their project file, in the order the files were given,
/// loading each project file once.
pub fn group<'f>(files: &'f [PathBuf], sources: &mut SourceMap) -> Vec<Group<'f>> {
    let mut found: Vec<(Option<PathBuf>, Group<'f>)> = Vec::new();
    for file in files {
        let path = config::find(start(file));
        if let Some((_, group)) = found.iter_mut().find(|(p, _)| *p == path) {
            group.files.push(file);
            continue;
        }
        let (project, problems) = match &path {
            Some(path) => match config::load(path, sources) {
                Ok(project) => (Some(project), Vec::new()),
                Err(problems) => (None, problems),
            },
            None => (None, Vec::new()),
        };
        found.push((
            path,
            Group {
                project,
                problems,
                files: vec![file],
            },
        ));
    }
    found.into_iter().map(|(_, group)| group).collect()
}

/// `build`'s settings: each flag given, else the project file's key, else
/// the default.
pub struct BuildSettings {
    /// The captures of `--trc`, else the one of `trc`; no default (a
    /// build needs a capture).
    pub trc: Vec<PathBuf>,
    pub scene_unit: crate::syntax::ast::Unit,
    pub maya_up: crate::eval::MayaUp,
    /// `--capture-up`, else `capture-up`; None: the skeleton's `up`.
    pub capture_up: Option<crate::eval::CaptureUp>,
    pub fps: u32,
    pub keep_zeros: bool,
    /// The command line's lint levels with the file's `allow` and `deny`.
    pub levels: crate::diagnostics::LintLevels,
}

impl BuildSettings {
    pub fn merge(
        args: &super::build::BuildArgs,
        levels: crate::diagnostics::LintLevels,
        project: Option<&Project>,
    ) -> miette::Result<BuildSettings> {
        use super::build::{MayaUp, SceneUnit};
        let trc = match (&args.trc[..], project.and_then(|p| p.trc.clone())) {
            ([], Some(trc)) => vec![trc],
            ([], None) => {
                return Err(miette::miette!(
                    help = "pass `--trc CAPTURE`, or write `trc = \"CAPTURE\"` in a `skelc.toml` \
                            in the skeleton's folder or one above it",
                    "`skelc build` needs a capture, and none is given"
                ))
            }
            (given, _) => given.to_vec(),
        };
        let scene_unit = match args.scene_unit {
            Some(unit) => unit.unit(),
            None => project
                .and_then(|p| p.scene_unit)
                .unwrap_or(SceneUnit::Cm.unit()),
        };
        let maya_up = match args.maya_up {
            Some(MayaUp::Y) => crate::eval::MayaUp::Y,
            Some(MayaUp::Z) => crate::eval::MayaUp::Z,
            None => project
                .and_then(|p| p.maya_up)
                .unwrap_or(crate::eval::MayaUp::Y),
        };
        Ok(BuildSettings {
            trc,
            scene_unit,
            maya_up,
            capture_up: capture_up(args.capture_up, project),
            fps: args.fps.or(project.and_then(|p| p.fps)).unwrap_or(24),
            keep_zeros: keep_zeros(args.keep_zeros, args.no_keep_zeros, project),
            levels: match project {
                Some(project) => project.merge_levels(levels),
                None => levels,
            },
        })
    }
}

/// `--capture-up AXIS`, else `capture-up` of the project file.
pub fn capture_up(
    flag: Option<super::build::CaptureAxis>,
    project: Option<&Project>,
) -> Option<crate::eval::CaptureUp> {
    match flag {
        Some(axis) => Some(crate::eval::CaptureUp {
            axis: axis.axis(),
            key: None,
        }),
        None => project.and_then(|p| p.capture_up),
    }
}

/// `--keep-zeros` or `--no-keep-zeros` (the last one given wins), else
/// `keep-zeros` of the project file, else zeros are gaps.
pub fn keep_zeros(flag: bool, no_flag: bool, project: Option<&Project>) -> bool {
    if flag || no_flag {
        return flag;
    }
    project.and_then(|p| p.keep_zeros).unwrap_or(false)
}
