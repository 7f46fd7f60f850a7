//! `uaav run` on a system that is not the UAAV: the fixture FMUs of
//! tests/fixtures (a sine source and first-order lags with direct
//! feedthrough), checked against their closed-form and exact discrete
//! solutions for both coupling schemes, plus `--set`, failures, an
//! algebraic loop and the output files.

mod master_common;

use std::f64::consts::PI;
use std::time::Instant;

use master_common::{chain_package, fixtures, package, scratch, uaav_run, write_file, Kind, Table};
use uaav::master::ssp::{self, Connection, Experiment, SspFmu, SystemStructure};
use uaav::master::{RunConfig, Scheme};

const H: f64 = 1e-3;
const N: usize = 1000;
const OMEGA: f64 = 2.0 * PI;

/// t_k exactly as the master computes it.
fn t(k: usize) -> f64 {
    if k >= N {
        1.0
    } else {
        k as f64 * H
    }
}

/// Exact discrete solution of the chain src -> lag1 -> lag2 (time
/// constants t1, t2, feedthrough d = 1) with inputs held over each step:
/// rows of (src.y, lag1.x, lag1.y, lag2.x, lag2.y). With `jacobi`, every
/// input is set from outputs read before the inputs of t_k were set.
fn expected(t1: f64, t2: f64, jacobi: bool) -> Vec<[f64; 5]> {
    let (mut x1, mut x2) = (0.0_f64, 0.0_f64);
    let (mut u1, mut u2) = (0.0_f64, 0.0_f64); // inputs (start values 0)
    let mut rows = Vec::new();
    for k in 0..=N {
        let u = (OMEGA * t(k)).sin();
        let row = if jacobi {
            let row = [u, x1, x1 + u1, x2, x2 + u2];
            u1 = u;
            u2 = row[2];
            row
        } else {
            u1 = u;
            u2 = x1 + u1;
            [u, x1, u2, x2, x2 + u2]
        };
        rows.push(row);
        if k < N {
            let dt = t(k + 1) - t(k);
            x1 = u1 + (x1 - u1) * (-dt / t1).exp();
            x2 = u2 + (x2 - u2) * (-dt / t2).exp();
        }
    }
    rows
}

/// The continuous response of T x' = sin(wt) - x, x(0) = 0.
fn lag_of_sine(tt: f64, tc: f64) -> f64 {
    let wt = OMEGA * tc;
    ((OMEGA * tt).sin() - wt * (OMEGA * tt).cos() + wt * (-tt / tc).exp()) / (1.0 + wt * wt)
}

const COLS: [&str; 5] = ["src.y", "lag1.x", "lag1.y", "lag2.x", "lag2.y"];

fn assert_matches(table: &Table, want: &[[f64; 5]], what: &str) {
    assert_eq!(table.rows.len(), N + 1, "{what}: rows");
    for (j, name) in COLS.iter().enumerate() {
        let got = table.col(name);
        for (k, (g, w)) in got.iter().zip(want).enumerate() {
            assert!(
                (g - w[j]).abs() <= 1e-12,
                "{what}: {name} at row {k}: {g} != {}",
                w[j]
            );
        }
    }
}

#[test]
fn gauss_seidel_matches_the_exact_and_the_analytic_solution() {
    let dir = scratch("gs");
    let ssp = write_file(&dir, "chain.ssp", &chain_package());
    let started = Instant::now();
    let out = uaav_run(&ssp, &dir.join("out"), &[]);
    let wall = started.elapsed();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!(
        "uaav run (3 FMUs, 1000 steps, Gauss-Seidel): {:.3} s wall",
        wall.as_secs_f64()
    );
    let table = Table::read(&dir.join("out"));
    assert_eq!(table.col("time")[N], 1.0);
    assert_eq!(table.col("time")[500], 500.0 * H);
    // Exact discrete solution: the feedthrough output lag1.y is current
    // (x1 + u at the same t_k), whatever the SSD order.
    assert_matches(&table, &expected(0.2, 0.2, false), "gauss-seidel");
    // Continuous solution of lag1: the held input is off by at most
    // A*omega*h, and the lag does not amplify it.
    let tol = OMEGA * H;
    let worst = table
        .col("lag1.x")
        .iter()
        .enumerate()
        .map(|(k, x)| (x - lag_of_sine(t(k), 0.2)).abs())
        .fold(0.0, f64::max);
    eprintln!("max |lag1.x - analytic| = {worst:.3e} (tolerance A*omega*h = {tol:.3e})");
    assert!(worst <= tol, "{worst}");
    assert!(worst > 0.0);
}

