//! Geometry (§5.2.1, §5.2.4.3, §5.2.6.4): a latitude–longitude triangulation of the sphere about
//! +z_body whose rings include the array-cap edge (half-angle a) and the ballonet-membrane
//! height, plus a flat membrane disc triangulated on the same meridians.

use serde::{Deserialize, Serialize};

pub use physics_core::vec3::{add, cross, dot, norm, scale, sub, unit_or_zero, V3};

/// Area of the spherical triangle with unit-vector vertices (Van Oosterom–Strackee), times r².
#[allow(dead_code)]
fn spherical_area(a: V3, b: V3, c: V3, r: f64) -> f64 {
    let (a, b, c) = (unit_or_zero(a), unit_or_zero(b), unit_or_zero(c));
    let num = dot(a, cross(b, c)).abs();
    let den = 1.0 + dot(a, b) + dot(b, c) + dot(c, a);
    2.0 * num.atan2(den) * r * r
}

/// Which surface an element lies on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Surface {
    /// The sphere; parameters (θ polar angle from +z, φ azimuth).
    Sphere,
    /// The membrane disc at z = membrane_z; parameters (ρ radius, φ azimuth).
    Disc,
}

/// One surface element: a triangle in the surface's parameter space (so the sphere elements are
/// curved triangles that tile the sphere exactly and the cap edge / membrane ring are exact circles).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Element {
    pub surface: Surface,
    /// Parameter-space vertices (θ or ρ, φ): a triangle, or for the cells at the poles / disc
    /// centre a parameter rectangle whose edge at the pole degenerates to a point (a triangle).
    pub p: Vec<[f64; 2]>,
    /// Outward unit normal at the centroid (envelope: radial; membrane: +z, towards the gas).
    pub normal: V3,
    /// Exact area, m².
    pub area: f64,
    /// Polar angle (sphere) of the parameter centroid.
    pub theta: f64,
    /// Envelope element under the solar array.
    pub array: bool,
    /// Envelope element above the membrane (in the lifting-gas enclosure).
    pub above: bool,
    /// Band (ring) index of the cell it came from.
    pub band: usize,
}

/// Samples per rim edge of the membrane polygons.
pub const DISC_RIM_SAMPLES: usize = 16;

/// The meshed aerostat.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Geometry {
    pub radius: f64,
    pub cap_half_angle: f64,
    /// Membrane plane z = membrane_z (body frame, ballonet below), and its polar angle on the sphere.
    pub membrane_z: f64,
    pub membrane_theta: f64,
    pub envelope: Vec<Element>,
    pub membrane: Vec<Element>,
    /// Ring polar angles (0 … π).
    pub rings: Vec<f64>,
    /// Index of the membrane ring in `rings`.
    pub membrane_ring: usize,
    pub n_meridians: usize,
}

/// Volume of the spherical cap of height h of a sphere of radius r.
pub fn cap_volume(r: f64, h: f64) -> f64 {
    std::f64::consts::PI * h * h * (3.0 * r - h) / 3.0
}

/// Membrane height z_m (body frame, ballonet below) for a ballonet volume `vb` (§5.2.4.3).
pub fn membrane_height(r: f64, vb: f64) -> f64 {
    let va = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let vb = vb.clamp(0.0, va);
    let (mut lo, mut hi) = (0.0, 2.0 * r);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if cap_volume(r, mid) < vb {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi) - r
}

/// Exact area of the two parameter triangles of a cell [u1,u2]×[φ1,φ2] split along the diagonal
/// (u1,φ1)–(u2,φ2), for the density w(u) = sin u (sphere, ×r²) or u (disc).
fn cell_split_areas(s: Surface, u1: f64, u2: f64, dphi: f64, r: f64) -> (f64, f64) {
    let du = u2 - u1;
    match s {
        Surface::Sphere => {
            let cell = r * r * dphi * (u1.cos() - u2.cos());
            let a = r * r * dphi / du * (u2.sin() - u1.sin() - du * u2.cos());
            (a, cell - a)
        }
        Surface::Disc => {
            let cell = 0.5 * dphi * (u2 * u2 - u1 * u1);
            let a = dphi / du * (u2.powi(3) / 3.0 - u1 * u2 * u2 / 2.0 + u1.powi(3) / 6.0);
            (a, cell - a)
        }
    }
}

