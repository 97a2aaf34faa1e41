//! TRC reading throughput against the limit of the machine.
//!
//! Generates a capture of 100,000 frames x 60 markers (about 190 MB) in
//! the target directory (deterministically, once), then, in the same run
//! and best of 3 each:
//! - the reader end to end (`TrcReader::open`, `next_frame` over every
//!   row, `finish`);
//! - the limit: a minimal loop that only splits lines and cells and parses
//!   every float with `fast-float2` (and the same loop with `str::parse`,
//!   to show which parser is faster);
//! - the peak memory of `skelc markers` on the file (a child process, its
//!   max RSS from `getrusage(RUSAGE_CHILDREN)`), and on a capture ten times
//!   shorter, to show it does not grow with the number of frames;
//! - pandas' `read_csv` on the same file, when `python3 -c 'import pandas'`
//!   works.
//!
//! Run: `cargo bench --bench trc_read`.

use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

mod common;

use common::{best_of_3, FRAMES};
use skelc::capture::{Frame, TrcReader};
use skelc::source::SourceMap;

const READ_BUFFER_BYTES: usize = 256 * 1024;

/// The reader end to end; returns a checksum so nothing is optimised away.
fn read_with_reader(path: &Path) -> f64 {
    let input = BufReader::with_capacity(READ_BUFFER_BYTES, File::open(path).expect("bench file"));
    let mut sources = SourceMap::new();
    let (mut reader, _) = TrcReader::open("bench.trc", input, &mut sources).expect("bench header");
    let mut frame = Frame::default();
    let mut sum = 0.0;
    while reader
        .next_frame(&mut frame, &mut sources)
        .expect("bench row")
    {
        if let Some(Some(p)) = frame.positions.first() {
            sum += p.x;
        }
        sum += frame.time;
    }
    let diagnostics = reader.finish(&mut sources);
    assert!(
        diagnostics.is_empty(),
        "the bench capture must read cleanly"
    );
    sum
}

/// The limit: split lines and cells, parse every float, nothing else.
fn read_minimal(path: &Path, parse: fn(&[u8]) -> f64) -> f64 {
    let mut input =
        BufReader::with_capacity(READ_BUFFER_BYTES, File::open(path).expect("bench file"));
    let mut line = Vec::new();
    let mut sum = 0.0;
    let mut index = 0;
    loop {
        line.clear();
        if input.read_until(b'\n', &mut line).expect("read") == 0 {
            break;
        }
        index += 1;
        if index <= 6 {
            continue;
        }
        if line.last() == Some(&b'\n') {
            line.pop();
        }
        for cell in line.split(|&b| b == b'\t') {
            sum += parse(cell);
        }
    }
    sum
}

fn parse_fast(cell: &[u8]) -> f64 {
    fast_float2::parse(cell).unwrap_or(0.0)
}

fn parse_std(cell: &[u8]) -> f64 {
    std::str::from_utf8(cell)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.0)
}

/// Runs `skelc markers FILE --format json` and returns (seconds, peak RSS
/// in MB): RUSAGE_CHILDREN is the maximum over the children waited for so
/// far, so this is called before any other kind of child (pandas).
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

fn pandas_seconds(path: &Path) -> Option<f64> {
    let has_pandas = Command::new("python3")
        .args(["-c", "import pandas"])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !has_pandas {
        return None;
    }
    let script = "import sys, time, pandas as pd\n\
        best = float('inf')\n\
        for _ in range(3):\n\
        \x20   t = time.perf_counter()\n\
        \x20   pd.read_csv(sys.argv[1], sep='\\t', skiprows=6, header=None, engine='c')\n\
        \x20   best = min(best, time.perf_counter() - t)\n\
        print(best)\n";
    let output = Command::new("python3")
        .args(["-c", script])
        .arg(path)
        .output()
        .ok()?;
    String::from_utf8_lossy(&output.stdout).trim().parse().ok()
}

fn main() {
    let (big, small, megabytes) = common::prepare_captures();

    // Warm the page cache so every contender reads from memory.
    read_minimal(&big, parse_fast);

    let (_, peak_small) = skelc_markers(&small);
    let mut cli_seconds = f64::INFINITY;
    let mut peak_big = 0.0;
    for _ in 0..3 {
        let (seconds, peak) = skelc_markers(&big);
        cli_seconds = cli_seconds.min(seconds);
        peak_big = peak;
    }
    let reader = best_of_3(|| read_with_reader(&big));
    let limit = best_of_3(|| read_minimal(&big, parse_fast));
    let limit_std = best_of_3(|| read_minimal(&big, parse_std));

    let rate = |seconds: f64| megabytes / seconds;
    println!(
        "reader (TrcReader, end to end): {:>7.1} MB/s  ({reader:.3} s)",
        rate(reader)
    );
    println!(
        "limit (split + fast-float2):    {:>7.1} MB/s  ({limit:.3} s)",
        rate(limit)
    );
    println!(
        "limit with str::parse:          {:>7.1} MB/s  ({limit_std:.3} s)",
        rate(limit_std)
    );
    println!("ratio reader / limit:           {:>7.2}", limit / reader);
    println!(
        "skelc markers (process):        {:>7.1} MB/s  ({cli_seconds:.3} s)",
        rate(cli_seconds)
    );
    println!("peak RSS of skelc markers:      {peak_big:>7.1} MB on {FRAMES} frames, {peak_small:.1} MB on {} frames", FRAMES / 10);
    match pandas_seconds(&big) {
        Some(seconds) => println!(
            "pandas read_csv (C engine):     {:>7.1} MB/s  ({seconds:.3} s)",
            rate(seconds)
        ),
        None => println!("pandas read_csv: unavailable (python3 -c 'import pandas' failed)"),
    }
}
