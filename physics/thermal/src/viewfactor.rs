//! View factors and the internal-radiation (radiosity) operator, eqs 5.29–5.35.
//!
//! Two enclosures: the lifting gas (envelope elements above the membrane + the membrane's upper
//! face) and the ballonet (envelope below + the membrane's lower face). Envelope–envelope view
//! factors are exact for a sphere, Φ_ik = A_k/(4πr²) (self-view included); membrane–envelope
//! factors are integrated numerically: the point-to-polygon factor (Lambert's contour formula,
//! exact for a flat triangle) averaged over sub-triangle points of the membrane element; the
//! envelope→membrane factors follow from reciprocity. The tiny row-sum defect left by the
//! quadrature (a degree-5 rule on the envelope sub-triangles; reported in `raw_defect_max`) is put
//! on the diagonal, which keeps reciprocity exact and makes the operator conserve energy exactly.

use crate::mesh::{add, cross, dot, norm, scale, sub, Geometry, V3};
#[allow(unused_imports)]
use crate::mesh::Surface;
use faer::linalg::solvers::DenseSolveCore;
use faer::Mat;
use serde::{Deserialize, Serialize};

/// View factor from a differential area at `p` (unit normal `n`) to a flat polygon fully on the
/// front side of the plane through `p` (Lambert / Hottel contour formula).
pub fn point_to_polygon(p: V3, n: V3, poly: &[V3]) -> f64 {
    let m = poly.len();
    let mut s = 0.0;
    for k in 0..m {
        let a = sub(poly[k], p);
        let b = sub(poly[(k + 1) % m], p);
        let c = cross(a, b);
        let cn = norm(c);
        if cn < 1e-300 {
            continue;
        }
        let gamma = cn.atan2(dot(a, b));
        s += gamma * dot(n, c) / cn;
    }
    (s / (2.0 * std::f64::consts::PI)).abs()
}

/// Points and weights (sub-areas) of a triangle split 4^level times.
pub fn triangle_points(v: [V3; 3], level: u32, out: &mut Vec<(V3, f64)>) {
    if level == 0 {
        let c = scale(add(add(v[0], v[1]), v[2]), 1.0 / 3.0);
        let a = 0.5 * norm(cross(sub(v[1], v[0]), sub(v[2], v[0])));
        out.push((c, a));
        return;
    }
    let m = |a: V3, b: V3| scale(add(a, b), 0.5);
    let (m01, m12, m20) = (m(v[0], v[1]), m(v[1], v[2]), m(v[2], v[0]));
    triangle_points([v[0], m01, m20], level - 1, out);
    triangle_points([m01, v[1], m12], level - 1, out);
    triangle_points([m20, m12, v[2]], level - 1, out);
    triangle_points([m01, m12, m20], level - 1, out);
}

/// Quadrature points (physical point, weight) of a sphere element for the envelope→membrane
/// integrals: the parameter triangle(s) split 4^level times, each sub-triangle integrated with the
/// 7-point degree-5 Dunavant rule and the exact density r² sin θ at every node, weights normalised
/// to the exact area. (The centroid rule of `Geometry::quadrature` is only second order; its
/// systematic error over the far bands dominated the membrane rows, which see the whole cap.)
pub fn sphere_quadrature_d5(g: &Geometry, e: &crate::mesh::Element, level: u32, out: &mut Vec<(V3, f64)>) {
    const B: [[f64; 3]; 7] = [
        [1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0],
        [0.059715871789770, 0.470142064105115, 0.470142064105115],
        [0.470142064105115, 0.059715871789770, 0.470142064105115],
        [0.470142064105115, 0.470142064105115, 0.059715871789770],
        [0.797426985353087, 0.101286507323456, 0.101286507323456],
        [0.101286507323456, 0.797426985353087, 0.101286507323456],
        [0.101286507323456, 0.101286507323456, 0.797426985353087],
    ];
    const W: [f64; 7] = [
        0.225,
        0.132394152788506,
        0.132394152788506,
        0.132394152788506,
        0.125939180544827,
        0.125939180544827,
        0.125939180544827,
    ];
    out.clear();
    let tris = e.sub_triangles(level);
    let mut wsum = 0.0;
    for t in &tris {
        let pa = 0.5 * ((t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1])).abs();
        for (b, w) in B.iter().zip(W) {
            let u = b[0] * t[0][0] + b[1] * t[1][0] + b[2] * t[2][0];
            let f = b[0] * t[0][1] + b[1] * t[1][1] + b[2] * t[2][1];
            let wt = pa * w * u.sin();
            wsum += wt;
            out.push((g.point(e.surface, u, f), wt));
        }
    }
    for q in out.iter_mut() {
        q.1 *= e.area / wsum;
    }
}

