//! Reading input files into the [`SourceMap`]: size limits, UTF-8, and the
//! file-system [`Loader`] for `use`.

use std::path::{Path, PathBuf};

use miette::miette;

use crate::diagnostics::{codes, Diagnostic};
use crate::resolve::{Loaded, Loader};
use crate::source::{FileId, SourceMap, Span};

/// The largest `.skel` or `.xml` file skelc reads. Skeleton definitions are
/// kilobytes; this bounds memory for a wrong or hostile input.
pub const MAX_SOURCE_BYTES: u64 = 16 * 1024 * 1024;

/// The name diagnostics give the text read from standard input (`-`).
pub const STDIN_NAME: &str = "<stdin>";

/// The std file a command-line path names, as `use` names them: `std/NAME`
/// (or `std/NAME.skel`) is the file shipped inside skelc when skelc ships
/// `NAME`, whatever the current folder holds. Returns `NAME`.
pub fn std_file(path: &Path) -> Option<&'static str> {
    crate::std_skeletons::std_name(path.to_str()?)
}

/// The failure to run for `std/NAME` that skelc does not ship (and that is
/// no file on disk either), with the closest std names.
fn unknown_std_file(path: &Path) -> Option<miette::Report> {
    let text = path.to_str()?;
    text.strip_prefix("std/")?;
    if path.exists() {
        return None;
    }
    let shipped: Vec<String> = crate::std_skeletons::FILES
        .iter()
        .map(|(n, _)| format!("std/{n}"))
        .collect();
    let shipped: Vec<&str> = shipped.iter().map(String::as_str).collect();
    let wanted = text.strip_suffix(".skel").unwrap_or(text);
    let close = crate::resolve::suggest::suggest(wanted, shipped.iter().copied());
    let help = crate::resolve::suggest::did_you_mean(&close).unwrap_or_else(|| {
        format!(
            "the std files are {}",
            crate::resolve::suggest::list(&shipped)
        )
    });
    Some(miette!(
        help = help,
        "cannot read `{text}`: skelc ships no such std file"
    ))
}

/// Reads a `.skel` or `.xml` file into `sources`; `std/NAME` is the std
/// file shipped inside skelc, named `std/NAME` in diagnostics (the same
/// stable name as when it is reached through `use`).
///
/// `Err` is a failure to run (the file cannot be read at all). A file that
/// can be read but is not acceptable text (too large, not UTF-8, NUL bytes)
/// gives `Ok` with a diagnostic and no usable file.
pub fn read_source(
    path: &Path,
    sources: &mut SourceMap,
) -> miette::Result<Result<FileId, Diagnostic>> {
    read_source_rereading(path, sources, |_| Err(None))
}

/// Like [`read_source`], for a format that can read some bytes that are
/// not UTF-8 (an OpenSim model's free text, `import::decode`): `reread`
/// gets the bytes of a file that is not valid UTF-8 and returns its text;
/// or refuses it (E0001) like any other (`Err(None)`), or naming the byte
/// at an offset with a note (`Err(Some((offset, note)))`), when the first
/// bytes that are not UTF-8 would have been read.
pub fn read_source_rereading(
    path: &Path,
    sources: &mut SourceMap,
    reread: impl FnOnce(&[u8]) -> Result<String, Option<(usize, String)>>,
) -> miette::Result<Result<FileId, Diagnostic>> {
    if let Some(name) = std_file(path) {
        let text = crate::std_skeletons::get(name).unwrap_or_default();
        return Ok(Ok(sources.add(format!("std/{name}"), text)));
    }
    if let Some(report) = unknown_std_file(path) {
        return Err(report);
    }
    let name = path.display().to_string();
    let metadata = std::fs::metadata(path).map_err(|e| cannot_read(&name, &e))?;
    if metadata.is_dir() {
        return Err(miette!(
            help = "pass a .skel or .xml file",
            "`{name}` is a directory, not a file"
        ));
    }
    if metadata.len() > MAX_SOURCE_BYTES {
        let id = sources.add(name.clone(), String::new());
        return Ok(Err(Diagnostic::new(
            &codes::FILE_TOO_LARGE,
            format!(
                "`{name}` is {} bytes, more than the {} bytes skelc reads from a skeleton file",
                metadata.len(),
                MAX_SOURCE_BYTES
            ),
        )
        .with_primary(Span::new(id, 0..0), "this file")
        .with_help("check that this is the skeleton file you meant to pass")));
    }
    let bytes = std::fs::read(path).map_err(|e| cannot_read(&name, &e))?;
    if std::str::from_utf8(&bytes).is_err() {
        match reread(&bytes) {
            Ok(text) => return Ok(Ok(sources.add(name, text))),
            Err(Some((offset, note))) => {
                let lossy = String::from_utf8_lossy(&bytes).into_owned();
                // The byte's place in the lossy text: after the lossy text
                // of the bytes before it.
                let start = String::from_utf8_lossy(bytes.get(..offset).unwrap_or(&bytes)).len();
                if lossy.is_char_boundary(start) {
                    let end = lossy[start..]
                        .chars()
                        .next()
                        .map_or(start, |c| start + c.len_utf8());
                    return Ok(Err(
                        not_utf8(name, lossy, offset, start..end, sources).with_note(note)
                    ));
                }
            }
            Err(None) => {}
        }
    }
    Ok(add_text(name, bytes, sources))
}

