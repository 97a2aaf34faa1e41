//! `--emit svg`: a picture of the built pose, for a rigger to review a
//! build before opening Maya.
//!
//! Orthographic views side by side (front and side, and top when asked),
//! bones as lines, joints as dots, the left side in [`LEFT_COLOUR`], the
//! right side in [`RIGHT_COLOUR`] and the joints without a side in
//! [`CENTRE_COLOUR`] (the side of a joint comes from its name, by the
//! conventions `unpaired_joint` knows: [`lints::side`]), the capture's
//! markers of the same frame as faint crosses, joint names when asked, a
//! scale bar in the scene unit, and a caption with the skeleton, the
//! capture and the frame. An animated build draws a strip: one column per
//! pose, one row per view.
//!
//! The views are the character's, not the lab's: its left is the mean
//! level direction from each right joint to its left partner, over the
//! pairs at the tops of the sided chains (hips, shoulders) when there are
//! such pairs, since the ends of the limbs swing with each step; its
//! up is the scene's up axis; its front is left x up (Maya's convention:
//! a character facing +Z has its left on +X). The **front** view looks at
//! the character's front, so its left side is on the right of the picture,
//! as when facing a person; the **side** view looks at its left side, so
//! it faces the left of the picture; the **top** view looks down on it
//! with its front toward the bottom of the picture, so its left is on the
//! right as in the front view. Without a mirror pair to tell the sides,
//! [`axes`] falls back to the scene's axes (left +X) and says why.
//!
//! Everything from an input (joint, marker, skeleton and file names)
//! passes through [`xml_text`]; numbers have two decimals, trailing zeros
//! dropped, so the same build gives the same bytes. The document is SVG
//! 1.1 (no CSS, no features of SVG 2).

use std::fmt::Write as _;

use glam::DVec3;

use super::animation::push_trimmed;
use super::names::xml_text;
use crate::eval::{MayaUp, PosedSkeleton};
use crate::resolve::lints::{self, Side};

/// The colour of the left side's bones and joints (vermillion, of the
/// Okabe-Ito palette, which colour-blind readers tell from the blue).
pub const LEFT_COLOUR: &str = "#d55e00";
/// The colour of the right side.
pub const RIGHT_COLOUR: &str = "#0072b2";
/// The colour of joints without a side (the spine, the head).
pub const CENTRE_COLOUR: &str = "#333333";
/// The colour of the capture's markers (drawn faint).
pub const MARKER_COLOUR: &str = "#8c8c8c";

/// The longest extent of the skeleton over every view, in pixels.
const TARGET_PX: f64 = 320.0;
/// Space around the drawing inside a view, in pixels.
const PAD: f64 = 20.0;
/// Extra room on both sides of a view for joint names.
const LABEL_ROOM: f64 = 64.0;
/// The height of a view's title.
const TITLE_H: f64 = 20.0;
/// Between views.
const GAP: f64 = 12.0;
/// Around the whole picture.
const MARGIN: f64 = 16.0;
/// The caption above the views and the scale bar below them.
const HEADER_H: f64 = 60.0;
const FOOTER_H: f64 = 44.0;
/// The narrowest picture (room for the scale bar and the legend).
const MIN_WIDTH: f64 = 520.0;
/// A rough width of one character of the 12 px caption, to widen the
/// picture for a long caption.
const CAPTION_CHAR_PX: f64 = 6.8;
/// The same for the 11 px title of a view.
const TITLE_CHAR_PX: f64 = 6.2;
/// The radius of a joint's dot and half the size of a marker's cross.
const JOINT_R: f64 = 3.5;
const CROSS: f64 = 3.0;

/// One view of the picture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum View {
    Front,
    Side,
    Top,
}

impl View {
    /// `front`, `side`, `top` (also the start of the views' ids).
    pub fn name(self) -> &'static str {
        match self {
            View::Front => "front",
            View::Side => "side",
            View::Top => "top",
        }
    }

    fn title(self) -> &'static str {
        match self {
            View::Front => "front",
            View::Side => "side, from the left",
            View::Top => "top, from above",
        }
    }
}

/// The character's own axes in the scene, unit vectors: `forward = left x
/// up`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes {
    pub left: DVec3,
    pub up: DVec3,
    pub forward: DVec3,
}

