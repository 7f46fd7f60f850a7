//! The doStep path of UaavPlant (set τ, fmi2DoStep, get every output)
//! allocates nothing on the heap while logging is off, with the synthetic
//! load and with wind and waves on. Own test binary: it installs a counting
//! global allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use fmi2_export::driver::Slave;
use fmi2_export::fmi2::{fmi2Boolean, fmi2Status_fmi2OK as OK};
use fmi2_export::{Causality, Value};
use uaav_plant::{UaavPlant, FMI2_FUNCTIONS, VARIABLES};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

// SAFETY: forwards every call to the system allocator unchanged.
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
        ALLOCATIONS.store(0, Ordering::Relaxed);
        COUNTING.with(|c| c.set(true));
        for k in 1..400 {
            let t = k as f64 * 1e-3;
            assert_eq!(s.set_real(&inputs, &[500.0, 10.0, 1.0]), OK);
            assert_eq!(s.do_step(t, 1e-3), OK);
            assert_eq!(s.get_real(&outputs, &mut values), OK);
            assert_eq!(s.get_integer(&[vr("phase")], &mut phase), OK);
        }
        COUNTING.with(|c| c.set(false));
        assert_eq!(
            ALLOCATIONS.load(Ordering::Relaxed),
            0,
            "{label}: the step path allocated"
        );
    }
}
