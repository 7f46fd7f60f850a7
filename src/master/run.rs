//! The communication loop.
//!
//! Time grid: t_k = start + k·h for k < N and t_N = stop, where N is the
//! number of steps (h divides the interval up to 1e-9 relative, else the
//! last step is shortened); time is never accumulated.
//!
//! At each communication point t_k the master exchanges values, records a
//! row, and (for k < N) steps every component from t_k to t_{k+1}:
//! - Gauss–Seidel: the connections run in the order of the feedthrough
//!   graph ([`graph::gauss_seidel_order`]): each reads its source output
//!   after that output's own inputs were set at t_k, so a component with
//!   direct feedthrough answers for the current inputs (no delay). Then all
//!   outputs are read for the row.
//! - Jacobi: all outputs are read first (that is the row), then every input
//!   is set from them; a feedthrough output is therefore the one computed
//!   with the inputs of t_{k−1}: a one-step delay through it.
//!
//! Initialization: for each component fmi2SetupExperiment(start, stop),
//! the start values (parameter bindings of the SSP, then `--set`) and
//! fmi2EnterInitializationMode; then, with every component in
//! Initialization Mode, one exchange of every connection in feedthrough
//! order (for Jacobi too; SSD order if the graph has an algebraic loop), so
//! that initial outputs computed from the start values reach the inputs
//! they drive; then fmi2ExitInitializationMode for each. The exchange at
//! t_0 of the loop below follows, before the first fmi2DoStep.
//!
//! Here: the run configuration, the time grid and the loop. Not here: the
//! FMI calls themselves ([`super::fmu`]), the wiring and its order
//! ([`super::graph`]), reading the package ([`super::ssp`]) and writing
//! the files ([`super::output`]).

use std::collections::{HashMap, HashSet};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use super::fmu::{install_log_capture, Slave};
use super::graph::{self, Link, Port};
use super::model::{Causality, VarType};
use super::ssp::Ssp;
use super::{FormError, MasterError};

/// Coupling scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// Sequential: inputs set in feedthrough order, current outputs.
    GaussSeidel,
    /// Parallel: all outputs sampled first, then all inputs set.
    Jacobi,
}

impl Scheme {
    /// The CLI spelling: `gauss-seidel` or `jacobi`.
    pub fn as_str(self) -> &'static str {
        match self {
            Scheme::GaussSeidel => "gauss-seidel",
            Scheme::Jacobi => "jacobi",
        }
    }
}

/// A start value for `component.variable`, as text (parsed by the
/// variable's type: Real, Integer, Boolean `true`/`false`/`1`/`0`, String).
#[derive(Debug, Clone, PartialEq)]
pub struct StartValue {
    /// Component name.
    pub component: String,
    /// Variable name (may contain dots, e.g. `vehicle.mass`).
    pub variable: String,
    /// The value.
    pub value: String,
}

impl std::str::FromStr for StartValue {
    type Err = FormError;

    /// Parses `COMPONENT.VARIABLE=VALUE`: the component is the part before
    /// the first dot.
    fn from_str(s: &str) -> Result<Self, FormError> {
        let (lhs, value) = s
            .split_once('=')
            .ok_or_else(|| FormError::new(s, "COMPONENT.VARIABLE=VALUE"))?;
        let bad_lhs = || FormError::new(lhs, "COMPONENT.VARIABLE");
        let (component, variable) = lhs.trim().split_once('.').ok_or_else(bad_lhs)?;
        if component.is_empty() || variable.is_empty() {
            return Err(bad_lhs());
        }
        Ok(Self {
            component: component.into(),
            variable: variable.into(),
            value: value.trim().into(),
        })
    }
}

/// What to run.
#[derive(Debug, Clone)]
pub struct RunConfig {
    /// The SSP package.
    pub ssp: PathBuf,
    /// Start time; default: the SSP's DefaultExperiment, else 0.
    pub start: Option<f64>,
    /// Stop time; default: the SSP's DefaultExperiment, else the smallest
    /// stop time of the FMUs' DefaultExperiments.
    pub stop: Option<f64>,
    /// Communication step; default: the SSP's step annotation, else the
    /// smallest step size of the FMUs' DefaultExperiments.
    pub step: Option<f64>,
    /// Coupling scheme.
    pub scheme: Scheme,
    /// Start values applied before initialization (after the SSP's).
    pub set: Vec<StartValue>,
    /// Components whose outputs are taken as independent of their inputs
    /// at a communication point, whatever their ModelStructure declares
    /// (besides those the SSP marks so); each one is reported in the
    /// warnings.
    pub assume_no_feedthrough: Vec<String>,
    /// Draw a progress bar on stderr (only if stderr is a terminal).
    pub progress: bool,
}

