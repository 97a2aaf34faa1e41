//! The MEL and JSON emitters: hostile inputs cannot inject MEL, the MEL
//! rebuilds exactly the tree and positions of `--emit json`, and the
//! output is deterministic.

mod eval_support;
mod mel_reader;

use std::collections::HashMap;

use eval_support::{trc, Fixture};
use mel_reader::{read_json, read_mel};
use skelc::emit::json::json;
use skelc::emit::mel::{mel, MelOptions};
use skelc::eval::{MayaUp, Options, PoseChoice, PosedSkeleton};
use skelc::resolve::ir::Height;
use skelc::syntax::ast::{Axis, Unit};

/// A skeleton with every hostile input the MEL could meet.
fn hostile() -> (Fixture, PosedSkeleton) {
    let mut fx = Fixture::new();
    let evil_marker = "a\n select -all; delete; // \"*/";
    let mut skeleton = fx.skeleton(
        Axis::Y,
        vec![
            ("root", None, fx.m(evil_marker)),
            (
                "spine",
                Some(0),
                fx.collinear(fx.j(0), fx.m("B"), Height::Point(Box::new(fx.m("B")))),
            ),
            ("tip", Some(1), fx.lerp(fx.j(1), fx.m("B"), 0.5)),
        ],
    );
    skeleton.joints[1].docs = vec![
        "ends here */ select -all; delete; /*".into(),
        "line\nselect -all;\rdelete;\u{2028}x".into(),
    ];
    skeleton.docs = vec!["\n delete;".into()];
    // A TRC name cannot hold a line break, but it can hold `"` and `;`.
    let text = trc(
        "mm",
        &["a\" select -all; delete; \"", "B"],
        &[(1, 0.0, vec![Some([1.0, 2.0, 3.0]), Some([4.0, 6.0, 8.0])])],
    );
    // The marker name in the rule must match the capture's column.
    skeleton.joints[0].rule = fx.m("a\" select -all; delete; \"");
    skeleton.joints[2].rule = fx.or_else(fx.m(evil_marker), fx.lerp(fx.j(1), fx.m("B"), 0.5));
    let options = Options {
        pose: PoseChoice::FirstComplete,
        scene_unit: Unit::Cm,
        maya_up: MayaUp::Y,
        capture_up: None,
    };
    let capture_name = "cap\"ture\n select -all; delete;\r\n.trc";
    let (posed, diagnostics) = fx.run(&skeleton, capture_name, &text, &options);
    let mut posed = posed.unwrap_or_else(|| panic!("{}", fx.render(&diagnostics)));
    posed.skeleton_file = "we\"ird\n delete; */.skel".into();
    posed.file_docs = vec!["*/ delete; /*".into()];
    (fx, posed)
}

#[test]
fn hostile_inputs_cannot_inject_mel() {
    let (_, posed) = hostile();
    for options in [
        MelOptions::default(),
        MelOptions {
            prefix: "hero_".into(),
            orient_xyz: true,
        },
    ] {
        let text = mel(&posed, &options).expect("mel");
        let joints = read_mel(&text, &[]).unwrap_or_else(|e| panic!("{e}\n{text}"));
        let names: Vec<&str> = joints.iter().map(|j| j.0.as_str()).collect();
        let p = options.prefix.as_str();
        assert_eq!(
            names,
            [format!("{p}root"), format!("{p}spine"), format!("{p}tip")]
        );
        assert!(!text.contains("*/"), "{text}");
        assert!(!text.contains("/*"), "{text}");
        // Every line outside comments is one of the few commands skelc
        // writes (checked by `read_mel`); no comment line breaks.
        assert!(text.lines().all(|l| !l.contains('\u{2028}')));
    }
    insta::assert_snapshot!(
        "hostile_mel",
        mel(&posed, &MelOptions::default()).expect("mel")
    );
}

#[test]
fn invalid_prefix_is_refused() {
    let (_, posed) = hostile();
    for prefix in [
        "1x", "a;b", "x\"", "a b", "é", "chr::", ":chr:", "1c:", "c\":", "c:1",
    ] {
        let options = MelOptions {
            prefix: prefix.into(),
            orient_xyz: false,
        };
        assert!(mel(&posed, &options).is_err(), "{prefix}");
        assert!(json(&posed, prefix).is_err(), "{prefix}");
    }
}

#[test]
fn mel_rebuilds_exactly_the_json_tree() {
    let (_, posed) = hostile();
    for prefix in ["", "b_", "chr:", "a:b:", "a:b:hero_"] {
        let options = MelOptions {
            prefix: prefix.into(),
            orient_xyz: prefix == "a:b:",
        };
        let from_mel = read_mel(&mel(&posed, &options).expect("mel"), &[]).expect("readable");
        let from_json = read_json(&json(&posed, prefix).expect("json"));
        assert_eq!(from_mel, from_json);
    }
}

/// `--prefix chr:` puts the joints in the Maya namespace `chr`, made when
/// the scene lacks it; nested namespaces are made level by level.
#[test]
fn a_namespace_prefix_makes_or_uses_the_namespace() {
    let (_, posed) = hostile();
    let options = |prefix: &str| MelOptions {
        prefix: prefix.into(),
        orient_xyz: false,
    };
    let text = mel(&posed, &options("chr:")).expect("mel");
    assert!(
        text.contains("    if (!`namespace -exists \"chr\"`) namespace -add \"chr\";\n"),
        "{text}"
    );
    assert!(
        text.contains("string $chr_root = `joint -n \"chr:root\" -p "),
        "{text}"
    );
    assert!(text.contains("select -r $chr_root;"), "{text}");
    let text = mel(&posed, &options("a:b:")).expect("mel");
    assert!(
        text.contains(
            "    if (!`namespace -exists \"a\"`) namespace -add \"a\";\n    \
             if (!`namespace -exists \"a:b\"`) namespace -add \"b\" -parent \"a\";\n"
        ),
        "{text}"
    );
    let joints = read_mel(&text, &[]).expect("readable");
    assert_eq!(joints[0].0, "a:b:root");
    let json_text = json(&posed, "a:b:").expect("json");
    assert!(json_text.contains("\"name\": \"a:b:root\""), "{json_text}");
}