/// Why [`axes`] fell back to the scene's axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoFacing {
    /// No joint with a side has its mirror partner in the skeleton.
    NoPairs,
    /// The pairs give no level direction: each left joint is straight
    /// above or below its partner (or on it), or their directions cancel.
    NoLevelDirection,
}

/// The character's axes in `posed`'s pose, and why they are the scene's
/// when the pose cannot tell.
pub fn axes(posed: &PosedSkeleton) -> (Axes, Option<NoFacing>) {
    let up = match posed.space.maya_up {
        MayaUp::Y => DVec3::Y,
        MayaUp::Z => DVec3::Z,
    };
    // The mirror pairs (left, right), and among them the tops of the
    // sided chains (hips, shoulders: a sided joint on an unsided parent),
    // which follow the trunk; the ends of the limbs swing with each step.
    let sided = |j: usize| lints::side(&posed.joints[j].name);
    let is_top = |j: usize| posed.joints[j].parent.is_none_or(|p| sided(p).is_none());
    let pairs: Vec<(usize, usize)> = (0..posed.joints.len())
        .filter(|&j| sided(j) == Some(Side::Left))
        .filter_map(|j| {
            let partner = lints::partner(&posed.joints[j].name)?;
            let k = posed.joints.iter().position(|p| p.name == partner)?;
            Some((j, k))
        })
        .collect();
    let tops: Vec<(usize, usize)> = pairs
        .iter()
        .copied()
        .filter(|&(j, k)| is_top(j) && is_top(k))
        .collect();
    let used = if tops.is_empty() { &pairs } else { &tops };
    let mut sum = DVec3::ZERO;
    for &(j, k) in used {
        let across = posed.joints[j].position - posed.joints[k].position;
        let level = across - up * across.dot(up);
        if let Some(direction) = level.try_normalize() {
            sum += direction;
        }
    }
    let fallback = |why| {
        let left = DVec3::X;
        (
            Axes {
                left,
                up,
                forward: left.cross(up),
            },
            Some(why),
        )
    };
    if pairs.is_empty() {
        return fallback(NoFacing::NoPairs);
    }
    // A sum far shorter than one pair's direction: the pairs cancel.
    match sum.try_normalize().filter(|_| sum.length() > 1e-6) {
        Some(left) => (
            Axes {
                left,
                up,
                forward: left.cross(up),
            },
            None,
        ),
        None => fallback(NoFacing::NoLevelDirection),
    }
}

/// One pose to draw: a frame's joint positions (in the order of
/// [`PosedSkeleton::joints`], scene units and axes) and the capture's
/// markers present in it.
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    /// `frame 30`, `the mean of frames 1..100`: the title of its views.
    pub label: String,
    pub joints: Vec<DVec3>,
    pub markers: Vec<(String, DVec3)>,
}

/// What to draw.
#[derive(Debug, Clone)]
pub struct Picture<'a> {
    /// The names, the tree, the skeleton and its files, the unit.
    pub posed: &'a PosedSkeleton,
    /// The pose or the strip in words, for the caption.
    pub caption: String,
    /// One pose, or the strip's.
    pub poses: Vec<Pose>,
    pub axes: Axes,
    /// The views, in order (at least one).
    pub views: Vec<View>,
    pub labels: bool,
    /// A strip: one column per pose and one row per view (otherwise the
    /// views of the one pose side by side).
    pub strip: bool,
}

/// How a view projects the scene: screen right, screen up and the
/// direction toward the viewer.
struct Projection {
    right: DVec3,
    up: DVec3,
    toward: DVec3,
    /// Whether the screen's vertical is measured from the root (the top
    /// view) rather than from the scene's floor.
    up_from_root: bool,
}

fn projection(view: View, axes: &Axes) -> Projection {
    match view {
        View::Front => Projection {
            right: axes.left,
            up: axes.up,
            toward: axes.forward,
            up_from_root: false,
        },
        View::Side => Projection {
            right: -axes.forward,
            up: axes.up,
            toward: axes.left,
            up_from_root: false,
        },
        View::Top => Projection {
            right: axes.left,
            up: -axes.forward,
            toward: axes.up,
            up_from_root: true,
        },
    }
}

impl Projection {
    /// The point in the view's plane, in scene units, the root's level
    /// position at x = 0.
    fn flat(&self, p: DVec3, root: DVec3) -> (f64, f64) {
        let x = (p - root).dot(self.right);
        let y = if self.up_from_root {
            (p - root).dot(self.up)
        } else {
            p.dot(self.up)
        };
        (x, y)
    }
}

