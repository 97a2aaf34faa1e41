//! Vicon subject (`.vsk`) and labelling-template (`.vst`) skeletons: the
//! `KinematicModel`'s `Skeleton` (nested `Segment`s are the tree) and its
//! `MarkerSet/Markers/Marker`s, attached to segments by `Marker@SEGMENT`
//! (Nexus 1.x, Blade) or by `TargetSet/Targets/*@MARKER @SEGMENT` (Nexus 2).

use super::{
    attribute_span, child, children, element_span, missing, nameless, Marker, Model, Segment,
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
    for segment in children(skeleton, "Segment") {
        segments(file, segment, None, 1, &mut model, diagnostics);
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
        }
    }
    Some(model)
}

fn segments(
    file: FileId,
    node: Node,
    parent: Option<usize>,
    depth: usize,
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
    });
    for segment in children(node, "Segment") {
        segments(file, segment, Some(index), depth + 1, model, diagnostics);
        if diagnostics
            .iter()
            .any(|d| std::ptr::eq(d.code, &codes::MODEL_NESTING_TOO_DEEP))
        {
            return;
        }
    }
}
