//! The radiosity operator of an enclosure in the mesh's rotation symmetry (the structured solver).
//!
//! The mesh is invariant under a rotation by one meridian step about z, and so are the view
//! factors, the emissivities and hence R = diag(A)(Φ − I)(I − diag(1 − ε)Φ)⁻¹ diag(ε) (the net
//! absorbed internal radiation Q = R σT⁴, eqs 5.29–5.35). Numbering the members by (class c,
//! meridian k), R[(c,k),(c',k')] depends on k' − k only: R is block-circulant, and the discrete
//! Fourier transform over the meridians turns it into one dense C×C block per mode (C = members
//! per meridian ≈ √n): products and inverses of such operators are products and inverses of their
//! blocks. Φ̃(m) is assembled from the same view factors as the dense operator — envelope to
//! envelope A_k/(4πr²) (rank one: mode 0 only), envelope to membrane by quadrature, membrane to
//! envelope by reciprocity, the row-sum defect on the diagonal — without ever forming the n×n
//! matrices. Storage: at most (N/2 + 1)·C²/2 complex numbers (N meridians; the blocks are
//! Hermitian) instead of n²; one product Q = R e costs the two transforms (≈ n·N/4
//! multiply–adds each: the real transform folded twice, see `Transforms`) and the blocks
//! (≤ (N/2 + 1)·C² complex multiply–adds): O(n^1.5) at most instead of O(n²).
//!
//! The high modes are nearly diagonal: only the members close to the membrane's rim see one
//! another through a view factor that changes quickly with the azimuth. Each block row keeps
//! only the span of columns whose entries reach [`DROP_BELOW`] of the operator's largest entry
//! (below the operator's own rounding against the dense build, ~1e-13): of the gas / ballonet
//! enclosure's entries 78 / 97 % are kept at 1200 target elements, 52 / 76 % at 4800, 32 / 53 %
//! at 19 200, so the blocks' share grows more slowly than n^1.5.

use crate::mesh::Geometry;
use faer::linalg::matmul::matmul;
use faer::linalg::solvers::Solve;
use faer::{c64, Accum, Mat, MatMut, MatRef, Par};
use std::cell::RefCell;

/// Mode-block entries below this fraction of the operator's largest entry are dropped (outside
/// each row's kept span of columns): 1e-14, below the operator's own rounding against the dense
/// build (1.4e-13 of its largest entry at 300 elements).
pub const DROP_BELOW: f64 = 1e-14;

