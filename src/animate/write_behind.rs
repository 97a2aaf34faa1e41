//! Posing and writing the motion on a thread of its own, behind the
//! solver: `build --animate` parses the capture on one thread
//! (`capture::read_ahead`), solves the frames on a second, and turns them
//! into Euler angles and the output's digits (a third of the work) on a
//! third, so that two cores share the whole of it.
//!
//! Finished frames travel in batches that come back to be filled again:
//! at most [`IN_FLIGHT`] batches of [`BATCH`] frames exist, however long
//! the take. The sink sees the frames in order, exactly as if the solver
//! had called it itself.

use std::sync::mpsc;

use glam::{DMat3, DQuat, DVec3};

use super::motion::{Consumer, Poser, Solved};
use super::rest::Rest;
use super::Rig;
use crate::emit::animation::MotionSink;

/// Frames per batch: enough that the channel costs nothing beside a
/// frame's angles and digits.
const BATCH: usize = 256;
/// Batches in existence: one being filled, one being written, and enough
/// waiting to ride out the scheduler (see `capture::read_ahead`; about
/// 600 KB each for 20 joints).
const IN_FLIGHT: usize = 16;

/// Why the consumer refuses a frame once the writing thread has stopped
/// (its own error is the one reported).
const STOPPED: &str = "the output stopped taking frames";

/// Finished frames, frame-major.
#[derive(Debug, Default)]
struct Batch {
    numbers: Vec<i64>,
    times: Vec<f64>,
    world: Vec<DQuat>,
    matrices: Vec<DMat3>,
    positions: Vec<DVec3>,
}

impl Batch {
    fn len(&self) -> usize {
        self.numbers.len()
    }

    fn push(&mut self, frame: &Solved<'_>) {
        self.numbers.push(frame.number);
        self.times.push(frame.time);
        self.world.extend_from_slice(frame.world);
        self.matrices.extend_from_slice(frame.matrices);
        self.positions.extend_from_slice(frame.positions);
    }

    fn frame(&self, index: usize, joints: usize) -> Solved<'_> {
        let of = index * joints..(index + 1) * joints;
        Solved {
            number: self.numbers[index],
            time: self.times[index],
            world: &self.world[of.clone()],
            matrices: &self.matrices[of.clone()],
            positions: &self.positions[of],
        }
    }

    fn clear(&mut self) {
        self.numbers.clear();
        self.times.clear();
        self.world.clear();
        self.matrices.clear();
        self.positions.clear();
    }
}

