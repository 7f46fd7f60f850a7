//! The two loops `uaav bench` compares for `fmi_overhead_ratio`, each run
//! once: the communication loop of an SSP package through the master
//! (`Wiring::communicate` in `uaav::master::run`, Gauss–Seidel) and the
//! monolithic loop of as many steps (`uaav::bench::monolithic_loop`).
//!
//! Written for `tools/instructions`, which runs it under callgrind and
//! counts the instructions of each loop by those names: a measure of the
//! FMI layer that does not move with the machine's speed.
//!
//! `cargo run --release --example loops -- [PACKAGE.ssp]` (default
//! target/fmu/UaavClosedLoop.ssp) prints the steps and both loop times.

use uaav::master::{self, RunConfig, Scheme};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let ssp = args
        .next()
        .unwrap_or_else(|| "target/fmu/UaavClosedLoop.ssp".to_string());
    if let Some(extra) = args.next() {
        return Err(format!("unexpected argument {extra}; usage: loops [PACKAGE.ssp]").into());
    }
    let mut run = RunConfig::new(&ssp);
    run.scheme = Scheme::GaussSeidel;
    run.progress = false;
    let result = master::run(&run)?;
    let mono = uaav::bench::monolithic_loop_s(result.steps, result.step)?;
    println!(
        "{} steps of {} s: FMI loop {:.4} s, monolithic loop {mono:.4} s",
        result.steps, result.step, result.loop_time_s
    );
    Ok(())
}
