//! Resources of UaavController through its C ABI (shared code:
//! `fmi2_export_testing::resources`): 1,000 live instances, flat RSS over
//! 20,000 instantiate/free cycles (also with FMU states left to
//! fmi2FreeInstance), and 8 threads matching a serial run.

use fmi2_export_testing::resources::{self, Setup};
use fmi2_export_testing::Fmu;
use uaav_controller::{UaavController, FMI2_FUNCTIONS};

const FMU: Fmu<UaavController> = Fmu::new(&FMI2_FUNCTIONS);

fn vr(name: &str) -> u32 {
    FMU.vr(name)
}

fn setup() -> Setup {
    Setup::new(&FMU, inputs())
}

/// The default plant's initial state, slightly off the reference, as the
/// measurement.
fn inputs() -> Vec<(u32, f64)> {
    use uaav::physics::{plant::Plant, PlantParams};
    let mut x = Plant::new(PlantParams::default())
        .expect("plant")
        .initial_state();
    x[0] += 0.05;
    uaav::interface::STATE
        .iter()
        .zip(x.iter())
        .map(|(n, v)| (vr(n), *v))
        .collect()
}

/// 1,000 instances alive at once all step (each like an instance alone)
/// and are all freed.
#[test]
fn a_thousand_instances_alive_at_once() {
    resources::many_instances(&setup(), 1000, 5);
}

/// 20,000 instantiate/initialize/step/free cycles keep RSS flat after a
/// warm-up of 1,000.
#[test]
fn instantiate_free_cycles_keep_rss_flat() {
    resources::flat_rss(&setup(), "cycles", 20_000, 1_000, 3, false);
}

/// The same cycles, each taking 1-3 FMU states it never frees: fmi2FreeInstance
/// must free them, so RSS stays flat.
#[test]
fn states_left_to_free_instance_keep_rss_flat() {
    resources::flat_rss(
        &setup(),
        "cycles with unfreed states",
        20_000,
        1_000,
        3,
        true,
    );
}

/// 8 threads, each with its own instance, give the serial run's outputs bit
/// for bit.
#[test]
fn threads_match_a_serial_run() {
    resources::threads_match_serial(&setup(), 8, 300);
}
