//! `aerostat` command line.

mod info;
mod validate;

use aerostat_master::system::{OptionError, RunOption};
use aerostat_master::{run_with_summary, Algorithm, InitOrder, InitPattern, RunOptions};
use anyhow::Result;
use clap::{CommandFactory, Parser, Subcommand};
use std::path::PathBuf;
use std::time::Instant;

/// `aerostat study run` exits with this code when any case failed (its results are still written).
const EXIT_CASES_FAILED: i32 = aerostat_master::study::cli::EXIT_CASES_FAILED;
/// `aerostat validate` exits with this code when it has findings.
const EXIT_FINDINGS: i32 = 2;

#[derive(Parser)]
#[command(
    name = "aerostat",
    version = concat!(env!("CARGO_PKG_VERSION"), " (commit ", env!("AEROSTAT_COMMIT"), ")"),
    about = "Co-simulation master for the solar-aerostat FMUs (FMI 2.0 CS, SSP 1.0)",
    after_help = "Exit status: 0 success, 1 error, 2 `validate` found problems, 3 `study run` had failed cases."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a system (.ssd with FMUs in --fmu-dir, or .ssp) and write a CSV of all outputs.
    Run {
        /// System to run: an SSP archive (.ssp) or a system structure description (.ssd).
        system: PathBuf,
        /// End time in seconds (default: the system's DefaultExperiment stopTime).
        #[arg(long)]
        stop: Option<f64>,
        /// Start time in seconds (default: the system's DefaultExperiment startTime, else 0).
        #[arg(long)]
        start: Option<f64>,
        /// Communication (macro) step in seconds.
        #[arg(long, default_value_t = 0.01)]
        step: f64,
        /// Master algorithm: gauss-seidel (sequential, uses each output as soon as it is computed)
        /// or jacobi (every component from the previous step's outputs).
        #[arg(long, default_value = "gauss-seidel")]
        algorithm: Algorithm,
        /// Folder holding the FMUs an .ssd names (by file name); unused for an .ssp.
        #[arg(long, default_value = "target/fmu")]
        fmu_dir: PathBuf,
        /// CSV file written with time and every output, one row per recorded step.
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
        /// Print min/max/final of every output at the end; with a path, also write it as markdown
        /// (default: no summary).
        #[arg(long, num_args = 0..=1, default_missing_value = "")]
        summary: Option<String>,
        /// Measure each component's step time and print the table at the end.
        #[arg(long)]
        profile: bool,
        /// Run even when the run takes more macro steps than the stated bound.
        #[arg(long)]
        force: bool,
        /// Initialization pattern: iterate (propagate the connected values until they no longer
        /// change), once (one sweep, each component's inputs set once from its producers' outputs)
        /// or none (every input at its start value until the first step).
        #[arg(long, default_value = "iterate")]
        init: InitPattern,
        /// Component order of the initialization sweeps: graph (producers first), declared (as in
        /// the SSD) or reverse (the graph order reversed: consumers before producers).
        #[arg(long, default_value = "graph")]
        init_order: InitOrder,
        /// Scenario file (TOML, `[[event]]` tables; README "Scenarios"): inputs and tunable
        /// parameters set or overridden at a time or when a condition holds. The events fired
        /// are printed and written to OUTPUT with the extension `.events.csv` (default: no
        /// events).
        #[arg(long)]
        scenario: Option<PathBuf>,
    },
    /// Plot columns of a CSV (e.g. a run's results) as a line chart, PNG or SVG.
    Plot {
        /// CSV file with a header row (e.g. the output of `aerostat run`).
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
        /// Chart title (default: none).
        #[arg(long, default_value = "")]
        title: String,
        /// Label of the x axis (default: the --x column's name).
        #[arg(long)]
        xlabel: Option<String>,
        /// Label of the y axis (default: none).
        #[arg(long, default_value = "")]
        ylabel: String,
        /// Legend names, one per --y (default: the column names).
        #[arg(long = "label")]
        labels: Vec<String>,
        /// Image written: .png or .svg, by its extension.
        #[arg(long, short)]
        output: PathBuf,
    },
    /// Measure master overhead: steps a system without recording and prints ns per FMU step.
    Bench {
        /// System to step: an .ssp or an .ssd (FMUs in --fmu-dir).
        system: PathBuf,
        /// Communication (macro) step in seconds.
        #[arg(long, default_value_t = 0.01)]
        step: f64,
        /// Number of macro steps per round.
        #[arg(long, default_value_t = 200_000)]
        steps: u64,
        /// Master algorithm: gauss-seidel or jacobi.
        #[arg(long, default_value = "gauss-seidel")]
        algorithm: Algorithm,
        /// Folder holding the FMUs an .ssd names (by file name).
        #[arg(long, default_value = "target/fmu")]
        fmu_dir: PathBuf,
        /// Alternating rounds of the master and the bare loop; the best of each is reported.
        #[arg(long, default_value_t = 5)]
        rounds: usize,
    },
    /// Describe an .fmu (variables, default experiment, platforms), an .ssp/.ssd (components,
    /// connections, parameter bindings) or a study file (.toml: factors, cases, metrics).
    Info {
        /// The file described: .fmu, .ssp, .ssd or a study file (.toml).
        file: PathBuf,
        /// Folder holding the FMUs an .ssd names (default: as `aerostat study run` finds them:
        /// $AEROSTAT_FMU_DIR, else target/fmu); only used to list an .ssd's FMU files.
        #[arg(long)]
        fmu_dir: Option<PathBuf>,
    },
    /// Run the checks the master applies before a run, and list every problem found; exits with
    /// status 2 when there is any.
    Validate {
        /// The file checked: .fmu, .ssp, .ssd or a study file (.toml).
        file: PathBuf,
        /// Folder holding the FMUs an .ssd names (default: $AEROSTAT_FMU_DIR, else target/fmu).
        #[arg(long)]
        fmu_dir: Option<PathBuf>,
    },
    /// Print a shell completion script on stdout, e.g. `aerostat completions bash > ~/.local/share/bash-completion/completions/aerostat`.
    Completions {
        /// Shell the script is for.
        shell: clap_complete::Shell,
    },
    /// Sweeps, Monte Carlo and searches described by a study file (see `aerostat study --help`).
    Study(aerostat_master::study::cli::StudyArgs),
}

