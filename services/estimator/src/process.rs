//! The estimator process: camera frames in, one world frame per capture instant out. It also
//! reads our own command frames, to predict our robots with the commands already sent.
//!
//! The runtime keeps the earliest wake-up asked for and cannot cancel one, so a timer may fire
//! for an instant that closed meanwhile: the library's `poll` decides, and publishes nothing
//! then.

use crate::{CommandModel, Estimator, Flush, Rejected, Team};
use domain::game::Color;
use domain::vision::CameraDetections;
use domain::{BallInPlay, RobotCommand};
use ipc_types::{
    CameraFrame, Checked, CommandFrame, GameStateFrame, GeometryFrame, StageId, StageState, StatusFrame, Topic,
    WorldFrame, WorldIdentity,
};
use runtime::{clock, Input, Output, Runtime, RuntimeError, Stage, Wait, Wake};
use stack_config::TeamColor;
use std::time::Duration;

pub fn main() -> std::process::ExitCode {
    runtime::main(StageId::Estimator, run)
}

#[derive(Debug, Clone, Copy)]
enum Source {
    Camera,
    Geometry,
    GameState,
    Commands,
}

fn run(rt: &Runtime) -> Result<(), RuntimeError> {
    let cfg = &rt.config;
    let team = Team {
        color: match cfg.stack.team_color {
            TeamColor::Blue => Color::Blue,
            TeamColor::Yellow => Color::Yellow,
        },
        goal_on_negative_x: cfg.stack.our_goal_on_negative_x,
        frame_rate_hz: cfg.stack.frame_rate_hz,
    };
    let cameras = rt.subscribe::<CameraFrame>(Topic::Camera)?;
    let geometry = rt.subscribe::<GeometryFrame>(Topic::Geometry)?;
    let game_state = rt.subscribe::<GameStateFrame>(Topic::GameState)?;
    let commands = rt.subscribe::<CommandFrame>(Topic::Commands)?;
    let vision_timeout = Duration::from_secs_f64(cfg.estimator.vision_timeout_ms * 1e-3);
    let mut estimator = Estimator::new(cfg.estimator.clone(), team);
    estimator.set_command_model(CommandModel::from(cfg));
    let mut stage = EstimatorStage {
        estimator,
        frame_period_ns: (1e9 / cfg.stack.frame_rate_hz) as u64,
        cameras: &cameras,
        geometry: &geometry,
        game_state: &game_state,
        commands: &commands,
        command_buffer: Vec::with_capacity(ipc_types::MAX_ROBOTS),
        world: rt.publish(Topic::World)?,
        ball_in_play: BallInPlay::default(),
        dropped: 0,
        vision_silent: false,
        last_latency_ns: 0,
    };
    let waits = [
        Wait::input(&cameras, Source::Camera).with_deadline(vision_timeout),
        Wait::input(&geometry, Source::Geometry),
        Wait::input(&game_state, Source::GameState),
        Wait::input(&commands, Source::Commands),
    ];
    rt.run(&waits, &mut stage)
}

struct EstimatorStage<'a> {
    estimator: Estimator,
    frame_period_ns: u64,
    cameras: &'a Input<CameraFrame>,
    geometry: &'a Input<GeometryFrame>,
    game_state: &'a Input<GameStateFrame>,
    commands: &'a Input<CommandFrame>,
    command_buffer: Vec<RobotCommand>,
    world: Output<WorldFrame>,
    /// Turns the referee's set piece into normal play once its ball is in play, once for
    /// strategy and motion alike.
    ball_in_play: BallInPlay,
    /// Robots and balls left out of camera frames for a non-finite number.
    dropped: u64,
    vision_silent: bool,
    last_latency_ns: u64,
}

