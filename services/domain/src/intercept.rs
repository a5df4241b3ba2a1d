//! Ball interception (algorithms.md section 3; seed section 2, equations 1 and 2).
//!
//! For a candidate time t along the ball's predicted path (the two-phase model of `ball`):
//! - t_ball = t and p_ball = the predicted ball position at t;
//! - the intercept pose is p_ball offset by the kicker distance against the facing direction:
//!   a [`InterceptKind::Receive`] faces the incoming ball, a [`InterceptKind::Redirect`] faces
//!   the kick target;
//! - t_robot = the CalcMotion2D time from the robot's state to that position (with
//!   `include_rotation`, the larger of it and the time to turn to the pose's orientation);
//! - slack = t_ball - t_robot, feasible where slack >= 0.
//!
//! The candidates run from now on a grid of `step` (one frame by default) until the ball stops,
//! leaves the field rectangle or the horizon ends. [`min_time_intercept`] (equation 1) is the
//! smallest feasible t: the first grid point with slack >= 0, refined by bisection between it
//! and the infeasible point before. [`max_slack_intercept`] (equation 2) is the largest slack:
//! the best grid point, refined by a golden-section search around every local maximum of the
//! grid slack. A feasible window narrower than the grid (the slack grazing zero between two
//! grid points) shows as a local maximum of the grid slack, so the minimum-time search also
//! refines every local maximum before moving on.
//!
//! That is the result; computing it does not take a CalcMotion2D call per grid point. A cheap
//! upper bound of the slack over a stretch of ball times (`Search::slack_bound`: a 1D
//! time-optimal lower bound of the robot's time, see `calc_motion::time_2d_lower_bound`)
//! rules out the stretches that cannot hold a candidate that matters (a feasible one for the
//! minimum time; one at least as good as a known grid point for the maximum slack): their
//! points and local maxima are skipped, coarse blocks first, then grid intervals, and a
//! refinement stops once what is left of its bracket is ruled out. Where the rotation
//! outlasts an upper bound of the translation, it is the robot's time without CalcMotion2D.
//! The results are those of evaluating everything, to the last bit (the tests compare with
//! such an exhaustive search), at a fraction of the cost (docs/BENCHMARKS.md).
//!
//! A ball that comes to rest inside the field (within the horizon) stays available: when no
//! point of the moving part is feasible, both searches return the robot's arrival at the rest
//! point (slack 0, the ball waits). A ball slower than `slow_ball_speed` is treated as at rest
//! at its stop point: go to the ball (wherever it is). A faster ball outside the field
//! rectangle has no candidates (`None`). Everything is pure, deterministic and allocation-free;
//! non-finite input gives `None`, never NaN.

use crate::ball::{BallModel, BallPath, BallPhase};
use crate::calc_motion::{
    calc_rotation, min_time_1d_between, rotation_time, time_2d, time_2d_lower_bound, time_2d_upper_bound, MotionLimits,
    TargetRegion,
};
use crate::field::Field;
use crate::geometry::{cross, distance_to_segment, unit_from_angle, wrap_angle, Vec2};
use crate::world::{BallState, RobotState};
use std::cell::Cell;
use std::f64::consts::{PI, TAU};

/// Robot centre to ball centre at contact.
pub const KICKER_OFFSET: f64 = crate::ROBOT.ball_contact_distance();
/// One vision frame (s): the default candidate step.
pub const FRAME: f64 = 1.0 / 60.0;
/// Below this speed (m/s) the ball is treated as at rest: go to the ball.
pub const SLOW_BALL_SPEED: f64 = 0.1;

/// Steps are clamped to at least this (s).
const MIN_STEP: f64 = 1e-4;
/// At most this many grid intervals; a longer search gets a coarser step.
const MAX_GRID_INTERVALS: usize = 20_000;
/// Halvings of a one- or two-step bracket: 2 / 60 s * 2^-18 is about 6e-8 s.
const BISECTION_ITERATIONS: usize = 18;
/// Golden-section iterations over a bracket of at most two steps: 0.618^40 * 2 / 60 s is
/// about 1e-10 s. That many because the slack has a cusp where the robot already stands on the
/// ball's path (t_robot grows like the square root of the distance to the pose): missing the
/// cusp by dt costs about 2 sqrt(v_ball dt / A) of slack: 3e-5 s for a 6.5 m/s ball and
/// A = 3 m/s^2.
const GOLDEN_ITERATIONS: usize = 40;
/// Ball decelerations are clamped to at most this (m/s^2): an infinite one stops the ball at
/// once instead of giving 0 * inf in the path.
const MAX_BALL_DECELERATION: f64 = 1e6;
/// Shorter vectors (m) have no usable direction.
const MIN_DIRECTION: f64 = 1e-9;

/// Which way the robot faces at the touch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum InterceptKind {
    /// Face the ball (stop it, dribble, receive a pass).
    #[default]
    Receive,
    /// Face the kick target (one-touch redirect).
    Redirect,
}

/// An axis-aligned rectangle (m): the area in which the ball is worth intercepting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldRect {
    pub min: Vec2,
    pub max: Vec2,
}

impl FieldRect {
    /// The rectangle with corners `a` and `b` (in any order).
    pub fn new(a: Vec2, b: Vec2) -> Self {
        Self {
            min: Vec2::new(a.x.min(b.x), a.y.min(b.y)),
            max: Vec2::new(a.x.max(b.x), a.y.max(b.y)),
        }
    }

    /// The playing area of `field`, grown by `margin` (negative: shrunk).
    pub fn from_field(field: &Field, margin: f64) -> Self {
        let half = Vec2::new(field.length / 2.0 + margin, field.width / 2.0 + margin);
        Self::new(-half, half)
    }

    /// Inside or on the border.
    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// How far (m) a point moving from `p` along the unit vector `direction` gets before it
    /// leaves the rectangle: 0 when `p` is outside, infinity when it never leaves.
    pub fn exit_distance(&self, p: Vec2, direction: Vec2) -> f64 {
        if !self.contains(p) {
            return 0.0;
        }
        let axis = |from: f64, d: f64, lo: f64, hi: f64| {
            if d > 0.0 {
                (hi - from) / d
            } else if d < 0.0 {
                (lo - from) / d
            } else {
                f64::INFINITY
            }
        };
        let x = axis(p.x, direction.x, self.min.x, self.max.x);
        let y = axis(p.y, direction.y, self.min.y, self.max.y);
        x.min(y).max(0.0)
    }
}

impl Default for FieldRect {
    /// The playing area of the default field.
    fn default() -> Self {
        Self::from_field(&Field::default(), 0.0)
    }
}

/// The ball as the estimator sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MovingBall {
    pub pos: Vec2,
    pub vel: Vec2,
    pub phase: BallPhase,
}

impl From<&BallState> for MovingBall {
    fn from(b: &BallState) -> Self {
        MovingBall {
            pos: b.pos,
            vel: b.vel,
            phase: b.phase,
        }
    }
}

/// Everything an interception depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InterceptQuery {
    /// The robot's state (`pos`, `vel`, `orientation`, `angular_vel`; `id` is ignored).
    pub robot: RobotState,
    pub limits: MotionLimits,
    pub ball: MovingBall,
    pub ball_model: BallModel,
    /// Where the ball should go after the touch (the facing direction of a redirect).
    pub kick_target: Vec2,
    pub kind: InterceptKind,
    /// Robot centre to ball centre at contact (m); default [`KICKER_OFFSET`].
    pub kicker_offset: f64,
    /// Latest candidate time (s from now); default infinity (until the ball stops or leaves).
    pub horizon: f64,
    /// Candidate step (s); default [`FRAME`].
    pub step: f64,
    /// The ball is only intercepted inside this rectangle; default the playing area.
    pub field: FieldRect,
    /// t_robot = max(translation, rotation) when set (default), the translation alone when not.
    pub include_rotation: bool,
    /// Below this ball speed (m/s): go to the ball; default [`SLOW_BALL_SPEED`].
    pub slow_ball_speed: f64,
}

