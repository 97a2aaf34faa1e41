//! The geometry a model file states, as plain functions of `glam` values:
//! OpenSim's body-fixed XYZ Euler angles and Vicon's helical (axis-angle)
//! vectors as rotations, rigid transforms, and the frame of three markers
//! that the `.skel` rebuilds with `frame(origin = A, x = B - A, y = C - A)`,
//! in which a joint centre fixed in the same segment has constant
//! coordinates. They know nothing of XML or spans.

use glam::{DMat3, DVec3};

/// A triangle of markers whose area is below this fraction of its longest
/// side squared is treated as a line: its frame would amplify the
/// markers' noise without bound.
pub const FLAT_TRIANGLE: f64 = 1e-3;

/// The rotation of OpenSim's `orientation` (`orientation_in_parent`, a
/// `PhysicalOffsetFrame`'s `orientation`): body-fixed X, then Y, then Z
/// (`R = Rx(a) Ry(b) Rz(c)`), in radians.
pub fn euler_xyz_body_fixed(angles: DVec3) -> DMat3 {
    DMat3::from_rotation_x(angles.x)
        * DMat3::from_rotation_y(angles.y)
        * DMat3::from_rotation_z(angles.z)
}

/// The rotation of a Vicon helical vector (`PRE-ORIENTATION`, a ball
/// joint's `MEAN`): about the vector's direction by its length in radians.
pub fn helical(vector: DVec3) -> DMat3 {
    let angle = vector.length();
    if angle <= 0.0 || !angle.is_finite() {
        return DMat3::IDENTITY;
    }
    DMat3::from_axis_angle(vector / angle, angle)
}

/// A rigid placement of a child frame in its parent: a point `p` of the
/// child is `rotation * p + translation` in the parent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    pub rotation: DMat3,
    pub translation: DVec3,
}

impl Transform {
    pub const IDENTITY: Transform = Transform {
        rotation: DMat3::IDENTITY,
        translation: DVec3::ZERO,
    };

    pub fn new(rotation: DMat3, translation: DVec3) -> Transform {
        Transform {
            rotation,
            translation,
        }
    }

    /// A point of the child, in the parent.
    pub fn apply(&self, point: DVec3) -> DVec3 {
        self.rotation * point + self.translation
    }

    /// `self` then `inner`: the placement of `inner`'s child in `self`'s parent.
    pub fn then(&self, inner: &Transform) -> Transform {
        Transform {
            rotation: self.rotation * inner.rotation,
            translation: self.apply(inner.translation),
        }
    }

    /// The placement of the parent in the child.
    pub fn inverse(&self) -> Transform {
        let rotation = self.rotation.transpose();
        Transform {
            rotation,
            translation: -(rotation * self.translation),
        }
    }
}

/// The right-handed orthonormal frame of three points, built exactly as
/// the `.skel` form `frame(origin = a, x = b - a, y = c - a)` builds it:
/// X along `b - a`, Y the part of `c - a` orthogonal to X, Z = X × Y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub origin: DVec3,
    pub axes: DMat3,
}

impl Frame {
    /// `None` when the three points are (nearly) on one line, or coincide.
    pub fn of_points(a: DVec3, b: DVec3, c: DVec3) -> Option<Frame> {
        if flat(a, b, c) {
            return None;
        }
        let x = (b - a).normalize();
        let v = c - a;
        let y = (v - v.dot(x) * x).normalize();
        let z = x.cross(y);
        Some(Frame {
            origin: a,
            axes: DMat3::from_cols(x, y, z),
        })
    }

    /// The coordinates of `point` along the frame's axes (what
    /// `local(frame, x = .., y = .., z = ..)` takes).
    pub fn local(&self, point: DVec3) -> DVec3 {
        self.axes.transpose() * (point - self.origin)
    }

    /// The point at `local` coordinates: `origin + x X + y Y + z Z`.
    pub fn point(&self, local: DVec3) -> DVec3 {
        self.origin + self.axes * local
    }
}

/// The area of the triangle `a b c`.
pub fn triangle_area(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    (b - a).cross(c - a).length() / 2.0
}

/// Whether `a b c` is too close to a line (or a point) to span a frame.
pub fn flat(a: DVec3, b: DVec3, c: DVec3) -> bool {
    let longest = (b - a)
        .length_squared()
        .max((c - a).length_squared())
        .max((c - b).length_squared());
    let area = triangle_area(a, b, c);
    !(area.is_finite() && longest > 0.0 && area > FLAT_TRIANGLE * longest)
}

