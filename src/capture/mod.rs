//! The capture stage: a streaming TRC reader.
//!
//! TRC text in (any [`std::io::BufRead`]; the CLI opens the file), a
//! [`TrcHeader`] and a stream of [`Frame`]s out. Positions are
//! `glam::DVec3` in the capture's own units; a missing marker is `None`,
//! and [`Frame::gaps`] says how its gap was written (empty cells, NaN, or
//! an exact (0, 0, 0) triple, unless [`TrcReader::keep_zeros`] reads those
//! as data).
//! Picking one frame reads only up to it, and a pass over all frames holds
//! one row at a time. See `docs/trc.md` for the variations of the format
//! this reader accepts and what it does with each.

pub mod c3d;
mod header;
pub mod labels;
mod read_ahead;
mod row;
mod source;
mod summary;

use std::io::BufRead;

use glam::DVec3;

use crate::diagnostics::{codes, words, Diagnostic};
use crate::source::{FileId, SourceMap, Span};
use crate::syntax::ast::Unit;

pub use c3d::{C3dInfo, C3dOptions, C3dReader, Processor, Storage};
pub use header::MAX_MARKERS;
pub use read_ahead::FrameBatch;
pub use source::{open, CaptureReader, FrameSource, OpenOptions, Peeked};
pub use summary::{CaptureSummary, MarkerGaps};

/// One marker of the capture: its name and where the name is written.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerColumn {
    /// The name exactly as written (trimmed): an opaque string.
    pub name: String,
    /// The name in the marker row (line 4) of the TRC.
    pub span: Span,
}

/// What the header (lines 1 to 5) says, with spans into the TRC.
#[derive(Debug, Clone)]
pub struct TrcHeader {
    /// The display name of the capture file.
    pub file_name: String,
    pub data_rate: f64,
    pub units: Unit,
    /// `NumFrames` as declared (a hint: the rows win).
    pub declared_frames: Option<u64>,
    pub markers: Vec<MarkerColumn>,
    /// The whole marker-name row (line 4), for notes such as "the capture's
    /// markers are listed here".
    pub marker_row_span: Span,
    /// The `Units` value in line 3.
    pub units_span: Span,
    /// The number after `PathFileType` on line 1 (3 and 4 are seen; it is
    /// informational).
    pub path_type: Option<i64>,
    /// `CameraRate` as declared.
    pub camera_rate: Option<f64>,
    /// The `DataRate` value in line 3.
    pub data_rate_span: Span,
    /// `NumMarkers` as declared (the names of line 4 win).
    pub declared_markers: u64,
    /// The `NumMarkers` value in line 3.
    pub declared_markers_span: Span,
    /// The `NumFrames` value in line 3, when there is one.
    pub declared_frames_span: Option<Span>,
    /// `OrigDataStartFrame` as declared.
    pub orig_data_start_frame: Option<i64>,
    /// The header's text in the [`SourceMap`] (lines 1-5, named by the
    /// capture's file name; for a C3D capture, the description of its
    /// parameters, named `FILE (parameters)`).
    pub header_file: FileId,
    /// Set when the capture is a C3D file: its processor, storage and
    /// layout. The spans above then point into the description.
    pub c3d: Option<C3dInfo>,
    /// The subjects of the labels (`Justin` of `Justin:LFHD`), each once,
    /// in the order of their first label.
    pub subjects: Vec<String>,
    /// The subject whose prefix rules leave out: the only one, or the one
    /// `--subject` picked ([`TrcHeader::choose_subject`]).
    pub subject: Option<String>,
    /// Columns no rule means by their label: copies of a repeated label
    /// that are a gap in every frame ([`TrcHeader::drop_empty_copies`]).
    pub dropped: Vec<usize>,
}

impl TrcHeader {
    /// The column a rule's marker `name` means (see
    /// [`TrcHeader::columns_named`]): the first of them.
    pub fn marker_index(&self, name: &str) -> Option<usize> {
        self.columns_named(name).first().copied()
    }

    /// The subject fields of a header whose markers are `markers`: their
    /// subjects, and the only one chosen.
    fn with_subjects(mut self) -> TrcHeader {
        self.subjects = labels::subjects(&self.markers);
        self.subject = self.only_subject();
        self
    }

