//! Node shape of the tether through the `Tether` FMU model code (FMU outputs are scalars, so the
//! shape for Fig 2.6 is exported here), plus the wind-profile sensitivity table.
//!
//! ```text
//! cargo run --release -p tether-fmu --example shape -- [--wind-profile 0|1|2] [--elements N]
//!     [--dynamic-until T [--gust-amplitude 10.5]] [--sensitivity] [--output shape.csv]
//! ```
//! Static shape by default (eqs 2.12-2.18); `--dynamic-until T` runs the dynamic model (0.1 s
//! steps, built-in gust with the FMU's default onset/rise/fall) to time T and writes that shape.
//! CSV: node, s_m (unstretched arc length from the aerostat), x_m, y_m, z_m, along_track_m, altitude_m.
use fmi_export::{FmuModel, NoLog};
use std::io::Write;
use Tether::Tether as Model;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut m = Model::default();
    m.mode = 0;
    let mut until: Option<f64> = None;
    let mut output: Option<String> = None;
    let mut sensitivity = false;
    let mut i = 0;
    let num = |i: usize| -> f64 {
        args.get(i + 1).and_then(|v| v.parse().ok()).unwrap_or_else(|| panic!("{} needs a number", args[i]))
    };
    while i < args.len() {
        match args[i].as_str() {
            "--wind-profile" => {
                m.wind_profile = num(i) as i32;
                i += 1;
            }
            "--elements" => {
                m.element_count = num(i) as i32;
                i += 1;
            }
            "--dynamic-until" => {
                until = Some(num(i));
                i += 1;
            }
            "--gust-amplitude" => {
                m.gust_amplitude = num(i);
                i += 1;
            }
            "--wind-speed" => {
                m.wind_speed = num(i);
                i += 1;
            }
            "--output" => {
                output = args.get(i + 1).cloned();
                i += 1;
            }
            "--sensitivity" => sensitivity = true,
            a => {
                eprintln!("unknown argument {a}");
                std::process::exit(2);
            }
        }
        i += 1;
    }
    if sensitivity {
        eprintln!(
            "# wind-profile sensitivity, baseline static (wind_speed {} m/s at {} m):",
            m.wind_speed, m.wind_reference_altitude
        );
        eprintln!("# profile, inclination_deg, tension_top_kN, along_track_m, altitude_m");
        for p in 0..3 {
            let mut s = m.clone();
            s.mode = 0;
            s.wind_profile = p;
            s.initialize(0.0, &mut NoLog).expect("static solve");
            eprintln!(
                "# {p} {:<40} {:.3} {:.2} {:.1} {:.1}",
                Tether::Air::CHOICES[p as usize],
                s.inclination_deg,
                s.tension_top / 1e3,
                s.along_track,
                s.altitude
            );
        }
    }
    let mut t = 0.0;
    if let Some(tend) = until {
        m.mode = 1;
        m.initialize(0.0, &mut NoLog).expect("initialisation");
        let mut peak = (0.0, 0.0f64);
        while t < tend - 1e-9 {
            m.do_step(t, 0.1, &mut NoLog).expect("step");
            t += 0.1;
            if m.inclination_deg > peak.1 {
                peak = (t, m.inclination_deg);
            }
        }
        eprintln!("# dynamic to t = {t:.1} s: peak inclination so far {:.3} deg at {:.1} s", peak.1, peak.0);
    } else {
        m.initialize(0.0, &mut NoLog).expect("initialisation");
    }
    eprintln!("# t = {t:.1} s, wind_profile {}: inclination {:.3} deg, T_top {:.2} kN, T_ground {:.2} kN, along-track {:.1} m, lateral {:.2} m, altitude {:.1} m",
        m.wind_profile, m.inclination_deg, m.tension_top / 1e3, m.tension_ground / 1e3, m.along_track, m.lateral, m.altitude);
    let nodes = m.node_positions(t).expect("nodes");
    let (ax, ay) = (-m.wind_direction.cos(), m.wind_direction.sin());
    let le = m.length / (nodes.len() - 1) as f64;
    let mut out: Box<dyn Write> = match &output {
        Some(p) => Box::new(std::fs::File::create(p).expect("create output")),
        None => Box::new(std::io::stdout()),
    };
    writeln!(out, "node,s_m,x_m,y_m,z_m,along_track_m,altitude_m").unwrap();
    for (k, r) in nodes.iter().enumerate() {
        writeln!(out, "{k},{},{},{},{},{},{}", k as f64 * le, r[0], r[1], r[2], r[0] * ax + r[1] * ay, r[2]).unwrap();
    }
}
