//! The annual-energy study of Greenhalgh (2017) §4.2, Fig 4.1: for every day of a year, the
//! peak power and daily energy of a Sun-tracking and of a vertical-facing spherical-cap array at
//! 6 km, from the coupled system `examples/annual-energy.ssd` (Atmosphere → Tracking, Vertical).
//!
//! [`run_day`] runs one day as a separate [`Simulation`] of the system (0…86400 s after 00:00 UTC
//! of the day, the date set through `RunOptions::sets` on the Atmosphere's `start_year/month/day`).
//! The study itself runs each stretch of consecutive requested days within a month as one
//! continuous simulation ([`run_stretch`]: the FMUs are loaded and initialised once per stretch
//! instead of once per day, the Atmosphere's clear-sky table built once), reading each day's
//! figures off the records between its midnights; a day's figures then differ from [`run_day`]'s
//! only by rounding (the Sun computed from another epoch, the energy as a difference of the
//! running `energy` output; tested to 1e-9). [`run_days_parallel`] runs the stretches on
//! `std::thread`s taking the next one from a shared counter; results are put back in calendar
//! order. A day's figures do not depend on which thread ran it or in which order (tested bit for
//! bit against [`run_days_sequential`]).
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use aerostat_master::{Algorithm, RunOptions, Simulation};
use anyhow::{anyhow, bail, Context, Result};

/// A calendar date (proleptic Gregorian).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Date {
    pub year: i32,
    pub month: u32,
    pub day: u32,
}

impl std::fmt::Display for Date {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:04}-{:02}-{:02}", self.year, self.month, self.day)
    }
}

/// The Gregorian leap-year rule, the study runner's (one definition in the workspace).
pub use aerostat_master::study::cases::is_leap;

pub fn days_in_month(year: i32, month: u32) -> u32 {
    match month {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if is_leap(year) => 29,
        2 => 28,
        _ => panic!("month {month}"),
    }
}

/// Every date of `year` in order (index 0 = 1 January = day of year 1).
pub fn dates_of_year(year: i32) -> Vec<Date> {
    (1..=12).flat_map(|m| (1..=days_in_month(year, m)).map(move |d| Date { year, month: m, day: d })).collect()
}

/// The date of day-of-year `n` (1-based) of `year`.
pub fn date_of_day(year: i32, n: usize) -> Result<Date> {
    dates_of_year(year).get(n.wrapping_sub(1)).copied().ok_or_else(|| anyhow!("day {n} not in {year}"))
}

/// One array's figures for one day.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArrayDay {
    /// Largest recorded `total_power` (W).
    pub peak_power_w: f64,
    /// Time of the peak (s after 00:00 UTC).
    pub peak_time_s: f64,
    /// The FMU's `energy` output at the end of the day (J): the trapezium rule over the steps.
    pub energy_j: f64,
}

/// Both arrays on one day.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DayResult {
    /// Day of the year, 1-based.
    pub day_of_year: usize,
    pub date: Date,
    pub tracking: ArrayDay,
    pub vertical: ArrayDay,
    /// Highest Sun of the day (rad), from the recorded `Atmosphere.sun_elevation`.
    pub max_sun_elevation: f64,
}

/// What to run.
#[derive(Clone, Debug)]
pub struct Study {
    /// The system (`examples/annual-energy.ssd` or its packaged `.ssp`).
    pub system: PathBuf,
    /// Where the `.fmu` files named by an `.ssd` are.
    pub fmu_dir: PathBuf,
    /// Communication step (s).
    pub step: f64,
    /// Extra `Component.variable=value` settings applied to every day (after the date).
    pub extra_sets: Vec<String>,
}

impl Study {
    pub fn new(system: impl Into<PathBuf>, fmu_dir: impl Into<PathBuf>, step: f64) -> Self {
        Study { system: system.into(), fmu_dir: fmu_dir.into(), step, extra_sets: Vec::new() }
    }

    fn options(&self, date: Date) -> RunOptions {
        self.options_for_days(date, 1)
    }

    /// Options for `days` consecutive days from 00:00 UTC of `date`.
    fn options_for_days(&self, date: Date, days: usize) -> RunOptions {
        let mut sets = vec![
            format!("Atmosphere.start_year={}", date.year),
            format!("Atmosphere.start_month={}", date.month),
            format!("Atmosphere.start_day={}", date.day),
            "Atmosphere.start_hour=0".to_string(),
            "Atmosphere.start_minute=0".to_string(),
            "Atmosphere.start_second=0".to_string(),
        ];
        sets.extend(self.extra_sets.iter().cloned());
        RunOptions {
            start: Some(0.0),
            stop: Some(DAY_S * days as f64),
            step: self.step,
            algorithm: Algorithm::GaussSeidel,
            sets,
            fmu_dir: self.fmu_dir.clone(),
            ..Default::default()
        }
    }
}

