//! Where each joint of a model goes, in terms a capture can rebuild: the
//! joint centre's coordinates in the frame of three markers of one segment
//! ([`geometry::Frame`]), from the model file's own numbers. A centre is
//! rigid in its child segment (the origin of the joint's child frame), so
//! the child's markers are tried first; a joint that only turns (a pin, a
//! ball, a weld) keeps its centre fixed in the parent too, so the parent's
//! markers are tried next. A joint neither can frame is left to the
//! importer's fallback.

use glam::DVec3;

use super::geometry::{widest_triangle, Frame};
use super::{Marker, Model};

/// Which segment's markers frame a centre.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The joint's own segment (its child).
    Child,
    /// The parent segment: the joint only turns.
    Parent,
}

/// A joint centre as the `.skel` writes it: `local(frame, x = .., y = ..,
/// z = ..)` in the frame `frame(origin = A, x = B - A, y = C - A)` of three
/// markers.
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    /// The segment whose markers frame the centre.
    pub segment: usize,
    pub side: Side,
    /// The indices (in [`Model::markers`]) of A, B and C, in file order.
    pub markers: [usize; 3],
    /// The centre's coordinates along the frame's axes (mm).
    pub local: DVec3,
    /// What each parameter without a value adds to `local`, per mm of it
    /// (a Vicon template's `PRE-POSITION="0 0 -FemurLength"`), in the
    /// order first named.
    pub per_parameter: Vec<(String, DVec3)>,
}

/// The markers of each segment that a frame may use: the first definition
/// of each name, with a position, that `usable` accepts (a capture's
/// markers), in file order.
pub fn framing_markers(model: &Model, usable: &dyn Fn(&Marker) -> bool) -> Vec<Vec<usize>> {
    let mut on_segment = vec![Vec::new(); model.segments.len()];
    let mut seen = std::collections::HashSet::new();
    for (i, marker) in model.markers.iter().enumerate() {
        if !seen.insert(marker.name.as_str()) {
            continue;
        }
        let Some((segment, _)) = &marker.segment else {
            continue;
        };
        let Some(s) = model.segments.iter().position(|s| &s.name == segment) else {
            continue;
        };
        if marker.position.is_some() && usable(marker) {
            on_segment[s].push(i);
        }
    }
    on_segment
}

/// The placement of each segment's joint, where three of the usable
/// markers of its segment (else, for a joint that only turns, of its
/// parent) span a triangle.
pub fn placements(model: &Model, usable: &dyn Fn(&Marker) -> bool) -> Vec<Option<Placement>> {
    let on_segment = framing_markers(model, usable);
    let frames = segment_frames(model, &on_segment);
    let frame_of = |segment: usize| frames[segment];
    model
        .segments
        .iter()
        .enumerate()
        .map(|(i, segment)| {
            let joint = segment.joint.as_ref()?;
            let child = joint.in_child.and_then(|centre| {
                let (markers, frame) = frame_of(i)?;
                Some(Placement {
                    segment: i,
                    side: Side::Child,
                    markers,
                    local: frame.local(centre),
                    per_parameter: Vec::new(),
                })
            });
            child.or_else(|| {
                let parent = segment.parent?;
                let (centre, unknowns) = match (joint.in_parent, &joint.in_parent_unknown) {
                    (Some(centre), _) => (centre, &[][..]),
                    (None, Some((known, unknowns))) => (*known, &unknowns[..]),
                    (None, None) => return None,
                };
                let (markers, frame) = frame_of(parent)?;
                let mut per_parameter: Vec<(String, DVec3)> = Vec::new();
                for unknown in unknowns {
                    let mut along = DVec3::ZERO;
                    along[unknown.axis] = unknown.sign;
                    let local = frame.axes.transpose() * along;
                    match per_parameter
                        .iter_mut()
                        .find(|(p, _)| *p == unknown.parameter)
                    {
                        Some((_, sum)) => *sum += local,
                        None => per_parameter.push((unknown.parameter.clone(), local)),
                    }
                }
                Some(Placement {
                    segment: parent,
                    side: Side::Parent,
                    markers,
                    local: frame.local(centre),
                    per_parameter,
                })
            })
        })
        .collect()
}

/// For each segment without usable markers whose joint translates (and
/// so is not placed): its centre at the model's default pose in the frame
/// of its parent's markers, a starting point that keeps the segment off
/// its parent's line (a patella in front of the knee, not on the shin).
pub fn at_default_pose(
    model: &Model,
    usable: &dyn Fn(&Marker) -> bool,
    placed: &[Option<Placement>],
) -> Vec<Option<Placement>> {
    let on_segment = framing_markers(model, usable);
    let frames = segment_frames(model, &on_segment);
    model
        .segments
        .iter()
        .enumerate()
        .map(|(i, segment)| {
            if placed[i].is_some() || !on_segment[i].is_empty() {
                return None;
            }
            let joint = segment.joint.as_ref()?;
            let centre = joint.in_parent_default?;
            let parent = segment.parent?;
            let (markers, frame) = frames[parent]?;
            Some(Placement {
                segment: parent,
                side: Side::Parent,
                markers,
                local: frame.local(centre),
                per_parameter: Vec::new(),
            })
        })
        .collect()
}

