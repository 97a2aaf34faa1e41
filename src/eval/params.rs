//! The values of a skeleton's subject parameters, as the edge (`cli`, the
//! language server) resolved them from `--param`, `--params FILE` and the
//! project file. The eval stage takes them as data: it never reads a file
//! or a flag itself.

use crate::source::Span;

/// Where a parameter's value came from, for `skelc tree`, the output
/// headers and diagnostics.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamSource {
    /// `--param NAME=VALUE` on the command line.
    Flag,
    /// `--params FILE` (a Vicon `.vsk` or a Nexus `.mp`): the file as the
    /// user named it, and the value's place in it.
    ParamsFile { path: String, span: Option<Span> },
    /// The project file's `[params]` table.
    ProjectTable { path: String, span: Option<Span> },
    /// The file named by the project file's `params = "FILE"`.
    ProjectParamsFile { path: String, span: Option<Span> },
    /// The parameter's default in the skeleton (evaluated by `eval`; on the
    /// rest pose when it uses points).
    Default,
}

/// A value given from outside the skeleton.
#[derive(Debug, Clone, PartialEq)]
pub struct GivenParam {
    /// Millimetres for a Length; the plain number (radians for an angle)
    /// for a Number.
    pub value: f64,
    pub source: ParamSource,
}

/// One entry per [`ir::Skeleton::params`](crate::resolve::ir::Skeleton::params),
/// in the same order: `None` where nothing outside the skeleton gave a
/// value, so that its default applies (the edge has already reported a
/// parameter with neither).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParamValues(pub Vec<Option<GivenParam>>);

impl ParamValues {
    /// No value given for any of `count` parameters: every default applies.
    pub fn defaults(count: usize) -> ParamValues {
        ParamValues(vec![None; count])
    }
}

/// A parameter's value as a build used it, for `skelc tree` and the output
/// headers.
#[derive(Debug, Clone, PartialEq)]
pub struct UsedParam {
    pub name: String,
    pub ty: crate::resolve::ir::ParamType,
    /// Millimetres for a Length, the number for a Number.
    pub value: f64,
    pub source: ParamSource,
}

impl UsedParam {
    /// The value as the language writes it: `940mm`, `0.5`.
    pub fn value_text(&self) -> String {
        let number = crate::diagnostics::words::distance(self.value);
        let number = if self.value != 0.0 && self.value.abs() < 0.001 {
            format!("{}", self.value)
        } else {
            number
        };
        match self.ty {
            crate::resolve::ir::ParamType::Length => format!("{number}mm"),
            crate::resolve::ir::ParamType::Number => number,
        }
    }

    /// Where the value came from, in words.
    pub fn source_text(&self) -> String {
        match &self.source {
            ParamSource::Flag => "--param".to_string(),
            ParamSource::ParamsFile { path, .. } => format!("--params {path}"),
            ParamSource::ProjectTable { path, .. } => format!("[params] of {path}"),
            ParamSource::ProjectParamsFile { path, .. } => format!("params = \"{path}\""),
            ParamSource::Default => "default".to_string(),
        }
    }
}

/// The values a build used: `values` are the evaluated ones (the given
/// values, and the defaults evaluated on the pose).
pub fn used(
    skeleton: &crate::resolve::ir::Skeleton,
    given: &ParamValues,
    values: &[f64],
) -> Vec<UsedParam> {
    skeleton
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| UsedParam {
            name: p.name.clone(),
            ty: p.ty,
            value: values.get(i).copied().unwrap_or(f64::NAN),
            source: given
                .0
                .get(i)
                .and_then(Option::as_ref)
                .map_or(ParamSource::Default, |g| g.source.clone()),
        })
        .collect()
}

/// The value of each parameter known without a capture: the given ones,
/// and the defaults that use no marker or joint (those are evaluated on
/// the rest pose only, `None` here), in millimetres or plain numbers.
pub fn constant_values(
    skeleton: &crate::resolve::ir::Skeleton,
    given: &ParamValues,
) -> Vec<Option<f64>> {
    use super::rules::{Compiled, Compiler, Evaluator};
    use crate::resolve::ir::Step;
    let n = skeleton.params.len();
    let mut values = vec![f64::NAN; n];
    let mut known = vec![None; n];
    let slots = std::collections::HashMap::new();
    for step in &skeleton.order {
        let Step::Param(id) = *step else { continue };
        let i = id.index();
        if let Some(g) = given.0.get(i).and_then(Option::as_ref) {
            values[i] = g.value;
            known[i] = Some(g.value);
            continue;
        }
        let Some(default) = skeleton.params.get(i).and_then(|p| p.default.as_ref()) else {
            continue;
        };
        let compiler = Compiler {
            slots: &slots,
            // Millimetres in, millimetres out.
            per_mm: 1.0,
            up: skeleton.up.index(),
            lets: &skeleton.lets,
            params: &values,
        };
        // No cells and no joints: a default that needs them fails.
        let evaluator = Evaluator {
            cells: &[],
            joints: &[],
            up: skeleton.up.index(),
        };
        let value = match compiler.value(default) {
            Compiled::Length(l) => evaluator.length(&l).ok(),
            Compiled::Number(n) => evaluator.number(&n).ok(),
            _ => None,
        };
        if let Some(v) = value.filter(|v| v.is_finite()) {
            values[i] = v;
            known[i] = Some(v);
        }
    }
    known
}
