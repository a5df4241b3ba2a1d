//! The ball skills, on the interception of `domain::intercept` (seed section 2, equations 1
//! and 2): where a robot meets a moving ball, facing which way, and whether it kicks.
//!
//! - Intercept: meet the ball facing the kick target (a redirect), the kicker armed with the
//!   plan's kick speed once the robot faces there.
//! - Receive: until the ball comes its way, stand at the pass target facing the ball; then meet
//!   the ball facing it, dribbler on.
//!
//! The meeting point is the earliest point of the ball's path the robot reaches with
//! `MEETING_SLACK` to spare (from the minimum-time intercept on), else the maximum-slack one.
//! Once chosen it is kept from frame to frame, moved onto the ball's newest path, while the
//! robot can still be there in time: re-choosing every frame would walk the robot up the path
//! toward the ball (the earliest point moves closer as the robot gets nearer) and make it meet
//! the ball at speed.

use domain::ball::BallModel;
use domain::calc_motion::MotionLimits;
use domain::geometry::wrap_angle;
use domain::intercept::{
    intercept_at, max_slack_intercept, min_time_intercept, FieldRect, Intercept, InterceptKind, InterceptQuery,
    MovingBall, FRAME,
};
use domain::{BallState, Field, RobotState, Vec2};

/// Below this speed (m/s) a ball is not intercepted but collected where it lies.
pub const MOVING_BALL_SPEED: f64 = 0.3;
/// The robot plans to be at the meeting point this long (s) before the ball.
pub const MEETING_SLACK: f64 = 0.2;
/// A kept meeting point may be late by this much (s): the robot stands there already and the
/// estimate of the ball's path jitters.
const LATE_TOLERANCE: f64 = 0.1;
/// A kept meeting point moves onto the ball's newest path if it is at most this far off it (m);
/// further, the pass went elsewhere and a new point is chosen.
const PATH_DEVIATION: f64 = 0.25;
/// The ball comes the receiver's way when its path passes this close (m) to the robot or the
/// pass target.
/// (A pass rarely misses by more; a loose ball this close is the receiver's to take.)
pub const RECEIVE_CORRIDOR: f64 = 2.0;
/// The kicker is armed once the robot's heading is this close (rad) to the meeting pose's.
const KICK_HEADING_TOLERANCE: f64 = 0.25;
/// The candidates scanned after the minimum-time intercept for one with `MEETING_SLACK`.
const SLACK_SCAN_STEPS: usize = 240;

/// What the ball skill asks of the robot this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Meeting {
    pub target: Vec2,
    pub orientation: f64,
    /// Kick speed to arm (m/s), 0 for none.
    pub kick: f64,
    /// Where the ball is met; kept for the next frame.
    pub ball_point: Vec2,
}

/// One robot's interception request.
#[derive(Debug, Clone, Copy)]
pub struct MeetingRequest<'a> {
    pub robot: &'a RobotState,
    pub ball: &'a BallState,
    pub model: BallModel,
    pub field: &'a Field,
    pub limits: &'a MotionLimits,
    pub kind: InterceptKind,
    pub kick_target: Vec2,
    pub kick_speed: f64,
    /// The meeting point of the previous frame.
    pub previous: Option<Vec2>,
}

/// Where and how to meet a moving ball; `None` for a ball too slow to intercept or one the
/// robot cannot reach before it stops or leaves the field.
pub fn meet(request: &MeetingRequest<'_>) -> Option<Meeting> {
    let ball = request.ball;
    let speed = ball.vel.norm();
    // NaN is not moving either.
    if speed.is_nan() || speed < MOVING_BALL_SPEED {
        return None;
    }
    let query = InterceptQuery {
        limits: *request.limits,
        ball_model: request.model,
        field: FieldRect::from_field(request.field, 0.0),
        ..InterceptQuery::new(
            *request.robot,
            MovingBall::from(ball),
            request.kick_target,
            request.kind,
        )
    };
    let chosen = request
        .previous
        .and_then(|p| kept(&query, ball, speed, p))
        .or_else(|| earliest_with_slack(&query))?;
    let facing = wrap_angle(chosen.orientation - request.robot.orientation).abs() < KICK_HEADING_TOLERANCE;
    let kick = match request.kind {
        InterceptKind::Redirect if facing => request.kick_speed,
        _ => 0.0,
    };
    Some(Meeting {
        target: chosen.position,
        orientation: chosen.orientation,
        kick,
        ball_point: chosen.ball_position,
    })
}

