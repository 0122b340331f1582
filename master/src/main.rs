//! `aerostat` command line.

use aerostat_master::{run_with_summary, Algorithm, RunOptions};
use anyhow::Result;
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Parser)]
#[command(name = "aerostat", version, about = "Co-simulation master for the solar-aerostat FMUs (FMI 2.0 CS, SSP 1.0)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a system (.ssd with FMUs in --fmu-dir, or .ssp) and write a CSV of all outputs.
    Run {
        system: PathBuf,
        #[arg(long)]
        stop: Option<f64>,
        #[arg(long)]
        start: Option<f64>,
        #[arg(long, default_value_t = 0.01)]
        step: f64,
        #[arg(long, default_value = "gauss-seidel")]
        algorithm: Algorithm,
        /// Folder holding the FMUs an .ssd names (by file name).
        #[arg(long, default_value = "target/fmu")]
        fmu_dir: PathBuf,
        #[arg(long, default_value = "results.csv")]
        output: PathBuf,
        /// Record every so many seconds (default: every step).
        #[arg(long)]
        output_interval: Option<f64>,
        /// Component.variable=value (repeatable).
        #[arg(long = "set")]
        sets: Vec<String>,
        /// Print every FMU log message (errors and warnings are always printed).
        #[arg(long)]
        verbose: bool,
        /// Communication step of one component, COMPONENT=SECONDS, a multiple of --step
        /// (multirate; repeatable).
        #[arg(long = "component-step")]
        component_steps: Vec<String>,
        /// Step components in parallel threads (Jacobi only).
        #[arg(long, default_value_t = 1)]
        threads: usize,
        /// Print min/max/final of every output at the end; with a path, also write it as markdown.
        #[arg(long, num_args = 0..=1, default_missing_value = "")]
        summary: Option<String>,
        /// Measure each component's step time and print the table at the end.
        #[arg(long)]
        profile: bool,
        /// Run even when the run takes more macro steps than the stated bound.
        #[arg(long)]
        force: bool,
    },
    /// Plot columns of a CSV (e.g. a run's results) as a line chart, PNG or SVG.
    Plot {
        csv: PathBuf,
        /// Column on the x axis.
        #[arg(long, default_value = "time")]
        x: String,
        /// Column(s) on the y axis (repeatable).
        #[arg(long = "y", required = true)]
        ys: Vec<String>,
        /// Multiply x by this (e.g. 0.000277778 to plot seconds as hours).
        #[arg(long, default_value_t = 1.0)]
        x_scale: f64,
        /// Multiply every y by this (e.g. 57.29578 for radians as degrees).
        #[arg(long, default_value_t = 1.0)]
        y_scale: f64,
        #[arg(long, default_value = "")]
        title: String,
        #[arg(long)]
        xlabel: Option<String>,
        #[arg(long, default_value = "")]
        ylabel: String,
        /// Legend names, one per --y (default: the column names).
        #[arg(long = "label")]
        labels: Vec<String>,
        #[arg(long, short)]
        output: PathBuf,
    },
    /// Measure master overhead: steps a system without recording and prints ns per FMU step.
    Bench {
        system: PathBuf,
        #[arg(long, default_value_t = 0.01)]
        step: f64,
        #[arg(long, default_value_t = 200_000)]
        steps: u64,
        #[arg(long, default_value = "gauss-seidel")]
        algorithm: Algorithm,
        #[arg(long, default_value = "target/fmu")]
        fmu_dir: PathBuf,
        /// Alternating rounds of the master and the bare loop; the best of each is reported.
        #[arg(long, default_value_t = 5)]
        rounds: usize,
    },
    /// Sweeps, Monte Carlo and searches described by a study file (see `aerostat study --help`).
    Study(aerostat_master::study::cli::StudyArgs),
}

fn main() {
    if let Err(e) = real_main() {
        eprintln!("aerostat: error: {e:#}");
        std::process::exit(1);
    }
}

