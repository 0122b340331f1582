//! `annual-energy`: the year at 6 km for a Sun-tracking and a vertical-facing array (thesis 4.2,
//! Fig 4.1), every day a separate co-simulation of `examples/annual-energy.ssd`, days in parallel.
//!
//! ```sh
//! cargo xtask package
//! cargo run --release -p annual-energy -- [--threads 2] [--step 60] [--year 2026] [--days 172,355]
//! ```
//! Writes `results/annual-energy.csv`, `.md` and `-energy.png`, `-peak-power.png`, `-ratio.png`.
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use annual_energy::*;
use anyhow::{Context, Result};
use clap::Parser;

#[derive(Parser)]
#[command(
    about = "Annual energy of a Sun-tracking and a vertical-facing array at 6 km (Greenhalgh 2017, 4.2, Fig 4.1)"
)]
struct Cli {
    /// System: .ssd (FMUs from --fmu-dir) or .ssp
    #[arg(long)]
    system: Option<PathBuf>,
    /// Directory of the .fmu files (default $CARGO_TARGET_DIR/fmu, else target/fmu)
    #[arg(long)]
    fmu_dir: Option<PathBuf>,
    /// Output directory
    #[arg(long, default_value = "results")]
    out_dir: PathBuf,
    /// File-name stem of the outputs
    #[arg(long, default_value = "annual-energy")]
    name: String,
    /// Communication step (s)
    #[arg(long, default_value_t = 60.0)]
    step: f64,
    /// Year (UTC days)
    #[arg(long, default_value_t = 2026)]
    year: i32,
    /// Threads (days run in parallel); default: available parallelism
    #[arg(long)]
    threads: Option<usize>,
    /// Only these days of the year (comma-separated, 1-based), e.g. 80,172,266,355
    #[arg(long, value_delimiter = ',')]
    days: Vec<usize>,
    /// Extra Component.variable=value settings for every day (e.g. Vertical.diffuse_model=1)
    #[arg(long = "set")]
    sets: Vec<String>,
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let fmu_dir = cli.fmu_dir.unwrap_or_else(|| match std::env::var_os("CARGO_TARGET_DIR") {
        Some(t) => PathBuf::from(t).join("fmu"),
        None => root.join("target/fmu"),
    });
    let system = cli.system.unwrap_or_else(|| root.join("examples/annual-energy.ssd"));
    let threads = cli.threads.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    let all = dates_of_year(cli.year);
    let days: Vec<(usize, Date)> = if cli.days.is_empty() {
        all.iter().enumerate().map(|(i, &d)| (i + 1, d)).collect()
    } else {
        cli.days.iter().map(|&n| Ok((n, date_of_day(cli.year, n)?))).collect::<Result<_>>()?
    };
    let mut study = Study::new(&system, &fmu_dir, cli.step);
    study.extra_sets = cli.sets;
    eprintln!("annual-energy: {} days of {} on {threads} threads ({})", days.len(), cli.year, system.display());
    let t0 = Instant::now();
    let progress = |done: usize, total: usize| {
        if done.is_multiple_of(30) || done == total {
            eprint!("\r  {done}/{total} days");
            let _ = std::io::stderr().flush();
        }
    };
    let results = run_days_parallel(&study, &days, threads, &progress)?;
    let wall = t0.elapsed().as_secs_f64();
    eprintln!();
    std::fs::create_dir_all(&cli.out_dir).with_context(|| format!("creating {}", cli.out_dir.display()))?;
    let csv_path = cli.out_dir.join(format!("{}.csv", cli.name));
    std::fs::write(&csv_path, csv(&results))?;
    let shown = system.strip_prefix(&root).unwrap_or(&system).to_path_buf();
    let md = markdown(&results, &RunInfo { system: &shown, step: cli.step, threads, wall_s: wall });
    let md_path = cli.out_dir.join(format!("{}.md", cli.name));
    std::fs::write(&md_path, &md)?;
    let pngs = plots(&results, &cli.out_dir, &cli.name)?;
    print!("{md}");
    println!(
        "\nwrote {} {} {}",
        csv_path.display(),
        md_path.display(),
        pngs.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(" ")
    );
    println!("wall time {wall:.2} s ({} days, {threads} threads, step {} s)", results.len(), cli.step);
    let s = |c: &std::sync::atomic::AtomicU64| c.load(std::sync::atomic::Ordering::Relaxed) as f64 * 1e-9;
    println!(
        "CPU time over the threads: loading {:.2} s, initialisation {:.2} s, stepping and recording {:.2} s",
        s(&LOAD_NS),
        s(&INIT_NS),
        s(&STEP_NS)
    );
    Ok(())
}
