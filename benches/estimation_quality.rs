//! Estimation quality against the built-in simulator, in one process (algorithms.md section 9):
//! the simulator's camera packets, encoded as on the wire, go through `vision::decode_vision`
//! into `estimator::Estimator`, and its worlds are compared with the simulator's truth.
//!
//! - Ball prediction: many rolling and freshly kicked balls (a robot kicks a ball at rest).
//!   Every published world's ball is predicted 0.1 / 0.5 / 1.0 s ahead with the `BallModel`
//!   and the estimator's phase, and compared with where the simulated ball really is then.
//!   Samples whose target time lies after the ball met a wall are left out.
//! - Robots: 11 robots a team on paths (steps, lines, circles, turning), ours commanded with
//!   robot-local velocities that the estimator also receives; position and velocity errors at
//!   the world's time and predicted ahead, with and without the commands.
//! - Time per estimator update (four camera frames of 22 robots and a ball, then the world),
//!   replayed from the robot run: median over timed batches.
//!
//! The stack clock is the simulator's clock; the simulator is stepped by 1 ms and packets are
//! taken out every step, as the real-time loop would deliver them. Seeded and deterministic
//! (the timings aside). `cargo bench -p benches --bench estimation_quality [-- --realistic]`
//! (`--realistic`: the simulator's `realistic` preset, its robots, ball and kicks off the
//! stack's models; the estimator is told the robots' lag, as a team calibrates it;
//! `--calibrated`: the ball model first fitted to 16 kicks of the same game, and the estimator
//! told it).

use benches::{date, machine};
use domain::ball::{BallModel, BallPhase};
use domain::game::Color;
use domain::geometry::rotate;
use domain::random::SplitMix64;
use domain::vision::CameraDetections;
use domain::{RobotCommand, Vec2, World};
use estimator::{CommandModel, Estimator, Flush, Kick, Team};
use prost::Message;
use proto::sim::{SimulatorCommand, SimulatorControl, TeleportBall};
use simulator::{ActuatorCommand, BallMotion, MotionRequest, Simulator, SimulatorSetup, TeamColor};
use stack_config::{Division, EstimatorConfig, Preset, SimulatorConfig};
use std::time::Instant;
use vision::decode_vision;

const MAX_PACKET_BYTES: usize = 65_000;
const SEED: u64 = 2014;
const HORIZONS: [f64; 3] = [0.1, 0.5, 1.0];
const KICKED_TRIALS: usize = 80;
const ROLLING_TRIALS: usize = 80;
const ROBOT_RUN_S: f64 = 12.0;
/// Robot worlds before this are not judged (tracks confirm, filters settle).
const ROBOT_WARM_UP_S: f64 = 1.0;
const FOLLOW_GAIN: f64 = 3.0;
const TIMING_BATCH: usize = 50;
const TIMING_PASSES: usize = 12;

#[derive(Debug, Default, Clone, Copy)]
struct Rms {
    n: usize,
    sum_sq: f64,
    max: f64,
}

impl Rms {
    fn add(&mut self, e: f64) {
        self.n += 1;
        self.sum_sq += e * e;
        self.max = self.max.max(e.abs());
    }

    fn rms(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            (self.sum_sq / self.n as f64).sqrt()
        }
    }

    fn cm(&self) -> String {
        if self.n == 0 {
            "-".into()
        } else {
            format!("{:.2}", self.rms() * 100.0)
        }
    }
}

fn team() -> Team {
    Team {
        color: Color::Blue,
        goal_on_negative_x: true,
        frame_rate_hz: 60.0,
    }
}

/// The truth after one physics step.
#[derive(Debug, Clone)]
struct Truth {
    ball: Vec2,
    ball_vel: Vec2,
    sliding: bool,
    /// (blue, id, position, velocity) of every robot present.
    robots: Vec<(bool, u32, Vec2, Vec2)>,
}

/// A world as the process publishes it, with what else the bench needs about it.
struct Published {
    /// The capture instant the world holds at (the simulator's clock).
    at: f64,
    /// One world per estimator of the rig.
    worlds: Vec<World>,
    /// The same, predicted further ahead by each of `Rig::ahead`.
    ahead: Vec<Vec<World>>,
    phase: Option<BallPhase>,
    kick: Option<Kick>,
}

/// What the estimator process does, in order, for the timing replay.
#[derive(Clone)]
enum Event {
    Push(CameraDetections, f64),
    Poll(f64),
    World(f64),
    Commands(Vec<RobotCommand>, f64),
    Geometry(domain::Field, Option<BallModel>),
}

/// The simulator stepped by 1 ms, its packets decoded into estimators as the process does.
struct Rig {
    sim: Simulator,
    estimators: Vec<Estimator>,
    deadline: Option<f64>,
    history: Vec<Truth>,
    keep_robots: bool,
    ahead: Vec<f64>,
    events: Option<Vec<Event>>,
}

