//! Work–precision study of the plant (docs/PERFORMANCE.md, "Work–precision and scaling"):
//! integrator error against cost, wave-load and trajectory error against the resolution's
//! cost, and cost per simulated second against the communication step, for the scenario of
//! `benches/plant.rs` (2.5 s under a constant τ, the vehicle crossing the surface) in calm
//! water and with waves and wind on. See `study.rs` for the error and cost measures.
//!
//! ```text
//! cargo run --release --example work_precision -- [--repeats N] OUT.json
//! ```
//!
//! writes one JSON object to OUT.json:
//!
//! - `integrator`: at the default 1 ms step and resolution, rtol 1e-3..1e-10 with atol =
//!   rtol/100, atol 1e-4..1e-12 at rtol 1e-6, maxStep 1e-3..1 at the default tolerances:
//!   and rtol 1e-3..1e-10 at 20 ms steps without a maxStep bound (the tolerance sets the
//!   internal steps): RHS evaluations per step and µs per step against the errors to a
//!   reference at rtol 1e-12, atol 1e-14, 0.1 ms steps;
//! - `resolution`: every hull-slice count 5..320 with every wing-strip count 2..48: the
//!   relative cost of an RHS evaluation (`Plant::evaluation_cost`) and its measured time, the
//!   error of the wave load and of the whole load besides τ at states every 10 ms along the
//!   finest run, and of the trajectory, against 320 slices and 48 strips;
//! - `step_size`: communication steps 0.1..20 ms with every maxStep: RHS evaluations and µs
//!   per simulated second against the errors to the reference at the multiples of 20 ms.
//!
//! Everything but the times (`us_*`) is deterministic: a rerun on the same build gives the
//! same numbers. The times are medians of `--repeats` (default 5) runs.

#[allow(dead_code)]
mod study;

use std::collections::HashMap;

use serde::Serialize;
use serde_json::json;
use uaav::physics::{Numerics, Plant, PlantParams};

use study::*;

/// One (communication step, maxStep) of the step-size sweep.
#[derive(Debug, Clone, Copy, Serialize)]
struct StepPoint {
    /// Communication step, s.
    h: f64,
    /// maxStep, s.
    max_step: f64,
    /// RHS evaluations per simulated second (deterministic).
    evaluations_per_second: f64,
    /// RHS evaluations per communication step.
    evaluations_per_step: f64,
    /// Measured µs of computation per simulated second (median of the repeats).
    us_per_second: f64,
    /// Errors against the reference at the multiples of [`STEP_COMPARE`].
    errors: Errors,
    /// The default numerics and communication step.
    default: bool,
}

fn step_sweep(scenario: Scenario, reference: &Run, repeats: usize) -> Vec<StepPoint> {
    let d = Numerics::default();
    let r_max = vehicle_radius(&scenario.params());
    let reference = coarsen(reference, STEP_COMPARE);
    // With maxStep ≥ h the bound never binds within a call: those runs are one run.
    let mut done: HashMap<(u64, u64), StepPoint> = HashMap::new();
    let mut out = Vec::new();
    for &h in &STEP_GRID {
        for &max_step in &MAX_STEP_GRID {
            let effective = max_step.min(h);
            let key = (h.to_bits(), effective.to_bits());
            let p = if let Some(p) = done.get(&key) {
                *p
            } else {
                eprintln!("  step h = {h:e}, maxStep = {max_step:e}");
                let n = Numerics { max_step, ..d };
                let run = simulate_timed(&scenario.with(n), h, T_END, repeats)
                    .expect("the run integrates");
                let p = StepPoint {
                    h,
                    max_step,
                    evaluations_per_second: run.evaluations as f64 / T_END,
                    evaluations_per_step: run.evaluations_per_step(),
                    us_per_second: run.seconds / T_END * 1e6,
                    errors: errors(&coarsen(&run, STEP_COMPARE), &reference, r_max),
                    default: false,
                };
                done.insert(key, p);
                p
            };
            out.push(StepPoint {
                max_step,
                default: h == H && max_step == d.max_step,
                ..p
            });
        }
    }
    out
}

