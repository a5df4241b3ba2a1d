//! Tactics: what one robot does, made concrete for this world as a `RobotPlan` for motion.
//! A play chooses each robot's tactic; the tactic knows nothing of the others' (what it needs
//! of them, a target or a time, the play puts into it).

mod defense;
mod goalkeeper;
mod placer;

use crate::playbook::scene::{face, Scene, CONTACT};
use domain::{RobotPlan, RobotState, Skill, Vec2};

pub use defense::{defender_spot, mark_spot, wall_spot};
pub use goalkeeper::keeper_stand;
pub use goalkeeper::{clear_direction, clear_target, goalkeeper, CLEAR_BALL_SPEED};
pub use placer::{ball_placer, PlacerStep};

/// What a robot does this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tactic {
    /// Brake and stand (HALT).
    Stop,
    /// Keep goal: block the ball's path, stand in the way of passes through the area, clear a
    /// resting ball along `clear` (a direction).
    Goalkeeper { clear: Vec2 },
    /// Kick the ball toward `target` at `speed` (a shot, a pass, a clearance); `chip` lifts it.
    /// Until `not_before` (stack time) it waits lined up behind the ball (pass-ahead).
    Kicker {
        target: Vec2,
        speed: f64,
        chip: bool,
        not_before: f64,
    },
    /// Take the ball under control with the dribbler, facing `facing`.
    Collect { facing: Vec2 },
    /// Be at `target` by `arrival_time` (0: at once) facing the ball, and take the pass.
    Receiver { target: Vec2, arrival_time: f64 },
    /// Meet a moving ball and redirect it toward `target` (one touch) at `speed`.
    Redirect { target: Vec2, speed: f64 },
    /// Stand at `target` facing the ball (supporters, defenders, markers, walls, formations).
    Position { target: Vec2 },
    /// Stand at `target` facing `orientation` (formations that face the goal).
    Pose { target: Vec2, orientation: f64 },
    /// Bring the ball to `spot` and leave it there (our ball placement).
    BallPlacer { spot: Vec2, step: PlacerStep },
    /// Leave the field (a robot too many after a yellow card): stand beyond the touch line.
    Off { target: Vec2 },
}

/// The plan that carries out `tactic` for `robot`.
pub fn plan(robot: &RobotState, tactic: &Tactic, scene: &Scene) -> RobotPlan {
    let id = robot.id;
    let ball = scene.ball.pos;
    match *tactic {
        Tactic::Stop => RobotPlan {
            id,
            skill: Skill::Stop,
            ..RobotPlan::default()
        },
        Tactic::Goalkeeper { clear } => goalkeeper(robot, scene, clear),
        Tactic::Kicker {
            target,
            speed,
            chip,
            not_before,
        } => kicker(
            robot,
            scene,
            Kick {
                target,
                speed,
                chip,
                not_before,
            },
        ),
        Tactic::Collect { facing } => RobotPlan {
            id,
            skill: Skill::Dribble,
            target: ball,
            orientation: face(ball, facing),
            dribbler: 1.0,
            ..RobotPlan::default()
        },
        Tactic::Receiver { target, arrival_time } => RobotPlan {
            id,
            skill: Skill::Receive,
            target,
            orientation: face(target, ball),
            arrival_time,
            dribbler: 1.0,
            ..RobotPlan::default()
        },
        Tactic::Redirect { target, speed } => RobotPlan {
            id,
            skill: Skill::Intercept,
            target: robot.pos,
            orientation: face(robot.pos, target),
            kick_target: target,
            kick_speed: speed,
            ..RobotPlan::default()
        },
        // Facing the ball from where the robot is, not from its spot: the spots of markers
        // and supporters jump as threats and pass values change, and a heading worked out
        // from the spot flipped by half a turn with them (robots spun at their limit for a
        // second and more); from the robot it only turns as the robot moves. At the spot the
        // two are the same.
        Tactic::Position { target } => go_to(id, target, face(robot.pos, ball)),
        Tactic::Pose { target, orientation } => go_to(id, target, orientation),
        Tactic::BallPlacer { spot, step } => ball_placer(robot, scene, spot, step),
        Tactic::Off { target } => go_to(id, target, face(target, ball)),
    }
}

pub fn go_to(id: u8, target: Vec2, orientation: f64) -> RobotPlan {
    RobotPlan {
        id,
        skill: Skill::GoTo,
        target,
        orientation,
        ..RobotPlan::default()
    }
}

#[derive(Debug, Clone, Copy)]
struct Kick {
    target: Vec2,
    speed: f64,
    chip: bool,
    not_before: f64,
}

/// Behind the ball lined up with the target; once the time has come, through it.
fn kicker(robot: &RobotState, scene: &Scene, kick: Kick) -> RobotPlan {
    let ball = scene.ball.pos;
    let direction = (kick.target - ball).try_normalize(1e-9).unwrap_or(Vec2::new(1.0, 0.0));
    let orientation = face(ball, kick.target);
    if scene.now < kick.not_before {
        // Wait lined up behind the ball (a kick with no speed: motion goes round the ball,
        // never through it), the kick following in one short drive.
        return RobotPlan {
            id: robot.id,
            skill: Skill::Kick,
            target: scene.field.outside_defense_areas(ball - direction * CONTACT, 0.1),
            orientation,
            kick_target: kick.target,
            ..RobotPlan::default()
        };
    }
    RobotPlan {
        id: robot.id,
        skill: Skill::Kick,
        target: scene.field.outside_defense_areas(ball - direction * CONTACT, 0.1),
        orientation,
        kick_target: kick.target,
        kick_speed: if kick.chip { 0.0 } else { kick.speed },
        chip_speed: if kick.chip { kick.speed } else { 0.0 },
        ..RobotPlan::default()
    }
}
