//! The model importers: Vicon subject and template skeletons (`.vsk`,
//! `.vst`, [`vsk`]) and OpenSim models (`.osim`, [`osim`]), read with
//! roxmltree under the XML front end's rules (no DTD, bounded size) into a
//! [`Model`]: the marker list and the segment tree. [`Model::into_ast`]
//! turns it into the [`ast::File`] of a starter `.skel` (a `markerset` and
//! one joint per segment) that `skelc import` prints with the formatter.
//!
//! Spans point at the elements of the model file, so that a later stage's
//! diagnostic about a joint or a marker shows where it came from.

pub mod centres;
mod chain;
pub mod decode;
mod frames;
pub mod geometry;
pub mod osim;
pub mod params;
pub mod vsk;

use std::collections::{HashMap, HashSet};

use glam::DVec3;

use crate::capture::TrcHeader;
use crate::diagnostics::{codes, Diagnostic};
use crate::resolve::suggest;
use crate::source::{FileId, Span};
use crate::syntax::{self, ast};

/// How deep a segment tree may be (the XML front end's limit).
pub const MAX_DEPTH: usize = crate::xml::MAX_DEPTH;

/// The model formats, recognised by the root element.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A Vicon `KinematicModel` (`.vsk`, `.vst`).
    Vicon,
    /// An `OpenSimDocument` (`.osim`).
    OpenSim,
}

/// Recognises a model file by the name of its root element (skipping the
/// XML declaration, comments and any `<!DOCTYPE`, which the reader then
/// refuses). `None` for any other file.
pub fn detect(text: &str) -> Option<Kind> {
    let mut rest = text.strip_prefix('\u{feff}').unwrap_or(text);
    loop {
        rest = rest.trim_start();
        if let Some(after) = rest.strip_prefix("<?") {
            rest = &after[after.find("?>")? + 2..];
        } else if let Some(after) = rest.strip_prefix("<!--") {
            rest = &after[after.find("-->")? + 3..];
        } else if let Some(after) = rest.strip_prefix("<!") {
            rest = &after[after.find('>')? + 1..];
        } else {
            let after = rest.strip_prefix('<')?;
            let end = after
                .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
                .unwrap_or(after.len());
            return match &after[..end] {
                "KinematicModel" => Some(Kind::Vicon),
                "OpenSimDocument" => Some(Kind::OpenSim),
                _ => None,
            };
        }
    }
}

/// Reads a model file of either kind. `stem` (the file name without its
/// extension) names the skeleton and its marker set. The tree is `None`
/// when an error left nothing to write.
pub fn parse(file: FileId, text: &str, stem: &str) -> (Option<ast::File>, Vec<Diagnostic>) {
    parse_against(file, text, stem, None)
}

/// Like [`parse`], against the capture the skeleton is for (`skelc import
/// --trc`): every rule is drawn only from the model's markers that the
/// capture has (once), and the `.skel` names the markers left out.
pub fn parse_against(
    file: FileId,
    text: &str,
    stem: &str,
    capture: Option<Capture>,
) -> (Option<ast::File>, Vec<Diagnostic>) {
    let (model, mut diagnostics) = read(file, text);
    let Some(model) = model else {
        return (None, diagnostics);
    };
    let ast = model.into_ast(file, stem, capture, &mut diagnostics);
    if diagnostics.iter().any(Diagnostic::is_error) {
        return (None, diagnostics);
    }
    (ast, diagnostics)
}

/// Reads a model file of either kind into its [`Model`] (markers, segment
/// tree and geometry); `None` when an error leaves no model.
pub fn read(file: FileId, text: &str) -> (Option<Model>, Vec<Diagnostic>) {
    let mut diagnostics = Vec::new();
    let document = match crate::xml::document(file, text) {
        Ok(document) => document,
        Err(diagnostic) => return (None, vec![diagnostic]),
    };
    let model = match detect(text) {
        Some(Kind::Vicon) => vsk::read(file, &document, &mut diagnostics),
        Some(Kind::OpenSim) => osim::read(file, &document, &mut diagnostics),
        None => {
            let root = document.root_element();
            diagnostics.push(
                Diagnostic::new(
                    &codes::NOT_A_MODEL,
                    format!(
                        "the root element `{}` is not a Vicon or OpenSim model",
                        root.tag_name().name()
                    ),
                )
                .with_primary(element_span(file, root), "root element")
                .with_help("a `.vsk`/`.vst` has the root element `KinematicModel`, an `.osim` `OpenSimDocument`"),
            );
            None
        }
    };
    (model, diagnostics)
}

/// The capture a model is imported against: its header's markers decide
/// which of the model's markers the rules use.
#[derive(Debug, Clone, Copy)]
pub struct Capture<'a> {
    /// The capture's file name as the `.skel`'s comments give it (no
    /// folder, so the output does not depend on where it was run).
    pub name: &'a str,
    pub header: &'a TrcHeader,
}

