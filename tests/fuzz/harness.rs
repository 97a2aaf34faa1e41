//! The in-tree fuzzing harness: a deterministic PRNG, byte-level mutators
//! and structure-aware generators seeded from real files, a delta-debugging
//! minimizer, a watchdog for hangs and runaway memory, and the replay of
//! minimized findings kept under `tests/fuzz/regressions/<target>/`.
//!
//! It needs no nightly toolchain: `cargo test --test fuzz` runs every target
//! for about two seconds with a fixed seed, and
//! `SKELC_FUZZ_SECONDS=600 cargo test --release --test fuzz -- trc` runs one
//! for ten minutes (`SKELC_FUZZ_SEED` picks another sequence).

use std::cell::RefCell;
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, Once};
use std::time::{Duration, Instant};

/// A finding: why one input broke a property.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Finding {
    /// A short stable kind, compared while minimizing (`panic`, `label`, ...).
    pub kind: String,
    pub detail: String,
}

impl Finding {
    pub fn new(kind: &str, detail: impl Into<String>) -> Finding {
        Finding {
            kind: kind.to_string(),
            detail: detail.into(),
        }
    }
}

/// A property check over one input: `Err` is a finding.
pub type Check = fn(&[u8]) -> Result<(), Finding>;

/// A case slower than this (in a release build) is a finding.
pub const SLOW_CASE: Duration = Duration::from_secs(2);
/// A case running longer than this is a hang: the watchdog stops the run.
const HANG: Duration = Duration::from_secs(20);
/// Resident memory above this stops the run as a finding.
const MEMORY_LIMIT_BYTES: u64 = 4 << 30;

// ---- PRNG ------------------------------------------------------------------

/// SplitMix64: small, fast, and the same sequence on every machine.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A number in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    pub fn chance(&mut self, one_in: usize) -> bool {
        self.below(one_in) == 0
    }

    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

// ---- mutators --------------------------------------------------------------

/// Numbers that stress parsers and arithmetic.
pub const HOSTILE_NUMBERS: &[&str] = &[
    "NaN",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "Infinity",
    "1e308",
    "-1e308",
    "1e309",
    "1.8e308",
    "4.9e-324",
    "2.2250738585072014e-308",
    "-0",
    "-0.0",
    "0",
    "0.0",
    "1e-400",
    "",
    " ",
    "1,5",
    "0x10",
    "+",
    "-",
    ".",
    "1e",
    "e5",
    "9223372036854775808",
    "-9223372036854775809",
    "123456789012345678901234567890",
    "1_000",
    "١",
];

/// Text that tries to break out of a MEL string or comment.
pub const MEL_BREAKERS: &[&str] = &[
    "\"",
    "\\",
    "\";system(\"touch /tmp/skelc-pwned\");//",
    "*/",
    "/*",
    "`",
    "$(id)",
    "\n",
    "\r",
    "\r\n",
    "\u{2028}",
    "\u{85}",
    ";",
    "{",
    "}",
    "'",
    "%s",
    "\u{feff}",
];

/// Line ends of every kind.
pub const LINE_ENDS: &[&str] = &["\n", "\r\n", "\r", "\n\r", "\r\r\n"];

