//! The joint-centre language evaluated against hand-computed values:
//! `frame` with every pair and order of axes, `local`, `chord` on both
//! sides, `cross`, `dist`, arithmetic and its precedence, `deg`, `let`
//! chains, parameter defaults from the rest pose, and the failures of a
//! frame (degenerate frames and chords, values that are not finite).

mod eval_support;

use glam::DVec3;
use skelc::capture::TrcReader;
use skelc::eval::params::{GivenParam, ParamSource, ParamValues};
use skelc::eval::{MayaUp, Options, PoseChoice, PosedSkeleton};
use skelc::resolve::{self, NoFiles};
use skelc::source::SourceMap;
use skelc::syntax::{self, ast::Unit};

/// Markers, each with its position in one or more frames.
type Markers<'a> = &'a [(&'a str, [f64; 3])];

/// The capture of one frame, or of several (`frames[i]` the positions of
/// frame i + 1), in millimetres.
fn capture(names: &[&str], frames: &[Vec<[f64; 3]>]) -> String {
    let rows: Vec<eval_support::Row> = frames
        .iter()
        .enumerate()
        .map(|(i, cells)| {
            (
                i as i64 + 1,
                i as f64 / 100.0,
                cells.iter().map(|c| Some(*c)).collect(),
            )
        })
        .collect();
    eval_support::trc("mm", names, &rows)
}

/// Builds `text` (one skeleton, `up = y`) on the capture in frame `frame`,
/// with the scene in millimetres and Y up: positions are the capture's.
fn build_frames(
    text: &str,
    names: &[&str],
    frames: &[Vec<[f64; 3]>],
    frame: i64,
    params: Option<ParamValues>,
) -> Result<PosedSkeleton, Vec<String>> {
    let mut sources = SourceMap::new();
    let file = sources.add("centres.skel", text);
    let (ast, syntax_errors) = syntax::parse(file, text);
    let codes = |ds: &[skelc::diagnostics::Diagnostic]| -> Vec<String> {
        ds.iter()
            .filter(|d| d.is_error())
            .map(|d| format!("{}: {}", d.code.id, d.message))
            .collect()
    };
    if !syntax_errors.is_empty() {
        return Err(codes(&syntax_errors));
    }
    let (program, diagnostics) = resolve::resolve(&ast, &mut sources, &mut NoFiles);
    if diagnostics.iter().any(|d| d.is_error()) {
        return Err(codes(&diagnostics));
    }
    let skeleton = &program.skeletons[0];
    let trc = capture(names, frames);
    let (reader, _) = TrcReader::open("centres.trc", trc.as_bytes(), &mut sources)
        .unwrap_or_else(|d| panic!("the capture does not open: {d:?}"));
    let options = Options {
        pose: PoseChoice::Frame(frame),
        scene_unit: Unit::Mm,
        maya_up: MayaUp::Y,
        capture_up: None,
    };
    let params = params.unwrap_or_else(|| ParamValues::defaults(skeleton.params.len()));
    let (posed, diagnostics) =
        skelc::eval::evaluate(skeleton, reader, &mut sources, &options, &params);
    posed.ok_or_else(|| codes(&diagnostics))
}

fn build(text: &str, markers: Markers<'_>) -> Result<PosedSkeleton, Vec<String>> {
    let names: Vec<&str> = markers.iter().map(|m| m.0).collect();
    let cells: Vec<[f64; 3]> = markers.iter().map(|m| m.1).collect();
    build_frames(text, &names, &[cells], 1, None)
}

fn joint(posed: &PosedSkeleton, name: &str) -> DVec3 {
    posed
        .joints
        .iter()
        .find(|j| j.name == name)
        .unwrap_or_else(|| panic!("no joint `{name}`"))
        .position
}

fn close(a: DVec3, b: DVec3, tolerance: f64) {
    assert!(
        (a - b).length() <= tolerance,
        "{a:?} is not {b:?} (within {tolerance})"
    );
}

/// A skeleton whose joints show a frame: its origin and the tips of its
/// unit axes (scaled by 1mm).
fn frame_skeleton(frame: &str) -> String {
    format!(
        "skeleton s {{\n    up = y\n    let f = {frame}\n    joint o = f.origin {{\n        joint ex = local(f, x = 1mm)\n        joint ey = local(f, y = 1mm)\n        joint ez = local(f, z = 1mm)\n    }}\n}}\n"
    )
}

const O: [f64; 3] = [10.0, 20.0, 30.0];
const P: [f64; 3] = [13.0, 24.0, 30.0];
const Q: [f64; 3] = [12.0, 21.0, 35.0];

#[test]
fn frame_with_each_pair_and_order_of_axes_is_right_handed_and_keeps_its_first_axis() {
    let (o, p, q) = (DVec3::from(O), DVec3::from(P), DVec3::from(Q));
    let (v1, v2) = (p - o, q - o);
    // By hand: V1 = (3, 4, 0) of length 5, V2 = (2, 1, 5).
    let e1 = DVec3::new(0.6, 0.8, 0.0);
    // V2 - (V2 . e1) e1 = (2, 1, 5) - 2 (0.6, 0.8, 0) = (0.8, -0.6, 5).
    let e2 = DVec3::new(0.8, -0.6, 5.0) / 26.0f64.sqrt();
    assert!((v1.normalize() - e1).length() < 1e-15);
    assert!(((v2 - v2.dot(e1) * e1).normalize() - e2).length() < 1e-15);
    let markers = [("O", O), ("P", P), ("Q", Q)];
    let letters = ["x", "y", "z"];
    let mut orders = 0;
    for first in 0..3 {
        for second in (0..3).filter(|&s| s != first) {
            let text = frame_skeleton(&format!(
                "frame(origin = O, {} = P - O, {} = Q - O)",
                letters[first], letters[second]
            ));
            let posed = build(&text, &markers).unwrap_or_else(|e| panic!("{text}: {e:?}"));
            let origin = joint(&posed, "o");
            close(origin, o, 1e-12);
            let axes = [
                joint(&posed, "ex") - origin,
                joint(&posed, "ey") - origin,
                joint(&posed, "ez") - origin,
            ];
            // The first axis given exactly along V1, the second V2 made
            // orthogonal to it.
            close(axes[first], e1, 1e-12);
            close(axes[second], e2, 1e-12);
            for (i, a) in axes.iter().enumerate() {
                assert!((a.length() - 1.0).abs() < 1e-12, "axis {i} of {text}");
                for b in &axes[i + 1..] {
                    assert!(a.dot(*b).abs() < 1e-12, "{text}");
                }
            }
            // Right-handed: the determinant of (x, y, z) is +1.
            let determinant = axes[0].dot(axes[1].cross(axes[2]));
            assert!(
                (determinant - 1.0).abs() < 1e-12,
                "{text}: det {determinant}"
            );
            orders += 1;
        }
    }
    assert_eq!(orders, 6);
}

#[test]
fn local_moves_along_the_frames_axes() {
    let text = "skeleton s {\n    up = y\n    let f = frame(origin = O, x = P - O, y = Q - O)\n    joint o = O {\n        joint hip = local(f, x = 10mm, y = -5mm, z = 2cm)\n    }\n}\n";
    let posed = build(text, &[("O", O), ("P", P), ("Q", Q)]).unwrap();
    let e1 = DVec3::new(0.6, 0.8, 0.0);
    let e2 = DVec3::new(0.8, -0.6, 5.0) / 26.0f64.sqrt();
    let e3 = e1.cross(e2);
    let expected = DVec3::from(O) + 10.0 * e1 - 5.0 * e2 + 20.0 * e3;
    close(joint(&posed, "hip"), expected, 1e-12);
}

const M: [f64; 3] = [10.0, 10.0, 10.0];
const T: [f64; 3] = [10.0, 410.0, 10.0];
const W: [f64; 3] = [110.0, 210.0, 10.0];

/// The chord of the markers M, T, W above with depth `depth`, by hand: v =
/// (0, 400, 0), e = (0, 1, 0), n = (1, 0, 0), so J = M + (D^2 / 400) e -
/// D sqrt(1 - D^2 / 400^2) n.
fn chord_by_hand(depth: f64) -> DVec3 {
    let m = DVec3::from(M);
    m + DVec3::new(0.0, depth * depth / 400.0, 0.0)
        - depth * (1.0 - depth * depth / 160_000.0).sqrt() * DVec3::X
}

#[test]
fn chord_on_both_sides_matches_the_closed_form_and_the_geometric_definition() {
    for (depth, literal) in [(50.0, "50mm"), (-50.0, "-50mm"), (123.5, "12.35cm")] {
        let text = format!(
            "skeleton s {{\n    up = y\n    joint hip = T {{\n        joint knee = chord(M, toward = hip, plane = W, depth = {literal})\n    }}\n}}\n"
        );
        let posed = build(&text, &[("M", M), ("T", T), ("W", W)]).unwrap();
        let j = joint(&posed, "knee");
        close(j, chord_by_hand(depth), 1e-9);
        let (m, t, w) = (DVec3::from(M), DVec3::from(T), DVec3::from(W));
        // At distance |D| from the marker.
        assert!(((j - m).length() - f64::abs(depth)).abs() < 1e-9);
        // The lines J-joint and J-marker meet at a right angle.
        assert!((j - t).dot(j - m).abs() < 1e-7);
        // In the plane of the three points (z = 10 here).
        assert!((j.z - 10.0).abs() < 1e-12);
        // Away from the plane point for D > 0, on its side for D < 0.
        let side = (j - m).dot(DVec3::X) * (w - m).dot(DVec3::X);
        assert_eq!(side < 0.0, depth > 0.0, "depth {depth}: {j:?}");
    }
    // The worked numbers: D = 50 gives x = 10 - 50 sqrt(0.984375).
    close(
        chord_by_hand(50.0),
        DVec3::new(10.0 - 49.607837082461074, 16.25, 10.0),
        1e-9,
    );
}

#[test]
fn cross_is_the_unit_vector_along_u_x_v_and_dist_the_distance() {
    let text = "skeleton s {\n    up = y\n    joint o = O {\n        joint wand = O + 10mm * cross(P - O, Q - O)\n        joint far = offset(O, x = dist(P, Q))\n    }\n}\n";
    let posed = build(text, &[("O", O), ("P", P), ("Q", Q)]).unwrap();
    // (3, 4, 0) x (2, 1, 5) = (20, -15, -5), of length sqrt(650).
    let unit = DVec3::new(20.0, -15.0, -5.0) / 650.0f64.sqrt();
    close(joint(&posed, "wand"), DVec3::from(O) + 10.0 * unit, 1e-12);
    // |P - Q| = |(1, 3, -5)| = sqrt(35).
    close(
        joint(&posed, "far"),
        DVec3::from(O) + DVec3::new(35.0f64.sqrt(), 0.0, 0.0),
        1e-12,
    );
}

#[test]
fn arithmetic_follows_its_precedence_and_unary_minus_binds_tightest() {
    let text = "skeleton s {\n    up = y\n    joint o = O {\n        joint a = offset(O, x = 10mm + 2 * 3mm - -4mm / 2)\n        joint b = offset(O, y = -2mm * 3 + (1 + 2) * 1mm)\n        joint c = lerp(O, P, (1 - 0.25) / 3)\n        joint d = O + (P - O) / 2 - -(Q - O) * 0\n        joint e = offset(O, z = 1cm * 2 * 3 / 4 - 1mm)\n    }\n}\n";
    let posed = build(text, &[("O", O), ("P", P), ("Q", Q)]).unwrap();
    let o = DVec3::from(O);
    // 10 + 6 - (-2) = 18.
    close(joint(&posed, "a"), o + DVec3::new(18.0, 0.0, 0.0), 1e-12);
    // -6 + 3 = -3.
    close(joint(&posed, "b"), o + DVec3::new(0.0, -3.0, 0.0), 1e-12);
    // 0.75 / 3 = 0.25 of the way to P.
    close(
        joint(&posed, "c"),
        o + 0.25 * DVec3::new(3.0, 4.0, 0.0),
        1e-12,
    );
    close(joint(&posed, "d"), o + DVec3::new(1.5, 2.0, 0.0), 1e-12);
    // 10 * 2 * 3 / 4 - 1 = 14 (left to right).
    close(joint(&posed, "e"), o + DVec3::new(0.0, 0.0, 14.0), 1e-12);
}

#[test]
fn deg_sin_cos_and_sqrt_are_numbers_in_radians() {
    let text = "skeleton s {\n    up = y\n    joint o = O {\n        joint a = lerp(O, P, sin(30deg))\n        joint b = offset(O, x = cos(180deg) * 1mm, y = sqrt(16) * 1mm, z = 1mm * sin(0.5))\n    }\n}\n";
    let posed = build(text, &[("O", O), ("P", P)]).unwrap();
    let o = DVec3::from(O);
    close(
        joint(&posed, "a"),
        o + 0.5 * DVec3::new(3.0, 4.0, 0.0),
        1e-12,
    );
    close(
        joint(&posed, "b"),
        o + DVec3::new(-1.0, 4.0, 0.5f64.sin()),
        1e-12,
    );
}

#[test]
fn a_let_chain_and_lets_of_every_type() {
    let text = "skeleton s {\n    up = y\n    let a = dist(O, P)\n    let half = a / 2\n    let more = half + 1mm\n    let ratio = more / a\n    let v = P - O\n    let d = cross(v, Q - O)\n    let f = frame(origin = O, x = v, y = Q - O)\n    let p = f.origin + v * ratio\n    joint o = p {\n        joint e = offset(o, x = more)\n        joint g = O + d * 1mm\n    }\n}\n";
    let posed = build(text, &[("O", O), ("P", P), ("Q", Q)]).unwrap();
    let o = DVec3::from(O);
    // a = 5, half = 2.5, more = 3.5, ratio = 0.7.
    close(
        joint(&posed, "o"),
        o + 0.7 * DVec3::new(3.0, 4.0, 0.0),
        1e-12,
    );
    close(
        joint(&posed, "e"),
        joint(&posed, "o") + DVec3::new(3.5, 0.0, 0.0),
        1e-12,
    );
    close(
        joint(&posed, "g"),
        o + DVec3::new(20.0, -15.0, -5.0) / 650.0f64.sqrt(),
        1e-12,
    );
}

#[test]
fn a_default_that_uses_points_is_evaluated_once_on_the_rest_pose() {
    let text = "skeleton s {\n    up = y\n    param Half: Length = dist(O, P) / 2\n    param Theta: Number = 90deg\n    joint o = O {\n        joint e = offset(O, x = Half * sin(Theta))\n    }\n}\n";
    let names = ["O", "P"];
    let frames = vec![
        vec![O, P],
        vec![O, [13.0, 24.0, 30.0 + 12.0]], // |P - O| = 13 in frame 2
    ];
    for (frame, half) in [(1, 2.5), (2, 6.5)] {
        let posed = build_frames(text, &names, &frames, frame, None).unwrap();
        close(
            joint(&posed, "e"),
            DVec3::from(O) + DVec3::new(half, 0.0, 0.0),
            1e-12,
        );
        assert_eq!(posed.params.len(), 2);
        assert_eq!(posed.params[0].name, "Half");
        assert!((posed.params[0].value - half).abs() < 1e-12);
        assert_eq!(posed.params[0].source, ParamSource::Default);
        assert!((posed.params[1].value - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }
    // A given value wins, and then the default's markers are not needed.
    let given = ParamValues(vec![
        Some(GivenParam {
            value: 40.0,
            source: ParamSource::Flag,
        }),
        None,
    ]);
    let posed = build_frames(
        "skeleton s {\n    up = y\n    param Half: Length = dist(O, ABSENT) / 2\n    param Theta: Number = 90deg\n    joint o = O {\n        joint e = offset(O, x = Half * sin(Theta))\n    }\n}\n",
        &["O"],
        &[vec![O]],
        1,
        Some(given),
    )
    .unwrap();
    close(
        joint(&posed, "e"),
        DVec3::from(O) + DVec3::new(40.0, 0.0, 0.0),
        1e-12,
    );
    assert_eq!(posed.params[0].source, ParamSource::Flag);
    assert_eq!(posed.params[0].value_text(), "40mm");
}

#[test]
fn a_parameter_without_a_value_is_an_error_naming_it() {
    let errors = build(
        "skeleton s {\n    up = y\n    param LeftLegLength: Length\n    joint o = offset(O, x = LeftLegLength)\n}\n",
        &[("O", O)],
    )
    .unwrap_err();
    assert_eq!(
        errors,
        ["E0424: the parameter `LeftLegLength` of `s` has no value"]
    );
}

// ---- hostile input ---------------------------------------------------------

#[test]
fn a_chord_whose_depth_equals_the_distance_is_an_error_of_the_frame() {
    let text = "skeleton s {\n    up = y\n    joint hip = T {\n        joint knee = chord(M, toward = hip, plane = W, depth = 400mm)\n    }\n}\n";
    let errors = build(text, &[("M", M), ("T", T), ("W", W)]).unwrap_err();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].starts_with("E0422: the `chord` of joint `knee` has no solution"));
    // Just below the distance it has one, on the line's perpendicular.
    let text = text.replace("400mm", "399.999mm");
    let posed = build(&text, &[("M", M), ("T", T), ("W", W)]).unwrap();
    assert!(joint(&posed, "knee").is_finite());
}

#[test]
fn coincident_markers_make_a_degenerate_frame_and_a_parallel_cross() {
    let frame = frame_skeleton("frame(origin = O, x = P - O, y = Q - O)");
    let errors = build(&frame, &[("O", O), ("P", O), ("Q", Q)]).unwrap_err();
    assert!(
        errors.iter().all(|e| e.starts_with("E0420")) && !errors.is_empty(),
        "{errors:?}"
    );
    let errors = build(&frame, &[("O", O), ("P", P), ("Q", P)]).unwrap_err();
    assert!(errors.iter().all(|e| e.starts_with("E0420")), "{errors:?}");
    let cross = "skeleton s {\n    up = y\n    joint o = O + 1mm * cross(P - O, P - O)\n}\n";
    let errors = build(cross, &[("O", O), ("P", P)]).unwrap_err();
    assert_eq!(errors.len(), 1);
    assert!(errors[0].starts_with("E0421"), "{errors:?}");
    // A plane point on the marker-joint line: a degenerate chord.
    let chord = "skeleton s {\n    up = y\n    joint hip = T {\n        joint knee = chord(M, toward = hip, plane = W, depth = 10mm)\n    }\n}\n";
    let errors = build(chord, &[("M", M), ("T", T), ("W", [10.0, 210.0, 10.0])]).unwrap_err();
    assert!(errors[0].starts_with("E0423"), "{errors:?}");
}

#[test]
fn values_that_are_not_finite_are_caught() {
    let text = "skeleton s {\n    up = y\n    joint o = O {\n        joint a = offset(O, x = sqrt(-1) * 1mm)\n        joint b = offset(O, y = 1mm / (dist(O, P) - 5mm) * 1mm)\n    }\n}\n";
    let errors = build(text, &[("O", O), ("P", P)]).unwrap_err();
    assert_eq!(errors.len(), 2, "{errors:?}");
    assert!(errors.iter().all(|e| e.starts_with("E0406")), "{errors:?}");
    let default = "skeleton s {\n    up = y\n    param Bad: Number = sqrt(dist(O, P) / 1mm - 6)\n    joint o = offset(O, x = Bad * 1mm)\n}\n";
    let errors = build(default, &[("O", O), ("P", P)]).unwrap_err();
    assert_eq!(
        errors,
        ["E0406: the default of parameter `Bad` is not a finite number in frame 1 (time 0 s)"]
    );
}

#[test]
fn a_let_cycle_is_reported_as_a_chain_and_builds_nothing() {
    let text = "skeleton s {\n    up = y\n    let a = b + 1mm\n    let b = c * 2\n    let c = a\n    joint o = offset(O, x = a)\n}\n";
    let errors = build(text, &[("O", O)]).unwrap_err();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(
        errors[0].starts_with(
            "E0208: rules, `let`s and parameter defaults depend on each other in a cycle: "
        ),
        "{errors:?}"
    );
    assert!(errors[0].contains("a -> b -> c -> a"), "{errors:?}");
}

// ---- outputs: `skelc tree` and the MEL and JSON headers --------------------

fn skelc(dir: &std::path::Path, args: &[&str]) -> (String, String) {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_skelc"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("skelc runs");
    (
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

const MEASURED: &str = "skeleton s {\n    up = y\n    param Depth: Length = 2cm\n    param Half: Length = dist(O, P) / 2\n    param Theta: Number\n    let f = frame(origin = O, x = P - O, y = Q - O)\n    joint o = f.origin {\n        joint a = local(f, x = Half * sin(Theta), z = -Depth)\n    }\n}\n";

#[test]
fn tree_lists_each_parameter_with_its_value_and_each_let() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(dir.path().join("m.skel"), MEASURED).expect("written");
    let (out, err) = skelc(dir.path(), &["tree", "m.skel"]);
    assert!(err.is_empty(), "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        &lines[1..5],
        [
            "param Depth: Length = 20mm  [20mm, the default]",
            "param Half: Length = (dist(O, P) / 2)  [the default, evaluated on the rest pose]",
            "param Theta: Number  [no value: give it with --param, --params FILE or the project file]",
            "let f = frame(origin = O, x = (P - O), y = (Q - O))",
        ],
        "{out}"
    );
}

#[test]
fn tree_keeps_an_else_inside_another_form_in_its_parentheses() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let text = "skeleton s {\n    up = y\n    let f = frame(origin = O, x = P - (Q else O), y = Q - O)\n    joint o = f.origin else O {\n        joint a = local(f, x = 1mm) else P else Q\n    }\n}\n";
    std::fs::write(dir.path().join("e.skel"), text).expect("written");
    let (out, err) = skelc(dir.path(), &["tree", "e.skel"]);
    assert!(err.is_empty(), "{err}");
    // Inside the subtraction the `else` keeps its parentheses; a whole
    // rule's alternatives are written bare.
    assert!(
        out.contains("let f = frame(origin = O, x = (P - (Q else O)), y = (Q - O))"),
        "{out}"
    );
    assert!(out.contains("\no = f.origin else O  ["), "{out}");
    assert!(
        out.contains("── a = local(f, x = 1mm) else P else Q  ["),
        "{out}"
    );
}

#[test]
fn the_mel_and_json_headers_list_the_parameter_values_used() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let text = MEASURED.replace("param Theta: Number\n", "param Theta: Number = 90deg\n");
    std::fs::write(dir.path().join("m.skel"), text).expect("written");
    let trc = capture(&["O", "P", "Q"], &[vec![O, P, Q]]);
    std::fs::write(dir.path().join("c.trc"), trc).expect("written");
    let (mel, err) = skelc(dir.path(), &["build", "m.skel", "--trc", "c.trc"]);
    assert!(
        mel.contains("// param Depth = 20mm (default)\n"),
        "{mel}{err}"
    );
    assert!(mel.contains("// param Half = 2.5mm (default)\n"), "{mel}");
    let (json, err) = skelc(
        dir.path(),
        &["build", "m.skel", "--trc", "c.trc", "--emit", "json"],
    );
    let document: serde_json::Value =
        serde_json::from_str(&json).unwrap_or_else(|e| panic!("{e}: {json}{err}"));
    assert_eq!(
        document["params"],
        serde_json::json!([
            {"name": "Depth", "type": "Length", "value": 20.0, "unit": "mm", "source": "default"},
            {"name": "Half", "type": "Length", "value": 2.5, "unit": "mm", "source": "default"},
            {"name": "Theta", "type": "Number", "value": std::f64::consts::FRAC_PI_2, "source": "default"}
        ])
    );
}

/// A degenerate frame in one frame of the capture is an error of that
/// frame for a static build, and a gap (like a degenerate `collinear`)
/// in `--animate`, which interpolates over it.
#[test]
fn a_degenerate_frame_in_one_capture_frame_is_a_gap_of_the_animation() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let skel = "skeleton s {\n    up = y\n    allow up_axis_mismatch\n    let f = frame(origin = A, x = B - A, y = C - A)\n    joint root = A {\n        joint hip = local(f, x = 50mm, y = 20mm) {\n            joint knee = chord(D, toward = hip, plane = C, depth = 30mm)\n        }\n    }\n}\n";
    std::fs::write(dir.path().join("a.skel"), skel).expect("written");
    let frames: Vec<Vec<[f64; 3]>> = (1..=10)
        .map(|i| {
            let c = if i == 5 {
                [210.0, 1000.0, 0.0] // on the line A-B: the frame is degenerate
            } else {
                [10.0, 1100.0, 0.0]
            };
            vec![
                [10.0, 1000.0, 0.0],
                [110.0, 1000.0, 0.0],
                c,
                [60.0, 600.0, f64::from(i)],
            ]
        })
        .collect();
    std::fs::write(
        dir.path().join("a.trc"),
        capture(&["A", "B", "C", "D"], &frames),
    )
    .expect("written");
    let status = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_skelc"))
            .args(args)
            .current_dir(dir.path())
            .output()
            .expect("skelc runs")
    };
    let still = status(&["build", "a.skel", "--trc", "a.trc", "--frame", "5"]);
    assert_eq!(still.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&still.stderr).contains("error[E0420]"));
    let animated = status(&[
        "build",
        "a.skel",
        "--trc",
        "a.trc",
        "--animate",
        "--emit",
        "bvh",
        "-o",
        "a.bvh",
    ]);
    assert_eq!(
        animated.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&animated.stderr)
    );
    let bvh = std::fs::read_to_string(dir.path().join("a.bvh")).expect("the BVH");
    assert!(bvh.contains("Frames: 10"), "{bvh}");
}

