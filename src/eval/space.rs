//! Units and axes: from the capture's unit and vertical axis to Maya's
//! scene unit and up axis.

use glam::DVec3;

use crate::syntax::ast::{Axis, Unit};

/// Maya's up axis (Preferences > Settings > World Coordinate System).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MayaUp {
    Y,
    Z,
}

impl MayaUp {
    pub fn letter(self) -> &'static str {
        match self {
            MayaUp::Y => "y",
            MayaUp::Z => "z",
        }
    }

    fn axis(self) -> Axis {
        match self {
            MayaUp::Y => Axis::Y,
            MayaUp::Z => Axis::Z,
        }
    }

    /// Maya's up axis as a unit vector.
    pub fn vector(self) -> DVec3 {
        match self {
            MayaUp::Y => DVec3::Y,
            MayaUp::Z => DVec3::Z,
        }
    }
}

/// Where the rigger wants the character (`--place origin`, `--face +z`):
/// one rigid motion of the scene after the turn onto Maya's axes, a turn
/// about Maya's up axis and then a move, the same for the rest pose and
/// every frame. The identity when neither is asked for.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Placement {
    /// About Maya's up axis, right-handed, in degrees.
    pub turn_degrees: f64,
    /// In scene units, after the turn.
    pub offset: DVec3,
}

impl Placement {
    /// The placement that turns the horizontal direction `facing` onto
    /// `wanted` (both about `up`; None: no turn), then, with `origin`, moves
    /// the turned `root` over the origin and the lowest of the turned
    /// `joints` onto the floor (height 0).
    pub fn new(
        joints: &[DVec3],
        root: DVec3,
        up: MayaUp,
        facing: Option<(DVec3, DVec3)>,
        origin: bool,
    ) -> Placement {
        let axis = up.vector();
        let level = |v: DVec3| v - axis * v.dot(axis);
        let turn_degrees = match facing {
            Some((facing, wanted)) => {
                let (from, to) = (level(facing), level(wanted));
                from.cross(to).dot(axis).atan2(from.dot(to)).to_degrees()
            }
            None => 0.0,
        };
        let turned = Placement {
            turn_degrees,
            offset: DVec3::ZERO,
        };
        let offset = if origin {
            let lowest = joints
                .iter()
                .map(|p| turned.apply(*p, up).dot(axis))
                .fold(f64::INFINITY, f64::min);
            let lowest = if lowest.is_finite() { lowest } else { 0.0 };
            -level(turned.apply(root, up)) - axis * lowest
        } else {
            DVec3::ZERO
        };
        Placement {
            turn_degrees,
            offset,
        }
    }

    pub fn is_identity(&self) -> bool {
        self.turn_degrees == 0.0 && self.offset == DVec3::ZERO
    }

    /// Places a scene point.
    pub fn apply(&self, p: DVec3, up: MayaUp) -> DVec3 {
        place(self.motion(up), p)
    }

    /// The turn about `up` and the offset after it; `None` for the
    /// identity.
    fn motion(&self, up: MayaUp) -> Option<(glam::DQuat, DVec3)> {
        if self.is_identity() {
            return None;
        }
        let turn = glam::DQuat::from_axis_angle(up.vector(), self.turn_degrees.to_radians());
        Some((turn, self.offset))
    }
}

fn place(motion: Option<(glam::DQuat, DVec3)>, p: DVec3) -> DVec3 {
    match motion {
        None => p,
        Some((turn, offset)) => turn * p + offset,
    }
}

/// [`SceneSpace::to_scene`] with what it derives from the space (the axes
/// taken, the scale, the placement's turn) made once, for the points of
/// every frame of the animate pass.
#[derive(Debug, Clone, Copy)]
pub struct SceneMap {
    /// The capture axis each scene axis takes.
    from: [usize; 3],
    /// Its sign times the scale: `(sign * c) * scale` and
    /// `c * (sign * scale)` are the same number, the sign being exact.
    factor: [f64; 3],
    motion: Option<(glam::DQuat, DVec3)>,
}

