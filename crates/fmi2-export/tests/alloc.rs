//! The step path (set inputs, fmi2DoStep, get outputs) allocates nothing
//! on the heap while logging is off. Its own test binary: it installs a
//! counting global allocator.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use common::{vr, Spring};
use fmi2_export::driver::Slave;
use fmi2_export::fmi2::fmi2Status_fmi2OK as OK;

fmi2_export::export_fmi2!(Spring);

/// Counts allocations made on threads that switched counting on.
struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

// SAFETY: forwards to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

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
    COUNTING.with(|c| c.set(true));
    for k in 0..1000 {
        let force = [f64::from(k).sin()];
        assert_eq!(s.set_real(&inputs, &force), OK);
        assert_eq!(s.do_step(t, 1e-3), OK);
        assert_eq!(s.get_real(&outputs, &mut out), OK);
        assert_eq!(s.get_integer(&[vr::STEPS], &mut steps), OK);
        t = out[3];
    }
    COUNTING.with(|c| c.set(false));
    assert_eq!(steps[0], 1000);
    assert_eq!(
        ALLOCATIONS.load(Ordering::Relaxed),
        0,
        "the step path allocated"
    );
}
