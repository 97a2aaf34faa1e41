//! How a rule's marker name finds its column in a capture: the label as
//! written, the label without the subject's prefix (`LFHD` for
//! `Justin:LFHD`, Vicon's `SUBJECT:MARKER`), or the key `skelc markers`
//! prints for a repeated C3D label (`c7#23`, point 23). A copy of a
//! repeated label that is a gap in every frame is dropped, so the other
//! copy is the one the label means. Labels are never changed: they are
//! kept whole in `skelc markers` and in diagnostics' quotes.

use super::{CaptureSummary, MarkerColumn, TrcHeader};
use crate::diagnostics::{codes, words, Diagnostic};
use crate::resolve::suggest;

/// The subject of a label: the text before its first `:`, when both it
/// and the text after are not empty.
pub fn subject_of(label: &str) -> Option<&str> {
    let (subject, marker) = label.split_once(':')?;
    (!subject.is_empty() && !marker.is_empty()).then_some(subject)
}

/// The subjects of `markers`' labels, each once, in the order of their
/// first label.
pub fn subjects(markers: &[MarkerColumn]) -> Vec<String> {
    let mut found: Vec<String> = Vec::new();
    for subject in markers.iter().filter_map(|m| subject_of(&m.name)) {
        if !found.iter().any(|s| s == subject) {
            found.push(subject.to_string());
        }
    }
    found
}

/// One unique key per marker column, in column order: its label, except
/// for a label already used by an earlier column (a C3D capture may
/// repeat labels), which is written `LABEL#N`, N its 1-based point index
/// (the `point N` of diagnostics). Without repeated labels the keys are
/// the labels. `#N` is added again in the unlikely case that the capture
/// has a label spelt like the key already.
pub fn keys(markers: &[MarkerColumn]) -> Vec<String> {
    let labels: std::collections::HashSet<&str> = markers.iter().map(|m| m.name.as_str()).collect();
    let mut used: std::collections::HashSet<String> = std::collections::HashSet::new();
    markers
        .iter()
        .enumerate()
        .map(|(index, marker)| {
            let mut key = marker.name.clone();
            if used.contains(&key) {
                key = format!("{key}#{}", index + 1);
                while used.contains(&key) || labels.contains(key.as_str()) {
                    key = format!("{key}#{}", index + 1);
                }
            }
            used.insert(key.clone());
            key
        })
        .collect()
}

impl TrcHeader {
    /// The name a rule gives the marker of column `index`: its label,
    /// without the chosen subject's prefix when it has it.
    pub fn rule_name(&self, index: usize) -> Option<&str> {
        let label = self.markers.get(index)?.name.as_str();
        Some(self.strip_subject(label).unwrap_or(label))
    }