impl Element {
    /// The element's parameter triangle(s) (a rectangle as two triangles) split 4^level times into
    /// congruent sub-triangles, for quadrature.
    pub fn sub_triangles(&self, level: u32) -> Vec<[[f64; 2]; 3]> {
        let mut tris = vec![[self.p[0], self.p[1], self.p[2]]];
        if self.p.len() == 4 {
            tris.push([self.p[0], self.p[2], self.p[3]]);
        }
        for _ in 0..level {
            let mut next = Vec::with_capacity(tris.len() * 4);
            for t in &tris {
                let m = |a: [f64; 2], b: [f64; 2]| [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
                let (m01, m12, m20) = (m(t[0], t[1]), m(t[1], t[2]), m(t[2], t[0]));
                next.push([t[0], m01, m20]);
                next.push([m01, t[1], m12]);
                next.push([m20, m12, t[2]]);
                next.push([m01, m12, m20]);
            }
            tris = next;
        }
        tris
    }
}

impl Geometry {
    /// Builds the mesh: about `n_target` envelope triangles, array cap of half-angle `cap` about
    /// +z, membrane plane at height `zm` (−r < zm < r; snapped to the nearest ring).
    pub fn new(radius: f64, n_target: usize, cap: f64, zm: f64) -> Geometry {
        use std::f64::consts::PI;
        let r = radius;
        let tm = (zm / r).clamp(-1.0, 1.0).acos();
        let nt = ((n_target as f64 / 4.0).sqrt().round() as usize).max(3);
        let nphi = 2 * nt;
        let dphi = 2.0 * PI / nphi as f64;
        let dth = PI / nt as f64;
        let mut breaks = [0.0, cap.clamp(0.0, PI), tm, PI];
        breaks.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let mut rings: Vec<f64> = vec![0.0];
        for w in breaks.windows(2) {
            let len = w[1] - w[0];
            if len < 0.25 * dth {
                continue;
            }
            let k = ((len / dth).round() as usize).max(1);
            for j in 1..=k {
                rings.push(w[0] + len * j as f64 / k as f64);
            }
        }
        *rings.last_mut().unwrap() = PI;
        let nearest = |x: f64| {
            rings.iter().enumerate().min_by(|a, b| (a.1 - x).abs().partial_cmp(&(b.1 - x).abs()).unwrap()).unwrap().0
        };
        let im = nearest(tm);
        let ia = nearest(cap);
        let tm = rings[im];
        let zm = r * tm.cos();
        let nr = rings.len() - 1;
        let mut env = Vec::new();
        for band in 0..nr {
            let (t1, t2) = (rings[band], rings[band + 1]);
            for k in 0..nphi {
                let (f1, f2) = (k as f64 * dphi, (k + 1) as f64 * dphi);
                let mut push = |p: Vec<[f64; 2]>, area: f64| {
                    let nv = p.len() as f64;
                    let (tc, fc) = (p.iter().map(|q| q[0]).sum::<f64>() / nv, p.iter().map(|q| q[1]).sum::<f64>() / nv);
                    env.push(Element {
                        surface: Surface::Sphere,
                        p,
                        normal: [tc.sin() * fc.cos(), tc.sin() * fc.sin(), tc.cos()],
                        area,
                        theta: tc,
                        array: band < ia,
                        above: band < im,
                        band,
                    });
                };
                let cell = r * r * dphi * (t1.cos() - t2.cos());
                // the polar bands are quadrilaterals (one side degenerate at the pole)
                if band == 0 || band == nr - 1 {
                    push(vec![[t1, f1], [t2, f1], [t2, f2], [t1, f2]], cell);
                } else {
                    let (a, b) = cell_split_areas(Surface::Sphere, t1, t2, dphi, r);
                    push(vec![[t1, f1], [t2, f1], [t2, f2]], a);
                    push(vec![[t1, f1], [t2, f2], [t1, f2]], b);
                }
            }
        }
        let mut mem = Vec::new();
        if im > 0 && im < nr {
            let rho = r * tm.sin();
            let nrad = ((rho / (r * dth)).round() as usize).max(1);
            for l in 0..nrad {
                let (u1, u2) = (rho * l as f64 / nrad as f64, rho * (l + 1) as f64 / nrad as f64);
                for k in 0..nphi {
                    let (f1, f2) = (k as f64 * dphi, (k + 1) as f64 * dphi);
                    let mut push = |p: Vec<[f64; 2]>, area: f64| {
                        mem.push(Element {
                            surface: Surface::Disc,
                            p,
                            normal: [0.0, 0.0, 1.0],
                            area,
                            theta: tm,
                            array: false,
                            above: false,
                            band: l,
                        })
                    };
                    if l == 0 {
                        push(vec![[0.0, f1], [u2, f1], [u2, f2], [0.0, f2]], 0.5 * dphi * u2 * u2);
                    } else {
                        let (a, b) = cell_split_areas(Surface::Disc, u1, u2, dphi, r);
                        push(vec![[u1, f1], [u2, f1], [u2, f2]], a);
                        push(vec![[u1, f1], [u2, f2], [u1, f2]], b);
                    }
                }
            }
        }
        let mut g = Geometry {
            radius: r,
            cap_half_angle: rings[ia],
            membrane_z: zm,
            membrane_theta: tm,
            envelope: env,
            membrane: mem,
            rings,
            membrane_ring: im,
            n_meridians: nphi,
        };
        // membrane areas: the exact areas of the flat polygons used for the view factors
        let mut poly = Vec::new();
        for j in 0..g.membrane.len() {
            g.polygon(&g.membrane[j], DISC_RIM_SAMPLES, &mut poly);
            let mut a = 0.0;
            for k in 0..poly.len() {
                let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
                a += p[0] * q[1] - q[0] * p[1];
            }
            g.membrane[j].area = 0.5 * a.abs();
        }
        g
    }

