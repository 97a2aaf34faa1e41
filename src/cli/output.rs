//! Writing outputs: atomically, never over an input, and only to a file in
//! a folder that exists (E0602, E0603: said before any work is done).

use std::io::Write;
use std::path::Path;

use miette::{miette, IntoDiagnostic, WrapErr};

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
    write: impl FnOnce(&mut WriteBack) -> std::io::Result<()>,
) -> miette::Result<()> {
    // Checked again here, not only before the work: the folder may have
    // gone, or the file become a folder, while the command ran.
    check_output_path(path)?;
    let name = path.display();
    let temp = temporary_beside(path)?;
    temp.as_file()
        .try_clone()
        .and_then(|file| {
            let mut out = WriteBack::new(file, Some(temp.path()));
            write(&mut out)?;
            out.file.sync_all()
        })
        .map_err(|e| cannot_write(&name, &e))?;
    temp.persist(path)
        .map_err(|e| cannot_write(&name, &e.error))?;
    Ok(())
}

/// The folder an output is written into (`.` for a bare file name).
fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Checks, before any work is done, that `output` can be a file: not a
/// folder (E0602), in a folder that exists (E0603), and not one of the
/// `inputs` (E0601).
pub fn check_output<P: AsRef<Path>>(
    output: &Path,
    inputs: impl IntoIterator<Item = P>,
) -> miette::Result<()> {
    check_output_path(output)?;
    refuse_overwriting_inputs(output, inputs)
}

/// Refuses an output path that names a folder (E0602) or lies in a folder
/// that does not exist or is a file (E0603), naming that folder.
pub fn check_output_path(output: &Path) -> miette::Result<()> {
    let name = output.display();
    let text = output.as_os_str().to_string_lossy();
    let ends_with_separator = text.ends_with('/') || text.ends_with(std::path::MAIN_SEPARATOR);
    if output.is_dir() || ends_with_separator {
        let what = if output.is_dir() {
            "is a folder"
        } else {
            "ends with a separator, so it names a folder"
        };
        return Err(miette!(
            code = "E0602",
            help = format!(
                "name the file to write, e.g. `-o {}`",
                output.join("FILE").display()
            ),
            "the output `{name}` {what}, not a file"
        ));
    }
    let folder = folder_of(output);
    // The first missing folder on the way, so that the message names the
    // one to create, not only the last.
    let missing = folder
        .ancestors()
        .filter(|a| !a.as_os_str().is_empty())
        .take_while(|a| std::fs::symlink_metadata(a).is_err())
        .last();
    if let Some(first_missing) = missing {
        return Err(miette!(
            code = "E0603",
            help = format!(
                "create it first (`mkdir -p {}`), or choose another output path with -o",
                folder.display()
            ),
            "cannot write `{name}`: the folder `{}` does not exist",
            first_missing.display()
        ));
    }
    if !folder.is_dir() {
        return Err(miette!(
            code = "E0603",
            help = "choose an output path inside a folder",
            "cannot write `{name}`: `{}` is a file, not a folder",
            folder.display()
        ));
    }
    Ok(())
}

