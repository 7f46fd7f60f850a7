//! Panel mesh of the hull and wing surface, and the Froude-Krylov load of
//! eq 10, 11 as printed: the dynamic pressure over the wetted surface.
//!
//! The plant does not use it: for a body that pierces the surface, the open
//! wetted surface counts the wave's change of buoyancy a second time (the
//! waterline lid's ρgζA_wp); the plant integrates −∇p_dyn over the wetted
//! volume instead ([`crate::physics::hydro::hydro_state`],
//! docs/disturbances.md "One wave load"). For a submerged body the wetted
//! surface is closed and both agree, which the tests check: this mesh is the
//! independent surface discretization of the same load.
//!
//! The surface is a union of three closed polyhedra, each a set of
//! structured patches of flat triangular panels:
//!
//! - the hull: a prism over a regular `n_around`-gon of the same area as the
//!   circle of radius R (circumradius R √((2π/n)/sin(2π/n)), so the hull
//!   volume is exactly πR²L at any resolution), from body x = −l_d to
//!   x = +l_u (`n_axial` panels along x), closed by two flat polar-grid end
//!   caps;
//! - two wings, boxes of chord × thickness × (span/2 − R), from |y| = R to
//!   |y| = span/2, centred on body x = `wing_x`, z = `wing_z` (`n_span`
//!   panels along the span; chord and thickness subdivided to about the same
//!   panel size).
//!
//! Each planar quadrilateral of a patch is split into two triangles; the
//! triangles are the panels (`len()` counts them; the polar-grid cap centres
//! give zero-area panels, which contribute nothing). Everything geometric is
//! precomputed in [`PanelMesh::new`]; the load evaluations do not allocate.
//!
//! Wetted part. At each mesh vertex the signed depth below the local free
//! surface d = z + ζ(x, y, t) (NED z, elevation ζ positive up) and the
//! pressure are evaluated; on each triangle both are interpolated linearly and
//! the triangle is clipped exactly at the line d = 0. The pressure integrals
//! over the wetted sub-triangle are then exact for the linear interpolant. The
//! loads are therefore continuous functions of the pose and time (no panel
//! switches on or off), and second-order accurate in the panel size.
use nalgebra::{Matrix3, Vector3, Vector6};
use serde::{Deserialize, Serialize};

use super::waves::AiryWave;

/// Recommended `n_axial` for the default vehicle (docs/disturbances.md: the
/// FK load is within about 0.1 % of the converged value at 32/16/8).
pub const RECOMMENDED_N_AXIAL: usize = 32;
/// Recommended `n_around` for the default vehicle.
pub const RECOMMENDED_N_AROUND: usize = 16;
/// Recommended `n_span` for the default vehicle.
pub const RECOMMENDED_N_SPAN: usize = 8;

/// Geometry and resolution of the surface mesh, in body axes (origin at the
/// body origin, x forward along the hull axis, z down).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SurfaceSpec {
    /// Hull radius R, m.
    pub radius: f64,
    /// Hull from x = -l_d (tail end) to x = +l_u (nose end), m.
    pub l_u: f64,
    /// See `l_u`.
    pub l_d: f64,
    /// Total wing span (both wings, tip to tip, including the part inside the hull), m.
    /// No wings are meshed when span ≤ 2R.
    pub wing_span: f64,
    /// Wing chord (along body x), m.
    pub wing_chord: f64,
    /// Wing thickness (along body z), m.
    pub wing_thickness: f64,
    /// Body-frame x and z of the wing's mid-chord line, m.
    pub wing_x: f64,
    /// See `wing_x`.
    pub wing_z: f64,
    /// Panels along the hull axis, around the hull, and along each wing's span.
    pub n_axial: usize,
    /// See `n_axial` (at least 3).
    pub n_around: usize,
    /// See `n_axial`.
    pub n_span: usize,
}

