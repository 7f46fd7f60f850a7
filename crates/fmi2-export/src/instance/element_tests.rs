//! Variables declared as elements of arrays ([`Value::real_element`]):
//! the table's runs, and gets and sets through them against the same
//! values read and stored one by one.

use serde::{Deserialize, Serialize};

use crate::access::{table, Get, Kind, Set};
use crate::declaration;
use crate::instance::{Incoming, Instance, Outgoing, Setup};
use crate::logging::Callback;
use crate::model::{
    Causality, DefaultExperiment, Log, Model, ModelError, ModelInfo, Value, Variability, Variable,
};
use crate::state::State;

/// Arrays of inputs, outputs and parameters, with scalars between them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Blocks {
    /// Inputs, elements of one block (vr 1, 2 and, after a scalar, 4).
    p: [f64; 3],
    /// The elements of `p` set so far, one bit each.
    p_set: u8,
    /// Every call of `p`'s block setter: (first, count).
    p_calls: Vec<(usize, usize)>,
    /// A scalar input (vr 3).
    s: f64,
    /// Outputs (vr 5–7).
    q: [f64; 3],
    /// Outputs of another array (vr 8, 9), its elements 3 and 4: they
    /// continue `q`'s indices, but not its run.
    y: [f64; 5],
    /// A scalar output (vr 10).
    z: f64,
    /// Outputs whose array can shrink (vr 11, 12).
    v: Vec<f64>,
    /// Tunable parameters in [0, 10], elements of one block (vr 13, 14).
    k: [f64; 2],
    /// An input, element 2 of its array (vr 15): it continues `k`'s
    /// indices, but not its run.
    u: [f64; 3],
    /// One block under different rules (vr 16–21): inputs, the second
    /// bounded to [−1, 1], then a tunable and a fixed parameter. One run to
    /// read; to set, runs only where the rules are the same (w2, w3).
    w: [f64; 6],
    /// Every call of `w`'s block setter: (first, count).
    w_calls: Vec<(usize, usize)>,
}

impl Default for Blocks {
    fn default() -> Self {
        Self {
            p: [1.0, 2.0, 3.0],
            p_set: 0,
            p_calls: Vec::new(),
            s: 4.0,
            q: [5.0, 6.0, 7.0],
            y: [0.0, 0.0, 0.0, 8.0, 9.0],
            z: 10.0,
            v: vec![11.0, 12.0],
            k: [1.0, 2.0],
            u: [0.0, 0.0, 15.0],
            w: [16.0, 0.0, 18.0, 19.0, 20.0, 21.0],
            w_calls: Vec::new(),
        }
    }
}

fn p(m: &Blocks) -> &[f64] {
    &m.p
}
fn set_p(m: &mut Blocks, first: usize, values: &[f64]) {
    m.p[first..first + values.len()].copy_from_slice(values);
    for i in first..first + values.len() {
        m.p_set |= 1 << i;
    }
    m.p_calls.push((first, values.len()));
}
fn q(m: &Blocks) -> &[f64] {
    &m.q
}
fn y(m: &Blocks) -> &[f64] {
    &m.y
}
fn k(m: &Blocks) -> &[f64] {
    &m.k
}
fn set_k(m: &mut Blocks, first: usize, values: &[f64]) {
    m.k[first..first + values.len()].copy_from_slice(values);
}
fn v(m: &Blocks) -> &[f64] {
    &m.v
}
fn u(m: &Blocks) -> &[f64] {
    &m.u
}
fn set_u(m: &mut Blocks, first: usize, values: &[f64]) {
    m.u[first..first + values.len()].copy_from_slice(values);
}

fn w(m: &Blocks) -> &[f64] {
    &m.w
}
fn set_w(m: &mut Blocks, first: usize, values: &[f64]) {
    m.w[first..first + values.len()].copy_from_slice(values);
    m.w_calls.push((first, values.len()));
}

type Var = Variable<Blocks>;