#[test]
fn a_derived_skeleton_inherits_params_and_lets_and_may_change_a_default() {
    let text = "skeleton base {\n    up = y\n    param Width: Length = 10mm\n    let shift = Width * 2\n    joint o = O {\n        joint a = offset(O, x = shift)\n    }\n}\n\nskeleton wide extends base {\n    param Width: Length = 25mm\n    joint b = offset(O, y = shift) under o\n}\n";
    let mut sources = SourceMap::new();
    let file = sources.add("derived.skel", text);
    let (ast, errors) = syntax::parse(file, text);
    assert!(errors.is_empty(), "{errors:?}");
    let (program, diagnostics) = resolve::resolve(&ast, &mut sources, &mut NoFiles);
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let wide = program
        .skeletons
        .iter()
        .find(|s| s.name == "wide")
        .expect("the derived skeleton");
    assert_eq!(wide.params.len(), 1);
    assert_eq!(wide.lets.len(), 1);
    let trc = capture(&["O"], &[vec![O]]);
    let (reader, _) = TrcReader::open("c.trc", trc.as_bytes(), &mut sources).expect("opens");
    let options = Options {
        pose: PoseChoice::Frame(1),
        scene_unit: Unit::Mm,
        maya_up: MayaUp::Y,
        capture_up: None,
    };
    let (posed, found) = skelc::eval::evaluate(
        wide,
        reader,
        &mut sources,
        &options,
        &ParamValues::defaults(1),
    );
    let posed = posed.unwrap_or_else(|| panic!("{found:?}"));
    let o = DVec3::from(O);
    close(joint(&posed, "a"), o + DVec3::new(50.0, 0.0, 0.0), 1e-12);
    close(joint(&posed, "b"), o + DVec3::new(0.0, 50.0, 0.0), 1e-12);
}

