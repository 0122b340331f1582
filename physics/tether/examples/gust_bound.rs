//! Why Table 4.2's gust rates (elevation 1.13 °/s, azimuth 2.43 °/s) cannot come from a tethered
//! aerostat with the mass of Table 2.1: an order-of-magnitude bound from the equations of motion,
//! checked against the lumped-mass dynamic tether (thesis 4.5.2, Figs 4.8–4.11, Table 4.2).
//!
//! `cargo run --release -p tether --example gust_bound` prints a markdown section.
//!
//! Bound. The top element's direction is the direction of the tension at the aerostat. A transverse
//! disturbance travels down a string of tension T and mass per length μ at `c = √(T/μ)`; for an
//! outgoing wave the slope at the driven end is `θ' = v⊥/c` (string impedance `√(Tμ)`), so until
//! the wave returns from the ground (`2L/c`) the top inclination changes at `dθ/dt = a⊥/c`, and
//! the aerostat's transverse acceleration is at most the gust's extra drag over its mass plus
//! added mass: `a⊥ ≤ ΔD/(m + C_a ρ V)`. After reflections the inclination tends to the static
//! `atan(D/L)`, reached no faster than the aerostat can be displaced along the tether's length.
//! The only way to the thesis' rates is an inertia-free top: `θ = atan(D(t)/L)` following the
//! gust's rise directly, which needs `m + C_a ρ V` ≈ 0.
use tether::air::{isa_density, AirProfile};
use tether::*;

fn drag(rho: f64, p: &TetherParams, u: f64) -> f64 {
    0.5 * rho * p.aerostat_drag_coeff * p.aerostat_area_m2() * u * u
}

/// Largest |dθ/dt| (°/s) of the top inclination under a 1 − cos gust of `rise` s (10.5 m/s peak).
fn simulated_rate(p: TetherParams, rise: f64) -> (f64, f64) {
    let gust = DiscreteGust { peak_m_s: 10.5, start_s: 5.0, rise_s: rise, hold_s: 0.0, fall_s: rise };
    let inp0 = TetherInputs::baseline();
    let mut d =
        DynamicTether::new_at_equilibrium(p, IsaAir::default(), DynamicOptions::default(), &inp0).expect("static");
    let dt = 0.1;
    let mut prev = d.outputs().inclination_rad;
    let (mut worst, mut dmax) = (0.0f64, 0.0f64);
    let th0 = prev;
    for k in 1..=((2.0 * rise + 120.0) / dt) as usize {
        let t_mid = (k as f64 - 0.5) * dt;
        let o = d.step(dt, &TetherInputs { gust_along_m_s: gust.velocity(t_mid), ..inp0 });
        // rate over 1 s windows (the element's own ~1 s axial waves filtered)
        if k % 10 == 0 {
            worst = worst.max((o.inclination_rad - prev).abs().to_degrees());
            prev = o.inclination_rad;
        }
        dmax = dmax.max((o.inclination_rad - th0).abs().to_degrees());
    }
    (worst, dmax)
}

