//! C3D reading throughput against a minimal read loop of the same file.
//!
//! Generates (once, deterministically, in the target directory) a float
//! Intel C3D of 100,000 frames x 60 markers (about 96 MB; the last frame
//! is in TRIAL:ACTUAL_END_FIELD, as the header cannot hold it), then, in the
//! same run and best of 3 each:
//! - `skelc markers FILE --format json` as a process (the goal: at least
//!   0.75x the minimal loop's throughput), and its peak RSS, also on a file
//!   ten times shorter, to show memory does not grow with the frames;
//! - the library reader end to end (`capture::open`, `next_frame`);
//! - the minimal loop: read each frame's bytes and decode every float,
//!   nothing else.
//!
//! Run: `cargo bench --bench c3d_read`.

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

#[path = "../tests/c3d_support/mod.rs"]
mod c3d_support;

use c3d_support::C3d;
use skelc::capture::{self, Frame, OpenOptions};
use skelc::source::SourceMap;

const MARKERS: usize = 60;
const FRAMES: u32 = 100_000;
const BUFFER: usize = 256 * 1024;

fn template() -> C3d {
    let labels: Vec<String> = (0..MARKERS).map(|m| format!("M{m:02}")).collect();
    let refs: Vec<&str> = labels.iter().map(|s| s.as_str()).collect();
    let mut c3d = C3d::new(&refs, Vec::new());
    c3d.rate = 120.0;
    c3d.scale = -0.01;
    c3d.label_width = 4;
    c3d
}

/// Writes the file once; returns its path and the data section's offset.
fn generate(frames: u32) -> (PathBuf, usize) {
    let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("bench_{frames}.c3d"));
    let c3d = template();
    let head = c3d.head(frames);
    if !path.exists() {
        let partial = path.with_extension("partial");
        let mut out = BufWriter::with_capacity(1 << 20, File::create(&partial).expect("create"));
        out.write_all(&head).expect("write");
        let mut state = 0x5EEDu64;
        let mut frame = vec![None; MARKERS];
        let mut bytes = Vec::with_capacity(MARKERS * 16);
        for _ in 0..frames {
            for point in frame.iter_mut() {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let v = ((state >> 40) as f32 / (1u32 << 24) as f32 - 0.5) * 3000.0;
                *point = if state % 97 == 0 {
                    None
                } else {
                    Some([v, v * 0.5, 900.0 - v])
                };
            }
            bytes.clear();
            c3d.write_frame(&frame, &mut bytes);
            out.write_all(&bytes).expect("write");
        }
        out.flush().expect("flush");
        drop(out);
        std::fs::rename(&partial, &path).expect("rename");
    }
    (path, head.len())
}

/// The limit: read every frame's bytes and decode its floats.
fn read_minimal(path: &Path, data: usize) -> f64 {
    let mut input = BufReader::with_capacity(BUFFER, File::open(path).expect("open"));
    let mut skip = vec![0u8; data];
    input.read_exact(&mut skip).expect("head");
    let mut frame = vec![0u8; MARKERS * 16];
    let mut sum = 0.0f64;
    while input.read_exact(&mut frame).is_ok() {
        for point in frame.chunks_exact(16) {
            for v in point.chunks_exact(4) {
                sum += f64::from(f32::from_le_bytes([v[0], v[1], v[2], v[3]]));
            }
        }
    }
    sum
}

/// The library reader end to end.
fn read_with_reader(path: &Path) -> f64 {
    let input = BufReader::with_capacity(BUFFER, File::open(path).expect("open"));
    let mut sources = SourceMap::new();
    let (mut reader, _) =
        capture::open("bench.c3d", input, &mut sources, OpenOptions::default()).expect("opens");
    let mut frame = Frame::default();
    let mut sum = 0.0;
    while reader.next_frame(&mut frame, &mut sources).expect("frame") {
        if let Some(Some(p)) = frame.positions.first() {
            sum += p.x;
        }
    }
    assert!(reader.finish(&mut sources).is_empty());
    sum
}

fn best_of_3(mut f: impl FnMut() -> f64) -> f64 {
    (0..3)
        .map(|_| {
            let start = Instant::now();
            std::hint::black_box(f());
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// `skelc markers FILE --format json`: (seconds, peak RSS of the children
/// so far in MB).
fn skelc_markers(path: &Path) -> (f64, f64) {
    let start = Instant::now();
    let status = Command::new(env!("CARGO_BIN_EXE_skelc"))
        .arg("markers")
        .arg(path)
        .args(["--format", "json"])
        .stdout(Stdio::null())
        .status()
        .expect("run skelc");
    let seconds = start.elapsed().as_secs_f64();
    assert!(
        status.success(),
        "skelc markers failed on the bench capture"
    );
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: getrusage only writes into the struct we pass.
    unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage) };
    (seconds, usage.ru_maxrss as f64 / 1024.0)
}

fn main() {
    let (small, _) = generate(FRAMES / 10);
    let (big, data) = generate(FRAMES);
    let megabytes = std::fs::metadata(&big).expect("size").len() as f64 / 1e6;
    read_minimal(&big, data);

    let (_, peak_small) = skelc_markers(&small);
    let mut cli = f64::INFINITY;
    let mut peak_big = 0.0;
    for _ in 0..3 {
        let (seconds, peak) = skelc_markers(&big);
        cli = cli.min(seconds);
        peak_big = peak;
    }
    let reader = best_of_3(|| read_with_reader(&big));
    let limit = best_of_3(|| read_minimal(&big, data));
    let rate = |seconds: f64| megabytes / seconds;
    println!("file: {megabytes:.1} MB, {FRAMES} frames x {MARKERS} markers, float");
    println!(
        "minimal read loop:            {:>7.1} MB/s  ({limit:.3} s)",
        rate(limit)
    );
    println!(
        "reader (capture::open, end to end): {:>7.1} MB/s  ({reader:.3} s)",
        rate(reader)
    );
    println!(
        "skelc markers (process):      {:>7.1} MB/s  ({cli:.3} s)",
        rate(cli)
    );
    println!(
        "skelc markers / minimal loop: {:>7.2}x (goal: at least 0.75x)",
        limit / cli
    );
    println!("reader / minimal loop:        {:>7.2}x", limit / reader);
    println!(
        "peak RSS of skelc markers:    {peak_big:>7.1} MB on {FRAMES} frames, {peak_small:.1} MB on {} frames",
        FRAMES / 10
    );
}
