//! The command line's own behaviour, through the real binary, each
//! outcome snapshotted with its input: `fmt -` (standard input to standard
//! output), `fmt` refusing XML and writes into std files, `std/NAME` paths
//! wherever a file is taken, `--prefix` namespaces, counts in words, and
//! `completions`.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;
use std::process::{Command, Stdio};

/// Runs skelc in `dir` with `stdin` and shows everything a snapshot holds:
/// the command, the input files given, standard input, the exit code,
/// stdout and stderr.
fn run(dir: &Path, args: &[&str], stdin: &str) -> (i32, String, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the skelc binary runs");
    let mut input = child.stdin.take().expect("stdin");
    input.write_all(stdin.as_bytes()).expect("write stdin");
    drop(input);
    let output = child.wait_with_output().expect("skelc ends");
    let code = output.status.code().unwrap_or(-1);
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    let mut shown = format!("$ skelc {}\n", args.join(" "));
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("a folder")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    for file in files {
        let name = file
            .file_name()
            .expect("a name")
            .to_string_lossy()
            .into_owned();
        let text = std::fs::read_to_string(&file).unwrap_or_default();
        let _ = write!(shown, "\n--- {name}\n{text}");
    }
    if !stdin.is_empty() {
        let _ = write!(shown, "\n--- stdin\n{stdin}");
    }
    let _ = write!(
        shown,
        "\n--- exit code: {code}\n--- stdout\n{stdout}\n--- stderr\n{stderr}"
    );
    (code, stdout, stderr, shown)
}

fn folder_with(files: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a temporary folder");
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).expect("write");
    }
    dir
}

const UNFORMATTED: &str =
    "skeleton s {\njoint root = avg(LASI,RASI) {\n        joint tip = RASI }\n}\n";

#[test]
fn fmt_dash_formats_standard_input_to_standard_output() {
    let dir = folder_with(&[]);
    let (code, stdout, stderr, shown) = run(dir.path(), &["fmt", "-"], UNFORMATTED);
    assert_eq!((code, stderr.as_str()), (0, ""), "{shown}");
    assert!(stdout.starts_with("skeleton s {\n    joint root = avg(LASI, RASI) {\n"));
    insta::assert_snapshot!("fmt_stdin", shown);
    // Formatted text comes back unchanged: an editor may run it on every
    // save.
    let (code, again, _, _) = run(dir.path(), &["fmt", "-"], &stdout);
    assert_eq!((code, again.as_str()), (0, stdout.as_str()));
    // `--check -` says whether standard input is formatted.
    let (code, listed, _, _) = run(dir.path(), &["fmt", "--check", "-"], UNFORMATTED);
    assert_eq!((code, listed.as_str()), (1, "<stdin>\n"));
    let (code, listed, _, _) = run(dir.path(), &["fmt", "--check", "-"], &stdout);
    assert_eq!((code, listed.as_str()), (0, ""));
}

#[test]
fn fmt_dash_with_syntax_errors_prints_nothing_on_stdout_and_names_stdin() {
    let dir = folder_with(&[]);
    let broken = "skeleton s {\n    joint root = avg(LASI RASI)\n}\n";
    let (code, stdout, stderr, shown) = run(dir.path(), &["fmt", "-"], broken);
    assert_eq!((code, stdout.as_str()), (1, ""), "{shown}");
    assert!(stderr.contains("<stdin>:2:"), "{stderr}");
    insta::assert_snapshot!("fmt_stdin_syntax_error", shown);
}

#[test]
fn fmt_of_an_xml_file_points_to_import_and_changes_nothing() {
    let xml = "<skeleton name=\"s\"><root/></skeleton>\n";
    let dir = folder_with(&[("lab.xml", xml), ("a.skel", UNFORMATTED)]);
    let (code, _, _, shown) = run(dir.path(), &["fmt", "a.skel", "lab.xml"], "");
    assert_eq!(code, 2, "{shown}");
    // Refused before anything is written.
    let text = |n: &str| std::fs::read_to_string(dir.path().join(n)).expect("read");
    assert_eq!(
        (text("lab.xml"), text("a.skel")),
        (xml.into(), UNFORMATTED.into())
    );
    insta::assert_snapshot!("fmt_xml", shown);
}

#[test]
fn fmt_checks_std_files_but_never_writes_them() {
    let dir = folder_with(&[]);
    for name in [
        "human",
        "markersets",
        "opensim_gait",
        "pose2sim",
        "rajagopal",
    ] {
        let path = format!("std/{name}");
        let (code, stdout, stderr, _) = run(dir.path(), &["fmt", "--check", &path], "");
        assert_eq!(
            (code, stdout.as_str(), stderr.as_str()),
            (0, "", ""),
            "{path}"
        );
    }
    let (code, _, _, shown) = run(dir.path(), &["fmt", "std/human"], "");
    assert_eq!(code, 2, "{shown}");
    insta::assert_snapshot!("fmt_std_in_place", shown);
}

