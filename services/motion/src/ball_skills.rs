//! The ball skills, on the interception of `domain::intercept` (seed section 2, equations 1
//! and 2): where a robot meets a moving ball, facing which way, and whether it kicks.
//!
//! - Intercept: meet the ball facing the kick target (a redirect), the kicker armed with the
//!   plan's kick speed once the robot faces there.
//! - Receive: until the ball comes its way, stand at the pass target facing the ball; then meet
//!   the ball facing it, dribbler on, giving way to a fast ball (`give_way`): in the last
//!   moments it moves back along the ball's path so that the ball meets the dribbler at
//!   `CATCH_RELATIVE_SPEED`, slow enough to be held instead of bouncing off.
//! - Kick (`kick`): go around the ball (it is an obstacle until the robot is lined up) to a
//!   point behind it, turn to the target, then drive through it with the kicker armed.
//! - Dribble (`dribble`): collect the ball facing it, then carry it to the target with gentle
//!   limits (`carry_limits`), so that the dribbler keeps it.
//!
//! The meeting point is the earliest point of the ball's path the robot reaches with
//! `MEETING_SLACK` to spare (from the minimum-time intercept on), else the maximum-slack one.
//! Once chosen it is kept from frame to frame, moved onto the ball's newest path, while the
//! robot can still be there in time: re-choosing every frame would walk the robot up the path
//! toward the ball (the earliest point moves closer as the robot gets nearer) and make it meet
//! the ball at speed.

use domain::ball::BallModel;
use domain::calc_motion::MotionLimits;
use domain::geometry::{wrap_angle, Pose};
use domain::intercept::{
    first_intercept_on_grid, intercept_at, max_slack_intercept, min_time_intercept, FieldRect, GridWalk, Intercept,
    InterceptKind, InterceptQuery, MovingBall, FRAME, KICKER_OFFSET,
};
use domain::{BallState, Field, RobotState, Vec2};

/// A ball this high (m) flies: it is not met in the air.
pub const FLYING_HEIGHT: f64 = 0.05;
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
/// pass target: a pass rarely misses by more, and a loose ball this close is the receiver's.
pub const RECEIVE_CORRIDOR: f64 = 2.0;
/// The kicker is armed once the robot's heading is this close (rad) to the meeting pose's.
const KICK_HEADING_TOLERANCE: f64 = 0.25;
/// The speed (m/s) of the ball relative to the receiver it aims for at the touch: a dribbler
/// holds slower balls (the built-in simulator's below 2 m/s).
pub const CATCH_RELATIVE_SPEED: f64 = 1.0;
/// A receiver gives way when the ball's path passes this close (m) to its centre.
const GIVE_WAY_CORRIDOR: f64 = 0.06;
/// ... and it faces the ball within this (rad).
const GIVE_WAY_HEADING: f64 = 0.35;
/// It starts this much (s) before it would need to, for the control period and the latency.
const GIVE_WAY_LEAD: f64 = 0.05;
/// ... expecting this share of the acceleration limit (robots ramp a little slower).
const GIVE_WAY_ACCEL_SHARE: f64 = 0.8;
/// ... once it moves across the path slower than this (m/s).
const GIVE_WAY_CROSSING_SPEED: f64 = 0.3;
/// A receiver giving way keeps this far (m) from the field line behind it.
const GIVE_WAY_ROOM_MARGIN: f64 = 0.3;
/// A receiver giving way looks this far behind it for room (m), in these steps (m).
const ROOM_HORIZON: f64 = 3.0;
const ROOM_STEP: f64 = 0.1;
/// Once it gave way (last frame), the path and heading gates are this much wider.
const GIVE_WAY_HYSTERESIS: f64 = 2.0;
/// A receiver moving away along the ball's path at least this fast (m/s) is giving way.
const GIVING_WAY_SPEED: f64 = 0.2;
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
#[derive(Clone, Copy)]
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
    /// Whether the robot may stand at a point (the rules: no defense area).
    pub allowed: &'a dyn Fn(Vec2) -> bool,
    /// It gave way to the ball last frame (`give_way`).
    pub gave_way: bool,
}

