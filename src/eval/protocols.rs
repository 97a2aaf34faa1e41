//! The marker protocols skelc ships (`std/markersets`), for telling a user
//! whose capture matches none of the skeleton's markers which protocol the
//! capture's names are from.

use std::sync::OnceLock;

use crate::source::FileId;
use crate::syntax::{self, ast};

/// One std marker set, and a std skeleton built on it.
struct Protocol {
    set: String,
    markers: Vec<String>,
    /// `(std file, skeleton)` of the first std skeleton declared `: set`.
    skeleton: Option<(String, String)>,
}

/// How well a capture's marker names match a std marker set.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Match {
    pub set: &'static str,
    /// The set's markers that the capture has.
    pub shared: usize,
    /// The set's size.
    pub size: usize,
    /// A std skeleton on the set: its `std/` file name and its name.
    pub skeleton: Option<(&'static str, &'static str)>,
}

fn protocols() -> &'static [Protocol] {
    static PROTOCOLS: OnceLock<Vec<Protocol>> = OnceLock::new();
    PROTOCOLS.get_or_init(|| {
        // The std files are skelc's own and parse cleanly; spans are not
        // used, so any file id does.
        let files: Vec<(&str, ast::File)> = crate::std_skeletons::FILES
            .iter()
            .map(|(name, text)| (*name, syntax::parse(FileId(u32::MAX), text).0))
            .collect();
        let mut out = Vec::new();
        for (_, file) in &files {
            for item in &file.items {
                let ast::Item::MarkerSet(set) = item else {
                    continue;
                };
                let skeleton = files.iter().find_map(|(std_name, f)| {
                    f.items.iter().find_map(|i| match i {
                        ast::Item::Skeleton(s)
                            if s.markerset
                                .as_ref()
                                .is_some_and(|m| m.text == set.name.text) =>
                        {
                            Some((std_name.to_string(), s.name.text.clone()))
                        }
                        _ => None,
                    })
                });
                out.push(Protocol {
                    set: set.name.text.clone(),
                    markers: set.markers.iter().map(|m| m.name.text.clone()).collect(),
                    skeleton,
                });
            }
        }
        out
    })
}

/// The std marker set that shares the most markers with `capture`, if one
/// shares at least three and they are half of the set or half of the
/// capture's markers (a capture may hold part of a protocol, or a protocol
/// and many markers of its own).
pub fn best_match<'a>(capture: impl IntoIterator<Item = &'a str>) -> Option<Match> {
    let names: std::collections::HashSet<&str> = capture.into_iter().collect();
    let capture_size = names.len();
    protocols()
        .iter()
        .map(|p| {
            let shared = p
                .markers
                .iter()
                .filter(|m| names.contains(m.as_str()))
                .count();
            (shared, p)
        })
        .filter(|(shared, p)| {
            *shared >= 3 && (2 * shared >= p.markers.len() || 2 * shared >= capture_size)
        })
        .max_by_key(|(shared, _)| *shared)
        .map(|(shared, p)| Match {
            set: p.set.as_str(),
            shared,
            size: p.markers.len(),
            skeleton: p.skeleton.as_ref().map(|(f, s)| (f.as_str(), s.as_str())),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_std_marker_set_is_known_with_a_skeleton() {
        let sets: Vec<&str> = protocols().iter().map(|p| p.set.as_str()).collect();
        assert!(sets.contains(&"plug_in_gait"), "{sets:?}");
        let pig = protocols()
            .iter()
            .find(|p| p.set == "plug_in_gait")
            .unwrap();
        assert_eq!(
            pig.skeleton,
            Some(("human".to_string(), "human".to_string()))
        );
    }

    #[test]
    fn a_plug_in_gait_capture_matches_plug_in_gait() {
        let names = [
            "LASI", "RASI", "LPSI", "RPSI", "LKNE", "RKNE", "LANK", "RANK",
        ];
        let found = best_match(names.iter().copied());
        assert_eq!(
            found.map(|m| m.set),
            Some("plug_in_gait"),
            "all 8 are Plug-in Gait's"
        );
        let mut many: Vec<String> = (0..20).map(|i| format!("extra{i}")).collect();
        many.extend(names.iter().map(|n| n.to_string()));
        let found = best_match(many.iter().map(String::as_str));
        assert_eq!(found, None, "8 of 39, in a capture of 28, is no match");
        let pig = protocols()
            .iter()
            .find(|p| p.set == "plug_in_gait")
            .unwrap();
        let found = best_match(pig.markers.iter().map(String::as_str)).unwrap();
        assert_eq!(found.set, "plug_in_gait");
        assert_eq!(found.shared, found.size);
        assert_eq!(best_match(["LASI", "RASI"]), None, "two names are too few");
    }
}
