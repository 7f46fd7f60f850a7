//! Linear deep-water (Airy) regular wave of eq 7-9, in the NED earth frame.
//!
//! With the phase θ = ωt − k x′, x′ = x cos β + y sin β (β the heading of
//! propagation from north towards east) and z the NED depth (positive down):
//!
//! - Φ = (ζ_a g/ω) e^{−kz} sin θ (eq 7), velocity potential, u = ∇Φ;
//! - ζ = −ζ_a cos θ (eq 8), elevation positive **up**: the free surface is at
//!   NED z = −ζ and a point is wetted when z > −ζ;
//! - p_dyn = −ρ ∂Φ/∂t = −ρ g ζ_a e^{−kz} cos θ = ρ g ζ e^{−kz} (eq 9);
//! - k = ω²/g (deep-water dispersion).
//!
//! Above the mean surface (z < 0, inside a crest) linear theory is not
//! defined; the kinematics are extrapolated at constant value, i.e. the depth
//! factor is e^{−k max(z, 0)}. This is continuous at z = 0, and it makes the
//! linear total pressure ρ g z + p_dyn vanish exactly on a crest's free
//! surface (−ρgζ + ρgζ = 0); under a trough the residual is O(k ζ_a²).
use nalgebra::{Complex, Vector3};
use serde::{Deserialize, Serialize};

/// Parameters of the regular wave.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WaveParams {
    /// Switch: a disabled wave has zero amplitude (calm water).
    pub enabled: bool,
    /// ζ_a, m.
    pub amplitude: f64,
    /// ω_w, rad/s.
    pub omega: f64,
    /// β: direction of propagation from north (x) towards east (y), rad.
    pub heading: f64,
}

/// A regular wave ready to evaluate (k = ω²/g precomputed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AiryWave {
    /// ζ_a, m (0 for a disabled wave).
    pub amplitude: f64,
    /// ω, rad/s.
    pub omega: f64,
    /// k = ω²/g, rad/m.
    pub k: f64,
    /// cos β.
    pub cos_beta: f64,
    /// sin β.
    pub sin_beta: f64,
    /// g, m/s².
    pub g: f64,
}

impl AiryWave {
    /// A wave from its parameters, with k = ω²/g (deep-water dispersion, the
    /// paper's relation below eq 9); a disabled wave has zero amplitude. `g`
    /// must be positive.
    pub fn new(p: &WaveParams, g: f64) -> Self {
        AiryWave {
            amplitude: if p.enabled { p.amplitude } else { 0.0 },
            omega: p.omega,
            k: p.omega * p.omega / g,
            cos_beta: p.heading.cos(),
            sin_beta: p.heading.sin(),
            g,
        }
    }

    /// Calm water: zero amplitude (all loads vanish, the surface is z = 0).
    pub fn calm(g: f64) -> Self {
        AiryWave {
            amplitude: 0.0,
            omega: 0.0,
            k: 0.0,
            cos_beta: 1.0,
            sin_beta: 0.0,
            g,
        }
    }

    /// Wavelength 2π/k, m (infinite for ω = 0).
    pub fn wavelength(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.k
    }

    /// Phase θ = ωt − k (x cos β + y sin β) of eq 7-9, rad.
    #[inline]
    pub fn phase(&self, x: f64, y: f64, t: f64) -> f64 {
        self.omega * t - self.k * (x * self.cos_beta + y * self.sin_beta)
    }

    /// Depth factor e^{−k max(z, 0)} of eq 7 and 9 at NED depth z, with the
    /// constant extrapolation above the mean surface (module doc).
    #[inline]
    pub fn depth_factor(&self, z: f64) -> f64 {
        (-self.k * z.max(0.0)).exp()
    }