impl RunConfig {
    /// A Gauss–Seidel run of `ssp` with the package's defaults.
    pub fn new(ssp: impl Into<PathBuf>) -> Self {
        Self {
            ssp: ssp.into(),
            start: None,
            stop: None,
            step: None,
            scheme: Scheme::GaussSeidel,
            set: Vec::new(),
            assume_no_feedthrough: Vec::new(),
            progress: false,
        }
    }
}

/// A component of a finished run.
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentInfo {
    /// Component name.
    pub name: String,
    /// Its source inside the package.
    pub source: String,
    /// The FMU's modelName.
    pub model_name: String,
    /// The FMU's guid.
    pub guid: String,
}

/// The results of a run, in memory.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Column names: `time`, then `component.variable` for every Real,
    /// Integer and Boolean output of every component (SSP order, then
    /// modelDescription order).
    pub columns: Vec<String>,
    /// Row-major values, `columns.len()` per communication point
    /// (Integer and Boolean as numbers, true = 1).
    pub data: Vec<f64>,
    /// Scheme used.
    pub scheme: Scheme,
    /// Start time (s).
    pub start: f64,
    /// Stop time (s).
    pub stop: f64,
    /// Nominal communication step (s).
    pub step: f64,
    /// Number of steps (rows − 1).
    pub steps: usize,
    /// The components.
    pub components: Vec<ComponentInfo>,
    /// The connections in execution order (for Jacobi: SSD order).
    pub connection_order: Vec<String>,
    /// Non-fatal remarks: the master's (e.g. a shortened last step for an
    /// FMU without variable step size), then each component's fmi2Warning
    /// returns with what it logged.
    pub warnings: Vec<String>,
    /// Wall-clock time of the run from loading to termination (s).
    pub wall_time_s: f64,
    /// Wall-clock time of the communication loop alone (s).
    pub loop_time_s: f64,
    /// Wall-clock time from the start to every component instantiated:
    /// reading the package, extracting and loading each FMU (s).
    pub load_time_s: f64,
}

impl RunResult {
    /// Number of rows (communication points).
    pub fn rows(&self) -> usize {
        self.data.len() / self.columns.len().max(1)
    }

    /// Index of column `name`.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// The values of column `name`, one per row.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.column_index(name)?;
        let n = self.columns.len();
        Some(self.data.iter().skip(j).step_by(n).copied().collect())
    }

    /// Row `k`.
    pub fn row(&self, k: usize) -> &[f64] {
        let n = self.columns.len();
        &self.data[k * n..(k + 1) * n]
    }
}

/// Why there is no time grid to run on (in [`MasterError::TimeGrid`]).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TimeGridError {
    /// Neither `--stop`, the SSP nor any FMU gives a stop time.
    #[error("no stop time: give --stop")]
    NoStopTime,
    /// Neither `--step`, the SSP nor any FMU gives a step size.
    #[error("no step size: give --step")]
    NoStepSize,
    /// The values do not make a grid.
    #[error(
        "bad time grid: start {start}, stop {stop}, step {step} (need finite values, step > 0, stop > start)"
    )]
    Invalid {
        /// Start time (s).
        start: f64,
        /// Stop time (s).
        stop: f64,
        /// Communication step (s).
        step: f64,
    },
    /// More than 10^9 steps (the number of steps).
    #[error("{0} steps is too many")]
    TooManySteps(f64),
}

/// Number of steps N of the grid start + k·h up to stop.
pub fn step_count(start: f64, stop: f64, h: f64) -> Result<usize, MasterError> {
    if !(start.is_finite() && stop.is_finite() && h.is_finite()) || h <= 0.0 || stop <= start {
        return Err(TimeGridError::Invalid {
            start,
            stop,
            step: h,
        }
        .into());
    }
    let r = (stop - start) / h;
    let nr = r.round();
    let n = if (r - nr).abs() <= 1e-9 * nr.max(1.0) {
        nr
    } else {
        r.ceil()
    };
    if n > 1e9 {
        return Err(TimeGridError::TooManySteps(n).into());
    }
    Ok(n.max(1.0) as usize)
}

