//! The estimator's logic: camera detections in, one filtered, fused, team-relative world per
//! capture instant out. Pure: time is passed in (stack seconds), nothing here does I/O.
//!
//! - Only frames that can be real are used (`cameras.rs`): camera ids beyond `cameras`, capture
//!   times that do not fit their camera's clock, and copies or the worse of two twins of a
//!   frame are rejected and counted ([`Counters`]). A camera is used once `confirm_frames`
//!   frames in a row fit its clock, and a vision restart (its clock went back) is believed once
//!   consistent over as many.
//! - Frames are grouped by capture instant, one frame of every camera (`instants.rs`): one world
//!   is published per instant, as soon as every camera waited for has reported it, or
//!   `camera_wait_ms` after its first frame, so a late or missing camera delays a world by a
//!   bounded time only. A frame arriving after its instant's world is fused without a second
//!   world: the next world holds it.
//! - Every robot and the ball have a Kalman filter; each camera's frame is fused at its own
//!   capture time, in time order, so overlapping cameras are several measurements of one
//!   robot even when they are skewed. Outliers are gated; tracks are added after a few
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
mod cameras;
mod commands;
mod instants;
/// The process adapter: iceoryx2, sockets and the stage loop around this library's logic.
pub mod process;
mod tracks;

use ball::{BallFusion, BallTrack, NearRobot, RobotPose, Robots};
use cameras::{Admission, Cameras, Limits};
use commands::CommandHistory;
use domain::ball::{BallModel, BallPhase};
use domain::game::{Color, TeamGame};
use domain::vision::CameraDetections;
use domain::{BallState, Field, GameState, RobotCommand, RobotState, Situation, Vec2, World};
use instants::{Before, Fusion, Instants};
use stack_config::EstimatorConfig;
use tracks::{Commanded, RobotTracks};

pub use cameras::Rejected;
pub use instants::Flush;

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

pub use domain::world::Kick;

/// What became of the camera frames since start.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counters {
    /// Frames fused (late ones included).
    pub accepted: u64,
    /// ... of which arrived after their instant's world: fused without a world of their own.
    pub late: u64,
    /// Frames rejected ([`Rejected`]), and frames taken out again when a conflicting twin came.
    pub rejected: u64,
    /// A camera's first frames, not used until its clock is confirmed (not junk).
    pub unconfirmed: u64,
    /// Capture instants closed: one world each.
    pub instants: u64,
    /// Vision restarts believed: the tracks started over.
    pub restarts: u64,
    /// Detections rejected by the gates.
    pub outliers: u64,
}

/// What the fused frames make: the tracks, and the newest capture fused.
#[derive(Debug, Clone)]
struct Tracks {
    blue: RobotTracks,
    yellow: RobotTracks,
    ball: BallTrack,
    outliers: u64,
    last_capture: f64,
}

impl Default for Tracks {
    fn default() -> Self {
        Tracks {
            blue: RobotTracks::default(),
            yellow: RobotTracks::default(),
            ball: BallTrack::default(),
            outliers: 0,
            last_capture: f64::NEG_INFINITY,
        }
    }
}

/// What fusing a frame needs from the estimator besides the tracks.
#[derive(Clone, Copy)]
struct Context<'a> {
    config: &'a EstimatorConfig,
    ball_model: &'a BallModel,
    frame_period: f64,
    us: Color,
    commands: &'a CommandHistory,
    command_model: &'a CommandModel,
    offset: Option<f64>,
}