impl SurfaceSpec {
    /// Checks the geometry: positive finite R, l_u + l_d > 0 with l_u, l_d ≥ 0,
    /// finite non-negative wing dimensions, finite wing position,
    /// n_axial ≥ 1, n_around ≥ 3, n_span ≥ 1. The error names the field.
    pub fn validate(&self) -> Result<(), String> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} must be positive and finite, got {v}"))
            }
        };
        let nonneg = |name: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(format!("{name} must be non-negative and finite, got {v}"))
            }
        };
        pos("radius", self.radius)?;
        nonneg("l_u", self.l_u)?;
        nonneg("l_d", self.l_d)?;
        pos("l_u + l_d", self.l_u + self.l_d)?;
        nonneg("wing_span", self.wing_span)?;
        nonneg("wing_chord", self.wing_chord)?;
        nonneg("wing_thickness", self.wing_thickness)?;
        if !self.wing_x.is_finite() {
            return Err(format!("wing_x must be finite, got {}", self.wing_x));
        }
        if !self.wing_z.is_finite() {
            return Err(format!("wing_z must be finite, got {}", self.wing_z));
        }
        if self.n_axial < 1 {
            return Err("n_axial must be at least 1".into());
        }
        if self.n_around < 3 {
            return Err("n_around must be at least 3".into());
        }
        if self.n_span < 1 {
            return Err("n_span must be at least 1".into());
        }
        Ok(())
    }

    /// Whether wings are meshed: span > 2R and positive chord and thickness.
    pub fn has_wings(&self) -> bool {
        self.wing_span > 2.0 * self.radius && self.wing_chord > 0.0 && self.wing_thickness > 0.0
    }
}

/// A structured `rows × cols` grid of vertices (row-major) whose
/// `(rows−1)(cols−1)` quads are split into two triangle panels each.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Patch {
    first_vertex: usize,
    rows: usize,
    cols: usize,
    first_panel: usize,
    /// Bounding sphere in body axes (to skip patches that are surely dry).
    center: Vector3<f64>,
    radius: f64,
    /// Separable patches (hull, wing faces): vertex (i, j) = u_i + v_j, so the
    /// wave phase and depth factor factor into a row and a column part and
    /// only rows + cols trigonometric evaluations are needed. Empty otherwise.
    u: Vec<Vector3<f64>>,
    v: Vec<Vector3<f64>>,
}

/// Largest row or column count evaluated in separable form (stack scratch of
/// 2 × 32 B × this); larger patches are evaluated vertex by vertex.
const MAX_SEPARABLE: usize = 513;

/// Flat panels with their centroid, outward unit normal and area, in body axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PanelMesh {
    /// Panel centroids, body axes, m.
    pub centroids: Vec<Vector3<f64>>,
    /// Outward unit normals, body axes.
    pub normals: Vec<Vector3<f64>>,
    /// Panel areas, m².
    pub areas: Vec<f64>,
    vertices: Vec<Vector3<f64>>,
    patches: Vec<Patch>,
    /// Per quad (panels 2q, 2q+1), corners in the order (i,j), (i+1,j),
    /// (i+1,j+1), (i,j+1): force weights a_v = Σ_{tri ∋ v} A/3 and moment
    /// weights h_v = Σ_{tri ∋ v} (A/12)(r_v + Σ_tri r) × n, so that a fully
    /// wetted quad contributes ∫p n dS = n Σ a_v p_v and ∫(p r) × n dS =
    /// Σ p_v h_v (exact for the linear interpolant of p).
    quad_a: Vec<[f64; 4]>,
    quad_h: Vec<[Vector3<f64>; 4]>,
    /// max |r| over the vertices, m.
    extent: f64,
}

/// Vertex sample: body position, signed depth below the local free surface
/// (> 0 wetted), pressure.
#[derive(Clone, Copy)]
struct Sample {
    r: Vector3<f64>,
    d: f64,
    p: f64,
}

/// Integrals over a wetted triangle: ∫p dS, ∫p r dS, ∫dS.
#[derive(Clone, Copy)]
struct TriIntegral {
    p: f64,
    pr: Vector3<f64>,
    a: f64,
}

impl TriIntegral {
    /// Exact integrals of the linear interpolant of p over triangle (a, b, c)
    /// of area `area`: ∫p = A(pa+pb+pc)/3, ∫p r = A/12 (Σ pᵢrᵢ + Σpᵢ Σrᵢ).
    #[inline]
    fn full(a: &Sample, b: &Sample, c: &Sample, area: f64) -> Self {
        let sp = a.p + b.p + c.p;
        let pr = (a.r * a.p + b.r * b.p + c.r * c.p + (a.r + b.r + c.r) * sp) * (area / 12.0);
        TriIntegral {
            p: sp * area / 3.0,
            pr,
            a: area,
        }
    }

