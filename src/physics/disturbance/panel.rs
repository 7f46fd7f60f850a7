//! Panel mesh of the hull and wing surface, and the Froude-Krylov load of
//! eq 10, 11. SKELETON: bodies to be written.
use nalgebra::{Matrix3, Vector3, Vector6};
use serde::{Deserialize, Serialize};

use super::waves::AiryWave;

/// Geometry and resolution of the surface mesh, in body axes (origin at the
/// body origin, x forward along the hull axis, z down).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SurfaceSpec {
    pub radius: f64,
    /// Hull from x = -l_d (tail end) to x = +l_u (nose end), m.
    pub l_u: f64,
    pub l_d: f64,
    /// Total wing span (both wings, tip to tip, including the part inside the hull), m.
    pub wing_span: f64,
    pub wing_chord: f64,
    pub wing_thickness: f64,
    /// Body-frame x and z of the wing's mid-chord line, m.
    pub wing_x: f64,
    pub wing_z: f64,
    /// Panels along the hull axis, around the hull, and along each wing's span.
    pub n_axial: usize,
    pub n_around: usize,
    pub n_span: usize,
}

/// Flat panels with their centroid, outward unit normal and area, in body axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PanelMesh {
    pub centroids: Vec<Vector3<f64>>,
    pub normals: Vec<Vector3<f64>>,
    pub areas: Vec<f64>,
}

impl PanelMesh {
    /// Closed mesh of hull (with end caps) and wings.
    pub fn new(spec: &SurfaceSpec) -> Self {
        let _ = spec;
        unimplemented!("PanelMesh::new")
    }

    /// Froude-Krylov generalized force of eq 10, 11 in body axes about the
    /// body origin: −∬ p_dyn n dS over the wetted panels (below the local wave
    /// surface), at body position `pos` (NED) and attitude `r_bn` (body→NED).
    /// Must not allocate.
    pub fn froude_krylov(&self, wave: &AiryWave, pos: &Vector3<f64>, r_bn: &Matrix3<f64>, t: f64, rho: f64) -> Vector6<f64> {
        let _ = (wave, pos, r_bn, t, rho);
        unimplemented!("PanelMesh::froude_krylov")
    }
}
