//! Along-track gust response (thesis 2.3 / 4.5.2, Fig 4.8; Redi et al. 2011: 10.5 m/s peak).
//!
//! `cargo run --release -p tether --example gust -- [--rise 300] [--hold 0] [--fall 60]
//!  [--start 10] [--peak 10.5] [--t-end 3600] [--n 50] [--dt 0.1] [--every 1] [--shape]`
//!
//! stdout: CSV `time_s,gust_m_s,inclination_deg,tension_top_n,tension_ground_n,along_track_m,
//! lateral_m,altitude_m` every `--every` seconds; with `--shape`, the node shape at the time of peak
//! inclination follows after a blank line (`node,x_m,y_m,z_m`).
//! stderr: summary — peak inclination, peak tension, oscillation period vs the ideal axial spring,
//! wall-clock time.
use tether::*;

fn arg(name: &str, default: f64) -> f64 {
    let a: Vec<String> = std::env::args().collect();
    a.iter().position(|x| x == name).and_then(|i| a.get(i + 1)).map(|v| v.parse().expect("number")).unwrap_or(default)
}

/// Upward zero crossings of x − (centred moving average over `win` samples), in sample units.
fn crossings(x: &[f64], win: usize) -> Vec<f64> {
    let n = x.len();
    let mut pre = vec![0.0; n + 1];
    for i in 0..n {
        pre[i + 1] = pre[i] + x[i];
    }
    let hp: Vec<f64> = (0..n)
        .map(|i| {
            let a = i.saturating_sub(win / 2);
            let b = (i + win / 2 + 1).min(n);
            x[i] - (pre[b] - pre[a]) / (b - a) as f64
        })
        .collect();
    let mut c = Vec::new();
    for i in win / 2..n.saturating_sub(win / 2 + 1) {
        if hp[i] < 0.0 && hp[i + 1] >= 0.0 {
            c.push(i as f64 + hp[i] / (hp[i] - hp[i + 1]));
        }
    }
    c
}

