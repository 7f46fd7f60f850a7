//! Fuzzing UaavPlant's C ABI (the harness is
//! `fmi2_export_testing::fuzz`, shared with UaavController). One `#[test]` per property, so each failing
//! property shows on its own. Bounded budgets by default (they run in
//! `cargo test --workspace --release`); `UAAV_FUZZ_CASES=20000` for a long
//! run, `UAAV_FUZZ_SEED` for another seed; counts print with `--nocapture`.

use fmi2_export::fmi2::fmi2Status_fmi2OK as OK;
use fmi2_export_testing::driver::Slave;
use fmi2_export_testing::fuzz::{foreign_blob, BlobFuzzer, Fixture, SequenceFuzzer, Violation};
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

/// Every call of a random sequence returns one of the five fmi2Status values
/// (and the process survives it: a crash ends the test binary).
#[test]
fn sequences_return_valid_statuses() {
    sequences().check(
        "plant sequences: valid statuses",
        Violation::InvalidStatus,
        SEQUENCES,
    );
}

/// No call takes longer than 2 s (huge step sizes included), and no
/// sequence (with the recovery scenario) longer than 10 s.
#[test]
fn sequences_finish_within_the_time_bounds() {
    sequences().check_time_bounds("plant sequences: time bounds", SEQUENCES);
}

/// Whatever came before, fmi2GetReal (and fmi2GetRealStatus) never return
/// NaN or ±Inf under fmi2OK or fmi2Warning.
#[test]
fn sequences_never_return_non_finite_values_under_ok() {
    sequences().check(
        "plant sequences: finite values",
        Violation::NonFinite,
        SEQUENCES,
    );
}

/// Every fmi2Error of an instance comes with a logged message.
#[test]
fn sequences_log_a_reason_for_every_error() {
    sequences().check(
        "plant sequences: errors logged",
        Violation::SilentError,
        SEQUENCES,
    );
}

/// After any sequence, fmi2Reset (unless the instance is Fatal) and a fixed
/// scenario reproduce a fresh instance's outputs bit for bit.
#[test]
fn sequences_recover_with_reset() {
    sequences().check(
        "plant sequences: recovery by fmi2Reset",
        Violation::Recovery,
        SEQUENCES,
    );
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

/// Mutated blobs (bit flips, byte sets, f64 patches, truncation, extension,
/// random bytes, UaavController's blob) whose CRC is not recomputed are all
/// refused with fmi2Error, and fmi2Reset then recovers the instance.
#[test]
fn mutated_blobs_are_refused() {
    blobs().check_refused("plant blobs: refused without CRC fix", BLOBS);
}

/// Mutated blobs with a recomputed CRC are refused or, if accepted, restore
/// a state from which steps never give a non-finite value under fmi2OK.
#[test]
fn crc_fixed_blobs_never_give_non_finite_values() {
    blobs().check_accepted_are_finite("plant blobs: CRC recomputed", BLOBS);
}