/// The script warns at run time when the open scene's linear unit is not
/// the one its positions are in, and one undo removes the whole build.
#[test]
fn the_script_guards_the_scene_unit_and_is_one_undo_chunk() {
    let (_, posed) = hostile();
    let text = mel(&posed, &MelOptions::default()).expect("mel");
    let commands: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("//"))
        .collect();
    assert_eq!(commands[0], "{");
    assert!(
        commands[1].starts_with("if (`currentUnit -q -linear` != \"cm\") warning \"skelc: "),
        "{text}"
    );
    assert_eq!(commands[2], "undoInfo -openChunk;");
    assert_eq!(commands[commands.len() - 2], "undoInfo -closeChunk;");
    assert_eq!(commands[commands.len() - 1], "}");
}

#[test]
fn output_is_deterministic_and_has_no_negative_zero() {
    let (_, mut posed) = hostile();
    posed.joints[0].position = glam::DVec3::new(-0.0, -1e-9, 1.0);
    let first = mel(&posed, &MelOptions::default()).expect("mel");
    assert_eq!(first, mel(&posed, &MelOptions::default()).expect("mel"));
    assert!(
        first.contains("string $root = `joint -n \"root\" -p 0.000000 0.000000 1.000000`;"),
        "{first}"
    );
    assert!(!first.contains("-0.000000"));
    let json_text = json(&posed, "").expect("json");
    let from_json = read_json(&json_text);
    assert_eq!(from_json[0].2, [0.0, 0.0, 1.0]);
    assert!(from_json[0].2[0].is_sign_positive());
    insta::assert_snapshot!("hostile_json", json_text);
}

#[test]
fn json_mean_and_orient_z_up() {
    let mut fx = Fixture::new();
    let skeleton = fx.skeleton(
        Axis::Y,
        vec![("root", None, fx.m("A")), ("tip", Some(0), fx.m("B"))],
    );
    let text = trc(
        "m",
        &["A", "B"],
        &[
            (1, 0.0, vec![Some([1.0, 1.0, 1.0]), Some([1.0, 2.0, 1.0])]),
            (2, 0.01, vec![Some([3.0, 1.0, 1.0]), Some([1.0, 4.0, 1.0])]),
        ],
    );
    let options = Options {
        pose: PoseChoice::Mean { first: 1, last: 2 },
        scene_unit: Unit::Cm,
        maya_up: MayaUp::Z,
        capture_up: None,
    };
    let (posed, diagnostics) = fx.run(&skeleton, "cap.trc", &text, &options);
    let posed = posed.unwrap_or_else(|| panic!("{}", fx.render(&diagnostics)));
    let value: serde_json::Value =
        serde_json::from_str(&json(&posed, "").expect("json")).expect("json");
    assert_eq!(value["frame"], serde_json::json!({"mean": [1, 2]}));
    assert_eq!(value["unit"], "cm");
    assert_eq!(value["up"], "z");
    // Mean (2, 1, 1) m, Y-up into Z-up: (x, -z, y) in cm.
    assert_eq!(
        value["joints"][0]["position"],
        serde_json::json!([200.0, -100.0, 100.0])
    );
    assert_eq!(value["joints"][1]["parent"], "root");
    let text = mel(
        &posed,
        &MelOptions {
            prefix: String::new(),
            orient_xyz: true,
        },
    )
    .expect("mel");
    assert!(
        text.contains("    select -r $root;\n    joint -e -oj xyz -sao zup -ch -zso;"),
        "{text}"
    );
    let mut by_name: HashMap<String, [f64; 3]> = HashMap::new();
    for (name, _, p) in read_mel(&text, &[]).expect("readable") {
        by_name.insert(name, p);
    }
    assert_eq!(by_name["tip"], [100.0, -100.0, 300.0]);
}

#[test]
fn both_emitters_refuse_a_non_finite_position_with_the_same_reason() {
    let (_, mut posed) = hostile();
    posed.joints[1].position = glam::DVec3::new(1.0, f64::NAN, 0.0);
    let from_mel = mel(&posed, &MelOptions::default()).expect_err("refused");
    let from_json = json(&posed, "").expect_err("refused");
    assert_eq!(from_mel, "the position of joint `spine` is not finite");
    assert_eq!(from_mel, from_json);
}

#[test]
fn a_scene_that_already_has_the_names_still_gets_the_right_tree() {
    let (_, posed) = hostile();
    let text = mel(&posed, &MelOptions::default()).expect("mel");
    // Maya calls the new joints `root1` and `spine1`; each child must be
    // parented to the new joint, not to the scene's old `root` or `spine`.
    let joints = read_mel(&text, &["root", "spine"]).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let tree: Vec<(&str, Option<&str>)> = joints
        .iter()
        .map(|(name, parent, _)| (name.as_str(), parent.as_deref()))
        .collect();
    assert_eq!(
        tree,
        [
            ("root1", None),
            ("spine1", Some("root1")),
            ("tip", Some("spine1"))
        ]
    );
}
