//! `param` and `let`: their declarations (inherited, declared again by a
//! derived skeleton), the one scope they share with joints and markers,
//! the order in which `let`s are type-checked, the bound on what a rule
//! expands to through them, and their lints.

use std::collections::{HashMap, HashSet};

use super::ir::ParamType;
use super::rules::Ref;
use super::MarkerSetInfo;
use crate::diagnostics::{codes, Diagnostic};
use crate::syntax::ast;

/// A parameter before its default is checked.
#[derive(Clone)]
pub struct DraftParam<'a> {
    pub name: &'a ast::Name,
    pub ty: ParamType,
    pub default: Option<&'a ast::Expr>,
    /// Declared by the base skeleton and not again by this one.
    pub inherited: bool,
}

/// A `let` before its value is checked.
#[derive(Clone)]
pub struct DraftLet<'a> {
    pub name: &'a ast::Name,
    pub value: &'a ast::Expr,
    pub inherited: bool,
}

/// The parameters and `let`s of a skeleton: the base's first, each name
/// once.
#[derive(Clone, Default)]
pub struct Declared<'a> {
    pub params: Vec<DraftParam<'a>>,
    pub lets: Vec<DraftLet<'a>>,
}

impl<'a> Declared<'a> {
    /// The declarations of `skeleton` on top of its base's. A derived
    /// skeleton may declare an inherited parameter again with the same type
    /// (a new default) and give an inherited `let` a new value; a name
    /// declared twice in one skeleton is an error.
    pub fn collect(
        skeleton: &'a ast::Skeleton,
        base: Option<&Declared<'a>>,
        errors: &mut Vec<Diagnostic>,
    ) -> Declared<'a> {
        let mut declared = Declared::default();
        if let Some(base) = base {
            declared.params = base
                .params
                .iter()
                .map(|p| DraftParam {
                    inherited: true,
                    ..p.clone()
                })
                .collect();
            declared.lets = base
                .lets
                .iter()
                .map(|l| DraftLet {
                    inherited: true,
                    ..l.clone()
                })
                .collect();
        }
        for statement in &skeleton.body {
            match statement {
                ast::Statement::Param(param) => {
                    let ty = match param.ty {
                        ast::ParamType::Length => ParamType::Length,
                        ast::ParamType::Number => ParamType::Number,
                    };
                    let draft = DraftParam {
                        name: &param.name,
                        ty,
                        default: param.default.as_ref(),
                        inherited: false,
                    };
                    match declared.params.iter_mut().find(|p| p.name.text == param.name.text) {
                        Some(first) if !first.inherited => {
                            errors.push(declared_twice("parameter", &param.name, first.name))
                        }
                        Some(first) if first.ty != ty => errors.push(
                            Diagnostic::new(
                                &codes::PARAM_TYPE_CHANGED,
                                format!(
                                    "the parameter `{}` is a {} in the base skeleton, not a {}",
                                    param.name.text,
                                    first.ty.keyword(),
                                    ty.keyword()
                                ),
                            )
                            .with_primary(param.ty_span, format!("declared a {} here", ty.keyword()))
                            .with_secondary(first.name.span, format!("a {} here", first.ty.keyword()))
                            .with_help(format!(
                                "declare it again as `param {}: {}` to change its default, or use a new name",
                                param.name.text,
                                first.ty.keyword()
                            )),
                        ),
                        Some(first) => *first = draft,
                        None => declared.params.push(draft),
                    }
                }
                ast::Statement::Let(binding) => {
                    let draft = DraftLet {
                        name: &binding.name,
                        value: &binding.value,
                        inherited: false,
                    };
                    match declared
                        .lets
                        .iter_mut()
                        .find(|l| l.name.text == binding.name.text)
                    {
                        Some(first) if !first.inherited => {
                            errors.push(declared_twice("`let`", &binding.name, first.name))
                        }
                        Some(first) => *first = draft,
                        None => declared.lets.push(draft),
                    }
                }
                _ => {}
            }
        }
        declared
    }

    /// E0233 for every `let` or parameter named like a joint, a marker of
    /// the set, or each other; at least one of the two declared in this
    /// skeleton (a clash of the base's own is the base's error).
    /// Returns the names that clash.
    pub fn clashes(
        &self,
        joints: &[(&'a ast::Name, bool)],
        set: Option<&MarkerSetInfo<'_>>,
        errors: &mut Vec<Diagnostic>,
    ) -> HashSet<&'a str> {
        let mut clashing = HashSet::new();
        let joints: HashMap<&str, (&ast::Name, bool)> = joints
            .iter()
            .map(|&(name, inherited)| (name.text.as_str(), (name, inherited)))
            .collect();
        let params: HashMap<&str, &DraftParam<'_>> = self
            .params
            .iter()
            .map(|p| (p.name.text.as_str(), p))
            .collect();
        let declarations = self
            .lets
            .iter()
            .map(|l| ("`let`", l.name, l.inherited))
            .chain(
                self.params
                    .iter()
                    .map(|p| ("parameter", p.name, p.inherited)),
            );
        for (what, name, inherited) in declarations {
            let text = name.text.as_str();
            if let Some(&(joint, joint_inherited)) = joints.get(text) {
                clashing.insert(text);
                if !(inherited && joint_inherited) {
                    errors.push(clash(what, name, "joint", joint));
                }
            }
            if what == "`let`" {
                if let Some(param) = params.get(text) {
                    clashing.insert(text);
                    if !(inherited && param.inherited) {
                        errors.push(clash(what, name, "parameter", param.name));
                    }
                }
            }
            if let Some(marker) = set.and_then(|s| s.markers.get(text)) {
                clashing.insert(text);
                if !inherited {
                    errors.push(clash(what, name, "marker of the set", marker));
                }
            }
        }
        clashing
    }

    /// The order in which to type-check the `let`s: each after the `let`s
    /// its value names. `let`s in a cycle (reported with the rule cycles)
    /// come last, in the order written.
    pub fn let_check_order(&self, joints: &HashMap<&str, usize>) -> Vec<usize> {
        let index: HashMap<&str, usize> = self
            .lets
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.text.as_str(), i))
            .collect();
        let uses: Vec<Vec<(usize, crate::source::Span)>> = self
            .lets
            .iter()
            .map(|l| {
                let mut out = Vec::new();
                names_in(l.value, &mut |name| {
                    if !joints.contains_key(name.text.as_str()) {
                        if let Some(&i) = index.get(name.text.as_str()) {
                            out.push((i, name.span));
                        }
                    }
                });
                out
            })
            .collect();
        match super::order::evaluation_order(&uses) {
            Ok(order) => order,
            Err(_) => (0..self.lets.len()).collect(),
        }
    }
}