#[test]
fn std_paths_are_files_wherever_a_file_is_taken() {
    let dir = folder_with(&[]);
    let (code, stdout, stderr, shown) = run(
        dir.path(),
        &["tree", "std/human", "--skeleton", "one_arm"],
        "",
    );
    assert_eq!((code, stderr.as_str()), (0, ""), "{shown}");
    assert!(
        stdout.starts_with("skeleton one_arm : plug_in_gait (up = auto, "),
        "{stdout}"
    );
    insta::assert_snapshot!("tree_std_human", shown);
    for args in [
        &["check", "std/human"][..],
        &[
            "check",
            "std/human.skel",
            "std/markersets",
            "--deny",
            "warnings",
        ],
        &["check", "std/pose2sim", "std/rajagopal", "std/opensim_gait"],
    ] {
        let (code, _, stderr, _) = run(dir.path(), args, "");
        assert_eq!((code, stderr.as_str()), (0, ""), "{args:?}");
    }
    let (code, _, _, shown) = run(dir.path(), &["check", "std/humna"], "");
    assert_eq!(code, 2, "{shown}");
    insta::assert_snapshot!("check_unknown_std", shown);
}

#[test]
fn build_takes_a_std_file_and_names_it_std_in_the_output_and_diagnostics() {
    let capture = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples/std-human/nimble_WeirdFormatTests_markers.trc");
    let capture = capture.display().to_string();
    let dir = folder_with(&[]);
    let args = [
        "build",
        "std/human",
        "--skeleton",
        "one_arm",
        "--trc",
        &capture,
        "--frame",
        "60",
    ];
    let (code, stdout, stderr, _) = run(dir.path(), &args, "");
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("// skeleton file: std/human\n"), "{stdout}");
    assert!(stdout.contains("`joint -n \"left_knee\""), "{stdout}");
    // The MEL is the one of the example that `use`s std/human, joint for
    // joint.
    let example = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/std-human/one_arm.mel"),
    )
    .expect("the example");
    let joints = |mel: &str| -> Vec<String> {
        mel.lines()
            .filter(|l| l.contains("`joint -n"))
            .map(str::to_string)
            .collect()
    };
    assert_eq!(joints(&stdout), joints(&example));
    // The capture is in metres: built for a scene in metres, the header
    // says there is no conversion (not "1 m = 1 m") and the guard checks
    // for `m`.
    let args = [
        "build",
        "std/human",
        "--skeleton",
        "one_arm",
        "--trc",
        &capture,
        "--frame",
        "60",
        "--scene-unit",
        "m",
    ];
    let (code, stdout, stderr, _) = run(dir.path(), &args, "");
    assert_eq!(code, 0, "{stderr}");
    let header: Vec<&str> = stdout
        .lines()
        .filter(|l| l.starts_with("// units") || l.contains("currentUnit"))
        .collect();
    insta::assert_snapshot!("mel_same_unit", header.join("\n"));
    // A diagnostic in the std file is labelled `std/human`: here the
    // capture lacks `LKNE`, which a rule of std/human's `one_arm` uses.
    let text = std::fs::read_to_string(&capture).expect("the capture");
    let head: Vec<&str> = text.lines().take(8).collect();
    let renamed = head.join("\n").replace("\tLKNE\t", "\tLKNX\t");
    std::fs::write(dir.path().join("no_lkne.trc"), renamed + "\n").expect("write");
    let args = [
        "build",
        "std/human",
        "--skeleton",
        "one_arm",
        "--trc",
        "no_lkne.trc",
    ];
    let (code, _, stderr, _) = run(dir.path(), &args, "");
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("┌─ std/human:"), "{stderr}");
}

#[test]
fn prefix_namespaces_that_maya_cannot_take_are_refused_clearly() {
    let dir = folder_with(&[]);
    let capture = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/human/capture.trc");
    let capture = capture.display().to_string();
    let mut shown = String::new();
    for prefix in ["chr::", "1chr:", "chr:2"] {
        let args = [
            "build",
            "std/human",
            "--skeleton",
            "human",
            "--trc",
            &capture,
            "--prefix",
            prefix,
        ];
        let (code, stdout, stderr, _) = run(dir.path(), &args, "");
        assert_eq!((code, stdout.as_str()), (2, ""), "{prefix}: {stderr}");
        let _ = write!(shown, "--- --prefix {prefix}\n{stderr}\n");
    }
    insta::assert_snapshot!("prefix_refused", shown);
}

