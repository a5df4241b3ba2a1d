//! The ball: a Kalman filter whose prediction follows the two-phase model (algorithms.md
//! section 2), kick detection, and the ball's phase.
//!
//! - Between frames the filter moves the ball with `BallModel::predict` in its current phase
//!   (sliding, then rolling, then at rest), so the process noise only covers what the model
//!   misses and the velocity estimate is far steadier than a constant-velocity filter's.
//! - A kick (or any sudden velocity change: a deflection off a robot or a wall) shows as an
//!   innovation far beyond what the filter expects. The filter is then re-initialised at the
//!   measurement with a high velocity uncertainty, so it converges within a few frames, and
//!   the ball is taken to slide. The kick speed v0 is estimated from the speed and the
//!   distance travelled since the kick; the ball rolls once its speed drops to k * v0.
//! - One odd detection does not make a kick: the state before the kick is kept for a few
//!   frames and restored if the next detections fit it (a false or displaced detection), and
//!   a "kick" that changed the velocity by less than [`CONFIRM_SPEED_CHANGE`] keeps the phase
//!   of before (a camera seam, a small offset).
//! - A ball seen last on a robot's front, moving with it, and then not seen is taken to be in
//!   that robot's dribbler, hidden by its body or its cover (a real camera loses it there):
//!   the world holds it at the robot's front, wherever the robot goes, for up to
//!   [`HELD_HIDDEN_MAX_S`]. When it is seen again away from the front, the robot kicked it (or
//!   lost it): a kick from the front, whatever the time since it was seen, with our command's
//!   speed when we kicked.
//! - A new track (the first, or after the ball was lost or jumped) starts only where a
//!   candidate is seen twice, at two instants: a ghost ball seen in one frame takes nothing.
//! - Chips: a detection with a height above [`AIRBORNE_Z`] (SSL-Vision's z, when its ball
//!   model reports one) marks the ball as flying: it is then predicted with a constant
//!   horizontal velocity until it is seen on the ground again, and rolls from there.
//!   Detecting a chip from the parallax of an apparently flat track (a parabola fit) would
//!   need the camera positions, which the estimator is not given; not done.

use domain::ball::{BallModel, BallPhase};
use domain::game::Color;
use domain::geometry::rotate;
use domain::rules::BALL_RADIUS;
use domain::vision::BallDetection;
use domain::{BallState, Vec2, ROBOT};
use stack_config::EstimatorConfig;

