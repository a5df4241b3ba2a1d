//! The scripted team at the game's restarts: it places the ball for its own free kicks, forms
//! up for penalties, and takes robots off the field while a yellow card runs. Team frame, as
//! in the rest of the opponent.

use super::{angle_of, unit_or, Body, Intent, ScriptedOpponent, Tactic, BALL_KEEP_OFF};
use crate::physics::{ActuatorCommand, MotionRequest};
use domain::geometry::wrap_angle;
use domain::Vec2;

/// The placer aims the ball this close to the spot (m), inside the referee's 0.15 m.
const PLACE_PRECISION: f64 = 0.06;
/// Once the ball lies there it backs off to this gap between its front and the ball (m),
/// beyond the 0.05 m the referee asks.
const PLACER_BACK_OFF: f64 = 0.12;
/// Speeds while carrying the ball, when near it and otherwise (m/s): slow enough for the
/// dribbler to keep it and to take it without bouncing it away.
const CARRY_SPEED: f64 = 0.8;
/// Braking with the ball (m/s^2), well inside the dribbler's grip, and the gain that stops it
/// on the spot (1/s).
const CARRY_DECEL: f64 = 1.0;
const CARRY_GAIN: f64 = 2.0;
/// A held ball is turned with at most this angular speed (rad/s): its grip holds it.
const HELD_TURN_RATE: f64 = 2.0;
/// While carrying, a command differs from the robot's velocity by at most this (m/s): a robot
/// that follows its command with a lag then accelerates gently (0.03 m/s over a 50 ms lag is
/// 0.6 m/s^2), one that follows at once within 3 m/s^2 at 100 Hz.
const CARRY_STEP: f64 = 0.03;
const NEAR_BALL_SPEED: f64 = 0.5;
const PLACER_SPEED: f64 = 2.0;
/// "Near the ball": within this of it (m).
const NEAR_BALL: f64 = 0.35;
pub(super) const PLACER_DRIBBLER_RPM: f64 = 3000.0;
/// Robots leaving the field park this far beyond the touch line (m), their centres apart by
/// `PARKING_GAP` along it, from the halfway line into their own half.
const PARKING_BEYOND_LINE: f64 = 0.18;
const PARKING_GAP: f64 = 0.25;
/// At a penalty every robot but the taker and the keeper stays this far behind the ball (m).
const PENALTY_BEHIND: f64 = 1.0;
const PENALTY_MARGIN: f64 = 0.1;

impl ScriptedOpponent {
    /// Takes the ball (dribbler on, facing it), carries it to `spot` without turning, lets go
    /// and backs away.
    pub(super) fn placer(&self, robot: &Body, ball: Vec2, spot: Vec2, holding: bool) -> Intent {
        let to_ball = ball - robot.pos;
        let facing = angle_of(to_ball);
        if (ball - spot).norm() <= PLACE_PRECISION {
            // Placed: let go and back off along the line it came.
            let back = unit_or(robot.pos - ball, -Vec2::x());
            return Intent {
                target: ball + back * (self.touch_distance + PLACER_BACK_OFF),
                orientation: facing,
                kick_speed: 0.0,
                dribble: false,
                chip: false,
            };
        }
        if holding {
            let heading = Vec2::new(robot.orientation.cos(), robot.orientation.sin());
            return Intent {
                target: spot - heading * self.touch_distance,
                orientation: robot.orientation,
                kick_speed: 0.0,
                dribble: true,
                chip: false,
            };
        }
        let direction = unit_or(to_ball, Vec2::x());
        let lined_up = wrap_angle(robot.orientation - facing).abs() < 0.15;
        let reach = if lined_up && to_ball.norm() < NEAR_BALL {
            // Drive the front into the ball for the dribbler to take it.
            self.touch_distance - 0.01
        } else {
            self.touch_distance + 0.06
        };
        Intent {
            target: ball - direction * reach,
            orientation: facing,
            kick_speed: 0.0,
            dribble: true,
            chip: false,
        }
    }

    /// Carrying the ball: toward the intent, braking gently and turning slowly so the
    /// dribbler keeps it.
    pub(super) fn carry(&self, robot: &Body, intent: &Intent) -> ActuatorCommand {
        let error = intent.target - robot.pos;
        let distance = error.norm();
        let speed = CARRY_SPEED
            .min((2.0 * CARRY_DECEL * distance).sqrt())
            .min(CARRY_GAIN * distance);
        let wanted = unit_or(error, Vec2::zeros()) * speed;
        let change = wanted - robot.vel;
        let velocity = self.to_team(robot.vel + unit_or(change, Vec2::zeros()) * change.norm().min(CARRY_STEP));
        ActuatorCommand {
            motion: MotionRequest::Global {
                vx: velocity.x,
                vy: velocity.y,
                angular: (wrap_angle(intent.orientation - robot.orientation) * 6.0)
                    .clamp(-HELD_TURN_RATE, HELD_TURN_RATE)
                    * self.flip,
            },
            kick_speed: intent.kick_speed,
            kick_angle: 0.0,
            dribbler_rpm: PLACER_DRIBBLER_RPM,
        }
    }

    pub(super) fn placer_speed(&self, robot: &Body, ball: Vec2, holding: bool) -> f64 {
        if holding {
            CARRY_SPEED
        } else if (ball - robot.pos).norm() < NEAR_BALL {
            NEAR_BALL_SPEED
        } else {
            PLACER_SPEED
        }
    }

    /// Where the `k`th robot taken off for a card waits: beyond the touch line, in its half.
    pub(super) fn leave_field(&self, k: usize) -> Intent {
        let target = Vec2::new(
            -0.3 - PARKING_GAP * k as f64,
            -(self.field.half_width() + PARKING_BEYOND_LINE),
        );
        Intent {
            target,
            orientation: 0.0,
            kick_speed: 0.0,
            dribble: false,
            chip: false,
        }
    }

    /// The penalty's formation: the taker behind the ball facing the goal it attacks, the
    /// keeper on its goal line, everyone else a metre behind the ball.
    pub(super) fn penalty_formation(&self, intent: &mut Intent, tactic: Tactic, own: bool, ball: Vec2) {
        let half_length = self.field.half_length();
        match (tactic, own) {
            (Tactic::Attacker, true) => {
                if intent.kick_speed == 0.0 && (intent.target - ball).norm() > BALL_KEEP_OFF {
                    // Not under way yet: wait just behind the ball.
                    intent.target = ball - Vec2::x() * (self.touch_distance + super::SET_PIECE_STAGING_MARGIN + 0.04);
                    intent.orientation = 0.0;
                }
            }
            (Tactic::Goalkeeper, false) => {
                intent.target.x = -half_length + 0.1;
            }
            (Tactic::Goalkeeper, true) => {}
            _ => {
                // Behind the ball as the taker sees it: we attack +x, they attack -x.
                let limit = PENALTY_BEHIND + PENALTY_MARGIN;
                if own {
                    intent.target.x = intent.target.x.min(ball.x - limit);
                } else {
                    intent.target.x = intent.target.x.max(ball.x + limit);
                }
            }
        }
    }
}