static VARIABLES: [Var; 21] = [
    Var::input("p0", "", Value::real_element(p, Some(set_p), 0)),
    Var::input("p1", "", Value::real_element(p, Some(set_p), 1)),
    Var::input("s", "", Value::real(|m| m.s, Some(|m, x| m.s = x))).bounds(Some(-5.0), Some(5.0)),
    Var::input("p2", "", Value::real_element(p, Some(set_p), 2)),
    Var::output("q0", "", Value::real_element(q, None, 0)),
    Var::output("q1", "", Value::real_element(q, None, 1)),
    Var::output("q2", "", Value::real_element(q, None, 2)),
    Var::output("y3", "", Value::real_element(y, None, 3)),
    Var::output("y4", "", Value::real_element(y, None, 4)),
    Var::output("z", "", Value::real(|m| m.z, None)),
    Var::output("v0", "", Value::real_element(v, None, 0)),
    Var::output("v1", "", Value::real_element(v, None, 1)),
    Var::parameter("k0", "", Value::real_element(k, Some(set_k), 0))
        .variability(Variability::Tunable)
        .bounds(Some(0.0), Some(10.0)),
    Var::parameter("k1", "", Value::real_element(k, Some(set_k), 1))
        .variability(Variability::Tunable)
        .bounds(Some(0.0), Some(10.0)),
    Var::input("u2", "", Value::real_element(u, Some(set_u), 2)),
    Var::input("w0", "", Value::real_element(w, Some(set_w), 0)),
    Var::input("w1", "", Value::real_element(w, Some(set_w), 1)).bounds(Some(-1.0), Some(1.0)),
    Var::input("w2", "", Value::real_element(w, Some(set_w), 2)),
    Var::input("w3", "", Value::real_element(w, Some(set_w), 3)),
    Var::parameter("w4", "", Value::real_element(w, Some(set_w), 4))
        .variability(Variability::Tunable),
    Var::parameter("w5", "", Value::real_element(w, Some(set_w), 5))
        .variability(Variability::Fixed),
];

/// A test model's description: its identifier and variables, the rest
/// fixed.
const fn info<M>(
    model_identifier: &'static str,
    variables: &'static [Variable<M>],
) -> ModelInfo<M> {
    ModelInfo {
        model_identifier,
        model_name: model_identifier,
        description: "Variables that are elements of arrays",
        version: "",
        author: "",
        copyright: "",
        license: "",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            tolerance: None,
            step_size: 0.1,
        },
        units: &[],
        log_categories: &[],
        variables,
    }
}

static INFO: ModelInfo<Blocks> = info("blocks", &VARIABLES);

impl Model for Blocks {
    fn info() -> &'static ModelInfo<Self> {
        &INFO
    }
    /// k0 + k1 ≤ 10.
    fn validate(&self) -> Result<(), ModelError> {
        if self.k[0] + self.k[1] > 10.0 {
            return Err(ModelError::variable("k1", "k0 + k1 exceeds 10"));
        }
        Ok(())
    }
    fn initialize(&mut self, _t: f64, _log: &dyn Log) -> Result<(), ModelError> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64, _log: &dyn Log) -> Result<(), ModelError> {
        Ok(())
    }
}

fn instance() -> Box<Instance<Blocks>> {
    Instance::new(Setup {
        callback: Callback {
            logger: None,
            environment: std::ptr::null_mut(),
        },
        instance_name: "blocks",
        guid: &declaration::guid::<Blocks>(),
        co_simulation: true,
        logging_on: false,
    })
    .expect("the model instantiates")
}

/// Each entry's run: how many value references from it on are the next
/// elements of the same function (`None`: not an element).
fn runs() -> (Vec<Option<u16>>, Vec<Option<u16>>) {
    table::<Blocks>()
        .iter()
        .map(|a| match &a.kind {
            Kind::Real { get, set, .. } => (
                match get {
                    Get::Element { run, .. } => Some(*run),
                    Get::Value(_) => None,
                },
                match set {
                    Some(Set::Element { run, .. }) => Some(*run),
                    _ => None,
                },
            ),
            _ => (None, None),
        })
        .unzip()
}

#[test]
fn a_run_is_the_next_elements_of_the_same_function() {
    let (get, set) = runs();
    assert_eq!(
        get,
        [
            Some(2),
            Some(1),
            None,
            Some(1),
            Some(3),
            Some(2),
            Some(1),
            Some(2),
            Some(1),
            None,
            Some(2),
            Some(1),
            Some(2),
            Some(1),
            Some(1),
            Some(6),
            Some(5),
            Some(4),
            Some(3),
            Some(2),
            Some(1)
        ]
    );
    assert_eq!(
        set,
        [
            Some(2),
            Some(1),
            None,
            Some(1),
            None,
            None,
            None,
            None,
            None,
            None,
            None,
            None,
            Some(2),
            Some(1),
            Some(1),
            Some(1),
            Some(1),
            Some(2),
            Some(1),
            Some(1),
            Some(1)
        ]
    );
}