    /// The 0-based data columns (TAB fields of a row) of marker `index`:
    /// marker k owns columns 2+3k .. 2+3k+2, whatever the spacing of the
    /// names on line 4.
    pub fn data_columns(index: usize) -> std::ops::Range<usize> {
        2 + 3 * index..2 + 3 * index + 3
    }
}

/// How a gap (a marker missing in a row) is written in the capture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum GapKind {
    /// An empty or blank cell, or a row cut short before the marker.
    Empty,
    /// `NaN` in any case.
    NaN,
    /// Exactly (0, 0, 0), the way several writers mark a gap.
    Zeros,
    /// A negative residual (the fourth word of a C3D point): the C3D way
    /// to mark a point invalid in a frame.
    Residual,
}

impl GapKind {
    /// The encoding in words, for diagnostics: "empty cells", "NaN",
    /// "0, 0, 0".
    pub fn describe(self) -> &'static str {
        match self {
            GapKind::Empty => "empty cells",
            GapKind::NaN => "NaN",
            GapKind::Zeros => "0, 0, 0",
            GapKind::Residual => "a negative residual",
        }
    }
}

/// One data row.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Frame {
    /// The Frame# as written.
    pub number: i64,
    /// The Time as written, in seconds.
    pub time: f64,
    /// The 1-based line of the row in the TRC.
    pub line: usize,
    /// One entry per marker of the header, in header order; `None` where
    /// any of the three cells is empty or NaN, or all three are exactly 0
    /// (unless the reader keeps zeros).
    pub positions: Vec<Option<DVec3>>,
    /// Beside `positions`: how each missing marker is written (`None`
    /// where the marker is present). Only this row's; the reader keeps no
    /// history of cells.
    pub gaps: Vec<Option<GapKind>>,
}

/// What the reader remembers about the rows it has read, for the checks
/// that need the whole file.
#[derive(Debug, Default)]
struct RowHistory {
    rows: u64,
    /// Rows that were reported as errors (they still count as rows of the
    /// file when comparing with `NumFrames`).
    failed_rows: u64,
    first_number: Option<i64>,
    last_number: i64,
    last_time: f64,
    /// The 1-based line of an empty line seen after the data started.
    blank_after_data: Option<usize>,
    reported_blank: bool,
    reported_numbering: bool,
    reported_time: bool,
    /// The TAB fields of the row before a cut one (set with `cut_row`).
    last_fields: usize,
    /// The last line, cut in the middle (see [`TrcReader::is_cut_row`]).
    cut_row: Option<CutRow>,
}

/// A last line that stops in the middle of a row: no line end and fewer
/// fields than the row before it.
#[derive(Debug)]
struct CutRow {
    /// Its 1-based line.
    line: usize,
    fields: usize,
    text: String,
}

/// The TAB-separated fields of a line.
fn field_count(line: &[u8]) -> usize {
    memchr::memchr_iter(b'\t', line).count() + 1
}

/// Reads a TRC capture row by row.
///
/// The reader holds one line buffer and the header; memory does not grow
/// with the number of frames. Warnings found while reading rows (frame
/// numbers going back, data after an empty line) are kept, at most one of
/// each kind, and returned by [`TrcReader::finish`].
pub struct TrcReader<R: BufRead> {
    header: TrcHeader,
    input: R,
    /// The current line's bytes, line end removed; reused for every row.
    line: Vec<u8>,
    /// The last row read, when `line` holds a later line: the two buffers
    /// swap at each row, so that a last line cut short can be told from
    /// the row before it without counting the fields of every row.
    previous_row: Vec<u8>,
    /// `line` holds the row last returned (it goes to `previous_row`
    /// before the next line is read).
    line_is_row: bool,
    /// 0-based index of the next line to read.
    next_line: usize,
    /// Line 5 was a data row and sits in `line`, not yet returned.
    pending_row: bool,
    at_end: bool,
    /// Read exact (0, 0, 0) triples as data (`--keep-zeros`).
    keep_zeros: bool,
    /// Per marker, whether its positions are converted (see
    /// [`TrcReader::read_only`]); `None` converts every marker.
    read: Option<Vec<bool>>,
    history: RowHistory,
    warnings: Vec<Diagnostic>,
}

/// The longest line the reader keeps, in bytes. A row of the most markers
/// a capture may name ([`MAX_MARKERS`], three cells of about twenty
/// characters each) is about 6 MB; a longer line is a broken or hostile
/// file, and keeping it would let one line take memory without bound.
pub const MAX_LINE_BYTES: usize = 16 * 1024 * 1024;