/// Where and how to meet a moving ball; `None` for a ball too slow to intercept or one the
/// robot cannot reach before it stops or leaves the field.
pub fn meet(request: &MeetingRequest<'_>) -> Option<Meeting> {
    let ball = request.ball;
    let speed = ball.vel.norm();
    // NaN is not moving either; a flying ball (a chip) is met where it lands, once it rolls.
    if speed.is_nan() || speed < MOVING_BALL_SPEED || ball.z > FLYING_HEIGHT {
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
        .filter(|c| (request.allowed)(c.position))
        .or_else(|| earliest_with_slack(&query, request.allowed))?;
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
/// A receiver also needs the time to ramp up to its give-way speed (`give_way`). Only points
/// where the robot may stand count.
fn earliest_with_slack(query: &InterceptQuery, allowed: &dyn Fn(Vec2) -> bool) -> Option<Intercept> {
    let speed = query.ball.vel.norm();
    let path = query.ball_model.path(speed, query.ball.phase);
    let enough = |c: &Intercept| {
        // The room behind the point only matters (and is only measured) with slack to spare.
        c.slack >= MEETING_SLACK && {
            let ramp = match query.kind {
                InterceptKind::Receive => {
                    let room = room_behind(c.position, query.ball.vel / speed, &query.field, allowed);
                    give_way_speed(path.speed_at(c.time), room, &query.limits) / give_way_accel(&query.limits)
                }
                InterceptKind::Redirect => 0.0,
            };
            c.slack >= MEETING_SLACK + ramp
        }
    };
    let first = min_time_intercept(query)?;
    if enough(&first) && allowed(first.position) {
        return Some(first);
    }
    // The frames after the first intercept, while the ball is in the field.
    let walk = GridWalk {
        from: first.time,
        step: FRAME,
        steps: SLACK_SCAN_STEPS,
        allowed,
    };
    first_intercept_on_grid(query, &walk, &mut |c| enough(c))
        .or_else(|| max_slack_intercept(query).filter(|c| allowed(c.position)))
        .or_else(|| Some(first).filter(|c| allowed(c.position)))
        .or_else(|| first_intercept_on_grid(query, &walk, &mut |c| c.slack >= 0.0))
}

/// How a receiver on the ball's path gives way to the ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GiveWay {
    /// The ball's direction of travel.
    pub direction: Vec2,
    /// The robot's speed along `direction` (m/s); across it, the robot keeps closing on the
    /// path.
    pub speed: f64,
}

/// How a receiver standing on the ball's path and facing it gives way, so that the ball
/// arrives at `CATCH_RELATIVE_SPEED`; `None` while it need not move yet (the ball is slow,
/// far, or not coming at its front). The robot ramps to the speed at `max_accel`; the touch
/// then comes a little later than without giving way, at a lower relative speed.
pub fn give_way(request: &MeetingRequest<'_>) -> Option<GiveWay> {
    let (robot, ball, limits) = (request.robot, request.ball, request.limits);
    let speed = ball.vel.norm();
    if speed.is_nan() || speed < MOVING_BALL_SPEED {
        return None;
    }
    let direction = ball.vel / speed;
    let offset = robot.pos - ball.pos;
    let along = offset.dot(&direction);
    let lateral = (offset - direction * along).norm();
    let toward_ball = (-direction.y).atan2(-direction.x);
    // Signed: a robot still closing on the ball must first brake.
    let current = robot.vel.dot(&direction);
    // A robot that gave way last frame keeps doing so through some jitter of the ball's
    // estimated path (a degree is 3.5 cm at 2 m): the gates are wider then. (Not any robot
    // moving along the path: one running ahead of the ball to its meeting point is not on the
    // path yet, and widened gates would keep it off.)
    let giving_way = current >= GIVING_WAY_SPEED;
    let widen = if request.gave_way { GIVE_WAY_HYSTERESIS } else { 1.0 };
    let facing = wrap_angle(robot.orientation - toward_ball).abs() < GIVE_WAY_HEADING * widen;
    // Touching already (the dribbler has it, or it bounced): nothing to give way to.
    let gap = along - KICKER_OFFSET;
    if gap <= 0.0 || lateral > GIVE_WAY_CORRIDOR * widen || !facing {
        return None;
    }
    // Still crossing the path: get onto it first.
    if !request.gave_way && (robot.vel - direction * current).norm() > GIVE_WAY_CROSSING_SPEED {
        return None;
    }
    let path = request.model.path(speed, ball.phase);
    let t_touch = path.time_to_distance(gap)?;
    let accel = give_way_accel(limits);
    let playing = FieldRect::from_field(request.field, 0.0);
    let room = room_behind(robot.pos, direction, &playing, request.allowed);
    let wanted = give_way_speed(path.speed_at(t_touch), room, limits);
    if wanted <= 0.0 {
        return None;
    }
    if giving_way {
        // Giving way already (or running ahead of the ball): keep the speed until the touch.
        return Some(GiveWay {
            direction,
            speed: wanted,
        });
    }
    // Start when ramping up from now ends at the touch: the ball then covers the gap plus
    // the robot's way during the ramp.
    let ramp = (wanted - current) / accel;
    let robot_way = current * ramp + 0.5 * accel * ramp * ramp;
    let closing = path.distance_at(ramp) - robot_way;
    (gap <= closing + speed * GIVE_WAY_LEAD).then_some(GiveWay {
        direction,
        speed: wanted,
    })
}

/// The ball is on the dribbler when its centre is this far ahead of the robot's centre (m):
/// around the front (`ROBOT.front_distance`) plus the ball's radius ...
const HOLD_AHEAD: (f64, f64) = (0.07, 0.13);
/// ... and at most this far to the side.
const HOLD_SIDE: f64 = 0.04;
/// A robot collects a ball when facing it within this (rad); before, it waits this far (m)
/// short of it.
const COLLECT_HEADING: f64 = 0.2;
pub const COLLECT_STANDOFF: f64 = 0.25;
/// Carrying the ball: speed (m/s), acceleration (m/s^2) and turn rate (rad/s) that the
/// dribbler holds it through.
pub const CARRY_SPEED: f64 = 1.0;
pub const CARRY_ACCEL: f64 = 1.5;
pub const CARRY_ANGULAR_SPEED: f64 = 2.0;

/// Whether the ball sits on the robot's dribbler.
pub fn holding(robot: &RobotState, ball: &BallState) -> bool {
    let local = domain::geometry::rotate(ball.pos - robot.pos, -robot.orientation);
    local.x >= HOLD_AHEAD.0 && local.x <= HOLD_AHEAD.1 && local.y.abs() <= HOLD_SIDE
}

/// One frame of a dribble.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DribbleStep {
    pub target: Vec2,
    pub orientation: f64,
    /// The ball is held: drive with `carry_limits`.
    pub carrying: bool,
}

