//! The structured solver (block-circulant radiosity operator, Woodbury-preconditioned Newton)
//! against the dense reference (`Radiosity::Dense`: n×n operator, dense LU).

use std::f64::consts::PI;
use thermal_physics::mesh::{dot, membrane_height, scale, sub, Geometry};
use thermal_physics::viewfactor::{sphere_quadrature_d5, Enclosure};
use thermal_physics::*;

fn geometry(n: usize, vbf: f64) -> Geometry {
    let r = 32.5;
    Geometry::new(r, n, PI / 3.0, membrane_height(r, vbf * 4.0 / 3.0 * PI * r.powi(3)))
}

/// Inside a sphere the view factor between two envelope elements is A_k/(4πr²) whatever their
/// positions (rank one): the double quadrature of cos θ_i cos θ_k / (π d²) over pairs of
/// elements (far, near, adjacent) gives the factor the dense build uses, to the quadrature's 1e-9.
#[test]
fn envelope_view_factors_are_the_rank_one_sphere_identity() {
    let g = geometry(300, 0.2);
    let enc = Enclosure::build(&g, true, 0.9, 0.9);
    let n = enc.n();
    let s = 4.0 * PI * g.radius * g.radius;
    let env: Vec<usize> = (0..g.envelope.len()).filter(|&i| g.envelope[i].above).collect();
    let (mut pi, mut pk) = (Vec::new(), Vec::new());
    let mut checked = 0;
    for &(a, b) in &[(0usize, 1usize), (3, 40), (10, 150), (5, env.len() - 1), (77, 78)] {
        let (ia, ib) = (env[a], env[b]);
        sphere_quadrature_d5(&g, &g.envelope[ia], 1, &mut pi);
        sphere_quadrature_d5(&g, &g.envelope[ib], 1, &mut pk);
        let mut f = 0.0;
        for &(p, wp) in &pi {
            for &(q, wq) in &pk {
                let d = sub(q, p);
                let d2 = dot(d, d);
                // inward normals −p/r, −q/r
                let ci = dot(scale(p, -1.0 / g.radius), d) / d2.sqrt();
                let ck = -dot(scale(q, -1.0 / g.radius), d) / d2.sqrt();
                f += wp * wq * ci * ck / (PI * d2);
            }
        }
        f /= g.envelope[ia].area;
        let identity = g.envelope[ib].area / s;
        assert!((f / identity - 1.0).abs() < 1e-9, "{a}->{b}: quadrature {f:e}, A_k/(4πr²) {identity:e}");
        assert_eq!(enc.phi[a * n + b], identity, "{a}->{b}: the dense build's factor");
        checked += 1;
    }
    assert_eq!(checked, 5);
}

/// The block-circulant operator is the dense radiosity operator R = diag(A)(Φ − I)M⁻¹, entry by
/// entry, to 1e-10 of its largest entry (gas and ballonet enclosures, two meshes and membranes).
#[test]
fn circulant_operator_equals_the_dense_one() {
    let full = !cfg!(debug_assertions);
    let cases: &[(usize, f64)] = if full { &[(120, 0.1), (300, 0.3)] } else { &[(120, 0.1)] };
    for &(n, vbf) in cases {
        let g = geometry(n, vbf);
        for upper in [true, false] {
            let dense = Enclosure::build(&g, upper, 0.9, 0.8);
            let circ = Enclosure::build_as(&g, upper, 0.9, 0.8, Radiosity::Structured);
            let c = circ.circ.as_ref().expect("the mesh has the rotation symmetry");
            assert_eq!(circ.nodes, dense.nodes);
            let r = c.to_dense();
            let big = dense.r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let diff = r.iter().zip(&dense.r).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            println!(
                "n={n} upper={upper}: |R_circ − R_dense| {diff:.2e} of {big:.2e}, {} classes × {} meridians",
                c.n_classes, c.n_meridians
            );
            assert!(diff < 1e-10 * big, "n={n} upper={upper}: {diff:e} of {big:e}");
            // the mode blocks are Hermitian (R symmetric by reciprocity): only their upper
            // triangles are kept, so the built blocks must be so to rounding
            assert!(c.hermitian_defect < 1e-12, "n={n} upper={upper}: Hermitian to {:e}", c.hermitian_defect);
            let sym = (0..dense.n())
                .flat_map(|i| (0..dense.n()).map(move |k| (i, k)))
                .map(|(i, k)| (dense.r[i * dense.n() + k] - dense.r[k * dense.n() + i]).abs())
                .fold(0.0, f64::max);
            assert!(sym < 1e-12 * big, "the dense R is symmetric to {sym:e} of {big:e}");
            assert!((circ.raw_defect_max - dense.raw_defect_max).abs() < 1e-12);
            let m = dense.n();
            for i in 0..m {
                assert!((circ.self_term(i) - dense.r[i * m + i]).abs() < 1e-10 * big);
            }
            // an isothermal enclosure exchanges nothing, and the operator conserves energy exactly
            let e = vec![300.0; m];
            let mut q = vec![0.0; m];
            circ.absorbed(&e, &mut q);
            assert!(
                q.iter().all(|x| x.abs() < 1e-9 * big * 300.0),
                "{:e}",
                q.iter().fold(0.0f64, |a, b| a.max(b.abs()))
            );
            let e: Vec<f64> = (0..m).map(|i| 200.0 + 50.0 * (i as f64 * 0.37).sin()).collect();
            q.fill(0.0);
            circ.absorbed(&e, &mut q);
            let gross: f64 = q.iter().map(|x| x.abs()).sum();
            assert!(q.iter().sum::<f64>().abs() < 1e-13 * gross, "{:e} of {gross:e}", q.iter().sum::<f64>());
        }
    }
}