/// Applies one to four random byte-level mutations to `input`.
/// `tokens` are target-specific words worth inserting.
pub fn mutate(rng: &mut Rng, input: &mut Vec<u8>, tokens: &[&str], other: &[u8]) {
    for _ in 0..1 + rng.below(4) {
        let len = input.len();
        let at = rng.below(len + 1);
        match rng.below(13) {
            0 if len > 0 => {
                let i = rng.below(len);
                input[i] ^= 1 << rng.below(8);
            }
            1 => input.insert(at, rng.next() as u8),
            2 if len > 0 => {
                let end = (at + 1 + rng.below(16)).min(len);
                input.drain(at.min(end)..end);
            }
            3 if len > 0 => {
                let start = rng.below(len);
                let end = (start + 1 + rng.below(64)).min(len);
                let piece = input[start..end].to_vec();
                let at = rng.below(input.len() + 1);
                input.splice(at..at, piece);
            }
            4 => {
                let word = rng.pick(tokens).as_bytes().to_vec();
                input.splice(at..at, word);
            }
            5 => {
                let word = rng.pick(HOSTILE_NUMBERS).as_bytes().to_vec();
                replace_number(rng, input, &word);
            }
            6 => {
                let word = rng.pick(MEL_BREAKERS).as_bytes().to_vec();
                input.splice(at..at, word);
            }
            7 => {
                // Swap every line end for another kind, or one of them.
                let end = rng.pick(LINE_ENDS).as_bytes().to_vec();
                if rng.chance(2) {
                    let mut out = Vec::with_capacity(input.len());
                    for &b in input.iter() {
                        if b == b'\n' {
                            out.extend_from_slice(&end);
                        } else if b != b'\r' {
                            out.push(b);
                        }
                    }
                    *input = out;
                } else {
                    input.splice(at..at, end);
                }
            }
            8 => {
                let special: &[&[u8]] = &[
                    b"\xEF\xBB\xBF",
                    b"\0",
                    b"\xFF",
                    b"\xC3",
                    b"\xED\xA0\x80",
                    b"\xF4\x90\x80\x80",
                ];
                input.splice(at..at, rng.pick(special).to_vec());
            }
            9 if !other.is_empty() => {
                let start = rng.below(other.len());
                let end = (start + 1 + rng.below(256)).min(other.len());
                input.splice(at..at, other[start..end].to_vec());
            }
            10 if len > 0 => input.truncate(at),
            11 if len > 0 => {
                // Repeat a piece many times: long lines, deep nesting.
                let start = rng.below(len);
                let end = (start + 1 + rng.below(8)).min(len);
                let piece = input[start..end].to_vec();
                let times = 1 + rng.below(2000);
                let repeated: Vec<u8> = piece
                    .iter()
                    .copied()
                    .cycle()
                    .take(piece.len() * times)
                    .collect();
                input.splice(start..start, repeated);
            }
            _ => {
                let word = rng.pick(tokens).as_bytes().to_vec();
                let at = rng.below(input.len() + 1);
                input.splice(at..at, word);
            }
        }
    }
}

/// Replaces a random number in `input` (a run of digits, dots, signs and
/// `e`) with `word`, or inserts `word` when there is none near.
fn replace_number(rng: &mut Rng, input: &mut Vec<u8>, word: &[u8]) {
    let start = rng.below(input.len() + 1);
    let is_num = |b: u8| b.is_ascii_digit() || b == b'.' || b == b'-' || b == b'e' || b == b'+';
    let Some(offset) = input[start..].iter().position(|&b| b.is_ascii_digit()) else {
        input.splice(start..start, word.iter().copied());
        return;
    };
    let mut s = start + offset;
    while s > 0 && is_num(input[s - 1]) {
        s -= 1;
    }
    let mut e = start + offset;
    while e < input.len() && is_num(input[e]) {
        e += 1;
    }
    input.splice(s..e, word.iter().copied());
}

// ---- minimizer ---------------------------------------------------------------

/// Delta debugging: removes ever smaller chunks of `input` while the same
/// kind of finding still occurs, then tries simplifying single bytes.
pub fn minimize(input: &[u8], check: Check, kind: &str) -> Vec<u8> {
    let still_fails =
        |candidate: &[u8]| matches!(run_case(check, candidate), Err(f) if f.kind == kind);
    let mut best = input.to_vec();
    let deadline = Instant::now() + Duration::from_secs(60);
    let mut chunk = best.len().div_ceil(2).max(1);
    while chunk >= 1 && Instant::now() < deadline {
        let mut start = 0;
        let mut removed_any = false;
        while start < best.len() && Instant::now() < deadline {
            let end = (start + chunk).min(best.len());
            let mut candidate = best[..start].to_vec();
            candidate.extend_from_slice(&best[end..]);
            if still_fails(&candidate) {
                best = candidate;
                removed_any = true;
            } else {
                start += chunk;
            }
        }
        if !removed_any {
            if chunk == 1 {
                break;
            }
            chunk /= 2;
        }
    }
    best
}

// ---- running a case ------------------------------------------------------------

thread_local! {
    /// The message and place of the last panic caught in a case.
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
    static IN_CASE: RefCell<bool> = const { RefCell::new(false) };
}

/// Panics inside a case are findings, reported once minimized, so the
/// default hook (which prints every one of them) is silenced for them.
fn install_quiet_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let default = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if IN_CASE.with(|c| *c.borrow()) {
                let place = info
                    .location()
                    .map(|l| format!(" at {}:{}", l.file(), l.line()))
                    .unwrap_or_default();
                let message = info
                    .payload()
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| info.payload().downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                LAST_PANIC.with(|p| *p.borrow_mut() = Some(format!("{message}{place}")));
            } else {
                default(info);
            }
        }));
    });
}

