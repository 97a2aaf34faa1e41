//! Every frame's rule positions, for the animate stage: the rules compiled
//! once, then one frame after another evaluated into Maya's scene space.
//! Besides the joints, extra points (an `orient` statement's aim and up
//! expressions) are evaluated after them and may use them.

use std::collections::HashMap;

use glam::DVec3;

use super::params::UsedParam;
use super::rules::{Compiler, Evaluator, Failure, Rule};
use super::SceneSpace;
use crate::capture::{Frame, TrcHeader};
use crate::resolve::ir;

/// The compiled rules of a skeleton and its extra points.
#[derive(Debug)]
pub struct FrameEvaluator {
    joints: Vec<Rule>,
    points: Vec<Rule>,
    eval_order: Vec<usize>,
    /// The capture column of each slot: the only markers it reads.
    columns: Vec<usize>,
    cells: Vec<Option<DVec3>>,
    capture_positions: Vec<Option<DVec3>>,
    up: usize,
    space: SceneSpace,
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
        FrameEvaluator {
            joints: skeleton
                .joints
                .iter()
                .map(|j| compiler.point(&j.rule))
                .collect(),
            points: points.iter().map(|p| compiler.point(p)).collect(),
            eval_order: skeleton.eval_order.iter().map(|j| j.index()).collect(),
            cells: vec![None; columns.len()],
            columns,
            capture_positions: vec![None; skeleton.joints.len()],
            up: space.capture_up.index(),
            space,
        }
    }

    /// The markers (header indices) its rules read: a reader need convert
    /// no others.
    pub fn markers(&self) -> &[usize] {
        &self.columns
    }

    /// Evaluates `frame` into `out`.
    pub fn evaluate(&mut self, frame: &Frame, out: &mut Evaluated) {
        for (cell, &column) in self.cells.iter_mut().zip(&self.columns) {
            *cell = frame
                .positions
                .get(column)
                .copied()
                .flatten()
                .filter(|p| p.is_finite());
        }
        self.capture_positions.iter_mut().for_each(|p| *p = None);
        for &j in &self.eval_order {
            let Some(rule) = self.joints.get(j) else {
                continue;
            };
            let evaluator = Evaluator {
                cells: &self.cells,
                joints: &self.capture_positions,
                up: self.up,
            };
            let value = finite(evaluator.point(rule));
            if let Some(slot) = self.capture_positions.get_mut(j) {
                *slot = value;
            }
        }
        let evaluator = Evaluator {
            cells: &self.cells,
            joints: &self.capture_positions,
            up: self.up,
        };
        out.points.clear();
        out.points.extend(
            self.points
                .iter()
                .map(|rule| finite(evaluator.point(rule)).map(|p| self.space.to_scene(p))),
        );
        out.joints.clear();
        out.joints.extend(
            self.capture_positions
                .iter()
                .map(|p| p.map(|p| self.space.to_scene(p)).filter(|p| p.is_finite())),
        );
    }
}

fn finite(result: Result<DVec3, Failure>) -> Option<DVec3> {
    result.ok().filter(|p| p.is_finite())
}
