//! The computations of the work–precision study (docs/PERFORMANCE.md, "Work–precision and
//! scaling"), shared by `examples/work_precision` (the full sweep, written as JSON) and
//! `tests/work_precision.rs` (a small sweep with the frontier checks).
//!
//! The scenario is the one of `benches/plant.rs`: the default plant from its default initial
//! state, a constant τ = [200, 0, 30, 0, −100, 0] held over 2.5 s of communication steps, so
//! that the vehicle crosses the water surface; in calm water, or with waves and wind on.
//! Because τ is constant, the communication step changes only where the integrator restarts,
//! not the solution of the ODE: every run is compared with one reference trajectory at the
//! communication points it shares with it.
//!
//! Error: at each compared time the position error |Δp| (m), the attitude error θ (rad, the
//! angle of the rotation between the two attitudes) and the bound |Δp| + r_max θ (m) on the
//! displacement of any point of the vehicle (r_max: the vehicle point furthest from the body
//! origin). Cost: right-hand-side (RHS) evaluations, counted by the integrator, so
//! deterministic; and wall-clock time, measured (median of repeats).

use std::time::Instant;

use nalgebra::{Vector3, Vector6};
use serde::Serialize;
use uaav::physics::kinematics::rotation;
use uaav::physics::{Numerics, PhysicsError, Plant, PlantParams, State};

/// Simulated time of every run, s.
pub const T_END: f64 = 2.5;
/// The default communication step, s.
pub const H: f64 = 1e-3;
/// Communication step of the reference trajectory, s: it divides every step of the sweeps.
pub const H_REFERENCE: f64 = 1e-4;
/// Tolerances of the reference trajectory.
pub const REFERENCE_RTOL: f64 = 1e-12;
/// See [`REFERENCE_RTOL`].
pub const REFERENCE_ATOL: f64 = 1e-14;
/// Tolerances of the check of the reference (its distance to this one is its error estimate).
pub const CHECK_RTOL: f64 = 1e-11;
/// See [`CHECK_RTOL`].
pub const CHECK_ATOL: f64 = 1e-13;

/// The constant control τ = [X, Y, Z, K, M, N] of the scenario, N and N·m.
pub fn tau() -> Vector6<f64> {
    Vector6::new(200.0, 0.0, 30.0, 0.0, -100.0, 0.0)
}

/// The two environments of the study.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scenario {
    /// The default parameters: calm water, no wind (the synthetic load of eq 30 on).
    Calm,
    /// The default parameters with `waves.enabled` and `wind.enabled`.
    WavesWind,
}

impl Scenario {
    /// Both scenarios.
    pub const ALL: [Scenario; 2] = [Scenario::Calm, Scenario::WavesWind];

    /// Name in the output.
    pub fn name(self) -> &'static str {
        match self {
            Scenario::Calm => "calm",
            Scenario::WavesWind => "waves_wind",
        }
    }

    /// The plant parameters of the scenario with the default numerics.
    pub fn params(self) -> PlantParams {
        let mut p = PlantParams::default();
        if self == Scenario::WavesWind {
            p.waves.enabled = true;
            p.wind.enabled = true;
        }
        p
    }

    /// [`Scenario::params`] with `numerics` in place of the default ones.
    pub fn with(self, numerics: Numerics) -> PlantParams {
        let mut p = self.params();
        p.numerics = numerics;
        p
    }
}

/// A run: the state at every communication point t_k = k h, k = 0..=n, and the work done.
#[derive(Debug, Clone)]
pub struct Run {
    /// Communication step, s.
    pub h: f64,
    /// x(t_k), k = 0..=n.
    pub states: Vec<State>,
    /// RHS evaluations over the run.
    pub evaluations: u64,
    /// Rejected internal steps over the run.
    pub rejected: u64,
    /// Wall-clock time of the loop, s (the states stored as they are reached).
    pub seconds: f64,
}

impl Run {
    /// Number of communication steps.
    pub fn steps(&self) -> usize {
        self.states.len() - 1
    }

    /// RHS evaluations per communication step.
    pub fn evaluations_per_step(&self) -> f64 {
        self.evaluations as f64 / self.steps() as f64
    }
}

