//! Rename of a joint across the workspace files that reach it.

use super::*;

// `WorkspaceEdit::changes` is keyed by `Uri`, whose parsed form clippy
// takes for interior mutability; its hash and equality are of the text.
#[allow(clippy::mutable_key_type)]
pub(super) fn rename(
    server: &mut Server<'_>,
    uri: &Uri,
    position: Position,
    new_name: &str,
) -> Result<Option<WorkspaceEdit>, Failure> {
    if !crate::syntax::is_plain_name(new_name) {
        return Err((
            ErrorCode::InvalidParams,
            format!("`{new_name}` cannot be a joint name: a joint name is an identifier that is not a keyword"),
        ));
    }
    let Some(document) = server.fresh(uri) else {
        return Ok(None);
    };
    let Some(context) = Context::new(document) else {
        return Ok(None);
    };
    let world = context.world();
    let root = &context.analysis.ast;
    let offset = context.offset(position);
    // What is renamed: a joint, or a `let` or parameter, with the
    // skeleton that declares it.
    let (owner, old, declared_at, is_value) = match navigate::find(root, offset) {
        Some(Found::JointDef { skeleton, joint }) => (skeleton, &joint.name, joint.span, false),
        Some(Found::ValueDef { skeleton, decl }) => (skeleton, decl.name(), decl.name().span, true),
        Some(Found::Reference { skeleton, name }) => {
            match meaning(&world, root, skeleton, &name.text) {
                Meaning::Joint(owner, joint) => (owner, &joint.name, joint.span, false),
                Meaning::Value(owner, decl) => (owner, decl.name(), decl.name().span, true),
                Meaning::Marker(_) => {
                    return Err((
                        ErrorCode::InvalidParams,
                        format!(
                            "`{}` is a marker, not a joint: markers are named by the capture",
                            name.text
                        ),
                    ))
                }
            }
        }
        _ => return Ok(None),
    };
    let what = if is_value {
        "a `let` or parameter"
    } else {
        "a joint"
    };
    let old = old.text.clone();
    let owner_name = owner.name.text.clone();
    let defining_file = context.analysis.sources.name(declared_at.file).to_string();
    if defining_file.starts_with("std/") {
        return Err((
            ErrorCode::InvalidParams,
            format!("`{old}` is {what} of `{defining_file}`, which ships with skelc and cannot be renamed"),
        ));
    }
    let defining_key = canonical(&defining_file);
    drop(world);
    drop(context);
    // Every skeleton file of the workspace that is the defining file or
    // reaches it through `use`.
    let mut changes: HashMap<Uri, Vec<TextEdit>> = HashMap::new();
    for (file_uri, text, analysis) in workspace_files(server) {
        let root_key = canonical(analysis.sources.name(analysis.root));
        let reaches = root_key == defining_key || analysis.loaded.contains(&defining_key);
        if !reaches {
            continue;
        }
        let imported = analysis.imported_trees();
        let world = World {
            files: std::iter::once(&analysis.ast)
                .chain(imported.iter())
                .collect(),
        };
        let index = LineIndex::new(&text);
        let mut edits: Vec<Range> = Vec::new();
        let root = &analysis.ast;
        for skeleton in root.skeletons() {
            let chain = world.chain(root, skeleton);
            if !chain.iter().any(|(_, s)| s.name.text == owner_name) {
                continue;
            }
            if is_value {
                // The declaration, and a derived skeleton's declaration
                // of the same parameter or `let` again.
                for d in navigate::Declaration::of(skeleton) {
                    if d.name().text == old {
                        edits.push(index.range(&text, d.name().span.range()));
                    }
                }
            } else {
                for j in navigate::own_joints(skeleton) {
                    if j.name.text == old && skeleton.name.text == owner_name {
                        edits.push(index.range(&text, j.name.span.range()));
                    }
                }
            }
            for name in navigate::references(skeleton) {
                if name.text != old {
                    continue;
                }
                let joint = world.joint(root, skeleton, &old);
                let means_it = if is_value {
                    joint.is_none() && world.value(root, skeleton, &old).is_some()
                } else {
                    joint.is_some_and(|(_, s, _)| s.name.text == owner_name)
                };
                if means_it {
                    edits.push(index.range(&text, name.span.range()));
                }
            }
        }
        edits.dedup();
        if !edits.is_empty() {
            changes.entry(file_uri).or_default().extend(
                edits
                    .into_iter()
                    .map(|r| TextEdit::new(r, new_name.to_string())),
            );
        }
    }
    Ok(Some(WorkspaceEdit {
        changes: Some(changes),
        ..WorkspaceEdit::default()
    }))
}

/// A file's canonical path (its name when it is not on disk).
pub(super) fn canonical(name: &str) -> PathBuf {
    std::fs::canonicalize(name).unwrap_or_else(|_| PathBuf::from(name))
}

/// The `.skel` files of the workspace folders (at most this many).
const MAX_WORKSPACE_FILES: usize = 2_000;

/// Every skeleton file to consider for a rename, open or on disk, with
/// its text and its check (without the capture).
pub(super) fn workspace_files(server: &mut Server<'_>) -> Vec<(Uri, String, Analysis)> {
    let mut paths: Vec<PathBuf> = Vec::new();
    for root in server.roots.clone() {
        collect_skel_files(&root, 0, &mut paths);
    }
    let mut out = Vec::new();
    let open: Vec<String> = server.documents.by_uri.keys().cloned().collect();
    for key in open {
        let Some(uri) = server.documents.by_uri.get(&key).map(|d| d.uri.clone()) else {
            continue;
        };
        server.fresh(&uri);
        if let Some(document) = server.documents.by_uri.get(&key) {
            if let Some(path) = &document.path {
                paths.retain(|p| p != path);
            }
            let analysis = crate::lsp::analysis::analyze(
                &document.name(),
                &document.text,
                &server.documents,
                None,
            );
            out.push((document.uri.clone(), document.text.clone(), analysis));
        }
    }
    for path in paths {
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        let Some(uri) = crate::lsp::uri::from_path(&path) else {
            continue;
        };
        let analysis = crate::lsp::analysis::analyze(
            &path.display().to_string(),
            &text,
            &server.documents,
            None,
        );
        out.push((uri, text, analysis));
    }
    out
}

pub(super) fn collect_skel_files(dir: &Path, depth: usize, out: &mut Vec<PathBuf>) {
    if depth > 8 || out.len() >= MAX_WORKSPACE_FILES {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for path in entries {
        let hidden = path
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.starts_with('.') || n == "target" || n == "node_modules");
        if hidden {
            continue;
        }
        if path.is_dir() {
            collect_skel_files(&path, depth + 1, out);
        } else if path.extension().is_some_and(|e| e == "skel") && out.len() < MAX_WORKSPACE_FILES {
            out.push(path);
        }
    }
}
