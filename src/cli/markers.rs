//! `skelc markers`: what a capture holds.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use miette::{IntoDiagnostic, WrapErr};
use serde::Serialize;

use super::Outcome;
use crate::capture::{CaptureSummary, Frame, FrameSource, TrcHeader};
use crate::eval::sanity::{closest_axis, MarkerEnds};
use crate::source::SourceMap;

#[derive(Debug, Args)]
pub struct MarkersArgs {
    /// The capture (.trc or .c3d, recognised by its content).
    pub capture: PathBuf,
    /// The unit of a C3D capture that does not say (no POINT:UNITS).
    #[arg(long = "capture-unit", value_enum, value_name = "UNIT")]
    pub capture_unit: Option<super::build::SceneUnit>,
    /// Output format.
    #[arg(long, value_enum, default_value = "human")]
    pub format: MarkersFormat,
    /// Read an exact (0, 0, 0) marker as a position, not as a gap.
    #[arg(long = "keep-zeros")]
    pub keep_zeros: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MarkersFormat {
    Human,
    Json,
}

pub fn run(args: MarkersArgs) -> miette::Result<Outcome> {
    let name = args.capture.display().to_string();
    let file = super::inputs::open_capture(&args.capture)?;
    let mut sources = SourceMap::new();
    let (reader, mut diagnostics) = match super::inputs::read_capture_header(
        &name,
        file,
        &mut sources,
        args.capture_unit,
        None,
    ) {
        Ok(opened) => opened,
        Err(errors) => {
            super::report(&errors, &sources);
            return Ok(Outcome::ProblemsFound);
        }
    };
    let header = reader.header().clone();
    let reader = reader.keep_zeros(args.keep_zeros);
    let (summary, scan_diagnostics) = reader.summarize(&mut sources);
    diagnostics.extend(scan_diagnostics);
    let tally = super::report(&diagnostics, &sources);
    if tally.errors > 0 {
        return Ok(Outcome::ProblemsFound);
    }
    let text = match args.format {
        MarkersFormat::Human => {
            let up = standing_axis(&args, &header, &mut sources)?;
            human(&header, &summary, args.keep_zeros, &up)
        }
        MarkersFormat::Json => json(&header, &summary, args.keep_zeros),
    };
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
        .into_diagnostic()
        .wrap_err("cannot write to standard output")?;
    Ok(Outcome::Success)
}

/// The axis the capture stands along, in words: from its first frame
/// with every head and foot marker ([`MarkerEnds`], by their names), or
/// why it cannot tell. Reads the capture again, up to that frame.
fn standing_axis(
    args: &MarkersArgs,
    header: &TrcHeader,
    sources: &mut SourceMap,
) -> miette::Result<String> {
    // By the names rules give them: `LFHD` of `Justin:LFHD` too.
    let ends = MarkerEnds::of(header.rule_names());
    if !ends.any() {
        return Ok("cannot tell (no head and foot markers, by their names)".to_string());
    }
    let name = args.capture.display().to_string();
    let file = super::inputs::open_capture(&args.capture)?;
    // The header's problems were reported by the first reading.
    if let Ok((reader, _)) =
        super::inputs::read_capture_header(&name, file, sources, args.capture_unit, None)
    {
        let mut reader = reader.keep_zeros(args.keep_zeros);
        let needed: Vec<usize> = ends.head.iter().chain(&ends.feet).copied().collect();
        reader.read_only(&needed);
        let mut frame = Frame::default();
        while let Ok(true) = reader.next_frame(&mut frame, sources) {
            if let Some(rise) = ends.rise(&frame.positions) {
                let (axis, upward) = closest_axis(rise);
                let sign = if upward { "" } else { "-" };
                return Ok(format!(
                    "{sign}{} (the head above the feet in frame {})",
                    axis.letter(),
                    frame.number
                ));
            }
        }
    }
    Ok("cannot tell (no frame has every head and foot marker)".to_string())
}

/// The JSON form: `{"file", "markers", "frames", "first_frame",
/// "last_frame", "rate", "units", "missing", "zeros", "first_time",
/// "last_time", "empty", "nan", "keep_zeros"}`, keys in that order;
/// `missing` (gaps of every encoding), `zeros` (exact (0, 0, 0) triples),
/// `empty` and `nan` (gaps written so) are keyed by marker name in the
/// capture's column order, like `markers`.
///
/// The markers are named by [`crate::capture::labels::keys`], so that every key of an
/// object is unique even where a C3D capture repeats a label.
fn json(header: &TrcHeader, summary: &CaptureSummary, keep_zeros: bool) -> String {
    let empty: Vec<u64> = summary.gaps.iter().map(|g| g.empty).collect();
    let nan: Vec<u64> = summary.gaps.iter().map(|g| g.nan).collect();
    let keys = crate::capture::labels::keys(&header.markers);
    let document = Document {
        file: &header.file_name,
        markers: keys.iter().map(String::as_str).collect(),
        frames: summary.frames,
        first_frame: summary.first_frame,
        last_frame: summary.last_frame,
        rate: header.data_rate,
        units: header.units.suffix(),
        missing: PerMarker(&keys, &summary.missing),
        zeros: PerMarker(&keys, &summary.zeros),
        first_time: summary.first_time,
        last_time: summary.last_time,
        empty: PerMarker(&keys, &empty),
        nan: PerMarker(&keys, &nan),
        keep_zeros,
        subjects: &header.subjects,
        processor: header.c3d.as_ref().map(|c| c.processor.name()),
        storage: header.c3d.as_ref().map(|c| c.storage.name()),
    };
    let mut text = serde_json::to_string_pretty(&document).unwrap_or_default();
    text.push('\n');
    text
}

/// What `--format json` prints, in the order written.
#[derive(Serialize)]
struct Document<'a> {
    file: &'a str,
    markers: Vec<&'a str>,
    frames: u64,
    first_frame: Option<i64>,
    last_frame: Option<i64>,
    rate: f64,
    units: &'static str,
    missing: PerMarker<'a>,
    zeros: PerMarker<'a>,
    first_time: Option<f64>,
    last_time: Option<f64>,
    empty: PerMarker<'a>,
    nan: PerMarker<'a>,
    keep_zeros: bool,
    /// The subjects of `SUBJECT:MARKER` labels, when there are any.
    #[serde(skip_serializing_if = "<[String]>::is_empty")]
    subjects: &'a [String],
    /// C3D only: `Intel`, `DEC` or `MIPS`.
    #[serde(skip_serializing_if = "Option::is_none")]
    processor: Option<&'static str>,
    /// C3D only: `float` or `integer`.
    #[serde(skip_serializing_if = "Option::is_none")]
    storage: Option<&'static str>,
}