/// Runs `solve` with a consumer whose frames are posed (a [`Poser`] of
/// `rig` and `rest`) and handed to `sink`, in order, on another thread (on
/// this one when not `behind`: a batch of captures already keeps every
/// core busy). Returns what `solve` returned and the sink's first error,
/// after which the consumer refuses every frame. The sink is not finished
/// here.
pub fn write_behind<T>(
    rig: &Rig,
    rest: &Rest,
    sink: &mut (dyn MotionSink + Send),
    behind: bool,
    solve: impl FnOnce(&mut Consumer<'_>) -> T,
) -> (T, Result<(), String>) {
    let joints = rig.len();
    let angles = sink.angles();
    if !behind {
        let mut poser = Poser::new(rig, rest, angles);
        let mut failed = None;
        let solved = solve(&mut |frame: &Solved<'_>| {
            let written = sink.frame(poser.pose(frame));
            if let Err(reason) = &written {
                failed.get_or_insert_with(|| reason.clone());
            }
            written
        });
        return (solved, failed.map_or(Ok(()), Err));
    }
    let (full_tx, full_rx) = mpsc::sync_channel::<Batch>(IN_FLIGHT);
    let (empty_tx, empty_rx) = mpsc::channel::<Batch>();
    std::thread::scope(|scope| {
        let writing = scope.spawn(move || -> Result<(), String> {
            let mut poser = Poser::new(rig, rest, angles);
            for mut batch in full_rx.iter() {
                for index in 0..batch.len() {
                    sink.frame(poser.pose(&batch.frame(index, joints)))?;
                }
                batch.clear();
                // The solver may have finished: then the batch is dropped.
                let _ = empty_tx.send(batch);
            }
            Ok(())
        });
        let mut current = Batch::default();
        let mut made = 1;
        let solved = {
            let mut consume = |frame: &Solved<'_>| -> Result<(), String> {
                current.push(frame);
                if current.len() < BATCH {
                    return Ok(());
                }
                let next = match empty_rx.try_recv() {
                    Ok(batch) => batch,
                    Err(_) if made < IN_FLIGHT => {
                        made += 1;
                        Batch::default()
                    }
                    // Blocks until the writer hands one back, or stops.
                    Err(_) => empty_rx.recv().map_err(|_| STOPPED.to_string())?,
                };
                let full = std::mem::replace(&mut current, next);
                full_tx.send(full).map_err(|_| STOPPED.to_string())
            };
            solve(&mut consume)
        };
        if current.len() > 0 {
            // A refusal here is the writer's error, which join gives.
            let _ = full_tx.send(current);
        }
        drop(full_tx);
        let written = match writing.join() {
            Ok(written) => written,
            // A panic of the writer is a bug of skelc's: it goes on to the
            // caller's panic handling as it would have without the thread.
            Err(panic) => std::panic::resume_unwind(panic),
        };
        (solved, written)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::animate::motion::{Angles, FrameOut};
    use crate::animate::Up;

    /// One joint at rest along X.
    fn rig_and_rest() -> (Rig, Rest) {
        let rig = Rig {
            parents: vec![None],
            aims: vec![None],
            ups: vec![Up::None],
            points: Vec::new(),
        };
        let rest = Rest {
            positions: vec![DVec3::ZERO],
            frames: vec![DMat3::IDENTITY],
            offsets: vec![DVec3::ZERO],
            ups: vec![None],
            demoted: Vec::new(),
        };
        (rig, rest)
    }

    /// Keeps each frame's number and root position; refuses `refuse`.
    struct Recorder {
        seen: Vec<(i64, f64)>,
        refuse: Option<i64>,
    }

    impl MotionSink for Recorder {
        fn angles(&self) -> Angles {
            Angles {
                maya: true,
                bvh: true,
            }
        }

        fn frame(&mut self, frame: &FrameOut) -> Result<(), String> {
            if Some(frame.number) == self.refuse {
                return Err(format!("frame {} refused", frame.number));
            }
            assert_eq!(frame.maya.len(), 1);
            self.seen.push((frame.number, frame.positions[0].x));
            Ok(())
        }

        fn finish(&mut self) -> Result<(), String> {
            Ok(())
        }
    }

    /// Hands `frames` frames to the consumer until it refuses one;
    /// returns how many it took.
    fn solve(frames: i64) -> impl FnOnce(&mut Consumer<'_>) -> i64 {
        move |consume| {
            for number in 1..=frames {
                let position = [DVec3::new(number as f64, 0.0, 0.0)];
                let frame = Solved {
                    number,
                    time: number as f64 / 100.0,
                    world: &[DQuat::IDENTITY],
                    matrices: &[DMat3::IDENTITY],
                    positions: &position,
                };
                if consume(&frame).is_err() {
                    return number;
                }
            }
            frames
        }
    }

    #[test]
    fn the_sink_sees_every_frame_in_order() {
        let (rig, rest) = rig_and_rest();
        let lengths = [0, 1, BATCH as i64, 5 * BATCH as i64 * IN_FLIGHT as i64 + 7];
        for (frames, behind) in lengths.into_iter().flat_map(|n| [(n, true), (n, false)]) {
            let mut sink = Recorder {
                seen: Vec::new(),
                refuse: None,
            };
            let (taken, written) = write_behind(&rig, &rest, &mut sink, behind, solve(frames));
            assert_eq!((taken, written), (frames, Ok(())));
            let expected: Vec<(i64, f64)> = (1..=frames).map(|n| (n, n as f64)).collect();
            assert_eq!(sink.seen, expected);
        }
    }

    #[test]
    fn the_sinks_refusal_stops_the_solver_with_its_reason() {
        let (rig, rest) = rig_and_rest();
        let frames = 3 * BATCH as i64 * IN_FLIGHT as i64;
        for behind in [true, false] {
            let mut sink = Recorder {
                seen: Vec::new(),
                refuse: Some(1000),
            };
            let (taken, written) = write_behind(&rig, &rest, &mut sink, behind, solve(frames));
            assert_eq!(written, Err("frame 1000 refused".to_string()));
            assert!(taken < frames, "the solver was stopped ({taken})");
            assert_eq!(sink.seen.len(), 999);
        }
    }
}