fn main() {
    let p = TetherParams::baseline();
    let inp = TetherInputs::baseline();
    let rho = isa_density(6000.0);
    let air = IsaAir::default();
    let u = air.wind_speed(6000.0).max(inp.wind_speed_ref_m_s);
    let added = p.aerostat_added_mass_coeff * rho * p.aerostat_volume_m3();
    let m_eff = p.aerostat_mass_kg + added;
    let l = inp.net_lift_n;
    let d0 = drag(rho, &p, u);
    let d1 = drag(rho, &p, u + 10.5);
    let dd = d1 - d0;
    let t = (l * l + d0 * d0).sqrt();
    let c = (t / p.linear_density_kg_m).sqrt();
    let a_max = dd / m_eff;
    let rate_wave = (a_max / c).to_degrees();
    let tau = m_eff / (rho * p.aerostat_drag_coeff * p.aerostat_area_m2() * u);
    let th0 = (d0 / l).atan().to_degrees();
    let th1 = (d1 / l).atan().to_degrees();
    // Inertia-free top following a 1 − cos rise of T seconds: max dθ/dt = max d/dt atan(D(u(t))/L).
    let qs_rate = |rise: f64| {
        let th = |s: f64| {
            let g = 10.5 * 0.5 * (1.0 - (std::f64::consts::PI * s / rise).cos());
            (drag(rho, &p, u + g) / l).atan().to_degrees()
        };
        (0..1000)
            .map(|k| (th((k + 1) as f64 * rise / 1000.0) - th(k as f64 * rise / 1000.0)) * 1000.0 / rise)
            .fold(0.0, f64::max)
    };
    println!("Order-of-magnitude bound (Table 2.1 aerostat, mean wind {u:.1} m/s at 6 km, ρ = {rho:.4} kg/m³, 10.5 m/s along-track gust):\n");
    println!("| quantity | value |");
    println!("|---|---|");
    println!(
        "| aerostat mass (B − L)/g + added mass 0.5 ρV | {:.1} t + {:.1} t = {:.1} t |",
        p.aerostat_mass_kg / 1e3,
        added / 1e3,
        m_eff / 1e3
    );
    println!(
        "| drag at the mean wind → at the gust peak | {:.1} kN → {:.1} kN (ΔD = {:.1} kN) |",
        d0 / 1e3,
        d1 / 1e3,
        dd / 1e3
    );
    println!(
        "| static top inclination atan(D/L), L = {:.1} kN | {th0:.1}° → {th1:.1}° (Fig 4.8: ≈ 14° ↔ 28°) |",
        l / 1e3
    );
    println!("| transverse wave speed c = √(T/μ) | {c:.0} m/s (round trip 2L/c = {:.1} s) |", 2.0 * p.length_m / c);
    println!("| drag relaxation time m_eff/(ρ C_D A u) | {tau:.1} s |");
    println!("| largest aerostat acceleration ΔD/m_eff | {a_max:.2} m/s² |");
    println!(
        "| **bound on dθ/dt = a⊥/c** | **{rate_wave:.3} °/s** (Table 4.2 elevation: 1.13 °/s, {:.0}× more) |",
        1.13 / rate_wave
    );
    println!(
        "| inertia-free top, 1 − cos rise 10 s / 20 s / 300 s | {:.2} / {:.2} / {:.3} °/s |",
        qs_rate(10.0),
        qs_rate(20.0),
        qs_rate(300.0)
    );
    // rise time at which the inertia-free top reaches Table 4.2's 1.13 °/s (rate ∝ 1/rise)
    let (mut lo, mut hi) = (1.0, 300.0);
    for _ in 0..50 {
        let m = 0.5 * (lo + hi);
        if qs_rate(m) > 1.13 {
            lo = m
        } else {
            hi = m
        }
    }
    println!("| rise giving the inertia-free top Table 4.2's 1.13 °/s | {:.1} s |", 0.5 * (lo + hi));
    let f_teth = 0.5 * rho * p.normal_drag_coeff * p.diameter_m * ((u + 10.5).powi(2) - u * u);
    println!("| the gust's extra drag on the bare tether (normal flow) | {:.2} N/m, {:.1} kN over the length; it accelerates the 0.58 kg/m tether directly, which the a⊥/c bound omits |", f_teth, f_teth * p.length_m / 1e3);
    println!();
    println!("Lumped-mass dynamic tether (50 elements, from the mean-wind equilibrium), largest top-inclination rate over 1 s windows and largest change:\n");
    println!("| gust rise | Table 2.1 aerostat + added mass | same without added mass |");
    println!("|---|---|---|");
    let light = TetherParams { aerostat_added_mass_coeff: 0.0, ..p };
    for rise in [10.0, 20.0, 300.0] {
        let (r, dm) = simulated_rate(p, rise);
        let (rl, dl) = simulated_rate(light, rise);
        println!("| {rise:.0} s | {r:.3} °/s (Δθ {dm:.1}°) | {rl:.3} °/s (Δθ {dl:.1}°) |");
    }
    println!();
    println!(
        "Reference frame: Table 4.2's azimuth/elevation ratio 2.43/1.13 = {:.2} equals tan 65° = {:.2}, the geometric amplification of a tether rotation into the array azimuth at its Fig 4.10 maximum (α_p = 90°, ε_p = 65°, eq 4.28); both rates therefore stand for one top-element rate of ≈ 1.13 °/s.",
        2.43 / 1.13,
        65f64.to_radians().tan()
    );
}