impl Rig {
    fn new(config: SimulatorConfig, estimators: Vec<Estimator>, keep_robots: bool) -> Rig {
        let sim = Simulator::new(SimulatorSetup::new(config, TeamColor::Blue), SEED);
        let mut rig = Rig {
            sim,
            estimators,
            deadline: None,
            history: Vec::new(),
            keep_robots,
            ahead: Vec::new(),
            events: None,
        };
        rig.history.push(rig.truth());
        rig
    }

    fn truth(&self) -> Truth {
        let b = self.sim.ball();
        Truth {
            ball: b.pos,
            ball_vel: b.vel,
            sliding: matches!(b.motion, BallMotion::Sliding { .. }),
            robots: if self.keep_robots {
                self.sim
                    .robots()
                    .iter()
                    .filter(|r| r.present)
                    .map(|r| (r.team == TeamColor::Blue, r.id, r.pos, r.vel))
                    .collect()
            } else {
                Vec::new()
            },
        }
    }

    fn now(&self) -> f64 {
        self.sim.time()
    }

    /// Truth at time `t`, interpolated between the physics steps around it.
    fn ball_at(&self, t: f64) -> Option<(Vec2, Vec2, bool)> {
        let i = (t * 1000.0).floor();
        if i < 0.0 || i as usize + 1 >= self.history.len() {
            return None;
        }
        let (a, b) = (&self.history[i as usize], &self.history[i as usize + 1]);
        let f = t * 1000.0 - i;
        Some((
            a.ball + (b.ball - a.ball) * f,
            a.ball_vel + (b.ball_vel - a.ball_vel) * f,
            a.sliding,
        ))
    }

    fn robot_at(&self, t: f64, blue: bool, id: u32) -> Option<(Vec2, Vec2)> {
        let i = (t * 1000.0).floor();
        if i < 0.0 || i as usize + 1 >= self.history.len() {
            return None;
        }
        let f = t * 1000.0 - i;
        let find = |h: &Truth| h.robots.iter().find(|r| r.0 == blue && r.1 == id).map(|r| (r.2, r.3));
        let (a, b) = (find(&self.history[i as usize])?, find(&self.history[i as usize + 1])?);
        Some((a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f))
    }

    /// One physics step, then every due packet into the estimators; the worlds published.
    fn step(&mut self) -> Vec<Published> {
        self.sim.step(0.001);
        let truth = self.truth();
        self.history.push(truth);
        let now = self.now();
        let mut published = Vec::new();
        for packet in self.sim.camera_packets() {
            let bytes = packet.encode_to_vec();
            let decoded = decode_vision(&bytes, now, MAX_PACKET_BYTES).expect("the simulator's packets decode");
            if let Some((field, model)) = decoded.geometry {
                if let Some(events) = &mut self.events {
                    events.push(Event::Geometry(field, model));
                }
                for e in &mut self.estimators {
                    e.set_geometry(field, model);
                }
            }
            let Some(d) = decoded.detection else { continue };
            if let Some(events) = &mut self.events {
                events.push(Event::Push(d.clone(), now));
            }
            // The estimators differ in their filter settings, not in what they accept or when.
            let mut flush = None;
            for e in &mut self.estimators {
                flush = e.push(d.clone(), now).ok();
            }
            // A rejected frame changes nothing: the deadline stays.
            if let Some(flush) = flush {
                if flush.publish.is_some() {
                    published.push(self.publish(now));
                }
                self.deadline = flush.wait_until;
            }
        }
        if self.deadline.is_some_and(|d| now >= d) {
            if let Some(events) = &mut self.events {
                events.push(Event::Poll(now));
            }
            let mut flush = Flush::default();
            for e in &mut self.estimators {
                flush = e.poll(now);
            }
            if flush.publish.is_some() {
                published.push(self.publish(now));
            }
            self.deadline = flush.wait_until;
        }
        published
    }

    fn publish(&mut self, now: f64) -> Published {
        if let Some(events) = &mut self.events {
            events.push(Event::World(now));
        }
        let worlds = self.estimators.iter().map(|e| e.world(now)).collect();
        let ahead = self
            .ahead
            .iter()
            .map(|h| self.estimators.iter().map(|e| e.world(now + h)).collect())
            .collect();
        let e = &self.estimators[0];
        Published {
            at: e.world_capture_time(now),
            worlds,
            ahead,
            phase: e.ball_phase(now),
            kick: e.last_kick(),
        }
    }

    fn run_for(&mut self, seconds: f64) -> Vec<Published> {
        let end = self.now() + seconds;
        let mut all = Vec::new();
        while self.now() < end - 1e-9 {
            all.extend(self.step());
        }
        all
    }
}

/// The simulator's preset: `realistic` with `--realistic`, else `ideal`.
fn preset() -> Preset {
    if std::env::args().any(|a| a == "--realistic") {
        Preset::Realistic
    } else {
        Preset::Ideal
    }
}

/// The ball the simulator of the ball run really has.
fn ball_truth() -> BallModel {
    let truth = Simulator::new(SimulatorSetup::new(ball_config(), TeamColor::Blue), SEED)
        .physics_params()
        .ball;
    BallModel {
        acc_slide: truth.acc_slide,
        acc_roll: truth.acc_roll,
        k_switch: truth.k_switch,
    }
}

