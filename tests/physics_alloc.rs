//! `Plant::integrate` and `Plant::evaluate` do not allocate (SPEC 3.4, STYLE).
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::Vector6;
use uaav::physics::{Plant, PlantParams};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator, only counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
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
fn integrate_does_not_allocate() {
    for waves in [false, true] {
        let mut p = PlantParams::default();
        p.waves.enabled = waves;
        p.wind.enabled = waves;
        let plant = Plant::new(p).unwrap();
        let mut x = plant.initial_state();
        let tau = Vector6::new(200.0, 0.0, 30.0, 0.0, -100.0, 0.0);
        plant.integrate(0.0, 1e-3, &mut x, &tau).unwrap();
        let before = ALLOCS.load(Ordering::Relaxed);
        for i in 1..200 {
            plant
                .integrate(i as f64 * 1e-3, 1e-3, &mut x, &tau)
                .unwrap();
        }
        let _ = plant.evaluate(0.2, &x, &tau);
        let after = ALLOCS.load(Ordering::Relaxed);
        assert_eq!(
            after - before,
            0,
            "allocations during integrate (waves {waves})"
        );
    }
}
