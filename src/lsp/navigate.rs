//! What is written at an offset of a syntax tree, and where the names of
//! a skeleton are defined, over the root file and the files it imports.
//!
//! Names mean what the resolver makes of them: in a rule, a joint of the
//! skeleton (its own or inherited) comes before a marker of the set.

use crate::syntax::ast;

/// The thing under the cursor.
#[derive(Debug, Clone, Copy)]
pub enum Found<'a> {
    /// `joint NAME` where the joint is defined.
    JointDef {
        skeleton: &'a ast::Skeleton,
        joint: &'a ast::Joint,
    },
    /// A name used in a skeleton: in a rule, an `orient`, `under`,
    /// `remove`, `remap` or `orient NAME`: a joint, else a marker.
    Reference {
        skeleton: &'a ast::Skeleton,
        name: &'a ast::Name,
    },
    /// A marker where its set lists it.
    MarkerDef {
        set: &'a ast::MarkerSet,
        name: &'a ast::Name,
    },
    /// The base after `extends`.
    Extends {
        skeleton: &'a ast::Skeleton,
        name: &'a ast::Name,
    },
    /// The set after `skeleton NAME :`.
    SetRef { name: &'a ast::Name },
    /// `use "PATH"`.
    Use(&'a ast::Use),
    /// The lint after `allow`.
    Allow(&'a ast::Name),
    /// A rule function's name.
    Function(&'a ast::Name),
    /// `param NAME` or `let NAME` where it is declared.
    ValueDef {
        skeleton: &'a ast::Skeleton,
        decl: Declaration<'a>,
    },
}

/// A `param` or `let` declaration.
#[derive(Debug, Clone, Copy)]
pub enum Declaration<'a> {
    Param(&'a ast::Param),
    Let(&'a ast::Let),
}

impl<'a> Declaration<'a> {
    pub fn name(self) -> &'a ast::Name {
        match self {
            Declaration::Param(p) => &p.name,
            Declaration::Let(l) => &l.name,
        }
    }

    /// The declarations of a skeleton's own text.
    pub fn of(skeleton: &'a ast::Skeleton) -> impl Iterator<Item = Declaration<'a>> {
        skeleton.body.iter().filter_map(|s| match s {
            ast::Statement::Param(p) => Some(Declaration::Param(p)),
            ast::Statement::Let(l) => Some(Declaration::Let(l)),
            _ => None,
        })
    }
}

fn contains(span: crate::source::Span, offset: usize) -> bool {
    span.start as usize <= offset && offset <= span.end as usize
}

/// The thing at `offset` of `file`, if a name or path is there.
pub fn find(file: &ast::File, offset: usize) -> Option<Found<'_>> {
    for item in &file.items {
        if !contains(item.span(), offset) {
            continue;
        }
        match item {
            ast::Item::Use(u) => return Some(Found::Use(u)),
            ast::Item::MarkerSet(set) => {
                return set
                    .markers
                    .iter()
                    .find(|m| contains(m.name.span, offset))
                    .map(|m| Found::MarkerDef { set, name: &m.name });
            }
            ast::Item::Skeleton(skeleton) => return in_skeleton(skeleton, offset),
        }
    }
    None
}

fn in_skeleton(skeleton: &ast::Skeleton, offset: usize) -> Option<Found<'_>> {
    if let Some(name) = skeleton
        .extends
        .as_ref()
        .filter(|n| contains(n.span, offset))
    {
        return Some(Found::Extends { skeleton, name });
    }
    if let Some(name) = skeleton
        .markerset
        .as_ref()
        .filter(|n| contains(n.span, offset))
    {
        return Some(Found::SetRef { name });
    }
    let reference = |name: &'_ ast::Name| contains(name.span, offset);
    for statement in &skeleton.body {
        if !contains(statement.span(), offset) {
            continue;
        }
        match statement {
            ast::Statement::Allow { lint, .. } if reference(lint) => {
                return Some(Found::Allow(lint));
            }
            ast::Statement::Remove { name, .. } if reference(name) => {
                return Some(Found::Reference { skeleton, name });
            }
            ast::Statement::Remap { name, rule, .. } => {
                if reference(name) {
                    return Some(Found::Reference { skeleton, name });
                }
                return in_expr(skeleton, rule, offset);
            }
            ast::Statement::Orient(orient) => return in_orient(skeleton, orient, offset),
            ast::Statement::Joint(joint) => return in_joint(skeleton, joint, offset),
            ast::Statement::Param(param) => {
                if reference(&param.name) {
                    let decl = Declaration::Param(param);
                    return Some(Found::ValueDef { skeleton, decl });
                }
                return param
                    .default
                    .as_ref()
                    .and_then(|d| in_expr(skeleton, d, offset));
            }
            ast::Statement::Let(binding) => {
                if reference(&binding.name) {
                    let decl = Declaration::Let(binding);
                    return Some(Found::ValueDef { skeleton, decl });
                }
                return in_expr(skeleton, &binding.value, offset);
            }
            _ => {}
        }
    }
    None
}

fn in_joint<'a>(
    skeleton: &'a ast::Skeleton,
    joint: &'a ast::Joint,
    offset: usize,
) -> Option<Found<'a>> {
    if contains(joint.name.span, offset) {
        return Some(Found::JointDef { skeleton, joint });
    }
    if let Some(name) = joint.under.as_ref().filter(|n| contains(n.span, offset)) {
        return Some(Found::Reference { skeleton, name });
    }
    if contains(joint.rule.span, offset) {
        return in_expr(skeleton, &joint.rule, offset);
    }
    if let Some(orient) = joint.orient.as_deref().filter(|o| contains(o.span, offset)) {
        return in_orient(skeleton, orient, offset);
    }
    joint
        .children
        .iter()
        .filter(|child| contains(child.span, offset))
        .find_map(|child| in_joint(skeleton, child, offset))
}

