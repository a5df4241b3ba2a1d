//! The lockstep simulator: physics, cameras, the built-in referee and the scripted opponent,
//! advanced together by `step(dt)`. It never reads a clock or a global random source: time is
//! what the caller steps, and all noise comes from the seed.

use crate::cameras::{CameraSettings, CameraSystem, ClockSpread, Scene, SceneRobot};
use crate::occlusion::Body;
use crate::opponent::{OpponentInputs, RefereeView, ScriptedOpponent, Tactic, DECISION_PERIOD};
use crate::physics::{
    ActuatorCommand, Ball, BallParams, BallTouch, Physics, PhysicsParams, Robot, RobotParams, RobotTraits, STEP_US,
};
use crate::referee::{
    GameController, GameEvent, OperatorRequest, RefereeAction, RefereeSettings, Stage, Step, TeamRecord,
};
use crate::wire;
use domain::game::{Color, GameState, RefereeCommand};
use domain::geometry::wrap_angle;
use domain::random::SplitMix64;
use domain::{Field, Vec2};
use proto::grsim::GrSimPacket;
use proto::referee::Referee;
use proto::sim::{
    RobotControl, RobotControlResponse, RobotFeedback, SimulatorCommand, SimulatorError, SimulatorResponse,
    TeleportBall, TeleportRobot,
};
use proto::vision::{SslGeometryData, SslWrapperPacket};
use stack_config::{Realism, SimulatorConfig, StackConfig, TeamColor};
use std::f64::consts::PI;

/// At a penalty the robots other than the taker and the keeper stand this far behind the ball
/// (m, rules).
const PENALTY_BEHIND_BALL: f64 = 1.0;
/// Robot ids a simulation-protocol packet may name (SSL robots carry ids 0-15).
const MAX_ROBOT_ID: u32 = 15;

/// What the simulator needs to know about the stack it plays against.
#[derive(Debug, Clone)]
pub struct SimulatorSetup {
    pub simulator: SimulatorConfig,
    /// The stack's colour; the scripted opponent plays the other one.
    pub our_team: TeamColor,
    pub our_goal_on_negative_x: bool,
}

impl SimulatorSetup {
    pub fn new(simulator: SimulatorConfig, our_team: TeamColor) -> SimulatorSetup {
        SimulatorSetup {
            simulator,
            our_team,
            our_goal_on_negative_x: true,
        }
    }

    /// Whether the blue team defends the goal at positive x.
    pub fn blue_on_positive_half(&self) -> bool {
        let ours_on_positive_half = !self.our_goal_on_negative_x;
        (self.our_team == TeamColor::Blue) == ours_on_positive_half
    }
}

impl From<&StackConfig> for SimulatorSetup {
    fn from(config: &StackConfig) -> SimulatorSetup {
        SimulatorSetup {
            simulator: config.simulator.clone(),
            our_team: config.stack.team_color,
            our_goal_on_negative_x: config.stack.our_goal_on_negative_x,
        }
    }
}

/// The whole simulated game.
#[derive(Debug, Clone)]
pub struct Simulator {
    setup: SimulatorSetup,
    physics: Physics,
    cameras: CameraSystem,
    geometry: SslGeometryData,
    referee: GameController,
    opponent: Option<ScriptedOpponent>,
    /// All time stepped so far (s): physics runs up to it in whole steps, so a remainder
    /// shorter than a step is carried over without drifting.
    requested_time: f64,
    next_decision_us: u64,
    /// What the cameras saw at the end of the previous physics step, to interpolate captures.
    previous_scene: Scene,
    unix_origin_us: u64,
    simulation_speed: f64,
    /// The newest robot touch of the ball and when it happened (s).
    last_touch: Option<(BallTouch, f64)>,
}

