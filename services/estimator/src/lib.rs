//! The estimator's logic: camera detections in, one filtered, fused, team-relative world per
//! capture instant out. Pure: time is passed in (stack seconds), nothing here does I/O.
//!
//! - Cameras are grouped by capture instant: a world is published as soon as every camera seen
//!   lately has reported that instant, or `camera_wait_ms` after the first one, whichever comes
//!   first, so a late or missing camera delays a world by a bounded time only.
//! - Every robot and the ball have a Kalman filter; detections of overlapping cameras are fused
//!   as several measurements of one instant. Outliers are gated; tracks are added after a few
//!   detections and dropped after a time unseen (hysteresis).
//! - The ball's filter predicts with the two-phase model in the ball's phase; kicks (sudden
//!   velocity changes) re-initialise it and give the kick speed that decides when a sliding
//!   ball rolls (`ball.rs`). [`Estimator::ball_phase`] gives the phase to predict the world's
//!   ball with, [`Estimator::last_kick`] the newest kick.
//! - The world is predicted to the publish time and mirrored so that we always attack +x. Our
//!   robots are predicted over the interval since their last detection with the commands
//!   already sent ([`Estimator::set_commands`], `commands.rs`), and a kick of ours is in the
//!   world from the moment its command acts, before a camera can show it.

mod ball;
mod commands;
/// The process adapter: iceoryx2, sockets and the stage loop around this library's logic.
pub mod process;
mod tracks;

use ball::{BallTrack, NearRobot};
use commands::CommandHistory;
use domain::ball::{BallModel, BallPhase};
use domain::game::{Color, TeamGame};
use domain::vision::CameraDetections;
use domain::{BallState, Field, GameState, RobotCommand, RobotState, Situation, Vec2, World};
use stack_config::EstimatorConfig;
use std::collections::BTreeMap;
use tracks::{Commanded, RobotTracks};

pub use ball::{AIRBORNE_Z, KICK_ROBOT_DISTANCE};

/// Our kicks are predicted before the cameras show them (`our_kick_ahead`) for commands that
/// began to act up to this long before the newest capture (s): the first frame after a kick
/// often shows too little motion for the filter to see it.
pub const PENDING_KICK_WINDOW: f64 = 0.025;
/// ... for a ball slower than this (m/s: one already moving is followed by the filter) ...
const PENDING_KICK_BALL_SPEED: f64 = 0.5;
/// ... lying on the kicker: ahead of the robot's centre between the first two (m), at most the
/// third to the side (the front is 0.075 m out, the ball's radius 0.0215 m, the kicker reaches
/// a few cm).
const KICKER_ZONE: (f64, f64, f64) = (0.07, 0.14, 0.05);
pub use commands::CommandModel;
pub use tracks::mirror;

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
    pub robot: Option<(domain::Team, u8)>,
    /// A chip: our command asked for one, or the ball was seen in the air after the kick.
    pub chip: bool,
    /// The velocity change was confirmed by the following frames (else still tentative).
    pub confirmed: bool,
}

/// Detections of one capture instant, collected across cameras.
#[derive(Debug, Clone)]
struct Batch {
    t_capture: f64,
    first_received: f64,
    cameras: Vec<u32>,
    frames: Vec<CameraDetections>,
}

/// What to do after a camera frame was added.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Flush {
    /// The capture instant is complete: publish [`Estimator::world`] now.
    Now,
    /// Wait for the other cameras until this stack time (s) at the latest.
    At(f64),
    /// The frame began a new capture instant and so closed the previous one, which is now
    /// integrated: publish [`Estimator::current_world`] now, then wait for the new instant's
    /// other cameras until this time (s).
    Closed { wait_until: f64 },
}

pub struct Estimator {
    config: EstimatorConfig,
    frame_period: f64,
    us: Color,
    default_goal_on_negative_x: bool,
    field: Field,
    ball_model: BallModel,
    game: GameState,
    /// Camera id -> stack time it was last heard from.
    cameras: BTreeMap<u32, f64>,
    batch: Option<Batch>,
    /// Stack time minus capture time, smallest seen: maps capture instants onto the stack clock.
    clock_offset: Option<f64>,
    blue: RobotTracks,
    yellow: RobotTracks,
    ball: BallTrack,
    /// Our robots' recent commands, and how they act.
    commands: CommandHistory,
    command_model: CommandModel,
    last_capture: f64,
    last_received: f64,
    /// Detections rejected by the gate since start.
    pub outliers: u64,
}

