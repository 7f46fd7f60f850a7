//! Reference trajectory x₁d = [x_d y_d z_d θ_d] with its first and second time
//! derivatives (paper eq 31, docs/design.md §4).
//!
//! eq 31 gives x_d(t) and the paper's "z_d", which is a **height** (the paper's
//! z axis points up, docs/design.md §2 and §8.1). Here z is NED (down), so the built-in
//! reference is z_d = −h_d(t). y_d = 0. The paper gives no θ_d(t), only
//! θ_d0 = 0.698 rad; θ_d is a constant parameter (docs/design.md §8.6). eq 31 is a curve
//! fit, meaningful on roughly t ∈ [0, 2.5] s; it diverges after that.
use nalgebra::Vector4;
use serde::{Deserialize, Serialize};

/// One term a·sin(ω t + φ) of a sum of sines.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sine {
    a: f64,
    omega: f64,
    phase: f64,
}

/// x_d(t) of eq 31: 2.264 sin(1.259t − 0.3385) + 1.98 sin(1.34t + 2.755), m.
const X_D: [Sine; 2] = [
    Sine {
        a: 2.264,
        omega: 1.259,
        phase: -0.3385,
    },
    Sine {
        a: 1.98,
        omega: 1.34,
        phase: 2.755,
    },
];

/// h_d(t) of eq 31 (the paper's z_d, a height, positive up), m:
/// 5.964 sin(1.993t − 2.33) + 47.18 sin(3.116t − 0.02317)
/// + 43.15 sin(3.188t + 3.064) + 0.0819 sin(7.647t + 2.479).
const H_D: [Sine; 4] = [
    Sine {
        a: 5.964,
        omega: 1.993,
        phase: -2.33,
    },
    Sine {
        a: 47.18,
        omega: 3.116,
        phase: -0.02317,
    },
    Sine {
        a: 43.15,
        omega: 3.188,
        phase: 3.064,
    },
    Sine {
        a: 0.0819,
        omega: 7.647,
        phase: 2.479,
    },
];

/// Value, first and second derivative of Σ a sin(ωt + φ).
fn sum_of_sines(terms: &[Sine], t: f64) -> (f64, f64, f64) {
    let mut v = 0.0;
    let mut dv = 0.0;
    let mut ddv = 0.0;
    for s in terms {
        let (sn, cs) = (s.omega * t + s.phase).sin_cos();
        v += s.a * sn;
        dv += s.a * s.omega * cs;
        ddv -= s.a * s.omega * s.omega * sn;
    }
    (v, dv, ddv)
}

/// Which reference the controller tracks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ReferenceMode {
    /// eq 31 built in, heights converted to NED (z_d = −h_d), y_d = 0,
    /// θ_d = `ReferenceParams::theta_d` (integer value 0).
    #[default]
    BuiltIn,
    /// x₁d, ẋ₁d, ẍ₁d supplied by the caller at every sample (integer value 1).
    External,
}

impl ReferenceMode {
    /// Integer code: 0 = built in (eq 31), 1 = external.
    pub fn code(self) -> i32 {
        match self {
            ReferenceMode::BuiltIn => 0,
            ReferenceMode::External => 1,
        }
    }

    /// Inverse of [`ReferenceMode::code`]; `None` for an unknown code.
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            0 => Some(ReferenceMode::BuiltIn),
            1 => Some(ReferenceMode::External),
            _ => None,
        }
    }
}

/// Parameters of the reference.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReferenceParams {
    /// Built-in eq 31 or external.
    pub mode: ReferenceMode,
    /// Constant desired pitch θ_d of the built-in reference, rad (the paper's
    /// θ_d0 = 0.698 rad; docs/design.md §8.6).
    pub theta_d: f64,
}

/// The interval, s, on which the built-in reference is meaningful: eq 31
/// is a curve fit of the paper's trajectory over its 2.5 s run, and past
/// the end its sums of sines go on where the paper's trajectory has none.
pub const EQ31_RANGE: [f64; 2] = [0.0, 2.5];

impl ReferenceParams {
    /// What is wrong with running the built-in reference over
    /// [`start`, `stop`] s, when part of it lies outside [`EQ31_RANGE`];
    /// `None` when all of it lies inside, or when the reference is external
    /// (the caller's trajectory has no such range).
    pub fn range_warning(&self, start: f64, stop: f64) -> Option<String> {
        let [lo, hi] = EQ31_RANGE;
        if self.mode == ReferenceMode::External || (start >= lo && stop <= hi) {
            return None;
        }
        Some(format!(
            "the run covers t = {start} s to {stop} s, but the built-in reference (eq 31) is a \
             curve fit of the paper's trajectory on t = {lo} s to {hi} s only; outside it the \
             controller tracks an extrapolation the paper does not have (set reference.mode = 1 \
             and feed referenceInput.* for a longer run)"
        ))
    }
}

impl Default for ReferenceParams {
    fn default() -> Self {
        ReferenceParams {
            mode: ReferenceMode::BuiltIn,
            theta_d: 0.698,
        }
    }
}

/// x₁d, ẋ₁d, ẍ₁d at one instant, x₁ = [x y z θ] with z NED (down): m, rad and
/// their time derivatives. This is also the external reference input.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct ReferenceSample {
    /// x₁d = [x_d y_d z_d θ_d].
    pub x1d: Vector4<f64>,
    /// ẋ₁d.
    pub dx1d: Vector4<f64>,
    /// ẍ₁d.
    pub ddx1d: Vector4<f64>,
}

