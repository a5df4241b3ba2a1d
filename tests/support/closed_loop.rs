//! A closed loop of `motion` and the built-in simulator, in process and deterministic: the
//! simulator's true robot and ball states are the world (no vision or estimator in the loop:
//! this measures motion), `motion::control` runs at 60 Hz, its commands go to the simulator as
//! `RobotControl` local velocities (as radio encodes them), and the physics is observed at
//! every 1 ms step. The scripted opponent is off; the "other robots" are driven by the caller.
//! Used by `tests/motion_sim.rs` (the acceptance runs) and `benches/motion_closed_loop.rs`
//! (the same runs over many seeds).

use domain::ball::{BallModel, BallPhase};
use domain::calc_motion::{calc_motion_2d, calc_rotation, time_2d, MotionLimits};
use domain::game::{Color, TeamGame};
use domain::geometry::wrap_angle;
use domain::intercept::{max_slack_intercept, FieldRect, InterceptKind, InterceptQuery, MovingBall};
use domain::random::SplitMix64;
use domain::{BallState, Field, Plan, RobotCommand, RobotPlan, RobotState, Situation, Skill, Vec2, World};
use motion::rules::ROBOT_RADIUS;
use motion::{control, Inputs, MotionState, ROBOT_CLEARANCE, ROBOT_CONTACT};
use proto::sim::robot_move_command::Command as Move;
use proto::sim::{
    MoveGlobalVelocity, MoveLocalVelocity, RobotControl, RobotId, RobotMoveCommand, SimulatorCommand, SimulatorControl,
    Team, TeleportRobot,
};
use simulator::{BallMotion, OperatorRequest, Robot, Simulator, SimulatorSetup, TeamColor, TouchKind};
use stack_config::{MotionConfig, Preset, SimulatorConfig};

pub const CONTROL_DT: f64 = 1.0 / 60.0;
/// One physics step of the simulator: every state is observed.
pub const PHYSICS_DT: f64 = 0.001;

/// One closed-loop run: the seed of its scene, the seed of motion's random waypoints, and how
/// far the simulated truth departs from the stack's models.
#[derive(Debug, Clone, Copy)]
pub struct Trial {
    pub seed: u64,
    pub motion_seed: u64,
    pub preset: Preset,
}

impl Trial {
    /// A run against the ideal truth.
    pub fn ideal(seed: u64, motion_seed: u64) -> Trial {
        Trial {
            seed,
            motion_seed,
            preset: Preset::Ideal,
        }
    }

    fn simulator(&self) -> Simulator {
        simulator_with(
            self.seed,
            SimulatorConfig {
                preset: self.preset,
                ..SimulatorConfig::default()
            },
        )
    }
}

pub fn simulator(seed: u64) -> Simulator {
    simulator_with(seed, SimulatorConfig::default())
}

/// `simulator(seed)` from another configuration (e.g. another command latency).
pub fn simulator_with(seed: u64, config: SimulatorConfig) -> Simulator {
    let config = SimulatorConfig {
        scripted_opponent: false,
        ..config
    };
    let mut sim = Simulator::new(SimulatorSetup::new(config, TeamColor::Blue), seed);
    // The referee holds still (no automatic kickoff, placement or restarts) unless a test asks.
    sim.operator_request(OperatorRequest::Halt);
    sim
}

/// Motion's inputs for `world` under `plan`, with the simulator's command latency (motion is
/// configured with the robots' true latency, as a team calibrates it).
pub fn inputs<'a>(sim: &Simulator, world: &'a World, plan: &'a Plan) -> Inputs<'a> {
    Inputs {
        world,
        plan: Some(plan),
        dt: CONTROL_DT,
        command_latency: sim.physics_params().robot.command_latency_us as f64 * 1e-6,
        robot_lag: sim.physics_params().robot.lag_s,
    }
}

pub fn robot_state(r: &Robot) -> RobotState {
    RobotState {
        id: r.id as u8,
        pos: r.pos,
        vel: r.vel,
        orientation: r.orientation,
        angular_vel: r.angular_vel,
    }
}

/// The simulator's two-phase ball parameters (the harness runs the default configuration).
pub fn ball_model() -> BallModel {
    let config = SimulatorConfig::default();
    BallModel {
        acc_slide: config.ball_acc_slide,
        acc_roll: config.ball_acc_roll,
        k_switch: config.ball_k_switch,
    }
}