thread_local! {
    /// Scratch of [`Circulant::apply`] (no allocation per product).
    static SCRATCH: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

/// The real discrete Fourier transform over N meridians (N even, H = N/2, modes m = 0 … H) and
/// its inverse, folded twice: x_k and x_(N−k) give the sums a_k (cosine part; a_0 = x_0,
/// a_H = x_H) and differences b_k (sine part, k = 1 … H − 1), and since cos(2π(H − m)k/N) =
/// (−1)^k cos(2π m k/N) (sin: −(−1)^k sin), the even and odd k give the modes m and H − m at
/// once: Re X_m = E + O, Re X_(H−m) = E − O (E, O the sums over even and odd k of a_k cos), and
/// Im X_m = E' + O', Im X_(H−m) = O' − E' (of −b_k sin). A quarter of the dense transform's
/// multiply–adds. Matrices over the half modes m = 0 … L − 1, L = ⌊H/2⌋ + 1.
#[derive(Clone, Debug)]
struct Transforms {
    /// Forward, (k's) × L: cos(2π m k/N) for even / odd k ≤ H, −sin(2π m k/N) for even / odd
    /// k in 1 … H − 1.
    fwd_cos_even: Mat<f64>,
    fwd_cos_odd: Mat<f64>,
    fwd_sin_even: Mat<f64>,
    fwd_sin_odd: Mat<f64>,
    /// Inverse, L × (k's): w_m cos(2π m k/N)/N, −w_m sin(2π m k/N)/N (w_m = 1 for m = 0 and H,
    /// else 2), against the pair sums and differences of the modes m and H − m.
    inv_cos_even: Mat<f64>,
    inv_cos_odd: Mat<f64>,
    inv_sin_even: Mat<f64>,
    inv_sin_odd: Mat<f64>,
}

impl Transforms {
    fn new(nphi: usize) -> Transforms {
        use std::f64::consts::PI;
        let h = nphi / 2;
        let l = h / 2 + 1;
        // exact arguments in [0, 2π): m k reduced mod N first
        let ang = |m: usize, k: usize| 2.0 * PI * ((m * k) % nphi) as f64 / nphi as f64;
        let w = |m: usize| if m == 0 || m == h { 1.0 } else { 2.0 } / nphi as f64;
        let even: Vec<usize> = (0..=h).step_by(2).collect();
        let odd: Vec<usize> = (1..=h).step_by(2).collect();
        let even_in: Vec<usize> = (2..h).step_by(2).collect();
        let odd_in: Vec<usize> = (1..h).step_by(2).collect();
        let fc = |ks: &[usize]| Mat::<f64>::from_fn(ks.len(), l, |j, m| ang(m, ks[j]).cos());
        let fs = |ks: &[usize]| Mat::<f64>::from_fn(ks.len(), l, |j, m| -ang(m, ks[j]).sin());
        let ic = |ks: &[usize]| Mat::<f64>::from_fn(l, ks.len(), |m, j| w(m) * ang(m, ks[j]).cos());
        let is = |ks: &[usize]| Mat::<f64>::from_fn(l, ks.len(), |m, j| -w(m) * ang(m, ks[j]).sin());
        Transforms {
            fwd_cos_even: fc(&even),
            fwd_cos_odd: fc(&odd),
            fwd_sin_even: fs(&even_in),
            fwd_sin_odd: fs(&odd_in),
            inv_cos_even: ic(&even),
            inv_cos_odd: ic(&odd),
            inv_sin_even: is(&even_in),
            inv_sin_odd: is(&odd_in),
        }
    }

    fn values(&self) -> usize {
        [
            &self.fwd_cos_even,
            &self.fwd_cos_odd,
            &self.fwd_sin_even,
            &self.fwd_sin_odd,
            &self.inv_cos_even,
            &self.inv_cos_odd,
            &self.inv_sin_even,
            &self.inv_sin_odd,
        ]
        .iter()
        .map(|m| m.nrows() * m.ncols())
        .sum()
    }
}

/// dst = lhs · rhs (sequential).
fn product(dst: MatMut<'_, f64>, lhs: MatRef<'_, f64>, rhs: &Mat<f64>) {
    matmul(dst, Accum::Replace, lhs, rhs, 1.0, Par::Seq);
}

/// Block-circulant form of one enclosure's radiosity operator.
#[derive(Clone, Debug)]
pub struct Circulant {
    /// Meridians N (the rotation's order) and member classes C.
    pub n_meridians: usize,
    pub n_classes: usize,
    /// Enclosure member of class c on meridian k: `member[c * N + k]`.
    member: Vec<usize>,
    /// The node (unknown) and the area (m², for the energy-conserving correction) of
    /// `member[i]`, in the same class/meridian order: the residual's gather and scatter by one
    /// index.
    node_of: Vec<usize>,
    area_of: Vec<f64>,
    total_area: f64,
    /// The real transforms over the meridians, folded twice (see [`Transforms`]).
    transforms: Transforms,
    /// The blocks R̃(m), m = 0 ..= N/2, Hermitian (R is symmetric: reciprocity): the real
    /// diagonal `diag_re[m * C + c]`, and of each row c the kept span of its upper triangle
    /// right of the diagonal, columns `span_lo[m C + c]` …, entries `span_at[m C + c]` ..
    /// `span_at[m C + c + 1]` of `re` and `im` (real and imaginary parts).
    diag_re: Vec<f64>,
    span_at: Vec<u32>,
    span_lo: Vec<u32>,
    re: Vec<f64>,
    im: Vec<f64>,
    /// Fraction of the upper triangles' off-diagonal entries kept, and the largest dropped
    /// entry relative to the largest entry.
    pub kept_fraction: f64,
    pub dropped_max: f64,
    /// R̃(0) in full, row-major C×C (real), for [`Circulant::mode0`].
    mode0_full: Vec<f64>,
    /// Largest |R̃_cc'(m) − conj R̃_c'c(m)| of the built blocks relative to their largest entry
    /// (the stored triangles are the mean of the two).
    pub hermitian_defect: f64,
    /// R_ii of each enclosure member (the self term, for the Jacobian's diagonal).
    pub diag: Vec<f64>,
    /// Largest |1 − Σ_k Φ_ik| before the diagonal correction.
    pub raw_defect_max: f64,
}

impl Circulant {
    /// Number of Fourier modes kept (the others are their complex conjugates).
    fn modes(&self) -> usize {
        self.n_meridians / 2 + 1
    }

    /// Builds the operator of the enclosure whose members are `env` (envelope indices) then the
    /// membrane elements `mem` (unknowns `nodes`, areas `area`), with the envelope→membrane factors `rows[c]` of each envelope
    /// class's meridian-0 element (`rows[c][jm]`, jm the membrane member). `classes` gives the
    /// (class, meridian) of every member, envelope classes first. Block entries outside each
    /// row's span reaching `drop_below` of the largest entry are dropped. None if a class misses
    /// a meridian or the meridians are odd or fewer than 6.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn build(
        g: &Geometry,
        nodes: &[usize],
        area: &[f64],
        eps: &[f64],
        n_env: usize,
        classes: &[(usize, usize)],
        n_env_classes: usize,
        n_classes: usize,
        rows: &[Vec<f64>],
        drop_below: f64,
    ) -> Option<Circulant> {
        use std::f64::consts::PI;
        let nphi = g.n_meridians;
        if !nphi.is_multiple_of(2) || nphi < 6 {
            return None;
        }
        let n = area.len();
        let s_sphere = 4.0 * PI * g.radius * g.radius;
        let cc = n_classes;
        let mut member = vec![usize::MAX; cc * nphi];
        for (a, &(c, k)) in classes.iter().enumerate() {
            if c >= cc || k >= nphi || member[c * nphi + k] != usize::MAX {
                return None;
            }
            member[c * nphi + k] = a;
        }
        if member.contains(&usize::MAX) {
            return None;
        }
        let n_mem = n - n_env;
        let cm_n = cc - n_env_classes;
        // membrane member of membrane class cm on meridian k
        let mem_at = |cm: usize, k: usize| member[(n_env_classes + cm) * nphi + k] - n_env;
        let class_area: Vec<f64> = (0..cc).map(|c| area[member[c * nphi]]).collect();
        let class_eps: Vec<f64> = (0..cc).map(|c| eps[member[c * nphi]]).collect();
        // row-sum defects, summed as the dense build does
        let env_sum: f64 = area[..n_env].iter().map(|a| a / s_sphere).sum();
        let mut corr = vec![0.0; cc];
        for c in 0..n_env_classes {
            corr[c] = 1.0 - (env_sum + rows[c].iter().sum::<f64>());
        }
        for cm in 0..cm_n {
            let mut s = 0.0;
            for ie in 0..n_env {
                let (c, k) = classes[ie];
                s += area[ie] * rows[c][mem_at(cm, (nphi - k) % nphi)];
            }
            corr[n_env_classes + cm] = 1.0 - s / class_area[n_env_classes + cm];
        }
        debug_assert!(rows.iter().all(|r| r.len() == n_mem));
        let raw_defect_max = corr.iter().fold(0.0f64, |m, c| m.max(c.abs()));
        let nmodes = nphi / 2 + 1;
        let mut cos = vec![0.0; nmodes * nphi];
        let mut sin = vec![0.0; nmodes * nphi];
        for m in 0..nmodes {
            for k in 0..nphi {
                // reduce m k mod N first: exact arguments in [0, 2π)
                let ang = 2.0 * PI * ((m * k) % nphi) as f64 / nphi as f64;
                cos[m * nphi + k] = ang.cos();
                sin[m * nphi + k] = ang.sin();
            }
        }
        let packed = cc * (cc + 1) / 2;
        let mut re = vec![0.0; nmodes * packed];
        let mut im = vec![0.0; nmodes * packed];
        let mut mode0_full = vec![0.0; cc * cc];
        let mut diag_sum = vec![0.0; cc];
        let (mut defect, mut biggest) = (0.0f64, 0.0f64);
        for m in 0..nmodes {
            let mut phi = Mat::<c64>::zeros(cc, cc);
            if m == 0 {
                for c in 0..n_env_classes {
                    for c2 in 0..n_env_classes {
                        phi[(c, c2)] = c64::new(nphi as f64 * class_area[c2] / s_sphere, 0.0);
                    }
                }
            }
            for c in 0..n_env_classes {
                for cm in 0..cm_n {
                    let (mut br, mut bi) = (0.0, 0.0);
                    for d in 0..nphi {
                        let v = rows[c][mem_at(cm, d)];
                        br += v * cos[m * nphi + d];
                        bi += v * sin[m * nphi + d];
                    }
                    let c2 = n_env_classes + cm;
                    phi[(c, c2)] = c64::new(br, bi);
                    let s = class_area[c] / class_area[c2];
                    phi[(c2, c)] = c64::new(s * br, -s * bi);
                }
            }
            for c in 0..cc {
                phi[(c, c)] += c64::new(corr[c], 0.0);
            }
            // R̃ = diag(A)(Φ̃ − I)(I − diag(1 − ε)Φ̃)⁻¹ diag(ε)
            let lhs = Mat::<c64>::from_fn(cc, cc, |i, k| {
                let id = if i == k { 1.0 } else { 0.0 };
                c64::new(id, 0.0) - phi[(i, k)] * (1.0 - class_eps[i])
            });
            let rhs = Mat::<c64>::from_fn(cc, cc, |i, k| c64::new(if i == k { class_eps[i] } else { 0.0 }, 0.0));
            let x = lhs.partial_piv_lu().solve(&rhs);
            let p = Mat::<c64>::from_fn(cc, cc, |i, k| {
                let id = if i == k { 1.0 } else { 0.0 };
                (phi[(i, k)] - c64::new(id, 0.0)) * class_area[i]
            });
            let r = &p * &x;
            let w = if m == 0 || 2 * m == nphi { 1.0 } else { 2.0 };
            for i in 0..cc {
                diag_sum[i] += w * r[(i, i)].re;
                let row = m * packed + i * cc - i * i.saturating_sub(1) / 2;
                for k in i..cc {
                    let (a, b) = (r[(i, k)], r[(k, i)]);
                    defect = defect.max((a.re - b.re).abs()).max((a.im + b.im).abs());
                    biggest = biggest.max(a.re.abs()).max(a.im.abs());
                    re[row + k - i] = 0.5 * (a.re + b.re);
                    im[row + k - i] = 0.5 * (a.im - b.im);
                }
                if m == 0 {
                    for k in 0..cc {
                        mode0_full[i * cc + k] = r[(i, k)].re;
                    }
                }
            }
        }
        // each row's span of the entries that reach the threshold (the diagonal always kept)
        let threshold = drop_below * biggest;
        let (mut diag_re, mut span_at, mut span_lo) = (vec![0.0; nmodes * cc], vec![0u32], vec![0u32; nmodes * cc]);
        let (mut kept_re, mut kept_im) = (Vec::new(), Vec::new());
        let mut dropped_max = 0.0f64;
        for m in 0..nmodes {
            for i in 0..cc {
                let row = m * packed + i * cc - i * i.saturating_sub(1) / 2;
                diag_re[m * cc + i] = re[row];
                let big = |k: usize| re[row + k - i].abs().max(im[row + k - i].abs());
                let lo = (i + 1..cc).find(|&k| big(k) >= threshold).unwrap_or(cc);
                let hi = (lo..cc).rev().find(|&k| big(k) >= threshold).map_or(lo, |k| k + 1);
                for k in (i + 1..lo).chain(hi..cc) {
                    dropped_max = dropped_max.max(big(k));
                }
                kept_re.extend_from_slice(&re[row + lo - i..row + hi - i]);
                kept_im.extend_from_slice(&im[row + lo - i..row + hi - i]);
                span_lo[m * cc + i] = lo as u32;
                span_at.push(kept_re.len() as u32);
            }
        }
        let off_diagonal = nmodes * (packed - cc);
        let node_of = member.iter().map(|&a| nodes[a]).collect();
        let area_of = member.iter().map(|&a| area[a]).collect();
        let mut out = Circulant {
            n_meridians: nphi,
            n_classes: cc,
            member,
            node_of,
            area_of,
            total_area: area.iter().sum(),
            transforms: Transforms::new(nphi),
            diag_re,
            span_at,
            span_lo,
            kept_fraction: if off_diagonal > 0 { kept_re.len() as f64 / off_diagonal as f64 } else { 1.0 },
            dropped_max: dropped_max / biggest.max(1e-300),
            re: kept_re,
            im: kept_im,
            mode0_full,
            hermitian_defect: defect / biggest.max(1e-300),
            diag: vec![0.0; n],
            raw_defect_max,
        };
        for c in 0..cc {
            let d = diag_sum[c] / nphi as f64;
            for k in 0..nphi {
                out.diag[out.member[c * nphi + k]] = d;
            }
        }
        Some(out)
    }

    /// Off-diagonal block entries kept (upper triangles, all modes).
    pub fn kept_entries(&self) -> usize {
        self.re.len()
    }

    /// The class of every enclosure member.
    pub fn class_of(&self) -> Vec<usize> {
        let mut of = vec![0; self.member.len()];
        for (i, &a) in self.member.iter().enumerate() {
            of[a] = i / self.n_meridians;
        }
        of
    }

    /// The axisymmetric part of the operator: R̃(0)/N (C×C, row-major), the coupling
    /// R_ik = `block[class(i)][class(k)]` of a sequence constant along the meridians.
    pub fn mode0(&self) -> Vec<f64> {
        let cc = self.n_classes;
        debug_assert_eq!(self.mode0_full.len(), cc * cc);
        self.mode0_full.iter().map(|r| r / self.n_meridians as f64).collect()
    }

    /// Bytes held by the operator.
    pub fn bytes(&self) -> usize {
        8 * (self.re.len()
            + self.im.len()
            + self.diag_re.len()
            + self.mode0_full.len()
            + self.diag.len()
            + self.transforms.values())
            + 4 * (self.span_at.len() + self.span_lo.len())
            + 8 * self.area_of.len()
            + std::mem::size_of::<usize>() * (self.member.len() + self.node_of.len())
    }

    /// Adds Q = R e to `q` (e_i = σT_i⁴ of member i, Q_i the net absorbed internal radiation, W).
    /// The global imbalance Σ Q (rounding of the transforms, ~1e-13 of the exchanged power) is
    /// taken out in proportion to the areas, so the operator conserves energy to rounding.
    pub fn apply(&self, e: &[f64], q: &mut [f64]) {
        if self.n_classes == 0 {
            return;
        }
        let n = self.member.len();
        crate::scratch::with_buffer(n, |out| {
            let total = self.apply_raw(|i| e[self.member[i]], out);
            let s = total / self.total_area;
            for ((&a, v), area) in self.member.iter().zip(out.iter()).zip(&self.area_of) {
                q[a] = (q[a] + v) - s * area;
            }
        })
    }

    /// Subtracts Q = R e from `f[node_of(a)]` for every member a, e_a = σT⁴ of the temperature
    /// `x[node_of(a)]` (the residual's radiation term; [`Circulant::apply`] on a zeroed Q and the
    /// subtraction as one pass over the members, without gathering e or scattering Q twice).
    pub fn subtract_absorbed(&self, x: &[f64], f: &mut [f64]) {
        if self.n_classes == 0 {
            return;
        }
        let n = self.member.len();
        crate::scratch::with_buffer(n, |out| {
            let total = self.apply_raw(|i| crate::props::SIGMA * x[self.node_of[i]].powi(4), out);
            let s = total / self.total_area;
            for ((&k, v), a) in self.node_of.iter().zip(out.iter()).zip(&self.area_of) {
                f[k] -= (0.0 + v) - s * a;
            }
        })
    }

    /// The transformed product of the member values `load(i)` (i = c N + k: class c, meridian
    /// k) into `out[i]`; returns its sum over the members.
    fn apply_raw(&self, load: impl Fn(usize) -> f64, out: &mut [f64]) -> f64 {
        let (nphi, cc, nmodes) = (self.n_meridians, self.n_classes, self.modes());
        let (h, t) = (nphi / 2, &self.transforms);
        let l = h / 2 + 1;
        // columns of the folded rows: even k, then odd k (sums: k = 0 … H; differences: 1 … H − 1)
        let (n_even, n_even_in) = (h / 2 + 1, (h - 1) / 2);
        SCRATCH.with_borrow_mut(|buf| {
            // row-major C × (H + 1) sums and C × (H − 1) differences (reused for the inverse's
            // two parts), column-major C × 2L half modes (E | O, then the pair sums | differences),
            // spectrum and Q̂ (column-major C × 2M: real parts, then imaginary parts)
            buf.resize(cc * (nphi + 4 * l + 4 * nmodes), 0.0);
            let (fold, rest) = buf.split_at_mut(cc * nphi);
            let (halves, rest) = rest.split_at_mut(4 * cc * l);
            let (spectrum, qhat) = rest.split_at_mut(2 * cc * nmodes);
            let (sums, diffs) = fold.split_at_mut(cc * (h + 1));
            for c in 0..cc {
                let at = |k: usize| load(c * nphi + k);
                let (sr, dr) = (&mut sums[c * (h + 1)..(c + 1) * (h + 1)], &mut diffs[c * (h - 1)..(c + 1) * (h - 1)]);
                let (se, so) = sr.split_at_mut(n_even);
                let (de, d_o) = dr.split_at_mut(n_even_in);
                se[0] = at(0);
                for k in (2..h).step_by(2) {
                    let (a, b) = (at(k), at(nphi - k));
                    se[k / 2] = a + b;
                    de[k / 2 - 1] = a - b;
                }
                for k in (1..h).step_by(2) {
                    let (a, b) = (at(k), at(nphi - k));
                    so[k / 2] = a + b;
                    d_o[k / 2] = a - b;
                }
                if h.is_multiple_of(2) {
                    se[h / 2] = at(h);
                } else {
                    so[h / 2] = at(h);
                }
            }
            let (hc, hs) = halves.split_at_mut(2 * cc * l);
            {
                let sums = MatRef::from_row_major_slice(&*sums, cc, h + 1);
                let diffs = MatRef::from_row_major_slice(&*diffs, cc, h - 1);
                let (ce, co) = hc.split_at_mut(cc * l);
                let (se, so) = hs.split_at_mut(cc * l);
                let col = MatMut::from_column_major_slice_mut;
                product(col(ce, cc, l), sums.subcols(0, n_even), &t.fwd_cos_even);
                product(col(co, cc, l), sums.subcols(n_even, h + 1 - n_even), &t.fwd_cos_odd);
                product(col(se, cc, l), diffs.subcols(0, n_even_in), &t.fwd_sin_even);
                product(col(so, cc, l), diffs.subcols(n_even_in, h - 1 - n_even_in), &t.fwd_sin_odd);
            }
            let (spec_re, spec_im) = spectrum.split_at_mut(cc * nmodes);
            for m in 0..l {
                let (e_, o_) = (&hc[m * cc..(m + 1) * cc], &hc[(l + m) * cc..(l + m + 1) * cc]);
                let (es, os) = (&hs[m * cc..(m + 1) * cc], &hs[(l + m) * cc..(l + m + 1) * cc]);
                for c in 0..cc {
                    spec_re[m * cc + c] = e_[c] + o_[c];
                    spec_im[m * cc + c] = es[c] + os[c];
                }
                if h - m != m {
                    let p = h - m;
                    for c in 0..cc {
                        spec_re[p * cc + c] = e_[c] - o_[c];
                        spec_im[p * cc + c] = os[c] - es[c];
                    }
                }
            }
            pulp::Arch::new().dispatch(ModeBlocks { cc, nmodes, op: self, spectrum, qhat });
            // the pair sums and differences of Q̂ over the modes m and H − m
            let (q_re, q_im) = qhat.split_at(cc * nmodes);
            for m in 0..l {
                let p = h - m;
                for c in 0..cc {
                    let (a, b) = (q_re[m * cc + c], q_im[m * cc + c]);
                    let (ap, bp) = if p != m { (q_re[p * cc + c], q_im[p * cc + c]) } else { (0.0, 0.0) };
                    // (the self-paired mode appears once: both parities take it alone)
                    let (sum_re, dif_re, dif_im, sum_im) =
                        if p != m { (a + ap, a - ap, b - bp, b + bp) } else { (a, a, b, b) };
                    hc[m * cc + c] = sum_re;
                    hc[(l + m) * cc + c] = dif_re;
                    hs[m * cc + c] = dif_im;
                    hs[(l + m) * cc + c] = sum_im;
                }
            }
            let (s_cos, t_sin) = fold.split_at_mut(cc * (h + 1));
            {
                let col = |x| MatRef::from_column_major_slice(x, cc, l);
                let (ce, co) = hc.split_at(cc * l);
                let (se, so) = hs.split_at(cc * l);
                let s_m = MatMut::from_row_major_slice_mut(s_cos, cc, h + 1);
                let (s_e, s_o) = s_m.split_at_col_mut(n_even);
                product(s_e, col(ce), &t.inv_cos_even);
                product(s_o, col(co), &t.inv_cos_odd);
                let t_m = MatMut::from_row_major_slice_mut(t_sin, cc, h - 1);
                let (t_e, t_o) = t_m.split_at_col_mut(n_even_in);
                product(t_e, col(se), &t.inv_sin_even);
                product(t_o, col(so), &t.inv_sin_odd);
            }
            for c in 0..cc {
                let q = &mut out[c * nphi..(c + 1) * nphi];
                let (sr, tr) = (&s_cos[c * (h + 1)..(c + 1) * (h + 1)], &t_sin[c * (h - 1)..(c + 1) * (h - 1)]);
                let (sre, sro) = sr.split_at(n_even);
                let (tre, tro) = tr.split_at(n_even_in);
                q[0] = sre[0];
                q[h] = if h.is_multiple_of(2) { sre[h / 2] } else { sro[h / 2] };
                for k in (2..h).step_by(2) {
                    let (s, t) = (sre[k / 2], tre[k / 2 - 1]);
                    q[k] = s + t;
                    q[nphi - k] = s - t;
                }
                for k in (1..h).step_by(2) {
                    let (s, t) = (sro[k / 2], tro[k / 2]);
                    q[k] = s + t;
                    q[nphi - k] = s - t;
                }
            }
            crate::lanes::lane_total(out)
        })
    }

    /// The dense n×n operator (row-major), for tests against the dense build.
    pub fn to_dense(&self) -> Vec<f64> {
        let n = self.member.len();
        let mut r = vec![0.0; n * n];
        let mut e = vec![0.0; n];
        let mut q = vec![0.0; n];
        for k in 0..n {
            e.fill(0.0);
            e[k] = 1.0;
            q.fill(0.0);
            self.apply(&e, &mut q);
            for i in 0..n {
                r[i * n + k] = q[i];
            }
        }
        r
    }
}

