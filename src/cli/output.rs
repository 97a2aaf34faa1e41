//! Writing outputs: atomically, and never over an input.

use std::io::Write;
use std::path::Path;

use miette::{miette, IntoDiagnostic, WrapErr};

/// Writes `contents` to `path` atomically: to a temporary file beside it,
/// flushed to disk, then renamed over the target. A failed run never leaves
/// a half-written or emptied file.
pub fn write_atomically(path: &Path, contents: &[u8]) -> miette::Result<()> {
    write_atomically_with(path, |file| file.write_all(contents))
}

/// Like [`write_atomically`], with the writing done by `write`; if it fails
/// the target is untouched.
pub fn write_atomically_with(
    path: &Path,
    write: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>,
) -> miette::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = path.display();
    let mut temp = tempfile::Builder::new()
        .prefix(".skelc-")
        .suffix(".tmp")
        .tempfile_in(dir)
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot write `{name}`: cannot create a file in its folder"))?;
    write(temp.as_file_mut())
        .and_then(|()| temp.as_file_mut().sync_all())
        .into_diagnostic()
        .wrap_err_with(|| format!("cannot write `{name}`"))?;
    temp.persist(path).map_err(|e| {
        miette!(
            "cannot write `{name}`: {}",
            super::inputs::plain_io_error(&e.error)
        )
    })?;
    Ok(())
}

/// Refuses an output path that names one of the inputs.
pub fn refuse_overwriting_inputs(output: &Path, inputs: &[&Path]) -> miette::Result<()> {
    let Ok(out) = std::fs::canonicalize(output) else {
        // The output does not exist yet, so it cannot be an input.
        return Ok(());
    };
    for input in inputs {
        if std::fs::canonicalize(input).is_ok_and(|i| i == out) {
            return Err(miette!(
                code = "E0601",
                help = "choose another output path with -o",
                "the output `{}` is the input `{}`: writing it would destroy the input",
                output.display(),
                input.display()
            ));
        }
    }
    Ok(())
}