impl Simulator {
    /// A game at its start (the first kickoff is being prepared), deterministic for `seed`.
    pub fn new(setup: impl Into<SimulatorSetup>, seed: u64) -> Simulator {
        let setup = setup.into();
        let config = &setup.simulator;
        let field = crate::field::for_division(config.division);
        // What the teams are told (the geometry's ball model) and what the truth is.
        let params = physics_params(config);
        let realism = config.realism();
        let mut draws = SplitMix64::new(seed ^ REALISM_STREAM);
        let truth = true_params(params, &realism, &mut draws);
        let blue_on_positive_half = setup.blue_on_positive_half();
        let mut robots = Vec::new();
        for team in [TeamColor::Blue, TeamColor::Yellow] {
            let side = if (team == TeamColor::Blue) == blue_on_positive_half {
                1.0
            } else {
                -1.0
            };
            for (id, (pos, orientation)) in kickoff_formation(&field, side, config.robots_per_team)
                .into_iter()
                .enumerate()
            {
                let mut robot = Robot::new(team, id as u32, pos, orientation);
                robot.traits = draw_traits(&realism, &mut draws);
                robots.push(robot);
            }
        }
        let physics = Physics::new(field, truth, robots).seeded(draws.next_u64());
        let cameras = CameraSystem::new(camera_settings(config, &realism, &params), &field, seed);
        let referee_settings = RefereeSettings {
            kickoff_delay: config.kickoff_delay_s,
            stop_duration: config.stop_duration_s,
            free_kick_timeout: config.free_kick_timeout_s,
            packet_rate_hz: config.referee_rate_hz,
            first_kickoff: config.first_kickoff,
            blue_name: config.blue_team_name.clone(),
            yellow_name: config.yellow_team_name.clone(),
            blue_on_positive_half,
            robots_per_team: u32::from(config.robots_per_team),
            rules: config.referee.clone(),
        };
        let opponent = config.scripted_opponent.then(|| {
            let team = setup.our_team.other();
            let own_goal_positive_x = (team == TeamColor::Blue) == blue_on_positive_half;
            ScriptedOpponent::new(team, own_goal_positive_x, field, &params).with_personality(config.opponent)
        });
        let geometry = wire::geometry(&field, &params.ball, params.robot.body.radius);
        let mut simulator = Simulator {
            referee: GameController::new(referee_settings, field, params.ball.radius, params.robot.body.radius),
            physics,
            cameras,
            geometry,
            opponent,
            requested_time: 0.0,
            next_decision_us: 0,
            previous_scene: Scene {
                ball: None,
                robots: Vec::new(),
            },
            unix_origin_us: 0,
            simulation_speed: 1.0,
            last_touch: None,
            setup,
        };
        simulator.previous_scene = simulator.scene();
        simulator
    }

    /// Advances the simulation by `dt` seconds in fixed physics steps; a remainder shorter
    /// than a step is carried over to the next call.
    pub fn step(&mut self, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        self.requested_time += dt;
        let target_us = (self.requested_time * 1e6).round() as u64;
        while self.physics.time_us() + STEP_US <= target_us {
            self.physics_step();
        }
    }

    fn physics_step(&mut self) {
        let start_us = self.physics.time_us();
        if start_us >= self.next_decision_us {
            self.next_decision_us = start_us + (DECISION_PERIOD * 1e6).round() as u64;
            self.run_opponent();
        }
        let touches = self.physics.step();
        if let Some(&touch) = touches.last() {
            self.last_touch = Some((touch, seconds(self.physics.time_us())));
        }
        let (from, to) = (seconds(start_us), self.time());
        let scene = self.scene();
        let mut seen: Option<(f64, Scene)> = None;
        for capture in self.cameras.take_captures(from, to) {
            // Cameras capturing together see one scene.
            if seen.as_ref().is_none_or(|(t, _)| *t != capture.t) {
                let fraction = (capture.t - from) / (to - from);
                seen = Some((capture.t, interpolate(&self.previous_scene, &scene, fraction)));
            }
            if let Some((t, view)) = &seen {
                self.cameras.capture(capture.camera, *t, view);
            }
        }
        self.previous_scene = scene;
        let step = Step {
            now: to,
            ball: &self.physics.ball,
            robots: &self.physics.robots,
            touches: &touches,
            formation_ready: self.formation_ready(),
        };
        let action = self.referee.update(step);
        if let Some(action) = action {
            self.perform(action);
        }
        self.follow_sides();
    }

    /// The teams change sides at halftime: the scripted opponent defends the other goal.
    fn follow_sides(&mut self) {
        let blue_positive = self.referee.blue_on_positive_half();
        if let Some(opponent) = self.opponent.as_mut() {
            let own_goal_positive_x = (opponent.team() == TeamColor::Blue) == blue_positive;
            opponent.set_own_goal_positive_x(own_goal_positive_x);
        }
    }

    /// Whether the robots stand as the prepared kickoff or penalty asks.
    fn formation_ready(&self) -> bool {
        match self.referee.command() {
            RefereeCommand::PrepareKickoff(_) => self.robots_in_own_halves(),
            RefereeCommand::PreparePenalty(c) => self.penalty_formation_ready(match c {
                Color::Blue => TeamColor::Blue,
                Color::Yellow => TeamColor::Yellow,
            }),
            _ => true,
        }
    }

