//! The azimuth-drive figures: `cargo run --release -p drives --example azimuth_figures`
use drives::*;

fn main() {
    let fan = FanParams::default();
    let p = fan.propeller;
    println!("K_T = {:.3} kg m; cut-in {:.2} rpm", p.thrust_gain(), p.cut_in_speed() / RPM);
    for rpm in [120.0, 150.0, 200.0] {
        let f = p.thrust(rpm * RPM);
        println!(
            "thrust at {rpm} rpm: {f:.2} N (C_T {:.4}), torque {:.0} N m",
            p.thrust_coefficient(rpm * RPM),
            f * fan.moment_arm
        );
    }
    let w = WheelParams::default();
    println!("wheel momentum at 150 rpm: {:.1} N m s", w.momentum(150.0 * RPM));

    let new = || AzimuthDrive::new(AzimuthDriveParams::default(), AzimuthState::default());
    // wheel step 100 N m
    let mut d = new();
    let mut t63 = 0.0;
    for k in 1..=100 {
        d.step(1e-3, 100.0, 0.0);
        if t63 == 0.0 && d.actuator_torque() >= 63.2 {
            t63 = k as f64 * 1e-3;
        }
    }
    println!(
        "100 N m wheel step: 63 % at {:.1} ms (L/R {:.1} ms), {:.3} N m after 0.1 s",
        t63 * 1e3,
        w.motor.inductance / w.motor.resistance * 1e3,
        d.actuator_torque()
    );
    // saturation and unloading
    let mut d = new();
    let (mut t, h) = (0.0, 0.01);
    while !d.state.unloading {
        d.step(h, 100.0, 0.0);
        t += h;
    }
    let (ts, hs) = (t, d.wheel_momentum());
    let mut peak: f64 = 0.0;
    while d.state.unloading {
        d.step(h, 100.0, 0.0);
        t += h;
        peak = peak.min(d.wheel_torque());
    }
    println!("100 N m held: wheel saturates at {ts:.2} s ({hs:.0} N m s), braking torque {peak:.1} N m, stopped {:.2} s later", t - ts);
    // 500 N m step
    let mut d = new();
    let mut settle = 0.0;
    for k in 1..=500 {
        d.step(0.01, 500.0, 0.0);
        if (d.actuator_torque() - 500.0).abs() > 5.0 {
            settle = k as f64 * 0.01;
        }
    }
    println!(
        "500 N m step: within 1 % from {settle:.2} s, {:.3} N m at 5 s, fan 1 at {:.2} rpm, fan power {:.0} W",
        d.actuator_torque(),
        d.state.fans[0].propeller_speed(&fan) / RPM,
        d.powers()[1]
    );
    let mut d = new();
    for _ in 0..300 {
        d.step(0.01, 1e6, 0.0);
    }
    println!(
        "saturated fans: {:.0} N m at {:.2} rpm, {:.1} kW",
        d.actuator_torque(),
        d.state.fans[0].propeller_speed(&fan) / RPM,
        d.powers()[1] / 1e3
    );
    // communication step
    let mut a = new();
    let mut b = a.clone();
    let mut worst: f64 = 0.0;
    for k in 0..300 {
        let tau = [5000.0, 165.0, -60.0, -400.0][k / 75];
        a.step(0.1, tau, 50.0);
        for _ in 0..10 {
            b.step(0.01, tau, 50.0);
        }
        worst = worst.max((a.state.azimuth - b.state.azimuth).abs() / a.state.azimuth.abs().max(1e-9));
    }
    println!("h 0.1 vs 0.01 over 30 s: max relative azimuth difference {worst:.2e}");
}
