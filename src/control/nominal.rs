//! The controller's nominal model: the plant physics (docs/design.md §3) with the
//! controller's own parameter set, in calm water, reduced to eq 14 (see
//! [`super::model`] for the reduction).
use nalgebra::{Matrix4, Vector4};
use serde::{Deserialize, Serialize};

use super::model::{f1, invert_mass, Nominal4, NominalDynamics};
use crate::physics::{ParamError, Plant, PlantParams, State};

/// Indices of x₁ in η and of x₂ in ν (and of the kept rows of M ν̇ = F):
/// surge, sway, heave, pitch.
pub const DOF4: [usize; 4] = [0, 1, 2, 4];

/// A [`Plant`] built from the controller's parameters with wind, waves and the
/// synthetic load switched off (calm water, no disturbance), evaluated at the
/// projected state φ = ψ = p = r = 0.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct NominalModel {
    plant: Plant,
}

impl NominalModel {
    /// The nominal model of `params` (validated; disturbances forced off).
    pub fn new(params: &PlantParams) -> Result<Self, ParamError> {
        let mut p = params.clone();
        p.wind.enabled = false;
        p.waves.enabled = false;
        p.synthetic.enabled = false;
        Ok(NominalModel {
            plant: Plant::new(p)?,
        })
    }

    /// The calm-water plant behind the model.
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// The 12-state of eq 14's assumption: x₁, x₂ in place, φ = ψ = p = r = 0.
    pub fn projected_state(x1: &Vector4<f64>, x2: &Vector4<f64>) -> State {
        let mut x = State::zeros();
        for (i, &k) in DOF4.iter().enumerate() {
            x[k] = x1[i];
            x[6 + k] = x2[i];
        }
        x
    }

    /// ẋ₁ = f₁(x₁) x₂ of eq 14 (kinematics only).
    pub fn x1_dot(x1: &Vector4<f64>, x2: &Vector4<f64>) -> Vector4<f64> {
        f1(x1[3]) * x2
    }
}

impl NominalDynamics for NominalModel {
    /// M₄ = rows/columns [0 1 2 4] of M_RB + M_A at the projected pose,
    /// B = M₄⁻¹, f₂ = B F₄ with F₄ the same rows of the plant's
    /// `generalized_forces` (Coriolis, damping, lift, restoring) at the
    /// projected state; one hydrodynamic evaluation
    /// ([`Plant::mass_and_forces`]: the plant's ν̇ is not solved for).
    fn terms(&self, t: f64, x1: &Vector4<f64>, x2: &Vector4<f64>) -> Nominal4 {
        let x = Self::projected_state(x1, x2);
        let (m, forces) = self.plant.mass_and_forces(t, &x);
        let m4 = Matrix4::from_fn(|i, j| m[(DOF4[i], DOF4[j])]);
        let g4 = Vector4::from_fn(|i, _| forces[DOF4[i]]);
        let b = invert_mass(&m4);
        Nominal4 { f2: b * g4, b, m4 }
    }
}
