//! Choosing the pose: one streaming pass over the capture that keeps only
//! what the choice needs (one frame's cells, or running sums for
//! `--mean`), whatever the number of frames.

use crate::capture::FrameSource;

use glam::DVec3;

use super::rules::{usable, Rule, Usable};
use super::{Chosen, Pose, PoseChoice};
use crate::capture::{Frame, GapKind, MarkerGaps, TrcHeader};
use crate::diagnostics::{codes, words, Diagnostic};
use crate::source::{SourceMap, Span};

/// Present for "the nearest frames where it is present": not a gap (a gap
/// written as zeros is already `None`, unless zeros are kept as data).
fn is_present(cell: &Option<DVec3>) -> bool {
    cell.is_some()
}

/// The streaming pass and what it learned about the frames read.
pub struct Scan<R: FrameSource> {
    reader: Option<R>,
    frame: Frame,
    /// The capture column of each needed marker (by slot).
    columns: Vec<usize>,
    /// The current row's cells, by slot.
    pub cells: Vec<Option<DVec3>>,
    /// How the current row's missing cells are written, by slot.
    pub cell_gaps: Vec<Option<GapKind>>,
    pub frames_read: u64,
    pub first: Option<(i64, f64)>,
    pub last: Option<(i64, f64)>,
    /// Per slot: the gaps in the frames read, by encoding and run.
    pub gaps: Vec<MarkerGaps>,
    /// Per slot, the last frame before the current row where the marker
    /// is present.
    last_present: Vec<Option<i64>>,
    /// The diagnostics of [`TrcReader::finish`] once the end is reached.
    pub finish: Option<Vec<Diagnostic>>,
}

/// The chosen pose: cells by slot, and where the missing ones are present.
pub struct Picked {
    pub pose: Pose,
    pub cells: Vec<Option<DVec3>>,
    /// Per slot: how a missing cell is written in the chosen frame (all
    /// `None` for a mean).
    pub gaps: Vec<Option<GapKind>>,
    /// Per slot: the nearest frames before and after where the marker is
    /// present (for `--frame`, `--time` and the default).
    pub before: Vec<Option<i64>>,
    pub after: Vec<Option<i64>>,
}

impl<R: FrameSource> Scan<R> {
    pub fn new(mut reader: R, columns: Vec<usize>) -> Scan<R> {
        let n = columns.len();
        reader.read_only(&columns);
        Scan {
            reader: Some(reader),
            frame: Frame::default(),
            columns,
            cells: vec![None; n],
            cell_gaps: vec![None; n],
            frames_read: 0,
            first: None,
            last: None,
            gaps: vec![MarkerGaps::default(); n],
            last_present: vec![None; n],
            finish: None,
        }
    }

    /// Reads the next row. `Ok(false)` at the end of the data.
    pub fn next(&mut self, sources: &mut SourceMap) -> Result<bool, Diagnostic> {
        if self.frames_read > 0 {
            for (slot, cell) in self.cells.iter().enumerate() {
                if is_present(cell) {
                    if let Some(p) = self.last_present.get_mut(slot) {
                        *p = Some(self.frame.number);
                    }
                }
            }
        }
        let Some(reader) = self.reader.as_mut() else {
            return Ok(false);
        };
        if !reader.next_frame(&mut self.frame, sources)? {
            if let Some(reader) = self.reader.take() {
                self.finish = Some(reader.finish(sources));
            }
            return Ok(false);
        }
        self.frames_read += 1;
        let here = (self.frame.number, self.frame.time);
        self.first.get_or_insert(here);
        self.last = Some(here);
        for (slot, &column) in self.columns.iter().enumerate() {
            let cell = self.frame.positions.get(column).copied().flatten();
            let mut gap = self.frame.gaps.get(column).copied().flatten();
            // The reader never yields a non-finite position; should one
            // appear, it is a gap, not data.
            let cell = cell.filter(|p| p.is_finite());
            if cell.is_none() {
                gap.get_or_insert(GapKind::Empty);
            }
            if let Some(c) = self.cells.get_mut(slot) {
                *c = cell;
            }
            if let Some(g) = self.cell_gaps.get_mut(slot) {
                *g = gap;
            }
            if let Some(g) = self.gaps.get_mut(slot) {
                g.add(here.0, gap);
            }
        }
        Ok(true)
    }

    pub fn number(&self) -> i64 {
        self.frame.number
    }

    pub fn time(&self) -> f64 {
        self.frame.time
    }

    fn pick(&self, chosen: Chosen) -> Picked {
        Picked {
            pose: Pose::Frame {
                number: self.frame.number,
                time: self.frame.time,
                chosen,
            },
            cells: self.cells.clone(),
            gaps: self.cell_gaps.clone(),
            before: self.last_present.clone(),
            after: vec![None; self.cells.len()],
        }
    }