/// Integrate the scenario of `params` over [0, `t_end`] in communication steps of `h` (an
/// integer number of them) under [`tau`].
pub fn simulate(params: &PlantParams, h: f64, t_end: f64) -> Result<Run, PhysicsError> {
    let plant = Plant::new(params.clone()).expect("valid parameters");
    let n = (t_end / h).round() as usize;
    assert!(
        (n as f64 * h - t_end).abs() < 1e-9 * t_end,
        "{t_end} is not a multiple of {h}"
    );
    let tau = tau();
    let mut x = plant.initial_state();
    let mut states = Vec::with_capacity(n + 1);
    states.push(x);
    let (mut evaluations, mut rejected) = (0u64, 0u64);
    let start = Instant::now();
    for k in 0..n {
        let r = plant.integrate(k as f64 * h, h, &mut x, &tau)?;
        evaluations += u64::from(r.evaluations);
        rejected += u64::from(r.rejected);
        states.push(x);
    }
    let seconds = start.elapsed().as_secs_f64();
    Ok(Run {
        h,
        states,
        evaluations,
        rejected,
        seconds,
    })
}

/// [`simulate`] `repeats` times (at least once): the last run, with `seconds` the median of
/// the loop times. Everything but `seconds` is the same in every repeat.
pub fn simulate_timed(
    params: &PlantParams,
    h: f64,
    t_end: f64,
    repeats: usize,
) -> Result<Run, PhysicsError> {
    let mut times = Vec::new();
    let mut run = simulate(params, h, t_end)?;
    times.push(run.seconds);
    for _ in 1..repeats {
        run = simulate(params, h, t_end)?;
        times.push(run.seconds);
    }
    run.seconds = median(&mut times);
    Ok(run)
}

/// The reference trajectory of a scenario: resolution `numerics` (hull slices and wing
/// strips), rtol [`REFERENCE_RTOL`], atol [`REFERENCE_ATOL`], communication step
/// [`H_REFERENCE`] (also a bound on the internal step); with `check`, the same at
/// [`CHECK_RTOL`], [`CHECK_ATOL`], whose distance to the reference estimates its error.
pub fn reference(scenario: Scenario, numerics: Numerics, check: bool) -> Run {
    let (rtol, atol) = if check {
        (CHECK_RTOL, CHECK_ATOL)
    } else {
        (REFERENCE_RTOL, REFERENCE_ATOL)
    };
    let n = Numerics {
        rtol,
        atol,
        max_step: H_REFERENCE,
        ..numerics
    };
    simulate(&scenario.with(n), H_REFERENCE, T_END).expect("the reference integrates")
}

/// Distance from the body origin of the vehicle point furthest from it (hull ends, wing
/// tips), m.
pub fn vehicle_radius(params: &PlantParams) -> f64 {
    let v = &params.vehicle;
    let hull = v.l_u.max(v.l_d).hypot(v.radius);
    let wing = (v.wing_x.abs() + 0.5 * v.wing_chord)
        .hypot(0.5 * v.wing_span)
        .hypot(v.wing_z.abs() + 0.5 * v.wing_thickness);
    hull.max(wing)
}

/// Errors of a run against a reference, at the communication points they share.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Errors {
    /// |Δp| at t_end, m.
    pub final_position_m: f64,
    /// Attitude error at t_end, rad.
    pub final_attitude_rad: f64,
    /// |Δ[u, v, w]| at t_end, m/s.
    pub final_velocity_mps: f64,
    /// max_k |Δp(t_k)|, m.
    pub max_position_m: f64,
    /// max_k θ(t_k), rad.
    pub max_attitude_rad: f64,
    /// max_k (|Δp(t_k)| + r_max θ(t_k)): a bound on the largest displacement of any point of
    /// the vehicle over the run, m. The error of the frontier.
    pub max_body_m: f64,
}

/// Angle of the rotation between the attitudes of `a` and `b` (φ θ ψ at rows 3..6), rad:
/// 2 asin(‖R_a − R_b‖_F / √8), accurate for small angles.
pub fn attitude_error(a: &State, b: &State) -> f64 {
    let ra = rotation(a[3], a[4], a[5]);
    let rb = rotation(b[3], b[4], b[5]);
    let s = ((ra - rb).norm() / 8f64.sqrt()).min(1.0);
    2.0 * s.asin()
}

