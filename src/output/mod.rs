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
    let tmp = path.with_extension(format!("tmp-{host}-{}", std::process::id()));
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, path))
        .inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })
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
