//! The world as it will be when this frame's commands act. A command reaches the robot some
//! latency after it was sent (radio, firmware, motors: 10-30 ms on real robots); meanwhile
//! the robot still follows the commands already on their way. Planned from the world as seen,
//! the command would be late by that latency: the robot overshoots, and a turn re-planned at
//! 60 Hz never settles. So motion plans from the world predicted to the moment its command
//! acts: our robots with the commands in flight (`domain::firmware`), the others at their
//! velocity, the ball along the two-phase model.

use domain::firmware::{self, Kinematics, LocalVelocity, Tracking};
use domain::geometry::wrap_angle;
use domain::{BallState, RobotCommand, RobotState, World};

/// Longest integration step (s).
const MAX_STEP: f64 = 0.005;

/// A command motion sent, and when.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sent {
    id: u8,
    /// World time of the frame it was computed for (s).
    at: f64,
    velocity: LocalVelocity,
}

/// The commands of the last latency and a period: those still on their way, and the one acting.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct InFlight {
    /// Oldest first.
    sent: Vec<Sent>,
}

impl InFlight {
    /// Commands sent for the world of time `at`; forgets those no longer acting by then.
    pub fn record(&mut self, commands: &[RobotCommand], at: f64, latency: f64) {
        if !at.is_finite() {
            return;
        }
        // Out of order (a world older than the last one): start again rather than mix.
        if self.sent.last().is_some_and(|s| s.at > at) {
            self.sent.clear();
        }
        self.sent.extend(commands.iter().map(|c| Sent {
            id: c.id,
            at,
            velocity: LocalVelocity {
                forward: c.forward,
                left: c.left,
                angular: c.angular,
            },
        }));
        // Keep every robot's newest command that acts by `at` (the one acting now), and all after.
        let acting_from = at - latency;
        let mut keep = vec![true; self.sent.len()];
        for (i, s) in self.sent.iter().enumerate() {
            let superseded = self.sent[i + 1..]
                .iter()
                .any(|later| later.id == s.id && later.at <= acting_from);
            keep[i] = !superseded;
        }
        let mut flags = keep.into_iter();
        self.sent.retain(|_| flags.next().unwrap_or(true));
    }

    /// Robot `robot` predicted `latency` ahead of `now` with the commands it follows meanwhile.
    /// A robot without a recorded command keeps its velocity.
    pub fn predict(&self, robot: &RobotState, now: f64, latency: f64, tracking: &Tracking) -> RobotState {
        let mine = || self.sent.iter().filter(|s| s.id == robot.id);
        let acts = |s: &Sent| s.at + latency;
        let mut state = Kinematics {
            pos: robot.pos,
            vel: robot.vel,
            orientation: robot.orientation,
            angular_vel: robot.angular_vel,
        };
        let end = now + latency;
        let mut t = now;
        while t < end {
            let active = mine().rfind(|s| acts(s) <= t).map(|s| s.velocity);
            let next_change = mine().map(acts).find(|&a| a > t).unwrap_or(end).min(end);
            let step_end = next_change.min(t + MAX_STEP);
            state = firmware::step(state, active, step_end - t, tracking);
            t = step_end;
        }
        RobotState {
            id: robot.id,
            pos: state.pos,
            vel: state.vel,
            orientation: state.orientation,
            angular_vel: state.angular_vel,
        }
    }
}

/// `world` predicted `latency` ahead: ours with their commands in flight, theirs at constant
/// velocity, the ball along its path.
pub fn predicted_world(world: &World, in_flight: &InFlight, latency: f64, tracking: &Tracking) -> World {
    // Zero, negative or NaN: the world as seen.
    if latency.is_nan() || latency <= 0.0 {
        return world.clone();
    }
    let coast = |r: &RobotState| RobotState {
        pos: r.pos + r.vel * latency,
        orientation: wrap_angle(r.orientation + r.angular_vel * latency),
        ..*r
    };
    World {
        time: world.time + latency,
        ball: world.ball.map(|b| ball_ahead(&b, world, latency)),
        ours: world
            .ours
            .iter()
            .map(|r| in_flight.predict(r, world.time, latency, tracking))
            .collect(),
        theirs: world.theirs.iter().map(coast).collect(),
        ..world.clone()
    }
}

