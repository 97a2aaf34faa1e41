//! The shared diagnostic-case harness.
//!
//! Every directory `tests/diagnostics/<CODE>-<what>/` is one case: input
//! files and a file `cmd` holding one line of skelc arguments (split at
//! spaces; `"..."` keeps spaces in one argument). The real binary runs that
//! command with the case directory as its working directory and `NO_COLOR`
//! set, and one insta snapshot per case (named after the directory) holds
//! the command, every input file, the exit code, stdout and stderr.
//!
//! A case whose help proposes an exact fix also holds a folder `fixed/`:
//! the inputs (and, for a fix on the command line, the `cmd`) with the
//! help applied. They are shown in the snapshot too, and
//! `every_fixed_case_is_clean` checks that they give no diagnostic at all.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use skelc::diagnostics::codes;

/// Every registered code must have at least one case directory, or, when
/// its input is too large to keep in the repository, a snapshot of a
/// generated input in `tests/limits.rs` (`tests/snapshots/limits__<CODE>-*`).
const EVERY_CODE_NEEDS_A_CASE: bool = true;

/// The most bytes of a binary (or not UTF-8) input shown in a snapshot.
const BINARY_EXCERPT_BYTES: usize = 512;

fn cases_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/diagnostics")
}

/// The case directories, sorted by name.
fn cases() -> Vec<(String, PathBuf)> {
    let mut cases: Vec<(String, PathBuf)> = std::fs::read_dir(cases_dir())
        .expect("tests/diagnostics exists")
        .map(|entry| entry.expect("readable directory entry").path())
        .filter(|path| path.is_dir())
        .map(|path| {
            let name = path
                .file_name()
                .and_then(|n| n.to_str())
                .expect("case directory names are UTF-8")
                .to_string();
            (name, path)
        })
        .collect();
    cases.sort();
    cases
}

/// Splits the `cmd` line into arguments: at spaces, with `"..."` keeping
/// spaces inside one argument.
fn split_arguments(line: &str) -> Vec<String> {
    let mut arguments = Vec::new();
    let mut current = String::new();
    let mut quoted = false;
    let mut started = false;
    for c in line.trim().chars() {
        match c {
            '"' => {
                quoted = !quoted;
                started = true;
            }
            c if c.is_whitespace() && !quoted => {
                if started {
                    arguments.push(std::mem::take(&mut current));
                    started = false;
                }
            }
            c => {
                current.push(c);
                started = true;
            }
        }
    }
    if started {
        arguments.push(current);
    }
    arguments
}

/// Every file of the case except `cmd`, with paths relative to the case
/// directory, sorted.
fn input_files(dir: &Path) -> Vec<PathBuf> {
    fn walk(dir: &Path, base: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .expect("readable case directory")
            .map(|e| e.expect("readable directory entry").path())
            .collect();
        entries.sort();
        for path in entries {
            if path.is_dir() {
                walk(&path, base, out);
            } else {
                let relative = path
                    .strip_prefix(base)
                    .expect("inside the case")
                    .to_path_buf();
                if relative != Path::new("cmd") {
                    out.push(relative);
                }
            }
        }
    }
    let mut files = Vec::new();
    walk(dir, dir, &mut files);
    files
}

/// A file's content for the snapshot: text as it is; anything that is not
/// plain UTF-8 text (invalid UTF-8, NUL or other control bytes) as an
/// escaped excerpt, so that the snapshot stays readable text.
fn show_file(bytes: &[u8]) -> String {
    if let Ok(text) = std::str::from_utf8(bytes) {
        if !text
            .chars()
            .any(|c| c.is_control() && !matches!(c, '\n' | '\r' | '\t'))
        {
            return text.to_string();
        }
    }
    let excerpt = &bytes[..bytes.len().min(BINARY_EXCERPT_BYTES)];
    let mut out = format!("(not plain UTF-8 text: {} bytes, escaped)\n", bytes.len());
    out.push_str(&excerpt.escape_ascii().to_string().replace("\\n", "\\n\n"));
    if excerpt.len() < bytes.len() {
        let _ = write!(out, "\n... {} more bytes", bytes.len() - excerpt.len());
    }
    out
}

