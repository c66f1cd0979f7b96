//! Reading the bytes of an input file ([`read_input`]): regular files only, and no more than
//! a stated size.
//!
//! A FIFO (named pipe) given as a trial would block the reader until something writes to it,
//! and a device such as `/dev/zero` never ends; neither is a recording. So every input file
//! (trial, sidecar, manifest) must be a regular file (a symbolic link to one is fine), and its
//! size is bounded before it is read ([`FileRole::limit`]): the whole file is held in memory,
//! and the parsed columns take about as much again, so the bound is also what the reader can
//! promise to hold.

use std::io::Read;
use std::path::Path;

use crate::error::IoError;

/// The largest text trial (`.csv`, `.tsv`, `.txt`, `.mot`, `.sto`), bytes: 256 MiB, about 40
/// minutes of time and 20 force channels at 2 kHz. Reading one takes at most about four
/// times its size in memory (the bytes and the parsed columns).
pub const MAX_TEXT_TRIAL_BYTES: u64 = 256 << 20;
/// The largest C3D trial, bytes: 1 GiB (marker data included; only the analog data of one
/// plate are kept).
pub const MAX_C3D_TRIAL_BYTES: u64 = 1 << 30;
/// The largest sidecar, bytes (a sidecar holds a handful of keys).
pub const MAX_SIDECAR_BYTES: u64 = 1 << 20;
/// The largest squad manifest, bytes (one short row per jump).
pub const MAX_MANIFEST_BYTES: u64 = 16 << 20;

/// What an input file is for: it decides the size limit and the words of the messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileRole {
    /// A text trial (CSV, TSV, TXT, OpenSim).
    TextTrial,
    /// A C3D trial.
    C3dTrial,
    /// A trial's JSON sidecar.
    Sidecar,
    /// A squad manifest.
    Manifest,
}

impl FileRole {
    /// The size limit for this kind of file, bytes.
    pub fn limit(self) -> u64 {
        match self {
            FileRole::TextTrial => MAX_TEXT_TRIAL_BYTES,
            FileRole::C3dTrial => MAX_C3D_TRIAL_BYTES,
            FileRole::Sidecar => MAX_SIDECAR_BYTES,
            FileRole::Manifest => MAX_MANIFEST_BYTES,
        }
    }

    /// How the file is named in messages.
    pub fn noun(self) -> &'static str {
        match self {
            FileRole::TextTrial | FileRole::C3dTrial => "trial file",
            FileRole::Sidecar => "sidecar",
            FileRole::Manifest => "manifest",
        }
    }

    fn too_large_fix(self) -> &'static str {
        match self {
            FileRole::TextTrial | FileRole::C3dTrial => {
                "cut the record to the take-off (a few seconds of flight, the contact and flight after it) and give that file"
            }
            FileRole::Sidecar => "a sidecar holds a few keys such as {\"mass_kg\": 72.0}; check that this is the sidecar",
            FileRole::Manifest => "split the squad into several manifests",
        }
    }
}

/// What a path that is not a regular file is, in words (`a folder`, `a FIFO (named pipe)`,
/// `a device`, `a socket`); `None` for a regular file.
pub fn not_a_file_kind(meta: &std::fs::Metadata) -> Option<&'static str> {
    let t = meta.file_type();
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some("a folder");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return Some("a FIFO (named pipe)");
        }
        if t.is_char_device() || t.is_block_device() {
            return Some("a device");
        }
        if t.is_socket() {
            return Some("a socket");
        }
    }
    Some("not a regular file")
}

/// A size in words, binary units: `2.0 GiB`, `256 MiB`, `12.5 KiB`, `3 bytes`.
pub(crate) fn size_words(bytes: u64) -> String {
    let b = bytes as f64;
    let (v, unit) = if bytes >= 1 << 30 {
        (b / f64::from(1u32 << 30), "GiB")
    } else if bytes >= 1 << 20 {
        (b / f64::from(1u32 << 20), "MiB")
    } else if bytes >= 1 << 10 {
        (b / 1024.0, "KiB")
    } else {
        return format!("{bytes} bytes");
    };
    let text = format!("{v:.1}");
    format!("{} {unit}", text.strip_suffix(".0").unwrap_or(&text))
}

