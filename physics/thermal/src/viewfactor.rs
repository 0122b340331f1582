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

pub use crate::circulant::Circulant;
#[allow(unused_imports)]
use crate::mesh::Surface;
use crate::mesh::{add, cross, dot, norm, scale, sub, Geometry, V3};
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

/// Rotation classes of a list of mesh elements: for each element its class (band and position
/// within the meridian step) and its meridian k, if the elements are the meridian-k copies of
/// their class (so a rotation by k meridian steps maps the class's meridian-0 element onto it).
#[derive(Clone)]
struct MeridianClasses {
    of: Vec<(usize, usize)>,
    n_classes: usize,
}

fn meridian_classes<'a>(
    g: &Geometry,
    elements: impl Iterator<Item = &'a crate::mesh::Element>,
) -> Option<MeridianClasses> {
    let nphi = g.n_meridians;
    let dphi = 2.0 * std::f64::consts::PI / nphi as f64;
    let els: Vec<&crate::mesh::Element> = elements.collect();
    let mut of = Vec::with_capacity(els.len());
    let mut classes = std::collections::HashMap::new();
    let mut i = 0;
    while i < els.len() {
        // one band (ring) is a run of consecutive elements with the same band index
        let band = els[i].band;
        let len = els[i..].iter().take_while(|e| e.band == band).count();
        if nphi == 0 || len % nphi != 0 {
            return None;
        }
        let per = len / nphi;
        for p in 0..len {
            let e = els[i + p];
            let (k, sub) = (p / per, p % per);
            // the element's first parameter vertex lies on its meridian
            if (e.p[0][1] - k as f64 * dphi).abs() > 1e-9 * dphi {
                return None;
            }
            let n_classes = classes.len();
            let c = *classes.entry((band, e.surface as u8, sub)).or_insert(n_classes);
            of.push((c, k));
        }
        i += len;
    }
    Some(MeridianClasses { of, n_classes: classes.len() })
}

/// The view factors from envelope element `el` to each membrane polygon of `polys`: quadrature
/// over the envelope patch (points on the sphere, inward normal) of the point-to-polygon factor,
/// refined near the membrane ring.
fn envelope_to_membrane_row(
    g: &Geometry,
    upper: bool,
    el: &crate::mesh::Element,
    polys: &[Vec<V3>],
    pts: &mut [Vec<(V3, f64)>; 4],
    row: &mut [f64],
) {
    let im = g.membrane_ring;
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
    // the same rule per membrane polygon: refined only for the polygons within three band
    // heights of the element (the others are as far from it as the far bands are from the rim)
    let band_height = g.radius * (g.rings[el.band + 1] - g.rings[el.band]);
    let verts: Vec<V3> = {
        let mut v = Vec::new();
        g.polygon(el, 1, &mut v);
        v
    };
    for (l, p) in pts.iter_mut().enumerate().take(level + 1) {
        sphere_quadrature_d5(g, el, l as u32, p);
    }
    for (jm, v) in row.iter_mut().enumerate() {
        let mut near = f64::INFINITY;
        for a in &verts {
            for b in &polys[jm] {
                let dv = sub(*a, *b);
                near = near.min(dot(dv, dv));
            }
        }
        // vertex-to-vertex: overestimates the distance by up to about one band height
        let bands = near.sqrt() / band_height - 1.0;
        let lp = if bands < 1.0 {
            3
        } else if bands < 2.0 {
            2
        } else if bands < 3.0 {
            1
        } else {
            0
        };
        let mut f = 0.0;
        for &(p, w) in pts[lp.min(level)].iter() {
            let nin = scale(p, -1.0 / g.radius);
            f += w * point_to_polygon(p, nin, &polys[jm]);
        }
        *v = f / el.area;
    }
}

/// How an enclosure's radiosity operator is held and applied.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Radiosity {
    /// In the mesh's rotation symmetry, one dense block per Fourier mode ([`Circulant`]):
    /// O(n^1.5) time and memory.
    #[default]
    Structured,
    /// The dense n×n view factors and operator (the reference; O(n²) memory, O(n³) build).
    Dense,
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
    /// R is symmetric (reciprocity of the exchange factors) with vanishing row sums (an isothermal
    /// enclosure exchanges nothing): its strict upper triangle, row-major, is all the residual
    /// needs, Q_i = Σ_k R_ik (σT_k⁴ − σT_i⁴) (half the memory traffic of R σT⁴, and every pair's
    /// exchange is booked with opposite signs, so the operator conserves energy to rounding).
    #[serde(skip)]
    pub r_upper: Vec<f32>,
    /// The operator in the rotation symmetry ([`Radiosity::Structured`]; `phi`, `r` and
    /// `r_upper` are then empty).
    #[serde(skip)]
    pub circ: Option<Circulant>,
}

