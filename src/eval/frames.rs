//! Every frame's rule positions, for the animate stage: the rules compiled
//! once, then one frame after another evaluated into Maya's scene space.
//! Besides the joints, extra points (an `orient` statement's aim and up
//! expressions) are evaluated after them and may use them.

use std::collections::HashMap;

use glam::DVec3;

use super::params::UsedParam;
use super::program::{Builder, Program, Vec3, LANES};
use super::rules::Compiler;
use super::{SceneMap, SceneSpace};
use crate::capture::{Frame, TrcHeader};
use crate::resolve::ir;

/// The compiled rules of a skeleton and its extra points.
#[derive(Debug)]
pub struct FrameEvaluator {
    program: Program,
    /// The register of each joint's value (`None`: not evaluated).
    joints: Vec<Option<Vec3>>,
    points: Vec<Vec3>,
    /// The capture column of each slot: the only markers it reads.
    columns: Vec<usize>,
    scene: SceneMap,
}

/// One frame's rule positions in scene space: `None` where a rule cannot
/// be evaluated (a marker missing and no `else` left, a degenerate
/// `collinear`, a value that is not finite).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Evaluated {
    pub joints: Vec<Option<DVec3>>,
    pub points: Vec<Option<DVec3>>,
}

impl FrameEvaluator {
    /// Compiles the rules of `skeleton` and the `points` for the capture
    /// of `header`, with the parameter values the rest pose used (a
    /// default is evaluated once, on the rest pose, not per frame).
    /// Along the vertical axis `space` says (the one the rest
    /// pose settled, which `up = auto` or `--capture-up` may have changed).
    pub fn new(
        skeleton: &ir::Skeleton,
        points: &[ir::Point],
        header: &TrcHeader,
        space: SceneSpace,
        params: &[UsedParam],
    ) -> FrameEvaluator {
        let mut slots: HashMap<String, usize> = HashMap::new();
        let mut columns = Vec::new();
        let mut add = |p: &ir::Point| {
            let ir::Point::Marker { name, .. } = p else {
                return;
            };
            if slots.contains_key(name) {
                return;
            }
            if let Some(column) = header.marker_index(name) {
                slots.insert(name.to_string(), columns.len());
                columns.push(column);
            }
        };
        for rule in skeleton.joints.iter().map(|j| &j.rule).chain(points) {
            rule.visit(&mut add);
        }
        for l in &skeleton.lets {
            l.value.visit_points(&mut add);
        }
        let values: Vec<f64> = (0..skeleton.params.len())
            .map(|i| params.get(i).map_or(f64::NAN, |p| p.value))
            .collect();
        let compiler = Compiler {
            slots: &slots,
            per_mm: 1.0 / header.units.in_mm(),
            up: space.capture_up.index(),
            lets: &skeleton.lets,
            params: &values,
        };
        // Joints in evaluation order, so that a rule finds the joints it
        // uses compiled; then the extra points, which may use any joint.
        let mut builder = Builder::new(
            skeleton.joints.len(),
            columns.len(),
            space.capture_up.index(),
        );
        let mut joints = vec![None; skeleton.joints.len()];
        for &id in &skeleton.eval_order {
            let (Some(joint), Some(slot)) =
                (skeleton.joints.get(id.index()), joints.get_mut(id.index()))
            else {
                continue;
            };
            *slot = Some(builder.joint(id.index(), &compiler.point(&joint.rule)));
        }
        let points = points
            .iter()
            .map(|p| builder.point(&compiler.point(p)))
            .collect();
        FrameEvaluator {
            program: builder.finish(),
            joints,
            points,
            columns,
            scene: space.map(),
        }
    }

    /// The markers (header indices) its rules read: a reader need convert
    /// no others.
    pub fn markers(&self) -> &[usize] {
        &self.columns
    }

    /// Evaluates `frame` into `out`.
    pub fn evaluate(&mut self, frame: &Frame, out: &mut Evaluated) {
        self.evaluate_frames(
            std::slice::from_ref(frame),
            std::slice::from_mut(out),
            |_| true,
        );
    }

    /// Evaluates each frame of `frames` that `wanted` takes into the
    /// `Evaluated` at its index in `outs` (the others are left as they
    /// are), [`LANES`] frames to a run of the program.
    pub fn evaluate_frames(
        &mut self,
        frames: &[Frame],
        outs: &mut [Evaluated],
        wanted: impl Fn(&Frame) -> bool,
    ) {
        let mut chosen = [0usize; LANES];
        let mut taken = frames
            .iter()
            .enumerate()
            .take(outs.len())
            .filter(|(_, f)| wanted(f))
            .map(|(i, _)| i)
            .peekable();
        while taken.peek().is_some() {
            let mut lanes = 0;
            for (slot, index) in chosen.iter_mut().zip(taken.by_ref()) {
                *slot = index;
                lanes += 1;
            }
            for (lane, &index) in chosen.iter().take(lanes).enumerate() {
                let positions = &frames[index].positions;
                for (slot, &column) in self.columns.iter().enumerate() {
                    let position = positions.get(column).copied().flatten();
                    self.program
                        .set_marker(slot, lane, position.filter(|p| p.is_finite()));
                }
            }
            self.program.run(lanes);
            for (lane, &index) in chosen.iter().take(lanes).enumerate() {
                self.write(lane, &mut outs[index]);
            }
        }
    }

    /// Lane `lane` of the last run into `out`, in scene space.
    fn write(&self, lane: usize, out: &mut Evaluated) {
        let (program, scene) = (&self.program, &self.scene);
        out.points.clear();
        out.points.extend(
            self.points
                .iter()
                .map(|&r| program.value(r, lane).map(|p| scene.to_scene(p))),
        );
        out.joints.clear();
        out.joints.extend(self.joints.iter().map(|r| {
            r.and_then(|r| program.value(r, lane))
                .map(|p| scene.to_scene(p))
                .filter(|p| p.is_finite())
        }));
    }
}