/// Toward the ball until it is on the dribbler (facing it from `COLLECT_STANDOFF` first, then
/// pressing the front onto it at `collect_distance`), then carrying it so that the ball ends
/// at `goal.pos` with the robot facing `goal.orientation`.
pub fn dribble(robot: &RobotState, ball: &BallState, goal: Pose, collect_distance: f64) -> DribbleStep {
    if holding(robot, ball) {
        // Where the held ball sits: the middle of the front.
        let held = 0.5 * (HOLD_AHEAD.0 + HOLD_AHEAD.1);
        return DribbleStep {
            target: goal.pos - goal.heading() * held,
            orientation: goal.orientation,
            carrying: true,
        };
    }
    let to_ball = ball.pos - robot.pos;
    let direction = to_ball
        .try_normalize(1e-9)
        .unwrap_or_else(|| domain::geometry::unit_from_angle(robot.orientation));
    let facing = direction.y.atan2(direction.x);
    let ready = wrap_angle(robot.orientation - facing).abs() < COLLECT_HEADING;
    let distance = if ready {
        collect_distance
    } else {
        COLLECT_STANDOFF.min(to_ball.norm())
    };
    DribbleStep {
        target: ball.pos - direction * distance,
        orientation: facing,
        carrying: false,
    }
}

/// The limits while carrying the ball: the robot's, capped at the carry values.
pub fn carry_limits(limits: &MotionLimits) -> MotionLimits {
    MotionLimits {
        max_speed: limits.max_speed.min(CARRY_SPEED),
        max_accel: limits.max_accel.min(CARRY_ACCEL),
        max_angular_speed: limits.max_angular_speed.min(CARRY_ANGULAR_SPEED),
        max_angular_accel: limits.max_angular_accel,
    }
}