/// The error for `path`, which exists but is `kind` instead of a regular file.
pub(crate) fn not_a_file(path: &Path, role: FileRole, kind: &'static str) -> IoError {
    let fix = match (role, kind) {
        (FileRole::Sidecar, _) => format!(
            "the sidecar must be a JSON file; remove or rename {} (or write the metadata into a file of that name)",
            path.display()
        ),
        (_, "a folder") => format!(
            "give the {} inside the folder, not the folder itself",
            role.noun()
        ),
        _ => format!(
            "save the data to a regular file first and give that (takeoff reads a {} whole, and a pipe or device may never end)",
            role.noun()
        ),
    };
    IoError::NotAFile {
        path: path.to_path_buf(),
        role: role.noun().to_string(),
        kind: kind.to_string(),
        fix,
    }
}

/// Reads the whole of `path` if it is a regular file of at most [`FileRole::limit`] bytes.
///
/// Errors: [`IoError::Read`] (missing, no permission), [`IoError::NotAFile`] (a folder, a
/// FIFO, a device: checked before the file is opened, so a FIFO never blocks),
/// [`IoError::TooLarge`] (checked from the size before reading, and again while reading for
/// a file that grows).
///
/// ```
/// use takeoff_io::file::{read_input, FileRole};
/// let dir = tempfile::tempdir().unwrap();
/// let err = read_input(dir.path(), FileRole::TextTrial).unwrap_err();
/// assert!(err.to_string().contains("is a folder, not a trial file"), "{err}");
/// ```
pub fn read_input(path: &Path, role: FileRole) -> Result<Vec<u8>, IoError> {
    let read_err = |source| IoError::Read {
        path: path.to_path_buf(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(read_err)?;
    if let Some(kind) = not_a_file_kind(&meta) {
        return Err(not_a_file(path, role, kind));
    }
    let limit = role.limit();
    let too_large = |bytes: u64| IoError::TooLarge {
        path: path.to_path_buf(),
        role: role.noun().to_string(),
        size: format!("{} ({bytes} bytes)", size_words(bytes)),
        limit: size_words(limit),
        fix: role.too_large_fix().to_string(),
    };
    if meta.len() > limit {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(read_err)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(read_err)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// Checks that `bytes` are not UTF-16 (or UTF-32) text, which a UTF-8 reader would see as
/// names full of NUL bytes: a UTF-16 byte-order mark, or NUL bytes in the first kilobyte.
/// The text readers (trial, sidecar, manifest) call it first.
pub fn check_not_utf16(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    let found = if bytes.starts_with(&[0xFF, 0xFE]) {
        Some("UTF-16 (little-endian, with a byte-order mark)")
    } else if bytes.starts_with(&[0xFE, 0xFF]) {
        Some("UTF-16 (big-endian, with a byte-order mark)")
    } else {
        let head = &bytes[..bytes.len().min(1024)];
        let nuls = head.iter().filter(|b| **b == 0).count();
        if nuls == 0 {
            None
        } else if nuls * 3 >= head.len() && head.len() >= 2 && head[1] == 0 {
            Some("UTF-16 (little-endian, without a byte-order mark)")
        } else if nuls * 3 >= head.len() && head.first() == Some(&0) {
            Some("UTF-16 (big-endian, without a byte-order mark)")
        } else {
            Some("binary data (it holds NUL bytes)")
        }
    };
    match found {
        Some(found) => Err(IoError::Encoding {
            path: path.to_path_buf(),
            found: found.to_string(),
        }),
        None => Ok(()),
    }
}

/// Whether `path` names something (a file, a folder, a FIFO ...), without opening it.
pub(crate) fn exists(path: &Path) -> Option<std::fs::Metadata> {
    std::fs::metadata(path).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_fifos_and_devices_are_refused_before_opening() {
        let dir = tempfile::tempdir().unwrap();
        let err = read_input(dir.path(), FileRole::TextTrial).unwrap_err();
        assert!(matches!(err, IoError::NotAFile { .. }), "{err}");
        assert!(
            err.to_string()
                .ends_with("give the trial file inside the folder, not the folder itself"),
            "{err}"
        );
        #[cfg(unix)]
        {
            let fifo = dir.path().join("pipe.csv");
            let ok = std::process::Command::new("mkfifo")
                .arg(&fifo)
                .status()
                .is_ok_and(|s| s.success());
            if ok {
                // Returns at once: a FIFO is never opened.
                let err = read_input(&fifo, FileRole::TextTrial).unwrap_err();
                assert!(
                    err.to_string()
                        .contains("is a FIFO (named pipe), not a trial file"),
                    "{err}"
                );
                let err = read_input(&fifo, FileRole::Sidecar).unwrap_err();
                assert!(err.to_string().contains("remove or rename"), "{err}");
            }
            let err = read_input(Path::new("/dev/zero"), FileRole::TextTrial).unwrap_err();
            assert!(err.to_string().contains("is a device"), "{err}");
        }
    }

    #[test]
    fn utf16_is_named_with_the_fix() {
        let utf16 = |bom: bool| {
            let mut b = if bom { vec![0xFF, 0xFE] } else { Vec::new() };
            for u in "time_s,fx_N,fy_N\n0,1,2\n".encode_utf16() {
                b.extend_from_slice(&u.to_le_bytes());
            }
            b
        };
        let p = Path::new("jump07.csv");
        let err = check_not_utf16(p, &utf16(true)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "jump07.csv: the file is saved as UTF-16 (little-endian, with a byte-order mark), not as UTF-8 text; save it as UTF-8 (in a spreadsheet: Save As, \"CSV UTF-8\"; in an editor: encoding UTF-8)"
        );
        let err = check_not_utf16(p, &utf16(false)).unwrap_err();
        assert!(
            err.to_string().contains("without a byte-order mark"),
            "{err}"
        );
        check_not_utf16(p, b"\xEF\xBB\xBFtime_s,fx_N,fy_N\n").unwrap();
    }

    #[test]
    fn big_endian_utf16_without_a_mark_is_told_by_its_zeros() {
        // By hand: the 23 characters of the text are 46 bytes in UTF-16BE, each high byte
        // 0 and first: 23 NULs, 23 × 3 = 69 ≥ 46 (a third of the bytes or more), the
        // first byte 0 and the second not. A text with one NUL in 101 bytes is binary.
        let mut be = Vec::new();
        for u in "time_s,fx_N,fy_N\n0,1,2\n".encode_utf16() {
            be.extend_from_slice(&u.to_be_bytes());
        }
        assert_eq!((be.len(), be.iter().filter(|b| **b == 0).count()), (46, 23));
        let p = Path::new("jump07.csv");
        let err = check_not_utf16(p, &be).unwrap_err();
        assert!(
            matches!(&err, IoError::Encoding { found, .. } if found == "UTF-16 (big-endian, without a byte-order mark)"),
            "UTF-16BE without a mark should be named so: {err}"
        );
        let mut one_nul = vec![0u8];
        one_nul.extend_from_slice(&[b'a'; 100]);
        let err = check_not_utf16(p, &one_nul).unwrap_err();
        assert!(
            matches!(&err, IoError::Encoding { found, .. } if found == "binary data (it holds NUL bytes)"),
            "1 NUL in 101 bytes is below a third: binary, not UTF-16: {err}"
        );
    }

    #[test]
    fn each_kind_of_file_too_large_gets_its_own_fix() {
        // The words of FileRole::too_large_fix, and a sidecar over its 1 MiB ends with them.
        let trial = "cut the record to the take-off (a few seconds of flight, the contact and flight after it) and give that file";
        assert_eq!(FileRole::TextTrial.too_large_fix(), trial);
        assert_eq!(FileRole::C3dTrial.too_large_fix(), trial);
        assert_eq!(
            FileRole::Sidecar.too_large_fix(),
            "a sidecar holds a few keys such as {\"mass_kg\": 72.0}; check that this is the sidecar"
        );
        assert_eq!(
            FileRole::Manifest.too_large_fix(),
            "split the squad into several manifests"
        );
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.json");
        std::fs::write(&path, vec![b' '; (MAX_SIDECAR_BYTES + 1) as usize]).unwrap();
        let err = read_input(&path, FileRole::Sidecar).unwrap_err();
        assert!(
            matches!(&err, IoError::TooLarge { fix, .. } if fix == FileRole::Sidecar.too_large_fix()),
            "the error should carry the sidecar's fix: {err}"
        );
        assert!(
            err.to_string()
                .ends_with("; check that this is the sidecar"),
            "the message should end with the fix: {err}"
        );
    }

    #[test]
    fn the_size_limit_is_stated() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.json");
        std::fs::write(&path, vec![b' '; (MAX_SIDECAR_BYTES + 1) as usize]).unwrap();
        let err = read_input(&path, FileRole::Sidecar).unwrap_err();
        assert!(matches!(err, IoError::TooLarge { .. }), "{err}");
        assert!(
            err.to_string()
                .contains("is 1 MiB (1048577 bytes), more than the 1 MiB a sidecar may have"),
            "{err}"
        );
        std::fs::write(&path, b"{}").unwrap();
        assert_eq!(read_input(&path, FileRole::Sidecar).unwrap(), b"{}");
        assert_eq!(size_words(2_100_000_000), "2 GiB");
        assert_eq!(size_words(256 << 20), "256 MiB");
    }

    #[test]
    fn sizes_are_named_in_binary_units() {
        assert_eq!(size_words(3), "3 bytes");
        assert_eq!(size_words(1023), "1023 bytes");
        assert_eq!(size_words(1024), "1 KiB");
        assert_eq!(size_words(12_800), "12.5 KiB");
        assert_eq!(size_words(256 << 20), "256 MiB");
        assert_eq!(size_words((1 << 20) - 1), "1024 KiB");
        assert_eq!(size_words(2 << 30), "2 GiB");
    }

    #[test]
    fn a_file_of_exactly_the_limit_is_read_and_one_byte_more_is_too_large() {
        let dir = tempfile::tempdir().unwrap();
        let at = dir.path().join("at.json");
        std::fs::write(&at, vec![b' '; MAX_SIDECAR_BYTES as usize]).unwrap();
        let bytes = read_input(&at, FileRole::Sidecar).unwrap();
        assert_eq!(bytes.len() as u64, MAX_SIDECAR_BYTES);
        let over = dir.path().join("over.json");
        std::fs::write(&over, vec![b' '; MAX_SIDECAR_BYTES as usize + 1]).unwrap();
        let err = read_input(&over, FileRole::Sidecar).unwrap_err();
        assert!(matches!(err, IoError::TooLarge { .. }), "{err}");
        assert_eq!(err.path(), Some(over.as_path()));
        let msg = err.to_string();
        assert!(msg.contains("1 MiB (1048577 bytes)"), "{msg}");
    }

    /// Each role's limit and words, each kind of path, each encoding.
    mod roles_and_kinds {
        use super::*;

        #[test]
        fn the_limits_are_their_stated_sizes() {
            // Rule: 256 MiB text trial, 1 GiB C3D, 1 MiB sidecar, 16 MiB manifest.
            assert_eq!(MAX_TEXT_TRIAL_BYTES, 268_435_456);
            assert_eq!(MAX_C3D_TRIAL_BYTES, 1_073_741_824);
            assert_eq!(MAX_SIDECAR_BYTES, 1_048_576);
            assert_eq!(MAX_MANIFEST_BYTES, 16_777_216);
            assert_eq!(FileRole::TextTrial.limit(), MAX_TEXT_TRIAL_BYTES);
            assert_eq!(FileRole::C3dTrial.limit(), MAX_C3D_TRIAL_BYTES);
            assert_eq!(FileRole::Sidecar.limit(), MAX_SIDECAR_BYTES);
            assert_eq!(FileRole::Manifest.limit(), MAX_MANIFEST_BYTES);
        }

        #[test]
        fn each_role_is_named_in_messages() {
            assert_eq!(FileRole::TextTrial.noun(), "trial file");
            assert_eq!(FileRole::C3dTrial.noun(), "trial file");
            assert_eq!(FileRole::Sidecar.noun(), "sidecar");
            assert_eq!(FileRole::Manifest.noun(), "manifest");
        }

        #[test]
        fn what_is_not_a_regular_file_gets_the_fix_for_its_role_and_kind() {
            // Rule: a sidecar that is no file is to be removed or renamed, whatever it is;
            // a folder given for a trial or manifest is to be replaced by a file in it;
            // anything else, saved to a regular file first.
            let p = Path::new("data/x");
            let fix = |role, kind| match not_a_file(p, role, kind) {
                IoError::NotAFile {
                    role, kind, fix, ..
                } => (role, kind, fix),
                other => panic!("{other}"),
            };
            assert_eq!(
                fix(FileRole::Sidecar, "a folder"),
                (
                    "sidecar".to_string(),
                    "a folder".to_string(),
                    "the sidecar must be a JSON file; remove or rename data/x (or write the metadata into a file of that name)".to_string()
                )
            );
            assert_eq!(
                fix(FileRole::Manifest, "a folder").2,
                "give the manifest inside the folder, not the folder itself"
            );
            assert_eq!(
                fix(FileRole::C3dTrial, "a device").2,
                "save the data to a regular file first and give that (takeoff reads a trial file whole, and a pipe or device may never end)"
            );
        }

        #[test]
        fn a_folder_given_as_a_sidecar_is_to_be_removed_or_renamed() {
            let dir = tempfile::tempdir().unwrap();
            let err = read_input(dir.path(), FileRole::Sidecar).unwrap_err();
            assert!(
                matches!(&err, IoError::NotAFile { kind, fix, .. } if kind == "a folder" && fix.starts_with("the sidecar must be a JSON file; remove or rename")),
                "{err}"
            );
        }

        #[test]
        fn each_kind_of_path_is_named() {
            let dir = tempfile::tempdir().unwrap();
            let file = dir.path().join("t.csv");
            std::fs::write(&file, b"x").unwrap();
            let kind = |p: &Path| not_a_file_kind(&std::fs::metadata(p).unwrap());
            assert_eq!(kind(&file), None);
            assert_eq!(kind(dir.path()), Some("a folder"));
            #[cfg(unix)]
            assert_eq!(kind(Path::new("/dev/null")), Some("a device"));
            assert!(exists(&file).is_some_and(|m| m.is_file()));
            assert!(exists(dir.path()).is_some_and(|m| m.is_dir()));
            assert!(exists(&dir.path().join("missing.csv")).is_none());
        }

        #[test]
        fn a_nul_second_byte_alone_is_binary_not_utf16() {
            // Rule: little-endian UTF-16 without a mark needs a third of the bytes NUL (and
            // the second NUL); one NUL is binary data.
            // Source: by hand: 'a', NUL, then 99 × 'a': 1 NUL of 101 bytes, 3 < 101.
            let mut bytes = vec![b'a', 0];
            bytes.extend([b'a'; 99]);
            let err = check_not_utf16(Path::new("jump07.csv"), &bytes).unwrap_err();
            assert!(
                matches!(&err, IoError::Encoding { found, .. } if found == "binary data (it holds NUL bytes)"),
                "{err}"
            );
            let err = check_not_utf16(Path::new("jump07.csv"), &[0xFE, 0xFF, 0, b'a']).unwrap_err();
            assert!(
                matches!(&err, IoError::Encoding { found, .. } if found == "UTF-16 (big-endian, with a byte-order mark)"),
                "{err}"
            );
        }

        #[test]
        fn sizes_from_a_gibibyte_are_named_in_gib() {
            assert_eq!(size_words(1 << 30), "1 GiB");
            assert_eq!(size_words((1 << 30) - 1), "1024 MiB");
            assert_eq!(size_words(3 << 29), "1.5 GiB");
            assert_eq!(size_words(1 << 20), "1 MiB");
        }

        #[test]
        fn a_file_larger_than_its_size_says_is_too_large_once_read() {
            // Rule: the limit holds for the bytes read, not only the size the file states
            // (a file that grows; here a /proc file, which states 0 bytes).
            // Source: /proc/kallsyms states a size of 0 and holds megabytes on Linux;
            // reading stops at 1 MiB + 1 byte for a sidecar. Where it is absent or small,
            // there is nothing to check.
            let path = Path::new("/proc/kallsyms");
            let Ok(meta) = std::fs::metadata(path) else {
                return;
            };
            let Ok(all) = std::fs::read(path) else {
                return;
            };
            if !meta.is_file() || meta.len() != 0 || (all.len() as u64) < 2 * MAX_SIDECAR_BYTES {
                return;
            }
            let err = read_input(path, FileRole::Sidecar).unwrap_err();
            assert!(
                matches!(&err, IoError::TooLarge { size, .. } if size == "1 MiB (1048577 bytes)"),
                "{err}"
            );
        }
    }
}
