//! Hover: joints (rule, resolved parent, orient, rest pose), markers
//! (set, capture column, frames and gaps), diagnostic codes and lints.

use super::*;

pub(super) fn markdown(value: String, range: Option<Range>) -> Hover {
    Hover {
        contents: HoverContents::Markup(MarkupContent {
            kind: MarkupKind::Markdown,
            value,
        }),
        range,
    }
}

pub(super) fn hover(
    server: &mut Server<'_>,
    uri: &Uri,
    position: Position,
) -> Result<Option<Hover>, Failure> {
    let path = file_of(server, uri);
    let capture = server.capture_facts(path.as_deref());
    let (settings, _) = crate::lsp::project::settings_for(
        path.as_deref(),
        &server.client,
        &mut crate::source::SourceMap::new(),
    );
    let (capture_path, keep_zeros) = (settings.capture, settings.keep_zeros);
    let Some(context) = context(server, uri) else {
        return Ok(None);
    };
    let offset = context.offset(position);
    let mut sections = diagnostic_explanations(&context, offset);
    let world = context.world();
    let root = &context.analysis.ast;
    let mut range = None;
    if let Some(found) = navigate::find(root, offset) {
        let about = match found {
            Found::JointDef { skeleton, joint } => {
                range = context.location(joint.name.span).map(|l| l.range);
                Some(joint_hover(
                    &context,
                    skeleton,
                    joint,
                    capture_path.as_deref(),
                    keep_zeros,
                ))
            }
            Found::Reference { skeleton, name } => {
                range = context.location(name.span).map(|l| l.range);
                match meaning(&world, root, skeleton, &name.text) {
                    Meaning::Joint(owner, joint) => Some(joint_hover(
                        &context,
                        owner,
                        joint,
                        capture_path.as_deref(),
                        keep_zeros,
                    )),
                    Meaning::Value(owner, decl) => Some(value_hover(
                        &context,
                        owner,
                        decl,
                        capture_path.as_deref(),
                        keep_zeros,
                    )),
                    Meaning::Marker(set) => Some(marker_hover(&name.text, set, capture.as_deref())),
                }
            }
            Found::ValueDef { skeleton, decl } => {
                range = context.location(decl.name().span).map(|l| l.range);
                Some(value_hover(
                    &context,
                    skeleton,
                    decl,
                    capture_path.as_deref(),
                    keep_zeros,
                ))
            }
            Found::MarkerDef { set, name } => {
                range = context.location(name.span).map(|l| l.range);
                Some(marker_hover(&name.text, Some(set), capture.as_deref()))
            }
            Found::Allow(lint) => crate::diagnostics::codes::lint_named(&lint.text).map(code_text),
            Found::Function(name) => crate::resolve::SIGNATURES
                .iter()
                .find(|(f, _)| *f == name.text)
                .map(|(_, signature)| format!("```skel\n{signature}\n```")),
            Found::Extends { name, .. } => Some(format!("**skeleton** `{}`", name.text)),
            Found::SetRef { name } => world.markerset(&name.text).map(|(_, set)| {
                format!(
                    "**marker set** `{}`: {}",
                    set.name.text,
                    crate::diagnostics::words::count(set.markers.len(), "marker")
                )
            }),
            Found::Use(u) => Some(format!("imports `{}`", u.path)),
        };
        sections.extend(about);
    }
    if sections.is_empty() {
        return Ok(None);
    }
    Ok(Some(markdown(sections.join("\n\n---\n\n"), range)))
}

pub(super) fn code_text(code: &crate::diagnostics::Code) -> String {
    format!(
        "**{}** `{}`: {}\n\n{}",
        code.id, code.name, code.summary, code.explanation
    )
}

/// The explanations of the codes of the diagnostics at `offset`.
pub(super) fn diagnostic_explanations(context: &Context<'_>, offset: usize) -> Vec<String> {
    let mut codes: Vec<&crate::diagnostics::Code> = Vec::new();
    for d in &context.analysis.diagnostics {
        let Some(label) = d.primary() else { continue };
        let here = label.span.file == context.analysis.root
            && (label.span.start as usize) <= offset
            && offset <= label.span.end as usize;
        if here && !codes.iter().any(|c| c.id == d.code.id) {
            codes.push(d.code);
        }
    }
    codes.into_iter().map(code_text).collect()
}

