//! The wiring of a system: connections resolved to FMU variables, and the
//! order in which a Gauss–Seidel master executes them.
//!
//! A connection `A.o → B.i` is executed by reading output `o` of `A` and
//! setting input `i` of `B`. If `o` depends algebraically on inputs of `A`
//! (direct feedthrough, declared in `<ModelStructure><Outputs>`), the
//! connections that feed those inputs must run first, so that `A` answers
//! with its output for the current inputs. That "must run first" relation
//! over the connections is the feedthrough graph; a topological order of it
//! is the Gauss–Seidel order, and a cycle in it is an algebraic loop, which
//! a non-iterative master cannot solve.
//!
//! Pure: it works on the components' [`ModelDescription`]s and the
//! connections, and calls no FMU, reads no file and writes no output (the
//! loop that executes the order is [`super::run`](mod@super::run)).

use std::collections::HashMap;

use super::model::{Causality, ModelDescription, PortError, VarType};
use super::ssp::Connection;
use super::MasterError;

/// Why a connection cannot be executed (in [`MasterError::Connection`],
/// which names the connection).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ConnectionError {
    /// An end names a component the system does not have.
    #[error("no component {0}")]
    NoComponent(String),
    /// An end is not a variable of its component with the causality the
    /// connection needs.
    #[error(transparent)]
    Port(#[from] PortError),
    /// The two ends have different types.
    #[error("{output} output to {input} input")]
    TypeMismatch {
        /// Type of the source output.
        output: VarType,
        /// Type of the destination input.
        input: VarType,
    },
    /// Both ends are Strings, which the master does not exchange.
    #[error("String connections are not supported")]
    StringConnection,
    /// Another connection already sets the destination input.
    #[error("the input is already driven by {0}")]
    AlreadyDriven(String),
}

/// A variable of a component: indices into the component list and into
/// that component's `ModelDescription::variables`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Port {
    /// Component index.
    pub component: usize,
    /// Variable index in the component's model description.
    pub variable: usize,
}

/// A resolved connection.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// The source output.
    pub from: Port,
    /// The destination input.
    pub to: Port,
    /// Value reference of the source output.
    pub from_vr: u32,
    /// Value reference of the destination input.
    pub to_vr: u32,
    /// Type of both ends.
    pub var_type: VarType,
    /// The connection as written in the SSD, for messages.
    pub label: String,
}

/// Resolves `connections` against the components' model descriptions:
/// each must join an output to an input of the same type, and each input
/// may be driven by one connection only.
pub fn resolve(
    names: &[String],
    descriptions: &[&ModelDescription],
    connections: &[Connection],
) -> Result<Vec<Link>, MasterError> {
    let index: HashMap<&str, usize> = names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), i))
        .collect();
    let mut links: Vec<Link> = Vec::with_capacity(connections.len());
    for c in connections {
        let bad = |problem: ConnectionError| MasterError::Connection {
            connection: c.clone(),
            problem: Box::new(problem),
        };
        let port = |element: &str, connector: &str, want: Causality| {
            let &ci = index
                .get(element)
                .ok_or_else(|| bad(ConnectionError::NoComponent(element.into())))?;
            let (vi, v) = descriptions[ci]
                .port(element, connector, want)
                .map_err(|e| bad(e.into()))?;
            Ok::<_, MasterError>((
                Port {
                    component: ci,
                    variable: vi,
                },
                v,
            ))
        };
        let (from, fv) = port(&c.start_element, &c.start_connector, Causality::Output)?;
        let (to, tv) = port(&c.end_element, &c.end_connector, Causality::Input)?;
        if fv.var_type != tv.var_type {
            return Err(bad(ConnectionError::TypeMismatch {
                output: fv.var_type,
                input: tv.var_type,
            }));
        }
        if fv.var_type == VarType::String {
            return Err(bad(ConnectionError::StringConnection));
        }
        if let Some(other) = links.iter().find(|l| l.to == to) {
            return Err(bad(ConnectionError::AlreadyDriven(other.label.clone())));
        }
        links.push(Link {
            from,
            to,
            from_vr: fv.value_reference,
            to_vr: tv.value_reference,
            var_type: fv.var_type,
            label: c.to_string(),
        });
    }
    Ok(links)
}

/// Gauss–Seidel order of `links`: link `j` comes after every link `i` that
/// sets an input which `j`'s source output depends on. Ties keep the SSD
/// order. A cycle is refused as an algebraic loop, naming its connections
/// and the components (of `names`) whose feedthrough closes it.
pub fn gauss_seidel_order(
    links: &[Link],
    names: &[String],
    descriptions: &[&ModelDescription],
) -> Result<Vec<usize>, MasterError> {
    let n = links.len();
    // before[j]: the links that must run before link j.
    let before: Vec<Vec<usize>> = links
        .iter()
        .map(|lj| {
            let md = descriptions[lj.from.component];
            let inputs = md.feedthrough_inputs(lj.from.variable);
            (0..n)
                .filter(|&i| {
                    links[i].to.component == lj.from.component
                        && inputs.contains(&links[i].to.variable)
                })
                .collect()
        })
        .collect();
    let mut done = vec![false; n];
    let mut order = Vec::with_capacity(n);
    while order.len() < n {
        let next = (0..n).find(|&j| !done[j] && before[j].iter().all(|&i| done[i]));
        match next {
            Some(j) => {
                done[j] = true;
                order.push(j);
            }
            None => {
                let cycle = find_cycle(&before, &done);
                // The components whose outputs on the cycle feed through, in
                // SSD order.
                let components: Vec<String> = names
                    .iter()
                    .enumerate()
                    .filter(|&(c, _)| cycle.iter().any(|&k| links[k].from.component == c))
                    .map(|(_, name)| name.clone())
                    .collect();
                return Err(MasterError::AlgebraicLoop {
                    links: cycle.iter().map(|&k| links[k].label.clone()).collect(),
                    components,
                });
            }
        }
    }
    Ok(order)
}

/// One cycle among the links not yet ordered, as link indices in
/// execution-dependency order.
fn find_cycle(before: &[Vec<usize>], done: &[bool]) -> Vec<usize> {
    // Every remaining link has a remaining predecessor: walk predecessors
    // until a link repeats.
    let start = (0..before.len()).find(|&j| !done[j]).unwrap_or(0);
    let mut path = vec![start];
    let mut j = start;
    while let Some(&p) = before[j].iter().find(|&&i| !done[i]) {
        if let Some(pos) = path.iter().position(|&k| k == p) {
            let mut cycle: Vec<usize> = path[pos..].to_vec();
            cycle.reverse();
            return cycle;
        }
        path.push(p);
        j = p;
    }
    path
}