impl Enclosure {
    pub fn n(&self) -> usize {
        self.nodes.len()
    }
    /// Builds the gas (`upper = true`) or ballonet enclosure.
    pub fn build(g: &Geometry, upper: bool, eps_env: f64, eps_mem: f64) -> Enclosure {
        Self::build_with(g, upper, eps_env, eps_mem, false)
    }

    /// As [`Enclosure::build`]; `direct` integrates every envelope element instead of one per
    /// band and rotating (the reference of the symmetry shortcut).
    pub fn build_with(g: &Geometry, upper: bool, eps_env: f64, eps_mem: f64, direct: bool) -> Enclosure {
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
        eps.extend(std::iter::repeat_n(eps_mem, mem.len()));
        let mut phi = vec![0.0; n * n];
        for a in 0..n_e {
            for b in 0..n_e {
                phi[a * n + b] = area[b] / r2;
            }
        }
        // envelope→membrane by quadrature over the envelope patch (points on the sphere, inward
        // normal) of the point-to-polygon factor; membrane→envelope by reciprocity
        let polys: Vec<Vec<V3>> = mem
            .iter()
            .map(|&j| {
                let mut p = Vec::new();
                g.polygon(&g.membrane[j], crate::mesh::DISC_RIM_SAMPLES, &mut p);
                p
            })
            .collect();
        // The mesh is symmetric under rotation by one meridian step about z: the factor from the
        // envelope element on meridian k to the membrane element on meridian m equals the factor
        // from its meridian-0 sibling to the membrane element on meridian m − k. So only the
        // meridian-0 elements of each band are integrated (`direct` integrates every element).
        let env_sym = if direct { None } else { meridian_classes(g, env.iter().map(|&i| &g.envelope[i])) };
        let mem_sym = if direct { None } else { meridian_classes(g, mem.iter().map(|&j| &g.membrane[j])) };
        let mut pts: [Vec<(V3, f64)>; 4] = Default::default();
        let mut row = vec![0.0; mem.len()];
        let mut integrate = |ie: usize, row: &mut [f64]| {
            envelope_to_membrane_row(g, upper, &g.envelope[env[ie]], &polys, &mut pts, row)
        };
        match (&env_sym, &mem_sym) {
            (Some(es), Some(ms)) => {
                let nphi = g.n_meridians;
                // membrane element of class c on meridian m
                let mut mem_at = vec![usize::MAX; ms.n_classes * nphi];
                for (jm, &(c, m)) in ms.of.iter().enumerate() {
                    mem_at[c * nphi + m] = jm;
                }
                let mut rows = vec![Vec::new(); es.n_classes];
                for (ie, &(c, k)) in es.of.iter().enumerate() {
                    if k == 0 {
                        integrate(ie, &mut row);
                        rows[c] = row.clone();
                    }
                }
                for (ie, &(c, k)) in es.of.iter().enumerate() {
                    let el = &g.envelope[env[ie]];
                    for (jm, &(cm, m)) in ms.of.iter().enumerate() {
                        let fij = rows[c][mem_at[cm * nphi + (m + nphi - k) % nphi]];
                        phi[ie * n + n_e + jm] = fij;
                        phi[(n_e + jm) * n + ie] = el.area * fij / g.membrane[mem[jm]].area;
                    }
                }
            }
            _ => {
                for ie in 0..n_e {
                    integrate(ie, &mut row);
                    let el = &g.envelope[env[ie]];
                    for (jm, &fij) in row.iter().enumerate() {
                        phi[ie * n + n_e + jm] = fij;
                        phi[(n_e + jm) * n + ie] = el.area * fij / g.membrane[mem[jm]].area;
                    }
                }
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
            let m = Mat::<f64>::from_fn(n, n, |i, k| {
                ((if i == k { 1.0 } else { 0.0 }) - (1.0 - eps[i]) * phi[i * n + k]) / eps[i]
            });
            let minv = m.partial_piv_lu().inverse();
            let pm = Mat::<f64>::from_fn(n, n, |i, k| area[i] * (phi[i * n + k] - if i == k { 1.0 } else { 0.0 }));
            let rm = &pm * &minv;
            for i in 0..n {
                for k in 0..n {
                    r[i * n + k] = rm[(i, k)];
                }
            }
        }
        let mut r_upper = Vec::with_capacity(n * n.saturating_sub(1) / 2);
        for i in 0..n {
            for k in i + 1..n {
                // the mean of the two rounded halves
                r_upper.push((0.5 * (r[i * n + k] + r[k * n + i])) as f32);
            }
        }
        Enclosure { nodes, area, eps, phi, raw_defect_max: raw, r, r_upper, circ: None }
    }

    /// Builds the gas (`upper = true`) or ballonet enclosure with its operator held as `how` says.
    /// The structured operator needs the mesh's rotation symmetry (every mesh of
    /// [`Geometry::new`] has it); without it the dense one is built.
    pub fn build_as(g: &Geometry, upper: bool, eps_env: f64, eps_mem: f64, how: Radiosity) -> Enclosure {
        if how == Radiosity::Dense {
            return Self::build(g, upper, eps_env, eps_mem);
        }
        Self::build_structured(g, upper, eps_env, eps_mem, crate::circulant::DROP_BELOW)
    }

    /// The structured build of [`Enclosure::build_as`] with the mode blocks' entries outside each
    /// row's span reaching `drop_below` of the largest entry dropped (0: all kept).
    pub fn build_structured(g: &Geometry, upper: bool, eps_env: f64, eps_mem: f64, drop_below: f64) -> Enclosure {
        let ne = g.envelope.len();
        let env: Vec<usize> = (0..ne).filter(|&i| g.envelope[i].above == upper).collect();
        let mem: Vec<usize> = if env.is_empty() { vec![] } else { (0..g.membrane.len()).collect() };
        let n_e = env.len();
        let mut nodes: Vec<usize> = env.clone();
        nodes.extend(mem.iter().map(|&j| ne + j));
        let mut area: Vec<f64> = env.iter().map(|&i| g.envelope[i].area).collect();
        area.extend(mem.iter().map(|&j| g.membrane[j].area));
        let mut eps = vec![eps_env; n_e];
        eps.extend(std::iter::repeat_n(eps_mem, mem.len()));
        let (Some(es), Some(ms)) = (
            meridian_classes(g, env.iter().map(|&i| &g.envelope[i])),
            meridian_classes(g, mem.iter().map(|&j| &g.membrane[j])),
        ) else {
            return Self::build(g, upper, eps_env, eps_mem);
        };
        let polys: Vec<Vec<V3>> = mem
            .iter()
            .map(|&j| {
                let mut p = Vec::new();
                g.polygon(&g.membrane[j], crate::mesh::DISC_RIM_SAMPLES, &mut p);
                p
            })
            .collect();
        // the envelope→membrane factors of each class's meridian-0 element
        let mut rows = vec![Vec::new(); es.n_classes];
        let mut pts: [Vec<(V3, f64)>; 4] = Default::default();
        for (ie, &(c, k)) in es.of.iter().enumerate() {
            if k == 0 {
                let mut row = vec![0.0; mem.len()];
                envelope_to_membrane_row(g, upper, &g.envelope[env[ie]], &polys, &mut pts, &mut row);
                rows[c] = row;
            }
        }
        let mut classes = es.of.clone();
        classes.extend(ms.of.iter().map(|&(c, k)| (es.n_classes + c, k)));
        let circ = Circulant::build(
            g,
            &nodes,
            &area,
            &eps,
            n_e,
            &classes,
            es.n_classes,
            es.n_classes + ms.n_classes,
            &rows,
            drop_below,
        );
        let Some(circ) = circ else {
            return Self::build(g, upper, eps_env, eps_mem);
        };
        Enclosure {
            nodes,
            area,
            eps,
            phi: vec![],
            raw_defect_max: circ.raw_defect_max,
            r: vec![],
            r_upper: vec![],
            circ: Some(circ),
        }
    }

    /// R_ii of member i (the self term of the operator).
    pub fn self_term(&self, i: usize) -> f64 {
        match &self.circ {
            Some(c) => c.diag[i],
            None => self.r[i * self.n() + i],
        }
    }

    /// Bytes held by the operator (view factors and radiosity operator).
    pub fn operator_bytes(&self) -> usize {
        8 * (self.phi.len() + self.r.len()) + 4 * self.r_upper.len() + self.circ.as_ref().map_or(0, |c| c.bytes())
    }

    /// Adds R v to `q` with the full (non-symmetrised) operator: the Jacobian's radiative part
    /// (−R diag(4σT³)) applied to a vector.
    pub fn apply_operator(&self, v: &[f64], q: &mut [f64]) {
        match &self.circ {
            Some(c) => c.apply(v, q),
            None => {
                let n = self.n();
                for i in 0..n {
                    q[i] += self.r[i * n..(i + 1) * n].iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
                }
            }
        }
    }

    /// Adds the net absorbed internal radiation Q_INT,i = Σ_k R_ik (e_k − e_i) of every member
    /// to `q` (e_i = σT_i⁴ of member i): by the structured operator ([`Circulant::apply`]) if the
    /// enclosure holds one, else by the dense pair exchange, run with the widest SIMD instruction
    /// set the CPU has (its arithmetic and order are fixed: every instruction set gives the same bits).
    pub fn absorbed(&self, e: &[f64], q: &mut [f64]) {
        if let Some(c) = &self.circ {
            return c.apply(e, q);
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(simd) = pulp::x86::V3::try_new() {
            return pulp::Simd::vectorize(simd, Absorbed { simd: Some(simd), r_upper: &self.r_upper, e, q });
        }
        pulp::Arch::new().dispatch(Absorbed {
            #[cfg(target_arch = "x86_64")]
            simd: None,
            r_upper: &self.r_upper,
            e,
            q,
        })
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

/// [`Enclosure::absorbed`] as a `pulp` kernel (inlined into a function compiled for the
/// instruction set chosen at run time).
struct Absorbed<'a> {
    #[cfg(target_arch = "x86_64")]
    simd: Option<pulp::x86::V3>,
    r_upper: &'a [f32],
    e: &'a [f64],
    q: &'a mut [f64],
}

impl pulp::WithSimd for Absorbed<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        use crate::lanes::{lane_sum, LANES};
        #[cfg(target_arch = "x86_64")]
        let Absorbed { simd, r_upper, e, q } = self;
        #[cfg(not(target_arch = "x86_64"))]
        let Absorbed { r_upper, e, q } = self;
        let n = e.len();
        let mut off = 0;
        for i in 0..n {
            let len = n - i - 1;
            let row = &r_upper[off..off + len];
            off += len;
            let ei = e[i];
            let (rest_e, rest_q) = (&e[i + 1..], &mut q[i + 1..]);
            #[cfg(target_arch = "x86_64")]
            if let Some(simd) = simd {
                q[i] += pair_exchange_v3(simd, row, ei, rest_e, rest_q);
                continue;
            }
            let mut acc = [0.0f64; LANES];
            let (rc, ec) = (row.chunks_exact(LANES), rest_e.chunks_exact(LANES));
            let (rr, er) = (rc.remainder(), ec.remainder());
            let mut qc = rest_q.chunks_exact_mut(LANES);
            for ((r4, e4), q4) in rc.zip(ec).zip(&mut qc) {
                for l in 0..LANES {
                    let d = r4[l] as f64 * (e4[l] - ei);
                    acc[l] += d;
                    q4[l] -= d;
                }
            }
            let mut t = lane_sum(acc);
            for ((r1, e1), q1) in rr.iter().zip(er).zip(qc.into_remainder()) {
                let d = *r1 as f64 * (e1 - ei);
                t += d;
                *q1 -= d;
            }
            q[i] += t;
        }
    }
}

/// One row of [`Absorbed`] with AVX2: the 16 partial sums as four 4-wide vectors, added in the
/// same tree (the same bits as the scalar code). Returns Σ_k r_k (e_k − e_i), subtracting each
/// term from q_k.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn pair_exchange_v3(simd: pulp::x86::V3, row: &[f32], ei: f64, e: &[f64], q: &mut [f64]) -> f64 {
    use crate::lanes::LANES;
    use pulp::{cast, f32x4, f64x4};
    let (rc, rr) = pulp::as_arrays::<LANES, f32>(row);
    let (ec, er) = pulp::as_arrays::<LANES, f64>(&e[..row.len()]);
    let (qc, qr) = pulp::as_arrays_mut::<LANES, f64>(&mut q[..row.len()]);
    let z = simd.splat_f64x4(0.0);
    let eiv = simd.splat_f64x4(ei);
    let mut acc = [z; 4];
    for ((r, ek), qk) in rc.iter().zip(ec).zip(qc.iter_mut()) {
        for j in 0..4 {
            let rv: f32x4 = cast([r[4 * j], r[4 * j + 1], r[4 * j + 2], r[4 * j + 3]]);
            let ev: f64x4 = cast([ek[4 * j], ek[4 * j + 1], ek[4 * j + 2], ek[4 * j + 3]]);
            let qv: f64x4 = cast([qk[4 * j], qk[4 * j + 1], qk[4 * j + 2], qk[4 * j + 3]]);
            let d = simd.mul_f64x4(simd.convert_f32x4_to_f64x4(rv), simd.sub_f64x4(ev, eiv));
            acc[j] = simd.add_f64x4(acc[j], d);
            let qn: [f64; 4] = cast(simd.sub_f64x4(qv, d));
            qk[4 * j..4 * j + 4].copy_from_slice(&qn);
        }
    }
    let v = simd.add_f64x4(simd.add_f64x4(acc[0], acc[2]), simd.add_f64x4(acc[1], acc[3]));
    let s: [f64; 4] = cast(v);
    let mut t = (s[0] + s[2]) + (s[1] + s[3]);
    for ((r1, e1), q1) in rr.iter().zip(er).zip(qr.iter_mut()) {
        let d = *r1 as f64 * (e1 - ei);
        t += d;
        *q1 -= d;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::membrane_height;
    use std::f64::consts::PI;

    /// The AVX2 radiosity product gives the bits of the portable one.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn simd_radiosity_product_gives_the_portable_bits() {
        if pulp::x86::V3::try_new().is_none() {
            return;
        }
        let r = 32.5;
        let zm = membrane_height(r, 0.2 * 4.0 / 3.0 * PI * r.powi(3));
        let g = Geometry::new(r, 150, PI / 3.0, zm);
        let enc = Enclosure::build(&g, true, 0.9, 0.8);
        let e: Vec<f64> = (0..enc.n()).map(|i| 5.67e-8 * (250.0 + (i as f64 * 0.37).sin() * 30.0).powi(4)).collect();
        let mut q_simd = vec![1.0; enc.n()];
        enc.absorbed(&e, &mut q_simd);
        let mut q_portable = vec![1.0; enc.n()];
        pulp::Simd::vectorize(
            pulp::Scalar::new(),
            Absorbed { simd: None, r_upper: &enc.r_upper, e: &e, q: &mut q_portable },
        );
        assert!(q_simd.iter().zip(&q_portable).all(|(a, b)| a.to_bits() == b.to_bits()));
    }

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

    /// The rotation shortcut gives the directly integrated factors to rounding (1e-12 relative),
    /// for the gas and ballonet enclosures of two meshes and membrane heights.
    #[test]
    fn symmetric_build_matches_the_direct_integration() {
        let r = 32.5;
        for (n, vbf) in [(120usize, 0.1), (300, 0.3)] {
            let zm = membrane_height(r, vbf * 4.0 / 3.0 * PI * r.powi(3));
            let g = Geometry::new(r, n, PI / 3.0, zm);
            for upper in [true, false] {
                let a = Enclosure::build(&g, upper, 0.9, 0.8);
                let b = Enclosure::build_with(&g, upper, 0.9, 0.8, true);
                let big = b.phi.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let dphi = a.phi.iter().zip(&b.phi).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
                let rbig = b.r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let dr = a.r.iter().zip(&b.r).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
                println!("n={n} upper={upper}: |dPhi| {dphi:.2e} of {big:.2e}, |dR| {dr:.2e} of {rbig:.2e}");
                assert!(dphi <= 1e-12 * big && dr <= 1e-12 * rbig, "n={n} upper={upper}: {dphi:e} {dr:e}");
            }
        }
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