/// The true phase: a sliding ball's kick speed from its switch speed; a flying or held ball
/// as sliding at its speed (what the estimator reports).
fn ball_phase(motion: &BallMotion, speed: f64) -> BallPhase {
    match *motion {
        BallMotion::Sliding { switch_speed } => BallPhase::Sliding {
            kick_speed: switch_speed / ball_model().k_switch,
        },
        BallMotion::Rolling => BallPhase::Rolling,
        BallMotion::Flying { .. } | BallMotion::Held { .. } => BallPhase::Sliding { kick_speed: speed },
    }
}

/// The simulator's truth as motion's world. We play blue on the negative half, so the
/// team-relative frame is the simulator's.
pub fn world_of(sim: &Simulator, situation: Situation) -> World {
    let team = |t: TeamColor| {
        sim.robots()
            .iter()
            .filter(|r| r.present && r.team == t)
            .map(robot_state)
            .collect()
    };
    let ball = sim.ball();
    let referee = sim.referee_state();
    World {
        time: sim.time(),
        ball: Some(BallState {
            pos: ball.pos,
            vel: ball.vel,
            z: ball.z,
            phase: ball_phase(&ball.motion, ball.vel.norm()),
        }),
        ours: team(TeamColor::Blue),
        theirs: team(TeamColor::Yellow),
        game: TeamGame {
            situation,
            command_counter: referee.command_counter,
            our_goalkeeper: referee.blue_goalkeeper,
            their_goalkeeper: referee.yellow_goalkeeper,
            ..TeamGame::default()
        },
        field: *sim.field(),
        ball_model: ball_model(),
        stale: false,
        ..World::default()
    }
}

pub fn local(c: &RobotCommand) -> proto::sim::RobotCommand {
    proto::sim::RobotCommand {
        id: u32::from(c.id),
        move_command: Some(RobotMoveCommand {
            command: Some(Move::LocalVelocity(MoveLocalVelocity {
                forward: c.forward as f32,
                left: c.left as f32,
                angular: c.angular as f32,
            })),
        }),
        // As radio sends it: a chip is a kick at the chip angle.
        kick_speed: Some(if c.chip_speed > 0.0 { c.chip_speed } else { c.kick_speed } as f32),
        kick_angle: Some(if c.chip_speed > 0.0 { radio::CHIP_ANGLE_DEG } else { 0.0 }),
        dribbler_speed: Some((c.dribbler * 1000.0) as f32),
    }
}

pub fn global(id: u32, v: Vec2) -> proto::sim::RobotCommand {
    proto::sim::RobotCommand {
        id,
        move_command: Some(RobotMoveCommand {
            command: Some(Move::GlobalVelocity(MoveGlobalVelocity {
                x: v.x as f32,
                y: v.y as f32,
                angular: 0.0,
            })),
        }),
        kick_speed: None,
        kick_angle: None,
        dribbler_speed: None,
    }
}

/// Where `teleport` puts a robot, and how fast it moves off.
#[derive(Debug, Clone, Copy)]
pub struct Placement {
    pub team: TeamColor,
    pub id: u32,
    pub pos: Vec2,
    pub orientation: f64,
    pub vel: Vec2,
    pub angular_vel: f64,
}

impl Placement {
    pub fn at_rest(team: TeamColor, id: u32, pos: Vec2, orientation: f64) -> Placement {
        Placement {
            team,
            id,
            pos,
            orientation,
            vel: Vec2::zeros(),
            angular_vel: 0.0,
        }
    }

    pub fn moving(self, vel: Vec2) -> Placement {
        Placement { vel, ..self }
    }

    pub fn spinning(self, angular_vel: f64) -> Placement {
        Placement { angular_vel, ..self }
    }
}

/// Places a robot (on the field if it was off), with a velocity.
pub fn teleport(sim: &mut Simulator, placement: Placement) {
    let Placement {
        team,
        id,
        pos,
        orientation,
        vel,
        angular_vel,
    } = placement;
    let team = match team {
        TeamColor::Blue => Team::Blue,
        TeamColor::Yellow => Team::Yellow,
    };
    let response = sim.apply_simulator_command(&SimulatorCommand {
        control: Some(SimulatorControl {
            teleport_ball: None,
            teleport_robot: vec![TeleportRobot {
                id: RobotId {
                    id: Some(id),
                    team: Some(team as i32),
                },
                x: Some(pos.x as f32),
                y: Some(pos.y as f32),
                orientation: Some(orientation as f32),
                v_x: Some(vel.x as f32),
                v_y: Some(vel.y as f32),
                v_angular: Some(angular_vel as f32),
                present: Some(true),
                by_force: None,
            }],
            simulation_speed: None,
        }),
        config: None,
    });
    assert!(response.errors.is_empty(), "{:?}", response.errors);
}

