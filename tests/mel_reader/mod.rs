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
            (Block::Inside, "}") => {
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
        let words: Vec<&str> = command.split(' ').collect();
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
                let parse = |v: &str| v.parse::<f64>().map_err(|e| format!("{v}: {e}"));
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
    Ok(joints)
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
