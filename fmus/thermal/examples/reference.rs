//! Reference run of the Thermal FMU model (no FMI layer): the midsummer Atmosphere outputs
//! (physics/thermal/data/midsummer-atmosphere.csv, linearly interpolated, sampled at the start of
//! each communication step as a master does) with perfect tracking; every output written at full
//! precision (shortest round-trip decimal) at each communication point.
//! `cargo run --release -p thermal-fmu --example reference -- [n_elements] [helium_mass] [step] [start] [stop] [reset 0|1] [every] [out.csv]`
//! (`every`: write every k-th communication point)
use std::io::Write;

#[path = "../tests/common/mod.rs"]
mod common;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let arg = |k: usize, d: &str| a.get(k).cloned().unwrap_or_else(|| d.to_string());
    let n: i32 = arg(1, "150").parse().unwrap();
    let mhe: f64 = arg(2, "11386.5").parse().unwrap();
    let h: f64 = arg(3, "20").parse().unwrap();
    let start: f64 = arg(4, "0").parse().unwrap();
    let stop: f64 = arg(5, "86400").parse().unwrap();
    let reset = arg(6, "0") == "1";
    let every: usize = arg(7, "1").parse().unwrap();
    let out = arg(8, "reference.csv");
    let t0 = std::time::Instant::now();
    let rows = common::run_day(n, mhe, h, start, stop, reset);
    let el = t0.elapsed().as_secs_f64();
    let mut f = std::fs::File::create(&out).unwrap();
    writeln!(f, "time,{}", common::OUTPUTS.join(",")).unwrap();
    for (t, v) in rows.iter().step_by(every.max(1)) {
        let s: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
        writeln!(f, "{t},{}", s.join(",")).unwrap();
    }
    eprintln!("{} rows in {el:.2} s -> {out}", rows.len());
}
