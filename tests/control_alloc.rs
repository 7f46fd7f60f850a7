//! The per-step path of the controller (output and commit) does not allocate.
//! A counting global allocator is installed in this test binary only; the
//! single test keeps other threads out of the count.
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use uaav::control::{AlphaDotMode, Controller, ControllerParams, ObserverOrder, ReferenceSample};
use uaav::physics::{Plant, PlantParams};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator; only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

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
            let before = ALLOCATIONS.load(Ordering::Relaxed);
            let _ = ctrl.output(t, &x, &ext);
            let o = ctrl.commit(t, &x, &ext).unwrap();
            in_controller += ALLOCATIONS.load(Ordering::Relaxed) - before;
            plant.integrate(t, 1e-3, &mut x, &o.tau).unwrap();
        }
        assert_eq!(
            in_controller, 0,
            "controller allocated {in_controller} times in 200 steps"
        );
    }
}
