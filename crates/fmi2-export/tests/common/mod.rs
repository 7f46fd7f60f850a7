//! The test model: a damped mass-spring `m*a = F - c*v - k*x`, stepped with
//! semi-implicit Euler sub-steps. It has a fixed and a tunable parameter, an
//! input, an output with direct feedthrough (`a` depends on `F`), Integer,
//! Boolean and String variables, and an injectable fault for error and
//! panic tests.
#![allow(dead_code)]

use fmi2_export::{
    Causality, DefaultExperiment, Initial, Log, Model, ModelError, ModelInfo, UnitDefinition,
    Value, Variability, Variable,
};
use serde::{Deserialize, Serialize};

/// State and parameters of the spring.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Spring {
    pub mass: f64,
    pub stiffness: f64,
    pub damping: f64,
    pub x0: f64,
    pub force: f64,
    pub x: f64,
    pub v: f64,
    pub a: f64,
    pub substeps: i32,
    pub steps: i32,
    pub hold: bool,
    pub label: String,
    pub fault_mode: i32,
    pub energy: f64,
}

impl Default for Spring {
    fn default() -> Self {
        Self {
            mass: 1.0,
            stiffness: 4.0,
            damping: 0.4,
            x0: 1.0,
            force: 0.0,
            x: 1.0,
            v: 0.0,
            a: 0.0,
            substeps: 10,
            steps: 0,
            hold: false,
            label: "spring".into(),
            fault_mode: 0,
            energy: 0.0,
        }
    }
}

/// Value references (index in VARIABLES + 1).
pub mod vr {
    pub const TIME: u32 = 0;
    pub const MASS: u32 = 1;
    pub const STIFFNESS: u32 = 2;
    pub const DAMPING: u32 = 3;
    pub const X0: u32 = 4;
    pub const FORCE: u32 = 5;
    pub const X: u32 = 6;
    pub const V: u32 = 7;
    pub const A: u32 = 8;
    pub const SUBSTEPS: u32 = 9;
    pub const STEPS: u32 = 10;
    pub const HOLD: u32 = 11;
    pub const LABEL: u32 = 12;
    pub const FAULT: u32 = 13;
    pub const ENERGY: u32 = 14;
}

use Causality::*;
use Variability::*;

/// The declaration's constructors, with the model type fixed (so the
/// accessor closures need no type annotations).
type Var = Variable<Spring>;

static VARIABLES: [Variable<Spring>; 14] = [
    Var::parameter(
        "mass",
        "Mass",
        Value::real(|m| m.mass, Some(|m, x| m.mass = x)),
    )
    .unit("kg")
    .bounds(Some(1e-6), Some(1e6)),
    Var::parameter(
        "stiffness",
        "Spring constant",
        Value::real(|m| m.stiffness, Some(|m, x| m.stiffness = x)),
    )
    .variability(Tunable)
    .unit("N/m")
    .bounds(Some(0.0), Some(1e9)),
    Var::parameter(
        "damping",
        "Damping <c> & \"friction\"",
        Value::real(|m| m.damping, Some(|m, x| m.damping = x)),
    )
    .variability(Tunable)
    .unit("N.s/m")
    .bounds(Some(0.0), Some(1e6)),
    Var::parameter(
        "x0",
        "Initial position",
        Value::real(|m| m.x0, Some(|m, x| m.x0 = x)),
    )
    .unit("m")
    .display_unit("mm"),
    Var::input(
        "force",
        "External force",
        Value::real(|m| m.force, Some(|m, x| m.force = x)),
    )
    .unit("N")
    .bounds(Some(-1e6), Some(1e6)),
    Var::output("x", "Position", Value::real(|m| m.x, None)).unit("m"),
    Var::output("v", "Velocity", Value::real(|m| m.v, None)).unit("m/s"),
    Var::output("a", "Acceleration", Value::real(|m| m.a, None))
        .unit("m/s2")
        .depends_on(&["force"]),
    Var::parameter(
        "substeps",
        "Euler sub-steps per communication step",
        Value::integer(|m| m.substeps, Some(|m, x| m.substeps = x)),
    )
    .integer_bounds(Some(1), Some(1000)),
    Var::output(
        "steps",
        "Communication steps taken",
        Value::integer(|m| m.steps, None),
    ),
    Var::input(
        "hold",
        "Freeze the motion",
        Value::boolean(|m| m.hold, Some(|m, x| m.hold = x)),
    ),
    Var::parameter(
        "label",
        "A name",
        Value::string(|m| &m.label, Some(|m, x| m.label = x.to_string())),
    ),
    Var::parameter(
        "faultMode",
        "0 none, 1 step error, 2 step panic",
        Value::integer(|m| m.fault_mode, Some(|m, x| m.fault_mode = x)),
    )
    .variability(Tunable)
    .integer_bounds(Some(0), Some(2)),
    Var::new(
        "energy",
        "Mechanical energy",
        Local,
        Continuous,
        Value::real(|m| m.energy, None),
    )
    .unit("J")
    .initial(Initial::Calculated),
];