#[test]
fn jacobi_delays_feedthrough_by_one_step() {
    let dir = scratch("jacobi");
    let ssp = write_file(&dir, "chain.ssp", &chain_package());
    let out = uaav_run(&ssp, &dir.join("out"), &["--scheme", "jacobi"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = Table::read(&dir.join("out"));
    assert_matches(&table, &expected(0.2, 0.2, true), "jacobi");
    // lag1.y - lag1.x is the input lag1 holds: the source one step ago.
    let (x, y, u) = (table.col("lag1.x"), table.col("lag1.y"), table.col("src.y"));
    for k in 1..=N {
        assert!((y[k] - x[k] - u[k - 1]).abs() < 1e-12, "row {k}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["scheme"], "jacobi");
}

/// The master exchanges every connection once in Initialization Mode, in
/// feedthrough order, so even a Jacobi run's first row sees the sources'
/// initial outputs: starting at 0.25 s, src.y = sin(π/2) = 1 reaches lag1.u
/// and lag1.y = x + u = 1 reaches lag2.u before the first step. Without that
/// exchange both inputs would still hold their start value 0 in the first
/// row (the rows of `expected`, which starts at sin(0) = 0, cannot tell).
#[test]
fn initial_exchange_reaches_every_input_before_the_first_step() {
    let dir = scratch("init-exchange");
    let ssp = write_file(&dir, "chain.ssp", &chain_package());
    let args = ["--scheme", "jacobi", "--start", "0.25", "--stop", "0.5"];
    let out = uaav_run(&ssp, &dir.join("out"), &args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = Table::read(&dir.join("out"));
    assert_eq!(table.col("time")[0], 0.25);
    assert!((table.col("src.y")[0] - 1.0).abs() < 1e-15);
    assert!(
        (table.col("lag1.y")[0] - 1.0).abs() < 1e-15,
        "lag1.u not exchanged"
    );
    assert!(
        (table.col("lag2.y")[0] - 1.0).abs() < 1e-15,
        "lag2.u not exchanged"
    );
}

#[test]
fn set_changes_a_parameter() {
    let dir = scratch("set");
    let ssp = write_file(&dir, "chain.ssp", &chain_package());
    let out = uaav_run(
        &ssp,
        &dir.join("out"),
        &["--set", "lag1.T=0.05", "--set", "lag2.T=0.5"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_matches(
        &Table::read(&dir.join("out")),
        &expected(0.05, 0.5, false),
        "--set",
    );
}

#[test]
fn stop_and_step_override_the_package_and_the_last_step_is_shortened() {
    let dir = scratch("grid");
    let ssp = write_file(&dir, "chain.ssp", &chain_package());
    let out = uaav_run(&ssp, &dir.join("out"), &["--stop", "0.25", "--step", "0.1"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let time = Table::read(&dir.join("out")).col("time");
    assert_eq!(time, [0.0, 0.1, 0.2, 0.25]);
    // 0.1 is not a binary fraction: t_k = k*h, never accumulated.
    let out = uaav_run(&ssp, &dir.join("out"), &["--stop", "0.7", "--step", "0.1"]);
    assert!(out.status.success());
    let time = Table::read(&dir.join("out")).col("time");
    assert_eq!(time.len(), 8);
    assert_eq!(time[3], 3.0 * 0.1);
    assert_eq!(time[7], 0.7);
}

#[test]
fn a_failing_step_names_component_function_and_time() {
    let dir = scratch("fail-step");
    let ssp = write_file(&dir, "chain.ssp", &chain_package());
    let out = uaav_run(&ssp, &dir.join("out"), &["--set", "lag2.faultTime=0.5"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("component lag2: fmi2DoStep at t = 0.5 s returned fmi2Error"),
        "{err}"
    );
    assert!(
        err.contains("injected step failure"),
        "FMU log attached: {err}"
    );
}

#[test]
fn a_refused_parameter_is_reported_at_initialization() {
    let dir = scratch("fail-param");
    let ssp = write_file(&dir, "chain.ssp", &chain_package());
    let out = uaav_run(&ssp, &dir.join("out"), &["--set", "lag1.T=-1"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("component lag1: fmi2ExitInitializationMode at t = 0 s returned fmi2Error"),
        "{err}"
    );
    assert!(err.contains("T: time constant -1 is not positive"), "{err}");
    // Unknown names are configuration errors, before anything runs.
    let out = uaav_run(&ssp, &dir.join("out"), &["--set", "lag9.T=1"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("lag9: no such component"));
    let out = uaav_run(&ssp, &dir.join("out"), &["--set", "lag1.nope=1"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("lag1 has no variable nope"));
    // A near miss is answered with the form that works.
    let out = uaav_run(&ssp, &dir.join("out"), &["--set", "lag1.t=0.1"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("lag1 has no variable t; did you mean --set lag1.T=0.1"),
        "{err}"
    );
}

#[test]
fn an_algebraic_loop_is_refused_by_gauss_seidel() {
    let dir = scratch("loop");
    let (_, bytes) = lag_loop();
    let ssp = write_file(&dir, "loop.ssp", &bytes);
    let out = uaav_run(&ssp, &dir.join("out"), &[]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("algebraic loop"), "{err}");
    assert!(
        err.contains("a.y -> b.u") && err.contains("b.y -> a.u"),
        "{err}"
    );
    // It names the components whose declarations close it and the ways out.
    assert!(err.contains("that a and b declare"), "{err}");
    assert!(
        err.contains("--assume-no-feedthrough COMPONENT")
            && err.contains("uaav swap --assume-no-feedthrough")
            && err.contains("--scheme jacobi"),
        "{err}"
    );
    // Jacobi breaks the loop with its delay.
    let out = uaav_run(&ssp, &dir.join("out"), &["--scheme", "jacobi"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A loop through a state (no feedthrough) is fine for Gauss-Seidel.
    let (_, bytes) = package(
        "StateLoop",
        &[("a", Kind::Lag), ("b", Kind::Lag)],
        &[
            Connection::new("a", "y", "b", "u"),
            Connection::new("b", "x", "a", "u"),
        ],
        Experiment {
            start_time: Some(0.0),
            stop_time: Some(0.1),
            step_size: Some(0.01),
        },
    );
    let ssp = write_file(&dir, "state-loop.ssp", &bytes);
    let out = uaav_run(&ssp, &dir.join("out"), &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn results_have_every_output_and_summary_is_valid_json() {
    let dir = scratch("files");
    let ssp = write_file(&dir, "chain.ssp", &chain_package());
    let out = uaav_run(&ssp, &dir.join("out"), &["--stop", "0.1"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = Table::read(&dir.join("out"));
    assert_eq!(
        table.columns,
        [
            "time",
            "lag2.x",
            "lag2.y",
            "lag2.steps",
            "lag1.x",
            "lag1.y",
            "lag1.steps",
            "src.y",
            "src.steps",
            "src.positive",
        ]
    );
    assert_eq!(table.col("src.steps")[100], 100.0);
    assert_eq!(table.col("src.positive")[1], 1.0);
    let text = std::fs::read_to_string(dir.join("out/summary.json")).unwrap();
    let s: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(s["scheme"], "gauss-seidel");
    assert_eq!(s["steps"], 100);
    assert_eq!(s["rows"], 101);
    assert_eq!(s["columns"], 10);
    assert_eq!(s["components"][2]["name"], "src");
    assert_eq!(s["components"][2]["source"], "resources/Sine.fmu");
    assert_eq!(
        s["connection_order"],
        serde_json::json!(["src.y -> lag1.u", "lag1.y -> lag2.u"])
    );
    assert!(s["wall_time_s"].as_f64().unwrap() > 0.0);
    assert_eq!(s["final"]["src.steps"], 100.0);
}

#[test]
fn library_api_returns_the_table_in_memory() {
    let dir = scratch("api");
    let ssp = write_file(&dir, "chain.ssp", &chain_package());
    let mut config = RunConfig::new(&ssp);
    config.scheme = Scheme::GaussSeidel;
    config.set = vec![
        "lag1.T=0.05".parse().unwrap(),
        "lag2.T=0.5".parse().unwrap(),
    ];
    let r = uaav::master::run(&config).expect("run");
    assert_eq!(r.rows(), N + 1);
    assert_eq!(r.steps, N);
    let want = expected(0.05, 0.5, false);
    for (j, name) in COLS.iter().enumerate() {
        let col = r.column(name).unwrap();
        assert!((col[N] - want[N][j]).abs() < 1e-12, "{name}");
    }
    // The same system twice in one process (instances are independent).
    let again = uaav::master::run(&config).expect("run again");
    assert_eq!(again.data, r.data);
    let e = uaav::master::run(&RunConfig::new(dir.join("missing.ssp"))).unwrap_err();
    assert!(e.to_string().contains("missing.ssp"), "{e}");
}

/// The loop a <-> b of two lags with direct feedthrough (y = x + d u),
/// 0 to 0.1 s, step 10 ms.
fn lag_loop() -> (SystemStructure, Vec<u8>) {
    package(
        "Loop",
        &[("a", Kind::Lag), ("b", Kind::Lag)],
        &[
            Connection::new("a", "y", "b", "u"),
            Connection::new("b", "y", "a", "u"),
        ],
        Experiment {
            start_time: Some(0.0),
            stop_time: Some(0.1),
            step_size: Some(0.01),
        },
    )
}

/// `--assume-no-feedthrough a` (or the package's annotation) orders the
/// loop as if a.y did not depend on a.u: a.y -> b.u first, then b.y (which
/// depends on b.u) -> a.u; the run warns in summary.json.
#[test]
fn assume_no_feedthrough_orders_a_declared_loop_and_warns() {
    let dir = scratch("assume");
    let (structure, bytes) = lag_loop();
    let ssp = write_file(&dir, "loop.ssp", &bytes);
    let out = uaav_run(&ssp, &dir.join("flag"), &["--assume-no-feedthrough", "a"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary = |d: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.join(d).join("summary.json")).unwrap())
            .unwrap()
    };
    let flag = summary("flag");
    assert_eq!(
        flag["connection_order"],
        serde_json::json!(["a.y -> b.u", "b.y -> a.u"])
    );
    let warnings = flag["warnings"].to_string();
    assert!(
        warnings.contains("a: outputs taken as independent of its inputs")
            && warnings.contains("--assume-no-feedthrough"),
        "{warnings}"
    );
    // The same through the package's annotation.
    let mut annotated = structure.clone();
    annotated.components[0].assume_no_feedthrough = true;
    let f = fixtures();
    let fmus = [
        SspFmu {
            component: "a",
            file_name: "Lag.fmu",
            bytes: &f.lag,
        },
        SspFmu {
            component: "b",
            file_name: "Lag.fmu",
            bytes: &f.lag,
        },
    ];
    let ssp2 = write_file(
        &dir,
        "annotated.ssp",
        &ssp::write(&annotated, &fmus).unwrap(),
    );
    let reread = ssp::Ssp::read(&ssp2).unwrap();
    assert!(reread.structure.components[0].assume_no_feedthrough);
    assert!(!reread.structure.components[1].assume_no_feedthrough);
    let out = uaav_run(&ssp2, &dir.join("annotation"), &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let annotation = summary("annotation");
    assert_eq!(annotation["connection_order"], flag["connection_order"]);
    assert!(annotation["warnings"]
        .to_string()
        .contains("AssumeNoFeedthrough annotation"));
    let a = Table::read(&dir.join("flag"));
    let b = Table::read(&dir.join("annotation"));
    assert_eq!(a.col("a.y"), b.col("a.y"));
    assert_eq!(a.col("b.y"), b.col("b.y"));
    // What is recorded is each output after every input of the point was
    // set, the assumption notwithstanding: a.y = a.x + d a.u with a.u = b.y
    // of the same row, though a.y was read before a.u was set.
    let out = uaav_run(
        &ssp,
        &dir.join("moving"),
        &[
            "--assume-no-feedthrough",
            "a",
            "--set",
            "a.x0=1",
            "--set",
            "b.x0=-2",
            "--set",
            "a.d=0.5",
            "--set",
            "b.d=0.25",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let m = Table::read(&dir.join("moving"));
    let (ax, ay, by) = (m.col("a.x"), m.col("a.y"), m.col("b.y"));
    assert!(by.iter().any(|&v| v != by[0]), "b.y does not move");
    for k in 0..ay.len() {
        assert_eq!(ay[k], ax[k] + 0.5 * by[k], "row {k}");
    }
    // An unknown component is refused.
    let out = uaav_run(&ssp, &dir.join("bad"), &["--assume-no-feedthrough", "c"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--assume-no-feedthrough c"), "{err}");
}

#[test]
fn concurrent_runs_share_one_fmu_cache_and_match_a_run_without_it() {
    let dir = scratch("fmu-cache");
    let ssp = write_file(&dir, "chain.ssp", &chain_package());
    let cache = dir.join("cache");
    let run = |out: &str, cache_value: &std::ffi::OsStr| {
        std::process::Command::new(master_common::uaav_exe())
            .args(["run", "--quiet", "--stop", "0.2", "--out"])
            .arg(dir.join(out))
            .arg(&ssp)
            .env("UAAV_FMU_CACHE", cache_value)
            .spawn()
            .expect("start uaav")
    };
    let reference = run("off", "off".as_ref()).wait().unwrap();
    assert!(reference.success());
    let children: Vec<_> = (0..4)
        .map(|i| run(&format!("cached{i}"), cache.as_os_str()))
        .collect();
    for mut c in children {
        assert!(c.wait().unwrap().success());
    }
    let want = std::fs::read(dir.join("off/results.csv")).unwrap();
    for i in 0..4 {
        let got = std::fs::read(dir.join(format!("cached{i}/results.csv"))).unwrap();
        assert!(
            got == want,
            "run {i} with the cache differs from the run without it"
        );
    }
    // One entry per FMU (Sine, Lag: the two lags share one), complete,
    // nothing half-written left.
    let mut names: Vec<String> = std::fs::read_dir(&cache)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names.len(), 2, "{names:?}");
    for n in &names {
        assert!(!n.starts_with('.'), "{names:?}");
        assert!(cache.join(n).join("binaries").is_dir());
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("cached0/summary.json")).unwrap())
            .unwrap();
    assert!(s["load_time_s"].as_f64().unwrap() > 0.0);
}

#[test]
fn an_unusable_fmu_cache_named_by_the_user_is_an_error() {
    let dir = scratch("fmu-cache-bad");
    let ssp = write_file(&dir, "chain.ssp", &chain_package());
    let file = write_file(&dir, "a-file", b"x");
    let out = std::process::Command::new(master_common::uaav_exe())
        .args(["run", "--quiet", "--out"])
        .arg(dir.join("out"))
        .arg(&ssp)
        .env("UAAV_FMU_CACHE", file.join("cache"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("a-file"), "{err}");
    assert!(!dir.join("out/results.csv").exists());
}
