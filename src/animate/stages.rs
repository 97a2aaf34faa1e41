//! The motion pass's three stages, reading (with the rules' evaluation),
//! solving and writing, shared by a number of workers: each worker takes
//! whichever stage has work, so two cores stay busy however the work
//! divides between the stages.
//!
//! A thread per stage left that to the scheduler, which keeps two threads
//! on one core and one on the other: the reader had a core to itself and
//! waited for the solver and the writer, which shared the other, and the
//! pass took about as long as solving and writing alone (0.69 s against
//! 0.72 s with the two on one thread, on the 100,000-frame benchmark).
//!
//! Work travels in batches that come back to be filled again: at most
//! [`IN_FLIGHT`] of each kind exist, however long the take. Each stage
//! runs on one worker at a time and takes its batches in order, so every
//! stage sees exactly what it would see with one worker. With one worker
//! (a batch of captures, which keeps the cores busy itself), the stages
//! simply take turns.

use std::collections::VecDeque;
use std::sync::{Condvar, Mutex, MutexGuard, PoisonError};

/// Batches of each kind in existence: enough that a stage rarely waits for
/// one, few enough that memory stays small (a read batch of 256 frames of
/// 60 markers is about 600 KB, a solved one of 20 joints about as much).
pub const IN_FLIGHT: usize = 16;

/// What the workers share: the batches between the stages and which
/// stage is taken.
struct State<A, B> {
    free_read: Vec<A>,
    read: VecDeque<A>,
    free_solved: Vec<B>,
    solved: VecDeque<B>,
    reading: bool,
    solving: bool,
    writing: bool,
    /// The reader filled its last batch.
    read_all: bool,
    /// The solver's `finish` ran.
    finished: bool,
    /// A stage panicked: the other workers stop.
    broken: bool,
}

/// One step of one stage, with the batches it works on.
enum Task<A, B> {
    Read(A),
    Solve(A, B),
    /// The solver's last step, after every read batch.
    Finish(B),
    Write(B),
}

impl<A, B> State<A, B> {
    /// The next step a worker may take, latest stage first (a batch
    /// written frees memory, one read takes it); `None` when none can
    /// start now.
    fn next_task(&mut self) -> Option<Task<A, B>> {
        if !self.writing {
            if let Some(b) = self.solved.pop_front() {
                self.writing = true;
                return Some(Task::Write(b));
            }
        }
        if !self.solving {
            if let Some(b) = self.free_solved.pop() {
                if let Some(a) = self.read.pop_front() {
                    self.solving = true;
                    return Some(Task::Solve(a, b));
                }
                if self.read_all && !self.reading && !self.finished {
                    self.solving = true;
                    return Some(Task::Finish(b));
                }
                self.free_solved.push(b);
            }
        }
        if !self.reading && !self.read_all {
            if let Some(a) = self.free_read.pop() {
                self.reading = true;
                return Some(Task::Read(a));
            }
        }
        None
    }

    fn done(&self) -> bool {
        self.broken
            || (self.finished
                && self.solved.is_empty()
                && !self.writing
                && !self.solving
                && !self.reading)
    }
}

/// Marks the shared state broken if the worker holding it unwinds, so
/// that the others stop waiting; the panic itself goes on to the caller.
struct BreakOnPanic<'s, A, B> {
    state: &'s Mutex<State<A, B>>,
    wake: &'s Condvar,
}

impl<A, B> Drop for BreakOnPanic<'_, A, B> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            lock(self.state).broken = true;
            self.wake.notify_all();
        }
    }
}

