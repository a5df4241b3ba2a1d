//! One team's stack in process: the stages' own library code, stepped by the game runner
//! instead of woken by iceoryx2. Camera and referee packets go in as the bytes on the wire;
//! the radio's packet (the simulation protocol's `RobotControl`) comes out.
//!
//! The order is the pipeline's: a camera packet is decoded (`vision::decode_vision`) and
//! pushed into the estimator; when it publishes a world, motion runs on it with the plan
//! strategy made of the previous world (in the pipeline strategy plans beside motion, so
//! motion takes the newest plan there is), strategy plans this world, and radio encodes
//! motion's commands, which the estimator is told about (latency compensation). Compute takes
//! no simulated time.

use domain::game::Color;
use domain::{BallInPlay, Plan, RobotCommand, World};
use estimator::{CommandModel, Estimator, Flush, Team};
use motion::{control, Inputs, MotionState};
use radio::Encoder;
use stack_config::{MotionConfig, StackConfig, TeamColor};
use strategy::{Debug, Strategy};
use vision::{decode_vision, RefereeTracker};

/// A team played by the stack.
pub struct TeamStack {
    pub color: TeamColor,
    max_packet_bytes: usize,
    referee: RefereeTracker,
    estimator: Estimator,
    ball_in_play: BallInPlay,
    strategy: Strategy,
    motion_config: MotionConfig,
    motion: MotionState,
    dt: f64,
    command_latency: f64,
    robot_lag: f64,
    encoder: Encoder,
    plan: Option<Plan>,
    /// The newest world, and what strategy decided on it besides the plan.
    world: Option<World>,
    debug: Debug,
    /// When the estimator's waiting capture instant closes, if one waits (s).
    deadline: Option<f64>,
    /// Worlds published so far.
    pub worlds: u64,
}

impl TeamStack {
    /// The stack of `config` playing `color`, its motion seeded with `motion_seed`.
    pub fn new(config: &StackConfig, color: TeamColor, motion_seed: u64) -> TeamStack {
        let team = Team {
            color: match color {
                TeamColor::Blue => Color::Blue,
                TeamColor::Yellow => Color::Yellow,
            },
            goal_on_negative_x: config.stack.our_goal_on_negative_x,
            frame_rate_hz: config.stack.frame_rate_hz,
        };
        let mut estimator = Estimator::new(config.estimator.clone(), team);
        estimator.set_command_model(CommandModel::from(config));
        TeamStack {
            color,
            max_packet_bytes: config.vision.max_packet_bytes,
            referee: RefereeTracker::default(),
            estimator,
            ball_in_play: BallInPlay::default(),
            strategy: Strategy::for_stack(config, motion_seed),
            motion_config: config.motion.clone(),
            motion: MotionState::new(motion_seed),
            dt: 1.0 / config.stack.frame_rate_hz,
            command_latency: config.estimator.command_latency_ms * 1e-3,
            robot_lag: config.estimator.robot_lag_ms * 1e-3,
            encoder: Encoder::new(&config.radio, color == TeamColor::Yellow),
            plan: None,
            world: None,
            debug: Debug::default(),
            deadline: None,
            worlds: 0,
        }
    }

    /// The newest world the stack published.
    pub fn world(&self) -> Option<&World> {
        self.world.as_ref()
    }

    /// The plan strategy made of the newest world, and what else it decided.
    pub fn decisions(&self) -> (Option<&Plan>, &Debug) {
        (self.plan.as_ref(), &self.debug)
    }

    /// A camera packet received at `now` (s); the radio packet if a world was published.
    pub fn on_camera(&mut self, bytes: &[u8], now: f64) -> Option<Vec<u8>> {
        let packet = decode_vision(bytes, now, self.max_packet_bytes).ok()?;
        if let Some((field, model)) = packet.geometry {
            self.estimator.set_geometry(field, model);
        }
        let flush = self.estimator.push(packet.detection?, now).ok()?;
        self.act(flush, now)
    }

    /// A referee packet (every one goes on to the estimator, as the vision stage publishes it).
    pub fn on_referee(&mut self, bytes: &[u8]) {
        if self.referee.apply(bytes, self.max_packet_bytes).is_ok() {
            self.estimator.set_game_state(*self.referee.state());
        }
    }

    /// Time passes: a waiting capture instant may close (the pipeline's timer wake-up).
    pub fn poll(&mut self, now: f64) -> Option<Vec<u8>> {
        if self.deadline.is_none_or(|d| now < d) {
            return None;
        }
        let flush = self.estimator.poll(now);
        self.act(flush, now)
    }

    fn act(&mut self, flush: Flush, now: f64) -> Option<Vec<u8>> {
        self.deadline = flush.wait_until;
        flush.publish?;
        let mut world: World = self.estimator.world(now);
        world.game.situation = self.ball_in_play.follow(&world);
        self.worlds += 1;
        let commands: Vec<RobotCommand> = control(
            &mut self.motion,
            Inputs {
                world: &world,
                plan: self.plan.as_ref(),
                dt: self.dt,
                command_latency: self.command_latency,
                robot_lag: self.robot_lag,
            },
            &self.motion_config,
        );
        let (plan, debug) = self.strategy.step(&world, now);
        self.plan = Some(plan);
        self.debug = debug;
        self.world = Some(world);
        self.estimator.set_commands(&commands, now);
        Some(self.encoder.encode(&commands, now))
    }
}
