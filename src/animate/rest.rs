//! The rest frames `R_j` and bone offsets `O_j`, from the rest pose.

use glam::{DMat3, DVec3};

use super::math::{direction, frame_from};
use super::{Rig, Target, Up};

/// The rest pose as orientation sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Rest {
    /// `P⁰_j`, in scene space.
    pub positions: Vec<DVec3>,
    /// `R_j`: columns X, Y, Z.
    pub frames: Vec<DMat3>,
    /// `O_j = R_parent^T (P⁰_j - P⁰_parent)` (the root: zero).
    pub offsets: Vec<DVec3>,
    /// The up point each joint uses in every frame: the rig's, or none
    /// where a default up lay on the aim line at rest (see `demoted`).
    pub ups: Vec<Option<Target>>,
    /// Joints whose default up point (the second child) lay within 1
    /// degree of the aim line at rest: swing only in every frame.
    pub demoted: Vec<usize>,
}

impl Rest {
    /// `JO_j = R_parent^T R_j`, Maya's jointOrient as a matrix.
    pub fn joint_orient(&self, rig: &Rig, joint: usize) -> DMat3 {
        let r = self.frames[joint];
        match rig.parents[joint] {
            Some(p) => self.frames[p].transpose() * r,
            None => r,
        }
    }
}

/// What makes a rest pose unusable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RestProblem {
    /// The joint and its aim point are closer than 1e-6 scene units.
    AimCoincides { joint: usize, target: Target },
    /// The explicit up point lies within 1 degree of the aim line.
    UpOnAimLine { joint: usize, target: Target },
}

/// Rest frames and offsets for `rig` in the rest pose `positions` (one
/// per joint) with `points` (one per [`Rig::points`]); `world_up` is
/// Maya's up axis in scene space.
pub fn rest(
    rig: &Rig,
    positions: &[DVec3],
    points: &[DVec3],
    world_up: DVec3,
) -> Result<Rest, Vec<RestProblem>> {
    let at = |t: Target| match t {
        Target::Joint(j) => positions.get(j).copied(),
        Target::Point(k) => points.get(k).copied(),
    };
    let n = rig.len();
    let mut frames = vec![DMat3::IDENTITY; n];
    let mut ups = vec![None; n];
    let mut demoted = Vec::new();
    let mut problems = Vec::new();
    for j in 0..n {
        let parent = rig.parents[j];
        let parent_frame = parent.map_or(DMat3::IDENTITY, |p| frames[p]);
        let p = positions.get(j).copied().unwrap_or(DVec3::ZERO);
        let Some(aim) = rig.aims[j] else {
            frames[j] = parent_frame;
            continue;
        };
        let Some(x) = at(aim).and_then(|a| direction(p, a)) else {
            problems.push(RestProblem::AimCoincides {
                joint: j,
                target: aim,
            });
            frames[j] = parent_frame;
            continue;
        };
        let given = match rig.ups[j] {
            Up::Explicit(t) => match at(t).and_then(|u| frame_from(x, u - p)) {
                Some(f) => Some((f, t)),
                None => {
                    problems.push(RestProblem::UpOnAimLine {
                        joint: j,
                        target: t,
                    });
                    None
                }
            },
            Up::Default(t) => match at(t).and_then(|u| frame_from(x, u - p)) {
                Some(f) => Some((f, t)),
                None => {
                    demoted.push(j);
                    None
                }
            },
            Up::None => None,
        };
        frames[j] = match given {
            Some((f, t)) => {
                ups[j] = Some(t);
                f
            }
            None => without_up(x, world_up, parent.map(|_| parent_frame.y_axis)),
        };
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    let offsets = (0..n)
        .map(|j| match rig.parents[j] {
            Some(p) => frames[p].transpose() * (positions[j] - positions[p]),
            None => DVec3::ZERO,
        })
        .collect();
    Ok(Rest {
        positions: positions.to_vec(),
        frames,
        offsets,
        ups,
        demoted,
    })
}

/// The rest frame of a joint without an up point: Maya's world up (what
/// `joint -oj xyz -sao yup` does), else the parent's rest Y, else (the
/// root) world Z. The last resort, world X, only serves an aim along
/// both of those.
fn without_up(x: DVec3, world_up: DVec3, parent_y: Option<DVec3>) -> DMat3 {
    [
        Some(world_up),
        Some(parent_y.unwrap_or(DVec3::Z)),
        Some(DVec3::Z),
        Some(DVec3::X),
    ]
    .into_iter()
    .flatten()
    .find_map(|u| frame_from(x, u))
    .unwrap_or(DMat3::IDENTITY)
}
