//! Motion control: each robot's skill from the plan becomes a velocity command every world
//! frame, along a CalcMotion2D trajectory re-planned from the robot's current state (which is
//! the feedback), within the robot's limits and the rules. Pure: no I/O, no clock.

use domain::calc_motion::{calc_motion_2d, calc_rotation, MotionLimits};
use domain::geometry::wrap_angle;
use domain::{Plan, RobotCommand, RobotPlan, RobotState, Skill, Vec2, World};
use stack_config::MotionConfig;

/// STOP rule: at most 1.5 m/s; a margin keeps noisy estimates under the limit.
const STOP_SPEED: f64 = 1.3;
const STOP_BALL_DISTANCE: f64 = 0.55;
/// Robot radius plus ball radius.
const CONTACT: f64 = 0.09 + 0.0215;
/// Below this distance the trajectory is replaced by a proportional approach (no chatter).
const SETTLE_DISTANCE: f64 = 0.03;
/// Two robots' centres closer than this collide (two radii plus a margin).
const CLEARANCE: f64 = 0.25;

/// What motion knows besides the world: the newest plan and whether it is still usable.
#[derive(Debug, Clone, Copy)]
pub struct Inputs<'a> {
    pub world: &'a World,
    /// `None` when strategy has been silent for longer than the plan timeout: brake.
    pub plan: Option<&'a Plan>,
    /// Control period (s): the command holds until the next world frame.
    pub dt: f64,
}

/// Commands for every robot we see; robots without a usable plan brake.
pub fn control(inputs: Inputs<'_>, config: &MotionConfig) -> Vec<RobotCommand> {
    let world = inputs.world;
    let halt = world.stale || world.game.situation == domain::Situation::Halt;
    world
        .ours
        .iter()
        .map(|robot| {
            let plan = inputs.plan.and_then(|p| p.robots.iter().find(|r| r.id == robot.id));
            match plan {
                Some(p) if !halt && p.skill != Skill::Stop => drive(robot, p, world, config, inputs.dt),
                _ => RobotCommand::stop(robot.id),
            }
        })
        .collect()
}

fn limits(config: &MotionConfig, world: &World) -> MotionLimits {
    let stop = world.game.situation.stop_rules_apply();
    MotionLimits {
        max_speed: if stop {
            config.max_speed.min(STOP_SPEED)
        } else {
            config.max_speed
        },
        max_accel: config.max_accel,
        max_angular_speed: config.max_angular_speed,
        max_angular_accel: config.max_angular_accel,
    }
}

/// Where the robot should head for now, and the kick it arms on the way.
fn goal_of(robot: &RobotState, plan: &RobotPlan, world: &World) -> (Vec2, f64) {
    let ball = world.ball.map(|b| b.pos);
    match (plan.skill, ball) {
        (Skill::Kick, Some(ball)) => {
            let aim = (plan.kick_target - ball)
                .try_normalize(1e-9)
                .unwrap_or(Vec2::new(1.0, 0.0));
            let behind = ball - aim * CONTACT;
            let offset = robot.pos - ball;
            let along = offset.dot(&aim); // negative: behind the ball
            let lateral = (offset - aim * along).norm();
            let facing = wrap_angle(aim.y.atan2(aim.x) - robot.orientation).abs() < 0.2;
            if along < 0.0 && lateral < 0.04 && facing {
                // Lined up: drive through the ball with the kicker armed.
                (ball + aim * 0.1, plan.kick_speed)
            } else {
                // Approach a point behind the ball, out of its way.
                (behind - aim * 0.15, 0.0)
            }
        }
        (Skill::Intercept | Skill::Receive | Skill::Dribble, _)
        | (Skill::GoTo, _)
        | (Skill::Kick, None)
        | (Skill::Stop, _) => (plan.target, 0.0),
    }
}

/// Keeps the target legal: outside the defense areas (ours only for the goalkeeper), inside the
/// field, away from the ball while the STOP rules apply.
fn legal_target(target: Vec2, robot: &RobotState, world: &World) -> Vec2 {
    let field = &world.field;
    let mut t = field.clamp(target, -field.boundary_width + 0.1);
    let goalkeeper = robot.id == world.game.our_goalkeeper;
    if !goalkeeper || !field.in_our_defense_area(t, 0.0) {
        t = field.outside_defense_areas(t, 0.1);
    }
    if world.game.situation.keep_off_ball() {
        if let Some(ball) = world.ball {
            let away = t - ball.pos;
            if away.norm() < STOP_BALL_DISTANCE {
                t = ball.pos + away.try_normalize(1e-9).unwrap_or(Vec2::new(-1.0, 0.0)) * STOP_BALL_DISTANCE;
            }
        }
    }
    t
}

/// A detour around the first robot in the way: a point beside it, on the side of the target.
fn avoid(robot: &RobotState, target: Vec2, world: &World) -> Vec2 {
    let path = target - robot.pos;
    let length = path.norm();
    if length < 1e-6 {
        return target;
    }
    let dir = path / length;
    let blocker = world
        .ours
        .iter()
        .chain(world.theirs.iter())
        .filter(|o| !std::ptr::eq(*o, robot))
        .filter_map(|o| {
            let along = (o.pos - robot.pos).dot(&dir);
            let lateral = ((o.pos - robot.pos) - dir * along).norm();
            (along > 0.0 && along < length && lateral < CLEARANCE).then_some((along, o.pos, lateral))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0));
    match blocker {
        Some((_, pos, _)) => {
            let normal = Vec2::new(-dir.y, dir.x);
            let side = if (robot.pos - pos).dot(&normal) >= 0.0 {
                1.0
            } else {
                -1.0
            };
            pos + normal * side * (CLEARANCE + 0.1)
        }
        None => target,
    }
}

fn drive(robot: &RobotState, plan: &RobotPlan, world: &World, config: &MotionConfig, dt: f64) -> RobotCommand {
    let limits = limits(config, world);
    let (goal, kick) = goal_of(robot, plan, world);
    let target = legal_target(goal, robot, world);
    let waypoint = avoid(robot, target, world);
    let velocity = if (waypoint - robot.pos).norm() < SETTLE_DISTANCE {
        (waypoint - robot.pos) * config.position_gain
    } else {
        let trajectory = calc_motion_2d(robot.pos, robot.vel, waypoint, &limits);
        // The command holds for one period: ask for the velocity the trajectory reaches then.
        trajectory.velocity_at(dt)
    };
    let velocity = if velocity.norm() > limits.max_speed {
        velocity.normalize() * limits.max_speed
    } else {
        velocity
    };
    let rotation = calc_rotation(robot.orientation, robot.angular_vel, plan.orientation, &limits);
    let angular = rotation
        .velocity_at(dt)
        .clamp(-limits.max_angular_speed, limits.max_angular_speed);
    let (sin, cos) = robot.orientation.sin_cos();
    RobotCommand {
        id: robot.id,
        forward: velocity.x * cos + velocity.y * sin,
        left: -velocity.x * sin + velocity.y * cos,
        angular,
        kick_speed: kick,
        chip_speed: 0.0,
        dribbler: plan.dribbler,
    }
}

#[cfg(test)]
mod tests;
