//! Names that become parts of file paths (study, variant and scenario names): one portable
//! character set, so that a name can never leave the output folder (`..`, `/`, `\`), never
//! hides a file (leading `.`) and is the same file name on every file system.

/// What a portable name is, for error messages.
pub const PORTABLE_NAME_RULE: &str =
    "1 to 100 ASCII letters, digits, '-', '_' and '.', not starting with '.' (it names files)";

/// Longest portable name [characters].
pub const MAX_NAME_LEN: usize = 100;

/// Whether `name` is a portable name ([`PORTABLE_NAME_RULE`]).
pub fn is_portable_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= MAX_NAME_LEN
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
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
}