/// The box of a view's drawing, in scene units.
#[derive(Debug, Clone, Copy)]
struct Extent {
    min: (f64, f64),
    max: (f64, f64),
}

impl Extent {
    fn width(&self) -> f64 {
        self.max.0 - self.min.0
    }
    fn height(&self) -> f64 {
        self.max.1 - self.min.1
    }
}

/// A view of one pose placed on the page: where its box is, in pixels.
struct Cell {
    x: f64,
    y: f64,
    width: f64,
    height: f64,
}

/// The SVG document of `picture`. `Err` (a plain reason) when a position
/// is not finite.
pub fn svg(picture: &Picture) -> Result<String, String> {
    let posed = picture.posed;
    for pose in &picture.poses {
        let finite = pose.joints.iter().all(|p| p.is_finite())
            && pose.markers.iter().all(|(_, p)| p.is_finite());
        if !finite {
            return Err(format!("a position of {} is not finite", pose.label));
        }
        if pose.joints.len() != posed.joints.len() {
            return Err(format!("{} does not hold every joint", pose.label));
        }
    }
    if picture.poses.is_empty() || picture.views.is_empty() {
        return Err("the picture has no pose or no view".to_string());
    }
    let projections: Vec<Projection> = picture
        .views
        .iter()
        .map(|&v| projection(v, &picture.axes))
        .collect();
    let extents: Vec<Extent> = projections
        .iter()
        .map(|p| extent(p, &picture.poses))
        .collect();
    let largest = extents
        .iter()
        .map(|e| e.width().max(e.height()))
        .fold(0.0, f64::max);
    // A skeleton of one joint (or all on one point) has no size: one
    // scene unit across.
    let scale = TARGET_PX / if largest > 0.0 { largest } else { 1.0 };
    let pad_x = PAD + if picture.labels { LABEL_ROOM } else { 0.0 };
    // A view is at least as wide as its longest title.
    let title_width = |view: View| {
        let longest = picture
            .poses
            .iter()
            .map(|pose| cell_title(picture, view, pose).chars().count())
            .max()
            .unwrap_or(0);
        longest as f64 * TITLE_CHAR_PX + 12.0
    };
    let content = |index: usize| {
        let e = &extents[index];
        (
            (e.width() * scale + 2.0 * pad_x).max(title_width(picture.views[index])),
            e.height() * scale + 2.0 * PAD + TITLE_H,
        )
    };

    // The grid: column widths and row heights.
    let (columns, rows): (Vec<f64>, Vec<f64>) = if picture.strip {
        let width = (0..extents.len()).map(|i| content(i).0).fold(0.0, f64::max);
        (
            vec![width; picture.poses.len()],
            (0..extents.len()).map(|i| content(i).1).collect(),
        )
    } else {
        let height = (0..extents.len()).map(|i| content(i).1).fold(0.0, f64::max);
        (
            (0..extents.len()).map(|i| content(i).0).collect(),
            vec![height],
        )
    };
    let grid_width = columns.iter().sum::<f64>() + GAP * (columns.len() as f64 - 1.0);
    let grid_height = rows.iter().sum::<f64>() + GAP * (rows.len() as f64 - 1.0);
    let caption = format!(
        "{} on {} · {}",
        posed.skeleton_file, posed.capture_file, picture.caption
    );
    let caption_width = caption.chars().count() as f64 * CAPTION_CHAR_PX;
    let width = (grid_width + 2.0 * MARGIN)
        .max(MIN_WIDTH)
        .max(caption_width + 2.0 * MARGIN)
        .ceil();
    let height = (HEADER_H + grid_height + FOOTER_H).ceil();

    let mut out = String::new();
    let _ = writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, Verdana, Arial, sans-serif">"#,
        w = px(width),
        h = px(height)
    );
    let _ = writeln!(
        out,
        "<title>{}</title>",
        xml_text(&format!("{}: {}", posed.name, caption))
    );
    let _ = writeln!(
        out,
        "<desc>Drawn by skelc (--emit svg). Front view: the character faces the viewer, its left on the right of the picture. Left joints {LEFT_COLOUR}, right joints {RIGHT_COLOUR}, joints without a side {CENTRE_COLOUR}, markers of the capture grey crosses. Lengths in {}.</desc>",
        posed.space.scene_unit.suffix()
    );
    let _ = writeln!(
        out,
        r##"<rect x="0" y="0" width="{}" height="{}" fill="#ffffff"/>"##,
        px(width),
        px(height)
    );
    let _ = writeln!(
        out,
        r##"<text x="{}" y="26" font-size="18" font-weight="bold" fill="#111111">{}</text>"##,
        px(MARGIN),
        xml_text(&posed.name)
    );
    let _ = writeln!(
        out,
        r##"<text id="caption" x="{}" y="46" font-size="12" fill="#444444">{}</text>"##,
        px(MARGIN),
        xml_text(&caption)
    );

    let sides: Vec<Option<Side>> = posed.joints.iter().map(|j| lints::side(&j.name)).collect();
    let mut y = HEADER_H;
    for (row, row_height) in rows.iter().enumerate() {
        let mut x = MARGIN;
        for (column, column_width) in columns.iter().enumerate() {
            let (view_index, pose_index) = if picture.strip {
                (row, column)
            } else {
                (column, 0)
            };
            let cell = Cell {
                x,
                y,
                width: *column_width,
                height: *row_height,
            };
            let view = Placed {
                view: picture.views[view_index],
                projection: &projections[view_index],
                extent: &extents[view_index],
                scale,
            };
            let pose = &picture.poses[pose_index];
            draw_view(&mut out, picture, &view, pose, pose_index, &cell, &sides);
            x += column_width + GAP;
        }
        y += row_height + GAP;
    }
    footer(&mut out, picture, scale, largest, width, height);
    out.push_str("</svg>\n");
    Ok(out)
}

