//! The capture stage: a streaming TRC reader.
//!
//! TRC text in (any [`std::io::BufRead`]; the CLI opens the file), a
//! [`TrcHeader`] and a stream of [`Frame`]s out. Positions are
//! `glam::DVec3` in the capture's own units; a missing cell is `None`.
//! Picking one frame reads only up to it, and a pass over all frames holds
//! one row at a time. See `../shared/design/trc.md` for the variations of
//! the format this reader accepts.

use std::io::BufRead;

use glam::DVec3;

use crate::diagnostics::Diagnostic;
use crate::source::{SourceMap, Span};
use crate::syntax::ast::Unit;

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
}

impl TrcHeader {
    /// The index of a marker by exact name.
    pub fn marker_index(&self, name: &str) -> Option<usize> {
        self.markers.iter().position(|m| m.name == name)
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
    /// any of the three cells is empty or NaN.
    pub positions: Vec<Option<DVec3>>,
}

/// Reads a TRC capture row by row.
pub struct TrcReader<R: BufRead> {
    header: TrcHeader,
    input: R,
}

impl<R: BufRead> TrcReader<R> {
    /// Reads the header. Header problems that make the data unreadable
    /// are returned as `Err`; warnings about the header are returned beside
    /// the reader. The header lines are added to `sources` under
    /// `file_name`.
    pub fn open(
        file_name: &str,
        input: R,
        sources: &mut SourceMap,
    ) -> Result<(TrcReader<R>, Vec<Diagnostic>), Vec<Diagnostic>> {
        let _ = (file_name, input, sources);
        Err(Vec::new())
    }

    pub fn header(&self) -> &TrcHeader {
        &self.header
    }

    /// Reads the next data row into `frame` (reusing its buffers). Returns
    /// `Ok(false)` at the end of the data. A malformed row is an error
    /// whose label points at the row (a snippet added to `sources`).
    pub fn next_frame(
        &mut self,
        frame: &mut Frame,
        sources: &mut SourceMap,
    ) -> Result<bool, Diagnostic> {
        let _ = (frame, sources, &mut self.input);
        Ok(false)
    }

    /// Warnings that need the whole file (declared counts against the
    /// rows, frame numbering); call after the last frame.
    pub fn finish(self, sources: &mut SourceMap) -> Vec<Diagnostic> {
        let _ = sources;
        Vec::new()
    }
}