/// What [`read_line`] found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LineRead {
    /// A line is in the buffer.
    Line,
    /// The last line of the input is in the buffer, and the input ended
    /// before its line end: a file without a final newline, or one cut
    /// in the middle of its last line.
    Unterminated,
    /// The input has ended.
    End,
    /// The line was longer than [`MAX_LINE_BYTES`]: it was read to its end
    /// but only its first [`MAX_LINE_BYTES`] bytes are in the buffer.
    TooLong { bytes: u64 },
}

/// Reads one line into `buffer` (cleared first) without its `\n` and every
/// `\r` before it, keeping at most [`MAX_LINE_BYTES`] bytes of it.
fn read_line<R: BufRead>(input: &mut R, buffer: &mut Vec<u8>) -> std::io::Result<LineRead> {
    buffer.clear();
    let mut bytes: u64 = 0;
    let mut found_end = false;
    loop {
        let available = match input.fill_buf() {
            Ok(available) => available,
            Err(err) if err.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(err) => return Err(err),
        };
        if available.is_empty() {
            break;
        }
        let (part, used) = match memchr::memchr(b'\n', available) {
            Some(i) => {
                found_end = true;
                (&available[..i], i + 1)
            }
            None => (available, available.len()),
        };
        let room = MAX_LINE_BYTES.saturating_sub(buffer.len());
        buffer.extend_from_slice(&part[..part.len().min(room)]);
        bytes += part.len() as u64;
        input.consume(used);
        if found_end {
            break;
        }
    }
    if bytes == 0 && !found_end {
        return Ok(LineRead::End);
    }
    if bytes > MAX_LINE_BYTES as u64 {
        return Ok(LineRead::TooLong { bytes });
    }
    while buffer.last() == Some(&b'\r') {
        buffer.pop();
    }
    Ok(if found_end {
        LineRead::Line
    } else {
        LineRead::Unterminated
    })
}

/// The error for a line above [`MAX_LINE_BYTES`]; `span` covers the start
/// of the line.
fn line_too_long(file_name: &str, line_number: usize, bytes: u64, span: Span) -> Diagnostic {
    Diagnostic::new(
        &codes::LINE_TOO_LONG,
        format!(
            "line {line_number} of `{file_name}` is {bytes} bytes long, more than the {MAX_LINE_BYTES} bytes skelc reads in one line"
        ),
    )
    .with_primary(span, "this line is too long")
    .with_note("the rest of the capture is not read")
    .with_help("check that this is a TRC capture with one frame per line")
}

/// The first bytes of an over-long line, cut at a character boundary, for
/// a snippet that shows where it starts without keeping all of it.
fn line_start(line: &[u8]) -> String {
    const SHOWN: usize = 80;
    let mut text = String::from_utf8_lossy(line.get(..SHOWN).unwrap_or(line)).into_owned();
    // A multi-byte character cut at the end became U+FFFD; drop it.
    if line.len() > SHOWN && text.ends_with('\u{fffd}') {
        text.pop();
    }
    text
}

fn io_diagnostic(file_name: &str, err: &std::io::Error, span: Span) -> Diagnostic {
    Diagnostic::new(
        &codes::NOT_A_TRC,
        format!("`{file_name}` could not be read to the end: {err}"),
    )
    .with_primary(span, "reading stopped after this")
    .with_help("check that the file is readable and not being written to")
}

