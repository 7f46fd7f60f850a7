//! The per-step path of the controller (output and commit) does not allocate.
//! Counted on this thread by allocation-counter's global allocator.
use uaav::control::{
    AlphaDotMode, Controller, ControllerParams, ObserverOrder, ReferenceSample, Sample,
};
use uaav::physics::{Plant, PlantParams};

#[test]
fn controller_step_does_not_allocate() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    for (order, mode) in [
        (ObserverOrder::First, AlphaDotMode::Analytic),
        (ObserverOrder::Second, AlphaDotMode::CommandFilter),
    ] {
        let mut cp = ControllerParams::default();
        cp.observer.order = order;
        cp.alpha_dot = mode;
        let mut ctrl = Controller::new(cp).unwrap();
        let ext = ReferenceSample::default();
        let mut x = plant.initial_state();
        let mut in_controller = 0;
        for k in 0..200 {
            let t = k as f64 * 1e-3;
            let mut o = None;
            in_controller += allocation_counter::measure(|| {
                let _ = ctrl.output(t, &x, &ext, Sample::Held);
                let applied = Sample::Measured {
                    applied: ctrl.committed().map(|c| c.output.tau),
                };
                let _ = ctrl.output(t, &x, &ext, applied);
                o = Some(ctrl.commit(t, &x, &ext, applied).unwrap());
            })
            .count_total;
            let o = o.expect("committed");
            plant.integrate(t, 1e-3, &mut x, &o.tau).unwrap();
        }
        assert_eq!(
            in_controller, 0,
            "controller allocated {in_controller} times in 200 steps"
        );
    }
}