fn ball_config() -> SimulatorConfig {
    let mut config = SimulatorConfig {
        preset: preset(),
        division: Division::A,
        robots_per_team: 1,
        scripted_opponent: false,
        ..SimulatorConfig::default()
    };
    // One long half: the trials outlast the default half, and in the break's HALT the robots
    // (the kicker too) do not act on their commands.
    config.referee.half_duration_s = 1e6;
    config.referee.fouls = false;
    config.referee.no_progress_s = 1e6;
    config
}

/// Errors of the ball prediction, per horizon: with the estimator's phase, and always as rolling
/// (the old behaviour).
#[derive(Default, Clone, Copy)]
struct Horizons {
    now: Rms,
    phase: [Rms; 3],
    rolling: [Rms; 3],
}

impl Horizons {
    fn merge(&mut self, other: &Horizons) {
        for (a, b) in [(&mut self.now, other.now)]
            .into_iter()
            .chain(self.phase.iter_mut().zip(other.phase))
            .chain(self.rolling.iter_mut().zip(other.rolling))
        {
            a.n += b.n;
            a.sum_sq += b.sum_sq;
            a.max = a.max.max(b.max);
        }
    }
}

#[derive(Default)]
struct BallStats {
    rolling: Horizons,
    /// Kicked balls, [kicker's command unknown, known].
    kicked: [Horizons; 2],
    /// Kicked balls by time since the kick: < 50 ms, 50-150 ms, >= 150 ms; [unknown, known].
    kicked_by_age: [[Horizons; 3]; 2],
    /// Kicked balls in worlds that have / have not detected the kick yet, both kinds.
    kicked_seen: [Horizons; 2],
    kicks: usize,
    detected: usize,
    frames_to_detect: Vec<usize>,
    frames_to_confirm: Vec<usize>,
    kick_speed_error: Rms,
    kick_direction_error_deg: Rms,
    kicker_named: usize,
    false_kicks: usize,
    phase_right: usize,
    phase_judged: usize,
}

