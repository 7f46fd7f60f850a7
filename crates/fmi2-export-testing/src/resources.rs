//! Resource tests of any FMU (the FMU crates' `tests/resources.rs` use
//! them): many live instances, flat memory over many
//! instantiate/free cycles (with and without unfreed FMU states), and
//! independent instances on threads. RSS is process-wide, so every test
//! holds [`LOCK`] and the tests of one binary never overlap.

use std::sync::Mutex;
use std::time::Instant;

use crate::driver::{FmuState, Slave};
use crate::Fmu;
use fmi2_export::fmi2::fmi2Status_fmi2OK as OK;
use fmi2_export::{Causality, Fmi2Functions, Model, Value};

/// Serializes the tests of one binary (RSS is per process).
pub static LOCK: Mutex<()> = Mutex::new(());

/// RSS may grow by at most this much between the warm-up and the end.
pub const RSS_SLACK_KIB: u64 = 2 * 1024;

/// Communication step of every scenario (s).
pub const H: f64 = 1e-3;

/// What the tests need of an FMU.
pub struct Setup {
    /// The function table.
    pub functions: &'static Fmi2Functions,
    /// The GUID.
    pub guid: String,
    /// Inputs set before every step (vr, value).
    pub inputs: Vec<(u32, f64)>,
    /// Real variables read after the steps.
    pub outputs: Vec<u32>,
}

impl Setup {
    /// The setup of `fmu`: `inputs` set before every step, every Real
    /// output read after the steps.
    pub fn new<M: Model>(fmu: &Fmu<M>, inputs: Vec<(u32, f64)>) -> Self {
        let outputs = M::info()
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| {
                v.causality == Causality::Output && matches!(v.value, Value::Real { .. })
            })
            .map(|(i, _)| i as u32 + 1)
            .collect();
        Self {
            functions: fmu.functions(),
            guid: fmu.guid(),
            inputs,
            outputs,
        }
    }
}

/// VmRSS of this process in KiB (from /proc/self/status).
pub fn vm_rss_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .expect("a VmRSS line")
}

fn started(setup: &Setup, name: &str) -> Slave<'static> {
    let mut s = Slave::new(setup.functions, name, &setup.guid, false).expect("instantiate");
    assert_eq!(s.initialize(0.0, None), OK);
    s
}

/// Sets the inputs and makes step `k` (from k·H).
fn step(setup: &Setup, s: &mut Slave<'_>, k: usize) {
    let (vrs, values): (Vec<u32>, Vec<f64>) = setup.inputs.iter().copied().unzip();
    assert_eq!(s.set_real(&vrs, &values), OK);
    assert_eq!(s.do_step(k as f64 * H, H), OK, "step {k}");
}

/// The outputs' bit patterns, all finite.
fn outputs(setup: &Setup, s: &mut Slave<'_>) -> Vec<u64> {
    let mut out = vec![0.0; setup.outputs.len()];
    assert_eq!(s.get_real(&setup.outputs, &mut out), OK);
    assert!(
        out.iter().all(|x| x.is_finite()),
        "non-finite output: {out:?}"
    );
    out.iter().map(|x| x.to_bits()).collect()
}

/// A run of `steps` steps on a fresh instance: the outputs after each step.
pub fn run(setup: &Setup, name: &str, steps: usize) -> Vec<Vec<u64>> {
    let mut s = started(setup, name);
    (0..steps)
        .map(|k| {
            step(setup, &mut s, k);
            outputs(setup, &mut s)
        })
        .collect()
}

/// `n` instances alive at once, all initialized and stepped in lockstep
/// `steps` times, each giving the outputs of a single instance; all freed.
pub fn many_instances(setup: &Setup, n: usize, steps: usize) {
    let _guard = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let t0 = Instant::now();
    let before = vm_rss_kib();
    let expected = run(setup, "alone", steps);
    let mut all: Vec<Slave<'static>> = (0..n).map(|i| started(setup, &format!("i{i}"))).collect();
    for (k, want) in expected.iter().enumerate() {
        for s in &mut all {
            step(setup, s, k);
        }
        for (i, s) in all.iter_mut().enumerate() {
            assert_eq!(&outputs(setup, s), want, "instance {i} at step {k}");
        }
    }
    let peak = vm_rss_kib();
    drop(all);
    println!(
        "{n} instances alive at once, {steps} steps each: RSS {before} KiB before, {peak} KiB with all alive, {} KiB after freeing; {:.2} s",
        vm_rss_kib(),
        t0.elapsed().as_secs_f64()
    );
}

/// `cycles` times: instantiate, initialize, `steps` steps, read the
/// outputs, take 1-3 FMU states if `unfreed_states` (never freed: the FMU
/// must free them in fmi2FreeInstance), free. RSS after the last cycle may
/// exceed RSS after the `warm_up` first cycles by at most [`RSS_SLACK_KIB`].
pub fn flat_rss(
    setup: &Setup,
    label: &str,
    cycles: usize,
    warm_up: usize,
    steps: usize,
    unfreed_states: bool,
) {
    let _guard = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let t0 = Instant::now();
    let mut states = 0usize;
    let mut cycle = |i: usize| {
        let mut s = started(setup, "cycle");
        for k in 0..steps {
            step(setup, &mut s, k);
        }
        outputs(setup, &mut s);
        if unfreed_states {
            for _ in 0..(i % 3 + 1) {
                let mut st = FmuState::null();
                assert_eq!(s.get_fmu_state(&mut st), OK);
                states += 1;
                // `st` is dropped without fmi2FreeFMUstate on purpose.
            }
        }
        drop(s); // fmi2FreeInstance
    };
    let start = vm_rss_kib();
    for i in 0..warm_up {
        cycle(i);
    }
    let warm = vm_rss_kib();
    for i in warm_up..cycles {
        cycle(i);
    }
    let end = vm_rss_kib();
    let growth = end.saturating_sub(warm);
    println!(
        "{label}: {cycles} cycles ({states} FMU states left to fmi2FreeInstance): RSS {start} KiB at start, {warm} KiB after {warm_up} warm-up cycles, {end} KiB at the end: +{growth} KiB (slack {RSS_SLACK_KIB} KiB); {:.2} s",
        t0.elapsed().as_secs_f64()
    );
    assert!(
        growth <= RSS_SLACK_KIB,
        "{label}: RSS grew by {growth} KiB over {} cycles after the warm-up ({warm} -> {end} KiB)",
        cycles - warm_up
    );
}

/// `threads` threads, each with its own instance, run the same `steps`
/// steps; every thread's outputs equal a serial run's bit for bit.
pub fn threads_match_serial(setup: &Setup, threads: usize, steps: usize) {
    let _guard = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let t0 = Instant::now();
    let serial = run(setup, "serial", steps);
    let results: Vec<Vec<Vec<u64>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|i| scope.spawn(move || run(setup, &format!("thread{i}"), steps)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("thread"))
            .collect()
    });
    for (i, r) in results.iter().enumerate() {
        assert!(r == &serial, "thread {i} differs from the serial run");
    }
    println!(
        "{threads} threads x {steps} steps bit-identical to the serial run; {:.2} s",
        t0.elapsed().as_secs_f64()
    );
}