/// Reads standard input (`skelc fmt -`) into `sources` as [`STDIN_NAME`],
/// with the limits of a file: `Ok(Err)` with a diagnostic when it is too
/// large or not acceptable text.
pub fn read_stdin(sources: &mut SourceMap) -> miette::Result<Result<FileId, Diagnostic>> {
    use std::io::Read as _;
    let mut bytes = Vec::new();
    std::io::stdin()
        .lock()
        .take(MAX_SOURCE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| {
            miette!(
                help = "pass the text on standard input, e.g. `skelc fmt - < human.skel`",
                "cannot read standard input: {}",
                plain_io_error(&e)
            )
        })?;
    if bytes.len() as u64 > MAX_SOURCE_BYTES {
        let id = sources.add(STDIN_NAME, String::new());
        return Ok(Err(Diagnostic::new(
            &codes::FILE_TOO_LARGE,
            format!(
                "standard input holds more than the {MAX_SOURCE_BYTES} bytes skelc reads from a skeleton file"
            ),
        )
        .with_primary(Span::new(id, 0..0), "this input")
        .with_help("check that this is the skeleton text you meant to pass")));
    }
    Ok(add_text(STDIN_NAME.to_string(), bytes, sources))
}

/// Checks that `bytes` are acceptable text and adds them to `sources`. A
/// leading UTF-8 byte-order mark is kept in the text (parsers skip it) so
/// that spans are byte offsets of the file as it is on disk.
pub fn add_text(
    name: String,
    bytes: Vec<u8>,
    sources: &mut SourceMap,
) -> Result<FileId, Diagnostic> {
    match crate::source::decode_utf8(bytes) {
        Ok(text) => {
            if let Some(nul) = text.find('\0') {
                // NUL bytes are shown as the visible symbol for NUL; the file
                // is refused, so its spans need not match the bytes on disk
                // after the first NUL, and columns count characters anyway.
                let id = sources.add(name.clone(), text.replace('\0', "\u{2400}"));
                return Err(Diagnostic::new(
                    &codes::NUL_BYTE,
                    format!("`{name}` contains a NUL byte at byte offset {nul}"),
                )
                .with_primary(
                    Span::new(id, nul..nul + '\u{2400}'.len_utf8()),
                    "NUL byte here",
                )
                .with_help("re-save the file as UTF-8 text"));
            }
            Ok(sources.add(name, text))
        }
        // The valid text before the first bad byte is the same in the
        // lossy text, so its offset there is the byte offset of the file.
        Err(crate::source::NotUtf8 { lossy, bad }) => {
            Err(not_utf8(name, lossy, bad.start, bad, sources))
        }
    }
}

/// E0001 for the byte at `offset` of the file `name`, which is `bad` in its
/// `lossy` text.
fn not_utf8(
    name: String,
    lossy: String,
    offset: usize,
    bad: std::ops::Range<usize>,
    sources: &mut SourceMap,
) -> Diagnostic {
    let id = sources.add(name.clone(), lossy);
    Diagnostic::new(
        &codes::INVALID_UTF8,
        format!("`{name}` is not valid UTF-8: invalid byte at byte offset {offset}"),
    )
    .with_primary(Span::new(id, bad), "not UTF-8")
    .with_help("re-save the file as UTF-8 (ASCII is valid UTF-8)")
}