/// A count per marker, serialized as an object keyed by
/// [`crate::capture::labels::keys`] in the capture's column order (a `serde_json::Map`
/// would sort it by name).
struct PerMarker<'a>(&'a [String], &'a [u64]);

impl Serialize for PerMarker<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_map(self.0.iter().zip(self.1))
    }
}

/// A table for people: the capture's facts, then one line per marker
/// with its gaps (all encodings), and how many are written as empty
/// cells, NaN and (0, 0, 0).
fn human(header: &TrcHeader, summary: &CaptureSummary, keep_zeros: bool, up: &str) -> String {
    let mut out = String::new();
    let range = match (summary.first_frame, summary.last_frame) {
        (Some(first), Some(last)) => format!(" (Frame# {first} to {last})"),
        _ => String::new(),
    };
    let times = match (summary.first_time, summary.last_time) {
        (Some(first), Some(last)) => format!(
            "{} s to {} s",
            crate::diagnostics::words::seconds(first),
            crate::diagnostics::words::seconds(last)
        ),
        _ => "-".into(),
    };
    out.push_str(&format!("capture  {}\n", header.file_name));
    out.push_str(&format!("frames   {}{range}\n", summary.frames));
    out.push_str(&format!("time     {times}\n"));
    out.push_str(&format!("rate     {} Hz\n", header.data_rate));
    out.push_str(&format!("units    {}\n", header.units.suffix()));
    out.push_str(&format!("markers  {}\n", header.markers.len()));
    out.push_str(&format!("up       {up}\n"));
    if !header.subjects.is_empty() {
        out.push_str(&format!("subjects {}\n", header.subjects.join(", ")));
    }
    if let Some(c3d) = &header.c3d {
        out.push_str(&format!(
            "format   C3D, {} processor, {} data\n",
            c3d.processor.name(),
            c3d.storage.name()
        ));
    }
    if !header.markers.is_empty() {
        let keys = crate::capture::labels::keys(&header.markers);
        let width = keys
            .iter()
            .map(|k| k.chars().count())
            .max()
            .unwrap_or(0)
            .max("marker".len());
        out.push('\n');
        // A C3D capture marks gaps by a negative residual, not by cells.
        let (empty, cell) = if header.c3d.is_some() {
            ("residual", 8)
        } else {
            ("empty", 7)
        };
        out.push_str(&format!(
            "{:<width$}  {:>7}  {:>cell$}  {:>7}  {:>7}\n",
            "marker", "missing", empty, "NaN", "zeros"
        ));
        let rows = keys
            .iter()
            .zip(&summary.missing)
            .zip(&summary.zeros)
            .zip(&summary.gaps);
        for (((marker, missing), zeros), gaps) in rows {
            let first = if header.c3d.is_some() {
                gaps.residual
            } else {
                gaps.empty
            };
            out.push_str(&format!(
                "{:<width$}  {missing:>7}  {first:>cell$}  {:>7}  {zeros:>7}\n",
                marker, gaps.nan
            ));
        }
        out.push('\n');
        out.push_str(if header.c3d.is_some() {
            if keep_zeros {
                "missing counts negative residuals; zeros (exact 0, 0, 0) are read as positions (--keep-zeros)\n"
            } else {
                "missing counts every gap: negative residuals and zeros (exact 0, 0, 0)\n"
            }
        } else if keep_zeros {
            "missing counts empty and NaN cells; zeros (exact 0, 0, 0) are read as positions (--keep-zeros)\n"
        } else {
            "missing counts every gap: empty cells, NaN and zeros (exact 0, 0, 0)\n"
        });
    }
    out
}