/// A ball on the ground along the two-phase model; one in the air straight on.
fn ball_ahead(ball: &BallState, world: &World, latency: f64) -> BallState {
    let speed = ball.vel.norm();
    if ball.z > 0.0 || speed < 1e-9 {
        return BallState {
            pos: ball.pos + ball.vel * latency,
            ..*ball
        };
    }
    let direction = ball.vel / speed;
    let path = world.ball_model.path(speed, ball.phase);
    BallState {
        pos: ball.pos + direction * path.distance_at(latency),
        vel: direction * path.speed_at(latency),
        ..*ball
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use domain::Vec2;

    const TRACKING: Tracking = Tracking {
        max_accel: 3.0,
        max_angular_accel: 12.0,
        lag: 0.0,
    };
    const DT: f64 = 1.0 / 60.0;

    fn turning(id: u8, angular: f64) -> RobotCommand {
        RobotCommand {
            angular,
            ..RobotCommand::stop(id)
        }
    }

    fn at_rest(id: u8) -> RobotState {
        RobotState {
            id,
            pos: Vec2::zeros(),
            vel: Vec2::zeros(),
            orientation: 0.0,
            angular_vel: 0.0,
        }
    }

    #[test]
    fn the_commands_on_their_way_act_after_the_latency() {
        let latency = 2.0 * DT;
        let mut in_flight = InFlight::default();
        // Sent one and two frames ago: the older acts from now + 0, the newer from now + DT.
        in_flight.record(&[turning(1, 1.0)], -2.0 * DT, latency);
        in_flight.record(&[turning(1, 2.0)], -DT, latency);
        let p = in_flight.predict(&at_rest(1), 0.0, latency, &TRACKING);
        // Ramps at 12 rad/s^2 toward 1 rad/s (reached after 1/12 s), then toward 2.
        let expected = 12.0 * 2.0 * DT;
        assert!((p.angular_vel - expected).abs() < 1e-9, "{p:?}");
        // A robot without commands coasts; another robot's commands are not its own.
        let coasting = RobotState {
            vel: Vec2::new(1.0, 0.0),
            ..at_rest(2)
        };
        let q = in_flight.predict(&coasting, 0.0, latency, &TRACKING);
        assert!((q.pos.x - latency).abs() < 1e-12 && q.angular_vel == 0.0, "{q:?}");
    }

    #[test]
    fn a_command_not_yet_acting_changes_nothing_before_it_acts() {
        let mut in_flight = InFlight::default();
        in_flight.record(&[turning(1, 5.0)], 0.0, 0.05);
        // Predicted 0.05 s ahead from the moment it was sent: it acts just then.
        let p = in_flight.predict(&at_rest(1), 0.0, 0.05, &TRACKING);
        assert_eq!(p.angular_vel, 0.0);
    }

    #[test]
    fn only_the_commands_still_acting_are_kept() {
        let latency = 0.02;
        let mut in_flight = InFlight::default();
        for k in 0..20 {
            in_flight.record(&[turning(1, 1.0), turning(2, 1.0)], k as f64 * DT, latency);
        }
        // Per robot: the one acting now (sent two frames ago: 20 ms is more than a frame) and
        // the two on their way.
        assert_eq!(in_flight.sent.len(), 6, "{:?}", in_flight.sent);
    }

    #[test]
    fn the_world_ahead_moves_the_ball_along_its_model_and_the_opponents_at_their_speed() {
        let mut world = World {
            ball: Some(BallState {
                vel: Vec2::new(2.0, 0.0),
                ..BallState::default()
            }),
            theirs: vec![RobotState {
                vel: Vec2::new(0.0, 1.0),
                ..at_rest(3)
            }],
            ..World::default()
        };
        world.time = 10.0;
        let ahead = predicted_world(&world, &InFlight::default(), 0.1, &TRACKING);
        assert!((ahead.time - 10.1).abs() < 1e-12);
        let ball = ahead.ball.unwrap();
        assert!(ball.pos.x > 0.15 && ball.pos.x < 0.2 && ball.vel.x < 2.0, "{ball:?}");
        assert!((ahead.theirs[0].pos.y - 0.1).abs() < 1e-12);
        assert_eq!(predicted_world(&world, &InFlight::default(), 0.0, &TRACKING), world);
    }
}
