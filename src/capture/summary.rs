//! Per-marker counts over a whole capture, for `skelc markers`, for
//! `skelc check --trc` and for the evaluation's gap lints: one pass, memory
//! independent of the number of frames (a marker's gap runs are kept up to
//! [`MAX_RUNS`]).

use glam::DVec3;

use super::{Frame, GapKind};

/// How many row errors a scan reports before it only counts them.
pub(crate) const MAX_ROW_ERRORS: usize = 10;

/// The most gap runs kept per marker; the rest are only counted. A marker
/// that flickers every other frame of a long capture would otherwise keep
/// memory in proportion to the file.
pub const MAX_RUNS: usize = 64;

/// The gaps of one marker: how many frames, in which encoding, and where
/// (runs of consecutive rows).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct MarkerGaps {
    /// Gap frames written as empty cells (or rows cut short).
    pub empty: u64,
    /// Gap frames written as NaN.
    pub nan: u64,
    /// Gap frames written as exactly (0, 0, 0).
    pub zeros: u64,
    /// Gap frames marked by a negative residual (C3D).
    pub residual: u64,
    /// The first [`MAX_RUNS`] runs of consecutive gap rows, as the first
    /// and last Frame# of each run.
    pub runs: Vec<(i64, i64)>,
    /// How many runs there are in all.
    pub run_count: u64,
    /// The Frame# of the last gap row (the runs kept may stop earlier).
    pub last_gap: Option<i64>,
    /// The previous row was a gap.
    open: bool,
}

impl MarkerGaps {
    /// Counts one row: `gap` is how the marker is written there when it
    /// is missing.
    pub fn add(&mut self, number: i64, gap: Option<GapKind>) {
        let Some(kind) = gap else {
            self.open = false;
            return;
        };
        self.last_gap = Some(number);
        match kind {
            GapKind::Empty => self.empty += 1,
            GapKind::NaN => self.nan += 1,
            GapKind::Zeros => self.zeros += 1,
            GapKind::Residual => self.residual += 1,
        }
        if self.open {
            if let (Some(last), true) = (self.runs.last_mut(), self.run_count <= MAX_RUNS as u64) {
                last.1 = number;
            }
        } else {
            self.run_count += 1;
            if self.runs.len() < MAX_RUNS {
                self.runs.push((number, number));
            }
        }
        self.open = true;
    }

    /// Frames in which the marker is missing, whatever the encoding.
    pub fn frames(&self) -> u64 {
        self.empty + self.nan + self.zeros + self.residual
    }

    /// The first and last Frame# with a gap.
    pub fn span(&self) -> Option<(i64, i64)> {
        Some((self.runs.first()?.0, self.last_gap?))
    }

    /// Where the gaps lie, in words: `frame 7`, `frames 1 to 29`, `frames
    /// 1-29, 40 and 268-281`, `frames 1-2, 4-5, 7, 9-12, 15 and 11 more runs`.
    pub fn describe_runs(&self) -> String {
        const SHOWN: usize = 5;
        let run = |&(a, b): &(i64, i64)| {
            if a == b {
                a.to_string()
            } else {
                format!("{a}-{b}")
            }
        };
        match self.runs.as_slice() {
            [] => "no frame".to_string(),
            [(a, b)] if self.run_count == 1 && a == b => format!("frame {a}"),
            [(a, b)] if self.run_count == 1 => format!("frames {a} to {b}"),
            runs => {
                let shown: Vec<String> = runs.iter().take(SHOWN).map(run).collect();
                let more = self.run_count.saturating_sub(shown.len() as u64);
                if more > 0 {
                    let word = if more == 1 { "run" } else { "runs" };
                    format!("frames {} and {more} more {word}", shown.join(", "))
                } else {
                    let (last, rest) = shown
                        .split_last()
                        .map_or(("", &[][..]), |(l, r)| (l.as_str(), r));
                    format!("frames {} and {last}", rest.join(", "))
                }
            }
        }
    }