    /// Corner triangle at `v` cut by the zero line of d on edges v→e and
    /// v→f (d_v and d_e, d_f of opposite sign): area ratio t_e t_f.
    #[inline]
    fn corner(v: &Sample, e: &Sample, f: &Sample, area: f64) -> Self {
        let te = v.d / (v.d - e.d);
        let tf = v.d / (v.d - f.d);
        let ve = Sample {
            r: v.r + (e.r - v.r) * te,
            d: 0.0,
            p: v.p + (e.p - v.p) * te,
        };
        let vf = Sample {
            r: v.r + (f.r - v.r) * tf,
            d: 0.0,
            p: v.p + (f.p - v.p) * tf,
        };
        Self::full(v, &ve, &vf, area * te * tf)
    }

    /// Wetted part (d > 0) of triangle (a, b, c).
    #[inline]
    fn wetted(a: &Sample, b: &Sample, c: &Sample, area: f64) -> Option<Self> {
        let wa = a.d > 0.0;
        let wb = b.d > 0.0;
        let wc = c.d > 0.0;
        match (wa, wb, wc) {
            (false, false, false) => None,
            (true, true, true) => Some(Self::full(a, b, c, area)),
            (true, false, false) => Some(Self::corner(a, b, c, area)),
            (false, true, false) => Some(Self::corner(b, c, a, area)),
            (false, false, true) => Some(Self::corner(c, a, b, area)),
            // Two wetted: the whole triangle minus the dry corner.
            (false, true, true) => {
                Some(Self::full(a, b, c, area).minus(&Self::corner(a, b, c, area)))
            }
            (true, false, true) => {
                Some(Self::full(a, b, c, area).minus(&Self::corner(b, c, a, area)))
            }
            (true, true, false) => {
                Some(Self::full(a, b, c, area).minus(&Self::corner(c, a, b, area)))
            }
        }
    }

    #[inline]
    fn minus(&self, o: &Self) -> Self {
        TriIntegral {
            p: self.p - o.p,
            pr: self.pr - o.pr,
            a: self.a - o.a,
        }
    }
}

/// Result of a pressure integration over the wetted surface, body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WettedIntegral {
    /// −∬ p n dS, N.
    pub force: Vector3<f64>,
    /// −∬ r × (p n) dS about the body origin, N·m.
    pub moment: Vector3<f64>,
    /// Wetted area ∬ dS, m².
    pub area: f64,
}

impl WettedIntegral {
    /// [force; moment] = [X Y Z K M N].
    pub fn generalized_force(&self) -> Vector6<f64> {
        let (f, m) = (self.force, self.moment);
        Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
    }
}

