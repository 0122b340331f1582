//! Closed-form catenary of Aglietti et al. (2008), thesis eq 2.11 — the check case of the static
//! solver (tether aerodynamics and stretching off).
//!
//! Eq 2.11 (rebuilt from the flattened PDF text), x along-track from the anchor, y vertical:
//!
//! y(x) = −(D/w) cosh(asinh((L − w l)/D)) + (D/w) cosh(w x / D + asinh((L − w l)/D))
//!
//! D: aerostat drag (= the constant horizontal tension H), L: aerostat lift (B − w, tether
//! excluded), w: tether weight per length, l: tether length. Dimension check: D/w is a length,
//! (L − w l)/D and w x/D are dimensionless. Checks: y(0) = 0; dy/dx(0) = (L − w l)/D (vertical over
//! horizontal tension at the anchor); at the aerostat dy/dx = L/D (eq 2.13). Requires L > w l
//! (the anchor segment is lifted off the ground).

/// Parameters of eq 2.11.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Catenary {
    /// Aerostat drag D (N) = horizontal tension.
    pub drag_n: f64,
    /// Aerostat net lift L (N).
    pub lift_n: f64,
    /// Tether weight per unit length w (N/m).
    pub weight_per_length_n_m: f64,
    /// Tether length l_teth (m).
    pub length_m: f64,
}

impl Catenary {
    fn a0(&self) -> f64 {
        ((self.lift_n - self.weight_per_length_n_m * self.length_m) / self.drag_n).asinh()
    }
    /// Height y(x) of eq 2.11 (m).
    pub fn height_at(&self, x: f64) -> f64 {
        let (d, w) = (self.drag_n, self.weight_per_length_n_m);
        let a0 = self.a0();
        -(d / w) * a0.cosh() + (d / w) * (w * x / d + a0).cosh()
    }
    /// Point (x, y) at arc length `s` measured from the anchor (m). Parametric form of eq 2.11:
    /// the vertical tension grows linearly, V(s) = L − w l + w s, so
    /// x = (D/w)(asinh(V/D) − asinh(V0/D)), y = (D/w)(√(1+(V/D)²) − √(1+(V0/D)²)).
    pub fn point_at_arclength(&self, s: f64) -> (f64, f64) {
        let (d, w) = (self.drag_n, self.weight_per_length_n_m);
        let v0 = self.lift_n - w * self.length_m;
        let v = v0 + w * s;
        let x = d / w * ((v / d).asinh() - (v0 / d).asinh());
        let y = d / w * ((1.0 + (v / d).powi(2)).sqrt() - (1.0 + (v0 / d).powi(2)).sqrt());
        (x, y)
    }
    /// Aerostat position (x, y).
    pub fn top(&self) -> (f64, f64) {
        self.point_at_arclength(self.length_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn parametric_matches_eq_2_11() {
        let c = Catenary { drag_n: 88e3, lift_n: 319.2e3, weight_per_length_n_m: 5.7, length_m: 6000.0 };
        for k in 0..=10 {
            let (x, y) = c.point_at_arclength(600.0 * k as f64);
            assert!((c.height_at(x) - y).abs() < 1e-6 * 6000.0);
        }
        // slope at the top = L/D (eq 2.13)
        let (xt, yt) = c.top();
        let h = 1e-3;
        let slope = (yt - c.height_at(xt - h)) / h;
        assert!((slope - 319.2 / 88.0).abs() < 1e-3);
    }
}
