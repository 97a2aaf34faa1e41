//! The names visible to a file: its marker sets and skeletons and those of
//! every file it imports, directly or through other imports (see
//! [`imports`](super::imports) for why imports are transitive).

use std::collections::HashMap;

use super::MarkerSetInfo;
use crate::diagnostics::{codes, words, Diagnostic};
use crate::syntax::ast;

/// Marker sets and skeletons by name, plus their names in file order (for
/// deterministic suggestions).
pub struct Scope<'a> {
    pub sets: HashMap<&'a str, MarkerSetInfo<'a>>,
    pub skeletons: HashMap<&'a str, &'a ast::Skeleton>,
    pub set_names: Vec<&'a str>,
    pub skeleton_names: Vec<&'a str>,
    /// Whether a `use` of these files could not be loaded (E0201): a
    /// name missing from the scope may be defined there, so it is not
    /// reported again.
    pub import_failed: bool,
}

impl<'a> Scope<'a> {
    /// Collects the items of `files` (the root file first), reporting
    /// repeated names (E0222) and markers listed twice in a set (E0226).
    pub fn collect(files: &[&'a ast::File], diagnostics: &mut Vec<Diagnostic>) -> Scope<'a> {
        let mut scope = Scope {
            sets: HashMap::new(),
            skeletons: HashMap::new(),
            set_names: Vec::new(),
            skeleton_names: Vec::new(),
            import_failed: diagnostics
                .iter()
                .any(|d| d.code.id == codes::UNRESOLVED_IMPORT.id),
        };
        for file in files {
            for item in &file.items {
                match item {
                    ast::Item::Use(_) => {}
                    ast::Item::MarkerSet(set) => {
                        if let Some(first) = scope.sets.get(set.name.text.as_str()) {
                            diagnostics.push(duplicate("marker set", &set.name, first.name));
                            continue;
                        }
                        let info = marker_set(set, diagnostics);
                        scope.set_names.push(&set.name.text);
                        scope.sets.insert(&set.name.text, info);
                    }
                    ast::Item::Skeleton(skeleton) => {
                        if let Some(first) = scope.skeletons.get(skeleton.name.text.as_str()) {
                            diagnostics.push(duplicate("skeleton", &skeleton.name, &first.name));
                            continue;
                        }
                        scope.skeleton_names.push(&skeleton.name.text);
                        scope.skeletons.insert(&skeleton.name.text, skeleton);
                    }
                }
            }
        }
        scope
    }
}

/// The most duplicate-marker errors (E0226) reported for one marker set:
/// each shows two places of the file, so a set naming one marker a
/// thousand times would otherwise print a thousand errors.
const MAX_DUPLICATE_REPORTS: usize = 10;

fn marker_set<'a>(set: &'a ast::MarkerSet, diagnostics: &mut Vec<Diagnostic>) -> MarkerSetInfo<'a> {
    let mut markers: HashMap<&'a str, &'a ast::Name> = HashMap::new();
    let mut order = Vec::new();
    let mut duplicates = 0;
    for entry in &set.markers {
        if let Some(first) = markers.get(entry.name.text.as_str()) {
            duplicates += 1;
            if duplicates > MAX_DUPLICATE_REPORTS {
                continue;
            }
            diagnostics.push(
                Diagnostic::new(
                    &codes::DUPLICATE_MARKER,
                    format!(
                        "the marker `{}` is listed twice in the set `{}`",
                        entry.name.text, set.name.text
                    ),
                )
                .with_primary(entry.name.span, "listed again here")
                .with_secondary(first.span, "first listed here")
                .with_help("remove one of them"),
            );
            continue;
        }
        markers.insert(&entry.name.text, &entry.name);
        order.push(&entry.name);
    }
    if duplicates > MAX_DUPLICATE_REPORTS {
        if let Some(last) = diagnostics
            .iter_mut()
            .rev()
            .find(|d| d.code == &codes::DUPLICATE_MARKER)
        {
            last.notes.push(format!(
                "{} {} listed twice in `{}`; only the first {MAX_DUPLICATE_REPORTS} are shown",
                words::count(duplicates - MAX_DUPLICATE_REPORTS, "more marker"),
                words::is_are(duplicates - MAX_DUPLICATE_REPORTS),
                set.name.text
            ));
        }
    }
    MarkerSetInfo {
        name: &set.name,
        markers,
        order,
    }
}

fn duplicate(what: &str, again: &ast::Name, first: &ast::Name) -> Diagnostic {
    Diagnostic::new(
        &codes::DUPLICATE_ITEM,
        format!("the {what} `{}` is defined twice", again.text),
    )
    .with_primary(again.span, "defined again here")
    .with_secondary(first.span, "first defined here")
    .with_note("skeletons and marker sets of a file and its imports share one namespace per kind")
    .with_help(format!("rename one of the two {what}s"))
}