#[test]
fn completions_are_generated_for_every_shell_and_bash_parses_its_own() {
    let dir = folder_with(&[]);
    for shell in ["bash", "zsh", "fish", "powershell"] {
        let (code, stdout, stderr, _) = run(dir.path(), &["completions", shell], "");
        assert_eq!((code, stderr.as_str()), (0, ""), "{shell}");
        for word in ["build", "check", "fmt", "completions", "scene-unit"] {
            assert!(stdout.contains(word), "{shell}: no `{word}`");
        }
    }
    let (_, bash, _, _) = run(dir.path(), &["completions", "bash"], "");
    let script = dir.path().join("skelc.bash");
    std::fs::write(&script, &bash).expect("write");
    let parsed = Command::new("bash")
        .arg("-n")
        .arg(&script)
        .output()
        .expect("bash runs");
    assert!(
        parsed.status.success(),
        "{}",
        String::from_utf8_lossy(&parsed.stderr)
    );
    // And it completes: `skelc bu<TAB>` offers `build`, `skelc build
    // --scene-u<TAB>` the flag.
    let complete = |words: &str, index: usize| {
        let program = format!(
            "source {}; COMP_WORDS=({words}); COMP_CWORD={index}; _skelc skelc \"${{COMP_WORDS[{index}]}}\" \"${{COMP_WORDS[{}]}}\"; echo \"${{COMPREPLY[@]}}\"",
            script.display(),
            index - 1
        );
        let out = Command::new("bash")
            .arg("-c")
            .arg(program)
            .output()
            .expect("bash runs");
        String::from_utf8_lossy(&out.stdout).trim().to_string()
    };
    assert_eq!(complete("skelc bu", 1), "build");
    assert_eq!(complete("skelc build --scene-u", 2), "--scene-unit");
    let (code, _, stderr, _) = run(dir.path(), &["completions", "tcsh"], "");
    assert_eq!(code, 2, "{stderr}");
}

/// `import -o` is refused like `build -o` before anything is written: a
/// folder (E0602), a missing folder (E0603, naming it).
#[test]
fn import_refuses_an_output_that_is_a_folder_or_in_a_missing_one() {
    let xml = "<skeleton name=\"s\">\n  <joint name=\"root\" marker=\"LASI\"/>\n</skeleton>\n";
    let dir = folder_with(&[("lab.xml", xml)]);
    std::fs::create_dir(dir.path().join("rigs")).expect("a folder");
    let (code, stdout, stderr, _) = run(dir.path(), &["import", "lab.xml", "-o", "rigs"], "");
    assert_eq!((code, stdout.as_str()), (2, ""), "{stderr}");
    assert!(
        stderr.starts_with("error[E0602]: the output `rigs` is a folder, not a file\n"),
        "{stderr}"
    );
    let (code, _, stderr, _) = run(
        dir.path(),
        &["import", "lab.xml", "-o", "new/v1/lab.skel"],
        "",
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.starts_with(
            "error[E0603]: cannot write `new/v1/lab.skel`: the folder `new` does not exist\n"
        ),
        "{stderr}"
    );
    assert!(
        stderr.contains("help: create it first (`mkdir -p new/v1`)"),
        "{stderr}"
    );
    let (code, _, stderr, _) = run(
        dir.path(),
        &["import", "lab.xml", "-o", "rigs/lab.skel"],
        "",
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(dir.path().join("rigs/lab.skel").is_file());
}

/// The help of `import` and `markers` names every format they take, and a
/// capture that is neither format says both were tried.
#[test]
fn help_names_every_format_taken_and_a_non_capture_mentions_c3d() {
    let dir = folder_with(&[
        ("notes.md", "# Lab notes\n\nNot a capture.\n"),
        ("rig.skel", "skeleton s {\n    joint root = LASI\n}\n"),
    ]);
    let help = |command: &str| {
        let (code, stdout, _, _) = run(dir.path(), &[command, "--help"], "");
        assert_eq!(code, 0);
        // The summary line names them as well as the argument's help.
        let summary = stdout.lines().next().unwrap_or("").to_string();
        (summary, stdout)
    };
    let (summary, import) = help("import");
    for format in ["XML", ".vsk", ".vst", ".osim", ".trc", ".c3d"] {
        assert!(import.contains(format), "`{format}` in: {import}");
    }
    for format in ["XML", ".vsk", ".vst", ".osim"] {
        assert!(summary.contains(format), "`{format}` in: {summary}");
    }
    let (summary, markers) = help("markers");
    for format in [".trc", ".c3d"] {
        assert!(summary.contains(format), "`{format}` in: {summary}");
        assert!(markers.contains(format), "`{format}` in: {markers}");
    }
    for args in [
        &["build", "rig.skel", "--trc", "notes.md"][..],
        &["check", "rig.skel", "--trc", "notes.md"],
        &["markers", "notes.md"],
    ] {
        let (code, _, stderr, _) = run(dir.path(), args, "");
        assert_eq!(code, 1, "{args:?}: {stderr}");
        assert!(
            stderr.contains("error[E0301]: `notes.md` is not a TRC or C3D capture")
                && stderr.contains("or a `.c3d`"),
            "{args:?}: {stderr}"
        );
    }
}