fn resolution_sweep(
    scenario: Scenario,
    repeats: usize,
) -> (Vec<ResolutionPoint>, serde_json::Value) {
    let hs = *HULL_GRID.last().unwrap();
    let ws = *STRIP_GRID.last().unwrap();
    eprintln!("  finest resolution {hs}/{ws}");
    let finest_n = resolution(hs, ws);
    let finest_run = resolution_run(scenario, finest_n);
    let finest = Plant::new(scenario.with(finest_n)).expect("valid parameters");
    let states = samples(&finest_run, 10);
    // The integrator's share of the trajectory errors: the default resolution at the sweep's
    // tolerances against the same resolution at the reference tolerances.
    let d = Numerics::default();
    let at_sweep = resolution_run(scenario, d);
    let at_reference = reference(scenario, d, false);
    let floor = errors(&at_sweep, &at_reference, vehicle_radius(&scenario.params()));
    let mut out = Vec::new();
    for &h in &HULL_GRID {
        for &w in &STRIP_GRID {
            eprintln!("  resolution {h}/{w}");
            out.push(resolution_point(
                scenario,
                h,
                w,
                &finest,
                &states,
                Some(&finest_run),
                20,
                repeats,
            ));
        }
    }
    let meta = json!({
        "finest": {"hull_slices": hs, "wing_strips": ws},
        "rtol": RESOLUTION_RTOL,
        "atol": RESOLUTION_ATOL,
        "sampled_states": states.len(),
        "sample_interval_s": 10.0 * H,
        "integrator_error_at_default_resolution": floor,
    });
    (out, meta)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut repeats = 5usize;
    let mut out: Option<String> = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--repeats" => repeats = args.next().ok_or("--repeats needs a value")?.parse()?,
            "-h" | "--help" => {
                println!("work_precision [--repeats N] OUT.json");
                return Ok(());
            }
            other if out.is_none() && !other.starts_with('-') => out = Some(other.to_string()),
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let out = out.ok_or("usage: work_precision [--repeats N] OUT.json")?;
    let d = Numerics::default();
    let mut scenarios = Vec::new();
    for scenario in Scenario::ALL {
        eprintln!("{}: reference", scenario.name());
        let reference_run = reference(scenario, d, false);
        let check = reference(scenario, d, true);
        let r_max = vehicle_radius(&scenario.params());
        let reference_error = errors(&check, &reference_run, r_max);
        eprintln!("{}: integrator sweeps", scenario.name());
        let integrator = integrator_sweeps(scenario, &reference_run, repeats);
        eprintln!("{}: step-size sweep", scenario.name());
        let steps = step_sweep(scenario, &reference_run, repeats);
        eprintln!("{}: resolution sweep", scenario.name());
        let (res, res_meta) = resolution_sweep(scenario, repeats);
        scenarios.push(json!({
            "name": scenario.name(),
            "reference": {
                "h": H_REFERENCE,
                "rtol": REFERENCE_RTOL,
                "atol": REFERENCE_ATOL,
                "max_step": H_REFERENCE,
                "evaluations": reference_run.evaluations,
                "check": {"rtol": CHECK_RTOL, "atol": CHECK_ATOL},
                "error_estimate": reference_error,
            },
            "integrator": integrator,
            "step_size": steps,
            "resolution": res,
            "resolution_sweep": res_meta,
        }));
    }
    let p = PlantParams::default();
    let doc = json!({
        "generator": "cargo run --release --example work_precision -- OUT.json",
        "t_end_s": T_END,
        "h_s": H,
        "tau": tau().as_slice(),
        "defaults": p.numerics,
        "vehicle_radius_m": vehicle_radius(&p),
        "repeats": repeats,
        "cores": std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0),
        "scenarios": scenarios,
    });
    std::fs::write(&out, serde_json::to_string_pretty(&doc)? + "\n")?;
    eprintln!("wrote {out}");
    Ok(())
}