/// Column index (in a recorded row, `row[0]` being the time) of output `name`.
pub fn column(sim: &Simulation, name: &str) -> Result<usize> {
    sim.columns
        .iter()
        .position(|c| c == name)
        .map(|i| i + 1)
        .ok_or_else(|| anyhow!("no output {name} in the system (outputs: {})", sim.columns.join(", ")))
}

/// Runs one day of the study.
pub fn run_day(study: &Study, day_of_year: usize, date: Date) -> Result<DayResult> {
    let opts = study.options(date);
    let ctx = || format!("{} on {date}", study.system.display());
    let mut sim = Simulation::load(&study.system, &opts).with_context(ctx)?;
    let el = column(&sim, "Atmosphere.sun_elevation")?;
    let cols = [
        (column(&sim, "Tracking.total_power")?, column(&sim, "Tracking.energy")?),
        (column(&sim, "Vertical.total_power")?, column(&sim, "Vertical.energy")?),
    ];
    sim.initialize().with_context(ctx)?;
    let mut best = [ArrayDay { peak_power_w: f64::NEG_INFINITY, peak_time_s: 0.0, energy_j: 0.0 }; 2];
    let mut max_el = f64::NEG_INFINITY;
    let mut row = Vec::new();
    loop {
        sim.record(&mut row).with_context(ctx)?;
        let t = row[0];
        for (b, &(p, e)) in best.iter_mut().zip(&cols) {
            if row[p] > b.peak_power_w {
                b.peak_power_w = row[p];
                b.peak_time_s = t;
            }
            b.energy_j = row[e];
        }
        max_el = max_el.max(row[el]);
        if !sim.step().with_context(ctx)? {
            break;
        }
    }
    sim.terminate().with_context(ctx)?;
    if (sim.time - 86400.0).abs() > 1e-6 {
        bail!("{}: the day ended at t = {} s, not 86400 s", ctx(), sim.time);
    }
    Ok(DayResult { day_of_year, date, tracking: best[0], vertical: best[1], max_sun_elevation: max_el })
}

const DAY_S: f64 = 86400.0;

/// CPU time (ns, summed over threads) spent in [`run_stretch`]: loading the system (unpacking and
/// instantiating the FMUs, parameters), initialising it, and stepping and recording. The thread's
/// CPU time from /proc/thread-self/schedstat (Linux), else its wall time.
pub static LOAD_NS: AtomicU64 = AtomicU64::new(0);
pub static INIT_NS: AtomicU64 = AtomicU64::new(0);
pub static STEP_NS: AtomicU64 = AtomicU64::new(0);

fn thread_time_ns() -> u64 {
    static START: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse().ok()))
        .unwrap_or_else(|| START.get_or_init(Instant::now).elapsed().as_nanos() as u64)
}

fn add_elapsed(counter: &AtomicU64, since: u64) -> u64 {
    let now = thread_time_ns();
    counter.fetch_add(now.saturating_sub(since), Ordering::Relaxed);
    now
}

