//! One skeleton: settings, inheritance (`extends`, `remove`, `remap`,
//! `under`), the joint tree, its rules, their evaluation order, and the
//! lints; and the IR when all of that is free of errors.

use std::collections::HashMap;

use super::ir;
use super::rules::{Checker, Names, Ref, Type};
use super::scope::Scope;
use super::values::{self, Declared};
use super::{lints, order, suggest};
use crate::diagnostics::{codes, Diagnostic, Severity};
use crate::source::Span;
use crate::syntax::ast::{self, Axis, UpAxis};

/// Names every Maya scene already has.
const RESERVED_MAYA_NAMES: [&str; 8] = [
    "persp",
    "top",
    "front",
    "side",
    "perspShape",
    "topShape",
    "frontShape",
    "sideShape",
];

/// A joint before its rule is checked: where it was written, and where it
/// sits in the tree.
#[derive(Clone)]
struct DraftJoint<'a> {
    name: &'a ast::Name,
    rule: &'a ast::Expr,
    docs: &'a [String],
    /// Its `orient`: from its block, or a skeleton-level `orient NAME`
    /// (which replaces an inherited one).
    orient: Option<&'a ast::Orient>,
    parent: Option<usize>,
    children: Vec<usize>,
    removed: bool,
    /// Comes from the base skeleton (`extends`), not from this one.
    inherited: bool,
    /// Not counted as a root even at the top: its `under` failed, or it
    /// repeats a joint's name (one diagnostic per root cause).
    detached: bool,
}

/// A resolved skeleton, kept so that skeletons extending it can start from
/// its joints.
pub struct Built<'a> {
    /// Live joints in depth-first pre-order.
    joints: Vec<DraftJoint<'a>>,
    up: UpAxis,
    /// Where `up` was set, if it was.
    up_span: Option<Span>,
    set: Option<&'a str>,
    allows: Vec<String>,
    /// Its parameters and `let`s (inherited ones first).
    declared: Declared<'a>,
    /// It, or a skeleton it extends, has errors.
    pub failed: bool,
    /// It could not be resolved at all (an `extends` cycle).
    pub broken: bool,
    pub ir: Option<ir::Skeleton>,
}

impl Built<'_> {
    /// A skeleton that could not be resolved at all (its `extends` chain
    /// is a cycle).
    pub fn broken() -> Self {
        Built {
            joints: Vec::new(),
            up: UpAxis::Axis(Axis::Y),
            up_span: None,
            set: None,
            allows: Vec::new(),
            declared: Declared::default(),
            failed: true,
            broken: true,
            ir: None,
        }
    }
}

