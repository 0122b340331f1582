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
//! matrices. Storage: (N/2 + 1)·C² complex numbers (N meridians) instead of n²; one product
//! Q = R e costs the two transforms (2·n·(N/2 + 1) multiply–adds each) and the blocks
//! ((N/2 + 1)·C² complex multiply–adds): O(n^1.5) instead of O(n²).

use crate::mesh::Geometry;
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};

/// Block-circulant form of one enclosure's radiosity operator.
#[derive(Clone, Debug)]
pub struct Circulant {
    /// Meridians N (the rotation's order) and member classes C.
    pub n_meridians: usize,
    pub n_classes: usize,
    /// Enclosure member of class c on meridian k: `member[c * N + k]`.
    member: Vec<usize>,
    /// Area of each enclosure member, m² (for the energy-conserving correction).
    member_area: Vec<f64>,
    total_area: f64,
    /// cos and sin of 2π m k / N for m = 0 ..= N/2, k < N: `[m * N + k]`.
    cos: Vec<f64>,
    sin: Vec<f64>,
    /// The forward transform as a matrix, N × 2M (M = N/2 + 1 modes): columns cos(2π m k/N),
    /// then −sin(2π m k/N); and the inverse, 2M × N: rows w_m cos / N, then −w_m sin / N.
    forward: Mat<f64>,
    inverse: Mat<f64>,
    /// The blocks R̃(m), m = 0 ..= N/2, Hermitian (R is symmetric: reciprocity), so only their
    /// upper triangles, row by row (row c holds c' = c … C − 1: `[m * P + c C − c(c − 1)/2 + c' − c]`,
    /// P = C(C + 1)/2), real and imaginary parts: half the bytes that every product reads.
    re: Vec<f64>,
    im: Vec<f64>,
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
    /// membrane elements `mem`, with the envelope→membrane factors `rows[c]` of each envelope
    /// class's meridian-0 element (`rows[c][jm]`, jm the membrane member). `classes` gives the
    /// (class, meridian) of every member, envelope classes first. None if a class misses a meridian.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn build(
        g: &Geometry,
        area: &[f64],
        eps: &[f64],
        n_env: usize,
        classes: &[(usize, usize)],
        n_env_classes: usize,
        n_classes: usize,
        rows: &[Vec<f64>],
    ) -> Option<Circulant> {
        use std::f64::consts::PI;
        let nphi = g.n_meridians;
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
        let weight = |m: usize| if m == 0 || 2 * m == nphi { 1.0 } else { 2.0 };
        let forward = Mat::<f64>::from_fn(nphi, 2 * nmodes, |k, j| {
            if j < nmodes {
                cos[j * nphi + k]
            } else {
                -sin[(j - nmodes) * nphi + k]
            }
        });
        let inverse = Mat::<f64>::from_fn(2 * nmodes, nphi, |j, k| {
            if j < nmodes {
                weight(j) * cos[j * nphi + k] / nphi as f64
            } else {
                -weight(j - nmodes) * sin[(j - nmodes) * nphi + k] / nphi as f64
            }
        });
        let mut out = Circulant {
            n_meridians: nphi,
            n_classes: cc,
            member,
            member_area: area.to_vec(),
            total_area: area.iter().sum(),
            cos,
            sin,
            forward,
            inverse,
            re,
            im,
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
            + self.mode0_full.len()
            + self.cos.len()
            + self.sin.len()
            + self.diag.len()
            + self.member_area.len()
            + 2 * self.forward.nrows() * self.forward.ncols())
            + std::mem::size_of::<usize>() * self.member.len()
    }

    /// Adds Q = R e to `q` (e_i = σT_i⁴ of member i, Q_i the net absorbed internal radiation, W).
    /// The global imbalance Σ Q (rounding of the transforms, ~1e-13 of the exchanged power) is
    /// taken out in proportion to the areas, so the operator conserves energy to rounding.
    pub fn apply(&self, e: &[f64], q: &mut [f64]) {
        let (nphi, cc, nmodes) = (self.n_meridians, self.n_classes, self.modes());
        if cc == 0 {
            return;
        }
        // the transforms as matrix products (faer): ê = E F (C × 2M), Q = Q̂ F⁻¹ (C × N)
        let gathered = Mat::<f64>::from_fn(cc, nphi, |c, k| e[self.member[c * nphi + k]]);
        let spectrum = &gathered * &self.forward;
        let mut qhat = Mat::<f64>::zeros(cc, 2 * nmodes);
        pulp::Arch::new().dispatch(ModeBlocks {
            cc,
            nmodes,
            re: &self.re,
            im: &self.im,
            spectrum: &spectrum,
            qhat: &mut qhat,
        });
        let back = &qhat * &self.inverse;
        let mut total = 0.0;
        for c in 0..cc {
            for k in 0..nphi {
                let v = back[(c, k)];
                q[self.member[c * nphi + k]] += v;
                total += v;
            }
        }
        let s = total / self.total_area;
        for (qa, a) in q.iter_mut().zip(&self.member_area) {
            *qa -= s * a;
        }
    }

    /// The dense n×n operator (row-major), for tests against the dense build.
    pub fn to_dense(&self) -> Vec<f64> {
        let n = self.member_area.len();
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
    re: &'a [f64],
    im: &'a [f64],
    spectrum: &'a Mat<f64>,
    qhat: &'a mut Mat<f64>,
}

impl pulp::WithSimd for ModeBlocks<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        let ModeBlocks { cc, nmodes, re, im, spectrum, qhat } = self;
        #[cfg(target_arch = "x86_64")]
        let v3 = pulp::x86::V3::try_new();
        let packed = cc * (cc + 1) / 2;
        let (mut qr, mut qi) = (vec![0.0; cc], vec![0.0; cc]);
        for m in 0..nmodes {
            let (u, v) =
                (spectrum.col(m).try_as_col_major().unwrap(), spectrum.col(nmodes + m).try_as_col_major().unwrap());
            let (u, v) = (u.as_slice(), v.as_slice());
            qr.fill(0.0);
            qi.fill(0.0);
            for c in 0..cc {
                let row = m * packed + c * cc - c * c.saturating_sub(1) / 2;
                let len = cc - c;
                let (a, b) = (&re[row + 1..row + len], &im[row + 1..row + len]);
                let (a0, uc, vc) = (re[row], u[c], v[c]);
                let (ur, vr) = (&u[c + 1..], &v[c + 1..]);
                let (qrr, qir) = (&mut qr[c + 1..], &mut qi[c + 1..]);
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
            for c in 0..cc {
                qhat[(c, m)] = qr[c];
                qhat[(c, nmodes + m)] = qi[c];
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
