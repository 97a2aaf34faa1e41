//! Every rule form against hand-computed values, units and axes.

mod eval_support;

use eval_support::{assert_close, position, trc, Fixture};
use skelc::eval::{MayaUp, Options};
use skelc::resolve::ir::{Height, Point};
use skelc::syntax::ast::{Axis, Unit};

fn identity(pose: skelc::eval::PoseChoice, scene_unit: Unit) -> Options {
    Options {
        pose,
        scene_unit,
        maya_up: MayaUp::Y,
        capture_up: None,
    }
}

#[test]
fn every_rule_form_in_millimetres() {
    let mut fx = Fixture::new();
    let skeleton = fx.skeleton(
        Axis::Y,
        vec![
            ("root", None, fx.avg(vec![fx.m("A"), fx.m("B"), fx.m("C")])),
            ("direct", Some(0), fx.m("A")),
            (
                "line",
                Some(0),
                fx.collinear(fx.m("A"), fx.m("B"), Height::Point(Box::new(fx.m("H")))),
            ),
            (
                "line_at_length",
                Some(0),
                fx.collinear(fx.m("A"), fx.m("B"), Height::Length(fx.mm(250.0))),
            ),
            ("between", Some(0), fx.lerp(fx.m("A"), fx.m("B"), 0.15)),
            (
                "moved",
                Some(0),
                Point::Offset {
                    point: Box::new(fx.m("A")),
                    by: [Some(fx.mm(10.0)), None, Some(fx.mm(-20.0))],
                    span: fx.span(),
                },
            ),
            (
                "built",
                Some(0),
                Point::Build {
                    coordinates: [
                        fx.component(fx.m("A"), Axis::X),
                        fx.component(fx.m("B"), Axis::Y),
                        fx.mm(50.0),
                    ],
                    span: fx.span(),
                },
            ),
            ("from_joint", Some(0), fx.lerp(fx.j(0), fx.m("A"), 0.5)),
            ("fallback", Some(0), fx.or_else(fx.m("GONE"), fx.m("C"))),
            ("first_choice", Some(0), fx.or_else(fx.m("B"), fx.m("C"))),
        ],
    );
    let text = trc(
        "mm",
        &["A", "B", "C", "H", "GONE"],
        &[(
            1,
            0.0,
            vec![
                Some([10.0, 100.0, 20.0]),
                Some([30.0, 300.0, 60.0]),
                Some([50.0, 500.0, -20.0]),
                Some([0.5, 150.0, 7.0]),
                None,
            ],
        )],
    );
    let options = identity(skelc::eval::PoseChoice::FirstComplete, Unit::Mm);
    let (posed, diagnostics) = fx.run(&skeleton, "test.trc", &text, &options);
    let posed = posed.unwrap_or_else(|| panic!("{}", fx.render(&diagnostics)));
    assert_close(position(&posed, "root"), [30.0, 300.0, 20.0]);
    assert_close(position(&posed, "direct"), [10.0, 100.0, 20.0]);
    // s = (150 - 100) / (300 - 100) = 0.25 along A -> B.
    assert_close(position(&posed, "line"), [15.0, 150.0, 30.0]);
    // s = (250 - 100) / 200 = 0.75.
    assert_close(position(&posed, "line_at_length"), [25.0, 250.0, 50.0]);
    assert_close(position(&posed, "between"), [13.0, 130.0, 26.0]);
    assert_close(position(&posed, "moved"), [20.0, 100.0, 0.0]);
    assert_close(position(&posed, "built"), [10.0, 300.0, 50.0]);
    assert_close(position(&posed, "from_joint"), [20.0, 200.0, 20.0]);
    assert_close(position(&posed, "fallback"), [50.0, 500.0, -20.0]);
    assert_close(position(&posed, "first_choice"), [30.0, 300.0, 60.0]);
    // `GONE` is empty in the only frame, so the default pose still takes
    // frame 1 (the `else` covers it) and the gap is reported.
    let codes: Vec<&str> = diagnostics.iter().map(|d| d.code.id).collect();
    assert_eq!(codes, ["W0402"], "{}", fx.render(&diagnostics));
    let rules: Vec<&str> = posed.joints.iter().map(|j| j.rule.as_str()).collect();
    assert_eq!(
        rules,
        [
            "avg(A, B, C)",
            "A",
            "collinear(A, B, at = H)",
            "collinear(A, B, at = 250mm)",
            "lerp(A, B, 0.15)",
            "offset(A, x = 10mm, z = -20mm)",
            "point(x = A.x, y = B.y, z = 50mm)",
            "lerp(root, A, 0.5)",
            "GONE else C",
            "B else C",
        ]
    );
}

