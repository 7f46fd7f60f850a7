//! Fuzzing UaavPlant's C ABI (the harness is
//! `fmi2_export_testing::fuzz`, shared with UaavController). One `#[test]` per property, so each failing
//! property shows on its own. Bounded budgets by default (they run in
//! `cargo test --workspace --release`); `UAAV_FUZZ_CASES=20000` for a long
//! run, `UAAV_FUZZ_SEED` for another seed; counts print with `--nocapture`.

use fmi2_export::fmi2::fmi2Status_fmi2OK as OK;
use fmi2_export_testing::driver::Slave;
use fmi2_export_testing::fuzz::{foreign_blob, BlobFuzzer, Fixture, SequenceFuzzer};
use fmi2_export_testing::Fmu;
use uaav::interface::TAU;
use uaav_plant::{UaavPlant, FMI2_FUNCTIONS};

/// Sequences per property in the bounded budget.
const SEQUENCES: u32 = 500;
/// Blobs per property in the bounded budget.
const BLOBS: u32 = 400;

const FMU: Fmu<UaavPlant> = Fmu::new(&FMI2_FUNCTIONS);

fn vr(name: &str) -> u32 {
    FMU.vr(name)
}

fn fixture() -> Fixture {
    // Thrust and pitch moment as in tests/fmi.rs; the other channels zero.
    let tau = [300.0, 0.0, 0.0, 0.0, 2.0, 0.0];
    Fixture::new(&FMU, TAU.iter().zip(tau).map(|(n, x)| (vr(n), x)).collect())
}

fn sequences() -> SequenceFuzzer {
    SequenceFuzzer {
        fx: fixture(),
        max_calls: 40,
    }
}

fn blobs() -> BlobFuzzer {
    let fx = fixture();
    let waves = |s: &mut Slave<'static>| {
        assert_eq!(s.set_boolean(&[vr("waves.enabled")], &[1]), OK);
    };
    let sources = vec![
        ("calm, 50 steps".to_string(), fx.stepped_blob(50, |_| {})),
        (
            "waves.enabled, 50 steps".to_string(),
            fx.stepped_blob(50, waves),
        ),
    ];
    let foreign = foreign_blob(
        "uaav_controller",
        "UaavController",
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../modelDescription/UaavController.xml"
        ),
        &sources[0].1,
        "UaavPlant",
        20,
    );
    BlobFuzzer {
        fx,
        sources,
        foreign,
    }
}

fmi2_export_testing::fuzz_tests! {
    label: "plant",
    sequences: sequences(), SEQUENCES,
    blobs: blobs(), BLOBS,
}