    /// Every robot but the taker (the taker's robot nearest the ball) and the defending keeper
    /// stands a metre behind the ball, as the taker sees it.
    fn penalty_formation_ready(&self, taker: TeamColor) -> bool {
        let ball = self.physics.ball.pos;
        let taker_defends_positive = (taker == TeamColor::Blue) == self.referee.blue_on_positive_half();
        let attacked_sign = if taker_defends_positive { -1.0 } else { 1.0 };
        let keeper = self.referee.record(taker.other()).goalkeeper;
        let present = || self.physics.robots.iter().filter(|r| r.present);
        let kicker = present()
            .filter(|r| r.team == taker)
            .min_by(|a, b| (a.pos - ball).norm().total_cmp(&(b.pos - ball).norm()))
            .map(|r| r.id);
        present()
            .filter(|r| {
                let is_kicker = r.team == taker && Some(r.id) == kicker;
                let is_keeper = r.team != taker && r.id == keeper;
                !is_kicker && !is_keeper
            })
            .all(|r| (r.pos.x - ball.x) * attacked_sign <= -PENALTY_BEHIND_BALL)
    }

    /// Every robot on the field has its centre in its team's half.
    fn robots_in_own_halves(&self) -> bool {
        let blue_positive = self.referee.blue_on_positive_half();
        self.physics.robots.iter().filter(|r| r.present).all(|r| {
            let positive = (r.team == TeamColor::Blue) == blue_positive;
            if positive {
                r.pos.x >= 0.0
            } else {
                r.pos.x <= 0.0
            }
        })
    }

    fn run_opponent(&mut self) {
        let Some(opponent) = self.opponent.as_mut() else {
            return;
        };
        let next_command = self.referee.next_command();
        let inputs = OpponentInputs {
            ball_pos: self.physics.ball.pos,
            ball_vel: self.physics.ball.vel,
            robots: &self.physics.robots,
            ball_holder: self.physics.ball.held_by(),
            last_touch: self.last_touch.map(|(touch, _)| (touch.team, touch.id)),
            referee: RefereeView {
                command: self.referee.command(),
                previous_command: self.referee.previous_command(),
                next_command,
                set_piece_pending: self.referee.set_piece_pending(),
                penalty_running: self.referee.penalty_running(),
                designated_position: self.referee.designated_position(),
                max_allowed_bots: self.referee.record(opponent.team()).max_allowed_bots,
            },
        };
        let team = opponent.team();
        for (id, command) in opponent.decide(&inputs) {
            self.physics.command_robot(team, id, command);
        }
    }

    fn perform(&mut self, action: RefereeAction) {
        match action {
            RefereeAction::PlaceBall(spot) => {
                self.physics.teleport_ball(spot, 0.0, Vec2::zeros(), 0.0, true);
                self.clear_robots_from_ball();
                self.previous_scene = self.scene();
            }
            RefereeAction::ChangeSides => {
                // The reflection through the centre keeps every distance between robots.
                for robot in self.physics.robots.iter_mut() {
                    robot.clear_commands();
                    robot.teleport(-robot.pos, robot.orientation + std::f64::consts::PI, Vec2::zeros(), 0.0);
                }
                self.perform(RefereeAction::PlaceBall(Vec2::zeros()));
            }
        }
    }

    /// Simulation time (s since start).
    pub fn time(&self) -> f64 {
        seconds(self.physics.time_us())
    }

    /// Sets the Unix time (µs) of simulation time 0, used for referee packet timestamps.
    pub fn set_unix_time_origin(&mut self, unix_us: u64) {
        self.unix_origin_us = unix_us;
    }

    pub fn setup(&self) -> &SimulatorSetup {
        &self.setup
    }

    pub fn field(&self) -> &Field {
        &self.physics.field
    }

    pub fn physics_params(&self) -> &PhysicsParams {
        &self.physics.params
    }

    /// The geometry packet content that camera 0 sends every few frames.
    pub fn geometry(&self) -> &SslGeometryData {
        &self.geometry
    }

    /// The speed factor last requested through `SimulatorControl.simulation_speed` (the real-time
    /// runner honours it; lockstep callers choose their own steps).
    pub fn simulation_speed(&self) -> f64 {
        self.simulation_speed
    }

    // --- Truth -------------------------------------------------------------------------------

    pub fn ball(&self) -> &Ball {
        &self.physics.ball
    }

    /// All robots, blue by id then yellow by id (absent ones included, flagged).
    pub fn robots(&self) -> &[Robot] {
        &self.physics.robots
    }

    pub fn robot(&self, team: TeamColor, id: u32) -> Option<&Robot> {
        self.physics.robot(team, id)
    }

    pub fn score(&self, team: TeamColor) -> u32 {
        self.referee.score(team)
    }

    /// The built-in referee's state, as the stack would decode it.
    pub fn referee_state(&self) -> GameState {
        self.referee.game_state()
    }

    /// Whether the set piece the referee called is still to be taken (the ball not in play yet).
    pub fn set_piece_pending(&self) -> bool {
        self.referee.set_piece_pending()
    }

    /// The match's stage (halves, break, over).
    pub fn stage(&self) -> Stage {
        self.referee.stage()
    }

