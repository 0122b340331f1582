//! `aerostat study …` subcommands.

use super::runner::{run_study, serve, Dask, Embedded, Executor, RunStudy};
use super::spec::StudySpec;
use anyhow::Result;
use clap::{Args, Subcommand};
use std::path::PathBuf;

/// `aerostat study run` exits with this status when any case of the results table failed (every
/// result, failed or not, is still written).
pub const EXIT_CASES_FAILED: i32 = 3;

/// What a study subcommand leaves for the exit status.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StudyOutcome {
    /// Failed cases in the results table (`study run`); 0 for the other subcommands.
    pub failed_cases: usize,
}

#[derive(Args, Debug)]
pub struct StudyArgs {
    #[command(subcommand)]
    pub command: StudyCommand,
}

#[derive(Subcommand, Debug)]
pub enum StudyCommand {
    /// Run a study file: every case, results appended to DIR/cases.csv as they finish.
    /// Exits with status 3 when any case failed (every result is still written).
    Run {
        /// Study file (TOML): system, factors, metrics (see README, Studies).
        study: PathBuf,
        /// Results folder DIR (default: `results/studies/<study name>`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads running cases on this machine (ignored with --dask).
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Run only the cases missing from DIR or failed there.
        #[arg(long)]
        resume: bool,
        /// Start over in a DIR that already holds results.
        #[arg(long)]
        force: bool,
        /// Run the cases on a Dask cluster: the scheduler's address, e.g. tcp://127.0.0.1:8786
        /// (default: run on this machine). Needs a Python with `dask.distributed` ($AEROSTAT_PYTHON,
        /// default python3) and the `aerostat` Python package importable on every worker.
        #[arg(long)]
        dask: Option<String>,
        /// Stop after this many cases (default: run all; the rest stay for --resume).
        #[arg(long)]
        max_cases: Option<usize>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// List the cases of a study (CSV on stdout) without running them.
    Cases {
        /// Study file (TOML).
        study: PathBuf,
    },
    /// Worker process: read cases as JSON lines on stdin, write outcomes on stdout.
    Serve {
        /// Study file (TOML) whose cases are run.
        study: PathBuf,
        /// Use this system file instead of the study's (a copy shipped to the worker; default:
        /// the study's `system.path`).
        #[arg(long)]
        system: Option<PathBuf>,
    },
    /// Plot a study's results table.
    Plot(super::plot::PlotArgs),
    /// Write one self-contained HTML page of a results folder: the cases' factors and metrics in a
    /// sortable table, the study's figures as inline SVG, the failed cases with their errors.
    Report {
        /// Results folder of a finished study (holding results.csv, manifest.json, study.toml).
        dir: PathBuf,
        /// Where to write the page [default: DIR/report.html].
        #[arg(long, short)]
        output: Option<PathBuf>,
    },
}

pub fn main(args: StudyArgs) -> Result<StudyOutcome> {
    match args.command {
        StudyCommand::Run { study, out, jobs, resume, force, dask, max_cases, quiet } => {
            let spec = StudySpec::from_file(&study)?;
            let out = out.unwrap_or_else(|| PathBuf::from("results").join("studies").join(&spec.name));
            let mut exec: Box<dyn Executor> = match &dask {
                Some(addr) => Box::new(Dask::connect(&spec, addr)?),
                None => Box::new(Embedded::new(&spec, jobs, spec.timeseries.as_ref().map(|_| out.join("timeseries")))?),
            };
            let how = RunStudy { out: out.clone(), resume, force, progress: !quiet, max_cases, keep_rows: false };
            let r = run_study(&spec, exec.as_mut(), &how)?;
            drop(exec);
            eprintln!("{}", summary(&spec, &r));
            eprintln!("aerostat: wrote {}", out.join(super::results::TABLE).display());
            if r.table.failed > 0 {
                eprintln!(
                    "aerostat: {} of {} cases failed (see the error column); exit status {EXIT_CASES_FAILED}",
                    r.table.failed, r.table.cases
                );
            }
            Ok(StudyOutcome { failed_cases: r.table.failed })
        }
        StudyCommand::Cases { study } => {
            let spec = StudySpec::from_file(&study)?;
            let cases = super::generate(&spec)?;
            let mut w = csv::Writer::from_writer(std::io::stdout());
            let mut h = vec!["case".to_string(), "seed".to_string()];
            h.extend(spec.factors.iter().map(|f| f.name.clone()));
            w.write_record(&h)?;
            for c in cases {
                let mut r = vec![c.id.to_string(), c.seed.to_string()];
                r.extend(c.values.iter().map(|&x| super::results::fmt(x)));
                w.write_record(&r)?;
            }
            w.flush()?;
            Ok(StudyOutcome::default())
        }
        StudyCommand::Serve { study, system } => {
            let mut spec = StudySpec::from_file(&study)?;
            if let Some(system) = system {
                spec.system.path = std::path::absolute(system)?;
            }
            serve(&spec)?;
            Ok(StudyOutcome::default())
        }
        StudyCommand::Plot(a) => {
            super::plot::main(a)?;
            Ok(StudyOutcome::default())
        }
        StudyCommand::Report { dir, output } => {
            let path = super::report::write_report(&dir, output.as_deref())?;
            eprintln!("aerostat: wrote {}", path.display());
            Ok(StudyOutcome::default())
        }
    }
}

/// Cases run/failed, wall time and its split, and min / mean / max of each metric.
pub fn summary(spec: &StudySpec, r: &super::StudyReport) -> String {
    let mut s = format!(
        "study {}: {} cases in the table ({} run now, {} from before), {} failed now; {:.2} s wall",
        spec.name, r.table.cases, r.ran, r.skipped, r.failed, r.wall_s
    );
    if r.ran > 0 {
        s.push_str(&format!(
            "\n  case time summed over workers: load {:.2} s, initialize {:.2} s, step {:.2} s",
            r.load_s, r.init_s, r.step_s
        ));
    }
    if let Some(x) = &r.search {
        s.push_str(&format!("\n  search: {x}"));
    }
    for (n, m) in spec.metric_names().iter().zip(&r.table.metrics) {
        if m.count == 0 {
            continue;
        }
        let unit = spec.metrics[n].unit();
        let (lo, mean, hi) = (m.min, m.sum / m.count as f64, m.max);
        s.push_str(&format!("\n  {n} [{unit}]: min {lo:.6e}, mean {mean:.6e}, max {hi:.6e} ({} values)", m.count));
    }
    for (case, error) in &r.table.first_failures {
        s.push_str(&format!("\n  case {case} failed: {error}"));
    }
    s
}
