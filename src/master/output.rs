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
/// The layout is that of `format!("{x}")` for 1e-5 ≤ |x| < 1e16 and zero,
/// and of `format!("{x:e}")` otherwise; the digits are core::fmt's except
/// in exact ties (see [`write_number`]).
pub fn format_number(x: f64) -> String {
    let mut s = String::new();
    write_number(&mut s, x);
    s
}

/// Appends [`format_number`]'s text of `x` to `s` (no allocation of its own).
///
/// The digits come from `zmij`: the shortest digit string that reads back
/// as `x`, the closest to `x` when several are as short, and when two are
/// exactly as close the one ending in an even digit (as Python's `repr`
/// chooses; core::fmt rounds such a tie up: `1690060720831323.25`, which
/// needs 17 digits, is `…323.2` here and `…323.3` in core::fmt). They are
/// laid out as core::fmt lays them out: positional (`1`, `0.001`,
/// `1000000000000000`) or `d.ddde−E`.
fn write_number(s: &mut String, x: f64) {
    if x.is_nan() {
        s.push_str("nan");
        return;
    }
    if x.is_infinite() {
        s.push_str(if x > 0.0 { "inf" } else { "-inf" });
        return;
    }
    if x == 0.0 {
        s.push_str(if x.is_sign_negative() { "-0" } else { "0" });
        return;
    }
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format_finite(x);
    let positional = (1e-5..1e16).contains(&x.abs());
    // zmij lays out a decimal exponent of −5 to 15 positionally too, with a
    // ".0" on integers that core::fmt leaves out; only just below 1e16 can
    // the shortest digits round up to the exponent 16.
    if positional && (x.abs() < 9e15 || !text.contains('e')) {
        s.push_str(text.strip_suffix(".0").unwrap_or(text));
        return;
    }
    let (digits, exp) = decimal_digits(text.as_bytes());
    if x < 0.0 {
        s.push('-');
    }
    let digits = std::str::from_utf8(digits.as_slice()).unwrap_or_default();
    let n = digits.len() as i32;
    if !positional {
        s.push_str(&digits[..1]);
        if n > 1 {
            s.push('.');
            s.push_str(&digits[1..]);
        }
        let _ = write!(s, "e{exp}");
    } else if exp < 0 {
        s.push_str("0.");
        for _ in 0..(-exp - 1) {
            s.push('0');
        }
        s.push_str(digits);
    } else if n <= exp + 1 {
        s.push_str(digits);
        for _ in 0..(exp + 1 - n) {
            s.push('0');
        }
    } else {
        let point = (exp + 1) as usize;
        s.push_str(&digits[..point]);
        s.push('.');
        s.push_str(&digits[point..]);
    }
}

/// The significant digits d₁d₂…dₙ (d₁ ≠ 0, dₙ ≠ 0) and the decimal exponent
/// E of a positive or negative number printed as `[-]ddd[.ddd][e[±]EE]`,
/// with |x| = d₁.d₂…dₙ × 10^E.
fn decimal_digits(text: &[u8]) -> (Digits, i32) {
    let mut digits = Digits::default();
    let mut exp_text = 0i32;
    let mut point: Option<i32> = None;
    let mut seen = 0i32; // digits read, leading zeros included
    let mut first: Option<i32> = None; // index of the first non-zero digit
    let mut i = 0;
    while i < text.len() {
        match text[i] {
            b'-' => {}
            b'.' => point = Some(seen),
            b'e' | b'E' => {
                let (neg, rest) = match text.get(i + 1) {
                    Some(b'-') => (true, &text[i + 2..]),
                    Some(b'+') => (false, &text[i + 2..]),
                    _ => (false, &text[i + 1..]),
                };
                let v = rest.iter().fold(0i32, |a, &c| a * 10 + i32::from(c - b'0'));
                exp_text = if neg { -v } else { v };
                break;
            }
            c => {
                if c != b'0' || first.is_some() {
                    if first.is_none() {
                        first = Some(seen);
                    }
                    digits.push(c);
                }
                seen += 1;
            }
        }
        i += 1;
    }
    digits.trim_zeros();
    let point = point.unwrap_or(seen);
    // The first significant digit stands at position `first`; the point
    // after position `point − 1`: 10^(point − first − 1).
    (digits, exp_text + point - first.unwrap_or(0) - 1)
}

/// Up to 32 ASCII digits on the stack (a shortest f64 has at most 17).
#[derive(Default)]
struct Digits {
    buf: [u8; 32],
    len: usize,
}

impl Digits {
    fn push(&mut self, c: u8) {
        if self.len < self.buf.len() {
            self.buf[self.len] = c;
            self.len += 1;
        }
    }

    fn trim_zeros(&mut self) {
        while self.len > 1 && self.buf[self.len - 1] == b'0' {
            self.len -= 1;
        }
    }

    fn as_slice(&self) -> &[u8] {
        &self.buf[..self.len]
    }
}

