//! What a camera cannot see: a point hidden behind a robot's body, as seen from the camera's
//! position and height. A robot is its hull (a disc cut flat at the front) raised to its
//! height, plus the part of its top that covers the dribbler beyond the front plate.

use domain::geometry::rotate;
use domain::Vec2;

/// A robot's body as the cameras see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    pub radius: f64,
    pub front_distance: f64,
    pub height: f64,
    /// How far the top reaches beyond the front plate over the dribbler (m).
    pub cover: f64,
}

/// A point in space: where on the carpet, and how high.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point3 {
    pub xy: Vec2,
    pub z: f64,
}

/// Whether the robot at `pos` facing `orientation` stands in the line of sight from `eye`
/// to `target`.
pub fn hides(body: &Body, pos: Vec2, orientation: f64, eye: Point3, target: Point3) -> bool {
    if target.z >= body.height || eye.z <= body.height {
        return false;
    }
    // The part of the line of sight below the robot's top, seen from above, in the robot's
    // frame (x forward).
    let below_top = (body.height - target.z) / (eye.z - target.z);
    let local = |p: Vec2| rotate(p - pos, -orientation);
    let from = local(target.xy);
    let to = local(target.xy + (eye.xy - target.xy) * below_top);
    crosses_hull(from, to, body) || crosses_cover(from, to, body)
}

/// The parameters in [0, 1] where the segment `from + s (to - from)` lies inside the disc of
/// `radius` around the origin, if any.
fn disc_interval(from: Vec2, to: Vec2, radius: f64) -> Option<(f64, f64)> {
    let d = to - from;
    let (a, b, c) = (d.dot(&d), from.dot(&d), from.dot(&from) - radius * radius);
    if a < 1e-18 {
        return (c <= 0.0).then_some((0.0, 1.0));
    }
    let discriminant = b * b - a * c;
    if discriminant < 0.0 {
        return None;
    }
    let root = discriminant.sqrt();
    let (enter, leave) = (((-b - root) / a).max(0.0), ((-b + root) / a).min(1.0));
    (enter <= leave).then_some((enter, leave))
}

/// Narrows `[enter, leave]` to where `value(s) = start + s * slope` is at most `limit`.
fn below(enter: f64, leave: f64, start: f64, slope: f64, limit: f64) -> Option<(f64, f64)> {
    let (mut enter, mut leave) = (enter, leave);
    if slope.abs() < 1e-18 {
        return (start <= limit).then_some((enter, leave));
    }
    let crossing = (limit - start) / slope;
    if slope > 0.0 {
        leave = leave.min(crossing);
    } else {
        enter = enter.max(crossing);
    }
    (enter <= leave).then_some((enter, leave))
}

fn crosses_hull(from: Vec2, to: Vec2, body: &Body) -> bool {
    disc_interval(from, to, body.radius)
        .and_then(|(enter, leave)| below(enter, leave, from.x, to.x - from.x, body.front_distance))
        .is_some()
}

fn crosses_cover(from: Vec2, to: Vec2, body: &Body) -> bool {
    if body.cover <= 0.0 {
        return false;
    }
    let half_width = (body.radius * body.radius - body.front_distance * body.front_distance)
        .max(0.0)
        .sqrt();
    let d = to - from;
    // Inside the box front <= x <= front + cover, |y| <= half width: four half-planes.
    let span = below(0.0, 1.0, from.x, d.x, body.front_distance + body.cover)
        .and_then(|(e, l)| below(e, l, -from.x, -d.x, -body.front_distance))
        .and_then(|(e, l)| below(e, l, from.y, d.y, half_width))
        .and_then(|(e, l)| below(e, l, -from.y, -d.y, half_width));
    span.is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    const BODY: Body = Body {
        radius: 0.09,
        front_distance: 0.075,
        height: 0.15,
        cover: 0.02,
    };
    const BALL_CENTRE_HEIGHT: f64 = 0.0215;

    /// Whether a robot at the origin facing +x hides a ball at `ball` from a camera 4 m above
    /// `camera`.
    fn hidden(ball: (f64, f64), camera: (f64, f64), body: Body) -> bool {
        let eye = Point3 {
            xy: Vec2::new(camera.0, camera.1),
            z: 4.0,
        };
        let target = Point3 {
            xy: Vec2::new(ball.0, ball.1),
            z: BALL_CENTRE_HEIGHT,
        };
        hides(&body, Vec2::zeros(), 0.0, eye, target)
    }

    #[test]
    fn a_ball_just_behind_a_robot_is_hidden_from_a_camera_beyond_it() {
        let behind = (-0.12, 0.0);
        // Looking over the robot from 2 m in front: the line of sight crosses the body.
        assert!(hidden(behind, (2.0, 0.0), BODY));
        // From behind the ball, or right above it, nothing is in the way.
        assert!(!hidden(behind, (-2.0, 0.0), BODY));
        assert!(!hidden(behind, (-0.12, 0.0), BODY));
        // Farther behind, the line of sight clears the robot's top (0.15 m over 4 m: the
        // shadow reaches about 3.2 % of the camera's distance beyond the hull).
        assert!(!hidden((-0.2, 0.0), (2.0, 0.0), BODY));
        // Beside the robot, out of the shadow.
        assert!(!hidden((-0.12, 0.2), (2.0, 0.0), BODY));
    }

    #[test]
    fn a_ball_on_the_dribbler_is_seen_only_from_in_front_under_the_cover() {
        let touching = (0.075 + 0.0215, 0.0);
        let uncovered = Body { cover: 0.0, ..BODY };
        // From behind, the body hides it either way.
        assert!(hidden(touching, (-2.0, 0.0), uncovered));
        // From the side a little behind the front, only the cover over the dribbler does.
        assert!(!hidden(touching, (-0.3, 2.0), uncovered));
        assert!(hidden(touching, (-0.3, 2.0), BODY));
        // From the side a little ahead, and from in front, the camera sees it.
        assert!(!hidden(touching, (0.3, 2.0), BODY));
        assert!(!hidden(touching, (2.0, 0.0), BODY));
        // A cover reaching over the ball's centre hides it from every camera.
        let deep = Body { cover: 0.025, ..BODY };
        assert!(hidden(touching, (2.0, 0.0), deep));
        assert!(hidden(touching, (0.1, -2.0), deep));
    }

    #[test]
    fn a_ball_above_the_robots_is_never_hidden() {
        let eye = Point3 {
            xy: Vec2::new(2.0, 0.0),
            z: 4.0,
        };
        let flying = Point3 {
            xy: Vec2::new(-0.12, 0.0),
            z: 0.2,
        };
        assert!(!hides(&BODY, Vec2::zeros(), 0.0, eye, flying));
        // The same ball on the ground is hidden, and turning the robot moves the shadow.
        let rolling = Point3 { z: 0.0215, ..flying };
        assert!(hides(&BODY, Vec2::zeros(), 0.0, eye, rolling));
        assert!(hides(&BODY, Vec2::zeros(), 1.0, eye, rolling));
        assert!(!hides(&BODY, Vec2::new(0.0, 0.3), 0.0, eye, rolling));
    }
}