/// Gets of runs, parts of runs, runs broken by gaps, repeats, `time` and
/// other arrays read what reading each variable alone reads.
#[test]
fn a_get_reads_what_each_getter_reads() {
    let mut i = instance();
    i.model.q = [0.5, -1.5, 2.5];
    i.model.y[3..].copy_from_slice(&[3.5, -4.5]);
    let lists: [&[u32]; 13] = [
        &[
            1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21,
        ],
        &[
            21, 20, 19, 18, 17, 16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1,
        ],
        &[16, 17, 18, 19, 20, 21],
        &[17, 18, 20, 21],
        &[16, 17, 18, 18, 19],
        &[6, 7, 8, 9],
        &[5, 7],
        &[5, 5, 6, 0, 7],
        &[7, 8],
        &[0, 5, 6, 7, 8, 9, 10],
        &[2, 4],
        &[11],
        &[13, 14, 15],
    ];
    for vrs in lists {
        let mut got = vec![f64::NAN; vrs.len()];
        assert!(i.get(vrs, Outgoing::Real(&mut got)).is_ok(), "{vrs:?}");
        let want: Vec<f64> = vrs
            .iter()
            .map(|&vr| match declaration::variable::<Blocks>(vr) {
                Some(var) => match &var.value {
                    Value::Real { get, .. } => get.read(&i.model),
                    _ => unreachable!(),
                },
                None => i.time,
            })
            .collect();
        assert_eq!(got, want, "{vrs:?}");
    }
}

/// A non-finite element is refused by name; an array shorter than its
/// declaration is an error naming the variable, not a panic.
#[test]
fn a_get_refuses_a_non_finite_element_and_a_short_array() {
    let mut i = instance();
    i.model.q[1] = f64::INFINITY;
    let mut out = [0.0; 3];
    let e = i
        .get(&[5, 6, 7], Outgoing::Real(&mut out))
        .expect_err("inf is refused");
    assert!(e.contains("`q1`") && e.contains("inf"), "{e}");
    i.model.v.truncate(1);
    let e = i
        .get(&[11, 12], Outgoing::Real(&mut out[..2]))
        .expect_err("too short");
    assert!(e.contains("`v0`") && e.contains("fewer elements"), "{e}");
}

/// fmi2SetReal's runs store what storing each value alone stores (the
/// model, the per-element bookkeeping, the outcome and message), with one
/// call of the block's setter per run.
#[test]
fn a_set_stores_what_each_setter_stores() {
    let cases: [(State, &[u32], &[f64]); 17] = [
        (State::Instantiated, &[1, 2, 3, 4], &[0.1, 0.2, 0.3, 0.4]),
        (State::Instantiated, &[1, 4], &[0.1, 0.4]),
        (State::Instantiated, &[1, 1, 2], &[0.1, 0.5, 0.2]),
        (State::Instantiated, &[4, 2, 1], &[0.4, 0.2, 0.1]),
        (State::Instantiated, &[2, 2, 1], &[0.2, 0.3, 0.1]),
        (State::Instantiated, &[1, 3, 2], &[0.1, 9.0, 0.2]),
        (State::Instantiated, &[1, 2], &[0.1, f64::NAN]),
        (State::Instantiated, &[1, 5], &[0.1, 0.5]),
        (State::StepComplete, &[13, 14], &[3.0, 4.0]),
        (State::StepComplete, &[13, 14], &[6.0, 7.0]),
        (State::StepComplete, &[14, 1, 2], &[11.0, 0.0, 0.0]),
        (State::StepComplete, &[13, 14, 15], &[1.0, 2.0, 3.0]),
        (
            State::Instantiated,
            &[16, 17, 18, 19],
            &[5.0, 0.5, 1.0, 2.0],
        ),
        (State::Instantiated, &[16, 17, 18], &[0.0, 3.0, 0.0]),
        (State::StepComplete, &[20, 21], &[1.0, 2.0]),
        (
            State::StepComplete,
            &[18, 19, 20],
            &[1.0, f64::INFINITY, 2.0],
        ),
        (State::Instantiated, &[19, 20, 21], &[1.0, 2.0, 3.0]),
    ];
    for (state, vrs, values) in cases {
        let (mut fast, mut slow) = (instance(), instance());
        for i in [&mut fast, &mut slow] {
            i.state = state;
        }
        let a = fast.set_real(vrs, values);
        let b = slow.set(vrs, |k| Incoming::Real(values[k]));
        let what = format!("{vrs:?} = {values:?} in {state}: {b:?}");
        assert_eq!(a, b, "{what}");
        let kept = |m: &Blocks| (m.p, m.p_set, m.s, m.k, m.u, m.w);
        assert_eq!(kept(&fast.model), kept(&slow.model), "{what}");
    }
    let mut i = instance();
    assert!(i.set_real(&[1, 2, 3, 4], &[0.0; 4]).is_ok());
    assert_eq!(i.model.p_calls, [(0, 2), (2, 1)]);
    assert!(i
        .set_real(&[16, 17, 18, 19, 20, 21], &[0.0, 0.5, 1.0, 2.0, 3.0, 4.0])
        .is_ok());
    assert_eq!(
        i.model.w_calls,
        [(0, 1), (1, 1), (2, 2), (4, 1), (5, 1)],
        "a run is cut where the rules change"
    );
}

