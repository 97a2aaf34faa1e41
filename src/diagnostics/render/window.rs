//! Long lines for the `human` format: a label on a line of a thousand
//! columns (a TRC header line, an XML file written on one line) shows a
//! window of about [`WIDTH`] columns around the label, with the elided
//! parts written as `...`, the way rustc trims long lines.
//!
//! codespan-reporting prints every line it shows whole, so the renderer
//! hands it a [`Windowed`] view of the sources instead of the
//! [`SourceMap`]: for each file a diagnostic labels, the lines it will show
//! are copied into a small text of their own, long ones cut down to
//! windows, and the labels' byte ranges are moved into that text. Line
//! numbers and the column of the `┌─ file:line:col` locus are still those
//! of the original file; only the text shown is shortened. Windows are cut
//! between characters, never inside one.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::ops::Range;

use codespan_reporting::files::{Error, Files};
use codespan_reporting::term::Config;
use unicode_width::UnicodeWidthChar;

use crate::source::{FileId, SourceFile, SourceMap};

/// The most columns of one line shown around its labels (more only when
/// one line holds labels too far apart to share a window: each gets its
/// own window of context).
pub const WIDTH: usize = 120;

/// What stands for the elided part of a line.
const ELLIPSIS: &str = "...";

/// A label longer than this many columns shows its first and last
/// [`LONG_LABEL_END`] columns, with its middle elided.
const LONG_LABEL: usize = WIDTH - 20;
const LONG_LABEL_END: usize = 40;

/// The least context kept on each side of a label when several labels of
/// one line share the width.
const MIN_CONTEXT: usize = 10;

/// Windows closer than this many columns are joined: an ellipsis would
/// hide almost nothing.
const JOIN_GAP: usize = 8;

/// A window this close to an end of its line reaches it: the line's start
/// (or end) is worth the few columns more.
const END_GAP: usize = 2 * MIN_CONTEXT;

/// The tab width codespan-reporting expands tabs to (its default
/// configuration, which the renderer uses).
fn tab_width() -> usize {
    Config::default().tab_width.max(1)
}

/// The sources as one diagnostic should show them; see the module doc.
pub struct Windowed<'a> {
    sources: &'a SourceMap,
    views: HashMap<FileId, View>,
}

/// The lines of one file that a diagnostic shows, as a text of their own.
struct View {
    text: String,
    /// Sorted by `index`.
    lines: Vec<ViewLine>,
}

/// One line of the original file in a [`View`].
struct ViewLine {
    /// The 0-based line index in the file's text.
    index: usize,
    /// Its bytes in the view's text, line end included.
    range: Range<usize>,
    /// The pieces that make it up, in order; their original ranges tile
    /// the original line (line end included).
    pieces: Vec<Piece>,
}

/// A run of original text copied as is, or an elided run written as `...`.
struct Piece {
    original: Range<usize>,
    shown: Range<usize>,
    elided: bool,
}

impl<'a> Windowed<'a> {
    /// The view of `sources` for a diagnostic whose labels cover `labels`
    /// (byte ranges clamped into their files, on character boundaries).
    /// Returns the view and the labels' ranges in it, in the same order.
    pub fn new(
        sources: &'a SourceMap,
        labels: &[(FileId, Range<usize>)],
    ) -> (Windowed<'a>, Vec<Range<usize>>) {
        let mut by_file: BTreeMap<FileId, Vec<Range<usize>>> = BTreeMap::new();
        for (file, range) in labels {
            by_file.entry(*file).or_default().push(range.clone());
        }
        let mut views = HashMap::new();
        for (file, ranges) in by_file {
            if let Some(view) = View::new(sources.get(file), &ranges) {
                views.insert(file, view);
            }
        }
        let windowed = Windowed { sources, views };
        let moved = labels
            .iter()
            .map(|(file, range)| match windowed.views.get(file) {
                Some(view) => {
                    let file = sources.get(*file);
                    let start = view.shown_offset(file, range.start, false);
                    let end = view.shown_offset(file, range.end, true).max(start);
                    start..end
                }
                None => range.clone(),
            })
            .collect();
        (windowed, moved)
    }
}