/// Identity of the team the estimator works for.
#[derive(Debug, Clone, Copy)]
pub struct Team {
    pub color: Color,
    /// Until the referee says otherwise.
    pub goal_on_negative_x: bool,
    pub frame_rate_hz: f64,
}

impl Estimator {
    pub fn new(config: EstimatorConfig, team: Team) -> Estimator {
        Estimator {
            config,
            frame_period: 1.0 / team.frame_rate_hz,
            us: team.color,
            default_goal_on_negative_x: team.goal_on_negative_x,
            field: Field::default(),
            ball_model: BallModel::default(),
            game: GameState::default(),
            cameras: BTreeMap::new(),
            batch: None,
            clock_offset: None,
            blue: RobotTracks::default(),
            yellow: RobotTracks::default(),
            ball: BallTrack::default(),
            commands: CommandHistory::default(),
            command_model: CommandModel::default(),
            last_capture: f64::NEG_INFINITY,
            last_received: f64::NEG_INFINITY,
            outliers: 0,
        }
    }

    /// How our commands reach the robots (latencies, limits), for the latency compensation.
    pub fn set_command_model(&mut self, model: CommandModel) {
        self.command_model = model;
    }

    /// Velocity commands for our robots (robot-local: forward, left, angular) published at
    /// stack time `at` (s). Our robots are then predicted with them from their last detection
    /// to the world's time. Commands for robots we do not see are kept for when we do.
    pub fn set_commands(&mut self, commands: &[RobotCommand], at: f64) {
        self.commands.record(commands, at);
    }

    /// The ball model in use (from the geometry, else the defaults).
    pub fn ball_model(&self) -> &BallModel {
        &self.ball_model
    }

    /// The phase of the ball in the world predicted to `now` (as `world(now)` would publish
    /// it, our pending kick included), for `BallModel::predict(pos, vel, phase, dt)`; `None`
    /// without a ball. A flying ball (seen above the ground) is reported as sliding at its
    /// speed, which is what it does on landing.
    pub fn ball_phase(&self, now: f64) -> Option<BallPhase> {
        self.predict_world(now).ball.map(|b| b.phase)
    }

    /// The newest kick detected, team-relative, times on the stack clock.
    pub fn last_kick(&self) -> Option<Kick> {
        let k = self.ball.last_kick()?;
        let offset = self.clock_offset.unwrap_or(0.0);
        let mirrored = !self.our_goal_on_negative_x();
        Some(Kick {
            time: k.time + offset,
            detected: k.detected + offset,
            origin: mirror::point(k.origin, mirrored),
            speed: k.speed,
            robot: k.robot.map(|(color, id)| {
                let team = if color == self.us {
                    domain::Team::Ours
                } else {
                    domain::Team::Theirs
                };
                (team, id)
            }),
            chip: k.chip,
            confirmed: k.confirmed,
        })
    }

    /// Kicks confirmed since start.
    pub fn kicks(&self) -> u64 {
        self.ball.kicks
    }

    pub fn set_geometry(&mut self, field: Field, model: Option<BallModel>) {
        self.field = field;
        if let Some(m) = model {
            self.ball_model = m;
        }
    }

    pub fn set_game_state(&mut self, game: GameState) {
        self.game = game;
    }

    /// Whether our goal is at negative x in vision coordinates.
    pub fn our_goal_on_negative_x(&self) -> bool {
        match self.game.blue_on_positive_half {
            // The flag names the half of the blue goal.
            Some(blue_goal_positive) => (self.us == Color::Blue) != blue_goal_positive,
            None => self.default_goal_on_negative_x,
        }
    }

    pub fn color(&self) -> Color {
        self.us
    }