fn real_main() -> Result<()> {
    aerostat_master::cleanup::install_signal_handlers();
    match Cli::parse().command {
        Command::Study(args) => aerostat_master::study::cli::main(args),
        Command::Run {
            system,
            stop,
            start,
            step,
            algorithm,
            fmu_dir,
            output,
            output_interval,
            sets,
            verbose,
            component_steps,
            threads,
            summary,
            profile,
            force,
        } => {
            let component_steps = component_steps
                .iter()
                .map(|s| {
                    let (c, h) = s
                        .split_once('=')
                        .ok_or_else(|| anyhow::anyhow!("--component-step {s}: expected COMPONENT=SECONDS"))?;
                    Ok((
                        c.trim().to_string(),
                        h.trim().parse::<f64>().map_err(|_| anyhow::anyhow!("--component-step {s}: bad number"))?,
                    ))
                })
                .collect::<Result<Vec<_>>>()?;
            let opts = RunOptions {
                start,
                stop,
                step,
                algorithm,
                sets,
                output_interval,
                fmu_dir,
                echo_fmu_log: verbose,
                component_steps,
                threads,
                profile,
                force,
                ..Default::default()
            };
            let t0 = Instant::now();
            let (sim, stats) = run_with_summary(&system, &opts, Some(&output), true)?;
            if let Some(end) = sim.execution.early_end() {
                eprintln!("aerostat: {end}");
            }
            if profile {
                eprintln!("{}", aerostat_master::simulation::profile_table(&sim.execution));
            }
            if let Some(path) = summary {
                let md = stats.markdown(&format!("{} — run summary", system.display()));
                eprintln!("{md}");
                if !path.is_empty() {
                    std::fs::write(&path, &md).map_err(|e| anyhow::anyhow!("writing the summary {path}: {e}"))?;
                    eprintln!("aerostat: wrote {path}");
                }
            }
            eprintln!(
                "aerostat: {} from t = {} to {} s in {} steps of {} s ({:?}): {:.3} s wall; wrote {}",
                system.display(),
                sim.start,
                sim.time,
                sim.execution.steps_done(),
                sim.step,
                sim.algorithm,
                t0.elapsed().as_secs_f64(),
                output.display()
            );
            Ok(())
        }
        Command::Plot { csv, x, ys, x_scale, y_scale, title, xlabel, ylabel, labels, output } => {
            let (xs, yv) = aerostat_master::plot::read_columns(&csv, &x, &ys)?;
            let mut chart = aerostat_master::plot::Chart::new(&title, xlabel.as_deref().unwrap_or(&x), &ylabel);
            for (k, y) in yv.iter().enumerate() {
                let name = labels.get(k).cloned().unwrap_or_else(|| ys[k].clone());
                chart = chart.line(&name, xs.iter().zip(y).map(|(a, b)| (a * x_scale, b * y_scale)).collect());
            }
            aerostat_master::plot::save(&chart, &output)?;
            eprintln!("aerostat: wrote {}", output.display());
            Ok(())
        }
        Command::Bench { system, step, steps, algorithm, fmu_dir, rounds } => {
            let r = aerostat_master::bench::bench(&system, step, steps, algorithm, &fmu_dir, rounds)?;
            println!("system: {}", system.display());
            println!("algorithm: {algorithm:?}, {} macro steps of {step} s, {} FMUs, best 10 000-step window of {rounds} rounds", r.steps, r.components);
            println!(
                "per FMU step, master (set inputs + doStep + get outputs): {:.0} ns (mean over the run {:.0} ns)",
                r.master_ns, r.master_mean_ns
            );
            if r.bare_ns.is_finite() {
                println!(
                    "per FMU step, bare loop making the same FMI calls: {:.0} ns (mean {:.0} ns)",
                    r.bare_ns, r.bare_mean_ns
                );
                println!(
                    "master overhead per FMU step: {:.0} ns, median of paired 1000-step windows (best windows: {:.0} ns, means: {:.0} ns)",
                    r.overhead_paired_ns,
                    r.master_ns - r.bare_ns,
                    r.master_mean_ns - r.bare_mean_ns
                );
                println!(
                    "per FMU step, bare loop with the drifting step t(k+1) - t(k): {:.0} ns (mean {:.0} ns)",
                    r.bare_drifting_ns, r.bare_drifting_mean_ns
                );
            }
            println!("recording one row of {} outputs: {:.0} ns", r.columns, r.record_ns);
            println!(
                "writing one CSV row of {} outputs: {:.0} ns (with format!(\"{{x:?}}\") and the csv crate: {:.0} ns)",
                r.columns, r.csv_row_ns, r.csv_fmt_row_ns
            );
            Ok(())
        }
    }
}