impl View {
    /// The view of `file` for labels over `ranges`; `None` when every line
    /// shown is short enough to be shown whole (the file is used as is).
    fn new(file: &SourceFile, ranges: &[Range<usize>]) -> Option<View> {
        let config = Config::default();
        // Which lines codespan-reporting shows, and where on each line the
        // labels are (character ranges).
        let mut shown: BTreeSet<usize> = BTreeSet::new();
        let mut marks: BTreeMap<usize, Vec<Range<usize>>> = BTreeMap::new();
        for range in ranges {
            let start_line = file.line_index(range.start);
            let end_line = file.line_index(range.end);
            shown.insert(start_line);
            shown.insert(end_line);
            if start_line == end_line {
                marks
                    .entry(start_line)
                    .or_default()
                    .push(range.start..range.end);
            } else {
                marks
                    .entry(start_line)
                    .or_default()
                    .push(range.start..range.start);
                marks
                    .entry(end_line)
                    .or_default()
                    .push(range.end..range.end);
                let after_start = (start_line + 1)..=(start_line + config.start_context_lines);
                let before_end = end_line.saturating_sub(config.end_context_lines)..end_line;
                for line in after_start.chain(before_end) {
                    if line > start_line && line < end_line {
                        shown.insert(line);
                    }
                }
            }
        }
        // A single line between two shown lines is shown too.
        let gaps: Vec<usize> = shown
            .iter()
            .zip(shown.iter().skip(1))
            .filter(|(a, b)| **b == **a + 2)
            .map(|(a, _)| a + 1)
            .collect();
        shown.extend(gaps);
        let is_long = |line: usize| is_long(content(file, line));
        if !shown.iter().any(|&line| is_long(line)) {
            return None;
        }
        let mut view = View {
            text: String::new(),
            lines: Vec::new(),
        };
        for line in shown {
            let marks = marks.get(&line).map(Vec::as_slice).unwrap_or(&[]);
            view.push_line(file, line, marks);
        }
        Some(view)
    }

    /// Appends original line `index` to the view, windowed around `marks`
    /// (byte ranges in the file's text) when it is long.
    fn push_line(&mut self, file: &SourceFile, index: usize, marks: &[Range<usize>]) {
        let whole = file.line_range(index);
        let text = content(file, index);
        let content_end = whole.start + text.len();
        let start = self.text.len();
        let mut pieces = Vec::new();
        let mut copy = |view: &mut String, original: Range<usize>, elided: bool| {
            let at = view.len();
            if elided {
                view.push_str(ELLIPSIS);
            } else {
                view.push_str(&file.text[original.clone()]);
            }
            pieces.push(Piece {
                original,
                shown: at..view.len(),
                elided,
            });
        };
        if !is_long(text) {
            copy(&mut self.text, whole.clone(), false);
        } else {
            // The marks as byte ranges of `text`, each covering at least
            // one character (codespan draws a caret for an empty label).
            let marks: Vec<Range<usize>> = marks
                .iter()
                .map(|m| {
                    let s = m.start.clamp(whole.start, content_end) - whole.start;
                    let e = (m.end.clamp(whole.start, content_end) - whole.start).max(s);
                    let e = if e == s { next_char(text, s) } else { e };
                    s..e
                })
                .collect();
            let mut at = whole.start;
            for segment in windows(text, &marks) {
                let (from, to) = (whole.start + segment.start, whole.start + segment.end);
                if from > at {
                    copy(&mut self.text, at..from, true);
                }
                copy(&mut self.text, from..to, false);
                at = to;
            }
            if at < content_end {
                copy(&mut self.text, at..content_end, true);
            }
            if content_end < whole.end {
                copy(&mut self.text, content_end..whole.end, false);
            }
        }
        self.lines.push(ViewLine {
            index,
            range: start..self.text.len(),
            pieces,
        });
    }

    /// Where original byte `byte` of `file` lies in the view. A byte inside
    /// an elided run lands on the `...` (its start, or its end when `end`).
    fn shown_offset(&self, file: &SourceFile, byte: usize, end: bool) -> usize {
        let index = file.line_index(byte);
        let Some(line) = self.line(index) else {
            return self.text.len();
        };
        for piece in &line.pieces {
            let inside = piece.original.start <= byte
                && (byte < piece.original.end || (end && byte == piece.original.end));
            if !inside {
                continue;
            }
            return match (piece.elided, end) {
                (false, _) => piece.shown.start + (byte - piece.original.start),
                (true, true) if byte > piece.original.start => piece.shown.end,
                (true, _) => piece.shown.start,
            };
        }
        line.range.end
    }