/// Resolves `skeleton`. `base` is the resolved skeleton it extends (None
/// when it extends nothing or its base is unknown). `lint` says whether to
/// report warnings (only for the file being checked, not for imports).
pub fn resolve<'a>(
    skeleton: &'a ast::Skeleton,
    base: Option<&Built<'a>>,
    scope: &Scope<'a>,
    lint: bool,
    out: &mut Vec<Diagnostic>,
) -> Built<'a> {
    let mut errors: Vec<Diagnostic> = Vec::new();
    let mut warnings: Vec<Diagnostic> = Vec::new();
    let name = skeleton.name.text.as_str();
    let extends = skeleton.extends.is_some();
    // Set when a name the skeleton needs is missing because a `use`
    // failed: not reported again, but the skeleton cannot be built.
    let mut import_poisoned = false;

    // Settings.
    let mut up: Option<(UpAxis, Span)> = None;
    let mut allows: Vec<String> = base.map(|b| b.allows.clone()).unwrap_or_default();
    for statement in &skeleton.body {
        match statement {
            ast::Statement::Up { axis, span, .. } => match up {
                Some((_, first)) => errors.push(
                    Diagnostic::new(
                        &codes::DUPLICATE_SETTING,
                        format!("the skeleton `{name}` sets `up` twice"),
                    )
                    .with_primary(*span, "set again here")
                    .with_secondary(first, "first set here")
                    .with_help("remove one of them"),
                ),
                None => up = Some((*axis, *span)),
            },
            ast::Statement::Allow { lint, .. } => match codes::lint_named(&lint.text) {
                Some(_) => allows.push(lint.text.clone()),
                None => errors.push(unknown_lint(lint)),
            },
            _ => {}
        }
    }
    let (up, up_span) = match up {
        Some((axis, span)) => (axis, Some(span)),
        None => base.map_or((UpAxis::Axis(Axis::Y), None), |b| (b.up, b.up_span)),
    };
    let set_name: Option<&'a str> = match &skeleton.markerset {
        Some(set) => {
            if scope.sets.contains_key(set.text.as_str()) {
                Some(set.text.as_str())
            } else if scope.import_failed {
                // The set is most likely in the file that could not be
                // imported (E0201 says so): one diagnostic per root cause.
                import_poisoned = true;
                None
            } else {
                errors.push(unknown_set(set, scope));
                None
            }
        }
        None => base.and_then(|b| b.set),
    };
    let set = set_name.and_then(|s| scope.sets.get(s));
    let declared = Declared::collect(skeleton, base.map(|b| &b.declared), &mut errors);

    // The tree: inherited joints, then the edits, then the new joints.
    let mut tree = Tree {
        joints: base
            .map(|b| {
                b.joints
                    .iter()
                    .map(|j| DraftJoint {
                        inherited: true,
                        ..j.clone()
                    })
                    .collect()
            })
            .unwrap_or_default(),
        names: HashMap::new(),
        removed: HashMap::new(),
        errors: Vec::new(),
    };
    for (i, joint) in tree.joints.iter().enumerate() {
        tree.names.entry(joint.name.text.as_str()).or_insert(i);
    }
    let edits_apply = base.is_some();
    for statement in &skeleton.body {
        if let ast::Statement::Remove {
            name: target, span, ..
        } = statement
        {
            if !extends {
                tree.errors
                    .push(edit_without_base("remove", *span, skeleton));
            } else if edits_apply {
                tree.remove(target);
            }
        }
    }
    // Each joint is remapped at most once: with two rules for one joint,
    // neither "first wins" nor "last wins" is what every reader expects.
    let mut remapped: HashMap<&'a str, &'a ast::Name> = HashMap::new();
    for statement in &skeleton.body {
        if let ast::Statement::Remap {
            name: target,
            rule,
            span,
            ..
        } = statement
        {
            if let Some(first) = remapped.get(target.text.as_str()) {
                tree.errors.push(duplicate_remap(target, first));
                continue;
            }
            remapped.insert(&target.text, target);
            if !extends {
                tree.errors
                    .push(edit_without_base("remap", *span, skeleton));
            } else if edits_apply {
                if let Some(joint) = tree.find(target, "remap") {
                    if let Some(j) = tree.joints.get_mut(joint) {
                        j.rule = rule;
                    }
                }
            }
        }
    }
    // `orient NAME ...` gives an inherited joint a new orientation; one
    // per joint, like `remap`.
    let mut oriented: HashMap<&'a str, &'a ast::Orient> = HashMap::new();
    for statement in &skeleton.body {
        let ast::Statement::Orient(orient) = statement else {
            continue;
        };
        let Some(target) = &orient.joint else {
            continue;
        };
        if let Some(first) = oriented.get(target.text.as_str()) {
            tree.errors
                .push(duplicate_orient(&target.text, orient.span, first.span));
            continue;
        }
        oriented.insert(&target.text, orient);
        if !extends {
            tree.errors
                .push(edit_without_base("orient", orient.span, skeleton));
        } else if edits_apply {
            if let Some(joint) = tree.find(target, "orient") {
                if let Some(j) = tree.joints.get_mut(joint) {
                    j.orient = Some(orient);
                }
            }
        }
    }
    for statement in &skeleton.body {
        let ast::Statement::Joint(joint) = statement else {
            continue;
        };
        let parent = match &joint.under {
            None => Ok(None),
            Some(under) if !extends => {
                tree.errors
                    .push(edit_without_base("under", under.span, skeleton));
                Err(())
            }
            Some(_) if !edits_apply => Err(()),
            Some(under) => tree.find(under, "under").map(Some).ok_or(()),
        };
        let (parent, detached) = match parent {
            Ok(parent) => (parent, false),
            Err(()) => (None, true),
        };
        tree.add_subtree(joint, parent, detached);
    }
    errors.append(&mut tree.errors);
    let Tree {
        joints, removed, ..
    } = tree;
    let joints = in_pre_order(joints);
    let mut names: HashMap<&'a str, usize> = HashMap::with_capacity(joints.len());
    for (i, joint) in joints.iter().enumerate() {
        names.entry(joint.name.text.as_str()).or_insert(i);
    }

    // A skeleton whose base is unknown (E0204) has lost its inherited
    // joints; "no root" would be a second report of that one mistake.
    if !(extends && base.is_none()) {
        check_roots(skeleton, &joints, &mut errors);
    }
    if let Some(set) = set {
        for joint in joints.iter().filter(|j| !j.rule.kind.is_error()) {
            if let Some(marker) = set.markers.get(joint.name.text.as_str()) {
                errors.push(
                    Diagnostic::new(
                        &codes::AMBIGUOUS_NAME,
                        format!(
                            "`{}` is both a joint and a marker of the set `{}`",
                            joint.name.text, set.name.text
                        ),
                    )
                    .with_primary(joint.name.span, "this joint")
                    .with_secondary(marker.span, "has the name of this marker")
                    .with_help(format!(
                        "rename the joint, e.g. `{}_joint`, so that rules can tell them apart",
                        joint.name.text
                    )),
                );
            }
        }
    }

    // Joints, `let`s, parameters and markers share one scope.
    let joint_names: Vec<(&ast::Name, bool)> =
        joints.iter().map(|j| (j.name, j.inherited)).collect();
    let clashing = declared.clashes(&joint_names, set, &mut errors);
    let let_names: HashMap<&str, usize> = declared
        .lets
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.text.as_str(), i))
        .collect();
    let param_names: HashMap<&str, (usize, ir::ParamType)> = declared
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.text.as_str(), (i, p.ty)))
        .collect();
    let let_order = declared.let_check_order(&names);
    {
        let uses_of = |expr: &ast::Expr| {
            let mut out = Vec::new();
            values::names_in(expr, &mut |n| {
                if !names.contains_key(n.text.as_str()) {
                    out.extend(let_names.get(n.text.as_str()).copied());
                }
            });
            out
        };
        let others: Vec<(&ast::Name, &ast::Expr)> = joints
            .iter()
            .map(|j| (j.name, j.rule))
            .chain(
                declared
                    .params
                    .iter()
                    .filter_map(|p| p.default.map(|d| (p.name, d))),
            )
            .collect();
        values::expansion_limits(&declared.lets, &let_order, &others, &uses_of, &mut errors);
    }

    // Rules, values, defaults and their order.
    let mut checker = Checker::new(
        Names {
            joints: &names,
            removed: &removed,
            set,
            lets: &let_names,
            params: &param_names,
        },
        &mut errors,
        &mut warnings,
    );
    // The dependency graph: joints, then `let`s, then parameters.
    let (joint_count, let_count) = (joints.len(), declared.lets.len());
    let node = |r: Ref| match r {
        Ref::Joint(j) => j,
        Ref::Let(l) => joint_count + l,
        Ref::Param(p) => joint_count + let_count + p,
    };
    let mut uses: Vec<Vec<(usize, Span)>> =
        vec![Vec::new(); joint_count + let_count + declared.params.len()];
    let mut used: std::collections::HashSet<Ref> = Default::default();
    let mut let_values: Vec<Option<ir::Value>> = vec![None; let_count];
    for &i in &let_order {
        let Some(l) = declared.lets.get(i) else {
            continue;
        };
        let (value, refs) = checker.let_value(&l.name.text, l.value);
        if let Some(ty) = checker.let_types.get_mut(i) {
            *ty = value.as_ref().map(Type::of);
        }
        used.extend(refs.iter().map(|r| r.0));
        uses[joint_count + i] = refs.into_iter().map(|(r, span)| (node(r), span)).collect();
        let_values[i] = value;
    }
    let mut defaults: Vec<Option<ir::Value>> = Vec::with_capacity(declared.params.len());
    let mut defaults_ok = true;
    for (i, p) in declared.params.iter().enumerate() {
        let Some(default) = p.default else {
            defaults.push(None);
            continue;
        };
        let (value, refs) = checker.param_default(&p.name.text, p.ty, default);
        defaults_ok &= value.is_some();
        used.extend(refs.iter().map(|r| r.0));
        uses[joint_count + let_count + i] =
            refs.into_iter().map(|(r, span)| (node(r), span)).collect();
        defaults.push(value);
    }
    let mut rules: Vec<Option<ir::Point>> = Vec::with_capacity(joints.len());
    for (i, joint) in joints.iter().enumerate() {
        let (rule, refs) = checker.rule(&joint.name.text, joint.rule);
        rules.push(rule);
        used.extend(refs.iter().map(|r| r.0));
        uses[i] = refs.into_iter().map(|(r, span)| (node(r), span)).collect();
    }
    // The `orient` points, checked like rules (names, types); a marker
    // named only there counts as used. They do not take part in the
    // evaluation order: they are evaluated after every joint.
    let mut orients: Vec<Option<ir::Orient>> = Vec::with_capacity(joints.len());
    let mut self_aims: Vec<Diagnostic> = Vec::new();
    let mut unused_ups: Vec<Diagnostic> = Vec::new();
    for (index, joint) in joints.iter().enumerate() {
        let mut orient = ir::Orient::default();
        let mut ok = true;
        if let Some(statement) = joint.orient {
            if let (None, Some(up), true) =
                (&statement.aim, &statement.up, joint.children.is_empty())
            {
                unused_ups.push(unused_orient_up(&joint.name.text, up.span, joint.name.span));
            }
            for (part, expr) in [("aim", &statement.aim), ("up", &statement.up)] {
                let Some(expr) = expr else { continue };
                let (point, refs) = checker.rule(&joint.name.text, expr);
                used.extend(refs.iter().map(|r| r.0));
                match point {
                    Some(ir::Point::Joint { joint: own, span }) if own.index() == index => {
                        self_aims.push(orient_at_itself(
                            &joint.name.text,
                            part,
                            span,
                            joint.name.span,
                        ));
                        ok = false;
                    }
                    Some(point) if part == "aim" => orient.aim = Some(point),
                    Some(point) => orient.up = Some(point),
                    None => ok = false,
                }
            }
        }
        orients.push(ok.then_some(orient));
    }
    let markers_used = std::mem::take(&mut checker.markers_used);
    used.extend(checker.suggested.drain());
    drop(checker);
    errors.append(&mut self_aims);
    warnings.append(&mut unused_ups);
    let node_names: Vec<(&str, NodeKind)> = joints
        .iter()
        .map(|j| (j.name.text.as_str(), NodeKind::Joint))
        .chain(
            declared
                .lets
                .iter()
                .map(|l| (l.name.text.as_str(), NodeKind::Let)),
        )
        .chain(
            declared
                .params
                .iter()
                .map(|p| (p.name.text.as_str(), NodeKind::Param)),
        )
        .collect();
    let order = match order::evaluation_order(&uses) {
        Ok(order) => order,
        Err(cycles) => {
            for cycle in cycles {
                errors.push(rule_cycle(&cycle, &node_names));
            }
            Vec::new()
        }
    };
    let order: Vec<ir::Step> = order
        .into_iter()
        .map(|n| {
            if n < joint_count {
                ir::Step::Joint(ir::JointId(n as u32))
            } else if n < joint_count + let_count {
                ir::Step::Let(ir::LetId((n - joint_count) as u32))
            } else {
                ir::Step::Param(ir::ParamId((n - joint_count - let_count) as u32))
            }
        })
        .collect();

    // Lints, for the file being checked.
    if lint {
        // Only a set written beside the skeleton is its author's to trim: an
        // imported protocol set (`use "std/markersets"`) legitimately lists
        // markers that a given skeleton does not use.
        if let Some(set) = set.filter(|s| s.name.span.file == skeleton.name.span.file) {
            let used_at = skeleton
                .markerset
                .as_ref()
                .map_or(skeleton.name.span, |s| s.span);
            warnings.extend(lints::unused_markers(set, &markers_used, name, used_at));
        }
        let sided: Vec<lints::SidedJoint<'_>> = joints
            .iter()
            .map(|j| lints::SidedJoint {
                name: j.name.text.as_str(),
                span: j.name.span,
                parent: j.parent,
                inherited: j.inherited,
            })
            .collect();
        warnings.extend(
            lints::unpaired_joints(
                &sided,
                &lints::Lineage {
                    skeleton: name,
                    base: skeleton.extends.as_ref().map(|b| b.text.as_str()),
                    removed: &removed,
                },
            )
            .into_iter()
            .filter(|w| !follows_broken_joint(w, &joints)),
        );
        warnings.extend(values::unused(&declared, &used, &clashing, name));
        warnings.retain(|w| {
            w.code
                .lint
                .is_none_or(|l| !allows.iter().any(|a| a == l.name))
        });
    } else {
        warnings.clear();
    }

    let failed = base.is_some_and(|b| b.failed)
        || import_poisoned
        || (extends && base.is_none())
        || errors.iter().any(|e| e.severity == Severity::Error);
    let ir = if failed {
        None
    } else {
        build_ir(
            skeleton,
            &joints,
            (rules, orients),
            order,
            (up, up_span),
            set_name,
            &allows,
        )
        .and_then(|mut ir| {
            ir.lets = declared
                .lets
                .iter()
                .zip(let_values)
                .map(|(l, value)| {
                    Some(ir::Let {
                        name: l.name.text.clone(),
                        name_span: l.name.span,
                        value: value?,
                    })
                })
                .collect::<Option<Vec<_>>>()?;
            if !defaults_ok {
                return None;
            }
            ir.params = declared
                .params
                .iter()
                .zip(defaults)
                .map(|(p, default)| ir::Param {
                    name: p.name.text.clone(),
                    name_span: p.name.span,
                    ty: p.ty,
                    default_span: p.default.map(|d| d.span),
                    default,
                })
                .collect();
            Some(ir)
        })
    };
    out.append(&mut errors);
    out.append(&mut warnings);
    Built {
        joints,
        up,
        up_span,
        set: set_name,
        allows,
        declared,
        failed,
        broken: false,
        ir,
    }
}