impl PanelMesh {
    /// Closed mesh of hull (with end caps) and wings, see the module doc. The
    /// spec should pass [`SurfaceSpec::validate`]; resolutions below the
    /// minimum (n_around < 3, zero counts) are raised to it.
    pub fn new(spec: &SurfaceSpec) -> Self {
        let mut m = PanelMesh {
            centroids: Vec::new(),
            normals: Vec::new(),
            areas: Vec::new(),
            vertices: Vec::new(),
            patches: Vec::new(),
            quad_a: Vec::new(),
            quad_h: Vec::new(),
            extent: 0.0,
        };
        let n_ar0 = spec.n_around.max(3) as f64;
        // Equal-area polygon: circumradius R √((2π/n)/sin(2π/n)), so that the
        // hull's cross-section area and volume are exactly πR² and πR²L.
        let dphi = 2.0 * std::f64::consts::PI / n_ar0;
        let r = spec.radius * (dphi / dphi.sin()).sqrt();
        let n_ax = spec.n_axial.max(1);
        let n_ar = spec.n_around.max(3);
        let n_sp = spec.n_span.max(1);
        let x_tail = -spec.l_d;
        let x_nose = spec.l_u;
        let tau = 2.0 * std::f64::consts::PI;
        // Angle of around-index j; the last column wraps exactly onto j = 0.
        let ang = move |j: usize| tau * ((j % n_ar) as f64) / n_ar as f64;

        // Hull lateral surface: vertex (i, j) = (x_i, 0, 0) + (0, R cos φ_j, R sin φ_j).
        let u: Vec<_> = (0..=n_ax)
            .map(|i| {
                let x = if i == n_ax {
                    x_nose
                } else {
                    x_tail + (x_nose - x_tail) * i as f64 / n_ax as f64
                };
                Vector3::new(x, 0.0, 0.0)
            })
            .collect();
        let v: Vec<_> = (0..=n_ar)
            .map(|j| {
                let a = ang(j);
                Vector3::new(0.0, r * a.cos(), r * a.sin())
            })
            .collect();
        m.add_separable_patch(u, v, |c| Vector3::new(0.0, c.y, c.z));
        // End caps: polar grids sharing the hull's end-ring vertices.
        let n_rad = n_ar.div_ceil(6).max(1);
        for (x_cap, nx) in [(x_nose, 1.0), (x_tail, -1.0)] {
            m.add_patch(
                n_rad + 1,
                n_ar + 1,
                |k, j| {
                    let rho = if k == n_rad {
                        r
                    } else {
                        r * k as f64 / n_rad as f64
                    };
                    let a = ang(j);
                    Vector3::new(x_cap, rho * a.cos(), rho * a.sin())
                },
                |_| Vector3::new(nx, 0.0, 0.0),
            );
        }

        // Wings: two boxes from |y| = R to |y| = span/2.
        if spec.has_wings() {
            let half_ext = 0.5 * spec.wing_span - spec.radius;
            let h = half_ext / n_sp as f64;
            let n_ch = ((spec.wing_chord / h).round() as usize).max(1);
            let n_th = ((spec.wing_thickness / h).round() as usize).max(1);
            let c = spec.wing_chord;
            let t = spec.wing_thickness;
            let x0 = spec.wing_x - 0.5 * c;
            let z0 = spec.wing_z - 0.5 * t;
            for s in [1.0, -1.0] {
                let y0 = s * spec.radius;
                let span = Vector3::new(0.0, s * half_ext, 0.0);
                let chord = Vector3::new(c, 0.0, 0.0);
                let thick = Vector3::new(0.0, 0.0, t);
                let o = Vector3::new(x0, y0, z0);
                let tip = Vector3::new(x0, s * 0.5 * spec.wing_span, z0);
                // (origin, edge a, count a, edge b, count b, outward normal)
                let faces = [
                    (o, chord, n_ch, span, n_sp, Vector3::new(0.0, 0.0, -1.0)),
                    (
                        o + thick,
                        chord,
                        n_ch,
                        span,
                        n_sp,
                        Vector3::new(0.0, 0.0, 1.0),
                    ),
                    (
                        o + chord,
                        thick,
                        n_th,
                        span,
                        n_sp,
                        Vector3::new(1.0, 0.0, 0.0),
                    ),
                    (o, thick, n_th, span, n_sp, Vector3::new(-1.0, 0.0, 0.0)),
                    (tip, chord, n_ch, thick, n_th, Vector3::new(0.0, s, 0.0)),
                    (o, chord, n_ch, thick, n_th, Vector3::new(0.0, -s, 0.0)),
                ];
                for (o, ea, na, eb, nb, n) in faces {
                    let u = (0..=na).map(|i| o + ea * (i as f64 / na as f64)).collect();
                    let v = (0..=nb).map(|j| eb * (j as f64 / nb as f64)).collect();
                    m.add_separable_patch(u, v, |_| n);
                }
            }
        }
        m.extent = m.vertices.iter().map(|v| v.norm()).fold(0.0, f64::max);
        m
    }

    /// Appends a separable patch with vertices u_i + v_j.
    fn add_separable_patch(
        &mut self,
        u: Vec<Vector3<f64>>,
        v: Vec<Vector3<f64>>,
        outward: impl Fn(&Vector3<f64>) -> Vector3<f64>,
    ) {
        self.add_patch(u.len(), v.len(), |i, j| u[i] + v[j], outward);
        let pa = self.patches.last_mut().expect("patch just added");
        pa.u = u;
        pa.v = v;
    }