impl InterceptQuery {
    /// A query with the default limits, ball model and search settings.
    pub fn new(robot: RobotState, ball: MovingBall, kick_target: Vec2, kind: InterceptKind) -> Self {
        Self {
            robot,
            limits: MotionLimits::default(),
            ball,
            ball_model: BallModel::default(),
            kick_target,
            kind,
            kicker_offset: KICKER_OFFSET,
            horizon: f64::INFINITY,
            step: FRAME,
            field: FieldRect::default(),
            include_rotation: true,
            slow_ball_speed: SLOW_BALL_SPEED,
        }
    }
}

/// An interception: where the robot should be, facing where, when.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Intercept {
    /// When the ball reaches `ball_position` (s from now), i.e. t_ball.
    pub time: f64,
    /// The robot's target position (its centre).
    pub position: Vec2,
    /// The robot's target orientation (rad).
    pub orientation: f64,
    /// The ball at `time`.
    pub ball_position: Vec2,
    /// t_ball - t_robot (s), >= 0.
    pub slack: f64,
}

/// Equation 1: the feasible intercept with the smallest ball time, or `None` when the robot
/// can reach no point of the ball's path in time.
pub fn min_time_intercept(query: &InterceptQuery) -> Option<Intercept> {
    match Setup::new(query)? {
        Setup::Slow(intercept) => Some(intercept),
        Setup::Moving(search) => search.min_time().or_else(|| search.at_rest()),
    }
}

/// Equation 2: the feasible intercept with the largest slack on the moving part of the ball's
/// path (a ball waiting at its rest point would make the slack unbounded), or `None` when no
/// point is feasible.
pub fn max_slack_intercept(query: &InterceptQuery) -> Option<Intercept> {
    match Setup::new(query)? {
        Setup::Slow(intercept) => Some(intercept),
        Setup::Moving(search) => search.max_slack().or_else(|| search.at_rest()),
    }
}

/// The candidate at ball time `t` (s from now), feasible or not, with the same poses and times
/// as the searches. `None` for non-finite input and for a moving ball outside the field
/// rectangle. A slow ball gives its go-to-the-ball intercept whatever `t`.
pub fn intercept_at(query: &InterceptQuery, t: f64) -> Option<Intercept> {
    match Setup::new(query)? {
        Setup::Slow(intercept) => Some(intercept),
        Setup::Moving(search) => Some(search.candidate(t.max(0.0))),
    }
}

/// A walk over candidates: ball times `from + k * step` for k = 1, 2, ... `steps` (s from
/// now), and the robot's positions it may take.
#[derive(Clone, Copy)]
pub struct GridWalk<'a> {
    pub from: f64,
    pub step: f64,
    pub steps: usize,
    pub allowed: &'a dyn Fn(Vec2) -> bool,
}

/// The first candidate of the walk at an allowed position that `accept`s, its times in order
/// while the ball is in the field (the walk ends at the first time it is not): what calling
/// [`intercept_at`] at each time in turn finds, but with one setup for the whole walk, and
/// with no slack computed (CalcMotion2D) for a position not allowed. A receiver's or a
/// redirect's points inside our defense area are all refused, and the scans that refused
/// them one CalcMotion2D each cost one robot 0.5 ms a frame.
pub fn first_intercept_on_grid(
    query: &InterceptQuery,
    walk: &GridWalk<'_>,
    accept: &mut dyn FnMut(&Intercept) -> bool,
) -> Option<Intercept> {
    match Setup::new(query)? {
        // Every time gives the same candidate.
        Setup::Slow(intercept) => (walk.steps > 0
            && query.field.contains(intercept.ball_position)
            && (walk.allowed)(intercept.position)
            && accept(&intercept))
        .then_some(intercept),
        Setup::Moving(search) => {
            for k in 1..=walk.steps {
                let t = (walk.from + k as f64 * walk.step).max(0.0);
                let ball = search.ball_at(t);
                if !query.field.contains(ball) {
                    return None;
                }
                let pose = search.pose(ball);
                if !(walk.allowed)(pose.0) {
                    continue;
                }
                let candidate = search.candidate_for(t, ball, pose);
                if accept(&candidate) {
                    return Some(candidate);
                }
            }
            None
        }
    }
}

enum Setup<'a> {
    Slow(Intercept),
    Moving(Search<'a>),
}

impl<'a> Setup<'a> {
    fn new(query: &'a InterceptQuery) -> Option<Self> {
        let robot = &query.robot;
        let finite = robot.pos.iter().chain(robot.vel.iter()).all(|v| v.is_finite())
            && robot.orientation.is_finite()
            && robot.angular_vel.is_finite()
            && query
                .ball
                .pos
                .iter()
                .chain(query.ball.vel.iter())
                .all(|v| v.is_finite())
            && query.kick_target.iter().all(|v| v.is_finite());
        if !finite {
            return None;
        }
        let offset = if query.kicker_offset.is_finite() {
            query.kicker_offset.max(0.0)
        } else {
            KICKER_OFFSET
        };
        let horizon = if query.horizon.is_nan() {
            f64::INFINITY
        } else {
            query.horizon.max(0.0)
        };
        let slow_speed = if query.slow_ball_speed.is_nan() {
            SLOW_BALL_SPEED
        } else {
            query.slow_ball_speed
        };
        let speed = query.ball.vel.norm();
        if !speed.is_finite() {
            return None;
        }
        if speed < slow_speed || speed <= MIN_DIRECTION {
            return Some(Setup::Slow(slow_ball(query, offset)));
        }
        // A moving ball already out of the field has no candidates.
        if !query.field.contains(query.ball.pos) {
            return None;
        }
        let direction = query.ball.vel / speed;
        let path = ball_model(query).path(speed, query.ball.phase);
        let rest_time = path.rest_time();
        let exit_distance = query.field.exit_distance(query.ball.pos, direction);
        let exit_time = path.time_to_distance(exit_distance).unwrap_or(f64::INFINITY);
        let rests_inside = path.total_distance() <= exit_distance;
        let end = horizon.min(rest_time).min(exit_time);
        let mut step = if query.step.is_finite() && query.step > 0.0 {
            query.step.max(MIN_STEP)
        } else {
            FRAME
        };
        if end / step > MAX_GRID_INTERVALS as f64 {
            step = end / MAX_GRID_INTERVALS as f64;
        }
        let intervals = if end > 0.0 { (end / step).ceil() as usize } else { 0 };
        Some(Setup::Moving(Search {
            query,
            offset,
            direction,
            path,
            end,
            step,
            intervals,
            horizon,
            rest: (rests_inside && rest_time <= horizon).then_some(rest_time),
            fixed_rotation: (query.include_rotation && query.kind == InterceptKind::Receive).then(|| {
                let robot = &query.robot;
                rotation_time(
                    robot.orientation,
                    robot.angular_vel,
                    heading_angle(-direction),
                    &query.limits,
                )
            }),
            block: BLOCK_INTERVALS.max(intervals.div_ceil(MAX_BLOCKS)),
        }))
    }
}