    /// Adds one camera's frame received at stack time `now`. A frame of a new capture instant
    /// first completes the pending one: then `Flush::Now` is returned and the caller publishes
    /// before adding more.
    pub fn push(&mut self, frame: CameraDetections, now: f64) -> Flush {
        if frame.t_capture <= self.last_capture - 1.0 {
            // The vision system restarted (its clock went back): start over.
            self.reset_clock();
        }
        self.cameras.insert(frame.camera_id, now);
        let offset = frame.received - frame.t_capture;
        self.clock_offset = Some(self.clock_offset.map_or(offset, |o: f64| o.min(offset) + 1e-5));
        let same_instant = |b: &Batch| {
            (frame.t_capture - b.t_capture).abs() < 0.5 * self.frame_period && !b.cameras.contains(&frame.camera_id)
        };
        match &mut self.batch {
            Some(b) if same_instant(b) => {
                b.cameras.push(frame.camera_id);
                b.frames.push(frame);
            }
            Some(_) => {
                // Keep the new frame aside by processing the old batch first.
                let old = self.batch.take();
                self.batch = Some(Batch {
                    t_capture: frame.t_capture,
                    first_received: now,
                    cameras: vec![frame.camera_id],
                    frames: vec![frame],
                });
                if let Some(old) = old {
                    self.integrate(old);
                }
                return match self.flush_state(now) {
                    Flush::At(wait_until) => Flush::Closed { wait_until },
                    // A single known camera completes the new instant at once.
                    _ => Flush::Now,
                };
            }
            None => {
                self.batch = Some(Batch {
                    t_capture: frame.t_capture,
                    first_received: now,
                    cameras: vec![frame.camera_id],
                    frames: vec![frame],
                });
            }
        }
        self.flush_state(now)
    }

    fn flush_state(&self, now: f64) -> Flush {
        let Some(b) = &self.batch else { return Flush::Now };
        let timeout = self.config.camera_timeout_ms * 1e-3;
        let all_reported = self
            .cameras
            .iter()
            .filter(|(_, &seen)| now - seen < timeout)
            .all(|(id, _)| b.cameras.contains(id));
        if all_reported {
            Flush::Now
        } else {
            Flush::At(b.first_received + self.config.camera_wait_ms * 1e-3)
        }
    }

    /// Integrates the pending capture instant, if any, and returns the world predicted to `now`.
    pub fn world(&mut self, now: f64) -> World {
        if let Some(b) = self.batch.take() {
            self.integrate(b);
        }
        self.predict_world(now)
    }

    /// The world predicted to `now` from the instants integrated so far, leaving a pending
    /// instant waiting for its other cameras.
    pub fn current_world(&self, now: f64) -> World {
        self.predict_world(now)
    }

    /// Whether a capture instant is waiting for more cameras.
    pub fn pending(&self) -> bool {
        self.batch.is_some()
    }

    fn reset_clock(&mut self) {
        self.clock_offset = None;
        self.last_capture = f64::NEG_INFINITY;
        self.batch = None;
        self.blue = RobotTracks::default();
        self.yellow = RobotTracks::default();
        self.ball = BallTrack::default();
        self.commands.clear();
    }

    fn integrate(&mut self, batch: Batch) {
        let t = batch.t_capture;
        let cfg = &self.config;
        let mut outliers = 0;
        outliers += self
            .blue
            .update(t, batch.frames.iter().flat_map(|f| f.blue.iter()), cfg);
        outliers += self
            .yellow
            .update(t, batch.frames.iter().flat_map(|f| f.yellow.iter()), cfg);
        let (blue, yellow, us) = (&self.blue, &self.yellow, self.us);
        let (commands, command_model, offset) = (&self.commands, &self.command_model, self.clock_offset);
        let robot_near = |p: Vec2, since: f64| {
            let b = blue.nearest(p, KICK_ROBOT_DISTANCE).map(|(id, d)| (Color::Blue, id, d));
            let y = yellow
                .nearest(p, KICK_ROBOT_DISTANCE)
                .map(|(id, d)| (Color::Yellow, id, d));
            let (color, id, _) = match (b, y) {
                (Some(b), Some(y)) => Some(if b.2 <= y.2 { b } else { y }),
                (b, y) => b.or(y),
            }?;
            let tracks = if color == Color::Blue { blue } else { yellow };
            let commanded_kick = match (color == us, offset) {
                (true, Some(offset)) => commands.kick(id, (since, t), offset, command_model),
                _ => None,
            };
            Some(NearRobot {
                color,
                id,
                heading: tracks.orientation(id)?,
                commanded_kick,
            })
        };
        outliers += self.ball.update(
            t,
            batch.frames.iter().flat_map(|f| f.balls.iter()),
            cfg,
            &self.ball_model,
            robot_near,
        );
        self.outliers += outliers;
        self.last_capture = self.last_capture.max(t);
        self.last_received = self.last_received.max(
            batch
                .frames
                .iter()
                .map(|f| f.received)
                .fold(f64::NEG_INFINITY, f64::max),
        );
    }