pub fn keep_only(sim: &mut Simulator, blue: &[u32], yellow: &[u32]) {
    let all: Vec<(TeamColor, u32)> = sim.robots().iter().map(|r| (r.team, r.id)).collect();
    for (team, id) in all {
        let keep = match team {
            TeamColor::Blue => blue.contains(&id),
            TeamColor::Yellow => yellow.contains(&id),
        };
        sim.set_robot_present(team, id, keep);
    }
}

pub fn limits(config: &MotionConfig) -> MotionLimits {
    MotionLimits {
        max_speed: config.max_speed,
        max_accel: config.max_accel,
        max_angular_speed: config.max_angular_speed,
        max_angular_accel: config.max_angular_accel,
    }
}

/// `motion::control` at the control rate, and the time it took (measured, never asserted).
#[derive(Debug, Default, Clone, Copy)]
pub struct ControlTimer {
    pub calls: u32,
    pub time: std::time::Duration,
}

impl ControlTimer {
    pub fn run(&mut self, state: &mut MotionState, inputs: Inputs<'_>, config: &MotionConfig) -> Vec<RobotCommand> {
        let began = std::time::Instant::now();
        let commands = control(state, inputs, config);
        self.time += began.elapsed();
        self.calls += 1;
        commands
    }

    /// Mean time per call (us).
    pub fn mean_us(&self) -> f64 {
        self.time.as_secs_f64() * 1e6 / f64::from(self.calls.max(1))
    }
}

/// A robot driven back and forth between `a` and `b` at 1 m/s by the test.
#[derive(Clone)]
pub struct Mover {
    pub team: TeamColor,
    pub id: u32,
    pub a: Vec2,
    pub b: Vec2,
    pub toward_b: bool,
}

impl Mover {
    const SPEED: f64 = 1.0;

    pub fn velocity(&mut self, pos: Vec2) -> Vec2 {
        let dir = (self.b - self.a).normalize();
        let along = (pos - self.a).dot(&dir);
        if self.toward_b && along >= (self.b - self.a).norm() {
            self.toward_b = false;
        } else if !self.toward_b && along <= 0.0 {
            self.toward_b = true;
        }
        dir * if self.toward_b { Self::SPEED } else { -Self::SPEED }
    }
}

/// Sends the movers' commands (and `blue`, our own) to the simulator.
pub fn command_movers(sim: &mut Simulator, movers: &mut [Mover], mut blue: Vec<proto::sim::RobotCommand>) {
    let mut yellow = Vec::new();
    for m in movers {
        let pos = sim.robot(m.team, m.id).unwrap().pos;
        let command = global(m.id, m.velocity(pos));
        match m.team {
            TeamColor::Blue => blue.push(command),
            TeamColor::Yellow => yellow.push(command),
        }
    }
    for (team, robot_commands) in [(TeamColor::Blue, blue), (TeamColor::Yellow, yellow)] {
        let response = sim.apply_robot_control(team, &RobotControl { robot_commands });
        assert!(response.errors.is_empty(), "{:?}", response.errors);
    }
}

pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i]
}

/// Whether the straight CalcMotion2D trajectory from the driver's state to `goal` is free:
/// run from now along it, the driver would keep `ROBOT_CLEARANCE` from every mover as they
/// will really move (a copy of the simulation run forward without the driver, checked every
/// physics step) and its centre would stay 0.1 m outside both defense areas. With the default
/// motion limits.
pub fn straight_path_free(sim: &Simulator, movers: &[Mover], driver: u32, goal: Vec2) -> bool {
    let limits = &limits(&MotionConfig::default());
    let field = Field::division_b();
    let me = sim.robot(TeamColor::Blue, driver).unwrap();
    let trajectory = calc_motion_2d(me.pos, me.vel, goal, limits);
    let mut future = sim.clone();
    let mut movers = movers.to_vec();
    future.set_robot_present(TeamColor::Blue, driver, false);
    let start = future.time();
    let mut next_control = start;
    loop {
        let t = future.time() - start;
        let p = trajectory.position_at(t);
        if field.in_our_defense_area(p, 0.1) || field.in_their_defense_area(p, 0.1) {
            return false;
        }
        if future
            .robots()
            .iter()
            .filter(|r| r.present)
            .any(|r| (r.pos - p).norm() < ROBOT_CLEARANCE)
        {
            return false;
        }
        if t > trajectory.duration() {
            return true;
        }
        if future.time() >= next_control - 1e-9 {
            next_control += CONTROL_DT;
            command_movers(&mut future, &mut movers, Vec::new());
        }
        future.step(PHYSICS_DT);
    }
}