/// Errors of `run` against `reference` at every communication point of the coarser of the
/// two (their steps must be integer multiples of each other); `r_max` from
/// [`vehicle_radius`].
pub fn errors(run: &Run, reference: &Run, r_max: f64) -> Errors {
    let (coarse, fine) = if run.h >= reference.h {
        (run, reference)
    } else {
        (reference, run)
    };
    let ratio = (coarse.h / fine.h).round() as usize;
    assert!(
        ratio >= 1 && (ratio as f64 * fine.h - coarse.h).abs() < 1e-9 * coarse.h,
        "communication steps {} and {} are not multiples",
        coarse.h,
        fine.h
    );
    assert_eq!(coarse.steps() * ratio, fine.steps(), "different end times");
    let mut e = Errors {
        final_position_m: 0.0,
        final_attitude_rad: 0.0,
        final_velocity_mps: 0.0,
        max_position_m: 0.0,
        max_attitude_rad: 0.0,
        max_body_m: 0.0,
    };
    for (k, a) in coarse.states.iter().enumerate() {
        let b = &fine.states[k * ratio];
        let dp = Vector3::new(a[0] - b[0], a[1] - b[1], a[2] - b[2]).norm();
        let th = attitude_error(a, b);
        e.max_position_m = e.max_position_m.max(dp);
        e.max_attitude_rad = e.max_attitude_rad.max(th);
        e.max_body_m = e.max_body_m.max(dp + r_max * th);
        if k == coarse.steps() {
            e.final_position_m = dp;
            e.final_attitude_rad = th;
            e.final_velocity_mps = Vector3::new(a[6] - b[6], a[7] - b[7], a[8] - b[8]).norm();
        }
    }
    e
}

/// Median of `v` (sorted in place); NaN if empty.
pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

/// The states of `run` at every `every`-th communication point, with their times.
pub fn samples(run: &Run, every: usize) -> Vec<(f64, State)> {
    run.states
        .iter()
        .enumerate()
        .step_by(every.max(1))
        .map(|(k, x)| (k as f64 * run.h, *x))
        .collect()
}

/// Load errors of one resolution at a set of states, against the finest resolution.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct LoadErrors {
    /// max_k |ΔF| of the wave load (the Froude–Krylov load of `HydroState::wave_load`), N.
    pub wave_force_n: f64,
    /// max_k |ΔM| of the wave load, N·m.
    pub wave_moment_nm: f64,
    /// `wave_force_n` over max_k |F| of the finest wave load (0 in calm water).
    pub wave_force_rel: f64,
    /// `wave_moment_nm` over max_k |M| of the finest wave load.
    pub wave_moment_rel: f64,
    /// max_k |ΔF| of the whole load besides τ (τ_dist + F of `Evaluation`: restoring,
    /// damping, Coriolis, entry momentum, wave, wind, synthetic), N.
    pub total_force_n: f64,
    /// max_k |ΔM| of that load, N·m.
    pub total_moment_nm: f64,
    /// `total_force_n` over max_k |F| of the finest total load.
    pub total_force_rel: f64,
    /// `total_moment_nm` over max_k |M| of the finest total load.
    pub total_moment_rel: f64,
}

/// The wave load and the whole load besides τ of `plant` at `states`.
fn loads(plant: &Plant, states: &[(f64, State)]) -> Vec<(Vector6<f64>, Vector6<f64>)> {
    let tau = tau();
    states
        .iter()
        .map(|(t, x)| {
            let eta = x.fixed_rows::<6>(0).into_owned();
            let nu = x.fixed_rows::<6>(6).into_owned();
            let wave = plant.hydro(*t, &eta, &nu).wave_load;
            let ev = plant.evaluate(*t, x, &tau);
            (wave, ev.disturbance + ev.generalized_forces)
        })
        .collect()
}

/// Load errors of `plant` against `finest` at `states`.
pub fn load_errors(plant: &Plant, finest: &Plant, states: &[(f64, State)]) -> LoadErrors {
    let a = loads(plant, states);
    let b = loads(finest, states);
    let force = |v: &Vector6<f64>| v.fixed_rows::<3>(0).norm();
    let moment = |v: &Vector6<f64>| v.fixed_rows::<3>(3).norm();
    let mut e = [0.0f64; 8];
    for ((wa, ta), (wb, tb)) in a.iter().zip(&b) {
        e[0] = e[0].max(force(&(wa - wb)));
        e[1] = e[1].max(moment(&(wa - wb)));
        e[2] = e[2].max(force(wb));
        e[3] = e[3].max(moment(wb));
        e[4] = e[4].max(force(&(ta - tb)));
        e[5] = e[5].max(moment(&(ta - tb)));
        e[6] = e[6].max(force(tb));
        e[7] = e[7].max(moment(tb));
    }
    let rel = |d: f64, s: f64| if s > 0.0 { d / s } else { 0.0 };
    LoadErrors {
        wave_force_n: e[0],
        wave_moment_nm: e[1],
        wave_force_rel: rel(e[0], e[2]),
        wave_moment_rel: rel(e[1], e[3]),
        total_force_n: e[4],
        total_moment_nm: e[5],
        total_force_rel: rel(e[4], e[6]),
        total_moment_rel: rel(e[5], e[7]),
    }
}

