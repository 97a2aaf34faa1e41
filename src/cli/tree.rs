//! `skelc tree`: the resolved joint tree, one joint a line with its rule.

use std::path::PathBuf;

use clap::Args;

use super::Outcome;
use crate::resolve::{ir, print};

#[derive(Debug, Args)]
pub struct TreeArgs {
    /// The skeleton file (.skel or .xml).
    pub file: PathBuf,
    /// The skeleton to show, when the file has several.
    #[arg(long, value_name = "NAME")]
    pub skeleton: Option<String>,
}

pub fn run(args: TreeArgs) -> miette::Result<Outcome> {
    let compiled = super::compile::compile_file(&args.file, None)?;
    let tally = super::report(&compiled.diagnostics, &compiled.sources);
    if tally.errors > 0 {
        return Ok(Outcome::ProblemsFound);
    }
    let chosen: Vec<&ir::Skeleton> = match &args.skeleton {
        None => compiled.program.skeletons.iter().collect(),
        Some(name) => {
            let file = args.file.display().to_string();
            match super::build::choose_skeleton(&compiled.program, Some(name), &file) {
                Ok(skeleton) => vec![skeleton],
                Err(d) => {
                    super::report(&[d], &compiled.sources);
                    return Ok(Outcome::ProblemsFound);
                }
            }
        }
    };
    if chosen.is_empty() {
        return Err(miette::miette!(
            help = "the file defines no skeleton",
            "there is no skeleton to show"
        ));
    }
    // The parameters' values come from the edge; until then, the defaults.
    let text: Vec<String> = chosen
        .iter()
        .map(|s| {
            render(
                s,
                &crate::eval::params::ParamValues::defaults(s.params.len()),
            )
        })
        .collect();
    print!("{}", text.join("\n"));
    Ok(Outcome::Success)
}

/// A joint's aim and up points, given by its `orient` or the defaults
/// (aim: the first child; up: the second child, else none).
fn orientation(skeleton: &ir::Skeleton, joint: &ir::Joint) -> String {
    let child = |i: usize| {
        joint
            .children
            .get(i)
            .and_then(|c| skeleton.joints.get(c.index()))
            .map(|c| c.name.clone())
    };
    let aim = match &joint.orient.aim {
        Some(point) => format!("aim = {}", print::rule(skeleton, point)),
        None => match child(0) {
            Some(name) => format!("aim = {name} (first child)"),
            None => return "no aim: its parent's axes".to_string(),
        },
    };
    let up = match &joint.orient.up {
        Some(point) => format!("up = {}", print::rule(skeleton, point)),
        None => match child(1) {
            Some(name) => format!("up = {name} (second child)"),
            None => "no up".to_string(),
        },
    };
    format!("{aim}, {up}")
}

/// The tree of one skeleton: a header line, its parameters (each with its
/// value and where it came from) and `let`s, then every joint with its
/// rule, drawn with box-drawing characters.
pub fn render(skeleton: &ir::Skeleton, params: &crate::eval::params::ParamValues) -> String {
    let mut out = format!("skeleton {}", skeleton.name);
    if let Some(set) = &skeleton.markerset {
        out.push_str(&format!(" : {set}"));
    }
    out.push_str(&format!(
        " (up = {}, {})\n",
        if skeleton.up_auto {
            "auto"
        } else {
            skeleton.up.letter()
        },
        crate::diagnostics::words::count(skeleton.joints.len(), "joint")
    ));
    let known = crate::eval::params::constant_values(skeleton, params);
    for (i, param) in skeleton.params.iter().enumerate() {
        let default = param
            .default
            .as_ref()
            .map(|d| format!(" = {}", print::value(skeleton, d)))
            .unwrap_or_default();
        let given = params.0.get(i).and_then(Option::as_ref);
        let value = match (known.get(i).copied().flatten(), given, &param.default) {
            (Some(v), Some(g), _) => {
                let used = crate::eval::params::UsedParam {
                    name: param.name.clone(),
                    ty: param.ty,
                    value: v,
                    source: g.source.clone(),
                };
                format!("{} from {}", used.value_text(), used.source_text())
            }
            (Some(v), None, _) => {
                let used = crate::eval::params::UsedParam {
                    name: param.name.clone(),
                    ty: param.ty,
                    value: v,
                    source: crate::eval::params::ParamSource::Default,
                };
                format!("{}, the default", used.value_text())
            }
            (None, _, Some(_)) => "the default, evaluated on the rest pose".to_string(),
            (None, _, None) => {
                "no value: give it with --param, --params FILE or the project file".to_string()
            }
        };
        out.push_str(&format!(
            "param {}: {}{default}  [{value}]\n",
            param.name,
            param.ty.keyword()
        ));
    }
    for binding in &skeleton.lets {
        out.push_str(&format!(
            "let {} = {}\n",
            binding.name,
            print::value(skeleton, &binding.value)
        ));
    }
    // (joint, prefix of its children's lines, whether it is a last child)
    let mut stack: Vec<(ir::JointId, String, Option<bool>)> =
        vec![(skeleton.root(), String::new(), None)];
    while let Some((id, prefix, last)) = stack.pop() {
        let Some(joint) = skeleton.joints.get(id.index()) else {
            continue;
        };
        let (branch, child_prefix) = match last {
            None => ("", prefix.clone()),
            Some(true) => ("└── ", format!("{prefix}    ")),
            Some(false) => ("├── ", format!("{prefix}│   ")),
        };
        out.push_str(&format!(
            "{prefix}{branch}{} = {}  [{}]\n",
            joint.name,
            print::rule(skeleton, &joint.rule),
            orientation(skeleton, joint)
        ));
        let count = joint.children.len();
        for (i, child) in joint.children.iter().enumerate().rev() {
            stack.push((*child, child_prefix.clone(), Some(i + 1 == count)));
        }
    }
    out
}