pub struct Arrival {
    pub predicted: f64,
    pub rotation: f64,
    pub actual: Option<f64>,
    pub free_at_start: bool,
}

/// What one run of the random-pose drive measured.
pub struct PosesReport {
    pub arrivals: Vec<Arrival>,
    pub min_clearance: f64,
    /// Physics steps in which the driver touched another robot.
    pub collisions: usize,
    pub control: ControlTimer,
}

impl PosesReport {
    pub fn ratios(&self, free_at_start: bool) -> Vec<f64> {
        let mut r: Vec<f64> = self
            .arrivals
            .iter()
            .filter(|a| a.free_at_start == free_at_start)
            .map(|a| a.actual.map_or(f64::INFINITY, |t| t / a.predicted))
            .collect();
        r.sort_by(f64::total_cmp);
        r
    }

    pub fn summary(&self) -> String {
        let describe = |v: &[f64]| {
            format!(
                "n {} min {:.3} p10 {:.3} p50 {:.3} p90 {:.3} p95 {:.3} max {:.3}",
                v.len(),
                percentile(v, 0.0),
                percentile(v, 0.1),
                percentile(v, 0.5),
                percentile(v, 0.9),
                percentile(v, 0.95),
                percentile(v, 1.0)
            )
        };
        let counted = self.ratios(true);
        let within = counted.iter().filter(|r| **r <= 1.1).count();
        let turn_bound = self
            .arrivals
            .iter()
            .filter(|a| a.free_at_start && a.rotation > a.predicted)
            .count();
        let arrived = self.arrivals.iter().filter(|a| a.actual.is_some()).count();
        format!(
            "arrived {arrived}/{}; closest centre distance {:.4} m; physics steps in contact {}\n\
             time / time_2d, straight path free: {}\n  within 10%: {within}/{}; turn longer than \
             the move: {turn_bound}\ntime / time_2d, straight path blocked: {}\ncontrol: {} calls, mean \
             {:.1} us",
            self.arrivals.len(),
            self.min_clearance,
            self.collisions,
            describe(&counted),
            counted.len(),
            describe(&self.ratios(false)),
            self.control.calls,
            self.control.mean_us()
        )
    }
}

/// Motion's state with its random waypoints drawn from `motion_seed` (0: motion's default).
/// Another motion seed drives equally well but differently: the spread of a closed-loop figure
/// over motion seeds is how far it moves by chance.
pub fn motion_state(motion_seed: u64) -> MotionState {
    MotionState::new(motion::DEFAULT_SEED ^ motion_seed.wrapping_mul(0x9E37_79B9_7F4A_7C15))
}