    /// Whether blue defends the goal at positive x now (they change sides at halftime).
    pub fn blue_on_positive_half(&self) -> bool {
        self.referee.blue_on_positive_half()
    }

    /// A team's account with the built-in referee: fouls, cards, placements, timeouts.
    pub fn team_record(&self, team: TeamColor) -> &TeamRecord {
        self.referee.record(team)
    }

    /// Everything the built-in referee saw and did so far: goals, balls out, fouls, cards,
    /// placements, penalties.
    pub fn game_events(&self) -> &[GameEvent] {
        self.referee.events()
    }

    /// The colour of the scripted opponent, if it plays.
    pub fn opponent_team(&self) -> Option<TeamColor> {
        self.opponent.as_ref().map(|o| o.team())
    }

    /// The true tactic of each scripted robot (by id) at its last decision.
    pub fn opponent_tactics(&self) -> Vec<(u32, Tactic)> {
        self.opponent.as_ref().map(|o| o.tactics()).unwrap_or_default()
    }

    /// The newest robot touch of the ball (kick, chip, dribbler catch or bounce) and its time.
    pub fn last_touch(&self) -> Option<(BallTouch, f64)> {
        self.last_touch
    }

    /// Whether the ball touches the dribbler of the robot.
    pub fn dribbler_contact(&self, team: TeamColor, id: u32) -> bool {
        self.physics.dribbler_contact(team, id)
    }

    // --- Output ------------------------------------------------------------------------------

    /// The camera packets whose send time has come, in send order.
    pub fn camera_packets(&mut self) -> Vec<SslWrapperPacket> {
        let now = self.time();
        self.cameras
            .take_due(now)
            .iter()
            .map(|frame| wire::camera_packet(frame, Some(&self.geometry)))
            .collect()
    }

    /// The referee packet due now (on every change, else at the packet rate), if any.
    pub fn referee_packet(&mut self) -> Option<Referee> {
        let now = self.time();
        self.referee
            .take_due_packet(now)
            .map(|snapshot| wire::referee_packet(&snapshot, self.unix_origin_us))
    }

    /// The referee packet describing the current state, whether due or not.
    pub fn current_referee_packet(&self) -> Referee {
        wire::referee_packet(&self.referee.snapshot(self.time()), self.unix_origin_us)
    }

    // --- Input -------------------------------------------------------------------------------

    /// A `RobotControl` packet for `team`, acting after the command latency. The reply carries
    /// per-robot dribbler contact for every robot of the team on the field.
    pub fn apply_robot_control(&mut self, team: TeamColor, control: &RobotControl) -> RobotControlResponse {
        let mut errors = Vec::new();
        if self.opponent_team() == Some(team) {
            errors.push(wire::simulator_error(
                "team_scripted",
                format!("{team:?} is played by the built-in scripted opponent"),
            ));
        } else {
            for command in &control.robot_commands {
                let known = self.robot(team, command.id).is_some_and(|r| r.present);
                if known {
                    self.physics
                        .command_robot(team, command.id, wire::actuator_command(command));
                } else {
                    errors.push(wire::simulator_error(
                        "unknown_robot",
                        format!("{team:?} robot {} is not on the field", command.id),
                    ));
                }
            }
        }
        let feedback = self
            .robots()
            .iter()
            .filter(|r| r.team == team && r.present)
            .map(|r| RobotFeedback {
                id: r.id,
                dribbler_ball_contact: Some(self.dribbler_contact(team, r.id)),
                custom: None,
            })
            .collect();
        RobotControlResponse { errors, feedback }
    }

    /// A command for one robot from inside the process (tests, benches), like a radio packet.
    pub fn command_robot(&mut self, team: TeamColor, id: u32, command: ActuatorCommand) -> bool {
        self.physics.command_robot(team, id, command)
    }

    /// A `SimulatorCommand`: teleports and the simulation speed.
    pub fn apply_simulator_command(&mut self, command: &SimulatorCommand) -> SimulatorResponse {
        let mut errors = Vec::new();
        if let Some(control) = &command.control {
            if let Some(ball) = &control.teleport_ball {
                self.teleport_ball_from(ball);
            }
            for robot in &control.teleport_robot {
                if let Err(error) = self.teleport_robot_from(robot) {
                    errors.push(error);
                }
            }
            if let Some(speed) = control.simulation_speed {
                if speed.is_finite() && speed > 0.0 {
                    self.simulation_speed = f64::from(speed);
                } else {
                    errors.push(wire::simulator_error(
                        "bad_speed",
                        format!("simulation speed {speed} is not positive"),
                    ));
                }
            }
        }
        if command.config.is_some() {
            errors.push(wire::simulator_error(
                "unsupported",
                "simulator configuration is not supported",
            ));
        }
        self.previous_scene = self.scene();
        SimulatorResponse { errors }
    }