impl<R: BufRead> TrcReader<R> {
    /// Reads the header. Header problems that make the data unreadable
    /// are returned as `Err`; warnings about the header are returned beside
    /// the reader. The header lines are added to `sources` under
    /// `file_name`.
    pub fn open(
        file_name: &str,
        mut input: R,
        sources: &mut SourceMap,
    ) -> Result<(TrcReader<R>, Vec<Diagnostic>), Vec<Diagnostic>> {
        let mut text = header::HeaderText::new();
        let mut line = Vec::new();
        let mut read_error = None;
        let mut too_long = None;
        for index in 0..5 {
            match read_line(&mut input, &mut line) {
                Ok(LineRead::TooLong { bytes }) => {
                    too_long = Some((index, bytes));
                    break;
                }
                Ok(LineRead::Line | LineRead::Unterminated) => {
                    let mut bytes: &[u8] = &line;
                    if index == 0 {
                        bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
                    }
                    text.push(&String::from_utf8_lossy(bytes));
                }
                Ok(LineRead::End) => break,
                Err(err) => {
                    read_error = Some(err);
                    break;
                }
            }
        }
        let lines_read = text.lines.len();
        let file = sources.add_snippet(file_name, text.text.clone(), 0);
        if let Some(err) = read_error {
            let end = text.text.len();
            return Err(vec![io_diagnostic(
                file_name,
                &err,
                Span::new(file, end..end),
            )]);
        }
        if let Some((index, bytes)) = too_long {
            let start = line_start(&line);
            let snippet = sources.add_snippet(file_name, start.clone(), index);
            return Err(vec![line_too_long(
                file_name,
                index + 1,
                bytes,
                Span::new(snippet, 0..start.len()),
            )]);
        }
        let parsed = header::parse(file_name, file, &text)?;
        let reader = TrcReader {
            header: parsed.header,
            input,
            line,
            previous_row: Vec::new(),
            line_is_row: false,
            next_line: lines_read,
            pending_row: parsed.line5_is_data,
            at_end: false,
            keep_zeros: false,
            read: None,
            history: RowHistory::default(),
            warnings: Vec::new(),
        };
        Ok((reader, parsed.warnings))
    }

    pub fn header(&self) -> &TrcHeader {
        &self.header
    }

    /// Whether an exact (0, 0, 0) triple is read as a position (`true`,
    /// `--keep-zeros`) or as a gap written as zeros (`false`, the default:
    /// the captures that hold such triples use them for gaps).
    pub fn keep_zeros(mut self, keep: bool) -> TrcReader<R> {
        self.keep_zeros = keep;
        self
    }

    /// Converts only the positions of `markers` (header indices) from now
    /// on: the others' cells are still checked, so a row is refused as it
    /// would be read whole, but their positions are left `None` with no
    /// gap. A build needs only its skeleton's markers, and converting a
    /// number costs several times checking it.
    pub fn read_only(&mut self, markers: &[usize]) {
        let mut read = vec![false; self.header.markers.len()];
        for &marker in markers {
            if let Some(slot) = read.get_mut(marker) {
                *slot = true;
            }
        }
        self.read = Some(read);
    }

    /// Whether exact (0, 0, 0) triples are read as data.
    pub fn keeps_zeros(&self) -> bool {
        self.keep_zeros
    }

    /// How many data rows have been returned so far.
    pub fn rows_read(&self) -> u64 {
        self.history.rows
    }

    /// Reads the next data row into `frame` (reusing its buffers). Returns
    /// `Ok(false)` at the end of the data. A malformed row is an error
    /// whose label points at the row (a snippet added to `sources`); the
    /// row is consumed, so reading may go on with the next one.
    pub fn next_frame(
        &mut self,
        frame: &mut Frame,
        sources: &mut SourceMap,
    ) -> Result<bool, Diagnostic> {
        loop {
            let line_index = if self.pending_row {
                self.pending_row = false;
                self.next_line - 1
            } else {
                if self.at_end {
                    return Ok(false);
                }
                if std::mem::take(&mut self.line_is_row) {
                    std::mem::swap(&mut self.line, &mut self.previous_row);
                }
                match read_line(&mut self.input, &mut self.line) {
                    Ok(LineRead::Line) => {}
                    Ok(LineRead::Unterminated) => {
                        if self.is_cut_row() {
                            // The row is not read: its missing cells are
                            // the cut, not gaps of its markers.
                            self.at_end = true;
                            self.history.last_fields = field_count(&self.previous_row);
                            self.history.cut_row = Some(CutRow {
                                line: self.next_line + 1,
                                fields: field_count(&self.line),
                                text: line_text(&self.line),
                            });
                            return Ok(false);
                        }
                    }
                    Ok(LineRead::End) => {
                        self.at_end = true;
                        return Ok(false);
                    }
                    Ok(LineRead::TooLong { bytes }) => {
                        // Later rows cannot be trusted after a line that is
                        // not one row, so reading stops here.
                        self.at_end = true;
                        let line_index = self.next_line;
                        self.next_line += 1;
                        let start = line_start(&self.line);
                        let snippet = sources.add_snippet(
                            self.header.file_name.clone(),
                            start.clone(),
                            line_index,
                        );
                        return Err(line_too_long(
                            &self.header.file_name,
                            line_index + 1,
                            bytes,
                            Span::new(snippet, 0..start.len()),
                        ));
                    }
                    Err(err) => {
                        self.at_end = true;
                        let span = self.header.marker_row_span;
                        return Err(io_diagnostic(&self.header.file_name, &err, span));
                    }
                }
                self.next_line += 1;
                self.next_line - 1
            };
            if self.line.iter().all(|b| b.is_ascii_whitespace()) {
                if self.history.rows > 0 && self.history.blank_after_data.is_none() {
                    self.history.blank_after_data = Some(line_index + 1);
                }
                continue;
            }
            let markers = self.header.markers.len();
            frame.line = line_index + 1;
            let read = self.read.as_deref();
            if let Err(problem) = row::parse_row(&self.line, markers, self.keep_zeros, read, frame)
            {
                self.history.failed_rows += 1;
                return Err(self.row_diagnostic(problem, line_index, sources));
            }
            self.check_order(frame, line_index, sources);
            self.line_is_row = true;
            return Ok(true);
        }
    }

