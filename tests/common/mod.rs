//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use weatherly::maneuver::simulate::IntegratorChoice;
use weatherly::maneuver::trim;
use weatherly::physics::resistance::{R0Law, Resistance};
use weatherly::physics::ship::ShipModel;

/// Path of a file shipped in the repository.
pub fn repo_path(relative: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(relative)
}

/// A ship from `studies/ships/`.
pub fn ship(file: &str) -> ShipModel {
    weatherly::shipfile::load(&repo_path(&format!("studies/ships/{file}"))).expect("ship file")
}

/// KVLCC2 in the condition of the Yasukawa & Yoshimura (2015) simulations and the L7
/// free-running tests: the MMG set's model-scale R'_0 = 0.022 at face value (a Froude-scaled
/// model run, ships.md §1.5) in place of the ship file's full-scale Holtrop resistance,
/// propeller at the self-propulsion point of that condition.
pub fn kvlcc2_model_condition() -> ShipModel {
    let mut s = ship("kvlcc2.toml");
    s.resistance = Resistance::MmgR0 {
        r0_prime: 0.022,
        law: R0Law::Constant,
        lpp_m: s.lpp_m,
        draught_m: s.draught_m,
        density_kg_m3: s.density_kg_m3,
    };
    // The free-running model tests hold the propeller rate (a Froude-scaled model run).
    s.machinery = None;
    s
}

/// The propeller rate [rev/s] at the self-propulsion point.
pub fn trim_rate(ship: &ShipModel, speed_mps: f64) -> f64 {
    trim::self_propulsion_rate(ship, speed_mps).expect("self-propulsion point")
}

/// A tight adaptive integrator for reference solutions.
pub fn tight() -> IntegratorChoice {
    IntegratorChoice::Adaptive {
        rtol: 1e-10,
        max_step_s: 5.0,
    }
}

/// Relative difference.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