/// The mode blocks' products Q̂(m) = R̃(m) Ê(m) (complex Hermitian C×C, upper triangle, times
/// C), compiled for the widest instruction set the CPU has (`pulp`). Row c adds its part right of
/// the diagonal to Q̂_c (four real dot products, each in four partial sums added as
/// (s0 + s2) + (s1 + s3), then the remainder in order) and its conjugate to Q̂_c' below the
/// diagonal (element by element): the same operations in the same order, without fused
/// multiply-adds, with and without AVX2 (the same bits on every instruction set).
struct ModeBlocks<'a> {
    cc: usize,
    nmodes: usize,
    op: &'a Circulant,
    /// Ê and Q̂, column-major C × 2M (real parts of the modes, then imaginary parts).
    spectrum: &'a [f64],
    qhat: &'a mut [f64],
}

impl pulp::WithSimd for ModeBlocks<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        let ModeBlocks { cc, nmodes, op, spectrum, qhat } = self;
        let (re, im) = (&op.re[..], &op.im[..]);
        #[cfg(target_arch = "x86_64")]
        let v3 = pulp::x86::V3::try_new();
        let (q_re, q_im) = qhat.split_at_mut(cc * nmodes);
        for m in 0..nmodes {
            let (u, v) = (&spectrum[m * cc..(m + 1) * cc], &spectrum[(nmodes + m) * cc..(nmodes + m + 1) * cc]);
            let qr = &mut q_re[m * cc..(m + 1) * cc];
            let qi = &mut q_im[m * cc..(m + 1) * cc];
            qr.fill(0.0);
            qi.fill(0.0);
            for c in 0..cc {
                let r = m * cc + c;
                let (at, end, lo) = (op.span_at[r] as usize, op.span_at[r + 1] as usize, op.span_lo[r] as usize);
                let hi = lo + (end - at);
                let (a, b) = (&re[at..end], &im[at..end]);
                let (a0, uc, vc) = (op.diag_re[r], u[c], v[c]);
                let (ur, vr) = (&u[lo..hi], &v[lo..hi]);
                let (qrr, qir) = (&mut qr[lo..hi], &mut qi[lo..hi]);
                #[cfg(target_arch = "x86_64")]
                let [au, bv, av, bu] = match v3 {
                    Some(simd) => hermitian_row_v3(simd, a, b, ur, vr, uc, vc, qrr, qir),
                    None => hermitian_row(a, b, ur, vr, uc, vc, qrr, qir),
                };
                #[cfg(not(target_arch = "x86_64"))]
                let [au, bv, av, bu] = hermitian_row(a, b, ur, vr, uc, vc, qrr, qir);
                qr[c] += a0 * uc + (au - bv);
                qi[c] += a0 * vc + (av + bu);
            }
        }
    }
}

