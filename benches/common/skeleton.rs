//! The generated skeletons of the static-check benchmarks (`check`,
//! `lsp`): limbs of 40-joint chains below earlier joints, every rule
//! form, joints using other joints, on a marker set of 200 markers.
#![allow(dead_code)]

use std::fmt::Write as _;

pub const MARKERS: usize = 200;

fn marker(i: usize) -> String {
    format!("M{}", i % MARKERS)
}

fn joint_name(i: usize) -> String {
    if i == 0 {
        "root".into()
    } else {
        format!("j{i}")
    }
}

/// Limbs of 40-joint chains hang below earlier joints; depth stays small.
fn parent_of(i: usize) -> usize {
    if i % 40 == 1 {
        i / 40
    } else {
        i - 1
    }
}

/// The rule of joint `i`: every rule form, and uses of earlier joints (its
/// parent, and joint `i / 2`) so the dependency graph is not trivial.
fn rule(i: usize) -> String {
    let (m1, m2, m3) = (marker(i), marker(i * 7 + 3), marker(i * 13 + 5));
    let parent = joint_name(if i == 0 { 0 } else { parent_of(i) });
    let earlier = joint_name(i / 2);
    match i % 7 {
        0 => m1,
        1 => format!("avg({m1}, {m2}, {m3})"),
        2 => format!("lerp({parent}, {m1}, 0.3)"),
        3 => format!("offset({parent}, y = -20mm)"),
        4 => format!("collinear(root, {earlier}, at = {m1}.up)"),
        5 => format!("point(x = {parent}.x, y = {m2}.y, z = 5cm)"),
        _ => format!("avg({m1}, {earlier}) else {m2}"),
    }
}

/// How the generated text is indented.
#[derive(Clone, Copy)]
pub enum Layout {
    /// Four spaces per level, as `skelc fmt` writes it. The limbs nest
    /// about 120 levels deep, so most of the text is indentation (3.9 MB
    /// for 10,000 joints, and 8.3 MB for 20,000: deeper nesting).
    Formatted,
    /// Indentation stops growing after eight levels: the same joints,
    /// rules and nesting in about a tenth of the text, which grows
    /// linearly with the joints.
    Compact,
}

fn write_joint(out: &mut String, i: usize, children: &[Vec<usize>], depth: usize, layout: Layout) {
    let levels = match layout {
        Layout::Formatted => depth + 1,
        Layout::Compact => (depth + 1).min(8),
    };
    let indent = "    ".repeat(levels);
    let _ = write!(out, "{indent}joint {} = {}", joint_name(i), rule(i));
    let kids = children.get(i).map(Vec::as_slice).unwrap_or(&[]);
    if !kids.is_empty() {
        out.push_str(" {\n");
        for &child in kids {
            write_joint(out, child, children, depth + 1, layout);
        }
        let _ = write!(out, "{indent}}}");
    }
    out.push('\n');
}

/// A skeleton of `joints` joints on a marker set of 200 markers.
pub fn generate(joints: usize, layout: Layout) -> String {
    let mut out = String::from("markerset gen {");
    for m in 0..MARKERS {
        let _ = write!(out, " M{m}");
    }
    out.push_str(" }\n\nskeleton generated : gen {\n    allow unpaired_joint\n");
    let mut children = vec![Vec::new(); joints];
    for i in 1..joints {
        children[parent_of(i)].push(i);
    }
    write_joint(&mut out, 0, &children, 0, layout);
    out.push_str("}\n");
    out
}
