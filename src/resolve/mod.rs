//! Resolution and checking: [`ast::File`](crate::syntax::ast::File) plus
//! its imports in, [`ir::Program`] plus diagnostics out.
//!
//! Names, inheritance (`extends`, `remove`, `remap`, `under`), types, the
//! rule dependency graph and its evaluation order, and the static lints.
//! Every problem of every skeleton is reported in one run.
//!
//! The steps, one module each: [`imports`] loads what `use` names;
//! `scope` collects marker sets and skeletons by name; `skeleton` applies
//! inheritance and builds each joint tree; `rules` checks every rule's
//! names, arity and types; `order` finds the evaluation order (or the
//! cycles); `lints` finds the warnings.

mod imports;
pub mod ir;
pub mod lints;
mod order;
pub mod print;
mod rules;
mod scope;
mod skeleton;
pub mod suggest;
mod values;

use std::collections::{HashMap, HashSet};

use crate::diagnostics::{codes, Diagnostic};
use crate::source::{SourceMap, Span};
use crate::syntax::ast;

pub use rules::{MAX_RULE_DEPTH, SIGNATURES};

/// A file that a `use` item loaded.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The name shown in diagnostics (a path, or `std/NAME`).
    pub name: String,
    /// Identifies the file for import-cycle detection (a canonical path).
    pub key: String,
    pub text: String,
}

/// How `use "PATH"` finds files other than `std/...`. The CLI implements it
/// over the file system; tests implement it over a map of strings. `std/`
/// paths never reach the loader: they come from
/// [`std_skeletons`](crate::std_skeletons).
pub trait Loader {
    /// Loads `path` as written in a `use` of the file named `from`.
    /// The error is a plain reason ("no such file"), which the resolver
    /// turns into a diagnostic at the `use`.
    fn load(&mut self, from: &str, path: &str) -> Result<Loaded, String>;
}

/// A loader that finds nothing: for inputs that must not import files.
pub struct NoFiles;

impl Loader for NoFiles {
    fn load(&mut self, _from: &str, _path: &str) -> Result<Loaded, String> {
        Err("imports of files are not available here".into())
    }
}

/// A marker set, ready for lookups.
pub struct MarkerSetInfo<'a> {
    pub name: &'a ast::Name,
    /// Each marker by name, with where the set lists it.
    pub markers: HashMap<&'a str, &'a ast::Name>,
    /// The markers in the order the set lists them.
    pub order: Vec<&'a ast::Name>,
}

/// Resolves and checks every skeleton of `root`, loading its imports
/// through `loader` and adding their texts to `sources`.
///
/// Skeletons of imported files are resolved when a skeleton of `root`
/// extends them (their errors are reported; their warnings are not, since
/// they belong to another file's check).
pub fn resolve(
    root: &ast::File,
    sources: &mut SourceMap,
    loader: &mut dyn Loader,
) -> (ir::Program, Vec<Diagnostic>) {
    let mut diagnostics = Vec::new();
    let imported = imports::load_all(root, sources, loader, &mut diagnostics);
    let files: Vec<&ast::File> = std::iter::once(root).chain(imported.iter()).collect();
    let scope = scope::Scope::collect(&files, &mut diagnostics);

    let root_skeletons: Vec<&ast::Skeleton> = root.skeletons().collect();

    let mut built: HashMap<&str, skeleton::Built<'_>> = HashMap::new();
    let in_root: HashSet<*const ast::Skeleton> = root_skeletons
        .iter()
        .map(|s| *s as *const ast::Skeleton)
        .collect();
    let mut skeletons = Vec::new();
    for &wanted in &root_skeletons {
        let is_first = scope
            .skeletons
            .get(wanted.name.text.as_str())
            .is_some_and(|s| std::ptr::eq(*s, wanted));
        if !is_first {
            // A second skeleton of the same name (E0222 already reported):
            // still check it, but it can be neither built nor extended.
            let base = wanted
                .extends
                .as_ref()
                .and_then(|b| built.get(b.text.as_str()));
            let _ = skeleton::resolve(wanted, base, &scope, true, &mut diagnostics);
            continue;
        }
        for name in build_order(wanted, &scope, &mut built, &mut diagnostics) {
            let Some(&ast_skeleton) = scope.skeletons.get(name) else {
                continue;
            };
            let resolved = match ast_skeleton.extends.as_ref() {
                Some(base) if scope.skeletons.contains_key(base.text.as_str()) => {
                    match built.get(base.text.as_str()) {
                        // A base in an `extends` cycle: nothing to start from.
                        Some(b) if b.broken => skeleton::Built::broken(),
                        Some(b) => {
                            let lint = in_root.contains(&(ast_skeleton as *const _));
                            skeleton::resolve(ast_skeleton, Some(b), &scope, lint, &mut diagnostics)
                        }
                        None => skeleton::Built::broken(),
                    }
                }
                Some(base) => {
                    // A base missing because a `use` failed is that
                    // failure's follow-up (E0201 is the report).
                    if !scope.import_failed {
                        diagnostics.push(unknown_base(base, &scope));
                    }
                    let lint = in_root.contains(&(ast_skeleton as *const _));
                    skeleton::resolve(ast_skeleton, None, &scope, lint, &mut diagnostics)
                }
                None => {
                    let lint = in_root.contains(&(ast_skeleton as *const _));
                    skeleton::resolve(ast_skeleton, None, &scope, lint, &mut diagnostics)
                }
            };
            built.insert(name, resolved);
        }
        // Derived skeletons start from a base's draft joints, never from
        // its IR, and each root skeleton is wanted once: the IR can move.
        if let Some(ir) = built
            .get_mut(wanted.name.text.as_str())
            .and_then(|b| b.ir.take())
        {
            skeletons.push(ir);
        }
    }
    let program = ir::Program {
        skeletons,
        file_docs: root.docs.clone(),
    };
    (program, without_repeats(diagnostics))
}

