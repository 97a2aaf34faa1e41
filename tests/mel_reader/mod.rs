//! A reader of the MEL that skelc writes, for the tests that check the
//! MEL rebuilds exactly the tree of `--emit json` and runs nothing else.

use std::collections::HashMap;

/// A joint as read back: name, parent, position.
pub type ReadJoint = (String, Option<String>, [f64; 3]);

/// A small reader of the MEL subset skelc writes: `//` comment lines and
/// blank lines; one `{ }` block holding, indented, first the scene-unit
/// guard (``if (`currentUnit -q -linear` != "cm") warning "...";``) and
/// `undoInfo -openChunk;`, then the namespaces
/// (``if (!`namespace -exists "a:b"`) namespace -add "b" -parent "a";``),
/// `select -cl;`, `select -r $VAR;`,
/// ``string $VAR = `joint -n "NAME" -p X Y Z`;`` and the orient step, and
/// last `undoInfo -closeChunk;` (so one undo removes every joint). A joint
/// named `a:b:NAME` needs its namespace created first. Anything else is an
/// error: that is the injection check. The script runs in a scene that already holds the nodes named
/// in `scene`: as Maya does, a new joint whose name is taken gets the
/// first free name with a number appended (`root1`). A variable holds the
/// name Maya gave the joint made when it was declared; it must be declared
/// once and before it is used. Returns (name, parent, position) per joint.
pub fn read_mel(text: &str, scene: &[&str]) -> Result<Vec<ReadJoint>, String> {
    read_mel_animation(text, scene).map(|(joints, _)| joints)
}

/// One animation curve as read back: its node type, name, the joint it
/// drives (by its Maya name), the attribute and the keys (time, value).
#[derive(Debug, Clone, PartialEq)]
pub struct ReadCurve {
    pub kind: String,
    pub name: String,
    pub joint: String,
    pub attribute: String,
    pub keys: Vec<(f64, f64)>,
}

/// What an oriented or animated script adds to the joints: jointOrient
/// per joint (by Maya name), the curves, the time unit its guard checks
/// and the playback range.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReadAnimation {
    pub joint_orients: HashMap<String, [f64; 3]>,
    pub curves: Vec<ReadCurve>,
    pub time_unit: Option<String>,
    pub angle_guard: bool,
    pub playback: Option<(f64, f64)>,
}

/// A curve being read: its block opened, `string $c` made, keys read.
struct OpenCurve {
    kind: String,
    name: String,
    count: usize,
    keys: Vec<f64>,
    /// The `setAttr` statement has ended with `;`.
    keyed: bool,
}