    /// ζ(x, y, t) = −ζ_a cos(ωt − k x′) of eq 8, positive up, m. The free
    /// surface is at NED z = −ζ.
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        -self.amplitude * self.phase(x, y, t).cos()
    }

    /// p_dyn = −ρ ∂Φ/∂t = −ρ g ζ_a e^{−k max(z,0)} cos(ωt − k x′) (eq 9) at NED
    /// point (x, y, z), Pa. Meaningful at wetted points (z > −ζ); constant
    /// extrapolation in z above the mean surface (module doc).
    pub fn dynamic_pressure(&self, x: f64, y: f64, z: f64, t: f64, rho: f64) -> f64 {
        -rho * self.g * self.amplitude * self.depth_factor(z) * self.phase(x, y, t).cos()
    }

    /// ∇p_dyn of eq 9 at NED point (x, y, z), Pa/m: with θ the phase and E the
    /// depth factor,
    /// ∂p/∂x = −ρ g ζ_a k E sin θ cos β, ∂p/∂y = −ρ g ζ_a k E sin θ sin β,
    /// ∂p/∂z = ρ g ζ_a k e^{−kz} cos θ below the mean surface (z > 0) and 0
    /// above it (the constant extrapolation of the module doc). The horizontal
    /// part is −ρ g ∇ζ times E.
    pub fn pressure_gradient(&self, x: f64, y: f64, z: f64, t: f64, rho: f64) -> Vector3<f64> {
        let (s, c) = self.phase(x, y, t).sin_cos();
        let e = self.depth_factor(z);
        let a = rho * self.g * self.amplitude * self.k;
        let h = -a * e * s;
        Vector3::new(
            h * self.cos_beta,
            h * self.sin_beta,
            if z > 0.0 { a * e * c } else { 0.0 },
        )
    }

    /// The dynamic pressure as a complex exponential, p_dyn = Re P with
    /// P = −ρ g ζ_a e^{−k max(z,0)} e^{iθ}, and the complex wave vector w with
    /// ∂P/∂x_j = w_j P: w = (−ik cos β, −ik sin β, −k) below the mean surface
    /// (z > 0) and (−ik cos β, −ik sin β, 0) above it. Every derivative of
    /// p_dyn follows: ∇p = Re(w P), ∂²p/∂x_i∂x_j = Re(w_i w_j P), …
    pub fn complex_pressure(
        &self,
        x: f64,
        y: f64,
        z: f64,
        t: f64,
        rho: f64,
    ) -> (Complex<f64>, [Complex<f64>; 3]) {
        let (s, c) = self.phase(x, y, t).sin_cos();
        let a = -rho * self.g * self.amplitude * self.depth_factor(z);
        let ik = Complex::new(0.0, -self.k);
        let w = [
            ik * self.cos_beta,
            ik * self.sin_beta,
            Complex::new(if z > 0.0 { -self.k } else { 0.0 }, 0.0),
        ];
        (Complex::new(a * c, a * s), w)
    }

    /// ζ, its local rate and its slope at (x, y, t): ζ = −ζ_a cos θ,
    /// ∂ζ/∂t = ζ_a ω sin θ, ∇ζ = −ζ_a k sin θ (cos β, sin β). Returns
    /// (ζ, ∂ζ/∂t, ∂ζ/∂x, ∂ζ/∂y); along a point moving with NED velocity v,
    /// dζ/dt = ∂ζ/∂t + ∇ζ·v.
    pub fn surface_at(&self, x: f64, y: f64, t: f64) -> (f64, f64, f64, f64) {
        let (s, c) = self.phase(x, y, t).sin_cos();
        let g = -self.amplitude * self.k * s;
        (
            -self.amplitude * c,
            self.amplitude * self.omega * s,
            g * self.cos_beta,
            g * self.sin_beta,
        )
    }

    /// The phase factor e^{iθ} = cos θ + i sin θ of eq 7-9 at (x, y, t).
    #[inline]
    pub fn phasor(&self, x: f64, y: f64, t: f64) -> Complex<f64> {
        let (s, c) = self.phase(x, y, t).sin_cos();
        Complex::new(c, s)
    }

    /// [`AiryWave::surface_at`] from the phase factor `e` = e^{iθ}
    /// ([`AiryWave::phasor`]): (ζ, ∂ζ/∂t, ∂ζ/∂x, ∂ζ/∂y) with ζ = −ζ_a Re e,
    /// ∂ζ/∂t = ζ_a ω Im e, ∇ζ = −ζ_a k Im e (cos β, sin β) (eq 8).
    #[inline]
    pub fn surface_of(&self, e: Complex<f64>) -> (f64, f64, f64, f64) {
        let g = -self.amplitude * self.k * e.im;
        (
            -self.amplitude * e.re,
            self.amplitude * self.omega * e.im,
            g * self.cos_beta,
            g * self.sin_beta,
        )
    }

    /// The complex wave vector w of [`AiryWave::complex_pressure`]
    /// (∂P/∂x_j = w_j P): (−ik cos β, −ik sin β, −k) below the mean surface,
    /// (−ik cos β, −ik sin β, 0) above it.
    #[inline]
    pub fn wave_vector(&self, below: bool) -> [Complex<f64>; 3] {
        let ik = Complex::new(0.0, -self.k);
        [
            ik * self.cos_beta,
            ik * self.sin_beta,
            Complex::new(if below { -self.k } else { 0.0 }, 0.0),
        ]
    }

    /// Orbital velocity ∇Φ of eq 7 in NED, m/s:
    /// [−ζ_a ω E cos θ cos β, −ζ_a ω E cos θ sin β, −ζ_a ω E sin θ], E the
    /// depth factor (so the horizontal velocity is ω ζ E along the heading).
    pub fn orbital_velocity(&self, x: f64, y: f64, z: f64, t: f64) -> Vector3<f64> {
        let th = self.phase(x, y, t);
        let a = self.amplitude * self.omega * self.depth_factor(z);
        let c = th.cos();
        Vector3::new(
            -a * c * self.cos_beta,
            -a * c * self.sin_beta,
            -a * th.sin(),
        )
    }
}