    /// Whether the line in the buffer, the input's last and without a line
    /// end, stops in the middle of a row: it has fewer fields than the row
    /// before it (a file whose last row is whole but lacks a final newline
    /// is read as usual).
    fn is_cut_row(&self) -> bool {
        self.history.rows > 0
            && !self.line.iter().all(|b| b.is_ascii_whitespace())
            && field_count(&self.line) < field_count(&self.previous_row)
    }

    /// Adds the current line to `sources` as a one-line snippet, so that a
    /// label on it shows the real line number without keeping the file.
    fn row_snippet(&self, line_index: usize, sources: &mut SourceMap) -> FileId {
        let text = line_text(&self.line);
        sources.add_snippet(self.header.file_name.clone(), text, line_index)
    }

    fn row_diagnostic(
        &self,
        problem: row::RowProblem,
        line_index: usize,
        sources: &mut SourceMap,
    ) -> Diagnostic {
        let markers = self.header.markers.len();
        let snippet = self.row_snippet(line_index, sources);
        let span = |r: std::ops::Range<usize>| {
            // The snippet is the lossy text of the line; clamp in case a
            // non-UTF-8 byte changed its length.
            let len = sources_len(sources, snippet);
            Span::new(snippet, r.start.min(len)..r.end.min(len))
        };
        let marker_row = self.header.marker_row_span;
        match problem {
            row::RowProblem::TooLong { values, extra } => Diagnostic::new(
                &codes::TRC_ROW_TOO_LONG,
                format!(
                    "this row has {} but the capture has {} ({})",
                    words::count(values, "value"),
                    words::count(markers, "marker"),
                    words::count(2 + 3 * markers, "value")
                ),
            )
            .with_primary(span(extra), "values beyond the last marker's columns")
            .with_secondary(
                marker_row,
                format!("{} named here", words::count(markers, "marker")),
            )
            .with_note("each row holds the frame number, the time and three values per marker; extra values are never shifted into other markers")
            .with_help("repair the row, or add the missing marker names to the marker row"),
            row::RowProblem::BadCell { column, range } => {
                let cell = String::from_utf8_lossy(self.line.get(range.clone()).unwrap_or(b"")).into_owned();
                let (what, mut diagnostic) = match column {
                    0 => (
                        "the frame number".to_string(),
                        Diagnostic::new(
                            &codes::BAD_TRC_VALUE,
                            format!("the frame number `{cell}` is not a whole number"),
                        ),
                    ),
                    1 => (
                        "the time".to_string(),
                        Diagnostic::new(
                            &codes::BAD_TRC_VALUE,
                            format!("the time `{cell}` is not a number"),
                        ),
                    ),
                    _ => {
                        let marker = (column - 2) / 3;
                        let axis = ["X", "Y", "Z"][(column - 2) % 3];
                        let name = self
                            .header
                            .markers
                            .get(marker)
                            .map_or("?", |m| m.name.as_str());
                        (
                            format!("{axis} of `{name}`"),
                            Diagnostic::new(
                                &codes::BAD_TRC_VALUE,
                                format!("the cell `{cell}` ({axis} of marker `{name}`) is not a number"),
                            ),
                        )
                    }
                };
                if column >= 2 {
                    if let Some(m) = self.header.markers.get((column - 2) / 3) {
                        diagnostic = diagnostic.with_secondary(m.span, "the marker's name");
                    }
                }
                let label = if cell.is_empty() { format!("{what} is missing") } else { format!("{what} is not a number") };
                diagnostic
                    .with_primary(span(range), label)
                    .with_help("cells hold decimal numbers; leave a cell empty or write `NaN` where a marker is missing")
            }
        }
    }

