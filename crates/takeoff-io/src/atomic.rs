//! Writing outputs so that results are never lost or half-written, and checksums.

use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use crate::error::IoError;

/// Writes `bytes` to `path` atomically.
///
/// The bytes go to a temporary file in the same folder, which is flushed to disk (`fsync`)
/// and then renamed over `path`, so a reader sees either the old file or the complete new
/// one, never a partial file, even if the process dies midway. Without `overwrite`, an
/// existing `path` is left untouched and the error ([`IoError::AlreadyExists`]) says so.
///
/// The existence check and the rename are two steps: two processes racing for the same new
/// name can both succeed, the later one winning. Outputs of one `takeoff` run are distinct.
///
/// ```
/// # let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("result.json");
/// takeoff_io::write_atomic(&path, b"{}", false).unwrap();
/// let again = takeoff_io::write_atomic(&path, b"{\"new\": 1}", false).unwrap_err();
/// assert!(matches!(again, takeoff_io::IoError::AlreadyExists { .. }));
/// assert!(again.to_string().contains("already exists and was left untouched"));
/// takeoff_io::write_atomic(&path, b"{\"new\": 1}", true).unwrap();
/// assert_eq!(std::fs::read(&path).unwrap(), b"{\"new\": 1}");
/// ```
pub fn write_atomic(path: &Path, bytes: &[u8], overwrite: bool) -> Result<(), IoError> {
    let write_err = |source| IoError::Write {
        path: path.to_path_buf(),
        source,
    };
    if !overwrite && fs::symlink_metadata(path).is_ok() {
        return Err(IoError::AlreadyExists {
            path: path.to_path_buf(),
        });
    }
    let dir = folder_of(path);
    let name = path
        .file_name()
        .ok_or_else(|| write_err(std::io::Error::other("the path has no file name")))?;
    let (tmp, mut file) = create_temporary(&dir, &name.to_string_lossy()).map_err(write_err)?;
    let result = (|| {
        file.write_all(bytes)?;
        file.sync_all()?;
        drop(file);
        fs::rename(&tmp, path)?;
        // Make the rename itself durable. Opening a directory fails on some platforms;
        // the data are already safe then, so that failure is ignored.
        if let Ok(d) = File::open(&dir) {
            let _ = d.sync_all();
        }
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.map_err(write_err)
}

/// Creates a new, uniquely named hidden file `.NAME.tmpN` in `dir`.
fn create_temporary(dir: &Path, name: &str) -> std::io::Result<(PathBuf, File)> {
    let pid = std::process::id();
    let mut last = None;
    for attempt in 0..1000u32 {
        let tmp = dir.join(format!(".{name}.{pid}.{attempt}.tmp"));
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last.unwrap_or_else(|| std::io::Error::other("no free temporary name")))
}

/// The SHA-256 of `bytes` as 64 lowercase hex digits.
///
/// ```
/// assert_eq!(
///     takeoff_io::sha256_hex(b"abc"),
///     "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
/// );
/// ```
pub fn sha256_hex(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    let mut out = String::with_capacity(64);
    for b in digest {
        out.push(char::from(b"0123456789abcdef"[usize::from(b >> 4)]));
        out.push(char::from(b"0123456789abcdef"[usize::from(b & 15)]));
    }
    out
}

/// The folder that holds `path`: where its temporary file is written, and the folder
/// opened and synced after the rename. Its parent, or `.` for a bare file name, whose parent
/// is the empty path (which names the same place for joining but cannot be opened, so that
/// the rename would never be synced).
fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A temporary name already taken (a leftover of an earlier run of this process id)
    /// is skipped for the next: the write succeeds, the leftover is left alone, and no
    /// temporary file of this write remains.
    #[test]
    fn a_taken_temporary_name_is_skipped() {
        let dir = tempfile::tempdir().unwrap();
        let taken = dir
            .path()
            .join(format!(".out.json.{}.0.tmp", std::process::id()));
        fs::write(&taken, b"leftover").unwrap();
        let path = dir.path().join("out.json");
        write_atomic(&path, b"new", false).unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"new");
        assert_eq!(fs::read(&taken).unwrap(), b"leftover");
        let names: Vec<String> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names.len(), 2, "{names:?}");
    }

    #[test]
    fn writes_refuses_and_overwrites() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.json");
        write_atomic(&path, b"first", false).unwrap();
        let err = write_atomic(&path, b"second", false).unwrap_err();
        assert!(matches!(err, IoError::AlreadyExists { .. }));
        assert!(err.to_string().ends_with("already exists and was left untouched; ask to overwrite it, or choose another output name"));
        assert_eq!(fs::read(&path).unwrap(), b"first");
        write_atomic(&path, b"second", true).unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        // No temporary file is left behind.
        let names: Vec<_> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[test]
    fn missing_folder_is_a_write_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("no/such/folder/out.json");
        let err = write_atomic(&path, b"x", false).unwrap_err();
        assert!(matches!(err, IoError::Write { .. }));
        assert!(err.to_string().contains("out.json"));
    }

    #[test]
    fn sha256_of_empty_input() {
        // FIPS 180-2 test vector.
        assert_eq!(
            sha256_hex(b""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
    }

    #[test]
    fn a_bare_file_name_is_written_and_synced_in_the_current_folder() {
        // Rule: the folder of `out.json` is `.`, one that can be opened to sync the
        // rename; a path with a folder keeps it.
        // Source: by hand (std::path docs): Path::new("out.json").parent() is Some(""),
        // and File::open("") fails (ENOENT); "results/out.json" has parent "results",
        // "/out.json" has parent "/".
        assert_eq!(
            folder_of(Path::new("out.json")),
            Path::new("."),
            "a bare file name lives in the current folder"
        );
        assert!(
            File::open(folder_of(Path::new("out.json"))).is_ok(),
            "the folder of a bare file name must open, to sync the rename"
        );
        assert_eq!(
            folder_of(Path::new("results/out.json")),
            Path::new("results")
        );
        assert_eq!(folder_of(Path::new("/out.json")), Path::new("/"));
    }
}
