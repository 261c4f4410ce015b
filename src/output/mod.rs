//! Output files: Parquet tables with units in column names and field metadata, and the time
//! series of a manoeuvre.

pub mod names;
pub mod parquet;
pub(crate) mod read;
pub mod timeseries;

/// Writes `text` to `path` atomically: to a temporary name in the same directory, then renamed
/// over `path`, so a reader never sees a half-written file. The temporary file is removed if
/// either step fails. The temporary name carries the host and the process id: the shards of a
/// job array on different nodes may have the same pid, and write the same manifest at once.
pub fn write_text_atomic(path: &std::path::Path, text: &str) -> std::io::Result<()> {
    let host: String = host_name()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    ensure_replaceable(path)?;
    let tmp = path.with_extension(format!("tmp-{host}-{}", std::process::id()));
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, path))
        .inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })
}

/// Refuses `path` unless it is a regular file (after following symbolic links), with an
/// error of kind `InvalidInput` that says what it is. Every file weatherly reads goes through
/// this first: opening a FIFO blocks until some other process writes to it, and a character
/// device such as `/dev/zero` never ends, so either would hang the command; a folder cannot be
/// read at all.
pub fn ensure_regular_file(path: &std::path::Path) -> std::io::Result<()> {
    let kind = std::fs::metadata(path)?.file_type();
    if kind.is_file() {
        return Ok(());
    }
    Err(std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!(
            "{}, not a regular file; an input must be a regular file",
            what_it_is(kind)
        ),
    ))
}

/// Refuses an output `path` that exists and is neither a regular file, a symbolic link (which
/// the rename replaces, leaving its target alone) nor a folder, with an error of kind
/// `InvalidInput` that says what it is. An atomic write renames its temporary file over
/// `path`: given a device node such as `/dev/null`, or a FIFO, it would replace the node
/// itself with a regular file.
pub fn ensure_replaceable(path: &std::path::Path) -> std::io::Result<()> {
    let kind = match std::fs::symlink_metadata(path) {
        Ok(m) => m.file_type(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(e),
    };
    // A folder is left to the rename, which cannot replace it with a file (POSIX rename:
    // EISDIR) and fails with the OS cause.
    if kind.is_file() || kind.is_symlink() || kind.is_dir() {
        return Ok(());
    }
    Err(std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!(
            "{}, not a regular file; an output replaces only a regular file",
            what_it_is(kind)
        ),
    ))
}

/// What a file that is not a regular file is, for messages.
fn what_it_is(kind: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if kind.is_dir() {
        "a folder"
    } else if kind.is_fifo() {
        "a FIFO (named pipe)"
    } else if kind.is_socket() {
        "a socket"
    } else if kind.is_char_device() {
        "a character device"
    } else if kind.is_block_device() {
        "a block device"
    } else {
        "not a file"
    }
}

/// Refuses `path` if it is a symbolic link, with an error of kind `InvalidInput` naming its
/// target. The entries weatherly creates in an output folder (`runs/`, `timeseries/`,
/// `report-files/`, `locks/`, the lock file) are written through, not replaced: a link among
/// them would put parts, figures or lock records outside the output folder, which every
/// command promises never to write to. An absent path is fine (it will be created).
pub fn ensure_not_a_link(path: &std::path::Path) -> std::io::Result<()> {
    match std::fs::symlink_metadata(path) {
        Ok(meta) if meta.file_type().is_symlink() => {
            let target = std::fs::read_link(path)
                .map(|t| format!(" to `{}`", t.display()))
                .unwrap_or_default();
            Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!(
                    "a symbolic link{target}; weatherly writes only inside the output folder, so \
                     replace the link with a folder, or give the folder it points to as the \
                     output folder"
                ),
            ))
        }
        Ok(_) => Ok(()),
        // Nothing there (or its folder is a file): nothing is written through a link.
        Err(e)
            if matches!(
                e.kind(),
                std::io::ErrorKind::NotFound | std::io::ErrorKind::NotADirectory
            ) =>
        {
            Ok(())
        }
        Err(e) => Err(e),
    }
}

/// Reads `path` as text if it is a regular file ([`ensure_regular_file`]).
pub fn read_regular_file(path: &std::path::Path) -> std::io::Result<String> {
    ensure_regular_file(path)?;
    std::fs::read_to_string(path)
}

/// This host's name (for lock holders and temporary names), or `unknown host`.
pub(crate) fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "unknown host".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_text_output_never_replaces_a_fifo() {
        // The atomic rename replaced whatever `path` was: a FIFO, or a device node such as
        // /dev/null given as an output, became a regular file.
        let dir = std::env::temp_dir().join(format!("weatherly-text-out-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("table.csv");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        let e = write_text_atomic(&fifo, "x").unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
        assert!(e.to_string().starts_with("a FIFO (named pipe)"), "{e}");
        use std::os::unix::fs::FileTypeExt;
        assert!(
            std::fs::symlink_metadata(&fifo)
                .unwrap()
                .file_type()
                .is_fifo()
        );
        let file = dir.join("ok.csv");
        write_text_atomic(&file, "a").unwrap();
        write_text_atomic(&file, "b").unwrap();
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "b");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