    /// Frame numbers that repeat or go back, and time that goes back, are
    /// odd but readable: one warning of each kind.
    fn check_order(&mut self, frame: &Frame, line_index: usize, sources: &mut SourceMap) {
        let history = &mut self.history;
        if let Some(blank) = history.blank_after_data.filter(|_| !history.reported_blank) {
            history.reported_blank = true;
            let text = line_text(&self.line);
            let snippet = sources.add_snippet(self.header.file_name.clone(), text, line_index);
            self.warnings.push(
                Diagnostic::new(
                    &codes::TRC_ODD_LAYOUT,
                    format!("the capture's data goes on after an empty line (line {blank})"),
                )
                .with_primary(Span::new(snippet, 0..first_field_len(&self.line)), "a frame after the empty line")
                .with_note("some tools stop reading at the first empty line; skelc reads the rows after it too")
                .with_help("remove the empty line if these rows belong to the capture"),
            );
        }
        let history = &mut self.history;
        if history.rows > 0 {
            if frame.number <= history.last_number && !history.reported_numbering {
                history.reported_numbering = true;
                let what = if frame.number == history.last_number {
                    "repeats"
                } else {
                    "goes back"
                };
                let message = format!(
                    "the frame number {} {what} after frame {}",
                    frame.number, history.last_number
                );
                let text = line_text(&self.line);
                let snippet = sources.add_snippet(self.header.file_name.clone(), text, line_index);
                self.warnings.push(
                    Diagnostic::new(&codes::TRC_ODD_LAYOUT, message)
                        .with_primary(
                            Span::new(snippet, 0..first_field_len(&self.line)),
                            "this frame number",
                        )
                        .with_note("`--frame N` picks the first row numbered N")
                        .with_help(
                            "check that the capture was not concatenated from several takes",
                        ),
                );
            }
            let history = &mut self.history;
            if frame.time < history.last_time && !history.reported_time {
                history.reported_time = true;
                let message = format!(
                    "the time goes back from {} to {} at frame {}",
                    history.last_time, frame.time, frame.number
                );
                let text = line_text(&self.line);
                let snippet = sources.add_snippet(self.header.file_name.clone(), text, line_index);
                let start = first_field_len(&self.line) + 1;
                let end = start + first_field_len(self.line.get(start..).unwrap_or(b""));
                self.warnings.push(
                    Diagnostic::new(&codes::TRC_ODD_LAYOUT, message)
                        .with_primary(Span::new(snippet, start.min(end)..end), "this time")
                        .with_note("`--time T` picks the row whose time is nearest to T")
                        .with_help("check the capture's Time column"),
                );
            }
        }
        let history = &mut self.history;
        history.rows += 1;
        history.first_number.get_or_insert(frame.number);
        history.last_number = frame.number;
        history.last_time = frame.time;
    }

    /// Warnings that need the whole file (declared counts against the
    /// rows, frame numbering); call after the last frame. When reading
    /// stopped early, only the warnings about the rows read are returned.
    /// A capture without a single row is an error here.
    pub fn finish(mut self, sources: &mut SourceMap) -> Vec<Diagnostic> {
        let mut diagnostics = std::mem::take(&mut self.warnings);
        let header = &self.header;
        if !self.at_end {
            return diagnostics;
        }
        let rows = self.history.rows + self.history.failed_rows;
        if let Some(cut) = &self.history.cut_row {
            diagnostics.push(self.cut_row_warning(cut, sources));
            // The declared count is off because of the cut, which the
            // warning says; a second warning would send the user to
            // re-export the header.
            return diagnostics;
        }
        if rows == 0 {
            diagnostics.push(
                Diagnostic::new(
                    &codes::EMPTY_CAPTURE,
                    format!("the capture `{}` has no frames", header.file_name),
                )
                .with_primary(
                    header.marker_row_span,
                    "the header names the markers, but no data row follows",
                )
                .with_help("pass a capture that holds frames"),
            );
            return diagnostics;
        }
        if let (Some(declared), Some(span)) = (header.declared_frames, header.declared_frames_span)
        {
            if declared != rows {
                diagnostics.push(
                    Diagnostic::new(
                        &codes::TRC_HEADER_MISMATCH,
                        format!(
                            "the header declares {} but the capture has {}",
                            words::count(declared, "frame"),
                            words::count(rows, "row")
                        ),
                    )
                    .with_primary(span, format!("`NumFrames` is {declared}"))
                    .with_note("skelc uses the rows")
                    .with_help("none needed; re-export the capture to correct `NumFrames`"),
                );
            }
        }
        diagnostics
    }