/// Kick: the approach point is this far behind the ball's contact point (m) ...
pub const KICK_APPROACH: f64 = 0.15;
/// ... lined up means within this of the kick line (m) and heading (rad), hardly moving
/// across the line (m/s) ...
const KICK_LINE_TOLERANCE: f64 = 0.04;
const KICK_HEADING_LINED_UP: f64 = 0.2;
const KICK_CROSSING_SPEED: f64 = 0.15;
/// ... and a robot already driving at the ball (this fast, m/s) stays committed within this of
/// the line (m): the ball's half-width on the kicker, where it is now and where its drift
/// across the line takes it by the contact (a robot sweeping round onto the line at speed
/// would meet the ball with its side).
const KICK_COMMITTED_SPEED: f64 = 0.2;
const KICK_COMMITTED_TOLERANCE: f64 = 0.06;
/// ... and the robot then drives to this far beyond the ball (m).
pub const KICK_FOLLOW_THROUGH: f64 = 0.1;
/// Going around the ball, the robot's centre keeps this far from the ball's (m).
pub const BALL_AVOID_DISTANCE: f64 = KICKER_OFFSET + 0.06;

/// One frame of a kick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KickStep {
    pub target: Vec2,
    pub orientation: f64,
    /// Kick speed to arm (m/s).
    pub kick: f64,
    /// Not lined up yet: the ball is an obstacle (`BALL_AVOID_DISTANCE`).
    pub avoid_ball: bool,
    /// Where the ball is met: where it will be at the contact when lined up, else where it
    /// will be when the robot has come round to it.
    pub ball: Vec2,
}

/// The ball a kick goes for: where it is, its velocity, and where it will be when the robot
/// gets to it (`now` for a ball at rest).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KickBall {
    pub now: Vec2,
    pub vel: Vec2,
    pub ahead: Vec2,
}

impl KickBall {
    pub fn at_rest(pos: Vec2) -> KickBall {
        KickBall {
            now: pos,
            vel: Vec2::zeros(),
            ahead: pos,
        }
    }
}

/// A lined-up robot's drive to a rolling ball is led by at most this (s).
const KICK_CONTACT_LEAD: f64 = 0.5;

