//! Output safety and the last-resort panic hook, tested from the outside.

use std::io::Write;

/// A write that fails half-way leaves the old file intact and no
/// temporary file behind.
#[test]
fn a_write_failing_mid_way_keeps_the_old_output_and_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let target = dir.path().join("rig.mel");
    std::fs::write(&target, "// the old MEL\n").expect("write");
    let failed = skelc::cli::output::write_atomically_with(&target, |file| {
        file.write_all(b"joint -p 1 2 3 -n \"half")?;
        Err(std::io::Error::other("no space left on device"))
    });
    assert!(failed.is_err());
    assert_eq!(
        std::fs::read_to_string(&target).expect("read"),
        "// the old MEL\n"
    );
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["rig.mel"]);
}

/// `build -o` naming the skeleton or the capture is refused with E0601
/// before anything is written, and both inputs stay as they were.
#[test]
fn build_refuses_an_output_that_is_one_of_its_inputs() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let skel = "skeleton s {\n    joint root = LASI\n}\n";
    std::fs::write(dir.path().join("rig.skel"), skel).expect("write");
    std::fs::write(dir.path().join("cap.trc"), "PathFileType\t4\n").expect("write");
    for output in ["rig.skel", "./cap.trc"] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_skelc"))
            .args(["build", "rig.skel", "--trc", "cap.trc", "-o", output])
            .current_dir(dir.path())
            .env("NO_COLOR", "1")
            .output()
            .expect("skelc runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(
            stderr.contains("E0601") && stderr.contains("would destroy the input"),
            "{stderr}"
        );
    }
    assert_eq!(
        std::fs::read_to_string(dir.path().join("rig.skel")).expect("read"),
        skel
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("cap.trc")).expect("read"),
        "PathFileType\t4\n"
    );
}

/// Set in the child process that the panic-hook test starts.
const PANIC_CHILD: &str = "SKELC_TEST_PANIC_CHILD";

/// In the child: installs skelc's hook and panics. In the parent: runs
/// this test binary as that child and checks what a user would see.
#[test]
fn a_panic_exits_101_with_a_short_request_for_a_bug_report() {
    if std::env::var_os(PANIC_CHILD).is_some() {
        skelc::cli::install_panic_hook();
        let impossible: Option<u8> = None;
        panic!("an impossible state: {impossible:?}");
    }
    let out = std::process::Command::new(std::env::current_exe().expect("the test binary"))
        .args([
            "--exact",
            "a_panic_exits_101_with_a_short_request_for_a_bug_report",
            "--nocapture",
        ])
        .env(PANIC_CHILD, "1")
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("the child runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(101), "{stderr}");
    assert!(stderr.contains("error: skelc crashed at "), "{stderr}");
    assert!(
        stderr.contains("this is a bug in skelc, not in your files"),
        "{stderr}"
    );
    assert!(stderr.contains("Please report it"), "{stderr}");
    for noise in [
        "panicked at",
        "stack backtrace",
        "an impossible state",
        "RUST_BACKTRACE",
    ] {
        assert!(!stderr.contains(noise), "`{noise}` in: {stderr}");
    }
}