    /// A grSim packet: robot commands (velocities, kicks, spinner) and replacements.
    pub fn apply_grsim_packet(&mut self, packet: &GrSimPacket) {
        if let Some(commands) = &packet.commands {
            let team = if commands.isteamyellow {
                TeamColor::Yellow
            } else {
                TeamColor::Blue
            };
            if self.opponent_team() != Some(team) {
                for command in &commands.robot_commands {
                    self.physics
                        .command_robot(team, command.id, wire::grsim_actuator_command(command));
                }
            }
        }
        if let Some(replacement) = &packet.replacement {
            if let Some(ball) = &replacement.ball {
                let current = self.physics.ball;
                let pos = Vec2::new(ball.x.unwrap_or(current.pos.x), ball.y.unwrap_or(current.pos.y));
                let vel = Vec2::new(ball.vx.unwrap_or(0.0), ball.vy.unwrap_or(0.0));
                self.teleport_ball(pos, vel);
            }
            for robot in &replacement.robots {
                let team = if robot.yellowteam {
                    TeamColor::Yellow
                } else {
                    TeamColor::Blue
                };
                if robot.turnon == Some(false) {
                    self.set_robot_present(team, robot.id, false);
                } else if robot.x.is_finite() && robot.y.is_finite() && robot.dir.is_finite() {
                    self.teleport_robot(team, robot.id, Vec2::new(robot.x, robot.y), robot.dir.to_radians());
                }
            }
            self.previous_scene = self.scene();
        }
    }

    /// Places the ball on the ground with a velocity (it slides first).
    pub fn teleport_ball(&mut self, pos: Vec2, vel: Vec2) {
        self.physics.teleport_ball(pos, 0.0, vel, 0.0, false);
        self.previous_scene = self.scene();
    }

    /// Places a robot (putting it on the field if it was off) at rest.
    pub fn teleport_robot(&mut self, team: TeamColor, id: u32, pos: Vec2, orientation: f64) {
        if id > MAX_ROBOT_ID {
            return;
        }
        let robot = self.robot_entry(team, id);
        robot.present = true;
        robot.clear_commands();
        robot.teleport(pos, orientation, Vec2::zeros(), 0.0);
        self.previous_scene = self.scene();
    }

    /// Takes a robot off the field or puts it back where it was.
    pub fn set_robot_present(&mut self, team: TeamColor, id: u32, present: bool) {
        if id > MAX_ROBOT_ID {
            return;
        }
        let robot = self.robot_entry(team, id);
        robot.present = present;
        robot.clear_commands();
        self.previous_scene = self.scene();
    }

    /// An operator request at the built-in game controller.
    pub fn operator_request(&mut self, request: OperatorRequest) {
        let now = self.time();
        if let Some(action) = self.referee.request(request, now, self.physics.ball.pos) {
            self.perform(action);
        }
    }

    // --- Internals ---------------------------------------------------------------------------

    fn teleport_ball_from(&mut self, teleport: &TeleportBall) {
        let current = self.physics.ball;
        let value = |v: Option<f32>, keep: f64| v.map(f64::from).filter(|v| v.is_finite()).unwrap_or(keep);
        let pos = Vec2::new(value(teleport.x, current.pos.x), value(teleport.y, current.pos.y));
        let vel = Vec2::new(value(teleport.vx, current.vel.x), value(teleport.vy, current.vel.y));
        let z = value(teleport.z, current.z);
        let vz = value(teleport.vz, current.vz);
        self.physics
            .teleport_ball(pos, z, vel, vz, teleport.roll.unwrap_or(false));
        if teleport.teleport_safely.unwrap_or(false) {
            self.clear_robots_from_ball();
        }
    }

    fn teleport_robot_from(&mut self, teleport: &TeleportRobot) -> Result<(), SimulatorError> {
        let team = match teleport.id.known_team() {
            Some(proto::sim::Team::Blue) => TeamColor::Blue,
            Some(proto::sim::Team::Yellow) => TeamColor::Yellow,
            _ => return Err(wire::simulator_error("unknown_team", "a teleported robot needs a team")),
        };
        let Some(id) = teleport.id.id.filter(|&id| id <= MAX_ROBOT_ID) else {
            return Err(wire::simulator_error(
                "unknown_robot",
                "a teleported robot needs an id from 0 to 15",
            ));
        };
        if teleport.present == Some(false) {
            self.set_robot_present(team, id, false);
            return Ok(());
        }
        let value = |v: Option<f32>, keep: f64| v.map(f64::from).filter(|v| v.is_finite()).unwrap_or(keep);
        let robot = self.robot_entry(team, id);
        robot.present = true;
        robot.clear_commands();
        let pos = Vec2::new(value(teleport.x, robot.pos.x), value(teleport.y, robot.pos.y));
        let orientation = value(teleport.orientation, robot.orientation);
        let vel = Vec2::new(value(teleport.v_x, 0.0), value(teleport.v_y, 0.0));
        let angular = value(teleport.v_angular, 0.0);
        robot.teleport(pos, orientation, vel, angular);
        Ok(())
    }