/// The mode blocks' rows keep only the span of entries reaching `DROP_BELOW` (1e-14) of the
/// largest: the product equals the one with every entry kept to 1e-13 of the exchanged power
/// (the operator's own rounding against the dense build is ~1e-13 of its largest entry), the
/// isothermal enclosure still exchanges nothing, and at a fine mesh most high-mode entries go.
#[test]
fn dropped_block_entries_leave_the_product_to_rounding() {
    let n = if cfg!(debug_assertions) { 300 } else { 1200 };
    let g = geometry(n, 0.3);
    for upper in [true, false] {
        let kept = Enclosure::build_structured(&g, upper, 0.9, 0.8, thermal_physics::circulant::DROP_BELOW);
        let full = Enclosure::build_structured(&g, upper, 0.9, 0.8, 0.0);
        let (ck, cf) = (kept.circ.as_ref().unwrap(), full.circ.as_ref().unwrap());
        assert_eq!(cf.kept_fraction, 1.0);
        assert!(ck.dropped_max < thermal_physics::circulant::DROP_BELOW, "{:e}", ck.dropped_max);
        let m = kept.n();
        let e: Vec<f64> = (0..m).map(|i| 5.67e-8 * (280.0 + 40.0 * (i as f64 * 0.37).sin()).powi(4)).collect();
        let (mut qk, mut qf) = (vec![0.0; m], vec![0.0; m]);
        kept.absorbed(&e, &mut qk);
        full.absorbed(&e, &mut qf);
        let gross: f64 = qf.iter().map(|x| x.abs()).sum();
        let diff = qk.iter().zip(&qf).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        println!(
            "n={n} upper={upper}: kept {:.3} of the entries, |ΔQ| {diff:.2e} of Σ|Q| {gross:.2e}",
            ck.kept_fraction
        );
        assert!(diff < 1e-13 * gross, "upper={upper}: {diff:e} of {gross:e}");
        assert!(qk.iter().sum::<f64>().abs() < 1e-13 * gross);
        if !cfg!(debug_assertions) && upper {
            assert!(ck.kept_fraction < 0.9, "{}", ck.kept_fraction);
        }
    }
}

fn noon() -> Inputs {
    Inputs { direct: 1000.0, diffuse: 60.0, reflected: 40.0, ..Inputs::default() }
}

fn config(n: usize, how: Radiosity) -> Config {
    let mut c = Config { n_elements: n, ..Config::default() };
    c.solver.radiosity = how;
    c
}

/// The equilibrium at dawn and two hours into sunlight (60 s communication steps): the structured
/// solver gives the dense solver's temperatures within 1e-5 K and pressures within 1e-3 Pa (the
/// reference day's tolerances), at 150 and 300 elements (debug builds: 150 elements, 20 minutes).
#[test]
fn structured_solver_matches_the_dense_one() {
    let full = !cfg!(debug_assertions);
    let (meshes, steps): (&[usize], usize) = if full { (&[150, 300], 120) } else { (&[150], 20) };
    for &n in meshes {
        let dawn = Inputs::default();
        let (md, mut sd, mut wd) = build_at_equilibrium(&config(n, Radiosity::Dense), &dawn).unwrap();
        let (ms, mut ss, mut wsx) = build_at_equilibrium(&config(n, Radiosity::Structured), &dawn).unwrap();
        assert!(md.encl[0].circ.is_none() && ms.encl[0].circ.is_some());
        let cmp = |sd: &State, ss: &State, when: &str| {
            let dt = sd.x.iter().zip(&ss.x).enumerate().filter(|&(i, _)| i != md.layout.m_ballonet());
            let dtmax = dt.map(|(_, (a, b))| (a - b).abs()).fold(0.0, f64::max);
            let (od, os) = (md.outputs(&noon(), sd), ms.outputs(&noon(), ss));
            let dp = (od.pressure - os.pressure).abs();
            println!("n={n} {when}: max |ΔT| {dtmax:.2e} K, |Δp| {dp:.2e} Pa");
            assert!(dtmax < 1e-5 && dp < 1e-3, "n={n} {when}: {dtmax:e} K, {dp:e} Pa");
            assert_eq!(sd.empty, ss.empty);
        };
        cmp(&sd, &ss, "equilibrium");
        for _ in 0..steps {
            sd = md.advance(&mut wd, &noon(), &sd, 60.0).unwrap();
            ss = ms.advance(&mut wsx, &noon(), &ss, 60.0).unwrap();
        }
        cmp(&sd, &ss, "in sunlight");
    }
}

/// Restore: a state taken mid-run and continued with a fresh workspace (the Jacobian rebuilt
/// from the state's key, the structured preconditioner included) gives the uninterrupted run's
/// bits.
#[test]
fn structured_solver_restores_bit_for_bit() {
    let cfg = config(200, Radiosity::Structured);
    let (m, s0, mut ws) = build_at_equilibrium(&cfg, &Inputs::default()).unwrap();
    let mut s = s0;
    for _ in 0..5 {
        s = m.advance(&mut ws, &noon(), &s, 60.0).unwrap();
    }
    let saved = s.clone();
    for _ in 0..5 {
        s = m.advance(&mut ws, &noon(), &s, 60.0).unwrap();
    }
    let mut ws2 = Workspace::default();
    let mut r = saved;
    for _ in 0..5 {
        r = m.advance(&mut ws2, &noon(), &r, 60.0).unwrap();
    }
    let bits = |s: &State| s.x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&s), bits(&r));
    assert_eq!(s.ledger, r.ledger);
}
