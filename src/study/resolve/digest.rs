//! The input digest: 64-bit FNV-1a ([`crate::math::fnv1a`]) over every input a study reads.

use crate::math::{FNV1A_OFFSET, fnv1a_continue};

/// 64-bit FNV-1a, fed incrementally.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Fnv1a(FNV1A_OFFSET)
    }
}

impl Fnv1a {
    /// Adds bytes (with a length prefix, so that concatenations differ).
    pub(crate) fn add(&mut self, bytes: &[u8]) {
        self.0 = fnv1a_continue(self.0, &(bytes.len() as u64).to_le_bytes());
        self.0 = fnv1a_continue(self.0, bytes);
    }

    /// The digest as 16 hex digits.
    pub(crate) fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}