    /// Appends a structured patch; `outward(centroid)` gives a vector on the
    /// outward side, which orients each triangle's normal.
    fn add_patch(
        &mut self,
        rows: usize,
        cols: usize,
        vertex: impl Fn(usize, usize) -> Vector3<f64>,
        outward: impl Fn(&Vector3<f64>) -> Vector3<f64>,
    ) {
        let first_vertex = self.vertices.len();
        let first_panel = self.areas.len();
        for i in 0..rows {
            for j in 0..cols {
                self.vertices.push(vertex(i, j));
            }
        }
        let v = |i: usize, j: usize| self.vertices[first_vertex + i * cols + j];
        let mut tris = Vec::with_capacity(2 * (rows - 1) * (cols - 1));
        for i in 0..rows - 1 {
            for j in 0..cols - 1 {
                tris.push([v(i, j), v(i + 1, j), v(i + 1, j + 1)]);
                tris.push([v(i, j), v(i + 1, j + 1), v(i, j + 1)]);
            }
        }
        for &[a, b, c] in &tris {
            let cen = (a + b + c) / 3.0;
            let cr = (b - a).cross(&(c - a));
            let norm = cr.norm();
            let out = outward(&cen);
            let n = if norm > 0.0 {
                if cr.dot(&out) >= 0.0 {
                    cr / norm
                } else {
                    -cr / norm
                }
            } else {
                out.normalize()
            };
            self.centroids.push(cen);
            self.normals.push(n);
            self.areas.push(0.5 * norm);
        }
        for q in 0..tris.len() / 2 {
            let k = first_panel + 2 * q;
            let [v00, v10, v11] = tris[2 * q];
            let v01 = tris[2 * q + 1][2];
            let (aa, ab) = (self.areas[k], self.areas[k + 1]);
            let (na, nb) = (self.normals[k], self.normals[k + 1]);
            let sa = v00 + v10 + v11;
            let sb = v00 + v11 + v01;
            let h = |r: &Vector3<f64>, in_a: bool, in_b: bool| {
                let mut w = Vector3::zeros();
                if in_a {
                    w += (r + sa).cross(&na) * (aa / 12.0);
                }
                if in_b {
                    w += (r + sb).cross(&nb) * (ab / 12.0);
                }
                w
            };
            self.quad_a
                .push([(aa + ab) / 3.0, aa / 3.0, (aa + ab) / 3.0, ab / 3.0]);
            self.quad_h.push([
                h(&v00, true, true),
                h(&v10, true, false),
                h(&v11, true, true),
                h(&v01, false, true),
            ]);
        }
        let verts = &self.vertices[first_vertex..];
        let center = verts.iter().fold(Vector3::zeros(), |s, v| s + v) / verts.len() as f64;
        let radius = verts
            .iter()
            .map(|v| (v - center).norm())
            .fold(0.0, f64::max);
        self.patches.push(Patch {
            first_vertex,
            rows,
            cols,
            first_panel,
            center,
            radius,
            u: Vec::new(),
            v: Vec::new(),
        });
    }

    /// Number of panels (triangles, including the zero-area ones at the cap
    /// centres).
    pub fn len(&self) -> usize {
        self.areas.len()
    }

    /// True when the mesh has no panels (never, for a mesh from `new`).
    pub fn is_empty(&self) -> bool {
        self.areas.is_empty()
    }

    /// Number of mesh vertices (where the wave is evaluated: the cost of a
    /// load evaluation is about two wave evaluations per vertex).
    pub fn vertex_count(&self) -> usize {
        self.vertices.len()
    }

    /// Total surface area Σ A_i, m².
    pub fn total_area(&self) -> f64 {
        self.areas.iter().sum()
    }

    /// Enclosed volume by the divergence theorem, Σ (c_i · n_i) A_i / 3, m³
    /// (exact for the flat-panel polyhedra).
    pub fn enclosed_volume(&self) -> f64 {
        self.centroids
            .iter()
            .zip(&self.normals)
            .zip(&self.areas)
            .map(|((c, n), a)| c.dot(n) * a)
            .sum::<f64>()
            / 3.0
    }