pub(super) fn joint_hover(
    context: &Context<'_>,
    skeleton: &ast::Skeleton,
    joint: &ast::Joint,
    capture: Option<&Path>,
    keep_zeros: bool,
) -> String {
    let mut out = format!(
        "**joint** `{}` of `{}`\n\n```skel\njoint {} = {}\n```",
        joint.name.text,
        skeleton.name.text,
        joint.name.text,
        context.slice(joint.rule.span)
    );
    // The doc comment's lines are one Markdown text, as written.
    if !joint.docs.is_empty() {
        let docs: Vec<&str> = joint.docs.iter().map(|doc| doc.trim()).collect();
        out.push_str(&format!("\n\n{}", docs.join("\n")));
    }
    // The resolved skeleton, when the document's skeleton resolved
    // (inherited joints are shown as the derived skeleton has them).
    let here = World::skeleton_at(&context.analysis.ast, joint.span.start as usize)
        .filter(|_| joint.span.file == context.analysis.root)
        .map(|s| s.name.text.as_str())
        .unwrap_or(skeleton.name.text.as_str());
    let resolved = context
        .analysis
        .program
        .skeletons
        .iter()
        .find(|s| s.name == here)
        .or_else(|| {
            context
                .analysis
                .program
                .skeletons
                .iter()
                .find(|s| s.joints.iter().any(|j| j.name == joint.name.text))
        });
    let Some(ir) = resolved else {
        out.push_str("\n\nparent, orient and pose: the skeleton has errors, so it is not resolved");
        return out;
    };
    let Some(index) = ir.joints.iter().position(|j| j.name == joint.name.text) else {
        return out;
    };
    let resolved_joint = &ir.joints[index];
    match resolved_joint.parent {
        Some(parent) => out.push_str(&format!("\n\nparent: `{}`", ir.joint(parent).name)),
        None => out.push_str("\n\nparent: none (the root joint)"),
    }
    let point = |p: &Option<crate::resolve::ir::Point>, default: &str| match p {
        Some(p) => format!("`{}`", context.slice(p.span())),
        None => default.to_string(),
    };
    out.push_str(&format!(
        "\n\norient: aim = {}, up = {}",
        point(&resolved_joint.orient.aim, "the first child (default)"),
        point(&resolved_joint.orient.up, "the second child (default)")
    ));
    if let Some(capture) = capture {
        let given = given_params(context, ir);
        out.push_str(&rest_position(ir, index, capture, keep_zeros, &given));
    }
    out
}

/// A `param` (its type, default, and its value and where it came from on
/// the capture's rest pose) or a `let` (its value).
pub(super) fn value_hover(
    context: &Context<'_>,
    skeleton: &ast::Skeleton,
    decl: navigate::Declaration<'_>,
    capture: Option<&Path>,
    keep_zeros: bool,
) -> String {
    let param = match decl {
        navigate::Declaration::Let(binding) => {
            return format!(
                "**let** `{}` of `{}`\n\n```skel\nlet {} = {}\n```",
                binding.name.text,
                skeleton.name.text,
                binding.name.text,
                context.slice(binding.value.span)
            );
        }
        navigate::Declaration::Param(param) => param,
    };
    let default = param
        .default
        .as_ref()
        .map(|d| format!(" = {}", context.slice(d.span)))
        .unwrap_or_default();
    let mut out = format!(
        "**parameter** `{}` of `{}`\n\n```skel\nparam {}: {}{default}\n```",
        param.name.text,
        skeleton.name.text,
        param.name.text,
        param.ty.keyword()
    );
    if !param.docs.is_empty() {
        out.push_str(&format!("\n\n{}", param.docs.join("\n")));
    }
    let resolved = context
        .analysis
        .program
        .skeletons
        .iter()
        .find(|s| s.params.iter().any(|p| p.name == param.name.text));
    let Some(ir) = resolved else {
        return out;
    };
    let given = given_params(context, ir);
    if let Some(capture) = capture {
        out.push_str(&rest_value(
            ir,
            &param.name.text,
            capture,
            keep_zeros,
            &given,
        ));
        return out;
    }
    // No capture: the project file's value, or a default that uses no
    // point, is known; a default that uses points waits for a rest pose.
    let known = crate::eval::params::constant_values(ir, &given);
    let values: Vec<f64> = known.iter().map(|v| v.unwrap_or(f64::NAN)).collect();
    let used = crate::eval::params::used(ir, &given, &values);
    let index = ir.params.iter().position(|p| p.name == param.name.text);
    let known_here = index.filter(|&i| known.get(i).copied().flatten().is_some());
    match known_here.and_then(|i| used.get(i)) {
        Some(used) => out.push_str(&format!(
            "\n\nvalue: {} ({})",
            used.value_text(),
            used.source_text()
        )),
        None if param.default.is_none() => out.push_str(
            "\n\nvalue: none given (`--param`, `--params FILE` or the project file's `[params]`)",
        ),
        None => out.push_str(
            "\n\nvalue: its default, evaluated on the rest pose (no capture to evaluate it on)",
        ),
    }
    out
}

