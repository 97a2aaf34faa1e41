//! The capture stage's one entrance: [`open`] looks at the first bytes of
//! a capture and hands it to the TRC or the C3D reader, which both yield a
//! [`TrcHeader`] and then [`Frame`]s. [`FrameSource`] is what the later
//! stages (eval) take, so they never know which format they read.

use std::io::{BufRead, Chain, Cursor, Read};

use super::c3d::{self, C3dOptions, C3dReader};
use super::summary::{self, CaptureSummary};
use super::{Frame, TrcHeader, TrcReader};
use crate::diagnostics::{codes, words, Diagnostic};
use crate::source::{SourceMap, Span};
use crate::syntax::ast::Unit;

/// A stream of frames behind a header: what eval reads.
pub trait FrameSource {
    fn header(&self) -> &TrcHeader;
    /// Reads the next frame into `frame`; `Ok(false)` at the end.
    fn next_frame(
        &mut self,
        frame: &mut Frame,
        sources: &mut SourceMap,
    ) -> Result<bool, Diagnostic>;
    /// From now on the consumer reads only the positions of `markers`
    /// (header indices): the source may leave the others `None` with no
    /// gap, but still refuses a row as it would when reading it whole.
    fn read_only(&mut self, markers: &[usize]);
    /// The warnings that need the whole capture; call after the last frame.
    fn finish(self, sources: &mut SourceMap) -> Vec<Diagnostic>
    where
        Self: Sized;
}

impl<R: BufRead> FrameSource for TrcReader<R> {
    fn header(&self) -> &TrcHeader {
        TrcReader::header(self)
    }
    fn next_frame(
        &mut self,
        frame: &mut Frame,
        sources: &mut SourceMap,
    ) -> Result<bool, Diagnostic> {
        TrcReader::next_frame(self, frame, sources)
    }
    fn read_only(&mut self, markers: &[usize]) {
        TrcReader::read_only(self, markers);
    }
    fn finish(self, sources: &mut SourceMap) -> Vec<Diagnostic> {
        TrcReader::finish(self, sources)
    }
}

impl<R: BufRead> FrameSource for C3dReader<R> {
    fn header(&self) -> &TrcHeader {
        C3dReader::header(self)
    }
    fn next_frame(
        &mut self,
        frame: &mut Frame,
        sources: &mut SourceMap,
    ) -> Result<bool, Diagnostic> {
        C3dReader::next_frame(self, frame, sources)
    }
    /// A C3D's positions are binary numbers: converting them costs no more
    /// than passing over them, so every marker is read.
    fn read_only(&mut self, _markers: &[usize]) {}
    fn finish(self, sources: &mut SourceMap) -> Vec<Diagnostic> {
        C3dReader::finish(self, sources)
    }
}

/// The input after its first bytes were looked at: those bytes, then the
/// rest.
pub type Peeked<R> = Chain<Cursor<Vec<u8>>, R>;

/// A capture of either format.
pub enum CaptureReader<R: BufRead> {
    Trc(TrcReader<Peeked<R>>),
    C3d(C3dReader<Peeked<R>>),
}

/// Options of [`open`].
#[derive(Debug, Clone, Copy, Default)]
pub struct OpenOptions {
    /// The unit of a C3D capture whose POINT:UNITS is absent or unknown
    /// (`--capture-unit`).
    pub unit: Option<Unit>,
}

/// How many bytes [`open`] reads to recognise the format: the C3D header
/// block.
const PEEK: usize = 512;

/// Opens a capture, TRC or C3D, recognised by its content: a C3D header
/// block (byte 1 the parameter block, byte 2 `0x50`) or a file named
/// `.c3d` goes to the C3D reader, anything else to the TRC reader. A PNG
/// image or a gzip archive is refused with a word on what it is.
pub fn open<R: BufRead>(
    file_name: &str,
    input: R,
    sources: &mut SourceMap,
    options: OpenOptions,
) -> Result<(CaptureReader<R>, Vec<Diagnostic>), Vec<Diagnostic>> {
    let mut input = input;
    let mut first = vec![0u8; PEEK];
    let mut got = 0;
    while got < PEEK {
        match input.read(&mut first[got..]) {
            Ok(0) => break,
            Ok(n) => got += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => {
                let file = sources.add(file_name.to_string(), String::new());
                return Err(vec![Diagnostic::new(
                    &codes::NOT_A_TRC,
                    format!("`{file_name}` could not be read: {e}"),
                )
                .with_primary(Span::new(file, 0..0), "reading stopped here")
                .with_help("check that the file is readable and not being written to")]);
            }
        }
    }
    first.truncate(got);
    if let Some(what) = foreign_format(&first) {
        let file = sources.add(format!("{file_name} (first bytes)"), format!("{what}\n"));
        return Err(vec![Diagnostic::new(
            &codes::NOT_A_C3D,
            format!("`{file_name}` is {what}, not a capture"),
        )
        .with_primary(
            Span::new(file, 0..what.len()),
            "recognised by its first bytes",
        )
        .with_note("skelc reads TRC text and C3D binary captures")
        .with_help(if what.contains("gzip") {
            "decompress the file first (gunzip), then pass the .trc or .c3d inside"
        } else {
            "pass a .trc or .c3d marker capture"
        })]);
    }
    let named_c3d = std::path::Path::new(file_name)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("c3d"));
    let is_c3d = c3d::looks_like_c3d(&first) || (named_c3d && !first.starts_with(b"PathFileType"));
    let chained = Cursor::new(first).chain(input);
    if is_c3d {
        let (reader, warnings) = C3dReader::open(
            file_name,
            chained,
            sources,
            C3dOptions { unit: options.unit },
        )?;
        Ok((CaptureReader::C3d(reader), warnings))
    } else {
        let (reader, warnings) = TrcReader::open(file_name, chained, sources)?;
        Ok((CaptureReader::Trc(reader), warnings))
    }
}