/// Why a marker of the model cannot be used with the capture.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LeftOut {
    /// The capture has no point of that name.
    Absent,
    /// The capture has two points (or more) of that name (C3D), so a
    /// rule using it would be ambiguous (E0314).
    Repeated,
}

/// A marker of the model, in file order.
#[derive(Debug, Clone)]
pub struct Marker {
    pub name: String,
    /// The marker's element.
    pub span: Span,
    /// Why it is optional (a comment above it), when it is.
    pub optional: Option<String>,
    /// The segment it is attached to and where that is said.
    pub segment: Option<(String, Span)>,
    /// Where it sits in its segment's frame (mm), when the model says.
    pub position: Option<DVec3>,
}

/// A segment (Vicon) or body (OpenSim).
#[derive(Debug, Clone)]
pub struct Segment {
    pub name: String,
    pub span: Span,
    /// The index of the parent segment; `None` for a root.
    pub parent: Option<usize>,
    /// The joint that attaches it to its parent (or to the world), where
    /// the model places it.
    pub joint: Option<SegmentJoint>,
}

/// A segment's joint as the model places it. Its centre is the origin of
/// the joint's child frame: fixed in the segment, and fixed in the parent
/// too when the joint only turns.
#[derive(Debug, Clone, Default)]
pub struct SegmentJoint {
    /// The joint's name in the model (`hip_r`, `Pelvis_LeftFemur`).
    pub name: String,
    /// The centre in the segment's own frame (mm).
    pub in_child: Option<DVec3>,
    /// The centre in the parent segment's frame (mm), where it is fixed
    /// there.
    pub in_parent: Option<DVec3>,
    /// The centre in the parent's frame at the model's default pose (the
    /// same as `in_parent` for a joint that only turns), where the model
    /// says: a starting point for a joint that translates.
    pub in_parent_default: Option<DVec3>,
    /// The centre in the parent's frame when it names parameters the file
    /// gives no value (a Vicon template's `PRE-POSITION="0 0 -FemurLength"`):
    /// the numbers, with 0 for each unknown, and the unknowns.
    pub in_parent_unknown: Option<(DVec3, Vec<Unknown>)>,
    /// Why the centre moves in the parent (a comment's words), when it does.
    pub moves: Option<String>,
    /// The segment's frame in its parent's at the model's rest pose (Vicon:
    /// every joint at its template's mean), where the model says.
    pub rest: Option<geometry::Transform>,
}

/// A coordinate that is a parameter without a value: `sign * parameter`
/// on `axis` (0, 1, 2 for x, y, z).
#[derive(Debug, Clone, PartialEq)]
pub struct Unknown {
    pub axis: usize,
    pub sign: f64,
    pub parameter: String,
}

/// Three numbers separated by white space (`"0 -0.42506489 0"`).
pub fn three_numbers(text: &str) -> Option<DVec3> {
    let mut numbers = text.split_whitespace().map(|t| t.parse::<f64>().ok());
    let v = DVec3::new(numbers.next()??, numbers.next()??, numbers.next()??);
    (numbers.next().is_none() && v.is_finite()).then_some(v)
}

/// What a model file holds for a skeleton: its markers and its segment
/// tree (segments in file order, parents before or after children).
#[derive(Debug, Clone, Default)]
pub struct Model {
    /// What the file is, for the `//!` line (e.g. `Vicon VSK (VERSION 2.5)`).
    pub description: String,
    pub markers: Vec<Marker>,
    pub segments: Vec<Segment>,
    /// The span of the file's marker set element (for E0527).
    pub markerset_span: Option<Span>,
    /// What the file calls a segment: `segment` (Vicon) or `body` (OpenSim).
    pub segment_word: &'static str,
    /// A Vicon subject's static parameters, written as `param` lines.
    pub params: Vec<params::StaticParameter>,
    /// The vertical axis of the format's world: OpenSim's Y, Vicon's Z.
    pub up: Option<ast::Axis>,
}

/// The span of an element's start tag name (`<Segment`).
pub fn element_span(file: FileId, node: roxmltree::Node) -> Span {
    let start = node.range().start;
    let name = node.tag_name().name().len();
    let prefix = node
        .tag_name()
        .namespace()
        .and_then(|ns| node.lookup_prefix(ns))
        .map_or(0, |p| p.len() + 1);
    Span::new(
        file,
        start..(start + 1 + prefix + name).min(node.range().end),
    )
}

/// The span of an attribute's value, else of the element.
pub fn attribute_span(file: FileId, node: roxmltree::Node, name: &str) -> Span {
    node.attribute_node(name)
        .map(|a| Span::new(file, a.range_value()))
        .unwrap_or_else(|| element_span(file, node))
}

/// The span of an element's text, trimmed, else of the element.
pub fn text_span(file: FileId, node: roxmltree::Node) -> Span {
    match node.first_child().filter(|c| c.is_text()) {
        Some(text) => {
            let range = text.range();
            let raw = text.text().unwrap_or("");
            let lead = raw.len() - raw.trim_start().len();
            let trimmed = raw.trim().len();
            if text.text().is_some_and(|t| t.len() == range.len()) {
                Span::new(file, range.start + lead..range.start + lead + trimmed)
            } else {
                Span::new(file, range)
            }
        }
        None => element_span(file, node),
    }
}

