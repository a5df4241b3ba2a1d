//! The reference for `intercept` (algorithms.md section 3): the same slack, from the public
//! primitives only, on a 1 ms grid, bisected at the first sign change, and the random queries
//! it is checked on. Slow and exact; for the tests and the quality bench, not for play.

use crate::ball::BallPhase;
use crate::calc_motion::{calc_rotation, time_2d, MotionLimits};
use crate::field::Field;
use crate::geometry::{from_polar, Vec2};
use crate::intercept::{FieldRect, InterceptKind, InterceptQuery, MovingBall};
use crate::random::SplitMix64;
use crate::world::RobotState;
use std::f64::consts::PI;

/// The ground-truth grid (algorithms.md section 3): 1 ms.
pub const TRUTH_STEP: f64 = 1e-3;

/// The slack at ball time `t`, from the public primitives only (`BallModel::predict`,
/// `time_2d`, `calc_rotation`), independently of the search.
pub fn truth_slack(q: &InterceptQuery, t: f64) -> f64 {
    let (ball, _) = q.ball_model.predict(q.ball.pos, q.ball.vel, q.ball.phase, t);
    let incoming = -q.ball.vel.normalize();
    let heading = match q.kind {
        InterceptKind::Receive => incoming,
        InterceptKind::Redirect => {
            let d = q.kick_target - ball;
            if d.norm() > 1e-9 {
                d.normalize()
            } else {
                incoming
            }
        }
    };
    let target = ball - heading * q.kicker_offset;
    let mut t_robot = time_2d(q.robot.pos, q.robot.vel, target, &q.limits);
    if q.include_rotation {
        let angle = heading.y.atan2(heading.x);
        let rotation = calc_rotation(q.robot.orientation, q.robot.angular_vel, angle, &q.limits);
        t_robot = t_robot.max(rotation.duration());
    }
    t - t_robot
}

fn ball_inside(q: &InterceptQuery, t: f64) -> bool {
    let (ball, _) = q.ball_model.predict(q.ball.pos, q.ball.vel, q.ball.phase, t);
    q.field.contains(ball)
}

/// The ground truth of one query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundTruth {
    pub min_time: Option<f64>,
    pub max_slack: Option<f64>,
}

/// 1 ms grid until the ball stops, leaves the field (located by bisection) or the horizon
/// ends; the minimum time bisected at the first sign change of the slack; the ball at rest
/// inside the field reached when the robot gets there.
pub fn ground_truth(q: &InterceptQuery) -> GroundTruth {
    let rest = q.ball_model.path(q.ball.vel.norm(), q.ball.phase).rest_time();
    let limit = rest.min(q.horizon);
    let mut times = Vec::new();
    let mut left = !ball_inside(q, 0.0);
    let mut k = 0;
    while !left {
        let t = k as f64 * TRUTH_STEP;
        if t >= limit {
            if ball_inside(q, limit) {
                times.push(limit);
            } else {
                left = true;
            }
            break;
        }
        if !ball_inside(q, t) {
            let (mut lo, mut hi) = ((k - 1) as f64 * TRUTH_STEP, t);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if ball_inside(q, mid) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            times.push(lo);
            left = true;
            break;
        }
        times.push(t);
        k += 1;
    }
    let slacks: Vec<f64> = times.iter().map(|&t| truth_slack(q, t)).collect();
    let mut min_time = None;
    for i in 0..times.len() {
        if slacks[i] >= 0.0 {
            min_time = Some(if i == 0 {
                times[0]
            } else {
                let (mut lo, mut hi) = (times[i - 1], times[i]);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if truth_slack(q, mid) >= 0.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                hi
            });
            break;
        }
    }
    let grid_max = slacks.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut max_slack = (grid_max >= 0.0).then_some(grid_max);
    if min_time.is_none() && !left && rest <= q.horizon {
        let robot = rest - truth_slack(q, rest);
        let time = robot.max(rest);
        if time <= q.horizon {
            min_time = Some(time);
            max_slack = Some(time - robot);
        }
    }
    GroundTruth { min_time, max_slack }
}

/// A random query: the ball anywhere in the division A field, rolling (0.1-3 m/s) or sliding
/// (0.5-6.5 m/s, kick speed known or not), half of the robots near its path, random robot
/// state and limits, receive or redirect, 80% with the rotation, 10% with a horizon.
pub fn random_query(rng: &mut SplitMix64) -> InterceptQuery {
    let field = FieldRect::from_field(&Field::division_a(), 0.0);
    let in_field = |rng: &mut SplitMix64| Vec2::new(rng.uniform(-6.0, 6.0), rng.uniform(-4.5, 4.5));
    let ball_pos = in_field(rng);
    let direction = rng.uniform(-PI, PI);
    let (speed, phase) = if rng.chance(0.3) {
        (rng.uniform(0.1, 3.0), BallPhase::Rolling)
    } else {
        let speed = rng.uniform(0.5, 6.5);
        let kick_speed = if rng.chance(0.5) {
            f64::NAN
        } else {
            speed * rng.uniform(1.0, 1.4)
        };
        (speed, BallPhase::Sliding { kick_speed })
    };
    let ball_vel = from_polar(speed, direction);
    let robot_pos = if rng.chance(0.5) {
        // Near the ball's path, ahead of it.
        ball_pos
            + from_polar(rng.uniform(0.2, 4.0), direction)
            + from_polar(rng.uniform(-1.5, 1.5), direction + PI / 2.0)
    } else {
        in_field(rng)
    };
    let robot = RobotState {
        id: 0,
        pos: robot_pos,
        vel: from_polar(rng.uniform(0.0, 2.0), rng.uniform(-PI, PI)),
        orientation: rng.uniform(-PI, PI),
        angular_vel: rng.uniform(-3.0, 3.0),
    };
    let kind = if rng.chance(0.5) {
        InterceptKind::Receive
    } else {
        InterceptKind::Redirect
    };
    let mut q = InterceptQuery::new(
        robot,
        MovingBall {
            pos: ball_pos,
            vel: ball_vel,
            phase,
        },
        in_field(rng),
        kind,
    );
    q.field = field;
    q.limits = MotionLimits {
        max_speed: rng.uniform(2.0, 4.0),
        max_accel: rng.uniform(2.0, 5.0),
        ..MotionLimits::default()
    };
    q.include_rotation = rng.chance(0.8);
    if rng.chance(0.1) {
        q.horizon = rng.uniform(0.2, 3.0);
    }
    q
}
