//! The robot every algorithm assumes, ours and theirs: the largest the rules allow (within a
//! 0.18 m diameter, 0.15 m high), its flat front with the kicker and dribbler 0.075 m ahead of
//! the centre (ssl-protocols.md "Field dimensions", algorithms.md section 8).

use crate::rules::BALL_RADIUS;

/// A robot's body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotSpec {
    pub radius: f64,
    pub height: f64,
    /// From the centre to the flat front, where the kicker and the dribbler are.
    pub front_distance: f64,
}

/// The robot of this stack and of the built-in simulator.
pub const ROBOT: RobotSpec = RobotSpec {
    radius: 0.09,
    height: 0.15,
    front_distance: 0.075,
};

// The rules' bounds: within a 0.18 m diameter and 0.15 m high.
const _: () = assert!(2.0 * ROBOT.radius <= 0.18 && ROBOT.height <= 0.15);

impl RobotSpec {
    /// Robot centre to ball centre when the ball touches the hull: the closest they get.
    pub const fn ball_contact_distance(&self) -> f64 {
        self.radius + BALL_RADIUS
    }

    /// Half the width of the flat front (where the round hull cuts it).
    pub fn front_half_width(&self) -> f64 {
        (self.radius * self.radius - self.front_distance * self.front_distance)
            .max(0.0)
            .sqrt()
    }
}

impl Default for RobotSpec {
    fn default() -> Self {
        ROBOT
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ball_touches_the_hull_and_the_front_is_a_chord() {
        assert!((ROBOT.ball_contact_distance() - 0.1115).abs() < 1e-12);
        assert!((ROBOT.front_half_width() - 0.049_749_37).abs() < 1e-6);
    }
}