/// The first child element called `name`.
pub fn child<'a, 'i>(node: roxmltree::Node<'a, 'i>, name: &str) -> Option<roxmltree::Node<'a, 'i>> {
    node.children()
        .find(|c| c.is_element() && c.tag_name().name() == name)
}

/// The child elements called `name`.
pub fn children<'a, 'i: 'a>(
    node: roxmltree::Node<'a, 'i>,
    name: &'a str,
) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> + 'a {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == name)
}

/// The trimmed text of child element `name`, with its element.
pub fn child_text<'a, 'i>(
    node: roxmltree::Node<'a, 'i>,
    name: &str,
) -> Option<(String, roxmltree::Node<'a, 'i>)> {
    let element = child(node, name)?;
    let text = element.text().unwrap_or("").trim().to_string();
    Some((text, element))
}

/// A name as a valid Maya node name: letters, digits and `_`, not
/// starting with a digit.
pub fn maya_name(name: &str) -> String {
    let mut out: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    out
}

fn name(text: &str, span: Span) -> ast::Name {
    ast::Name {
        text: text.to_string(),
        span,
        quoted: !syntax::is_plain_name(text),
    }
}

fn comment(text: String, span: Span) -> ast::Comment {
    ast::Comment {
        text: format!("// {text}"),
        span,
        trailing: false,
    }
}