/// One row right of the diagonal of a Hermitian block (a + ib against x = u + iv): returns
/// (Σ a u, Σ b v, Σ a v, Σ b u), each in four partial sums, and adds conj(a + ib)(u_c + i v_c)
/// to (qr, qi), element by element.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn hermitian_row(
    a: &[f64],
    b: &[f64],
    u: &[f64],
    v: &[f64],
    uc: f64,
    vc: f64,
    qr: &mut [f64],
    qi: &mut [f64],
) -> [f64; 4] {
    let n = a.len();
    let (b, u, v, qr, qi) = (&b[..n], &u[..n], &v[..n], &mut qr[..n], &mut qi[..n]);
    let mut s = [[0.0f64; 4]; 4];
    let full = n - n % 4;
    let mut k = 0;
    while k < full {
        for l in 0..4 {
            let (x, y, p, q) = (a[k + l], b[k + l], u[k + l], v[k + l]);
            s[0][l] += x * p;
            s[1][l] += y * q;
            s[2][l] += x * q;
            s[3][l] += y * p;
            qr[k + l] += x * uc + y * vc;
            qi[k + l] += x * vc - y * uc;
        }
        k += 4;
    }
    let mut t = s.map(|s| (s[0] + s[2]) + (s[1] + s[3]));
    for k in full..n {
        let (x, y, p, q) = (a[k], b[k], u[k], v[k]);
        t[0] += x * p;
        t[1] += y * q;
        t[2] += x * q;
        t[3] += y * p;
        qr[k] += x * uc + y * vc;
        qi[k] += x * vc - y * uc;
    }
    t
}