    fn strip_subject<'l>(&self, label: &'l str) -> Option<&'l str> {
        let subject = self.subject.as_deref()?;
        label.strip_prefix(subject)?.strip_prefix(':')
    }

    /// The names rules can give the capture's markers, in column order
    /// (for suggestions).
    pub fn rule_names(&self) -> impl Iterator<Item = &str> {
        (0..self.markers.len()).filter_map(|i| self.rule_name(i))
    }

    /// Every column a rule's marker `name` may mean: the columns labelled
    /// `name` exactly, else those labelled `SUBJECT:name` for the chosen
    /// subject, else point N for `LABEL#N` (`c7#23`: the key `skelc
    /// markers` prints for a repeated label; `c7#19` names the first
    /// copy alike). A copy of a repeated label that is dropped
    /// ([`TrcHeader::dropped`]) is left out. More than one column is an
    /// ambiguous name (E0314).
    pub fn columns_named(&self, name: &str) -> Vec<usize> {
        let live = |i: &usize| !self.dropped.contains(i);
        let exact: Vec<usize> = (0..self.markers.len())
            .filter(|&i| self.markers[i].name == name)
            .filter(live)
            .collect();
        if !exact.is_empty() {
            return exact;
        }
        let stripped: Vec<usize> = (0..self.markers.len())
            .filter(|&i| self.strip_subject(&self.markers[i].name) == Some(name))
            .filter(live)
            .collect();
        if !stripped.is_empty() {
            return stripped;
        }
        // `LABEL#N`: cheap to test before building every key.
        let Some((_, number)) = name.rsplit_once('#') else {
            return Vec::new();
        };
        let Some(index) = number.parse::<usize>().ok().and_then(|n| n.checked_sub(1)) else {
            return Vec::new();
        };
        if index >= self.markers.len() {
            return Vec::new();
        }
        // Point N's label (or its name without the subject) and `#N`; or
        // its key, should the capture spell a label `c7#23` already.
        let label = &self.markers[index].name;
        let rule_name = self.rule_name(index).unwrap_or(label);
        let suffix = format!("#{}", index + 1);
        let numbered = |base: &str| name.strip_prefix(base) == Some(suffix.as_str());
        if numbered(label) || numbered(rule_name) || keys(&self.markers)[index] == name {
            return vec![index];
        }
        Vec::new()
    }

    /// The subject of the labels, when they have one alone.
    pub(super) fn only_subject(&self) -> Option<String> {
        match self.subjects.as_slice() {
            [only] => Some(only.clone()),
            _ => None,
        }
    }

    /// Picks the subject whose prefix rules leave out: `wanted`
    /// (`--subject`), or else the only subject the labels have. An unknown
    /// `wanted` is E0316, with the subjects the capture has.
    pub fn choose_subject(&mut self, wanted: Option<&str>) -> Result<(), Diagnostic> {
        let Some(wanted) = wanted else {
            self.subject = self.only_subject();
            return Ok(());
        };
        if self.subjects.iter().any(|s| s == wanted) {
            self.subject = Some(wanted.to_string());
            return Ok(());
        }
        let listed: Vec<&str> = self.subjects.iter().map(String::as_str).collect();
        let d = Diagnostic::new(
            &codes::UNKNOWN_SUBJECT,
            format!("the capture `{}` has no subject `{wanted}`", self.file_name),
        )
        .with_primary(self.marker_row_span, "the capture's labels");
        let d = match listed.as_slice() {
            [] => d
                .with_note("no label has a `SUBJECT:` prefix")
                .with_help("leave `--subject` out: rules name this capture's labels as written"),
            _ => {
                let close = suggest::suggest(wanted, listed.iter().copied());
                d.with_note(format!(
                    "its labels are of {} {}",
                    words::noun_for(listed.len(), "subject"),
                    suggest::list(&listed)
                ))
                .with_help(
                    suggest::did_you_mean(&close)
                        .unwrap_or_else(|| format!("pass one of them: `--subject {}`", listed[0])),
                )
            }
        };
        Err(d)
    }

    /// E0315 when the labels are of several subjects and none was chosen,
    /// for a skeleton that needs the markers `absent` (as rules name them)
    /// that no label has as written.
    pub fn unchosen_subject(&self, absent: &[&str]) -> Option<Diagnostic> {
        if self.subject.is_some() || self.subjects.len() < 2 || absent.is_empty() {
            return None;
        }
        let listed: Vec<&str> = self.subjects.iter().map(String::as_str).collect();
        Some(
            Diagnostic::new(
                &codes::SEVERAL_SUBJECTS,
                format!(
                    "the capture `{}` holds {} subjects ({}): which one to use is unclear",
                    self.file_name,
                    listed.len(),
                    suggest::list(&listed)
                ),
            )
            .with_primary(self.marker_row_span, "labels `SUBJECT:MARKER` of several subjects")
            .with_note(format!(
                "the skeleton's markers (`{}`...) are in the capture under each subject's prefix",
                absent[0]
            ))
            .with_help(format!(
                "pass `--subject {}` (or another of them); a batch with `--subject A --subject B` builds one skeleton per subject",
                listed[0]
            )),
        )
    }

    /// Drops the copies of a repeated label that are a gap in every frame
    /// `summary` counted, where another copy is not: the label then means
    /// that one. Returns, per label, the copies dropped and the one kept.
    pub fn drop_empty_copies(&mut self, summary: &CaptureSummary) -> Vec<DroppedCopies> {
        let empty =
            |i: usize| summary.frames > 0 && summary.missing.get(i) == Some(&summary.frames);
        let mut done: Vec<DroppedCopies> = Vec::new();
        for (index, marker) in self.markers.iter().enumerate() {
            if done.iter().any(|d| d.label == marker.name) {
                continue;
            }
            let copies: Vec<usize> = (index..self.markers.len())
                .filter(|&i| self.markers[i].name == marker.name)
                .collect();
            let full: Vec<usize> = copies.iter().copied().filter(|&i| !empty(i)).collect();
            if let ([kept], true) = (full.as_slice(), copies.len() > 1) {
                done.push(DroppedCopies {
                    label: marker.name.clone(),
                    kept: *kept,
                    dropped: copies.into_iter().filter(|i| i != kept).collect(),
                });
            }
        }
        for copies in &done {
            self.dropped.extend(&copies.dropped);
        }
        done
    }

    /// Whether some label names several points (a C3D capture may repeat
    /// labels; a TRC may not).
    pub fn has_repeated_labels(&self) -> bool {
        let mut seen = std::collections::HashSet::new();
        !self.markers.iter().all(|m| seen.insert(m.name.as_str()))
    }
}