/// Recurrence steps after which [`WaveLine`] evaluates afresh.
const LINE_RESYNC: u32 = 32;

/// The wave along one straight line p(s) = base + dir·s (NED) at one time t,
/// at successive points s₀, s₁, … by recurrence: with the phase
/// θ(s) = θ(0) + a s, a = −k (dir_x cos β + dir_y sin β) (eq 7-9), and, when
/// `decay` is set, the depth factor e^{−k z(s)} = e^{−k base_z} e^{−k dir_z s},
/// the value
///
/// v(s) = e^{iθ(s)} (no decay) or e^{iθ(s) − k z(s)} (decay)
///
/// is a geometric sequence over equally spaced points: v(s + h) = v(s) e^{(ia − k dir_z) h}.
/// The first point (and every [`LINE_RESYNC`]-th, or one that is not one
/// step on from the last) is evaluated afresh with sin_cos (and exp); the
/// next one sets the step h and its factor (one sin_cos and exp); every
/// further point one step on costs one complex multiply.
///
/// Accuracy: a point is taken as one step on when it is within
/// 16 ε (|s| + |s_anchor|) of s_anchor + m h, so v is the value at a point
/// within that distance of s (a phase error ≤ |a| times it), times at most
/// [`LINE_RESYNC`] rounded complex multiplies since the last fresh value
/// (relative error ≤ ~2 ε each): |δv|/|v| ≲ 64 ε + 16 ε |a| (|s| + |s_anchor|),
/// about 1e-14 for the hull's stations; the direct evaluation itself rounds
/// the phase ωt − k x′ to ε |ωt − k x′|, more than that once ωt ≳ 100.
///
/// With `decay`, every point asked for must be below the mean surface
/// (z > 0), where e^{−k max(z, 0)} is the analytic e^{−kz}: the recurrence
/// does not hold across z = 0 (the caller evaluates such points with
/// [`AiryWave::complex_pressure`]). Below z = 745/k the factor underflows to
/// zero.
#[derive(Debug, Clone, Copy)]
pub struct WaveLine {
    base: Vector3<f64>,
    dir: Vector3<f64>,
    t: f64,
    decay: bool,
    /// d ln v/ds = i a − k dir_z (the real part only with decay).
    rate: Complex<f64>,
    /// The last fresh point, and the recurrence steps taken since it
    /// (`None`: no point yet).
    anchor: Option<(f64, u32)>,
    /// The step h and its factor e^{rate h}, once set.
    step: Option<(f64, Complex<f64>)>,
    /// v at the last point.
    last: Complex<f64>,
}

impl WaveLine {
    /// The line base + dir·s of `wave` at time `t`; with `decay`, v includes
    /// the depth factor e^{−kz}.
    pub fn new(
        wave: &AiryWave,
        base: Vector3<f64>,
        dir: Vector3<f64>,
        t: f64,
        decay: bool,
    ) -> Self {
        let a = -wave.k * (dir.x * wave.cos_beta + dir.y * wave.sin_beta);
        let re = if decay { -wave.k * dir.z } else { 0.0 };
        WaveLine {
            base,
            dir,
            t,
            decay,
            rate: Complex::new(re, a),
            anchor: None,
            step: None,
            last: Complex::new(0.0, 0.0),
        }
    }

