//! Choosing the pose, and the capture-time diagnostics, each snapshotted
//! with the capture they come from.

mod eval_support;

use eval_support::{assert_close, position, trc, Fixture};
use skelc::eval::{Chosen, MayaUp, Options, Pose, PoseChoice};
use skelc::resolve::ir::Height;
use skelc::syntax::ast::{Axis, Unit};

fn options(pose: PoseChoice) -> Options {
    Options {
        pose,
        scene_unit: Unit::Mm,
        maya_up: MayaUp::Y,
        capture_up: None,
    }
}

/// `M` is empty in frame 1, at (0, 0, 0) in frame 2 (a gap written as
/// zeros), present from frame 3 on.
fn capture() -> String {
    let rows: Vec<eval_support::Row> = (1..=6)
        .map(|f| {
            let m = match f {
                1 => None,
                2 => Some([0.0, 0.0, 0.0]),
                _ => Some([f as f64, 10.0 * f as f64, 1.0]),
            };
            (f, (f - 1) as f64 * 0.01, vec![Some([1.0, 2.0, 3.0]), m])
        })
        .collect();
    trc("mm", &["K", "M"], &rows)
}

fn run(
    pose: PoseChoice,
) -> (
    Fixture,
    Option<skelc::eval::PosedSkeleton>,
    Vec<skelc::diagnostics::Diagnostic>,
) {
    let mut fx = Fixture::new();
    let skeleton = fx.skeleton(
        Axis::Y,
        vec![("root", None, fx.m("K")), ("tip", Some(0), fx.m("M"))],
    );
    let (posed, diagnostics) = fx.run(&skeleton, "cap.trc", &capture(), &options(pose));
    (fx, posed, diagnostics)
}

fn frame_of(posed: &skelc::eval::PosedSkeleton) -> (i64, Chosen) {
    match posed.pose {
        Pose::Frame { number, chosen, .. } => (number, chosen),
        Pose::Mean { .. } => panic!("a mean"),
    }
}

#[test]
fn default_is_the_first_frame_with_every_marker_not_at_the_origin() {
    let (fx, posed, diagnostics) = run(PoseChoice::FirstComplete);
    let posed = posed.expect("posed");
    assert_eq!(frame_of(&posed), (3, Chosen::FirstComplete));
    assert_close(position(&posed, "tip"), [3.0, 30.0, 1.0]);
    insta::assert_snapshot!(
        "default_pose_gap_lint",
        format!("{}\n---\n{}", capture(), fx.render(&diagnostics))
    );
}

#[test]
fn zeros_are_gaps_unless_kept_and_only_then_the_default_falls_back_to_presence() {
    let mut fx = Fixture::new();
    let skeleton = fx.skeleton(
        Axis::Y,
        vec![("root", None, fx.m("K")), ("tip", Some(0), fx.m("M"))],
    );
    let text = trc(
        "mm",
        &["K", "M"],
        &[
            (1, 0.0, vec![Some([1.0, 2.0, 3.0]), None]),
            (2, 0.01, vec![Some([1.0, 2.0, 3.0]), Some([0.0, 0.0, 0.0])]),
        ],
    );
    // Zeros are a gap: no frame has `M`, and the note says how it is written.
    let (posed, diagnostics) = fx.run(
        &skeleton,
        "cap.trc",
        &text,
        &options(PoseChoice::FirstComplete),
    );
    assert!(posed.is_none());
    let codes: Vec<&str> = diagnostics.iter().map(|d| d.code.id).collect();
    assert_eq!(codes, ["E0405"]);
    let gaps = fx.render(&diagnostics);
    assert!(
        gaps.contains("`M` is missing in both frames (written as empty cells (1 frame) and 0, 0, 0 (1 frame))"),
        "{gaps}"
    );
    // `--keep-zeros`: frame 2 is usable, with the origin warning.
    let (posed, diagnostics) = fx.run_with(
        &skeleton,
        "cap.trc",
        &text,
        &options(PoseChoice::FirstComplete),
        true,
    );
    assert_eq!(frame_of(&posed.expect("posed")), (2, Chosen::FirstPresent));
    let codes: Vec<&str> = diagnostics.iter().map(|d| d.code.id).collect();
    assert_eq!(codes, ["W0402", "W0403"]);
    insta::assert_snapshot!(
        "marker_at_origin",
        format!("{text}\n---\n{gaps}\n---\n{}", fx.render(&diagnostics))
    );
}