impl SceneMap {
    pub fn to_scene(&self, p: DVec3) -> DVec3 {
        let c = p.to_array();
        let [x, y, z] = [0, 1, 2].map(|i| c[self.from[i] % 3] * self.factor[i]);
        place(self.motion, DVec3::new(x, y, z))
    }
}

/// How capture coordinates become Maya scene coordinates: a scale (units)
/// and a proper rotation (axes) that takes the skeleton's `up` axis onto
/// Maya's up axis. A rotation, never a swap of two axes, so that left and
/// right stay where they are (a swap would mirror the character).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneSpace {
    pub capture_unit: Unit,
    pub scene_unit: Unit,
    pub capture_up: Axis,
    pub maya_up: MayaUp,
    /// `--place` and `--face`, after the turn onto Maya's axes.
    pub placement: Placement,
}

impl SceneSpace {
    /// Scene units per capture unit.
    pub fn scale(&self) -> f64 {
        self.capture_unit.in_mm() / self.scene_unit.in_mm()
    }

    /// Maps a point in capture units and axes to scene units and axes.
    pub fn to_scene(&self, p: DVec3) -> DVec3 {
        self.map().to_scene(p)
    }

    pub fn map(&self) -> SceneMap {
        let (rotation, scale) = (self.rotation(), self.scale());
        SceneMap {
            from: rotation.map(|(_, from)| from),
            factor: rotation.map(|(sign, _)| sign * scale),
            motion: self.placement.motion(self.maya_up),
        }
    }

    /// For each Maya axis (X, Y, Z): the sign and the capture axis it takes.
    pub fn rotation(&self) -> [(f64, usize); 3] {
        match (self.capture_up, self.maya_up.axis()) {
            // Same up axis: nothing to turn.
            (from, to) if from == to => [(1.0, 0), (1.0, 1), (1.0, 2)],
            // Z-up capture (Vicon's lab frame) into Y-up Maya: -90 degrees
            // about X, so the capture's Y (forward or left) becomes -Z.
            (Axis::Z, Axis::Y) => [(1.0, 0), (1.0, 2), (-1.0, 1)],
            // The inverse: Y-up capture into Z-up Maya, +90 degrees about X.
            (Axis::Y, Axis::Z) => [(1.0, 0), (-1.0, 2), (1.0, 1)],
            // X-up capture into Y-up Maya: +90 degrees about Z.
            (Axis::X, Axis::Y) => [(-1.0, 1), (1.0, 0), (1.0, 2)],
            // X-up capture into Z-up Maya: -90 degrees about Y.
            (Axis::X, Axis::Z) => [(-1.0, 2), (1.0, 1), (1.0, 0)],
            // Maya's up is Y or Z, so no other pair occurs; keep the
            // identity rather than fail.
            _ => [(1.0, 0), (1.0, 1), (1.0, 2)],
        }
    }

    /// The units in words, for the MEL header: `capture m, Maya scene cm
    /// (1 m = 100 cm)`, or `capture cm, Maya scene cm (no conversion)`
    /// when they are the same unit.
    pub fn describe_units(&self) -> String {
        let (capture, scene) = (self.capture_unit.suffix(), self.scene_unit.suffix());
        if self.capture_unit == self.scene_unit {
            format!("capture {capture}, Maya scene {scene} (no conversion)")
        } else {
            format!(
                "capture {capture}, Maya scene {scene} (1 {capture} = {} {scene})",
                self.scale()
            )
        }
    }

    /// The placement in words, for the outputs' headers: `turned 90
    /// degrees about Y, then moved by (1.5, 0, -2) cm`; None without one.
    pub fn describe_placement(&self) -> Option<String> {
        let p = self.placement;
        if p.is_identity() {
            return None;
        }
        let o = p.offset;
        Some(format!(
            "turned {} degrees about {}, then moved by ({}, {}, {}) {}",
            crate::diagnostics::words::decimals(p.turn_degrees),
            self.maya_up.letter().to_uppercase(),
            crate::diagnostics::words::decimals(o.x),
            crate::diagnostics::words::decimals(o.y),
            crate::diagnostics::words::decimals(o.z),
            self.scene_unit.suffix()
        ))
    }

