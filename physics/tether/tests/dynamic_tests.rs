//! Dynamic lumped-mass model: equilibrium hold, state save/restore, arbitrary dt, axial-spring
//! period (2.3) and the along-track gust (4.5.2, Fig 4.8).
use tether::*;

fn start(n: usize) -> (DynamicTether, TetherInputs, StaticSolution) {
    let p = TetherParams::baseline();
    let inp = TetherInputs::baseline();
    let air = IsaAir::default();
    let s = solve_static(&p, &air, &inp, &StaticOptions { n_elements: n, ..Default::default() }).unwrap();
    let d =
        DynamicTether::from_static(p, air, DynamicOptions { n_elements: n, ..Default::default() }, &s, &inp).unwrap();
    (d, inp, s)
}

fn hold_for_an_hour(n: usize) {
    let (mut d, inp, s) = start(n);
    let inc0 = s.outputs().inclination_rad;
    let t0 = s.outputs().tension_top_n;
    let mut worst: f64 = 0.0;
    for _ in 0..360 {
        let o = d.step(10.0, &inp);
        worst = worst.max((o.inclination_rad - inc0).abs());
        assert!((o.tension_top_n - t0).abs() / t0 < 0.01);
    }
    assert!((d.time() - 3600.0).abs() < 1e-9);
    assert!(worst.to_degrees() < 0.1, "N={n}: drift {} deg", worst.to_degrees());
}

/// At rest in steady wind the dynamic model stays within 0.1° of the static solution for an hour
/// (N = 20: cheap enough for debug builds; the N = 50 version is below, `--ignored`).
#[test]
fn at_rest_one_hour_n20() {
    hold_for_an_hour(20);
}

/// Same with Redi's 50 elements (run with `cargo test --release -p tether -- --ignored`).
#[test]
#[ignore = "slow in debug; run with --release -- --ignored. Always checked through the release FMU: tests/python/test_tether.py::test_dynamic_at_rest_stays_on_the_static_solution_for_an_hour"]
fn at_rest_one_hour_n50() {
    hold_for_an_hour(50);
}

#[test]
fn default_is_50_elements_51_nodes() {
    let p = TetherParams::baseline();
    let d =
        DynamicTether::new_at_equilibrium(p, IsaAir::default(), DynamicOptions::default(), &TetherInputs::baseline())
            .unwrap();
    assert_eq!(d.n_elements(), 50);
    assert_eq!(d.node_positions().len(), 51);
    assert!(d.max_substep_s() > 1e-3 && d.max_substep_s() < 0.05);
}

#[test]
fn state_roundtrip_and_clone() {
    let (mut d, inp, _) = start(10);
    let g = TetherInputs { gust_along_m_s: 5.0, ..inp };
    d.step(7.3, &g);
    let saved = d.to_vec();
    assert_eq!(saved.len(), d.state_len());
    let snap = d.clone();
    let a = d.step(12.0, &g);
    // restore into the advanced instance and redo: bit-identical
    d.from_slice(&saved).unwrap();
    let b = d.step(12.0, &g);
    assert_eq!(a, b);
    // clone is an independent full copy
    let mut c = snap.clone();
    let cc = c.step(12.0, &g);
    assert_eq!(a, cc);
    // wrong lengths are rejected
    assert!(d.from_slice(&saved[1..]).is_err());
    let mut other = start(12).0;
    assert!(other.from_slice(&saved).is_err());
}

#[test]
fn any_dt() {
    let (mut a, inp, _) = start(10);
    let mut b = a.clone();
    let g = TetherInputs { gust_along_m_s: 3.0, ..inp };
    for _ in 0..100 {
        a.step(0.1, &g);
    }
    let oa = a.outputs();
    let ob = b.step(10.0, &g);
    assert!((a.time() - b.time()).abs() < 1e-9);
    assert!((oa.inclination_rad - ob.inclination_rad).abs() < 1e-5);
    assert!((oa.tension_top_n - ob.tension_top_n).abs() / oa.tension_top_n < 1e-3);
    b.step(0.0, &g); // dt = 0 is a no-op
    assert_eq!(b.outputs(), ob);
}

/// Period of the axial (bounce) mode vs an ideal axial spring, T = 2π √(m/(Y A/l)) (thesis 2.3:
/// Redi found the tension oscillations close to the ideal axial spring period). Excited by a step
/// of net lift; m = aerostat + added mass + a third of the tether.
#[test]
fn axial_spring_period() {
    let (mut d, inp, _) = start(50);
    let step_lift = TetherInputs { net_lift_n: inp.net_lift_n * 1.1, ..inp };
    // sample the altitude every 1 s for 300 s
    let mut z = Vec::new();
    for _ in 0..300 {
        z.push(d.step(1.0, &step_lift).altitude_m);
    }
    // remove the slow (overdamped pendulum) drift with a centred 31 s moving average, then take
    // the upward zero crossings
    let w = 15;
    let hp: Vec<f64> = (0..z.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(w), (i + w + 1).min(z.len()));
            z[i] - z[a..b].iter().sum::<f64>() / (b - a) as f64
        })
        .collect();
    let mut cross = Vec::new();
    for i in w..z.len() - w - 1 {
        if hp[i] < 0.0 && hp[i + 1] >= 0.0 {
            cross.push(i as f64 + hp[i] / (hp[i] - hp[i + 1]));
        }
    }
    assert!(cross.len() >= 3, "crossings {cross:?}");
    let period = (cross[cross.len() - 1] - cross[0]) / (cross.len() - 1) as f64;
    let p = d.params();
    let k = p.axial_stiffness_n() / p.length_m;
    let rho = air::isa_density(d.outputs().altitude_m);
    let m = p.aerostat_mass_kg
        + p.aerostat_added_mass_coeff * rho * p.aerostat_volume_m3()
        + p.linear_density_kg_m * p.length_m / 3.0;
    let ideal = 2.0 * std::f64::consts::PI * (m / k).sqrt();
    assert!((period - ideal).abs() / ideal < 0.1, "period {period} s vs ideal {ideal} s");
}

/// The 10.5 m/s along-track gust raises the top inclination from ~15.8° towards ~29° (Fig 4.8)
/// and the tension by ~10 % (Redi: +9 %), then the tether returns. Gust: 1 − cos rise and fall,
/// 300 s each (the thesis gives only the peak; see README for the duration sensitivity).
#[test]
fn gust_response() {
    let (mut d, inp, s) = start(50);
    let o0 = s.outputs();
    let gust = DiscreteGust::one_minus_cosine(10.5, 0.0, 600.0);
    let dt = 0.5;
    let (mut pk_inc, mut pk_t) = (0.0f64, 0.0f64);
    let mut t = 0.0;
    while t < 900.0 {
        let o = d.step(dt, &TetherInputs { gust_along_m_s: gust.velocity(t + 0.5 * dt), ..inp });
        t += dt;
        pk_inc = pk_inc.max(o.inclination_rad);
        pk_t = pk_t.max(o.tension_top_n);
    }
    let pk_deg = pk_inc.to_degrees();
    assert!(pk_deg > 25.0 && pk_deg < 33.0, "peak inclination {pk_deg}");
    let rise = pk_t / o0.tension_top_n - 1.0;
    assert!(rise > 0.04 && rise < 0.2, "tension rise {rise}");
    let o = d.outputs();
    assert!(o.inclination_rad.to_degrees() < pk_deg - 5.0);
}
