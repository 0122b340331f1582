//! Valve behaviour of 5.6 (5.2.6.2): the midsummer day with more helium (13 000 kg against the
//! 11 386.5 kg of the 5.4 study) so the ballonet empties in the morning and refills in the
//! evening; run at internal steps of 60, 30 and 15 s. Reports the emptying / refilling times,
//! the sign changes of the ballonet-mass rate (chattering would show as many), the regime
//! toggles and the super-pressure band, and writes results/thermal-valve-<h>s.csv.
//! `cargo run --release -p thermal-physics --example valve -- [n_elements] [helium_mass]`
#[path = "day.rs"]
mod day;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let n: usize = a.get(1).map(|s| s.parse().unwrap()).unwrap_or(1000);
    let mhe: f64 = a.get(2).map(|s| s.parse().unwrap()).unwrap_or(13_000.0);
    let dpr = 1430.0;
    let allow = thermal_physics::props::allowable_super_pressure(317_600.0, 4.0, 32.5);
    for h in [60.0, 30.0, 15.0] {
        let path = format!("physics/thermal/results/thermal-valve-{h}s.csv");
        let d = day::run(n, h, mhe, dpr, Some(&path), true);
        let r = &d.rows;
        let toggles: Vec<(f64, bool)> =
            r.windows(2).filter(|w| w[0].empty != w[1].empty).map(|w| (w[1].t / 3600.0, w[1].empty)).collect();
        // sign changes of Δm between samples (|Δm| below 1e-6 kg counts as zero)
        let mut signs = vec![];
        for w in r.windows(2) {
            let dm = w[1].o.ballonet_mass - w[0].o.ballonet_mass;
            if dm.abs() > 1e-6 {
                signs.push(dm.signum());
            }
        }
        let changes = signs.windows(2).filter(|w| w[0] != w[1]).count();
        let sp_full = r
            .iter()
            .filter(|x| !x.empty)
            .map(|x| x.o.superpressure)
            .fold((f64::MAX, f64::MIN), |a, b| (a.0.min(b), a.1.max(b)));
        let sp_empty = r
            .iter()
            .filter(|x| x.empty)
            .map(|x| x.o.superpressure)
            .fold((f64::MAX, f64::MIN), |a, b| (a.0.min(b), a.1.max(b)));
        let mmax = r.iter().map(|x| x.o.ballonet_mass).fold(0.0, f64::max);
        println!(
            "h {h:>4} s ({} elements, {:.1} s): regime toggles {:?} (h, empty); sign changes of dm/dt {changes}; ballonet air max {mmax:.1} kg; super-pressure holding air {:.1}..{:.1} Pa, empty {:.1}..{:.1} Pa (required {dpr}, allowable {allow:.0}); energy residual {:.1e}",
            d.elements, d.t_run, toggles, sp_full.0, sp_full.1, sp_empty.0, sp_empty.1, d.residual
        );
    }
}