    /// The robot, created off the field if it never existed (robots stay sorted).
    fn robot_entry(&mut self, team: TeamColor, id: u32) -> &mut Robot {
        let robots = &mut self.physics.robots;
        let index = match robots.iter().position(|r| r.team == team && r.id == id) {
            Some(index) => index,
            None => {
                let mut robot = Robot::new(team, id, Vec2::zeros(), 0.0);
                robot.present = false;
                let key = |r: &Robot| (r.team == TeamColor::Yellow, r.id);
                let index = robots.iter().position(|r| key(r) > key(&robot)).unwrap_or(robots.len());
                robots.insert(index, robot);
                index
            }
        };
        &mut robots[index]
    }

    /// Moves robots that would overlap the ball just outside it.
    fn clear_robots_from_ball(&mut self) {
        let ball = self.physics.ball.pos;
        let clearance = self.physics.params.robot.body.radius + self.physics.params.ball.radius + 0.01;
        for robot in self.physics.robots.iter_mut().filter(|r| r.present) {
            let offset = robot.pos - ball;
            let distance = offset.norm();
            if distance < clearance {
                let direction = if distance > 1e-9 {
                    offset / distance
                } else {
                    Vec2::new(-1.0, 0.0)
                };
                robot.pos = ball + direction * clearance;
            }
        }
    }

    fn scene(&self) -> Scene {
        let ball = &self.physics.ball;
        Scene {
            ball: Some((ball.pos, ball.z)),
            robots: self
                .physics
                .robots
                .iter()
                .filter(|r| r.present)
                .map(|r| SceneRobot {
                    team: r.team,
                    id: r.id,
                    pos: r.pos,
                    orientation: r.orientation,
                })
                .collect(),
        }
    }
}

fn seconds(us: u64) -> f64 {
    us as f64 * 1e-6
}

/// The scene at `fraction` of the way from `from` to `to` (robots matched by team and id; a
/// robot only in `to` is taken as it is there).
fn interpolate(from: &Scene, to: &Scene, fraction: f64) -> Scene {
    let lerp = |a: Vec2, b: Vec2| a + (b - a) * fraction;
    let ball = match (from.ball, to.ball) {
        (Some((a, za)), Some((b, zb))) => Some((lerp(a, b), za + (zb - za) * fraction)),
        (_, later) => later,
    };
    let robots = to
        .robots
        .iter()
        .map(
            |r| match from.robots.iter().find(|p| p.team == r.team && p.id == r.id) {
                Some(p) => SceneRobot {
                    pos: lerp(p.pos, r.pos),
                    orientation: wrap_angle(p.orientation + wrap_angle(r.orientation - p.orientation) * fraction),
                    ..*r
                },
                None => *r,
            },
        )
        .collect();
    Scene { ball, robots }
}

fn physics_params(config: &SimulatorConfig) -> PhysicsParams {
    let defaults = PhysicsParams::default();
    PhysicsParams {
        ball: BallParams {
            acc_slide: config.ball_acc_slide,
            acc_roll: config.ball_acc_roll,
            k_switch: config.ball_k_switch,
            damping_xy_first_hop: config.chip_damping_xy_first_hop,
            damping_xy_other_hops: config.chip_damping_xy_other_hops,
            damping_z: config.chip_damping_z,
            ..defaults.ball
        },
        robot: RobotParams {
            max_speed: config.robot_max_speed,
            max_accel: config.robot_max_accel,
            max_angular_speed: config.robot_max_angular_speed,
            max_angular_accel: config.robot_max_angular_accel,
            command_latency_us: (config.command_latency_ms * 1e3).round() as u64,
            watchdog_us: (config.robot_watchdog_ms * 1e3).round() as u64,
            max_kick_speed: config.max_kick_speed,
            ..defaults.robot
        },
        ..defaults
    }
}

/// Separates the realism draws from the cameras' noise, which comes from the same seed.
const REALISM_STREAM: u64 = 0x7E41_15A1;