#[test]
fn no_complete_frame() {
    let mut fx = Fixture::new();
    let skeleton = fx.skeleton(
        Axis::Y,
        vec![("root", None, fx.m("K")), ("tip", Some(0), fx.m("M"))],
    );
    let text = trc(
        "mm",
        &["K", "M"],
        &[
            (1, 0.0, vec![Some([1.0, 2.0, 3.0]), None]),
            (2, 0.01, vec![None, Some([1.0, 1.0, 1.0])]),
        ],
    );
    let (posed, diagnostics) = fx.run(
        &skeleton,
        "cap.trc",
        &text,
        &options(PoseChoice::FirstComplete),
    );
    assert!(posed.is_none());
    insta::assert_snapshot!(
        "no_complete_frame",
        format!("{text}\n---\n{}", fx.render(&diagnostics))
    );
}

#[test]
fn frame_as_written() {
    let (_, posed, _) = run(PoseChoice::Frame(5));
    let posed = posed.expect("posed");
    assert_eq!(frame_of(&posed), (5, Chosen::Requested));
    assert_close(position(&posed, "tip"), [5.0, 50.0, 1.0]);
}

#[test]
fn frame_out_of_range_names_the_range() {
    let (fx, posed, diagnostics) = run(PoseChoice::Frame(99));
    assert!(posed.is_none());
    insta::assert_snapshot!("frame_out_of_range", fx.render(&diagnostics));
}

#[test]
fn missing_in_the_chosen_frame_names_the_nearest_frames() {
    let (fx, posed, diagnostics) = run(PoseChoice::Frame(1));
    assert!(posed.is_none());
    let rendered = fx.render(&diagnostics);
    assert!(rendered.contains("present first in frame 3"), "{rendered}");
    // Frame 2 has `M` at (0, 0, 0): a gap, and the label says so.
    let (at_origin, posed, origin_diagnostics) = run(PoseChoice::Frame(2));
    assert!(posed.is_none());
    let origin_rendered = at_origin.render(&origin_diagnostics);
    assert!(origin_rendered.contains("E0402"), "{origin_rendered}");
    assert!(
        origin_rendered.contains("missing in frame 2 (time 0.01 s), written as 0, 0, 0"),
        "{origin_rendered}"
    );
    assert!(!origin_rendered.contains("W0403"), "{origin_rendered}");
    insta::assert_snapshot!(
        "missing_in_frame",
        format!("{}\n---\n{rendered}", capture())
    );
}

#[test]
fn time_takes_the_nearest_row() {
    for (t, expected) in [(0.031, 4), (0.034, 4), (0.036, 5), (0.0, 1), (0.052, 6)] {
        let (_, posed, diagnostics) = run(PoseChoice::Time(t));
        match posed {
            Some(posed) => assert_eq!(
                frame_of(&posed),
                (expected, Chosen::NearestTo(t)),
                "t = {t}"
            ),
            // Frame 1 has `M` empty: an error, but on the right frame.
            None => {
                assert_eq!(expected, 1);
                assert_eq!(diagnostics.last().map(|d| d.code.id), Some("E0402"));
                assert!(diagnostics.iter().any(|d| d.message.contains("frame 1 ")));
            }
        }
    }
}

#[test]
fn time_out_of_range() {
    let (fx, posed, diagnostics) = run(PoseChoice::Time(7.5));
    assert!(posed.is_none());
    insta::assert_snapshot!("time_out_of_range", fx.render(&diagnostics));
    let (_, posed, _) = run(PoseChoice::Time(-1.0));
    assert!(posed.is_none());
}

#[test]
fn mean_skips_missing_cells_and_zeros() {
    let (_, posed, _) = run(PoseChoice::Mean { first: 1, last: 5 });
    let posed = posed.expect("posed");
    assert_eq!(
        posed.pose,
        Pose::Mean {
            first: 1,
            last: 5,
            frames: 5
        }
    );
    // `M` is counted in frames 3, 4 and 5 only.
    assert_close(position(&posed, "tip"), [4.0, 40.0, 1.0]);
    assert_close(position(&posed, "root"), [1.0, 2.0, 3.0]);
}