/// A ball not seen for this long is searched anew among all candidates, unless a detection
/// fits the prediction.
const BALL_REACQUIRE_S: f64 = 0.1;
/// Velocity uncertainty of a ball newly seen (m/s, one sigma).
const INITIAL_VELOCITY_STD: f64 = 5.0;
/// A detection this many standard deviations (squared, 2D) from the prediction is a velocity
/// change, if it also means a speed jump of at least [`KICK_SPEED_JUMP`]: 5 sigma, and 3.5
/// sigma within [`KICK_ROBOT_DISTANCE`] of a robot, where kicks happen (a false alarm there is
/// withdrawn by the next detection, see [`REVERT_MAHALANOBIS_SQ`]).
const KICK_MAHALANOBIS_SQ: f64 = 25.0;
const KICK_MAHALANOBIS_SQ_NEAR_ROBOT: f64 = 12.0;
/// Speed jump (m/s) that a large innovation must imply to count as a kick away from robots,
/// and close to a robot (where kicks and deflections happen).
const KICK_SPEED_JUMP: f64 = 1.0;
const KICK_SPEED_JUMP_NEAR_ROBOT: f64 = 0.5;
/// A jump implying a speed above this (m/s: the 6.5 m/s kick limit plus a fast robot) is no
/// kick but a ball placed elsewhere (or another ball): the track starts over there.
const MAX_BALL_SPEED: f64 = 12.0;
/// A kick happened within this distance (m) of a robot's centre: its kicker.
pub const KICK_ROBOT_DISTANCE: f64 = 0.25;
/// After a kick: velocity uncertainty (m/s) and position uncertainty (m) of the new filter.
const KICK_VELOCITY_STD: f64 = 3.0;
const KICK_POSITION_STD: f64 = 0.05;
/// A detection this close (squared Mahalanobis) to the state before a kick means there was no
/// kick: 3 sigma, below the 3.5 or 5 sigma that detected it (the ball moves on after a kick).
const REVERT_MAHALANOBIS_SQ: f64 = 9.0;
/// A kick is confirmed after this many instants with updates (the kick's own included) if it changed the velocity by at least
/// [`CONFIRM_SPEED_CHANGE`] (m/s).
const CONFIRM_UPDATES: u32 = 3;
const CONFIRM_SPEED_CHANGE: f64 = 0.4;
/// The kick speed is estimated during this long after the kick, then kept.
const KICK_SPEED_WINDOW_S: f64 = 0.25;
/// Velocity uncertainty (m/s) after a kick whose speed our command gave: this plus a tenth of
/// the speed (kickers are calibrated to a few per cent; the direction is the robot's heading).
const COMMANDED_KICK_VELOCITY_STD: f64 = 0.2;
/// The first displacement must lie within this angle (rad) of the kicker's heading for its
/// command to be believed.
const COMMANDED_KICK_ANGLE: f64 = 0.5;
/// A ball detected higher than this (m) flies.
pub const AIRBORNE_Z: f64 = 0.05;
/// A sighting is confirmed by a detection within this (m) of it, plus as far as the fastest ball
/// gets in the time between, at most this long (s) later.
const SIGHTING_RADIUS: f64 = 0.05;
const SIGHTING_MAX_AGE_S: f64 = 0.1;
/// A ball unseen for longer than this (s: three frame periods at 60 Hz, so not after a frame
/// or two missed) after sitting on a robot's front is taken to be in its dribbler, for at most
/// [`HELD_HIDDEN_MAX_S`].
const HIDDEN_S: f64 = 0.05;
pub const HELD_HIDDEN_MAX_S: f64 = 3.0;
/// A ball whose way ran onto a robot's front is held once unseen for longer than this many
/// camera periods (a frame missed, and a little).
const CAUGHT_FRAME_PERIODS: f64 = 1.2;
/// On a robot's front: its centre this far (m) before the front plate up to this far beyond the
/// touching distance, within the plate's width and this margin, and moving with the robot
/// within this speed (m/s).
const FRONT_BEHIND: f64 = 0.01;
const FRONT_BEYOND: f64 = 0.03;
const FRONT_MARGIN: f64 = 0.01;
const FRONT_RELATIVE_SPEED: f64 = 1.0;
/// An unseen ball is collected by a front that comes this close (m) to touching it ...
const COLLECT_REACH: f64 = 0.01;
/// ... at one of this many points of its way between two updates (a 6.5 m/s ball moves 11 cm
/// a frame; the front's zone is 11 cm deep).
const COLLECT_STEPS: usize = 8;
/// A ball seen again within this (m) of where the dribbler holds it is still there.
const FRONT_TOLERANCE: f64 = 0.05;
/// Position uncertainty (m) of a ball in a dribbler, and its velocity's (m/s).
const HELD_POSITION_STD: f64 = 0.01;
const HELD_VELOCITY_STD: f64 = 0.3;
/// Variances are kept at least this large.
const MIN_VARIANCE: f64 = 1e-12;

/// Position and velocity with one 2x2 covariance (position, velocity) shared by both axes:
/// the process and measurement noises are isotropic and the axes start uncorrelated, so the
/// 4x4 covariance of a (x, y, vx, vy) filter stays block-diagonal with two equal blocks.
#[derive(Debug, Clone, Copy, PartialEq)]
struct BallFilter {
    pos: Vec2,
    vel: Vec2,
    /// (position variance, position-velocity covariance, velocity variance) per axis.
    p: [f64; 3],
}