fn in_orient<'a>(
    skeleton: &'a ast::Skeleton,
    orient: &'a ast::Orient,
    offset: usize,
) -> Option<Found<'a>> {
    if let Some(name) = orient.joint.as_ref().filter(|n| contains(n.span, offset)) {
        return Some(Found::Reference { skeleton, name });
    }
    orient
        .aim
        .iter()
        .chain(orient.up.iter())
        .filter(|e| contains(e.span, offset))
        .find_map(|e| in_expr(skeleton, e, offset))
}

fn in_expr<'a>(
    skeleton: &'a ast::Skeleton,
    expr: &'a ast::Expr,
    offset: usize,
) -> Option<Found<'a>> {
    let mut found = None;
    visit_names(expr, &mut |name, function| {
        if found.is_none() && contains(name.span, offset) {
            found = Some(if function {
                Found::Function(name)
            } else {
                Found::Reference { skeleton, name }
            });
        }
    });
    found
}

/// Calls `f` for every name of an expression: `(name, true)` for a rule
/// function, `(name, false)` for a joint or marker (named arguments'
/// names are neither).
pub fn visit_names<'a>(expr: &'a ast::Expr, f: &mut dyn FnMut(&'a ast::Name, bool)) {
    match &expr.kind {
        ast::ExprKind::Name(name) => f(name, false),
        ast::ExprKind::Call { function, .. } => f(function, true),
        ast::ExprKind::Error { names } => names.iter().for_each(|n| f(n, false)),
        _ => {}
    }
    for child in expr.children() {
        visit_names(child, f);
    }
}

/// Every joint or marker name a skeleton's own text uses (not its
/// definitions): rules, orients, `under`, `remove`, `remap`, `orient NAME`.
pub fn references(skeleton: &ast::Skeleton) -> Vec<&ast::Name> {
    fn joint<'a>(j: &'a ast::Joint, out: &mut Vec<&'a ast::Name>) {
        out.extend(j.under.iter());
        visit_names(&j.rule, &mut |n, function| {
            if !function {
                out.push(n);
            }
        });
        if let Some(o) = &j.orient {
            orient(o, out);
        }
        for child in &j.children {
            joint(child, out);
        }
    }
    fn orient<'a>(o: &'a ast::Orient, out: &mut Vec<&'a ast::Name>) {
        out.extend(o.joint.iter());
        for e in o.aim.iter().chain(o.up.iter()) {
            visit_names(e, &mut |n, function| {
                if !function {
                    out.push(n);
                }
            });
        }
    }
    let mut out = Vec::new();
    for statement in &skeleton.body {
        match statement {
            ast::Statement::Joint(j) => joint(j, &mut out),
            ast::Statement::Orient(o) => orient(o, &mut out),
            ast::Statement::Remove { name, .. } => out.push(name),
            ast::Statement::Remap { name, rule, .. } => {
                out.push(name);
                visit_names(rule, &mut |n, function| {
                    if !function {
                        out.push(n);
                    }
                });
            }
            ast::Statement::Param(ast::Param {
                default: Some(value),
                ..
            })
            | ast::Statement::Let(ast::Let { value, .. }) => {
                visit_names(value, &mut |n, function| {
                    if !function {
                        out.push(n);
                    }
                });
            }
            _ => {}
        }
    }
    out
}

/// The joints a skeleton's own text defines, in pre-order.
pub fn own_joints(skeleton: &ast::Skeleton) -> Vec<&ast::Joint> {
    fn walk<'a>(j: &'a ast::Joint, out: &mut Vec<&'a ast::Joint>) {
        out.push(j);
        for child in &j.children {
            walk(child, out);
        }
    }
    let mut out = Vec::new();
    for statement in &skeleton.body {
        if let ast::Statement::Joint(j) = statement {
            walk(j, &mut out);
        }
    }
    out
}