/// The indices (ascending) of the three points that span the largest
/// triangle, or `None` when no three span one (fewer than three points, or
/// all on a line). Ties keep the first triple in index order, so the
/// choice does not depend on rounding between equal candidates.
pub fn widest_triangle(points: &[DVec3]) -> Option<[usize; 3]> {
    if points.len() > EXHAUSTIVE_TRIANGLES {
        return wide_triangle(points);
    }
    let mut best: Option<([usize; 3], f64)> = None;
    for i in 0..points.len() {
        for j in i + 1..points.len() {
            for k in j + 1..points.len() {
                let (a, b, c) = (points[i], points[j], points[k]);
                if flat(a, b, c) {
                    continue;
                }
                let area = triangle_area(a, b, c);
                if best.is_none_or(|(_, top)| area > top) {
                    best = Some(([i, j, k], area));
                }
            }
        }
    }
    best.map(|(triple, _)| triple)
}

/// Up to this many points, every triple is tried (a segment has a handful
/// of markers); past it, a file could make the search take hours.
const EXHAUSTIVE_TRIANGLES: usize = 64;

/// A wide triangle of many points in O(n): the two points farthest apart
/// along the farthest pair from the first, then the point farthest from
/// their line.
fn wide_triangle(points: &[DVec3]) -> Option<[usize; 3]> {
    let farthest = |from: DVec3, skip: &[usize]| {
        (0..points.len())
            .filter(|i| !skip.contains(i))
            .max_by(|&i, &j| {
                from.distance(points[i])
                    .total_cmp(&from.distance(points[j]))
            })
    };
    let a = farthest(points[0], &[])?;
    let b = farthest(points[a], &[a])?;
    let c = (0..points.len())
        .filter(|&i| i != a && i != b)
        .max_by(|&i, &j| {
            triangle_area(points[a], points[b], points[i])
                .total_cmp(&triangle_area(points[a], points[b], points[j]))
        })?;
    let mut triple = [a, b, c];
    triple.sort_unstable();
    let [i, j, k] = triple;
    (!flat(points[i], points[j], points[k])).then_some(triple)
}