/// The previous meeting point moved onto the ball's newest path, if it is still on it (ahead
/// of the ball, within `PATH_DEVIATION`) and the robot still makes it in time.
fn kept(query: &InterceptQuery, ball: &BallState, speed: f64, previous: Vec2) -> Option<Intercept> {
    let direction = ball.vel / speed;
    let offset = previous - ball.pos;
    let along = offset.dot(&direction);
    let deviation = (offset - direction * along).norm();
    if along <= 0.0 || deviation > PATH_DEVIATION {
        return None;
    }
    let t = query.ball_model.path(speed, ball.phase).time_to_distance(along)?;
    let candidate = intercept_at(query, t)?;
    (candidate.slack >= -LATE_TOLERANCE && query.field.contains(candidate.ball_position)).then_some(candidate)
}

/// The earliest candidate with `MEETING_SLACK` to spare, scanning from the minimum-time
/// intercept on; else the maximum-slack intercept.
fn earliest_with_slack(query: &InterceptQuery) -> Option<Intercept> {
    let first = min_time_intercept(query)?;
    if first.slack >= MEETING_SLACK {
        return Some(first);
    }
    (1..=SLACK_SCAN_STEPS)
        .map(|k| intercept_at(query, first.time + k as f64 * FRAME))
        .take_while(|c| c.is_some_and(|c| query.field.contains(c.ball_position)))
        .flatten()
        .find(|c| c.slack >= MEETING_SLACK)
        .or_else(|| max_slack_intercept(query))
        .or(Some(first))
}

/// Whether the ball's path (ahead of it) passes within `RECEIVE_CORRIDOR` of `point`.
pub fn comes_toward(ball: &BallState, point: Vec2) -> bool {
    let speed = ball.vel.norm();
    // NaN is not moving either.
    if speed.is_nan() || speed < MOVING_BALL_SPEED {
        return false;
    }
    let direction = ball.vel / speed;
    let offset = point - ball.pos;
    let along = offset.dot(&direction);
    along > 0.0 && (offset - direction * along).norm() < RECEIVE_CORRIDOR
}

#[cfg(test)]
mod tests {
    use super::*;
    use domain::ball::BallPhase;
    use domain::calc_motion::time_2d;
    use domain::intercept::KICKER_OFFSET;

    fn robot_at(x: f64, y: f64, orientation: f64) -> RobotState {
        RobotState {
            id: 1,
            pos: Vec2::new(x, y),
            orientation,
            ..RobotState::default()
        }
    }

    /// A ball at the origin rolling along +x at `speed`, sliding from the kick.
    fn pass(speed: f64) -> BallState {
        BallState {
            vel: Vec2::new(speed, 0.0),
            phase: BallPhase::Sliding { kick_speed: speed },
            ..BallState::default()
        }
    }

    fn meet_with(robot: &RobotState, ball: &BallState, kind: InterceptKind, previous: Option<Vec2>) -> Option<Meeting> {
        meet(&MeetingRequest {
            robot,
            ball,
            model: BallModel::default(),
            field: &Field::division_b(),
            limits: &MotionLimits::default(),
            kind,
            kick_target: Vec2::new(4.5, 0.0),
            kick_speed: 4.0,
            previous,
        })
    }