/// Adds to the W0311 of each label in `dropped` which points rules leave
/// out, and which one the label means.
pub fn note_dropped_copies(dropped: &[DroppedCopies], warnings: &mut [Diagnostic]) {
    for copies in dropped {
        // The message W0311 gives (`capture::c3d`): "... labels 2 points
        // `RANK` (points 12 and 40)".
        let named = format!(" points `{}` (points ", copies.label);
        let Some(warning) = warnings
            .iter_mut()
            .find(|d| d.code == &codes::C3D_DUPLICATE_LABEL && d.message.contains(&named))
        else {
            continue;
        };
        let points: Vec<String> = copies.dropped.iter().map(|i| (i + 1).to_string()).collect();
        // The label is no longer ambiguous: W0311's word on rules that use
        // it gives way to which point they read.
        warning
            .notes
            .retain(|n| !n.contains("a rule that uses this label is an error"));
        warning.help = Some(format!(
            "none needed: a rule that uses `{}` reads point {}",
            copies.label,
            copies.kept + 1
        ));
        warning.notes.push(format!(
            "{} {} {} a gap in every frame, so rules leave {} out: `{}` is point {}",
            words::noun_for(points.len(), "point"),
            suggest::list(&points.iter().map(String::as_str).collect::<Vec<_>>()).replace('`', ""),
            words::is_are(points.len()),
            if points.len() == 1 { "it" } else { "them" },
            copies.label,
            copies.kept + 1
        ));
    }
}

