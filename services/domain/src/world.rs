//! The estimated world and the plans and commands derived from it. Team-relative coordinates:
//! we always attack +x, so strategy never cares about colour or side.

use crate::ball::{BallModel, BallPhase};
use crate::field::Field;
use crate::game::TeamGame;
use crate::Vec2;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Team {
    Ours,
    Theirs,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RobotState {
    pub id: u8,
    pub pos: Vec2,
    pub vel: Vec2,
    pub orientation: f64,
    pub angular_vel: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BallState {
    pub pos: Vec2,
    pub vel: Vec2,
    /// Height above the carpet (m); 0 for a ball on the ground.
    pub z: f64,
    /// Sliding after a kick or rolling: how `BallModel` predicts it (a flying ball is reported
    /// sliding at its speed, which is what it does on landing).
    pub phase: BallPhase,
}

/// A kick (or another sudden velocity change of the ball) the estimator detected.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kick {
    /// Estimated stack time (s) of the kick.
    pub time: f64,
    /// Stack time (s) of the capture instant in which it was detected.
    pub detected: f64,
    /// Where the ball was kicked from, team-relative.
    pub origin: Vec2,
    /// Estimated kick speed v0 (m/s).
    pub speed: f64,
    /// The robot within `KICK_ROBOT_DISTANCE` of the origin, if any: ours or theirs, and id.
    pub robot: Option<(Team, u8)>,
    /// A chip: our command asked for one, or the ball was seen in the air after the kick.
    pub chip: bool,
    /// The velocity change was confirmed by the following frames (else still tentative).
    pub confirmed: bool,
}

/// Everything strategy and motion know at one instant.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct World {
    /// Stack time (s, monotonic) at which this state holds.
    pub time: f64,
    pub ball: Option<BallState>,
    pub ours: Vec<RobotState>,
    pub theirs: Vec<RobotState>,
    pub game: TeamGame,
    pub field: Field,
    /// The two-phase ball model in use (the geometry's `straight_two_phase`, else defaults).
    pub ball_model: BallModel,
    /// True when no camera has been heard from for longer than the vision timeout: positions
    /// are predictions, and motion brakes.
    pub stale: bool,
    /// The newest kick the estimator detected (who, when, how fast).
    pub last_kick: Option<Kick>,
    /// The robot whose front the ball lies on (in its dribbler), seen or hidden there.
    pub possession: Option<(Team, u8)>,
}

impl World {
    pub fn our_robot(&self, id: u8) -> Option<&RobotState> {
        self.ours.iter().find(|r| r.id == id)
    }
}

/// What a robot is asked to do; motion turns it into velocities every frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Skill {
    /// Brake to a standstill.
    #[default]
    Stop,
    /// Drive to the target pose.
    GoTo,
    /// Get behind the ball and kick it toward `kick_target`.
    Kick,
    /// Intercept the moving ball, facing `kick_target`.
    Intercept,
    /// Be at the target pose at `arrival_time`, facing the ball, dribbler on.
    Receive,
    /// Take the ball with the dribbler and carry it until the ball lies at the target, the
    /// robot facing `orientation`.
    Dribble,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RobotPlan {
    pub id: u8,
    pub skill: Skill,
    pub target: Vec2,
    pub orientation: f64,
    /// Stack time (s) at which the robot should arrive; 0 = as soon as possible.
    pub arrival_time: f64,
    pub kick_target: Vec2,
    pub kick_speed: f64,
    pub chip_speed: f64,
    /// Dribbler speed, 0..1 of the maximum.
    pub dribbler: f64,
}

/// Strategy's output for one world.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Plan {
    /// The world time this plan was made for.
    pub time: f64,
    pub robots: Vec<RobotPlan>,
}

/// A velocity command for one robot, in the robot's own frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RobotCommand {
    pub id: u8,
    /// m/s along the robot's heading.
    pub forward: f64,
    /// m/s to the robot's left.
    pub left: f64,
    /// rad/s, counter-clockwise.
    pub angular: f64,
    /// Flat kick speed (m/s), 0 = no kick.
    pub kick_speed: f64,
    /// Chip kick speed (m/s), 0 = no chip.
    pub chip_speed: f64,
    pub dribbler: f64,
}

impl RobotCommand {
    pub fn stop(id: u8) -> RobotCommand {
        RobotCommand {
            id,
            ..RobotCommand::default()
        }
    }

    pub fn is_stop(&self) -> bool {
        self.forward == 0.0
            && self.left == 0.0
            && self.angular == 0.0
            && self.kick_speed == 0.0
            && self.chip_speed == 0.0
    }
}