/// The read buffer of a capture: large enough that a 190 MB capture is
/// read in few system calls, small enough to keep memory flat.
pub const CAPTURE_BUFFER_BYTES: usize = 256 * 1024;

/// A capture file opened and its header read: the reader and the header's
/// warnings, or the errors that stopped it.
pub type OpenedCapture = Result<
    (
        crate::capture::CaptureReader<std::io::BufReader<std::fs::File>>,
        Vec<crate::diagnostics::Diagnostic>,
    ),
    Vec<crate::diagnostics::Diagnostic>,
>;

/// Reads the header of a capture file (TRC or C3D, by content) opened by
/// [`open_capture`], through the one read buffer every command uses, and
/// makes the choices on its labels: the subject whose prefix rules leave
/// out (`subject`, from `--subject`, or the only one; E0316 for one the
/// capture does not hold), and, for a C3D that repeats labels, the copies
/// that are a gap in every frame, which rules leave out (found by a pass
/// over the file before it is read again from its start).
pub fn read_capture_header(
    name: &str,
    file: std::fs::File,
    sources: &mut crate::source::SourceMap,
    unit: Option<super::build::SceneUnit>,
    subject: Option<&str>,
) -> OpenedCapture {
    use std::io::Seek as _;
    let options = crate::capture::OpenOptions {
        unit: unit.map(super::build::SceneUnit::unit),
    };
    let rewind = file.try_clone().ok();
    let open = |file: std::fs::File, sources: &mut crate::source::SourceMap| {
        let input = std::io::BufReader::with_capacity(CAPTURE_BUFFER_BYTES, file);
        let (mut reader, warnings) = crate::capture::open(name, input, sources, options)?;
        reader.choose_subject(subject).map_err(|d| vec![d])?;
        OpenedCapture::Ok((reader, warnings))
    };
    let (reader, warnings) = open(file, sources)?;
    if !reader.header().has_repeated_labels() {
        return Ok((reader, warnings));
    }
    // Not a file that can be read twice (a pipe): every copy is kept.
    let Some(mut again) = rewind.filter(|mut f| f.stream_position().is_ok()) else {
        return Ok((reader, warnings));
    };
    let labels = reader.header().marker_row_span;
    // The pass's own problems are those of the reading that follows.
    let (summary, _) = reader.summarize(&mut crate::source::SourceMap::new());
    if let Err(err) = again.rewind() {
        return Err(vec![Diagnostic::new(
            &codes::NOT_A_TRC,
            format!(
                "`{name}` could not be read again from its start: {}",
                plain_io_error(&err)
            ),
        )
        .with_primary(labels, "its repeated labels need a second reading")
        .with_help("check that the file is readable and not being written to")]);
    }
    let (mut reader, mut warnings) = open(again, sources)?;
    reader.drop_empty_copies(&summary, &mut warnings);
    Ok((reader, warnings))
}

/// Opens a capture (TRC or C3D: [`read_capture_header`] tells them
/// apart by content) for reading. `Err` (a failure to run) when it is
/// missing, unreadable or a directory, in plain words.
pub fn open_capture(path: &Path) -> miette::Result<std::fs::File> {
    let name = path.display().to_string();
    if path.is_dir() {
        return Err(miette!(
            help = "pass a .trc or .c3d file",
            "`{name}` is a directory, not a capture"
        ));
    }
    std::fs::File::open(path).map_err(|e| cannot_read(&name, &e))
}

/// The failure to run when an input cannot be read: the reason in plain
/// words and what to check.
pub fn cannot_read(name: &str, err: &std::io::Error) -> miette::Report {
    let help = match err.kind() {
        std::io::ErrorKind::NotFound => {
            "check the path; a relative path starts at the current directory"
        }
        std::io::ErrorKind::PermissionDenied => "check the file's permissions",
        _ => "check that the file exists and can be read",
    };
    miette!(help = help, "cannot read `{name}`: {}", plain_io_error(err))
}