    /// The original byte shown at view byte `byte` (the start of the
    /// elided run for a byte of `...`).
    fn original_offset(&self, byte: usize) -> Option<usize> {
        let line = &self.lines[self.line_at(byte)?];
        let piece = line
            .pieces
            .iter()
            .find(|p| byte < p.shown.end)
            .or(line.pieces.last())?;
        Some(if piece.elided {
            piece.original.start
        } else {
            (piece.original.start + byte.saturating_sub(piece.shown.start)).min(piece.original.end)
        })
    }

    fn line(&self, index: usize) -> Option<&ViewLine> {
        self.lines
            .binary_search_by_key(&index, |l| l.index)
            .ok()
            .map(|i| &self.lines[i])
    }

    /// The position in `lines` of the line holding view byte `byte`.
    fn line_at(&self, byte: usize) -> Option<usize> {
        if self.lines.is_empty() {
            return None;
        }
        Some(
            match self.lines.binary_search_by_key(&byte, |l| l.range.start) {
                Ok(i) => i,
                Err(i) => i.saturating_sub(1),
            },
        )
    }

    /// The 0-based original line index of view byte `byte`.
    fn line_index(&self, byte: usize) -> usize {
        self.line_at(byte).map_or(0, |i| self.lines[i].index)
    }

    /// The view range of original line `index`: empty for a line the view
    /// does not hold (codespan-reporting asks for the lines inside a
    /// multi-line label, but shows only some of them).
    fn line_range(&self, index: usize) -> Range<usize> {
        match self.lines.binary_search_by_key(&index, |l| l.index) {
            Ok(i) => self.lines[i].range.clone(),
            Err(i) => {
                let at = self.lines.get(i).map_or(self.text.len(), |l| l.range.start);
                at..at
            }
        }
    }
}

/// The windows (byte ranges of a long line's `text`) to show for labels
/// at `marks` (byte ranges of `text`). The work is bounded by the width
/// shown, not by the line: a line of a megabyte costs what one of 200
/// columns does, however many diagnostics show it.
fn windows(text: &str, marks: &[Range<usize>]) -> Vec<Range<usize>> {
    // What must stay visible: each mark, or both ends of a long one.
    let mut keep: Vec<Range<usize>> = Vec::new();
    for mark in marks {
        if columns_between(text, mark.start, mark.end, LONG_LABEL) > LONG_LABEL {
            let head_end = walk_right(text, mark.start, LONG_LABEL_END).min(mark.end);
            let tail_start = walk_left(text, mark.end, LONG_LABEL_END).max(head_end);
            keep.push(mark.start..head_end);
            keep.push(tail_start..mark.end);
        } else {
            keep.push(mark.clone());
        }
    }
    if keep.is_empty() {
        // A line shown for context only: its start.
        keep.push(0..0);
    }
    keep.sort_by_key(|r| (r.start, r.end));
    let mut clusters: Vec<Range<usize>> = Vec::new();
    for range in keep {
        match clusters.last_mut() {
            Some(last) if range.start <= last.end => last.end = last.end.max(range.end),
            _ => clusters.push(range),
        }
    }
    // Share the width out as context around each cluster.
    let kept: usize = clusters
        .iter()
        .map(|c| columns_between(text, c.start, c.end, WIDTH))
        .sum();
    let context = (WIDTH.saturating_sub(kept) / clusters.len()).max(2 * MIN_CONTEXT);
    let windows = clusters.iter().map(|cluster| {
        let left = walk_left(text, cluster.start, context / 2);
        let used_left = columns_between(text, left, cluster.start, context);
        let right = walk_right(text, cluster.end, context - used_left);
        let used_right = columns_between(text, cluster.end, right, context);
        // Give what the right could not use back to the left.
        let left = walk_left(text, cluster.start, context - used_right);
        left..right
    });
    // Join windows that (nearly) touch, and reach the line's ends when an
    // ellipsis would hide almost nothing there.
    let mut joined: Vec<Range<usize>> = Vec::new();
    for window in windows {
        match joined.last_mut() {
            Some(last)
                if window.start <= last.end
                    || columns_between(text, last.end, window.start, JOIN_GAP) <= JOIN_GAP =>
            {
                last.end = last.end.max(window.end)
            }
            _ => joined.push(window),
        }
    }
    if let Some(first) = joined.first_mut() {
        if columns_between(text, 0, first.start, END_GAP) <= END_GAP {
            first.start = 0;
        }
    }
    if let Some(last) = joined.last_mut() {
        if columns_between(text, last.end, text.len(), END_GAP) <= END_GAP {
            last.end = text.len();
        }
    }
    joined
}