impl Model {
    /// The starter `.skel`: a marker set of every marker (file order) and
    /// a skeleton with one joint per segment. Reports markers on unknown
    /// segments, duplicate markers and a model without markers.
    pub fn into_ast(
        self,
        file: FileId,
        stem: &str,
        capture: Option<Capture>,
        diagnostics: &mut Vec<Diagnostic>,
    ) -> Option<ast::File> {
        let whole = Span::new(file, 0..0);
        // Markers: duplicates and their segments.
        let mut seen: HashMap<&str, Span> = HashMap::new();
        let segment_index: HashMap<&str, usize> = self
            .segments
            .iter()
            .enumerate()
            .map(|(i, s)| (s.name.as_str(), i))
            .collect();
        let segment_names: Vec<&str> = self.segments.iter().map(|s| s.name.as_str()).collect();
        let mut on_segment: Vec<Vec<&str>> = vec![Vec::new(); self.segments.len()];
        for marker in &self.markers {
            if let Some(first) = seen.get(marker.name.as_str()) {
                diagnostics.push(
                    Diagnostic::new(
                        &codes::MODEL_DUPLICATE_MARKER,
                        format!("marker `{}` is defined twice", marker.name),
                    )
                    .with_primary(marker.span, "defined again here")
                    .with_secondary(*first, "first defined here")
                    .with_help("rename or remove one of them"),
                );
                continue;
            }
            seen.insert(&marker.name, marker.span);
            let Some((segment, span)) = &marker.segment else {
                continue;
            };
            match segment_index.get(segment.as_str()) {
                Some(&i) => on_segment[i].push(&marker.name),
                None => {
                    let mut d = Diagnostic::new(
                        &codes::MODEL_MARKER_ON_UNKNOWN_SEGMENT,
                        format!(
                            "marker `{}` is attached to `{segment}`, which is not a {} of the model",
                            marker.name, self.segment_word
                        ),
                    )
                    .with_primary(*span, format!("no such {}", self.segment_word));
                    let close = suggest::suggest(segment, segment_names.iter().copied());
                    if let Some(help) = suggest::did_you_mean(&close) {
                        d = d.with_help(help);
                    } else if let [only] = segment_names.as_slice() {
                        d = d.with_help(format!(
                            "the only {} of the model is `{only}`",
                            self.segment_word
                        ));
                    } else if !segment_names.is_empty() && segment_names.len() <= 12 {
                        d = d.with_help(format!(
                            "the {}s of the model are {}",
                            self.segment_word,
                            suggest::list(&segment_names)
                        ));
                    }
                    diagnostics.push(d);
                }
            }
        }
        let named = self
            .markers
            .iter()
            .map(|m| (&m.name, m.span, "marker"))
            .chain(
                self.segments
                    .iter()
                    .map(|s| (&s.name, s.span, self.segment_word)),
            );
        for (text, span, what) in named {
            if text.len() > syntax::MAX_NAME_BYTES {
                diagnostics.push(crate::syntax::limits::too_long(
                    &format!("{what} name"),
                    text.len(),
                    syntax::MAX_NAME_BYTES,
                    span,
                ));
            }
        }
        if self.markers.is_empty() {
            diagnostics.push(
                Diagnostic::new(&codes::MODEL_WITHOUT_MARKERS, "the model has no markers")
                    .with_primary(self.markerset_span.unwrap_or(whole), "no marker in here")
                    .with_help("import the model with its marker set: every joint's rule is drawn from the markers of its segment"),
            );
        }
        // Against a capture, the markers it lacks (or repeats) are left
        // out of every rule, and the skeleton is built from the others.
        let left_out = match capture {
            Some(capture) if !self.markers.is_empty() => {
                let left_out = self.left_out(capture.header);
                if let Some(d) = self.report_left_out(capture, &left_out) {
                    diagnostics.push(d);
                }
                left_out
            }
            _ => HashMap::new(),
        };
        if diagnostics.iter().any(Diagnostic::is_error) {
            return None;
        }
        let mut left_on_segment: Vec<Vec<(&str, LeftOut)>> = vec![Vec::new(); self.segments.len()];
        for (names, left) in on_segment.iter_mut().zip(&mut left_on_segment) {
            names.retain(|m| match left_out.get(m) {
                Some(&why) => {
                    left.push((m, why));
                    false
                }
                None => true,
            });
        }
        let capture_name = capture.map(|c| c.name);

        // Joint names: Maya names, unique, not a marker's name.
        let mut taken: HashSet<String> = self.markers.iter().map(|m| m.name.clone()).collect();
        let mut joint_names = Vec::with_capacity(self.segments.len());
        for segment in &self.segments {
            let base = maya_name(&segment.name);
            let mut candidate = base.clone();
            let mut n = 2;
            while taken.contains(&candidate) {
                candidate = format!("{base}_{n}");
                n += 1;
            }
            taken.insert(candidate.clone());
            joint_names.push(candidate);
        }
        let mut kids: Vec<Vec<usize>> = vec![Vec::new(); self.segments.len()];
        let mut roots = Vec::new();
        for (i, segment) in self.segments.iter().enumerate() {
            match segment.parent {
                Some(p) => kids[p].push(i),
                None => roots.push(i),
            }
        }
        let all_markers: Vec<&str> = self
            .markers
            .iter()
            .map(|m| m.name.as_str())
            .filter(|m| !left_out.contains_key(m))
            .collect();
        let mut heights = vec![0; self.segments.len()];
        for i in 0..self.segments.len() {
            // Each segment raises its ancestors' heights (a tree without
            // loops: the readers refused those).
            let (mut at, mut height) = (i, 0);
            while let Some(p) = self.segments[at].parent {
                height += 1;
                heights[p] = heights[p].max(height);
                at = p;
            }
        }
        // The joints the markers determine, each in the frame of three
        // markers of one segment (one `let` per framing segment).
        let usable = |m: &Marker| !left_out.contains_key(m.name.as_str());
        let placed = centres::placements(&self, &usable);
        let at_default = centres::at_default_pose(&self, &usable, &placed);
        let framing: Vec<usize> = on_segment.iter().map(Vec::len).collect();
        let mut frame_names: Vec<Option<String>> = vec![None; self.segments.len()];
        for placement in placed.iter().chain(&at_default).flatten() {
            let s = placement.segment;
            if frame_names[s].is_none() {
                let mut base = format!("{}_frame", joint_names[s]);
                if base.len() + 8 > syntax::MAX_NAME_BYTES {
                    // A segment's name at the limit: the frame is numbered.
                    base = "frame".to_string();
                }
                let mut candidate = base.clone();
                let mut n = 2;
                while taken.contains(&candidate) {
                    candidate = format!("{base}_{n}");
                    n += 1;
                }
                taken.insert(candidate.clone());
                frame_names[s] = Some(candidate);
            }
        }
        let builder = Builder {
            placed: &placed,
            at_default: &at_default,
            frame_names: &frame_names,
            framing: &framing,
            model: &self,
            joint_names: &joint_names,
            kids: &kids,
            heights: &heights,
            on_segment: &on_segment,
            left_out: &left_on_segment,
            capture: capture_name,
            all_markers: &all_markers,
            extrapolates: std::cell::Cell::new(false),
            starting_points: std::cell::Cell::new(false),
        };
        let joints: Vec<ast::Statement> = roots
            .iter()
            .map(|&r| ast::Statement::Joint(builder.joint(r, None)))
            .collect();
        let mut body = Vec::new();
        if let Some(axis) = self.up {
            let format = if axis == ast::Axis::Y {
                "OpenSim"
            } else {
                "Vicon"
            };
            body.push(ast::Statement::Up {
                comments: vec![comment(
                    format!("{format}'s world is {} up", axis.letter()),
                    whole,
                )],
                axis: ast::UpAxis::Axis(axis),
                axis_span: whole,
                span: whole,
            });
        }
        if let Some((joint, partner)) = joint_names.iter().find_map(|j| {
            Some((
                j,
                crate::resolve::lints::partner(j).filter(|p| !joint_names.contains(p))?,
            ))
        }) {
            body.push(allow(
                "unpaired_joint",
                format!("the model has one side only: `{joint}` has no `{partner}`"),
                whole,
            ));
        }
        if builder.extrapolates.get() {
            body.push(allow(
                "lerp_fraction",
                "a segment without markers at the end of a chain is placed beyond its parent, along the parent's bone".to_string(),
                whole,
            ));
        }
        let lets: Vec<ast::Statement> = frame_names
            .iter()
            .enumerate()
            .filter_map(|(s, frame)| {
                let frame = frame.as_ref()?;
                let placement = placed
                    .iter()
                    .chain(&at_default)
                    .flatten()
                    .find(|p| p.segment == s)?;
                let markers = placement.markers.map(|m| self.markers[m].name.as_str());
                Some(frames::frame_let(
                    frame,
                    markers,
                    &self.segments[s].name,
                    whole,
                ))
            })
            .collect();
        let mut used = HashSet::new();
        for statement in lets.iter().chain(&joints) {
            statement_names(statement, &mut used);
        }
        if self
            .markers
            .iter()
            .any(|m| usable(m) && !used.contains(m.name.as_str()))
        {
            body.push(allow(
                "unused_marker",
                "a frame uses three markers of its segment; the segment's other markers stay in the set".to_string(),
                whole,
            ));
        }
        // The subject's measurements (its static parameters), then the
        // parameters the joints' placements need that they do not hold.
        body.extend(params::statements(file, &self.params, &taken));
        for placement in placed.iter().flatten() {
            for (parameter, _) in &placement.per_parameter {
                let declared = body
                    .iter()
                    .any(|s| matches!(s, ast::Statement::Param(p) if p.name.text == *parameter));
                if !declared {
                    body.push(frames::parameter(parameter, whole));
                }
            }
        }
        body.extend(lets);
        body.extend(joints);

        let skeleton_name = maya_name(stem);
        let markerset_name = format!("{skeleton_name}_markers");
        // A run of optional markers with the same status gets one comment
        // and a line of its own.
        // A marker left out for the capture is marked the same way.
        let status = |m: &Marker| -> Option<String> {
            let left = left_out.get(m.name.as_str()).map(|why| {
                let capture = capture_name.unwrap_or_default();
                match why {
                    LeftOut::Absent => format!("not in the capture `{capture}`: no rule uses them"),
                    LeftOut::Repeated => {
                        format!("twice in the capture `{capture}`: no rule uses them")
                    }
                }
            });
            match (&m.optional, left) {
                (Some(optional), Some(left)) => Some(format!("{optional}; {left}")),
                (optional, left) => left.or_else(|| optional.clone()),
            }
        };
        let mut previous: Option<String> = None;
        let markers = self
            .markers
            .iter()
            .map(|m| {
                let status = status(m);
                let starts_run = status != previous;
                let comments = match &status {
                    Some(why) if starts_run => vec![comment(why.clone(), m.span)],
                    _ => Vec::new(),
                };
                previous = status;
                ast::MarkerEntry {
                    comments,
                    name: name(&m.name, m.span),
                    starts_line: starts_run,
                }
            })
            .collect();
        let markerset = ast::MarkerSet {
            comments: Vec::new(),
            docs: vec![format!("The markers of `{stem}`, in the file's order.")],
            name: name(&markerset_name, whole),
            markers,
            closing_comments: Vec::new(),
            span: whole,
        };
        let skeleton = ast::Skeleton {
            comments: vec![comment(
                if builder.starting_points.get() {
                    "TODO: one joint per segment of the model; those marked TODO are starting points, to check against a capture".into()
                } else {
                    "one joint per segment of the model, each where the model puts it".into()
                },
                whole,
            )],
            docs: vec![format!("`{stem}`'s segment tree.")],
            name: name(&skeleton_name, whole),
            markerset: Some(name(&markerset_name, whole)),
            extends: None,
            body,
            closing_comments: Vec::new(),
            span: whole,
        };
        Some(ast::File {
            file,
            docs: vec![format!(
                "Imported from {} by `skelc import`.",
                self.description
            )],
            items: vec![
                ast::Item::MarkerSet(markerset),
                ast::Item::Skeleton(skeleton),
            ],
            trailing_comments: Vec::new(),
        })
    }
}

