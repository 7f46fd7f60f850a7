//! The default numerics against the work–precision study (docs/PERFORMANCE.md,
//! "Work–precision and scaling"): a calm-water subset of `examples/work_precision`, with its
//! computations (`examples/work_precision/study.rs`). Cost is the deterministic one (RHS
//! evaluations counted by the integrator; `Plant::evaluation_cost` per evaluation), error the
//! bound on the displacement of any point of the vehicle over the 2.5 s scenario
//! (`Errors::max_body_m`), so the checks do not depend on the machine's speed.
//!
//! What they catch: a default that costs more than some swept setting which is also more
//! accurate (a maxStep below the 1 ms communication step, an atol or rtol that buys rejected
//! steps and no accuracy, slices or strips spent where another split of the same work is more
//! accurate), and an integrator whose error stops falling as its tolerance tightens (a broken
//! error estimate or step-size control).

#[allow(dead_code)]
#[path = "../examples/work_precision/study.rs"]
mod study;

use std::sync::OnceLock;

use study::*;
use uaav::physics::{Numerics, Plant};

/// A swept setting counts against the default only when it is both cheaper and more accurate
/// by more than this fraction.
const MARGIN: f64 = 0.01;

fn calm_reference() -> &'static Run {
    static REFERENCE: OnceLock<Run> = OnceLock::new();
    REFERENCE.get_or_init(|| reference(Scenario::Calm, Numerics::default(), false))
}

#[test]
fn reference_is_converged() {
    let r = calm_reference();
    let check = reference(Scenario::Calm, Numerics::default(), true);
    let e = errors(&check, r, vehicle_radius(&Scenario::Calm.params()));
    assert!(e.max_body_m < 1e-8, "reference error estimate {e:?}");
}

#[test]
fn default_tolerances_are_on_the_frontier_at_the_default_step() {
    let points = integrator_sweeps(Scenario::Calm, calm_reference(), 1);
    let at_h: Vec<_> = points.iter().filter(|p| p.h == H).collect();
    let default = at_h
        .iter()
        .find(|p| p.default)
        .expect("the default is swept");
    let pairs: Vec<(f64, f64)> = at_h
        .iter()
        .map(|p| (p.evaluations_per_step, p.errors.max_body_m))
        .collect();
    let d = (default.evaluations_per_step, default.errors.max_body_m);
    let better = dominating(&pairs, d, MARGIN);
    assert!(
        better.is_empty(),
        "default (rtol {}, atol {}, maxStep {}: {:.3} evaluations/step, error {:.3e} m) is beaten by {:?}",
        default.rtol,
        default.atol,
        default.max_step,
        d.0,
        d.1,
        better.iter().map(|&i| at_h[i]).collect::<Vec<_>>()
    );
    // The default's error is the integrator's share, far below the resolution's (~1 cm).
    assert!(d.1 < 1e-4, "default integrator error {:.3e} m", d.1);
}

#[test]
fn error_falls_as_the_tolerance_tightens() {
    let r = calm_reference();
    let errs: Vec<f64> = RTOL_GRID
        .iter()
        .map(|&rtol| {
            let p = integrator_point(
                Scenario::Calm,
                "rtol_free",
                H_FREE,
                rtol,
                rtol * 1e-2,
                FREE_MAX_STEP,
                r,
                1,
            );
            p.errors.max_body_m
        })
        .collect();
    for (w, rt) in errs.windows(2).zip(RTOL_GRID.windows(2)) {
        assert!(
            w[1] < w[0],
            "error {:.3e} m at rtol {:e} is not below {:.3e} m at rtol {:e}",
            w[1],
            rt[1],
            w[0],
            rt[0]
        );
    }
    let span = errs[0] / errs[errs.len() - 1];
    assert!(
        span > 1e4,
        "7 decades of rtol reduce the error by only {span:.1}x: {errs:?}"
    );
}

#[test]
fn default_resolution_is_on_the_frontier() {
    let scenario = Scenario::Calm;
    let finest_n = resolution(320, 48);
    let finest_run = resolution_run(scenario, finest_n);
    let finest = Plant::new(scenario.with(finest_n)).unwrap();
    let states = samples(&finest_run, 50);
    let mut points = Vec::new();
    for h in [10, 20, 40, 80] {
        for w in [2, 3, 6, 12] {
            points.push(resolution_point(
                scenario,
                h,
                w,
                &finest,
                &states,
                Some(&finest_run),
                1,
                1,
            ));
        }
    }
    let error = |p: &ResolutionPoint| p.trajectory.unwrap().max_body_m;
    let default = points
        .iter()
        .find(|p| p.default)
        .expect("the default is swept");
    let pairs: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (p.evaluation_cost, error(p)))
        .collect();
    let d = (default.evaluation_cost, error(default));
    let better = dominating(&pairs, d, MARGIN);
    assert!(
        better.is_empty(),
        "default resolution (cost {}, error {:.3e} m) is beaten by {:?}",
        d.0,
        d.1,
        better
            .iter()
            .map(|&i| (points[i].hull_slices, points[i].wing_strips, pairs[i]))
            .collect::<Vec<_>>()
    );
    // Doubling the hull slices from the default divides the error by about 4 (second order).
    let at = |h: usize, w: usize| {
        error(
            points
                .iter()
                .find(|p| p.hull_slices == h && p.wing_strips == w)
                .unwrap(),
        )
    };
    let ratio = at(20, 6) / at(40, 6);
    assert!(
        (2.5..6.0).contains(&ratio),
        "20 -> 40 hull slices divide the error by {ratio:.2}"
    );
}