/// The driver (blue 1) goes to `goals` random poses (in the field, 0.2 m clear of the defense
/// areas, off the movers' lanes, at least 0.5 m from the previous one, any heading) among six
/// robots that move back and forth at 1 m/s; `seed` chooses the poses and where the movers
/// start on their lines, `motion_seed` motion's random waypoints (see `motion_state`). A pose
/// is reached within 5 cm and 0.1 rad, below 0.1 m/s.
pub fn drive_to_random_poses(trial: Trial, goals: usize) -> PosesReport {
    let Trial { seed, motion_seed, .. } = trial;
    const DRIVER: u32 = 1;
    const LANE_CLEARANCE: f64 = 0.35;
    let config = MotionConfig::default();
    let limits = limits(&config);
    let mut rng = SplitMix64::new(seed);
    let mut sim = trial.simulator();
    keep_only(&mut sim, &[DRIVER, 2], &[0, 1, 2, 3, 4]);
    // Ball out of the way, in the run-off area beyond a corner.
    sim.teleport_ball(Vec2::new(4.65, -3.15), Vec2::zeros());
    // Six robots on straight lines that do not cross each other (1 m/s, reversing at the
    // ends with the simulator's 4 m/s^2, so about 0.125 m beyond them).
    let line = |team, id, a: (f64, f64), b: (f64, f64), start: f64| {
        let (a, b) = (Vec2::new(a.0, a.1), Vec2::new(b.0, b.1));
        (
            Mover {
                team,
                id,
                a,
                b,
                toward_b: true,
            },
            a + (b - a) * start,
        )
    };
    let mut movers = vec![
        line(TeamColor::Yellow, 0, (-2.5, 2.0), (2.5, 2.0), rng.uniform(0.0, 1.0)),
        line(TeamColor::Yellow, 1, (2.5, -2.0), (-2.5, -2.0), rng.uniform(0.0, 1.0)),
        line(TeamColor::Yellow, 2, (-1.5, -1.3), (-1.5, 1.3), rng.uniform(0.0, 1.0)),
        line(TeamColor::Yellow, 3, (1.5, 1.3), (1.5, -1.3), rng.uniform(0.0, 1.0)),
        line(TeamColor::Yellow, 4, (-0.8, 0.0), (0.8, 0.0), rng.uniform(0.0, 1.0)),
        line(TeamColor::Blue, 2, (-3.0, 2.6), (-3.0, -2.6), rng.uniform(0.0, 1.0)),
    ];
    for (m, start) in &mut movers {
        let dir = (m.b - m.a).normalize();
        teleport(
            &mut sim,
            Placement::at_rest(m.team, m.id, *start, 0.0).moving(dir * Mover::SPEED),
        );
    }
    let mut movers: Vec<Mover> = movers.into_iter().map(|(m, _)| m).collect();
    teleport(
        &mut sim,
        Placement::at_rest(TeamColor::Blue, DRIVER, Vec2::new(-4.0, 2.6), 0.0),
    );

    let field = Field::division_b();
    let mut state = motion_state(motion_seed);
    let mut arrivals: Vec<Arrival> = Vec::new();
    let mut min_clearance = f64::INFINITY;
    let mut collisions = 0usize;
    let mut control = ControlTimer::default();
    for _ in 0..goals {
        let driver = sim.robot(TeamColor::Blue, DRIVER).unwrap().pos;
        // A pose in the field, outside the defense areas (0.2 m clear, so the legal target is
        // the goal itself), at least 0.5 m away, and where a robot can stay: off the movers'
        // lanes (0.35 m from their lines, which they overrun by 0.125 m when reversing).
        let goal = loop {
            let p = Vec2::new(rng.uniform(-4.3, 4.3), rng.uniform(-2.8, 2.8));
            let off_lanes = movers.iter().all(|m| {
                let dir = (m.b - m.a).normalize();
                let (a, b) = (m.a - dir * 0.125, m.b + dir * 0.125);
                domain::geometry::distance_to_segment(p, a, b) >= LANE_CLEARANCE
            });
            if !field.in_our_defense_area(p, 0.2)
                && !field.in_their_defense_area(p, 0.2)
                && (p - driver).norm() >= 0.5
                && off_lanes
            {
                break p;
            }
        };
        let heading = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
        let start = sim.time();
        let world = world_of(&sim, Situation::Play);
        let me = world.our_robot(DRIVER as u8).copied().unwrap();
        let predicted = time_2d(me.pos, me.vel, goal, &limits);
        let rotation = calc_rotation(me.orientation, me.angular_vel, heading, &limits).duration();
        let free_at_start = straight_path_free(&sim, &movers, DRIVER, goal);
        let plan = Plan {
            time: start,
            robots: vec![RobotPlan {
                id: DRIVER as u8,
                skill: Skill::GoTo,
                target: goal,
                orientation: heading,
                ..RobotPlan::default()
            }],
        };
        let deadline = start + (3.0 * predicted).max(predicted + 5.0);
        let mut next_control = start;
        let mut actual = None;
        while sim.time() < deadline && actual.is_none() {
            if sim.time() >= next_control - 1e-9 {
                next_control += CONTROL_DT;
                let world = world_of(&sim, Situation::Play);
                let commands = control.run(&mut state, inputs(&sim, &world, &plan), &config);
                let blue = commands
                    .iter()
                    .filter(|c| u32::from(c.id) == DRIVER)
                    .map(local)
                    .collect();
                command_movers(&mut sim, &mut movers, blue);
            }
            sim.step(PHYSICS_DT);
            let me = sim.robot(TeamColor::Blue, DRIVER).unwrap();
            for other in sim
                .robots()
                .iter()
                .filter(|r| r.present && !(r.team == TeamColor::Blue && r.id == DRIVER))
            {
                let d = (other.pos - me.pos).norm();
                min_clearance = min_clearance.min(d);
                if d <= ROBOT_CONTACT + 1e-6 {
                    collisions += 1;
                }
            }
            let arrived = (me.pos - goal).norm() < 0.05
                && wrap_angle(me.orientation - heading).abs() < 0.1
                && me.vel.norm() < 0.1;
            if arrived {
                actual = Some(sim.time() - start);
            }
        }
        arrivals.push(Arrival {
            predicted,
            rotation,
            actual,
            free_at_start,
        });
    }

    PosesReport {
        arrivals,
        min_clearance,
        collisions,
        control,
    }
}