/// The truth's parameters: the configured ones with the realism knobs' departures, the ball
/// model's factors drawn for this game.
fn true_params(nominal: PhysicsParams, realism: &Realism, draws: &mut SplitMix64) -> PhysicsParams {
    let mut factor = |spread: f64| {
        if spread > 0.0 {
            draws.uniform(1.0 - spread, 1.0 + spread)
        } else {
            1.0
        }
    };
    let ball = BallParams {
        acc_slide: nominal.ball.acc_slide * factor(realism.ball_model_spread),
        acc_roll: nominal.ball.acc_roll * factor(realism.ball_model_spread),
        // A ball that rolls from faster than it slid is no ball.
        k_switch: (nominal.ball.k_switch * factor(realism.ball_model_spread)).min(0.95),
        curl: realism.ball_curl,
        ..nominal.ball
    };
    let mut truth = PhysicsParams {
        ball,
        robot: RobotParams {
            lag_s: realism.robot_lag_ms * 1e-3,
            wheel_grip_accel: realism.wheel_grip_accel,
            dribbler_grip_accel: realism.dribbler_grip_accel,
            ..nominal.robot
        },
        kick_speed_noise: realism.kick_speed_noise,
        kick_direction_noise: realism.kick_direction_noise_deg.to_radians(),
        held_ball_contested: realism.held_ball_contested,
        ..nominal
    };
    if realism.restitution_by_location {
        // The spinning dribbler bar absorbs, the metal kicker plate beside it less so, the
        // round cover least.
        truth.kicker_restitution = 0.1;
        truth.front_restitution = 0.4;
        truth.hull_restitution = 0.6;
    }
    truth
}

/// One robot's acceleration factor and latency offset.
fn draw_traits(realism: &Realism, draws: &mut SplitMix64) -> RobotTraits {
    let spread = realism.robot_accel_spread;
    let latency = realism.command_latency_spread_ms * 1e3;
    RobotTraits {
        accel_factor: if spread > 0.0 {
            draws.uniform(1.0 - spread, 1.0 + spread)
        } else {
            1.0
        },
        latency_offset_us: if latency > 0.0 {
            draws.uniform(-latency, latency).round() as i64
        } else {
            0
        },
    }
}

fn camera_settings(config: &SimulatorConfig, realism: &Realism, params: &PhysicsParams) -> CameraSettings {
    let body = params.robot.body;
    CameraSettings {
        count: config.cameras,
        rate_hz: config.camera_rate_hz,
        overlap: config.camera_overlap_m,
        height: config.camera_height_m,
        position_noise: config.noise_m,
        orientation_noise: config.orientation_noise_rad,
        miss_probability: config.miss_probability,
        latency: config.vision_latency_ms * 1e-3,
        geometry_interval_frames: config.geometry_interval_frames,
        clocks: realism.asynchronous_cameras.then_some(ClockSpread {
            rate_ppm: realism.camera_rate_spread_ppm,
        }),
        occluders: realism.ball_occlusion.then_some(Body {
            radius: body.radius,
            front_distance: body.front_distance,
            height: body.height,
            cover: realism.dribbler_cover_m,
        }),
        ball_radius: params.ball.radius,
        ghost_probability: realism.ghost_ball_probability,
    }
}