fn main() {
    let rise = arg("--rise", 300.0);
    let gust = DiscreteGust {
        peak_m_s: arg("--peak", 10.5),
        start_s: arg("--start", 10.0),
        rise_s: rise,
        hold_s: arg("--hold", 0.0),
        fall_s: arg("--fall", rise),
    };
    let t_end = arg("--t-end", 3600.0);
    let dt = arg("--dt", 0.1);
    let every = arg("--every", 1.0);
    let n = arg("--n", 50.0) as usize;
    let shape = std::env::args().any(|a| a == "--shape");

    let p = TetherParams::baseline();
    let inp0 = TetherInputs::baseline();
    let opts = DynamicOptions { n_elements: n, ..Default::default() };
    let wall = std::time::Instant::now();
    let mut d = DynamicTether::new_at_equilibrium(p, IsaAir::default(), opts, &inp0).expect("static");
    let o0 = d.outputs();
    let steps = (t_end / dt).round() as usize;
    let stride = ((every / dt).round() as usize).max(1);
    println!("time_s,gust_m_s,inclination_deg,tension_top_n,tension_ground_n,along_track_m,lateral_m,altitude_m");
    let (mut pk_inc, mut t_pk_inc, mut pk_t, mut t_pk_t) = (o0.inclination_rad, 0.0, o0.tension_top_n, 0.0);
    let mut pk_tg = o0.tension_ground_n;
    let mut pk_shape = d.node_positions();
    let (mut alt, mut ten) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
    for k in 1..=steps {
        let t_mid = (k as f64 - 0.5) * dt; // gust sampled mid-step (inputs held over the step)
        let inp = TetherInputs { gust_along_m_s: gust.velocity(t_mid), ..inp0 };
        let o = d.step(dt, &inp);
        alt.push(o.altitude_m);
        ten.push(o.tension_top_n);
        if o.inclination_rad > pk_inc {
            pk_inc = o.inclination_rad;
            t_pk_inc = d.time();
            if shape {
                pk_shape = d.node_positions();
            }
        }
        if o.tension_top_n > pk_t {
            pk_t = o.tension_top_n;
            t_pk_t = d.time();
        }
        pk_tg = pk_tg.max(o.tension_ground_n);
        if k % stride == 0 {
            println!(
                "{:.2},{:.4},{:.5},{:.1},{:.1},{:.3},{:.3},{:.3}",
                d.time(),
                gust.velocity(d.time()),
                o.inclination_rad.to_degrees(),
                o.tension_top_n,
                o.tension_ground_n,
                o.along_track_m,
                o.lateral_m,
                o.altitude_m
            );
        }
    }
    let wall = wall.elapsed();
    if shape {
        println!();
        println!("node,x_m,y_m,z_m");
        for (i, r) in pk_shape.iter().enumerate() {
            println!("{i},{:.3},{:.3},{:.3}", r[0], r[1], r[2]);
        }
    }
    // oscillation period: 1 s samples, 5 s moving average (removes the ~1 s axial waves of the
    // tether itself), minus a centred 31 s moving average (removes the slow pendulum drift); then
    // the period of the largest DFT amplitude between 10 s and 60 s over the 600 s from the
    // gust onset
    let per = |x: &[f64]| -> f64 {
        let m = (1.0 / dt).round().max(1.0) as usize;
        let lp: Vec<f64> = x.chunks(m).map(|c| c.iter().sum::<f64>() / c.len() as f64).collect();
        let ma = |v: &[f64], w: usize| -> Vec<f64> {
            (0..v.len())
                .map(|i| {
                    let (a, b) = (i.saturating_sub(w), (i + w + 1).min(v.len()));
                    v[a..b].iter().sum::<f64>() / (b - a) as f64
                })
                .collect()
        };
        let lp = ma(&lp, 2);
        let slow = ma(&lp, 15);
        let i0 = gust.start_s.max(0.0) as usize;
        let i1 = (i0 + 600).min(lp.len());
        let (mut best, mut best_p) = (0.0, f64::NAN);
        let mut per = 10.0;
        while per <= 60.0 {
            let w = 2.0 * std::f64::consts::PI / per;
            let (mut re, mut im) = (0.0, 0.0);
            for i in i0..i1 {
                let v = lp[i] - slow[i];
                re += v * (w * i as f64).cos();
                im += v * (w * i as f64).sin();
            }
            let amp = re * re + im * im;
            if amp > best {
                best = amp;
                best_p = per;
            }
            per += 0.1;
        }
        best_p
    };
    let _ = crossings; // zero-crossing helper kept for ad-hoc analysis
    let p_alt = per(&alt);
    let p_ten = per(&ten);
    // ideal axial spring: aerostat (+ added mass + 1/3 tether mass) on a spring of stiffness YA/l
    let k = p.axial_stiffness_n() / p.length_m;
    let rho0 = air::isa_density(o0.altitude_m);
    let m_a = p.aerostat_mass_kg;
    let m_add = p.aerostat_added_mass_coeff * rho0 * p.aerostat_volume_m3();
    let m_t = p.linear_density_kg_m * p.length_m / 3.0;
    let tp = |m: f64| 2.0 * std::f64::consts::PI * (m / k).sqrt();
    eprintln!(
        "# gust: peak {} m/s, start {} s, rise {} s, hold {} s, fall {} s; N = {n}, dt = {dt} s, h = {:.2} ms",
        gust.peak_m_s,
        gust.start_s,
        gust.rise_s,
        gust.hold_s,
        gust.fall_s,
        d.max_substep_s() * 1e3
    );
    eprintln!(
        "# initial: inclination {:.3} deg, T_top {:.2} kN, T_ground {:.2} kN, along {:.1} m, alt {:.1} m",
        o0.inclination_rad.to_degrees(),
        o0.tension_top_n / 1e3,
        o0.tension_ground_n / 1e3,
        o0.along_track_m,
        o0.altitude_m
    );
    eprintln!("# peak inclination {:.3} deg at t = {:.1} s", pk_inc.to_degrees(), t_pk_inc);
    eprintln!(
        "# peak T_top {:.2} kN (+{:.1} %) at t = {:.1} s; peak T_ground {:.2} kN",
        pk_t / 1e3,
        100.0 * (pk_t / o0.tension_top_n - 1.0),
        t_pk_t,
        pk_tg / 1e3
    );
    eprintln!(
        "# oscillation period (DFT peak 10-60 s, 600 s after onset): altitude {:.1} s, T_top {:.1} s",
        p_alt, p_ten
    );
    eprintln!(
        "# ideal axial spring 2pi sqrt(m/(YA/l)): m_A {:.2} s, m_A+added {:.2} s, m_A+added+m_t/3 {:.2} s",
        tp(m_a),
        tp(m_a + m_add),
        tp(m_a + m_add + m_t)
    );
    eprintln!("# wall time {:.3?} for {t_end} s simulated", wall);
}
