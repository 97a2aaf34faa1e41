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

/// Every bone's rule length over the frames of a motion, for
/// `--rest-lengths median` (markerless captures, whose static frames are
/// noisy). It holds one length per bone and frame: unlike the motion pass,
/// it grows with the frames.
#[derive(Debug, Clone, PartialEq)]
pub struct BoneLengths {
    parents: Vec<Option<usize>>,
    /// Per joint, the lengths of the bone from its parent.
    lengths: Vec<Vec<f64>>,
}

impl BoneLengths {
    pub fn new(parents: &[Option<usize>]) -> BoneLengths {
        BoneLengths {
            parents: parents.to_vec(),
            lengths: vec![Vec::new(); parents.len()],
        }
    }

    /// Adds a frame's rule positions (None where a joint cannot be
    /// evaluated there: its bones are left out of that frame).
    pub fn add(&mut self, positions: &[Option<DVec3>]) {
        for (joint, parent) in self.parents.iter().enumerate() {
            let ends = parent
                .and_then(|p| Some((positions.get(p).copied()??, positions.get(joint).copied()??)));
            if let (Some((from, to)), Some(lengths)) = (ends, self.lengths.get_mut(joint)) {
                let length = from.distance(to);
                if length.is_finite() {
                    lengths.push(length);
                }
            }
        }
    }

    /// Each bone's median length (the mean of the two middle ones for an
    /// even count); None for the root and for a bone never evaluated.
    pub fn medians(&self) -> Vec<Option<f64>> {
        self.lengths
            .iter()
            .map(|lengths| {
                let mut sorted = lengths.clone();
                sorted.sort_by(f64::total_cmp);
                let n = sorted.len();
                match n {
                    0 => None,
                    _ if n % 2 == 1 => sorted.get(n / 2).copied(),
                    _ => Some((sorted[n / 2 - 1] + sorted[n / 2]) / 2.0),
                }
            })
            .collect()
    }
}

/// The rest pose with each bone given `lengths` (None: its own), its
/// direction kept: joints in pre-order, every parent before its children.
/// Returns each joint's new position.
pub fn with_lengths(
    positions: &[DVec3],
    parents: &[Option<usize>],
    lengths: &[Option<f64>],
) -> Vec<DVec3> {
    let mut out = positions.to_vec();
    for joint in 0..positions.len() {
        let Some(parent) = parents.get(joint).copied().flatten() else {
            continue;
        };
        let bone = positions[joint] - positions[parent];
        let length = lengths.get(joint).copied().flatten();
        let bone = match (length, bone.try_normalize()) {
            (Some(length), Some(direction)) => direction * length,
            _ => bone,
        };
        out[joint] = out[parent] + bone;
    }
    out
}

#[cfg(test)]
mod length_tests {
    use super::*;

    #[test]
    fn medians_of_odd_and_even_counts() {
        let mut lengths = BoneLengths::new(&[None, Some(0), Some(1)]);
        let at = |y: f64, z: f64| {
            vec![
                Some(DVec3::ZERO),
                Some(DVec3::Y * y),
                Some(DVec3::Y * y + DVec3::Z * z),
            ]
        };
        lengths.add(&at(1.0, 4.0));
        lengths.add(&at(3.0, 1.0));
        lengths.add(&at(2.0, 2.0));
        let mut gap = at(10.0, 3.0);
        gap[2] = None;
        lengths.add(&gap);
        // Bone 1: 1, 3, 2, 10 -> (2 + 3) / 2; bone 2: 4, 1, 2 -> 2.
        assert_eq!(lengths.medians(), [None, Some(2.5), Some(2.0)]);
    }

    #[test]
    fn new_lengths_keep_the_directions() {
        let positions = [
            DVec3::ZERO,
            DVec3::new(0.0, 2.0, 0.0),
            DVec3::new(3.0, 2.0, 0.0),
        ];
        let moved = with_lengths(
            &positions,
            &[None, Some(0), Some(1)],
            &[None, Some(1.0), Some(6.0)],
        );
        assert_eq!(
            moved,
            [
                DVec3::ZERO,
                DVec3::new(0.0, 1.0, 0.0),
                DVec3::new(6.0, 1.0, 0.0)
            ]
        );
    }
}