/// Runs consecutive days (`days[k + 1]` the day after `days[k]`) as one simulation from 00:00 UTC
/// of the first to 24:00 UTC of the last. Each day's figures come from the rows recorded from its
/// midnight to the next (both included, as in [`run_day`]); its energy is the difference of the
/// running `energy` outputs at the two.
pub fn run_stretch(study: &Study, days: &[(usize, Date)]) -> Result<Vec<DayResult>> {
    let Some(&(_, first)) = days.first() else { return Ok(Vec::new()) };
    let per_day = DAY_S / study.step;
    if days.len() > 1 && per_day != per_day.round() {
        // midnights between recorded rows: one simulation per day
        return days.iter().map(|&(n, d)| run_day(study, n, d)).collect();
    }
    let opts = study.options_for_days(first, days.len());
    let ctx = || format!("{} from {first} for {} days", study.system.display(), days.len());
    let t0 = thread_time_ns();
    let mut sim = Simulation::load(&study.system, &opts).with_context(ctx)?;
    let t0 = add_elapsed(&LOAD_NS, t0);
    let el = column(&sim, "Atmosphere.sun_elevation")?;
    let cols = [
        (column(&sim, "Tracking.total_power")?, column(&sim, "Tracking.energy")?),
        (column(&sim, "Vertical.total_power")?, column(&sim, "Vertical.energy")?),
    ];
    sim.initialize().with_context(ctx)?;
    let t0 = add_elapsed(&INIT_NS, t0);
    let fresh = || [ArrayDay { peak_power_w: f64::NEG_INFINITY, peak_time_s: 0.0, energy_j: 0.0 }; 2];
    let mut out = Vec::with_capacity(days.len());
    let (mut best, mut energy0, mut max_el) = (fresh(), [0.0; 2], f64::NEG_INFINITY);
    let mut k = 0; // the day being read
    let mut row = Vec::new();
    loop {
        sim.record(&mut row).with_context(ctx)?;
        let t = row[0];
        let midnight = DAY_S * (k + 1) as f64;
        // the row at a midnight ends day k and starts day k + 1
        for pass in 0..2 {
            let t_day = t - DAY_S * k as f64;
            for (j, (b, &(p, e))) in best.iter_mut().zip(&cols).enumerate() {
                if row[p] > b.peak_power_w {
                    b.peak_power_w = row[p];
                    b.peak_time_s = t_day;
                }
                b.energy_j = row[e] - energy0[j];
            }
            max_el = max_el.max(row[el]);
            if pass == 1 || (t - midnight).abs() > 1e-6 {
                break;
            }
            let (n, date) = days[k];
            out.push(DayResult {
                day_of_year: n,
                date,
                tracking: best[0],
                vertical: best[1],
                max_sun_elevation: max_el,
            });
            k += 1;
            if k == days.len() {
                break;
            }
            (best, max_el) = (fresh(), f64::NEG_INFINITY);
            energy0 = [row[cols[0].1], row[cols[1].1]];
        }
        if k == days.len() || !sim.step().with_context(ctx)? {
            break;
        }
    }
    sim.terminate().with_context(ctx)?;
    add_elapsed(&STEP_NS, t0);
    if out.len() != days.len() {
        bail!("{}: the run ended at t = {} s, not {} s", ctx(), sim.time, DAY_S * days.len() as f64);
    }
    Ok(out)
}

/// Splits `days` into stretches of consecutive days within one month (index ranges).
pub fn stretches(days: &[(usize, Date)]) -> Vec<std::ops::Range<usize>> {
    let mut out: Vec<std::ops::Range<usize>> = Vec::new();
    for (i, &(n, d)) in days.iter().enumerate() {
        match out.last_mut() {
            Some(r) if days[i - 1].0 + 1 == n && days[i - 1].1.month == d.month && days[i - 1].1.year == d.year => {
                r.end = i + 1
            }
            _ => out.push(i..i + 1),
        }
    }
    out
}

/// Runs the given `(day_of_year, date)`s one stretch after another.
pub fn run_days_sequential(study: &Study, days: &[(usize, Date)]) -> Result<Vec<DayResult>> {
    let mut out = Vec::with_capacity(days.len());
    for r in stretches(days) {
        out.extend(run_stretch(study, &days[r])?);
    }
    Ok(out)
}

/// Runs the given days on `threads` threads (each takes the next stretch of consecutive days
/// not yet started, see [`stretches`]), returning the results in the order of `days`. `progress`
/// is called after each finished stretch with the number of days done so far.
pub fn run_days_parallel(
    study: &Study,
    days: &[(usize, Date)],
    threads: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<DayResult>> {
    let parts = stretches(days);
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<Vec<DayResult>>>>> = Mutex::new((0..parts.len()).map(|_| None).collect());
    let failed = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|s| {
        for _ in 0..threads.max(1).min(parts.len().max(1)) {
            s.spawn(|| loop {
                if failed.load(Ordering::Relaxed) {
                    break;
                }
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= parts.len() {
                    break;
                }
                let r = run_stretch(study, &days[parts[i].clone()]);
                if r.is_err() {
                    failed.store(true, Ordering::Relaxed);
                }
                let n = parts[i].len();
                results.lock().expect("results lock")[i] = Some(r);
                progress(done.fetch_add(n, Ordering::Relaxed) + n, days.len());
            });
        }
    });
    let results = results.into_inner().expect("results lock");
    let mut out = Vec::with_capacity(days.len());
    for (r, range) in results.into_iter().zip(&parts) {
        match r {
            Some(r) => out.extend(r?),
            None => {
                let (n, d) = days[range.start];
                bail!("days from {n} ({d}) not run: another stretch failed")
            }
        }
    }
    Ok(out)
}

