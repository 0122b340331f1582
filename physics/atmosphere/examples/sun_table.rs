//! Prints hourly PSA Sun positions as CSV for tools/compare_spa.py:
//! `cargo run --release -p atmosphere --example sun_table -- YEAR LAT LON [2001|2020]`
use atmosphere::{sun_position_psa, UtcDateTime, PSA_2001, PSA_2020};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let year: i32 = a.get(1).map_or(2026, |s| s.parse().unwrap());
    let lat: f64 = a.get(2).map_or(50.93, |s| s.parse().unwrap());
    let lon: f64 = a.get(3).map_or(-1.40, |s| s.parse().unwrap());
    let c = if a.get(4).map(String::as_str) == Some("2001") { PSA_2001 } else { PSA_2020 };
    let jd0 = UtcDateTime::new(year, 1, 1, 0, 0, 0.0).julian_date();
    let jd1 = UtcDateTime::new(year + 1, 1, 1, 0, 0, 0.0).julian_date();
    println!("unix_s,zenith_deg,azimuth_deg");
    let mut k = 0;
    loop {
        let jd = jd0 + k as f64 / 24.0;
        if jd >= jd1 {
            break;
        }
        let p = sun_position_psa(jd, lat.to_radians(), lon.to_radians(), &c);
        println!("{},{:.9},{:.9}", (jd - 2_440_587.5) * 86_400.0, p.zenith.to_degrees(), p.azimuth.to_degrees());
        k += 1;
    }
}
