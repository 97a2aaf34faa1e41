//! `--place origin` and `--face DIRECTION`: where a rigger wants the
//! character in the scene, as one rigid motion of the rest pose and of
//! every frame (`eval::Placement`, kept in the pose's `SceneSpace`).

use clap::{Args, ValueEnum};
use glam::DVec3;

use crate::diagnostics::{codes, Diagnostic};
use crate::emit::svg::{self, NoFacing};
use crate::eval::{MayaUp, Placement, PosedSkeleton};
use crate::resolve::ir;

#[derive(Debug, Clone, Args)]
pub struct PlaceArgs {
    /// `origin`: put the rest pose's root over the scene origin, its lowest
    /// joint on the floor (height 0), for every frame alike.
    #[arg(long, value_enum, value_name = "WHERE")]
    pub place: Option<Place>,
    /// Turn the character about the vertical so that it faces this way
    /// (`+z`, `-x`, ...; its facing from its left and right joints), for
    /// every frame alike.
    #[arg(long, value_name = "DIRECTION", value_parser = parse_direction, allow_hyphen_values = true)]
    pub face: Option<Direction>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Place {
    Origin,
}

/// A direction along a scene axis: `+x`, `-z`, ...
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Direction {
    /// The axis (0 = X, 1 = Y, 2 = Z) and its sign.
    axis: usize,
    negative: bool,
}

impl Direction {
    fn vector(self) -> DVec3 {
        let mut v = DVec3::ZERO;
        v[self.axis] = if self.negative { -1.0 } else { 1.0 };
        v
    }

    fn words(self) -> String {
        let sign = if self.negative { "-" } else { "+" };
        format!("{sign}{}", ["x", "y", "z"][self.axis])
    }
}

fn parse_direction(text: &str) -> Result<Direction, String> {
    let lower = text.to_ascii_lowercase();
    let (negative, axis) = match lower.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, lower.strip_prefix('+').unwrap_or(&lower)),
    };
    let axis = match axis {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        _ => return Err(
            "write an axis with its sign: `+x`, `-x`, `+z`, `-z` (or `+y`, `-y` in a Z-up scene)"
                .to_string(),
        ),
    };
    Ok(Direction { axis, negative })
}

/// Whether any placement was asked for.
pub fn asked(args: &PlaceArgs) -> bool {
    args.place.is_some() || args.face.is_some()
}

/// Checks `--face` against Maya's up axis before any work: a character
/// turns about the vertical, so it cannot be made to face up or down.
pub fn check(args: &PlaceArgs, maya_up: MayaUp) -> miette::Result<()> {
    let Some(face) = args.face else {
        return Ok(());
    };
    if face.vector().dot(maya_up.vector()) != 0.0 {
        let level = match maya_up {
            MayaUp::Y => "`+x`, `-x`, `+z` or `-z`",
            MayaUp::Z => "`+x`, `-x`, `+y` or `-y`",
        };
        return Err(miette::miette!(
            help = format!(
                "in a {}-up scene, face {level}",
                maya_up.letter().to_uppercase()
            ),
            "`--face {}` is along Maya's up axis: a character turns about the vertical",
            face.words()
        ));
    }
    Ok(())
}

/// Places `posed` as asked: E0440 when `--face` cannot tell which way the
/// character faces (no level pair of left and right joints).
pub fn place(
    args: &PlaceArgs,
    skeleton: &ir::Skeleton,
    posed: &mut PosedSkeleton,
) -> Result<(), Diagnostic> {
    let facing = match args.face {
        Some(wanted) => {
            let (axes, why) = svg::axes(posed);
            if let Some(why) = why {
                return Err(cannot_face(skeleton, posed, wanted, why));
            }
            Some((axes.forward, wanted.vector()))
        }
        None => None,
    };
    let positions: Vec<DVec3> = posed.joints.iter().map(|j| j.position).collect();
    let root = positions.first().copied().unwrap_or(DVec3::ZERO);
    let placement = Placement::new(
        &positions,
        root,
        posed.space.maya_up,
        facing,
        args.place == Some(Place::Origin),
    );
    posed.place(placement);
    Ok(())
}

fn cannot_face(
    skeleton: &ir::Skeleton,
    posed: &PosedSkeleton,
    wanted: Direction,
    why: NoFacing,
) -> Diagnostic {
    let name = &skeleton.name;
    let d = Diagnostic::new(
        &codes::CANNOT_FACE,
        format!(
            "`--face {}` cannot turn `{name}`: {}",
            wanted.words(),
            match why {
                NoFacing::NoPairs => "no joint with a side has its mirror partner".to_string(),
                NoFacing::NoLevelDirection => format!(
                    "its left and right joints are not side by side in {}",
                    posed.pose.describe()
                ),
            }
        ),
    );
    match why {
        NoFacing::NoPairs => d
            .with_primary(skeleton.name_span, "no pair of left and right joints in this skeleton")
            .with_help(
                "name mirror joints by a side convention (`left_knee` and `right_knee`, `knee_l` and `knee_r`, `LeftKnee` and `RightKnee`), or build without `--face`",
            ),
        NoFacing::NoLevelDirection => d
            .with_primary(skeleton.name_span, "its mirror joints give no level left-right direction")
            .with_help("build the rest pose from a frame where the character stands (`--frame N`), or without `--face`"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directions_take_a_sign_or_none() {
        let z = parse_direction("+z").map(Direction::words);
        assert_eq!(z.as_deref(), Ok("+z"));
        assert_eq!(
            parse_direction("Z").map(Direction::words).as_deref(),
            Ok("+z")
        );
        assert_eq!(
            parse_direction("-x").map(Direction::words).as_deref(),
            Ok("-x")
        );
        assert!(parse_direction("up").is_err());
        assert!(parse_direction("+w").is_err());
    }
}
