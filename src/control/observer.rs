//! Nonlinear disturbance observer (paper eq 23–27, after Chen 2000/2004), in
//! the acceleration-level form of docs/design.md §4 (filtering at force level
//! by default, [`EstimateLevel`]), discretized for a sampled loop (docs/design.md
//! §4, §8.5) and warm-started from its first measurement.
//!
//! Continuous form. With p(x₂) = c·x₂ and L = ∂p/∂x₂ = c·I, the observer
//! d̂_a = χ + p, χ̇ = −Lχ − L(p + f₂ + Bu) gives dd̂_a/dt = c(d_a − d̂_a),
//! where d_a = ẋ₂ − f₂ − Bu is the disturbance **acceleration** of eq 14.
//! This holds whatever M(t) does, whereas p = c·M x₂ would report Ṁx₂ (added
//! mass vanishing during the exit) as a disturbance. The generalized force
//! reported is d̂ = M₄ d̂_a.
//!
//! Sampled form. The controller sees x₂ only at samples t_k, and u is held
//! over [t_{k−1}, t_k]. Over that step
//! x₂(t_k) − x₂(t_{k−1}) = ∫ (f₂ + B u_{k−1} + d_a) dt, so
//!
//! d_meas,k = (x₂(t_k) − x₂(t_{k−1}))/h − ½(a(t_{k−1}) + a(t_k)),
//! a = f₂ + B u_{k−1} (both ends with the held u of that step),
//!
//! is the mean of d_a over the step (trapezoid error O(h² ä)), i.e. d_a at
//! the mid-step t_{k−½}. It is then filtered:
//! - order 1 (the paper's NDO): d̂_a,k = d̂_a,k−1 + (1 − e^{−ch})(d_meas,k − d̂_a,k−1),
//!   the exact discretization of dd̂_a/dt = c(d_a − d̂_a) with d_a constant
//!   over the step. Its error on a sinusoid of amplitude A and frequency ω is
//!   A ω/√(c² + ω²).
//! - order 2 (extended state, also estimating ḋ_a): a (d, ḋ) tracker with a
//!   double pole at bandwidth c, at the measurement instants t_{k−½}; its
//!   estimate is extrapolated by ½h to t_k. Its error on a sinusoid is
//!   A ω²/(c² + ω²).
//! - order 0: no observer (d̂ = 0).
//!
//! Warm start. No measurement exists at the first sample t₀, so d̂(t₀) = 0.
//! The first measurement (of the step [t₀, t₁]) initialises the state:
//! d̂ = d_meas,1 (order 1 at t₁; order 2 at t₁ − h/2, extrapolated to t₁),
//! and for order 2 ḋ̂ = 0. The filters then run unchanged. Starting the
//! filters from d̂ = 0 would add a transient −d(t₀)·e^{−ct} (order 1) or
//! −d(t₀)·(1 + ct)e^{−ct} plus the rate term below (order 2, double pole:
//! 0.12 s to settle on the sway load of eq 30); the warm start leaves
//! only the measurement error of the first step and, for order 2, the
//! unknown rate: an error −ḋ(t₀)·t·e^{−ct}, at most |ḋ(t₀)|/(e c). ḋ̂ is not
//! taken from the first two measurements: their difference over h amplifies
//! any error of the first measurement by 1/h. That step is the one where τ
//! does not yet cancel the disturbance, so errors proportional to the net
//! force (model reduction: the 4-DOF B of eq 14 drops the ṙ column of the
//! mass matrix, and the sway–yaw added mass makes the true sway response to
//! a net force 12% larger) are largest in it: 0.3 N on the 2.5 N sway load
//! of eq 30, a rate error of about 340 N/s at h = 1 ms. The rule is the same for any
//! disturbance; [`super::Controller::reset`] restarts it.
//!
//! Level ([`EstimateLevel`]). The paper's NDO filters d_a and reports
//! d̂ = M₄ d̂_a; while M₄ changes (the exit), that report carries an extra lag
//! (1/c)Ṁ₄M₄⁻¹d. The force-level variant filters the same measurement
//! weighted by the step's mean M₄ (a generalized-force measurement, still
//! without any Ṁx₂ term) and uses d̂_a = M₄⁻¹d̂ in the control law.
use nalgebra::Vector4;
use serde::{Deserialize, Serialize};

/// Observer order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ObserverOrder {
    /// 0: no observer, d̂ = 0.
    Off,
    /// 1: the paper's first-order NDO (eq 23–27).
    #[default]
    First,
    /// 2: second-order (d, ḋ) extended-state observer, both poles at c.
    Second,
}

impl ObserverOrder {
    /// Integer code: 0 off, 1 first order, 2 second order.
    pub fn code(self) -> i32 {
        match self {
            ObserverOrder::Off => 0,
            ObserverOrder::First => 1,
            ObserverOrder::Second => 2,
        }
    }

