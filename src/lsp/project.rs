//! What the project says about checking a document: the one place the
//! server's capture and lint levels come from.
//!
//! Today that is the client's `initializationOptions` (`{"trc": PATH,
//! "allow": [...], "deny": ["warnings"], "keepZeros": bool}`, a relative
//! path against the workspace's root), the settings an editor's extension
//! passes. The project file `skelc.toml` takes this place when it lands
//! (`config::discover` from the document's folder), with these options
//! as the fallback.

use std::path::{Path, PathBuf};

use super::analysis::Settings;
use crate::diagnostics::LintLevels;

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
                .map(|a| a.iter().filter_map(|s| s.as_str().map(String::from)).collect())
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

/// The settings for checking the document at `path`.
pub fn settings_for(_path: Option<&Path>, client: &ClientOptions) -> Settings {
    Settings {
        capture: client.trc.clone(),
        levels: LintLevels {
            allowed: client.allow.clone(),
            deny_warnings: client.deny_warnings,
        },
        keep_zeros: client.keep_zeros,
    }
}
