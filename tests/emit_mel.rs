//! The MEL and JSON emitters: hostile inputs cannot inject MEL, the MEL
//! rebuilds exactly the tree and positions of `--emit json`, and the
//! output is deterministic.

mod eval_support;

use std::collections::HashMap;

use eval_support::{trc, Fixture};
use skelc::emit::json::json;
use skelc::emit::mel::{mel, MelOptions};
use skelc::eval::{MayaUp, Options, PoseChoice, PosedSkeleton};
use skelc::resolve::ir::Height;
use skelc::syntax::ast::{Axis, Unit};

/// A small reader of the MEL subset skelc writes: `//` comment lines,
/// blank lines, `select -cl;`, `select -r "NAME";`, `joint -n "NAME" -p X
/// Y Z;` and the orient step. Anything else is an error: that is the
/// injection check. Returns (name, parent, position) per joint.
fn read_mel(text: &str) -> Result<Vec<(String, Option<String>, [f64; 3])>, String> {
    let mut selected: Option<String> = None;
    let mut joints: Vec<(String, Option<String>, [f64; 3])> = Vec::new();
    let quoted = |s: &str| -> Result<String, String> {
        let inner = s
            .strip_prefix('"')
            .and_then(|s| s.strip_suffix('"'))
            .ok_or(format!("not a string: {s}"))?;
        if inner.contains(['"', '\\', ';']) {
            return Err(format!("unexpected character in {s}"));
        }
        Ok(inner.to_string())
    };
    for line in text.lines() {
        if line.is_empty() || line.starts_with("// ") {
            if line.contains('\r') {
                return Err("carriage return in a comment".into());
            }
            continue;
        }
        let words: Vec<&str> = line.split(' ').collect();
        match words.as_slice() {
            ["select", "-cl;"] => selected = None,
            ["select", "-r", name] => {
                let name = quoted(name.strip_suffix(';').ok_or("no `;`")?)?;
                if !joints.iter().any(|j| j.0 == name) {
                    return Err(format!("selects unknown `{name}`"));
                }
                selected = Some(name);
            }
            ["joint", "-n", name, "-p", x, y, z] => {
                let name = quoted(name)?;
                let z = z.strip_suffix(';').ok_or("no `;`")?;
                let parse = |v: &str| v.parse::<f64>().map_err(|e| format!("{v}: {e}"));
                joints.push((
                    name.clone(),
                    selected.clone(),
                    [parse(x)?, parse(y)?, parse(z)?],
                ));
                // Maya selects the joint it just made.
                selected = Some(name);
            }
            ["joint", "-e", "-oj", "xyz", "-sao", "yup" | "zup", "-ch", "-zso;"] => {}
            _ => return Err(format!("not a command skelc writes: {line:?}")),
        }
    }
    Ok(joints)
}

fn from_json(text: &str) -> Vec<(String, Option<String>, [f64; 3])> {
    let value: serde_json::Value = serde_json::from_str(text).expect("valid JSON");
    value["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .map(|j| {
            let p = j["position"].as_array().expect("position");
            (
                j["name"].as_str().expect("name").to_string(),
                j["parent"].as_str().map(str::to_string),
                [0, 1, 2].map(|i| p[i].as_f64().expect("number")),
            )
        })
        .collect()
}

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
        let joints = read_mel(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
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
    for prefix in ["1x", "a;b", "x\"", "a b", "é"] {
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
    for prefix in ["", "b_"] {
        let options = MelOptions {
            prefix: prefix.into(),
            orient_xyz: false,
        };
        let from_mel = read_mel(&mel(&posed, &options).expect("mel")).expect("readable");
        let from_json = from_json(&json(&posed, prefix).expect("json"));
        assert_eq!(from_mel, from_json);
    }
}

#[test]
fn output_is_deterministic_and_has_no_negative_zero() {
    let (_, mut posed) = hostile();
    posed.joints[0].position = glam::DVec3::new(-0.0, -1e-9, 1.0);
    let first = mel(&posed, &MelOptions::default()).expect("mel");
    assert_eq!(first, mel(&posed, &MelOptions::default()).expect("mel"));
    assert!(
        first.contains("joint -n \"root\" -p 0.000000 0.000000 1.000000;"),
        "{first}"
    );
    assert!(!first.contains("-0.000000"));
    let json_text = json(&posed, "").expect("json");
    let from_json = from_json(&json_text);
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
        text.contains("select -r \"root\";\njoint -e -oj xyz -sao zup -ch -zso;"),
        "{text}"
    );
    let mut by_name: HashMap<String, [f64; 3]> = HashMap::new();
    for (name, _, p) in read_mel(&text).expect("readable") {
        by_name.insert(name, p);
    }
    assert_eq!(by_name["tip"], [100.0, -100.0, 300.0]);
}
