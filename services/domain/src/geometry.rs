//! Plane geometry shared by every algorithm: vectors, angles, segments and poses.
//!
//! Angles are in radians, counter-clockwise; lengths in metres. Every function is pure and
//! allocation-free.

use std::f64::consts::{PI, TAU};

pub type Vec2 = nalgebra::Vector2<f64>;

/// Wraps an angle to (-pi, pi].
///
/// The half-open interval makes the result unique: +pi stays +pi and -pi becomes +pi. A
/// non-finite input stays non-finite (NaN), so a bad value is never silently turned into 0.
pub fn wrap_angle(angle: f64) -> f64 {
    if angle > -PI && angle <= PI {
        return angle;
    }
    // rem_euclid gives [0, 2pi); shifting by pi maps to [-pi, pi).
    let mut wrapped = (angle + PI).rem_euclid(TAU) - PI;
    // Rounding in rem_euclid may return exactly 2pi (then wrapped == pi + tiny) or give -pi.
    if wrapped <= -PI {
        wrapped += TAU;
    } else if wrapped > PI {
        wrapped -= TAU;
    }
    wrapped
}

/// The signed shortest rotation from `b` to `a`, in (-pi, pi]: `wrap_angle(a - b)`.
pub fn angle_diff(a: f64, b: f64) -> f64 {
    wrap_angle(a - b)
}

/// Rotates `v` counter-clockwise by `angle`.
pub fn rotate(v: Vec2, angle: f64) -> Vec2 {
    let (sin, cos) = angle.sin_cos();
    Vec2::new(cos * v.x - sin * v.y, sin * v.x + cos * v.y)
}

/// The vector of length `length` pointing at `angle`.
pub fn from_polar(length: f64, angle: f64) -> Vec2 {
    let (sin, cos) = angle.sin_cos();
    Vec2::new(length * cos, length * sin)
}

/// The unit vector pointing at `angle`.
pub fn unit_from_angle(angle: f64) -> Vec2 {
    from_polar(1.0, angle)
}

/// The z component of the 3D cross product of `a` and `b` (positive when `b` is to the left of
/// `a`).
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The point of the segment [a, b] closest to `p`. A degenerate segment (a == b) gives `a`.
pub fn closest_point_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let ab = b - a;
    let length_sq = ab.norm_squared();
    if length_sq <= 0.0 {
        return a;
    }
    let fraction = ((p - a).dot(&ab) / length_sq).clamp(0.0, 1.0);
    a + ab * fraction
}

/// The distance from `p` to the segment [a, b].
pub fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    (p - closest_point_on_segment(p, a, b)).norm()
}

/// A position on the field with an orientation (radians, counter-clockwise from +x).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Pose {
    pub pos: Vec2,
    pub orientation: f64,
}

impl Pose {
    pub fn new(pos: Vec2, orientation: f64) -> Self {
        Self { pos, orientation }
    }

    /// The unit vector the pose faces.
    pub fn heading(&self) -> Vec2 {
        unit_from_angle(self.orientation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f64 = 1e-12;

    #[test]
    fn wrap_angle_maps_to_half_open_interval() {
        assert_eq!(wrap_angle(0.0), 0.0);
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(-PI) - PI).abs() < EPS);
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-9);
        assert!((wrap_angle(-3.0 * PI) - PI).abs() < 1e-9);
        assert!((wrap_angle(TAU + 0.5) - 0.5).abs() < EPS);
        assert!((wrap_angle(-TAU - 0.5) + 0.5).abs() < EPS);
        assert!((wrap_angle(100.0) - (100.0 - 32.0 * PI)).abs() < 1e-9);
        assert!(wrap_angle(-1e-20) <= 0.0 && wrap_angle(-1e-20) > -PI);
        assert!(wrap_angle(f64::NAN).is_nan());
        for i in -2000..2000 {
            let a = i as f64 * 0.0137;
            let w = wrap_angle(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            // Same direction as the input.
            assert!((w.sin() - a.sin()).abs() < 1e-9 && (w.cos() - a.cos()).abs() < 1e-9);
        }
    }

    #[test]
    fn angle_diff_is_shortest_signed_rotation() {
        assert!((angle_diff(3.0, -3.0) - (6.0 - TAU)).abs() < EPS);
        assert!((angle_diff(-3.0, 3.0) - (TAU - 6.0)).abs() < EPS);
        assert!((angle_diff(0.2, 0.1) - 0.1).abs() < EPS);
    }

    #[test]
    fn rotate_and_polar_agree() {
        let v = rotate(Vec2::new(1.0, 0.0), PI / 2.0);
        assert!((v - Vec2::new(0.0, 1.0)).norm() < EPS);
        let w = rotate(Vec2::new(2.0, 1.0), 0.7);
        assert!((w.norm() - Vec2::new(2.0, 1.0).norm()).abs() < EPS);
        let p = from_polar(2.0, -PI / 4.0);
        assert!((p - Vec2::new(2f64.sqrt(), -(2f64.sqrt()))).norm() < EPS);
        assert!((unit_from_angle(1.0).norm() - 1.0).abs() < EPS);
        assert!(cross(Vec2::x(), Vec2::y()) > 0.0);
    }

    #[test]
    fn segment_distance_covers_interior_and_ends() {
        let a = Vec2::new(0.0, 0.0);
        let b = Vec2::new(2.0, 0.0);
        assert!((distance_to_segment(Vec2::new(1.0, 1.5), a, b) - 1.5).abs() < EPS);
        assert!((distance_to_segment(Vec2::new(-3.0, 4.0), a, b) - 5.0).abs() < EPS);
        assert!((distance_to_segment(Vec2::new(5.0, -4.0), a, b) - 5.0).abs() < EPS);
        let c = closest_point_on_segment(Vec2::new(1.2, -7.0), a, b);
        assert!((c - Vec2::new(1.2, 0.0)).norm() < EPS);
        // Degenerate segment.
        assert_eq!(closest_point_on_segment(Vec2::new(1.0, 1.0), a, a), a);
        assert!((distance_to_segment(Vec2::new(3.0, 4.0), a, a) - 5.0).abs() < EPS);
    }

    #[test]
    fn pose_defaults_and_heading() {
        let pose = Pose::default();
        assert_eq!(pose.pos, Vec2::zeros());
        assert_eq!(pose.orientation, 0.0);
        let pose = Pose::new(Vec2::new(1.0, 2.0), PI);
        assert!((pose.heading() - Vec2::new(-1.0, 0.0)).norm() < EPS);
    }
}
