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
