//! `--emit gltf` and `--emit glb`: the skeleton as a glTF 2.0 asset, for
//! game engines and web viewers.
//!
//! One node per joint (its name, its rest translation relative to its
//! parent `O_j` (the root: `P⁰_root`) and its rest rotation
//! `JO_j = R_parent^T R_j` as a unit quaternion), a `skin` whose `joints`
//! are those nodes with `inverseBindMatrices` (the inverses of the joints'
//! rest world matrices; there is no mesh), and a scene holding the root.
//! With a motion, one `animation`: a `rotation` channel per joint (the
//! local rotation `W_parent(t)^T W_j(t)`, each channel's quaternions in
//! one hemisphere, key to key) and a `translation` channel for the root
//! (`F_root(t)`), LINEAR, key times in seconds from the first animated
//! frame.
//!
//! glTF is in metres and Y up: positions are scaled from the scene unit,
//! and a Z-up scene is turned by mapping (x, y, z) to (x, z, -y), for
//! every position and rotation (no extra parent node). Every accessor's
//! `min` and `max` are those of the float32 values written.
//!
//! The form is [`Form::Text`] (`.gltf`, the buffer embedded as a base64
//! data URI) or [`Form::Binary`] (`.glb`).

use base64::Engine as _;
use glam::{DMat3, DMat4, DQuat, DVec3};
use gltf_json as json;
use json::validation::{Checked, USize64};

use super::animation::{Angles, Animation, FrameOut, MotionSink};
use super::names;
use crate::eval::{MayaUp, PosedSkeleton};

/// Which of glTF's two files to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// `.gltf`: JSON, the buffer as a base64 data URI.
    Text,
    /// `.glb`: the binary container (a JSON chunk and a BIN chunk).
    Binary,
}

/// The largest GLB: its header states its length in 32 bits.
pub const GLB_LIMIT: u64 = u32::MAX as u64;

/// The motion as glTF keys: what the emitter takes from the animate stage,
/// already in glTF's space (metres, Y up) and in float32.
#[derive(Debug, Clone, PartialEq)]
pub struct Keys {
    /// The Frame# of each key.
    pub numbers: Vec<i64>,
    /// The capture's Time of each key minus the first's, in seconds.
    pub seconds: Vec<f64>,
    /// Per joint, its local rotation per key (x, y, z, w), each channel's
    /// quaternions in one hemisphere.
    pub rotations: Vec<Vec<[f32; 4]>>,
    /// The root's translation per key.
    pub root: Vec<[f32; 3]>,
}

/// glTF's space for a skelc scene: metres per scene unit, and whether the
/// scene is Z up (turned to Y up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Space {
    pub metres: f64,
    pub z_up: bool,
}

impl Space {
    pub fn of(posed: &PosedSkeleton) -> Space {
        Space {
            metres: posed.space.scene_unit.in_mm() / 1000.0,
            z_up: posed.space.maya_up == MayaUp::Z,
        }
    }

    /// A direction of the scene in glTF's axes (no scaling).
    fn turn(self, v: DVec3) -> DVec3 {
        if self.z_up {
            DVec3::new(v.x, v.z, -v.y)
        } else {
            v
        }
    }

    /// A position of the scene in glTF's axes and metres.
    pub fn point(self, v: DVec3) -> DVec3 {
        self.turn(v) * self.metres
    }

    /// A rotation of the scene in glTF's axes: the axis turned, the angle
    /// kept (the axis map is a proper rotation).
    pub fn rotation(self, q: DQuat) -> DQuat {
        let axis = self.turn(DVec3::new(q.x, q.y, q.z));
        DQuat::from_xyzw(axis.x, axis.y, axis.z, q.w).normalize()
    }
}

fn f32s3(v: DVec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

fn f32s4(q: DQuat) -> [f32; 4] {
    [q.x as f32, q.y as f32, q.z as f32, q.w as f32]
}

/// The motion as [`Keys`], collected frame by frame: the one place the
/// glTF emitter reads the motion. glTF states every accessor's `min` and
/// `max` before its data, so the keys are kept (compact, float32) until
/// the asset is written.
#[derive(Debug)]
pub struct KeySink<'a> {
    parents: &'a [Option<usize>],
    space: Space,
    keys: Keys,
    previous: Vec<Option<DQuat>>,
    first_time: Option<f64>,
}