    /// The mapping in words, for the MEL header:
    /// `Maya (X, Y, Z) = capture (x, z, -y)`.
    pub fn describe_rotation(&self) -> String {
        let parts: Vec<String> = self
            .rotation()
            .iter()
            .map(|&(sign, from)| {
                let letter = ["x", "y", "z"].get(from).copied().unwrap_or("?");
                if sign < 0.0 {
                    format!("-{letter}")
                } else {
                    letter.to_string()
                }
            })
            .collect();
        format!("Maya (X, Y, Z) = capture ({})", parts.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn space(capture_up: Axis, maya_up: MayaUp) -> SceneSpace {
        SceneSpace {
            capture_unit: Unit::Mm,
            scene_unit: Unit::Mm,
            capture_up,
            maya_up,
            placement: Placement::default(),
        }
    }

    #[test]
    fn units_say_the_conversion_only_when_there_is_one() {
        let mut s = space(Axis::Y, MayaUp::Y);
        assert_eq!(
            s.describe_units(),
            "capture mm, Maya scene mm (no conversion)"
        );
        s.capture_unit = Unit::M;
        s.scene_unit = Unit::Cm;
        assert_eq!(
            s.describe_units(),
            "capture m, Maya scene cm (1 m = 100 cm)"
        );
        s.capture_unit = Unit::Mm;
        assert_eq!(
            s.describe_units(),
            "capture mm, Maya scene cm (1 mm = 0.1 cm)"
        );
    }

    /// Every mapping is a proper rotation (determinant +1) that puts the
    /// capture's up axis on Maya's up axis.
    #[test]
    fn every_mapping_is_a_rotation_onto_maya_up() {
        for capture_up in [Axis::X, Axis::Y, Axis::Z] {
            for maya_up in [MayaUp::Y, MayaUp::Z] {
                let s = space(capture_up, maya_up);
                let cols = [DVec3::X, DVec3::Y, DVec3::Z].map(|v| s.to_scene(v));
                let det = cols[0].dot(cols[1].cross(cols[2]));
                assert_eq!(det, 1.0, "{capture_up:?} -> {maya_up:?}");
                let mut up = DVec3::ZERO;
                up[capture_up.index()] = 1.0;
                let mut expected = DVec3::ZERO;
                expected[maya_up.axis().index()] = 1.0;
                assert_eq!(s.to_scene(up), expected, "{capture_up:?} -> {maya_up:?}");
            }
        }
    }

    #[test]
    fn z_up_capture_in_y_up_maya() {
        let s = space(Axis::Z, MayaUp::Y);
        assert_eq!(
            s.to_scene(DVec3::new(1.0, 2.0, 3.0)),
            DVec3::new(1.0, 3.0, -2.0)
        );
        assert_eq!(s.describe_rotation(), "Maya (X, Y, Z) = capture (x, z, -y)");
    }

    #[test]
    fn y_up_capture_in_z_up_maya() {
        let s = space(Axis::Y, MayaUp::Z);
        assert_eq!(
            s.to_scene(DVec3::new(1.0, 2.0, 3.0)),
            DVec3::new(1.0, -3.0, 2.0)
        );
    }

    #[test]
    fn units_scale() {
        let mut s = space(Axis::Y, MayaUp::Y);
        s.capture_unit = Unit::M;
        s.scene_unit = Unit::Cm;
        assert_eq!(
            s.to_scene(DVec3::new(1.0, 0.5, -2.0)),
            DVec3::new(100.0, 50.0, -200.0)
        );
        s.capture_unit = Unit::Mm;
        s.scene_unit = Unit::M;
        assert_eq!(
            s.to_scene(DVec3::new(1000.0, 0.0, 0.0)),
            DVec3::new(1.0, 0.0, 0.0)
        );
        s.scene_unit = Unit::Cm;
        assert_eq!(
            s.to_scene(DVec3::new(15.0, 0.0, 0.0)),
            DVec3::new(1.5, 0.0, 0.0)
        );
    }
}
