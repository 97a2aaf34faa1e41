//! Writing outputs: atomically, and never over an input.

use std::io::Write;
use std::path::Path;

use miette::miette;

use super::inputs::plain_io_error;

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
        .map_err(|e| {
            miette!(
                help = "check that the folder exists and can be written to",
                "cannot write `{name}`: cannot create a file in its folder: {}",
                plain_io_error(&e)
            )
        })?;
    write(temp.as_file_mut())
        .and_then(|()| temp.as_file_mut().sync_all())
        .map_err(|e| cannot_write(&name, &e))?;
    temp.persist(path)
        .map_err(|e| cannot_write(&name, &e.error))?;
    Ok(())
}

/// The failure to run when an output cannot be written, in plain words.
fn cannot_write(name: &dyn std::fmt::Display, err: &std::io::Error) -> miette::Report {
    miette!(
        help = "check the free disk space and the permissions of the target",
        "cannot write `{name}`: {}",
        plain_io_error(err)
    )
}

/// Refuses an output path that names one of the inputs.
pub fn refuse_overwriting_inputs<P: AsRef<Path>>(
    output: &Path,
    inputs: impl IntoIterator<Item = P>,
) -> miette::Result<()> {
    let Ok(out) = std::fs::canonicalize(output) else {
        // The output does not exist yet, so it cannot be an input.
        return Ok(());
    };
    for input in inputs {
        let input = input.as_ref();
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writing_over_an_input_is_refused_with_e0601() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let input = dir.path().join("human.skel");
        std::fs::write(&input, "skeleton s {}\n").expect("write");
        // The same file named another way is still the input.
        let output = dir.path().join(".").join("human.skel");
        let refused = refuse_overwriting_inputs(&output, [&input]).expect_err("refused");
        assert_eq!(
            refused.code().map(|c| c.to_string()).as_deref(),
            Some("E0601")
        );
        assert!(format!("{refused}").contains("would destroy the input"));
        assert!(refused.help().is_some());
        assert_eq!(
            std::fs::read_to_string(&input).expect("read"),
            "skeleton s {}\n"
        );
    }

    #[test]
    fn other_outputs_are_allowed() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let input = dir.path().join("human.skel");
        std::fs::write(&input, "skeleton s {}\n").expect("write");
        let existing = dir.path().join("old.mel");
        std::fs::write(&existing, "// old\n").expect("write");
        assert!(refuse_overwriting_inputs(&existing, [&input]).is_ok());
        assert!(refuse_overwriting_inputs(&dir.path().join("new.mel"), [&input]).is_ok());
    }

    #[test]
    fn atomic_writes_replace_the_whole_file_or_leave_it_untouched() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let target = dir.path().join("out.mel");
        std::fs::write(&target, "old\n").expect("write");
        let failed = write_atomically_with(&target, |file| {
            file.write_all(b"half")?;
            Err(std::io::Error::other("disk full"))
        });
        let failed = failed.expect_err("the write failed");
        assert_eq!(
            format!("{failed}"),
            format!("cannot write `{}`: disk full", target.display())
        );
        assert_eq!(std::fs::read_to_string(&target).expect("read"), "old\n");
        write_atomically(&target, b"new\n").expect("written");
        assert_eq!(std::fs::read_to_string(&target).expect("read"), "new\n");
        let leftovers = std::fs::read_dir(dir.path()).expect("list").count();
        assert_eq!(leftovers, 1, "no temporary files are left behind");
    }
}
