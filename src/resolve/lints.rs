//! The static lints: warnings about skeletons that are valid but probably
//! not what the rigger meant. Each can be silenced with `allow NAME`.
//! (`lerp_fraction` is found while rules are checked, in `rules`.)

use std::collections::{HashMap, HashSet};

use super::MarkerSetInfo;
use crate::diagnostics::{codes, words, Diagnostic};
use crate::source::Span;

/// How many unused markers the message names before "and N more".
const LISTED_UNUSED: usize = 12;

/// `unused_marker` (W0001): markers of the skeleton's set that no rule
/// uses. One warning per skeleton, listing them, because a set copied from
/// another protocol typically leaves many unused at once.
///
/// `used_at` is where the skeleton names its set (`: plug_in_gait`), or
/// the skeleton's name when it inherits the set.
pub fn unused_markers(
    set: &MarkerSetInfo<'_>,
    used: &HashSet<String>,
    skeleton: &str,
    used_at: Span,
) -> Option<Diagnostic> {
    let unused: Vec<&str> = set
        .order
        .iter()
        .map(|m| m.text.as_str())
        .filter(|m| !used.contains(*m))
        .collect();
    if unused.is_empty() {
        return None;
    }
    let listed = unused.get(..LISTED_UNUSED.min(unused.len())).unwrap_or(&[]);
    let mut list = super::suggest::list(listed);
    if unused.len() > listed.len() {
        list = format!(
            "{}, and {} more",
            listed
                .iter()
                .map(|m| format!("`{m}`"))
                .collect::<Vec<_>>()
                .join(", "),
            unused.len() - listed.len()
        );
    }
    let (count, verb) = (
        words::count(unused.len(), "marker"),
        words::is_are(unused.len()),
    );
    let mut d = Diagnostic::new(
        &codes::UNUSED_MARKER,
        format!(
            "{count} of the set `{}` {verb} used by no joint of `{skeleton}`: {list}",
            set.name.text
        ),
    )
    .with_primary(
        used_at,
        format!("`{skeleton}` uses the set `{}`", set.name.text),
    );
    for marker in set
        .order
        .iter()
        .filter(|m| !used.contains(&m.text))
        .take(LISTED_UNUSED)
    {
        d = d.with_secondary(marker.span, "unused");
    }
    Some(d.with_help("use them in rules, remove them from the set, or `allow unused_marker`"))
}

/// The mirror partner a left or right joint name asks for, following the
/// conventions riggers use; None for names without a side.
///
/// - a side word and `_` before the name: `left_knee`/`right_knee`,
///   `Left_knee`, `LEFT_KNEE`, `l_knee`/`r_knee`, `L_knee`/`R_knee`;
/// - `_` and a side after it: `knee_l`/`knee_r`, `knee_L`/`knee_R`,
///   `knee_left`/`knee_right`, `knee_Left`, `knee_LEFT`;
/// - camelCase: `leftFoot`/`rightFoot`, `LeftArm`/`RightArm`,
///   `footLeft`/`footRight`, `ShoulderLeft`/`ShoulderRight`;
/// - one capital side letter before a capitalized word: `LKnee`/`RKnee`.
///
/// A side must be a whole word: `lower_back`, `rib`, `Lumbar`, `Leftover`,
/// `cleft` and all-capital marker-like names (`LASI`, `ROOT`) have none.
pub fn partner(name: &str) -> Option<String> {
    sided(name).map(|(_, partner)| partner)
}

/// A side of the body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    Left,
    Right,
}

/// The side a joint's name says, by the conventions of [`partner`]; None
/// for names without a side.
pub fn side(name: &str) -> Option<Side> {
    sided(name).map(|(side, _)| side)
}

/// The side of a sided name and its mirror partner.
fn sided(name: &str) -> Option<(Side, String)> {
    sided_prefix(name)
        .or_else(|| sided_suffix(name))
        .or_else(|| side_letter(name))
}