/// Runs one case: a panic is a finding like any broken property.
pub fn run_case(check: Check, input: &[u8]) -> Result<(), Finding> {
    install_quiet_hook();
    IN_CASE.with(|c| *c.borrow_mut() = true);
    let result = panic::catch_unwind(AssertUnwindSafe(|| check(input)));
    IN_CASE.with(|c| *c.borrow_mut() = false);
    match result {
        Ok(outcome) => outcome,
        Err(_) => {
            let message = LAST_PANIC
                .with(|p| p.borrow_mut().take())
                .unwrap_or_default();
            Err(Finding::new("panic", message))
        }
    }
}

// ---- watchdog ------------------------------------------------------------------

/// Watches the running case from another thread: a case running past
/// [`HANG`] or memory above [`MEMORY_LIMIT_BYTES`] cannot be caught in the
/// case itself, so the watchdog saves the input and ends the process.
struct Watchdog {
    started_ms: Arc<AtomicU64>,
    input: Arc<Mutex<Vec<u8>>>,
    stop: Arc<AtomicBool>,
    epoch: Instant,
}

impl Watchdog {
    fn start(target: &'static str) -> Watchdog {
        let started_ms = Arc::new(AtomicU64::new(u64::MAX));
        let input = Arc::new(Mutex::new(Vec::new()));
        let stop = Arc::new(AtomicBool::new(false));
        let epoch = Instant::now();
        let (s, i, st) = (started_ms.clone(), input.clone(), stop.clone());
        std::thread::spawn(move || {
            while !st.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(100));
                let started = s.load(Ordering::Relaxed);
                let now = epoch.elapsed().as_millis() as u64;
                let hung =
                    started != u64::MAX && now.saturating_sub(started) > HANG.as_millis() as u64;
                let rss = resident_bytes();
                if hung || rss > MEMORY_LIMIT_BYTES {
                    let bytes = i.lock().map(|b| b.clone()).unwrap_or_default();
                    let kind = if hung { "hang" } else { "memory" };
                    let path = save_finding(target, kind, &bytes);
                    eprintln!(
                        "fuzz {target}: {kind} finding ({} bytes resident); input saved to {}",
                        rss,
                        path.display()
                    );
                    std::process::exit(3);
                }
            }
        });
        Watchdog {
            started_ms,
            input,
            stop,
            epoch,
        }
    }

    fn begin(&self, input: &[u8]) {
        if let Ok(mut held) = self.input.lock() {
            held.clear();
            held.extend_from_slice(input);
        }
        self.started_ms
            .store(self.epoch.elapsed().as_millis() as u64, Ordering::Relaxed);
    }

    fn end(&self) {
        self.started_ms.store(u64::MAX, Ordering::Relaxed);
    }
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

fn resident_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| {
            s.split_whitespace()
                .nth(1)
                .and_then(|p| p.parse::<u64>().ok())
        })
        .map_or(0, |pages| pages * 4096)
}

// ---- files -----------------------------------------------------------------------

pub fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Where an unminimized finding of a long run is saved (not committed):
/// the target directory of the build.
fn save_finding(target: &str, kind: &str, input: &[u8]) -> PathBuf {
    let dir = manifest_dir().join("target/fuzz-findings").join(target);
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join(format!("{kind}-{:016x}", fnv(input)));
    let _ = std::fs::write(&path, input);
    path
}

pub fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The files of a folder (sorted), or none when it does not exist.
pub fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file())
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}

/// The first `lines` lines of a file: real captures are big, and their
/// first rows hold all their variety.
pub fn head(path: &Path, lines: usize) -> Vec<u8> {
    let bytes = std::fs::read(path).unwrap_or_default();
    let mut end = bytes.len();
    let mut seen = 0;
    for (i, &b) in bytes.iter().enumerate() {
        if b == b'\n' {
            seen += 1;
            if seen == lines {
                end = i + 1;
                break;
            }
        }
    }
    bytes[..end].to_vec()
}

// ---- the loop --------------------------------------------------------------------