/// The skeletons to resolve before (and including) `wanted`, bases first,
/// skipping those already resolved. An `extends` cycle is reported here
/// (E0228), and its skeletons are marked as broken.
fn build_order<'a>(
    wanted: &'a ast::Skeleton,
    scope: &scope::Scope<'a>,
    built: &mut HashMap<&'a str, skeleton::Built<'a>>,
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<&'a str> {
    let mut chain: Vec<&'a ast::Skeleton> = Vec::new();
    let mut current = Some(wanted);
    while let Some(skeleton) = current {
        if built.contains_key(skeleton.name.text.as_str()) {
            break;
        }
        if let Some(start) = chain.iter().position(|s| std::ptr::eq(*s, skeleton)) {
            let cycle = chain.get(start..).unwrap_or(&[]);
            diagnostics.push(inheritance_cycle(cycle));
            // Resolve nothing of the cycle, and never look at it again;
            // what extends it is broken too.
            let cyclic: Vec<&str> = cycle.iter().map(|s| s.name.text.as_str()).collect();
            for name in &cyclic {
                built.insert(name, skeleton::Built::broken());
            }
            return chain
                .iter()
                .rev()
                .map(|s| s.name.text.as_str())
                .filter(|n| !cyclic.contains(n))
                .collect();
        }
        chain.push(skeleton);
        current = skeleton
            .extends
            .as_ref()
            .and_then(|b| scope.skeletons.get(b.text.as_str()).copied());
    }
    chain.iter().rev().map(|s| s.name.text.as_str()).collect()
}

fn inheritance_cycle(cycle: &[&ast::Skeleton]) -> Diagnostic {
    let mut names: Vec<&str> = cycle.iter().map(|s| s.name.text.as_str()).collect();
    if let Some(first) = names.first().copied() {
        names.push(first);
    }
    let mut d = Diagnostic::new(
        &codes::INHERITANCE_CYCLE,
        format!(
            "skeletons extend each other in a cycle: {}",
            names.join(" -> ")
        ),
    );
    for (i, skeleton) in cycle.iter().enumerate() {
        let Some(base) = &skeleton.extends else {
            continue;
        };
        let message = format!("`{}` extends `{}`", skeleton.name.text, base.text);
        d = if i == 0 {
            d.with_primary(base.span, message)
        } else {
            d.with_secondary(base.span, message)
        };
    }
    d.with_help("let one of these skeletons extend nothing, or another skeleton")
}

fn unknown_base(base: &ast::Name, scope: &scope::Scope<'_>) -> Diagnostic {
    let mut d = Diagnostic::new(
        &codes::UNKNOWN_BASE,
        format!("there is no skeleton named `{}` to extend", base.text),
    )
    .with_primary(base.span, "unknown skeleton");
    if scope.sets.contains_key(base.text.as_str()) {
        d = d.with_note(format!(
            "`{}` is a marker set; a skeleton takes its set with `: {}`",
            base.text, base.text
        ));
    }
    let close = suggest::suggest(&base.text, scope.skeleton_names.iter().copied());
    let help = suggest::did_you_mean(&close).unwrap_or_else(|| {
        "define the base skeleton, or import the file that defines it (`use \"std/human\"`)".into()
    });
    d.with_help(help)
}

/// Drops exact repeats. A derived skeleton re-checks its inherited rules
/// (names may mean something else under its marker set), which finds the
/// base's own mistakes a second time.
fn without_repeats(diagnostics: Vec<Diagnostic>) -> Vec<Diagnostic> {
    type Key = (&'static str, String, Vec<(Span, bool)>);
    let mut seen: HashSet<Key> = HashSet::new();
    diagnostics
        .into_iter()
        .filter(|d| {
            let spans = d.labels.iter().map(|l| (l.span, l.primary)).collect();
            seen.insert((d.code.id, d.message.clone(), spans))
        })
        .collect()
}
