//! Hand-built skeletons and captures for the eval and emit tests, so that
//! they exercise the stage without the front end.
#![allow(dead_code)]

use skelc::capture::TrcReader;
use skelc::diagnostics::Diagnostic;
use skelc::eval::{self, Options, PosedSkeleton};
use skelc::resolve::ir::{Height, Joint, JointId, Length, Point, Skeleton};
use skelc::source::{FileId, SourceMap, Span};
use skelc::syntax::ast::Axis;

pub struct Fixture {
    pub sources: SourceMap,
    pub file: FileId,
}

impl Fixture {
    pub fn new() -> Fixture {
        let mut sources = SourceMap::new();
        let file = sources.add("test.skel", "skeleton test { }\n");
        Fixture { sources, file }
    }

    pub fn span(&self) -> Span {
        Span::new(self.file, 9..13)
    }

    pub fn m(&self, name: &str) -> Point {
        Point::Marker {
            name: name.into(),
            span: self.span(),
        }
    }

    pub fn j(&self, index: u32) -> Point {
        Point::Joint {
            joint: JointId(index),
            span: self.span(),
        }
    }

    pub fn mm(&self, millimetres: f64) -> Length {
        Length::Literal {
            millimetres,
            span: self.span(),
        }
    }

    pub fn component(&self, point: Point, axis: Axis) -> Length {
        Length::Component {
            point: Box::new(point),
            axis,
            span: self.span(),
        }
    }

    pub fn avg(&self, points: Vec<Point>) -> Point {
        Point::Avg {
            points,
            span: self.span(),
        }
    }

    pub fn collinear(&self, a: Point, b: Point, at: Height) -> Point {
        Point::Collinear {
            a: Box::new(a),
            b: Box::new(b),
            at,
            span: self.span(),
        }
    }

    pub fn lerp(&self, a: Point, b: Point, t: f64) -> Point {
        Point::Lerp {
            a: Box::new(a),
            b: Box::new(b),
            t: skelc::resolve::ir::Number::Literal {
                value: t,
                span: self.span(),
            },
            span: self.span(),
        }
    }

    pub fn or_else(&self, first: Point, fallback: Point) -> Point {
        Point::Else {
            first: Box::new(first),
            fallback: Box::new(fallback),
            span: self.span(),
        }
    }

    /// A skeleton from (name, parent, rule) in depth-first order; the
    /// evaluation order puts every joint after the joints its rule uses.
    pub fn skeleton(&self, up: Axis, joints: Vec<(&str, Option<u32>, Point)>) -> Skeleton {
        let mut built: Vec<Joint> = joints
            .into_iter()
            .map(|(name, parent, rule)| Joint {
                name: name.into(),
                name_span: self.span(),
                parent: parent.map(JointId),
                children: Vec::new(),
                rule,
                docs: Vec::new(),
                orient: Default::default(),
            })
            .collect();
        for i in 0..built.len() {
            if let Some(p) = built[i].parent {
                built[p.index()].children.push(JointId(i as u32));
            }
        }
        let mut order = Vec::new();
        fn visit(i: usize, joints: &[Joint], order: &mut Vec<JointId>) {
            if order.contains(&JointId(i as u32)) {
                return;
            }
            let mut deps = Vec::new();
            joints[i].rule.visit_joints(&mut |j, _| deps.push(j));
            for d in deps {
                visit(d.index(), joints, order);
            }
            order.push(JointId(i as u32));
        }
        for i in 0..built.len() {
            visit(i, &built, &mut order);
        }
        Skeleton {
            name: "test".into(),
            name_span: self.span(),
            docs: Vec::new(),
            up,
            up_auto: false,
            up_span: None,
            markerset: None,
            joints: built,
            order: order
                .iter()
                .map(|&j| skelc::resolve::ir::Step::Joint(j))
                .collect(),
            eval_order: order,
            allowed_lints: Vec::new(),
            params: Vec::new(),
            lets: Vec::new(),
        }
    }

    /// Evaluates `skeleton` on the TRC text.
    pub fn run(
        &mut self,
        skeleton: &Skeleton,
        trc_name: &str,
        trc: &str,
        options: &Options,
    ) -> (Option<PosedSkeleton>, Vec<Diagnostic>) {
        self.run_with(skeleton, trc_name, trc, options, false)
    }

    /// [`Fixture::run`], reading exact (0, 0, 0) triples as data when
    /// `keep_zeros` is set (`--keep-zeros`).
    pub fn run_with(
        &mut self,
        skeleton: &Skeleton,
        trc_name: &str,
        trc: &str,
        options: &Options,
        keep_zeros: bool,
    ) -> (Option<PosedSkeleton>, Vec<Diagnostic>) {
        let (reader, warnings) = TrcReader::open(trc_name, trc.as_bytes(), &mut self.sources)
            .unwrap_or_else(|d| panic!("the test capture does not open: {d:?}"));
        assert!(warnings.is_empty(), "{warnings:?}");
        let reader = reader.keep_zeros(keep_zeros);
        let params = eval::params::ParamValues::defaults(skeleton.params.len());
        eval::evaluate(skeleton, reader, &mut self.sources, options, &params)
    }

