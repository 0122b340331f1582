//! 3-vectors: free functions on `[f64; 3]` (the form the FMU interfaces and the pointing
//! geometry use) and [`Vec3`], the same arithmetic with operators for the dynamics codes. Both are
//! one implementation: the `Vec3` methods call the free functions.

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// A 3-vector as an array.
pub type V3 = [f64; 3];

#[inline]
pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
pub fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

#[inline]
pub fn scale(a: V3, k: f64) -> V3 {
    [a[0] * k, a[1] * k, a[2] * k]
}

#[inline]
pub fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline]
pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
pub fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// `a / |a|`; non-finite for the zero vector (callers that may meet it use [`unit_or_zero`]).
#[inline]
pub fn normalize(a: V3) -> V3 {
    scale(a, 1.0 / norm(a))
}

/// `a / |a|`, or the zero vector for a zero (or non-normalisable) `a`.
#[inline]
pub fn unit_or_zero(a: V3) -> V3 {
    let n = norm(a);
    if n > 0.0 {
        [a[0] / n, a[1] / n, a[2] / n]
    } else {
        [0.0; 3]
    }
}

/// Angle between two (not necessarily unit) vectors, accurate at 0 and π: `atan2(|u × v|, u · v)`.
#[inline]
pub fn angle_between(u: V3, v: V3) -> f64 {
    norm(cross(u, v)).atan2(dot(u, v))
}

/// Rodrigues' rotation of `x` by `theta` about the unit axis `r` (thesis eq 4.3).
pub fn rodrigues(x: V3, r: V3, theta: f64) -> V3 {
    let (s, c) = theta.sin_cos();
    add(add(scale(x, c), scale(cross(r, x), s)), scale(r, (1.0 - c) * dot(r, x)))
}

/// A 3-vector with operators.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vec3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Vec3 {
    pub const ZERO: Vec3 = Vec3 { x: 0.0, y: 0.0, z: 0.0 };
    pub const X: Vec3 = Vec3 { x: 1.0, y: 0.0, z: 0.0 };
    pub const Y: Vec3 = Vec3 { x: 0.0, y: 1.0, z: 0.0 };
    pub const Z: Vec3 = Vec3 { x: 0.0, y: 0.0, z: 1.0 };

    #[inline]
    pub const fn new(x: f64, y: f64, z: f64) -> Vec3 {
        Vec3 { x, y, z }
    }
    #[inline]
    pub const fn from_arr(a: V3) -> Vec3 {
        Vec3::new(a[0], a[1], a[2])
    }
    #[inline]
    pub const fn arr(self) -> V3 {
        [self.x, self.y, self.z]
    }
    #[inline]
    pub fn dot(self, o: Vec3) -> f64 {
        dot(self.arr(), o.arr())
    }
    #[inline]
    pub fn cross(self, o: Vec3) -> Vec3 {
        Vec3::from_arr(cross(self.arr(), o.arr()))
    }
    #[inline]
    pub fn norm(self) -> f64 {
        norm(self.arr())
    }
    /// The unit vector along `self`, or zero for the zero vector.
    #[inline]
    pub fn unit(self) -> Vec3 {
        Vec3::from_arr(unit_or_zero(self.arr()))
    }
}

impl From<V3> for Vec3 {
    #[inline]
    fn from(a: V3) -> Vec3 {
        Vec3::from_arr(a)
    }
}

impl From<Vec3> for V3 {
    #[inline]
    fn from(v: Vec3) -> V3 {
        v.arr()
    }
}

impl Add for Vec3 {
    type Output = Vec3;
    #[inline]
    fn add(self, o: Vec3) -> Vec3 {
        Vec3::from_arr(add(self.arr(), o.arr()))
    }
}
impl AddAssign for Vec3 {
    #[inline]
    fn add_assign(&mut self, o: Vec3) {
        *self = *self + o;
    }
}
impl Sub for Vec3 {
    type Output = Vec3;
    #[inline]
    fn sub(self, o: Vec3) -> Vec3 {
        Vec3::from_arr(sub(self.arr(), o.arr()))
    }
}
impl SubAssign for Vec3 {
    #[inline]
    fn sub_assign(&mut self, o: Vec3) {
        *self = *self - o;
    }
}
impl Mul<f64> for Vec3 {
    type Output = Vec3;
    #[inline]
    fn mul(self, s: f64) -> Vec3 {
        Vec3::from_arr(scale(self.arr(), s))
    }
}
impl Mul<Vec3> for f64 {
    type Output = Vec3;
    #[inline]
    fn mul(self, v: Vec3) -> Vec3 {
        v * self
    }
}
impl Div<f64> for Vec3 {
    type Output = Vec3;
    #[inline]
    fn div(self, s: f64) -> Vec3 {
        Vec3::new(self.x / s, self.y / s, self.z / s)
    }
}
impl Neg for Vec3 {
    type Output = Vec3;
    #[inline]
    fn neg(self) -> Vec3 {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cross_is_orthogonal_and_right_handed() {
        let (a, b) = ([1.0, 2.0, 3.0], [-2.0, 0.5, 4.0]);
        let c = cross(a, b);
        assert!(dot(c, a).abs() < 1e-12 && dot(c, b).abs() < 1e-12);
        assert_eq!(cross([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]), [0.0, 0.0, 1.0]);
        // |a × b|² + (a·b)² = |a|²|b|² (Lagrange's identity)
        let lhs = dot(c, c) + dot(a, b).powi(2);
        assert!((lhs - dot(a, a) * dot(b, b)).abs() < 1e-10);
    }

    #[test]
    fn rodrigues_quarter_turn_and_angle_between() {
        let y = rodrigues([1.0, 0.0, 0.0], [0.0, 0.0, 1.0], std::f64::consts::FRAC_PI_2);
        assert!((y[0]).abs() < 1e-15 && (y[1] - 1.0).abs() < 1e-15);
        assert!((angle_between([1.0, 0.0, 0.0], [-3.0, 1e-9, 0.0]) - std::f64::consts::PI).abs() < 1e-9);
    }

    #[test]
    fn vec3_operators_match_the_array_functions() {
        let (a, b) = (Vec3::new(1.0, -2.0, 0.5), Vec3::new(0.3, 4.0, -1.0));
        assert_eq!((a + b).arr(), add(a.arr(), b.arr()));
        assert_eq!((a - b).arr(), sub(a.arr(), b.arr()));
        assert_eq!((2.0 * a).arr(), scale(a.arr(), 2.0));
        assert_eq!(a.cross(b).arr(), cross(a.arr(), b.arr()));
        assert!((a.unit().norm() - 1.0).abs() < 1e-15);
        assert_eq!(Vec3::ZERO.unit(), Vec3::ZERO);
    }
}