/// The reference generator: eq 31 (built in) or a pass-through of an external
/// [`ReferenceSample`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Reference {
    /// Its parameters.
    pub params: ReferenceParams,
}

impl Reference {
    /// A reference with these parameters.
    pub fn new(params: ReferenceParams) -> Self {
        Reference { params }
    }

    /// The built-in reference of eq 31 at time `t` (s), in NED:
    /// x_d = 2.264 sin(1.259t − 0.3385) + 1.98 sin(1.34t + 2.755), y_d = 0,
    /// z_d = −h_d(t) with h_d the eq 31 height, θ_d = const; the derivatives
    /// are analytic (d/dt a sin(ωt + φ) = aω cos(ωt + φ), and so on).
    pub fn eq31(t: f64, theta_d: f64) -> ReferenceSample {
        let (x, dx, ddx) = sum_of_sines(&X_D, t);
        let (h, dh, ddh) = sum_of_sines(&H_D, t);
        ReferenceSample {
            x1d: Vector4::new(x, 0.0, -h, theta_d),
            dx1d: Vector4::new(dx, 0.0, -dh, 0.0),
            ddx1d: Vector4::new(ddx, 0.0, -ddh, 0.0),
        }
    }

    /// The reference at time `t`: eq 31 in [`ReferenceMode::BuiltIn`] (the
    /// `external` argument is then ignored), `external` itself in
    /// [`ReferenceMode::External`].
    pub fn sample(&self, t: f64, external: &ReferenceSample) -> ReferenceSample {
        match self.params.mode {
            ReferenceMode::BuiltIn => Self::eq31(t, self.params.theta_d),
            ReferenceMode::External => *external,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_outside_the_fitted_range_of_eq31_is_named_and_an_external_reference_never() {
        let built_in = ReferenceParams::default();
        assert_eq!(built_in.range_warning(0.0, 2.5), None);
        assert_eq!(built_in.range_warning(0.5, 1.0), None);
        let late = built_in
            .range_warning(0.0, 3.0)
            .expect("3 s is past the fit");
        assert!(
            late.contains("t = 0 s to 3 s") && late.contains("t = 0 s to 2.5 s"),
            "{late}"
        );
        assert!(built_in.range_warning(-0.1, 2.0).is_some());
        let external = ReferenceParams {
            mode: ReferenceMode::External,
            ..ReferenceParams::default()
        };
        assert_eq!(external.range_warning(0.0, 10.0), None);
    }

    #[test]
    fn eq31_starts_two_metres_under_water() {
        let r = Reference::eq31(0.0, 0.698);
        // h_d(0) ≈ −2.02 m, i.e. NED z_d(0) ≈ +2.02 m (the paper's z_d0 = −2 m).
        assert!((r.x1d[2] - 2.02).abs() < 0.01, "z_d(0) = {}", r.x1d[2]);
        assert!(r.x1d[0].abs() < 0.01, "x_d(0) = {}", r.x1d[0]);
        assert_eq!(r.x1d[1], 0.0);
        assert_eq!(r.x1d[3], 0.698);
    }

    #[test]
    fn eq31_derivatives_match_finite_differences() {
        let eps = 1e-5;
        for k in 0..=25 {
            let t = 0.1 * k as f64;
            let r = Reference::eq31(t, 0.3);
            let rp = Reference::eq31(t + eps, 0.3);
            let rm = Reference::eq31(t - eps, 0.3);
            let d = (rp.x1d - rm.x1d) / (2.0 * eps);
            let dd = (rp.dx1d - rm.dx1d) / (2.0 * eps);
            assert!(
                (d - r.dx1d).amax() < 1e-6 * (1.0 + r.dx1d.amax()),
                "t = {t}"
            );
            assert!(
                (dd - r.ddx1d).amax() < 1e-6 * (1.0 + r.ddx1d.amax()),
                "t = {t}"
            );
        }
    }

    #[test]
    fn external_mode_passes_through() {
        let ext = ReferenceSample {
            x1d: Vector4::new(1.0, 2.0, 3.0, 0.1),
            dx1d: Vector4::new(0.1, 0.2, 0.3, 0.0),
            ddx1d: Vector4::new(0.0, 0.0, 1.0, 0.0),
        };
        let r = Reference::new(ReferenceParams {
            mode: ReferenceMode::External,
            theta_d: 0.0,
        });
        assert_eq!(r.sample(0.7, &ext), ext);
        let b = Reference::default();
        assert_eq!(b.sample(0.7, &ext), Reference::eq31(0.7, 0.698));
    }

    /// README (rationale of l_u): the nose top edge reaches the surface
    /// at h_d(0.9 s) = −1.2013 m (NED z_d = +1.2013 m).
    #[test]
    fn h_d_at_0_9_s_is_minus_1_2013_m() {
        let h = -Reference::eq31(0.9, 0.698).x1d[2];
        println!("h_d(0.9 s) = {h:.6} m");
        assert!((h + 1.2013).abs() < 1e-4, "h_d(0.9) = {h}");
    }

    /// README (rationale of l_d): the tail lower edge leaves the surface
    /// at h_d(1.8 s) = 0.4809 m (NED z_d = −0.4809 m).
    #[test]
    fn h_d_at_1_8_s_is_0_4809_m() {
        let h = -Reference::eq31(1.8, 0.698).x1d[2];
        println!("h_d(1.8 s) = {h:.6} m");
        assert!((h - 0.4809).abs() < 1e-4, "h_d(1.8) = {h}");
    }
}