static UNITS: [UnitDefinition; 8] = [
    UnitDefinition {
        name: "kg",
        base: [1, 0, 0, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDefinition {
        name: "m",
        base: [0, 1, 0, 0, 0, 0, 0, 0],
        display: &[("mm", 1000.0, 0.0)],
    },
    UnitDefinition {
        name: "m/s",
        base: [0, 1, -1, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDefinition {
        name: "m/s2",
        base: [0, 1, -2, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDefinition {
        name: "N",
        base: [1, 1, -2, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDefinition {
        name: "N/m",
        base: [1, 0, -2, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDefinition {
        name: "N.s/m",
        base: [1, 0, -1, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDefinition {
        name: "J",
        base: [1, 2, -2, 0, 0, 0, 0, 0],
        display: &[],
    },
];

static INFO: ModelInfo<Spring> = ModelInfo {
    model_identifier: "Spring",
    model_name: "Damped mass-spring",
    description: "A damped mass-spring for testing fmi2-export",
    version: "1.0",
    author: "fmi2-export tests",
    copyright: "Copyright 2026 fmi2-export tests",
    license: "MIT; text: documentation/licenses/LICENSE-MIT",
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        tolerance: None,
        step_size: 1e-3,
    },
    units: &UNITS,
    log_categories: &[("logSteps", "One message per communication step")],
    variables: &VARIABLES,
};

impl Spring {
    fn acceleration(&self) -> f64 {
        (self.force - self.damping * self.v - self.stiffness * self.x) / self.mass
    }
}

impl Model for Spring {
    fn info() -> &'static ModelInfo<Self> {
        &INFO
    }

    fn validate(&self) -> Result<(), ModelError> {
        if self.stiffness / self.mass > 1e6 {
            return Err(ModelError::variable(
                "stiffness",
                "natural frequency too high (k/m > 1e6)",
            ));
        }
        if self.label.is_empty() {
            return Err(ModelError::variable("label", "must not be empty"));
        }
        Ok(())
    }

    fn initialize(&mut self, _start_time: f64, _log: &dyn Log) -> Result<(), ModelError> {
        self.x = self.x0;
        self.v = 0.0;
        self.steps = 0;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &dyn Log) -> Result<(), ModelError> {
        match self.fault_mode {
            1 => return Err(ModelError::variable("faultMode", "injected step error")),
            2 => panic!("injected panic at t = {t}"),
            _ => {}
        }
        let dt = h / f64::from(self.substeps);
        for _ in 0..self.substeps {
            if !self.hold {
                self.v += self.acceleration() * dt;
                self.x += self.v * dt;
            }
        }
        self.steps += 1;
        if log.enabled("logSteps") {
            log.log(
                "logSteps",
                &format!("step {} from t = {t} (100% done)", self.steps),
            );
        }
        Ok(())
    }

    /// A long run is "not quite right" (for the layer's fmi2Warning path).
    fn experiment_warning(&self, _start_time: f64, stop_time: Option<f64>) -> Option<String> {
        stop_time
            .filter(|&stop| stop > 1000.0)
            .map(|stop| format!("stop time {stop} s is past the 1000 s this model is tested for"))
    }

    fn update_outputs(&mut self, _t: f64) {
        self.a = self.acceleration();
        self.energy = 0.5 * self.mass * self.v * self.v + 0.5 * self.stiffness * self.x * self.x;
    }
}
