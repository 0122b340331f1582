//! Baseline tether in the mean wind (thesis 2.2.6.1, Fig 2.6; 4.5.1: 15.25° top inclination).
//!
//! `cargo run --release -p tether --example mean_wind [-- --dynamic]`
//!
//! stdout: CSV of the static shape (node, x_m, y_m, z_m, along_track_m, tension_n).
//! stderr: summary (inclination, tensions, offsets), wind-profile sensitivity, catenary check and,
//! with `--dynamic`, the one-hour at-rest drift of the dynamic model (CSV on stdout after a blank
//! line: time_s, inclination_deg, tension_top_n, tension_ground_n).
use tether::air::isa_density;
use tether::*;

/// ISA air with a wind rising linearly from `ground_speed_m_s` at the ground to 20.1 m/s at 6 km
/// (a sensitivity case of this example only).
struct LinearWindAir {
    ground_speed_m_s: f64,
}

impl AirProfile for LinearWindAir {
    fn density(&self, altitude_m: f64) -> f64 {
        isa_density(altitude_m)
    }
    fn wind_speed(&self, altitude_m: f64) -> f64 {
        self.ground_speed_m_s + (20.1 - self.ground_speed_m_s) * altitude_m.max(0.0) / 6000.0
    }
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

fn main() {
    let p = TetherParams::baseline();
    let inp = TetherInputs::baseline();
    let air = IsaAir::default();
    let t0 = std::time::Instant::now();
    let s = solve_static(&p, &air, &inp, &StaticOptions::default()).expect("static");
    let el = t0.elapsed();
    let o = s.outputs();
    eprintln!(
        "# params: d = {:.4} m, YA = {:.4e} N, mu = {:.4} kg/m, m_A = {:.0} kg, L = {:.1} kN",
        p.diameter_m,
        p.axial_stiffness_n(),
        p.linear_density_kg_m,
        p.aerostat_mass_kg,
        inp.net_lift_n / 1e3
    );
    eprintln!(
        "# static (RK4, N=50): {} shooting iterations, residual {:.2e} m, {:.2?}",
        s.iterations, s.ground_residual_m, el
    );
    eprintln!(
        "# aerostat drag D0 = {:.2} kN, lift L0 = {:.2} kN",
        s.aerostat_drag[0].hypot(s.aerostat_drag[1]) / 1e3,
        s.aerostat_lift[2] / 1e3
    );
    eprintln!(
        "# top inclination: tangent (eq 2.13) {:.3} deg, top-element chord {:.3} deg",
        deg(s.top_tangent_inclination_rad()),
        deg(o.inclination_rad)
    );
    eprintln!("# tension: aerostat {:.2} kN, ground {:.2} kN", o.tension_top_n / 1e3, o.tension_ground_n / 1e3);
    eprintln!(
        "# aerostat: along-track {:.1} m, lateral {:.2} m, altitude {:.1} m",
        o.along_track_m, o.lateral_m, o.altitude_m
    );
    let e = solve_static(&p, &air, &inp, &StaticOptions { scheme: StaticScheme::ThesisEuler, ..Default::default() })
        .unwrap();
    let oe = e.outputs();
    eprintln!(
        "# thesis-Euler scheme N=50: incl {:.3} deg, along {:.1} m, alt {:.1} m, T_top {:.2} kN, T_ground {:.2} kN",
        deg(oe.inclination_rad),
        oe.along_track_m,
        oe.altitude_m,
        oe.tension_top_n / 1e3,
        oe.tension_ground_n / 1e3
    );
    // contributions
    for (name, aero, stretch) in
        [("no tether aero", false, true), ("no stretching", true, false), ("neither", false, false)]
    {
        let so = StaticOptions { tether_aero: aero, stretching: stretch, ..Default::default() };
        let x = solve_static(&p, &air, &inp, &so).unwrap().outputs();
        eprintln!(
            "# {name:>15}: incl {:.3} deg, along {:.1} m, alt {:.1} m, T_top {:.2} kN, T_ground {:.2} kN",
            deg(x.inclination_rad),
            x.along_track_m,
            x.altitude_m,
            x.tension_top_n / 1e3,
            x.tension_ground_n / 1e3
        );
    }
    // wind-profile sensitivity (all profiles give 20.1 m/s at 6 km)
    eprintln!("# wind-profile sensitivity (20.1 m/s at 6000 m):");
    let profiles: [(&str, Box<dyn AirProfile>); 5] = [
        ("uniform", Box::new(IsaAir { wind: WindProfile::uniform(20.1) })),
        ("power 1/7", Box::new(IsaAir::default())),
        ("power 0.3", Box::new(IsaAir { wind: WindProfile::power_law(0.3) })),
        ("linear 5->20.1", Box::new(LinearWindAir { ground_speed_m_s: 5.0 })),
        ("linear 0->20.1", Box::new(LinearWindAir { ground_speed_m_s: 0.0 })),
    ];
    for (name, a) in profiles {
        let x = solve_static(&p, a.as_ref(), &inp, &StaticOptions::default()).unwrap().outputs();
        eprintln!(
            "#   {name:>15}: incl {:.3} deg, along {:.1} m, alt {:.1} m, T_top {:.2} kN, T_ground {:.2} kN",
            deg(x.inclination_rad),
            x.along_track_m,
            x.altitude_m,
            x.tension_top_n / 1e3,
            x.tension_ground_n / 1e3
        );
    }
    for ws in [15.0, 20.1, 25.0] {
        let x = solve_static(&p, &air, &TetherInputs { wind_speed_ref_m_s: ws, ..inp }, &StaticOptions::default())
            .unwrap()
            .outputs();
        eprintln!(
            "#   u_ref = {ws:>4} m/s: incl {:.3} deg, along {:.1} m, alt {:.1} m, T_top {:.2} kN",
            deg(x.inclination_rad),
            x.along_track_m,
            x.altitude_m,
            x.tension_top_n / 1e3
        );
    }
    // catenary check
    let so = StaticOptions { tether_aero: false, stretching: false, ..Default::default() };
    let c0 = solve_static(&p, &air, &inp, &so).unwrap();
    let cat = Catenary {
        drag_n: c0.aerostat_drag[0].hypot(c0.aerostat_drag[1]),
        lift_n: inp.net_lift_n,
        weight_per_length_n_m: p.weight_per_length_n_m(),
        length_m: p.length_m,
    };
    let (xc, yc) = cat.top();
    let oc = c0.outputs();
    eprintln!(
        "# catenary eq 2.11 top ({:.3}, {:.3}) m vs solver ({:.3}, {:.3}) m",
        xc, yc, oc.along_track_m, oc.altitude_m
    );

    println!("node,x_m,y_m,z_m,along_track_m,tension_n");
    for (i, (r, t)) in s.nodes.iter().zip(&s.tensions).enumerate() {
        let a = r[0] * s.along_track[0] + r[1] * s.along_track[1];
        let tn = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
        println!("{i},{:.4},{:.4},{:.4},{:.4},{:.2}", r[0], r[1], r[2], a, tn);
    }

    if std::env::args().any(|a| a == "--dynamic") {
        let mut d = DynamicTether::from_static(p, air, DynamicOptions::default(), &s, &inp).unwrap();
        let inc0 = o.inclination_rad;
        let mut maxdev: f64 = 0.0;
        let t0 = std::time::Instant::now();
        println!();
        println!("time_s,inclination_deg,tension_top_n,tension_ground_n,along_track_m,altitude_m");
        for k in 1..=36000 {
            let out = d.step(0.1, &inp);
            maxdev = maxdev.max((out.inclination_rad - inc0).abs());
            if k % 100 == 0 {
                println!(
                    "{:.1},{:.5},{:.1},{:.1},{:.3},{:.3}",
                    d.time(),
                    deg(out.inclination_rad),
                    out.tension_top_n,
                    out.tension_ground_n,
                    out.along_track_m,
                    out.altitude_m
                );
            }
        }
        let out = d.outputs();
        eprintln!("# dynamic at rest 1 h (N=50, h={:.2} ms): max |incl - static| = {:.4} deg, final incl {:.4} deg, T_top {:.2} kN, {:.2?} wall",
            d.max_substep_s() * 1e3, deg(maxdev), deg(out.inclination_rad), out.tension_top_n / 1e3, t0.elapsed());
    }
}