/// [`hermitian_row`] with AVX2 (4-wide vectors for the four lanes: the same bits).
#[cfg(target_arch = "x86_64")]
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn hermitian_row_v3(
    simd: pulp::x86::V3,
    a: &[f64],
    b: &[f64],
    u: &[f64],
    v: &[f64],
    uc: f64,
    vc: f64,
    qr: &mut [f64],
    qi: &mut [f64],
) -> [f64; 4] {
    use pulp::{cast, f64x4};
    let n = a.len();
    let (b, u, v, qr, qi) = (&b[..n], &u[..n], &v[..n], &mut qr[..n], &mut qi[..n]);
    let (ac, _) = pulp::as_arrays::<4, f64>(a);
    let (bc, _) = pulp::as_arrays::<4, f64>(b);
    let (uc4, _) = pulp::as_arrays::<4, f64>(u);
    let (vc4, _) = pulp::as_arrays::<4, f64>(v);
    let (qrc, _) = pulp::as_arrays_mut::<4, f64>(qr);
    let (qic, _) = pulp::as_arrays_mut::<4, f64>(qi);
    let z = simd.splat_f64x4(0.0);
    let (us, vs) = (simd.splat_f64x4(uc), simd.splat_f64x4(vc));
    let mut s = [z; 4];
    for (((((x, y), p), q), qr4), qi4) in ac.iter().zip(bc).zip(uc4).zip(vc4).zip(qrc.iter_mut()).zip(qic.iter_mut()) {
        let (x, y, p, q): (f64x4, f64x4, f64x4, f64x4) = (cast(*x), cast(*y), cast(*p), cast(*q));
        s[0] = simd.add_f64x4(s[0], simd.mul_f64x4(x, p));
        s[1] = simd.add_f64x4(s[1], simd.mul_f64x4(y, q));
        s[2] = simd.add_f64x4(s[2], simd.mul_f64x4(x, q));
        s[3] = simd.add_f64x4(s[3], simd.mul_f64x4(y, p));
        let r: f64x4 = cast(*qr4);
        let i: f64x4 = cast(*qi4);
        let r = simd.add_f64x4(r, simd.add_f64x4(simd.mul_f64x4(x, us), simd.mul_f64x4(y, vs)));
        let i = simd.add_f64x4(i, simd.sub_f64x4(simd.mul_f64x4(x, vs), simd.mul_f64x4(y, us)));
        *qr4 = cast(r);
        *qi4 = cast(i);
    }
    let mut t = s.map(|w| {
        let w: [f64; 4] = cast(w);
        (w[0] + w[2]) + (w[1] + w[3])
    });
    for k in n - n % 4..n {
        let (x, y, p, q) = (a[k], b[k], u[k], v[k]);
        t[0] += x * p;
        t[1] += y * q;
        t[2] += x * q;
        t[3] += y * p;
        qr[k] += x * uc + y * vc;
        qi[k] += x * vc - y * uc;
    }
    t
}