/// Communication point k of the grid with n steps.
fn time_at(start: f64, stop: f64, h: f64, n: usize, k: usize) -> f64 {
    if k >= n {
        stop
    } else {
        start + k as f64 * h
    }
}

/// The outputs of one component that go into the table, by type.
struct Recorded {
    real_vrs: Vec<u32>,
    /// Their columns: when consecutive, the outputs are read straight into
    /// the row, else through `real_buf`.
    real_cols: Columns,
    int_vrs: Vec<u32>,
    int_cols: Vec<usize>,
    bool_vrs: Vec<u32>,
    bool_cols: Vec<usize>,
    real_buf: Vec<f64>,
    int_buf: Vec<i32>,
}

impl Recorded {
    /// Reads every recorded output into `row`; the Real ones only when
    /// `real` (they may be in the row already: [`Transfer::run`]).
    fn read(
        &mut self,
        s: &mut Slave,
        t: f64,
        row: &mut [f64],
        real: bool,
    ) -> Result<(), MasterError> {
        if real {
            self.read_real(s, t, row)?;
        }
        if !self.int_vrs.is_empty() {
            self.int_buf.resize(self.int_vrs.len(), 0);
            s.get_integer(&self.int_vrs, &mut self.int_buf, t)?;
            for (&c, &v) in self.int_cols.iter().zip(&self.int_buf) {
                row[c] = f64::from(v);
            }
        }
        if !self.bool_vrs.is_empty() {
            self.int_buf.resize(self.bool_vrs.len(), 0);
            s.get_boolean(&self.bool_vrs, &mut self.int_buf, t)?;
            for (&c, &v) in self.bool_cols.iter().zip(&self.int_buf) {
                row[c] = f64::from(i32::from(v != 0));
            }
        }
        Ok(())
    }

    /// Reads the recorded Real outputs into `row` (one fmi2GetReal).
    fn read_real(&mut self, s: &mut Slave, t: f64, row: &mut [f64]) -> Result<(), MasterError> {
        if let Some(first) = self.real_cols.first() {
            let n = self.real_vrs.len();
            return s.get_real(&self.real_vrs, &mut row[first..first + n], t);
        }
        if !self.real_vrs.is_empty() {
            self.real_buf.resize(self.real_vrs.len(), 0.0);
            s.get_real(&self.real_vrs, &mut self.real_buf, t)?;
            self.real_cols.scatter(&self.real_buf, row);
        }
        Ok(())
    }
}

/// One transfer of the exchange: either a run of consecutive Real links
/// from one component to another, moved with one fmi2SetReal (the same
/// values link-by-link exchange gives: setting the inputs of one component
/// cannot change the outputs of another), or a single link of another type
/// (or from a component to itself).
///
/// The source values of a Real run come from the row: the source
/// component's recorded Real outputs are read into it with one
/// fmi2GetReal when they are not there yet for this communication point,
/// and they stay there until an input they depend on (the component's
/// declared ModelStructure, not an assumption given to the master) is set.
/// The recording then reads only what is not there: in a loop whose
/// outputs do not depend on the inputs set after them (the UAAV loop), each
/// component's Real outputs are read once per point.
enum Transfer {
    /// Real links from component `from` to component `to`, in order.
    Real {
        from: usize,
        to: usize,
        /// The row columns of the source outputs: when consecutive, the
        /// values are set straight from the row, else through `buf`.
        from_cols: Columns,
        to_vrs: Vec<u32>,
        buf: Vec<f64>,
        /// Some recorded Real output of `to` depends on one of these inputs.
        invalidates: bool,
    },
    /// The link at this index of the links.
    Single {
        link: usize,
        /// Some recorded Real output of the destination depends on it.
        invalidates: bool,
    },
}

/// The Real inputs of one component under Jacobi exchange: set together
/// from the row's source columns.
struct JacobiInputs {
    /// The component.
    to: usize,
    /// Its input value references.
    vrs: Vec<u32>,
    /// The row column of each one's source.
    cols: Vec<usize>,
    /// The values to set.
    buf: Vec<f64>,
}

