//! `skelc build --emit gltf|glb`: which of glTF's two files to write
//! (E0801, E0802, before any work), the key times' diagnostics (E0803,
//! through `cli::animate::times_not_increasing`, and W0801), and the asset itself through `emit::gltf`.

use std::io::IsTerminal;
use std::path::Path;

use miette::miette;

use crate::capture::TrcHeader;
use crate::diagnostics::{codes, Diagnostic};
use crate::emit::animation::Animation;
use crate::emit::gltf::{self, Form};
use crate::eval::{self, PosedSkeleton};
use crate::resolve::ir;

/// The form to write: `--emit glb` binary; `--emit gltf` by the output's
/// extension (`.glb` binary, anything else, and stdout, text). Refuses a
/// binary asset named `.gltf` (E0802) or sent to a terminal (E0801).
pub fn form(binary: bool, output: Option<&Path>) -> miette::Result<Form> {
    let extension = output
        .and_then(Path::extension)
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let form = match (binary, extension.as_deref()) {
        (true, Some("gltf")) => {
            let name = output.map(|o| o.display().to_string()).unwrap_or_default();
            let glb = output
                .map(|o| o.with_extension("glb").display().to_string())
                .unwrap_or_default();
            return Err(miette!(
                code = "E0802",
                help = format!("name the file `{glb}`, or write `--emit gltf` for the text form"),
                "`--emit glb` writes binary glTF, but `{name}` names a text glTF file (`.gltf`)"
            ));
        }
        (true, _) | (false, Some("glb")) => Form::Binary,
        (false, _) => Form::Text,
    };
    if form == Form::Binary && output.is_none() && std::io::stdout().is_terminal() {
        return Err(miette!(
            code = "E0801",
            help = "write it to a file with `-o FILE.glb`, redirect stdout (`> FILE.glb`), or write the text form with `--emit gltf`",
            "`--emit glb` writes binary glTF, which would garble the terminal"
        ));
    }
    Ok(form)
}

/// The glTF asset of an animated build (its motion's `keys`, collected by
/// a [`gltf::KeySink`]) or, without keys, of a static one; the key times'
/// problems join `diagnostics` (`header` is the motion's capture; the
/// skeleton's `allow` applies). `Ok(None)` when an error stops the output.
#[allow(clippy::too_many_arguments)]
pub fn build(
    skeleton: &ir::Skeleton,
    posed: &PosedSkeleton,
    prefix: &str,
    animation: &Animation,
    keys: Option<gltf::Keys>,
    header: &TrcHeader,
    form: Form,
    diagnostics: &mut Vec<Diagnostic>,
) -> Result<Option<Vec<u8>>, String> {
    if let Some(keys) = &keys {
        match gltf::check_key_times(keys) {
            Ok(imprecise) => diagnostics.extend(
                imprecise
                    .map(|i| key_time_precision(header, &i))
                    .filter(|d| !eval::allowed_by(skeleton, d)),
            ),
            Err(problem) => {
                diagnostics.push(super::animate::times_not_increasing(
                    header,
                    &problem,
                    super::animate::KeyKind::GltfKeyTimes,
                ));
                return Ok(None);
            }
        }
    }
    gltf::gltf(posed, prefix, animation, keys.as_ref(), form).map(Some)
}

/// W0801.
fn key_time_precision(header: &TrcHeader, imprecise: &gltf::Imprecise) -> Diagnostic {
    let (frame, seconds, relative) = imprecise.worst;
    Diagnostic::new(
        &codes::KEY_TIME_PRECISION,
        format!(
            "float32 moves {} of the glTF animation by more than 1% of a frame step",
            crate::diagnostics::words::count(imprecise.keys, "key time")
        ),
    )
    .with_primary(
        header.data_rate_span,
        "glTF keys each frame at its `Time`, not at this rate",
    )
    .with_note(format!(
        "frame {frame}, {seconds} s from the first animated frame, moves by {:.0}% of its step",
        relative * 100.0
    ))
    .with_help("animate a shorter range (`--animate A..B`), or `allow key_time_precision`")
}
