//! How a robot follows its velocity commands, as far as the stack models it: the command acts
//! some latency after it was sent, and the robot's velocity moves toward the commanded one
//! with a first-order response (its time constant, if it has one) within acceleration limits
//! (what SSL firmware does). One model for the estimator, which
//! predicts our robots from their last detection to "now", and for motion, which predicts them
//! from "now" to the moment its next command acts.

use crate::geometry::{rotate, wrap_angle};
use crate::Vec2;

/// The kinematic state of a robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    pub pos: Vec2,
    pub vel: Vec2,
    pub orientation: f64,
    pub angular_vel: f64,
}

/// A velocity command in the robot's own frame (m/s, rad/s counter-clockwise).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LocalVelocity {
    pub forward: f64,
    pub left: f64,
    pub angular: f64,
}

/// How quickly the firmware reaches a commanded velocity (m/s^2, rad/s^2), and the time
/// constant of its first-order response (s; 0: at once, within the limits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracking {
    pub max_accel: f64,
    pub max_angular_accel: f64,
    pub lag: f64,
}

impl Tracking {
    /// The fraction of the gap to a commanded velocity a first-order response closes in `dt`.
    pub fn response(&self, dt: f64) -> f64 {
        if self.lag > 0.0 {
            1.0 - (-dt / self.lag).exp()
        } else {
            1.0
        }
    }
}

/// One step of `dt` seconds: toward `command` within the acceleration limits, at constant
/// acceleration over the step; without a command the robot keeps its velocity.
pub fn step(s: Kinematics, command: Option<LocalVelocity>, dt: f64, tracking: &Tracking) -> Kinematics {
    let Some(c) = command else {
        return Kinematics {
            pos: s.pos + s.vel * dt,
            orientation: wrap_angle(s.orientation + s.angular_vel * dt),
            ..s
        };
    };
    // The command is turned into the field frame with the orientation in the middle of the step.
    let heading = s.orientation + 0.5 * s.angular_vel * dt;
    let wanted = rotate(Vec2::new(c.forward, c.left), heading);
    let response = tracking.response(dt);
    let change = (wanted - s.vel) * response;
    let max_change = tracking.max_accel.abs() * dt;
    let vel = if change.norm() > max_change {
        s.vel + change * (max_change / change.norm())
    } else if response == 1.0 {
        wanted
    } else {
        s.vel + change
    };
    let max_angular_change = tracking.max_angular_accel.abs() * dt;
    let angular_vel =
        s.angular_vel + ((c.angular - s.angular_vel) * response).clamp(-max_angular_change, max_angular_change);
    Kinematics {
        pos: s.pos + (s.vel + vel) * (0.5 * dt),
        vel,
        orientation: wrap_angle(s.orientation + (s.angular_vel + angular_vel) * (0.5 * dt)),
        angular_vel,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRACKING: Tracking = Tracking {
        max_accel: 3.0,
        max_angular_accel: 10.0,
        lag: 0.0,
    };

    fn at_rest() -> Kinematics {
        Kinematics {
            pos: Vec2::zeros(),
            vel: Vec2::zeros(),
            orientation: 0.0,
            angular_vel: 0.0,
        }
    }

    #[test]
    fn a_command_is_reached_within_the_acceleration_limits() {
        let forward = LocalVelocity {
            forward: 1.0,
            left: 0.0,
            angular: 2.0,
        };
        let mut s = at_rest();
        for _ in 0..10 {
            s = step(s, Some(forward), 0.01, &TRACKING);
        }
        // 0.1 s at 3 m/s^2 and 10 rad/s^2: 0.3 m/s (turning with the robot) and 1 rad/s,
        // 0.015 m and 0.05 rad.
        assert!(
            (s.vel.norm() - 0.3).abs() < 1e-3 && (s.angular_vel - 1.0).abs() < 1e-12,
            "{s:?}"
        );
        assert!(
            (s.pos.x - 0.015).abs() < 1e-3 && (s.orientation - 0.05).abs() < 1e-12,
            "{s:?}"
        );
        for _ in 0..100 {
            s = step(s, Some(forward), 0.01, &TRACKING);
        }
        assert!(
            (s.vel.norm() - 1.0).abs() < 1e-12 && (s.angular_vel - 2.0).abs() < 1e-12,
            "{s:?}"
        );
    }

    #[test]
    fn a_lagging_robot_closes_the_gap_to_its_command_by_the_first_order_response() {
        // A step the acceleration limit does not cut: 1 - 1/e of it after one time constant,
        // in steps of any length (the simulator's 1 ms, the prediction's frame).
        let lagging = Tracking { lag: 0.05, ..TRACKING };
        let small = LocalVelocity {
            forward: 0.1,
            ..LocalVelocity::default()
        };
        for steps in [50, 3] {
            let mut s = at_rest();
            for _ in 0..steps {
                s = step(s, Some(small), 0.05 / f64::from(steps), &lagging);
            }
            assert!((s.vel.x / 0.1 - (1.0 - (-1.0f64).exp())).abs() < 1e-9, "{steps}: {s:?}");
        }
        // A large step is cut by the limit first, as without the lag.
        let fast = LocalVelocity {
            forward: 3.0,
            ..LocalVelocity::default()
        };
        let s = step(at_rest(), Some(fast), 0.01, &lagging);
        assert!((s.vel.x - 0.03).abs() < 1e-12, "{s:?}");
    }

    #[test]
    fn a_local_command_turns_with_the_robot_and_none_keeps_the_velocity() {
        let facing_y = Kinematics {
            orientation: std::f64::consts::FRAC_PI_2,
            ..at_rest()
        };
        let forward = LocalVelocity {
            forward: 0.01,
            ..LocalVelocity::default()
        };
        let s = step(facing_y, Some(forward), 0.01, &TRACKING);
        assert!(s.vel.x.abs() < 1e-12 && (s.vel.y - 0.01).abs() < 1e-12, "{s:?}");
        let coasting = step(s, None, 1.0, &TRACKING);
        assert_eq!(coasting.vel, s.vel);
        assert!((coasting.pos.y - s.pos.y - 0.01).abs() < 1e-12);
    }
}
