//! `build_at_equilibrium_reusing`: an importer's initialisation sweeps keep the mesh while the
//! equilibrium it gives stays within the rebuild tolerance, and the result is then exactly that
//! mesh's equilibrium; without a mesh to reuse it is exactly `build_at_equilibrium`.

use std::sync::Arc;
use thermal_physics::*;

fn cfg() -> Config {
    Config { n_elements: 120, ..Config::default() }
}

fn sunny(sun: [f64; 3]) -> Inputs {
    Inputs {
        direct: 1100.0,
        diffuse: 30.0,
        reflected: 17.42,
        sun,
        t_air: 254.87,
        p_air: 48_022.7,
        rh: 0.4077,
        t_ground: 283.0,
        ..Inputs::default()
    }
}

#[test]
fn without_a_previous_mesh_the_result_is_build_at_equilibrium() {
    let (c, inp) = (cfg(), sunny([0.16, -0.77, 0.61]));
    let (m, s, _) = build_at_equilibrium(&c, &inp).unwrap();
    let (mr, sr, _) = build_at_equilibrium_reusing(&c, &inp, None).unwrap();
    assert_eq!(m.membrane_vb.to_bits(), mr.membrane_vb.to_bits());
    assert_eq!(s.x, sr.x);
}

#[test]
fn a_sweep_that_moves_the_sun_keeps_the_mesh() {
    let c = cfg();
    let first = sunny([0.16, -0.77, 0.61]);
    let (m1, _, _) = build_at_equilibrium_reusing(&c, &first, None).unwrap();
    // the next sweep: the Sun seen from a slightly re-pointed body, and a warmer air mass
    let second = Inputs { sun: [0.17, -0.77, 0.61], t_air: 255.0, ..first };
    let (m2, s2, _) = build_at_equilibrium_reusing(&c, &second, Some(&m1)).unwrap();
    assert!(Arc::ptr_eq(&m1, &m2), "the mesh was rebuilt");
    // exactly the equilibrium of that mesh
    let mut ws = Workspace::default();
    let direct = m1.equilibrium(&mut ws, &second, None).unwrap();
    assert_eq!(s2.x, direct.x);
    // and close to a fresh build for these inputs: the mesh differs by less than the rebuild
    // tolerance (0.5 % of the envelope volume) in ballonet volume
    let (mf, sf, _) = build_at_equilibrium(&c, &second).unwrap();
    let (o2, of) = (m2.outputs(&second, &s2), mf.outputs(&second, &sf));
    let va = 4.0 / 3.0 * std::f64::consts::PI * c.radius.powi(3);
    assert!((m2.geom.ballonet_volume() - mf.geom.ballonet_volume()).abs() <= 0.005 * va);
    assert!((o2.t_gas - of.t_gas).abs() < 0.05, "{} vs {}", o2.t_gas, of.t_gas);
    assert!((o2.superpressure - of.superpressure).abs() < 0.01 * of.superpressure.abs(), "{o2:?} vs {of:?}");
}

#[test]
fn a_changed_configuration_or_a_far_volume_rebuilds_the_mesh() {
    let c = cfg();
    let inp = sunny([0.16, -0.77, 0.61]);
    let (m1, _, _) = build_at_equilibrium_reusing(&c, &inp, None).unwrap();
    let c2 = Config { helium_mass: c.helium_mass * 1.2, ..c.clone() };
    let (m2, _, _) = build_at_equilibrium_reusing(&c2, &inp, Some(&m1)).unwrap();
    assert!(!Arc::ptr_eq(&m1, &m2));
    // same configuration, but air so much denser that the ballonet must change by far more than
    // the tolerance: a new mesh
    let dense = Inputs { p_air: inp.p_air * 1.3, ..inp };
    let (m3, s3, _) = build_at_equilibrium_reusing(&c, &dense, Some(&m1)).unwrap();
    assert!(!Arc::ptr_eq(&m1, &m3), "{} -> {}", m1.geom.ballonet_volume(), m3.geom.ballonet_volume());
    let (mf, sf, _) = build_at_equilibrium(&c, &dense).unwrap();
    assert_eq!(m3.membrane_vb.to_bits(), mf.membrane_vb.to_bits());
    assert_eq!(s3.x, sf.x);
}
