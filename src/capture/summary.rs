//! Per-marker counts over a whole capture, for `skelc markers` and for
//! the evaluation's gap lints: one pass, memory independent of the number
//! of frames.

use glam::DVec3;

use super::Frame;

/// How many row errors a scan reports before it only counts them.
pub(crate) const MAX_ROW_ERRORS: usize = 10;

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
    /// Per marker, in header order: frames where it is missing (an empty
    /// or NaN cell, or a row cut short).
    pub missing: Vec<u64>,
    /// Per marker: frames where it is exactly at (0, 0, 0), usually a gap
    /// written as zeros.
    pub zeros: Vec<u64>,
}

impl CaptureSummary {
    /// An empty summary for a capture of `markers` markers.
    pub fn new(markers: usize) -> CaptureSummary {
        CaptureSummary {
            missing: vec![0; markers],
            zeros: vec![0; markers],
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
        for ((position, missing), zeros) in frame
            .positions
            .iter()
            .zip(self.missing.iter_mut())
            .zip(self.zeros.iter_mut())
        {
            match position {
                None => *missing += 1,
                Some(p) if *p == DVec3::ZERO => *zeros += 1,
                Some(_) => {}
            }
        }
    }
}
