//! Manoeuvres with the IMO MSC.137(76) definitions (turning circle, zig-zag), the
//! self-propulsion trim, and the time-stepping driver they share.

pub mod autopilot;
pub mod calm_water;
pub mod simulate;
pub mod trim;
pub mod turning;
pub mod zigzag;