/// The CSV text of the results table (header line, then one line per row).
pub fn results_csv(r: &RunResult) -> String {
    let mut out = Vec::with_capacity(16 * r.data.len() + 64 * r.columns.len());
    write_results_csv(r, &mut out).expect("writing to memory does not fail");
    String::from_utf8(out).expect("the table's text is ASCII")
}

/// Writes the CSV text of [`results_csv`] to `w` a line at a time, so that
/// writing a file needs no buffer the size of the file (a 2 MB table would
/// be 500 fresh pages of memory, each a page fault, for a process that
/// lasts 45 ms).
pub fn write_results_csv(r: &RunResult, w: &mut impl std::io::Write) -> std::io::Result<()> {
    let mut line = r.columns.join(",");
    line.push('\n');
    w.write_all(line.as_bytes())?;
    for k in 0..r.rows() {
        line.clear();
        for (j, v) in r.row(k).iter().enumerate() {
            if j > 0 {
                line.push(',');
            }
            write_number(&mut line, *v);
        }
        line.push('\n');
        w.write_all(line.as_bytes())?;
    }
    Ok(())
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
        "load_time_s": r.load_time_s,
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
    let file = std::fs::File::create(&csv).map_err(|e| io(&csv, e))?;
    let mut w = std::io::BufWriter::with_capacity(1 << 16, file);
    write_results_csv(r, &mut w)
        .and_then(|()| std::io::Write::flush(&mut w))
        .map_err(|e| io(&csv, e))?;
    let summary = dir.join("summary.json");
    let text = serde_json::to_string_pretty(&summary_json(r, ssp)).map_err(MasterError::Json)?;
    std::fs::write(&summary, text + "\n").map_err(|e| io(&summary, e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::format_number;

    /// The text core::fmt gives: what results.csv held before `zmij`.
    fn reference(x: f64) -> String {
        if x.is_nan() {
            "nan".into()
        } else if x.is_infinite() {
            (if x > 0.0 { "inf" } else { "-inf" }).into()
        } else if x != 0.0 && (x.abs() >= 1e16 || x.abs() < 1e-5) {
            format!("{x:e}")
        } else {
            format!("{x}")
        }
    }

    #[test]
    fn numbers_read_as_core_fmt_prints_them() {
        let special = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.5,
            1e-5,
            9.999_999_999_999_999e-6,
            1e16,
            9_999_999_999_999_998.0,
            1e15,
            123_456.789,
            1e-300,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            1.0 / 3.0,
            2.5e-3,
            100.0,
            0.001,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for x in special {
            assert_eq!(format_number(x), reference(x), "{x:?}");
        }
    }

    /// `ours` is core::fmt's text, or differs from it only in an exact tie
    /// between two shortest strings: same length, both read back as `x`,
    /// the last digits one apart, ours even.
    fn same_or_even_tie(x: f64, ours: &str, core: &str) -> bool {
        if ours == core {
            return true;
        }
        let (a, b) = (ours.as_bytes(), core.as_bytes());
        let last = |t: &[u8]| {
            let mantissa = t.iter().position(|&c| c == b'e').unwrap_or(t.len());
            (mantissa, t[mantissa - 1])
        };
        let ((ma, da), (mb, db)) = (last(a), last(b));
        a.len() == b.len()
            && ma == mb
            && a[..ma - 1] == b[..mb - 1]
            && a[ma..] == b[mb..]
            && da.abs_diff(db) == 1
            && (da - b'0').is_multiple_of(2)
            && ours.parse::<f64>().map(f64::to_bits) == Ok(x.to_bits())
            && core.parse::<f64>().map(f64::to_bits) == Ok(x.to_bits())
    }

    #[test]
    fn random_doubles_read_as_core_fmt_prints_them_but_ties_go_to_even() {
        // Every bit pattern class: uniform bits (all exponents, subnormals,
        // NaNs), and values of the magnitudes a results table holds.
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut ties = 0;
        for i in 0..400_000 {
            let bits = next();
            let x = if i % 2 == 0 {
                f64::from_bits(bits)
            } else {
                let unit = (bits >> 11) as f64 / (1u64 << 53) as f64;
                (unit - 0.5) * 10f64.powi((bits % 24) as i32 - 12)
            };
            let (ours, core) = (format_number(x), reference(x));
            if ours != core {
                ties += 1;
            }
            assert!(
                same_or_even_tie(x, &ours, &core),
                "{x:?} ({bits:#x}): {ours} against core::fmt's {core}"
            );
        }
        // Ties are rare: they need an exact half-way 17-digit value.
        assert!(ties < 400, "{ties} of 400000 differ from core::fmt");
    }

    #[test]
    fn the_tie_goes_to_the_even_digit() {
        let x = f64::from_bits(0x4318_0467_b3a7_ed6d); // 1690060720831323.25 exactly
        assert_eq!(format_number(x), "1690060720831323.2");
        assert_eq!(format!("{x}"), "1690060720831323.3");
    }
}