/// The transfers of the links `order` (indices into `links`), in order.
/// `source_col[j]`: the row column of link j's source; `fed[c]`: the
/// inputs (variable indices) some recorded Real output of component c
/// depends on.
fn transfers(
    links: &[Link],
    order: &[usize],
    source_col: &[usize],
    fed: &[HashSet<usize>],
) -> Vec<Transfer> {
    let mut out: Vec<Transfer> = Vec::new();
    for &j in order {
        let l = &links[j];
        let (a, b) = (l.from.component, l.to.component);
        let feeds = fed[b].contains(&l.to.variable);
        if l.var_type != VarType::Real || a == b {
            out.push(Transfer::Single {
                link: j,
                invalidates: feeds,
            });
            continue;
        }
        match out.last_mut() {
            Some(Transfer::Real {
                from,
                to,
                from_cols,
                to_vrs,
                buf,
                invalidates,
                ..
            }) if *from == a && *to == b => {
                from_cols.push(source_col[j]);
                to_vrs.push(l.to_vr);
                buf.push(0.0);
                *invalidates |= feeds;
            }
            _ => out.push(Transfer::Real {
                from: a,
                to: b,
                from_cols: Columns::of(&[source_col[j]]),
                to_vrs: vec![l.to_vr],
                buf: vec![0.0],
                invalidates: feeds,
            }),
        }
    }
    out
}

/// A list of row columns (value i of a buffer at column `cols[i]`), held
/// as its runs of consecutive columns: a buffer is moved to or from the
/// row one slice copy per run, and a list that is one run is read or set
/// in place in the row ([`Columns::first`]).
#[derive(Debug, Default, Clone, PartialEq)]
struct Columns {
    /// (first column, length) of each run, in buffer order.
    runs: Vec<(usize, usize)>,
}

impl Columns {
    /// The runs of `cols`.
    fn of(cols: &[usize]) -> Self {
        let mut c = Columns::default();
        for &col in cols {
            c.push(col);
        }
        c
    }

    /// Appends `col` (it extends the last run when it follows it).
    fn push(&mut self, col: usize) {
        match self.runs.last_mut() {
            Some((first, len)) if *first + *len == col => *len += 1,
            _ => self.runs.push((col, 1)),
        }
    }

    /// The first column when the columns are consecutive (c, c + 1, …).
    fn first(&self) -> Option<usize> {
        match self.runs[..] {
            [(first, _)] => Some(first),
            _ => None,
        }
    }

    /// `buf[i] = row[col i]`.
    fn gather(&self, row: &[f64], buf: &mut [f64]) {
        debug_assert_eq!(buf.len(), self.runs.iter().map(|r| r.1).sum::<usize>());
        let mut at = 0;
        for &(col, len) in &self.runs {
            buf[at..at + len].copy_from_slice(&row[col..col + len]);
            at += len;
        }
    }

    /// `row[col i] = buf[i]`.
    fn scatter(&self, buf: &[f64], row: &mut [f64]) {
        debug_assert_eq!(buf.len(), self.runs.iter().map(|r| r.1).sum::<usize>());
        let mut at = 0;
        for &(col, len) in &self.runs {
            row[col..col + len].copy_from_slice(&buf[at..at + len]);
            at += len;
        }
    }
}

/// What a Gauss–Seidel communication point has read so far.
struct Exchange<'a> {
    /// The recorded outputs of each component.
    recorded: &'a mut [Recorded],
    /// Whether each component's recorded Real outputs are in `row` and
    /// still valid at this point.
    fresh: &'a mut [bool],
    /// The row of this communication point.
    row: &'a mut [f64],
}

impl Transfer {
    /// Moves the values of this transfer at time `t`.
    fn run(
        &mut self,
        slaves: &mut [Slave],
        links: &[Link],
        x: &mut Exchange<'_>,
        t: f64,
    ) -> Result<(), MasterError> {
        match self {
            Transfer::Real {
                from,
                to,
                from_cols,
                to_vrs,
                buf,
                invalidates,
            } => {
                if !x.fresh[*from] {
                    x.recorded[*from].read_real(&mut slaves[*from], t, x.row)?;
                    x.fresh[*from] = true;
                }
                if let Some(first) = from_cols.first() {
                    let values = &x.row[first..first + to_vrs.len()];
                    slaves[*to].set_real(to_vrs, values, t)?;
                } else {
                    from_cols.gather(x.row, buf);
                    slaves[*to].set_real(to_vrs, buf, t)?;
                }
                if *invalidates {
                    x.fresh[*to] = false;
                }
                Ok(())
            }
            Transfer::Single { link, invalidates } => {
                let l = &links[*link];
                let v = read_link(slaves, l, t)?;
                write_link(slaves, l, v, t)?;
                if *invalidates {
                    x.fresh[l.to.component] = false;
                }
                Ok(())
            }
        }
    }
}

