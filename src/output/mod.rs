//! Output files: Parquet tables with units in column names and field metadata, and the time
//! series of a manoeuvre.

pub mod names;
pub mod parquet;
pub(crate) mod read;
pub mod timeseries;

/// Writes `text` to `path` atomically: to a temporary name in the same directory, then renamed
/// over `path`, so a reader never sees a half-written file. The temporary file is removed if
/// either step fails.
pub fn write_text_atomic(path: &std::path::Path, text: &str) -> std::io::Result<()> {
    let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, path))
        .inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })
}
