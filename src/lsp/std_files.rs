//! The std files an editor opens when the user follows `use "std/NAME"`:
//! the binary's own copy (`std_skeletons`), written once into a folder of
//! the system's temporary directory and made read-only, so that every
//! editor can open them as plain files and nobody edits them by mistake.
//! The folder's name holds the version and a hash of the texts, so a
//! newer skelc never shows an older copy.

use std::path::PathBuf;
use std::sync::OnceLock;

/// The folder holding the copies, once written; `None` if it could not be.
fn folder() -> Option<&'static PathBuf> {
    static FOLDER: OnceLock<Option<PathBuf>> = OnceLock::new();
    FOLDER.get_or_init(write_all).as_ref()
}

fn write_all() -> Option<PathBuf> {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for (name, text) in crate::std_skeletons::FILES {
        for byte in name.bytes().chain(text.bytes()) {
            hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    let dir = std::env::temp_dir().join(format!(
        "skelc-std-{}-{:08x}",
        env!("CARGO_PKG_VERSION"),
        hash as u32
    ));
    std::fs::create_dir_all(&dir).ok()?;
    for (name, text) in crate::std_skeletons::FILES {
        let path = dir.join(format!("{name}.skel"));
        if std::fs::read_to_string(&path).is_ok_and(|t| t == *text) {
            continue;
        }
        // Written beside and renamed, so a reader never sees half a file.
        let partial = dir.join(format!(".{name}.{}.partial", std::process::id()));
        std::fs::write(&partial, text).ok()?;
        if let Ok(metadata) = std::fs::metadata(&partial) {
            let mut permissions = metadata.permissions();
            permissions.set_readonly(true);
            let _ = std::fs::set_permissions(&partial, permissions);
        }
        std::fs::rename(&partial, &path).ok()?;
    }
    Some(dir)
}

/// The read-only copy of `std/NAME`, if skelc ships `NAME`.
pub fn path(name: &str) -> Option<PathBuf> {
    crate::std_skeletons::get(name)?;
    Some(folder()?.join(format!("{name}.skel")))
}

/// The std name (`human`) of a path in the copies' folder.
pub fn name_of(path: &std::path::Path) -> Option<&'static str> {
    let dir = folder()?;
    if path.parent()? != dir.as_path() {
        return None;
    }
    let stem = path.file_stem()?.to_str()?;
    crate::std_skeletons::FILES
        .iter()
        .map(|(n, _)| *n)
        .find(|n| *n == stem)
}
