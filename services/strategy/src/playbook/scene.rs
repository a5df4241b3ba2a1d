//! One world as the plays and tactics read it: the ball (a resting one where it lies when
//! unseen), our goalkeeper, our robots in id order, the robot limits, the time.

use crate::evaluation::threats::{first_level_threat, FirstThreat};
use domain::calc_motion::{time_2d, MotionLimits};
use domain::intercept::{min_time_intercept, FieldRect, InterceptKind, InterceptQuery, MovingBall};
use domain::{BallState, Field, RobotState, Situation, Vec2, World, ROBOT};
use stack_config::{Defense, StrategyConfig};

/// The closest a robot's centre gets to the ball's centre.
pub const CONTACT: f64 = ROBOT.ball_contact_distance();
/// A robot slower than this (m/s) in the ball's path is touched by it where it stands.
const IN_THE_WAY_SPEED: f64 = 0.5;

pub struct Scene<'a> {
    pub world: &'a World,
    pub config: &'a StrategyConfig,
    pub field: &'a Field,
    pub ball: BallState,
    /// Whether the ball was seen (an unseen ball is taken to rest where it was last given).
    pub ball_seen: bool,
    pub situation: Situation,
    /// Our goalkeeper's id (the referee's, else the configured one), if that robot plays.
    pub goalkeeper: Option<u8>,
    /// Our robots in id order.
    pub ours: Vec<RobotState>,
    pub limits: MotionLimits,
    /// How many robots we may have on the field (the referee's count after yellow cards).
    pub allowed: usize,
    /// Where a shot on our goal would come from next (seed 5.1): the ball, or with
    /// `defense = "threats"` the receiver of an imminent pass. The keeper and the primary
    /// defenders line up on it.
    pub threat: FirstThreat,
    pub now: f64,
}

impl<'a> Scene<'a> {
    pub fn new(world: &'a World, config: &'a StrategyConfig, limits: MotionLimits, ball_memory: Option<Vec2>) -> Self {
        let ball = world.ball.unwrap_or(BallState {
            pos: ball_memory.unwrap_or(Vec2::zeros()),
            ..BallState::default()
        });
        let mut ours = world.ours.clone();
        ours.sort_by_key(|r| r.id);
        let named = world.game.our_goalkeeper;
        let goalkeeper = [named, config.default_goalkeeper]
            .into_iter()
            .find(|id| ours.iter().any(|r| r.id == *id));
        let allowed = match world.game.our_max_robots {
            0 => ours.len(),
            n => usize::from(n),
        };
        let threat = match (config.defense, world.ball) {
            (Defense::Threats, Some(seen)) => first_level_threat(&seen, &world.theirs, &world.field, &config.threats),
            _ => FirstThreat::ball(ball.pos),
        };
        Scene {
            world,
            config,
            field: &world.field,
            ball,
            ball_seen: world.ball.is_some(),
            situation: world.game.situation,
            goalkeeper,
            ours,
            limits,
            allowed,
            threat,
            now: world.time,
        }
    }

    pub fn robot(&self, id: u8) -> Option<&RobotState> {
        self.ours.iter().find(|r| r.id == id)
    }

    pub fn theirs(&self) -> &[RobotState] {
        &self.world.theirs
    }

    pub fn ball_speed(&self) -> f64 {
        self.ball.vel.norm()
    }

    /// The time (s) `robot` needs to reach `target` (CalcMotion2D from its state).
    pub fn time_to(&self, robot: &RobotState, target: Vec2) -> f64 {
        time_2d(robot.pos, robot.vel, target, &self.limits)
    }

    /// When (s from now) and where `robot` can first touch the ball: the minimum-time
    /// intercept of a moving ball, else the way to a resting one.
    pub fn ball_reach(&self, robot: &RobotState, limits: &MotionLimits) -> (f64, Vec2) {
        let mut query = InterceptQuery::new(
            *robot,
            MovingBall::from(&self.ball),
            self.field.their_goal(),
            InterceptKind::Receive,
        );
        query.limits = *limits;
        query.ball_model = self.world.ball_model;
        query.field = FieldRect::from_field(self.field, 0.0);
        query.include_rotation = false;
        // The intercept unless the ball comes to the robot sooner where it stands (ties: the
        // intercept).
        let intercept = min_time_intercept(&query).map(|i| (i.time.max(0.0), i.ball_position));
        intercept
            .into_iter()
            .chain(self.in_the_way(robot))
            .reduce(|best, reach| if reach.0 < best.0 { reach } else { best })
            .unwrap_or_else(|| {
                let rest = self
                    .world
                    .ball_model
                    .stop_point(self.ball.pos, self.ball.vel, self.ball.phase);
                (time_2d(robot.pos, robot.vel, rest, limits) + 1.0, rest)
            })
    }

    /// When (s from now) and where the ball comes to `robot` itself: a robot nearly at rest in
    /// the ball's path is touched by it where it stands. The intercept asks the robot to be at
    /// rest on the path before the ball: one standing there but drifting a little sideways
    /// misses that by a few centimetres and its reach jumped to a point far behind it (the
    /// attacker in the way of their kickoff's slow shot lost its role as the ball came, and the
    /// ball rolled past it into our goal).
    fn in_the_way(&self, robot: &RobotState) -> Option<(f64, Vec2)> {
        let ball = &self.ball;
        let speed = ball.vel.norm();
        if speed < 0.3 || robot.vel.norm() > IN_THE_WAY_SPEED {
            return None;
        }
        let direction = ball.vel / speed;
        let offset = robot.pos - ball.pos;
        let along = offset.dot(&direction);
        let across = (offset - direction * along).norm();
        if along <= 0.0 || across > ROBOT.radius {
            return None;
        }
        let contact = along - (CONTACT * CONTACT - across * across).max(0.0).sqrt();
        let path = self.world.ball_model.path(speed, ball.phase);
        let t = path.time_to_distance(contact.max(0.0))?;
        Some((t, ball.pos + direction * contact.max(0.0)))
    }

    /// Every robot on the field but `except` (ours and theirs): the obstacles of a shot.
    pub fn obstacles_except(&self, except: Option<u8>) -> Vec<Vec2> {
        self.ours
            .iter()
            .filter(|r| Some(r.id) != except)
            .chain(self.world.theirs.iter())
            .map(|r| r.pos)
            .collect()
    }

    /// Their goalkeeper, if it plays.
    pub fn their_keeper(&self) -> Option<&RobotState> {
        self.world
            .theirs
            .iter()
            .find(|r| r.id == self.world.game.their_goalkeeper)
    }
}

/// The heading from `from` toward `to`.
pub fn face(from: Vec2, to: Vec2) -> f64 {
    let d = to - from;
    d.y.atan2(d.x)
}

/// `v` within [lo, hi]; the middle of the two when a small field makes hi fall below lo
/// (`f64::clamp` would panic: geometry comes from the network).
pub fn bounded(v: f64, lo: f64, hi: f64) -> f64 {
    if lo <= hi {
        v.clamp(lo, hi)
    } else {
        0.5 * (lo + hi)
    }
}