    /// W0315: the last line stops in the middle of a row; the rows before
    /// it were read.
    fn cut_row_warning(&self, cut: &CutRow, sources: &mut SourceMap) -> Diagnostic {
        let header = &self.header;
        let snippet = sources.add_snippet(header.file_name.clone(), cut.text.clone(), cut.line - 1);
        let end = sources_len(sources, snippet);
        let mut d = Diagnostic::new(
            &codes::CAPTURE_CUT_SHORT,
            format!(
                "the capture `{}` ends in the middle of its last row (line {}): frame {} is the last whole frame",
                header.file_name, cut.line, self.history.last_number
            ),
        )
        .with_primary(
            Span::new(snippet, end..end),
            format!(
                "the file ends here, after {} of a row's {} fields",
                cut.fields, self.history.last_fields
            ),
        )
        .with_note("the cut row is not read; its missing cells are not counted as gaps");
        if let (Some(declared), Some(span)) = (header.declared_frames, header.declared_frames_span)
        {
            d = d
                .with_secondary(span, format!("`NumFrames` is {declared}"))
                .with_note(format!(
                    "the header declares {}; the file holds {}",
                    words::count(declared, "frame"),
                    words::count(self.history.rows + self.history.failed_rows, "whole row")
                ));
        }
        d.with_help("copy the file again from the capture system; an interrupted transfer is the usual cause")
    }

    /// Reads every remaining row and counts frames, gaps and exact zeros
    /// per marker, with one reused [`Frame`] (no allocation per row).
    /// Row errors are collected and reading goes on; the warnings of
    /// [`TrcReader::finish`] are included.
    pub fn summarize(mut self, sources: &mut SourceMap) -> (CaptureSummary, Vec<Diagnostic>) {
        let mut summary = CaptureSummary::new(self.header.markers.len());
        let mut frame = Frame::default();
        let mut diagnostics = Vec::new();
        let mut row_errors = 0usize;
        loop {
            match self.next_frame(&mut frame, sources) {
                Ok(true) => summary.add(&frame),
                Ok(false) => break,
                Err(d) => {
                    row_errors += 1;
                    if row_errors <= summary::MAX_ROW_ERRORS {
                        diagnostics.push(d);
                    }
                    if self.at_end {
                        break;
                    }
                }
            }
        }
        if row_errors > summary::MAX_ROW_ERRORS {
            if let Some(last) = diagnostics.last_mut() {
                last.notes.push(format!(
                    "{} {} problems; only the first {} are shown",
                    words::count(row_errors - summary::MAX_ROW_ERRORS, "more row"),
                    words::agree(row_errors - summary::MAX_ROW_ERRORS, "has", "have"),
                    summary::MAX_ROW_ERRORS
                ));
            }
        }
        let has_errors = row_errors > 0;
        let mut finished = self.finish(sources);
        if has_errors {
            // A row that failed is not counted, so the declared frame count
            // would be compared against a wrong number.
            finished.retain(|d| {
                d.code != &codes::TRC_HEADER_MISMATCH && d.code != &codes::EMPTY_CAPTURE
            });
        }
        diagnostics.extend(finished);
        (summary, diagnostics)
    }
}

/// The text of a row for a snippet. Byte offsets must stay those of the
/// line, so a line that is not UTF-8 gets `?` for each non-ASCII byte
/// rather than the 3-byte replacement character.
fn line_text(line: &[u8]) -> String {
    match std::str::from_utf8(line) {
        Ok(text) => text.to_string(),
        Err(_) => line
            .iter()
            .map(|&b| if b.is_ascii() { b as char } else { '?' })
            .collect(),
    }
}

fn sources_len(sources: &SourceMap, file: FileId) -> usize {
    sources.text(file).len()
}

fn first_field_len(line: &[u8]) -> usize {
    memchr::memchr(b'\t', line).unwrap_or(line.len())
}
