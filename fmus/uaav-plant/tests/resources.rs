//! Resources of UaavPlant through its C ABI (shared code:
//! `fmi2_export_testing::resources`): 1,000 live instances, flat RSS over
//! 20,000 instantiate/free cycles (also with FMU states left to
//! fmi2FreeInstance), and 8 threads matching a serial run.

use fmi2_export_testing::resources::Setup;
use fmi2_export_testing::Fmu;
use uaav_plant::{UaavPlant, FMI2_FUNCTIONS};

const FMU: Fmu<UaavPlant> = Fmu::new(&FMI2_FUNCTIONS);

fn vr(name: &str) -> u32 {
    FMU.vr(name)
}

fn setup() -> Setup {
    Setup::new(&FMU, inputs())
}

/// Thrust and pitch moment as in tests/fmi.rs.
fn inputs() -> Vec<(u32, f64)> {
    vec![(vr("tau.X"), 300.0), (vr("tau.M"), 2.0)]
}

fmi2_export_testing::resource_tests!(setup());
