//! The geometry of animation: frames from axes, the shortest swing, Euler
//! angles of the two rotate orders skelc writes, and their continuity.
//! Plain functions of `glam` values; they know nothing of joints or spans.

use glam::{DMat3, DQuat, DVec3};

/// A joint and its aim (or up) point closer than this (scene units) give
/// no direction.
pub const COINCIDENT: f64 = 1e-6;

/// An up point within this angle of the aim line gives no up direction.
pub const UP_TOLERANCE_DEGREES: f64 = 1.0;

/// The frame whose X axis is `x` and whose Y axis is `u` made perpendicular
/// to X, or `None` when `u` lies within [`UP_TOLERANCE_DEGREES`] of the
/// line of `x` (or is zero). `x` must be a unit vector.
pub fn frame_from(x: DVec3, u: DVec3) -> Option<DMat3> {
    let length = u.length();
    let off_line = x.cross(u).length();
    if length.is_nan()
        || length <= 0.0
        || off_line <= UP_TOLERANCE_DEGREES.to_radians().sin() * length
    {
        return None;
    }
    let y = (u - u.dot(x) * x).normalize();
    let z = x.cross(y);
    Some(DMat3::from_cols(x, y, z))
}

/// The unit direction from `from` to `to`, or `None` when the two are
/// closer than [`COINCIDENT`] (or not finite).
pub fn direction(from: DVec3, to: DVec3) -> Option<DVec3> {
    let d = to - from;
    let length = d.length();
    (length >= COINCIDENT && length.is_finite()).then(|| d / length)
}

/// `swing(C·X -> x) · C`: `carried` turned by the shortest rotation that
/// takes its X axis onto the unit vector `x`; for opposite directions, 180
/// degrees about its Z axis.
pub fn swing(carried: DMat3, x: DVec3) -> DMat3 {
    let from = carried.x_axis;
    let axis = from.cross(x);
    let w = 1.0 + from.dot(x);
    let q = DQuat::from_xyzw(axis.x, axis.y, axis.z, w);
    let length = q.length();
    let turn = if length <= 1e-12 {
        DMat3::from_axis_angle(carried.z_axis.normalize(), std::f64::consts::PI)
    } else {
        DMat3::from_quat(q * length.recip())
    };
    // A product of two rotations, off by rounding only: its quaternion
    // (`quat`, normalized) is what the motion keeps.
    turn * carried
}

/// The unit quaternion of a rotation matrix.
pub fn quat(m: DMat3) -> DQuat {
    DQuat::from_mat3(&m).normalize()
}

/// Spherical interpolation along the shorter arc, `s` in [0, 1].
pub fn slerp(a: DQuat, b: DQuat, s: f64) -> DQuat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    a.slerp(b, s).normalize()
}

/// A rotate order: the Euler angles (about X, Y, Z, in radians) of the
/// rotation `first` then `second` then `third`, applied to column vectors
/// as `R_third · R_second · R_first`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// Maya's `xyz` (also its jointOrient): `Rz · Ry · Rx`.
    Xyz,
    /// BVH's `Zrotation Xrotation Yrotation`: `Rz · Rx · Ry`.
    Zxy,
}

/// The rotation matrix of Euler angles `[x, y, z]` (radians) in `order`.
pub fn from_euler(order: Order, [x, y, z]: [f64; 3]) -> DMat3 {
    let (rx, ry, rz) = (
        DMat3::from_rotation_x(x),
        DMat3::from_rotation_y(y),
        DMat3::from_rotation_z(z),
    );
    match order {
        Order::Xyz => rz * ry * rx,
        Order::Zxy => rz * rx * ry,
    }
}

/// The two Euler solutions `[x, y, z]` (radians) of a rotation in `order`:
/// the one whose middle angle lies in [-90, 90] degrees first.
pub fn euler_solutions(order: Order, m: DMat3) -> [[f64; 3]; 2] {
    use std::f64::consts::PI;
    // `m.col(c)[r]` is row r, column c.
    let at = |r: usize, c: usize| m.col(c)[r];
    match order {
        Order::Xyz => {
            // R20 = -sin y, R21 = cos y sin x, R22 = cos y cos x,
            // R10 = cos y sin z, R00 = cos y cos z.
            let y = (-at(2, 0)).clamp(-1.0, 1.0).asin();
            let (x, z) = if at(2, 0).abs() < 1.0 - 1e-12 {
                (at(2, 1).atan2(at(2, 2)), at(1, 0).atan2(at(0, 0)))
            } else {
                // Gimbal lock: only x - z (or x + z) is defined; z = 0.
                ((-at(1, 2)).atan2(at(1, 1)), 0.0)
            };
            [[x, y, z], [x + PI, PI - y, z + PI]]
        }
        Order::Zxy => {
            // R21 = sin x, R20 = -cos x sin y, R22 = cos x cos y,
            // R01 = -sin z cos x, R11 = cos z cos x.
            let x = at(2, 1).clamp(-1.0, 1.0).asin();
            let (y, z) = if at(2, 1).abs() < 1.0 - 1e-12 {
                ((-at(2, 0)).atan2(at(2, 2)), (-at(0, 1)).atan2(at(1, 1)))
            } else {
                (at(0, 2).atan2(at(0, 0)), 0.0)
            };
            [[x, y, z], [PI - x, y + PI, z + PI]]
        }
    }
}