    /// Integrates a pressure field over the wetted surface (d = z + ζ > 0),
    /// see the module doc. `pressure(z, cos θ, E)` receives the NED depth z of
    /// the point, the cosine of the wave phase there and the depth factor
    /// E = e^{−k max(z, 0)}. No allocation.
    fn integrate<P: Fn(f64, f64, f64) -> f64>(
        &self,
        wave: &AiryWave,
        pos: &Vector3<f64>,
        r_bn: &Matrix3<f64>,
        t: f64,
        pressure: P,
    ) -> WettedIntegral {
        let mut out = WettedIntegral {
            force: Vector3::zeros(),
            moment: Vector3::zeros(),
            area: 0.0,
        };
        let amp = wave.amplitude;
        let k = wave.k;
        // NED z of a body point r: pos.z + b·r; phase θ = ph0 − ka·r.
        let b: Vector3<f64> = r_bn.row(2).transpose();
        if pos.z + self.extent < -amp.abs() {
            return out; // above the highest crest
        }
        let e = Vector3::new(wave.cos_beta, wave.sin_beta, 0.0);
        let ka: Vector3<f64> = r_bn.transpose() * e * k;
        let ph0 = wave.phase(pos.x, pos.y, t);
        let z0 = pos.z;
        // The separable form multiplies e^{−k z_row} e^{−k z_col}; keep both
        // factors finite.
        let separable_ok = k * self.extent < 300.0;
        let direct = |r: &Vector3<f64>| {
            let c = (ph0 - ka.dot(r)).cos();
            let z = z0 + b.dot(r);
            let ef = (-k * z.max(0.0)).exp();
            Sample {
                r: *r,
                d: z - amp * c,
                p: pressure(z, c, ef),
            }
        };
        let mut sp = Vector3::zeros(); // Σ n ∫p dS
        let mut spr = Vector3::zeros(); // Σ (∫p r dS) × n
        let mut area = 0.0;
        // Accumulates a clipped triangle's integrals with its normal.
        let tri = |sp: &mut Vector3<f64>,
                   spr: &mut Vector3<f64>,
                   area: &mut f64,
                   k: usize,
                   w: Option<TriIntegral>| {
            if let Some(w) = w {
                let n = &self.normals[k];
                *sp += n * w.p;
                *spr += w.pr.cross(n);
                *area += w.a;
            }
        };
        // Row and column factors [cos, sin, z part, exp(−k z part)].
        let mut rowf = [[0.0_f64; 4]; MAX_SEPARABLE];
        let mut colf = [[0.0_f64; 4]; MAX_SEPARABLE];
        for pa in &self.patches {
            if z0 + b.dot(&pa.center) + pa.radius < -amp.abs() {
                continue; // patch surely dry
            }
            let (rows, cols) = (pa.rows, pa.cols);
            let sep =
                separable_ok && !pa.u.is_empty() && rows <= MAX_SEPARABLE && cols <= MAX_SEPARABLE;
            if sep {
                // θ = (ph0 − ka·u_i) − ka·v_j, z = (z0 + b·u_i) + b·v_j.
                for (f, u) in rowf.iter_mut().zip(&pa.u) {
                    let (s, c) = (ph0 - ka.dot(u)).sin_cos();
                    let z = z0 + b.dot(u);
                    *f = [c, s, z, (-k * z).exp()];
                }
                for (f, v) in colf.iter_mut().zip(&pa.v) {
                    let (s, c) = ka.dot(v).sin_cos();
                    let z = b.dot(v);
                    *f = [c, s, z, (-k * z).exp()];
                }
            }
            let sample = |i: usize, j: usize| {
                let r = &self.vertices[pa.first_vertex + i * cols + j];
                if sep {
                    let (fr, fc) = (&rowf[i], &colf[j]);
                    let c = fr[0] * fc[0] + fr[1] * fc[1];
                    let z = fr[2] + fc[2];
                    let ef = if z > 0.0 { fr[3] * fc[3] } else { 1.0 };
                    Sample {
                        r: *r,
                        d: z - amp * c,
                        p: pressure(z, c, ef),
                    }
                } else {
                    direct(r)
                }
            };
            for i in 0..rows - 1 {
                let mut s00 = sample(i, 0);
                let mut s10 = sample(i + 1, 0);
                for j in 0..cols - 1 {
                    let s01 = sample(i, j + 1);
                    let s11 = sample(i + 1, j + 1);
                    let k = pa.first_panel + 2 * (i * (cols - 1) + j);
                    if s00.d > 0.0 && s10.d > 0.0 && s11.d > 0.0 && s01.d > 0.0 {
                        // Fully wetted quad: precomputed linear weights.
                        let (qa, qh) = (&self.quad_a[k / 2], &self.quad_h[k / 2]);
                        let ps = [s00.p, s10.p, s11.p, s01.p];
                        let mut fp = 0.0;
                        for c in 0..4 {
                            fp += qa[c] * ps[c];
                            spr += qh[c] * ps[c];
                        }
                        // Both triangles of a planar quad share the normal.
                        sp += self.normals[k] * fp;
                        area += self.areas[k] + self.areas[k + 1];
                    } else {
                        let wa = TriIntegral::wetted(&s00, &s10, &s11, self.areas[k]);
                        tri(&mut sp, &mut spr, &mut area, k, wa);
                        let wb = TriIntegral::wetted(&s00, &s11, &s01, self.areas[k + 1]);
                        tri(&mut sp, &mut spr, &mut area, k + 1, wb);
                    }
                    s00 = s01;
                    s10 = s11;
                }
            }
        }
        out.force = -sp;
        out.moment = -spr;
        out.area = area;
        out
    }

