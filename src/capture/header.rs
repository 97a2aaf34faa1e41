//! Lines 1 to 5 of a TRC: `PathFileType`, the keys and their values, the
//! marker names and the coordinate row.
//!
//! The header is small, so it is kept as one text in the [`SourceMap`]
//! (line ends normalised to `\n`, every trailing `\r` removed) and every
//! span points into it.

use crate::diagnostics::{codes, words, Diagnostic};
use crate::source::{FileId, Span};
use crate::syntax::ast::Unit;

use super::{MarkerColumn, TrcHeader};

/// The most markers a capture may name: far above any real marker set
/// (the corpus tops out at 75), low enough that a hostile header cannot
/// make each row allocate without bound.
pub const MAX_MARKERS: usize = 100_000;

/// The most duplicate-marker errors reported for one header. Each one
/// shows the marker row, so a header naming one marker thousands of times
/// would otherwise print that row thousands of times.
const MAX_DUPLICATE_REPORTS: usize = 10;

/// The most unknown-key warnings reported for one header, for the same
/// reason: each shows line 2, and a hostile line 2 can hold thousands.
const MAX_UNKNOWN_KEY_REPORTS: usize = 10;

/// The header lines read so far, as one text with `\n` line ends.
pub(crate) struct HeaderText {
    pub text: String,
    /// Byte range of each line in `text`, without its `\n`.
    pub lines: Vec<std::ops::Range<usize>>,
}

impl HeaderText {
    pub fn new() -> HeaderText {
        HeaderText {
            text: String::new(),
            lines: Vec::new(),
        }
    }

    /// Appends a line (already stripped of its line end).
    pub fn push(&mut self, line: &str) {
        let start = self.text.len();
        self.text.push_str(line);
        self.lines.push(start..self.text.len());
        self.text.push('\n');
    }

    fn line(&self, index: usize) -> Option<(&str, usize)> {
        self.lines
            .get(index)
            .map(|r| (&self.text[r.clone()], r.start))
    }
}

/// A token of a header line and its byte range in the header text.
struct Token<'a> {
    text: &'a str,
    start: usize,
}

impl Token<'_> {
    fn span(&self, file: FileId) -> Span {
        Span::new(file, self.start..self.start + self.text.len())
    }
}

/// Splits on runs of spaces, TABs and stray CRs, dropping empty tokens
/// (lines 1-3). A CR inside a line is what is left of CR-only line ends
/// (lines are split on `\n`): read as a blank, it separates fields instead
/// of becoming a key of its own, one warning per CR.
fn whitespace_tokens(line: &str, offset: usize) -> Vec<Token<'_>> {
    let mut tokens = Vec::new();
    let mut start = None;
    for (i, c) in line.char_indices() {
        let blank = c == ' ' || c == '\t' || c == '\r';
        match (blank, start) {
            (true, Some(s)) => {
                tokens.push(Token {
                    text: &line[s..i],
                    start: offset + s,
                });
                start = None;
            }
            (false, None) => start = Some(i),
            _ => {}
        }
    }
    if let Some(s) = start {
        tokens.push(Token {
            text: &line[s..],
            start: offset + s,
        });
    }
    tokens
}

/// Splits on single TABs and trims each field (line 4); empty fields are
/// kept so that the caller sees the layout.
fn tab_fields(line: &str, offset: usize) -> Vec<Token<'_>> {
    let mut fields = Vec::new();
    let mut start = 0;
    for piece in line.split('\t') {
        let leading = piece.len() - piece.trim_start().len();
        fields.push(Token {
            text: piece.trim(),
            start: offset + start + leading,
        });
        start += piece.len() + 1;
    }
    fields
}

/// What the header parse produced besides the [`TrcHeader`].
pub(crate) struct ParsedHeader {
    pub header: TrcHeader,
    pub warnings: Vec<Diagnostic>,
    /// Line 5 turned out to be a data row (the coordinate row is absent).
    pub line5_is_data: bool,
}