/// Median wall-clock time of one RHS evaluation (`Plant::evaluate`) of `plant` over
/// `states`, µs: `repeats` timings of `passes` passes over all the states.
pub fn time_evaluation(
    plant: &Plant,
    states: &[(f64, State)],
    passes: usize,
    repeats: usize,
) -> f64 {
    let tau = tau();
    let mut times = Vec::new();
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        for _ in 0..passes {
            for (t, x) in states {
                std::hint::black_box(plant.evaluate(*t, std::hint::black_box(x), &tau));
            }
        }
        times.push(start.elapsed().as_secs_f64() / (passes * states.len()) as f64 * 1e6);
    }
    median(&mut times)
}

/// Tolerances of the trajectories of the resolution sweep (fine enough that the integrator's
/// share of their error is far below the resolution's; the JSON reports that share).
pub const RESOLUTION_RTOL: f64 = 1e-10;
/// See [`RESOLUTION_RTOL`].
pub const RESOLUTION_ATOL: f64 = 1e-12;

/// rtol of the sweep with atol tied to it (atol = rtol / 100, the ratio of the defaults).
pub const RTOL_GRID: [f64; 8] = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];
/// atol of the sweep at the default rtol.
pub const ATOL_GRID: [f64; 9] = [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12];
/// maxStep values of the sweeps, s (1.0: no bound within a communication step).
pub const MAX_STEP_GRID: [f64; 5] = [1e-3, 2e-3, 5e-3, 1e-2, 1.0];
/// Hull slices of the resolution sweep.
pub const HULL_GRID: [usize; 7] = [5, 10, 20, 40, 80, 160, 320];
/// Wing strips (per wing) of the resolution sweep.
pub const STRIP_GRID: [usize; 6] = [2, 3, 6, 12, 24, 48];
/// Communication steps of the step-size sweep, s; each divides [`STEP_COMPARE`].
pub const STEP_GRID: [f64; 8] = [1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2];
/// The step-size sweep compares every run at the multiples of this time, s.
pub const STEP_COMPARE: f64 = 2e-2;

/// `run` at the communication points that are multiples of `h` (a multiple of `run.h`);
/// the work and time of the run are kept.
pub fn coarsen(run: &Run, h: f64) -> Run {
    let every = (h / run.h).round() as usize;
    assert!((every as f64 * run.h - h).abs() < 1e-9 * h && every >= 1);
    Run {
        h,
        states: run.states.iter().step_by(every).copied().collect(),
        ..*run
    }
}

/// One configuration of the integrator sweeps at one communication step.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct IntegratorPoint {
    /// Which sweep: `rtol` (atol = rtol/100), `atol` (rtol default), `max_step`.
    pub sweep: &'static str,
    /// Communication step, s.
    pub h: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// maxStep, s.
    pub max_step: f64,
    /// RHS evaluations per communication step (deterministic).
    pub evaluations_per_step: f64,
    /// Rejected internal steps over the run (deterministic).
    pub rejected_steps: u64,
    /// Measured wall-clock time per communication step, µs (median of the repeats).
    pub us_per_step: f64,
    /// Errors against the reference at every communication point.
    pub errors: Errors,
    /// The default numerics.
    pub default: bool,
}

/// Run the scenario with the integrator settings `rtol`, `atol`, `max_step` (default
/// resolution) at communication step `h`, `repeats` times, against `reference`.
#[allow(clippy::too_many_arguments)]
pub fn integrator_point(
    scenario: Scenario,
    sweep: &'static str,
    h: f64,
    rtol: f64,
    atol: f64,
    max_step: f64,
    reference: &Run,
    repeats: usize,
) -> IntegratorPoint {
    let d = Numerics::default();
    let n = Numerics {
        rtol,
        atol,
        max_step,
        ..d
    };
    let params = scenario.with(n);
    let run = simulate_timed(&params, h, T_END, repeats).expect("the run integrates");
    IntegratorPoint {
        sweep,
        h,
        rtol,
        atol,
        max_step,
        evaluations_per_step: run.evaluations_per_step(),
        rejected_steps: run.rejected,
        us_per_step: run.seconds / run.steps() as f64 * 1e6,
        errors: errors(&run, reference, vehicle_radius(&params)),
        default: n == d && h == H,
    }
}

/// Communication step of the sweep where the tolerance, not the communication step, sets the
/// internal steps (with maxStep [`FREE_MAX_STEP`]), s.
pub const H_FREE: f64 = 2e-2;
/// maxStep of that sweep: no bound within a communication step.
pub const FREE_MAX_STEP: f64 = 1.0;

