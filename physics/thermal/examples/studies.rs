//! Studies of §5.4 (maximum helium mass), §5.5 (Table 5.5 buoyancy extremes, free lift) and the
//! mesh / step convergence checks. Writes CSV to physics/thermal/results/.
//! `cargo run --release -p thermal-physics --example studies [n_elements]`
//! `cargo run --release -p thermal-physics --example studies valve [n_elements]`: only the valve
//! sensitivity of 5.6 (super-pressure band and time off the required super-pressure over the
//! midsummer day against valve area and discharge coefficient, eq 5.45).
use std::io::Write;
#[path = "day.rs"]
mod day;
use thermal_physics::props::*;
use thermal_physics::*;

fn inputs(t_air: f64, p_air: f64, wind: f64, rh: f64, tg: f64, sun: bool, elev_deg: f64) -> Inputs {
    let e = elev_deg.to_radians();
    Inputs {
        direct: if sun { 1163.25 } else { 0.0 },
        diffuse: if sun { 26.34 } else { 0.0 },
        reflected: if sun { 17.42 } else { 0.0 },
        sun: [0.0, 0.0, 1.0],
        ground: [-e.cos(), 0.0, -e.sin()],
        t_air,
        p_air,
        rh,
        wind,
        t_ground: tg,
        valve: thermal_physics::ValveState::Regulating,
    }
}