/// Length literals are millimetres in the IR and are converted to the
/// capture's unit before they meet marker coordinates.
#[test]
fn lengths_are_converted_to_the_capture_unit() {
    let mut fx = Fixture::new();
    let skeleton = fx.skeleton(
        Axis::Y,
        vec![
            (
                "root",
                None,
                Point::Offset {
                    point: Box::new(fx.m("A")),
                    by: [Some(fx.mm(10.0)), None, Some(fx.mm(-20.0))],
                    span: fx.span(),
                },
            ),
            (
                "level",
                Some(0),
                fx.collinear(fx.m("A"), fx.m("B"), Height::Length(fx.mm(1500.0))),
            ),
        ],
    );
    let text = trc(
        "m",
        &["A", "B"],
        &[(1, 0.0, vec![Some([1.0, 1.0, 1.0]), Some([3.0, 2.0, 5.0])])],
    );
    let options = identity(skelc::eval::PoseChoice::FirstComplete, Unit::M);
    let (posed, diagnostics) = fx.run(&skeleton, "test.trc", &text, &options);
    let posed = posed.unwrap_or_else(|| panic!("{}", fx.render(&diagnostics)));
    assert_close(position(&posed, "root"), [1.01, 1.0, 0.98]);
    // 1500 mm = 1.5 m, halfway up from A (1 m) to B (2 m).
    assert_close(position(&posed, "level"), [2.0, 1.5, 3.0]);
}

#[test]
fn scene_unit_and_maya_up() {
    let mut fx = Fixture::new();
    let skeleton = fx.skeleton(Axis::Z, vec![("root", None, fx.m("A"))]);
    let text = trc("m", &["A"], &[(1, 0.0, vec![Some([1.0, 2.0, 3.0])])]);
    let cases = [
        // Z-up capture in a Y-up Maya scene: (x, y, z) -> (x, z, -y).
        (Unit::Cm, MayaUp::Y, [100.0, 300.0, -200.0]),
        (Unit::Mm, MayaUp::Y, [1000.0, 3000.0, -2000.0]),
        (Unit::M, MayaUp::Y, [1.0, 3.0, -2.0]),
        // Z-up capture in a Z-up Maya scene: unchanged.
        (Unit::Cm, MayaUp::Z, [100.0, 200.0, 300.0]),
    ];
    for (scene_unit, maya_up, expected) in cases {
        let options = Options {
            pose: skelc::eval::PoseChoice::FirstComplete,
            scene_unit,
            maya_up,
            capture_up: None,
        };
        let (posed, diagnostics) = fx.run(&skeleton, "test.trc", &text, &options);
        let posed = posed.unwrap_or_else(|| panic!("{}", fx.render(&diagnostics)));
        assert_close(position(&posed, "root"), expected);
    }
    // A Y-up capture in a Z-up scene: (x, y, z) -> (x, -z, y).
    let skeleton = fx.skeleton(Axis::Y, vec![("root", None, fx.m("A"))]);
    let options = Options {
        pose: skelc::eval::PoseChoice::FirstComplete,
        scene_unit: Unit::Cm,
        maya_up: MayaUp::Z,
        capture_up: None,
    };
    let (posed, _) = fx.run(&skeleton, "test.trc", &text, &options);
    assert_close(
        position(&posed.expect("posed"), "root"),
        [100.0, -300.0, 200.0],
    );
}

/// `collinear` measures height along the skeleton's `up` axis.
#[test]
fn collinear_follows_the_up_axis() {
    let mut fx = Fixture::new();
    let skeleton = fx.skeleton(
        Axis::Z,
        vec![(
            "root",
            None,
            fx.collinear(fx.m("A"), fx.m("B"), Height::Point(Box::new(fx.m("H")))),
        )],
    );
    let text = trc(
        "mm",
        &["A", "B", "H"],
        &[(
            1,
            0.0,
            vec![
                Some([0.0, 10.0, 100.0]),
                Some([40.0, 50.0, 200.0]),
                Some([9.0, 9.0, 125.0]),
            ],
        )],
    );
    let options = Options {
        pose: skelc::eval::PoseChoice::FirstComplete,
        scene_unit: Unit::Mm,
        maya_up: MayaUp::Z,
        capture_up: None,
    };
    let (posed, diagnostics) = fx.run(&skeleton, "test.trc", &text, &options);
    let posed = posed.unwrap_or_else(|| panic!("{}", fx.render(&diagnostics)));
    assert_close(position(&posed, "root"), [10.0, 20.0, 125.0]);
}