/// Reads the value at `link.from` (as f64; Integer and Boolean exact).
fn read_link(slaves: &mut [Slave], link: &Link, t: f64) -> Result<f64, MasterError> {
    let s = &mut slaves[link.from.component];
    let vr = [link.from_vr];
    Ok(match link.var_type {
        VarType::Real => {
            let mut v = [0.0];
            s.get_real(&vr, &mut v, t)?;
            v[0]
        }
        VarType::Integer => {
            let mut v = [0];
            s.get_integer(&vr, &mut v, t)?;
            f64::from(v[0])
        }
        VarType::Boolean => {
            let mut v = [0];
            s.get_boolean(&vr, &mut v, t)?;
            f64::from(i32::from(v[0] != 0))
        }
        VarType::String => unreachable!("String links are refused by graph::resolve"),
    })
}

/// Sets `value` at `link.to`.
fn write_link(slaves: &mut [Slave], link: &Link, value: f64, t: f64) -> Result<(), MasterError> {
    let s = &mut slaves[link.to.component];
    let vr = [link.to_vr];
    match link.var_type {
        VarType::Real => s.set_real(&vr, &[value], t),
        VarType::Integer => s.set_integer(&vr, &[value as i32], t),
        VarType::Boolean => s.set_boolean(&vr, &[i32::from(value != 0.0)], t),
        VarType::String => unreachable!("String links are refused by graph::resolve"),
    }
}

/// The time grid of a run: `n` steps of `h` from `start`, the last ending
/// at `stop` ([`time_at`]).
#[derive(Clone, Copy)]
struct Grid {
    start: f64,
    stop: f64,
    h: f64,
    n: usize,
}

/// What the communication loop moves and records, built by [`run`].
struct Wiring<'a> {
    scheme: Scheme,
    links: &'a [Link],
    /// The row column of each link's source.
    source_col: &'a [usize],
    recorded: &'a mut [Recorded],
    /// Gauss–Seidel: the transfers in feedthrough order.
    gauss_seidel: &'a mut [Transfer],
    /// Gauss–Seidel: per component, its recorded Real outputs are in the row.
    fresh: &'a mut [bool],
    /// Jacobi: the Real inputs of each component, set together.
    jacobi_real: &'a mut [JacobiInputs],
    /// Jacobi: the links of other types.
    jacobi_other: &'a [usize],
}

impl Wiring<'_> {
    /// The communication loop: at every point k of `grid` the exchange
    /// into row k of `data` (`ncol` values a row, `n` + 1 rows; every value
    /// of a row is written at its point), then (but at the last point) one
    /// fmi2DoStep of every component. Kept out of line: it is what `loop_time_s`
    /// times, and a profile (tools/instructions) counts it by this name.
    #[inline(never)]
    fn communicate(
        &mut self,
        slaves: &mut [Slave],
        grid: Grid,
        data: &mut [f64],
        ncol: usize,
        bar: Option<&indicatif::ProgressBar>,
    ) -> Result<(), MasterError> {
        let Grid { start, stop, h, n } = grid;
        let links = self.links;
        let source_col = self.source_col;
        for (k, row) in data.chunks_exact_mut(ncol).enumerate().take(n + 1) {
            let t = time_at(start, stop, h, n, k);
            row[0] = t;
            match self.scheme {
                Scheme::GaussSeidel => {
                    self.fresh.fill(false);
                    let mut x = Exchange {
                        recorded: self.recorded,
                        fresh: self.fresh,
                        row,
                    };
                    for transfer in self.gauss_seidel.iter_mut() {
                        transfer.run(slaves, links, &mut x, t)?;
                    }
                    for ((s, r), f) in slaves
                        .iter_mut()
                        .zip(self.recorded.iter_mut())
                        .zip(self.fresh.iter())
                    {
                        r.read(s, t, row, !*f)?;
                    }
                }
                Scheme::Jacobi => {
                    for (s, r) in slaves.iter_mut().zip(self.recorded.iter_mut()) {
                        r.read(s, t, row, true)?;
                    }
                    for g in self.jacobi_real.iter_mut() {
                        for (b, &c) in g.buf.iter_mut().zip(&g.cols) {
                            *b = row[c];
                        }
                        slaves[g.to].set_real(&g.vrs, &g.buf, t)?;
                    }
                    for &j in self.jacobi_other {
                        write_link(slaves, &links[j], row[source_col[j]], t)?;
                    }
                }
            }
            if k < n {
                let dt = time_at(start, stop, h, n, k + 1) - t;
                for s in slaves.iter_mut() {
                    s.do_step(t, dt)?;
                }
                if let Some(pb) = bar {
                    pb.inc(1);
                    if k % 64 == 0 {
                        pb.set_message(format!("{t:.4} s"));
                    }
                }
            }
        }
        Ok(())
    }
}

