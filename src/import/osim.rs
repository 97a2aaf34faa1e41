//! OpenSim models (`.osim`): the `Model`'s bodies (`BodySet`), the body
//! tree (4.x: the `JointSet`'s joints, parent and child frames resolved
//! through their `PhysicalOffsetFrame`s; 3.x and older: the `Joint` inside
//! each `Body`, naming its `parent_body`) and the `MarkerSet` (4.x:
//! `socket_parent_frame`; 3.x: `body`). The ground is the world, not a
//! joint: bodies attached to it are the skeleton's roots.

use std::collections::HashMap;

use glam::DVec3;

use super::geometry::euler_xyz_body_fixed;
use super::{
    child, child_text, children, element_span, missing, nameless, text_span, Marker, Model,
    Segment, SegmentJoint,
};
use crate::diagnostics::{codes, Diagnostic};
use crate::resolve::suggest;
use crate::source::{FileId, Span};

type Node<'a, 'i> = roxmltree::Node<'a, 'i>;

/// The last component of a frame path (`/bodyset/r_humerus`,
/// `../r_humerus`, `r_humerus`).
fn last_component(path: &str) -> &str {
    path.trim().rsplit('/').next().unwrap_or("").trim()
}

/// Reads the model of an `OpenSimDocument`; `None` when an error leaves
/// no model.
pub fn read(
    file: FileId,
    document: &roxmltree::Document,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Model> {
    let root = document.root_element();
    let Some(model_node) = child(root, "Model") else {
        diagnostics.push(missing(
            file,
            root,
            "`Model` element",
            "an OpenSim document holds one `<Model>`",
        ));
        return None;
    };
    let version = root.attribute("Version").unwrap_or("").trim();
    let model_name = model_node.attribute("name").unwrap_or("").trim();
    let mut model = Model {
        description: match (model_name, version) {
            ("", "") => "an OpenSim model".to_string(),
            ("", v) => format!("an OpenSim model (Version {v})"),
            (m, "") => format!("the OpenSim model `{m}`"),
            (m, v) => format!("the OpenSim model `{m}` (Version {v})"),
        },
        segment_word: "body",
        up: Some(crate::syntax::ast::Axis::Y),
        ..Model::default()
    };
    let Some(bodyset) = child(model_node, "BodySet") else {
        diagnostics.push(missing(
            file,
            model_node,
            "`BodySet` element",
            "an OpenSim model lists its bodies in `<BodySet><objects>`",
        ));
        return None;
    };
    let bodies: Vec<Node> = child(bodyset, "objects")
        .into_iter()
        .flat_map(|o| children(o, "Body"))
        .collect();
    let mut index: HashMap<String, usize> = HashMap::new();
    let mut body_nodes = Vec::new();
    for body in &bodies {
        let Some(name) = body
            .attribute("name")
            .map(str::trim)
            .filter(|n| !n.is_empty())
        else {
            diagnostics.push(nameless(file, *body, "body", "name"));
            continue;
        };
        // 3.x lists the ground as a body: it is the world, not a joint.
        if name == "ground" || index.contains_key(name) {
            continue;
        }
        index.insert(name.to_string(), model.segments.len());
        body_nodes.push(*body);
        model.segments.push(Segment {
            name: name.to_string(),
            span: super::attribute_span(file, *body, "name"),
            parent: None,
            joint: None,
        });
    }
    let names: Vec<String> = model.segments.iter().map(|s| s.name.clone()).collect();
    let unit = millimetres_per_unit(model_node);
    let mut geometry: Vec<Option<SegmentJoint>> = vec![None; model.segments.len()];
    // Each body's parent: (parent body or None for the ground, where said).
    let mut parents: Vec<Option<(Option<usize>, Span)>> = vec![None; model.segments.len()];
    let mut link = |joint: &str,
                    child_name: &str,
                    child_span: Span,
                    parent_name: &str,
                    parent_span: Span,
                    diagnostics: &mut Vec<Diagnostic>| {
        let lookup = |name: &str,
                      span: Span,
                      diagnostics: &mut Vec<Diagnostic>|
         -> Option<Option<usize>> {
            if name == "ground" {
                return Some(None);
            }
            match index.get(name) {
                Some(&i) => Some(Some(i)),
                None => {
                    let close = suggest::suggest(name, names.iter().map(String::as_str));
                    let mut d = Diagnostic::new(
                        &codes::MODEL_UNKNOWN_PARENT,
                        format!("joint `{joint}` names the body `{name}`, which the model does not have"),
                    )
                    .with_primary(span, "no such body");
                    if let Some(help) = suggest::did_you_mean(&close) {
                        d = d.with_help(help);
                    }
                    diagnostics.push(d);
                    None
                }
            }
        };
        let (Some(Some(c)), Some(p)) = (
            lookup(child_name, child_span, diagnostics),
            lookup(parent_name, parent_span, diagnostics),
        ) else {
            return;
        };
        if let Some((_, first)) = parents[c] {
            diagnostics.push(
                Diagnostic::new(
                    &codes::MODEL_BODY_CYCLE,
                    format!("body `{child_name}` has two parent joints"),
                )
                .with_primary(child_span, "attached again here")
                .with_secondary(first, "first attached here")
                .with_help("a skeleton is a tree: remove one of the joints"),
            );
            return;
        }
        parents[c] = Some((p, parent_span));
    };
    // 4.x: the JointSet.
    let joints = child(model_node, "JointSet").and_then(|j| child(j, "objects"));
    for joint in joints
        .into_iter()
        .flat_map(|o| o.children().filter(Node::is_element))
    {
        let (Some((parent, parent_node)), Some((child_frame, child_node))) = (
            child_text(joint, "socket_parent_frame"),
            child_text(joint, "socket_child_frame"),
        ) else {
            continue;
        };
        let (parent_body, parent_span) = frame_body(file, joint, &parent, parent_node);
        let (child_body, child_span) = frame_body(file, joint, &child_frame, child_node);
        let joint_name = joint.attribute("name").unwrap_or("").trim();
        if let Some(&c) = index.get(child_body.as_str()) {
            geometry[c] = Some(joint_geometry(
                joint,
                offset_frame(joint, &child_frame).0,
                offset_frame(joint, &parent),
                unit,
            ));
        }
        link(
            joint_name,
            &child_body,
            child_span,
            &parent_body,
            parent_span,
            diagnostics,
        );
    }
    // 3.x: the joint inside each body.
    for (i, body) in body_nodes.iter().enumerate() {
        let Some(joint) = child(*body, "Joint").and_then(|j| j.children().find(Node::is_element))
        else {
            continue;
        };
        let Some((parent, parent_node)) = child_text(joint, "parent_body") else {
            continue;
        };
        let name = names[i].clone();
        let joint_name = joint.attribute("name").unwrap_or("").trim();
        geometry[i] = Some(joint_geometry(
            joint,
            vector(joint, "location"),
            (
                vector(joint, "location_in_parent"),
                vector(joint, "orientation_in_parent"),
            ),
            unit,
        ));
        link(
            joint_name,
            &name,
            model.segments[i].span,
            &parent,
            text_span(file, parent_node),
            diagnostics,
        );
    }
    for (i, (parent, joint)) in parents.iter().zip(geometry).enumerate() {
        model.segments[i].parent = parent.and_then(|(p, _)| p);
        model.segments[i].joint = joint;
    }
    // A loop never reaches the ground; a chain deeper than the joints of
    // a skeleton may nest is refused before it is walked again.
    for i in 0..model.segments.len() {
        let mut at = i;
        let mut steps = 0;
        while let Some(p) = model.segments[at].parent {
            at = p;
            steps += 1;
            if at == i {
                diagnostics.push(
                    Diagnostic::new(
                        &codes::MODEL_BODY_CYCLE,
                        format!(
                            "the parents of body `{}` form a loop",
                            model.segments[i].name
                        ),
                    )
                    .with_primary(model.segments[i].span, "in a loop of bodies")
                    .with_help("a skeleton is a tree: remove one of the joints of the loop"),
                );
                return None;
            }
            if steps >= super::MAX_DEPTH {
                diagnostics.push(
                    Diagnostic::new(
                        &codes::MODEL_NESTING_TOO_DEEP,
                        format!("bodies nest more than {} deep", super::MAX_DEPTH),
                    )
                    .with_primary(model.segments[i].span, "too deep")
                    .with_help("check that this is the model you meant to import"),
                );
                return None;
            }
        }
    }
    if diagnostics.iter().any(Diagnostic::is_error) {
        return None;
    }

    let Some(markerset) = child(model_node, "MarkerSet") else {
        diagnostics.push(missing(
            file,
            model_node,
            "`MarkerSet` element",
            "import the model with its markers (OpenSim's scaled model of the subject)",
        ));
        return None;
    };
    model.markerset_span = Some(element_span(file, markerset));
    for marker in child(markerset, "objects")
        .into_iter()
        .flat_map(|o| children(o, "Marker"))
    {
        let Some(name) = marker
            .attribute("name")
            .map(str::trim)
            .filter(|n| !n.is_empty())
        else {
            diagnostics.push(nameless(file, marker, "marker", "name"));
            continue;
        };
        let segment = child_text(marker, "socket_parent_frame")
            .or_else(|| child_text(marker, "body"))
            .map(|(text, node)| (last_component(&text).to_string(), text_span(file, node)));
        model.markers.push(Marker {
            name: name.to_string(),
            span: super::attribute_span(file, marker, "name"),
            optional: None,
            segment,
            position: vector(marker, "location").map(|p| p * unit),
        });
    }
    Some(model)
}

/// The body a joint's frame is on: one of the joint's own
/// `PhysicalOffsetFrame`s (its `socket_parent`) or a body's path.
fn frame_body(file: FileId, joint: Node, frame: &str, node: Node) -> (String, Span) {
    let offset = child(joint, "frames").and_then(|frames| {
        frames
            .children()
            .filter(Node::is_element)
            .find(|f| f.attribute("name").map(str::trim) == Some(last_component(frame)))
    });
    if let Some((parent, parent_node)) = offset.and_then(|f| child_text(f, "socket_parent")) {
        return (
            last_component(&parent).to_string(),
            text_span(file, parent_node),
        );
    }
    (last_component(frame).to_string(), text_span(file, node))
}

/// Millimetres per unit of the model's lengths (`length_units`; OpenSim's
/// default is metres).
fn millimetres_per_unit(model: Node) -> f64 {
    match child_text(model, "length_units").map(|(text, _)| text.to_ascii_lowercase()) {
        Some(unit) if unit == "millimeters" || unit == "millimetres" || unit == "mm" => 1.0,
        Some(unit) if unit == "centimeters" || unit == "centimetres" || unit == "cm" => 10.0,
        _ => 1000.0,
    }
}

/// Three numbers, as a child element's text (`<location>0 -0.42 0</location>`).
fn vector(node: Node, name: &str) -> Option<DVec3> {
    let (text, _) = child_text(node, name)?;
    super::three_numbers(&text)
}

/// The translation and orientation of the joint's `PhysicalOffsetFrame`
/// that a socket names, or zero when the socket names a body itself (its
/// origin and axes).
fn offset_frame(joint: Node, frame: &str) -> (Option<DVec3>, Option<DVec3>) {
    let offset = child(joint, "frames").and_then(|frames| {
        frames
            .children()
            .filter(Node::is_element)
            .find(|f| f.attribute("name").map(str::trim) == Some(last_component(frame)))
    });
    match offset {
        Some(offset) => (
            vector(offset, "translation"),
            vector(offset, "orientation").or(Some(DVec3::ZERO)),
        ),
        None => (Some(DVec3::ZERO), Some(DVec3::ZERO)),
    }
}

/// Where a joint's centre is: the origin of its child frame, given in the
/// child body (`child`) and in the parent body (`parent`: its frame's
/// translation and orientation there), in the file's unit. The centre is
/// fixed in the parent only when the joint has no translation: a pin,
/// weld, ball, universal or gimbal joint, or a `CustomJoint` whose three
/// translations are the constant 0 (the gait models' knees translate with
/// the knee angle). Where it translates, its place in the parent at the
/// model's default pose is kept too, where its functions are linear.
fn joint_geometry(
    joint: Node,
    child: Option<DVec3>,
    parent: (Option<DVec3>, Option<DVec3>),
    unit: f64,
) -> SegmentJoint {
    let kind = joint.tag_name().name();
    let moves = match kind {
        "PinJoint" | "WeldJoint" | "BallJoint" | "UniversalJoint" | "GimbalJoint" => None,
        "CustomJoint" => custom_translation(joint),
        other => Some(format!("a `{other}` translates")),
    };
    let (origin, orientation) = parent;
    let at_default = match &moves {
        None => Some(DVec3::ZERO),
        Some(_) if kind == "CustomJoint" => default_translation(joint),
        Some(_) => None,
    };
    let in_parent_default =
        origin
            .zip(orientation)
            .zip(at_default)
            .map(|((origin, orientation), by)| {
                (origin + euler_xyz_body_fixed(orientation) * by) * unit
            });
    SegmentJoint {
        name: joint.attribute("name").unwrap_or("").trim().to_string(),
        in_child: child.map(|c| c * unit),
        in_parent: origin.filter(|_| moves.is_none()).map(|p| p * unit),
        in_parent_default,
        moves,
        rest: None,
        in_parent_unknown: None,
    }
}

/// The translation axes of a `CustomJoint`'s `SpatialTransform`, each with
/// its function element (3.x: inside `<function>`; 4.x: the element named
/// `function`).
fn translation_axes<'a, 'i>(joint: Node<'a, 'i>) -> Vec<(Node<'a, 'i>, Option<Node<'a, 'i>>)> {
    child(joint, "SpatialTransform")
        .into_iter()
        .flat_map(|s| children(s, "TransformAxis"))
        .filter(|a| {
            a.attribute("name")
                .is_some_and(|n| n.starts_with("translation"))
        })
        .map(|axis| (axis, function_of(axis)))
        .collect()
}

/// The function element of a transform axis or a `MultiplierFunction`.
fn function_of<'a, 'i>(node: Node<'a, 'i>) -> Option<Node<'a, 'i>> {
    child(node, "function")
        .and_then(|f| f.children().find(Node::is_element))
        .or_else(|| {
            node.children()
                .find(|c| c.is_element() && c.attribute("name") == Some("function"))
        })
}

/// A `CustomJoint`'s translation in its parent frame at its coordinates'
/// default values, where each translation's function is a `Constant`, a
/// `LinearFunction` or a `MultiplierFunction` of one (a spline gives none).
fn default_translation(joint: Node) -> Option<DVec3> {
    let defaults: std::collections::HashMap<&str, f64> = joint
        .descendants()
        .filter(|n| n.is_element() && n.tag_name().name() == "Coordinate")
        .filter_map(|c| {
            let value = child_text(c, "default_value")?.0.parse::<f64>().ok()?;
            Some((c.attribute("name")?.trim(), value))
        })
        .collect();
    let mut sum = DVec3::ZERO;
    for (axis, function) in translation_axes(joint) {
        let direction = vector(axis, "axis")?;
        let coordinate = child_text(axis, "coordinates")
            .map(|(names, _)| names)
            .filter(|n| !n.is_empty());
        let q = match &coordinate {
            Some(name) => Some(*defaults.get(name.as_str())?),
            None => None,
        };
        sum += direction * value_at(function?, q)?;
    }
    Some(sum)
}

/// An OpenSim function's value at `q` (its coordinate's value, `None`
/// without one), for the kinds that need no spline.
fn value_at(function: Node, q: Option<f64>) -> Option<f64> {
    let numbers = |name: &str| -> Option<Vec<f64>> {
        let (text, _) = child_text(function, name)?;
        text.split_whitespace().map(|t| t.parse().ok()).collect()
    };
    match function.tag_name().name() {
        "Constant" => numbers("value")?.first().copied(),
        "LinearFunction" => match numbers("coefficients")?[..] {
            [slope, intercept] => Some(slope * q? + intercept),
            _ => None,
        },
        "MultiplierFunction" => {
            Some(numbers("scale")?.first()? * value_at(function_of(function)?, q)?)
        }
        _ => None,
    }
}

/// Why a `CustomJoint`'s centre moves in its parent (its translations
/// follow coordinates, or are not the constant 0), or `None` when they
/// are all the constant 0.
fn custom_translation(joint: Node) -> Option<String> {
    let mut coordinates = Vec::new();
    let mut constant_offset = false;
    for (axis, function) in translation_axes(joint) {
        if function.is_some_and(is_zero) {
            continue;
        }
        match child_text(axis, "coordinates") {
            Some((names, _)) if !names.is_empty() => {
                for name in names.split_whitespace() {
                    if !coordinates.iter().any(|c| c == name) {
                        coordinates.push(name.to_string());
                    }
                }
            }
            _ => constant_offset = true,
        }
    }
    if !coordinates.is_empty() {
        let names: Vec<String> = coordinates.iter().map(|c| format!("`{c}`")).collect();
        return Some(format!("its translations follow {}", names.join(" and ")));
    }
    constant_offset.then(|| "it has a constant translation after its rotations".to_string())
}

/// Whether an OpenSim function is the constant 0 (a `Constant` of value
/// 0, or a `MultiplierFunction` of one, or by the scale 0).
fn is_zero(function: Node) -> bool {
    let number = |name: &str| {
        child_text(function, name).and_then(|(text, _)| text.trim().parse::<f64>().ok())
    };
    match function.tag_name().name() {
        "Constant" => number("value") == Some(0.0),
        "MultiplierFunction" => {
            number("scale") == Some(0.0) || function_of(function).is_some_and(is_zero)
        }
        _ => false,
    }
}