/// Behind the ball on the line to `kick_target`, facing along it; once lined up, through the
/// ball with the kicker armed at `kick_speed`. Lined up is judged in the frame of a rolling
/// ball (with a ball that rolls across the line the robot moves across with it); the approach
/// point is behind where the ball will be (`ball.ahead`), and the drive through goes to where
/// it will be at the contact.
pub fn kick(robot: &RobotState, ball: KickBall, kick_target: Vec2, kick_speed: f64) -> KickStep {
    let aim = (kick_target - ball.now)
        .try_normalize(1e-9)
        .unwrap_or(Vec2::new(1.0, 0.0));
    let orientation = aim.y.atan2(aim.x);
    let offset = robot.pos - ball.now;
    let along = offset.dot(&aim); // negative: behind the ball
    let lateral = (offset - aim * along).norm();
    let facing = wrap_angle(orientation - robot.orientation).abs() < KICK_HEADING_LINED_UP;
    let relative = robot.vel - ball.vel;
    let toward = relative.dot(&aim);
    let crossing = (relative - aim * toward).norm();
    let lined_up = lateral < KICK_LINE_TOLERANCE && crossing < KICK_CROSSING_SPEED;
    let to_contact = (-along - KICKER_OFFSET).max(0.0);
    let committed = toward > KICK_COMMITTED_SPEED && lateral < KICK_COMMITTED_TOLERANCE && {
        let across = Vec2::new(-aim.y, aim.x);
        (offset.dot(&across) + relative.dot(&across) * to_contact / toward).abs() < KICK_COMMITTED_TOLERANCE
    };
    if along < 0.0 && facing && (lined_up || committed) {
        let lead = (to_contact / toward.max(KICK_COMMITTED_SPEED)).min(KICK_CONTACT_LEAD);
        let contact = ball.now + ball.vel * lead;
        KickStep {
            target: contact + aim * KICK_FOLLOW_THROUGH,
            orientation,
            kick: kick_speed,
            avoid_ball: false,
            ball: contact,
        }
    } else {
        KickStep {
            target: ball.ahead - aim * (KICKER_OFFSET + KICK_APPROACH),
            orientation,
            kick: 0.0,
            avoid_ball: true,
            ball: ball.ahead,
        }
    }
}

/// The acceleration a receiver giving way counts on.
fn give_way_accel(limits: &MotionLimits) -> f64 {
    limits.max_accel * GIVE_WAY_ACCEL_SHARE
}

/// The speed at which a receiver gives way to a ball arriving at `arrival_speed`, with `room`
/// (m) behind it (`room_behind`): no faster than it can ramp up to and then stop from, ball on
/// the dribbler, within the room (v^2 / 2 a_ramp + v^2 / 2 a_brake <= room).
pub fn give_way_speed(arrival_speed: f64, room: f64, limits: &MotionLimits) -> f64 {
    let room = (room - GIVE_WAY_ROOM_MARGIN).max(0.0);
    let per_speed_squared = 0.5 / give_way_accel(limits) + 0.5 / limits.max_accel.max(1e-9);
    (arrival_speed - CATCH_RELATIVE_SPEED)
        .min((room / per_speed_squared).sqrt())
        .clamp(0.0, limits.max_speed)
}

