//! Building XML with the real binary: the paper's tree gives the same MEL
//! in both XML forms. (The round trip through `skelc import` is in
//! `tests/needs_formatter/import_format.rs` until the formatter is merged.)

use std::path::Path;
use std::process::Command;

/// A real Plug-in Gait capture with every marker the fixtures use; frame 60
/// has them all.
const CAPTURE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/trc/nimble_WeirdFormatTests_markers.trc"
);

fn skelc(args: &[&str], dir: &Path) -> Vec<u8> {
    let output = Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("skelc runs");
    assert!(
        output.status.success(),
        "`skelc {}` failed:\n{}",
        args.join(" "),
        String::from_utf8_lossy(&output.stderr)
    );
    output.stdout
}

/// The MEL without the line that names the skeleton file.
fn without_input_name(mel: &[u8]) -> String {
    let text = String::from_utf8(mel.to_vec()).expect("MEL is UTF-8");
    let kept: Vec<&str> = text
        .split_inclusive('\n')
        .filter(|line| !line.starts_with("// skeleton file:"))
        .collect();
    assert!(
        kept.len() + 1 == text.split_inclusive('\n').count(),
        "expected exactly one header line naming the input:\n{text}"
    );
    kept.concat()
}

#[test]
fn the_papers_tree_builds_the_same_in_form_a_and_form_b() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/xml");
    let build = |file: &str| {
        without_input_name(&skelc(
            &["build", file, "--trc", CAPTURE, "--frame", "60"],
            &dir,
        ))
    };
    // Form A takes every rule from std/human; Form B writes them out.
    let form_a = build("paper_form_a.xml");
    assert!(form_a.contains("joint -n \"left_toe\""), "{form_a}");
    assert_eq!(form_a, build("paper_form_b.xml"));
}

#[test]
fn the_papers_tree_animates_the_same_in_form_a_and_form_b() {
    // Form A takes std/human's `orient up = STRN` of `back1` and `back2`
    // with their rules; Form B writes it as `up="STRN"`. Without it the
    // spine would swing only, carrying the pelvis's twist.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/xml");
    let build = |file: &str| {
        skelc(
            &[
                "build",
                file,
                "--trc",
                CAPTURE,
                "--frame",
                "60",
                "--animate",
                "60..80",
                "--emit",
                "bvh",
            ],
            &dir,
        )
    };
    let tree = skelc(&["tree", "paper_form_a.xml"], &dir);
    let tree = String::from_utf8_lossy(&tree);
    assert!(tree.contains("up = STRN"), "{tree}");
    assert_eq!(build("paper_form_a.xml"), build("paper_form_b.xml"));
}

#[test]
fn import_writes_a_form_b_joints_aim_and_up_as_orient() {
    let dir = std::env::temp_dir().join(format!("skelc-orient-import-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let xml = "<skeleton name=\"leg\">\n  <joint name=\"hip\" avg=\"LASI RASI\">\n    <joint name=\"knee\" marker=\"LKNE\" aim=\"ankle\" up=\"offset(LTIB, z = 10mm)\">\n      <joint name=\"ankle\" marker=\"LANK\" up=\"LTOE\"/>\n    </joint>\n  </joint>\n</skeleton>\n";
    std::fs::write(dir.join("leg.xml"), xml).unwrap();
    skelc(&["import", "leg.xml", "-o", "leg.skel"], &dir);
    let skel = std::fs::read_to_string(dir.join("leg.skel")).unwrap();
    assert!(
        skel.contains(
            "    joint knee = LKNE {\n            orient aim = ankle, up = offset(LTIB, z = 10mm)\n            joint ankle = LANK {\n                orient up = LTOE\n            }\n"
        ) || skel.contains(
            "        joint knee = LKNE {\n            orient aim = ankle, up = offset(LTIB, z = 10mm)\n            joint ankle = LANK {\n                orient up = LTOE\n            }\n"
        ),
        "{skel}"
    );
    // The imported file checks clean, and its tree shows the orientation.
    let tree = String::from_utf8(skelc(&["tree", "leg.skel"], &dir)).unwrap();
    assert!(
        tree.contains("knee = LKNE  [aim = ankle, up = offset(LTIB, z = 10mm)]"),
        "{tree}"
    );
    assert!(
        tree.contains("ankle = LANK  [no aim: its parent's axes]"),
        "{tree}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