/// Runs the system of `config.ssp`: loads every FMU the SSP names, wires
/// them by its connections, and simulates from start to stop with the
/// chosen scheme. Returns the table of all outputs at every communication
/// point. Every FMI status is checked; the first failure ends the run
/// with a [`MasterError::Fmi`] naming the component, function and time.
pub fn run(config: &RunConfig) -> Result<RunResult, MasterError> {
    let wall = Instant::now();
    install_log_capture();
    let ssp = Ssp::read(&config.ssp)?;
    let structure = &ssp.structure;
    if structure.components.is_empty() {
        return Err(MasterError::NoComponents);
    }

    let mut slaves = Vec::with_capacity(structure.components.len());
    for c in &structure.components {
        slaves.push(Slave::load(&c.name, &c.source, &ssp.files[&c.source])?);
    }
    let load_time_s = wall.elapsed().as_secs_f64();
    let names: Vec<String> = slaves.iter().map(|s| s.name.clone()).collect();
    let mut warnings = Vec::new();
    for c in &config.assume_no_feedthrough {
        if !names.contains(c) {
            return Err(MasterError::UnknownComponent {
                what: "--assume-no-feedthrough",
                component: c.clone(),
                components: names,
            });
        }
    }
    // The descriptions the wiring is ordered by: a component assumed
    // without feedthrough has its output dependencies on inputs removed.
    let mds: Vec<_> = structure
        .components
        .iter()
        .zip(&slaves)
        .map(|(c, s)| {
            if !(c.assume_no_feedthrough || config.assume_no_feedthrough.contains(&c.name)) {
                return s.md.clone();
            }
            let (md, declared) = s.md.without_feedthrough();
            let origin = if config.assume_no_feedthrough.contains(&c.name) {
                "--assume-no-feedthrough"
            } else {
                "the package's AssumeNoFeedthrough annotation"
            };
            warnings.push(if declared > 0 {
                format!(
                    "{}: outputs taken as independent of its inputs at a communication point \
                     ({origin}), although its ModelStructure gives {declared} output(s) a \
                     dependency on inputs",
                    c.name
                )
            } else {
                format!(
                    "{}: {origin} given, but its ModelStructure already declares no feedthrough",
                    c.name
                )
            });
            md
        })
        .collect();
    let md_refs: Vec<_> = mds.iter().collect();
    let links = graph::resolve(&names, &md_refs, &structure.connections)?;
    let order: Vec<usize> = match config.scheme {
        Scheme::GaussSeidel => graph::gauss_seidel_order(&links, &names, &md_refs)?,
        Scheme::Jacobi => (0..links.len()).collect(),
    };

    // Experiment.
    let e = &structure.experiment;
    let min_of = |f: fn(&super::model::ModelDescription) -> Option<f64>| {
        mds.iter().filter_map(f).reduce(f64::min)
    };
    let start = config.start.or(e.start_time).unwrap_or(0.0);
    let stop = config
        .stop
        .or(e.stop_time)
        .or_else(|| min_of(|m| m.default_stop))
        .ok_or(TimeGridError::NoStopTime)?;
    let h = config
        .step
        .or(e.step_size)
        .or_else(|| min_of(|m| m.default_step))
        .ok_or(TimeGridError::NoStepSize)?;
    let n = step_count(start, stop, h)?;
    let last = stop - time_at(start, stop, h, n, n - 1);
    if (last - h).abs() > 1e-9 * h {
        for s in slaves.iter().filter(|s| !s.md.can_handle_variable_step) {
            warnings.push(format!(
                "{}: last step shortened to {last} s although the FMU does not declare \
                 canHandleVariableCommunicationStepSize",
                s.name
            ));
        }
    }

    // Start values: the SSP's bindings, then --set.
    let mut starts: Vec<(String, String, String)> = structure
        .parameter_values
        .iter()
        .map(|p| (p.component.clone(), p.variable.clone(), p.value.clone()))
        .collect();
    starts.extend(
        config
            .set
            .iter()
            .map(|s| (s.component.clone(), s.variable.clone(), s.value.clone())),
    );
    for (c, _, _) in &starts {
        if !names.contains(c) {
            return Err(MasterError::UnknownComponent {
                what: "start value for",
                component: c.clone(),
                components: names,
            });
        }
    }
    for s in slaves.iter_mut() {
        s.setup_experiment(start, stop)?;
        for (c, var, value) in &starts {
            if *c == s.name {
                s.set_start(var, value, start)?;
            }
        }
        s.enter_initialization(start)?;
    }
    // Initial exchange, in Initialization Mode: every connected value once,
    // in feedthrough order, so that each input holds its source's initial
    // value (e.g. a changed initial state reaches the controller) before
    // any component leaves Initialization Mode.
    let init_order = match config.scheme {
        Scheme::GaussSeidel => order.clone(),
        Scheme::Jacobi => {
            graph::gauss_seidel_order(&links, &names, &md_refs).unwrap_or_else(|_| {
                warnings.push(
                    "initial exchange in SSD order: the feedthrough graph has an algebraic loop"
                        .into(),
                );
                (0..links.len()).collect()
            })
        }
    };
    for &j in &init_order {
        let v = read_link(&mut slaves, &links[j], start)?;
        write_link(&mut slaves, &links[j], v, start)?;
    }
    for s in slaves.iter_mut() {
        s.exit_initialization(start)?;
    }

    // The table.
    let mut columns = vec!["time".to_string()];
    let mut col_of: HashMap<Port, usize> = HashMap::new();
    let mut recorded = Vec::with_capacity(slaves.len());
    for (ci, s) in slaves.iter().enumerate() {
        let mut r = Recorded {
            real_vrs: Vec::new(),
            real_cols: Columns::default(),
            int_vrs: Vec::new(),
            int_cols: Vec::new(),
            bool_vrs: Vec::new(),
            bool_cols: Vec::new(),
            real_buf: Vec::new(),
            int_buf: Vec::new(),
        };
        for (vi, v) in s.md.variables.iter().enumerate() {
            if v.causality != Some(Causality::Output) {
                continue;
            }
            let col = columns.len();
            match v.var_type {
                VarType::Real => {
                    r.real_vrs.push(v.value_reference);
                    r.real_cols.push(col);
                }
                VarType::Integer => {
                    r.int_vrs.push(v.value_reference);
                    r.int_cols.push(col);
                }
                VarType::Boolean => {
                    r.bool_vrs.push(v.value_reference);
                    r.bool_cols.push(col);
                }
                VarType::String => continue,
            }
            col_of.insert(
                Port {
                    component: ci,
                    variable: vi,
                },
                columns.len(),
            );
            columns.push(format!("{}.{}", s.name, v.name));
        }
        recorded.push(r);
    }
    let ncol = columns.len();
    // The table, every row written in the loop (zeroed memory: no pass
    // over it before the loop).
    let mut data = vec![0.0; ncol * (n + 1)];

    let bar = (config.progress && std::io::stderr().is_terminal()).then(|| {
        let pb = indicatif::ProgressBar::new(n as u64);
        pb.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} steps  t = {msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        pb
    });

    // Gauss–Seidel: the links in feedthrough order, in transfers. Jacobi:
    // each link's source column of the row, then per destination component
    // one fmi2SetReal of its Real inputs (other types link by link).
    let source_col: Vec<usize> = links.iter().map(|l| col_of[&l.from]).collect();
    // The inputs each component's recorded Real outputs depend on, by its
    // own ModelStructure (an --assume-no-feedthrough orders the exchange
    // but does not make a value read before an input was set a record of
    // the point).
    let fed: Vec<HashSet<usize>> = slaves
        .iter()
        .map(|s| {
            s.md.variables
                .iter()
                .enumerate()
                .filter(|(_, v)| {
                    v.causality == Some(Causality::Output) && v.var_type == VarType::Real
                })
                .flat_map(|(i, _)| s.md.feedthrough_inputs(i))
                .collect()
        })
        .collect();
    let mut gauss_seidel = transfers(&links, &order, &source_col, &fed);
    let mut fresh = vec![false; slaves.len()];
    let mut jacobi_real: Vec<JacobiInputs> = Vec::new();
    let mut jacobi_other: Vec<usize> = Vec::new();
    for (j, l) in links.iter().enumerate() {
        if l.var_type != VarType::Real {
            jacobi_other.push(j);
            continue;
        }
        let to = l.to.component;
        match jacobi_real.iter_mut().find(|g| g.to == to) {
            Some(g) => {
                g.vrs.push(l.to_vr);
                g.cols.push(source_col[j]);
                g.buf.push(0.0);
            }
            None => jacobi_real.push(JacobiInputs {
                to,
                vrs: vec![l.to_vr],
                cols: vec![source_col[j]],
                buf: vec![0.0],
            }),
        }
    }

    let mut wiring = Wiring {
        scheme: config.scheme,
        links: &links,
        source_col: &source_col,
        recorded: &mut recorded,
        gauss_seidel: &mut gauss_seidel,
        fresh: &mut fresh,
        jacobi_real: &mut jacobi_real,
        jacobi_other: &jacobi_other,
    };
    let grid = Grid { start, stop, h, n };
    let loop_started = Instant::now();
    wiring.communicate(&mut slaves, grid, &mut data, ncol, bar.as_ref())?;
    if let Some(pb) = bar {
        pb.finish_and_clear();
    }
    let loop_time_s = loop_started.elapsed().as_secs_f64();
    for s in slaves.iter_mut() {
        s.terminate(stop)?;
    }
    // What the components warned of (fmi2Warning returns), after what the
    // master itself found.
    for s in slaves.iter_mut() {
        let name = s.name.clone();
        warnings.extend(
            s.take_warnings()
                .into_iter()
                .map(|w| format!("{name}: {w}")),
        );
    }

    let components = structure
        .components
        .iter()
        .zip(&slaves)
        .map(|(c, s)| ComponentInfo {
            name: c.name.clone(),
            source: c.source.clone(),
            model_name: s.md.model_name.clone(),
            guid: s.md.guid.clone(),
        })
        .collect();
    drop(slaves);
    Ok(RunResult {
        columns,
        data,
        scheme: config.scheme,
        start,
        stop,
        step: h,
        steps: n,
        components,
        connection_order: order.iter().map(|&j| links[j].label.clone()).collect(),
        warnings,
        wall_time_s: wall.elapsed().as_secs_f64(),
        loop_time_s,
        load_time_s,
    })
}

