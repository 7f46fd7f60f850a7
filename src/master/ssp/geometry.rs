//! Where the writer draws a system: the components in a row, each a box of
//! [`WIDTH`] × [`HEIGHT`] with [`GAP`] between boxes, its inputs on the
//! left edge and its other connectors on the right edge, and the system's
//! box enclosing them all. SSP 1.0 requires no geometry, but tools that draw
//! the system (and fmpy's schema check) expect it on every element.
//!
//! Numbers only: the XML is written by [`super::write`](mod@super::write), which alone uses
//! this module.

use super::{Connector, ConnectorKind};

/// Width of a component's box.
pub const WIDTH: f64 = 120.0;
/// Height of a component's box.
pub const HEIGHT: f64 = 80.0;
/// Horizontal space between two boxes, and the system's margin (half of it).
pub const GAP: f64 = 80.0;

/// A box: `ElementGeometry` / `SystemGeometry` corners.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left.
    pub x1: f64,
    /// Top.
    pub y1: f64,
    /// Right.
    pub x2: f64,
    /// Bottom.
    pub y2: f64,
}

/// The box of the component at position `index` of the row.
pub fn element(index: usize) -> Rect {
    let x1 = index as f64 * (WIDTH + GAP);
    Rect {
        x1,
        y1: 0.0,
        x2: x1 + WIDTH,
        y2: HEIGHT,
    }
}

/// The system's box around a row of `components` boxes (one box's room
/// when there are none).
pub fn system(components: usize) -> Rect {
    let n = components.max(1) as f64;
    Rect {
        x1: -GAP / 2.0,
        y1: -GAP / 2.0,
        x2: n * (WIDTH + GAP) - GAP / 2.0,
        y2: HEIGHT + GAP / 2.0,
    }
}

/// The `ConnectorGeometry` (x, y) of each of a component's `connectors`, in
/// their order, relative to its box: inputs at x = 0 and the others at
/// x = 1, each side spread evenly over y in (0, 1).
pub fn connectors(connectors: &[Connector]) -> Vec<(f64, f64)> {
    let is_input = |k: &Connector| k.kind == ConnectorKind::Input;
    let inputs = connectors.iter().filter(|k| is_input(k)).count();
    let others = connectors.len() - inputs;
    let (mut ni, mut no) = (0usize, 0usize);
    connectors
        .iter()
        .map(|k| {
            if is_input(k) {
                ni += 1;
                (0.0, ni as f64 / (inputs + 1) as f64)
            } else {
                no += 1;
                (1.0, no as f64 / (others + 1) as f64)
            }
        })
        .collect()
}