/// The query's ball model with finite decelerations (`BallModel` handles zero and NaN).
fn ball_model(query: &InterceptQuery) -> BallModel {
    let clamp = |a: f64| a.clamp(-MAX_BALL_DECELERATION, MAX_BALL_DECELERATION);
    BallModel {
        acc_slide: clamp(query.ball_model.acc_slide),
        acc_roll: clamp(query.ball_model.acc_roll),
        k_switch: query.ball_model.k_switch,
    }
}

/// The robot's time to the pose (position, orientation).
#[inline]
fn robot_time(query: &InterceptQuery, position: Vec2, orientation: f64) -> f64 {
    let robot = &query.robot;
    let translation = time_2d(robot.pos, robot.vel, position, &query.limits);
    if query.include_rotation {
        let rotation = calc_rotation(robot.orientation, robot.angular_vel, orientation, &query.limits).duration();
        translation.max(rotation)
    } else {
        translation
    }
}

fn heading_angle(heading: Vec2) -> f64 {
    heading.y.atan2(heading.x)
}

/// Go to the ball: at its stop point, facing it from the robot (receive) or facing the kick
/// target (redirect).
fn slow_ball(query: &InterceptQuery, offset: f64) -> Intercept {
    let ball = ball_model(query).stop_point(query.ball.pos, query.ball.vel, query.ball.phase);
    let to_ball = ball - query.robot.pos;
    let receive = if to_ball.norm() > MIN_DIRECTION {
        to_ball.normalize()
    } else {
        unit_from_angle(query.robot.orientation)
    };
    let heading = match query.kind {
        InterceptKind::Receive => receive,
        InterceptKind::Redirect => {
            let to_target = query.kick_target - ball;
            if to_target.norm() > MIN_DIRECTION {
                to_target.normalize()
            } else {
                receive
            }
        }
    };
    let position = ball - heading * offset;
    let orientation = heading_angle(heading);
    Intercept {
        time: robot_time(query, position, orientation),
        position,
        orientation,
        ball_position: ball,
        slack: 0.0,
    }
}

/// A moving ball: the candidate grid and its evaluation.
struct Search<'a> {
    query: &'a InterceptQuery,
    offset: f64,
    /// Unit vector of the ball's (straight) path.
    direction: Vec2,
    path: BallPath,
    /// The last candidate time: min(horizon, rest, leaving the field).
    end: f64,
    step: f64,
    /// Grid points are `0..=intervals`, the last one at `end`.
    intervals: usize,
    horizon: f64,
    /// The rest time when the ball comes to rest inside the field within the horizon.
    rest: Option<f64>,
    /// The rotation time when every candidate has the same orientation (a receive faces the
    /// incoming ball) and rotation counts: computed once instead of per candidate.
    fixed_rotation: Option<f64>,
    /// Grid intervals per block, the coarse level of the pruning (see [`Bounds`]).
    block: usize,
}

/// The pruning (see [`Search::walk`]) first bounds blocks of this many grid intervals, and
/// only the intervals of the blocks it cannot rule out one by one: most of a typical grid is
/// ruled out at the cost of one bound per block.
const BLOCK_INTERVALS: usize = 8;
/// At most this many blocks (a longer grid gets longer blocks), so that their bounds fit in a
/// fixed array.
const MAX_BLOCKS: usize = 64;
/// Points whose headings to the kick target sweep more than this (rad) between the two ends
/// of a bounded stretch (the target near the ball's path) are bounded as facing anywhere.
const MAX_BOUNDED_SWEEP: f64 = 2.0;