    /// Froude-Krylov generalized force of eq 10, 11 in body axes about the
    /// body origin: f = −∬_{S_w} p_dyn n dS, τ = −∬_{S_w} r × (p_dyn n) dS,
    /// with p_dyn of eq 9 ([`AiryWave::dynamic_pressure`]) and S_w the part of
    /// the surface below the local wave surface (z > −ζ), at body position
    /// `pos` (NED) and attitude `r_bn` (body→NED, eq 2). Returned as
    /// [X Y Z K M N]. Zero for a calm (zero-amplitude) wave. No allocation.
    pub fn froude_krylov(
        &self,
        wave: &AiryWave,
        pos: &Vector3<f64>,
        r_bn: &Matrix3<f64>,
        t: f64,
        rho: f64,
    ) -> Vector6<f64> {
        if wave.amplitude == 0.0 {
            return Vector6::zeros();
        }
        self.froude_krylov_detail(wave, pos, r_bn, t, rho)
            .generalized_force()
    }

    /// [`PanelMesh::froude_krylov`] with the wetted area as well.
    pub fn froude_krylov_detail(
        &self,
        wave: &AiryWave,
        pos: &Vector3<f64>,
        r_bn: &Matrix3<f64>,
        t: f64,
        rho: f64,
    ) -> WettedIntegral {
        let c0 = -rho * wave.g * wave.amplitude;
        self.integrate(wave, pos, r_bn, t, |_, c, ef| c0 * ef * c)
    }

    /// Hydrostatic generalized force −∬_{S_w} ρ g z n dS (NED depth z) over
    /// the surface below the local wave surface, body axes about the body
    /// origin. In calm water this is Archimedes' buoyancy of the polyhedral
    /// mesh (ρ g V_sub up, at the centre of buoyancy); in a wave its sum with
    /// [`PanelMesh::froude_krylov`] is the linear total-pressure load on the
    /// wetted surface. Offered for cross-checks; the plant's buoyancy may come
    /// from its own strip integration.
    pub fn hydrostatic(
        &self,
        wave: &AiryWave,
        pos: &Vector3<f64>,
        r_bn: &Matrix3<f64>,
        t: f64,
        rho: f64,
        g: f64,
    ) -> Vector6<f64> {
        let rg = rho * g;
        self.integrate(wave, pos, r_bn, t, |z, _, _| rg * z)
            .generalized_force()
    }

    /// Wetted area ∬_{S_w} dS below the local wave surface (calm surface
    /// z = 0 for a calm wave), m².
    pub fn wetted_area(
        &self,
        wave: &AiryWave,
        pos: &Vector3<f64>,
        r_bn: &Matrix3<f64>,
        t: f64,
    ) -> f64 {
        self.integrate(wave, pos, r_bn, t, |_, _, _| 0.0).area
    }
}