impl EstimatorStage<'_> {
    /// Hands every pending command frame to the estimator, stamped with its publication time.
    fn take_commands(&mut self) {
        let (estimator, buffer) = (&mut self.estimator, &mut self.command_buffer);
        self.commands.drain(|frame| {
            buffer.clear();
            buffer.extend(frame.commands());
            estimator.set_commands(buffer, clock::ns_to_s(frame.header.publish_ns));
        });
    }

    /// Publishes the world predicted to now; its origin is the reception of the newest camera
    /// packet fused.
    fn publish(&mut self, now_ns: u64) {
        // The newest commands, even if their wake-up is still to come.
        self.take_commands();
        let mut world = self.estimator.world(clock::ns_to_s(now_ns));
        world.game.situation = self.ball_in_play.follow(&world);
        let identity = WorldIdentity {
            our_color: self.estimator.color(),
            our_goal_on_negative_x: self.estimator.our_goal_on_negative_x(),
        };
        let origin_ns = clock::s_to_ns(self.estimator.newest_received().max(0.0));
        self.world.publish(origin_ns, |h| WorldFrame::new(h, &world, identity));
    }

    /// Publishes if an instant closed; returns when to poll the instant still waiting.
    fn act(&mut self, flush: Flush) -> Option<u64> {
        if flush.publish.is_some() {
            self.publish(clock::now_ns());
        }
        flush.wait_until.map(clock::s_to_ns)
    }

    /// Pushes every pending camera frame; returns when to close a waiting capture instant.
    fn on_cameras(&mut self) -> Option<u64> {
        let mut frames = Vec::new();
        self.cameras.drain(|f| frames.push(*f));
        for frame in frames {
            let now = clock::ns_to_s(clock::now_ns());
            let detections = Checked::<CameraDetections>::from(&frame);
            self.dropped += u64::from(detections.dropped);
            match self.estimator.push(detections.value, now) {
                Ok(flush) => {
                    self.act(flush);
                }
                // A camera's first frames, while its clock is confirmed.
                Err(Rejected::Unconfirmed(_)) => {}
                Err(e) => {
                    // The first few and then every hundredth: junk must not flood the log.
                    let rejected = self.estimator.counters().rejected;
                    if rejected <= 5 || rejected.is_multiple_of(100) {
                        tracing::warn!(rejected, "camera frame rejected: {e}");
                    }
                }
            }
        }
        let flush = self.estimator.poll(clock::ns_to_s(clock::now_ns()));
        self.act(flush)
    }
}

impl Stage for EstimatorStage<'_> {
    type Event = Source;

    fn on_wake(&mut self, wake: Wake<Source>, now_ns: u64) -> Option<u64> {
        match wake {
            Wake::Input(Source::Camera) => {
                self.vision_silent = false;
                self.on_cameras()
            }
            Wake::Input(Source::Geometry) => {
                if let Some(g) = self.geometry.latest() {
                    self.estimator.set_geometry(g.field(), g.ball_model());
                }
                None
            }
            Wake::Input(Source::GameState) => {
                if let Some(g) = self.game_state.latest() {
                    self.estimator.set_game_state((&g).into());
                }
                None
            }
            Wake::Input(Source::Commands) => {
                self.take_commands();
                None
            }
            Wake::Missed(Source::Camera) => {
                // Vision is silent: keep the loop alive with predicted, stale worlds so that
                // motion brakes instead of waiting.
                if !self.vision_silent {
                    tracing::warn!("no camera frame within the vision timeout: publishing stale worlds");
                }
                self.vision_silent = true;
                Some(now_ns)
            }
            Wake::Missed(_) => None,
            Wake::Timer => {
                let flush = self.estimator.poll(clock::ns_to_s(now_ns));
                let wait = self.act(flush);
                if self.vision_silent && flush.publish.is_none() {
                    self.publish(now_ns);
                }
                let silent = self.vision_silent.then_some(now_ns + self.frame_period_ns);
                match (wait, silent) {
                    (Some(a), Some(b)) => Some(a.min(b)),
                    (a, b) => a.or(b),
                }
            }
        }
    }

    fn status(&self, status: &mut StatusFrame) -> StageState {
        status.frames = self.world.published();
        // Camera frames that cannot be real (junk, another vision system): see `Counters`.
        status.rejected = self.estimator.counters().rejected + self.dropped;
        status.last_latency_ns = self.last_latency_ns;
        match (self.world.published(), self.vision_silent) {
            (0, _) => StageState::Starting,
            (_, true) => StageState::Degraded,
            _ => StageState::Running,
        }
    }
}