/// Whether a line is wider than [`WIDTH`], looking at no more of it than
/// that.
fn is_long(text: &str) -> bool {
    text.len() > WIDTH && columns_between(text, 0, text.len(), WIDTH) > WIDTH
}

/// The columns a character takes, as codespan-reporting draws it (tabs at
/// their widest). Zero-width characters count one here, so that walking a
/// budget of columns always ends.
fn char_columns(c: char) -> usize {
    match c {
        '\t' => tab_width(),
        c => c.width().unwrap_or(0).max(1),
    }
}

/// The columns of `text[from..to]`, counted up to just past `cap`.
fn columns_between(text: &str, from: usize, to: usize, cap: usize) -> usize {
    let mut columns = 0;
    for c in text[from..to.max(from)].chars() {
        columns += char_columns(c);
        if columns > cap {
            break;
        }
    }
    columns
}

/// The furthest character boundary left of `from` with at most `columns`
/// columns between it and `from`.
fn walk_left(text: &str, from: usize, columns: usize) -> usize {
    let mut used = 0;
    let mut at = from;
    for (i, c) in text[..from].char_indices().rev() {
        used += char_columns(c);
        if used > columns {
            break;
        }
        at = i;
    }
    at
}

/// The furthest character boundary right of `from` with at most `columns`
/// columns between `from` and it.
fn walk_right(text: &str, from: usize, columns: usize) -> usize {
    let mut used = 0;
    let mut at = from;
    for (i, c) in text[from..].char_indices() {
        used += char_columns(c);
        if used > columns {
            break;
        }
        at = from + i + c.len_utf8();
    }
    at
}

/// The boundary after the character at `at` (`at` itself at the end).
fn next_char(text: &str, at: usize) -> usize {
    text[at..].chars().next().map_or(at, |c| at + c.len_utf8())
}

/// A line's text without its line end.
fn content(file: &SourceFile, line: usize) -> &str {
    let range = file.line_range(line);
    let text = &file.text[range];
    text.strip_suffix('\n')
        .map(|t| t.strip_suffix('\r').unwrap_or(t))
        .unwrap_or(text)
}