/// The frame of each segment's usable markers (the widest triangle).
fn segment_frames(model: &Model, on_segment: &[Vec<usize>]) -> Vec<Option<([usize; 3], Frame)>> {
    on_segment
        .iter()
        .map(|markers| {
            let points: Vec<DVec3> = markers
                .iter()
                .filter_map(|&m| model.markers[m].position)
                .collect();
            let [a, b, c] = widest_triangle(&points)?;
            let frame = Frame::of_points(points[a], points[b], points[c])?;
            Some(([markers[a], markers[b], markers[c]], frame))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::{Segment, SegmentJoint};
    use crate::source::{FileId, Span};

    fn span() -> Span {
        Span::new(FileId(0), 0..0)
    }

    fn marker(name: &str, segment: &str, position: [f64; 3]) -> Marker {
        Marker {
            name: name.to_string(),
            span: span(),
            optional: None,
            segment: Some((segment.to_string(), span())),
            position: Some(DVec3::from(position)),
        }
    }

    fn segment(name: &str, parent: Option<usize>, joint: SegmentJoint) -> Segment {
        Segment {
            name: name.to_string(),
            span: span(),
            parent,
            joint: Some(joint),
        }
    }

    /// A pelvis with three markers, a thigh with two and a shank with
    /// three, whose knee translates.
    fn leg() -> Model {
        let ball = |at: [f64; 3]| SegmentJoint {
            name: "hip".into(),
            in_child: Some(DVec3::ZERO),
            in_parent: Some(DVec3::from(at)),
            ..SegmentJoint::default()
        };
        Model {
            segments: vec![
                segment(
                    "pelvis",
                    None,
                    SegmentJoint {
                        name: "free".into(),
                        in_child: Some(DVec3::ZERO),
                        moves: Some("free".into()),
                        ..SegmentJoint::default()
                    },
                ),
                segment("thigh", Some(0), ball([-70.0, -65.0, 85.0])),
                segment(
                    "shank",
                    Some(1),
                    SegmentJoint {
                        name: "knee".into(),
                        in_child: Some(DVec3::new(0.0, 10.0, 0.0)),
                        moves: Some("follows the knee angle".into()),
                        ..SegmentJoint::default()
                    },
                ),
            ],
            markers: vec![
                marker("RASI", "pelvis", [20.0, 30.0, 130.0]),
                marker("LASI", "pelvis", [30.0, 30.0, -130.0]),
                marker("SACR", "pelvis", [-170.0, 40.0, 0.0]),
                marker("MID", "pelvis", [-70.0, 35.0, 0.0]),
                marker("THI", "thigh", [50.0, -220.0, 90.0]),
                marker("KNE", "thigh", [0.0, -420.0, 60.0]),
                marker("TIB", "shank", [40.0, -100.0, 50.0]),
                marker("ANK", "shank", [0.0, -400.0, 60.0]),
                marker("MED", "shank", [0.0, -400.0, -60.0]),
            ],
            ..Model::default()
        }
    }

    #[test]
    fn each_centre_is_framed_by_its_segment_else_by_its_parent_when_it_only_turns() {
        let model = leg();
        let all = placements(&model, &|_| true);
        // The pelvis frames its own origin with its widest triangle (MID
        // lies between SACR and the ASIS: a smaller triangle).
        let pelvis = all[0].as_ref().unwrap();
        assert_eq!(
            (pelvis.segment, pelvis.side, pelvis.markers),
            (0, Side::Child, [0, 1, 2])
        );
        // The thigh has two markers: the hip, a ball, is framed by the pelvis.
        let hip = all[1].as_ref().unwrap();
        assert_eq!((hip.segment, hip.side), (0, Side::Parent));
        let position = |m: usize| model.markers[m].position.unwrap();
        let frame = Frame::of_points(position(0), position(1), position(2)).unwrap();
        assert!((frame.point(hip.local) - DVec3::new(-70.0, -65.0, 85.0)).length() < 1e-9);
        // The knee translates, so only the shank frames it.
        let knee = all[2].as_ref().unwrap();
        assert_eq!(
            (knee.segment, knee.side, knee.markers),
            (2, Side::Child, [6, 7, 8])
        );
    }

    #[test]
    fn markers_the_capture_lacks_do_not_frame_a_centre() {
        let model = leg();
        // Without SACR the pelvis frame falls back to RASI, LASI and MID.
        let without = placements(&model, &|m| m.name != "SACR");
        assert_eq!(without[0].as_ref().unwrap().markers, [0, 1, 3]);
        // Without MED the shank has two markers and the knee translates:
        // nothing frames it.
        let without = placements(&model, &|m| m.name != "MED");
        assert!(without[2].is_none());
    }
}
