//! Reading a capture on a thread of its own, ahead of whoever consumes its
//! frames: `build --animate` parses rows on one core while it solves and
//! writes the frames before them on another, so that a long take costs
//! about the longer of the two instead of their sum.
//!
//! The reader's thread can also do what each frame needs before its
//! consumer sees it (`prepare`: evaluating the skeleton's rules on it),
//! which moves that work to the second core as well.
//!
//! Frames travel in batches that come back to the reader to be filled
//! again, so memory stays flat: at most [`IN_FLIGHT`] batches of [`BATCH`]
//! frames exist, however long the capture. The consumer sees the frames and
//! the rows' errors in the order the reader met them, exactly as if it had
//! called `next_frame` itself.

use std::sync::mpsc;

use super::{Frame, FrameSource};
use crate::diagnostics::Diagnostic;
use crate::source::SourceMap;

/// Frames per batch: enough that the channel costs nothing beside a row's
/// parsing, few enough that the first frames arrive at once.
const BATCH: usize = 256;
/// Batches in existence: one being read, one being consumed, and enough
/// waiting that neither thread stalls when the other is briefly slower (with
/// three threads on two cores, 3 in flight cost 15 % of the wall time of
/// `build --animate`; about 600 KB each for 60 markers).
const IN_FLIGHT: usize = 16;

#[derive(Default)]
struct Batch<P> {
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

/// Reads every frame of `reader` on another thread (on this one when not
/// `ahead`: a batch of captures already keeps every core busy), where
/// `prepare` fills a `P` from each, and hands each frame with its `P`, in
/// order, to `each` (`Err` for a row the reader refused; reading goes on
/// after it). Returns the reader's `finish` warnings. The reader borrows
/// `sources` for the whole read, as `next_frame` would.
pub fn read_ahead<R, P, Prepare, F>(
    reader: R,
    sources: &mut SourceMap,
    ahead: bool,
    mut prepare: Prepare,
    mut each: F,
) -> Vec<Diagnostic>
where
    R: FrameSource + Send,
    P: Default + Send,
    Prepare: FnMut(&Frame, &mut P) + Send,
    F: FnMut(Result<(&Frame, &P), Diagnostic>),
{
    if !ahead {
        let mut reader = reader;
        let (mut frame, mut prepared) = (Frame::default(), P::default());
        loop {
            match reader.next_frame(&mut frame, sources) {
                Ok(true) => {
                    prepare(&frame, &mut prepared);
                    each(Ok((&frame, &prepared)));
                }
                Ok(false) => break,
                Err(problem) => each(Err(problem)),
            }
        }
        return reader.finish(sources);
    }
    let (full_tx, full_rx) = mpsc::sync_channel::<Batch<P>>(IN_FLIGHT);
    let (empty_tx, empty_rx) = mpsc::channel::<Batch<P>>();
    for _ in 0..IN_FLIGHT {
        // Cannot fail: the receiver is alive until the reader ends.
        let _ = empty_tx.send(Batch::default());
    }
    std::thread::scope(|scope| {
        let reading = scope.spawn(move || {
            let mut reader = reader;
            // The consumer stops sending batches back only when it is gone.
            while let Ok(mut batch) = empty_rx.recv() {
                batch.len = 0;
                batch.problems.clear();
                while batch.len < BATCH && !batch.last {
                    if batch.frames.len() == batch.len {
                        batch.frames.push(Frame::default());
                        batch.prepared.push(P::default());
                    }
                    let frame = &mut batch.frames[batch.len];
                    match reader.next_frame(frame, sources) {
                        Ok(true) => {
                            prepare(frame, &mut batch.prepared[batch.len]);
                            batch.len += 1;
                        }
                        Ok(false) => batch.last = true,
                        Err(problem) => batch.problems.push((batch.len, problem)),
                    }
                }
                let last = batch.last;
                if full_tx.send(batch).is_err() || last {
                    break;
                }
            }
            drop(full_tx);
            reader.finish(sources)
        });
        for mut batch in full_rx.iter() {
            let mut problems = std::mem::take(&mut batch.problems).into_iter().peekable();
            let frames = batch.frames[..batch.len].iter().zip(&batch.prepared);
            for (index, (frame, prepared)) in frames.enumerate() {
                while let Some((_, problem)) = problems.next_if(|(at, _)| *at == index) {
                    each(Err(problem));
                }
                each(Ok((frame, prepared)));
            }
            for (_, problem) in problems {
                each(Err(problem));
            }
            if batch.last {
                break;
            }
            // The reader may have stopped; then the batch is dropped.
            let _ = empty_tx.send(batch);
        }
        drop(empty_tx);
        match reading.join() {
            Ok(warnings) => warnings,
            // A panic of the reader is a bug of skelc's, not of the input:
            // it goes on to the caller's panic handling as it would have
            // without the thread.
            Err(panic) => std::panic::resume_unwind(panic),
        }
    })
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

    fn through(text: &str, ahead: bool) -> Vec<String> {
        let mut sources = SourceMap::new();
        let (reader, _) =
            TrcReader::open("t.trc", text.as_bytes(), &mut sources).expect("a header");
        let mut seen = Vec::new();
        // The prepared value travels with its own frame.
        let prepare = |frame: &Frame, doubled: &mut i64| *doubled = 2 * frame.number;
        let warnings = read_ahead(reader, &mut sources, ahead, prepare, |item| {
            seen.push(match item {
                Ok((frame, doubled)) => {
                    assert_eq!(*doubled, 2 * frame.number);
                    format!("{} {:?}", frame.number, frame.positions)
                }
                Err(problem) => problem.message,
            })
        });
        seen.extend(warnings.into_iter().map(|d| d.message));
        seen
    }

    #[test]
    fn the_consumer_sees_what_reading_in_place_gives() {
        for rows in [0, 1, BATCH - 1, BATCH, BATCH + 1, 3 * BATCH * IN_FLIGHT + 5] {
            for bad in [7, BATCH, usize::MAX] {
                let text = trc(rows, bad);
                let expected = direct(&text);
                assert!(expected.len() >= rows);
                if rows >= bad {
                    let refused = expected.iter().filter(|s| s.contains("not a number"));
                    assert!(refused.count() >= rows / bad, "{expected:?}");
                }
                for ahead in [true, false] {
                    let seen = through(&text, ahead);
                    assert_eq!(seen, expected, "{rows} rows, every {bad}th bad, {ahead}");
                }
            }
        }
    }
}