/// What `run_ours` runs.
pub struct Run<'a> {
    pub seconds: f64,
    /// The situation motion sees; `None`: the simulator referee's.
    pub situation: Option<Situation>,
    /// The plan for the world of each frame.
    pub plans: &'a dyn Fn(&World) -> Plan,
    /// Motion is told a command latency this much off the simulator's (s): a latency
    /// misjudged in calibration.
    pub latency_error: f64,
}

/// Runs our blue robots under `motion`, observing every physics step with
/// `observe(sim, state)`.
pub fn run_ours(
    sim: &mut Simulator,
    state: &mut MotionState,
    run: Run<'_>,
    observe: &mut dyn FnMut(&Simulator, &MotionState),
) {
    let config = MotionConfig::default();
    let mut timer = ControlTimer::default();
    let end = sim.time() + run.seconds;
    let mut next_control = sim.time();
    while sim.time() < end - 1e-9 {
        if sim.time() >= next_control - 1e-9 {
            next_control += CONTROL_DT;
            let situation = run
                .situation
                .unwrap_or_else(|| Situation::from_referee(&sim.referee_state(), Color::Blue));
            let world = world_of(sim, situation);
            let plan = (run.plans)(&world);
            let mut inputs = inputs(sim, &world, &plan);
            inputs.command_latency = (inputs.command_latency + run.latency_error).max(0.0);
            let commands = timer.run(state, inputs, &config);
            send_ours(sim, &commands);
        }
        sim.step(PHYSICS_DT);
        observe(sim, state);
    }
}

/// Our commands to the simulator as the radio sends them (robot-local velocities).
pub fn send_ours(sim: &mut Simulator, commands: &[RobotCommand]) {
    let robot_commands = commands.iter().map(local).collect();
    let response = sim.apply_robot_control(TeamColor::Blue, &RobotControl { robot_commands });
    assert!(response.errors.is_empty(), "{:?}", response.errors);
}

/// How one pass ended.
#[derive(Debug, Clone, Copy)]
pub struct PassOutcome {
    /// Initial ball speed (m/s).
    pub speed: f64,
    /// The maximum slack (s) the receiver had at the start (`max_slack_intercept`).
    pub slack: f64,
    /// When the receiver touched the ball (s after the pass), if it did before the ball left
    /// the field.
    pub touched: Option<f64>,
    /// The ball's speed (m/s) at the touch.
    pub touch_speed: f64,
    /// How the receiver touched it.
    pub touch: Option<TouchKind>,
}

/// What a run of passes measured.
pub struct PassReport {
    pub outcomes: Vec<PassOutcome>,
    /// Placements drawn but not played: the receiver off the field or without enough slack.
    pub rejected: usize,
    /// Physics steps in which the receiver's hull was in a defense area or beyond the walls.
    pub violations: usize,
    pub control: ControlTimer,
}

impl PassReport {
    pub fn intercepted(&self) -> usize {
        self.outcomes.iter().filter(|o| o.touched.is_some()).count()
    }

    pub fn summary(&self) -> String {
        let count = |kind| self.outcomes.iter().filter(|o| o.touch == Some(kind)).count();
        let failed: Vec<String> = self
            .outcomes
            .iter()
            .enumerate()
            .filter(|(_, o)| o.touched.is_none())
            .map(|(i, o)| format!("#{i} {:.1} m/s slack {:.2} s", o.speed, o.slack))
            .collect();
        let mut speeds: Vec<f64> = self.outcomes.iter().map(|o| o.speed).collect();
        speeds.sort_by(f64::total_cmp);
        format!(
            "intercepted {}/{} (caught by the dribbler {}, kicked {}, bounced {}); pass speed min {:.1} p50 {:.1} max \
             {:.1} m/s; rejected placements {}; steps in an area or beyond the walls {}; missed: [{}]",
            self.intercepted(),
            self.outcomes.len(),
            count(TouchKind::Dribble),
            count(TouchKind::Kick),
            count(TouchKind::Bounce),
            percentile(&speeds, 0.0),
            percentile(&speeds, 0.5),
            percentile(&speeds, 1.0),
            self.rejected,
            self.violations,
            failed.join(", ")
        )
    }
}

/// After the touch, each pass runs on this long (s), the receiver still under its skill.
pub const AFTER_TOUCH: f64 = 1.5;

/// The slack a receiver must have on a pass for it to be played: strategy passes only where
/// the receiver gets there first.
pub const PASS_SLACK: f64 = 0.3;