/// Annual (or period) totals and extremes.
#[derive(Clone, Debug)]
pub struct Totals {
    pub days: usize,
    pub tracking_energy_j: f64,
    pub vertical_energy_j: f64,
    /// Days (indices into the results) of the largest/smallest daily energy of each array and of
    /// the largest/smallest ratio tracking/vertical.
    pub tracking_best: usize,
    pub tracking_worst: usize,
    pub vertical_best: usize,
    pub vertical_worst: usize,
    pub ratio_max: usize,
    pub ratio_min: usize,
    pub tracking_peak: usize,
    pub vertical_peak: usize,
}

fn arg_by(r: &[DayResult], f: impl Fn(&DayResult) -> f64, largest: bool) -> usize {
    let mut best = 0;
    for i in 1..r.len() {
        let (a, b) = (f(&r[i]), f(&r[best]));
        if (largest && a > b) || (!largest && a < b) {
            best = i;
        }
    }
    best
}

pub fn ratio(d: &DayResult) -> f64 {
    d.tracking.energy_j / d.vertical.energy_j
}

pub fn totals(r: &[DayResult]) -> Totals {
    Totals {
        days: r.len(),
        tracking_energy_j: r.iter().map(|d| d.tracking.energy_j).sum(),
        vertical_energy_j: r.iter().map(|d| d.vertical.energy_j).sum(),
        tracking_best: arg_by(r, |d| d.tracking.energy_j, true),
        tracking_worst: arg_by(r, |d| d.tracking.energy_j, false),
        vertical_best: arg_by(r, |d| d.vertical.energy_j, true),
        vertical_worst: arg_by(r, |d| d.vertical.energy_j, false),
        ratio_max: arg_by(r, ratio, true),
        ratio_min: arg_by(r, ratio, false),
        tracking_peak: arg_by(r, |d| d.tracking.peak_power_w, true),
        vertical_peak: arg_by(r, |d| d.vertical.peak_power_w, true),
    }
}

const KWH: f64 = 3.6e6;
const MWH: f64 = 3.6e9;

/// The per-day CSV.
pub fn csv(r: &[DayResult]) -> String {
    let mut s = String::from(
        "day,date,max_sun_elevation_deg,tracking_peak_power_kw,tracking_peak_time_h,tracking_energy_kwh,\
         vertical_peak_power_kw,vertical_peak_time_h,vertical_energy_kwh,energy_ratio\n",
    );
    for d in r {
        s.push_str(&format!(
            "{},{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{:.6}\n",
            d.day_of_year,
            d.date,
            d.max_sun_elevation.to_degrees(),
            d.tracking.peak_power_w / 1e3,
            d.tracking.peak_time_s / 3600.0,
            d.tracking.energy_j / KWH,
            d.vertical.peak_power_w / 1e3,
            d.vertical.peak_time_s / 3600.0,
            d.vertical.energy_j / KWH,
            ratio(d),
        ));
    }
    s
}

/// Context of a run for the summary.
pub struct RunInfo<'a> {
    pub system: &'a Path,
    pub step: f64,
    pub threads: usize,
    pub wall_s: f64,
}

