//! Synthetic disturbance of eq 30. SKELETON: bodies to be written.
use nalgebra::Vector6;

/// eq 30 at time `t`, multiplied by `scale`: [X Y Z 0 M 0] in N, N·m.
pub fn eq30(t: f64, scale: f64) -> Vector6<f64> {
    let _ = (t, scale);
    unimplemented!("disturbance::synthetic::eq30")
}
