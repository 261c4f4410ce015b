//! The environment as kinematics, with no loads: sea spectra and their realisations, wind and
//! gusts, and the deterministic random streams they are drawn from. Loads on the ship are in
//! [`crate::physics`].

pub(crate) mod gust;
/// Wave scatter diagrams (H_s, T_z occurrence tables such as IACS Rec. 34) and deterministic
/// sampling of sea states from them.
pub(crate) mod scatter;
pub(crate) mod sea;
pub mod seeding;
pub mod spectrum;
pub(crate) mod wind_field;