fn lock<T>(mutex: &Mutex<T>) -> MutexGuard<'_, T> {
    // A worker that panicked has set `broken` already; the state is
    // still consistent enough to stop.
    mutex.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Runs the pass on `workers` workers (this thread and `workers - 1`
/// more). `read` fills a batch (which it clears first) and says whether
/// it was the last; `solve` turns a read batch into a solved one (cleared
/// first), and is called once more with `None` after the last read batch,
/// for what it still holds; `write` writes a solved batch. Each stage sees
/// its batches in order. A stage that fails records it itself and lets the rest run
/// out (reading goes on after a bad row, for instance).
pub fn run<A, B>(
    workers: usize,
    read: impl FnMut(&mut A) -> bool + Send,
    solve: impl FnMut(Option<&mut A>, &mut B) + Send,
    write: impl FnMut(&mut B) + Send,
) where
    A: Default + Send,
    B: Default + Send,
{
    let state = Mutex::new(State {
        free_read: (0..IN_FLIGHT).map(|_| A::default()).collect(),
        read: VecDeque::new(),
        free_solved: (0..IN_FLIGHT).map(|_| B::default()).collect(),
        solved: VecDeque::new(),
        reading: false,
        solving: false,
        writing: false,
        read_all: false,
        finished: false,
        broken: false,
    });
    let wake = Condvar::new();
    // Each stage is taken by one worker at a time (the flags above), so
    // these locks are never contended; they make the stages shareable.
    let read = Mutex::new(read);
    let solve = Mutex::new(solve);
    let write = Mutex::new(write);
    let work = || {
        let _guard = BreakOnPanic {
            state: &state,
            wake: &wake,
        };
        loop {
            let task = {
                let mut shared = lock(&state);
                loop {
                    if shared.done() {
                        return;
                    }
                    match shared.next_task() {
                        Some(task) => break task,
                        None => shared = wake.wait(shared).unwrap_or_else(PoisonError::into_inner),
                    }
                }
            };
            match task {
                Task::Read(mut a) => {
                    let last = (lock(&read))(&mut a);
                    let mut shared = lock(&state);
                    shared.read.push_back(a);
                    shared.read_all = last;
                    shared.reading = false;
                }
                Task::Solve(mut a, mut b) => {
                    (lock(&solve))(Some(&mut a), &mut b);
                    let mut shared = lock(&state);
                    shared.free_read.push(a);
                    shared.solved.push_back(b);
                    shared.solving = false;
                }
                Task::Finish(mut b) => {
                    (lock(&solve))(None, &mut b);
                    let mut shared = lock(&state);
                    shared.solved.push_back(b);
                    shared.finished = true;
                    shared.solving = false;
                }
                Task::Write(mut b) => {
                    (lock(&write))(&mut b);
                    let mut shared = lock(&state);
                    shared.free_solved.push(b);
                    shared.writing = false;
                }
            }
            wake.notify_all();
        }
    };
    std::thread::scope(|scope| {
        let helpers: Vec<_> = (1..workers.max(1)).map(|_| scope.spawn(work)).collect();
        work();
        for helper in helpers {
            if let Err(panic) = helper.join() {
                // A panic of a stage is a bug of skelc's: it goes on to the
                // caller's panic handling as it would have on this thread.
                std::panic::resume_unwind(panic);
            }
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reads `batches` batches of numbers, doubles them, writes them down.
    fn pass(workers: usize, batches: u64) -> Vec<u64> {
        let mut next = 0u64;
        let mut solved_batches = 0;
        let mut written = Vec::new();
        run(
            workers,
            |a: &mut Vec<u64>| {
                a.clear();
                a.extend(next * 10..next * 10 + 10);
                next += 1;
                next >= batches
            },
            |a: Option<&mut Vec<u64>>, b: &mut Vec<u64>| {
                b.clear();
                match a {
                    Some(a) => {
                        b.extend(a.iter().map(|n| 2 * n));
                        solved_batches += 1;
                    }
                    None => b.push(u64::MAX),
                }
            },
            |b: &mut Vec<u64>| written.extend_from_slice(b),
        );
        assert_eq!(solved_batches, batches);
        written
    }

    #[test]
    fn every_stage_sees_its_batches_in_order_on_any_number_of_workers() {
        for workers in [1, 2, 3] {
            for batches in [1, 2, IN_FLIGHT as u64, 10 * IN_FLIGHT as u64 + 3] {
                let mut expected: Vec<u64> = (0..batches * 10).map(|n| 2 * n).collect();
                expected.push(u64::MAX);
                assert_eq!(pass(workers, batches), expected, "{workers} workers");
            }
        }
    }

    #[test]
    fn a_stage_that_panics_stops_the_pass_and_the_panic_reaches_the_caller() {
        for workers in [1, 2] {
            let panicked = std::panic::catch_unwind(|| {
                let mut count = 0;
                run(
                    workers,
                    |_: &mut ()| false,
                    |_: Option<&mut ()>, _: &mut ()| {
                        count += 1;
                        assert!(count < 100, "the solver's bug");
                    },
                    |_: &mut ()| {},
                );
            });
            assert!(panicked.is_err(), "{workers} workers");
        }
    }
}