/// The joint tree while a skeleton's statements are applied.
struct Tree<'a> {
    joints: Vec<DraftJoint<'a>>,
    /// Live joints by name (the first, if a name is repeated).
    names: HashMap<&'a str, usize>,
    /// Removed joints, with the `remove` that dropped them.
    removed: HashMap<&'a str, (Span, &'a str)>,
    errors: Vec<Diagnostic>,
}

impl<'a> Tree<'a> {
    /// The live joint an edit names, or an E0219 diagnostic.
    fn find(&mut self, target: &ast::Name, edit: &str) -> Option<usize> {
        if let Some(&joint) = self.names.get(target.text.as_str()) {
            return Some(joint);
        }
        let mut d = Diagnostic::new(
            &codes::UNKNOWN_EDIT_TARGET,
            format!(
                "`{edit} {}` names no joint of the base skeleton",
                target.text
            ),
        );
        if let Some(&(removed_at, _)) = self.removed.get(target.text.as_str()) {
            d = d
                .with_primary(target.span, format!("`{}` is removed", target.text))
                .with_secondary(removed_at, "removed here");
        } else {
            d = d.with_primary(target.span, "no joint of this name");
            let mut candidates: Vec<&str> = self.names.keys().copied().collect();
            candidates.sort_unstable();
            if let Some(help) = suggest::did_you_mean(&suggest::suggest(&target.text, candidates)) {
                d = d.with_help(help);
            }
        }
        self.errors.push(d);
        None
    }