/// The mirror spellings of a side, each way round, with the side the
/// first spelling of each pair names (pairs are written left first).
fn both_ways<'a>(
    pairs: &'a [(&'a str, &'a str)],
) -> impl Iterator<Item = (&'a str, &'a str, Side)> {
    pairs
        .iter()
        .flat_map(|&(left, right)| [(left, right, Side::Left), (right, left, Side::Right)])
}

/// `left_knee`, `l_knee`, `leftFoot`, `LeftArm`.
fn sided_prefix(name: &str) -> Option<(Side, String)> {
    const WITH_UNDERSCORE: [(&str, &str); 5] = [
        ("left_", "right_"),
        ("Left_", "Right_"),
        ("LEFT_", "RIGHT_"),
        ("l_", "r_"),
        ("L_", "R_"),
    ];
    for (from, to, side) in both_ways(&WITH_UNDERSCORE) {
        if let Some(rest) = name.strip_prefix(from) {
            if rest.starts_with(|c: char| c.is_ascii_alphanumeric()) {
                return Some((side, format!("{to}{rest}")));
            }
        }
    }
    // camelCase: the side word must be followed by a capital, which starts
    // the next word (`leftFoot`, not `leftover`).
    for (from, to, side) in both_ways(&[("left", "right"), ("Left", "Right")]) {
        if let Some(rest) = name.strip_prefix(from) {
            if rest.starts_with(|c: char| c.is_ascii_uppercase()) {
                return Some((side, format!("{to}{rest}")));
            }
        }
    }
    None
}

/// `knee_l`, `knee_L`, `knee_left`, `footLeft`, `ShoulderRight`.
fn sided_suffix(name: &str) -> Option<(Side, String)> {
    const WITH_UNDERSCORE: [(&str, &str); 5] = [
        ("_left", "_right"),
        ("_Left", "_Right"),
        ("_LEFT", "_RIGHT"),
        ("_l", "_r"),
        ("_L", "_R"),
    ];
    for (from, to, side) in both_ways(&WITH_UNDERSCORE) {
        if let Some(rest) = name.strip_suffix(from) {
            if rest.ends_with(|c: char| c.is_ascii_alphanumeric()) {
                return Some((side, format!("{rest}{to}")));
            }
        }
    }
    // camelCase: `Left` after a lowercase letter or a digit ends the name
    // as a word of its own (`footLeft`, not `CLeft` or `cleft`).
    for (from, to, side) in both_ways(&[("Left", "Right")]) {
        if let Some(rest) = name.strip_suffix(from) {
            if rest.ends_with(|c: char| c.is_ascii_lowercase() || c.is_ascii_digit()) {
                return Some((side, format!("{rest}{to}")));
            }
        }
    }
    None
}

/// `LKnee`, `RShoulder`: one capital side letter, then a capitalized word
/// (`Lumbar` and `Rib` are words; all-capital names such as `ROOT` or
/// `LASI`, and `ROOTjoint`, are not sided words).
fn side_letter(name: &str) -> Option<(Side, String)> {
    for (from, to, side) in both_ways(&[("L", "R")]) {
        if let Some(rest) = name.strip_prefix(from) {
            let mut chars = rest.chars();
            let capital = chars.next().is_some_and(|c| c.is_ascii_uppercase());
            let then_lowercase = chars.next().is_some_and(|c| c.is_ascii_lowercase());
            if capital && then_lowercase {
                return Some((side, format!("{to}{rest}")));
            }
        }
    }
    None
}

/// A joint as `unpaired_joint` sees it.
#[derive(Debug, Clone, Copy)]
pub struct SidedJoint<'a> {
    pub name: &'a str,
    pub span: Span,
    /// Index of the parent in the same list.
    pub parent: Option<usize>,
    /// Inherited from the base skeleton (not written in this one).
    pub inherited: bool,
}

/// How many joints a removal's warning names before "and N more".
const LISTED_UNPAIRED: usize = 6;