impl Search<'_> {
    fn grid_time(&self, k: usize) -> f64 {
        if k >= self.intervals {
            self.end
        } else {
            k as f64 * self.step
        }
    }

    /// The ball position at ball time `t`.
    fn ball_at(&self, t: f64) -> Vec2 {
        self.query.ball.pos + self.direction * self.path.distance_at(t)
    }

    /// The intercept pose (position, orientation) against the ball at `ball`.
    fn pose(&self, ball: Vec2) -> (Vec2, f64) {
        let query = self.query;
        let heading = match query.kind {
            InterceptKind::Receive => -self.direction,
            InterceptKind::Redirect => {
                let to_target = query.kick_target - ball;
                let length = to_target.norm();
                if length > MIN_DIRECTION {
                    to_target / length
                } else {
                    -self.direction
                }
            }
        };
        (ball - heading * self.offset, heading_angle(heading))
    }

    /// The pose and slack for ball time `t`.
    fn candidate(&self, t: f64) -> Intercept {
        let ball = self.ball_at(t);
        self.candidate_for(t, ball, self.pose(ball))
    }

    /// The candidate for ball time `t`, the ball then at `ball` and the robot's pose against it.
    fn candidate_for(&self, t: f64, ball: Vec2, (position, orientation): (Vec2, f64)) -> Intercept {
        Intercept {
            time: t,
            position,
            orientation,
            ball_position: ball,
            slack: t - self.robot_time(position, orientation),
        }
    }

    /// [`robot_time`] to the pose, to the last bit, but cheaper: the rotation of a receive is
    /// computed once, and where the rotation takes at least as long as an upper bound of the
    /// translation, it is the answer (max(translation, rotation) = rotation) without
    /// CalcMotion2D.
    fn robot_time(&self, position: Vec2, orientation: f64) -> f64 {
        let query = self.query;
        let robot = &query.robot;
        if !query.include_rotation {
            return time_2d(robot.pos, robot.vel, position, &query.limits);
        }
        let rotation = self
            .fixed_rotation
            .unwrap_or_else(|| rotation_time(robot.orientation, robot.angular_vel, orientation, &query.limits));
        if time_2d_upper_bound(robot.pos, robot.vel, position, &query.limits) <= rotation {
            return rotation;
        }
        time_2d(robot.pos, robot.vel, position, &query.limits).max(rotation)
    }

    /// An upper bound of the slack of every candidate with a ball time in [lo, hi] (ball
    /// times within rounding of the interval included): hi minus a lower bound of the robot's
    /// time to any of their poses, for about a tenth of the cost of one candidate.
    ///
    /// The poses lie within a known distance of a segment: the ball moves along a straight
    /// line, a receive faces one way, and the headings of a redirect sweep the arc between the
    /// two ends' (the direction from the kick target to a point moving along a line turns
    /// monotonically). `time_2d_lower_bound` bounds the translation to that region; the
    /// rotation is exact for a receive and minimised over the arc of orientations otherwise.
    fn slack_bound(&self, lo: f64, hi: f64) -> f64 {
        let query = self.query;
        let robot = &query.robot;
        let (ball_lo, ball_hi) = (self.ball_at(lo), self.ball_at(hi));
        // (the headings' middle, how far the headings are from it, half the angle they sweep)
        let (heading, spread, half_sweep) = match query.kind {
            InterceptKind::Receive => (-self.direction, 0.0, 0.0),
            InterceptKind::Redirect => self.redirect_headings(ball_lo, ball_hi),
        };
        // Rounding of positions: the time to a target has square-root cusps, so a target a
        // rounding error outside the region would not be bounded by a margin on the time.
        let pad = 1e-9 * (1.0 + ball_lo.amax() + ball_hi.amax() + robot.pos.amax() + self.offset);
        let region = TargetRegion::around_segment(
            robot.pos,
            ball_lo - heading * self.offset,
            ball_hi - heading * self.offset,
            self.offset * spread + pad,
        );
        let mut time = time_2d_lower_bound(robot.vel, &region, &query.limits);
        if query.include_rotation {
            let rotation = match self.fixed_rotation {
                Some(rotation) => rotation,
                None => self.rotation_bound(heading, half_sweep),
            };
            time = time.max(rotation);
        }
        hi - time
    }

    /// The headings of a redirect against the ball anywhere on [ball_lo, ball_hi]: the unit
    /// vector in the middle of their arc, a bound of their distance to it, half the arc's
    /// angle. With the kick target near the segment, (zero, 1, pi): any heading.
    fn redirect_headings(&self, ball_lo: Vec2, ball_hi: Vec2) -> (Vec2, f64, f64) {
        let target = self.query.kick_target;
        let anywhere = (Vec2::zeros(), 1.0, PI);
        if distance_to_segment(target, ball_lo, ball_hi) <= 1e3 * MIN_DIRECTION {
            return anywhere;
        }
        let (to_lo, to_hi) = ((target - ball_lo).normalize(), (target - ball_hi).normalize());
        let sweep = cross(to_lo, to_hi).abs().atan2(to_lo.dot(&to_hi));
        if sweep > MAX_BOUNDED_SWEEP {
            return anywhere;
        }
        // Every heading is within sweep / 2 of the middle: a chord of 2 sin(sweep / 4).
        let middle = (to_lo + to_hi).normalize();
        (middle, 2.0 * (0.25 * sweep).sin() + 1e-12, 0.5 * sweep)
    }

    /// A lower bound of the rotation time to any orientation within `half_sweep` of the
    /// heading's (any orientation for a zero heading). `calc_rotation` turns by the wrapped
    /// difference or that -/+ 2 pi, so the turn lies within half_sweep of d + 2 pi j, d the
    /// wrapped difference to the middle, for j in -2..=2.
    fn rotation_bound(&self, heading: Vec2, half_sweep: f64) -> f64 {
        let query = self.query;
        let robot = &query.robot;
        let middle = if heading == Vec2::zeros() {
            0.0
        } else {
            heading_angle(heading)
        };
        let difference = wrap_angle(middle - robot.orientation);
        let half = half_sweep + 1e-9;
        let angular = query.limits.angular();
        let bound = (-2..=2)
            .map(|j| {
                let centre = difference + TAU * j as f64;
                min_time_1d_between(robot.angular_vel, centre - half, centre + half, angular)
            })
            .fold(f64::INFINITY, f64::min);
        bound - 1e-9 * (1.0 + bound)
    }

    /// The smallest feasible time in (lo, feasible.time], given that `lo` is infeasible.
    fn first_feasible(&self, mut lo: f64, mut feasible: Intercept) -> Intercept {
        for _ in 0..BISECTION_ITERATIONS {
            let mid = 0.5 * (lo + feasible.time);
            if mid <= lo || mid >= feasible.time {
                break;
            }
            let candidate = self.candidate(mid);
            if candidate.slack >= 0.0 {
                feasible = candidate;
            } else {
                lo = mid;
            }
        }
        feasible
    }

    /// Golden-section search for the largest slack in [lo, hi] (stopping at the first feasible
    /// point when `until_feasible`); returns the best candidate evaluated, if any.
    ///
    /// Also stops once the slack bound of what is left of the bracket is below `floor`: the
    /// remaining iterations could only find candidates below it, which the callers discard
    /// (see [`Search::walk`]), so they need not be evaluated.
    fn golden(&self, mut lo: f64, mut hi: f64, until_feasible: bool, floor: f64) -> Option<Intercept> {
        if hi <= lo {
            return None;
        }
        const INV_PHI: f64 = 0.618_033_988_749_894_9;
        let mut c = self.candidate(hi - INV_PHI * (hi - lo));
        let mut d = self.candidate(lo + INV_PHI * (hi - lo));
        let mut best = if c.slack >= d.slack { c } else { d };
        for _ in 0..GOLDEN_ITERATIONS {
            if until_feasible && best.slack >= 0.0 {
                break;
            }
            if self.slack_bound(lo, hi) < floor {
                break;
            }
            if c.slack >= d.slack {
                hi = d.time;
                d = c;
                c = self.candidate(hi - INV_PHI * (hi - lo));
                if c.slack > best.slack {
                    best = c;
                }
            } else {
                lo = c.time;
                c = d;
                d = self.candidate(lo + INV_PHI * (hi - lo));
                if d.slack > best.slack {
                    best = d;
                }
            }
        }
        Some(best)
    }

    /// Walks the grid, calling `visit(previous, current)` for each point and
    /// `local_max(lo, point, hi)` for each local maximum of the grid slack (the ends included,
    /// with a one-sided bracket), stopping as soon as a callback returns `Some`: as an
    /// exhaustive walk would, except for what `floor` (the caller's, never decreasing) rules
    /// out.
    ///
    /// The callers only care about candidates with a slack of at least `floor`: a local
    /// maximum whose bracket (the grid intervals on both sides) has a slack bound below it is
    /// skipped, and so is every point that no bracket left over needs (a point is needed by
    /// the brackets of itself and its two neighbours, which span the four intervals around
    /// it). A point outside every bracket left over is also below `floor`, so `visit` may only
    /// act on points of at least `floor` (and only looks back at `previous` then). Points are
    /// still visited in order and the brackets left over see exactly the points an exhaustive
    /// walk sees, so the result is the same, at a fraction of the cost.
    fn walk(
        &self,
        floor: &Cell<f64>,
        mut visit: impl FnMut(Option<&Intercept>, &Intercept) -> Option<Intercept>,
        mut local_max: impl FnMut(f64, &Intercept, f64) -> Option<Intercept>,
    ) -> Option<Intercept> {
        let mut bounds = Bounds::new(self);
        let n = self.intervals;
        // The latest two points evaluated, with their grid indices.
        let mut before: Option<(usize, Intercept)> = None;
        let mut last: Option<(usize, Intercept)> = None;
        for k in 0..=n {
            if !bounds.point_needed(k, floor.get()) {
                continue;
            }
            let current = self.candidate(self.grid_time(k));
            let previous = last.filter(|&(j, _)| j + 1 == k).map(|(_, p)| p);
            if let Some(found) = visit(previous.as_ref(), &current) {
                return Some(found);
            }
            if let Some(l) = previous {
                let j = k - 1;
                if bounds.bracket_live(j, floor.get()) {
                    let b = before.filter(|&(i, _)| i + 1 == j).map(|(_, p)| p);
                    debug_assert!(j == 0 || b.is_some(), "a live bracket sees all of its points");
                    if (j == 0 || b.is_some()) && b.is_none_or(|b| l.slack >= b.slack) && l.slack >= current.slack {
                        let lo = b.map_or(l.time, |b| b.time);
                        if let Some(found) = local_max(lo, &l, current.time) {
                            return Some(found);
                        }
                    }
                }
            }
            before = last;
            last = Some((k, current));
        }
        let (j, l) = last?;
        if j != n || !bounds.bracket_live(n, floor.get()) {
            return None;
        }
        let b = before.filter(|&(i, _)| i + 1 == n).map(|(_, p)| p);
        debug_assert!(n == 0 || b.is_some(), "a live bracket sees all of its points");
        if (n == 0 || b.is_some()) && b.is_none_or(|b| l.slack >= b.slack) {
            let lo = b.map_or(l.time, |b| b.time);
            return local_max(lo, &l, l.time);
        }
        None
    }

    fn min_time(&self) -> Option<Intercept> {
        // Only feasible candidates matter.
        let floor = Cell::new(0.0);
        self.walk(
            &floor,
            |last, current| {
                (current.slack >= 0.0).then(|| match last {
                    None => *current,
                    Some(last) => self.first_feasible(last.time, *current),
                })
            },
            |lo, _, hi| {
                // Every grid point up to `hi` is infeasible: a feasible point in between is a
                // window narrower than the grid.
                let found = self.golden(lo, hi, true, 0.0)?;
                (found.slack >= 0.0).then(|| self.first_feasible(lo, found))
            },
        )
    }

    fn max_slack(&self) -> Option<Intercept> {
        // Only candidates at least as good as a known grid point's slack (the result is at
        // least the grid maximum) and feasible ones matter: the floor starts at the exact
        // slack of the most promising grid point, and rises with the best found. A local
        // maximum below it cannot be the first with the largest slack, which is the answer.
        let floor = Cell::new(self.promising_slack()?.max(0.0));
        let mut best: Option<Intercept> = None;
        self.walk(
            &floor,
            |_, _| None,
            |lo, point, hi| {
                let refined = self
                    .golden(lo, hi, false, floor.get())
                    .filter(|r| r.slack > point.slack);
                let candidate = refined.unwrap_or(*point);
                if best.is_none_or(|b| candidate.slack > b.slack) {
                    best = Some(candidate);
                    floor.set(floor.get().max(candidate.slack));
                }
                None
            },
        );
        best.filter(|b| b.slack >= 0.0)
    }

    /// The exact slack of the grid point with the largest slack bound in the block with the
    /// largest bound: a good first floor for the maximum slack. `None` when no block can hold
    /// a feasible point (nor a single point grid).
    fn promising_slack(&self) -> Option<f64> {
        let mut bounds = Bounds::new(self);
        if self.intervals == 0 {
            return Some(self.candidate(0.0).slack);
        }
        let (mut block, mut block_bound) = (0, f64::NEG_INFINITY);
        for j in 0..bounds.blocks {
            let bound = bounds.block_bound(j);
            if bound > block_bound {
                (block, block_bound) = (j, bound);
            }
        }
        if block_bound < 0.0 {
            return None;
        }
        let first = block * self.block;
        let last = (first + self.block).min(self.intervals);
        let (mut point, mut point_bound) = (first, f64::NEG_INFINITY);
        for k in first..=last {
            let t = self.grid_time(k);
            let bound = self.slack_bound(t, t);
            if bound > point_bound {
                (point, point_bound) = (k, bound);
            }
        }
        Some(self.candidate(self.grid_time(point)).slack)
    }

    /// The ball waiting at its rest point: reached when the robot gets there.
    fn at_rest(&self) -> Option<Intercept> {
        let rest = self.rest?;
        let at_rest = self.candidate(rest);
        let robot = robot_time(self.query, at_rest.position, at_rest.orientation);
        let time = robot.max(rest);
        (time <= self.horizon).then_some(Intercept {
            time,
            slack: time - robot,
            ..at_rest
        })
    }
}