#[test]
fn a_parameter_only_a_removed_joint_needed_needs_no_value() {
    // `arm` needs `ArmLength`, through a `let`; the derived `trunk`
    // removes the arm, so a lab that measured no arm can still build it.
    let text = "skeleton body {\n    up = y\n    param ArmLength: Length\n    param Reach: Length = ArmLength * 2\n    let hand_at = offset(O, x = Reach)\n    joint o = O {\n        joint arm = hand_at\n        joint head = offset(O, y = 100mm)\n    }\n}\n\nskeleton trunk extends body {\n    remove arm\n}\n";
    let mut sources = SourceMap::new();
    let file = sources.add("derived.skel", text);
    let (ast, errors) = syntax::parse(file, text);
    assert!(errors.is_empty(), "{errors:?}");
    let (program, diagnostics) = resolve::resolve(&ast, &mut sources, &mut NoFiles);
    assert!(diagnostics.iter().all(|d| !d.is_error()), "{diagnostics:?}");
    let options = Options {
        pose: PoseChoice::Frame(1),
        scene_unit: Unit::Mm,
        maya_up: MayaUp::Y,
        capture_up: None,
    };
    let trc = capture(&["O"], &[vec![O]]);
    let mut built = |name: &str| {
        let skeleton = program
            .skeletons
            .iter()
            .find(|s| s.name == name)
            .expect("the skeleton");
        let (reader, _) = TrcReader::open("c.trc", trc.as_bytes(), &mut sources).expect("opens");
        let params = ParamValues::defaults(skeleton.params.len());
        let (posed, found) =
            skelc::eval::evaluate(skeleton, reader, &mut sources, &options, &params);
        let errors: Vec<String> = found
            .iter()
            .filter(|d| d.is_error())
            .map(|d| format!("{}: {}", d.code.id, d.message))
            .collect();
        (posed, errors, skeleton.needed_params())
    };
    // The base needs both parameters (`Reach` through the `let`, and
    // `ArmLength` through `Reach`'s default), and has no value for one.
    let (posed, errors, needed) = built("body");
    assert!(posed.is_none());
    assert_eq!(needed, [true, true]);
    assert_eq!(
        errors,
        ["E0424: the parameter `ArmLength` of `body` has no value"]
    );
    // The trunk needs neither: it builds, and its headers list no value.
    let (posed, errors, needed) = built("trunk");
    assert_eq!(needed, [false, false]);
    assert!(errors.is_empty(), "{errors:?}");
    let posed = posed.expect("the trunk builds");
    assert_eq!(posed.params_used().count(), 0);
    close(
        joint(&posed, "head"),
        DVec3::from(O) + DVec3::new(0.0, 100.0, 0.0),
        1e-9,
    );
}