#[cfg(test)]
mod tests {
    use super::Columns;

    #[test]
    fn consecutive_columns_are_found_and_gaps_refused() {
        let first = |cols: &[usize]| Columns::of(cols).first();
        assert_eq!(first(&[4, 5, 6]), Some(4));
        assert_eq!(first(&[7]), Some(7));
        assert_eq!(first(&[]), None);
        assert_eq!(first(&[1, 2, 4]), None);
        assert_eq!(first(&[3, 2]), None);
        assert_eq!(first(&[2, 2]), None);
    }

    /// Runs are cut where a column does not follow the one before; a
    /// buffer goes to those columns and comes back from them.
    #[test]
    fn columns_scatter_a_buffer_to_their_runs_and_gather_it_back() {
        let cols = [1, 2, 3, 6, 5, 9, 10];
        let c = Columns::of(&cols);
        assert_eq!(c.runs, vec![(1, 3), (6, 1), (5, 1), (9, 2)]);
        let buf: Vec<f64> = (0..cols.len()).map(|i| i as f64 + 0.5).collect();
        let mut row = vec![-1.0; 12];
        c.scatter(&buf, &mut row);
        for (i, &col) in cols.iter().enumerate() {
            assert_eq!(row[col], buf[i]);
        }
        let untouched = [0, 4, 7, 8, 11];
        assert!(untouched.iter().all(|&k| row[k] == -1.0));
        let mut back = vec![0.0; cols.len()];
        c.gather(&row, &mut back);
        assert_eq!(back, buf);
    }
}