impl<'a> KeySink<'a> {
    /// A sink for the motion of `animation`, in glTF's `space`.
    pub fn new(animation: &Animation<'a>, space: Space) -> KeySink<'a> {
        let parents = animation.rig.parents.as_slice();
        let joints = parents.len();
        KeySink {
            parents,
            space,
            keys: Keys {
                numbers: Vec::new(),
                seconds: Vec::new(),
                rotations: vec![Vec::new(); joints],
                root: Vec::new(),
            },
            previous: vec![None; joints],
            first_time: None,
        }
    }

    /// The keys of every frame received.
    pub fn into_keys(self) -> Keys {
        self.keys
    }
}

impl MotionSink for KeySink<'_> {
    fn angles(&self) -> Angles {
        Angles::default()
    }

    fn frame(&mut self, frame: &FrameOut) -> Result<(), String> {
        let keys = &mut self.keys;
        let first = *self.first_time.get_or_insert(frame.time);
        keys.numbers.push(frame.number);
        keys.seconds.push(frame.time - first);
        for (j, parent) in self.parents.iter().enumerate() {
            let world = |k: usize| frame.orientations.get(k).copied().unwrap_or_default();
            let local = match parent {
                Some(p) => world(*p).conjugate() * world(j),
                None => world(j),
            };
            let mut q = self.space.rotation(local);
            if self.previous[j].is_some_and(|p| p.dot(q) < 0.0) {
                q = -q;
            }
            self.previous[j] = Some(q);
            keys.rotations[j].push(f32s4(q));
        }
        let root = frame.positions.first().copied().unwrap_or_default();
        keys.root.push(f32s3(self.space.point(root)));
        Ok(())
    }

    fn finish(&mut self) -> Result<(), String> {
        Ok(())
    }
}

pub use super::animation::NotIncreasing;

/// Key times that float32 moves by more than 1% of their step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Imprecise {
    pub keys: u64,
    /// The key moved most: its Frame#, seconds, and how far float32 moves
    /// it, relative to its step.
    pub worst: (i64, f64, f64),
}

/// What the float32 key times do to the capture's times: `Err` when they do
/// not increase strictly (glTF requires it), `Ok(Some)` when some move by
/// more than 1% of the step to their neighbour.
pub fn check_key_times(keys: &Keys) -> Result<Option<Imprecise>, NotIncreasing> {
    let s = &keys.seconds;
    let mut imprecise: Option<Imprecise> = None;
    for t in 0..s.len() {
        let written = f64::from(s[t] as f32);
        if t > 0 && written <= f64::from(s[t - 1] as f32) {
            return Err(NotIncreasing {
                before: (keys.numbers[t - 1], s[t - 1]),
                at: (keys.numbers[t], s[t]),
                in_capture: s[t] <= s[t - 1],
            });
        }
        let step = [
            t.checked_sub(1).map(|b| s[t] - s[b]),
            s.get(t + 1).map(|a| a - s[t]),
        ]
        .into_iter()
        .flatten()
        .fold(f64::INFINITY, f64::min);
        let moved = (written - s[t]).abs();
        if step.is_finite() && step > 0.0 && moved > 0.01 * step {
            let relative = moved / step;
            let entry = imprecise.get_or_insert(Imprecise {
                keys: 0,
                worst: (keys.numbers[t], s[t], relative),
            });
            entry.keys += 1;
            if relative > entry.worst.2 {
                entry.worst = (keys.numbers[t], s[t], relative);
            }
        }
    }
    Ok(imprecise)
}

/// The asset's `extras` with `--place`/`--face`: `{"skelc": {"placement":
/// {"turn": DEGREES, "offset": [X, Y, Z]}}}`, the same field as the JSON
/// output's (the turn about the up axis, then the move in scene units), so
/// that a pipeline can undo it; `None` without a placement.
fn placement_extras(posed: &PosedSkeleton) -> Option<Box<serde_json::value::RawValue>> {
    let placement = super::json::PlacementField::of(posed)?;
    let note = serde_json::json!({ "skelc": { "placement": placement } });
    serde_json::value::RawValue::from_string(note.to_string()).ok()
}