/// A kicked or rolling ball: judged from `judge_from` until it nears a wall or changes
/// direction (a bounce), at most `duration` after the start.
/// A kicked ball is kicked by our robot 0; with `commanded` the estimator gets the command.
fn ball_trial(rig: &mut Rig, rng: &mut SplitMix64, kicked: bool, commanded: bool, stats: &mut BallStats) {
    let model = *rig.estimators[0].ball_model();
    let old_ball = rig.sim.ball().pos;
    let (wall_x, wall_y) = (rig.sim.field().wall_x(), rig.sim.field().wall_y());
    // Past the field lines the referee places the ball elsewhere.
    let (line_x, line_y) = (rig.sim.field().half_length(), rig.sim.field().half_width());
    // A start at least 1 m from the previous ball (a nearer jump would look like a kick),
    // heading roughly toward the middle of the field.
    let start = loop {
        let p = Vec2::new(rng.uniform(-4.5, 4.5), rng.uniform(-3.2, 3.2));
        if (p - old_ball).norm() > 1.0 {
            break p;
        }
    };
    let toward_centre = (-start.y).atan2(-start.x);
    let heading = toward_centre + rng.uniform(-1.0, 1.0);
    let direction = Vec2::new(heading.cos(), heading.sin());
    let speed = if kicked {
        rng.uniform(1.5, 6.5)
    } else {
        rng.uniform(0.5, 3.0)
    };
    let kick_before = rig.estimators[0].last_kick().map(|k| k.detected);
    let kicks_before = rig.estimators[0].kicks();
    let (t_start, judge_from, mut worlds) = if kicked {
        let params = *rig.sim.physics_params();
        let touch = params.robot.body.front_distance + params.ball.radius + 0.005;
        // The ball lies still while the estimator finds it again, then the kicker comes up to
        // it (a ball touching a robot's front can be hidden from the cameras behind: a ball
        // placed there at once might never be seen); the kick comes at any moment of a camera
        // period.
        rig.sim
            .teleport_robot(TeamColor::Blue, 0, start - direction * (touch + 0.3), heading);
        rig.sim.teleport_ball(start, Vec2::zeros());
        rig.run_for(0.4);
        rig.sim
            .teleport_robot(TeamColor::Blue, 0, start - direction * touch, heading);
        rig.run_for(0.2 + rng.uniform(0.0, 1.0 / 60.0));
        let kick = ActuatorCommand {
            kick_speed: speed,
            ..ActuatorCommand::stop()
        };
        assert!(rig.sim.command_robot(TeamColor::Blue, 0, kick));
        let now = rig.now();
        if commanded {
            let command = RobotCommand {
                kick_speed: speed,
                ..RobotCommand::stop(0)
            };
            rig.estimators[0].set_commands(&[command], now);
        }
        let mut worlds = Vec::new();
        while rig.sim.ball().vel.norm() == 0.0 {
            worlds.extend(rig.step());
            assert!(rig.now() < 1e6 && worlds.len() < 10, "the kick happened");
        }
        rig.sim.command_robot(TeamColor::Blue, 0, ActuatorCommand::stop());
        if commanded {
            let now = rig.now();
            rig.estimators[0].set_commands(&[RobotCommand::stop(0)], now);
        }
        // The kick happened during the last step.
        let t_kick = rig.now() - 0.0005;
        (t_kick, t_kick, worlds)
    } else {
        // Keep the robot out of the way.
        rig.sim
            .teleport_robot(TeamColor::Blue, 0, Vec2::new(-wall_x + 0.2, -wall_y + 0.2), 0.0);
        let v = direction * speed;
        rig.sim.apply_simulator_command(&SimulatorCommand {
            control: Some(SimulatorControl {
                teleport_ball: Some(TeleportBall {
                    x: Some(start.x as f32),
                    y: Some(start.y as f32),
                    z: Some(0.0),
                    vx: Some(v.x as f32),
                    vy: Some(v.y as f32),
                    vz: Some(0.0),
                    teleport_safely: None,
                    roll: Some(true),
                    by_force: None,
                }),
                teleport_robot: vec![],
                simulation_speed: None,
            }),
            config: None,
        });
        let t = rig.now();
        (t, t + 0.3, Vec::new())
    };
    // Run on until the ball nears the field lines or is deflected, or for 2.5 s. Deflected:
    // off the direction the ball really left in (a realistic kick scatters) by 2 degrees.
    let left_along = {
        let v = rig.sim.ball().vel;
        if v.norm() > 1e-6 {
            v.normalize()
        } else {
            direction
        }
    };
    let mut clean_until = t_start + 2.5;
    while rig.now() < t_start + 2.5 {
        worlds.extend(rig.step());
        let b = rig.sim.ball();
        let near_wall = b.pos.x.abs() > line_x - 0.15 || b.pos.y.abs() > line_y - 0.15;
        let deflected = b.vel.norm() > 1e-6 && b.vel.normalize().dot(&left_along) < 0.9994;
        if near_wall || deflected {
            clean_until = rig.now() - 0.001;
            break;
        }
    }

    // Kick detection.
    if kicked {
        stats.kicks += 1;
        let after: Vec<&Published> = worlds.iter().filter(|p| p.at >= t_start).collect();
        // Kick times are on the stack clock, whose offset to the capture clock drifts a little.
        let new_kick = |p: &Published| {
            p.kick
                .filter(|k| kick_before.is_none_or(|before| (k.detected - before).abs() > 0.005))
        };
        // Camera frames captured after the kick up to the one of the world (captures are at
        // k / 60 s).
        let frames_since_kick = |p: &Published| ((p.at * 60.0 + 1e-6).floor() - (t_start * 60.0).floor()) as usize;
        if let Some(first) = after.iter().find(|p| new_kick(p).is_some()) {
            stats.detected += 1;
            stats.frames_to_detect.push(frames_since_kick(first));
            if let Some(p) = after.iter().find(|p| new_kick(p).is_some_and(|k| k.confirmed)) {
                stats.frames_to_confirm.push(frames_since_kick(p));
            }
            // The kick speed once settled (0.3 s after the kick, or the last world judged).
            let settled = after
                .iter()
                .rev()
                .find(|p| p.at <= (t_start + 0.3).min(clean_until))
                .and_then(|p| new_kick(p));
            if let Some(k) = settled {
                stats.kick_speed_error.add(k.speed - speed.min(6.5));
                stats.kicker_named += usize::from(k.robot == Some((domain::Team::Ours, 0)));
            }
            if let Some(b) = after
                .iter()
                .rev()
                .find(|p| p.at <= (t_start + 0.3).min(clean_until))
                .and_then(|p| p.worlds[0].ball)
            {
                let angle = (b.vel.y.atan2(b.vel.x) - heading + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
                stats.kick_direction_error_deg.add(angle.to_degrees());
            }
        }
    } else {
        let new_kicks = rig.estimators[0].kicks() - kicks_before;
        stats.false_kicks += new_kicks as usize;
    }

    // Prediction errors.
    for p in worlds.iter().filter(|p| p.at >= judge_from && p.at <= clean_until) {
        let Some(ball) = p.worlds[0].ball else { continue };
        let phase = p.phase.unwrap_or(BallPhase::Rolling);
        let age = p.at - t_start;
        let add = |h: &mut Horizons| {
            if let Some((truth, _, _)) = rig.ball_at(p.at) {
                h.now.add((ball.pos - truth).norm());
            }
            for (k, &dt) in HORIZONS.iter().enumerate() {
                if p.at + dt > clean_until {
                    continue;
                }
                let Some((truth, _, _)) = rig.ball_at(p.at + dt) else {
                    continue;
                };
                let (with_phase, _) = model.predict(ball.pos, ball.vel, phase, dt);
                let (as_rolling, _) = model.predict(ball.pos, ball.vel, BallPhase::Rolling, dt);
                h.phase[k].add((with_phase - truth).norm());
                h.rolling[k].add((as_rolling - truth).norm());
            }
        };
        if kicked {
            add(&mut stats.kicked[usize::from(commanded)]);
            let bucket = if age < 0.05 {
                0
            } else if age < 0.15 {
                1
            } else {
                2
            };
            add(&mut stats.kicked_by_age[usize::from(commanded)][bucket]);
            let seen = p
                .kick
                .is_some_and(|k| kick_before.is_none_or(|before| (k.detected - before).abs() > 0.005));
            add(&mut stats.kicked_seen[usize::from(seen)]);
            if age >= 0.05 {
                if let Some((_, vel, sliding)) = rig.ball_at(p.at) {
                    if vel.norm() > 0.05 {
                        let said_sliding = matches!(p.phase, Some(BallPhase::Sliding { .. }));
                        stats.phase_judged += 1;
                        stats.phase_right += usize::from(said_sliding == sliding);
                    }
                }
            }
        } else {
            add(&mut stats.rolling);
        }
    }
}

/// Kicks recorded to calibrate the ball model with `--calibrated`.
const CALIBRATION_KICKS: usize = 16;

/// With `--calibrated`: the ball model fitted to kicks of this game recorded first, as a team
/// calibrates before a match (`supervisor calibrate`), and the estimator told it.
fn calibrated() -> bool {
    std::env::args().any(|a| a == "--calibrated")
}

/// The ball run, and the ball model the estimator was told when calibrated.
fn ball_prediction() -> (BallStats, Option<BallModel>) {
    let estimator = Estimator::new(EstimatorConfig::default(), team());
    let mut rig = Rig::new(ball_config(), vec![estimator], false);
    rig.sim.set_robot_present(TeamColor::Yellow, 0, false);
    rig.run_for(0.5);
    let mut fitted = None;
    if calibrated() {
        rig.events = Some(Vec::new());
        let mut kicks = SplitMix64::new(SEED ^ 0xCA11);
        for _ in 0..CALIBRATION_KICKS {
            ball_trial(&mut rig, &mut kicks, true, false, &mut BallStats::default());
        }
        let frames: Vec<CameraDetections> = rig
            .events
            .take()
            .unwrap_or_default()
            .into_iter()
            .filter_map(|e| match e {
                Event::Push(d, _) => Some(d),
                _ => None,
            })
            .collect();
        let model = calibration::calibrate(&frames).expect("calibration kicks to fit").model;
        let config = EstimatorConfig {
            ball_model: Some(stack_config::BallModelConfig {
                acc_slide: model.acc_slide,
                acc_roll: model.acc_roll,
                k_switch: model.k_switch,
            }),
            ..EstimatorConfig::default()
        };
        rig.estimators = vec![Estimator::new(config, team())];
        rig.run_for(0.5);
        fitted = Some(model);
    }
    let mut rng = SplitMix64::new(SEED);
    let mut stats = BallStats::default();
    for i in 0..KICKED_TRIALS + ROLLING_TRIALS {
        // Alternate, so that all kinds see the same range of states of the estimator.
        let (kicked, commanded) = (i % 2 == 0, i % 4 == 0);
        ball_trial(&mut rig, &mut rng, kicked, commanded, &mut stats);
    }
    (stats, fitted)
}

/// Where a robot is driven: a reference position and velocity at every time.
#[derive(Debug, Clone, Copy)]
enum Path {
    Still(Vec2),
    Line {
        centre: Vec2,
        amplitude: Vec2,
        omega: f64,
    },
    Circle {
        centre: Vec2,
        radius: f64,
        omega: f64,
    },
    /// Back and forth at a constant speed between `centre - amplitude` and `centre +
    /// amplitude`: the commanded velocity flips at each end.
    Steps {
        centre: Vec2,
        amplitude: Vec2,
        speed: f64,
    },
}

impl Path {
    fn at(self, t: f64) -> (Vec2, Vec2) {
        match self {
            Path::Still(p) => (p, Vec2::zeros()),
            Path::Line {
                centre,
                amplitude,
                omega,
            } => (
                centre - amplitude * (omega * t).cos(),
                amplitude * (omega * (omega * t).sin()),
            ),
            Path::Circle { centre, radius, omega } => {
                let (s, c) = (omega * t).sin_cos();
                (centre + Vec2::new(c, s) * radius, Vec2::new(-s, c) * (radius * omega))
            }
            Path::Steps {
                centre,
                amplitude,
                speed,
            } => {
                let length = 2.0 * amplitude.norm();
                let period = 2.0 * length / speed;
                let phase = t.rem_euclid(period);
                let unit = amplitude / amplitude.norm();
                if phase < period / 2.0 {
                    (centre - amplitude + unit * (speed * phase), unit * speed)
                } else {
                    (
                        centre + amplitude - unit * (speed * (phase - period / 2.0)),
                        -unit * speed,
                    )
                }
            }
        }
    }
}

/// 22 robots in cells of a 6 x 4 grid (1.8 m cells), each on its own path and turning.
fn robot_paths() -> Vec<(TeamColor, u32, Path, f64)> {
    let mut paths = Vec::new();
    for k in 0..22u32 {
        let (column, row) = (k % 6, k / 6);
        let centre = Vec2::new(-4.5 + 1.8 * column as f64, -2.7 + 1.8 * row as f64);
        let path = match k % 6 {
            0 => Path::Steps {
                centre,
                amplitude: Vec2::new(0.0, 0.6),
                speed: 1.5,
            },
            1 => Path::Line {
                centre,
                amplitude: Vec2::new(0.6, 0.0),
                omega: 2.0,
            },
            2 => Path::Circle {
                centre,
                radius: 0.5,
                omega: 2.5,
            },
            3 => Path::Steps {
                centre,
                amplitude: Vec2::new(0.5, 0.4),
                speed: 2.0,
            },
            4 => Path::Line {
                centre,
                amplitude: Vec2::new(0.4, 0.4),
                omega: 3.0,
            },
            _ => Path::Still(centre),
        };
        let angular = [0.0, 1.0, -2.0, 0.5, 3.0, -1.0][(k % 6) as usize];
        // Alternate the teams over the grid.
        let team = if k % 2 == 0 { TeamColor::Blue } else { TeamColor::Yellow };
        paths.push((team, k / 2, path, angular));
    }
    paths
}

#[derive(Default)]
struct RobotStats {
    /// [with commands, without] for ours; theirs from the first estimator.
    ours_pos: [Rms; 2],
    ours_vel: [Rms; 2],
    theirs_pos: Rms,
    theirs_vel: Rms,
    /// Per prediction horizon of `AHEAD`, ours [with, without].
    ours_ahead: Vec<[Rms; 2]>,
    worlds: usize,
}

const AHEAD: [f64; 2] = [1.0 / 60.0, 0.05];

fn robots(events: &mut Vec<Event>) -> RobotStats {
    let config = SimulatorConfig {
        preset: preset(),
        division: Division::A,
        robots_per_team: 11,
        scripted_opponent: false,
        ..SimulatorConfig::default()
    };
    let model = CommandModel {
        command_latency: config.command_latency_ms * 1e-3,
        vision_latency: config.vision_latency_ms * 1e-3,
        max_accel: config.robot_max_accel,
        max_angular_accel: config.robot_max_angular_accel,
        lag: config.realism().robot_lag_ms * 1e-3,
        ..CommandModel::default()
    };
    let mut with = Estimator::new(EstimatorConfig::default(), team());
    with.set_command_model(model);
    let without = Estimator::new(EstimatorConfig::default(), team());
    let mut rig = Rig::new(config, vec![with, without], true);
    rig.ahead = AHEAD.to_vec();
    rig.events = Some(Vec::new());
    let paths = robot_paths();
    for &(team, id, path, _) in &paths {
        rig.sim.teleport_robot(team, id, path.at(0.0).0, 0.0);
    }
    // The ball lies in the free cells (the last two of the grid).
    rig.sim.teleport_ball(Vec2::new(3.6, 2.7), Vec2::zeros());

    let mut stats = RobotStats {
        ours_ahead: vec![[Rms::default(); 2]; AHEAD.len()],
        ..RobotStats::default()
    };
    let mut published = Vec::new();
    let command = |rig: &mut Rig, events: &mut Option<Vec<Event>>| {
        let now = rig.now();
        let mut ours = Vec::new();
        for &(team, id, path, angular) in &paths {
            let (p, v) = path.at(now);
            let robot = rig.sim.robot(team, id).expect("on the field");
            let wanted = v + (p - robot.pos) * FOLLOW_GAIN;
            let motion = if team == TeamColor::Blue {
                let local = rotate(wanted, -robot.orientation);
                ours.push(RobotCommand {
                    id: id as u8,
                    forward: local.x,
                    left: local.y,
                    angular,
                    ..RobotCommand::default()
                });
                MotionRequest::Local {
                    forward: local.x,
                    left: local.y,
                    angular,
                }
            } else {
                MotionRequest::Global {
                    vx: wanted.x,
                    vy: wanted.y,
                    angular,
                }
            };
            let c = ActuatorCommand {
                motion,
                ..ActuatorCommand::stop()
            };
            assert!(rig.sim.command_robot(team, id, c));
        }
        rig.estimators[0].set_commands(&ours, now);
        if let Some(events) = events {
            events.push(Event::Commands(ours, now));
        }
    };
    command(&mut rig, &mut None);
    while rig.now() < ROBOT_RUN_S {
        let worlds = rig.step();
        if !worlds.is_empty() {
            // Motion answers every world with commands, at once.
            let mut events = rig.events.take();
            command(&mut rig, &mut events);
            rig.events = events;
        }
        published.extend(worlds);
    }
    for p in published.iter().filter(|p| p.at >= ROBOT_WARM_UP_S) {
        stats.worlds += 1;
        for (k, world) in p.worlds.iter().enumerate() {
            for r in &world.ours {
                let Some((pos, vel)) = rig.robot_at(p.at, true, u32::from(r.id)) else {
                    continue;
                };
                stats.ours_pos[k].add((r.pos - pos).norm());
                stats.ours_vel[k].add((r.vel - vel).norm());
            }
            if k == 0 {
                for r in &world.theirs {
                    let Some((pos, vel)) = rig.robot_at(p.at, false, u32::from(r.id)) else {
                        continue;
                    };
                    stats.theirs_pos.add((r.pos - pos).norm());
                    stats.theirs_vel.add((r.vel - vel).norm());
                }
            }
        }
        for (h, (worlds, &dt)) in p.ahead.iter().zip(&AHEAD).enumerate() {
            for (k, world) in worlds.iter().enumerate() {
                for r in &world.ours {
                    let Some((pos, _)) = rig.robot_at(p.at + dt, true, u32::from(r.id)) else {
                        continue;
                    };
                    stats.ours_ahead[h][k].add((r.pos - pos).norm());
                }
            }
        }
    }
    *events = rig.events.take().unwrap_or_default();
    stats
}

/// Replays the robot run's inputs into fresh estimators; the median time per world (four
/// camera frames pushed, the commands and the world), over batches.
fn timing(events: &[Event]) -> (f64, f64, f64, usize) {
    let mut per_update = Vec::new();
    let mut updates_total = 0;
    for _ in 0..TIMING_PASSES {
        let mut estimator = Estimator::new(EstimatorConfig::default(), team());
        estimator.set_command_model(CommandModel::default());
        // Clones are made before the clock starts.
        let mut pending: Vec<Event> = events.to_vec();
        pending.reverse();
        while !pending.is_empty() {
            let mut updates = 0;
            let mut batch = Vec::with_capacity(TIMING_BATCH * 8);
            while updates < TIMING_BATCH {
                let Some(e) = pending.pop() else { break };
                updates += usize::from(matches!(e, Event::World(..)));
                batch.push(e);
            }
            if updates == 0 {
                break;
            }
            let start = Instant::now();
            for e in batch {
                match e {
                    Event::Push(d, now) => {
                        let _ = std::hint::black_box(estimator.push(d, now));
                    }
                    Event::Poll(now) => {
                        std::hint::black_box(estimator.poll(now));
                    }
                    Event::World(now) => {
                        std::hint::black_box(estimator.world(now));
                    }
                    Event::Commands(c, at) => estimator.set_commands(&c, at),
                    Event::Geometry(field, model) => estimator.set_geometry(field, model),
                }
            }
            per_update.push(start.elapsed().as_secs_f64() / updates as f64);
            updates_total += updates;
        }
    }
    per_update.sort_by(f64::total_cmp);
    let pick = |q: f64| per_update[((per_update.len() - 1) as f64 * q).round() as usize];
    (pick(0.5), pick(0.1), pick(0.9), updates_total)
}

fn horizon_row(name: &str, h: &Horizons) {
    println!(
        "| {name} | {} | {} | {} / {} | {} / {} | {} / {} |",
        h.phase[1].n,
        h.now.cm(),
        h.phase[0].cm(),
        h.rolling[0].cm(),
        h.phase[1].cm(),
        h.rolling[1].cm(),
        h.phase[2].cm(),
        h.rolling[2].cm(),
    );
}

fn median(v: &[usize]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut v = v.to_vec();
    v.sort_unstable();
    v[v.len() / 2] as f64
}

fn main() {
    // `cargo bench` passes `--bench`; nothing to parse.
    println!("# Estimation quality\n");
    println!("- machine: {}", machine());
    println!("- date: {} (UTC)", date());
    println!(
        "- built-in simulator, division A, 4 cameras at 60 Hz, noise {} m, seed {SEED}, preset {:?}\n",
        SimulatorConfig::default().noise_m,
        preset()
    );

    let started = Instant::now();
    let (ball, fitted) = ball_prediction();
    if let Some(m) = fitted {
        let truth = ball_truth();
        println!(
            "- calibrated from {CALIBRATION_KICKS} kicks first (`calibration::calibrate`): slide {:.3} (truth {:.3}), \
             roll {:.4} ({:.4}), switch {:.3} ({:.3})\n",
            m.acc_slide, truth.acc_slide, m.acc_roll, truth.acc_roll, m.k_switch, truth.k_switch
        );
    }
    println!("## Ball prediction error (RMS, cm)\n");
    println!(
        "Every published world's ball predicted ahead with `BallModel::predict` in the estimator's phase / \
         always as rolling (the old prediction). Rolling balls are judged from 0.3 s after they appear, kicked \
         balls from the kick on. `n` counts the 0.5 s samples.\n"
    );
    println!("| balls | n | now | 0.1 s | 0.5 s | 1.0 s |");
    println!("|---|---|---|---|---|---|");
    horizon_row(&format!("rolling ({ROLLING_TRIALS}, 0.5-3 m/s)"), &ball.rolling);
    for (known, name) in [(1, "our kick command known"), (0, "kicker's command unknown")] {
        horizon_row(
            &format!("kicked ({}, 1.5-6.5 m/s), {name}", KICKED_TRIALS / 2),
            &ball.kicked[known],
        );
        for (bucket, age) in ["first 50 ms", "50-150 ms", "from 150 ms"].iter().enumerate() {
            horizon_row(
                &format!("&nbsp;&nbsp;{age} after the kick"),
                &ball.kicked_by_age[known][bucket],
            );
        }
    }
    let merged = |parts: &[&Horizons]| {
        let mut all = ball.rolling;
        for part in parts {
            all.merge(part);
        }
        all
    };
    horizon_row("all", &merged(&[&ball.kicked[0], &ball.kicked[1]]));
    horizon_row(
        "all, kicked balls from 50 ms after the kick",
        &merged(&[
            &ball.kicked_by_age[0][1],
            &ball.kicked_by_age[0][2],
            &ball.kicked_by_age[1][1],
            &ball.kicked_by_age[1][2],
        ]),
    );
    horizon_row("kicked, worlds before the kick's detection", &ball.kicked_seen[0]);
    horizon_row("kicked, worlds from the kick's detection on", &ball.kicked_seen[1]);
    horizon_row(
        "all, kicked balls from the kick's detection on",
        &merged(&[&ball.kicked_seen[1]]),
    );
    println!();
    println!("## Kicks\n");
    println!("| metric | value |");
    println!("|---|---|");
    println!("| kicks detected | {} of {} |", ball.detected, ball.kicks);
    println!(
        "| camera frames from the kick to its detection (median / max) | {} / {} |",
        median(&ball.frames_to_detect),
        ball.frames_to_detect.iter().max().copied().unwrap_or(0)
    );
    let in_frame = |n: usize| ball.frames_to_detect.iter().filter(|&&f| f == n).count();
    println!(
        "| detected in the first / second camera frame after the kick | {} / {} |",
        in_frame(1),
        in_frame(2)
    );
    println!(
        "| camera frames from the kick to its confirmation (median / max) | {} / {} |",
        median(&ball.frames_to_confirm),
        ball.frames_to_confirm.iter().max().copied().unwrap_or(0)
    );
    println!(
        "| kick speed error 0.3 s after the kick (RMS / max) | {:.3} / {:.3} m/s |",
        ball.kick_speed_error.rms(),
        ball.kick_speed_error.max
    );
    println!(
        "| kick direction error 0.3 s after the kick (RMS / max) | {:.2} / {:.2} deg |",
        ball.kick_direction_error_deg.rms(),
        ball.kick_direction_error_deg.max.abs()
    );
    println!(
        "| kicker named (our robot 0) | {} of {} |",
        ball.kicker_named, ball.detected
    );
    println!(
        "| phase right (sliding / rolling), from 50 ms after the kick | {:.1} % of {} |",
        100.0 * ball.phase_right as f64 / ball.phase_judged.max(1) as f64,
        ball.phase_judged
    );
    println!("| kicks reported for rolling balls (false) | {} |", ball.false_kicks);
    println!();

    let mut events = Vec::new();
    let robots = robots(&mut events);
    println!("## Robots (22, on steps, lines and circles, turning)\n");
    println!(
        "Errors against the truth at the world's capture instant, and predicted ahead with `world(now + \
         h)`; ours with the commands sent (latency compensation) / with the filtered velocities only. {} worlds.\n",
        robots.worlds
    );
    println!("| robots | position RMS (cm) | velocity RMS (m/s) |");
    println!("|---|---|---|");
    println!(
        "| ours, with commands / without | {} / {} | {:.3} / {:.3} |",
        robots.ours_pos[0].cm(),
        robots.ours_pos[1].cm(),
        robots.ours_vel[0].rms(),
        robots.ours_vel[1].rms()
    );
    println!(
        "| theirs (no commands) | {} | {:.3} |",
        robots.theirs_pos.cm(),
        robots.theirs_vel.rms()
    );
    for (h, dt) in AHEAD.iter().enumerate() {
        println!(
            "| ours {:.0} ms ahead, with commands / without | {} / {} | |",
            dt * 1000.0,
            robots.ours_ahead[h][0].cm(),
            robots.ours_ahead[h][1].cm()
        );
    }
    println!();

    let (median, p10, p90, updates) = timing(&events);
    println!("## Time per estimator update\n");
    println!(
        "The robot run's inputs replayed (22 robots and a ball, 4 cameras: four frames pushed, our commands, \
         one world), {updates} updates in batches of {TIMING_BATCH}.\n"
    );
    println!("| per update | median | p10 | p90 |");
    println!("|---|---|---|---|");
    println!(
        "| estimator | {:.2} µs | {:.2} µs | {:.2} µs |",
        median * 1e6,
        p10 * 1e6,
        p90 * 1e6
    );
    println!();
    println!("(bench ran {:.1} s)", started.elapsed().as_secs_f64());
}