/// The 5.6 day (11 386.5 kg, the ballonet holds air all day) for valve areas × discharge
/// coefficients: super-pressure range, time more than 10 Pa below / above the required 1430 Pa,
/// largest valve flow. Writes results/thermal-valve-sensitivity.csv.
fn valve_sensitivity(n: usize) {
    std::fs::create_dir_all("physics/thermal/results").ok();
    let mut f = std::fs::File::create("physics/thermal/results/thermal-valve-sensitivity.csv").unwrap();
    writeln!(f, "valve_area_m2,discharge_coefficient,superpressure_min_Pa,superpressure_max_Pa,minutes_below_required,minutes_above_required,max_inflow_kg_s,max_outflow_kg_s").unwrap();
    println!("| valve area (m²) | C_v | super-pressure min … max (Pa) | time > 10 Pa below 1430 Pa (h) | time > 10 Pa above (h) | largest in / out flow (kg/s) |");
    println!("|---|---|---|---|---|---|");
    for area in [0.016, 0.032, 0.064, 0.128] {
        for cd in [0.6, 0.8, 1.0] {
            let d = day::run_valve(n, 30.0, 11_386.5, 1430.0, area, cd, None, true);
            let sp: Vec<f64> = d.rows.iter().map(|r| r.o.superpressure).collect();
            let (lo, hi) = sp.iter().fold((f64::MAX, f64::MIN), |a, &v| (a.0.min(v), a.1.max(v)));
            // rows every 60 s
            let below = sp.iter().filter(|&&v| v < 1430.0 - 10.0).count() as f64;
            let above = sp.iter().filter(|&&v| v > 1430.0 + 10.0).count() as f64;
            let qin = d.rows.iter().map(|r| r.o.valve_flow).fold(0.0, f64::max);
            let qout = d.rows.iter().map(|r| -r.o.valve_flow).fold(0.0, f64::max);
            writeln!(f, "{area},{cd},{lo},{hi},{below},{above},{qin},{qout}").unwrap();
            println!(
                "| {area} | {cd} | {lo:.0} … {hi:.0} | {:.1} | {:.1} | {qin:.3} / {qout:.3} |",
                below / 60.0,
                above / 60.0
            );
        }
    }
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("valve") {
        valve_sensitivity(std::env::args().nth(2).map(|s| s.parse().unwrap()).unwrap_or(300));
        return;
    }
    let n: usize = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(1000);
    let elev = 62.5; // Sun elevation at midsummer noon, 50.93° N (perfect tracking)
    std::fs::create_dir_all("physics/thermal/results").ok();
    let t0 = std::time::Instant::now();
    // ---- 5.4
    let hot = inputs(267.5, 46776.0, 0.0, 1.0, 309.82, true, elev);
    let cfg = Config { n_elements: n, helium_mass: 13_368.0, ..Config::default() };
    let (m, s, _) = build_at_equilibrium(&cfg, &hot).unwrap();
    let o = m.outputs(&hot, &s);
    let dp_allow = allowable_super_pressure(15.88e3 / 0.05, 4.0, 32.5);
    println!(
        "elements {} (+{} membrane, {} array), raw VF defect gas {:.2e} ballonet {:.2e}",
        m.ne, m.nm, m.na, m.encl[0].raw_defect_max, m.encl[1].raw_defect_max
    );
    println!("5.4: m_He 13368 kg: T_gas {:.2} K, super-pressure {:.1} Pa, ballonet {:.1} m3, cell max {:.2} K, env {:.2}/{:.2}/{:.2} K", o.t_gas, o.superpressure, o.ballonet_volume, o.cell_max, o.env_min, o.env_mean, o.env_max);
    println!("eq 5.66 allowable super-pressure {dp_allow:.1} Pa");
    // helium mass for the allowable super-pressure (ideal gas, fully expanded), then verify
    let mut mhe = (hot.p_air + dp_allow) * m.volume / (R_HE * o.t_gas);
    let mut ov = o;
    for _ in 0..3 {
        let c2 = Config { helium_mass: mhe, ..cfg.clone() };
        let (m2, s2, _) = build_at_equilibrium(&c2, &hot).unwrap();
        ov = m2.outputs(&hot, &s2);
        println!("  m_He {:.1} kg -> T_gas {:.2} K super-pressure {:.1} Pa", mhe, ov.t_gas, ov.superpressure);
        if (ov.superpressure - dp_allow).abs() < 1.0 {
            break;
        }
        mhe = (hot.p_air + dp_allow) * m.volume / (R_HE * ov.t_gas);
    }
    let mut f = std::fs::File::create("physics/thermal/results/thermal-max-helium.csv").unwrap();
    writeln!(f, "case,helium_mass_kg,t_gas_K,superpressure_Pa,ballonet_volume_m3,cell_max_K,allowable_Pa").unwrap();
    writeln!(f, "13368,{},{},{},{},{},{}", 13368.0, o.t_gas, o.superpressure, o.ballonet_volume, o.cell_max, dp_allow)
        .unwrap();
    writeln!(
        f,
        "allowable,{},{},{},{},{},{}",
        mhe, ov.t_gas, ov.superpressure, ov.ballonet_volume, ov.cell_max, dp_allow
    )
    .unwrap();
    // ---- 5.5 Table 5.5
    let runs = [
        (255.34, 44726.0, 0.0, 1.0, 309.82, true),
        (255.34, 44726.0, 57.0, 1.0, 309.82, true),
        (237.93, 48403.0, 0.0, 1.0, 309.82, true),
        (237.93, 48403.0, 57.0, 1.0, 309.82, true),
        (255.34, 44726.0, 0.0, 0.0, 272.59, false),
        (255.34, 44726.0, 57.0, 0.0, 272.59, false),
        (237.93, 48403.0, 0.0, 0.0, 272.59, false),
        (237.93, 48403.0, 57.0, 0.0, 272.59, false),
    ];
    let sgl = 0.6959 * m.volume * G0;
    let fl = 0.3 * sgl;
    let avail = sgl - fl - mhe * G0;
    println!(
        "SGL {:.1} kN, designed free lift {:.1} kN, helium weight {:.1} kN, available {:.1} kN ({:.0} kg)",
        sgl / 1e3,
        fl / 1e3,
        mhe * G0 / 1e3,
        avail / 1e3,
        avail / G0
    );
    let mut f = std::fs::File::create("physics/thermal/results/thermal-buoyancy-extremes.csv").unwrap();
    writeln!(f, "run,t_air_K,p_air_Pa,wind_m_s,rh,t_ground_K,sun,t_gas_K,superpressure_Pa,ballonet_volume_m3,ballonet_air_kg,net_buoyancy_kN,free_lift_kN").unwrap();
    let c5 = Config { helium_mass: mhe, ..cfg.clone() };
    let mut fls = vec![];
    for (k, r) in runs.iter().enumerate() {
        let inp = inputs(r.0, r.1, r.2, r.3, r.4, r.5, elev);
        let (m5, s5, _) = build_at_equilibrium(&c5, &inp).unwrap();
        let o5 = m5.outputs(&inp, &s5);
        let free = o5.net_buoyancy - avail;
        fls.push(free);
        println!("run {}: T_gas {:.2} K, super-p {:.1} Pa, ballonet {:.0} m3 / {:.1} kg, net buoyancy {:.2} kN, free lift {:.2} kN", k + 1, o5.t_gas, o5.superpressure, o5.ballonet_volume, o5.ballonet_mass, o5.net_buoyancy / 1e3, free / 1e3);
        writeln!(
            f,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            k + 1,
            r.0,
            r.1,
            r.2,
            r.3,
            r.4,
            r.5,
            o5.t_gas,
            o5.superpressure,
            o5.ballonet_volume,
            o5.ballonet_mass,
            o5.net_buoyancy / 1e3,
            free / 1e3
        )
        .unwrap();
    }
    let (lo, hi) = fls.iter().fold((f64::MAX, f64::MIN), |a, &b| (a.0.min(b), a.1.max(b)));
    println!("free lift range {:.2} … {:.2} kN (difference {:.2} kN)", lo / 1e3, hi / 1e3, (hi - lo) / 1e3);
    // ---- mesh convergence (5.4 case)
    let mut f = std::fs::File::create("physics/thermal/results/thermal-convergence.csv").unwrap();
    writeln!(f, "kind,value,t_gas_K,superpressure_Pa,cell_max_K").unwrap();
    for nn in [n / 2, n, 2 * n] {
        let c = Config { n_elements: nn, ..cfg.clone() };
        let (mm, ss, _) = build_at_equilibrium(&c, &hot).unwrap();
        let oo = mm.outputs(&hot, &ss);
        println!(
            "mesh {} elements: T_gas {:.3} K, super-p {:.2} Pa, cell max {:.2} K",
            mm.ne, oo.t_gas, oo.superpressure, oo.cell_max
        );
        writeln!(f, "elements,{},{},{},{}", mm.ne, oo.t_gas, oo.superpressure, oo.cell_max).unwrap();
    }
    // ---- step convergence: 3 h after the Sun goes out from the hot equilibrium (valve refills)
    let night = inputs(267.5, 46776.0, 0.0, 1.0, 290.0, false, elev);
    for h in [60.0, 30.0, 15.0] {
        let c = Config { max_substep: h, ..cfg.clone() };
        let (mm, ss, mut ws) = build_at_equilibrium(&c, &hot).unwrap();
        let s3 = mm.advance(&mut ws, &night, &ss, 3.0 * 3600.0).unwrap();
        let oo = mm.outputs(&night, &s3);
        println!(
            "step {h} s: after 3 h dark T_gas {:.3} K super-p {:.2} Pa ballonet {:.1} kg, energy residual {:.2e}",
            oo.t_gas,
            oo.superpressure,
            oo.ballonet_mass,
            s3.ledger.relative_residual()
        );
        writeln!(f, "step_s,{},{},{},{}", h, oo.t_gas, oo.superpressure, oo.cell_max).unwrap();
    }
    println!("wall {:.1} s", t0.elapsed().as_secs_f64());
}
