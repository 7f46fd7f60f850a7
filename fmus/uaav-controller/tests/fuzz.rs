//! Fuzzing UaavController's C ABI (the harness is
//! `fmi2_export_testing::fuzz`, shared with UaavPlant). One `#[test]` per
//! property, so each failing property shows on its own. Bounded budgets by
//! default (they run in `cargo test --workspace --release`);
//! `UAAV_FUZZ_CASES=20000` for a long run, `UAAV_FUZZ_SEED` for another
//! seed; counts print with `--nocapture`.

use fmi2_export_testing::fuzz::{foreign_blob, BlobFuzzer, Fixture, SequenceFuzzer};
use fmi2_export_testing::Fmu;
use uaav::interface::{APPLIED_TAU, STATE};
use uaav::physics::plant::Plant;
use uaav::physics::PlantParams;
use uaav_controller::{UaavController, FMI2_FUNCTIONS};

/// Sequences per property in the bounded budget.
const SEQUENCES: u32 = 500;
/// Blobs per property in the bounded budget.
const BLOBS: u32 = 400;

const FMU: Fmu<UaavController> = Fmu::new(&FMI2_FUNCTIONS);

fn vr(name: &str) -> u32 {
    FMU.vr(name)
}

fn fixture() -> Fixture {
    // The default plant's initial state as the measurement, slightly off the
    // reference, and a constant applied τ.
    let mut x = Plant::new(PlantParams::default())
        .expect("plant")
        .initial_state();
    x[0] += 0.05;
    x[8] += 0.01;
    let applied = [1.0, 0.0, -20.0, 0.0, 3.0, 0.0];
    let mut inputs: Vec<(u32, f64)> = STATE
        .iter()
        .zip(x.iter())
        .map(|(n, v)| (vr(n), *v))
        .collect();
    inputs.extend(APPLIED_TAU.iter().zip(applied).map(|(n, v)| (vr(n), v)));
    Fixture::new(&FMU, inputs)
}

fn sequences() -> SequenceFuzzer {
    SequenceFuzzer {
        fx: fixture(),
        max_calls: 40,
    }
}

fn blobs() -> BlobFuzzer {
    let fx = fixture();
    let sources = vec![("50 steps".to_string(), fx.stepped_blob(50, |_| {}))];
    let foreign = foreign_blob(
        "uaav_plant",
        "UaavPlant",
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../modelDescription/UaavPlant.xml"
        ),
        &sources[0].1,
        "UaavController",
        20,
    );
    BlobFuzzer {
        fx,
        sources,
        foreign,
    }
}

fmi2_export_testing::fuzz_tests! {
    label: "controller",
    sequences: sequences(), SEQUENCES,
    blobs: blobs(), BLOBS,
}