    /// Inverse of [`ObserverOrder::code`]; `None` for an unknown code.
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            0 => Some(ObserverOrder::Off),
            1 => Some(ObserverOrder::First),
            2 => Some(ObserverOrder::Second),
            _ => None,
        }
    }
}

/// What the observer filters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum EstimateLevel {
    /// 0: the disturbance acceleration d_a of eq 14 (the paper's NDO with
    /// p = c·x₂); d̂ = M₄ d̂_a is reported.
    Acceleration,
    /// 1: the generalized force: the same measurement weighted by the step's
    /// mean mass submatrix, D_meas = ½(M₄,k−1 + M₄,k) d_meas, is filtered;
    /// d̂_a = M₄⁻¹ d̂ is used by the control law. Its lag on d is exactly the
    /// formula of the module doc even while M₄ changes (no (1/c)Ṁ₄M₄⁻¹d
    /// term). The default: the loads to estimate are forces, and the
    /// vehicle's mass matrix changes through the exit.
    #[default]
    Force,
}

impl EstimateLevel {
    /// Integer code: 0 acceleration, 1 force.
    pub fn code(self) -> i32 {
        match self {
            EstimateLevel::Acceleration => 0,
            EstimateLevel::Force => 1,
        }
    }

    /// Inverse of [`EstimateLevel::code`]; `None` for an unknown code.
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            0 => Some(EstimateLevel::Acceleration),
            1 => Some(EstimateLevel::Force),
            _ => None,
        }
    }
}

/// Observer parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObserverParams {
    /// Bandwidth c of eq 25 (p = c·x₂, L = c·I), 1/s. Paper: 50.
    pub c: f64,
    /// Order: 0 off, 1 the paper's NDO, 2 the extended-state observer.
    pub order: ObserverOrder,
    /// Filtered quantity: disturbance acceleration (paper) or force.
    pub level: EstimateLevel,
}

impl Default for ObserverParams {
    fn default() -> Self {
        ObserverParams {
            c: 50.0,
            order: ObserverOrder::First,
            level: EstimateLevel::Force,
        }
    }
}

/// Observer state between samples, at the level of [`EstimateLevel`]
/// (m/s² and rad/s², or N and N·m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct ObserverState {
    /// Order 1: the estimate at the last sample. Order 2: the estimate at `t_meas`.
    pub d: Vector4<f64>,
    /// Order 2: estimate of its rate at `t_meas` (zero for order 1).
    pub d_rate: Vector4<f64>,
    /// Order 2: the instant the state refers to (the last mid-step); order 1:
    /// the last sample.
    pub t_meas: f64,
    /// Whether a measurement has been folded in. `false` until the first
    /// one, which [`ObserverParams::update`] then takes as the initial
    /// estimate (the warm start of the module doc).
    pub warm: bool,
}

impl ObserverState {
    /// The zero estimate, referred to time `t0` (the first sample).
    pub fn zero(t0: f64) -> Self {
        ObserverState {
            d: Vector4::zeros(),
            d_rate: Vector4::zeros(),
            t_meas: t0,
            warm: false,
        }
    }
}

/// The disturbance-acceleration measurement of one sampled step (module doc):
/// d_meas = (x₂,k − x₂,k−1)/h − ½(a_start + a_end), a = f₂ + B u_held at the
/// step's start and end.
pub fn measure(
    h: f64,
    x2_prev: &Vector4<f64>,
    x2_now: &Vector4<f64>,
    a_start: &Vector4<f64>,
    a_end: &Vector4<f64>,
) -> Vector4<f64> {
    (x2_now - x2_prev) / h - (a_start + a_end) * 0.5
}

impl ObserverParams {
    /// Fold in the measurement `d_meas` of the step [t_k − h, t_k] (its
    /// midpoint is t_k − h/2) and return the new state. Order 1: the
    /// exact-lag update of the module doc. Order 2: predict (d, ḋ) from
    /// `t_meas` to the new midpoint over Δ, then correct with α = 1 − ρ²,
    /// β = (1 − ρ)², ρ = e^{−cΔ} (the discrete α-β tracker whose two poles are
    /// both at e^{−cΔ}, i.e. both continuous poles at −c).
    ///
    /// Warm start: on the first measurement (`s.warm == false`) both orders
    /// take d̂ = `d_meas` instead of filtering it against the initial zero,
    /// and order 2 sets ḋ̂ = 0 (at the mid-step, t_k − h/2); from the second
    /// measurement on, the filters above run unchanged (c stays the
    /// bandwidth). Module doc, "Warm start".
    pub fn update(
        &self,
        s: &ObserverState,
        t_k: f64,
        h: f64,
        d_meas: &Vector4<f64>,
    ) -> ObserverState {
        match self.order {
            ObserverOrder::Off => ObserverState::zero(t_k),
            ObserverOrder::First => {
                let d = if s.warm {
                    let g = -(-self.c * h).exp_m1();
                    s.d + (d_meas - s.d) * g
                } else {
                    *d_meas
                };
                ObserverState {
                    d,
                    d_rate: Vector4::zeros(),
                    t_meas: t_k,
                    warm: true,
                }
            }
            ObserverOrder::Second => {
                let t_mid = t_k - 0.5 * h;
                let dt = t_mid - s.t_meas;
                if dt <= 0.0 {
                    return *s;
                }
                if !s.warm {
                    return ObserverState {
                        d: *d_meas,
                        d_rate: Vector4::zeros(),
                        t_meas: t_mid,
                        warm: true,
                    };
                }
                let rho = (-self.c * dt).exp();
                let alpha = 1.0 - rho * rho;
                let beta = (1.0 - rho) * (1.0 - rho);
                let d_pred = s.d + s.d_rate * dt;
                let innov = d_meas - d_pred;
                ObserverState {
                    d: d_pred + innov * alpha,
                    d_rate: s.d_rate + innov * (beta / dt),
                    t_meas: t_mid,
                    warm: true,
                }
            }
        }
    }