impl BallFilter {
    fn new(pos: Vec2, vel: Vec2, position_std: f64, velocity_std: f64) -> BallFilter {
        BallFilter {
            pos,
            vel,
            p: [
                (position_std * position_std).max(MIN_VARIANCE),
                0.0,
                (velocity_std * velocity_std).max(MIN_VARIANCE),
            ],
        }
    }

    /// Moves the ball `dt` seconds on with the model (or straight on when flying); the
    /// covariance grows as for a constant-velocity model with white acceleration noise.
    fn predict(&mut self, dt: f64, motion: Motion, model: &BallModel, accel_noise: f64) {
        if !(dt > 0.0 && dt.is_finite()) {
            return;
        }
        (self.pos, self.vel) = motion.predict(model, self.pos, self.vel, dt);
        let [pp, pv, vv] = self.p;
        let q = accel_noise * accel_noise;
        let (dt2, dt3, dt4) = (dt * dt, dt * dt * dt, dt * dt * dt * dt);
        self.p = [
            pp + 2.0 * dt * pv + dt2 * vv + 0.25 * dt4 * q,
            pv + dt * vv + 0.5 * dt3 * q,
            vv + dt2 * q,
        ];
    }

    fn innovation_variance(&self, noise: f64) -> f64 {
        self.p[0] + (noise * noise).max(MIN_VARIANCE)
    }

    /// Squared Mahalanobis distance of a detection (2 degrees of freedom).
    fn mahalanobis_sq(&self, measured: Vec2, noise: f64) -> f64 {
        (measured - self.pos).norm_squared() / self.innovation_variance(noise)
    }

    fn update(&mut self, measured: Vec2, noise: f64) {
        let s = self.innovation_variance(noise);
        let [pp, pv, vv] = self.p;
        let (k_pos, k_vel) = (pp / s, pv / s);
        let residual = measured - self.pos;
        self.pos += residual * k_pos;
        self.vel += residual * k_vel;
        self.p = [
            (pp * (1.0 - k_pos)).max(MIN_VARIANCE),
            pv * (1.0 - k_pos),
            (vv - k_vel * pv).max(MIN_VARIANCE),
        ];
    }
}

/// How the ball moves: on the ground in a phase of the two-phase model, or in the air.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Motion {
    Ground(BallPhase),
    Flying,
}

impl Motion {
    fn predict(self, model: &BallModel, pos: Vec2, vel: Vec2, dt: f64) -> (Vec2, Vec2) {
        match self {
            Motion::Ground(phase) => model.predict(pos, vel, phase, dt),
            Motion::Flying => (pos + vel * dt, vel),
        }
    }

    /// The phase once the ball moves at `speed`: a sliding ball rolls from k * v0 on.
    fn at_speed(self, speed: f64, model: &BallModel) -> Motion {
        match self {
            Motion::Ground(BallPhase::Sliding { kick_speed })
                if kick_speed > 0.0 && speed <= model.switch_ratio() * kick_speed + 1e-9 =>
            {
                Motion::Ground(BallPhase::Rolling)
            }
            other => other,
        }
    }

    /// The phase as the world reports it (a flying ball has no ground phase: `None`).
    fn phase(self) -> Option<BallPhase> {
        match self {
            Motion::Ground(phase) => Some(phase),
            Motion::Flying => None,
        }
    }
}

/// The robot whose front reaches the unseen ball at `pos` at capture time `t` (the ball between
/// its centre and touching the front plate, within the plate's width), and where on the front
/// the ball then sits.
fn collected(pos: Vec2, t: f64, robots: &impl Robots) -> Option<AtFront> {
    let (color, id) = robots.nearest(pos)?;
    let pose = robots.pose(color, id, t)?;
    let local = pose.to_local(pos);
    let touching = ROBOT.front_distance + BALL_RADIUS;
    let half_width = ROBOT.front_half_width() + FRONT_MARGIN;
    let reached = (0.0..=touching + COLLECT_REACH).contains(&local.x) && local.y.abs() <= half_width;
    reached.then_some(AtFront {
        color,
        id,
        local: Vec2::new(touching, local.y.clamp(-half_width, half_width)),
        caught_after: None,
    })
}