/// The copies of one repeated label: the point kept for rules, and those
/// dropped because they are a gap in every frame (0-based columns).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DroppedCopies {
    pub label: String,
    pub kept: usize,
    pub dropped: Vec<usize>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::SourceMap;

    fn header(labels: &[&str]) -> TrcHeader {
        let mut sources = SourceMap::new();
        let mut text = String::from("PathFileType\t4\t(X/Y/Z)\tt.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t1\t");
        text.push_str(&format!("{}\tmm\nFrame#\tTime", labels.len()));
        for label in labels {
            text.push_str(&format!("\t{label}\t\t"));
        }
        text.push_str("\n\t\tX1\n");
        let row: Vec<String> = (0..labels.len() * 3)
            .map(|v| format!("{}", v + 1))
            .collect();
        text.push_str(&format!("1\t0\t{}\n", row.join("\t")));
        let (reader, _) =
            super::super::TrcReader::open("t.trc", std::io::Cursor::new(text), &mut sources)
                .unwrap_or_else(|e| {
                    panic!("{:?}", e.iter().map(|d| &d.message).collect::<Vec<_>>())
                });
        reader.header().clone()
    }

    #[test]
    fn one_subject_is_stripped_and_a_full_label_still_matches() {
        let mut h = header(&["Justin:LFHD", "Justin:RFHD", "LASI"]);
        assert_eq!(h.subjects, vec!["Justin".to_string()]);
        assert_eq!(h.subject.as_deref(), Some("Justin"));
        assert_eq!(h.marker_index("LFHD"), Some(0));
        assert_eq!(h.marker_index("Justin:RFHD"), Some(1));
        assert_eq!(h.marker_index("LASI"), Some(2));
        assert_eq!(h.marker_index("Justin"), None);
        assert_eq!(h.rule_names().collect::<Vec<_>>(), ["LFHD", "RFHD", "LASI"]);
        h.choose_subject(None).expect("no choice needed");
        assert!(h.choose_subject(Some("Jutsin")).is_err());
    }

    #[test]
    fn several_subjects_need_a_choice_and_a_misspelt_one_is_suggested() {
        let mut h = header(&["Anna:LFHD", "Ben:LFHD", "Anna:RFHD", "Ben:RFHD"]);
        assert_eq!(h.subjects, vec!["Anna".to_string(), "Ben".to_string()]);
        assert_eq!(h.marker_index("LFHD"), None);
        let e = h.unchosen_subject(&["LFHD"]).expect("E0315");
        assert_eq!(e.code.id, "E0315");
        assert!(e.message.contains("`Anna` and `Ben`"), "{}", e.message);
        let e = h.choose_subject(Some("Bne")).expect_err("E0316");
        assert_eq!(e.code.id, "E0316");
        assert_eq!(e.help.as_deref(), Some("did you mean `Ben`?"));
        h.choose_subject(Some("Ben"))
            .expect("a subject of the capture");
        assert_eq!(h.marker_index("LFHD"), Some(1));
        assert_eq!(h.marker_index("RFHD"), Some(3));
        assert_eq!(h.marker_index("Anna:RFHD"), Some(2));
        assert!(h.unchosen_subject(&["LFHD"]).is_none());
    }

    #[test]
    fn a_repeated_label_is_ambiguous_until_its_empty_copy_is_dropped() {
        // A TRC may not repeat a name (E0305): the copies are renamed
        // after reading, as a C3D's would be read.
        let mut h = header(&["RANK", "RKNE", "RANK2", "RKNE2"]);
        h.markers[2].name = "RANK".into();
        h.markers[3].name = "RKNE".into();
        assert_eq!(h.columns_named("RANK"), vec![0, 2]);
        assert_eq!(h.columns_named("RANK#3"), vec![2]);
        assert_eq!(h.columns_named("RANK#1"), vec![0]);
        assert_eq!(h.columns_named("RANK#2"), Vec::<usize>::new());
        assert_eq!(h.columns_named("RANK#03"), Vec::<usize>::new());
        assert!(h.has_repeated_labels());
        let mut summary = CaptureSummary::new(4);
        summary.frames = 10;
        summary.missing = vec![0, 10, 10, 3];
        let dropped = h.drop_empty_copies(&summary);
        // The copy of RKNE that holds data is point 4: the empty point 2 is
        // dropped.
        assert_eq!(
            dropped,
            vec![
                DroppedCopies {
                    label: "RANK".into(),
                    kept: 0,
                    dropped: vec![2]
                },
                DroppedCopies {
                    label: "RKNE".into(),
                    kept: 3,
                    dropped: vec![1]
                }
            ]
        );
        assert_eq!(h.columns_named("RANK"), vec![0]);
        assert_eq!(h.columns_named("RKNE"), vec![3]);
        // The key of a dropped point still names it.
        assert_eq!(h.columns_named("RANK#3"), vec![2]);
    }
}