pub struct Estimator {
    config: EstimatorConfig,
    frame_period: f64,
    us: Color,
    default_goal_on_negative_x: bool,
    field: Field,
    ball_model: BallModel,
    game: GameState,
    cameras: Cameras,
    instants: Instants<Tracks>,
    tracks: Tracks,
    /// Our robots' recent commands, and how they act.
    commands: CommandHistory,
    command_model: CommandModel,
    /// Stack time the newest frame fused was received at.
    last_received: f64,
    counters: Counters,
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
        let frame_period = 1.0 / team.frame_rate_hz;
        let limits = Limits {
            period: frame_period,
            cameras: config.cameras,
            lead: config.clock_lead_ms * 1e-3,
            lag: config.clock_lag_ms * 1e-3,
            confirm: config.confirm_frames,
            timeout: config.camera_timeout_ms * 1e-3,
        };
        // A configured ball model (a calibration) stands; else the geometry's, else defaults.
        let ball_model = config.ball_model.map_or(BallModel::default(), |m| BallModel {
            acc_slide: m.acc_slide,
            acc_roll: m.acc_roll,
            k_switch: m.k_switch,
        });
        Estimator {
            cameras: Cameras::new(limits),
            instants: Instants::new(frame_period, config.camera_wait_ms * 1e-3, config.cameras),
            config,
            frame_period,
            us: team.color,
            default_goal_on_negative_x: team.goal_on_negative_x,
            field: Field::default(),
            ball_model,
            game: GameState::default(),
            tracks: Tracks::default(),
            commands: CommandHistory::default(),
            command_model: CommandModel::default(),
            last_received: f64::NEG_INFINITY,
            counters: Counters::default(),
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

    /// The ball model in use (`estimator.ball_model` if set, else the geometry's, else the
    /// defaults).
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

    fn team_of(&self, color: Color) -> domain::Team {
        if color == self.us {
            domain::Team::Ours
        } else {
            domain::Team::Theirs
        }
    }

    /// The newest kick detected, team-relative, times on the stack clock.
    pub fn last_kick(&self) -> Option<Kick> {
        let k = self.tracks.ball.last_kick()?;
        let offset = self.instants.offset().unwrap_or(0.0);
        let mirrored = !self.our_goal_on_negative_x();
        Some(Kick {
            time: k.time + offset,
            detected: k.detected + offset,
            origin: mirror::point(k.origin, mirrored),
            speed: k.speed,
            robot: k.robot.map(|(color, id)| (self.team_of(color), id)),
            chip: k.chip,
            confirmed: k.confirmed,
        })
    }

    /// Kicks confirmed since start.
    pub fn kicks(&self) -> u64 {
        self.tracks.ball.kicks
    }

    /// What became of the camera frames since start.
    pub fn counters(&self) -> Counters {
        Counters {
            instants: self.counters.instants + self.instants.count,
            late: self.counters.late + self.instants.late,
            outliers: self.tracks.outliers,
            ..self.counters
        }
    }

    /// Stack time (s) at which the newest camera frame fused was received: the origin of the
    /// next world.
    pub fn newest_received(&self) -> f64 {
        self.last_received
    }

    /// The field and the vision system's ball model (used unless one is configured).
    pub fn set_geometry(&mut self, field: Field, model: Option<BallModel>) {
        self.field = field;
        if let Some(m) = model.filter(|_| self.config.ball_model.is_none()) {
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

    /// Adds one camera's frame, pushed at stack time `now`. A frame that cannot be real is
    /// rejected (and counted); an accepted one may close a capture instant, and then the caller
    /// publishes [`Estimator::world`] now.
    pub fn push(&mut self, frame: CameraDetections, now: f64) -> Result<Flush, Rejected> {
        let admission = self.cameras.admit(&frame, now).inspect_err(|e| match e {
            Rejected::Unconfirmed(_) => self.counters.unconfirmed += 1,
            _ => self.counters.rejected += 1,
        })?;
        let id = frame.camera_id;
        match admission {
            Admission::Next => {}
            Admission::Restart => {
                tracing::warn!(
                    camera = id,
                    t_capture = frame.t_capture,
                    "the vision clock went back: starting over"
                );
                self.counters.restarts += 1;
                self.restart();
            }
            Admission::Replaces => {
                // The newest was a truncated copy.
                self.counters.rejected += 1;
                self.take_clock(&frame);
                {
                    let (instants, mut fusion) = self.parts();
                    instants.replace(frame, &mut fusion);
                }
                return Ok(self.poll(now));
            }
            Admission::Twin => {
                // One of the two is junk (or another vision system's): rejected either way.
                self.counters.rejected += 1;
                if !self.twin_wins(&frame) {
                    return Err(Rejected::Conflict(id));
                }
                self.cameras.replace_newest(&frame);
                self.take_clock(&frame);
                {
                    let (instants, mut fusion) = self.parts();
                    instants.replace(frame, &mut fusion);
                }
                return Ok(self.poll(now));
            }
        }
        self.take_clock(&frame);
        let waited = self.cameras.waited(now);
        let (instants, mut fusion) = self.parts();
        Ok(instants.add(frame, now, waited, &mut fusion))
    }

    /// Closes the capture instant waiting for cameras if its wait is over at stack time `now`
    /// (or the cameras it waits for stopped reporting); call it at [`Flush::wait_until`].
    pub fn poll(&mut self, now: f64) -> Flush {
        let waited = self.cameras.waited(now);
        let (instants, mut fusion) = self.parts();
        instants.poll(now, waited, &mut fusion)
    }

    /// The world predicted to stack time `now` from the instants closed so far.
    pub fn world(&self, now: f64) -> World {
        self.predict_world(now)
    }

    /// Whether a capture instant is waiting for more cameras.
    pub fn pending(&self) -> bool {
        self.instants.pending()
    }

    /// An accepted frame's reception.
    fn take_clock(&mut self, frame: &CameraDetections) {
        self.counters.accepted += 1;
        self.last_received = self.last_received.max(frame.received);
    }

    /// Whether a frame of the same camera and instant as its newest lies closer than it to
    /// what the tracks predicted.
    fn twin_wins(&self, twin: &CameraDetections) -> bool {
        let Some(newest) = self.cameras.newest(twin.camera_id) else {
            return false;
        };
        let tracks = match self.instants.before(twin.camera_id) {
            Before::Open => &self.tracks,
            Before::Closed(before) => before,
            Before::Gone => return false,
        };
        let context = Context {
            config: &self.config,
            ball_model: &self.ball_model,
            frame_period: self.frame_period,
            us: self.us,
            commands: &self.commands,
            command_model: &self.command_model,
            offset: self.instants.offset(),
        };
        tracks.disagreement(twin, &context) < tracks.disagreement(newest, &context)
    }

    /// The instants, and the tracks with what fusing a frame into them needs.
    #[allow(clippy::type_complexity)]
    fn parts(
        &mut self,
    ) -> (
        &mut Instants<Tracks>,
        Fusion<'_, Tracks, impl FnMut(&mut Tracks, &CameraDetections) + '_>,
    ) {
        let context = Context {
            config: &self.config,
            ball_model: &self.ball_model,
            frame_period: self.frame_period,
            us: self.us,
            commands: &self.commands,
            command_model: &self.command_model,
            offset: self.instants.offset(),
        };
        let fusion = Fusion {
            state: &mut self.tracks,
            fuse: move |tracks: &mut Tracks, frame: &CameraDetections| tracks.fuse(frame, &context),
        };
        (&mut self.instants, fusion)
    }

    /// The vision clock went back: what was fused on the old one is gone.
    fn restart(&mut self) {
        self.counters.instants += self.instants.count;
        self.counters.late += self.instants.late;
        self.tracks = Tracks::default();
        self.instants = Instants::new(
            self.frame_period,
            self.config.camera_wait_ms * 1e-3,
            self.config.cameras,
        );
        self.commands.clear();
    }

    /// The ball kicked by one of ours (predicted to capture time `t`, vision coordinates) while
    /// the cameras cannot have shown it yet: a flat kick command began to act within
    /// `PENDING_KICK_WINDOW` before the newest capture or after it, and the resting ball lies
    /// on that robot's kicker, so the kick happened when the command acted. Without the
    /// prediction the world would show the ball at rest for a frame or two after every kick
    /// of ours. A kick that did not happen shows for at most the window: by then the cameras
    /// have seen the ball still. A ball hidden in the dribbler is kicked by a command that
    /// began to act any time since it was last seen: the cameras may not see it until it has
    /// left the robot's shadow.
    fn our_kick_ahead(&self, ball: BallState, t: f64, ours: &[RobotState]) -> Option<BallState> {
        let offset = self.instants.offset()?;
        let speed = ball.vel.norm();
        if ball.z > AIRBORNE_Z || speed.is_nan() || speed >= PENDING_KICK_BALL_SPEED {
            return None;
        }
        let pending_from = self.tracks.last_capture - PENDING_KICK_WINDOW;
        let from = self
            .tracks
            .ball
            .held_since(t)
            .map_or(pending_from, |seen| seen.min(pending_from));
        let window = (from, t);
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
        let capture_now = self.instants.offset().map_or(self.tracks.last_capture, |o| now - o);
        let horizon = (capture_now - self.tracks.last_capture).clamp(0.0, 0.2);
        self.tracks.last_capture + horizon
    }

    /// The newest state predicted to stack time `now`, team-relative.
    fn predict_world(&self, now: f64) -> World {
        let t = self.world_capture_time(now);
        let mirrored = !self.our_goal_on_negative_x();
        let drop_after = self.config.drop_after_ms * 1e-3;
        let (ours, theirs) = match self.us {
            Color::Blue => (&self.tracks.blue, &self.tracks.yellow),
            Color::Yellow => (&self.tracks.yellow, &self.tracks.blue),
        };
        let commanded = self.instants.offset().map(|offset| Commanded {
            history: &self.commands,
            model: &self.command_model,
            offset,
        });
        let our_robots: Vec<RobotState> = ours
            .states(t, drop_after, self.config.confirm_detections, commanded)
            .collect();
        let situation = Situation::from_referee(&self.game, self.us);
        let (our_gk, their_gk, our_score, their_score, our_max_robots) = match self.us {
            Color::Blue => (
                self.game.blue_goalkeeper,
                self.game.yellow_goalkeeper,
                self.game.blue_score,
                self.game.yellow_score,
                self.game.blue_max_robots,
            ),
            Color::Yellow => (
                self.game.yellow_goalkeeper,
                self.game.blue_goalkeeper,
                self.game.yellow_score,
                self.game.blue_score,
                self.game.yellow_max_robots,
            ),
        };
        let robots = self.tracks.robots(None, t);
        World {
            time: now,
            ball: self
                .tracks
                .ball
                .state(t, drop_after, &self.ball_model, &robots)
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
                our_max_robots,
                indirect_free_kick: matches!(self.game.command, domain::RefereeCommand::IndirectFree(_)),
            },
            field: self.field,
            ball_model: self.ball_model,
            stale: now - self.last_received > self.config.vision_timeout_ms * 1e-3,
            last_kick: self.last_kick(),
            possession: self
                .tracks
                .ball
                .on_front_of(t)
                .map(|(color, id)| (self.team_of(color), id)),
        }
    }
}

impl Tracks {
    /// How far a frame's detections lie from what the tracks predict at its capture time: the
    /// sum of squared distances (an orientation counts at the robot's rim), each at most the
    /// gate. Of two frames of one camera and instant, the real one lies closer.
    fn disagreement(&self, frame: &CameraDetections, context: &Context) -> f64 {
        let (t, cfg) = (frame.t_capture, context.config);
        let square = |d: f64| d.min(cfg.gate_m).powi(2);
        let mut sum = 0.0;
        for (tracks, detections) in [(&self.blue, &frame.blue), (&self.yellow, &frame.yellow)] {
            for d in detections {
                if let Some((pos, orientation)) = tracks.predicted(d.id, t) {
                    let turned = d
                        .orientation
                        .map_or(0.0, |o| domain::geometry::wrap_angle(o - orientation));
                    sum += square((d.pos - pos).norm()) + square(domain::ROBOT.radius * turned.abs());
                }
            }
        }
        let drop_after = cfg.drop_after_ms * 1e-3;
        let robots = self.robots(None, t);
        if let Some((ball, _)) = self.ball.state(t, drop_after, context.ball_model, &robots) {
            sum += frame
                .balls
                .iter()
                .map(|b| square((b.pos - ball.pos).norm()))
                .sum::<f64>();
        }
        sum
    }

    /// Fuses one camera frame at its capture time.
    fn fuse(&mut self, frame: &CameraDetections, context: &Context) {
        let t = frame.t_capture;
        let cfg = context.config;
        let mut outliers = self.blue.update(t, &frame.blue, cfg);
        outliers += self.yellow.update(t, &frame.yellow, cfg);
        // Field by field: the ball track is borrowed mutably beside them.
        let robots = TrackedRobots {
            blue: &self.blue,
            yellow: &self.yellow,
            context: Some(context),
            t,
        };
        let ball = BallFusion {
            cfg,
            model: context.ball_model,
            same_instant: 0.5 * context.frame_period,
        };
        outliers += self.ball.update(t, frame.balls.iter(), &ball, &robots);
        self.outliers += outliers;
        self.last_capture = self.last_capture.max(t);
    }
}

/// The robot tracks as the ball track sees them at capture time `t`, with our commands when
/// fusing.
struct TrackedRobots<'a> {
    blue: &'a RobotTracks,
    yellow: &'a RobotTracks,
    context: Option<&'a Context<'a>>,
    t: f64,
}

impl Tracks {
    /// The robot tracks as the ball track asks about them at capture time `t`.
    fn robots<'a>(&'a self, context: Option<&'a Context<'a>>, t: f64) -> TrackedRobots<'a> {
        TrackedRobots {
            blue: &self.blue,
            yellow: &self.yellow,
            context,
            t,
        }
    }
}