/// What a file is when its first bytes say it is no capture at all.
fn foreign_format(first: &[u8]) -> Option<&'static str> {
    if first.starts_with(b"\x89PNG") {
        Some("a PNG image")
    } else if first.starts_with(&[0x1f, 0x8b]) {
        Some("a gzip-compressed file")
    } else if first.starts_with(b"PK\x03\x04") {
        Some("a zip archive")
    } else {
        None
    }
}

impl<R: BufRead> CaptureReader<R> {
    pub fn header(&self) -> &TrcHeader {
        match self {
            CaptureReader::Trc(r) => r.header(),
            CaptureReader::C3d(r) => r.header(),
        }
    }

    fn header_mut(&mut self) -> &mut TrcHeader {
        match self {
            CaptureReader::Trc(r) => &mut r.header,
            CaptureReader::C3d(r) => r.header_mut(),
        }
    }

    /// See [`TrcHeader::choose_subject`]: the subject whose prefix rules
    /// leave out (`--subject`, or the only one).
    pub fn choose_subject(&mut self, wanted: Option<&str>) -> Result<(), Diagnostic> {
        self.header_mut().choose_subject(wanted)
    }

    /// Drops the copies of repeated labels that are a gap in every frame
    /// of `summary` (a pass over the same capture) and adds a note on
    /// each to its W0311 in `warnings` (see
    /// [`TrcHeader::drop_empty_copies`]).
    pub fn drop_empty_copies(&mut self, summary: &CaptureSummary, warnings: &mut [Diagnostic]) {
        let dropped = self.header_mut().drop_empty_copies(summary);
        super::labels::note_dropped_copies(&dropped, warnings);
    }

    /// See [`TrcReader::keep_zeros`].
    pub fn keep_zeros(self, keep: bool) -> CaptureReader<R> {
        match self {
            CaptureReader::Trc(r) => CaptureReader::Trc(r.keep_zeros(keep)),
            CaptureReader::C3d(r) => CaptureReader::C3d(r.keep_zeros(keep)),
        }
    }

    pub fn keeps_zeros(&self) -> bool {
        match self {
            CaptureReader::Trc(r) => r.keeps_zeros(),
            CaptureReader::C3d(r) => r.keeps_zeros(),
        }
    }

    pub fn rows_read(&self) -> u64 {
        match self {
            CaptureReader::Trc(r) => r.rows_read(),
            CaptureReader::C3d(r) => r.rows_read(),
        }
    }

    /// Reads every remaining frame and counts frames and gaps per marker
    /// (see [`TrcReader::summarize`]).
    pub fn summarize(self, sources: &mut SourceMap) -> (CaptureSummary, Vec<Diagnostic>) {
        match self {
            CaptureReader::Trc(r) => r.summarize(sources),
            CaptureReader::C3d(mut r) => {
                let mut summary = CaptureSummary::new(r.header().markers.len());
                let mut frame = Frame::default();
                let mut diagnostics = Vec::new();
                let mut errors = 0usize;
                loop {
                    match r.next_frame(&mut frame, sources) {
                        Ok(true) => summary.add(&frame),
                        Ok(false) => break,
                        Err(d) => {
                            errors += 1;
                            if errors <= summary::MAX_ROW_ERRORS {
                                diagnostics.push(d);
                            }
                            if r.at_end() {
                                break;
                            }
                        }
                    }
                }
                if errors > summary::MAX_ROW_ERRORS {
                    if let Some(last) = diagnostics.last_mut() {
                        last.notes.push(format!(
                            "{} more; only the first {} are shown",
                            words::count(errors - summary::MAX_ROW_ERRORS, "problem"),
                            summary::MAX_ROW_ERRORS
                        ));
                    }
                }
                diagnostics.extend(r.finish(sources));
                (summary, diagnostics)
            }
        }
    }
}

impl<R: BufRead> CaptureReader<R> {
    /// Reads the next frame into `frame`; `Ok(false)` at the end.
    pub fn next_frame(
        &mut self,
        frame: &mut Frame,
        sources: &mut SourceMap,
    ) -> Result<bool, Diagnostic> {
        match self {
            CaptureReader::Trc(r) => r.next_frame(frame, sources),
            CaptureReader::C3d(r) => r.next_frame(frame, sources),
        }
    }

    /// The warnings that need the whole capture; call after the last frame.
    pub fn finish(self, sources: &mut SourceMap) -> Vec<Diagnostic> {
        match self {
            CaptureReader::Trc(r) => r.finish(sources),
            CaptureReader::C3d(r) => r.finish(sources),
        }
    }
}

impl<R: BufRead> FrameSource for CaptureReader<R> {
    fn header(&self) -> &TrcHeader {
        CaptureReader::header(self)
    }
    fn next_frame(
        &mut self,
        frame: &mut Frame,
        sources: &mut SourceMap,
    ) -> Result<bool, Diagnostic> {
        CaptureReader::next_frame(self, frame, sources)
    }
    fn read_only(&mut self, markers: &[usize]) {
        match self {
            CaptureReader::Trc(r) => r.read_only(markers),
            CaptureReader::C3d(r) => r.read_only(markers),
        }
    }
    fn finish(self, sources: &mut SourceMap) -> Vec<Diagnostic> {
        CaptureReader::finish(self, sources)
    }
}