    /// Fills in `picked.after` for the current row (read after the pick).
    fn note_after(&self, picked: &mut Picked) {
        for (slot, cell) in self.cells.iter().enumerate() {
            if let (true, Some(a @ None)) = (is_present(cell), picked.after.get_mut(slot)) {
                *a = Some(self.frame.number);
            }
        }
    }

    /// Reads on until every slot of `wanted` has been present after the
    /// pick, or the capture ends: for "the nearest frames where it is
    /// present" in errors only.
    pub fn find_after(
        &mut self,
        picked: &mut Picked,
        wanted: &[usize],
        sources: &mut SourceMap,
    ) -> Result<(), Diagnostic> {
        let pending = |p: &Picked| {
            wanted
                .iter()
                .any(|&s| p.after.get(s).is_some_and(|a| a.is_none()))
        };
        while pending(picked) && self.next(sources)? {
            self.note_after(picked);
        }
        Ok(())
    }

    /// Reads the rest of the capture (for the range named in errors).
    fn drain(&mut self, sources: &mut SourceMap) -> Result<(), Diagnostic> {
        while self.next(sources)? {}
        Ok(())
    }

    /// The frames and times the capture holds, in words, once known.
    pub fn range_note(&self, file: &str) -> String {
        match (self.first, self.last) {
            (Some((f, ft)), Some((l, lt))) => format!(
                "`{file}` holds frames {f} to {l} (times {} s to {} s, {})",
                words::seconds(ft),
                words::seconds(lt),
                words::count(self.frames_read, "row")
            ),
            _ => format!("`{file}` holds no frames"),
        }
    }
}

/// Where the capture's frames are, for the label of an out-of-range
/// `--frame`, `--time` or `--mean`: the header's `NumFrames` value (the
/// rows themselves are not kept once read).
#[derive(Debug, Clone, Copy)]
struct DeclaredFrames {
    count: Option<u64>,
    span: Option<Span>,
}

/// E0403: the requested pose lies outside the capture (read to its end, so
/// that the note names the frames it really holds).
fn out_of_range<R: FrameSource>(
    scan: &Scan<R>,
    declared: DeclaredFrames,
    file: &str,
    message: String,
    help: impl Into<String>,
) -> Diagnostic {
    let mut d = Diagnostic::new(&codes::FRAME_OUT_OF_RANGE, message);
    if let Some(span) = declared.span {
        let label = match declared.count {
            Some(count) if count == scan.frames_read => {
                format!("the capture declares {} here", words::count(count, "frame"))
            }
            Some(count) => format!(
                "the capture declares {} here (it holds {})",
                words::count(count, "frame"),
                words::count(scan.frames_read, "row")
            ),
            None => "the capture's frame count".to_string(),
        };
        d = d.with_primary(span, label);
    }
    d.with_note(scan.range_note(file)).with_help(help)
}

/// Runs the pass for `choice`. `Err` carries the diagnostics that end
/// the evaluation (out of range, no complete frame, unreadable rows).
pub fn choose<R: FrameSource>(
    scan: &mut Scan<R>,
    choice: &PoseChoice,
    rules: &[Rule],
    header: &TrcHeader,
    skeleton_span: Span,
    sources: &mut SourceMap,
) -> Result<Picked, Vec<Diagnostic>> {
    let one = |d: Diagnostic| vec![d];
    let file = header.file_name.as_str();
    let data_rate = header.data_rate;
    let declared = DeclaredFrames {
        count: header.declared_frames,
        span: header.declared_frames_span,
    };
    match *choice {
        PoseChoice::Frame(n) => {
            while scan.next(sources).map_err(one)? {
                if scan.number() == n {
                    return Ok(scan.pick(Chosen::Requested));
                }
            }
            Err(vec![out_of_range(
                scan,
                declared,
                file,
                format!("frame {n} is not in the capture `{file}`"),
                "pass a Frame# as written in the capture's first column to `--frame`",
            )])
        }
        PoseChoice::Time(t) => {
            let mut best: Option<(f64, Picked)> = None;
            let mut stopped_early = false;
            while scan.next(sources).map_err(one)? {
                let distance = (scan.time() - t).abs();
                if best.as_ref().is_none_or(|(d, _)| distance < *d) {
                    best = Some((distance, scan.pick(Chosen::NearestTo(t))));
                } else {
                    if let Some((_, picked)) = best.as_mut() {
                        scan.note_after(picked);
                    }
                    // Times grow down the file, so once past `t` and moving
                    // away, the nearest row is behind us.
                    if scan.time() > t {
                        stopped_early = true;
                        break;
                    }
                }
            }
            let half_period = if data_rate > 0.0 {
                0.5 / data_rate
            } else {
                0.0
            };
            let inside = match (scan.first, scan.last) {
                (Some((_, first)), Some((_, last))) => {
                    t >= first - half_period && (stopped_early || t <= last + half_period)
                }
                _ => false,
            };
            match best {
                Some((_, picked)) if inside => Ok(picked),
                _ => {
                    scan.drain(sources).map_err(one)?;
                    Err(vec![out_of_range(
                        scan,
                        declared,
                        file,
                        format!("time {t} s is outside the capture `{file}`"),
                        "pass a time within that range to `--time`",
                    )])
                }
            }
        }
        PoseChoice::Mean { first, last } => mean(scan, first, last, file, declared, sources),
        PoseChoice::FirstComplete => {
            let mut present_only: Option<Picked> = None;
            while scan.next(sources).map_err(one)? {
                let worst = rules
                    .iter()
                    .map(|r| usable(r, &scan.cells))
                    .min()
                    .unwrap_or(Usable::Clean);
                match worst {
                    Usable::Clean => return Ok(scan.pick(Chosen::FirstComplete)),
                    Usable::AtOrigin if present_only.is_none() => {
                        present_only = Some(scan.pick(Chosen::FirstPresent));
                    }
                    _ => {}
                }
            }
            present_only.ok_or_else(|| vec![no_complete_frame(scan, file, skeleton_span)])
        }
    }
}

