//! `use "PATH"`: loading the files a root file imports, transitively.
//!
//! `std/NAME` comes from the files embedded in the binary; every other path
//! goes through the [`Loader`]. Each file is loaded and parsed once however
//! many files import it; a file that imports itself through a chain is an
//! import cycle, drawn as that chain.

use std::collections::HashMap;

use super::{Loaded, Loader};
use crate::diagnostics::{codes, Diagnostic};
use crate::source::{SourceMap, Span};
use crate::std_skeletons;
use crate::syntax::ast;

/// One file being visited: which file, the next item to look at, and the
/// `use` being followed from it (for drawing cycles).
struct Frame {
    file: usize,
    uses: Vec<(String, Span)>,
    next: usize,
    via: Option<Span>,
}

/// Loads every file `root` imports, directly or not, parsing each and
/// adding its text to `sources`. Returns the imported files' trees in the
/// order they were first reached.
pub fn load_all(
    root: &ast::File,
    sources: &mut SourceMap,
    loader: &mut dyn Loader,
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<ast::File> {
    let root_name = sources.name(root.file).to_string();
    // File 0 is the root; imported files follow, `imported[i - 1]`.
    let mut imported: Vec<ast::File> = Vec::new();
    let mut names: Vec<String> = vec![root_name.clone()];
    let mut by_key: HashMap<String, usize> = HashMap::from([(root_name, 0)]);
    let mut on_stack: Vec<bool> = vec![true];
    let mut stack = vec![Frame {
        file: 0,
        uses: uses_of(root),
        next: 0,
        via: None,
    }];

    while let Some(frame) = stack.last_mut() {
        let Some((path, path_span)) = frame.uses.get(frame.next).cloned() else {
            on_stack[frame.file] = false;
            stack.pop();
            continue;
        };
        frame.next += 1;
        frame.via = Some(path_span);
        let from = names[frame.file].clone();

        let loaded = match load(&from, &path, loader) {
            Ok(loaded) => loaded,
            Err((reason, help)) => {
                let mut d = Diagnostic::new(
                    &codes::UNRESOLVED_IMPORT,
                    format!("cannot import `{path}`: {reason}"),
                )
                .with_primary(path_span, "imported here");
                if let Some(help) = help {
                    d = d.with_help(help);
                }
                diagnostics.push(d);
                continue;
            }
        };
        let known = by_key
            .get(&loaded.key)
            .or_else(|| by_key.get(&loaded.name))
            .copied();
        if let Some(target) = known {
            if on_stack[target] {
                diagnostics.push(cycle(&stack, target, &names));
            }
            continue;
        }

        let id = sources.add(loaded.name.clone(), loaded.text);
        let text = sources.text(id).to_string();
        let (tree, parse_diagnostics) = crate::syntax::parse(id, &text);
        diagnostics.extend(parse_diagnostics);
        let index = names.len();
        names.push(loaded.name.clone());
        by_key.insert(loaded.key, index);
        by_key.entry(loaded.name).or_insert(index);
        on_stack.push(true);
        let uses = uses_of(&tree);
        imported.push(tree);
        stack.push(Frame {
            file: index,
            uses,
            next: 0,
            via: None,
        });
    }
    imported
}

fn uses_of(file: &ast::File) -> Vec<(String, Span)> {
    file.items
        .iter()
        .filter_map(|item| match item {
            ast::Item::Use(u) => Some((u.path.clone(), u.path_span)),
            _ => None,
        })
        .collect()
}

/// Finds the text of `path` imported from the file named `from`. The error
/// is a reason and an optional help line.
fn load(
    from: &str,
    path: &str,
    loader: &mut dyn Loader,
) -> Result<Loaded, (String, Option<String>)> {
    if let Some(name) = path.strip_prefix("std/") {
        let name = name.strip_suffix(".skel").unwrap_or(name);
        return match std_skeletons::get(name) {
            Some(text) => Ok(Loaded {
                name: format!("std/{name}"),
                key: format!("std/{name}"),
                text: text.to_string(),
            }),
            None => {
                let shipped: Vec<String> = std_skeletons::FILES
                    .iter()
                    .map(|(n, _)| format!("std/{n}"))
                    .collect();
                let shipped_refs: Vec<&str> = shipped.iter().map(String::as_str).collect();
                let close = super::suggest::suggest(path, shipped_refs.iter().copied());
                let help = super::suggest::did_you_mean(&close).unwrap_or_else(|| {
                    format!("the std files are {}", super::suggest::list(&shipped_refs))
                });
                Err(("skelc ships no such std file".into(), Some(help)))
            }
        };
    }
    loader.load(from, path).map_err(|reason| {
        (
            reason,
            Some("paths other than `std/...` are relative to the importing file".into()),
        )
    })
}

/// The import cycle that following the `use` on top of `stack` into
/// `target` closes, as one diagnostic with a label on every `use`.
fn cycle(stack: &[Frame], target: usize, names: &[String]) -> Diagnostic {
    let start = stack.iter().position(|f| f.file == target).unwrap_or(0);
    let chain: Vec<&Frame> = stack.get(start..).unwrap_or(&[]).iter().collect();
    let mut drawing: Vec<&str> = chain.iter().map(|f| names[f.file].as_str()).collect();
    drawing.push(names[target].as_str());
    let mut d = Diagnostic::new(
        &codes::IMPORT_CYCLE,
        format!(
            "files import each other in a cycle: {}",
            drawing.join(" -> ")
        ),
    );
    // The `use` that closes the cycle is the primary label.
    let last = chain.len().saturating_sub(1);
    for (i, frame) in chain.iter().enumerate() {
        let Some(via) = frame.via else { continue };
        let next = drawing.get(i + 1).copied().unwrap_or("");
        let message = format!("`{}` imports `{next}`", names[frame.file]);
        d = if i == last {
            d.with_primary(via, message)
        } else {
            d.with_secondary(via, message)
        };
    }
    d.with_help("move what the files share into a file that neither of them imports")
}
