//! Reading a capture ahead of whoever consumes its frames, in batches:
//! `build --animate` reads and evaluates a batch of frames while the
//! frames before it are solved and written (`animate::stages` shares the
//! stages between the cores).
//!
//! A batch is filled again and again, so memory stays flat however long
//! the capture. Its consumer sees the frames and the rows' errors in the
//! order the reader met them, exactly as if it had called `next_frame`
//! itself.

use super::{Frame, FrameSource};
use crate::diagnostics::Diagnostic;
use crate::source::SourceMap;

/// Frames per batch: enough that handing a batch on costs nothing beside
/// a row's parsing, few enough that the first frames arrive at once.
pub const BATCH: usize = 256;

/// Frames read from a capture, each with what `prepare` made of it (see
/// [`FrameBatch::fill`]), and the rows' errors among them.
#[derive(Default)]
pub struct FrameBatch<P> {
    frames: Vec<Frame>,
    /// What `prepare` made of each frame, beside it.
    prepared: Vec<P>,
    /// How many of `frames` hold this batch's rows (the rest are buffers
    /// kept for the next fill).
    len: usize,
    /// A row's error and how many frames of the batch came before it.
    problems: Vec<(usize, Diagnostic)>,
    /// The capture ended in this batch.
    last: bool,
}

impl<P: Default> FrameBatch<P> {
    /// Reads the next `BATCH` (256) frames of `reader` into the batch (or the
    /// rest of them), then has `prepare` fill the `P` of each frame from
    /// the frames read (what each needs before its consumer sees it:
    /// the skeleton's rules evaluated on it, say), all at once so that it
    /// may work on many frames together. Returns whether the capture ended.
    pub fn fill<R: FrameSource>(
        &mut self,
        reader: &mut R,
        sources: &mut SourceMap,
        prepare: impl FnOnce(&[Frame], &mut [P]),
    ) -> bool {
        self.len = 0;
        self.problems.clear();
        self.last = false;
        while self.len < BATCH && !self.last {
            if self.frames.len() == self.len {
                self.frames.push(Frame::default());
                self.prepared.push(P::default());
            }
            let frame = &mut self.frames[self.len];
            match reader.next_frame(frame, sources) {
                Ok(true) => self.len += 1,
                Ok(false) => self.last = true,
                Err(problem) => self.problems.push((self.len, problem)),
            }
        }
        let len = self.len;
        prepare(&self.frames[..len], &mut self.prepared[..len]);
        self.last
    }

    /// Hands each frame with its `P`, in order, to `each` (`Err` for a row
    /// the reader refused, where it met it).
    pub fn for_each(&mut self, mut each: impl FnMut(Result<(&Frame, &P), Diagnostic>)) {
        let mut problems = std::mem::take(&mut self.problems).into_iter().peekable();
        let frames = self.frames[..self.len].iter().zip(&self.prepared);
        for (index, (frame, prepared)) in frames.enumerate() {
            while let Some((_, problem)) = problems.next_if(|(at, _)| *at == index) {
                each(Err(problem));
            }
            each(Ok((frame, prepared)));
        }
        for (_, problem) in problems {
            each(Err(problem));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::capture::TrcReader;

    /// A TRC of `rows` frames of two markers, where every row whose number
    /// is a multiple of `bad` holds a cell that is not a number.
    fn trc(rows: usize, bad: usize) -> String {
        let mut text = String::from(
            "PathFileType\t4\t(X/Y/Z)\tt.trc\n\
             DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n",
        );
        text.push_str(&format!("100\t100\t{rows}\t2\tmm\t100\t1\t{rows}\n"));
        text.push_str("Frame#\tTime\tA\t\t\tB\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n");
        for i in 1..=rows {
            let cell = if i % bad == 0 {
                "x".to_string()
            } else {
                format!("{i}.5")
            };
            text.push_str(&format!("{i}\t{}\t{cell}\t2\t3\t\t\t\n", i as f64 / 100.0));
        }
        text
    }

    /// What a consumer sees: each frame's number and positions, each
    /// problem's message, then the finish warnings' messages.
    fn direct(text: &str) -> Vec<String> {
        let mut sources = SourceMap::new();
        let (mut reader, _) =
            TrcReader::open("t.trc", text.as_bytes(), &mut sources).expect("a header");
        let mut seen = Vec::new();
        let mut frame = Frame::default();
        loop {
            match reader.next_frame(&mut frame, &mut sources) {
                Ok(true) => seen.push(format!("{} {:?}", frame.number, frame.positions)),
                Ok(false) => break,
                Err(problem) => seen.push(problem.message),
            }
        }
        seen.extend(reader.finish(&mut sources).into_iter().map(|d| d.message));
        seen
    }

    fn through(text: &str) -> Vec<String> {
        let mut sources = SourceMap::new();
        let (mut reader, _) =
            TrcReader::open("t.trc", text.as_bytes(), &mut sources).expect("a header");
        let mut seen = Vec::new();
        // The prepared value travels with its own frame.
        let prepare = |frames: &[Frame], doubled: &mut [i64]| {
            assert_eq!(frames.len(), doubled.len());
            for (frame, doubled) in frames.iter().zip(doubled) {
                *doubled = 2 * frame.number;
            }
        };
        let mut batch = FrameBatch::default();
        loop {
            let last = batch.fill(&mut reader, &mut sources, prepare);
            batch.for_each(|item| {
                seen.push(match item {
                    Ok((frame, doubled)) => {
                        assert_eq!(*doubled, 2 * frame.number);
                        format!("{} {:?}", frame.number, frame.positions)
                    }
                    Err(problem) => problem.message,
                })
            });
            if last {
                break;
            }
        }
        seen.extend(reader.finish(&mut sources).into_iter().map(|d| d.message));
        seen
    }

    #[test]
    fn the_consumer_sees_what_reading_in_place_gives() {
        for rows in [0, 1, BATCH - 1, BATCH, BATCH + 1, 3 * BATCH + 5] {
            for bad in [7, BATCH, usize::MAX] {
                let text = trc(rows, bad);
                let expected = direct(&text);
                assert!(expected.len() >= rows);
                if rows >= bad {
                    let refused = expected.iter().filter(|s| s.contains("not a number"));
                    assert!(refused.count() >= rows / bad, "{expected:?}");
                }
                assert_eq!(through(&text), expected, "{rows} rows, every {bad}th bad");
            }
        }
    }
}
