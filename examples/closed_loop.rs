//! The default scenario (docs/design.md §6) as a monolithic closed loop: the plant
//! physics and the controller library called directly, no FMI, in the order a
//! Gauss–Seidel master uses (at t_k = k·h the controller commits x(t_k), the
//! plant holds its τ over [t_k, t_k + h]). The fmpy suite compares its FMU
//! closed loop against this.
//!
//! `cargo run --release --example closed_loop -- [--order N] [--out FILE.csv]`
//! writes time, the 12 states, τ, the applied disturbance and the estimate.

use std::io::Write;

use uaav::control::{Controller, ControllerParams, ObserverOrder, ReferenceSample, Sample};
use uaav::physics::{Diagnosis, Plant, PlantParams};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut order = ObserverOrder::First;
    let mut out: Option<String> = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--order" => {
                let code: i32 = args.next().ok_or("--order needs a value")?.parse()?;
                order = ObserverOrder::from_code(code).ok_or("--order must be 0, 1 or 2")?;
            }
            "--out" => out = Some(args.next().ok_or("--out needs a file")?),
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let h: f64 = 1e-3;
    let n = (2.5 / h).round() as usize;
    let plant = Plant::new(PlantParams::default())?;
    let mut cp = ControllerParams::default();
    cp.observer.order = order;
    let mut ctrl = Controller::new(cp)?;
    let ext = ReferenceSample::default();
    let mut x = plant.initial_state();

    let mut w: Box<dyn Write> = match &out {
        Some(p) => Box::new(std::io::BufWriter::new(std::fs::File::create(p)?)),
        None => Box::new(std::io::stdout().lock()),
    };
    let states = "eta.x,eta.y,eta.z,eta.phi,eta.theta,eta.psi,nu.u,nu.v,nu.w,nu.p,nu.q,nu.r";
    let dist =
        "disturbance.X,disturbance.Y,disturbance.Z,disturbance.K,disturbance.M,disturbance.N";
    let est =
        "disturbanceEstimate.X,disturbanceEstimate.Y,disturbanceEstimate.Z,disturbanceEstimate.M";
    writeln!(
        w,
        "time,{states},tau.X,tau.Y,tau.Z,tau.K,tau.M,tau.N,{dist},{est},immersion"
    )?;
    // The diagnosis of the current point: evaluated at the start, then what
    // each step reports of its end (as the plant FMU's outputs).
    let mut diagnosis = None;
    for k in 0..=n {
        let t = k as f64 * h;
        let c = ctrl.commit(t, &x, &ext, Sample::GAUSS_SEIDEL)?;
        let d = diagnosis.unwrap_or_else(|| Diagnosis::from(&plant.evaluate(t, &x, &c.tau)));
        let row: Vec<String> = std::iter::once(t)
            .chain(x.iter().copied())
            .chain(c.tau.iter().copied())
            .chain(d.disturbance.iter().copied())
            .chain(c.disturbance_estimate.iter().copied())
            .chain(std::iter::once(d.immersion))
            .map(|v| format!("{v:e}"))
            .collect();
        writeln!(w, "{}", row.join(","))?;
        if k < n {
            // Over [t_k, t_k+1], as an FMI master steps (t_k+1 − t_k, which
            // differs from h in the last bit).
            let (_, end) = plant.integrate_diagnosed(t, (k + 1) as f64 * h - t, &mut x, &c.tau)?;
            diagnosis = Some(end);
        }
    }
    Ok(())
}