impl Model {
    /// The model's markers the capture of `header` cannot give a rule:
    /// absent from it, or the label of two of its points.
    /// The capture's points are matched as a build matches a rule's
    /// markers (`TrcHeader::columns_named`: behind the subject's prefix,
    /// without the copies of a repeated label that are always a gap).
    fn left_out(&self, header: &TrcHeader) -> HashMap<&str, LeftOut> {
        self.markers
            .iter()
            .filter_map(|m| match header.columns_named(&m.name).len() {
                1 => None,
                0 => Some((m.name.as_str(), LeftOut::Absent)),
                _ => Some((m.name.as_str(), LeftOut::Repeated)),
            })
            .collect()
    }

    /// E0529 when the capture has none of the model's markers (a capture
    /// of another protocol: nothing to build from), else W0313 naming the
    /// markers left out, labelled at their elements in the model.
    fn report_left_out(
        &self,
        capture: Capture,
        left_out: &HashMap<&str, LeftOut>,
    ) -> Option<Diagnostic> {
        let header = capture.header;
        let usable = self
            .markers
            .iter()
            .filter(|m| !left_out.contains_key(m.name.as_str()))
            .count();
        if usable == 0 {
            let mut d = Diagnostic::new(
                &codes::CAPTURE_SHARES_NO_MODEL_MARKER,
                format!(
                    "the capture `{}` has none of the model's {}",
                    header.file_name,
                    crate::diagnostics::words::count(self.markers.len(), "marker")
                ),
            )
            .with_primary(header.marker_row_span, "the capture's markers")
            .with_secondary(
                self.markerset_span.unwrap_or(self.markers[0].span),
                "the model's markers",
            );
            if let Some(label) = prefixed_label(header, &self.markers) {
                let prefix = &label[..=label.rfind(':').unwrap_or_default()];
                d = d.with_note(format!(
                    "the capture's labels carry the prefixes of several subjects, such as `{prefix}`; a rule names such a marker by its whole label (`\"{label}\"`)"
                ));
            }
            return Some(d.with_help(
                "import against a capture of the model's marker protocol, or without `--trc`",
            ));
        }
        let left: Vec<(&Marker, LeftOut)> = self
            .markers
            .iter()
            .filter_map(|m| left_out.get(m.name.as_str()).map(|&why| (m, why)))
            .collect();
        let (&(first, first_why), rest) = left.split_first()?;
        let label = |why: LeftOut| match why {
            LeftOut::Absent => "not in the capture",
            LeftOut::Repeated => "two points of the capture",
        };
        let names: Vec<&str> = left.iter().map(|(m, _)| m.name.as_str()).collect();
        let mut d = Diagnostic::new(
            &codes::MODEL_MARKERS_NOT_IN_CAPTURE,
            format!(
                "{} of the model {} not usable in the capture `{}`",
                crate::diagnostics::words::count(names.len(), "marker"),
                if names.len() == 1 { "is" } else { "are" },
                header.file_name
            ),
        )
        .with_primary(first.span, label(first_why));
        for &(marker, why) in rest {
            d = d.with_secondary(marker.span, label(why));
        }
        d = d.with_note(format!(
            "the rules use the other markers of each {}; the `.skel` names {} in comments",
            self.segment_word,
            suggest::list(&names)
        ));
        if left.iter().any(|&(_, why)| why == LeftOut::Repeated) {
            d = d
                .with_note("a label the capture gives two points cannot be used by a rule (E0314)");
        }
        Some(d.with_help(
            "to use every marker, import against a trial that has them all (the static trial)",
        ))
    }
}