/// The root file and the files it imports, for lookups by name.
pub struct World<'a> {
    pub files: Vec<&'a ast::File>,
}

/// How many `extends` are followed at most (a cycle is E0228's business).
const MAX_BASES: usize = 64;

impl<'a> World<'a> {
    pub fn skeleton(&self, name: &str) -> Option<(&'a ast::File, &'a ast::Skeleton)> {
        self.files
            .iter()
            .find_map(|f| f.skeletons().find(|s| s.name.text == name).map(|s| (*f, s)))
    }

    pub fn markerset(&self, name: &str) -> Option<(&'a ast::File, &'a ast::MarkerSet)> {
        self.files.iter().find_map(|f| {
            f.items.iter().find_map(|item| match item {
                ast::Item::MarkerSet(set) if set.name.text == name => Some((*f, set)),
                _ => None,
            })
        })
    }

    /// The skeleton and its bases, nearest first (each at most once).
    pub fn chain(
        &self,
        file: &'a ast::File,
        skeleton: &'a ast::Skeleton,
    ) -> Vec<(&'a ast::File, &'a ast::Skeleton)> {
        let mut out = vec![(file, skeleton)];
        let mut current = skeleton;
        while out.len() < MAX_BASES {
            let Some(base) = current
                .extends
                .as_ref()
                .and_then(|b| self.skeleton(&b.text))
            else {
                break;
            };
            if out.iter().any(|(_, s)| std::ptr::eq(*s, base.1)) {
                break;
            }
            current = base.1;
            out.push(base);
        }
        out
    }

    /// Where the joint `name` of `skeleton` (its own or inherited) is defined.
    pub fn joint(
        &self,
        file: &'a ast::File,
        skeleton: &'a ast::Skeleton,
        name: &str,
    ) -> Option<(&'a ast::File, &'a ast::Skeleton, &'a ast::Joint)> {
        self.chain(file, skeleton).into_iter().find_map(|(f, s)| {
            own_joints(s)
                .into_iter()
                .find(|j| j.name.text == name)
                .map(|j| (f, s, j))
        })
    }

    /// Every joint of the skeleton, inherited ones included, each once.
    pub fn joints(&self, file: &'a ast::File, skeleton: &'a ast::Skeleton) -> Vec<&'a ast::Joint> {
        let mut out: Vec<&ast::Joint> = Vec::new();
        for (_, s) in self.chain(file, skeleton).into_iter().rev() {
            for j in own_joints(s) {
                if !out.iter().any(|o| o.name.text == j.name.text) {
                    out.push(j);
                }
            }
        }
        out
    }

    /// The `param` or `let` `name` of the skeleton (its own, else the
    /// nearest base's), with the skeleton that declares it.
    pub fn value(
        &self,
        file: &'a ast::File,
        skeleton: &'a ast::Skeleton,
        name: &str,
    ) -> Option<(&'a ast::Skeleton, Declaration<'a>)> {
        self.chain(file, skeleton).into_iter().find_map(|(_, s)| {
            Declaration::of(s)
                .find(|d| d.name().text == name)
                .map(|d| (s, d))
        })
    }

    /// Every `param` and `let` of the skeleton, inherited ones included,
    /// each name once (a derived declaration wins).
    pub fn values(&self, file: &'a ast::File, skeleton: &'a ast::Skeleton) -> Vec<Declaration<'a>> {
        let mut out: Vec<Declaration<'a>> = Vec::new();
        for (_, s) in self.chain(file, skeleton) {
            for d in Declaration::of(s) {
                if !out.iter().any(|o| o.name().text == d.name().text) {
                    out.push(d);
                }
            }
        }
        out
    }

    /// The marker set the skeleton uses (its own `: SET`, or a base's).
    pub fn set_of(
        &self,
        file: &'a ast::File,
        skeleton: &'a ast::Skeleton,
    ) -> Option<(&'a ast::File, &'a ast::MarkerSet)> {
        self.chain(file, skeleton)
            .into_iter()
            .find_map(|(_, s)| s.markerset.as_ref())
            .and_then(|name| self.markerset(&name.text))
    }

    /// The skeleton of `file` whose text holds `offset` (or the last one
    /// starting before it, for a body whose braces do not close).
    pub fn skeleton_at(file: &'a ast::File, offset: usize) -> Option<&'a ast::Skeleton> {
        file.skeletons()
            .find(|s| contains(s.span, offset))
            .or_else(|| {
                file.skeletons()
                    .filter(|s| (s.span.start as usize) <= offset)
                    .last()
            })
    }
}
