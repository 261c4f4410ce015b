//! What `weatherly maneuver turning` does before it simulates: read and resolve the KVLCC2
//! ship file (the embedded one), with and without building its empirical wave-drift table
//! (which only a run with waves reads, on first use), and trim the propeller to the
//! self-propulsion point at 15.5 kn.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use weatherly::maneuver::trim;
use weatherly::units::knots_to_mps;

const KVLCC2: &str = include_str!("../studies/ships/kvlcc2.toml");

fn load() -> weatherly::physics::ship::ShipModel {
    weatherly::shipfile::parse_and_resolve(black_box(KVLCC2), Path::new("kvlcc2.toml"))
        .expect("ship file")
}

fn startup(c: &mut Criterion) {
    let mut group = c.benchmark_group("startup");
    group.bench_function("load_kvlcc2_ship_file", |b| b.iter(load));
    // The work a load did before the table was built on first use: the same load, then the
    // table (a fresh ship each time, so nothing is shared between iterations).
    group.bench_function("load_kvlcc2_ship_file_and_build_drift_table", |b| {
        b.iter(|| {
            let ship = load();
            let table = ship.wave_drift.as_ref().expect("[drift]").table.get();
            black_box(table.values.len());
            ship
        })
    });
    let ship = load();
    let speed = knots_to_mps(15.5);
    group.bench_function("kvlcc2_self_propulsion_rate", |b| {
        b.iter(|| trim::self_propulsion_rate(black_box(&ship), black_box(speed)))
    });
    group.finish();
}

criterion_group!(benches, startup);
criterion_main!(benches);