/// The integrator sweeps: at communication step [`H`], rtol with atol tied (`rtol`), atol at
/// the default rtol (`atol`), maxStep at the default tolerances (`max_step`); and rtol with
/// atol tied at [`H_FREE`] without a maxStep bound (`rtol_free`), compared at the multiples
/// of [`H_FREE`].
pub fn integrator_sweeps(
    scenario: Scenario,
    reference: &Run,
    repeats: usize,
) -> Vec<IntegratorPoint> {
    let d = Numerics::default();
    let mut out = Vec::new();
    for &rtol in &RTOL_GRID {
        out.push(integrator_point(
            scenario,
            "rtol",
            H,
            rtol,
            rtol * 1e-2,
            d.max_step,
            reference,
            repeats,
        ));
    }
    for &atol in &ATOL_GRID {
        out.push(integrator_point(
            scenario, "atol", H, d.rtol, atol, d.max_step, reference, repeats,
        ));
    }
    for &max_step in &MAX_STEP_GRID {
        out.push(integrator_point(
            scenario, "max_step", H, d.rtol, d.atol, max_step, reference, repeats,
        ));
    }
    for &rtol in &RTOL_GRID {
        out.push(integrator_point(
            scenario,
            "rtol_free",
            H_FREE,
            rtol,
            rtol * 1e-2,
            FREE_MAX_STEP,
            reference,
            repeats,
        ));
    }
    out
}

/// One resolution (hull slices, wing strips) of the resolution sweep.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ResolutionPoint {
    /// Hull slices.
    pub hull_slices: usize,
    /// Wing strips per wing.
    pub wing_strips: usize,
    /// `Plant::evaluation_cost` (deterministic relative cost of one RHS evaluation).
    pub evaluation_cost: f64,
    /// Measured wall-clock time of one RHS evaluation at the sampled states, µs (median).
    pub us_per_evaluation: f64,
    /// Load errors against the finest resolution at the sampled states.
    pub loads: LoadErrors,
    /// Trajectory errors against the finest resolution (both at [`RESOLUTION_RTOL`]), when
    /// computed.
    pub trajectory: Option<Errors>,
    /// The default resolution.
    pub default: bool,
}

/// The default numerics with `hull_slices` and `wing_strips`.
pub fn resolution(hull_slices: usize, wing_strips: usize) -> Numerics {
    Numerics {
        hull_slices,
        wing_strips,
        ..Numerics::default()
    }
}

/// A trajectory at resolution `numerics` with the tolerances of the resolution sweep.
pub fn resolution_run(scenario: Scenario, numerics: Numerics) -> Run {
    let n = Numerics {
        rtol: RESOLUTION_RTOL,
        atol: RESOLUTION_ATOL,
        ..numerics
    };
    simulate(&scenario.with(n), H, T_END).expect("the run integrates")
}

/// One point of the resolution sweep: loads at `states` against `finest`, the evaluation
/// timed (`repeats` timings of `passes` passes over the states), and with `finest_run` the
/// trajectory against it.
#[allow(clippy::too_many_arguments)]
pub fn resolution_point(
    scenario: Scenario,
    hull_slices: usize,
    wing_strips: usize,
    finest: &Plant,
    states: &[(f64, State)],
    finest_run: Option<&Run>,
    passes: usize,
    repeats: usize,
) -> ResolutionPoint {
    let n = resolution(hull_slices, wing_strips);
    let params = scenario.with(n);
    let plant = Plant::new(params.clone()).expect("valid parameters");
    let trajectory = finest_run.map(|f| {
        let run = resolution_run(scenario, n);
        errors(&run, f, vehicle_radius(&params))
    });
    ResolutionPoint {
        hull_slices,
        wing_strips,
        evaluation_cost: plant.evaluation_cost(),
        us_per_evaluation: time_evaluation(&plant, states, passes, repeats),
        loads: load_errors(&plant, finest, states),
        trajectory,
        default: n == Numerics::default(),
    }
}

/// The indices of the `points` (cost, error) that beat `default` in both by more than the
/// fraction `margin`: cost < (1 − margin) cost(default) and error < (1 − margin)
/// error(default). Empty when the default is on the efficient frontier within the margin.
pub fn dominating(points: &[(f64, f64)], default: (f64, f64), margin: f64) -> Vec<usize> {
    points
        .iter()
        .enumerate()
        .filter(|(_, p)| p.0 < (1.0 - margin) * default.0 && p.1 < (1.0 - margin) * default.1)
        .map(|(i, _)| i)
        .collect()
}