    pub fn render(&self, diagnostics: &[Diagnostic]) -> String {
        diagnostics
            .iter()
            .map(|d| skelc::diagnostics::render::human(d, &self.sources, false))
            .collect()
    }
}

/// One data row: Frame#, Time, cells (`None`: empty).
pub type Row = (i64, f64, Vec<Option<[f64; 3]>>);

/// A TRC capture: `rows` are (frame, time, cells), a cell `None` is empty.
pub fn trc(units: &str, markers: &[&str], rows: &[Row]) -> String {
    let mut out = String::new();
    out.push_str("PathFileType\t4\t(X/Y/Z)\ttest.trc\n");
    out.push_str("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n");
    out.push_str(&format!(
        "100\t100\t{}\t{}\t{units}\t100\t1\t{}\n",
        rows.len(),
        markers.len(),
        rows.len()
    ));
    out.push_str("Frame#\tTime");
    for m in markers {
        out.push_str(&format!("\t{m}\t\t"));
    }
    out.push_str("\n\t");
    for i in 1..=markers.len() {
        out.push_str(&format!("\tX{i}\tY{i}\tZ{i}"));
    }
    out.push_str("\n\n");
    for (frame, time, cells) in rows {
        out.push_str(&format!("{frame}\t{time}"));
        for cell in cells {
            match cell {
                Some([x, y, z]) => out.push_str(&format!("\t{x}\t{y}\t{z}")),
                None => out.push_str("\t\t\t"),
            }
        }
        out.push('\n');
    }
    out
}

/// The position of the joint named `name`.
pub fn position(posed: &PosedSkeleton, name: &str) -> [f64; 3] {
    let joint = posed
        .joints
        .iter()
        .find(|j| j.name == name)
        .unwrap_or_else(|| panic!("no joint `{name}`"));
    joint.position.to_array()
}

pub fn assert_close(actual: [f64; 3], expected: [f64; 3]) {
    for (a, e) in actual.iter().zip(expected) {
        assert!((a - e).abs() < 1e-9, "{actual:?} != {expected:?}");
    }
}

/// The rule trees' values of one frame, as the animate pass computed them
/// before it had a program: each joint in evaluation order from the
/// joints before it, then the extra points; into scene space.
pub fn by_rule_trees(
    skeleton: &skelc::resolve::ir::Skeleton,
    points: &[skelc::resolve::ir::Point],
    header: &skelc::capture::TrcHeader,
    evaluator: &skelc::eval::frames::FrameEvaluator,
    space: skelc::eval::SceneSpace,
    params: &[skelc::eval::params::UsedParam],
    frame: &skelc::capture::Frame,
) -> skelc::eval::frames::Evaluated {
    let slots: std::collections::HashMap<String, usize> = evaluator
        .markers()
        .iter()
        .enumerate()
        .map(|(slot, &column)| (header.markers[column].name.clone(), slot))
        .collect();
    let cells: Vec<Option<glam::DVec3>> = evaluator
        .markers()
        .iter()
        .map(|&column| frame.positions[column].filter(|p| p.is_finite()))
        .collect();
    let values: Vec<f64> = (0..skeleton.params.len())
        .map(|i| params.get(i).map_or(f64::NAN, |p| p.value))
        .collect();
    let up = space.capture_up.index();
    let compiler = skelc::eval::rules::Compiler {
        slots: &slots,
        per_mm: 1.0 / header.units.in_mm(),
        up,
        lets: &skeleton.lets,
        params: &values,
    };
    let mut positions = vec![None; skeleton.joints.len()];
    for id in &skeleton.eval_order {
        let rule = compiler.point(&skeleton.joints[id.index()].rule);
        let value = skelc::eval::rules::Evaluator {
            cells: &cells,
            joints: &positions,
            up,
        }
        .point(&rule);
        positions[id.index()] = value.ok().filter(|p| p.is_finite());
    }
    let tree = skelc::eval::rules::Evaluator {
        cells: &cells,
        joints: &positions,
        up,
    };
    skelc::eval::frames::Evaluated {
        joints: positions
            .iter()
            .map(|p| p.map(|p| space.to_scene(p)).filter(|p| p.is_finite()))
            .collect(),
        points: points
            .iter()
            .map(|p| {
                let value = tree.point(&compiler.point(p)).ok();
                value.filter(|p| p.is_finite()).map(|p| space.to_scene(p))
            })
            .collect(),
    }
}

/// The bits of each value, so that -0.0 and 0.0 differ too.
pub fn bits(values: &[Option<glam::DVec3>]) -> Vec<Option<[u64; 3]>> {
    values
        .iter()
        .map(|v| v.map(|p| p.to_array().map(f64::to_bits)))
        .collect()
}

/// The extra points the program comparisons evaluate after the joints:
/// each joint's rule again and its `orient` points.
pub fn rules_and_orient_points(
    skeleton: &skelc::resolve::ir::Skeleton,
) -> Vec<skelc::resolve::ir::Point> {
    skeleton
        .joints
        .iter()
        .flat_map(|j| std::iter::once(&j.rule).chain(j.orient.points()))
        .cloned()
        .collect()
}