/// One fuzz target: its seeds, its generator, its words and its check.
pub struct Target {
    pub name: &'static str,
    pub seeds: Vec<Vec<u8>>,
    pub generate: fn(&mut Rng) -> Vec<u8>,
    pub tokens: &'static [&'static str],
    pub check: Check,
}

/// What a run did.
#[derive(Debug, Default)]
pub struct Stats {
    pub cases: u64,
    pub slowest: Duration,
}

/// How long each target runs: `SKELC_FUZZ_SECONDS`, else two seconds.
pub fn budget() -> Duration {
    let seconds = std::env::var("SKELC_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .unwrap_or(2.0);
    Duration::from_secs_f64(seconds)
}

pub fn seed() -> u64 {
    std::env::var("SKELC_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5EED_5CE1C)
}

/// Runs `target` for [`budget`]: each case is a seed, a mutated seed or a
/// generated input. The first finding is minimized and the test fails with
/// the minimized input and where to keep it as a regression.
pub fn run(target: &Target) -> Stats {
    let budget = budget();
    let mut rng = Rng::new(seed() ^ fnv(target.name.as_bytes()));
    let watchdog = Watchdog::start(target.name);
    let started = Instant::now();
    let mut stats = Stats::default();
    let mut pool: Vec<Vec<u8>> = target.seeds.clone();
    if pool.is_empty() {
        pool.push(Vec::new());
    }
    let mut index = 0usize;
    loop {
        // Every seed once as it is, then mutations and generations.
        let input = if index < target.seeds.len() {
            target.seeds[index].clone()
        } else if rng.chance(4) {
            let mut generated = (target.generate)(&mut rng);
            if rng.chance(2) {
                mutate(&mut rng, &mut generated, target.tokens, &[]);
            }
            generated
        } else {
            let mut input = rng.pick(&pool).clone();
            let other = rng.pick(&pool).clone();
            mutate(&mut rng, &mut input, target.tokens, &other);
            input
        };
        index += 1;
        watchdog.begin(&input);
        let case_started = Instant::now();
        let mut outcome = run_case(target.check, &input);
        let took = case_started.elapsed();
        watchdog.end();
        stats.cases += 1;
        stats.slowest = stats.slowest.max(took);
        if outcome.is_ok() && took > SLOW_CASE && !cfg!(debug_assertions) {
            outcome = Err(Finding::new("slow", format!("took {took:?}")));
        }
        if let Err(finding) = outcome {
            let minimized = minimize(&input, target.check, &finding.kind);
            let again = run_case(target.check, &minimized)
                .err()
                .unwrap_or(finding.clone());
            let path = save_finding(target.name, &finding.kind, &minimized);
            panic!(
                "fuzz {}: {} finding after {} cases: {}\nminimized input ({} bytes, saved to {}): {:?}\n\
                 keep it as tests/fuzz/regressions/{}/NAME once fixed",
                target.name,
                again.kind,
                stats.cases,
                again.detail,
                minimized.len(),
                path.display(),
                String::from_utf8_lossy(&minimized),
                target.name
            );
        }
        // Keep a few interesting inputs (small, distinct) to mutate further.
        if pool.len() < 256 && input.len() < 64 * 1024 && rng.chance(16) {
            pool.push(input);
        }
        if started.elapsed() >= budget {
            break;
        }
    }
    eprintln!(
        "fuzz {}: {} cases in {:.1?}, slowest {:.1?}, no finding",
        target.name,
        stats.cases,
        started.elapsed(),
        stats.slowest
    );
    stats
}

/// Replays every kept regression input of `target`; each must pass.
pub fn replay(target: &str, check: Check) -> usize {
    let dir = manifest_dir().join("tests/fuzz/regressions").join(target);
    let files = files_in(&dir);
    for file in &files {
        let input = std::fs::read(file).unwrap_or_default();
        let started = Instant::now();
        let mut outcome = run_case(check, &input);
        let took = started.elapsed();
        // The same time property as [`run`]: several regressions are slow
        // cases, and only a timed replay keeps them fixed.
        if outcome.is_ok() && took > SLOW_CASE && !cfg!(debug_assertions) {
            outcome = Err(Finding::new("slow", format!("took {took:?}")));
        }
        if let Err(finding) = outcome {
            panic!(
                "regression {} fails again: {}: {}",
                file.display(),
                finding.kind,
                finding.detail
            );
        }
    }
    files.len()
}
