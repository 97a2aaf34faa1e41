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

/// The mirror partner a left or right joint name asks for: `left_knee` and
/// `right_knee`, `l_knee` and `r_knee`, `LeftArm` and `RightArm`, `LKnee`
/// and `RKnee`. None for names without a side.
pub fn partner(name: &str) -> Option<String> {
    const PREFIXES: [(&str, &str); 6] = [
        ("left_", "right_"),
        ("Left_", "Right_"),
        ("LEFT_", "RIGHT_"),
        ("l_", "r_"),
        ("L_", "R_"),
        ("Left", "Right"),
    ];
    for (left, right) in PREFIXES {
        for (from, to) in [(left, right), (right, left)] {
            if let Some(rest) = name.strip_prefix(from) {
                // `Left`/`Right` alone must start a new word: `LeftArm`,
                // not `Leftover`.
                let word_start = from.ends_with('_')
                    || rest.chars().next().is_some_and(|c| c.is_ascii_uppercase());
                if !rest.is_empty() && word_start {
                    return Some(format!("{to}{rest}"));
                }
            }
        }
    }
    // `LKnee`, `RShoulder`: one capital side letter, then a capitalized
    // word. All-capital names (`ROOT`, `LASI`-like) are not sided words.
    for (from, to) in [("L", "R"), ("R", "L")] {
        if let Some(rest) = name.strip_prefix(from) {
            let capital = rest.chars().next().is_some_and(|c| c.is_ascii_uppercase());
            let has_lowercase = rest.chars().any(|c| c.is_ascii_lowercase());
            if capital && has_lowercase {
                return Some(format!("{to}{rest}"));
            }
        }
    }
    None
}

/// `unpaired_joint` (W0002): every sided joint whose partner is missing.
pub fn unpaired_joints<'j>(joints: impl Iterator<Item = (&'j str, Span)>) -> Vec<Diagnostic> {
    let joints: Vec<(&str, Span)> = joints.collect();
    let names: HashMap<&str, Span> = joints.iter().copied().collect();
    let mut out = Vec::new();
    for (name, span) in joints {
        let Some(partner) = partner(name) else {
            continue;
        };
        if names.contains_key(partner.as_str()) {
            continue;
        }
        out.push(
            Diagnostic::new(
                &codes::UNPAIRED_JOINT,
                format!("the joint `{name}` has no mirror partner `{partner}`"),
            )
            .with_primary(span, format!("no `{partner}` in this skeleton"))
            .with_help(format!(
                "add a joint `{partner}`, or `allow unpaired_joint` for an asymmetric character"
            )),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::partner;

    #[test]
    fn sided_names_have_partners() {
        assert_eq!(partner("left_knee").as_deref(), Some("right_knee"));
        assert_eq!(partner("r_hip").as_deref(), Some("l_hip"));
        assert_eq!(partner("LeftArm").as_deref(), Some("RightArm"));
        assert_eq!(partner("LShoulder").as_deref(), Some("RShoulder"));
        assert_eq!(partner("RKnee").as_deref(), Some("LKnee"));
    }

    #[test]
    fn unsided_names_have_none() {
        for name in ["root", "ROOT", "Leftover", "LASI", "L", "left_", "Rib"] {
            assert_eq!(partner(name), None, "{name}");
        }
    }
}