    /// How the gaps are written, in words: `empty cells`, `NaN`, `0, 0, 0`,
    /// or a breakdown `empty cells (3 frames) and 0, 0, 0 (40 frames)`.
    pub fn describe_encodings(&self) -> String {
        let kinds = [
            (self.empty, GapKind::Empty),
            (self.nan, GapKind::NaN),
            (self.zeros, GapKind::Zeros),
            (self.residual, GapKind::Residual),
        ];
        let used: Vec<&(u64, GapKind)> = kinds.iter().filter(|(n, _)| *n > 0).collect();
        match used.as_slice() {
            [(_, kind)] => kind.describe().to_string(),
            many => {
                let parts: Vec<String> = many
                    .iter()
                    .map(|(n, kind)| {
                        let frames = if *n == 1 { "frame" } else { "frames" };
                        format!("{} ({n} {frames})", kind.describe())
                    })
                    .collect();
                match parts.split_last() {
                    Some((last, rest)) if !rest.is_empty() => {
                        format!("{} and {last}", rest.join(", "))
                    }
                    _ => parts.join(""),
                }
            }
        }
    }
}

/// What a pass over every frame found.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CaptureSummary {
    /// Rows read (frames).
    pub frames: u64,
    /// The Frame# of the first and last row, as written.
    pub first_frame: Option<i64>,
    pub last_frame: Option<i64>,
    /// The Time of the first and last row.
    pub first_time: Option<f64>,
    pub last_time: Option<f64>,
    /// Per marker, in header order: frames where it is missing, whatever
    /// the encoding (an empty or NaN cell, a row cut short, or exactly
    /// (0, 0, 0) unless the reader keeps zeros).
    pub missing: Vec<u64>,
    /// Per marker: frames where it is exactly at (0, 0, 0), a gap written
    /// as zeros (or, when the reader keeps zeros, data at the origin).
    pub zeros: Vec<u64>,
    /// Per marker: its gaps by encoding, and where they lie.
    pub gaps: Vec<MarkerGaps>,
}

impl CaptureSummary {
    /// An empty summary for a capture of `markers` markers.
    pub fn new(markers: usize) -> CaptureSummary {
        CaptureSummary {
            missing: vec![0; markers],
            zeros: vec![0; markers],
            gaps: vec![MarkerGaps::default(); markers],
            ..CaptureSummary::default()
        }
    }

    /// Counts one frame.
    pub fn add(&mut self, frame: &Frame) {
        self.frames += 1;
        self.first_frame.get_or_insert(frame.number);
        self.last_frame = Some(frame.number);
        self.first_time.get_or_insert(frame.time);
        self.last_time = Some(frame.time);
        let cells = frame.positions.iter().zip(&frame.gaps);
        let counts = self.missing.iter_mut().zip(self.zeros.iter_mut());
        for (((position, gap), (missing, zeros)), gaps) in
            cells.zip(counts).zip(self.gaps.iter_mut())
        {
            gaps.add(frame.number, *gap);
            match (position, gap) {
                (None, Some(GapKind::Zeros)) => {
                    *missing += 1;
                    *zeros += 1;
                }
                (None, _) => *missing += 1,
                (Some(p), _) if *p == DVec3::ZERO => *zeros += 1,
                (Some(_), _) => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gaps(rows: &[(i64, Option<GapKind>)]) -> MarkerGaps {
        let mut g = MarkerGaps::default();
        for &(n, k) in rows {
            g.add(n, k);
        }
        g
    }

    #[test]
    fn runs_follow_consecutive_rows_and_are_described() {
        use GapKind::*;
        let g = gaps(&[
            (1, Some(Zeros)),
            (2, Some(Zeros)),
            (3, None),
            (5, Some(NaN)),
        ]);
        assert_eq!(g.runs, vec![(1, 2), (5, 5)]);
        assert_eq!(g.frames(), 3);
        assert_eq!(g.describe_runs(), "frames 1-2 and 5");
        assert_eq!(
            g.describe_encodings(),
            "NaN (1 frame) and 0, 0, 0 (2 frames)"
        );
        assert_eq!(gaps(&[(7, Some(Empty))]).describe_runs(), "frame 7");
        let one = gaps(&[(4, Some(Empty)), (9, Some(Empty))]);
        assert_eq!(one.describe_runs(), "frames 4 to 9");
        assert_eq!(one.describe_encodings(), "empty cells");
    }

    #[test]
    fn runs_beyond_the_limit_are_counted_not_kept() {
        let rows: Vec<(i64, Option<GapKind>)> = (0..1000)
            .map(|n| (n, (n % 2 == 0).then_some(GapKind::Empty)))
            .collect();
        let g = gaps(&rows);
        assert_eq!(g.runs.len(), MAX_RUNS);
        assert_eq!(g.run_count, 500);
        assert_eq!(g.runs.last(), Some(&(126, 126)));
        assert!(g.describe_runs().ends_with("and 495 more runs"));
    }
}