/// `angle` plus a whole number of turns, nearest to `near`.
fn nearest_turn(angle: f64, near: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let turns = (near - angle) / tau;
    // Nearly always within half a turn: `round` is a call into libm, and
    // its 0 would add only `+ 0.0` (which makes a -0 angle 0, as before).
    if turns.abs() < 0.5 {
        return angle + 0.0;
    }
    angle + turns.round() * tau
}

/// The Euler angles (radians) of `m` in `order` nearest to `previous` (sum
/// of absolute differences, over both solutions and every whole number of
/// turns per angle); without a previous frame, the solution whose middle
/// angle lies in [-90, 90] degrees, each angle in (-180, 180].
pub fn euler_near(order: Order, m: DMat3, previous: Option<[f64; 3]>) -> [f64; 3] {
    let [principal, other] = euler_solutions(order, m);
    let Some(previous) = previous else {
        return principal.map(|a| nearest_turn(a, 0.0));
    };
    let fit = |s: [f64; 3]| {
        let mut out = [0.0; 3];
        for i in 0..3 {
            out[i] = nearest_turn(s[i], previous[i]);
        }
        let cost: f64 = (0..3).map(|i| (out[i] - previous[i]).abs()).sum();
        (out, cost)
    };
    let (a, cost_a) = fit(principal);
    // The two solutions are half a turn apart in two angles, so their
    // costs add up to at least a full turn: under 3 (< pi), the first
    // one is the nearer, and the second need not be fitted.
    if cost_a < 3.0 {
        return a;
    }
    let (b, cost_b) = fit(other);
    if cost_b < cost_a {
        b
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DMat3, b: DMat3) -> bool {
        (0..3).all(|c| (a.col(c) - b.col(c)).length() < 1e-12)
    }

    #[test]
    fn euler_round_trips_in_both_orders() {
        for order in [Order::Xyz, Order::Zxy] {
            for angles in [
                [0.1, 0.2, 0.3],
                [-2.0, 1.2, 3.0],
                [0.0, 0.0, 0.0],
                [3.0, -1.5, -0.2],
            ] {
                let m = from_euler(order, angles);
                for s in euler_solutions(order, m) {
                    assert!(close(from_euler(order, s), m), "{order:?} {angles:?} {s:?}");
                }
                let first = euler_near(order, m, None);
                let middle = if order == Order::Xyz {
                    first[1]
                } else {
                    first[0]
                };
                assert!(middle.abs() <= std::f64::consts::FRAC_PI_2 + 1e-12);
            }
        }
    }

    #[test]
    fn the_nearer_solution_is_kept_without_fitting_both() {
        // Against fitting both solutions, on rotations and previous
        // angles all over the sphere (a fixed sequence).
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 14.0 - 7.0
        };
        for order in [Order::Xyz, Order::Zxy] {
            for _ in 0..20_000 {
                let m = from_euler(order, [next(), next(), next()]);
                let previous = [next(), next(), next()];
                let both = euler_solutions(order, m).map(|s| {
                    let fitted: [f64; 3] = std::array::from_fn(|i| {
                        let tau = std::f64::consts::TAU;
                        s[i] + ((previous[i] - s[i]) / tau).round() * tau
                    });
                    let cost: f64 = (0..3).map(|i| (fitted[i] - previous[i]).abs()).sum();
                    (fitted, cost)
                });
                let expected = if both[1].1 < both[0].1 {
                    both[1].0
                } else {
                    both[0].0
                };
                assert_eq!(euler_near(order, m, Some(previous)), expected);
            }
        }
    }

    #[test]
    fn euler_continuity_crosses_180_without_a_jump() {
        let previous = [0.0, 0.0, 179f64.to_radians()];
        let m = from_euler(Order::Xyz, [0.0, 0.0, 181f64.to_radians()]);
        let next = euler_near(Order::Xyz, m, Some(previous));
        assert!((next[2] - 181f64.to_radians()).abs() < 1e-12, "{next:?}");
    }

    #[test]
    fn swing_is_shortest_and_handles_opposite() {
        let c = DMat3::IDENTITY;
        let w = swing(c, DVec3::Y);
        assert!(close(
            w,
            DMat3::from_rotation_z(std::f64::consts::FRAC_PI_2)
        ));
        let w = swing(c, -DVec3::X);
        assert!(close(w, DMat3::from_rotation_z(std::f64::consts::PI)));
    }

    #[test]
    fn up_on_the_aim_line_gives_no_frame() {
        assert!(frame_from(DVec3::X, DVec3::new(1.0, 0.01, 0.0)).is_none());
        assert!(frame_from(DVec3::X, DVec3::new(1.0, 0.02, 0.0)).is_some());
        assert!(frame_from(DVec3::X, DVec3::ZERO).is_none());
    }
}
