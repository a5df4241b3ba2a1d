//! Our ball placement: carry the ball to the designated spot with the dribbler, let it go,
//! and back off so that it lies at rest with every robot clear of it.

use super::go_to;
use crate::playbook::scene::{face, Scene};
use domain::{RobotPlan, RobotState, Skill, Vec2};

/// Where a placement is; the playbook moves it on (`PlacerStep::next`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PlacerStep {
    /// Collect the ball and carry it to the spot.
    #[default]
    Carry,
    /// At the spot: dribbler off, stand still, since `since` frames.
    Release { frames: u32 },
    /// Back off from the ball.
    Retreat,
}

/// The ball counts as placed this close (m) to the spot (the rules accept 0.15 m).
pub const PLACED: f64 = 0.07;
/// ... and it must lie this close again after a release, else the carry starts over.
const STILL_PLACED: f64 = 0.12;
/// Frames the released ball is left to settle before the robot backs off.
const RELEASE_FRAMES: u32 = 12;
/// Within this of the spot (m) the carried ball is brought in without turning.
const FINAL_APPROACH: f64 = 0.3;
/// The placer backs off to this far (m) from the ball (0.05 m is the rules' least).
const RETREAT_DISTANCE: f64 = 0.35;

impl PlacerStep {
    /// The step for the next frame, from where the ball lies.
    pub fn next(self, ball: Vec2, ball_speed: f64, spot: Vec2) -> PlacerStep {
        let off = (ball - spot).norm();
        match self {
            PlacerStep::Carry if off < PLACED && ball_speed < 0.2 => PlacerStep::Release { frames: 0 },
            PlacerStep::Release { .. } | PlacerStep::Retreat if off > STILL_PLACED => PlacerStep::Carry,
            PlacerStep::Release { frames } if frames >= RELEASE_FRAMES => PlacerStep::Retreat,
            PlacerStep::Release { frames } => PlacerStep::Release { frames: frames + 1 },
            step => step,
        }
    }
}

pub fn ball_placer(robot: &RobotState, scene: &Scene, spot: Vec2, step: PlacerStep) -> RobotPlan {
    let ball = scene.ball.pos;
    match step {
        PlacerStep::Carry => {
            // Carried forward, the dribbler toward the spot (straight at it from where it lies);
            // near the spot the heading is kept: re-aimed at a spot a few centimetres off, the
            // robot would turn on the spot and swing the ball round it.
            let orientation = if (spot - ball).norm() > FINAL_APPROACH {
                face(ball, spot)
            } else {
                robot.orientation
            };
            RobotPlan {
                id: robot.id,
                skill: Skill::Dribble,
                target: spot,
                orientation,
                dribbler: 1.0,
                ..RobotPlan::default()
            }
        }
        PlacerStep::Release { .. } => go_to(robot.id, robot.pos, robot.orientation),
        PlacerStep::Retreat => {
            let away = (robot.pos - ball).try_normalize(1e-9).unwrap_or(Vec2::new(-1.0, 0.0));
            go_to(robot.id, ball + away * RETREAT_DISTANCE, face(robot.pos, ball))
        }
    }
}
