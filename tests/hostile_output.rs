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

/// The repository's example files, read by the file-mode tests.
fn example(path: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// Runs skelc in `dir` under `umask` (set in the child before it starts,
/// so the test binary's own umask is left alone) and checks it succeeded.
fn skelc_under_umask(dir: &std::path::Path, umask: u32, args: &[&std::ffi::OsStr]) {
    use std::os::unix::process::CommandExt;
    let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_skelc"));
    command.args(args).current_dir(dir).env("NO_COLOR", "1");
    let mask = umask as libc::mode_t;
    // SAFETY: umask is async-signal-safe and touches nothing but the
    // child's file-creation mask.
    unsafe {
        command.pre_exec(move || {
            libc::umask(mask);
            Ok(())
        });
    }
    let out = command.output().expect("skelc runs");
    assert!(
        out.status.code().is_some_and(|code| code == 0),
        "skelc {args:?} under umask {umask:04o}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The permission bits of `path`.
fn mode_of(path: &std::path::Path) -> u32 {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(path)
        .expect("the output exists")
        .permissions()
        .mode()
        & 0o7777
}

/// Every way skelc writes a file: a static build, animated builds
/// (streamed into a spool), a batch, a picture, an import and `fmt`.
/// `fmt` rewrites its source, whose mode is `source_mode`.
fn write_every_kind_of_output(dir: &std::path::Path, umask: u32, source_mode: u32) {
    use std::os::unix::fs::PermissionsExt;
    let skel = example("examples/human/human.skel");
    let trc = example("examples/human/capture.trc");
    let os = |s: &'static str| std::ffi::OsStr::new(s);
    let build = |extra: &[&'static str]| {
        let mut args = vec![os("build"), skel.as_os_str(), os("--trc"), trc.as_os_str()];
        args.extend(extra.iter().map(|a| os(a)));
        skelc_under_umask(dir, umask, &args);
    };
    build(&["-o", "static.mel"]);
    build(&["--animate", "--emit", "bvh", "-o", "animated.bvh"]);
    build(&["--emit", "svg", "-o", "picture.svg"]);
    build(&["--animate", "--emit", "usda", "-o", "animated.usda"]);
    let second = dir.join("second.trc");
    std::fs::copy(&trc, &second).expect("copy the capture");
    let batch = [
        os("build"),
        skel.as_os_str(),
        os("--trc"),
        trc.as_os_str(),
        second.as_os_str(),
        os("-o"),
        os("batch-{stem}.json"),
        os("--emit"),
        os("json"),
    ];
    skelc_under_umask(dir, umask, &batch);
    let vsk = example("tests/data/vsk/pycgm_59993_Frame_SM.vsk");
    skelc_under_umask(
        dir,
        umask,
        &[os("import"), vsk.as_os_str(), os("-o"), os("imported.skel")],
    );
    let source = dir.join("messy.skel");
    std::fs::write(&source, "skeleton s{joint root=LASI}\n").expect("write");
    std::fs::set_permissions(&source, std::fs::Permissions::from_mode(source_mode)).expect("chmod");
    skelc_under_umask(dir, umask, &[os("fmt"), source.as_os_str()]);
    assert_ne!(
        std::fs::read_to_string(&source).expect("read"),
        "skeleton s{joint root=LASI}\n",
        "fmt rewrote the file"
    );
}

const OUTPUTS: [&str; 7] = [
    "static.mel",
    "animated.bvh",
    "animated.usda",
    "picture.svg",
    "batch-capture.json",
    "batch-second.json",
    "imported.skel",
];

/// A new output gets the mode the umask gives any new file (0666 less
/// the umask, as a shell's `>` would), not a temporary file's 0600; `fmt`
/// keeps the mode its source had. Under two umasks, so that neither
/// answer can come from a fixed mode.
#[test]
fn new_outputs_get_the_mode_the_umask_gives_and_fmt_keeps_the_source_mode() {
    for (umask, source_mode) in [(0o022, 0o664), (0o027, 0o600)] {
        let dir = tempfile::tempdir().expect("a temporary directory");
        write_every_kind_of_output(dir.path(), umask, source_mode);
        for output in OUTPUTS {
            assert_eq!(
                mode_of(&dir.path().join(output)),
                0o666 & !umask,
                "`{output}` written under umask {umask:04o}"
            );
        }
        assert_eq!(
            mode_of(&dir.path().join("messy.skel")),
            source_mode,
            "fmt under umask {umask:04o}"
        );
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .expect("list")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .filter(|name| name.starts_with(".skelc-"))
            .collect();
        assert!(names.is_empty(), "temporary files left: {names:?}");
    }
}

/// An output that replaces a file keeps that file's mode exactly, whatever
/// the umask: a `chmod 664` output is still 664 after a rebuild under
/// umask 0022 (which alone would give 0644), and a `chmod 600` one is
/// still private under umask 0002.
#[test]
fn a_rebuilt_output_keeps_the_mode_of_the_file_it_replaces() {
    use std::os::unix::fs::PermissionsExt;
    for (umask, kept) in [(0o022, 0o664), (0o002, 0o600)] {
        let dir = tempfile::tempdir().expect("a temporary directory");
        for output in OUTPUTS {
            let path = dir.path().join(output);
            std::fs::write(&path, "old\n").expect("write");
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(kept)).expect("chmod");
        }
        write_every_kind_of_output(dir.path(), umask, kept);
        for output in OUTPUTS {
            let path = dir.path().join(output);
            assert_ne!(
                std::fs::read(&path).expect("read"),
                b"old\n",
                "`{output}` rebuilt"
            );
            assert_eq!(
                mode_of(&path),
                kept,
                "`{output}` replaced under umask {umask:04o}"
            );
        }
    }
}
