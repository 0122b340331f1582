//! `aerostat study …` subcommands.

use super::runner::{run_study, serve, Dask, Embedded, Executor, RunStudy};
use super::spec::StudySpec;
use anyhow::Result;
use clap::{Args, Subcommand};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct StudyArgs {
    #[command(subcommand)]
    pub command: StudyCommand,
}

#[derive(Subcommand, Debug)]
pub enum StudyCommand {
    /// Run a study file: every case, results appended to DIR/cases.csv as they finish.
    Run {
        study: PathBuf,
        /// Results folder (default: `results/studies/<study name>`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads (embedded executor).
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Run only the cases missing from DIR or failed there.
        #[arg(long)]
        resume: bool,
        /// Start over in a DIR that already holds results.
        #[arg(long)]
        force: bool,
        /// Run the cases on a Dask cluster (scheduler address, e.g. tcp://127.0.0.1:8786).
        #[arg(long)]
        dask: Option<String>,
        /// Stop after this many cases (the rest stay for --resume).
        #[arg(long)]
        max_cases: Option<usize>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// List the cases of a study (CSV on stdout) without running them.
    Cases { study: PathBuf },
    /// Worker process: read cases as JSON lines on stdin, write outcomes on stdout.
    Serve {
        study: PathBuf,
        /// Use this system file instead of the study's (a copy shipped to the worker).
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

pub fn main(args: StudyArgs) -> Result<()> {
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
                eprintln!("aerostat: {} of {} cases failed (see the error column)", r.table.failed, r.table.cases);
            }
            Ok(())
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
            Ok(())
        }
        StudyCommand::Serve { study, system } => {
            let mut spec = StudySpec::from_file(&study)?;
            if let Some(system) = system {
                spec.system.path = std::path::absolute(system)?;
            }
            serve(&spec)
        }
        StudyCommand::Plot(a) => super::plot::main(a),
        StudyCommand::Report { dir, output } => {
            let path = super::report::write_report(&dir, output.as_deref())?;
            eprintln!("aerostat: wrote {}", path.display());
            Ok(())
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