/// `collected` at the first of `COLLECT_STEPS` points along the straight way from `from` to
/// `to` (where the unseen ball was at the last update, and is predicted now) that a front
/// reaches coming from ahead of it (a ball running into a robot's back or side is not on its
/// front), held once unseen for `caught_after` (s).
fn collected_on_way(from: Vec2, to: Vec2, t: f64, robots: &impl Robots, caught_after: f64) -> Option<AtFront> {
    let touching = ROBOT.front_distance + BALL_RADIUS;
    let from_ahead = |front: &AtFront| {
        robots
            .pose(front.color, front.id, t)
            .is_some_and(|pose| pose.to_local(from).x > touching)
    };
    (1..=COLLECT_STEPS)
        .filter_map(|k| collected(from + (to - from) * (k as f64 / COLLECT_STEPS as f64), t, robots))
        .find(from_ahead)
        .map(|front| AtFront {
            caught_after: Some(caught_after),
            ..front
        })
}

/// A detected kick, in capture time and vision coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KickEvent {
    /// Estimated instant of the kick (capture clock, s).
    pub time: f64,
    /// Capture time of the frame in which it was detected.
    pub detected: f64,
    /// Where the ball was before the kick.
    pub origin: Vec2,
    /// Estimated kick speed v0 (m/s).
    pub speed: f64,
    /// Whether the ball left the ground (seen above [`AIRBORNE_Z`]).
    pub chip: bool,
    /// The nearest robot within [`KICK_ROBOT_DISTANCE`] of the origin.
    pub robot: Option<(Color, u8)>,
    /// Confirmed (the velocity really changed) or still tentative.
    pub confirmed: bool,
}

/// What fusing ball detections needs besides them.
#[derive(Debug, Clone, Copy)]
pub struct BallFusion<'a> {
    pub cfg: &'a EstimatorConfig,
    pub model: &'a BallModel,
    /// Detections closer in time than this (s) are of one capture instant.
    pub same_instant: f64,
}

/// The robot next to a kick, as the estimator knows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NearRobot {
    pub color: Color,
    pub id: u8,
    /// Orientation (rad, vision coordinates).
    pub heading: f64,
    /// For our robots, the kick our commands asked for then: (flat speed, chip speed), m/s.
    pub commanded_kick: Option<(f64, f64)>,
}

/// A robot's pose and velocity predicted to a capture time (vision coordinates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotPose {
    pub pos: Vec2,
    pub orientation: f64,
    pub vel: Vec2,
}

impl RobotPose {
    fn to_local(self, p: Vec2) -> Vec2 {
        rotate(p - self.pos, -self.orientation)
    }

    fn to_field(self, local: Vec2) -> Vec2 {
        self.pos + rotate(local, self.orientation)
    }
}

/// What the ball track asks about the robots.
pub trait Robots {
    /// The robot nearest to `p` within [`KICK_ROBOT_DISTANCE`].
    fn nearest(&self, p: Vec2) -> Option<(Color, u8)>;
    /// ... with the kick commanded to it since the capture time `since` if it is ours.
    fn near(&self, p: Vec2, since: f64) -> Option<NearRobot>;
    /// Where robot `id` of `color` is at capture time `t`, if tracked.
    fn pose(&self, color: Color, id: u8, t: f64) -> Option<RobotPose>;
}

/// A ball candidate seen once, and when.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sighting {
    pos: Vec2,
    t: f64,
}

/// The ball last seen on a robot's front, where its dribbler holds it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AtFront {
    color: Color,
    id: u8,
    /// The ball's centre in the robot's frame (x forward).
    local: Vec2,
    /// Unseen, its way ran onto the front (`collected_on_way`): held once unseen this long
    /// (s), not only after `HIDDEN_S` (by then a caught pass was coasted through the robot).
    caught_after: Option<f64>,
}

