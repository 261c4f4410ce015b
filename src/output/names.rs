//! Names that become parts of file paths (study, variant and scenario names): one portable
//! character set, so that a name can never leave the output folder (`..`, `/`, `\`), never
//! hides a file (leading `.`) and is the same file name on every file system.
//!
//! Every file whose name is built from such names is placed with [`file_in`], which refuses a
//! file name that is not a single portable path component, so that no path built from a name
//! can leave its folder even if a name reached it unchecked (a hand-edited `verdict.json`).

use std::path::{Path, PathBuf};

/// What a portable name is, for error messages.
pub const PORTABLE_NAME_RULE: &str =
    "1 to 100 ASCII letters, digits, '-', '_' and '.', not starting with '.' (it names files)";

/// Longest portable name [characters].
pub const MAX_NAME_LEN: usize = 100;

/// Longest file name built from names [bytes]: NAME_MAX of POSIX file systems (ext4, XFS,
/// APFS, NTFS all allow 255), room for two names of [`MAX_NAME_LEN`] and their decoration.
pub const MAX_FILE_NAME_LEN: usize = 255;

/// What a file name built from names must be, for error messages.
pub const PORTABLE_FILE_NAME_RULE: &str = "a file name built from names must be 1 to 255 ASCII letters, digits, '-', '_' and '.', not starting with '.', so that it stays in its folder";

/// `name` is 1 to `max` portable characters and does not start with '.'. A string of these
/// characters holds no separator (`/`, `\`), no drive prefix (`C:`) and, since it does not
/// start with '.', is neither `.` nor `..`: it is one ordinary component of a path.
fn portable(name: &str, max: usize) -> bool {
    !name.is_empty()
        && name.len() <= max
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

/// Whether `name` is a portable name ([`PORTABLE_NAME_RULE`]).
pub fn is_portable_name(name: &str) -> bool {
    portable(name, MAX_NAME_LEN)
}

/// A file name built from names that is not one portable path component.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("cannot write `{file_name}` in `{}`: {PORTABLE_FILE_NAME_RULE}", dir.display())]
pub struct NameError {
    /// The folder the file was to be written in.
    pub dir: PathBuf,
    /// The refused file name.
    pub file_name: String,
}

/// The path of the file `file_name` (built from study, variant or scenario names) in `dir`,
/// or an error if `file_name` is not one portable path component, so that the path can never
/// lie outside `dir`. Every path built from a name goes through here.
pub fn file_in(dir: &Path, file_name: &str) -> Result<PathBuf, NameError> {
    if portable(file_name, MAX_FILE_NAME_LEN) {
        Ok(dir.join(file_name))
    } else {
        Err(NameError {
            dir: dir.to_path_buf(),
            file_name: file_name.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_that_could_leave_a_folder_are_not_portable() {
        for bad in [
            "",
            "..",
            ".hidden",
            "../../../ESCAPED",
            "/abs/path/ABS",
            "a/b",
            "a\\b",
            "a b",
            "a|b",
            "é",
            "x\u{1b}[31m",
        ] {
            assert!(!is_portable_name(bad), "{bad:?}");
        }
        assert!(!is_portable_name(&"a".repeat(MAX_NAME_LEN + 1)));
        for good in [
            "installed",
            "epl-75",
            "head_sea.v2",
            &"a".repeat(MAX_NAME_LEN),
        ] {
            assert!(is_portable_name(good), "{good:?}");
        }
    }

    #[test]
    fn file_names_built_from_names_stay_in_their_folder() {
        let dir = Path::new("out/report-files");
        for bad in [
            "",
            ".",
            "..",
            "../../../ESCAPED-power.svg",
            "/abs/path/ABS-power.svg",
            "a/../../b.svg",
            "a\\..\\b.svg",
            "C:x.svg",
            ".hidden.svg",
            "x\u{1b}[31m.svg",
            &"a".repeat(MAX_FILE_NAME_LEN + 1),
        ] {
            let e = file_in(dir, bad).unwrap_err();
            assert_eq!(e.file_name, bad);
            assert!(e.to_string().contains("report-files"), "{e}");
        }
        for good in [
            "installed-power.svg",
            "epl-75-head_sea.v2-failures.svg",
            &format!("{}-run000001-{}.parquet", "a".repeat(100), "b".repeat(100)),
        ] {
            let p = file_in(dir, good).unwrap();
            assert_eq!(p.parent(), Some(dir), "{good}");
            assert_eq!(p.file_name().and_then(|n| n.to_str()), Some(good));
        }
    }
}