/// `passes` passes of random speed (2-6 m/s, sliding from the kick) and direction, each from a
/// random spot in the field, to blue 1 standing at rest 0.3-1.5 m off the ball's path with any
/// heading, and with at least `PASS_SLACK` to get on the path (`max_slack_intercept`). The
/// receiver runs `skill` (`Receive`, or `Intercept` toward their goal at 4 m/s). A pass is
/// intercepted when the receiver touches the ball before it leaves the field (or 8 s pass).
/// `motion_seed` as in `drive_to_random_poses`.
pub fn receive_passes(trial: Trial, passes: usize, skill: Skill) -> PassReport {
    let Trial { seed, motion_seed, .. } = trial;
    const RECEIVER: u32 = 1;
    let config = MotionConfig::default();
    let limits = limits(&config);
    let field = Field::division_b();
    let area = FieldRect::from_field(&field, 0.0);
    let model = ball_model();
    let mut rng = SplitMix64::new(seed);
    let mut sim = trial.simulator();
    keep_only(&mut sim, &[RECEIVER], &[]);
    let mut state = motion_state(motion_seed);
    let mut report = PassReport {
        outcomes: Vec::new(),
        rejected: 0,
        violations: 0,
        control: ControlTimer::default(),
    };
    let kind = if skill == Skill::Intercept {
        InterceptKind::Redirect
    } else {
        InterceptKind::Receive
    };
    while report.outcomes.len() < passes {
        // The speed first, then placements until one is playable: the played speeds stay
        // uniform (fast passes need the receiver nearer the path).
        let speed = rng.uniform(2.0, 6.0);
        let (origin, direction, receiver, heading, slack) = loop {
            let origin = Vec2::new(rng.uniform(-4.0, 4.0), rng.uniform(-2.7, 2.7));
            let angle = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
            let (along, lateral, heading) = (
                rng.uniform(0.3, 0.8),
                rng.uniform(0.3, 1.5) * if rng.uniform(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 },
                rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
            );
            let direction = Vec2::new(angle.cos(), angle.sin());
            let reach = area.exit_distance(origin, direction).min(model.total_distance(speed));
            let receiver = origin + direction * (along * reach) + Vec2::new(-direction.y, direction.x) * lateral;
            let placeable = reach >= 2.0
                && FieldRect::from_field(&field, -0.2).contains(receiver)
                && !field.in_our_defense_area(receiver, 0.2)
                && !field.in_their_defense_area(receiver, 0.2)
                && !field.in_our_defense_area(origin, 0.1)
                && !field.in_their_defense_area(origin, 0.1);
            let start = RobotState {
                id: RECEIVER as u8,
                pos: receiver,
                orientation: heading,
                ..RobotState::default()
            };
            let ball = MovingBall {
                pos: origin,
                vel: direction * speed,
                phase: BallPhase::Sliding { kick_speed: speed },
            };
            let query = InterceptQuery {
                limits,
                ball_model: model,
                ..InterceptQuery::new(start, ball, Vec2::new(4.5, 0.0), kind)
            };
            let slack = max_slack_intercept(&query).map_or(f64::NEG_INFINITY, |i| i.slack);
            if placeable && slack >= PASS_SLACK {
                break (origin, direction, receiver, heading, slack);
            }
            report.rejected += 1;
        };
        teleport(
            &mut sim,
            Placement::at_rest(TeamColor::Blue, RECEIVER, receiver, heading),
        );
        sim.teleport_ball(origin, direction * speed);
        let plan = Plan {
            time: sim.time(),
            robots: vec![RobotPlan {
                id: RECEIVER as u8,
                skill,
                target: receiver,
                orientation: heading,
                kick_target: Vec2::new(4.5, 0.0),
                kick_speed: 4.0,
                dribbler: 1.0,
                ..RobotPlan::default()
            }],
        };
        let kicked = sim.time();
        let mut next_control = kicked;
        let mut outcome = PassOutcome {
            speed,
            slack,
            touched: None,
            touch_speed: 0.0,
            touch: None,
        };
        // Until the touch (or the ball leaves the field), then on for `AFTER_TOUCH`: the
        // receiver keeps out of the defense areas and inside the walls all along.
        let mut end = kicked + 8.0;
        while sim.time() < end && (outcome.touched.is_some() || area.contains(sim.ball().pos)) {
            if sim.time() >= next_control - 1e-9 {
                next_control += CONTROL_DT;
                let world = world_of(&sim, Situation::Play);
                let commands = report.control.run(&mut state, inputs(&sim, &world, &plan), &config);
                send_ours(&mut sim, &commands);
            }
            let ball_speed = sim.ball().vel.norm();
            sim.step(PHYSICS_DT);
            let me = sim.robot(TeamColor::Blue, RECEIVER).unwrap().pos;
            let hull_in_area =
                field.in_our_defense_area(me, ROBOT_RADIUS) || field.in_their_defense_area(me, ROBOT_RADIUS);
            let beyond_walls = !FieldRect::from_field(&field, field.boundary_width - ROBOT_RADIUS).contains(me);
            report.violations += usize::from(hull_in_area || beyond_walls);
            match sim.last_touch() {
                Some((touch, at))
                    if outcome.touched.is_none()
                        && at > kicked
                        && touch.team == TeamColor::Blue
                        && touch.id == RECEIVER =>
                {
                    outcome.touched = Some(at - kicked);
                    outcome.touch_speed = ball_speed;
                    outcome.touch = Some(touch.kind);
                    end = sim.time() + AFTER_TOUCH;
                }
                _ => {}
            }
        }
        report.outcomes.push(outcome);
    }
    report
}

