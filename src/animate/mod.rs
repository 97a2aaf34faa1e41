//! The animate stage: rule positions per frame in, rest frames and
//! rotations out, so that a skeleton with bones of fixed length moves with
//! the capture (`skelc build --animate`; normative spec: the design note
//! "Animation: from markers to a moving skeleton").
//!
//! Steps, each a module: [`Rig`] says, per joint, which point it aims at
//! and which it turns its Y axis toward (today always the defaults: the
//! first child, the second child; an explicit `orient` point plugs in as a
//! [`Target::Point`] evaluated beside the joints); [`rest`] builds the rest
//! frames `R_j` and bone offsets `O_j` from the rest pose; a
//! [`motion::Solver`] takes the rule positions of the animated frames one
//! at a time and hands each finished frame (world frames `W_j(t)` with the
//! swing-only and degenerate fallbacks, gaps interpolated, forward
//! kinematics) to a consumer as soon as it can, holding only a gap's
//! frames; [`motion::Poser`] adds the Euler angles with
//! continuity. Everything is in Maya's scene space. [`checks`] turns the
//! plain problems of these steps into diagnostics.

pub mod checks;
pub mod math;
pub mod motion;
pub mod rest;
pub mod stages;
pub mod write_behind;

use crate::resolve::ir;

/// A point a joint orients toward.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// Another joint's rule position (index into the skeleton's joints).
    Joint(usize),
    /// An `orient` expression, by index into [`Rig::points`]: evaluated
    /// every frame beside the joints.
    Point(usize),
}

/// A joint's `orient` statement: explicit aim and up points, `None` where
/// the default applies (the IR's [`ir::Orient`], each joint's `orient`).
pub use crate::resolve::ir::Orient;

/// Where a joint's up direction comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Up {
    /// `orient up = ...`: on the aim line in the rest pose is an error.
    Explicit(Target),
    /// The second child: on the aim line in the rest pose demotes the
    /// joint to swing only, with a warning.
    Default(Target),
    /// None: swing only in the frames, a world or parent axis at rest.
    None,
}

/// How every joint orients: the skeleton's tree with its aim and up
/// points.
#[derive(Debug, Clone, PartialEq)]
pub struct Rig {
    /// Per joint (the skeleton's order: parents first), its parent.
    pub parents: Vec<Option<usize>>,
    pub aims: Vec<Option<Target>>,
    pub ups: Vec<Up>,
    /// The explicit `orient` points that are not plain joints, evaluated
    /// every frame like rules.
    pub points: Vec<ir::Point>,
}

impl Rig {
    /// The rig of `skeleton` with one [`Orient`] per joint (missing
    /// entries are the defaults).
    pub fn new(skeleton: &ir::Skeleton, orients: &[Orient]) -> Rig {
        let mut points = Vec::new();
        let mut target = |p: &ir::Point| match p {
            ir::Point::Joint { joint, .. } => Target::Joint(joint.index()),
            other => {
                points.push(other.clone());
                Target::Point(points.len() - 1)
            }
        };
        let mut aims = Vec::with_capacity(skeleton.joints.len());
        let mut ups = Vec::with_capacity(skeleton.joints.len());
        for (index, joint) in skeleton.joints.iter().enumerate() {
            let orient = orients.get(index).cloned().unwrap_or_default();
            let aim = match &orient.aim {
                Some(p) => Some(target(p)),
                None => joint.children.first().map(|c| Target::Joint(c.index())),
            };
            let up = match &orient.up {
                Some(p) => Up::Explicit(target(p)),
                None => match joint.children.get(1) {
                    Some(c) => Up::Default(Target::Joint(c.index())),
                    None => Up::None,
                },
            };
            aims.push(aim);
            // Without an aim there is nothing to turn about.
            ups.push(if aim.is_some() { up } else { Up::None });
        }
        Rig {
            parents: skeleton
                .joints
                .iter()
                .map(|j| j.parent.map(|p| p.index()))
                .collect(),
            aims,
            ups,
            points,
        }
    }

    pub fn len(&self) -> usize {
        self.parents.len()
    }

    pub fn is_empty(&self) -> bool {
        self.parents.is_empty()
    }
}