    /// `remove NAME`: drops the joint and its whole subtree.
    fn remove(&mut self, target: &'a ast::Name) {
        let Some(top) = self.find(target, "remove") else {
            return;
        };
        let mut stack = vec![top];
        while let Some(joint) = stack.pop() {
            let Some(j) = self.joints.get_mut(joint) else {
                continue;
            };
            j.removed = true;
            let name = j.name.text.as_str();
            stack.extend(j.children.iter().copied());
            if self.names.get(name) == Some(&joint) {
                self.names.remove(name);
            }
            self.removed
                .entry(name)
                .or_insert((target.span, &target.text));
        }
    }

    /// Adds `joint` and its children below `parent`.
    fn add_subtree(&mut self, joint: &'a ast::Joint, parent: Option<usize>, detached: bool) {
        let mut stack: Vec<(&'a ast::Joint, Option<usize>, bool)> = vec![(joint, parent, detached)];
        while let Some((joint, parent, detached)) = stack.pop() {
            let index = self.joints.len();
            // A joint whose head did not parse keeps its place for its
            // children; its name is not checked further (one diagnostic
            // per root cause).
            if !joint.rule.kind.is_error() {
                self.check_name(joint);
            }
            let mut detached = detached;
            match self.names.get(joint.name.text.as_str()) {
                Some(&first) => {
                    let first_span = self
                        .joints
                        .get(first)
                        .map_or(joint.name.span, |j| j.name.span);
                    self.errors.push(
                        Diagnostic::new(
                            &codes::DUPLICATE_JOINT,
                            format!("the joint `{}` is defined twice", joint.name.text),
                        )
                        .with_primary(joint.name.span, "defined again here")
                        .with_secondary(first_span, "first defined here")
                        .with_help("rename one of them; joint names are unique in a skeleton, inherited joints included"),
                    );
                    detached = true;
                }
                None => {
                    self.names.insert(&joint.name.text, index);
                }
            }
            self.joints.push(DraftJoint {
                name: &joint.name,
                rule: &joint.rule,
                docs: &joint.docs,
                orient: joint.orient.as_deref(),
                parent,
                children: Vec::new(),
                removed: false,
                inherited: false,
                detached,
            });
            if let Some(p) = parent.and_then(|p| self.joints.get_mut(p)) {
                p.children.push(index);
            }
            for child in joint.children.iter().rev() {
                if let Some(under) = &child.under {
                    self.errors.push(
                        Diagnostic::new(
                            &codes::UNDER_IN_BLOCK,
                            format!(
                                "`under` on the joint `{}`, which is inside a block",
                                child.name.text
                            ),
                        )
                        .with_primary(under.span, "`under` is only for top-level joints")
                        .with_secondary(
                            joint.name.span,
                            format!("`{}` is already the parent", joint.name.text),
                        )
                        .with_help("remove `under ...`, or move the joint out of the block"),
                    );
                }
                stack.push((child, Some(index), false));
            }
        }
    }

    /// Joint names must be valid Maya node names that no scene already has.
    fn check_name(&mut self, joint: &ast::Joint) {
        let name = &joint.name;
        let mut chars = name.text.chars();
        let valid = chars
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !valid {
            self.errors.push(
                Diagnostic::new(
                    &codes::INVALID_MAYA_NAME,
                    format!("`{}` is not a valid Maya node name", name.text),
                )
                .with_primary(name.span, "not a valid joint name")
                .with_note("Maya node names start with a letter or `_` and hold only letters, digits and `_`")
                .with_help(format!("rename the joint, e.g. `{}`", maya_safe(&name.text))),
            );
        } else if RESERVED_MAYA_NAMES.contains(&name.text.as_str()) {
            self.errors.push(
                Diagnostic::new(
                    &codes::RESERVED_MAYA_NAME,
                    format!("the joint name `{}` clashes with a node every Maya scene has", name.text),
                )
                .with_primary(name.span, "Maya would rename this joint")
                .with_note("every Maya scene has the cameras `persp`, `top`, `front` and `side`, and their shapes")
                .with_help(format!("rename the joint, e.g. `{}_joint`", name.text)),
            );
        }
    }
}

/// Whether an `unpaired_joint` warning follows from a joint whose head or
/// rule did not parse (reported already): it is about that joint (whose
/// name may be the mistake), or the missing partner is close to that
/// joint's name (`right_ankle` beside a misspelt `left_ankel`).
fn follows_broken_joint(warning: &Diagnostic, joints: &[DraftJoint<'_>]) -> bool {
    let broken: Vec<&str> = joints
        .iter()
        .filter(|j| j.rule.kind.is_error())
        .map(|j| j.name.text.as_str())
        .collect();
    if broken.is_empty() {
        return false;
    }
    let Some(about) = warning
        .labels
        .iter()
        .find(|l| l.primary)
        .and_then(|l| joints.iter().find(|j| j.name.span == l.span))
    else {
        return false;
    };
    about.rule.kind.is_error()
        || lints::partner(&about.name.text)
            .is_some_and(|partner| !suggest::suggest(&partner, broken.iter().copied()).is_empty())
}

/// A name made valid for Maya, for the help line.
fn maya_safe(name: &str) -> String {
    let mut out: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if !out.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        out.insert(0, '_');
    }
    out
}

/// Drops removed joints and renumbers the rest in depth-first pre-order.
fn in_pre_order(joints: Vec<DraftJoint<'_>>) -> Vec<DraftJoint<'_>> {
    let mut new_index: Vec<Option<usize>> = vec![None; joints.len()];
    let mut visit: Vec<usize> = Vec::with_capacity(joints.len());
    let mut stack: Vec<usize> = joints
        .iter()
        .enumerate()
        .filter(|(_, j)| j.parent.is_none() && !j.removed)
        .map(|(i, _)| i)
        .rev()
        .collect();
    while let Some(joint) = stack.pop() {
        let Some(j) = joints.get(joint) else { continue };
        if j.removed {
            continue;
        }
        if let Some(slot) = new_index.get_mut(joint) {
            *slot = Some(visit.len());
        }
        visit.push(joint);
        stack.extend(j.children.iter().rev().copied());
    }
    let mut out: Vec<DraftJoint<'_>> = Vec::with_capacity(visit.len());
    for &old in &visit {
        let Some(j) = joints.get(old) else { continue };
        let mut j = j.clone();
        j.parent = j.parent.and_then(|p| new_index.get(p).copied().flatten());
        j.children = j
            .children
            .iter()
            .filter_map(|c| new_index.get(*c).copied().flatten())
            .collect();
        out.push(j);
    }
    out
}

fn check_roots(skeleton: &ast::Skeleton, joints: &[DraftJoint<'_>], errors: &mut Vec<Diagnostic>) {
    let roots: Vec<&DraftJoint<'_>> = joints
        .iter()
        .filter(|j| j.parent.is_none() && !j.detached)
        .collect();
    let name = &skeleton.name.text;
    match roots.as_slice() {
        [] if joints.iter().any(|j| j.detached) => {}
        [] => errors.push(
            Diagnostic::new(
                &codes::NO_ROOT,
                format!("the skeleton `{name}` has no joints"),
            )
            .with_primary(skeleton.name.span, "no root joint")
            .with_help("add a root joint: `joint root = avg(LASI, RASI, LPSI, RPSI) { ... }`"),
        ),
        [_] => {}
        [first, rest @ ..] => {
            let mut d = Diagnostic::new(
                &codes::MULTIPLE_ROOTS,
                format!("the skeleton `{name}` has {} root joints", roots.len()),
            );
            for (i, extra) in rest.iter().enumerate() {
                d = if i == 0 {
                    d.with_primary(extra.name.span, "another top-level joint")
                } else {
                    d.with_secondary(extra.name.span, "another top-level joint")
                };
            }
            errors.push(
                d.with_secondary(first.name.span, "the root joint")
                    .with_note("Maya builds one joint tree per skeleton")
                    .with_help(format!(
                        "nest the other top-level joints inside the block of `{}`",
                        first.name.text
                    )),
            );
        }
    }
}

/// What a node of the dependency graph is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum NodeKind {
    Joint,
    Let,
    Param,
}

fn rule_cycle(cycle: &[order::Link], nodes: &[(&str, NodeKind)]) -> Diagnostic {
    let name = |i: usize| nodes.get(i).map_or("?", |n| n.0);
    let kind = |i: usize| nodes.get(i).map_or(NodeKind::Joint, |n| n.1);
    let mut chain: Vec<&str> = cycle.iter().map(|&(j, _)| name(j)).collect();
    if let Some(&(first, _)) = cycle.first() {
        chain.push(name(first));
    }
    let only_joints = cycle.iter().all(|&(j, _)| kind(j) == NodeKind::Joint);
    if !only_joints {
        let mut d = Diagnostic::new(
            &codes::RULE_CYCLE,
            format!(
                "rules, `let`s and parameter defaults depend on each other in a cycle: {}",
                chain.join(" -> ")
            ),
        );
        for (i, &(node, span)) in cycle.iter().enumerate() {
            let next = cycle
                .get(i + 1)
                .or(cycle.first())
                .map_or("?", |&(n, _)| name(n));
            let whose = match kind(node) {
                NodeKind::Joint => "the rule of",
                NodeKind::Let => "the value of",
                NodeKind::Param => "the default of",
            };
            let message = format!("{whose} `{}` uses `{next}`", name(node));
            d = if i == 0 {
                d.with_primary(span, message)
            } else {
                d.with_secondary(span, message)
            };
        }
        return d
            .with_note("no order exists in which these could be evaluated")
            .with_help("base one of them on markers, numbers and parameters only");
    }
    let mut d = Diagnostic::new(
        &codes::RULE_CYCLE,
        format!(
            "joint rules depend on each other in a cycle: {}",
            chain.join(" -> ")
        ),
    );
    for (i, &(joint, span)) in cycle.iter().enumerate() {
        let next = cycle
            .get(i + 1)
            .or(cycle.first())
            .map_or("?", |&(n, _)| name(n));
        let message = format!("the rule of `{}` uses `{next}`", name(joint));
        d = if i == 0 {
            d.with_primary(span, message)
        } else {
            d.with_secondary(span, message)
        };
    }
    if let [(joint, span)] = cycle {
        // `joint LKNE = LKNE`: a name in a rule is the joint of that name
        // when there is one, so the rule reads the joint itself, never the
        // marker the user meant.
        let own = name(*joint);
        let lower = own.to_lowercase();
        let other = if lower == own {
            format!("{own}_joint")
        } else {
            lower
        };
        return Diagnostic::new(
            &codes::RULE_CYCLE,
            format!("the rule of joint `{own}` uses the joint itself"),
        )
        .with_primary(*span, format!("`{own}` here is this joint, not a marker"))
        .with_note(
            "in a rule, a name means the joint of that name when there is one, before any marker",
        )
        .with_help(format!(
            "to use the marker `{own}`, give the joint another name, e.g. `joint {other}`"
        ));
    }
    d.with_note("no order exists in which these joints could be evaluated")
        .with_help("base one of these joints on markers only")
}

fn duplicate_remap(again: &ast::Name, first: &ast::Name) -> Diagnostic {
    Diagnostic::new(
        &codes::DUPLICATE_REMAP,
        format!("the joint `{}` is remapped twice", again.text),
    )
    .with_primary(again.span, "remapped again here")
    .with_secondary(first.span, "first remapped here")
    .with_help("keep one `remap` per joint; `else` gives a rule a fallback")
}

fn duplicate_orient(joint: &str, again: Span, first: Span) -> Diagnostic {
    Diagnostic::new(
        &codes::DUPLICATE_SETTING,
        format!("the joint `{joint}` is given two `orient` statements"),
    )
    .with_primary(again, "given again here")
    .with_secondary(first, "first given here")
    .with_help("keep one `orient` per joint; it takes both `aim` and `up`")
}

/// W0413: `orient up = ...` on a leaf without `aim`: it keeps its parent's
/// axes, so the up point says nothing.
fn unused_orient_up(joint: &str, up: Span, joint_span: Span) -> Diagnostic {
    Diagnostic::new(
        &codes::UNUSED_ORIENT_UP,
        format!("the `orient up` of joint `{joint}` is not used: the joint has no aim point"),
    )
    .with_primary(up, "no X axis to turn about")
    .with_secondary(
        joint_span,
        "a joint without children, and its `orient` has no `aim`",
    )
    .with_note(format!(
        "a joint without an aim point keeps its parent's axes, so `{joint}` turns with its parent"
    ))
    .with_help("add `aim = POINT` to the `orient`, or remove `up = ...`")
}

/// E0413: an `orient` whose aim or up point is the joint itself.
fn orient_at_itself(joint: &str, part: &str, span: Span, joint_span: Span) -> Diagnostic {
    let what = if part == "aim" {
        "aims at itself"
    } else {
        "turns toward itself"
    };
    Diagnostic::new(
        &codes::ORIENT_AT_ITSELF,
        format!("the `orient` of joint `{joint}` {what}"),
    )
    .with_primary(span, format!("`{part}` is the joint `{joint}` itself"))
    .with_secondary(joint_span, "the joint being oriented")
    .with_note(format!(
        "the {} axis points from the joint toward its `{part}` point, so that point must lie elsewhere",
        if part == "aim" { "X" } else { "Y" }
    ))
    .with_help(format!(
        "name another point, such as a child of `{joint}`, or remove `{part} = {joint}` to take the default"
    ))
}

fn edit_without_base(edit: &str, span: Span, skeleton: &ast::Skeleton) -> Diagnostic {
    Diagnostic::new(
        &codes::EDIT_WITHOUT_BASE,
        format!(
            "`{edit}` in the skeleton `{}`, which extends no skeleton",
            skeleton.name.text
        ),
    )
    .with_primary(span, format!("`{edit}` edits an inherited joint"))
    .with_secondary(skeleton.name.span, "this skeleton has no `extends`")
    .with_help(if edit == "orient" {
        format!(
            "add `extends BASE` after `skeleton {}`, or move the `orient` into the joint's block",
            skeleton.name.text
        )
    } else {
        format!(
            "add `extends BASE` after `skeleton {}`, or write the joint directly",
            skeleton.name.text
        )
    })
}

fn unknown_lint(lint: &ast::Name) -> Diagnostic {
    let names: Vec<&str> = codes::ALL
        .iter()
        .filter_map(|c| c.lint.map(|l| l.name))
        .collect();
    let mut d = Diagnostic::new(
        &codes::UNKNOWN_LINT,
        format!("there is no lint named `{}`", lint.text),
    )
    .with_primary(lint.span, "unknown lint");
    let help = suggest::did_you_mean(&suggest::suggest(&lint.text, names.iter().copied()))
        .unwrap_or_else(|| format!("the lints are {}", suggest::list(&names)));
    d = d.with_help(help);
    d
}

fn unknown_set(set: &ast::Name, scope: &Scope<'_>) -> Diagnostic {
    let mut d = Diagnostic::new(
        &codes::UNKNOWN_MARKERSET,
        format!("there is no marker set named `{}`", set.text),
    )
    .with_primary(set.span, "unknown marker set");
    if scope.skeletons.contains_key(set.text.as_str()) {
        d = d.with_note(format!(
            "`{}` is a skeleton; `extends {}` inherits from it",
            set.text, set.text
        ));
    }
    let help = suggest::did_you_mean(&suggest::suggest(&set.text, scope.set_names.iter().copied()))
        .unwrap_or_else(|| {
            "define it with `markerset NAME { ... }`, or import a file that does (`use \"std/markersets\"`)".into()
        });
    d.with_help(help)
}

/// The skeleton's IR; None if some rule failed (which has been reported).
fn build_ir(
    skeleton: &ast::Skeleton,
    joints: &[DraftJoint<'_>],
    (rules, orients): (Vec<Option<ir::Point>>, Vec<Option<ir::Orient>>),
    order: Vec<ir::Step>,
    (up, up_span): (UpAxis, Option<Span>),
    set: Option<&str>,
    allows: &[String],
) -> Option<ir::Skeleton> {
    let mut ir_joints = Vec::with_capacity(joints.len());
    for ((joint, rule), orient) in joints.iter().zip(rules).zip(orients) {
        ir_joints.push(ir::Joint {
            name: joint.name.text.clone(),
            name_span: joint.name.span,
            parent: joint.parent.map(|p| ir::JointId(p as u32)),
            children: joint
                .children
                .iter()
                .map(|&c| ir::JointId(c as u32))
                .collect(),
            rule: rule?,
            docs: joint.docs.to_vec(),
            orient: orient?,
        });
    }
    let mut allowed_lints: Vec<String> = Vec::new();
    for allow in allows {
        if !allowed_lints.contains(allow) {
            allowed_lints.push(allow.clone());
        }
    }
    Some(ir::Skeleton {
        name: skeleton.name.text.clone(),
        name_span: skeleton.name.span,
        docs: skeleton.docs.clone(),
        // Until `eval` finds the axis of `up = auto`, it is the default.
        up: match up {
            UpAxis::Axis(axis) => axis,
            UpAxis::Auto => Axis::Y,
        },
        up_auto: up == UpAxis::Auto,
        up_span,
        markerset: set.map(String::from),
        joints: ir_joints,
        eval_order: order
            .iter()
            .filter_map(|step| match step {
                ir::Step::Joint(j) => Some(*j),
                _ => None,
            })
            .collect(),
        allowed_lints,
        params: Vec::new(),
        lets: Vec::new(),
        order,
    })
}