impl TrackedRobots<'_> {
    fn of(&self, color: Color) -> &RobotTracks {
        match color {
            Color::Blue => self.blue,
            Color::Yellow => self.yellow,
        }
    }
}

impl Robots for TrackedRobots<'_> {
    fn nearest(&self, p: Vec2) -> Option<(Color, u8)> {
        let b = self
            .blue
            .nearest(p, KICK_ROBOT_DISTANCE)
            .map(|(id, d)| (Color::Blue, id, d));
        let y = self
            .yellow
            .nearest(p, KICK_ROBOT_DISTANCE)
            .map(|(id, d)| (Color::Yellow, id, d));
        let (color, id, _) = match (b, y) {
            (Some(b), Some(y)) => Some(if b.2 <= y.2 { b } else { y }),
            (b, y) => b.or(y),
        }?;
        Some((color, id))
    }

    fn near(&self, p: Vec2, since: f64) -> Option<NearRobot> {
        let (color, id) = self.nearest(p)?;
        let commanded_kick = self
            .context
            .and_then(|context| match (color == context.us, context.offset) {
                (true, Some(offset)) => context
                    .commands
                    .kick(id, (since, self.t), offset, context.command_model),
                _ => None,
            });
        Some(NearRobot {
            color,
            id,
            heading: self.of(color).orientation(id)?,
            commanded_kick,
        })
    }

    fn pose(&self, color: Color, id: u8, t: f64) -> Option<RobotPose> {
        let tracks = self.of(color);
        let (pos, orientation) = tracks.predicted(id, t)?;
        Some(RobotPose {
            pos,
            orientation,
            vel: tracks.velocity(id)?,
        })
    }
}

#[cfg(test)]
mod instant_tests;
#[cfg(test)]
mod tests;
