//! Embedded Dormand-Prince 5(4) integrator with FSAL and adaptive steps, on
//! fixed-size nalgebra vectors (docs/design.md §3.4).
//!
//! Hand-written rather than taken from a crate: general-purpose ODE crates
//! (`ode_solvers`, ...) store the whole trajectory in `Vec`s and allocate on
//! every call, and do not end a call exactly on a given time; a
//! co-simulation step needs a stateless, allocation-free step from t to
//! exactly t + h with the state on the stack. The method is the classic
//! Dormand & Prince (1980) pair (Hairer, Nørsett & Wanner, "Solving ODEs I",
//! table 5.2): 7 stages, the last one reused as the first of the next step
//! (FSAL), 5th-order solution propagated, 4th-order embedded error estimate.

use nalgebra::SVector;

/// Work done by one call of [`dopri5`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepReport {
    /// Accepted internal steps.
    pub accepted: u32,
    /// Rejected internal steps.
    pub rejected: u32,
    /// Right-hand-side evaluations.
    pub evaluations: u32,
}

/// Why an integration call failed. The state is left at its value at the
/// start, except for [`PhysicsError::StepLimit`], where it has advanced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PhysicsError {
    /// The communication step is not positive and finite.
    InvalidStep {
        /// The rejected step size, s.
        h: f64,
    },
    /// The state or its derivative became NaN or infinite at time `t`.
    NonFinite {
        /// Time of the failure, s.
        t: f64,
    },
    /// The error control asked for an internal step below the resolution of t.
    StepTooSmall {
        /// Time of the failure, s.
        t: f64,
        /// The internal step that was too small, s.
        h: f64,
    },
    /// The call used up its internal steps (`Tolerances::max_steps`) before
    /// the end: the state holds the solution at `t`, the last accepted
    /// internal step (the start if none was accepted).
    StepLimit {
        /// Time the solution reached, s.
        t: f64,
    },
}

impl std::fmt::Display for PhysicsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::InvalidStep { h } => write!(f, "step size {h} is not positive and finite"),
            Self::NonFinite { t } => write!(f, "state became non-finite at t = {t}"),
            Self::StepTooSmall { t, h } => {
                write!(f, "internal step {h} too small at t = {t}")
            }
            Self::StepLimit { t } => {
                write!(
                    f,
                    "the internal-step limit of one call was reached at t = {t}"
                )
            }
        }
    }
}

impl std::error::Error for PhysicsError {}

/// Tolerances and limits of [`dopri5`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest internal step.
    pub max_step: f64,
    /// Largest number of internal steps (accepted + rejected) in one call.
    pub max_steps: u32,
}

// Dormand-Prince 5(4) tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// e = b(5th) − b*(4th)
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Integrate ẋ = f(t, x) from `t0` to exactly `t0 + h`, overwriting `x`.
///
/// Error control: err = RMS_i(ê_i / (atol + rtol·max(|x_i|, |x̃_i|))), a step
/// is accepted when err ≤ 1, the next step is h·clamp(0.9·err^(−1/5), 0.2, 5)
/// (no growth right after a rejection), capped by `max_step` and by the
/// remaining interval, so the last internal step lands exactly on t0 + h
/// (the returned end time is t0 + h by construction, not an accumulated sum).
/// The first internal step tries min(h, max_step). On error `x` is unchanged,
/// but for [`PhysicsError::StepLimit`]: then `x` is the solution at the
/// returned time, so a caller can report how far the call got.
pub fn dopri5<const N: usize, F>(
    mut f: F,
    t0: f64,
    h: f64,
    x: &mut SVector<f64, N>,
    tol: &Tolerances,
) -> Result<StepReport, PhysicsError>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    if !(h.is_finite() && h > 0.0) {
        return Err(PhysicsError::InvalidStep { h });
    }
    let t_end = t0 + h;
    let mut rep = StepReport::default();
    let mut t = t0;
    let mut y = *x;
    let mut k1 = f(t, &y);
    rep.evaluations += 1;
    if !k1.iter().all(|v| v.is_finite()) {
        return Err(PhysicsError::NonFinite { t });
    }
    let mut dt = h.min(tol.max_step);
    let mut last_rejected = false;
    let t_res = 64.0 * f64::EPSILON * t0.abs().max(t_end.abs()).max(h);
    loop {
        let remaining = t_end - t;
        // Land exactly on t_end: take the remainder if it is within 1% of dt.
        let finishing = dt >= remaining * (1.0 - 1e-2);
        if finishing {
            dt = remaining;
        }
        if dt < t_res {
            return Err(PhysicsError::StepTooSmall { t, h: dt });
        }
        if rep.accepted + rep.rejected >= tol.max_steps {
            *x = y;
            return Err(PhysicsError::StepLimit { t });
        }
        let k2 = f(t + C2 * dt, &(y + k1 * (A21 * dt)));
        let k3 = f(t + C3 * dt, &(y + (k1 * A31 + k2 * A32) * dt));
        let k4 = f(t + C4 * dt, &(y + (k1 * A41 + k2 * A42 + k3 * A43) * dt));
        let k5 = f(
            t + C5 * dt,
            &(y + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * dt),
        );
        let t_new = if finishing { t_end } else { t + dt };
        let k6 = f(
            t_new,
            &(y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * dt),
        );
        let y_new = y + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * dt;
        let k7 = f(t_new, &y_new);
        rep.evaluations += 6;
        let err_vec = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * dt;
        let mut sum = 0.0;
        let mut finite = true;
        for i in 0..N {
            let sc = tol.atol + tol.rtol * y[i].abs().max(y_new[i].abs());
            let r = err_vec[i] / sc;
            if !(r.is_finite() && k7[i].is_finite()) {
                finite = false;
            }
            sum += r * r;
        }
        let err = if finite {
            (sum / N as f64).sqrt()
        } else {
            f64::INFINITY
        };
        if err <= 1.0 {
            rep.accepted += 1;
            t = t_new;
            y = y_new;
            k1 = k7; // FSAL
            if finishing {
                *x = y;
                return Ok(rep);
            }
            let mut fac = if err > 0.0 { 0.9 * err.powf(-0.2) } else { 5.0 };
            fac = fac.clamp(0.2, 5.0);
            if last_rejected {
                fac = fac.min(1.0);
            }
            last_rejected = false;
            dt = (dt * fac).min(tol.max_step);
        } else {
            rep.rejected += 1;
            last_rejected = true;
            let fac = if err.is_finite() {
                (0.9 * err.powf(-0.2)).clamp(0.2, 1.0)
            } else {
                0.2
            };
            dt *= fac;
        }
    }
}
