//! Vicon subject (`.vsk`) and labelling-template (`.vst`) skeletons: the
//! `KinematicModel`'s `Skeleton` (nested `Segment`s are the tree) and its
//! `MarkerSet/Markers/Marker`s, attached to segments by `Marker@SEGMENT`
//! (Nexus 1.x, Blade) or by `TargetSet/Targets/*@MARKER @SEGMENT` (Nexus 2).

use std::collections::HashMap;

use glam::{DMat3, DVec3};

use super::geometry::{helical, Transform};
use super::{
    attribute_span, child, children, element_span, missing, nameless, Marker, Model, Segment,
    SegmentJoint, Unknown,
};
use crate::diagnostics::{codes, Diagnostic};
use crate::source::FileId;

type Node<'a, 'i> = roxmltree::Node<'a, 'i>;

/// Reads the model of a `KinematicModel` document; `None` when an error
/// leaves no model.
pub fn read(
    file: FileId,
    document: &roxmltree::Document,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<Model> {
    let root = document.root_element();
    let mut model = Model {
        description: match (root.attribute("MODEL"), root.attribute("VERSION")) {
            (Some(m), Some(v)) => format!("the Vicon model `{m}` (VERSION {v})"),
            (None, Some(v)) => format!("a Vicon model (VERSION {v})"),
            (Some(m), None) => format!("the Vicon model `{m}`"),
            (None, None) => "a Vicon model".to_string(),
        },
        segment_word: "segment",
        up: Some(crate::syntax::ast::Axis::Z),
        ..Model::default()
    };
    model.params = super::params::static_parameters(file, root);
    let Some(skeleton) = child(root, "Skeleton") else {
        diagnostics.push(missing(
            file,
            root,
            "`Skeleton` element",
            "a Vicon model holds its segment tree in `<Skeleton>`: export the subject again",
        ));
        return None;
    };
    let parameters = Parameters::of(root);
    for segment in children(skeleton, "Segment") {
        segments(file, segment, None, 1, &parameters, &mut model, diagnostics);
    }
    let Some(markerset) = child(root, "MarkerSet") else {
        diagnostics.push(missing(
            file,
            root,
            "`MarkerSet` element",
            "a Vicon model lists its markers in `<MarkerSet><Markers>`: export the subject again",
        ));
        return None;
    };
    model.markerset_span = Some(element_span(file, markerset));
    for marker in child(markerset, "Markers")
        .into_iter()
        .flat_map(|m| children(m, "Marker"))
    {
        let Some(name) = marker
            .attribute("NAME")
            .map(str::trim)
            .filter(|n| !n.is_empty())
        else {
            diagnostics.push(nameless(file, marker, "marker", "NAME"));
            continue;
        };
        let optional = match marker.attribute("STATUS").map(str::trim) {
            None | Some("required") => None,
            Some("optional") => Some("optional".to_string()),
            Some(other) => Some(format!("optional (STATUS \"{other}\")")),
        };
        let segment = marker.attribute("SEGMENT").map(|s| {
            (
                s.trim().to_string(),
                attribute_span(file, marker, "SEGMENT"),
            )
        });
        model.markers.push(Marker {
            name: name.to_string(),
            span: attribute_span(file, marker, "NAME"),
            optional,
            segment,
            position: marker
                .attribute("POSITION")
                .and_then(|p| parameters.vector(p)),
        });
    }
    // Nexus 2: the segment is on the marker's target.
    let targets = child(root, "TargetSet").and_then(|t| child(t, "Targets"));
    for target in targets
        .into_iter()
        .flat_map(|t| t.children().filter(Node::is_element))
    {
        let (Some(name), Some(segment)) = (target.attribute("MARKER"), target.attribute("SEGMENT"))
        else {
            continue;
        };
        if let Some(marker) = model
            .markers
            .iter_mut()
            .find(|m| m.name == name.trim() && m.segment.is_none())
        {
            marker.segment = Some((
                segment.trim().to_string(),
                attribute_span(file, target, "SEGMENT"),
            ));
            marker.position = target
                .attribute("POSITION")
                .and_then(|p| parameters.vector(p));
        }
    }
    Some(model)
}

fn segments(
    file: FileId,
    node: Node,
    parent: Option<usize>,
    depth: usize,
    parameters: &Parameters,
    model: &mut Model,
    diagnostics: &mut Vec<Diagnostic>,
) {
    if depth > super::MAX_DEPTH {
        diagnostics.push(
            Diagnostic::new(
                &codes::MODEL_NESTING_TOO_DEEP,
                format!("segments nest more than {} deep", super::MAX_DEPTH),
            )
            .with_primary(element_span(file, node), "too deep")
            .with_help("check that this is the model you meant to import"),
        );
        return;
    }
    let Some(name) = node
        .attribute("NAME")
        .map(str::trim)
        .filter(|n| !n.is_empty())
    else {
        diagnostics.push(nameless(file, node, "segment", "NAME"));
        return;
    };
    let index = model.segments.len();
    model.segments.push(Segment {
        name: name.to_string(),
        span: attribute_span(file, node, "NAME"),
        parent,
        joint: joint_geometry(node, parameters),
    });
    for segment in children(node, "Segment") {
        segments(
            file,
            segment,
            Some(index),
            depth + 1,
            parameters,
            model,
            diagnostics,
        );
        if diagnostics
            .iter()
            .any(|d| std::ptr::eq(d.code, &codes::MODEL_NESTING_TOO_DEEP))
        {
            return;
        }
    }
}

/// The values of the file's `Parameter`s and `StaticParameter`s, by name,
/// that positions and orientations may name (`PRE-POSITION="HeadOx HeadOy
/// HeadOz"`, `POSITION="0 -UpperLegLength 0"`).
#[derive(Debug, Default)]
pub struct Parameters {
    values: HashMap<String, f64>,
}

impl Parameters {
    fn of(root: Node) -> Parameters {
        let values = child(root, "Parameters")
            .into_iter()
            .flat_map(|p| p.children().filter(Node::is_element))
            .filter(|p| matches!(p.tag_name().name(), "Parameter" | "StaticParameter"))
            .filter_map(|p| {
                let name = p.attribute("NAME")?.trim();
                let value = p.attribute("VALUE")?.trim().parse::<f64>().ok()?;
                value.is_finite().then(|| (name.to_string(), value))
            })
            .collect();
        Parameters { values }
    }

    /// One number of a position: a literal, or a parameter's name with an
    /// optional sign (`-HipWidth`), perhaps in single quotes.
    fn number(&self, token: &str) -> Option<f64> {
        if let Ok(value) = token.parse::<f64>() {
            return value.is_finite().then_some(value);
        }
        let (sign, name) = signed_name(token);
        self.values.get(name).map(|v| sign * v)
    }

    /// Three numbers (`"0 HipWidth 0"`), or `None` when one is not a number
    /// or a parameter with a value.
    pub fn vector(&self, text: &str) -> Option<DVec3> {
        let numbers: Vec<f64> = text
            .split_whitespace()
            .map(|t| self.number(t))
            .collect::<Option<_>>()?;
        match numbers[..] {
            [x, y, z] => Some(DVec3::new(x, y, z)),
            _ => None,
        }
    }

    /// Three numbers of which some are parameters without a value (a
    /// plain name, perhaps with a sign): the numbers with 0 for those, and
    /// those. `None` when a token is neither.
    fn with_unknowns(&self, text: &str) -> Option<(DVec3, Vec<Unknown>)> {
        let tokens: Vec<&str> = text.split_whitespace().collect();
        if tokens.len() != 3 {
            return None;
        }
        let mut known = DVec3::ZERO;
        let mut unknowns = Vec::new();
        for (axis, token) in tokens.into_iter().enumerate() {
            if let Some(value) = self.number(token) {
                known[axis] = value;
                continue;
            }
            let (sign, name) = signed_name(token);
            if !crate::syntax::is_plain_name(name) {
                return None;
            }
            unknowns.push(Unknown {
                axis,
                sign,
                parameter: name.to_string(),
            });
        }
        Some((known, unknowns))
    }

    /// Any count of numbers (a joint's `MEAN`).
    fn numbers(&self, text: &str) -> Option<Vec<f64>> {
        text.split_whitespace().map(|t| self.number(t)).collect()
    }
}

/// A parameter's name in a position, with its sign: `-HipWidth`, and in
/// Nexus 2 templates `'L_Femur_LKAX_x'` in single quotes.
fn signed_name(token: &str) -> (f64, &str) {
    let (sign, name) = match token.strip_prefix('-') {
        Some(name) => (-1.0, name),
        None => (1.0, token.strip_prefix('+').unwrap_or(token)),
    };
    let name = name
        .strip_prefix('\'')
        .and_then(|n| n.strip_suffix('\''))
        .unwrap_or(name);
    (sign, name)
}

/// The segment's joint: its element (`JointBall`, `JointFree`, ...; the
/// first child element named `Joint*` other than a template), placed by
/// its `PRE-POSITION` in the parent (Nexus 1.x and Blade: the segment's
/// own `POSITION`) and by its `POST-POSITION` (or `INVERSE-POST-POSITION`)
/// in the segment. Only a free joint translates.
fn joint_geometry(segment: Node, parameters: &Parameters) -> Option<SegmentJoint> {
    let joint = segment.children().find(|c| {
        c.is_element()
            && c.tag_name().name().starts_with("Joint")
            && c.tag_name().name() != "JointTemplate"
    })?;
    let kind = joint.tag_name().name();
    let either = |on_joint: &str, on_segment: &str| {
        joint
            .attribute(on_joint)
            .or_else(|| segment.attribute(on_segment))
    };
    let pre_position =
        either("PRE-POSITION", "POSITION").map_or(Some(DVec3::ZERO), |p| parameters.vector(p));
    let pre_orientation = either("PRE-ORIENTATION", "ORIENTATION")
        .map_or(Some(DVec3::ZERO), |p| parameters.vector(p));
    let vector = |name: &str| joint.attribute(name).map(|p| parameters.vector(p));
    let post_orientation = match (
        vector("POST-ORIENTATION"),
        vector("INVERSE-POST-ORIENTATION"),
    ) {
        (Some(post), _) => post.map(helical),
        (None, Some(inverse)) => inverse.map(|v| helical(v).transpose()),
        (None, None) => Some(DMat3::IDENTITY),
    };
    // The segment in the frame after the joint's own motion.
    let post = match (vector("POST-POSITION"), vector("INVERSE-POST-POSITION")) {
        (Some(position), _) => position
            .zip(post_orientation)
            .map(|(p, r)| Transform::new(r, p)),
        (None, Some(inverse)) => inverse
            .zip(post_orientation)
            .map(|(p, r)| Transform::new(r, -(r * p))),
        (None, None) => post_orientation.map(|r| Transform::new(r, DVec3::ZERO)),
    };
    let moves = match kind {
        "JointBall" | "JointHinge" | "JointHardySpicer" | "JointUniversal" | "JointDummy" => None,
        "JointFree" => Some("a free joint translates".to_string()),
        other => Some(format!("a `{other}` may translate")),
    };
    let motion = post.and_then(|_| rest_motion(joint, parameters));
    let rest = match (pre_position, pre_orientation, motion, post) {
        (Some(p), Some(o), Some(motion), Some(post)) => {
            Some(Transform::new(helical(o), p).then(&motion).then(&post))
        }
        _ => None,
    };
    let in_parent_unknown = either("PRE-POSITION", "POSITION")
        .filter(|_| pre_position.is_none() && moves.is_none())
        .and_then(|p| parameters.with_unknowns(p));
    Some(SegmentJoint {
        name: joint.attribute("NAME").unwrap_or("").trim().to_string(),
        in_child: post.map(|post| post.inverse().translation),
        in_parent: pre_position.filter(|_| moves.is_none()),
        in_parent_default: rest
            .zip(post)
            .map(|(rest, post)| rest.apply(post.inverse().translation)),
        in_parent_unknown,
        moves,
        rest,
    })
}

/// The joint's own motion at its template's mean (the rest pose): a ball's
/// helical vector, a hinge's angle about its `AXIS`, a Hardy-Spicer's two
/// angles about its `AXIS-PAIR`, a free joint's helical vector and
/// translation (translation first, in the joint's frame).
fn rest_motion(joint: Node, parameters: &Parameters) -> Option<Transform> {
    let mean = child(joint, "JointTemplate")
        .and_then(|t| t.attribute("MEAN"))
        .or_else(|| joint.attribute("MEAN"))
        .map_or(Some(Vec::new()), |m| parameters.numbers(m))?;
    let axis = |text: Option<&str>, default: DVec3| -> Option<Vec<DVec3>> {
        let numbers = text.map_or(Some(vec![default.x, default.y, default.z]), |t| {
            parameters.numbers(t)
        })?;
        let axes: Vec<DVec3> = numbers
            .chunks(3)
            .map(|c| DVec3::new(c[0], *c.get(1)?, *c.get(2)?).try_normalize())
            .collect::<Option<_>>()?;
        Some(axes)
    };
    let angle = |i: usize| mean.get(i).copied().unwrap_or(0.0);
    Some(match joint.tag_name().name() {
        "JointBall" => Transform::new(
            helical(DVec3::new(angle(0), angle(1), angle(2))),
            DVec3::ZERO,
        ),
        "JointHinge" => {
            let axes = axis(joint.attribute("AXIS"), DVec3::X)?;
            Transform::new(
                DMat3::from_axis_angle(*axes.first()?, angle(0)),
                DVec3::ZERO,
            )
        }
        "JointHardySpicer" | "JointUniversal" => {
            let axes = axis(joint.attribute("AXIS-PAIR"), DVec3::ZERO)?;
            let (first, second) = (*axes.first()?, *axes.get(1)?);
            Transform::new(
                DMat3::from_axis_angle(first, angle(0)) * DMat3::from_axis_angle(second, angle(1)),
                DVec3::ZERO,
            )
        }
        "JointFree" => Transform::new(DMat3::IDENTITY, DVec3::new(angle(3), angle(4), angle(5)))
            .then(&Transform::new(
                helical(DVec3::new(angle(0), angle(1), angle(2))),
                DVec3::ZERO,
            )),
        _ => Transform::IDENTITY,
    })
}