/// Element declarations that do not fit their array.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct Overrun {
    a: [f64; 2],
}

fn a(m: &Overrun) -> &[f64] {
    &m.a
}

static OVERRUN: [Variable<Overrun>; 1] = [Variable::new(
    "a2",
    "",
    Causality::Output,
    Variability::Continuous,
    Value::real_element(a, None, 2),
)];

static OVERRUN_INFO: ModelInfo<Overrun> = info("overrun", &OVERRUN);

impl Model for Overrun {
    fn info() -> &'static ModelInfo<Self> {
        &OVERRUN_INFO
    }
    fn validate(&self) -> Result<(), ModelError> {
        Ok(())
    }
    fn initialize(&mut self, _t: f64, _log: &dyn Log) -> Result<(), ModelError> {
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64, _log: &dyn Log) -> Result<(), ModelError> {
        Ok(())
    }
}

#[test]
fn an_element_beyond_its_array_is_a_declaration_error() {
    let e = declaration::check_declaration::<Overrun>()
        .expect_err("index 2 of 2 elements")
        .to_string();
    assert!(
        e.contains("`a2`") && e.contains("element 2 of an array of 2"),
        "{e}"
    );
    assert!(declaration::check_declaration::<Blocks>().is_ok());
}

/// A list met again takes its plan ([`crate::plan`]): the values are read
/// and stored anew, and a list changed in place between two calls is cut
/// anew, each call doing what one-by-one access does.
#[test]
fn a_list_seen_before_reads_and_stores_the_current_values() {
    let mut i = instance();
    let mut vrs = [5, 6, 7, 8, 9];
    let mut out = [0.0; 5];
    for round in 0..3 {
        i.model.q = [f64::from(round), 1.0, 2.0];
        assert!(i.get(&vrs, Outgoing::Real(&mut out)).is_ok());
        assert_eq!(out, [f64::from(round), 1.0, 2.0, 8.0, 9.0], "round {round}");
    }
    vrs.swap(1, 3);
    assert!(i.get(&vrs, Outgoing::Real(&mut out)).is_ok());
    assert_eq!(out, [2.0, 8.0, 2.0, 1.0, 9.0]);

    let (mut fast, mut slow) = (instance(), instance());
    let mut vrs = [1, 2, 4, 16, 17];
    for (round, values) in [
        [0.1, 0.2, 0.4, 0.5, 0.6],
        [1.1, 1.2, 1.4, 1.5, 3.0],
        [2.1, 2.2, 2.4, 2.5, 0.7],
    ]
    .iter()
    .enumerate()
    {
        if round == 2 {
            vrs.swap(0, 2);
        }
        let a = fast.set_real(&vrs, values);
        let b = slow.set(&vrs, |k| Incoming::Real(values[k]));
        assert_eq!(a, b, "round {round}");
        assert_eq!((fast.model.p, fast.model.w), (slow.model.p, slow.model.w));
    }
    // Round 1 is refused (w1 = 3 is outside [−1, 1]): nothing stored.
    assert_eq!(fast.model.p_calls, [(0, 2), (2, 1), (2, 1), (1, 1), (0, 1)]);
}