/// [`read_mel`], also reading the jointOrient of each joint (which must
/// follow the joint's creation, before any other joint is made), the
/// angle and time guards (right after the unit guard), each curve's block
/// (``{ string $c = `createNode animCurveTA -n "N"`; setAttr -s N ($c +
/// ".ktv[0:N-1]") t v ...; connectAttr -f ($c + ".output") ($j +
/// ".rotateX"); }``) and `playbackOptions -min A -max B;`.
pub fn read_mel_animation(
    text: &str,
    scene: &[&str],
) -> Result<(Vec<ReadJoint>, ReadAnimation), String> {
    let mut animation = ReadAnimation::default();
    let mut curve: Option<OpenCurve> = None;
    let mut last_made: Option<(String, String)> = None;
    let mut in_curve_block = false;
    let mut taken: Vec<String> = scene.iter().map(|s| s.to_string()).collect();
    let mut selected: Option<String> = None;
    let mut joints: Vec<ReadJoint> = Vec::new();
    let mut variables: HashMap<String, String> = HashMap::new();
    let mut block = Block::Before;
    // The undo chunk: its opening must come before every other command of
    // the block (the guard aside) and its closing be the last.
    let mut guarded = false;
    let mut chunk = Chunk::NotOpened;
    let mut namespaces: Vec<String> = Vec::new();
    let quoted = |s: &str| -> Result<String, String> {
        let inner = s
            .strip_prefix('"')
            .and_then(|s| s.strip_suffix('"'))
            .ok_or(format!("not a string: {s}"))?;
        if inner.contains(['"', '\\', ';']) {
            return Err(format!("unexpected character in {s}"));
        }
        Ok(inner.to_string())
    };
    let variable = |s: &str| -> Result<String, String> {
        let name = s.strip_prefix('$').ok_or(format!("not a variable: {s}"))?;
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(format!("not a variable name: {s}"));
        }
        Ok(name.to_string())
    };
    for line in text.lines() {
        let command = match block {
            Block::Inside => line.strip_prefix("    ").unwrap_or(line),
            Block::Before | Block::After => line,
        };
        if command.is_empty() || command.starts_with("// ") {
            if line.contains('\r') {
                return Err("carriage return in a comment".into());
            }
            continue;
        }
        match (block, command) {
            (Block::Before, "{") => {
                block = Block::Inside;
                continue;
            }
            (Block::Inside, "}") if line == "}" => {
                if chunk != Chunk::Closed {
                    return Err("the block ends without `undoInfo -closeChunk;`".into());
                }
                block = Block::After;
                continue;
            }
            (Block::Inside, _) => {}
            _ => return Err(format!("outside the block: {line:?}")),
        }
        if let Some(rest) = command.strip_prefix("if (`currentUnit -q -linear` != ") {
            let (unit, message) = rest.split_once(") warning ").ok_or("a bad unit guard")?;
            let unit = quoted(unit)?;
            if !["mm", "cm", "m"].contains(&unit.as_str()) {
                return Err(format!("the guard checks for an unknown unit {unit:?}"));
            }
            let message = quoted(message.strip_suffix(';').ok_or("no `;`")?)?;
            if !message.contains(&format!("written for a scene in {unit}")) {
                return Err(format!(
                    "the guard's warning does not name {unit}: {message}"
                ));
            }
            if guarded || chunk != Chunk::NotOpened {
                return Err("the unit guard must come first, once".into());
            }
            guarded = true;
            continue;
        }
        if let Some(rest) = command.strip_prefix("if (`currentUnit -q -angle` != \"deg\") warning ")
        {
            if !guarded || chunk != Chunk::NotOpened || animation.angle_guard {
                return Err("the angle guard must follow the unit guard, once".into());
            }
            quoted(rest.strip_suffix(';').ok_or("no `;`")?)?;
            animation.angle_guard = true;
            continue;
        }
        if let Some(rest) = command.strip_prefix("if (`currentUnit -q -time` != ") {
            let (unit, message) = rest.split_once(") warning ").ok_or("a bad time guard")?;
            if !animation.angle_guard || chunk != Chunk::NotOpened || animation.time_unit.is_some()
            {
                return Err("the time guard must follow the angle guard, once".into());
            }
            quoted(message.strip_suffix(';').ok_or("no `;`")?)?;
            animation.time_unit = Some(quoted(unit)?);
            continue;
        }
        match (command, chunk) {
            ("undoInfo -openChunk;", Chunk::NotOpened) if guarded => {
                chunk = Chunk::Open;
                continue;
            }
            ("undoInfo -closeChunk;", Chunk::Open) => {
                chunk = Chunk::Closed;
                continue;
            }
            (_, Chunk::Open) => {}
            _ => return Err(format!("outside the undo chunk: {line:?}")),
        }
        if let Some(rest) = command.strip_prefix("if (!`namespace -exists ") {
            let (path, add) = rest
                .split_once("`) namespace -add ")
                .ok_or("a bad namespace")?;
            let path = quoted(path)?;
            let add = add.strip_suffix(';').ok_or("no `;`")?;
            let (name, parent) = match add.split_once(" -parent ") {
                Some((name, parent)) => (quoted(name)?, Some(quoted(parent)?)),
                None => (quoted(add)?, None),
            };
            let expected = match &parent {
                Some(parent) if namespaces.contains(parent) => format!("{parent}:{name}"),
                Some(parent) => return Err(format!("the parent namespace `{parent}` is not made")),
                None => name.clone(),
            };
            if path != expected || name.contains(':') {
                return Err(format!("namespace `{path}` is made as `{expected}`"));
            }
            namespaces.push(path);
            continue;
        }
        let words: Vec<&str> = command.split(' ').filter(|w| !w.is_empty()).collect();
        let parse = |v: &str| v.parse::<f64>().map_err(|e| format!("{v}: {e}"));
        if let Some(open) = curve.as_mut() {
            let inner = command.strip_prefix("    ").unwrap_or("");
            if open.kind.is_empty() {
                let rest = inner
                    .strip_prefix("string $c = `createNode ")
                    .and_then(|r| r.strip_suffix("`;"))
                    .ok_or(format!("a curve block must make its curve first: {line:?}"))?;
                let (kind, name) = rest.split_once(" -n ").ok_or("a curve without a name")?;
                if kind != "animCurveTA" && kind != "animCurveTL" {
                    return Err(format!("not a curve type skelc writes: {kind}"));
                }
                open.kind = kind.to_string();
                open.name = quoted(name)?;
                continue;
            }
            if !open.keyed {
                let mut body = inner.trim_start();
                if open.count == 0 {
                    let rest = body
                        .strip_prefix("setAttr -s ")
                        .ok_or(format!("expected the keys: {line:?}"))?;
                    let (count, rest) = rest.split_once(' ').ok_or("a bad setAttr")?;
                    let count: usize = count.parse().map_err(|_| "a bad key count")?;
                    let expected = format!("($c + \".ktv[0:{}]\")", count.saturating_sub(1));
                    body = rest
                        .strip_prefix(expected.as_str())
                        .ok_or(format!("a bad key range: {line:?}"))?;
                    open.count = count.max(1);
                }
                let (body, done) = match body.strip_suffix(';') {
                    Some(b) => (b, true),
                    None => (body, false),
                };
                for v in body.split(' ').filter(|w| !w.is_empty()) {
                    open.keys.push(parse(v)?);
                }
                open.keyed = done;
                continue;
            }
            if inner.is_empty() && command == "}" {
                return Err("a curve block ends without connecting its curve".into());
            }
            let rest = inner
                .strip_prefix("connectAttr -f ($c + \".output\") ($")
                .and_then(|r| r.strip_suffix("\");"))
                .ok_or(format!("expected the connection: {line:?}"))?;
            let (var, attribute) = rest.split_once(" + \".").ok_or("a bad connection")?;
            let var = variable(&format!("${var}"))?;
            let joint = variables
                .get(&var)
                .ok_or(format!("connects to undeclared `${var}`"))?
                .clone();
            if open.keys.len() != 2 * open.count {
                return Err(format!(
                    "curve {} has {} numbers for {} keys",
                    open.name,
                    open.keys.len(),
                    open.count
                ));
            }
            let keys = open.keys.chunks(2).map(|k| (k[0], k[1])).collect();
            animation.curves.push(ReadCurve {
                kind: open.kind.clone(),
                name: open.name.clone(),
                joint,
                attribute: attribute.to_string(),
                keys,
            });
            curve = None;
            continue;
        }
        if command == "{" {
            if in_curve_block {
                return Err("a curve block inside another".into());
            }
            in_curve_block = true;
            curve = Some(OpenCurve {
                kind: String::new(),
                name: String::new(),
                count: 0,
                keys: Vec::new(),
                keyed: false,
            });
            continue;
        }
        if command == "}" {
            if !in_curve_block {
                return Err("a `}` closes no curve block".into());
            }
            in_curve_block = false;
            continue;
        }
        if let Some(rest) = command.strip_prefix("setAttr ($") {
            let (var, values) = rest
                .split_once(" + \".jointOrient\") -type double3 ")
                .ok_or(format!("not a jointOrient: {line:?}"))?;
            let var = variable(&format!("${var}"))?;
            let name = variables
                .get(&var)
                .ok_or(format!("orients undeclared `${var}`"))?
                .clone();
            if last_made.as_ref().map(|(v, _)| v) != Some(&var) {
                return Err(format!(
                    "the jointOrient of `{name}` does not follow its creation"
                ));
            }
            let v: Vec<f64> = values
                .strip_suffix(';')
                .ok_or("no `;`")?
                .split(' ')
                .map(parse)
                .collect::<Result<_, _>>()?;
            let [a, b, c] = v.as_slice() else {
                return Err("a jointOrient needs three angles".into());
            };
            if animation.joint_orients.insert(name, [*a, *b, *c]).is_some() {
                return Err("a joint oriented twice".into());
            }
            continue;
        }
        if let ["playbackOptions", "-min", a, "-max", b] = words.as_slice() {
            animation.playback = Some((parse(a)?, parse(b.strip_suffix(';').ok_or("no `;`")?)?));
            continue;
        }
        match words.as_slice() {
            ["select", "-cl;"] => selected = None,
            ["select", "-r", var] => {
                let var = variable(var.strip_suffix(';').ok_or("no `;`")?)?;
                let name = variables
                    .get(&var)
                    .ok_or(format!("selects undeclared `${var}`"))?;
                selected = Some(name.clone());
            }
            ["string", var, "=", "`joint", "-n", name, "-p", x, y, z] => {
                let var = variable(var)?;
                let name = quoted(name)?;
                if let Some((namespace, _)) = name.rsplit_once(':') {
                    if !namespaces.iter().any(|n| n == namespace) {
                        return Err(format!("`{name}` is in a namespace not made first"));
                    }
                }
                let z = z.strip_suffix("`;").ok_or("no `` `; ``")?;
                let name = (0..)
                    .map(|n| match n {
                        0 => name.clone(),
                        n => format!("{name}{n}"),
                    })
                    .find(|candidate| !taken.contains(candidate))
                    .unwrap_or(name);
                taken.push(name.clone());
                if variables.insert(var.clone(), name.clone()).is_some() {
                    return Err(format!("`${var}` declared twice"));
                }
                last_made = Some((var.clone(), name.clone()));
                joints.push((
                    name.clone(),
                    selected.clone(),
                    [parse(x)?, parse(y)?, parse(z)?],
                ));
                // Maya selects the joint it just made.
                selected = Some(name);
            }
            ["joint", "-e", "-oj", "xyz", "-sao", "yup" | "zup", "-ch", "-zso;"] => {}
            _ => return Err(format!("not a command skelc writes: {line:?}")),
        }
    }
    if block != Block::After {
        return Err("the block is not closed".into());
    }
    if curve.is_some() || in_curve_block {
        return Err("a curve block is not closed".into());
    }
    Ok((joints, animation))
}

/// Where [`read_mel`] is in the undo chunk.
#[derive(Clone, Copy, PartialEq)]
enum Chunk {
    NotOpened,
    Open,
    Closed,
}

/// Where [`read_mel`] is: before, inside or after the script's block.
#[derive(Clone, Copy, PartialEq)]
enum Block {
    Before,
    Inside,
    After,
}

/// The joints of an `--emit json` document, in the form of [`read_mel`].
pub fn read_json(text: &str) -> Vec<ReadJoint> {
    let value: serde_json::Value = serde_json::from_str(text).expect("valid JSON");
    value["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .map(|j| {
            let p = j["position"].as_array().expect("position");
            (
                j["name"].as_str().expect("name").to_string(),
                j["parent"].as_str().map(str::to_string),
                [0, 1, 2].map(|i| p[i].as_f64().expect("number")),
            )
        })
        .collect()
}