/// A length in millimetres as the `.skel` writes it: at most seven
/// decimals (a rebuilt point is then off by less than 1e-7 mm on each
/// axis), no trailing zeros, no `-0`.
pub fn millimetres(value: f64) -> String {
    let text = format!("{value:.7}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    match text {
        "-0" | "" => "0".to_string(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DVec3, b: DVec3, tolerance: f64) -> bool {
        (a - b).length() <= tolerance
    }

    #[test]
    fn euler_angles_turn_about_the_body_fixed_axes_in_order() {
        // Checked against the matrix product written out.
        let r = euler_xyz_body_fixed(DVec3::new(0.3, -0.7, 1.1));
        let (a, b, c) = (0.3f64, -0.7f64, 1.1f64);
        let rx =
            DMat3::from_cols_array(&[1.0, 0.0, 0.0, 0.0, a.cos(), a.sin(), 0.0, -a.sin(), a.cos()]);
        let ry =
            DMat3::from_cols_array(&[b.cos(), 0.0, -b.sin(), 0.0, 1.0, 0.0, b.sin(), 0.0, b.cos()]);
        let rz =
            DMat3::from_cols_array(&[c.cos(), c.sin(), 0.0, -c.sin(), c.cos(), 0.0, 0.0, 0.0, 1.0]);
        let expected = rx * ry * rz;
        for p in [DVec3::X, DVec3::Y, DVec3::Z, DVec3::new(1.0, 2.0, 3.0)] {
            assert!(close(r * p, expected * p, 1e-12));
        }
        // Body-fixed: the second turn is about the already-turned Y axis.
        let quarter = std::f64::consts::FRAC_PI_2;
        let r = euler_xyz_body_fixed(DVec3::new(quarter, quarter, 0.0));
        assert!(close(r * DVec3::X, DVec3::new(0.0, 1.0, 0.0), 1e-12));
    }

    #[test]
    fn a_helical_vector_turns_about_itself_by_its_length() {
        let quarter = std::f64::consts::FRAC_PI_2;
        let r = helical(DVec3::new(0.0, 0.0, quarter));
        assert!(close(r * DVec3::X, DVec3::Y, 1e-12));
        assert_eq!(helical(DVec3::ZERO), DMat3::IDENTITY);
        // The axis is unchanged by its own rotation.
        let v = DVec3::new(0.0, 2.221441, 2.221441);
        assert!(close(helical(v) * v, v, 1e-12));
        // Vicon's `-0 2.221441 2.221441`: 180° about (Y + Z)/√2 swaps Y and Z.
        assert!(close(helical(v) * DVec3::Y, DVec3::Z, 1e-5));
    }

    #[test]
    fn transforms_compose_and_invert() {
        let outer = Transform::new(
            euler_xyz_body_fixed(DVec3::new(0.1, 0.2, 0.3)),
            DVec3::new(1.0, -2.0, 3.0),
        );
        let inner = Transform::new(
            helical(DVec3::new(-0.4, 0.5, 0.6)),
            DVec3::new(-7.0, 8.0, 0.5),
        );
        let p = DVec3::new(0.25, -4.0, 9.0);
        assert!(close(
            outer.then(&inner).apply(p),
            outer.apply(inner.apply(p)),
            1e-12
        ));
        assert!(close(outer.inverse().apply(outer.apply(p)), p, 1e-12));
    }

    #[test]
    fn a_point_round_trips_through_the_frame_of_three_points() {
        let (a, b, c) = (
            DVec3::new(22.8989, 35.8624, 130.116),
            DVec3::new(29.1329, 27.6591, -131.894),
            DVec3::new(-172.091, 40.0029, 6.19843),
        );
        let frame = Frame::of_points(a, b, c).unwrap();
        // Orthonormal and right-handed.
        let axes = frame.axes;
        assert!((axes.determinant() - 1.0).abs() < 1e-12);
        assert!((axes.transpose() * axes - DMat3::IDENTITY)
            .to_cols_array()
            .iter()
            .all(|v| v.abs() < 1e-12));
        // X along b - a; c in the XY plane on the +Y side.
        assert!(close(axes.x_axis, (b - a).normalize(), 1e-12));
        let c_local = frame.local(c);
        assert!(c_local.z.abs() < 1e-9 && c_local.y > 0.0);
        let hip = DVec3::new(-72.437806, -67.724738, 85.55243);
        assert!(close(frame.point(frame.local(hip)), hip, 1e-9));
        // Collinear or coincident points make no frame.
        assert!(Frame::of_points(a, b, a + 2.0 * (b - a)).is_none());
        assert!(Frame::of_points(a, a, c).is_none());
    }

    #[test]
    fn the_widest_triangle_is_chosen_and_lines_are_refused() {
        let points = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(10.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(0.0, 50.0, 0.0),
            DVec3::new(5.0, 0.0, 0.0),
        ];
        assert_eq!(widest_triangle(&points), Some([0, 1, 3]));
        assert_eq!(widest_triangle(&points[..2]), None);
        let line = [DVec3::ZERO, DVec3::X, DVec3::X * 2.0, DVec3::X * 5.0];
        assert_eq!(widest_triangle(&line), None);
        // Many points: a wide triangle without trying every triple.
        let mut many: Vec<DVec3> = (0..500).map(|i| DVec3::new(i as f64, 0.0, 0.0)).collect();
        many.push(DVec3::new(250.0, 80.0, 0.0));
        assert_eq!(widest_triangle(&many), Some([0, 499, 500]));
        // A sliver (a knee marker pair and a thigh marker nearly on their
        // line) is a line too.
        assert!(flat(
            DVec3::ZERO,
            DVec3::X * 100.0,
            DVec3::new(50.0, 0.01, 0.0)
        ));
    }

    #[test]
    fn millimetres_are_written_short_and_exact_to_a_tenth_of_a_micrometre() {
        assert_eq!(millimetres(12.5), "12.5");
        assert_eq!(millimetres(-0.00000001), "0");
        assert_eq!(millimetres(0.0), "0");
        assert_eq!(millimetres(-72.437806), "-72.437806");
        assert_eq!(millimetres(1.0 / 3.0), "0.3333333");
        let value = 123.456_789_123_4;
        assert!((millimetres(value).parse::<f64>().unwrap() - value).abs() <= 5e-8);
    }
}
