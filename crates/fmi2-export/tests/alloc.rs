//! The step path (set inputs, fmi2DoStep, get outputs) allocates nothing
//! on the heap while logging is off (counted on this thread by
//! allocation-counter's global allocator).

mod common;

use common::{vr, Spring};
use fmi2_export::fmi2::fmi2Status_fmi2OK as OK;
use fmi2_export_testing::driver::Slave;

fmi2_export::export_fmi2!(Spring);

#[test]
fn step_path_does_not_allocate_with_logging_off() {
    let mut s = Slave::new(
        &FMI2_FUNCTIONS,
        "alloc",
        &fmi2_export::guid::<Spring>(),
        false,
    )
    .expect("instantiate");
    assert_eq!(s.initialize(0.0, None), OK);
    let inputs = [vr::FORCE];
    let outputs = [vr::X, vr::V, vr::A, vr::TIME];
    let mut out = [0.0; 4];
    let mut steps = [0];
    let mut t = 0.0;
    let info = allocation_counter::measure(|| {
        for k in 0..1000 {
            let force = [f64::from(k).sin()];
            assert_eq!(s.set_real(&inputs, &force), OK);
            assert_eq!(s.do_step(t, 1e-3), OK);
            assert_eq!(s.get_real(&outputs, &mut out), OK);
            assert_eq!(s.get_integer(&[vr::STEPS], &mut steps), OK);
            t = out[3];
        }
    });
    assert_eq!(steps[0], 1000);
    assert_eq!(info.count_total, 0, "the step path allocated");
}
