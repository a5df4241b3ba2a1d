//! The estimator process: camera frames in, one world frame per capture instant out. It also
//! reads our own command frames, to predict our robots with the commands already sent.

use crate::{CommandModel, Estimator, Flush, Team};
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
    estimator.set_command_model(CommandModel {
        command_latency: cfg.estimator.command_latency_ms * 1e-3,
        vision_latency: cfg.estimator.vision_latency_ms * 1e-3,
        max_accel: cfg.motion.max_accel,
        max_angular_accel: cfg.motion.max_angular_accel,
        timeout: cfg.radio.command_timeout_ms * 1e-3,
    });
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
        newest_origin_ns: 0,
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
    /// Receive time of the newest camera packet integrated: the origin of the next world.
    newest_origin_ns: u64,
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

    /// Publishes the world; `integrate_pending` closes an instant still waiting for cameras.
    fn publish(&mut self, now_ns: u64, integrate_pending: bool) {
        // The newest commands, even if their wake-up is still to come.
        self.take_commands();
        let now = clock::ns_to_s(now_ns);
        let mut world = if integrate_pending {
            self.estimator.world(now)
        } else {
            self.estimator.current_world(now)
        };
        world.game.situation = self.ball_in_play.follow(&world);
        let identity = WorldIdentity {
            our_color: self.estimator.color(),
            our_goal_on_negative_x: self.estimator.our_goal_on_negative_x(),
        };
        self.world
            .publish(self.newest_origin_ns, |h| WorldFrame::new(h, &world, identity));
    }

    /// Integrates every pending camera frame; returns when to close a waiting capture instant.
    fn on_cameras(&mut self, now_ns: u64) -> Option<u64> {
        let mut frames = Vec::new();
        self.cameras.drain(|f| frames.push(*f));
        let mut wake_at = None;
        for frame in frames {
            let now = clock::ns_to_s(clock::now_ns());
            let origin = frame.header.origin_ns;
            let detections = Checked::<CameraDetections>::from(&frame);
            self.dropped += u64::from(detections.dropped);
            match self.estimator.push(detections.value, now) {
                Flush::Now => {
                    self.newest_origin_ns = self.newest_origin_ns.max(origin);
                    self.publish(clock::now_ns(), true);
                    wake_at = None;
                }
                Flush::Closed { wait_until } => {
                    // The previous instant is complete; this frame starts the next one.
                    self.publish(clock::now_ns(), false);
                    self.newest_origin_ns = self.newest_origin_ns.max(origin);
                    wake_at = Some(clock::s_to_ns(wait_until));
                }
                Flush::At(t) => {
                    self.newest_origin_ns = self.newest_origin_ns.max(origin);
                    wake_at = Some(clock::s_to_ns(t));
                }
            }
        }
        if self.estimator.pending() && wake_at.is_none() {
            wake_at = Some(now_ns);
        }
        wake_at
    }
}

impl Stage for EstimatorStage<'_> {
    type Event = Source;

    fn on_wake(&mut self, wake: Wake<Source>, now_ns: u64) -> Option<u64> {
        match wake {
            Wake::Input(Source::Camera) => {
                self.vision_silent = false;
                self.on_cameras(now_ns)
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
                if self.estimator.pending() || self.vision_silent {
                    self.publish(now_ns, true);
                }
                self.vision_silent.then_some(now_ns + self.frame_period_ns)
            }
        }
    }

    fn status(&self, status: &mut StatusFrame) -> StageState {
        status.frames = self.world.published();
        status.rejected = self.estimator.outliers + self.dropped;
        status.last_latency_ns = self.last_latency_ns;
        match (self.world.published(), self.vision_silent) {
            (0, _) => StageState::Starting,
            (_, true) => StageState::Degraded,
            _ => StageState::Running,
        }
    }
}
