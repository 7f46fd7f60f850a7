//! The doStep path of UaavPlant (set τ, fmi2DoStep, get every output)
//! allocates nothing on the heap while logging is off, with the synthetic
//! load and with wind and waves on (counted on this thread by
//! allocation-counter's global allocator).

use fmi2_export::fmi2::{fmi2Boolean, fmi2Status_fmi2OK as OK};
use fmi2_export::{Causality, Value};
use fmi2_export_testing::driver::Slave;
use uaav_plant::{UaavPlant, FMI2_FUNCTIONS, VARIABLES};

fn vr(name: &str) -> u32 {
    fmi2_export::value_reference::<UaavPlant>(name).expect("variable")
}

#[test]
fn do_step_path_does_not_allocate() {
    let outputs: Vec<u32> = VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output && matches!(v.value, Value::Real { .. }))
        .map(|(i, _)| i as u32 + 1)
        .collect();
    let inputs: Vec<u32> = ["tau.X", "tau.Z", "tau.M"].iter().map(|n| vr(n)).collect();
    let mut values = vec![0.0; outputs.len()];
    let mut phase = [0];
    for (waves_and_wind, label) in [(false, "synthetic only"), (true, "wind and waves on")] {
        let mut s = Slave::new(
            &FMI2_FUNCTIONS,
            "alloc",
            &fmi2_export::guid::<UaavPlant>(),
            false,
        )
        .expect("instantiate");
        let on = fmi2Boolean::from(waves_and_wind);
        assert_eq!(
            s.set_boolean(&[vr("waves.enabled"), vr("wind.enabled")], &[on, on]),
            OK
        );
        assert_eq!(s.initialize(0.0, None), OK);
        // Warm up (first calls may size buffers), then count.
        assert_eq!(s.do_step(0.0, 1e-3), OK);
        let info = allocation_counter::measure(|| {
            for k in 1..400 {
                let t = k as f64 * 1e-3;
                assert_eq!(s.set_real(&inputs, &[500.0, 10.0, 1.0]), OK);
                assert_eq!(s.do_step(t, 1e-3), OK);
                assert_eq!(s.get_real(&outputs, &mut values), OK);
                assert_eq!(s.get_integer(&[vr("phase")], &mut phase), OK);
            }
        });
        assert_eq!(info.count_total, 0, "{label}: the step path allocated");
    }
}
