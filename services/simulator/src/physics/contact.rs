//! Contact geometry: the robot hull (a disc cut flat at the front), wall segments, and the
//! impulse that makes a body bounce off a surface.

use domain::geometry::closest_point_on_segment;
use domain::Vec2;

/// The nearest surface point of a body to a point outside (or inside) it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceContact {
    /// The closest point on the surface.
    pub point: Vec2,
    /// Unit normal pointing out of the body, toward the query point.
    pub normal: Vec2,
    /// Signed distance from the surface to the query point (negative inside).
    pub distance: f64,
    /// Whether the point lies on the flat front (kicker and dribbler).
    pub on_front: bool,
}

/// Closest point of the robot hull to `p`, all in the robot's frame (x forward). The hull is the
/// disc of `radius` cut by the plane x = `front_distance`.
pub fn hull_contact(p: Vec2, radius: f64, front_distance: f64) -> SurfaceContact {
    let half_width = (radius * radius - front_distance * front_distance).max(0.0).sqrt();
    let norm = p.norm();
    let radial_normal = if norm > 1e-12 { p / norm } else { Vec2::new(-1.0, 0.0) };
    let front = |distance: f64| SurfaceContact {
        point: Vec2::new(front_distance, p.y.clamp(-half_width, half_width)),
        normal: Vec2::new(1.0, 0.0),
        distance,
        on_front: true,
    };
    let arc = |distance: f64| SurfaceContact {
        point: radial_normal * radius,
        normal: radial_normal,
        distance,
        on_front: false,
    };
    let inside = norm < radius && p.x < front_distance;
    if inside {
        let to_front = front_distance - p.x;
        let to_arc = radius - norm;
        return if to_front < to_arc {
            front(-to_front)
        } else {
            arc(-to_arc)
        };
    }
    if p.x >= front_distance && p.y.abs() <= half_width {
        return front(p.x - front_distance);
    }
    if (radial_normal * radius).x <= front_distance {
        return arc(norm - radius);
    }
    // Beyond a corner of the front plate.
    let corner = Vec2::new(front_distance, half_width.copysign(p.y));
    let offset = p - corner;
    let distance = offset.norm();
    let normal = if distance > 1e-12 {
        offset / distance
    } else {
        Vec2::new(1.0, 0.0)
    };
    SurfaceContact {
        point: corner,
        normal,
        distance,
        on_front: false,
    }
}

/// Closest point of a wall segment (a capsule of `half_thickness`) to `p`.
pub fn segment_contact(p: Vec2, a: Vec2, b: Vec2, half_thickness: f64) -> SurfaceContact {
    let q = closest_point_on_segment(p, a, b);
    let offset = p - q;
    let distance = offset.norm();
    let normal = if distance > 1e-12 {
        offset / distance
    } else {
        let along = (b - a).normalize();
        Vec2::new(-along.y, along.x)
    };
    SurfaceContact {
        point: q + normal * half_thickness,
        normal,
        distance: distance - half_thickness,
        on_front: false,
    }
}

/// The velocity after bouncing off a surface moving at `surface_velocity`: the normal part of
/// the relative velocity is reversed and scaled by `restitution`, the tangential part is kept.
/// A body already separating keeps its velocity.
pub fn bounce(velocity: Vec2, surface_velocity: Vec2, normal: Vec2, restitution: f64) -> Vec2 {
    let relative = velocity - surface_velocity;
    let approach = relative.dot(&normal);
    if approach >= 0.0 {
        return velocity;
    }
    velocity - normal * ((1.0 + restitution) * approach)
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: f64 = 0.09;
    const FRONT: f64 = 0.075;

    #[test]
    fn the_front_is_flat_and_the_back_is_round() {
        let c = hull_contact(Vec2::new(0.1, 0.01), R, FRONT);
        assert!(c.on_front && (c.distance - 0.025).abs() < 1e-12 && c.normal == Vec2::new(1.0, 0.0));
        let c = hull_contact(Vec2::new(-0.2, 0.0), R, FRONT);
        assert!(!c.on_front && (c.distance - 0.11).abs() < 1e-12 && (c.normal.x + 1.0).abs() < 1e-12);
        // Beyond the corner of the front plate.
        let c = hull_contact(Vec2::new(0.1, 0.06), R, FRONT);
        assert!(!c.on_front && c.point.x == FRONT && c.point.y > 0.0);
        // Beside the front plate, the arc is nearer than the corner.
        let c = hull_contact(Vec2::new(0.1, 0.08), R, FRONT);
        assert!(!c.on_front && c.point.x < FRONT && (c.point.norm() - R).abs() < 1e-12);
    }

    #[test]
    fn points_inside_are_pushed_out_through_the_nearest_face() {
        let c = hull_contact(Vec2::new(0.07, 0.0), R, FRONT);
        assert!(c.on_front && (c.distance + 0.005).abs() < 1e-12);
        let c = hull_contact(Vec2::new(-0.085, 0.0), R, FRONT);
        assert!(!c.on_front && (c.distance + 0.005).abs() < 1e-12);
    }

    #[test]
    fn bouncing_reverses_only_the_approaching_normal_part() {
        let n = Vec2::new(1.0, 0.0);
        let v = bounce(Vec2::new(-2.0, 1.0), Vec2::zeros(), n, 0.5);
        assert!((v - Vec2::new(1.0, 1.0)).norm() < 1e-12);
        assert_eq!(bounce(Vec2::new(2.0, 1.0), Vec2::zeros(), n, 0.5), Vec2::new(2.0, 1.0));
        // A surface moving into a resting ball pushes it.
        let v = bounce(Vec2::zeros(), Vec2::new(1.0, 0.0), n, 0.0);
        assert!((v - Vec2::new(1.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn segment_contact_measures_from_the_wall_surface() {
        let c = segment_contact(Vec2::new(1.0, 0.5), Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0), 0.01);
        assert!((c.distance - 0.49).abs() < 1e-12 && (c.normal - Vec2::new(0.0, 1.0)).norm() < 1e-12);
    }
}