#[test]
fn mean_out_of_range_and_empty() {
    for (first, last) in [(0, 3), (4, 7), (5, 2)] {
        let (fx, posed, diagnostics) = run(PoseChoice::Mean { first, last });
        assert!(posed.is_none());
        assert_eq!(diagnostics.len(), 1, "{}", fx.render(&diagnostics));
        assert_eq!(diagnostics[0].code.id, "E0403");
    }
    let (fx, _, diagnostics) = run(PoseChoice::Mean { first: 4, last: 7 });
    insta::assert_snapshot!("mean_out_of_range", fx.render(&diagnostics));
    // Frames 1..2 have no usable `M` at all.
    let (fx, posed, diagnostics) = run(PoseChoice::Mean { first: 1, last: 2 });
    assert!(posed.is_none());
    insta::assert_snapshot!("mean_missing", fx.render(&diagnostics));
}

#[test]
fn degenerate_collinear() {
    let mut fx = Fixture::new();
    let skeleton = fx.skeleton(
        Axis::Y,
        vec![(
            "root",
            None,
            fx.collinear(fx.m("A"), fx.m("B"), Height::Length(fx.mm(5.0))),
        )],
    );
    let text = trc(
        "mm",
        &["A", "B"],
        &[(
            1,
            0.0,
            vec![Some([0.0, 10.0, 1.0]), Some([100.0, 10.0, 1.0])],
        )],
    );
    let (posed, diagnostics) = fx.run(
        &skeleton,
        "cap.trc",
        &text,
        &options(PoseChoice::FirstComplete),
    );
    assert!(posed.is_none());
    insta::assert_snapshot!(
        "degenerate_collinear",
        format!("{text}\n---\n{}", fx.render(&diagnostics))
    );
}

#[test]
fn zero_length_bone_and_allow() {
    let mut fx = Fixture::new();
    let mut skeleton = fx.skeleton(
        Axis::Y,
        vec![("root", None, fx.m("K")), ("tip", Some(0), fx.m("K"))],
    );
    let text = trc("mm", &["K"], &[(1, 0.0, vec![Some([1.0, 2.0, 3.0])])]);
    let (posed, diagnostics) = fx.run(
        &skeleton,
        "cap.trc",
        &text,
        &options(PoseChoice::FirstComplete),
    );
    assert!(posed.is_some());
    let codes: Vec<&str> = diagnostics.iter().map(|d| d.code.id).collect();
    assert_eq!(codes, ["W0401"]);
    skeleton.allowed_lints.push("zero_length_bone".into());
    let (_, diagnostics) = fx.run(
        &skeleton,
        "cap.trc",
        &text,
        &options(PoseChoice::FirstComplete),
    );
    assert!(diagnostics.is_empty());
}

#[test]
fn non_finite_result() {
    let mut fx = Fixture::new();
    let skeleton = fx.skeleton(
        Axis::Y,
        vec![("root", None, fx.avg(vec![fx.m("A"), fx.m("B")]))],
    );
    let text = trc(
        "mm",
        &["A", "B"],
        &[(
            1,
            0.0,
            vec![Some([1e308, 0.0, 1.0]), Some([1.7e308, 0.0, 1.0])],
        )],
    );
    let (posed, diagnostics) = fx.run(
        &skeleton,
        "cap.trc",
        &text,
        &options(PoseChoice::FirstComplete),
    );
    assert!(posed.is_none());
    assert_eq!(
        diagnostics.iter().map(|d| d.code.id).collect::<Vec<_>>(),
        ["E0406"]
    );
}

#[test]
fn marker_not_in_capture_suggests_close_names() {
    let mut fx = Fixture::new();
    let skeleton = fx.skeleton(
        Axis::Y,
        vec![
            ("root", None, fx.m("LWRA")),
            // Covered by its fallback: not an error.
            ("tip", Some(0), fx.or_else(fx.m("NOPE"), fx.m("LWRB"))),
        ],
    );
    let text = trc(
        "mm",
        &["LWRB", "lwra"],
        &[(1, 0.0, vec![Some([1.0, 2.0, 3.0]), None])],
    );
    let (posed, diagnostics) = fx.run(
        &skeleton,
        "cap.trc",
        &text,
        &options(PoseChoice::FirstComplete),
    );
    assert!(posed.is_none());
    assert_eq!(diagnostics.len(), 1);
    assert_eq!(diagnostics[0].help.as_deref(), Some("did you mean `lwra`?"));
    insta::assert_snapshot!("marker_not_in_capture", fx.render(&diagnostics));
}
