//! What the project says about checking a document: the one place the
//! server's capture and lint levels come from.
//!
//! The project file `skelc.toml` that applies to the document
//! (`config::discover` from its folder, as `skelc check` finds it), and
//! over it the client's `initializationOptions` (`{"trc": PATH, "allow":
//! [...], "deny": ["warnings"], "keepZeros": bool}`, a relative path
//! against the workspace's root), the settings an editor's extension
//! passes, which win over the file as `skelc check`'s flags do.

use std::path::{Path, PathBuf};

use super::analysis::Settings;
use crate::diagnostics::{Diagnostic, LintLevels};
use crate::source::SourceMap;

/// The client's options, read at `initialize`.
#[derive(Debug, Clone, Default)]
pub struct ClientOptions {
    pub trc: Option<PathBuf>,
    pub allow: Vec<String>,
    pub deny_warnings: bool,
    pub keep_zeros: bool,
}

impl ClientOptions {
    /// Reads the options; unknown or mistyped fields are ignored (and
    /// logged by the caller), never fatal.
    pub fn from_json(value: Option<&serde_json::Value>, root: Option<&Path>) -> ClientOptions {
        let Some(value) = value else {
            return ClientOptions::default();
        };
        let trc = value.get("trc").and_then(|v| v.as_str()).map(|p| {
            let path = PathBuf::from(p);
            match root {
                Some(root) if path.is_relative() => root.join(path),
                _ => path,
            }
        });
        let strings = |key: &str| -> Vec<String> {
            value
                .get(key)
                .and_then(|v| v.as_array())
                .map(|a| {
                    a.iter()
                        .filter_map(|s| s.as_str().map(String::from))
                        .collect()
                })
                .unwrap_or_default()
        };
        ClientOptions {
            trc,
            allow: strings("allow"),
            deny_warnings: strings("deny").iter().any(|d| d == "warnings"),
            keep_zeros: value
                .get("keepZeros")
                .and_then(|v| v.as_bool())
                .unwrap_or(false),
        }
    }
}

/// The settings for checking the document at `path`, and the problems of
/// its project file (with labels in it, its text added to `sources`); a
/// broken project file gives only the client's settings, as `check` goes
/// on without it.
pub fn settings_for(
    path: Option<&Path>,
    client: &ClientOptions,
    sources: &mut SourceMap,
) -> (Settings, Vec<Diagnostic>) {
    let command_line = LintLevels {
        allowed: client.allow.clone(),
        deny_warnings: client.deny_warnings,
        ..LintLevels::default()
    };
    let folder = path.filter(|p| p.is_absolute()).and_then(Path::parent);
    let (project, problems) = match folder.map(|f| crate::config::discover(f, sources)) {
        Some(Ok(project)) => (project, Vec::new()),
        Some(Err(problems)) => (None, problems),
        None => (None, Vec::new()),
    };
    let settings = Settings {
        capture: client
            .trc
            .clone()
            .or_else(|| project.as_ref().and_then(|p| p.trc.clone())),
        levels: match &project {
            Some(project) => project.merge_levels(command_line),
            None => command_line,
        },
        keep_zeros: client.keep_zeros || project.as_ref().and_then(|p| p.keep_zeros) == Some(true),
        capture_up: project.as_ref().and_then(|p| p.capture_up),
    };
    (settings, problems)
}
