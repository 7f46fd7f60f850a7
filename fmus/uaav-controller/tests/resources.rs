//! Resources of UaavController through its C ABI (shared code:
//! `fmi2_export_testing::resources`): 1,000 live instances, flat RSS over
//! 20,000 instantiate/free cycles (also with FMU states left to
//! fmi2FreeInstance), and 8 threads matching a serial run.

use fmi2_export_testing::resources::Setup;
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

fmi2_export_testing::resource_tests!(setup());
