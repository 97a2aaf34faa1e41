//! C3D captures: one more source of frames behind the capture stage's
//! boundary. [`C3dReader::open`] reads the header block and the parameter
//! section (at most 255 blocks of 512 bytes) and yields the same
//! [`TrcHeader`] the TRC reader does; [`C3dReader::next_frame`] then reads
//! one frame at a time into a reused buffer, so memory does not grow with
//! the number of frames.
//!
//! A binary file has no lines to point at, so the reader adds a short text
//! to the [`SourceMap`], named `FILE (parameters)`, that describes what it
//! read (`POINT:UNITS = "mm"`, one `POINT:LABELS[N]` line per point, where
//! the data starts and how many frames it holds); labels point into that
//! text, and messages about damage give the byte offset in the file.
//! See `docs/c3d.md`.

mod params;

use std::io::{BufRead, Read};

use glam::DVec3;

use super::{Frame, GapKind, MarkerColumn, TrcHeader};
use crate::diagnostics::{codes, words, Diagnostic};
use crate::source::{SourceMap, Span};
use crate::syntax::ast::Unit;

pub use params::{dec_float, Processor};
use params::{Damage, HeaderBlock, Parameters};

const BLOCK: usize = 512;

/// How the data section stores its values (the sign of POINT:SCALE).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Storage {
    /// 32-bit floats, already in the capture's unit.
    Float,
    /// 16-bit integers, multiplied by POINT:SCALE.
    Integer,
}

impl Storage {
    /// Bytes per word.
    pub fn word_size(self) -> usize {
        match self {
            Storage::Float => 4,
            Storage::Integer => 2,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Storage::Float => "float",
            Storage::Integer => "integer",
        }
    }
}

/// The facts of a C3D capture beyond what a TRC header holds, for
/// `skelc markers` and the docs.
#[derive(Debug, Clone, PartialEq)]
pub struct C3dInfo {
    pub processor: Processor,
    pub storage: Storage,
    /// POINT:SCALE (or the header's).
    pub scale: f64,
    /// The first frame's number.
    pub first_frame: i64,
    /// The number of frames the file declares.
    pub frames: u64,
    /// Points per frame (POINT:USED).
    pub points: usize,
    /// Labels POINT:LABELS (and LABELS2, ...) holds.
    pub labels_in_file: usize,
    /// Analog samples per frame (skipped).
    pub analog_words: usize,
    /// Byte offset of the data section.
    pub data_offset: u64,
    /// Bytes per frame (points and analog).
    pub frame_bytes: usize,
    /// POINT:UNITS was absent or unknown and millimetres were assumed
    /// (or `--capture-unit` gave the unit).
    pub units_assumed: bool,
}

/// Whether the first bytes of a file are those of a C3D header block:
/// byte 1 points at the parameter section (block 2 or later; a value above
/// 31 would put the parameters after 15 KB of nothing, and text files
/// start with a printable character there) and byte 2 is `0x50`.
pub fn looks_like_c3d(first: &[u8]) -> bool {
    matches!(first, [p, 0x50, ..] if (2..32).contains(p))
}

/// Options for opening a C3D capture.
#[derive(Debug, Clone, Copy, Default)]
pub struct C3dOptions {
    /// The unit to read the coordinates in when POINT:UNITS is absent or
    /// unknown (`--capture-unit`); millimetres with a warning otherwise.
    pub unit: Option<Unit>,
}

/// Reads a C3D capture frame by frame.
pub struct C3dReader<R: BufRead> {
    header: TrcHeader,
    info: C3dInfo,
    input: R,
    /// One frame's bytes; reused.
    buffer: Vec<u8>,
    frames_read: u64,
    at_end: bool,
    keep_zeros: bool,
    /// The description's line about the frames, for data problems.
    frames_span: Span,
    /// The warning of a file cut inside its data, after its whole frames
    /// were read; [`C3dReader::finish`] returns it.
    cut: Option<Diagnostic>,
}

/// The description of a C3D file that the [`SourceMap`] holds in place of
/// its bytes; lines are added as the reader learns things, and each line's
/// span is kept for labels.
struct Description {
    text: String,
}

impl Description {
    fn new(file_name: &str) -> Description {
        Description {
            text: format!("# what skelc read from the C3D file `{file_name}`\n"),
        }
    }

    /// Adds a line; returns the byte range of `focus` inside it (the whole
    /// line when `focus` is not in it).
    fn line(&mut self, line: &str, focus: &str) -> std::ops::Range<usize> {
        let start = self.text.len();
        self.text.push_str(line);
        self.text.push('\n');
        match line.find(focus).filter(|_| !focus.is_empty()) {
            Some(i) => start + i..start + i + focus.len(),
            None => start..start + line.len(),
        }
    }
}

