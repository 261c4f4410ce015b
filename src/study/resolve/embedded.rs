//! The files compiled into the binary, and where a study's named files are read from.

use std::path::PathBuf;

/// Ship files compiled into the binary, by the path a study names them with, so that the
/// embedded default study runs without any file on disk.
pub const EMBEDDED_SHIPS: &[(&str, &str)] = &[
    (
        "ships/kvlcc2.toml",
        include_str!("../../../studies/ships/kvlcc2.toml"),
    ),
    (
        "ships/s175.toml",
        include_str!("../../../studies/ships/s175.toml"),
    ),
];

/// The embedded default study (`weatherly study run` without a file).
pub const EMBEDDED_DEFAULT_STUDY: (&str, &str) = (
    "escape-storm-kvlcc2.toml",
    include_str!("../../../studies/escape-storm-kvlcc2.toml"),
);

/// Where the files a study names come from.
#[derive(Debug, Clone)]
pub enum FileSource {
    /// Relative to this folder.
    Disk(PathBuf),
    /// From [`EMBEDDED_SHIPS`].
    Embedded,
}

impl FileSource {
    pub(super) fn read(&self, name: &str) -> Result<(String, PathBuf), std::io::Error> {
        match self {
            FileSource::Disk(base) => {
                let path = base.join(name);
                crate::config::check::read_input(&path).map(|t| (t, path))
            }
            FileSource::Embedded => EMBEDDED_SHIPS
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(n, t)| (t.to_string(), PathBuf::from(format!("<embedded {n}>"))))
                .ok_or_else(|| {
                    std::io::Error::new(
                        std::io::ErrorKind::NotFound,
                        format!(
                            "not embedded (embedded: {})",
                            EMBEDDED_SHIPS
                                .iter()
                                .map(|(n, _)| *n)
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    )
                }),
        }
    }
}
