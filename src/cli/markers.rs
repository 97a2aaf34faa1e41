//! `skelc markers`: what a capture holds.

use std::io::{BufReader, Write};
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use miette::{miette, IntoDiagnostic, WrapErr};

use super::inputs::plain_io_error;
use super::Outcome;
use crate::capture::{CaptureSummary, TrcHeader, TrcReader};
use crate::source::SourceMap;

#[derive(Debug, Args)]
pub struct MarkersArgs {
    /// The capture (.trc).
    pub capture: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value = "human")]
    pub format: MarkersFormat,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MarkersFormat {
    Human,
    Json,
}

/// The read buffer: large enough that a 190 MB capture is read in few
/// system calls, small enough to keep memory flat.
const READ_BUFFER_BYTES: usize = 256 * 1024;

pub fn run(args: MarkersArgs) -> miette::Result<Outcome> {
    let name = args.capture.display().to_string();
    if args.capture.is_dir() {
        return Err(miette!(
            help = "pass a .trc capture file",
            "`{name}` is a directory, not a file"
        ));
    }
    let file = std::fs::File::open(&args.capture).map_err(|e| {
        miette!(
            help = "check the path of the capture",
            "cannot read `{name}`: {}",
            plain_io_error(&e)
        )
    })?;
    let input = BufReader::with_capacity(READ_BUFFER_BYTES, file);
    let mut sources = SourceMap::new();
    let (reader, mut diagnostics) = match TrcReader::open(&name, input, &mut sources) {
        Ok(opened) => opened,
        Err(errors) => {
            super::report(&errors, &sources);
            return Ok(Outcome::ProblemsFound);
        }
    };
    let header = reader.header().clone();
    let (summary, scan_diagnostics) = reader.summarize(&mut sources);
    diagnostics.extend(scan_diagnostics);
    let tally = super::report(&diagnostics, &sources);
    if tally.errors > 0 {
        return Ok(Outcome::ProblemsFound);
    }
    let text = match args.format {
        MarkersFormat::Human => human(&header, &summary),
        MarkersFormat::Json => json(&header, &summary),
    };
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
        .into_diagnostic()
        .wrap_err("cannot write to standard output")?;
    Ok(Outcome::Success)
}

/// The JSON form: `{"file", "markers", "frames", "first_frame",
/// "last_frame", "rate", "units", "missing", "zeros"}`, plus the time range.
fn json(header: &TrcHeader, summary: &CaptureSummary) -> String {
    let per_marker = |counts: &[u64]| -> serde_json::Map<String, serde_json::Value> {
        header
            .markers
            .iter()
            .zip(counts)
            .map(|(m, n)| (m.name.clone(), serde_json::Value::from(*n)))
            .collect()
    };
    let value = serde_json::json!({
        "file": header.file_name,
        "markers": header.markers.iter().map(|m| m.name.as_str()).collect::<Vec<_>>(),
        "frames": summary.frames,
        "first_frame": summary.first_frame,
        "last_frame": summary.last_frame,
        "rate": header.data_rate,
        "units": header.units.suffix(),
        "missing": per_marker(&summary.missing),
        "zeros": per_marker(&summary.zeros),
        "first_time": summary.first_time,
        "last_time": summary.last_time,
    });
    let mut text = serde_json::to_string_pretty(&value).unwrap_or_default();
    text.push('\n');
    text
}

/// A table for people: the capture's facts, then one line per marker.
fn human(header: &TrcHeader, summary: &CaptureSummary) -> String {
    let mut out = String::new();
    let range = match (summary.first_frame, summary.last_frame) {
        (Some(first), Some(last)) => format!(" (Frame# {first} to {last})"),
        _ => String::new(),
    };
    let times = match (summary.first_time, summary.last_time) {
        (Some(first), Some(last)) => format!("{first} s to {last} s"),
        _ => "-".into(),
    };
    out.push_str(&format!("capture  {}\n", header.file_name));
    out.push_str(&format!("frames   {}{range}\n", summary.frames));
    out.push_str(&format!("time     {times}\n"));
    out.push_str(&format!("rate     {} Hz\n", header.data_rate));
    out.push_str(&format!("units    {}\n", header.units.suffix()));
    out.push_str(&format!("markers  {}\n", header.markers.len()));
    if !header.markers.is_empty() {
        let width = header
            .markers
            .iter()
            .map(|m| m.name.chars().count())
            .max()
            .unwrap_or(0)
            .max("marker".len());
        out.push('\n');
        out.push_str(&format!(
            "{:<width$}  {:>7}  {:>7}\n",
            "marker", "missing", "zeros"
        ));
        for ((marker, missing), zeros) in header
            .markers
            .iter()
            .zip(&summary.missing)
            .zip(&summary.zeros)
        {
            out.push_str(&format!(
                "{:<width$}  {missing:>7}  {zeros:>7}\n",
                marker.name
            ));
        }
    }
    out
}