    #[test]
    fn the_meeting_point_is_on_the_path_with_slack_to_spare() {
        let robot = robot_at(2.5, 0.6, std::f64::consts::PI);
        let ball = pass(3.0);
        let m = meet_with(&robot, &ball, InterceptKind::Receive, None).unwrap();
        assert!(m.ball_point.y.abs() < 1e-9 && m.ball_point.x > 0.0, "{m:?}");
        // Facing the ball, the kicker distance up the path from the meeting point.
        assert!((m.target - (m.ball_point + Vec2::new(KICKER_OFFSET, 0.0))).norm() < 1e-9);
        assert!((m.orientation.abs() - std::f64::consts::PI).abs() < 1e-9);
        let path = BallModel::default().path(3.0, ball.phase);
        let t_ball = path.time_to_distance(m.ball_point.x).unwrap();
        let t_robot = time_2d(robot.pos, robot.vel, m.target, &MotionLimits::default());
        assert!(t_ball - t_robot >= MEETING_SLACK - 1e-6, "{t_ball} {t_robot}");
        // The earliest such point: one frame earlier has less slack.
        let earlier = path.distance_at(t_ball - FRAME);
        let t_earlier = time_2d(
            robot.pos,
            robot.vel,
            Vec2::new(earlier + KICKER_OFFSET, 0.0),
            &MotionLimits::default(),
        );
        assert!(t_ball - FRAME - t_earlier < MEETING_SLACK);
    }

    #[test]
    fn a_kept_meeting_point_follows_the_ball_path_while_it_is_still_reachable() {
        let robot = robot_at(2.0, 0.1, std::f64::consts::PI);
        let ball = pass(3.0);
        // The robot stands near the path: the point chosen last frame is kept (moved onto
        // the path), not the earliest one, which would walk the robot toward the ball.
        let m = meet_with(&robot, &ball, InterceptKind::Receive, Some(Vec2::new(1.9, 0.05))).unwrap();
        assert!((m.ball_point - Vec2::new(1.9, 0.0)).norm() < 1e-9, "{m:?}");
        let fresh = meet_with(&robot, &ball, InterceptKind::Receive, None).unwrap();
        assert!(fresh.ball_point.x < 1.9, "{fresh:?}");
        // Off the path or behind the ball: chosen anew.
        for gone in [Vec2::new(1.9, 0.6), Vec2::new(-0.5, 0.0)] {
            let m = meet_with(&robot, &ball, InterceptKind::Receive, Some(gone)).unwrap();
            assert_eq!(m.ball_point, fresh.ball_point, "{gone:?}");
        }
    }

    #[test]
    fn a_redirect_faces_the_kick_target_and_arms_the_kicker_only_when_facing_it() {
        let ball = pass(3.0);
        let facing = robot_at(2.0, 0.5, 0.0);
        let m = meet_with(&facing, &ball, InterceptKind::Redirect, None).unwrap();
        let to_target = Vec2::new(4.5, 0.0) - m.ball_point;
        assert!((m.orientation - to_target.y.atan2(to_target.x)).abs() < 1e-9);
        assert_eq!(m.kick, 4.0);
        let away = robot_at(2.0, 0.5, 2.0);
        assert_eq!(
            meet_with(&away, &ball, InterceptKind::Redirect, None).unwrap().kick,
            0.0
        );
        assert_eq!(
            meet_with(&facing, &ball, InterceptKind::Receive, None).unwrap().kick,
            0.0
        );
    }

    #[test]
    fn slow_or_unreachable_balls_have_no_meeting() {
        let robot = robot_at(1.0, 1.0, 0.0);
        assert_eq!(meet_with(&robot, &pass(0.2), InterceptKind::Receive, None), None);
        let nan = BallState {
            vel: Vec2::new(f64::NAN, 0.0),
            ..pass(1.0)
        };
        assert_eq!(meet_with(&robot, &nan, InterceptKind::Receive, None), None);
        // A fast ball leaving the field at once, far from the robot.
        let leaving = BallState {
            pos: Vec2::new(4.4, 2.9),
            vel: Vec2::new(5.0, 0.0),
            ..pass(5.0)
        };
        assert_eq!(
            meet_with(&robot_at(-4.0, -2.0, 0.0), &leaving, InterceptKind::Receive, None),
            None
        );
    }

    #[test]
    fn the_ball_comes_toward_points_ahead_of_it_near_its_path() {
        let ball = pass(2.0);
        assert!(comes_toward(&ball, Vec2::new(3.0, 1.5)));
        assert!(!comes_toward(&ball, Vec2::new(3.0, RECEIVE_CORRIDOR + 0.1)));
        assert!(!comes_toward(&ball, Vec2::new(-1.0, 0.0)));
        assert!(!comes_toward(&pass(0.1), Vec2::new(3.0, 0.0)));
    }
}