/// The failure to run when an output cannot be written, in plain words.
fn cannot_write(name: &dyn std::fmt::Display, err: &std::io::Error) -> miette::Report {
    let help = match err.kind() {
        std::io::ErrorKind::PermissionDenied => {
            "check the permissions of the target and its folder"
        }
        std::io::ErrorKind::StorageFull => "free some disk space, or write the output elsewhere",
        _ => "check that the target's folder can be written to and has free space",
    };
    miette!(
        help = help,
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

/// What a command writes: bytes made whole (a static build, a picture, a
/// glTF asset), or a [`Spool`] it streamed (an animated MEL, BVH or JSON).
pub enum Payload {
    Bytes(Vec<u8>),
    Spool(Spool),
}

impl Payload {
    /// Writes the payload to `output` (atomically), or to stdout.
    pub fn write(self, output: Option<&Path>) -> miette::Result<()> {
        match (self, output) {
            (Payload::Spool(spool), _) => spool.commit(),
            (Payload::Bytes(bytes), Some(path)) => write_atomically(path, &bytes),
            (Payload::Bytes(bytes), None) => {
                let mut stdout = std::io::stdout().lock();
                stdout
                    .write_all(&bytes)
                    .and_then(|()| stdout.flush())
                    .into_diagnostic()
                    .wrap_err("cannot write to stdout")
            }
        }
    }
}

/// An output streamed while the command runs, written for real only
/// when it succeeds: to a temporary file beside `-o FILE` (renamed over it
/// by [`Spool::commit`], like [`write_atomically`]), or, for stdout, to an
/// anonymous temporary file copied to stdout at the end (so a failed run
/// prints nothing, as before streaming). Dropping a spool removes it.
pub struct Spool {
    file: std::fs::File,
    /// The named temporary file beside the target, and the target.
    target: Option<(tempfile::TempPath, std::path::PathBuf)>,
}

impl Spool {
    /// A spool for `output` (`None`: stdout).
    pub fn new(output: Option<&Path>) -> miette::Result<Spool> {
        match output {
            Some(path) => {
                check_output_path(path)?;
                let temp = temporary_beside(path)?;
                let (file, temp_path) = temp.into_parts();
                Ok(Spool {
                    file,
                    target: Some((temp_path, path.to_path_buf())),
                })
            }
            None => Ok(Spool {
                file: tempfile::tempfile().map_err(|e| {
                    miette!(
                        help = "check that the temporary folder (TMPDIR) can be written to",
                        "cannot buffer the output: {}",
                        plain_io_error(&e)
                    )
                })?,
                target: None,
            }),
        }
    }

    /// Another temporary file in the same place (for what an emitter
    /// must hold until the end, like a BVH's frames).
    pub fn scratch(&self) -> miette::Result<std::fs::File> {
        let made = match &self.target {
            Some((_, path)) => tempfile::tempfile_in(folder_of(path)),
            None => tempfile::tempfile(),
        };
        made.map_err(|e| {
            miette!(
                help = "check that the output's folder (or TMPDIR, for stdout) can be written to",
                "cannot create a temporary file for the output: {}",
                plain_io_error(&e)
            )
        })
    }

    /// A handle on the file the output is written into (the same open
    /// file, so that a writer can own it while the spool waits for
    /// [`Spool::commit`]). What a spool for stdout holds is copied, never
    /// synced, so it is not written back.
    pub fn file(&self) -> miette::Result<WriteBack> {
        let file = self.file.try_clone().map_err(|e| {
            miette!(
                "cannot write the output: cannot open its temporary file again: {}",
                plain_io_error(&e)
            )
        })?;
        let path = self.target.as_ref().map(|(temp, _)| temp.as_ref());
        Ok(WriteBack::new(file, path))
    }

    /// Writes the spooled output: renames it over the target (after
    /// syncing it), or copies it to stdout.
    pub fn commit(mut self) -> miette::Result<()> {
        use std::io::Seek;
        match self.target.take() {
            Some((temp, path)) => {
                let name = path.display();
                check_output_path(&path)?;
                self.file.sync_all().map_err(|e| cannot_write(&name, &e))?;
                temp.persist(&path)
                    .map_err(|e| cannot_write(&name, &e.error))?;
                Ok(())
            }
            None => {
                let mut stdout = std::io::stdout().lock();
                self.file
                    .seek(std::io::SeekFrom::Start(0))
                    .and_then(|_| std::io::copy(&mut self.file, &mut stdout))
                    .and_then(|_| stdout.flush())
                    .map_err(|e| miette!("cannot write to stdout: {}", plain_io_error(&e)))
            }
        }
    }
}

/// An output file being written, whose data is synced to disk as it
/// grows, on a thread of its own, so that the sync before the rename waits
/// for the last stretch only: syncing a 56 MB BVH written whole took 60 to
/// 100 ms after a 0.7 s build, all of it after the work was done (starting
/// the write-back of each stretch with `sync_file_range` left 60 ms: most
/// of a sync is the file system's commit, which only a sync does).
pub struct WriteBack {
    file: std::fs::File,
    /// The file's path, for the syncing thread's own handle; `None`: no
    /// syncing (a spool for stdout is copied, never synced).
    path: Option<std::path::PathBuf>,
    /// Bytes written since the last sync was asked for.
    unsynced: u64,
    /// Wakes the syncing thread (made at the first full stretch).
    syncer: Option<std::sync::mpsc::SyncSender<()>>,
}

impl WriteBack {
    /// The bytes between syncs: a sync costs about 10 ms of the disk's
    /// time whatever its size, and the last stretch is what is left to wait
    /// for.
    const STRETCH: u64 = 8 << 20;

    /// A writer of `file`, whose path is `path` (`None`: never synced).
    fn new(file: std::fs::File, path: Option<&Path>) -> WriteBack {
        WriteBack {
            file,
            path: path.map(Path::to_path_buf),
            unsynced: 0,
            syncer: None,
        }
    }

    /// Asks the syncing thread for a sync, making it first; a sync already
    /// waiting covers this one. Only a hint: the thread syncs through its
    /// own handle, so the final sync still sees any error of the disk, and
    /// where the thread cannot be made the final sync does all the work.
    fn ask_for_sync(&mut self) {
        if self.syncer.is_none() {
            let Some(path) = self.path.take() else {
                return;
            };
            let (wake, woken) = std::sync::mpsc::sync_channel::<()>(1);
            let made = std::thread::Builder::new()
                .name("skelc-sync".to_string())
                .spawn(move || {
                    let Ok(file) = std::fs::OpenOptions::new().write(true).open(path) else {
                        return;
                    };
                    while woken.recv().is_ok() {
                        let _ = file.sync_data();
                    }
                });
            if made.is_err() {
                return;
            }
            self.syncer = Some(wake);
        }
        if let Some(wake) = &self.syncer {
            let _ = wake.try_send(());
        }
    }
}

impl Write for WriteBack {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        let written = self.file.write(bytes)?;
        self.unsynced += written as u64;
        if self.unsynced >= WriteBack::STRETCH {
            self.unsynced = 0;
            self.ask_for_sync();
        }
        Ok(written)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl std::io::Read for WriteBack {
    fn read(&mut self, bytes: &mut [u8]) -> std::io::Result<usize> {
        self.file.read(bytes)
    }
}

impl std::io::Seek for WriteBack {
    fn seek(&mut self, to: std::io::SeekFrom) -> std::io::Result<u64> {
        self.file.seek(to)
    }
}

impl crate::emit::bvh::Rewritable for WriteBack {
    fn truncate_to(&mut self, len: u64) -> std::io::Result<()> {
        self.file.set_len(len)
    }
}

/// A named temporary file in the folder of `path`, to be renamed over it,
/// with the mode the output must end with: that of the file it replaces,
/// or for a new file the one the umask gives any new file (0644 under
/// 0022). The temporary file's own default, 0600, would otherwise become
/// the output's, and colleagues could no longer read it.
fn temporary_beside(path: &Path) -> miette::Result<tempfile::NamedTempFile> {
    let dir = folder_of(path);
    let cannot_create = |e: std::io::Error| {
        miette!(
            help = format!(
                "check that the folder `{}` can be written to",
                dir.display()
            ),
            "cannot write `{}`: cannot create a file in its folder: {}",
            path.display(),
            plain_io_error(&e)
        )
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".skelc-").suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // Asked for at creation, so that the umask applies as it does to
        // any file a program creates.
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let temp = builder.tempfile_in(dir).map_err(cannot_create)?;
    // A file being replaced keeps its mode exactly, whatever the umask.
    if let Ok(replaced) = std::fs::metadata(path) {
        if replaced.is_file() {
            temp.as_file()
                .set_permissions(replaced.permissions())
                .map_err(|e| cannot_write(&path.display(), &e))?;
        }
    }
    Ok(temp)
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

    /// Several stretches, written in pieces of odd sizes, with a seek back
    /// into the middle (as a BVH's head is rewritten): the file is what was
    /// written, whether or not the syncing thread ran.
    #[test]
    fn outputs_synced_as_they_grow_hold_exactly_what_was_written() {
        use std::io::{Seek, SeekFrom};
        let dir = tempfile::tempdir().expect("a temporary directory");
        let target = dir.path().join("out.bvh");
        let mut expected: Vec<u8> = (0..(2 * WriteBack::STRETCH + 12_345))
            .map(|i| (i % 251) as u8)
            .collect();
        let spool = Spool::new(Some(&target)).expect("a spool");
        let mut out = spool.file().expect("its file");
        for piece in expected.chunks(65_521) {
            out.write_all(piece).expect("written");
        }
        out.seek(SeekFrom::Start(1_000)).expect("sought");
        out.write_all(b"HEAD").expect("written");
        expected[1_000..1_004].copy_from_slice(b"HEAD");
        out.flush().expect("flushed");
        drop(out);
        spool.commit().expect("committed");
        assert!(std::fs::read(&target).expect("read") == expected);
        let whole = dir.path().join("whole.json");
        write_atomically(&whole, &expected).expect("written");
        assert!(std::fs::read(&whole).expect("read") == expected);
        let leftovers = std::fs::read_dir(dir.path()).expect("list").count();
        assert_eq!(leftovers, 2, "no temporary files are left behind");
    }
}