/// The glTF asset of `posed` with the rest frames of `animation` and, when
/// given, its `keys`, joint names with `prefix`, in `form`. `Err` (a plain
/// reason) when a number is not finite or a GLB would pass 4 GiB.
pub fn gltf(
    posed: &PosedSkeleton,
    prefix: &str,
    animation: &Animation,
    keys: Option<&Keys>,
    form: Form,
) -> Result<Vec<u8>, String> {
    let names = names::joint_names(posed, prefix)?;
    let space = Space::of(posed);
    let rig = animation.rig;
    let rest = animation.rest;
    let joints = names.len();
    let mut root = json::Root {
        asset: json::Asset {
            generator: Some(format!("skelc {}", env!("CARGO_PKG_VERSION"))),
            extras: placement_extras(posed),
            ..Default::default()
        },
        ..Default::default()
    };
    let mut buffer = Buffer::default();

    // The nodes: the rest pose, local to each parent.
    let mut children: Vec<Vec<json::Index<json::Node>>> = vec![Vec::new(); joints];
    for (j, parent) in rig.parents.iter().enumerate().take(joints) {
        if let Some(p) = parent.and_then(|p| children.get_mut(p)) {
            p.push(json::Index::new(j as u32));
        }
    }
    let mut world = Vec::with_capacity(joints);
    for (j, name) in names.iter().enumerate() {
        let (translation, rotation) = match rig.parents[j] {
            Some(_) => (rest.offsets[j], rest.joint_orient(rig, j)),
            None => (rest.positions[j], rest.frames[j]),
        };
        let translation = f32s3(space.point(translation));
        let rotation = f32s4(space.rotation(DQuat::from_mat3(&rotation)));
        finite(
            translation.iter().chain(&rotation),
            &format!("joint `{name}`"),
        )?;
        world.push(rest_world(space, rest.frames[j], rest.positions[j]));
        root.push(json::Node {
            name: Some(name.clone()),
            translation: Some(translation),
            rotation: Some(json::scene::UnitQuaternion(rotation)),
            children: Some(std::mem::take(&mut children[j])).filter(|c| !c.is_empty()),
            ..node()
        });
    }

    // The skin: every joint, with the inverses of their rest world
    // matrices. A rigid transform's inverse is exact in closed form;
    // the last row is written as exactly (0, 0, 0, 1).
    let mut matrices = Vec::with_capacity(16 * joints);
    for m in &world {
        let inverse = m.inverse();
        let mut columns = inverse.to_cols_array().map(|v| v as f32);
        for c in 0..4 {
            columns[4 * c + 3] = if c == 3 { 1.0 } else { 0.0 };
        }
        matrices.extend(columns);
    }
    finite(matrices.iter(), "the inverse bind matrices")?;
    let matrices = buffer.accessor(&mut root, &matrices, json::accessor::Type::Mat4);
    let skin = root.push(json::Skin {
        name: Some(posed.name.clone()),
        inverse_bind_matrices: Some(matrices),
        joints: (0..joints).map(|j| json::Index::new(j as u32)).collect(),
        skeleton: (joints > 0).then(|| json::Index::new(0)),
        extensions: None,
        extras: Default::default(),
    });
    let _ = skin;

    if let Some(keys) = keys {
        animation_of(&mut root, &mut buffer, keys, &posed.capture_file)?;
    }

    let scene = root.push(json::Scene {
        name: Some(posed.name.clone()),
        nodes: if joints > 0 {
            vec![json::Index::new(0)]
        } else {
            Vec::new()
        },
        extensions: None,
        extras: Default::default(),
    });
    root.scene = Some(scene);

    let bytes = buffer.bytes;
    let uri = match form {
        Form::Text => Some(format!(
            "data:application/octet-stream;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(&bytes)
        )),
        Form::Binary => None,
    };
    root.push(json::Buffer {
        byte_length: USize64(bytes.len() as u64),
        uri,
        name: None,
        extensions: None,
        extras: Default::default(),
    });
    match form {
        Form::Text => {
            let mut text = serde_json::to_string_pretty(&root).map_err(|e| e.to_string())?;
            text.push('\n');
            Ok(text.into_bytes())
        }
        Form::Binary => {
            let text = serde_json::to_string(&root).map_err(|e| e.to_string())?;
            glb(text.into_bytes(), bytes)
        }
    }
}

