//! The annual-energy runner on a few days: parallel = sequential bit for bit, and midsummer's
//! tracking day = the solar-midsummer system (same Atmosphere and cap, perfect tracking).
//! Needs the packaged FMUs (`cargo xtask package`; `$CARGO_TARGET_DIR/fmu` or `target/fmu`).
use std::f64::consts::FRAC_PI_2;

use aerostat_master::{RunOptions, Simulation};
use annual_energy::*;
use integration_tests::{fmu_dir, root};

fn study() -> Study {
    Study::new(root().join("examples/annual-energy.ssd"), fmu_dir(), 60.0)
}

fn bits(d: &DayResult) -> Vec<u64> {
    [
        d.tracking.peak_power_w,
        d.tracking.peak_time_s,
        d.tracking.energy_j,
        d.vertical.peak_power_w,
        d.vertical.peak_time_s,
        d.vertical.energy_j,
        d.max_sun_elevation,
    ]
    .map(f64::to_bits)
    .to_vec()
}

#[test]
fn calendar() {
    let d = dates_of_year(2026);
    assert_eq!(d.len(), 365);
    assert_eq!(d[171], Date { year: 2026, month: 6, day: 21 });
    assert_eq!(date_of_day(2026, 355).unwrap(), Date { year: 2026, month: 12, day: 21 });
    assert_eq!(dates_of_year(2028).len(), 366);
    assert!(date_of_day(2026, 366).is_err() && date_of_day(2026, 0).is_err());
}

#[test]
fn parallel_runner_equals_sequential_bit_for_bit() {
    let s = study();
    let days: Vec<(usize, Date)> = [1, 80, 172, 266, 355].iter().map(|&n| (n, date_of_day(2026, n).unwrap())).collect();
    let seq = run_days_sequential(&s, &days).unwrap();
    let par = run_days_parallel(&s, &days, 2, &|_, _| {}).unwrap();
    // more threads than days, and a different interleaving
    let par3 = run_days_parallel(&s, &days[..2], 3, &|_, _| {}).unwrap();
    assert_eq!(seq.len(), days.len());
    for (k, (a, b)) in seq.iter().zip(&par).enumerate() {
        assert_eq!((a.day_of_year, a.date), days[k]);
        assert_eq!((b.day_of_year, b.date), days[k]);
        assert_eq!(bits(a), bits(b), "day {}", a.date);
    }
    for (a, b) in seq.iter().zip(&par3) {
        assert_eq!(bits(a), bits(b), "day {}", a.date);
    }
    for d in &seq {
        println!(
            "{}: tracking {:.1} kWh peak {:.1} kW; vertical {:.1} kWh peak {:.1} kW; ratio {:.4}",
            d.date,
            d.tracking.energy_j / 3.6e6,
            d.tracking.peak_power_w / 1e3,
            d.vertical.energy_j / 3.6e6,
            d.vertical.peak_power_w / 1e3,
            ratio(d)
        );
        // tracking beats a fixed vertical array every day, most in winter (low Sun)
        assert!(d.tracking.energy_j > d.vertical.energy_j && d.vertical.energy_j > 0.0, "{}", d.date);
        assert!(d.tracking.peak_power_w >= d.vertical.peak_power_w, "{}", d.date);
    }
    let (jun, dec) = (&seq[2], &seq[4]);
    assert!(ratio(dec) > ratio(jun));
    assert!(jun.tracking.energy_j > dec.tracking.energy_j);
}

/// Runs a system for a UTC day, returning (peak total power, its time, final energy) of `comp`.
fn day_of(system: &std::path::Path, comp: &str, sets: &[&str]) -> (f64, f64, f64, Vec<[f64; 3]>) {
    let opts = RunOptions {
        start: Some(0.0),
        stop: Some(86400.0),
        step: 60.0,
        fmu_dir: fmu_dir(),
        sets: sets.iter().map(|s| s.to_string()).collect(),
        ..Default::default()
    };
    let mut sim = Simulation::load(system, &opts).unwrap();
    let p = column(&sim, &format!("{comp}.total_power")).unwrap();
    let e = column(&sim, &format!("{comp}.energy")).unwrap();
    let b = column(&sim, &format!("{comp}.applied_pointing_error")).unwrap();
    let g = column(&sim, &format!("{comp}.applied_ground_angle")).unwrap();
    let el = column(&sim, "Atmosphere.sun_elevation").unwrap();
    sim.initialize().unwrap();
    let (mut peak, mut t_peak) = (f64::NEG_INFINITY, 0.0);
    let mut angles = Vec::new();
    let mut row = Vec::new();
    loop {
        sim.record(&mut row).unwrap();
        if row[p] > peak {
            peak = row[p];
            t_peak = row[0];
        }
        angles.push([row[el], row[b], row[g]]);
        if !sim.step().unwrap() {
            break;
        }
    }
    let energy = row[e]; // the last recorded row: 86 400 s
    sim.terminate().unwrap();
    (peak, t_peak, energy, angles)
}