/// A view's projection and its place in the grid's scale.
struct Placed<'a> {
    view: View,
    projection: &'a Projection,
    extent: &'a Extent,
    scale: f64,
}

/// The title of a view of a pose: the view, and in a strip the pose.
fn cell_title(picture: &Picture, view: View, pose: &Pose) -> String {
    if picture.strip {
        format!("{} · {}", view.title(), pose.label)
    } else {
        view.title().to_string()
    }
}

/// The box around every pose's joints in one view.
fn extent(projection: &Projection, poses: &[Pose]) -> Extent {
    let mut min = (f64::INFINITY, f64::INFINITY);
    let mut max = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for pose in poses {
        let Some(&root) = pose.joints.first() else {
            continue;
        };
        for &p in &pose.joints {
            let (x, y) = projection.flat(p, root);
            min = (min.0.min(x), min.1.min(y));
            max = (max.0.max(x), max.1.max(y));
        }
    }
    if !(min.0.is_finite() && min.1.is_finite()) {
        return Extent {
            min: (0.0, 0.0),
            max: (0.0, 0.0),
        };
    }
    Extent { min, max }
}

fn colour(side: Option<Side>) -> &'static str {
    match side {
        Some(Side::Left) => LEFT_COLOUR,
        Some(Side::Right) => RIGHT_COLOUR,
        None => CENTRE_COLOUR,
    }
}