/// The first label of the capture that is a model's marker behind a
/// subject prefix (`Justin:LFHD` for `LFHD`).
fn prefixed_label<'h>(header: &'h TrcHeader, markers: &[Marker]) -> Option<&'h str> {
    header.markers.iter().find_map(|column| {
        let (_, rest) = column.name.split_at(column.name.rfind(':')? + 1);
        markers
            .iter()
            .any(|m| m.name == rest)
            .then_some(column.name.as_str())
    })
}

/// Every name the rules of a statement (and its joint's children) use.
fn statement_names<'s>(statement: &'s ast::Statement, out: &mut HashSet<&'s str>) {
    fn joint<'j>(j: &'j ast::Joint, out: &mut HashSet<&'j str>) {
        frames::names_in(&j.rule, out);
        for child in &j.children {
            joint(child, out);
        }
    }
    match statement {
        ast::Statement::Joint(j) => joint(j, out),
        ast::Statement::Let(l) => frames::names_in(&l.value, out),
        _ => {}
    }
}

struct Builder<'m> {
    /// The joints the markers determine, and the frame of each framing
    /// segment.
    placed: &'m [Option<centres::Placement>],
    /// The starting point of each segment without markers whose joint
    /// translates: its place at the model's default pose.
    at_default: &'m [Option<centres::Placement>],
    frame_names: &'m [Option<String>],
    /// The count of each segment's usable markers.
    framing: &'m [usize],
    model: &'m Model,
    joint_names: &'m [String],
    kids: &'m [Vec<usize>],
    /// The height of each segment's subtree (a leaf's is 0): the child
    /// that continues a chain is the tallest.
    heights: &'m [usize],
    /// The markers of each segment that its rule may use.
    on_segment: &'m [Vec<&'m str>],
    /// The markers of each segment left out for the capture, and why.
    left_out: &'m [Vec<(&'m str, LeftOut)>],
    /// The capture's name, when imported against one.
    capture: Option<&'m str>,
    all_markers: &'m [&'m str],
    /// Whether a joint is placed beyond its parent by a `lerp` past 1.
    extrapolates: std::cell::Cell<bool>,
    /// Whether a joint is left at a starting point (a `// TODO`).
    starting_points: std::cell::Cell<bool>,
}