/// The parameter values the project file gives skeleton `ir` (every
/// default where it gives none).
fn given_params(
    context: &Context<'_>,
    ir: &crate::resolve::ir::Skeleton,
) -> crate::eval::params::ParamValues {
    let analysis = context.analysis;
    analysis
        .program
        .skeletons
        .iter()
        .position(|s| std::ptr::eq(s, ir))
        .and_then(|i| analysis.params.get(i))
        .cloned()
        .unwrap_or_else(|| crate::eval::params::ParamValues::defaults(ir.params.len()))
}

/// The rest pose `skelc build` uses by default, or why there is none.
fn rest_pose(
    ir: &crate::resolve::ir::Skeleton,
    capture: &Path,
    keep_zeros: bool,
    params: &crate::eval::params::ParamValues,
) -> Result<crate::eval::PosedSkeleton, String> {
    let mut sources = crate::source::SourceMap::new();
    let file = crate::cli::inputs::open_capture(capture).map_err(|_| String::new())?;
    let name = capture.display().to_string();
    let (reader, _) =
        crate::cli::inputs::read_capture_header(&name, file, &mut sources, None, None)
            .map_err(|_| String::new())?;
    let reader = reader.keep_zeros(keep_zeros);
    let options = crate::eval::Options::default();
    let (posed, _) = crate::eval::evaluate(ir, reader, &mut sources, &options, params);
    posed.ok_or_else(|| {
        "\n\nrest pose: cannot be evaluated on the capture (see its diagnostics)".to_string()
    })
}

/// A parameter's value on the rest pose, with where it came from.
fn rest_value(
    ir: &crate::resolve::ir::Skeleton,
    name: &str,
    capture: &Path,
    keep_zeros: bool,
    params: &crate::eval::params::ParamValues,
) -> String {
    let posed = match rest_pose(ir, capture, keep_zeros, params) {
        Ok(posed) => posed,
        Err(why) => return why,
    };
    posed
        .params
        .iter()
        .find(|p| p.name == name)
        .map(|p| {
            format!(
                "\n\nvalue: {} ({}), on the rest pose, {}",
                p.value_text(),
                p.source_text(),
                posed.pose.describe()
            )
        })
        .unwrap_or_default()
}

/// The joint's position in the rest pose `skelc build` uses by default.
pub(super) fn rest_position(
    ir: &crate::resolve::ir::Skeleton,
    index: usize,
    capture: &Path,
    keep_zeros: bool,
    params: &crate::eval::params::ParamValues,
) -> String {
    let options = crate::eval::Options::default();
    let posed = match rest_pose(ir, capture, keep_zeros, params) {
        Ok(posed) => posed,
        Err(why) => return why,
    };
    let Some(joint) = posed.joints.get(index) else {
        return String::new();
    };
    let p = joint.position;
    format!(
        "\n\nrest pose, {}: ({:.2}, {:.2}, {:.2}) {} in Maya's axes",
        posed.pose.describe(),
        p.x,
        p.y,
        p.z,
        options.scene_unit.suffix()
    )
}

pub(super) fn marker_hover(
    name: &str,
    set: Option<&ast::MarkerSet>,
    capture: Option<&CaptureFacts>,
) -> String {
    let mut out = match set {
        Some(set) if set.markers.iter().any(|m| m.name.text == name) => {
            format!("**marker** `{name}` of the set `{}`", set.name.text)
        }
        // A name that is no joint and not in the set is what E0221 or
        // E0222 reports: said the same way, with the set's closest markers.
        Some(set) => {
            let mut unknown = format!(
                "**unknown name** `{name}`: neither a joint nor a marker of the set `{}`",
                set.name.text
            );
            let markers = set.markers.iter().map(|m| m.name.text.as_str());
            let close = crate::resolve::suggest::suggest(name, markers);
            if let Some(help) = crate::resolve::suggest::did_you_mean(&close) {
                unknown.push_str(&format!("\n\n{help}"));
            }
            unknown
        }
        None => format!("**marker** `{name}` (the skeleton has no marker set)"),
    };
    if let Some(capture) = capture {
        let file = capture.path.display();
        match capture.header.marker_index(name) {
            Some(i) => {
                let frames = capture.summary.frames;
                let missing = capture.summary.missing.get(i).copied().unwrap_or(0);
                out.push_str(&format!(
                    "\n\ncapture `{file}`: column {} of {}; present in {} of {}",
                    i + 1,
                    capture.header.markers.len(),
                    frames.saturating_sub(missing),
                    crate::diagnostics::words::count(frames, "frame")
                ));
                match capture.summary.gaps.get(i).filter(|g| g.frames() > 0) {
                    Some(gaps) => out.push_str(&format!(
                        "; gaps: {} ({})",
                        gaps.describe_runs(),
                        gaps.describe_encodings()
                    )),
                    None => out.push_str("; no gaps"),
                }
            }
            None => out.push_str(&format!("\n\ncapture `{file}`: no such marker")),
        }
    }
    out
}
