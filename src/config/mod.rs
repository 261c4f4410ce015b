//! What the three kinds of input file (ship, environment and study files) share: the words of
//! every closed choice ([`vocabulary`]), one error type with one validator ([`check`]), and one
//! allowed range per physical quantity ([`ranges`]); and their text as a terminal may show it
//! ([`display`]).
//!
//! A key means the same thing, takes the same words, defaults the same way and is checked
//! against the same range in every file that has it.

pub mod check;
pub mod display;
pub(crate) mod format;
pub mod ranges;
pub(crate) mod vocabulary;

pub use check::{Check, FileError, FileKind, TableError};
pub use ranges::Range;
