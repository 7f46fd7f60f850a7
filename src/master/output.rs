//! Files of a run: `results.csv` (a `time` column, then one column per
//! output `component.variable`, one row per communication point) and
//! `summary.json` (what ran, the grid, the components, the connection
//! order, wall time and the final value of every column).
//!
//! Only the formatting and writing of a finished [`RunResult`]: nothing
//! here runs an FMU or reads the package.

use std::fmt::Write as _;
use std::path::Path;

use serde_json::json;

use super::run::RunResult;
use super::MasterError;

/// A number as CSV text: shortest round-trip decimal, exponent form for
/// very large or small magnitudes, `nan`/`inf`/`-inf` for non-finite values.
pub fn format_number(x: f64) -> String {
    let mut s = String::new();
    write_number(&mut s, x);
    s
}

/// Appends [`format_number`]'s text of `x` to `s` (no allocation of its own).
fn write_number(s: &mut String, x: f64) {
    if x.is_nan() {
        s.push_str("nan");
    } else if x.is_infinite() {
        s.push_str(if x > 0.0 { "inf" } else { "-inf" });
    } else if x != 0.0 && (x.abs() >= 1e16 || x.abs() < 1e-5) {
        let _ = write!(s, "{x:e}");
    } else {
        let _ = write!(s, "{x}");
    }
}

/// The CSV text of the results table (header line, then one line per row).
pub fn results_csv(r: &RunResult) -> String {
    let mut s = String::with_capacity(16 * r.data.len() + 64 * r.columns.len());
    s.push_str(&r.columns.join(","));
    s.push('\n');
    for k in 0..r.rows() {
        for (j, v) in r.row(k).iter().enumerate() {
            if j > 0 {
                s.push(',');
            }
            write_number(&mut s, *v);
        }
        s.push('\n');
    }
    s
}

/// The summary of a run as JSON.
pub fn summary_json(r: &RunResult, ssp: &Path) -> serde_json::Value {
    let last = r.rows().checked_sub(1).map(|k| r.row(k));
    let final_values: serde_json::Map<String, serde_json::Value> = r
        .columns
        .iter()
        .enumerate()
        .map(|(j, c)| (c.clone(), json!(last.map(|row| row[j]))))
        .collect();
    json!({
        "ssp": ssp.display().to_string(),
        "scheme": r.scheme.as_str(),
        "start_time": r.start,
        "stop_time": r.stop,
        "step_size": r.step,
        "steps": r.steps,
        "rows": r.rows(),
        "columns": r.columns.len(),
        "components": r.components.iter().map(|c| json!({
            "name": c.name,
            "source": c.source,
            "model_name": c.model_name,
            "guid": c.guid,
        })).collect::<Vec<_>>(),
        "connection_order": r.connection_order,
        "warnings": r.warnings,
        "wall_time_s": r.wall_time_s,
        "loop_time_s": r.loop_time_s,
        "final": final_values,
    })
}

/// Writes `results.csv` and `summary.json` into `dir` (created if missing).
pub fn write(r: &RunResult, ssp: &Path, dir: &Path) -> Result<(), MasterError> {
    let io = |p: &Path, source| MasterError::Io {
        path: p.into(),
        source,
    };
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let csv = dir.join("results.csv");
    std::fs::write(&csv, results_csv(r)).map_err(|e| io(&csv, e))?;
    let summary = dir.join("summary.json");
    let text = serde_json::to_string_pretty(&summary_json(r, ssp)).map_err(MasterError::Json)?;
    std::fs::write(&summary, text + "\n").map_err(|e| io(&summary, e))?;
    Ok(())
}