/// The skeleton `unpaired_joint` checks: its name, its base, and the
/// joints its `remove` statements dropped (name -> the `remove` and the
/// joint it names).
pub struct Lineage<'a> {
    pub skeleton: &'a str,
    pub base: Option<&'a str>,
    pub removed: &'a HashMap<&'a str, (Span, &'a str)>,
}

/// `unpaired_joint` (W0002): every sided joint whose partner is missing.
///
/// A partner dropped by one of the skeleton's own `remove`s gives one
/// warning per `remove` (a removed arm leaves the other arm's shoulder,
/// elbow and wrist unpaired: one cause, one message), on the `remove`,
/// with the inherited joints as secondary labels. An inherited joint whose
/// partner the base already lacked is the base's warning, not this one's.
pub fn unpaired_joints(joints: &[SidedJoint<'_>], lineage: &Lineage<'_>) -> Vec<Diagnostic> {
    let names: HashSet<&str> = joints.iter().map(|j| j.name).collect();
    let mut out = Vec::new();
    // Per `remove` (in the order first met): the joints it left unpaired.
    let mut by_removal: Vec<(Span, &str, Vec<usize>)> = Vec::new();
    for (index, joint) in joints.iter().enumerate() {
        let Some(partner) = partner(joint.name) else {
            continue;
        };
        if names.contains(partner.as_str()) {
            continue;
        }
        if let Some(&(remove_span, target)) = lineage.removed.get(partner.as_str()) {
            match by_removal.iter_mut().find(|(s, _, _)| *s == remove_span) {
                Some((_, _, left)) => left.push(index),
                None => by_removal.push((remove_span, target, vec![index])),
            }
            continue;
        }
        if joint.inherited {
            continue;
        }
        out.push(
            Diagnostic::new(
                &codes::UNPAIRED_JOINT,
                format!(
                    "the joint `{}` has no mirror partner `{partner}`",
                    joint.name
                ),
            )
            .with_primary(joint.span, format!("no `{partner}` in this skeleton"))
            .with_help(format!(
                "add a joint `{partner}`, or `allow unpaired_joint` for an asymmetric character"
            )),
        );
    }
    for (remove_span, target, left) in by_removal {
        out.push(removal_leaves_unpaired(
            joints,
            lineage,
            remove_span,
            target,
            &left,
        ));
    }
    out
}

/// The one warning of a `remove` that left joints without their partners.
fn removal_leaves_unpaired(
    joints: &[SidedJoint<'_>],
    lineage: &Lineage<'_>,
    remove_span: Span,
    target: &str,
    left: &[usize],
) -> Diagnostic {
    let skeleton = lineage.skeleton;
    let name = |i: usize| joints.get(i).map_or("?", |j| j.name);
    let below = lineage
        .removed
        .values()
        .filter(|(span, _)| *span == remove_span)
        .count()
        .saturating_sub(1);
    let what = match below {
        0 => format!("`{target}`"),
        _ => format!("`{target}` and its subtree"),
    };
    let message = match left {
        [one] => format!(
            "the skeleton `{skeleton}` removes {what}, leaving `{}` without its mirror partner",
            name(*one)
        ),
        _ => {
            let listed: Vec<&str> = left
                .iter()
                .take(LISTED_UNPAIRED)
                .map(|&i| name(i))
                .collect();
            let list = if left.len() > listed.len() {
                format!(
                    "{}, and {} more",
                    listed
                        .iter()
                        .map(|n| format!("`{n}`"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    left.len() - listed.len()
                )
            } else {
                super::suggest::list(&listed)
            };
            format!(
                "the skeleton `{skeleton}` removes {what}, leaving {} joints without mirror partners: {list}",
                left.len()
            )
        }
    };
    let primary = match below {
        0 => format!("removes `{target}`"),
        1 => format!("removes `{target}` and 1 joint below it"),
        n => format!("removes `{target}` and {n} joints below it"),
    };
    let mut d = Diagnostic::new(&codes::UNPAIRED_JOINT, message).with_primary(remove_span, primary);
    // The top of each unpaired subtree: its other joints follow it.
    let tops: Vec<usize> = left
        .iter()
        .copied()
        .filter(|&i| {
            joints
                .get(i)
                .and_then(|j| j.parent)
                .is_none_or(|p| !left.contains(&p))
        })
        .collect();
    for &top in &tops {
        let Some(joint) = joints.get(top) else {
            continue;
        };
        let label = match (joint.inherited, lineage.base) {
            (true, Some(base)) => {
                format!("`{}`, inherited from `{base}`, keeps its side", joint.name)
            }
            _ => format!("`{}` keeps its side", joint.name),
        };
        d = d.with_secondary(joint.span, label);
    }
    let also_remove = match tops.as_slice() {
        [top] => format!(", or `remove {}` as well", name(*top)),
        _ => String::new(),
    };
    d.with_help(format!(
        "`allow unpaired_joint` in `{skeleton}` for a one-sided character{also_remove}"
    ))
}

#[cfg(test)]
mod tests {
    use super::{partner, side, Side};

    /// Every convention, both ways round.
    #[test]
    fn sided_names_have_partners() {
        let pairs = [
            ("left_knee", "right_knee"),
            ("Left_Knee", "Right_Knee"),
            ("LEFT_KNEE", "RIGHT_KNEE"),
            ("l_hip", "r_hip"),
            ("L_hip", "R_hip"),
            ("L_Hip", "R_Hip"),
            ("knee_l", "knee_r"),
            ("knee_L", "knee_R"),
            ("upper_arm_l", "upper_arm_r"),
            ("thigh_left", "thigh_right"),
            ("thigh_Left", "thigh_Right"),
            ("THIGH_LEFT", "THIGH_RIGHT"),
            ("leftFoot", "rightFoot"),
            ("leftUpLeg", "rightUpLeg"),
            ("LeftArm", "RightArm"),
            ("LeftHandIndex1", "RightHandIndex1"),
            ("footLeft", "footRight"),
            ("ShoulderLeft", "ShoulderRight"),
            ("HandTipLeft", "HandTipRight"),
            ("toe2Left", "toe2Right"),
            ("LShoulder", "RShoulder"),
            ("LKnee", "RKnee"),
            ("LLeg", "RLeg"),
            ("l_toe_2", "r_toe_2"),
            ("finger1_l", "finger1_r"),
        ];
        for (left, right) in pairs {
            assert_eq!(partner(left).as_deref(), Some(right), "{left}");
            assert_eq!(partner(right).as_deref(), Some(left), "{right}");
            assert_eq!(side(left), Some(Side::Left), "{left}");
            assert_eq!(side(right), Some(Side::Right), "{right}");
        }
    }

    /// Names that merely contain the letters of a side.
    #[test]
    fn unsided_names_have_none() {
        let names = [
            "root",
            "ROOT",
            "ROOTjoint",
            "RootJoint",
            "Leftover",
            "leftover",
            "lefty",
            "LASI",
            "RASI",
            "LKNE",
            "L",
            "R",
            "l",
            "left",
            "Right",
            "left_",
            "_left",
            "l_",
            "_l",
            "_r_",
            "Rib",
            "rib",
            "ribcage",
            "Lumbar",
            "lumbar",
            "lower_back",
            "lowerBack",
            "Lower_Back",
            "rear_spine",
            "ribs_upper",
            "skull",
            "pelvis",
            "cleft",
            "Cleft",
            "theft",
            "upright",
            "Upright",
            "CLeft",
            "neck_lr",
            "spine_ll",
            "throat",
            "head",
        ];
        for name in names {
            assert_eq!(partner(name), None, "{name}");
            assert_eq!(side(name), None, "{name}");
        }
    }
}