    /// v at base + dir·s (type doc), by recurrence when s is one step on
    /// from the previous point.
    #[inline]
    pub fn at(&mut self, wave: &AiryWave, s: f64) -> Complex<f64> {
        let mut keep_step = false;
        if let Some((s0, m)) = self.anchor {
            match self.step {
                Some((h, e)) => {
                    let next = s0 + (m + 1) as f64 * h;
                    if (s - next).abs() <= 16.0 * f64::EPSILON * (s.abs() + s0.abs()) {
                        if m < LINE_RESYNC {
                            self.anchor = Some((s0, m + 1));
                            self.last *= e;
                            return self.last;
                        }
                        // Due for a fresh value: the step stays.
                        keep_step = true;
                    }
                }
                None => {
                    let h = s - s0;
                    if h != 0.0 {
                        let x = self.rate * h;
                        let (sn, cs) = x.im.sin_cos();
                        let mut e = Complex::new(cs, sn);
                        if self.decay {
                            e *= x.re.exp();
                        }
                        self.step = Some((h, e));
                        self.anchor = Some((s0, 1));
                        self.last *= e;
                        return self.last;
                    }
                }
            }
        }
        let p = self.base + self.dir * s;
        let mut v = wave.phasor(p.x, p.y, self.t);
        if self.decay {
            v *= wave.depth_factor(p.z);
        }
        self.anchor = Some((s, 0));
        if !keep_step {
            self.step = None;
        }
        self.last = v;
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`WaveLine`] equals the direct evaluation e^{iθ} (and e^{iθ} e^{−kz})
    /// at every point of equally spaced runs along a line, across a resync, a
    /// jump, a run in the other direction and a repeated point, within
    /// 1e-13 (the bound of its doc: ≲ 64 ε + 16 ε |a| (|s| + |s_anchor|)).
    #[test]
    fn wave_line_equals_the_direct_evaluation() {
        let g = 9.81;
        for (omega, heading) in [(2.0, 0.0), (8.0, 1.2), (12.0, -2.5)] {
            let w = AiryWave::new(
                &WaveParams {
                    enabled: true,
                    amplitude: 0.1,
                    omega,
                    heading,
                },
                g,
            );
            let base = Vector3::new(3.7, -12.1, 2.0);
            let dir = Vector3::new(0.6, -0.48, 0.64);
            let t = 17.3;
            for decay in [false, true] {
                let mut line = WaveLine::new(&w, base, dir, t, decay);
                let h = 2.48 / 40.0;
                let mut points: Vec<f64> =
                    (0..=40).map(|i| -0.68 + 2.48 * i as f64 / 40.0).collect();
                points.extend((0..=70).map(|i| 1.0 - 0.01 * i as f64));
                points.extend([0.5, 0.5, 0.5 + h, 0.3]);
                let mut worst = 0.0_f64;
                for s in points {
                    let p = base + dir * s;
                    let mut direct = w.phasor(p.x, p.y, t);
                    if decay {
                        direct *= w.depth_factor(p.z);
                    }
                    let v = line.at(&w, s);
                    worst = worst.max((v - direct).norm() / direct.norm());
                }
                assert!(worst < 1e-13, "ω {omega} decay {decay}: {worst:e}");
            }
        }
    }

    /// [`AiryWave::surface_of`] of [`AiryWave::phasor`] is
    /// [`AiryWave::surface_at`], and [`AiryWave::wave_vector`] is the w of
    /// [`AiryWave::complex_pressure`].
    #[test]
    fn surface_of_the_phasor_is_surface_at() {
        let w = AiryWave::new(
            &WaveParams {
                enabled: true,
                amplitude: 0.3,
                omega: 3.0,
                heading: 0.7,
            },
            9.81,
        );
        for (x, y, z, t) in [(0.3, -1.0, 0.4, 2.0), (10.0, 4.0, -0.2, 0.1)] {
            let a = w.surface_of(w.phasor(x, y, t));
            assert_eq!(a, w.surface_at(x, y, t));
            assert_eq!(
                w.wave_vector(z > 0.0),
                w.complex_pressure(x, y, z, t, 1025.0).1
            );
        }
    }
}