/// Start positions of one team in its half (`side` = +1: the positive half): the goalkeeper in
/// front of its goal, the others spread out, all outside the centre circle, facing the centre.
fn kickoff_formation(field: &Field, side: f64, count: u8) -> Vec<(Vec2, f64)> {
    const FIELD_SLOTS: [(f64, f64); 10] = [
        (1.5, 0.0),
        (1.0, 1.2),
        (1.0, -1.2),
        (2.2, 0.8),
        (2.2, -0.8),
        (1.8, 2.0),
        (1.8, -2.0),
        (3.0, 1.6),
        (3.0, -1.6),
        (0.8, 2.4),
    ];
    let facing = if side > 0.0 { PI } else { 0.0 };
    let goalkeeper = (Vec2::new(side * (field.half_length() - 0.25), 0.0), facing);
    std::iter::once(goalkeeper)
        .chain(FIELD_SLOTS.iter().map(|&(x, y)| (Vec2::new(side * x, y), facing)))
        .take(usize::from(count))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use stack_config::Preset;

    fn game(preset: Preset, seed: u64) -> Simulator {
        let config = SimulatorConfig {
            preset,
            robots_per_team: 11,
            ..SimulatorConfig::default()
        };
        Simulator::new(SimulatorSetup::new(config, TeamColor::Blue), seed)
    }

    fn traits(sim: &Simulator) -> Vec<RobotTraits> {
        sim.robots().iter().map(|r| r.traits).collect()
    }

    #[test]
    fn the_realistic_truth_is_drawn_from_the_seed_and_the_teams_are_told_the_configured_model() {
        let nominal = SimulatorConfig::default();
        let sim = game(Preset::Realistic, 7);
        let drawn = traits(&sim);
        assert_eq!(drawn.len(), 22);
        for t in &drawn {
            assert!((0.7..=1.3).contains(&t.accel_factor), "{t:?}");
            assert!((-5_000..=5_000).contains(&t.latency_offset_us), "{t:?}");
        }
        // Spread over most of the range: some robots far weaker than others.
        let factors: Vec<f64> = drawn.iter().map(|t| t.accel_factor).collect();
        assert!(
            factors.iter().any(|&f| f < 0.8) && factors.iter().any(|&f| f > 1.2),
            "{factors:?}"
        );
        let ball = sim.physics_params().ball;
        for (truth, configured) in [
            (ball.acc_slide, nominal.ball_acc_slide),
            (ball.acc_roll, nominal.ball_acc_roll),
            (ball.k_switch, nominal.ball_k_switch),
        ] {
            let factor = truth / configured;
            assert!(
                (0.8..=1.2).contains(&factor) && factor != 1.0,
                "{truth} against {configured}"
            );
        }
        assert_eq!(sim.physics_params().robot.lag_s, 0.05);
        // What the teams read in the geometry is the configured model, not the truth.
        let model = sim.geometry().models.clone().unwrap().straight_two_phase.unwrap();
        assert_eq!(model.acc_slide, nominal.ball_acc_slide);
        // The same seed draws the same, another seed otherwise.
        assert_eq!(traits(&game(Preset::Realistic, 7)), drawn);
        assert_eq!(game(Preset::Realistic, 7).physics_params(), sim.physics_params());
        assert_ne!(traits(&game(Preset::Realistic, 8)), drawn);
        // The ideal truth is the configured model.
        let ideal = game(Preset::Ideal, 7);
        assert!(traits(&ideal).iter().all(|t| *t == RobotTraits::default()));
        assert_eq!(ideal.physics_params().ball.acc_slide, nominal.ball_acc_slide);
        assert_eq!(ideal.physics_params().robot.wheel_grip_accel, f64::INFINITY);
    }

    /// Blue 0 holds the ball with its dribbler at (1, 1) facing `orientation`, for a second
    /// of camera frames; how many ball detections within 5 cm of the ball, out of how many
    /// frames of the cameras that see it.
    fn held_ball_seen(preset: Preset, cover: Option<f64>, orientation: f64) -> (usize, usize) {
        let config = SimulatorConfig {
            preset,
            realism: stack_config::RealismOverrides {
                dribbler_cover_m: cover,
                ghost_ball_probability: Some(0.0),
                ..Default::default()
            },
            scripted_opponent: false,
            miss_probability: 0.0,
            ..SimulatorConfig::default()
        };
        let mut sim = Simulator::new(SimulatorSetup::new(config, TeamColor::Blue), 1);
        let pos = Vec2::new(1.0, 1.0);
        sim.teleport_robot(TeamColor::Blue, 0, pos, orientation);
        let front = crate::physics::robot_front_touch_distance(sim.physics_params());
        let heading = Vec2::new(orientation.cos(), orientation.sin());
        sim.teleport_ball(pos + heading * (front + 0.003), Vec2::zeros());
        let hold = ActuatorCommand {
            dribbler_rpm: 3000.0,
            ..ActuatorCommand::default()
        };
        let (mut seen, mut frames) = (0, 0);
        for frame in 0..120 {
            sim.command_robot(TeamColor::Blue, 0, hold);
            sim.step(1.0 / 60.0);
            let packets = sim.camera_packets();
            if frame < 60 {
                continue;
            }
            assert!(sim.ball().held_by().is_some());
            let ball = sim.ball().pos * 1000.0;
            for detection in packets.iter().filter_map(|p| p.detection.as_ref()) {
                let camera = &sim.cameras.cameras()[detection.camera_id as usize];
                if !camera.sees(sim.ball().pos) {
                    continue;
                }
                frames += 1;
                seen += detection
                    .balls
                    .iter()
                    .filter(|b| (Vec2::new(f64::from(b.x), f64::from(b.y)) - ball).norm() < 50.0)
                    .count();
            }
        }
        (seen, frames)
    }

    #[test]
    fn a_ball_held_under_the_dribbler_cover_is_hidden_from_cameras_behind_the_front() {
        // Camera 3 hangs above (2.4, 1.65): in front of a robot facing +x, behind one facing -x.
        let (ahead, behind) = (0.0, PI);
        let (seen, frames) = held_ball_seen(Preset::Ideal, None, behind);
        assert!(frames >= 60 && seen == frames, "{seen} of {frames}");
        let (seen, frames) = held_ball_seen(Preset::Realistic, None, ahead);
        assert!(frames >= 60 && seen == frames, "{seen} of {frames}");
        assert_eq!(held_ball_seen(Preset::Realistic, None, behind).0, 0);
        // Held deep (the cover over the ball's centre), it is hidden from every camera.
        assert_eq!(held_ball_seen(Preset::Realistic, Some(0.025), ahead).0, 0);
    }
}