impl<'a> Files<'a> for Windowed<'a> {
    type FileId = FileId;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: FileId) -> Result<&'a str, Error> {
        Files::name(self.sources, id)
    }

    fn source(&'a self, id: FileId) -> Result<&'a str, Error> {
        match self.views.get(&id) {
            Some(view) => Ok(view.text.as_str()),
            None => Files::source(self.sources, id),
        }
    }

    fn line_index(&'a self, id: FileId, byte_index: usize) -> Result<usize, Error> {
        match self.views.get(&id) {
            Some(view) => Ok(view.line_index(byte_index)),
            None => Files::line_index(self.sources, id, byte_index),
        }
    }

    fn line_number(&'a self, id: FileId, line_index: usize) -> Result<usize, Error> {
        Files::line_number(self.sources, id, line_index)
    }

    fn line_range(&'a self, id: FileId, line_index: usize) -> Result<Range<usize>, Error> {
        match self.views.get(&id) {
            Some(view) => Ok(view.line_range(line_index)),
            None => Files::line_range(self.sources, id, line_index),
        }
    }

    fn column_number(
        &'a self,
        id: FileId,
        line_index: usize,
        byte_index: usize,
    ) -> Result<usize, Error> {
        match self.views.get(&id) {
            Some(view) => {
                let file = self.sources.get(id);
                let original = view.original_offset(byte_index).unwrap_or(0);
                Ok(file.line_column(original).1)
            }
            None => Files::column_number(self.sources, id, line_index, byte_index),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shown(line: &str, marks: &[(usize, usize)]) -> String {
        let marks: Vec<Range<usize>> = marks.iter().map(|&(s, e)| s..e).collect();
        let mut sources = SourceMap::new();
        let file = sources.add("a.trc", format!("{line}\nnext\n"));
        let labels: Vec<_> = marks.iter().map(|m| (file, m.clone())).collect();
        let (windowed, moved) = Windowed::new(&sources, &labels);
        let text = windowed.source(file).unwrap_or_default();
        // Every label still covers the text it covered, or an ellipsis.
        for (mark, range) in marks.iter().zip(&moved) {
            let original = &sources.text(file)[mark.clone()];
            let now = &text[range.clone()];
            assert!(
                now == original || now.contains(ELLIPSIS),
                "{original:?} became {now:?}"
            );
        }
        text.lines().next().unwrap_or_default().to_string()
    }

    #[test]
    fn a_short_line_is_shown_whole() {
        let mut sources = SourceMap::new();
        let file = sources.add("a.skel", "joint a = X\n");
        let (windowed, moved) = Windowed::new(&sources, &[(file, 6..7)]);
        assert!(windowed.views.is_empty());
        assert_eq!(moved, vec![6..7]);
    }

    #[test]
    fn a_label_in_the_middle_of_a_long_line_gets_a_window() {
        let line = "x".repeat(700) + "LABEL" + &"y".repeat(800);
        let out = shown(&line, &[(700, 705)]);
        assert!(out.starts_with("...x") && out.ends_with("y..."), "{out}");
        assert!(out.contains("LABEL"));
        assert!(
            columns_between(&out, 0, out.len(), usize::MAX) <= WIDTH + 2 * ELLIPSIS.len(),
            "{}",
            out.len()
        );
    }

    #[test]
    fn labels_at_the_ends_keep_the_ends() {
        let line = "LABEL".to_string() + &"y".repeat(1500) + "END";
        let out = shown(&line, &[(0, 5)]);
        assert!(out.starts_with("LABEL") && out.ends_with("..."), "{out}");
        let out = shown(&line, &[(1505, 1508)]);
        assert!(out.starts_with("...") && out.ends_with("END"), "{out}");
    }

    #[test]
    fn windows_never_cut_a_character() {
        let line = "é".repeat(700) + "LABEL" + &"日本".repeat(400);
        let start = "é".len() * 700;
        let out = shown(&line, &[(start, start + 5)]);
        assert!(out.contains("LABEL"));
        assert!(columns_between(&out, 0, out.len(), usize::MAX) <= WIDTH + 2 * ELLIPSIS.len());
    }

    #[test]
    fn a_long_label_shows_both_its_ends() {
        let line = "a".repeat(200) + "[" + &"b".repeat(1000) + "]" + &"c".repeat(200);
        let out = shown(&line, &[(200, 1202)]);
        assert!(out.contains("[bbb") && out.contains("bbb]"), "{out}");
        assert!(
            columns_between(&out, 0, out.len(), usize::MAX) <= WIDTH + 4 * ELLIPSIS.len(),
            "{out}"
        );
    }

    #[test]
    fn far_apart_labels_get_a_window_each() {
        let line = "A".to_string() + &"x".repeat(1500) + "B";
        let out = shown(&line, &[(0, 1), (1501, 1502)]);
        assert!(out.starts_with('A') && out.ends_with('B'), "{out}");
        assert!(out.contains(ELLIPSIS));
    }

    #[test]
    fn the_locus_column_is_the_original_column() {
        let mut sources = SourceMap::new();
        let line = "é".repeat(900) + "LABEL";
        let file = sources.add("a.trc", format!("first\n{line}\n"));
        let at = 6 + "é".len() * 900;
        let (windowed, moved) = Windowed::new(&sources, &[(file, at..at + 5)]);
        let location = windowed.location(file, moved[0].start);
        let location = location.map(|l| (l.line_number, l.column_number));
        assert_eq!(location.ok(), Some((2, 901)));
    }

    #[test]
    fn a_label_over_several_lines_from_a_long_one_renders() {
        use crate::diagnostics::{codes, Diagnostic};
        use crate::source::Span;
        let mut sources = SourceMap::new();
        let long = "x".repeat(1000);
        let text = format!("{long}START{long}\nmiddle\n{long}END{long}\nlast\n");
        let file = sources.add("a.xml", text.clone());
        let start = text.find("START").unwrap_or(0);
        let end = text.find("END").unwrap_or(0) + 3;
        let diagnostic = Diagnostic::new(&codes::UNKNOWN_NAME, "spans lines")
            .with_primary(Span::new(file, start..end), "from here to there")
            .with_secondary(Span::new(file, 0..1), "the first character");
        let out = super::super::human(&diagnostic, &sources, false);
        assert!(
            out.contains("START") && out.contains("END") && out.contains("middle"),
            "{out}"
        );
        assert!(out.contains("a.xml:1:1001"), "{out}");
        assert!(out.lines().all(|l| l.chars().count() < 200), "{out}");
    }
}