/// One radiation enclosure.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Enclosure {
    /// Radiative node index of each member (envelope index, or n_envelope + membrane index).
    pub nodes: Vec<usize>,
    pub area: Vec<f64>,
    pub eps: Vec<f64>,
    /// View factors Φ_ik, row-major n×n.
    pub phi: Vec<f64>,
    /// Largest |1 − Σ_k Φ_ik| before the diagonal correction.
    pub raw_defect_max: f64,
    /// Net absorbed internal radiation operator: Q_INT = R σT⁴ (row-major n×n).
    pub r: Vec<f64>,
}

impl Enclosure {
    pub fn n(&self) -> usize {
        self.nodes.len()
    }
    /// Builds the gas (`upper = true`) or ballonet enclosure.
    pub fn build(g: &Geometry, upper: bool, eps_env: f64, eps_mem: f64) -> Enclosure {
        let ne = g.envelope.len();
        let r2 = 4.0 * std::f64::consts::PI * g.radius * g.radius;
        let env: Vec<usize> = (0..ne).filter(|&i| g.envelope[i].above == upper).collect();
        let mem: Vec<usize> = if env.is_empty() { vec![] } else { (0..g.membrane.len()).collect() };
        let n_e = env.len();
        let n = n_e + mem.len();
        let mut nodes: Vec<usize> = env.clone();
        nodes.extend(mem.iter().map(|&j| ne + j));
        let mut area: Vec<f64> = env.iter().map(|&i| g.envelope[i].area).collect();
        area.extend(mem.iter().map(|&j| g.membrane[j].area));
        let mut eps = vec![eps_env; n_e];
        eps.extend(std::iter::repeat(eps_mem).take(mem.len()));
        let mut phi = vec![0.0; n * n];
        for a in 0..n_e {
            for b in 0..n_e {
                phi[a * n + b] = area[b] / r2;
            }
        }
        // envelope→membrane by quadrature over the envelope patch (points on the sphere, inward
        // normal) of the point-to-polygon factor; membrane→envelope by reciprocity
        let im = g.membrane_ring;
        let polys: Vec<Vec<V3>> = mem
            .iter()
            .map(|&j| {
                let mut p = Vec::new();
                g.polygon(&g.membrane[j], crate::mesh::DISC_RIM_SAMPLES, &mut p);
                p
            })
            .collect();
        let mut pts = Vec::new();
        for (ie, &i) in env.iter().enumerate() {
            let el = &g.envelope[i];
            // distance in bands from the membrane ring
            let d = if upper { im as isize - 1 - el.band as isize } else { el.band as isize - im as isize };
            // degree-5 rule per sub-triangle: the far bands are converged to ~1e-8 at level 0; the
            // ring band (the rim membrane cells' near-singular integrand) needs the refinement
            let level = match d {
                0 => 3,
                1 => 2,
                2 => 1,
                _ => 0,
            };
            sphere_quadrature_d5(g, el, level, &mut pts);
            for (jm, &j) in mem.iter().enumerate() {
                let mut f = 0.0;
                for &(p, w) in &pts {
                    let nin = scale(p, -1.0 / g.radius);
                    f += w * point_to_polygon(p, nin, &polys[jm]);
                }
                let fij = f / el.area;
                phi[ie * n + n_e + jm] = fij;
                phi[(n_e + jm) * n + ie] = el.area * fij / g.membrane[j].area;
            }
        }
        let mut raw = 0.0f64;
        for a in 0..n {
            let s: f64 = phi[a * n..(a + 1) * n].iter().sum();
            raw = raw.max((1.0 - s).abs());
            phi[a * n + a] += 1.0 - s;
        }
        // radiosity: M J = σT⁴ with M_ik = (δ_ik − (1 − ε_i) Φ_ik)/ε_i (eqs 5.33–5.34, self-view kept);
        // Q_INT,i = A_i (G_i − J_i), G = Φ J (eq 5.31) ⇒ R = diag(A) (Φ − I) M⁻¹.
        let mut r = vec![0.0; n * n];
        if n > 0 {
            let m = Mat::<f64>::from_fn(n, n, |i, k| ((if i == k { 1.0 } else { 0.0 }) - (1.0 - eps[i]) * phi[i * n + k]) / eps[i]);
            let minv = m.partial_piv_lu().inverse();
            let pm = Mat::<f64>::from_fn(n, n, |i, k| area[i] * (phi[i * n + k] - if i == k { 1.0 } else { 0.0 }));
            let rm = &pm * &minv;
            for i in 0..n {
                for k in 0..n {
                    r[i * n + k] = rm[(i, k)];
                }
            }
        }
        Enclosure { nodes, area, eps, phi, raw_defect_max: raw, r }
    }

