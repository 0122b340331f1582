//! `aerostat run` without the command line: runs a system file and writes its CSV through the
//! same library call (`cosim_ssp::run`), with none of the CLI's dependencies (plots, studies), so
//! that it cross-builds quickly. The test command builds it for aarch64-linux and runs it under
//! qemu-user on the aarch64-linux FMI 3.0 binaries (tests/python/test_fmi3.py).
//!
//!     run_ssd SYSTEM FMU_DIR START STOP STEP OUTPUT_INTERVAL OUTPUT.csv

use cosim_core::system::RunOptions;
use std::path::PathBuf;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() != 7 {
        eprintln!("usage: run_ssd SYSTEM FMU_DIR START STOP STEP OUTPUT_INTERVAL OUTPUT.csv");
        std::process::exit(2);
    }
    let number = |i: usize, name: &str| -> f64 {
        args[i].parse().unwrap_or_else(|_| {
            eprintln!("{name}: `{}` is not a number", args[i]);
            std::process::exit(2)
        })
    };
    let opts = RunOptions {
        start: Some(number(2, "START")),
        stop: Some(number(3, "STOP")),
        step: number(4, "STEP"),
        output_interval: Some(number(5, "OUTPUT_INTERVAL")),
        fmu_dir: PathBuf::from(&args[1]),
        ..Default::default()
    };
    if let Err(e) = cosim_ssp::run(&PathBuf::from(&args[0]), &opts, Some(&PathBuf::from(&args[6])), false) {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}