/// The animation: one sampler and channel per joint's rotation, one for
/// the root's translation, all sharing the key times.
fn animation_of(
    root: &mut json::Root,
    buffer: &mut Buffer,
    keys: &Keys,
    capture: &str,
) -> Result<(), String> {
    use json::animation::{Channel, Interpolation, Property, Sampler, Target};
    let times: Vec<f32> = keys.seconds.iter().map(|&s| s as f32).collect();
    finite(times.iter(), "the key times")?;
    let input = buffer.accessor(root, &times, json::accessor::Type::Scalar);
    let mut samplers = Vec::new();
    let mut channels = Vec::new();
    let mut channel = |samplers: &mut Vec<Sampler>, output, node: usize, path| {
        channels.push(Channel {
            sampler: json::Index::new(samplers.len() as u32),
            target: Target {
                node: json::Index::new(node as u32),
                path: Checked::Valid(path),
                extensions: None,
                extras: Default::default(),
            },
            extensions: None,
            extras: Default::default(),
        });
        samplers.push(Sampler {
            input,
            interpolation: Checked::Valid(Interpolation::Linear),
            output,
            extensions: None,
            extras: Default::default(),
        });
    };
    for (j, rotations) in keys.rotations.iter().enumerate() {
        let values: Vec<f32> = rotations.iter().flatten().copied().collect();
        finite(values.iter(), "a rotation key")?;
        let output = buffer.accessor(root, &values, json::accessor::Type::Vec4);
        channel(&mut samplers, output, j, Property::Rotation);
    }
    if !keys.rotations.is_empty() {
        let values: Vec<f32> = keys.root.iter().flatten().copied().collect();
        finite(values.iter(), "a translation key")?;
        let output = buffer.accessor(root, &values, json::accessor::Type::Vec3);
        channel(&mut samplers, output, 0, Property::Translation);
    }
    root.push(json::Animation {
        name: Some(capture.to_string()),
        channels,
        samplers,
        extensions: None,
        extras: Default::default(),
    });
    Ok(())
}

/// The rest world matrix of a joint in glTF's space.
fn rest_world(space: Space, frame: DMat3, position: DVec3) -> DMat4 {
    let rotation = space.rotation(DQuat::from_mat3(&frame));
    DMat4::from_rotation_translation(rotation, space.point(position))
}

fn node() -> json::Node {
    json::Node {
        camera: None,
        children: None,
        extensions: None,
        extras: Default::default(),
        matrix: None,
        mesh: None,
        name: None,
        rotation: None,
        scale: None,
        translation: None,
        skin: None,
        weights: None,
    }
}

fn finite<'v>(mut values: impl Iterator<Item = &'v f32>, what: &str) -> Result<(), String> {
    if values.all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(format!("a number of {what} is not finite"))
    }
}

/// The binary buffer, one buffer view per accessor.
#[derive(Default)]
struct Buffer {
    bytes: Vec<u8>,
}

impl Buffer {
    /// Appends `values` (floats, `kind`-sized elements) in a buffer view of
    /// their own and returns their accessor, with `min` and `max` of the
    /// values written (per component).
    fn accessor(
        &mut self,
        root: &mut json::Root,
        values: &[f32],
        kind: json::accessor::Type,
    ) -> json::Index<json::Accessor> {
        let width = kind.multiplicity();
        let offset = self.bytes.len();
        for v in values {
            self.bytes.extend_from_slice(&v.to_le_bytes());
        }
        let view = root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64((values.len() * 4) as u64),
            byte_offset: Some(USize64(offset as u64)),
            byte_stride: None,
            name: None,
            target: None,
            extensions: None,
            extras: Default::default(),
        });
        let (min, max) = if !values.is_empty() {
            let mut min = vec![f32::INFINITY; width];
            let mut max = vec![f32::NEG_INFINITY; width];
            for element in values.chunks(width) {
                for (c, v) in element.iter().enumerate() {
                    min[c] = min[c].min(*v);
                    max[c] = max[c].max(*v);
                }
            }
            let value = |v: Vec<f32>| {
                serde_json::Value::from(v.into_iter().map(f64::from).collect::<Vec<f64>>())
            };
            (Some(value(min)), Some(value(max)))
        } else {
            (None, None)
        };
        root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64((values.len() / width) as u64),
            component_type: Checked::Valid(json::accessor::GenericComponentType(
                json::accessor::ComponentType::F32,
            )),
            type_: Checked::Valid(kind),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
            extensions: None,
            extras: Default::default(),
        })
    }
}