/// How far (m) a receiver can move from `from` along `direction` and still be where it may
/// stand (`allowed`: no defense area, inside the walls) with the ball in the playing area: up
/// to `ROOM_HORIZON`, in steps of `ROOM_STEP`.
pub fn room_behind(from: Vec2, direction: Vec2, playing: &FieldRect, allowed: &dyn Fn(Vec2) -> bool) -> f64 {
    let limit = playing.exit_distance(from, direction).min(ROOM_HORIZON);
    let steps = (limit / ROOM_STEP).floor() as usize;
    (1..=steps)
        .map(|k| k as f64 * ROOM_STEP)
        .take_while(|d| allowed(from + direction * *d))
        .last()
        .unwrap_or(0.0)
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
            allowed: &|p: Vec2| !Field::division_b().in_their_defense_area(p, 0.1),
            gave_way: false,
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
        let limits = MotionLimits::default();
        // The slack it needs: the margin, and the time to ramp up to its give-way speed.
        // (Room to their defense area, as `meet_with` allows.)
        let needed = |t: f64, x: f64| {
            let playing = FieldRect::from_field(&Field::division_b(), 0.0);
            let allowed = |p: Vec2| !Field::division_b().in_their_defense_area(p, 0.1);
            let room = room_behind(Vec2::new(x, 0.0), Vec2::new(1.0, 0.0), &playing, &allowed);
            MEETING_SLACK + give_way_speed(path.speed_at(t), room, &limits) / give_way_accel(&limits)
        };
        let t_robot = time_2d(robot.pos, robot.vel, m.target, &limits);
        assert!(
            t_ball - t_robot >= needed(t_ball, m.target.x) - 1e-6,
            "{t_ball} {t_robot}"
        );
        // The earliest such point: one frame earlier has less slack than it needs there.
        let earlier = Vec2::new(path.distance_at(t_ball - FRAME) + KICKER_OFFSET, 0.0);
        let t_earlier = time_2d(robot.pos, robot.vel, earlier, &limits);
        assert!(t_ball - FRAME - t_earlier < needed(t_ball - FRAME, earlier.x));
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
    fn a_receiver_on_the_path_gives_way_to_a_fast_ball_just_in_time() {
        let limits = MotionLimits::default();
        let field = Field::division_b();
        let outside_their_area = |p: Vec2| !field.in_their_defense_area(p, 0.1);
        let give_after = |robot: &RobotState, ball: &BallState, gave_way: bool| {
            give_way(&MeetingRequest {
                robot,
                ball,
                model: BallModel::default(),
                field: &field,
                limits: &limits,
                kind: InterceptKind::Receive,
                kick_target: Vec2::new(4.5, 0.0),
                kick_speed: 0.0,
                previous: None,
                allowed: &outside_their_area,
                gave_way,
            })
        };
        let give = |robot: &RobotState, ball: &BallState| give_after(robot, ball, false);
        let receiver = |x: f64| robot_at(x, 0.0, std::f64::consts::PI);
        let ball = pass(4.0);
        let at = |x: f64| give(&receiver(x), &ball);
        // Far from the ball: not yet; close: back along the path, at the arrival speed less
        // the catch speed, as far as the room to their area (from 0.8 to 3.4 m) allows.
        assert_eq!(at(3.0), None);
        let near = at(0.8).expect("gives way");
        assert_eq!(near.direction, Vec2::new(1.0, 0.0));
        let room = room_behind(
            Vec2::new(0.8, 0.0),
            near.direction,
            &FieldRect::from_field(&field, 0.0),
            &outside_their_area,
        );
        assert!((room - 2.5).abs() < 0.11, "{room}");
        let path = BallModel::default().path(4.0, ball.phase);
        let arrival = path.speed_at(path.time_to_distance(0.8 - KICKER_OFFSET).unwrap());
        let wanted = give_way_speed(arrival, room, &limits);
        assert!(wanted <= arrival - CATCH_RELATIVE_SPEED && wanted > 2.0, "{wanted}");
        assert!((near.speed - wanted).abs() < 1e-9, "{near:?}");
        assert_eq!(give_way_speed(arrival, 10.0, &limits), arrival - CATCH_RELATIVE_SPEED);
        // The first distance at which it gives way leaves just the ramp's time.
        let first = (0..300)
            .map(|k| 3.0 - k as f64 * 0.01)
            .find(|x| at(*x).is_some())
            .unwrap();
        assert!(first > 1.0 && first < 2.5, "{first}");
        // Their defense area 0.5 m behind it: only as fast as it can stop in front of it.
        let ball_before_area = BallState {
            pos: Vec2::new(2.3, 0.0),
            ..pass(4.0)
        };
        let slow = give(&receiver(2.9), &ball_before_area).expect("gives way a little");
        let per_speed_squared = 0.5 / give_way_accel(&limits) + 0.5 / limits.max_accel;
        assert!(slow.speed * slow.speed * per_speed_squared <= 0.5 - GIVE_WAY_ROOM_MARGIN + 0.1 + 1e-9);
        // No room behind it (at the touch line): it does not give way.
        let at_the_line = robot_at(1.0, 2.8, -std::f64::consts::FRAC_PI_2);
        let ball_to_the_line = BallState {
            pos: Vec2::new(1.0, 2.0),
            vel: Vec2::new(0.0, 4.0),
            ..pass(4.0)
        };
        assert_eq!(give(&at_the_line, &ball_to_the_line), None);
        // Not facing the ball, or off its path: it does not.
        assert_eq!(give(&robot_at(0.8, 0.0, 0.0), &ball), None);
        assert_eq!(give(&robot_at(0.8, 0.2, std::f64::consts::PI), &ball), None);
        // Having given way last frame, it keeps doing so through a little jitter of the path;
        // a robot merely moving along the path does not start 9 cm off it.
        let backing = RobotState {
            vel: Vec2::new(1.0, 0.0),
            ..robot_at(0.8, 0.09, std::f64::consts::PI)
        };
        assert!(give_after(&backing, &ball, true).is_some());
        assert_eq!(give_after(&backing, &ball, false), None);
    }

    /// A robot behind the ball at (x, y) facing along the kick line (+x), driving at `vel`:
    /// whether it goes through the ball with the kicker armed (else to the approach point,
    /// keeping off the ball).
    fn check_kick(x: f64, y: f64, vel: Vec2, expect_armed: bool) {
        let robot = RobotState {
            vel,
            ..robot_at(x, y, 0.0)
        };
        let step = kick(&robot, KickBall::at_rest(Vec2::zeros()), Vec2::new(4.0, 0.0), 4.0);
        assert_eq!(step.kick > 0.0, expect_armed, "at ({x}, {y}) driving {vel:?}: {step:?}");
        assert_eq!(
            step.avoid_ball, !expect_armed,
            "at ({x}, {y}) driving {vel:?}: {step:?}"
        );
    }

    #[test]
    fn a_kick_commits_only_when_the_robot_will_meet_the_ball_on_its_kicker() {
        // Lined up and at rest, or driving straight at it.
        check_kick(-0.25, 0.02, Vec2::zeros(), true);
        check_kick(-0.25, 0.02, Vec2::new(1.0, 0.0), true);
        // 5 cm off the line: committed while its drift brings it onto the line by the contact ...
        check_kick(-0.23, 0.05, Vec2::new(1.0, -0.2), true);
        // ... not while it drifts further off (it would meet the ball with its side).
        check_kick(-0.23, 0.05, Vec2::new(1.0, 0.2), false);
        check_kick(-0.23, 0.03, Vec2::new(1.0, 0.5), false);
        // Beyond the kicker's half-width, or in front of the ball, never.
        check_kick(-0.25, 0.08, Vec2::new(1.0, 0.0), false);
        check_kick(0.25, 0.0, Vec2::zeros(), false);
    }

    #[test]
    fn a_dribble_faces_the_ball_before_pressing_onto_it_then_carries_it_gently() {
        let ball = BallState {
            pos: Vec2::new(1.0, 0.0),
            ..BallState::default()
        };
        let target = Vec2::new(2.0, 1.0);
        // Facing away: wait short of the ball, turning to it.
        let away = dribble(&robot_at(0.0, 0.0, 2.0), &ball, Pose::new(target, 0.5), 0.09);
        assert!((away.target - Vec2::new(0.75, 0.0)).norm() < 1e-9 && away.orientation.abs() < 1e-9);
        assert!(!away.carrying);
        // Facing it: press the front onto it.
        let facing = dribble(&robot_at(0.0, 0.0, 0.05), &ball, Pose::new(target, 0.5), 0.09);
        assert!((facing.target - Vec2::new(0.91, 0.0)).norm() < 1e-9);
        // On the dribbler: the robot goes where the ball lands on the target, gently.
        let holder = robot_at(0.9, 0.0, 0.0);
        assert!(holding(&holder, &ball));
        let carry = dribble(&holder, &ball, Pose::new(target, 0.5), 0.09);
        assert!(carry.carrying && carry.orientation == 0.5);
        let ahead = domain::geometry::rotate(target - carry.target, -0.5);
        assert!(ahead.y.abs() < 1e-9 && ahead.x > 0.07 && ahead.x < 0.13, "{ahead:?}");
        let gentle = carry_limits(&MotionLimits::default());
        assert!(gentle.max_speed <= CARRY_SPEED && gentle.max_accel <= CARRY_ACCEL);
        // Beside the front or too far ahead, the ball is not held.
        assert!(!holding(&robot_at(0.9, 0.06, 0.0), &ball));
        assert!(!holding(&robot_at(0.8, 0.0, 0.0), &ball));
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