#[test]
fn midsummer_tracking_equals_the_solar_midsummer_system() {
    let day = run_day(&study(), 172, date_of_day(2026, 172).unwrap()).unwrap();
    let (peak, t_peak, energy, _) = day_of(&root().join("examples/solar-midsummer.ssd"), "SolarArray", &[]);
    println!(
        "21 June: annual-energy Tracking {:.3} kWh, peak {:.3} kW at {} s; solar-midsummer {:.3} kWh, {:.3} kW at {} s",
        day.tracking.energy_j / 3.6e6,
        day.tracking.peak_power_w / 1e3,
        day.tracking.peak_time_s,
        energy / 3.6e6,
        peak / 1e3,
        t_peak
    );
    assert_eq!(day.tracking.energy_j.to_bits(), energy.to_bits());
    assert_eq!(day.tracking.peak_power_w.to_bits(), peak.to_bits());
    assert_eq!(day.tracking.peak_time_s, t_peak);
}

#[test]
fn vertical_array_sees_the_sun_at_the_zenith_angle() {
    let dec21 = ["Atmosphere.start_month=12", "Atmosphere.start_day=21"];
    let (_, t_peak, _, angles) = day_of(&root().join("examples/annual-energy.ssd"), "Vertical", &dec21);
    for [el, beta_s, beta_g] in angles {
        assert!((beta_s - (FRAC_PI_2 - el)).abs() < 1e-12, "{el} {beta_s}");
        assert_eq!(beta_g, std::f64::consts::PI);
    }
    // the vertical array's peak is at the highest Sun (~12:06 UTC at 1.4 W)
    assert!((11.8 * 3600.0..12.4 * 3600.0).contains(&t_peak), "{t_peak}");
}

#[test]
fn stretches_split_at_gaps_and_months() {
    let d = |n: usize| (n, date_of_day(2026, n).unwrap());
    let days: Vec<_> = [30, 31, 32, 33, 40, 41, 59, 60].into_iter().map(d).collect();
    // 30-31 January | 32-33 February | 40-41 | 59 (28 Feb) | 60 (1 Mar)
    assert_eq!(stretches(&days), vec![0..2, 2..4, 4..6, 6..7, 7..8]);
    assert!(stretches(&[]).is_empty());
}

#[test]
fn a_stretch_of_days_equals_separate_days() {
    // four days run as one simulation against four separate simulations
    let s = study();
    let days: Vec<(usize, Date)> = (170..174).map(|n| (n, date_of_day(2026, n).unwrap())).collect();
    let stretch = run_stretch(&s, &days).unwrap();
    assert_eq!(stretch.len(), 4);
    for (k, (a, &(n, date))) in stretch.iter().zip(&days).enumerate() {
        let b = run_day(&s, n, date).unwrap();
        assert_eq!((a.day_of_year, a.date), (n, date));
        if k == 0 {
            // the first day of a stretch is the same simulation as the day alone
            assert_eq!(bits(a), bits(&b), "{date}");
        }
        for (x, y) in [
            (a.tracking.energy_j, b.tracking.energy_j),
            (a.vertical.energy_j, b.vertical.energy_j),
            (a.tracking.peak_power_w, b.tracking.peak_power_w),
            (a.vertical.peak_power_w, b.vertical.peak_power_w),
            (a.max_sun_elevation, b.max_sun_elevation),
        ] {
            assert!((x - y).abs() <= 1e-9 * y.abs(), "{date}: {x} vs {y}");
        }
        assert_eq!(a.tracking.peak_time_s, b.tracking.peak_time_s, "{date}");
        assert_eq!(a.vertical.peak_time_s, b.vertical.peak_time_s, "{date}");
    }
}