/// The eight keys real writers put on line 2.
const KNOWN_KEYS: [&str; 8] = [
    "DataRate",
    "CameraRate",
    "NumFrames",
    "NumMarkers",
    "Units",
    "OrigDataRate",
    "OrigDataStartFrame",
    "OrigNumFrames",
];

fn line_span(file: FileId, text: &HeaderText, index: usize) -> Span {
    match text.lines.get(index) {
        Some(r) => Span::new(file, r.clone()),
        None => {
            let end = text.text.len().saturating_sub(1);
            Span::new(file, end..end)
        }
    }
}

/// Whether a field reads as a number (a data row's frame number).
pub(crate) fn looks_numeric(field: &str) -> bool {
    let field = field.trim();
    !field.is_empty() && field.parse::<f64>().is_ok()
}

fn parse_count(value: &str) -> Option<u64> {
    value.parse::<u64>().ok().or_else(|| {
        value
            .parse::<f64>()
            .ok()
            .filter(|v| v.fract() == 0.0 && *v >= 0.0 && *v < 1e15)
            .map(|v| v as u64)
    })
}

/// Parses lines 1-5. `Err` holds the errors that make the data unreadable.
pub(crate) fn parse(
    file_name: &str,
    file: FileId,
    text: &HeaderText,
) -> Result<ParsedHeader, Vec<Diagnostic>> {
    let mut warnings = Vec::new();
    let mut errors = Vec::new();

    // ---- line 1 -----------------------------------------------------------
    let Some((line1, offset1)) = text.line(0) else {
        return Err(vec![Diagnostic::new(
            &codes::NOT_A_TRC,
            format!("`{file_name}` is empty"),
        )
        .with_primary(Span::new(file, 0..0), "no header here")
        .with_help(
            "a TRC capture starts with a `PathFileType` line; pass the capture file",
        )]);
    };
    let tokens1 = whitespace_tokens(line1, offset1);
    let first = tokens1.first();
    if let Some(first) = first.filter(|t| t.text.starts_with("PathFileType,")) {
        let comma = first.start + "PathFileType".len();
        return Err(vec![Diagnostic::new(
            &codes::COMMA_SEPARATED_TRC,
            format!("`{file_name}` is comma-separated, but TRC files are TAB-separated"),
        )
        .with_primary(Span::new(file, comma..comma + 1), "a comma where a TAB belongs")
        .with_note("the capture was probably re-saved as CSV by a spreadsheet or a script")
        .with_help(
            "export the capture again as TRC from the original tool, or replace every comma with a TAB",
        )]);
    }
    if first.map(|t| t.text) != Some("PathFileType") {
        let span = first.map_or(Span::new(file, 0..0), |t| t.span(file));
        return Err(vec![Diagnostic::new(
            &codes::NOT_A_TRC,
            // Only a file that does not look like a C3D comes here, so
            // both formats are ruled out.
            format!(
                "`{file_name}` is not a TRC or C3D capture: it does not start with `PathFileType`, nor with a C3D header"
            ),
        )
        .with_primary(span, "expected `PathFileType` here")
        .with_help(
            "pass a marker capture: a `.trc` (its first line is `PathFileType 4 (X/Y/Z) NAME`) or a `.c3d`",
        )]);
    }
    let path_type = tokens1.get(1).and_then(|t| t.text.parse::<i64>().ok());
    match tokens1.get(2) {
        Some(t) if t.text == "(X/Y/Z)" => {}
        other => {
            let span = other.map_or_else(|| line_span(file, text, 0), |t| t.span(file));
            warnings.push(
                Diagnostic::new(
                    &codes::TRC_ODD_LAYOUT,
                    "the first line of the capture does not declare `(X/Y/Z)` coordinates",
                )
                .with_primary(span, "expected `(X/Y/Z)` here")
                .with_note("skelc reads every marker as X, Y, Z columns anyway"),
            );
        }
    }

    // ---- lines 2 and 3 ----------------------------------------------------
    let (Some((line2, offset2)), Some((line3, offset3))) = (text.line(1), text.line(2)) else {
        let end = text.text.len().saturating_sub(1);
        return Err(vec![Diagnostic::new(
            &codes::BAD_TRC_HEADER,
            format!("the header of `{file_name}` ends before its keys and values"),
        )
        .with_primary(Span::new(file, end..end), "the file ends here")
        .with_note("lines 2 and 3 of a TRC hold the keys (`DataRate CameraRate NumFrames ...`) and their values")
        .with_help("pass the complete capture")]);
    };
    let keys = whitespace_tokens(line2, offset2);
    let values = whitespace_tokens(line3, offset3);
    let value_of = |key: &str| -> Option<&Token<'_>> {
        keys.iter()
            .position(|k| k.text == key)
            .and_then(|i| values.get(i))
    };
    let unknown_keys = keys.iter().filter(|k| !KNOWN_KEYS.contains(&k.text));
    let unknown_count = unknown_keys.clone().count();
    for (shown, key) in unknown_keys.enumerate() {
        if shown == MAX_UNKNOWN_KEY_REPORTS {
            if let Some(last) = warnings.last_mut() {
                last.notes.push(format!(
                    "{}; only the first {MAX_UNKNOWN_KEY_REPORTS} are shown",
                    words::count(unknown_count - MAX_UNKNOWN_KEY_REPORTS, "more unknown key")
                ));
            }
            break;
        }
        warnings.push(
            Diagnostic::new(
                &codes::TRC_ODD_LAYOUT,
                format!("the capture's header has an unknown key `{}`", key.text),
            )
            .with_primary(key.span(file), "not a TRC key skelc knows")
            .with_note(format!(
                "the usual keys are {}",
                KNOWN_KEYS.map(|k| format!("`{k}`")).join(" ")
            ))
            .with_help("none needed: skelc ignores this key"),
        );
    }
    let missing_key = |key: &str| {
        Diagnostic::new(
            &codes::BAD_TRC_HEADER,
            format!("the capture's header has no `{key}`"),
        )
        .with_primary(
            line_span(file, text, 1),
            format!("`{key}` is not among these keys"),
        )
        .with_help(format!("add `{key}` to line 2 and its value to line 3"))
    };
    let unreadable = |key: &str, token: &Token<'_>, what: &str| {
        Diagnostic::new(
            &codes::BAD_TRC_HEADER,
            format!(
                "the capture's `{key}` is `{}`, which is not {what}",
                token.text
            ),
        )
        .with_primary(token.span(file), format!("expected {what}"))
        .with_help(format!("write {what} as the value of `{key}` on line 3"))
    };

    let mut data_rate = 0.0;
    let mut data_rate_span = line_span(file, text, 2);
    match value_of("DataRate") {
        None if keys.iter().any(|k| k.text == "DataRate") => {
            errors.push(missing_value("DataRate", file, text))
        }
        None => errors.push(missing_key("DataRate")),
        Some(t) => {
            data_rate_span = t.span(file);
            match t.text.parse::<f64>() {
                Ok(rate) if rate.is_finite() && rate > 0.0 => data_rate = rate,
                _ => errors.push(unreadable(
                    "DataRate",
                    t,
                    "a positive rate in frames per second",
                )),
            }
        }
    }
    let camera_rate = value_of("CameraRate").and_then(|t| t.text.parse::<f64>().ok());

    let mut declared_markers = 0;
    let mut declared_markers_span = line_span(file, text, 2);
    match value_of("NumMarkers") {
        None if keys.iter().any(|k| k.text == "NumMarkers") => {
            errors.push(missing_value("NumMarkers", file, text))
        }
        None => errors.push(missing_key("NumMarkers")),
        Some(t) => {
            declared_markers_span = t.span(file);
            match parse_count(t.text) {
                Some(n) => declared_markers = n,
                None => errors.push(unreadable("NumMarkers", t, "a whole number")),
            }
        }
    }
    let declared_frames_token = value_of("NumFrames");
    let declared_frames = declared_frames_token.and_then(|t| parse_count(t.text));
    let declared_frames_span = declared_frames_token.map(|t| t.span(file));
    let orig_data_start_frame =
        value_of("OrigDataStartFrame").and_then(|t| t.text.parse::<i64>().ok());

    let mut units = Unit::Mm;
    let mut units_span = line_span(file, text, 2);
    match value_of("Units") {
        None if keys.iter().any(|k| k.text == "Units") => {
            errors.push(missing_value("Units", file, text))
        }
        None => errors.push(missing_key("Units")),
        Some(t) => {
            units_span = t.span(file);
            match t.text.to_ascii_lowercase().as_str() {
                "mm" => units = Unit::Mm,
                "cm" => units = Unit::Cm,
                "m" => units = Unit::M,
                _ => errors.push(
                    Diagnostic::new(
                        &codes::UNKNOWN_TRC_UNITS,
                        format!(
                            "the capture's units `{}` are not a length unit skelc knows",
                            t.text
                        ),
                    )
                    .with_primary(t.span(file), "unknown units")
                    .with_help("`Units` must be `mm`, `cm` or `m`"),
                ),
            }
        }
    }

    // ---- line 4: marker names ---------------------------------------------
    let Some((line4, offset4)) = text.line(3) else {
        errors.push(
            Diagnostic::new(
                &codes::BAD_TRC_HEADER,
                format!("the header of `{file_name}` ends before its marker names"),
            )
            .with_primary(line_span(file, text, 2), "the last header line")
            .with_note("line 4 of a TRC holds `Frame#`, `Time` and the marker names")
            .with_help("pass the complete capture"),
        );
        return Err(errors);
    };
    let marker_row_span = Span::new(file, offset4..offset4 + line4.len());
    let fields = tab_fields(line4, offset4);
    let mut labels = fields.iter().filter(|f| !f.text.is_empty());
    match labels.next() {
        Some(f) if f.text == "Frame#" => {}
        other => {
            let span = other.map_or(marker_row_span, |f| f.span(file));
            errors.push(
                Diagnostic::new(
                    &codes::BAD_TRC_HEADER,
                    "the capture's marker row does not start with `Frame#`",
                )
                .with_primary(span, "expected `Frame#` here")
                .with_note("line 4 of a TRC holds `Frame#`, `Time` and the marker names")
                .with_help("check that this is a TRC capture and that its header is complete"),
            );
        }
    }
    match labels.next() {
        Some(f) if f.text == "Time" => {}
        Some(f) if f.text.starts_with("Time") => warnings.push(
            Diagnostic::new(
                &codes::TRC_ODD_LAYOUT,
                format!(
                    "the capture's time column is labelled `{}` instead of `Time`",
                    f.text
                ),
            )
            .with_primary(f.span(file), "read as the time column")
            .with_help("none needed if this column holds the time of each frame"),
        ),
        other => {
            let span = other.map_or(marker_row_span, |f| f.span(file));
            errors.push(
                Diagnostic::new(
                    &codes::BAD_TRC_HEADER,
                    "the capture's marker row has no `Time` after `Frame#`",
                )
                .with_primary(span, "expected `Time` here")
                .with_help("the second column of a TRC must be the time of each frame"),
            );
        }
    }
    let mut markers: Vec<MarkerColumn> = Vec::new();
    // Looked up by name: a linear search per marker would make a header of
    // 100,000 names take minutes.
    let mut first_named: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    let mut duplicates = 0usize;
    for field in labels {
        if markers.len() == MAX_MARKERS {
            errors.push(
                Diagnostic::new(
                    &codes::TOO_MANY_ITEMS,
                    format!("the capture names more than {MAX_MARKERS} markers"),
                )
                .with_primary(field.span(file), "this name is one too many")
                .with_help("check that this is the capture you meant to pass"),
            );
            break;
        }
        if let Some(&first) = first_named.get(field.text) {
            duplicates += 1;
            if duplicates > MAX_DUPLICATE_REPORTS {
                markers.push(MarkerColumn {
                    name: field.text.to_string(),
                    span: field.span(file),
                });
                continue;
            }
            let first = &markers[first];
            errors.push(
                Diagnostic::new(
                    &codes::DUPLICATE_TRC_MARKER,
                    format!("the capture names the marker `{}` twice", field.text),
                )
                .with_primary(field.span(file), "named again here")
                .with_secondary(first.span, "first named here")
                .with_note("rules find markers by name, so one of the two would be silently lost")
                .with_help("rename one of the markers in the capture"),
            );
        }
        first_named.entry(field.text).or_insert(markers.len());
        markers.push(MarkerColumn {
            name: field.text.to_string(),
            span: field.span(file),
        });
    }
    if duplicates > MAX_DUPLICATE_REPORTS {
        if let Some(last) = errors
            .iter_mut()
            .rev()
            .find(|d| d.code == &codes::DUPLICATE_TRC_MARKER)
        {
            last.notes.push(format!(
                "{} {} named twice; only the first {MAX_DUPLICATE_REPORTS} are shown",
                words::count(duplicates - MAX_DUPLICATE_REPORTS, "more marker"),
                words::is_are(duplicates - MAX_DUPLICATE_REPORTS)
            ));
        }
    }
    if errors.is_empty() && declared_markers != markers.len() as u64 {
        warnings.push(
            Diagnostic::new(
                &codes::TRC_HEADER_MISMATCH,
                format!(
                    "the header declares {} but the marker row names {}",
                    words::count(declared_markers, "marker"),
                    markers.len()
                ),
            )
            .with_primary(
                declared_markers_span,
                format!("`NumMarkers` is {declared_markers}"),
            )
            .with_secondary(
                marker_row_span,
                format!("{} here", words::count(markers.len(), "name")),
            )
            .with_note("skelc uses the names of the marker row")
            .with_help("none needed; re-export the capture to correct `NumMarkers`"),
        );
    }

    // ---- line 5: coordinate labels, decoration only -------------------------
    let line5_is_data = text
        .line(4)
        .is_some_and(|(line, _)| line.split('\t').next().is_some_and(looks_numeric));
    if line5_is_data {
        warnings.push(
            Diagnostic::new(
                &codes::TRC_ODD_LAYOUT,
                "the capture has no coordinate row (`X1 Y1 Z1 ...`) after the marker names",
            )
            .with_primary(line_span(file, text, 4), "read as the first frame")
            .with_help("none needed if this line is the first frame"),
        );
    }

    if !errors.is_empty() {
        return Err(errors);
    }
    Ok(ParsedHeader {
        header: TrcHeader {
            file_name: file_name.to_string(),
            data_rate,
            units,
            declared_frames,
            markers,
            marker_row_span,
            units_span,
            path_type,
            camera_rate,
            data_rate_span,
            declared_markers,
            declared_markers_span,
            declared_frames_span,
            orig_data_start_frame,
            header_file: file,
            c3d: None,
            subjects: Vec::new(),
            subject: None,
            dropped: Vec::new(),
        }
        .with_subjects(),
        warnings,
        line5_is_data,
    })
}

fn missing_value(key: &str, file: FileId, text: &HeaderText) -> Diagnostic {
    Diagnostic::new(
        &codes::BAD_TRC_HEADER,
        format!("the capture's header has no value for `{key}`"),
    )
    .with_primary(
        line_span(file, text, 2),
        format!("no value for `{key}` on this line"),
    )
    .with_help(format!(
        "write the value of `{key}` on line 3, in the same position as the key on line 2"
    ))
}