    /// The ball kicked by one of ours (predicted to capture time `t`, vision coordinates) while
    /// the cameras cannot have shown it yet: a flat kick command began to act within
    /// `PENDING_KICK_WINDOW` before the newest capture or after it, and the resting ball lies
    /// on that robot's kicker, so the kick happened when the command acted. Without the
    /// prediction the world would show the ball at rest for a frame or two after every kick
    /// of ours. A kick that did not happen shows for at most the window: by then the cameras
    /// have seen the ball still.
    fn our_kick_ahead(&self, ball: BallState, t: f64, ours: &[RobotState]) -> Option<BallState> {
        let offset = self.clock_offset?;
        let speed = ball.vel.norm();
        if ball.z > AIRBORNE_Z || speed.is_nan() || speed >= PENDING_KICK_BALL_SPEED {
            return None;
        }
        let window = (self.last_capture - PENDING_KICK_WINDOW, t);
        ours.iter().find_map(|r| {
            let local = domain::geometry::rotate(ball.pos - r.pos, -r.orientation);
            let on_kicker = local.x >= KICKER_ZONE.0 && local.x <= KICKER_ZONE.1 && local.y.abs() <= KICKER_ZONE.2;
            if !on_kicker {
                return None;
            }
            let (acts, speed) = self.commands.kick_begun(r.id, window, offset, &self.command_model)?;
            let heading = domain::geometry::unit_from_angle(r.orientation);
            let phase = BallPhase::Sliding { kick_speed: speed };
            let (pos, vel) = self.ball_model.predict(ball.pos, heading * speed, phase, t - acts);
            Some(BallState {
                pos,
                vel,
                z: 0.0,
                phase,
            })
        })
    }

    /// The capture instant (vision clock, s) a world for stack time `now` holds at: `now` on
    /// the capture clock, no earlier than the newest capture and at most 0.2 s past it.
    pub fn world_capture_time(&self, now: f64) -> f64 {
        let capture_now = self.clock_offset.map_or(self.last_capture, |o| now - o);
        let horizon = (capture_now - self.last_capture).clamp(0.0, 0.2);
        self.last_capture + horizon
    }

    /// The newest state predicted to stack time `now`, team-relative.
    fn predict_world(&self, now: f64) -> World {
        let t = self.world_capture_time(now);
        let mirrored = !self.our_goal_on_negative_x();
        let drop_after = self.config.drop_after_ms * 1e-3;
        let (ours, theirs) = match self.us {
            Color::Blue => (&self.blue, &self.yellow),
            Color::Yellow => (&self.yellow, &self.blue),
        };
        let commanded = self.clock_offset.map(|offset| Commanded {
            history: &self.commands,
            model: &self.command_model,
            offset,
        });
        let our_robots: Vec<RobotState> = ours
            .states(t, drop_after, self.config.confirm_detections, commanded)
            .collect();
        let situation = Situation::from_referee(&self.game, self.us);
        let (our_gk, their_gk, our_score, their_score) = match self.us {
            Color::Blue => (
                self.game.blue_goalkeeper,
                self.game.yellow_goalkeeper,
                self.game.blue_score,
                self.game.yellow_score,
            ),
            Color::Yellow => (
                self.game.yellow_goalkeeper,
                self.game.blue_goalkeeper,
                self.game.yellow_score,
                self.game.blue_score,
            ),
        };
        World {
            time: now,
            ball: self
                .ball
                .state(t, drop_after, &self.ball_model)
                .map(|(b, _)| self.our_kick_ahead(b, t, &our_robots).unwrap_or(b))
                .map(|b| mirror::ball(b, mirrored)),
            ours: our_robots.iter().map(|r| mirror::robot(*r, mirrored)).collect(),
            theirs: theirs
                .states(t, drop_after, self.config.confirm_detections, None)
                .map(|r| mirror::robot(r, mirrored))
                .collect(),
            game: TeamGame {
                situation,
                command_counter: self.game.command_counter,
                our_score,
                their_score,
                our_goalkeeper: our_gk,
                their_goalkeeper: their_gk,
                designated_position: self.game.designated_position.map(|p| mirror::point(p, mirrored)),
            },
            field: self.field,
            ball_model: self.ball_model,
            stale: now - self.last_received > self.config.vision_timeout_ms * 1e-3,
        }
    }
}

#[cfg(test)]
mod tests;