/// An error while opening: the description so far with a last line about
/// the problem, and the diagnostic.
#[allow(clippy::too_many_arguments)]
fn fail(
    file_name: &str,
    mut description: Description,
    sources: &mut SourceMap,
    code: &'static codes::Code,
    line: String,
    message: String,
    label: &str,
    help: &str,
) -> Vec<Diagnostic> {
    let range = description.line(&line, "");
    let file = sources.add(format!("{file_name} (parameters)"), description.text);
    vec![Diagnostic::new(code, message)
        .with_primary(Span::new(file, range), label)
        .with_help(help)]
}

/// Reads up to `buffer.len()` bytes; returns how many were read (fewer
/// only at the end of the input).
fn read_full<R: Read>(input: &mut R, buffer: &mut [u8]) -> std::io::Result<usize> {
    let mut filled = 0;
    while filled < buffer.len() {
        match input.read(&mut buffer[filled..]) {
            Ok(0) => break,
            Ok(n) => filled += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(filled)
}

const TRUNCATED_HELP: &str =
    "copy the file again from the capture system, or export it again; an interrupted transfer is the usual cause";
const CORRUPT_HELP: &str = "export the capture again; the file is damaged";

impl<R: BufRead> C3dReader<R> {
    /// Reads the header block and the parameter section and moves to the
    /// data section. Problems that make the data unreadable are `Err`;
    /// warnings (units assumed, empty or repeated labels) are returned
    /// beside the reader.
    pub fn open(
        file_name: &str,
        mut input: R,
        sources: &mut SourceMap,
        options: C3dOptions,
    ) -> Result<(C3dReader<R>, Vec<Diagnostic>), Vec<Diagnostic>> {
        let mut d = Description::new(file_name);
        let io_fail = |d: Description, sources: &mut SourceMap, err: std::io::Error| {
            fail(
                file_name,
                d,
                sources,
                &codes::TRUNCATED_C3D,
                format!("reading stopped: {err}"),
                format!("`{file_name}` could not be read to the end: {err}"),
                "reading stopped here",
                "check that the file is readable and not being written to",
            )
        };
        let mut block0 = vec![0u8; BLOCK];
        let got = match read_full(&mut input, &mut block0) {
            Ok(n) => n,
            Err(e) => return Err(io_fail(d, sources, e)),
        };
        if got < BLOCK {
            return Err(fail(
                file_name,
                d,
                sources,
                &codes::TRUNCATED_C3D,
                format!("header block: bytes 0 to 511; the file ends at byte {got}"),
                format!("the C3D file `{file_name}` ends at byte {got}, inside its 512-byte header block"),
                "the file ends here",
                TRUNCATED_HELP,
            ));
        }
        let parameter_block = usize::from(block0[0]);
        if block0[1] != 0x50 || parameter_block < 2 {
            let what = if block0[1] != 0x50 {
                format!("byte 2 is 0x{:02x}, not 0x50", block0[1])
            } else {
                format!(
                    "byte 1 points at block {parameter_block}, before the end of the header block"
                )
            };
            return Err(fail(
                file_name,
                d,
                sources,
                &codes::NOT_A_C3D,
                format!("header block: {what}"),
                format!("`{file_name}` is not a C3D file: {what}"),
                "a C3D header block starts with the parameter block (2) and 0x50",
                "pass a C3D file as the capture system wrote it, or a .trc export",
            ));
        }
        // The blocks between the header and the parameters (usually none).
        let mut skip = vec![0u8; BLOCK];
        for block in 2..parameter_block {
            match read_full(&mut input, &mut skip) {
                Ok(BLOCK) => {}
                Ok(n) => {
                    let end = (block - 1) * BLOCK + n;
                    return Err(fail(
                        file_name,
                        d,
                        sources,
                        &codes::TRUNCATED_C3D,
                        format!("header block: parameters at block {parameter_block} (byte {}); the file ends at byte {end}", (parameter_block - 1) * BLOCK),
                        format!("the C3D file `{file_name}` ends at byte {end}, before its parameter section at byte {}", (parameter_block - 1) * BLOCK),
                        "the parameter section should start here",
                        TRUNCATED_HELP,
                    ));
                }
                Err(e) => return Err(io_fail(d, sources, e)),
            }
        }
        let parameter_offset = (parameter_block - 1) * BLOCK;
        let mut first = vec![0u8; BLOCK];
        match read_full(&mut input, &mut first) {
            Ok(BLOCK) => {}
            Ok(n) => {
                let end = parameter_offset + n;
                return Err(fail(
                    file_name,
                    d,
                    sources,
                    &codes::TRUNCATED_C3D,
                    format!("parameter section at byte {parameter_offset}; the file ends at byte {end}"),
                    format!("the C3D file `{file_name}` ends at byte {end}, inside the first block of its parameter section (bytes {parameter_offset} to {})", parameter_offset + BLOCK - 1),
                    "the file ends inside this block",
                    TRUNCATED_HELP,
                ));
            }
            Err(e) => return Err(io_fail(d, sources, e)),
        }
        let Some(processor) = Processor::from_byte(first[3]) else {
            let offset = parameter_offset + 3;
            return Err(fail(
                file_name,
                d,
                sources,
                &codes::NOT_A_C3D,
                format!("processor type (byte {offset}) = {}", first[3]),
                format!(
                    "`{file_name}` is not a C3D file: the processor type at byte {offset} is {}, not 84 (Intel), 85 (DEC) or 86 (MIPS)",
                    first[3]
                ),
                "not a C3D processor type",
                "pass a C3D file as the capture system wrote it, or a .trc export",
            ));
        };
        let head = HeaderBlock::parse(&block0, processor);
        d.line(
            &format!(
                "header block: parameters at block {parameter_block}, data at block {}, frames {} to {}, {} points, {} analog samples per frame, rate {}, scale {}",
                head.data_start, head.first_frame, head.last_frame, head.points, head.analog_words, head.rate, head.scale
            ),
            "",
        );
        let declared_blocks = usize::from(first[2]).max(1);
        // A data section that starts inside the declared parameter blocks
        // ends the parameters there.
        let data_block = usize::from(head.data_start);
        let blocks = if data_block > parameter_block {
            declared_blocks.min(data_block - parameter_block)
        } else {
            declared_blocks
        };
        d.line(
            &format!(
                "parameter section: byte {parameter_offset}, {}, processor {} ({})",
                words::count(declared_blocks, "block"),
                processor.name(),
                first[3]
            ),
            "",
        );
        let mut bytes = first;
        bytes.reserve(BLOCK * (blocks - 1));
        for block in 1..blocks {
            let start = bytes.len();
            bytes.resize(start + BLOCK, 0);
            match read_full(&mut input, &mut bytes[start..]) {
                Ok(BLOCK) => {}
                Ok(n) => {
                    let end = parameter_offset + start + n;
                    return Err(fail(
                        file_name,
                        d,
                        sources,
                        &codes::TRUNCATED_C3D,
                        format!("parameter block {} of {blocks} at byte {}; the file ends at byte {end}", block + 1, parameter_offset + start),
                        format!(
                            "the C3D file `{file_name}` ends at byte {end}, inside parameter block {} of {blocks} (the section should end at byte {})",
                            block + 1,
                            parameter_offset + blocks * BLOCK
                        ),
                        "the file ends inside this block",
                        TRUNCATED_HELP,
                    ));
                }
                Err(e) => return Err(io_fail(d, sources, e)),
            }
        }
        let parameters = match Parameters::parse(bytes, parameter_offset as u64, processor) {
            Ok(p) => p,
            Err(Damage { offset, what }) => {
                return Err(fail(
                    file_name,
                    d,
                    sources,
                    &codes::CORRUPT_C3D,
                    format!("byte {offset}: {what}"),
                    format!("the parameter section of `{file_name}` is damaged at byte {offset}: {what}"),
                    "the damaged record",
                    CORRUPT_HELP,
                ));
            }
        };
        let section_end = parameter_offset + blocks * BLOCK;
        Self::from_parameters(
            file_name,
            input,
            sources,
            options,
            d,
            head,
            parameters,
            section_end as u64,
        )
    }

    #[allow(clippy::too_many_arguments)]
    fn from_parameters(
        file_name: &str,
        mut input: R,
        sources: &mut SourceMap,
        options: C3dOptions,
        mut d: Description,
        head: HeaderBlock,
        parameters: Parameters,
        section_end: u64,
    ) -> Result<(C3dReader<R>, Vec<Diagnostic>), Vec<Diagnostic>> {
        let p = &parameters;
        let mut later: Vec<(std::ops::Range<usize>, Pending)> = Vec::new();
        let bad = |d: Description,
                   sources: &mut SourceMap,
                   line: String,
                   message: String,
                   label: &str,
                   help: &str| {
            fail(
                file_name,
                d,
                sources,
                &codes::BAD_C3D_PARAMETER,
                line,
                message,
                label,
                help,
            )
        };
        // A numeric parameter, or the header's value when it is absent.
        let number = |d: &mut Description,
                      name: &str,
                      unsigned: bool,
                      fallback: f64,
                      what: &str|
         -> Result<(f64, std::ops::Range<usize>), (String, String)> {
            match p.get("POINT", name) {
                Some(param) => match p.number(param, 0, unsigned) {
                    Some(v) => {
                        let value = v.to_string();
                        let range = d.line(&format!("POINT:{name} = {value}"), &value);
                        Ok((v, range))
                    }
                    None => Err((
                        format!("POINT:{name} at byte {}: {} with no value", param.offset, param.kind.name()),
                        format!("POINT:{name} in `{file_name}` (byte {}) is {} with no value, not a number", param.offset, param.kind.name()),
                    )),
                },
                None => {
                    let value = fallback.to_string();
                    let range = d.line(
                        &format!("POINT:{name} absent: the header's {what}, {value}"),
                        &value,
                    );
                    Ok((fallback, range))
                }
            }
        };
        let fallbacks = [
            ("USED", true, f64::from(head.points), "point count"),
            ("SCALE", false, head.scale, "scale"),
            ("RATE", false, head.rate, "rate"),
            ("DATA_START", true, f64::from(head.data_start), "data block"),
        ];
        let mut values = [0.0f64; 4];
        let mut ranges: [std::ops::Range<usize>; 4] = Default::default();
        for ((slot, range), (name, unsigned, fallback, what)) in
            values.iter_mut().zip(ranges.iter_mut()).zip(fallbacks)
        {
            match number(&mut d, name, unsigned, fallback, what) {
                Ok((v, r)) => {
                    *slot = v;
                    *range = r;
                }
                Err((line, message)) => {
                    return Err(bad(
                        d,
                        sources,
                        line,
                        message,
                        "this parameter",
                        "export the capture again",
                    ));
                }
            }
        }
        let [used, scale, rate, data_start] = values;
        // Counts are 16-bit words in a C3D file; a float parameter could
        // say anything, and nothing may be sized by it.
        for (value, name, low, range) in [
            (used, "POINT:USED", 0.0, &ranges[0]),
            (data_start, "POINT:DATA_START", 1.0, &ranges[3]),
        ] {
            if !(value.is_finite() && (low..=65535.0).contains(&value)) {
                let range = range.clone();
                let file = sources.add(format!("{file_name} (parameters)"), d.text);
                return Err(vec![Diagnostic::new(
                    &codes::BAD_C3D_PARAMETER,
                    format!("{name} of `{file_name}` is {value}; it must be a whole number from {low} to 65535"),
                )
                .with_primary(Span::new(file, range), "this value")
                .with_help("correct the parameter with a C3D editor, or export the capture again")]);
            }
        }
        let points = used as usize;
        if !(rate.is_finite() && rate > 0.0) {
            return Err(bad(
                d,
                sources,
                format!("frame rate: {rate}"),
                format!("the frame rate of `{file_name}` is {rate}; it must be a positive number of frames per second"),
                "the rate POINT:RATE (or the header) gives",
                "correct POINT:RATE with a C3D editor, or export the capture again",
            ));
        }
        let storage = if scale < 0.0 {
            Storage::Float
        } else {
            Storage::Integer
        };
        if !scale.is_finite() || (storage == Storage::Integer && scale == 0.0) {
            return Err(bad(
                d,
                sources,
                format!("scale: {scale}"),
                format!("the scale of `{file_name}` is {scale}; integer data needs a positive scale and float data a negative one"),
                "the scale POINT:SCALE (or the header) gives",
                "correct POINT:SCALE with a C3D editor, or export the capture again",
            ));
        }
        let data_offset = (data_start.max(1.0) as u64 - 1) * BLOCK as u64;
        if data_offset < section_end {
            return Err(fail(
                file_name,
                d,
                sources,
                &codes::CORRUPT_C3D,
                format!("data section: block {data_start} (byte {data_offset}), inside the parameter section (which ends at byte {section_end})"),
                format!("the data section of `{file_name}` starts at byte {data_offset}, inside the parameter section, which ends at byte {section_end}"),
                "the data section's start (POINT:DATA_START or header word 9)",
                CORRUPT_HELP,
            ));
        }

        // Frames: the header's first and last frame, unless the header
        // cannot hold them (more than 65535 frames): then TRIAL's fields.
        let mut first_frame = i64::from(head.first_frame);
        let mut last_frame = i64::from(head.last_frame);
        let field = |name: &str| {
            p.get("TRIAL", name).and_then(|param| {
                // Two unsigned 16-bit words (a float parameter is clamped
                // to the same range).
                let word = |v: f64| v.clamp(0.0, 65535.0) as i64;
                let low = word(p.number(param, 0, true)?);
                let high = word(p.number(param, 1, true).unwrap_or(0.0));
                Some(high * 65536 + low)
            })
        };
        if let Some(start) = field("ACTUAL_START_FIELD").filter(|&s| s > 0) {
            first_frame = start;
        }
        if head.last_frame == u16::MAX || head.last_frame < head.first_frame {
            if let Some(end) = field("ACTUAL_END_FIELD") {
                last_frame = end;
            } else if let Some(frames) = p.get("POINT", "FRAMES").and_then(|f| p.number(f, 0, true))
            {
                last_frame = first_frame + frames.clamp(0.0, 65535.0) as i64 - 1;
            }
        }
        if last_frame < first_frame - 1 {
            return Err(bad(
                d,
                sources,
                format!("frames: first {first_frame}, last {last_frame}"),
                format!(
                    "`{file_name}` says its first frame is {first_frame} and its last {last_frame}"
                ),
                "the first frame is after the last",
                "export the capture again",
            ));
        }
        // Without points there is nothing to read in a frame, and a frame
        // count (up to 2^32 from TRIAL) would be a loop over nothing.
        let frames = if points == 0 {
            0
        } else {
            (last_frame - first_frame + 1) as u64
        };
        let word_size = storage.word_size();
        let analog_words = usize::from(head.analog_words);
        let frame_bytes = (4 * points + analog_words) * word_size;
        let frames_range = d.line(
            &format!(
                "data section: byte {data_offset}, {} from {first_frame} to {last_frame}, {} bytes each ({} {} points, {} analog samples)",
                words::count(frames, "frame"),
                frame_bytes,
                points,
                storage.name(),
                analog_words
            ),
            "",
        );

        // Units.
        let units_range;
        let (units, units_assumed) = match p.get("POINT", "UNITS") {
            Some(param) => {
                let raw = p.strings(param).into_iter().next().unwrap_or_default();
                let range = d.line(&format!("POINT:UNITS = \"{raw}\""), &format!("\"{raw}\""));
                units_range = range.clone();
                match unit_named(&raw) {
                    Some(u) => (u, false),
                    None => {
                        let unit = options.unit.unwrap_or(Unit::Mm);
                        later.push((range, Pending::UnknownUnits(raw, options.unit.is_some())));
                        (unit, true)
                    }
                }
            }
            None => {
                let unit = options.unit.unwrap_or(Unit::Mm);
                let range = d.line(
                    &format!("POINT:UNITS absent: read as {}", unit.suffix()),
                    "POINT:UNITS absent",
                );
                units_range = range.clone();
                if options.unit.is_none() {
                    later.push((range, Pending::NoUnits));
                }
                (unit, true)
            }
        };

        // Labels: LABELS, LABELS2, LABELS3 ... up to POINT:USED.
        let mut labels: Vec<(String, String)> = Vec::new();
        let mut labels_in_file = 0usize;
        for n in 1.. {
            let name = if n == 1 {
                "LABELS".to_string()
            } else {
                format!("LABELS{n}")
            };
            let Some(param) = p.get("POINT", &name) else {
                break;
            };
            for (i, label) in p.strings(param).into_iter().enumerate() {
                labels_in_file += 1;
                if labels.len() < points {
                    labels.push((format!("POINT:{name}[{}]", i + 1), label));
                }
            }
            if n > 1000 {
                break;
            }
        }
        let mut markers = Vec::with_capacity(points);
        let mut empty: Vec<(usize, std::ops::Range<usize>)> = Vec::new();
        let mut first_label_range = None;
        for index in 0..points {
            let (place, label) = labels
                .get(index)
                .cloned()
                .unwrap_or_else(|| (String::new(), String::new()));
            let point = format!("point {}", index + 1);
            let range = if place.is_empty() {
                d.line(
                    &format!("{point}: no label (POINT:LABELS holds {labels_in_file})"),
                    &point,
                )
            } else if label.is_empty() {
                d.line(&format!("{place} = \"\" ({point})"), "\"\"")
            } else {
                let quoted = format!("\"{label}\"");
                d.line(&format!("{place} = {quoted} ({point})"), &quoted)
            };
            // The marker list spans every label line, first to last.
            let start = first_label_range
                .as_ref()
                .map_or(range.start, |r: &std::ops::Range<usize>| r.start);
            first_label_range = Some(start..range.end);
            let name = if label.is_empty() {
                empty.push((index, range.clone()));
                point
            } else {
                label
            };
            markers.push((name, range));
        }
        if points == 0 {
            first_label_range = Some(d.line("POINT:LABELS: no points", "POINT:LABELS"));
        }

        let stray = p.stray_pointer.as_ref().map(|stray| {
            let line = format!(
                "parameter chain: ends at {}, whose pointer (byte {}) points at byte {}, past the section's end at byte {}",
                stray.record, stray.offset, stray.target, stray.section_end
            );
            (d.line(&line, &format!("byte {}", stray.offset)), stray)
        });
        let file = sources.add(format!("{file_name} (parameters)"), d.text);
        let span = |r: std::ops::Range<usize>| Span::new(file, r);
        let marker_row_span = span(first_label_range.unwrap_or(0..0));
        let mut warnings = Vec::new();
        if let Some((range, stray)) = stray {
            warnings.push(
                Diagnostic::new(
                    &codes::C3D_POINTER_PAST_SECTION,
                    format!(
                        "the pointer after the parameter record `{}` of `{file_name}` (byte {}) points past the end of the parameter section",
                        stray.record, stray.offset
                    ),
                )
                .with_primary(span(range), format!("points at byte {}", stray.target))
                .with_note(format!(
                    "the section ends at byte {}; skelc reads the parameters up to `{}`, as py-c3d and ezc3d do",
                    stray.section_end, stray.record
                ))
                .with_help("none needed if the capture reads as expected; a C3D editor that saves the file again repairs the pointer"),
            );
        }
        for (range, pending) in later {
            let help = "pass `--capture-unit m` (or `cm`, `mm`) to give the capture's unit, or `allow c3d_units_assumed` once checked";
            let (message, label) = match pending {
                Pending::NoUnits => (
                    format!("the C3D capture `{file_name}` has no POINT:UNITS; skelc reads it in millimetres"),
                    "no POINT:UNITS parameter".to_string(),
                ),
                Pending::UnknownUnits(raw, given) => {
                    let unit = if given { "the unit given by --capture-unit" } else { "millimetres" };
                    (
                        format!("the C3D capture `{file_name}` has POINT:UNITS `{raw}`, which skelc does not know; it reads it in {unit}"),
                        "not `mm`, `cm` or `m`".to_string(),
                    )
                }
            };
            warnings.push(
                Diagnostic::new(&codes::C3D_UNITS_ASSUMED, message)
                    .with_primary(span(range), label)
                    .with_note(
                        "SIMI and BTS writers omit POINT:UNITS; the values may well be metres",
                    )
                    .with_help(help),
            );
        }
        const MAX_LABEL_REPORTS: usize = 10;
        if !empty.is_empty() {
            let (index, range) = empty[0].clone();
            let mut diagnostic = Diagnostic::new(
                &codes::C3D_EMPTY_LABEL,
                format!(
                    "{} of `{file_name}` {} no label; skelc names {} `point N`",
                    words::count(empty.len(), "point"),
                    words::agree(empty.len(), "has", "have"),
                    if empty.len() == 1 { "it" } else { "them" }
                ),
            )
            .with_primary(span(range), format!("point {} has no label", index + 1));
            for (index, range) in empty.iter().skip(1).take(MAX_LABEL_REPORTS - 1) {
                diagnostic =
                    diagnostic.with_secondary(span(range.clone()), format!("point {}", index + 1));
            }
            warnings.push(
                diagnostic
                    .with_note("no rule can use a point without a label")
                    .with_help("none needed; label the point in the capture to use it"),
            );
        }
        // One warning per repeated label, naming every point that has it.
        let mut by_name: std::collections::HashMap<&str, Vec<usize>> =
            std::collections::HashMap::new();
        let mut order: Vec<&str> = Vec::new();
        let mut unlabelled = vec![false; markers.len()];
        for (index, _) in &empty {
            unlabelled[*index] = true;
        }
        for (index, (name, _)) in markers.iter().enumerate() {
            if unlabelled[index] {
                continue;
            }
            let entry = by_name.entry(name.as_str()).or_default();
            if entry.len() == 1 {
                order.push(name.as_str());
            }
            entry.push(index);
        }
        for (n, name) in order.iter().enumerate() {
            let indexes = &by_name[name];
            if n == MAX_LABEL_REPORTS {
                if let Some(last) = warnings.last_mut() {
                    last.notes.push(format!(
                        "{} more {} repeated; only the first {MAX_LABEL_REPORTS} are shown",
                        words::count(order.len() - MAX_LABEL_REPORTS, "label"),
                        words::is_are(order.len() - MAX_LABEL_REPORTS)
                    ));
                }
                break;
            }
            let list: Vec<String> = indexes.iter().map(|i| (i + 1).to_string()).collect();
            let list = match list.split_last() {
                Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
                _ => list.join(""),
            };
            let mut diagnostic = Diagnostic::new(
                &codes::C3D_DUPLICATE_LABEL,
                format!(
                    "the C3D capture `{file_name}` labels {} points `{name}` (points {list})",
                    indexes.len(),
                ),
            )
            .with_primary(
                span(markers[indexes[1]].1.clone()),
                format!("point {} is `{name}` again", indexes[1] + 1),
            )
            .with_secondary(
                span(markers[indexes[0]].1.clone()),
                format!("point {} is `{name}`", indexes[0] + 1),
            );
            for &index in indexes.iter().skip(2).take(MAX_LABEL_REPORTS) {
                diagnostic = diagnostic.with_secondary(
                    span(markers[index].1.clone()),
                    format!("point {}", index + 1),
                );
            }
            warnings.push(
                diagnostic
                    .with_note("every point is read; a rule that uses this label is an error")
                    .with_help(
                        "none needed unless a rule uses the label; rename the points to use it",
                    ),
            );
        }

        // Move to the data section.
        let gap = data_offset - section_end;
        match std::io::copy(&mut (&mut input).take(gap), &mut std::io::sink()) {
            Ok(n) if n == gap => {}
            Ok(n) => {
                let end = section_end + n;
                return Err(vec![Diagnostic::new(
                    &codes::TRUNCATED_C3D,
                    format!("the C3D file `{file_name}` ends at byte {end}, before its data section at byte {data_offset}"),
                )
                .with_primary(span(frames_range), "the data section should start here")
                .with_help(TRUNCATED_HELP)]);
            }
            Err(e) => {
                return Err(vec![Diagnostic::new(
                    &codes::TRUNCATED_C3D,
                    format!("`{file_name}` could not be read to the end: {e}"),
                )
                .with_primary(span(frames_range), "reading stopped before the data")
                .with_help("check that the file is readable and not being written to")]);
            }
        }

        let info = C3dInfo {
            processor: p.processor,
            storage,
            scale,
            first_frame,
            frames,
            points,
            labels_in_file,
            analog_words,
            data_offset,
            frame_bytes,
            units_assumed,
        };
        let header = TrcHeader {
            file_name: file_name.to_string(),
            data_rate: rate,
            units,
            declared_frames: Some(frames),
            markers: markers
                .into_iter()
                .map(|(name, range)| MarkerColumn {
                    name,
                    span: span(range),
                })
                .collect(),
            marker_row_span,
            units_span: span(units_range),
            path_type: None,
            camera_rate: Some(rate),
            data_rate_span: span(ranges[2].clone()),
            declared_markers: points as u64,
            declared_markers_span: marker_row_span,
            declared_frames_span: Some(span(frames_range.clone())),
            orig_data_start_frame: Some(first_frame),
            header_file: file,
            c3d: Some(info.clone()),
            subjects: Vec::new(),
            subject: None,
            dropped: Vec::new(),
        }
        .with_subjects();
        let reader = C3dReader {
            header,
            info,
            input,
            buffer: vec![0; frame_bytes],
            frames_read: 0,
            at_end: false,
            keep_zeros: false,
            frames_span: span(frames_range),
            cut: None,
        };
        Ok((reader, warnings))
    }

    pub fn header(&self) -> &TrcHeader {
        &self.header
    }

    /// For the choices made on the labels after opening (the subject, the
    /// copies dropped): `capture::CaptureReader` makes them.
    pub(in crate::capture) fn header_mut(&mut self) -> &mut TrcHeader {
        &mut self.header
    }

    pub fn info(&self) -> &C3dInfo {
        &self.info
    }

    /// Whether an exact (0, 0, 0) point is read as a position (`true`) or
    /// as a gap written as zeros (`false`, the default).
    pub fn keep_zeros(mut self, keep: bool) -> C3dReader<R> {
        self.keep_zeros = keep;
        self
    }

    pub fn keeps_zeros(&self) -> bool {
        self.keep_zeros
    }

    pub fn rows_read(&self) -> u64 {
        self.frames_read
    }

    pub fn at_end(&self) -> bool {
        self.at_end
    }

    /// Reads the next frame into `frame`. `Ok(false)` after the last
    /// declared frame, or at a frame the file does not hold whole (it was
    /// cut: a warning from [`C3dReader::finish`]). A file that ends before
    /// its first whole frame is an error with the byte offset.
    pub fn next_frame(
        &mut self,
        frame: &mut Frame,
        sources: &mut SourceMap,
    ) -> Result<bool, Diagnostic> {
        let _ = sources;
        if self.at_end || self.frames_read >= self.info.frames {
            self.at_end = true;
            return Ok(false);
        }
        let number = self.info.first_frame + self.frames_read as i64;
        let offset = self.info.data_offset + self.frames_read * self.info.frame_bytes as u64;
        let got = match read_full(&mut self.input, &mut self.buffer) {
            Ok(n) => n,
            Err(e) => {
                self.at_end = true;
                return Err(Diagnostic::new(
                    &codes::TRUNCATED_C3D,
                    format!(
                        "`{}` could not be read to the end: {e}",
                        self.header.file_name
                    ),
                )
                .with_primary(
                    self.frames_span,
                    format!("reading stopped at frame {number}, byte {offset}"),
                )
                .with_help("check that the file is readable and not being written to"));
            }
        };
        if got < self.buffer.len() {
            self.at_end = true;
            let end = offset + got as u64;
            if self.frames_read > 0 {
                // A cut file holds whole frames: they are read, and the cut
                // is one warning at the end.
                let last = number - 1;
                let inside = if got == 0 { "before" } else { "inside" };
                self.cut = Some(
                    Diagnostic::new(
                        &codes::CAPTURE_CUT_SHORT,
                        format!(
                            "the C3D file `{}` ends at byte {end}, {inside} frame {number}: frame {last} is the last whole frame",
                            self.header.file_name
                        ),
                    )
                    .with_primary(
                        self.frames_span,
                        format!(
                            "frame {number} should be at bytes {offset} to {}",
                            offset + self.info.frame_bytes as u64 - 1
                        ),
                    )
                    .with_note(format!(
                        "the file declares {} and holds {}; skelc reads those",
                        words::count(self.info.frames, "frame"),
                        words::count(self.frames_read, "whole frame")
                    ))
                    .with_help(TRUNCATED_HELP),
                );
                return Ok(false);
            }
            return Err(Diagnostic::new(
                &codes::TRUNCATED_C3D,
                format!(
                    "the C3D file `{}` ends at byte {end}, inside frame {number}; it declares {} but holds {}",
                    self.header.file_name,
                    words::count(self.info.frames, "frame"),
                    words::count(self.frames_read, "whole frame")
                ),
            )
            .with_primary(self.frames_span, format!("frame {number} should be at bytes {offset} to {}", offset + self.info.frame_bytes as u64 - 1))
            .with_note(format!("the {} before it are read", words::count(self.frames_read, "frame")))
            .with_help(TRUNCATED_HELP));
        }
        self.frames_read += 1;
        frame.number = number;
        frame.time = (number - self.info.first_frame) as f64 / self.header.data_rate;
        frame.line = 0;
        let points = self.info.points;
        frame.positions.resize(points, None);
        frame.gaps.resize(points, None);
        let data = &self.buffer[..points * 4 * self.info.storage.word_size()];
        let out = (&mut frame.positions[..], &mut frame.gaps[..]);
        let keep = self.keep_zeros;
        // One loop per number format, so that the hot loop does not
        // branch on the processor for every value.
        match (self.info.storage, self.info.processor) {
            (Storage::Float, Processor::Intel) => decode(data, f32_le, 1.0, keep, out),
            (Storage::Float, Processor::Mips) => decode(data, f32_be, 1.0, keep, out),
            (Storage::Float, Processor::Dec) => decode(data, params::dec_float, 1.0, keep, out),
            (Storage::Integer, Processor::Mips) => {
                decode(data, i16_be, self.info.scale.abs(), keep, out)
            }
            (Storage::Integer, _) => decode(data, i16_le, self.info.scale.abs(), keep, out),
        }
        Ok(true)
    }

    /// Warnings that need the whole file (a file cut inside its data); a
    /// capture without frames is an error here.
    pub fn finish(self, sources: &mut SourceMap) -> Vec<Diagnostic> {
        let _ = sources;
        if let Some(cut) = self.cut {
            return vec![cut];
        }
        if self.at_end && self.info.frames == 0 {
            let (message, label) = if self.info.points == 0 {
                (
                    format!("the C3D capture `{}` has no points", self.header.file_name),
                    "POINT:USED (or the header) says 0 points",
                )
            } else {
                (
                    format!("the capture `{}` has no frames", self.header.file_name),
                    "the file declares no frames",
                )
            };
            return vec![Diagnostic::new(&codes::EMPTY_CAPTURE, message)
                .with_primary(self.frames_span, label)
                .with_help("pass a capture that holds frames")];
        }
        Vec::new()
    }
}

fn f32_le(b: [u8; 4]) -> f64 {
    f64::from(f32::from_le_bytes(b))
}

fn f32_be(b: [u8; 4]) -> f64 {
    f64::from(f32::from_be_bytes(b))
}

fn i16_le(b: [u8; 2]) -> f64 {
    f64::from(i16::from_le_bytes(b))
}

fn i16_be(b: [u8; 2]) -> f64 {
    f64::from(i16::from_be_bytes(b))
}

/// Decodes the points of one frame: four words per point (x, y, z and the
/// residual word), each `W` bytes read by `read`; x, y, z times `scale`.
/// A negative residual is a gap, then a value that is not finite, then an
/// exact (0, 0, 0) unless zeros are kept.
#[inline(always)]
fn decode<const W: usize>(
    data: &[u8],
    read: fn([u8; W]) -> f64,
    scale: f64,
    keep_zeros: bool,
    (positions, gaps): (&mut [Option<DVec3>], &mut [Option<GapKind>]),
) {
    let word = |chunk: &[u8], i: usize| {
        let mut bytes = [0u8; W];
        bytes.copy_from_slice(&chunk[i * W..(i + 1) * W]);
        read(bytes)
    };
    for ((chunk, position), gap) in data.chunks_exact(4 * W).zip(positions).zip(gaps) {
        let xyz = DVec3::new(word(chunk, 0), word(chunk, 1), word(chunk, 2)) * scale;
        let residual = word(chunk, 3);
        let kind = if residual < 0.0 {
            Some(GapKind::Residual)
        } else if !xyz.is_finite() {
            Some(GapKind::NaN)
        } else if xyz == DVec3::ZERO && !keep_zeros {
            Some(GapKind::Zeros)
        } else {
            None
        };
        *position = if kind.is_some() { None } else { Some(xyz) };
        *gap = kind;
    }
}

enum Pending {
    NoUnits,
    UnknownUnits(String, bool),
}

/// A POINT:UNITS value: `mm`, `cm`, `m` and their long spellings, without
/// case.
fn unit_named(raw: &str) -> Option<Unit> {
    match raw.trim().to_ascii_lowercase().as_str() {
        "mm" | "millimeter" | "millimeters" | "millimetre" | "millimetres" => Some(Unit::Mm),
        "cm" | "centimeter" | "centimeters" | "centimetre" | "centimetres" => Some(Unit::Cm),
        "m" | "meter" | "meters" | "metre" | "metres" => Some(Unit::M),
        _ => None,
    }
}
