//! The generated capture shared by the benchmarks: 100,000 frames x 60
//! markers (about 190 MB), deterministic, written once into the target
//! directory. Markers are named `M00` to `M59`.
#![allow(dead_code)]

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

pub const MARKERS: usize = 60;
pub const FRAMES: usize = 100_000;

/// A deterministic generator (64-bit LCG): the file is the same on every
/// machine and run.
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

pub fn generate(path: &Path, frames: usize) -> std::io::Result<()> {
    if path.exists() {
        return Ok(());
    }
    let partial = path.with_extension("partial");
    let mut out = BufWriter::with_capacity(1 << 20, File::create(&partial)?);
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("bench.trc");
    writeln!(out, "PathFileType\t4\t(X/Y/Z)\t{name}")?;
    writeln!(out, "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames")?;
    writeln!(
        out,
        "120.00\t120.00\t{frames}\t{MARKERS}\tmm\t120.00\t1\t{frames}"
    )?;
    write!(out, "Frame#\tTime")?;
    for m in 0..MARKERS {
        write!(out, "\tM{m:02}\t\t")?;
    }
    writeln!(out)?;
    write!(out, "\t")?;
    for m in 1..=MARKERS {
        write!(out, "\tX{m}\tY{m}\tZ{m}")?;
    }
    writeln!(out, "\n")?;
    let mut random = Lcg(0x5EED);
    for frame in 0..frames {
        write!(out, "{}\t{:.6}", frame + 1, frame as f64 / 120.0)?;
        for _ in 0..MARKERS * 3 {
            let value = (random.next() - 0.5) * 3000.0;
            write!(out, "\t{value:.5}")?;
        }
        writeln!(out)?;
    }
    out.flush()?;
    drop(out);
    std::fs::rename(partial, path)
}

/// Best of three wall-clock runs of `run`, in seconds. `run` returns a
/// value derived from its work, so that the work cannot be optimised away.
pub fn best_of_3(mut run: impl FnMut() -> f64) -> f64 {
    let mut best = f64::INFINITY;
    let mut check = 0.0;
    for _ in 0..3 {
        let start = std::time::Instant::now();
        check += run();
        best = best.min(start.elapsed().as_secs_f64());
    }
    std::hint::black_box(check);
    best
}

/// Generates (once) the full bench capture and one a tenth as long in the
/// target's temporary folder, prints what the full one is, and returns
/// both paths (full, short) and the full one's size in MB.
pub fn prepare_captures() -> (std::path::PathBuf, std::path::PathBuf, f64) {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let big = dir.join(format!("trc_bench_{FRAMES}x{MARKERS}.trc"));
    let small = dir.join(format!("trc_bench_{}x{MARKERS}.trc", FRAMES / 10));
    generate(&big, FRAMES).expect("generate the bench capture");
    generate(&small, FRAMES / 10).expect("generate the short bench capture");
    let megabytes = std::fs::metadata(&big).expect("bench file").len() as f64 / 1e6;
    println!(
        "capture: {} ({megabytes:.1} MB, {FRAMES} frames x {MARKERS} markers)",
        big.display()
    );
    (big, small, megabytes)
}
