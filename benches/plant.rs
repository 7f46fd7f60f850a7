//! Cost of the plant step (docs/design.md §3.4): µs per 1 ms communication step and RHS
//! evaluations per step over the default 2.5 s scenario with a constant τ,
//! in calm water and with waves (and wind) on; then the cost of one hull
//! slice or wing strip with the wave load on, relative to calm water at the
//! same pose (`WAVE_CELL_COST` of src/physics/plant.rs), at a few poses and
//! two resolutions.
//!
//! Run: `cargo bench --bench plant`.
use std::hint::black_box;
use std::time::Instant;

use nalgebra::Vector6;
use uaav::physics::plant::FIXED_EVALUATION_COST;
use uaav::physics::{Plant, PlantParams};

fn bench(name: &str, params: PlantParams, h: f64, t_end: f64, repeats: usize) {
    let plant = Plant::new(params).unwrap();
    let tau = Vector6::new(200.0, 0.0, 30.0, 0.0, -100.0, 0.0);
    let n = (t_end / h).round() as usize;
    let mut best = f64::INFINITY;
    let mut evals = 0u64;
    let mut rejected = 0u64;
    for _ in 0..repeats {
        let mut x = plant.initial_state();
        evals = 0;
        rejected = 0;
        let start = Instant::now();
        for i in 0..n {
            let r = plant.integrate(i as f64 * h, h, &mut x, &tau).unwrap();
            evals += r.evaluations as u64;
            rejected += r.rejected as u64;
        }
        black_box(&x);
        best = best.min(start.elapsed().as_secs_f64());
    }
    let x = plant.initial_state();
    let m = 20_000;
    let start = Instant::now();
    for i in 0..m {
        black_box(plant.evaluate(black_box(i as f64 * 1e-4), &x, &tau));
    }
    let per_eval = start.elapsed().as_secs_f64() / m as f64;
    println!(
        "{name:<28} h = {:>5.1} ms: {:>7.2} µs/step, {:>5.2} RHS evals/step, {:>4} rejected steps, {:>5.2} µs/RHS evaluation",
        h * 1e3,
        best / n as f64 * 1e6,
        evals as f64 / n as f64,
        rejected,
        per_eval * 1e6
    );
}

/// Best-of-3 seconds per `Plant::evaluate` at `x`, `m` calls.
fn per_evaluation(plant: &Plant, x: &uaav::physics::State, m: usize) -> f64 {
    let tau = Vector6::zeros();
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let start = Instant::now();
        for i in 0..m {
            black_box(plant.evaluate(black_box(i as f64 * 1e-4), x, &tau));
        }
        best = best.min(start.elapsed().as_secs_f64() / m as f64);
    }
    best
}

/// The wave load's cost per cell (slice or strip) in calm cells at one pose:
/// with per-evaluation times c (calm) and w (waves) and n cells, a calm
/// cell costs u = c/(16 + n) and a wave cell (w − 16u)/(n u).
fn cell_cost(slices: usize, strips: usize, name: &str, z: f64, pitch: f64) {
    let mut per = [0.0; 2];
    for (k, waves) in [false, true].into_iter().enumerate() {
        let mut p = PlantParams::default();
        p.numerics.hull_slices = slices;
        p.numerics.wing_strips = strips;
        p.waves.enabled = waves;
        let plant = Plant::new(p).unwrap();
        let mut x = plant.initial_state();
        x[2] = z;
        x[4] = pitch;
        per[k] = per_evaluation(&plant, &x, if slices > 100 { 300 } else { 20_000 });
    }
    let cells = (slices + 2 * strips) as f64;
    let unit = per[0] / (FIXED_EVALUATION_COST + cells);
    let wave_cell = (per[1] - FIXED_EVALUATION_COST * unit) / (cells * unit);
    println!(
        "{slices:>4} slices, {strips:>4} strips, {name:<26} µs/RHS calm {:>8.2}, waves {:>8.2}: a wave cell costs {wave_cell:>4.2} calm cells",
        per[0] * 1e6,
        per[1] * 1e6
    );
}

fn main() {
    let calm = PlantParams::default();
    let mut waves = PlantParams::default();
    waves.waves.enabled = true;
    waves.wind.enabled = true;
    bench("calm water (default)", calm.clone(), 1e-3, 2.5, 5);
    bench("waves + wind on", waves.clone(), 1e-3, 2.5, 3);
    bench("calm water (default)", calm, 1e-2, 2.5, 5);
    bench("waves + wind on", waves, 1e-2, 2.5, 3);
    for (slices, strips) in [(40, 6), (4096, 4096)] {
        for (name, z, pitch) in [
            ("submerged (initial state)", 2.0, 0.698),
            ("piercing the surface", 0.3, 0.698),
            ("level on the surface", 0.0, 0.0),
            ("in air", -3.0, 0.3),
        ] {
            cell_cost(slices, strips, name, z, pitch);
        }
    }
}