/// One view of one pose: its frame and title, the midline (front and
/// top), the markers, the bones and joints from the farthest to the
/// nearest, and the names.
fn draw_view(
    out: &mut String,
    picture: &Picture,
    placed: &Placed,
    pose: &Pose,
    pose_index: usize,
    cell: &Cell,
    sides: &[Option<Side>],
) {
    let posed = picture.posed;
    let id = format!("{}-{}", placed.view.name(), pose_index + 1);
    let (e, s) = (placed.extent, placed.scale);
    let left = cell.x + (cell.width - e.width() * s) / 2.0;
    let top = cell.y + TITLE_H + (cell.height - TITLE_H - e.height() * s) / 2.0;
    let to_px = |(x, y): (f64, f64)| (left + (x - e.min.0) * s, top + (e.max.1 - y) * s);
    let root = pose.joints.first().copied().unwrap_or_default();
    let projection = placed.projection;
    let flat: Vec<(f64, f64)> = pose
        .joints
        .iter()
        .map(|&p| to_px(projection.flat(p, root)))
        .collect();
    let _ = writeln!(out, r#"<g id="{id}">"#);
    let _ = writeln!(
        out,
        r##"<rect id="{id}-frame" x="{}" y="{}" width="{}" height="{}" fill="#fafafa" stroke="#dddddd"/>"##,
        px(cell.x),
        px(cell.y),
        px(cell.width),
        px(cell.height)
    );
    let title = cell_title(picture, placed.view, pose);
    let _ = writeln!(
        out,
        r##"<text x="{}" y="{}" font-size="11" fill="#555555">{}</text>"##,
        px(cell.x + 6.0),
        px(cell.y + 14.0),
        xml_text(&title)
    );
    if matches!(placed.view, View::Front | View::Top) {
        // The character's midline: the level position of its root.
        let (x, _) = to_px((0.0, 0.0));
        let _ = writeln!(
            out,
            r##"<line id="{id}-midline" x1="{x}" y1="{}" x2="{x}" y2="{}" stroke="#bbbbbb" stroke-width="1" stroke-dasharray="4 3"/>"##,
            px(cell.y + TITLE_H),
            px(cell.y + cell.height),
            x = px(x)
        );
    }
    // The markers inside the view's box.
    let _ = writeln!(
        out,
        r#"<g id="{id}-markers" fill="none" stroke="{MARKER_COLOUR}" stroke-width="1" stroke-opacity="0.6">"#
    );
    let inside = |(x, y): (f64, f64)| {
        x >= cell.x + CROSS
            && x <= cell.x + cell.width - CROSS
            && y >= cell.y + TITLE_H + CROSS
            && y <= cell.y + cell.height - CROSS
    };
    for (name, position) in &pose.markers {
        let (x, y) = to_px(projection.flat(*position, root));
        if !inside((x, y)) {
            continue;
        }
        let _ = writeln!(
            out,
            r#"<path d="M{} {}L{} {}M{} {}L{} {}"><title>{}</title></path>"#,
            px(x - CROSS),
            px(y - CROSS),
            px(x + CROSS),
            px(y + CROSS),
            px(x - CROSS),
            px(y + CROSS),
            px(x + CROSS),
            px(y - CROSS),
            xml_text(name)
        );
    }
    out.push_str("</g>\n");
    // Farthest first, so that the near side is drawn over the far side;
    // ties in the joints' order, so the output is the same every time.
    let depth: Vec<f64> = pose
        .joints
        .iter()
        .map(|p| p.dot(projection.toward))
        .collect();
    let mut bones: Vec<(usize, usize)> = posed
        .joints
        .iter()
        .enumerate()
        .filter_map(|(j, joint)| joint.parent.map(|p| (p, j)))
        .filter(|&(p, j)| p < flat.len() && j < flat.len())
        .collect();
    bones.sort_by(|a, b| {
        let da = depth[a.0] + depth[a.1];
        let db = depth[b.0] + depth[b.1];
        da.total_cmp(&db).then(a.1.cmp(&b.1))
    });
    let _ = writeln!(
        out,
        r#"<g id="{id}-bones" stroke-width="3" stroke-linecap="round">"#
    );
    for (p, j) in bones {
        let _ = writeln!(
            out,
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}"/>"#,
            px(flat[p].0),
            px(flat[p].1),
            px(flat[j].0),
            px(flat[j].1),
            colour(sides[j])
        );
    }
    out.push_str("</g>\n");
    let mut order: Vec<usize> = (0..flat.len()).collect();
    order.sort_by(|&a, &b| depth[a].total_cmp(&depth[b]).then(a.cmp(&b)));
    let _ = writeln!(
        out,
        r##"<g id="{id}-joints" stroke="#ffffff" stroke-width="1">"##
    );
    for &j in &order {
        let _ = writeln!(
            out,
            r#"<circle cx="{}" cy="{}" r="{}" fill="{}"><title>{}</title></circle>"#,
            px(flat[j].0),
            px(flat[j].1),
            px(JOINT_R),
            colour(sides[j]),
            xml_text(&posed.joints[j].name)
        );
    }
    out.push_str("</g>\n");
    if picture.labels {
        let _ = writeln!(
            out,
            r##"<g id="{id}-labels" font-size="9" fill="#222222">"##
        );
        for &j in &order {
            // Names of the right side, on the picture's left in the front
            // and top views, end at their joint.
            let before = placed.view != View::Side && sides[j] == Some(Side::Right);
            let (x, anchor) = if before {
                (flat[j].0 - 6.0, "end")
            } else {
                (flat[j].0 + 6.0, "start")
            };
            let _ = writeln!(
                out,
                r#"<text x="{}" y="{}" text-anchor="{anchor}">{}</text>"#,
                px(x),
                px(flat[j].1 - 3.0),
                xml_text(&posed.joints[j].name)
            );
        }
        out.push_str("</g>\n");
    }
    out.push_str("</g>\n");
}