    /// Largest reciprocity error |A_i Φ_ik − A_k Φ_ki| / max(A_i Φ_ik).
    pub fn reciprocity_error(&self) -> f64 {
        let n = self.n();
        let mut e = 0.0f64;
        let mut big = 0.0f64;
        for i in 0..n {
            for k in 0..n {
                let x = self.area[i] * self.phi[i * n + k];
                big = big.max(x.abs());
                e = e.max((x - self.area[k] * self.phi[k * n + i]).abs());
            }
        }
        e / big.max(1e-300)
    }
    /// Largest |1 − Σ_k Φ_ik| after the correction.
    pub fn summation_error(&self) -> f64 {
        let n = self.n();
        (0..n).map(|i| (1.0 - self.phi[i * n..(i + 1) * n].iter().sum::<f64>()).abs()).fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::membrane_height;
    use std::f64::consts::PI;

    #[test]
    fn lambert_formula_matches_a_coaxial_disc() {
        // differential area facing a coaxial square of half-side s at height hgt: compare with the
        // closed form for a parallel rectangle corner factor ×4.
        let (s, hgt) = (1.0f64, 2.0f64);
        let poly = [[-s, -s, hgt], [s, -s, hgt], [s, s, hgt], [-s, s, hgt]];
        let f = point_to_polygon([0.0; 3], [0.0, 0.0, 1.0], &poly);
        let (x, y) = (s / hgt, s / hgt);
        let corner = 1.0 / (2.0 * PI)
            * (x / (1.0 + x * x).sqrt() * (y / (1.0 + x * x).sqrt()).atan()
                + y / (1.0 + y * y).sqrt() * (x / (1.0 + y * y).sqrt()).atan());
        assert!((f - 4.0 * corner).abs() < 1e-12, "{f} {}", 4.0 * corner);
    }

    #[test]
    fn enclosures_sum_to_one_and_are_reciprocal() {
        let r = 32.5;
        for (n, vbf) in [(300usize, 0.1), (600, 0.3), (1000, 0.2)] {
            let zm = membrane_height(r, vbf * 4.0 / 3.0 * PI * r.powi(3));
            let g = Geometry::new(r, n, PI / 3.0, zm);
            for upper in [true, false] {
                let e = Enclosure::build(&g, upper, 0.9, 0.9);
                println!("n={n} vbf={vbf} upper={upper}: raw view-factor defect {:.3e}", e.raw_defect_max);
                assert!(e.raw_defect_max < 1e-3, "n={n} upper={upper} raw defect {}", e.raw_defect_max);
                assert!(e.summation_error() < 1e-12);
                assert!(e.reciprocity_error() < 1e-12, "{}", e.reciprocity_error());
                // the radiosity operator conserves energy: column sums of R vanish
                let m = e.n();
                for k in 0..m {
                    let s: f64 = (0..m).map(|i| e.r[i * m + k]).sum();
                    assert!(s.abs() < 1e-8 * e.area.iter().sum::<f64>(), "col {k}: {s}");
                }
                // isothermal enclosure exchanges nothing
                let q: Vec<f64> = (0..m).map(|i| (0..m).map(|k| e.r[i * m + k]).sum::<f64>()).collect();
                assert!(q.iter().all(|x| x.abs() < 1e-8 * e.area.iter().sum::<f64>()));
            }
        }
    }
}