/// Slack bounds of the grid intervals (interval i runs from point i - 1 to point i, for i in
/// 1..=n) and of blocks of them, computed when first needed. An interval of a block whose
/// bound is below the floor gets the block's bound (also a bound of the interval) without
/// one of its own. The bounds are fixed, the floor only rises: an interval ruled out stays
/// ruled out.
struct Bounds<'s, 'a> {
    search: &'s Search<'a>,
    blocks: usize,
    /// NaN until computed.
    block_bounds: [f64; MAX_BLOCKS],
    /// (interval, bound) of the latest intervals, by interval modulo 4 (a point looks at
    /// four consecutive intervals).
    interval_bounds: [(usize, f64); 4],
}

impl<'s, 'a> Bounds<'s, 'a> {
    fn new(search: &'s Search<'a>) -> Self {
        Self {
            search,
            blocks: search.intervals.div_ceil(search.block),
            block_bounds: [f64::NAN; MAX_BLOCKS],
            interval_bounds: [(usize::MAX, f64::NAN); 4],
        }
    }

    fn block_bound(&mut self, block: usize) -> f64 {
        if self.block_bounds[block].is_nan() {
            let search = self.search;
            let first = block * search.block;
            let last = (first + search.block).min(search.intervals);
            self.block_bounds[block] = search.slack_bound(search.grid_time(first), search.grid_time(last));
        }
        self.block_bounds[block]
    }

    /// The slack bound of interval `i`; -infinity outside the grid.
    fn interval_bound(&mut self, i: usize, floor: f64) -> f64 {
        if i == 0 || i > self.search.intervals {
            return f64::NEG_INFINITY;
        }
        let slot = &self.interval_bounds[i % 4];
        if slot.0 == i {
            return slot.1;
        }
        let block_bound = self.block_bound((i - 1) / self.search.block);
        let bound = if block_bound < floor {
            block_bound
        } else {
            let search = self.search;
            search.slack_bound(search.grid_time(i - 1), search.grid_time(i))
        };
        self.interval_bounds[i % 4] = (i, bound);
        bound
    }

    /// Whether the bracket of point `j` (the intervals on both sides) may hold a slack of at
    /// least `floor`. A single point grid has no intervals: its bracket is the point.
    fn bracket_live(&mut self, j: usize, floor: f64) -> bool {
        self.search.intervals == 0
            || self.interval_bound(j, floor) >= floor
            || self.interval_bound(j + 1, floor) >= floor
    }