/// The markdown summary.
pub fn markdown(r: &[DayResult], info: &RunInfo) -> String {
    let t = totals(r);
    let year = r.first().map(|d| d.date.year).unwrap_or(0);
    let line = |label: &str, i: usize| {
        let d = &r[i];
        format!(
            "| {label} | {} (day {}) | {:.0} | {:.0} | {:.3} | {:.1} | {:.1} | {:.1} |\n",
            d.date,
            d.day_of_year,
            d.tracking.energy_j / KWH,
            d.vertical.energy_j / KWH,
            ratio(d),
            d.tracking.peak_power_w / 1e3,
            d.vertical.peak_power_w / 1e3,
            d.max_sun_elevation.to_degrees()
        )
    };
    let mut s = format!(
        "# Annual energy, Sun-tracking against vertical-facing array (thesis 4.2, Fig 4.1)\n\n\
         {} days of {year} (UTC days), `{}`: Atmosphere (clear sky, 6 km, 50.93° N 1.40° W, albedo 0.2) → two\n\
         spherical-cap arrays (r = 32.5 m, a = 60°, η0 = 0.152 at 298.15 K, diffuse model as printed): **Tracking**\n\
         (perfect Sun tracking, `axis_mode = 1`) and **Vertical** (axis fixed at the zenith, `axis_mode = 2`,\n\
         β_s = solar zenith angle, β_g = π). Step {} s, Gauss-Seidel; daily energy = the SolarArray `energy`\n\
         output at 24:00 UTC (trapezium rule); peak = largest recorded `total_power`. Computed, nothing fitted:\n\
         the thesis' annual figures are withheld.\n\n\
         | | Tracking | Vertical | ratio tracking/vertical |\n|---|---|---|---|\n\
         | {} | **{:.1} MWh** | **{:.1} MWh** | **{:.4}** (+{:.1} %) |\n\
         | mean daily energy | {:.0} kWh | {:.0} kWh | |\n\
         | largest peak power | {:.1} kW ({}) | {:.1} kW ({}) | |\n\n\
         | day | date | tracking (kWh) | vertical (kWh) | ratio | tracking peak (kW) | vertical peak (kW) | max Sun elevation (°) |\n\
         |---|---|---|---|---|---|---|---|\n",
        t.days,
        info.system.display(),
        info.step,
        if t.days == dates_of_year(year).len() { "annual energy".to_string() } else { format!("total energy over the {} days", t.days) },
        t.tracking_energy_j / MWH,
        t.vertical_energy_j / MWH,
        t.tracking_energy_j / t.vertical_energy_j,
        100.0 * (t.tracking_energy_j / t.vertical_energy_j - 1.0),
        t.tracking_energy_j / t.days as f64 / KWH,
        t.vertical_energy_j / t.days as f64 / KWH,
        r[t.tracking_peak].tracking.peak_power_w / 1e3,
        r[t.tracking_peak].date,
        r[t.vertical_peak].vertical.peak_power_w / 1e3,
        r[t.vertical_peak].date,
    );
    s.push_str(&line("best tracking day", t.tracking_best));
    s.push_str(&line("worst tracking day", t.tracking_worst));
    s.push_str(&line("best vertical day", t.vertical_best));
    s.push_str(&line("worst vertical day", t.vertical_worst));
    s.push_str(&line("largest ratio", t.ratio_max));
    s.push_str(&line("smallest ratio", t.ratio_min));
    s.push_str(
        "\nThesis 4.2: Fig 4.1 compares \"an array on an aerostat that tracks the Sun and an array on an aerostat that\n\
         always faces vertical\" — ballast on the opposite side and free bearings at the tether make the array\n\
         \"naturally point vertically\", i.e. its axis at the zenith — both the Chapter 3 spherical cap at 6 km. The\n\
         thesis' annual energies, their increase and the cost ratio are withheld; its Fig 4.1 axes span 150–500 kW\n\
         (peak) and 0–7 MWh (daily energy), the range of the curves here. Cloud-free sky every day (the thesis\n\
         assumes thin transient clouds above the aerostat); cell temperature 298.15 K (no thermal coupling).\n",
    );
    s.push_str(&format!(
        "\nWall time {:.1} s for the {} days on {} threads (one `Simulation` per month, days read off between midnights).\n",
        info.wall_s, t.days, info.threads
    ));
    s
}

/// Figures: daily energy and peak power over the year for both arrays (cf. Fig 4.1), and the
/// ratio. Returns the files written.
pub fn plots(r: &[DayResult], out_dir: &Path, stem: &str) -> Result<Vec<PathBuf>> {
    use aerostat_master::plot::{save, Chart};
    let pts = |f: &dyn Fn(&DayResult) -> f64| r.iter().map(|d| (d.day_of_year as f64, f(d))).collect::<Vec<_>>();
    let year = r.first().map(|d| d.date.year).unwrap_or(0);
    let charts = [
        (
            format!("{stem}-energy.png"),
            Chart::new(
                &format!("Daily energy, {year}, 6 km (cf. thesis Fig 4.1)"),
                "Day of year (21 Mar = 80, 21 Jun = 172, 23 Sep = 266, 21 Dec = 355)",
                "Daily energy (MWh)",
            )
            .line("Tracking", pts(&|d| d.tracking.energy_j / MWH))
            .line("Vertical", pts(&|d| d.vertical.energy_j / MWH)),
        ),
        (
            format!("{stem}-peak-power.png"),
            Chart::new(
                &format!("Daily peak power, {year}, 6 km (cf. thesis Fig 4.1)"),
                "Day of year",
                "Peak power (kW)",
            )
            .line("Tracking", pts(&|d| d.tracking.peak_power_w / 1e3))
            .line("Vertical", pts(&|d| d.vertical.peak_power_w / 1e3)),
        ),
        (
            format!("{stem}-ratio.png"),
            Chart::new(&format!("Daily energy ratio tracking / vertical, {year}"), "Day of year", "Ratio")
                .line("Tracking / vertical", pts(&ratio)),
        ),
    ];
    let mut written = Vec::new();
    for (name, chart) in charts {
        let path = out_dir.join(name);
        save(&chart, &path)?;
        written.push(path);
    }
    Ok(written)
}