impl Builder<'_> {
    /// The markers of segment `i` and all segments below it.
    fn subtree_markers(&self, i: usize, out: &mut Vec<String>) {
        out.extend(self.on_segment[i].iter().map(|m| m.to_string()));
        for &k in &self.kids[i] {
            self.subtree_markers(k, out);
        }
    }

    fn joint(&self, i: usize, parent: Option<usize>) -> ast::Joint {
        let segment = &self.model.segments[i];
        let span = segment.span;
        let joint_name = &self.joint_names[i];
        let mut comments = Vec::new();
        if *joint_name != segment.name {
            let why = if maya_name(&segment.name) == *joint_name {
                "Maya names are letters, digits and `_`"
            } else {
                "the name is taken by a marker or another segment"
            };
            comments.push(comment(
                format!("segment `{}`, renamed: {why}", segment.name),
                span,
            ));
        }
        comments.extend(self.left_out_comments(i));
        if let Some(placement) = &self.placed[i] {
            let frame = self.frame_names[placement.segment]
                .as_deref()
                .unwrap_or_default();
            comments.push(comment(
                frames::placed_comment(self.model, i, placement),
                span,
            ));
            return self.finish(i, comments, frames::local_rule(frame, placement, span));
        }
        self.starting_points.set(true);
        if let Some(why) = frames::unframed_reason(self.model, i, self.framing) {
            comments.push(comment(why, span));
        }
        if let Some(placement) = &self.at_default[i] {
            let frame = self.frame_names[placement.segment]
                .as_deref()
                .unwrap_or_default();
            comments.push(comment(
                format!(
                    "TODO: a starting point: where the model puts `{}` in its default pose, in the frame of `{}`",
                    segment.name, self.model.segments[placement.segment].name
                ),
                span,
            ));
            return self.finish(i, comments, frames::local_rule(frame, placement, span));
        }
        let none = if self.left_out[i].is_empty() {
            "has no markers"
        } else {
            "has none of its markers in the capture"
        };
        let own = &self.on_segment[i];
        let (markers, todo): (Vec<String>, String) = match own.len() {
            1 => (
                vec![own[0].to_string()],
                format!(
                    "TODO: a starting point: the one marker of `{}`",
                    segment.name
                ),
            ),
            n if n > 1 => (
                own.iter().map(|m| m.to_string()).collect(),
                format!(
                    "TODO: a starting point: the average of the markers of `{}`",
                    segment.name
                ),
            ),
            _ => {
                let mut below = Vec::new();
                self.subtree_markers(i, &mut below);
                let nearest = self.nearest_with_markers(i);
                match (parent, nearest) {
                    // Between its parent and the nearest segment below
                    // with markers (whose rule needs only markers, so
                    // the rules never form a cycle).
                    (Some(p), Some(d)) => {
                        let comments_text = format!(
                            "TODO: a starting point: `{}` {none}; halfway between its parent and `{}`",
                            segment.name, self.model.segments[d].name
                        );
                        comments.push(comment(comments_text, span));
                        let rule = lerp(&self.joint_names[p], &self.joint_names[d], 0.5, span);
                        return self.finish(i, comments, rule);
                    }
                    (None, _) if !below.is_empty() => (
                        below,
                        format!("TODO: a starting point: `{}` {none}; the average of the markers below it", segment.name),
                    ),
                    (Some(p), None) => {
                        let (rule, why) = self.beyond(i, p, span);
                        comments.push(comment(
                            format!("TODO: a starting point: `{}` {none}; {why}", segment.name),
                            span,
                        ));
                        return self.finish(i, comments, rule);
                    }
                    (None, _) => (
                        self.all_markers.iter().map(|m| m.to_string()).collect(),
                        format!("TODO: a starting point: `{}` {none}; the average of all markers", segment.name),
                    ),
                }
            }
        };
        comments.push(comment(todo, span));
        let rule = rule(&markers, span);
        self.finish(i, comments, rule)
    }

    /// The comments naming the markers of segment `i` left out of its
    /// rule for the capture: one for the absent ones, one for the repeated.
    fn left_out_comments(&self, i: usize) -> Vec<ast::Comment> {
        let segment = &self.model.segments[i];
        let capture = self.capture.unwrap_or_default();
        [
            (LeftOut::Absent, "not in"),
            (LeftOut::Repeated, "the label of two points of"),
        ]
        .into_iter()
        .filter_map(|(kind, what)| {
            let names: Vec<&str> = self.left_out[i]
                .iter()
                .filter(|(_, why)| *why == kind)
                .map(|(m, _)| *m)
                .collect();
            let verb = match (names.len(), kind) {
                (0, _) => return None,
                (1, LeftOut::Absent) => "is",
                (_, LeftOut::Absent) => "are",
                (1, LeftOut::Repeated) => "is",
                (_, LeftOut::Repeated) => "are each",
            };
            Some(comment(
                format!(
                    "{} of `{}` {verb} {what} the capture `{capture}`: left out of the rule",
                    suggest::list(&names),
                    segment.name
                ),
                segment.span,
            ))
        })
        .collect()
    }

    /// The nearest segment below `i` (breadth first) with markers of its own.
    fn nearest_with_markers(&self, i: usize) -> Option<usize> {
        let mut queue: std::collections::VecDeque<usize> = self.kids[i].iter().copied().collect();
        while let Some(k) = queue.pop_front() {
            if !self.on_segment[k].is_empty() {
                return Some(k);
            }
            queue.extend(self.kids[k].iter().copied());
        }
        None
    }

    /// The joint of segment `i` with its rule and comments, and its children.
    fn finish(&self, i: usize, comments: Vec<ast::Comment>, rule: ast::Expr) -> ast::Joint {
        let span = self.model.segments[i].span;
        let joint_name = &self.joint_names[i];
        // The child that continues the chain comes first (it is the one
        // the segment aims at): a side branch such as a patella never
        // leads, nor a child the model puts on this very joint.
        let mut kids = self.kids[i].clone();
        kids.sort_by_key(|&k| (self.on_parent(k), std::cmp::Reverse(self.heights[k])));
        let orient = self.aim_past(i, &kids, span).map(Box::new);
        let children: Vec<ast::Joint> = kids.iter().map(|&k| self.joint(k, Some(i))).collect();
        ast::Joint {
            comments,
            docs: Vec::new(),
            name: name(joint_name, span),
            rule,
            under: None,
            orient,
            has_block: !children.is_empty(),
            children,
            closing_comments: Vec::new(),
            span,
        }
    }
}