/// The GLB container: a 12-byte header, the JSON chunk padded with spaces
/// and the BIN chunk padded with zeros, each to 4 bytes.
fn glb(mut json: Vec<u8>, mut bin: Vec<u8>) -> Result<Vec<u8>, String> {
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let total = 12
        + 8
        + json.len() as u64
        + if bin.is_empty() {
            0
        } else {
            8 + bin.len() as u64
        };
    if total > GLB_LIMIT {
        return Err(format!(
            "the GLB would be {total} bytes, more than the 4 GiB a GLB can hold; animate fewer frames (`--animate A..B`)"
        ));
    }
    let mut out = Vec::with_capacity(total as usize);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    if !bin.is_empty() {
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&bin);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn z_up_turns_positions_and_rotations_alike() {
        let space = Space {
            metres: 0.01,
            z_up: true,
        };
        // A point 1 m up in a Z-up scene in centimetres is 1 m up in glTF.
        let up = space.point(DVec3::new(0.0, 0.0, 100.0));
        assert!((up - DVec3::new(0.0, 1.0, 0.0)).length() < 1e-12);
        // Rotating then turning equals turning then rotating.
        let q = DQuat::from_axis_angle(DVec3::new(0.3, -0.5, 0.8).normalize(), 0.7);
        let v = DVec3::new(1.0, 2.0, -0.5);
        let a = space.turn(q * v);
        let b = space.rotation(q) * space.turn(v);
        assert!((a - b).length() < 1e-12, "{a} {b}");
    }

    fn keys(seconds: &[f64]) -> Keys {
        Keys {
            numbers: (1..=seconds.len() as i64).collect(),
            seconds: seconds.to_vec(),
            rotations: Vec::new(),
            root: Vec::new(),
        }
    }

    #[test]
    fn key_times_going_back_or_colliding_in_float32_are_refused() {
        assert_eq!(check_key_times(&keys(&[0.0, 0.01, 0.02])), Ok(None));
        let back = check_key_times(&keys(&[0.0, 0.02, 0.01])).expect_err("back");
        assert!(back.in_capture);
        assert_eq!(back.at.0, 3);
        // 1e-9 s apart at 1000 s: the same float32.
        let collide = check_key_times(&keys(&[0.0, 1000.0, 1000.0 + 1e-9])).expect_err("same");
        assert!(!collide.in_capture);
    }

    #[test]
    fn key_times_moved_by_float32_are_counted() {
        // At 600 s float32 holds about 3e-5 s: 3% of a 1 ms step.
        let found = check_key_times(&keys(&[0.0, 600.0, 600.001, 600.002]))
            .expect("increasing")
            .expect("imprecise");
        assert!(found.keys >= 1);
        assert!(found.worst.2 > 0.01);
    }

    /// A parent whose world quaternion changes sign (the same rotation)
    /// flips its child's local quaternion: the channel keeps one
    /// hemisphere.
    #[test]
    fn each_channel_keeps_one_hemisphere() {
        use crate::animate::rest::Rest;
        use crate::animate::{Rig, Up};
        let rig = Rig {
            parents: vec![None, Some(0)],
            aims: vec![None, None],
            ups: vec![Up::None, Up::None],
            points: Vec::new(),
        };
        let rest = Rest {
            positions: vec![DVec3::ZERO, DVec3::X],
            frames: vec![DMat3::IDENTITY; 2],
            offsets: vec![DVec3::ZERO, DVec3::X],
            ups: vec![None, None],
            demoted: Vec::new(),
        };
        let child = DQuat::from_rotation_z(0.3);
        let animation = Animation {
            rig: &rig,
            rest: &rest,
            rest_capture: None,
            animated: true,
            fps: 24,
            rate: 100.0,
        };
        let space = Space {
            metres: 0.01,
            z_up: false,
        };
        let mut sink = KeySink::new(&animation, space);
        let frames = [
            (1, 0.5, [DQuat::IDENTITY, child], DVec3::ZERO),
            (2, 0.51, [-DQuat::IDENTITY, child], DVec3::Y),
        ];
        for (number, time, world, root) in frames {
            let frame = FrameOut {
                number,
                time,
                positions: vec![root, root + DVec3::X],
                orientations: world.to_vec(),
                maya: Vec::new(),
                bvh: Vec::new(),
            };
            sink.frame(&frame).expect("collected");
        }
        sink.finish().expect("finished");
        let keys = sink.into_keys();
        assert_eq!(keys.seconds, vec![0.0, 0.51 - 0.5]);
        let q = |v: [f32; 4]| DQuat::from_array(v.map(f64::from));
        for channel in &keys.rotations {
            assert!(q(channel[0]).dot(q(channel[1])) > 0.99, "{channel:?}");
        }
        assert_eq!(keys.root[1], [0.0, 0.01, 0.0]);
    }

    #[test]
    fn glb_chunks_are_aligned_and_the_length_is_the_file_length() {
        let out = glb(b"{}".to_vec(), vec![1, 2, 3, 4, 5]).expect("small");
        assert_eq!(&out[0..4], b"glTF");
        assert_eq!(out.len() % 4, 0);
        let length = u32::from_le_bytes(out[8..12].try_into().expect("4 bytes"));
        assert_eq!(length as usize, out.len());
        assert_eq!(&out[16..20], b"JSON");
        assert_eq!(&out[20..24], b"{}  ");
        assert_eq!(&out[28..32], b"BIN\0");
    }
}