/// Loads `use "PATH"` files relative to the importing file, and remembers
/// which files it read (the outputs must not overwrite them).
#[derive(Debug, Default)]
pub struct FsLoader {
    read: Vec<PathBuf>,
}

impl FsLoader {
    /// Every file loaded so far, as the paths it was looked for at.
    pub fn files_read(self) -> Vec<PathBuf> {
        self.read
    }
}

impl Loader for FsLoader {
    fn load(&mut self, from: &str, path: &str) -> Result<Loaded, String> {
        let base = Path::new(from).parent().unwrap_or(Path::new(""));
        let mut full: PathBuf = base.join(path);
        if full.extension().is_none() {
            full.set_extension("skel");
        }
        // The resolver's message already names `path`; name the file looked
        // for only when it differs (another folder, `.skel` added).
        let key = std::fs::canonicalize(&full).map_err(|e| {
            if full == Path::new(path) {
                plain_io_error(&e)
            } else {
                format!("looked for `{}`: {}", full.display(), plain_io_error(&e))
            }
        })?;
        let metadata = std::fs::metadata(&key).map_err(|e| plain_io_error(&e))?;
        if metadata.len() > MAX_SOURCE_BYTES {
            return Err(format!(
                "`{}` is larger than {} bytes",
                full.display(),
                MAX_SOURCE_BYTES
            ));
        }
        let bytes = std::fs::read(&key).map_err(|e| plain_io_error(&e))?;
        let text = String::from_utf8(bytes).map_err(|e| {
            format!(
                "`{}` is not valid UTF-8 (invalid byte at offset {})",
                full.display(),
                e.utf8_error().valid_up_to()
            )
        })?;
        let name = full.display().to_string();
        self.read.push(full);
        Ok(Loaded {
            name,
            key: key.display().to_string(),
            text,
        })
    }
}

pub use crate::source::plain_io_error;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnostics::render;

    #[test]
    fn a_file_above_the_limit_is_refused_with_e0002_without_reading_it() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let path = dir.path().join("huge.skel");
        // A sparse file: the limit is checked on the size, so no disk space
        // or reading is needed.
        let file = std::fs::File::create(&path).expect("create");
        file.set_len(MAX_SOURCE_BYTES + 1).expect("set_len");
        let mut sources = SourceMap::new();
        let diagnostic = read_source(&path, &mut sources)
            .expect("the file can be opened")
            .expect_err("the file is too large");
        assert_eq!(diagnostic.code.id, "E0002");
        let label = diagnostic.primary().expect("a primary label");
        assert_eq!(sources.name(label.span.file), path.display().to_string());
        let short = render::short(&diagnostic, &sources);
        assert!(short.contains(":1:1: error[E0002]: `"), "{short}");
        assert!(
            short.contains("is 16777217 bytes, more than the 16777216 bytes"),
            "{short}"
        );
    }

    #[test]
    fn missing_files_and_directories_cannot_run_and_say_why_in_plain_words() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let mut sources = SourceMap::new();
        let missing =
            read_source(&dir.path().join("nope.skel"), &mut sources).expect_err("cannot run");
        let text = format!("{missing}");
        assert!(text.ends_with("nope.skel`: no such file"), "{text}");
        assert!(!text.contains("os error"), "{text}");
        let help = missing.help().map(|h| h.to_string()).unwrap_or_default();
        assert!(help.contains("check the path"), "{help}");
        let folder = read_source(dir.path(), &mut sources).expect_err("cannot run");
        assert!(format!("{folder}").contains("is a directory"), "{folder}");
    }

    #[test]
    fn invalid_utf8_is_labelled_at_the_first_bad_byte() {
        let mut sources = SourceMap::new();
        let diagnostic = add_text("a.skel".into(), b"ab\ncd\xffe".to_vec(), &mut sources)
            .expect_err("not UTF-8");
        assert_eq!(diagnostic.code.id, "E0001");
        let label = diagnostic.primary().expect("a primary label");
        assert_eq!(sources.slice(label.span), "\u{fffd}");
        assert_eq!(
            sources
                .get(label.span.file)
                .line_column(label.span.start as usize),
            (2, 3)
        );
    }
}