/// `allow LINT` with a comment saying why.
fn allow(lint: &str, why: String, span: Span) -> ast::Statement {
    ast::Statement::Allow {
        comments: vec![comment(why, span)],
        lint: name(lint, span),
        span,
    }
}

/// `lerp(A, B, T)`: from joint `a` toward joint `b` by the fraction `t`.
fn lerp(a: &str, b: &str, t: f64, span: Span) -> ast::Expr {
    let arg = |kind: ast::ExprKind| ast::Arg {
        name: None,
        value: ast::Expr { kind, span },
        span,
    };
    ast::Expr {
        kind: ast::ExprKind::Call {
            function: name("lerp", span),
            args: vec![
                arg(ast::ExprKind::Name(name(a, span))),
                arg(ast::ExprKind::Name(name(b, span))),
                arg(ast::ExprKind::Number {
                    value: t,
                    text: format!("{t}"),
                }),
            ],
        },
        span,
    }
}

/// `M` for one name, `avg(M1, M2, ...)` for several.
fn rule(names: &[String], span: Span) -> ast::Expr {
    let expr = |n: &str| ast::Expr {
        kind: ast::ExprKind::Name(name(n, span)),
        span,
    };
    if let [one] = names {
        return expr(one);
    }
    ast::Expr {
        kind: ast::ExprKind::Call {
            function: name("avg", span),
            args: names
                .iter()
                .map(|n| ast::Arg {
                    name: None,
                    value: expr(n),
                    span,
                })
                .collect(),
        },
        span,
    }
}

/// Reports a missing element or attribute a model needs.
pub fn missing(file: FileId, at: roxmltree::Node, what: &str, help: &str) -> Diagnostic {
    Diagnostic::new(
        &codes::MODEL_ELEMENT_MISSING,
        format!("the model has no {what}"),
    )
    .with_primary(element_span(file, at), format!("no {what} in here"))
    .with_help(help.to_string())
}

/// Reports a nameless segment, body or marker.
pub fn nameless(file: FileId, at: roxmltree::Node, what: &str, attribute: &str) -> Diagnostic {
    Diagnostic::new(
        &codes::MODEL_NAME_MISSING,
        format!("this {what} has no name"),
    )
    .with_primary(element_span(file, at), format!("no `{attribute}`"))
    .with_help(format!("give it its name: `{attribute}=\"...\"`"))
}

#[cfg(test)]
mod tests {
    use super::{detect, maya_name, Kind};

    #[test]
    fn models_are_recognised_by_their_root_element() {
        let vsk = "\u{feff}<?xml version=\"1.0\"?>\r\n<!-- QuickCalibrate -->\n<KinematicModel VERSION=\"2.5\">";
        assert_eq!(detect(vsk), Some(Kind::Vicon));
        assert_eq!(
            detect("<OpenSimDocument Version=\"40000\">"),
            Some(Kind::OpenSim)
        );
        assert_eq!(
            detect("<!DOCTYPE x>\n<OpenSimDocument>"),
            Some(Kind::OpenSim)
        );
        assert_eq!(detect("<skeleton name=\"human\">"), None);
        assert_eq!(detect("<KinematicModelX/>"), None);
        assert_eq!(detect("<!-- never closed"), None);
        assert_eq!(detect(""), None);
    }

    #[test]
    fn names_become_maya_names() {
        assert_eq!(maya_name("LeftUpLeg"), "LeftUpLeg");
        assert_eq!(maya_name("R.ASIS"), "R_ASIS");
        assert_eq!(maya_name("Left Leg"), "Left_Leg");
        assert_eq!(maya_name("2nd"), "_2nd");
        assert_eq!(maya_name("é"), "_");
        assert_eq!(maya_name(""), "_");
    }
}