/// Where a kick starts: blue 0 at rest `distance` (m) from a resting ball, facing it,
/// `bearing` (rad) round the ball from straight behind it for a kick toward +x.
#[derive(Debug, Clone, Copy)]
pub struct KickStart {
    pub bearing: f64,
    pub distance: f64,
}

/// How a kick from a `KickStart` went.
#[derive(Debug, Clone, Copy)]
pub struct KickOutcome {
    /// When blue 0 kicked the ball (s from the start), if it did within `KICK_TIMEOUT`.
    pub kicked: Option<f64>,
    /// How far the ball's way 50 ms after the kick is off the aim (rad).
    pub direction_error: f64,
    /// The ball's speed 50 ms after the kick (m/s).
    pub speed: f64,
    /// Blue 0 took the ball on its dribbler before the kick.
    pub dribbled: bool,
    /// How far the ball got from where it lay before the kick (m).
    pub moved: f64,
}

/// A kick not made within this (s) is not made.
pub const KICK_TIMEOUT: f64 = 4.0;
/// The kick's target, seen from the ball, and its speed (m/s).
pub const KICK_AIM: Vec2 = Vec2::new(3.0, 0.0);
pub const KICK_SPEED: f64 = 4.0;

/// Blue 0, alone, told to `Kick` a resting ball at (0, 0.5) toward `KICK_AIM` from `start`.
pub fn kick_from(trial: Trial, start: KickStart) -> KickOutcome {
    const KICKER: u32 = 0;
    let ball = Vec2::new(0.0, 0.5);
    let mut sim = trial.simulator();
    keep_only(&mut sim, &[KICKER], &[]);
    sim.teleport_ball(ball, Vec2::zeros());
    let offset = domain::geometry::rotate(Vec2::new(-start.distance, 0.0), start.bearing);
    let robot = ball + offset;
    let facing = (-offset).y.atan2(-offset.x);
    teleport(&mut sim, Placement::at_rest(TeamColor::Blue, KICKER, robot, facing));
    let mut state = motion_state(trial.motion_seed);
    let plans = move |world: &World| Plan {
        time: world.time,
        robots: vec![RobotPlan {
            id: KICKER as u8,
            skill: Skill::Kick,
            target: ball,
            kick_target: ball + KICK_AIM,
            kick_speed: KICK_SPEED,
            ..RobotPlan::default()
        }],
    };
    let began = sim.time();
    let mut kicked: Option<f64> = None;
    let mut after: Option<(f64, Vec2)> = None;
    let (mut dribbled, mut moved) = (false, 0.0_f64);
    run_ours(
        &mut sim,
        &mut state,
        Run {
            seconds: KICK_TIMEOUT + 0.1,
            situation: Some(Situation::Play),
            plans: &plans,
            latency_error: 0.0,
        },
        &mut |sim, _| {
            if let Some((touch, at)) = sim.last_touch() {
                if kicked.is_none() && touch.kind == TouchKind::Kick && touch.team == TeamColor::Blue {
                    kicked = Some(at - began);
                }
                dribbled |= kicked.is_none() && touch.kind == TouchKind::Dribble;
            }
            if kicked.is_none() {
                moved = moved.max((sim.ball().pos - ball).norm());
            }
            if let (Some(k), None) = (kicked, after) {
                if sim.time() - began >= k + 0.05 {
                    after = Some((sim.time(), sim.ball().vel));
                }
            }
        },
    );
    let vel = after.map_or(Vec2::zeros(), |(_, v)| v);
    KickOutcome {
        kicked: kicked.filter(|&k| k <= KICK_TIMEOUT),
        direction_error: wrap_angle(vel.y.atan2(vel.x) - KICK_AIM.y.atan2(KICK_AIM.x)).abs(),
        speed: vel.norm(),
        dribbled,
        moved,
    }
}