fn main() {
    match real_main() {
        Ok(0) => {}
        Ok(code) => std::process::exit(code),
        Err(e) => {
            eprintln!("aerostat: error: {}", with_flags(&e));
            std::process::exit(1);
        }
    }
}

/// `{e:#}` (the causes joined by ": ") with the run options an error names spelled as this
/// command's flags.
fn with_flags(e: &anyhow::Error) -> String {
    let flag = |o: RunOption| {
        match o {
            RunOption::Step => "--step",
            RunOption::Threads => "--threads",
            RunOption::OutputInterval => "--output-interval",
            RunOption::Force => "--force",
            RunOption::Sets => "--set",
            RunOption::Algorithm => "--algorithm",
        }
        .to_string()
    };
    e.chain()
        .map(|c| c.downcast_ref::<OptionError>().map_or_else(|| c.to_string(), |o| o.render(flag)))
        .collect::<Vec<_>>()
        .join(": ")
}

/// Runs the command; `Ok` carries the exit status.
fn real_main() -> Result<i32> {
    aerostat_master::cleanup::install_signal_handlers();
    match Cli::parse().command {
        Command::Study(args) => {
            let outcome = aerostat_master::study::cli::main(args)?;
            Ok(if outcome.failed_cases > 0 { EXIT_CASES_FAILED } else { 0 })
        }
        Command::Info { file, fmu_dir } => {
            print!("{}", info::describe(&file, fmu_dir.as_deref())?);
            Ok(0)
        }
        Command::Validate { file, fmu_dir } => {
            let findings = validate::check(&file, fmu_dir.as_deref());
            if findings.is_empty() {
                println!("{}: no problems found", file.display());
                Ok(0)
            } else {
                println!("{}: {} problem(s):", file.display(), findings.len());
                for f in &findings {
                    println!("  - {f}");
                }
                Ok(EXIT_FINDINGS)
            }
        }
        Command::Completions { shell } => {
            clap_complete::generate(shell, &mut Cli::command(), "aerostat", &mut std::io::stdout());
            Ok(0)
        }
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
            init,
            init_order,
            scenario,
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
                init,
                init_order,
                events: match &scenario {
                    Some(p) => cosim_study::scenario::load(p)?,
                    None => Vec::new(),
                },
                ..Default::default()
            };
            let t0 = Instant::now();
            let (sim, stats) = run_with_summary(&system, &opts, Some(&output), true)?;
            if scenario.is_some() {
                let path = output.with_extension("events.csv");
                let mut text = String::from("time,step,event,action,variable,value\n");
                for f in sim.execution.fired_events() {
                    let value = f.value.as_deref().unwrap_or("");
                    eprintln!(
                        "aerostat: event `{}` fired at t = {} s (before step {}): {} {} {value}",
                        f.name,
                        f.time,
                        f.step,
                        f.action.as_str(),
                        f.variable
                    );
                    let quote = |s: &str| format!("\"{}\"", s.replace('"', "\"\""));
                    text.push_str(&format!(
                        "{:?},{},{},{},{},{}\n",
                        f.time,
                        f.step,
                        quote(&f.name),
                        f.action.as_str(),
                        f.variable,
                        quote(value)
                    ));
                }
                std::fs::write(&path, text).map_err(|e| anyhow::anyhow!("writing {}: {e}", path.display()))?;
                eprintln!("aerostat: wrote {}", path.display());
            }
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
            Ok(0)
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
            Ok(0)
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
            Ok(0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Cli;
    use clap::CommandFactory;

    /// Every argument of every subcommand, as `path: argument`, that has no help text.
    fn undocumented(cmd: &clap::Command, path: &str, out: &mut Vec<String>) {
        let path = format!("{path} {}", cmd.get_name());
        for a in cmd.get_arguments() {
            let id = a.get_id().as_str();
            if matches!(id, "help" | "version") {
                continue;
            }
            let help = a.get_help().map(|h| h.to_string()).unwrap_or_default();
            if help.trim().is_empty() {
                out.push(format!("{path}: {id}"));
            }
            // An optional value without a default clap can show must say what happens without it.
            let optional_value = a.get_action().takes_values()
                && !a.is_required_set()
                && !a.is_positional()
                && a.get_default_values().is_empty()
                && !matches!(a.get_action(), clap::ArgAction::Append);
            if optional_value && !help.contains("default") {
                out.push(format!("{path}: {id} (optional, its help does not say the default)"));
            }
        }
        for s in cmd.get_subcommands() {
            if s.get_about().is_none() && s.get_name() != "help" {
                out.push(format!("{path} {}: no about", s.get_name()));
            }
            undocumented(s, &path, out);
        }
    }

    #[test]
    fn every_argument_of_every_subcommand_has_help() {
        let cmd = Cli::command();
        cmd.clone().debug_assert();
        let mut missing = Vec::new();
        undocumented(&cmd, "", &mut missing);
        assert!(missing.is_empty(), "arguments without help:\n{}", missing.join("\n"));
    }

    /// The walk sees the whole tree (so an empty `missing` above means something).
    #[test]
    fn the_walk_reaches_nested_study_arguments() {
        let cmd = Cli::command();
        let study = cmd.find_subcommand("study").expect("study");
        let run = study.find_subcommand("run").expect("study run");
        assert!(run.get_arguments().any(|a| a.get_id() == "dask"));
        let plot = study.find_subcommand("plot").expect("study plot");
        assert!(plot.get_arguments().any(|a| a.get_id() == "bins"));
    }
}