    /// The estimate at time `t` from state `s`: order 1 the state itself, order 2
    /// extrapolated from `t_meas` to `t` with the rate estimate.
    pub fn estimate(&self, s: &ObserverState, t: f64) -> Vector4<f64> {
        match self.order {
            ObserverOrder::Off => Vector4::zeros(),
            ObserverOrder::First => s.d,
            ObserverOrder::Second => s.d + s.d_rate * (t - s.t_meas),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Drive the observer with the exact step means of d(t) = A sin(ωt).
    fn run(order: ObserverOrder, omega: f64) -> f64 {
        let p = ObserverParams {
            c: 50.0,
            order,
            level: EstimateLevel::Acceleration,
        };
        let h = 1e-3;
        let mut s = ObserverState::zero(0.0);
        let mut worst: f64 = 0.0;
        for k in 1..=3000 {
            let t = k as f64 * h;
            // mean of sin over [t−h, t]
            let mean = ((omega * (t - h)).cos() - (omega * t).cos()) / (omega * h);
            s = p.update(&s, t, h, &Vector4::repeat(mean));
            if t > 1.0 {
                let e = p.estimate(&s, t)[0] - (omega * t).sin();
                worst = worst.max(e.abs());
            }
        }
        worst
    }

    #[test]
    fn first_order_lag_matches_formula() {
        let w = 2.0 * std::f64::consts::PI;
        let e = run(ObserverOrder::First, w);
        let theory = w / (50.0f64.powi(2) + w * w).sqrt();
        assert!((e / theory - 1.0).abs() < 0.05, "{e} vs {theory}");
    }

    /// Warm start: the first measurement is the estimate (both orders), so a
    /// constant disturbance is exact from the first measurement on; order 2
    /// starts with ḋ̂ = 0, so on a ramp its error is −ḋ t e^{−ct} (t from the
    /// first measurement), at most |ḋ|/(e c), and below 1% of that by 0.2 s.
    #[test]
    fn warm_start_from_first_measurement() {
        let h = 1e-3;
        for order in [ObserverOrder::First, ObserverOrder::Second] {
            let p = ObserverParams {
                order,
                ..Default::default()
            };
            let s0 = ObserverState::zero(0.0);
            assert_eq!(p.estimate(&s0, 0.0), Vector4::zeros());
            let d = Vector4::new(2.5, -1.0, 0.02, 0.25);
            let mut s = s0;
            for k in 1..=100 {
                let t = k as f64 * h;
                s = p.update(&s, t, h, &d);
                let e = (p.estimate(&s, t) - d).amax();
                assert!(e < 1e-12, "{order:?}: constant d, error {e} at step {k}");
            }
            // A ramp d = r t: the step mean is d at the mid-step.
            let r = 30.0;
            let mut s = s0;
            let mut worst: f64 = 0.0;
            for k in 1..=300 {
                let t = k as f64 * h;
                s = p.update(&s, t, h, &Vector4::repeat(r * (t - 0.5 * h)));
                let e = (p.estimate(&s, t)[0] - r * t).abs();
                worst = worst.max(e);
                if k == 1 {
                    assert!(s.warm && s.d_rate == Vector4::zeros());
                }
                if order == ObserverOrder::Second && t >= 0.2 {
                    assert!(e < 0.01 * r / (std::f64::consts::E * p.c), "{e} at {t}");
                }
            }
            let bound = match order {
                // The lag r/c of the ramp, reached from below.
                ObserverOrder::First => r / p.c,
                _ => r / (std::f64::consts::E * p.c),
            };
            assert!(worst <= 1.05 * bound, "{order:?}: {worst} vs {bound}");
        }
    }

    #[test]
    fn second_order_lag_matches_formula() {
        let w = 2.0 * std::f64::consts::PI;
        let e = run(ObserverOrder::Second, w);
        let theory = w * w / (50.0f64.powi(2) + w * w);
        assert!((e / theory - 1.0).abs() < 0.1, "{e} vs {theory}");
    }
}