/// The scale bar (a round length near a quarter of the skeleton's size)
/// and the legend of the colours.
fn footer(out: &mut String, picture: &Picture, scale: f64, largest: f64, width: f64, height: f64) {
    let unit = picture.posed.space.scene_unit.suffix();
    let length = nice_length(largest / 4.0);
    let y = height - FOOTER_H / 2.0;
    let (x0, x1) = (MARGIN, MARGIN + length * scale);
    let _ = writeln!(
        out,
        r##"<g id="scale-bar"><path d="M{a} {y}L{b} {y}M{a} {t}L{a} {u}M{b} {t}L{b} {u}" stroke="#111111" stroke-width="1.5" fill="none"/><text x="{c}" y="{v}" font-size="11" fill="#111111">{}</text></g>"##,
        xml_text(&format!("{} {unit}", number(length))),
        a = px(x0),
        b = px(x1),
        y = px(y),
        t = px(y - 4.0),
        u = px(y + 4.0),
        c = px(x1 + 8.0),
        v = px(y + 4.0)
    );
    let mut x = width - MARGIN - 270.0;
    let _ = writeln!(out, r##"<g id="legend" font-size="11" fill="#333333">"##);
    for (fill, words) in [
        (LEFT_COLOUR, "left"),
        (RIGHT_COLOUR, "right"),
        (CENTRE_COLOUR, "no side"),
    ] {
        let _ = writeln!(
            out,
            r#"<circle cx="{}" cy="{}" r="{}" fill="{fill}"/><text x="{}" y="{}">{words}</text>"#,
            px(x),
            px(y),
            px(JOINT_R + 1.0),
            px(x + 8.0),
            px(y + 4.0)
        );
        x += 68.0;
    }
    let _ = writeln!(
        out,
        r#"<path d="M{} {}L{} {}M{} {}L{} {}" stroke="{MARKER_COLOUR}" stroke-width="1.5" fill="none"/><text x="{}" y="{}">marker</text>"#,
        px(x - CROSS),
        px(y - CROSS),
        px(x + CROSS),
        px(y + CROSS),
        px(x - CROSS),
        px(y + CROSS),
        px(x + CROSS),
        px(y - CROSS),
        px(x + 8.0),
        px(y + 4.0)
    );
    out.push_str("</g>\n");
}

/// The largest 1, 2 or 5 times a power of ten not above `target` (1 for a
/// target that is not positive).
pub fn nice_length(target: f64) -> f64 {
    if !(target > 0.0 && target.is_finite()) {
        return 1.0;
    }
    let power = 10f64.powf(target.log10().floor());
    for multiple in [5.0, 2.0, 1.0] {
        if multiple * power <= target * (1.0 + 1e-9) {
            return multiple * power;
        }
    }
    power
}

/// A length in the scene unit: up to 6 decimals.
fn number(value: f64) -> String {
    let mut out = String::new();
    push_trimmed(&mut out, value, 6);
    out
}

/// A coordinate in pixels: 2 decimals, trailing zeros dropped.
fn px(value: f64) -> String {
    let mut out = String::new();
    push_trimmed(&mut out, value, 2);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::{Chosen, PosedJoint, SceneSpace};
    use crate::syntax::ast::{Axis, Unit};

    /// A posed skeleton of `(name, parent, position)` in a Y-up scene.
    fn posed(joints: &[(&str, Option<usize>, [f64; 3])]) -> PosedSkeleton {
        PosedSkeleton {
            name: "s".to_string(),
            skeleton_file: "s.skel".to_string(),
            capture_file: "c.trc".to_string(),
            file_docs: Vec::new(),
            docs: Vec::new(),
            joints: joints
                .iter()
                .map(|&(name, parent, [x, y, z])| PosedJoint {
                    name: name.to_string(),
                    parent,
                    position: DVec3::new(x, y, z),
                    docs: Vec::new(),
                    rule: String::new(),
                    orient: [None, None],
                })
                .collect(),
            pose: crate::eval::Pose::Frame {
                number: 1,
                time: 0.0,
                chosen: Chosen::Requested,
            },
            space: SceneSpace {
                capture_unit: Unit::Mm,
                scene_unit: Unit::Cm,
                capture_up: Axis::Y,
                maya_up: MayaUp::Y,
                placement: Default::default(),
            },
            params: Vec::new(),
            found_up: None,
        }
    }

    /// A walker facing +X (its left on -Z), mid-stride: the ankles are
    /// apart along the walk, the hips are not.
    fn walker() -> PosedSkeleton {
        posed(&[
            ("root", None, [0.0, 100.0, 0.0]),
            ("left_hip", Some(0), [0.0, 95.0, -10.0]),
            ("left_ankle", Some(1), [30.0, 10.0, -12.0]),
            ("right_hip", Some(0), [0.0, 95.0, 10.0]),
            ("right_ankle", Some(3), [-30.0, 10.0, 12.0]),
        ])
    }

    #[test]
    fn the_hips_say_which_way_the_character_faces() {
        let (axes, why) = axes(&walker());
        assert_eq!(why, None);
        assert!(axes.left.abs_diff_eq(-DVec3::Z, 1e-12), "{:?}", axes.left);
        assert!(
            axes.forward.abs_diff_eq(DVec3::X, 1e-12),
            "{:?}",
            axes.forward
        );
    }

    #[test]
    fn without_level_pairs_the_scene_axes_are_used() {
        let spine = posed(&[
            ("root", None, [0.0, 0.0, 0.0]),
            ("head", Some(0), [0.0, 1.0, 0.0]),
        ]);
        assert_eq!(
            axes(&spine),
            (
                Axes {
                    left: DVec3::X,
                    up: DVec3::Y,
                    forward: DVec3::Z
                },
                Some(NoFacing::NoPairs)
            )
        );
        let stacked = posed(&[
            ("root", None, [0.0, 0.0, 0.0]),
            ("left_a", Some(0), [5.0, 9.0, 0.0]),
            ("right_a", Some(0), [5.0, 1.0, 0.0]),
        ]);
        assert_eq!(axes(&stacked).1, Some(NoFacing::NoLevelDirection));
    }

    #[test]
    fn the_front_view_puts_the_left_side_on_the_right() {
        let posed = walker();
        let (axes, _) = axes(&posed);
        let front = projection(View::Front, &axes);
        let root = posed.joints[0].position;
        let (left, _) = front.flat(posed.joints[1].position, root);
        let (right, _) = front.flat(posed.joints[3].position, root);
        assert!(left > 0.0 && right < 0.0);
        // The side view looks at the left side: the front is on the left.
        let side = projection(View::Side, &axes);
        let (ahead, _) = side.flat(posed.joints[2].position, root);
        assert!(ahead < 0.0, "{ahead}");
    }

    #[test]
    fn the_picture_is_one_deterministic_svg_document() {
        let posed = walker();
        let (axes, _) = axes(&posed);
        let picture = Picture {
            posed: &posed,
            caption: "frame 1".to_string(),
            poses: vec![Pose {
                label: "frame 1".to_string(),
                joints: posed.joints.iter().map(|j| j.position).collect(),
                markers: vec![("<M&>".to_string(), DVec3::new(0.0, 50.0, 0.0))],
            }],
            axes,
            views: vec![View::Front, View::Side, View::Top],
            labels: true,
            strip: false,
        };
        let text = svg(&picture).expect("a picture");
        assert_eq!(text, svg(&picture).expect("a picture"));
        assert_eq!(text.matches("<svg ").count(), 1);
        assert!(text.ends_with("</svg>\n"));
        assert!(text.contains("<title>&lt;M&amp;&gt;</title>"));
        assert!(!text.contains("-0 ") && !text.contains("NaN"));
        let mut broken = picture.clone();
        broken.poses[0].joints[1] = DVec3::NAN;
        assert!(svg(&broken).is_err());
    }

    #[test]
    fn scale_bars_have_round_lengths() {
        assert_eq!(nice_length(43.0), 20.0);
        assert_eq!(nice_length(50.0), 50.0);
        assert_eq!(nice_length(9.99), 5.0);
        assert_eq!(nice_length(0.3), 0.2);
        assert_eq!(nice_length(0.0), 1.0);
        assert_eq!(nice_length(f64::NAN), 1.0);
    }
}
