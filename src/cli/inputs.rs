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

/// Reads a `.skel` or `.xml` file into `sources`.
///
/// `Err` is a failure to run (the file cannot be read at all). A file that
/// can be read but is not acceptable text (too large, not UTF-8, NUL bytes)
/// gives `Ok` with a diagnostic and no usable file.
pub fn read_source(
    path: &Path,
    sources: &mut SourceMap,
) -> miette::Result<Result<FileId, Diagnostic>> {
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
    Ok(add_text(name, bytes, sources))
}

/// Checks that `bytes` are acceptable text and adds them to `sources`. A
/// leading UTF-8 byte-order mark is kept in the text (parsers skip it) so
/// that spans are byte offsets of the file as it is on disk.
pub fn add_text(
    name: String,
    bytes: Vec<u8>,
    sources: &mut SourceMap,
) -> Result<FileId, Diagnostic> {
    match String::from_utf8(bytes) {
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
        Err(err) => {
            let offset = err.utf8_error().valid_up_to();
            let lossy = String::from_utf8_lossy(err.as_bytes()).into_owned();
            // In the lossy text the bad byte became U+FFFD at the same offset.
            let end = lossy[offset..]
                .chars()
                .next()
                .map_or(offset, |c| offset + c.len_utf8());
            let id = sources.add(name.clone(), lossy);
            Err(Diagnostic::new(
                &codes::INVALID_UTF8,
                format!("`{name}` is not valid UTF-8: invalid byte at byte offset {offset}"),
            )
            .with_primary(Span::new(id, offset..end), "not UTF-8")
            .with_help("re-save the file as UTF-8 (ASCII is valid UTF-8)"))
        }
    }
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

/// Loads `use "PATH"` files relative to the importing file.
#[derive(Debug, Default)]
pub struct FsLoader;

impl Loader for FsLoader {
    fn load(&mut self, from: &str, path: &str) -> Result<Loaded, String> {
        let base = Path::new(from).parent().unwrap_or(Path::new(""));
        let mut full: PathBuf = base.join(path);
        if full.extension().is_none() {
            full.set_extension("skel");
        }
        let key = std::fs::canonicalize(&full)
            .map_err(|e| format!("cannot open `{}`: {}", full.display(), plain_io_error(&e)))?;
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
        Ok(Loaded {
            name: full.display().to_string(),
            key: key.display().to_string(),
            text,
        })
    }
}

/// An I/O error in plain words, without the OS error number.
pub fn plain_io_error(err: &std::io::Error) -> String {
    match err.kind() {
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ => {
            let text = err.to_string();
            match text.find(" (os error") {
                Some(i) => text[..i].to_string(),
                None => text,
            }
        }
    }
}