    pub fn volume(&self) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * self.radius.powi(3)
    }
    /// Ballonet volume below the membrane plane.
    pub fn ballonet_volume(&self) -> f64 {
        cap_volume(self.radius, self.membrane_z + self.radius)
    }
    pub fn array_area(&self) -> f64 {
        self.envelope.iter().filter(|e| e.array).map(|e| e.area).sum()
    }
    /// Physical point of parameters (u, φ) on the element's surface.
    pub fn point(&self, s: Surface, u: f64, phi: f64) -> V3 {
        match s {
            Surface::Sphere => scale([u.sin() * phi.cos(), u.sin() * phi.sin(), u.cos()], self.radius),
            Surface::Disc => [u * phi.cos(), u * phi.sin(), self.membrane_z],
        }
    }
    /// Quadrature points (physical point, weight) of an element: its parameter triangle split
    /// 4^level times, centroid rule with the exact density, weights normalised to the exact area.
    pub fn quadrature(&self, e: &Element, level: u32, out: &mut Vec<(V3, f64)>) {
        out.clear();
        let tris = e.sub_triangles(level);
        let mut wsum = 0.0;
        for t in &tris {
            let (u, f) = ((t[0][0] + t[1][0] + t[2][0]) / 3.0, (t[0][1] + t[1][1] + t[2][1]) / 3.0);
            let pa =
                0.5 * ((t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1])).abs();
            let w = pa
                * match e.surface {
                    Surface::Sphere => u.sin(),
                    Surface::Disc => u,
                };
            wsum += w;
            out.push((self.point(e.surface, u, f), w));
        }
        for q in out.iter_mut() {
            q.1 *= e.area / wsum;
        }
    }
    /// The element's outline as a flat polygon (each parameter edge sampled at `m` points).
    /// Membrane elements have straight edges except on the rim, which follows the circle (so the
    /// membrane elements are flat polygons tiling the disc; `m` samples per rim edge).
    pub fn polygon(&self, e: &Element, m: usize, out: &mut Vec<V3>) {
        out.clear();
        let nv = e.p.len();
        let rim = (self.radius * self.radius - self.membrane_z * self.membrane_z).max(0.0).sqrt();
        for k in 0..nv {
            let (a, b) = (e.p[k], e.p[(k + 1) % nv]);
            let m = match e.surface {
                Surface::Disc if (a[0] - rim).abs() < 1e-9 && (b[0] - rim).abs() < 1e-9 => m,
                Surface::Disc => 1,
                Surface::Sphere => m,
            };
            for j in 0..m {
                let s = j as f64 / m as f64;
                out.push(self.point(e.surface, a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;
    #[test]
    fn mesh_partitions_the_sphere_and_the_cap() {
        let r = 32.5;
        let zm = membrane_height(r, 0.1 * 4.0 / 3.0 * PI * r.powi(3));
        let g = Geometry::new(r, 600, PI / 3.0, zm);
        let total: f64 = g.envelope.iter().map(|e| e.area).sum();
        assert!((total / (4.0 * PI * r * r) - 1.0).abs() < 1e-9, "{total}");
        let cap = 2.0 * PI * r * r * (1.0 - (PI / 3.0).cos());
        assert!((g.array_area() / cap - 1.0).abs() < 0.01, "{} vs {cap}", g.array_area());
        assert!((g.cap_half_angle - PI / 3.0).abs() < 1e-12);
        let disc: f64 = g.membrane.iter().map(|e| e.area).sum();
        let rho = (r * r - g.membrane_z.powi(2)).sqrt();
        assert!((disc / (PI * rho * rho) - 1.0).abs() < 1e-4);
        assert!((g.array_area() / cap - 1.0).abs() < 1e-12);
        let mut q = Vec::new();
        for e in g.envelope.iter().chain(g.membrane.iter()) {
            g.quadrature(e, 2, &mut q);
            assert!(e.area > 0.0 && q.len() >= 16);
        }
        assert!(g.envelope.len() >= 500 && g.envelope.len() <= 700, "{}", g.envelope.len());
        // membrane ring snapped within a band of the requested height
        assert!((g.membrane_z - zm).abs() < r * PI / 12.0 * 0.6);
        // cap volume check
        assert!((cap_volume(r, 2.0 * r) - g.volume()).abs() < 1e-6);
    }
}