/// The name of the file that makes a case run with its stdout on a
/// terminal (a pseudo-terminal), for the problems only a terminal has.
const TERMINAL_STDOUT: &str = "stdout-is-a-terminal";

/// A pseudo-terminal: its controlling side (kept open while the command
/// runs) and the terminal, for a child's stdout.
fn pseudo_terminal() -> (std::os::fd::OwnedFd, std::process::Stdio) {
    use std::os::fd::FromRawFd;
    let (mut controller, mut terminal) = (0, 0);
    // SAFETY: openpty writes two new descriptors, which are then owned here.
    let status = unsafe {
        libc::openpty(
            &mut controller,
            &mut terminal,
            std::ptr::null_mut(),
            std::ptr::null(),
            std::ptr::null(),
        )
    };
    assert_eq!(status, 0, "openpty: {}", std::io::Error::last_os_error());
    // SAFETY: both descriptors were just opened and belong to no one else.
    unsafe {
        (
            std::os::fd::OwnedFd::from_raw_fd(controller),
            std::process::Stdio::from(std::os::fd::OwnedFd::from_raw_fd(terminal)),
        )
    }
}

/// Runs one case and renders everything the snapshot shows.
fn run_case(dir: &Path) -> String {
    let cmd = std::fs::read_to_string(dir.join("cmd"))
        .unwrap_or_else(|e| panic!("{}: cannot read `cmd`: {e}", dir.display()));
    let mut command = Command::new(env!("CARGO_BIN_EXE_skelc"));
    command
        .args(split_arguments(&cmd))
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .env_remove("RUST_BACKTRACE")
        .env_remove("RUST_LIB_BACKTRACE");
    // What skelc writes to the terminal is not read back: the cases with
    // one expect it to write nothing there.
    let _controller = dir.join(TERMINAL_STDOUT).is_file().then(|| {
        let (controller, terminal) = pseudo_terminal();
        command.stdout(terminal);
        controller
    });
    let output = command.output().expect("the skelc binary runs");
    let mut shown = format!("$ skelc {}\n", cmd.trim());
    for file in input_files(dir) {
        let bytes = std::fs::read(dir.join(&file)).expect("readable input");
        let _ = write!(shown, "\n--- {}\n{}", file.display(), show_file(&bytes));
        if !shown.ends_with('\n') {
            shown.push('\n');
        }
    }
    let exit = match output.status.code() {
        Some(code) => code.to_string(),
        None => "killed by a signal".to_string(),
    };
    let _ = write!(
        shown,
        "\n--- exit code: {exit}\n--- stdout\n{}\n--- stderr\n{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    shown
}

#[test]
fn every_case_matches_its_snapshot() {
    let cases = cases();
    assert!(
        !cases.is_empty(),
        "no case directories in tests/diagnostics"
    );
    for (name, dir) in cases {
        let shown = run_case(&dir);
        // A panic is never an acceptable outcome of any input.
        assert!(
            !shown.contains("panicked at") && !shown.contains("skelc crashed"),
            "{name}: skelc crashed:\n{shown}"
        );
        insta::assert_snapshot!(name, shown);
    }
}

/// Copies the files of `from` into `to`, leaving out the folder `fixed`.
fn copy_case(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("a scratch folder can be made");
    for entry in std::fs::read_dir(from).expect("readable case directory") {
        let path = entry.expect("readable directory entry").path();
        let target = to.join(path.file_name().expect("a file name"));
        if path.is_dir() {
            if path.file_name() != Some("fixed".as_ref()) {
                copy_case(&path, &target);
            }
        } else {
            std::fs::copy(&path, &target).expect("a case file can be copied");
        }
    }
}

/// Help that compiles: a case whose help proposes an exact fix has a
/// folder `fixed/` with the inputs as they are once the help is applied
/// (and a `fixed/cmd` when the fix is in the command line). With those
/// files in place of the case's, the command must report nothing at all:
/// no error and no warning, so that following a help never leads to a
/// new problem.
#[test]
fn every_fixed_case_is_clean() {
    let mut checked = 0;
    for (name, dir) in cases() {
        let fixed = dir.join("fixed");
        if !fixed.is_dir() {
            continue;
        }
        let work = std::env::temp_dir().join(format!("skelc-fixed-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&work);
        copy_case(&dir, &work);
        copy_case(&fixed, &work);
        let cmd = std::fs::read_to_string(work.join("cmd")).expect("the case has a `cmd`");
        let output = Command::new(env!("CARGO_BIN_EXE_skelc"))
            .args(split_arguments(&cmd))
            .current_dir(&work)
            .env("NO_COLOR", "1")
            .output()
            .expect("the skelc binary runs");
        let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
        let _ = std::fs::remove_dir_all(&work);
        assert!(
            output.status.success() && !stderr.contains("error") && !stderr.contains("warning"),
            "{name}: the fixed input is not clean (exit {:?}):\n{stderr}",
            output.status.code()
        );
        checked += 1;
    }
    assert!(checked > 0, "no case has a `fixed/` folder");
}

/// The registered codes that no case directory shows yet.
fn codes_without_cases() -> Vec<&'static str> {
    let cases = cases();
    let generated = generated_snapshots();
    codes::ALL
        .iter()
        .map(|code| code.id)
        .filter(|id| !cases.iter().any(|(name, _)| case_code(name) == Some(id)))
        .filter(|id| !generated.iter().any(|name| case_code(name) == Some(id)))
        .collect()
}

/// The names (`E0002-file-too-large`) of the snapshots `tests/limits.rs`
/// takes of generated inputs.
fn generated_snapshots() -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots");
    std::fs::read_dir(dir)
        .expect("tests/snapshots exists")
        .filter_map(|entry| entry.ok()?.file_name().into_string().ok())
        .filter_map(|name| {
            Some(
                name.strip_prefix("limits__")?
                    .strip_suffix(".snap")?
                    .to_string(),
            )
        })
        .collect()
}

/// The code a case directory is named after (`E0206` of `E0206-typo`).
fn case_code(name: &str) -> Option<&str> {
    name.split_once('-').map(|(code, _)| code)
}

#[test]
fn every_case_is_named_after_a_registered_code() {
    for (name, dir) in cases() {
        let code = case_code(&name);
        assert!(
            code.is_some_and(|c| codes::ALL.iter().any(|known| known.id == c)),
            "`{name}` must be named `<CODE>-<what>` with a code of the registry"
        );
        assert!(dir.join("cmd").is_file(), "`{name}` has no `cmd` file");
    }
    let missing = codes_without_cases();
    if !missing.is_empty() {
        // Written to the stderr handle rather than with `eprintln!`, which
        // the test harness captures: the list shows in every `cargo test`
        // run until each code has a case.
        let _ = writeln!(
            std::io::stderr(),
            "note: {} codes have no case directory in tests/diagnostics yet: {}",
            missing.len(),
            missing.join(", ")
        );
    }
    assert!(
        !EVERY_CODE_NEEDS_A_CASE || missing.is_empty(),
        "codes without a case directory: {}",
        missing.join(", ")
    );
}

#[test]
fn arguments_split_at_spaces_and_keep_quoted_ones_whole() {
    assert_eq!(
        split_arguments("  check  \"my rig.skel\" --format json\n"),
        ["check", "my rig.skel", "--format", "json"]
    );
    assert_eq!(split_arguments("explain \"\""), ["explain", ""]);
}

#[test]
fn binary_inputs_are_shown_escaped() {
    assert_eq!(show_file(b"joint a = B\n"), "joint a = B\n");
    assert_eq!(
        show_file(b"a\0b\xff\n"),
        "(not plain UTF-8 text: 5 bytes, escaped)\na\\x00b\\xff\\n\n"
    );
}