    /// Whether some bracket needs point `k`: those of k - 1, k and k + 1, i.e. the intervals
    /// k - 1 to k + 2.
    fn point_needed(&mut self, k: usize, floor: f64) -> bool {
        self.search.intervals == 0 || (k.saturating_sub(1)..=k + 2).any(|i| self.interval_bound(i, floor) >= floor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::from_polar;
    use crate::intercept_truth::{ground_truth, random_query, truth_slack};
    use crate::random::SplitMix64;
    use std::f64::consts::PI;

    /// The result is a pose against the ball at `time`, with the slack it claims.
    fn check_consistent(q: &InterceptQuery, i: &Intercept, context: &str) {
        for v in [
            i.time,
            i.orientation,
            i.slack,
            i.position.x,
            i.position.y,
            i.ball_position.x,
            i.ball_position.y,
        ] {
            assert!(v.is_finite(), "{context}: {i:?}");
        }
        assert!(i.slack >= 0.0, "{context}: {i:?}");
        let (ball, _) = q.ball_model.predict(q.ball.pos, q.ball.vel, q.ball.phase, i.time);
        assert!((ball - i.ball_position).norm() < 1e-9, "{context}: {i:?}");
        let contact = i.position + unit_from_angle(i.orientation) * q.kicker_offset;
        assert!((contact - i.ball_position).norm() < 1e-9, "{context}: {i:?}");
        let slack = truth_slack(q, i.time);
        assert!(
            slack >= -1e-9 && (slack - i.slack).abs() < 1e-9,
            "{context}: {i:?} vs {slack}"
        );
    }

    /// Compares both searches with the ground truth on `cases` random queries searched with
    /// `step`; returns (feasible cases, worst min-time error, worst slack excess). The maximum
    /// slack may be below the grid maximum by at most `slack_deficit`.
    fn compare_with_truth(seed: u64, cases: usize, step: f64, slack_deficit: f64) -> (usize, f64, f64) {
        let mut rng = SplitMix64(seed);
        let (mut feasible, mut worst_time, mut worst_slack) = (0, 0.0f64, 0.0f64);
        for case in 0..cases {
            let mut q = random_query(&mut rng);
            q.step = step;
            let context = format!("case {case}: {q:?}");
            let truth = ground_truth(&q);
            match (min_time_intercept(&q), truth.min_time) {
                (Some(ours), Some(t)) => {
                    check_consistent(&q, &ours, &context);
                    let error = (ours.time - t).abs();
                    assert!(error <= FRAME, "{context}: {ours:?} vs {t}");
                    worst_time = worst_time.max(error);
                    feasible += 1;
                }
                (Some(ours), None) => panic!("{context}: false feasible {ours:?}"),
                (None, Some(t)) => panic!("{context}: false infeasible, truth {t}"),
                (None, None) => {}
            }
            match (max_slack_intercept(&q), truth.max_slack) {
                (Some(ours), Some(s)) => {
                    check_consistent(&q, &ours, &context);
                    // Not below the grid maximum. Above it by what the grid misses: the slack
                    // has cusps (t_robot ~ sqrt of the distance to the pose) that a 1 ms grid
                    // can miss by tens of ms in theory; `check_consistent` has verified that
                    // the slack claimed is real, this only bounds the excess.
                    let error = ours.slack - s;
                    assert!(error >= -slack_deficit && error < 1e-2, "{context}: {ours:?} vs {s}");
                    worst_slack = worst_slack.max(error.abs());
                }
                (None, None) => {}
                (ours, truth) => panic!("{context}: max slack {ours:?} vs {truth:?}"),
            }
        }
        eprintln!("step {step}: {feasible}/{cases} feasible, worst min-time error {worst_time} s, worst slack excess {worst_slack} s");
        (feasible, worst_time, worst_slack)
    }

    /// The grid walk finds what calling `intercept_at` at each time in turn finds, for several
    /// slack thresholds and with some positions not allowed (it passes those over unevaluated,
    /// never one that is accepted).
    #[test]
    fn a_walk_over_a_time_grid_finds_what_evaluating_each_time_finds() {
        let mut rng = SplitMix64::new(0x9a1d_3a1c);
        let (mut found, mut none) = (0, 0);
        for case in 0..2000 {
            let q = random_query(&mut rng);
            let from = rng.uniform(-0.2, 1.0);
            let forbidden = Vec2::new(rng.uniform(-6.0, 6.0), rng.uniform(-4.5, 4.5));
            let allowed = |p: Vec2| (p - forbidden).norm() > 2.0;
            let walk = GridWalk {
                from,
                step: FRAME,
                steps: 240,
                allowed: &allowed,
            };
            for min_slack in [-1.0, 0.0, 0.2, 0.6] {
                let plain = (1..=walk.steps)
                    .map(|k| intercept_at(&q, walk.from + k as f64 * walk.step))
                    .take_while(|c| c.is_some_and(|c| q.field.contains(c.ball_position)))
                    .flatten()
                    .filter(|c| allowed(c.position))
                    .find(|c| c.slack >= min_slack);
                let walked = first_intercept_on_grid(&q, &walk, &mut |c| c.slack >= min_slack);
                assert_eq!(walked, plain, "case {case}, min slack {min_slack}");
                found += usize::from(plain.is_some());
                none += usize::from(plain.is_none());
            }
        }
        // Both outcomes are exercised.
        assert!(found > 1000 && none > 1000, "{found} found, {none} none");
    }

    #[test]
    fn random_cases_match_the_millisecond_ground_truth() {
        const CASES: usize = 3000;
        let (feasible, _, _) = compare_with_truth(0x2014_c0de, CASES, FRAME, 1e-9);
        // The cases exercise both outcomes.
        assert!(feasible > CASES / 4 && feasible < CASES * 9 / 10, "{feasible} feasible");
    }

    /// With a grid much coarser than a frame, feasible windows narrower than the grid are
    /// common: the refinement around local maxima of the grid slack must find them (no false
    /// infeasible). The slack is not always unimodal over two such steps, so the maximum slack
    /// may be below the 1 ms grid's here (by 21 ms in the worst of these cases): a coarse grid
    /// trades slack for speed.
    #[test]
    fn a_coarse_grid_still_finds_narrow_windows() {
        compare_with_truth(0x5eed_ba11, 1000, 0.25, 0.03);
    }

    /// The exhaustive search the pruned one must reproduce exactly: every grid point and every
    /// local maximum of the grid slack evaluated, each candidate with CalcMotion2D and
    /// `calc_rotation` (the module's searches before the pruning, kept as the reference).
    mod exhaustive {
        use super::super::*;

        fn candidate(search: &Search, t: f64) -> Intercept {
            let ball = search.ball_at(t);
            let (position, orientation) = search.pose(ball);
            Intercept {
                time: t,
                position,
                orientation,
                ball_position: ball,
                slack: t - robot_time(search.query, position, orientation),
            }
        }

        fn first_feasible(search: &Search, mut lo: f64, mut feasible: Intercept) -> Intercept {
            for _ in 0..BISECTION_ITERATIONS {
                let mid = 0.5 * (lo + feasible.time);
                if mid <= lo || mid >= feasible.time {
                    break;
                }
                let c = candidate(search, mid);
                if c.slack >= 0.0 {
                    feasible = c;
                } else {
                    lo = mid;
                }
            }
            feasible
        }

        fn golden(search: &Search, mut lo: f64, mut hi: f64, until_feasible: bool) -> Option<Intercept> {
            if hi <= lo {
                return None;
            }
            const INV_PHI: f64 = 0.618_033_988_749_894_9;
            let mut c = candidate(search, hi - INV_PHI * (hi - lo));
            let mut d = candidate(search, lo + INV_PHI * (hi - lo));
            let mut best = if c.slack >= d.slack { c } else { d };
            for _ in 0..GOLDEN_ITERATIONS {
                if until_feasible && best.slack >= 0.0 {
                    break;
                }
                if c.slack >= d.slack {
                    hi = d.time;
                    d = c;
                    c = candidate(search, hi - INV_PHI * (hi - lo));
                    if c.slack > best.slack {
                        best = c;
                    }
                } else {
                    lo = c.time;
                    c = d;
                    d = candidate(search, lo + INV_PHI * (hi - lo));
                    if d.slack > best.slack {
                        best = d;
                    }
                }
            }
            Some(best)
        }

        fn walk(
            search: &Search,
            mut visit: impl FnMut(Option<&Intercept>, &Intercept) -> Option<Intercept>,
            mut local_max: impl FnMut(f64, &Intercept, f64) -> Option<Intercept>,
        ) -> Option<Intercept> {
            let mut before: Option<Intercept> = None;
            let mut last: Option<Intercept> = None;
            for k in 0..=search.intervals {
                let current = candidate(search, search.grid_time(k));
                if let Some(found) = visit(last.as_ref(), &current) {
                    return Some(found);
                }
                if let Some(l) = last {
                    if before.is_none_or(|b| l.slack >= b.slack) && l.slack >= current.slack {
                        let lo = before.map_or(l.time, |b| b.time);
                        if let Some(found) = local_max(lo, &l, current.time) {
                            return Some(found);
                        }
                    }
                }
                before = last;
                last = Some(current);
            }
            let l = last?;
            if before.is_none_or(|b| l.slack >= b.slack) {
                let lo = before.map_or(l.time, |b| b.time);
                return local_max(lo, &l, l.time);
            }
            None
        }

        pub fn min_time_intercept(query: &InterceptQuery) -> Option<Intercept> {
            let search = match Setup::new(query)? {
                Setup::Slow(intercept) => return Some(intercept),
                Setup::Moving(search) => search,
            };
            walk(
                &search,
                |last, current| {
                    (current.slack >= 0.0).then(|| match last {
                        None => *current,
                        Some(last) => first_feasible(&search, last.time, *current),
                    })
                },
                |lo, _, hi| {
                    let found = golden(&search, lo, hi, true)?;
                    (found.slack >= 0.0).then(|| first_feasible(&search, lo, found))
                },
            )
            .or_else(|| search.at_rest())
        }

        pub fn max_slack_intercept(query: &InterceptQuery) -> Option<Intercept> {
            let search = match Setup::new(query)? {
                Setup::Slow(intercept) => return Some(intercept),
                Setup::Moving(search) => search,
            };
            let mut best: Option<Intercept> = None;
            walk(
                &search,
                |_, _| None,
                |lo, point, hi| {
                    let refined = golden(&search, lo, hi, false).filter(|r| r.slack > point.slack);
                    let c = refined.unwrap_or(*point);
                    if best.is_none_or(|b| c.slack > b.slack) {
                        best = Some(c);
                    }
                    None
                },
            );
            best.filter(|b| b.slack >= 0.0).or_else(|| search.at_rest())
        }

        /// The slack of every candidate, exactly as the reference computes it.
        pub fn slack(query: &InterceptQuery, t: f64) -> Option<f64> {
            match Setup::new(query)? {
                Setup::Slow(_) => None,
                Setup::Moving(search) => Some(candidate(&search, t).slack),
            }
        }
    }

    /// Both searches return exactly (to the last bit) what the exhaustive reference returns.
    fn compare_with_exhaustive(seed: u64, cases: usize, step: f64) -> usize {
        let mut rng = SplitMix64(seed);
        let mut feasible = 0;
        for case in 0..cases {
            let mut q = random_query(&mut rng);
            q.step = step;
            let min = min_time_intercept(&q);
            assert_eq!(min, exhaustive::min_time_intercept(&q), "case {case} min time: {q:?}");
            assert_eq!(
                max_slack_intercept(&q),
                exhaustive::max_slack_intercept(&q),
                "case {case} max slack: {q:?}"
            );
            feasible += usize::from(min.is_some());
        }
        feasible
    }

    #[test]
    fn the_pruned_searches_match_the_exhaustive_one() {
        const CASES: usize = 4000;
        let feasible = compare_with_exhaustive(0x9a1e_2014, CASES, FRAME);
        assert!(feasible > CASES / 4 && feasible < CASES * 9 / 10, "{feasible} feasible");
        // Coarse grids (narrow windows between grid points) and fine ones.
        compare_with_exhaustive(0xc0a2_5e00, 1000, 0.25);
        compare_with_exhaustive(0xf1_4e00, 300, 2e-3);
    }

    /// Cases made for the bounds' corner cases: the kick target on or next to the ball's
    /// path (headings sweeping half a turn), robots on the path, spinning or faster than
    /// their limit, degenerate limits.
    #[test]
    fn the_pruned_searches_match_the_exhaustive_one_in_corner_cases() {
        let mut rng = SplitMix64(0xc0_27e2);
        for case in 0..3000 {
            let mut q = random_query(&mut rng);
            let along = q.ball.vel.normalize();
            match case % 6 {
                0 => q.kick_target = q.ball.pos + along * rng.uniform(0.0, 6.0),
                1 => {
                    q.kick_target = q.ball.pos + along * rng.uniform(0.0, 6.0) + from_polar(0.05, rng.uniform(-PI, PI))
                }
                2 => q.robot.pos = q.ball.pos + along * rng.uniform(0.0, 3.0),
                3 => {
                    q.robot.angular_vel = rng.uniform(-30.0, 30.0);
                    q.robot.vel = from_polar(rng.uniform(2.0, 6.0), rng.uniform(-PI, PI));
                }
                4 => {
                    q.limits.max_accel = [1e-12, 1e7, 0.5][case % 3];
                    q.limits.max_speed = [f64::INFINITY, 1e-12, 0.3][case / 6 % 3];
                }
                _ => q.step = rng.uniform(0.001, 0.5),
            }
            if case % 2 == 0 {
                q.kind = InterceptKind::Redirect;
            }
            assert_eq!(
                min_time_intercept(&q),
                exhaustive::min_time_intercept(&q),
                "case {case} min time: {q:?}"
            );
            assert_eq!(
                max_slack_intercept(&q),
                exhaustive::max_slack_intercept(&q),
                "case {case} max slack: {q:?}"
            );
        }
    }

    /// The slack bound of a stretch of ball times is above the slack of every candidate in it,
    /// whatever its length (a grid interval, a block, or a point).
    #[test]
    fn the_slack_bound_is_above_every_slack_it_bounds() {
        let mut rng = SplitMix64(0x051a_cb0d);
        for case in 0..3000 {
            let q = random_query(&mut rng);
            let Some(Setup::Moving(search)) = Setup::new(&q) else {
                continue;
            };
            let end = search.end;
            let lo = rng.uniform(0.0, end);
            let hi = (lo + [0.0, FRAME, 8.0 * FRAME, 1.0][case % 4]).min(end);
            let bound = search.slack_bound(lo, hi);
            for i in 0..=10 {
                let t = lo + (hi - lo) * i as f64 / 10.0;
                let slack = exhaustive::slack(&q, t).unwrap();
                assert!(
                    slack <= bound,
                    "case {case} [{lo}, {hi}] at {t}: {slack} > {bound}: {q:?}"
                );
            }
        }
    }

    fn robot_at(pos: Vec2, orientation: f64) -> RobotState {
        RobotState {
            id: 0,
            pos,
            vel: Vec2::zeros(),
            orientation,
            angular_vel: 0.0,
        }
    }

    fn rolling(pos: Vec2, vel: Vec2) -> MovingBall {
        MovingBall {
            pos,
            vel,
            phase: BallPhase::Rolling,
        }
    }

    #[test]
    fn ball_at_rest_means_go_to_the_ball() {
        let ball = rolling(Vec2::new(1.0, 1.0), Vec2::zeros());
        let robot = robot_at(Vec2::new(-1.0, 1.0), 0.3);
        for kind in [InterceptKind::Receive, InterceptKind::Redirect] {
            let q = InterceptQuery::new(robot, ball, Vec2::new(1.0, 3.0), kind);
            let min = min_time_intercept(&q).unwrap();
            let max = max_slack_intercept(&q).unwrap();
            assert_eq!(min, max);
            assert_eq!(min.ball_position, ball.pos);
            assert_eq!(min.slack, 0.0);
            let heading = match kind {
                InterceptKind::Receive => Vec2::new(1.0, 0.0),
                InterceptKind::Redirect => Vec2::new(0.0, 1.0),
            };
            assert!((min.position - (ball.pos - heading * KICKER_OFFSET)).norm() < 1e-12);
            let translation = time_2d(robot.pos, robot.vel, min.position, &q.limits);
            assert!(min.time >= translation && min.time.is_finite());
        }
        // A creeping ball: its stop point.
        let creeping = rolling(Vec2::new(1.0, 1.0), Vec2::new(0.05, 0.0));
        let q = InterceptQuery::new(robot, creeping, Vec2::zeros(), InterceptKind::Receive);
        let i = min_time_intercept(&q).unwrap();
        let stop = q.ball_model.stop_point(creeping.pos, creeping.vel, creeping.phase);
        assert!((i.ball_position - stop).norm() < 1e-12 && stop.x > 1.0);
    }

    #[test]
    fn robot_already_at_the_ball() {
        // At rest, at the receive pose of a ball rolling at it, facing it.
        let ball = rolling(Vec2::zeros(), Vec2::new(1.0, 0.0));
        let robot = robot_at(Vec2::new(KICKER_OFFSET, 0.0), PI);
        let q = InterceptQuery::new(robot, ball, Vec2::new(-3.0, 0.0), InterceptKind::Receive);
        let i = min_time_intercept(&q).unwrap();
        assert_eq!(i.time, 0.0);
        assert!(i.slack == 0.0 && (i.position - robot.pos).norm() < 1e-15);
        // A resting ball under the robot's kicker: nothing to do.
        let still = rolling(Vec2::zeros(), Vec2::zeros());
        let robot = robot_at(Vec2::new(-KICKER_OFFSET, 0.0), 0.0);
        let q = InterceptQuery::new(robot, still, Vec2::new(3.0, 0.0), InterceptKind::Redirect);
        let i = min_time_intercept(&q).unwrap();
        assert!(i.time.abs() < 1e-12 && (i.position - robot.pos).norm() < 1e-12, "{i:?}");
        // Even the robot standing on the ball's centre gets a finite answer.
        let robot = robot_at(Vec2::zeros(), 1.0);
        let q = InterceptQuery::new(robot, still, Vec2::zeros(), InterceptKind::Redirect);
        let i = min_time_intercept(&q).unwrap();
        assert!(i.time.is_finite() && i.position.x.is_finite() && i.orientation.is_finite());
    }

    #[test]
    fn receiving_a_ball_rolling_at_the_robot() {
        // The ball rolls along +x at 2 m/s; the robot waits 2 m down the line, facing it.
        let ball = rolling(Vec2::zeros(), Vec2::new(2.0, 0.0));
        let robot = robot_at(Vec2::new(2.0 + KICKER_OFFSET, 0.0), PI);
        let q = InterceptQuery::new(robot, ball, Vec2::new(-3.0, 0.0), InterceptKind::Receive);
        let arrival = q
            .ball_model
            .path(2.0, BallPhase::Rolling)
            .time_to_distance(2.0)
            .unwrap();
        let min = min_time_intercept(&q).unwrap();
        // Stepping towards the ball is faster than waiting for it.
        assert!(min.time > 0.0 && min.time < arrival, "{min:?} vs {arrival}");
        assert!(min.ball_position.x < 2.0 && min.ball_position.y.abs() < 1e-12);
        assert!((truth_slack(&q, min.time)).abs() < 1e-4, "{min:?}");
        let max = max_slack_intercept(&q).unwrap();
        // The best is to wait where it stands: slack = the ball's arrival time.
        assert!((max.slack - arrival).abs() < 1e-4, "{max:?}");
        assert!((max.time - arrival).abs() < 1e-6, "{max:?}");
        // Facing the ball.
        assert!((max.orientation.abs() - PI).abs() < 1e-12);
    }

    #[test]
    fn ball_moving_away_faster_than_the_robot_gives_none() {
        let ball = MovingBall {
            pos: Vec2::new(0.5, 0.0),
            vel: Vec2::new(6.0, 0.0),
            phase: BallPhase::Sliding { kick_speed: f64::NAN },
        };
        let robot = robot_at(Vec2::zeros(), 0.0);
        for kind in [InterceptKind::Receive, InterceptKind::Redirect] {
            let mut q = InterceptQuery::new(robot, ball, Vec2::new(0.0, 2.0), kind);
            q.field = FieldRect::from_field(&Field::division_a(), 0.0);
            assert_eq!(min_time_intercept(&q), None);
            assert_eq!(max_slack_intercept(&q), None);
            // In a much larger field the slowing ball is caught in the end.
            q.field = FieldRect::new(Vec2::new(-100.0, -100.0), Vec2::new(100.0, 100.0));
            let i = min_time_intercept(&q).unwrap();
            assert!(i.time > 5.0 && i.time.is_finite() && i.slack >= 0.0, "{i:?}");
            // Unless the horizon ends first.
            q.horizon = 5.0;
            assert_eq!(min_time_intercept(&q), None);
        }
    }

    #[test]
    fn degenerate_inputs_never_give_nan() {
        let base = InterceptQuery::new(
            robot_at(Vec2::new(1.0, 0.5), 0.0),
            rolling(Vec2::new(-1.0, 0.0), Vec2::new(2.0, 0.3)),
            Vec2::new(4.5, 0.0),
            InterceptKind::Redirect,
        );
        let mut queries = Vec::new();
        for bad in [f64::NAN, f64::INFINITY] {
            let mut q = base;
            q.robot.pos.x = bad;
            queries.push(q);
            let mut q = base;
            q.ball.vel.y = bad;
            queries.push(q);
            let mut q = base;
            q.robot.orientation = bad;
            queries.push(q);
            let mut q = base;
            q.kick_target.x = bad;
            queries.push(q);
        }
        for q in &queries {
            assert_eq!(min_time_intercept(q), None);
            assert_eq!(max_slack_intercept(q), None);
            assert_eq!(intercept_at(q, 0.5), None);
        }
        // Odd settings and limits: answers, if any, are finite.
        let mut odd = Vec::new();
        for value in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e9] {
            let mut q = base;
            q.step = value;
            odd.push(q);
            let mut q = base;
            q.horizon = value;
            odd.push(q);
            let mut q = base;
            q.kicker_offset = value;
            odd.push(q);
            let mut q = base;
            q.slow_ball_speed = value;
            odd.push(q);
            let mut q = base;
            q.limits = MotionLimits {
                max_speed: value,
                max_accel: value,
                max_angular_speed: value,
                max_angular_accel: value,
            };
            odd.push(q);
            let mut q = base;
            q.ball_model = BallModel {
                acc_slide: value,
                acc_roll: value,
                k_switch: value,
            };
            q.ball.phase = BallPhase::Sliding { kick_speed: value };
            odd.push(q);
        }
        // The kick target on the ball's path, the ball on the field border heading out.
        let mut q = base;
        q.kick_target = Vec2::new(1.0, 0.45);
        odd.push(q);
        let mut q = base;
        q.ball.pos = Vec2::new(4.5, 0.0);
        q.ball.vel = Vec2::new(1.0, 0.0);
        odd.push(q);
        let mut q = base;
        q.ball.pos = Vec2::new(8.0, 0.0);
        assert_eq!(min_time_intercept(&q), None, "a moving ball out of the field");
        for q in &odd {
            for i in [min_time_intercept(q), max_slack_intercept(q), intercept_at(q, 0.3)]
                .into_iter()
                .flatten()
            {
                for v in [
                    i.time,
                    i.orientation,
                    i.slack,
                    i.position.x,
                    i.position.y,
                    i.ball_position.x,
                ] {
                    assert!(!v.is_nan(), "{q:?}: {i:?}");
                }
            }
        }
    }

    #[test]
    fn horizon_and_step_bound_the_search() {
        let ball = rolling(Vec2::new(-2.0, 0.0), Vec2::new(1.5, 0.0));
        let robot = robot_at(Vec2::new(1.0, 1.0), 0.0);
        let mut q = InterceptQuery::new(robot, ball, Vec2::new(4.5, 0.0), InterceptKind::Redirect);
        let full = max_slack_intercept(&q).unwrap();
        q.horizon = 0.8 * full.time;
        let bounded = max_slack_intercept(&q).unwrap();
        assert!(bounded.time <= q.horizon && bounded.slack <= full.slack + 1e-9);
        // A finer step gives the same minimum time (both bisected to well under a frame).
        q.horizon = f64::INFINITY;
        let coarse = min_time_intercept(&q).unwrap();
        q.step = 1e-3;
        let fine = min_time_intercept(&q).unwrap();
        assert!((coarse.time - fine.time).abs() < 1e-5, "{coarse:?} vs {fine:?}");
    }
}