/// The track as it was before a velocity change, kept until the change is confirmed.
#[derive(Debug, Clone, Copy)]
struct BeforeKick {
    filter: BallFilter,
    motion: Motion,
    kick: Option<KickEvent>,
    updates_since: u32,
}

/// The ball: one track, fed by the candidates near its prediction.
#[derive(Debug, Clone, Default)]
pub struct BallTrack {
    filter: Option<BallFilter>,
    motion: Option<Motion>,
    t: f64,
    last_seen: f64,
    z: f64,
    kick: Option<KickEvent>,
    before_kick: Option<BeforeKick>,
    /// Where the ball was on a robot's front when last seen, if it was.
    at_front: Option<AtFront>,
    /// A candidate seen once while there is no track to follow, waiting to be seen again.
    sighting: Option<Sighting>,
    /// Kicks confirmed since start.
    pub kicks: u64,
}

impl BallTrack {
    /// Fuses the ball detections of capture instant `t`; returns how many were rejected.
    /// Detections older than the track's state are left out (it has been fused past them); a
    /// detection within `same_instant` of the previous one is fused but never taken for a kick:
    /// cameras of one instant see the ball a few milliseconds apart, and offset by their seam.
    pub fn update<'a>(
        &mut self,
        t: f64,
        candidates: impl Iterator<Item = &'a BallDetection> + Clone,
        fusion: &BallFusion,
        robots: &impl Robots,
    ) -> u64 {
        let BallFusion {
            cfg,
            model,
            same_instant,
        } = *fusion;
        let noise = cfg.position_noise_m;
        let Some(mut filter) = self.filter else {
            let rejected = self.acquire(t, candidates, noise, same_instant);
            self.at_front = self.on_front(t, robots);
            return rejected;
        };
        if t < self.t {
            return 0;
        }
        let new_instant = t - self.last_seen >= same_instant;
        let mut motion = self.motion.unwrap_or(Motion::Ground(BallPhase::Rolling));
        let predicted_from = filter.pos;
        if t > self.t {
            filter.predict(t - self.t, motion, model, cfg.ball_accel_noise);
            if let Some(before) = &mut self.before_kick {
                before
                    .filter
                    .predict(t - self.t, before.motion, model, cfg.ball_accel_noise);
            }
            motion = motion.at_speed(filter.vel.norm(), model);
        }
        // Hidden in a dribbler since: the ball is where the robot's front is now.
        let held = self
            .hidden_at(t)
            .and_then(|at| Some((at, robots.pose(at.color, at.id, t)?)));
        if let Some((at, pose)) = held {
            filter = BallFilter::new(pose.to_field(at.local), pose.vel, HELD_POSITION_STD, HELD_VELOCITY_STD);
            motion = Motion::Ground(BallPhase::Rolling);
            self.before_kick = None;
        }
        let nearest = candidates.clone().min_by(|a, b| {
            (a.pos - filter.pos)
                .norm_squared()
                .total_cmp(&(b.pos - filter.pos).norm_squared())
        });
        // Not seen in this update: a ball whose way since the last one ran onto a robot's
        // front from ahead of it is caught there (a pass caught at a few m/s is past the
        // front plate by the time it counts as hidden, and was coasted on through the
        // receiver, which chased it and lost the ball it held).
        let seen = nearest.is_some_and(|n| (n.pos - filter.pos).norm() <= cfg.gate_m);
        if !seen && self.at_front.is_none() {
            let caught_after = CAUGHT_FRAME_PERIODS * 2.0 * same_instant;
            self.at_front = collected_on_way(predicted_from, filter.pos, t, robots, caught_after);
        }
        let Some(nearest) = nearest else { return 0 };
        if (nearest.pos - filter.pos).norm() > cfg.gate_m {
            if t - self.last_seen > BALL_REACQUIRE_S {
                return self.acquire(t, candidates, noise, same_instant);
            }
            // Keep the prediction: nothing here is our ball.
            self.filter = Some(filter);
            self.motion = Some(motion);
            self.t = t.max(self.t);
            return candidates.count() as u64;
        }

        // A detection that fits the state before a supposed kick: there was none.
        if let Some(before) = self.before_kick {
            if before.filter.mahalanobis_sq(nearest.pos, noise) < REVERT_MAHALANOBIS_SQ {
                filter = before.filter;
                motion = before.motion;
                self.kick = before.kick;
                self.before_kick = None;
            }
        }

        // A velocity change: far beyond the expected innovation, and a real speed jump.
        let since_seen = (t - self.last_seen).max(1e-3);
        let residual = (nearest.pos - filter.pos).norm();
        // Where the ball was last seen, or where the dribbler held it.
        let origin = match held {
            Some(_) => filter.pos,
            None => self.filter.map_or(Vec2::zeros(), |f| f.pos),
        };
        let near = robots.near(origin, self.last_seen);
        let (gate, jump) = if near.is_some() {
            (KICK_MAHALANOBIS_SQ_NEAR_ROBOT, KICK_SPEED_JUMP_NEAR_ROBOT)
        } else {
            (KICK_MAHALANOBIS_SQ, KICK_SPEED_JUMP)
        };
        // Out of a dribbler, the ball left at some moment while hidden: no speed to judge by.
        let kicked = match held {
            Some(_) => new_instant && residual > FRONT_TOLERANCE,
            None => new_instant && filter.mahalanobis_sq(nearest.pos, noise) > gate && residual / since_seen > jump,
        };
        // Too fast for a kick: the ball was placed elsewhere, or it is another ball. Where it
        // is seen again (the sighting the jump left), the track starts over.
        let too_fast = (nearest.pos - origin).norm() / since_seen > MAX_BALL_SPEED;
        if kicked && (too_fast || self.sighted_again(t, nearest.pos, same_instant)) {
            return self.acquire(t, std::iter::once(nearest), noise, same_instant);
        }
        if kicked {
            self.before_kick = Some(BeforeKick {
                filter,
                motion,
                kick: self.kick,
                updates_since: 0,
            });
            let moved = nearest.pos - origin;
            let commanded = near.and_then(|n| Some((n.heading, n.commanded_kick?)));
            let chip = commanded.is_some_and(|(_, (_, chip))| chip > 0.0);
            // Our own flat kick: its speed and the kicker's heading, if the ball went that way.
            let believed = commanded.filter(|&(heading, (speed, _))| {
                let along = Vec2::new(heading.cos(), heading.sin()).dot(&moved);
                speed > 0.0 && !chip && along > moved.norm() * COMMANDED_KICK_ANGLE.cos()
            });
            let (guess, std, kick_speed) = match believed {
                Some((heading, (speed, _))) => (
                    Vec2::new(heading.cos(), heading.sin()) * speed,
                    COMMANDED_KICK_VELOCITY_STD + 0.1 * speed,
                    speed,
                ),
                None => (moved / since_seen, KICK_VELOCITY_STD, f64::NAN),
            };
            filter = BallFilter::new(nearest.pos, guess, KICK_POSITION_STD, std);
            motion = Motion::Ground(BallPhase::Sliding { kick_speed });
            self.kick = Some(KickEvent {
                time: self.last_seen + 0.5 * since_seen,
                detected: t,
                origin,
                speed: guess.norm(),
                chip,
                robot: near.map(|n| (n.color, n.id)),
                confirmed: false,
            });
        }

        let mut rejected = 0;
        let mut z = f64::NEG_INFINITY;
        let predicted = filter.pos;
        for c in candidates {
            if (c.pos - predicted).norm() <= cfg.gate_m {
                filter.update(c.pos, noise);
                z = z.max(c.z);
            } else {
                rejected += 1;
            }
        }
        self.z = z.max(0.0);
        self.last_seen = t;
        self.t = t;

        // Flying while seen above the ground; rolling once it is down again.
        let flying = self.z > AIRBORNE_Z;
        motion = match (motion, flying) {
            (_, true) => {
                if let Some(kick) = &mut self.kick {
                    kick.chip |= t - kick.detected < KICK_SPEED_WINDOW_S;
                }
                Motion::Flying
            }
            (Motion::Flying, false) => Motion::Ground(BallPhase::Rolling),
            (ground, false) => ground,
        };
        if let Some(before) = self.before_kick.as_mut().filter(|_| new_instant) {
            before.updates_since += 1;
        }
        motion = self.follow_kick(t, &filter, motion, model);
        self.filter = Some(filter);
        self.motion = Some(motion.at_speed(filter.vel.norm(), model));
        self.at_front = self.on_front(t, robots);
        rejected
    }

    /// Where the ball is on the front of the robot nearest to it, if it sits there.
    fn on_front(&self, t: f64, robots: &impl Robots) -> Option<AtFront> {
        let filter = self.filter.as_ref()?;
        if self.z > AIRBORNE_Z {
            return None;
        }
        let (color, id) = robots.nearest(filter.pos)?;
        let pose = robots.pose(color, id, t)?;
        let local = pose.to_local(filter.pos);
        let touching = ROBOT.front_distance + BALL_RADIUS;
        let on_front = (ROBOT.front_distance - FRONT_BEHIND..=touching + FRONT_BEYOND).contains(&local.x)
            && local.y.abs() <= ROBOT.front_half_width() + FRONT_MARGIN
            && (filter.vel - pose.vel).norm() < FRONT_RELATIVE_SPEED;
        on_front.then_some(AtFront {
            color,
            id,
            local,
            caught_after: None,
        })
    }

    /// The robot whose front the ball lies on at `t`: seen there last, or hidden in its
    /// dribbler since.
    pub fn on_front_of(&self, t: f64) -> Option<(Color, u8)> {
        let fresh = t - self.last_seen <= HELD_HIDDEN_MAX_S;
        fresh.then_some(self.at_front).flatten().map(|f| (f.color, f.id))
    }

    /// When the ball was last seen, if it is hidden in a dribbler at `t`.
    pub fn held_since(&self, t: f64) -> Option<f64> {
        self.hidden_at(t).map(|_| self.last_seen)
    }

    /// The robot whose dribbler holds the ball unseen at `t`, if any (the front it was seen on
    /// or one that drove onto it).
    fn hidden_at(&self, t: f64) -> Option<AtFront> {
        let unseen = t - self.last_seen;
        let front = self.at_front?;
        let hidden = unseen > HIDDEN_S || front.caught_after.is_some_and(|after| unseen > after);
        (hidden && unseen <= HELD_HIDDEN_MAX_S).then_some(front)
    }

    /// Confirms or withdraws a kick, and estimates the kick speed.
    fn follow_kick(&mut self, t: f64, filter: &BallFilter, motion: Motion, model: &BallModel) -> Motion {
        let mut motion = motion;
        if let Some(before) = &mut self.before_kick {
            if before.updates_since >= CONFIRM_UPDATES {
                let before = *before;
                self.before_kick = None;
                if (filter.vel - before.filter.vel).norm() >= CONFIRM_SPEED_CHANGE {
                    if let Some(kick) = &mut self.kick {
                        kick.confirmed = true;
                    }
                    self.kicks += 1;
                } else {
                    // No real velocity change (a camera seam, an offset): the phase of before.
                    self.kick = before.kick;
                    return before.motion;
                }
            }
        }
        let Some(kick) = &mut self.kick else { return motion };
        // From the second update on the velocity means something: the distance d travelled
        // since the kick at the speed u now gives the time since the kick,
        // d = u tau + a tau^2 / 2, and v0 = u + a tau (sliding all along).
        let fresh = t > kick.detected && t - kick.detected <= KICK_SPEED_WINDOW_S;
        if let (true, Motion::Ground(BallPhase::Sliding { .. })) = (fresh, motion) {
            let speed = filter.vel.norm();
            let a = model.slide_deceleration();
            let d = (filter.pos - kick.origin).norm();
            let tau = ((speed * speed + 2.0 * a * d).sqrt() - speed) / a;
            let v0 = speed + a * tau;
            kick.time = t - tau;
            kick.speed = v0;
            motion = Motion::Ground(BallPhase::Sliding { kick_speed: v0 });
        }
        motion
    }

    /// Starts over where a candidate is seen a second time: at one seen near where a candidate
    /// was seen shortly before (at another instant), else the most confident one is kept as
    /// a sighting to wait for. So a ghost ball, seen once, never takes the track.
    fn acquire<'a>(
        &mut self,
        t: f64,
        candidates: impl Iterator<Item = &'a BallDetection> + Clone,
        noise: f64,
        same_instant: f64,
    ) -> u64 {
        let again = self.sighting.and_then(|s| {
            candidates
                .clone()
                .filter(|c| self.sighted_again(t, c.pos, same_instant))
                .min_by(|a, b| (a.pos - s.pos).norm().total_cmp(&(b.pos - s.pos).norm()))
        });
        let Some(best) = again else {
            if let Some(best) = candidates.max_by(|a, b| a.confidence.total_cmp(&b.confidence)) {
                self.sighting = Some(Sighting { pos: best.pos, t });
            }
            return 0;
        };
        self.sighting = None;
        self.filter = Some(BallFilter::new(best.pos, Vec2::zeros(), noise, INITIAL_VELOCITY_STD));
        self.motion = Some(if best.z > AIRBORNE_Z {
            Motion::Flying
        } else {
            Motion::Ground(BallPhase::Rolling)
        });
        self.t = t;
        self.last_seen = t;
        self.z = best.z.max(0.0);
        self.before_kick = None;
        self.at_front = None;
        0
    }

    /// Whether a detection at `pos` at `t` sees the waiting sighting again: at another instant,
    /// soon after, no farther than a ball can go.
    fn sighted_again(&self, t: f64, pos: Vec2, same_instant: f64) -> bool {
        self.sighting.is_some_and(|s| {
            let dt = t - s.t;
            (same_instant..=SIGHTING_MAX_AGE_S).contains(&dt)
                && (pos - s.pos).norm() <= SIGHTING_RADIUS + MAX_BALL_SPEED * dt
        })
    }

    /// The ball predicted to capture time `t` with its phase, if seen lately or hidden in a
    /// dribbler. The phase is `None` for a flying ball.
    pub fn state(
        &self,
        t: f64,
        drop_after: f64,
        model: &BallModel,
        robots: &impl Robots,
    ) -> Option<(BallState, Option<BallPhase>)> {
        let filter = self.filter.as_ref()?;
        if let Some(at) = self.hidden_at(t) {
            if let Some(pose) = robots.pose(at.color, at.id, t) {
                let ball = BallState {
                    pos: pose.to_field(at.local),
                    vel: pose.vel,
                    z: 0.0,
                    phase: BallPhase::Rolling,
                };
                return Some((ball, Some(BallPhase::Rolling)));
            }
        }
        if t - self.last_seen > drop_after {
            return None;
        }
        let motion = self.motion.unwrap_or(Motion::Ground(BallPhase::Rolling));
        let dt = (t - self.t).max(0.0);
        let (pos, vel) = motion.predict(model, filter.pos, filter.vel, dt);
        let phase = motion.at_speed(vel.norm(), model).phase();
        let ball = BallState {
            pos,
            vel,
            z: self.z,
            // A flying ball slides on landing; "just kicked" (no kick speed yet) is stated as
            // the current speed, which is what it means, so the world holds no NaN.
            phase: match phase {
                Some(BallPhase::Sliding { kick_speed }) if kick_speed > 0.0 => BallPhase::Sliding { kick_speed },
                Some(BallPhase::Rolling) => BallPhase::Rolling,
                _ => BallPhase::Sliding { kick_speed: vel.norm() },
            },
        };
        Some((ball, phase))
    }

    /// The newest kick detected (tentative ones included).
    pub fn last_kick(&self) -> Option<KickEvent> {
        self.kick
    }
}