/// Calls `f` for every name an expression uses (not function or argument
/// names).
pub fn names_in<'e>(expr: &'e ast::Expr, f: &mut dyn FnMut(&'e ast::Name)) {
    if let ast::ExprKind::Name(name) = &expr.kind {
        f(name);
    }
    for child in expr.children() {
        names_in(child, f);
    }
}

/// How many nodes an expression has and how deeply they nest (a checked
/// expression: at most [`super::MAX_RULE_DEPTH`] deep).
fn size_and_depth(expr: &ast::Expr) -> (usize, usize) {
    let mut nodes = 1;
    let mut depth = 0;
    for child in expr.children() {
        let (n, d) = size_and_depth(child);
        nodes += n;
        depth = depth.max(d);
    }
    (nodes, depth + 1)
}

/// The most nodes a rule, `let` value or default may expand to through
/// the `let`s it uses (each use evaluates the `let`'s value).
pub const MAX_EXPANDED_NODES: usize = 100_000;

/// How deeply a rule may nest once its `let`s are expanded.
pub const MAX_EXPANDED_DEPTH: usize = 4 * super::MAX_RULE_DEPTH;

/// What each `let` expands to, in the check order: E0235 for the first
/// expression (a `let`, default or rule) beyond the limits. `uses[i]` are
/// the `let`s expression `i` uses, for `exprs` of the lets first (by
/// index), then the others.
pub fn expansion_limits(
    lets: &[DraftLet<'_>],
    order: &[usize],
    others: &[(&ast::Name, &ast::Expr)],
    uses_of: &dyn Fn(&ast::Expr) -> Vec<usize>,
    errors: &mut Vec<Diagnostic>,
) {
    let mut expanded: Vec<(usize, usize)> = vec![(1, 1); lets.len()];
    let measure = |expr: &ast::Expr, expanded: &[(usize, usize)]| {
        let (mut nodes, own_depth) = size_and_depth(expr);
        let mut depth = own_depth;
        for used in uses_of(expr) {
            let (n, d) = expanded.get(used).copied().unwrap_or((1, 1));
            nodes = nodes.saturating_add(n);
            depth = depth.max(own_depth.saturating_add(d));
        }
        (nodes, depth)
    };
    let mut too_large = |name: &ast::Name, (nodes, depth): (usize, usize)| {
        if nodes <= MAX_EXPANDED_NODES && depth <= MAX_EXPANDED_DEPTH {
            return false;
        }
        errors.push(
            Diagnostic::new(
                &codes::LET_TOO_LARGE,
                format!("`{}` expands to too large an expression through its `let`s", name.text),
            )
            .with_primary(name.span, format!(
                "more than {MAX_EXPANDED_NODES} nodes or {MAX_EXPANDED_DEPTH} levels once its `let`s are expanded"
            ))
            .with_note("each use of a `let` evaluates its value, so `let`s that use the one before several times multiply")
            .with_help("simplify the chain of `let`s, or give intermediate results to joints"),
        );
        true
    };
    for &i in order {
        let Some(l) = lets.get(i) else { continue };
        let size = measure(l.value, &expanded);
        if too_large(l.name, size) {
            return;
        }
        expanded[i] = size;
    }
    for (name, expr) in others {
        if too_large(name, measure(expr, &expanded)) {
            return;
        }
    }
}

/// W0004 and W0005: the `let`s and parameters this skeleton declares that
/// nothing uses.
/// A name that clashes (E0233) is not reported unused as well.
pub fn unused(
    declared: &Declared<'_>,
    used: &HashSet<Ref>,
    clashing: &HashSet<&str>,
    skeleton: &str,
) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let quiet = |name: &ast::Name| clashing.contains(name.text.as_str());
    for (i, l) in declared.lets.iter().enumerate() {
        if !l.inherited && !used.contains(&Ref::Let(i)) && !quiet(l.name) {
            out.push(
                Diagnostic::new(
                    &codes::UNUSED_LET,
                    format!(
                        "the `let` `{}` of `{skeleton}` is used by nothing",
                        l.name.text
                    ),
                )
                .with_primary(l.name.span, "never used")
                .with_help("use it in a rule, remove it, or `allow unused_let`"),
            );
        }
    }
    for (i, p) in declared.params.iter().enumerate() {
        if !p.inherited && !used.contains(&Ref::Param(i)) && !quiet(p.name) {
            out.push(
                Diagnostic::new(
                    &codes::UNUSED_PARAM,
                    format!(
                        "the parameter `{}` of `{skeleton}` is used by nothing",
                        p.name.text
                    ),
                )
                .with_primary(p.name.span, "never used")
                .with_help("use it in a rule, remove it, or `allow unused_param`"),
            );
        }
    }
    out
}

fn declared_twice(what: &str, again: &ast::Name, first: &ast::Name) -> Diagnostic {
    Diagnostic::new(
        &codes::NAME_CLASH,
        format!("the {what} `{}` is declared twice", again.text),
    )
    .with_primary(again.span, "declared again here")
    .with_secondary(first.span, "first declared here")
    .with_help("keep one of them, or rename one")
}

fn clash(what: &str, name: &ast::Name, other: &str, other_name: &ast::Name) -> Diagnostic {
    Diagnostic::new(
        &codes::NAME_CLASH,
        format!("`{}` is both a {what} and a {other}", name.text),
    )
    .with_primary(name.span, format!("the {what}"))
    .with_secondary(other_name.span, format!("the {other}"))
    .with_help("joints, `let`s, parameters and markers share one scope: rename one of them")
}