fn mean<R: FrameSource>(
    scan: &mut Scan<R>,
    first: i64,
    last: i64,
    file: &str,
    declared: DeclaredFrames,
    sources: &mut SourceMap,
) -> Result<Picked, Vec<Diagnostic>> {
    let one = |d: Diagnostic| vec![d];
    let outside = |scan: &Scan<R>, what: String| {
        vec![out_of_range(
            scan,
            declared,
            file,
            what,
            "pass `--mean A..B` with A and B Frame#s of the capture, A not after B",
        )]
    };
    if first > last {
        // The capture is not at fault, so no label in it; read on anyway,
        // so that the note names the frames to choose from.
        scan.drain(sources).map_err(one)?;
        let no_label = DeclaredFrames {
            count: None,
            span: None,
        };
        return Err(vec![out_of_range(
            scan,
            no_label,
            file,
            format!("the frame range {first}..{last} is empty: it starts after it ends"),
            format!("pass `--mean A..B` with A not after B, e.g. `--mean {last}..{first}`"),
        )]);
    }
    let n = scan.cells.len();
    let mut sums = vec![DVec3::ZERO; n];
    let mut counts = vec![0u64; n];
    let mut frames = 0u64;
    while scan.next(sources).map_err(one)? {
        let number = scan.number();
        if number > last {
            break;
        }
        if number < first {
            continue;
        }
        frames += 1;
        for (slot, cell) in scan.cells.iter().enumerate() {
            // Gaps (zeros included, unless kept as data) are `None`:
            // averaging zeros in would pull the marker towards the origin.
            if let Some(p) = *cell {
                if let (Some(s), Some(c)) = (sums.get_mut(slot), counts.get_mut(slot)) {
                    *s += p;
                    *c += 1;
                }
            }
        }
    }
    let starts_inside = scan.first.is_some_and(|(f, _)| f <= first);
    let ends_inside = scan.finish.is_none() || scan.last.is_some_and(|(l, _)| l >= last);
    if !starts_inside || !ends_inside || frames == 0 {
        if scan.finish.is_none() {
            scan.drain(sources).map_err(one)?;
        }
        return Err(outside(
            scan,
            format!("the frame range {first}..{last} is not within the capture `{file}`"),
        ));
    }
    let cells = sums
        .iter()
        .zip(&counts)
        .map(|(s, &c)| (c > 0).then(|| *s / c as f64))
        .collect();
    Ok(Picked {
        pose: Pose::Mean {
            first,
            last,
            frames,
        },
        cells,
        gaps: vec![None; n],
        before: vec![None; n],
        after: vec![None; n],
    })
}

fn no_complete_frame<R: FrameSource>(
    scan: &Scan<R>,
    file: &str,
    skeleton_span: Span,
) -> Diagnostic {
    Diagnostic::new(
        &codes::NO_COMPLETE_FRAME,
        format!("no frame of `{file}` has every marker the skeleton needs"),
    )
    .with_primary(
        skeleton_span,
        "this skeleton needs markers that no single frame has",
    )
    .with_note(scan.range_note(file))
    .with_help("add `else` fallbacks for the markers with gaps, or pose from `--mean A..B`")
}
