//! The calibration against recordings of the realistic simulator, made as `supervisor run
//! --record-log` makes them (an SSL log, and the commands radio sent beside it) and fitted
//! back; the simulator's drawn truth is known. The ball: kicks from rest in every direction.
//! The robots: velocity steps and reversals of every robot, through their latency, lag,
//! acceleration limits and slipping wheels.

use calibration::{ball_from_log, robots_from_log};
use domain::random::SplitMix64;
use domain::{RobotCommand, Vec2};
use proto::log::{LogWriter, MessageType};
use radio::command_log::{sidecar_path, CommandLogWriter};
use simulator::physics::{ActuatorCommand, MotionRequest, STEP_US};
use simulator::{Simulator, SimulatorSetup};
use stack_config::{Division, Preset, SimulatorConfig, TeamColor};
use std::path::PathBuf;
use std::sync::OnceLock;

const FRAME_S: f64 = 1.0 / 60.0;

/// A recording of `kicks` kicks by our robot 0 in the `preset` simulator of `seed`: the
/// log's path and the simulator's true ball model.
fn record_kicks(preset: Preset, seed: u64, kicks: usize) -> (PathBuf, simulator::physics::BallParams) {
    let config = SimulatorConfig {
        preset,
        division: Division::A,
        robots_per_team: 1,
        scripted_opponent: false,
        ..SimulatorConfig::default()
    };
    let mut sim = Simulator::new(SimulatorSetup::new(config, TeamColor::Blue), seed);
    let dir = std::env::temp_dir().join("ssl-stack-tests").join("calibration");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{preset:?}-{seed}.log"));
    let mut log = LogWriter::new(std::fs::File::create(&path).unwrap()).unwrap();
    let mut record = |sim: &mut Simulator, seconds: f64| {
        for _ in 0..(seconds / FRAME_S).round() as usize {
            sim.step(FRAME_S);
            let ns = (sim.time() * 1e9) as i64;
            for packet in sim.camera_packets() {
                log.write_message(ns, MessageType::SslVision2014, &packet).unwrap();
            }
        }
    };
    let mut rng = SplitMix64::new(seed);
    let touch = {
        let p = sim.physics_params();
        p.robot.body.front_distance + p.ball.radius + 0.005
    };
    for _ in 0..kicks {
        // From anywhere in the middle of the field, roughly toward its centre.
        let start = Vec2::new(rng.uniform(-4.0, 4.0), rng.uniform(-3.0, 3.0));
        let heading = (-start.y).atan2(-start.x) + rng.uniform(-0.8, 0.8);
        let direction = Vec2::new(heading.cos(), heading.sin());
        // The ball lies still, the kicker comes up to it and kicks.
        sim.teleport_robot(TeamColor::Blue, 0, start - direction * (touch + 0.3), heading);
        sim.teleport_ball(start, Vec2::zeros());
        record(&mut sim, 0.4);
        sim.teleport_robot(TeamColor::Blue, 0, start - direction * touch, heading);
        record(&mut sim, 0.2);
        let kick = ActuatorCommand {
            kick_speed: rng.uniform(2.0, 6.5),
            ..ActuatorCommand::stop()
        };
        sim.command_robot(TeamColor::Blue, 0, kick);
        record(&mut sim, 0.1);
        sim.command_robot(TeamColor::Blue, 0, ActuatorCommand::stop());
        record(&mut sim, 2.5);
    }
    log.finish().unwrap();
    (path, sim.physics_params().ball)
}

/// Within `tolerance` (a fraction) of the truth, for each of the three parameters.
fn check(preset: Preset, seed: u64, tolerance: f64) {
    let (path, truth) = record_kicks(preset, seed, 16);
    let calibration = ball_from_log(&path).expect("a calibration");
    let m = calibration.model;
    let off = [
        m.acc_slide / truth.acc_slide - 1.0,
        m.acc_roll / truth.acc_roll - 1.0,
        m.k_switch / truth.k_switch - 1.0,
    ];
    println!(
        "{preset:?} seed {seed}: {} fits of {} runs, off by {:+.1} / {:+.1} / {:+.1} %",
        calibration.fits.len(),
        calibration.runs_found,
        off[0] * 100.0,
        off[1] * 100.0,
        off[2] * 100.0
    );
    assert!(
        off.iter().all(|o| o.abs() <= tolerance),
        "{preset:?} seed {seed}: fitted {m:?} from {} of {} runs, truth {} / {} / {}",
        calibration.fits.len(),
        calibration.runs_found,
        truth.acc_slide,
        truth.acc_roll,
        truth.k_switch
    );
    assert!(calibration.fits.len() >= 8, "{} fits", calibration.fits.len());
}

#[test]
fn the_ball_model_is_recovered_within_five_percent_from_a_realistic_recording() {
    // Each seed draws its own ball, 20 % either side of the configured one: the configured
    // model itself would not pass.
    let configured = SimulatorConfig::default();
    for seed in [3, 4] {
        let (_, truth) = record_kicks(Preset::Realistic, seed, 0);
        let off = (configured.ball_acc_slide / truth.acc_slide - 1.0)
            .abs()
            .max((configured.ball_acc_roll / truth.acc_roll - 1.0).abs())
            .max((configured.ball_k_switch / truth.k_switch - 1.0).abs());
        assert!(off > 0.05, "seed {seed}: the truth is the configured model");
        check(Preset::Realistic, seed, 0.05);
    }
}

#[test]
fn the_configured_model_is_recovered_from_an_ideal_recording() {
    check(Preset::Ideal, 5, 0.02);
}

#[test]
fn supervisor_calibrate_prints_lines_the_configuration_takes_and_refuses_a_non_log() {
    let (path, truth) = record_kicks(Preset::Realistic, 6, 12);
    let out = integration_tests::supervisor()
        .args(["calibrate", "--log"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let printed = String::from_utf8(out.stdout).unwrap();
    let lines = &printed[printed.find("[estimator.ball_model]").expect("the lines to paste")..];
    // Pasted into a configuration, they are what the estimator predicts with.
    let text = format!("{}\n{lines}", integration_tests::config_text("calibrate_cli", &[]));
    let config = stack_config::parse(&text, std::path::Path::new("pasted.toml")).expect("the pasted lines load");
    let model = config.estimator.ball_model.expect("a ball model");
    assert!(
        (model.acc_slide / truth.acc_slide - 1.0).abs() < 0.05,
        "{model:?} vs {truth:?}"
    );

    let not_a_log = std::env::temp_dir()
        .join("ssl-stack-tests")
        .join("calibration")
        .join("not-a-log.txt");
    std::fs::write(&not_a_log, "hello").unwrap();
    let out = integration_tests::supervisor()
        .args(["calibrate", "--log"])
        .arg(&not_a_log)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(5));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a readable SSL log"));

    // Without a commands file beside the log, the robots need one.
    assert!(
        printed.contains("The robots: ") && printed.contains("no commands file"),
        "{printed}"
    );
    // A commands file that cannot be read: the ball is printed, the error named, exit 5.
    let copy = path.with_file_name("kicks-bad-commands.log");
    std::fs::copy(&path, &copy).unwrap();
    std::fs::write(
        sidecar_path(&copy),
        "ssl-stack-commands 1 blue local\n10 1 x 0 0 0 0 0\n",
    )
    .unwrap();
    let out = integration_tests::supervisor()
        .args(["calibrate", "--log"])
        .arg(&copy)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(5));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("kicks-bad-commands.log.commands: not a readable commands file: line 2: bad record"),
        "{stderr}"
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("[estimator.ball_model]"));
}

/// The recordings' Unix time of simulation time 0 (ns): the log's clock is not the cameras'.
const UNIX_ORIGIN_NS: i64 = 1_700_000_000_000_000_000;
/// Radio's floor: a packet at least this often (s).
const RADIO_PERIOD_S: f64 = 1.0 / 60.0;

/// One robot's truth: when its commands act after they arrive (s) and the acceleration it
/// achieves (m/s^2).
#[derive(Debug, Clone, Copy)]
struct RobotTruth {
    id: u8,
    latency: f64,
    accel: f64,
}

/// The truth of the simulator's robots of our team (blue).
fn robot_truth(sim: &Simulator) -> Vec<RobotTruth> {
    let params = sim.physics_params().robot;
    sim.robots()
        .iter()
        .filter(|r| r.team == TeamColor::Blue && r.present)
        .map(|r| {
            let latency_us = (params.command_latency_us as i64 + r.traits.latency_offset_us).max(0) as u64;
            // The firmware takes a command up at the first 1 ms physics step at or after its due
            // time, and commands arrive on a step: the dead time is the latency rounded up to it.
            let latency = latency_us.div_ceil(STEP_US) as f64 * STEP_US as f64 * 1e-6;
            // At the motors' limit the wheels slip above the grip, and keep half of the rest.
            let motors = params.max_accel * r.traits.accel_factor;
            let grip = params.wheel_grip_accel;
            let accel = if motors > grip {
                grip + 0.5 * (motors - grip)
            } else {
                motors
            };
            RobotTruth {
                id: r.id as u8,
                latency,
                accel,
            }
        })
        .collect()
}

/// A recording of `cycles` cycles of velocity steps by each of our 6 robots in the realistic
/// simulator of `seed`, the commands sent as radio sends them (each change at once, all robots'
/// commands in every packet, repeated at 60 Hz) and written beside the log as radio writes
/// them: the log's path, the truth and the configured vision latency (s).
fn record_steps(seed: u64, cycles: usize) -> (PathBuf, Vec<RobotTruth>, f64) {
    let config = SimulatorConfig {
        preset: Preset::Realistic,
        division: Division::A,
        robots_per_team: 6,
        scripted_opponent: false,
        ..SimulatorConfig::default()
    };
    let vision_latency = config.vision_latency_ms * 1e-3;
    let mut sim = Simulator::new(SimulatorSetup::new(config, TeamColor::Blue), seed);
    for id in 0..6 {
        sim.set_robot_present(TeamColor::Yellow, id, false);
    }
    let dir = std::env::temp_dir().join("ssl-stack-tests").join("calibration");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("steps-{seed}.log"));
    let mut log = LogWriter::new(std::fs::File::create(&path).unwrap()).unwrap();
    let sidecar = std::fs::File::create(sidecar_path(&path)).unwrap();
    let mut commands_file = CommandLogWriter::new(sidecar, TeamColor::Blue, false).unwrap();

    // The robots 1.5 m apart in a column, each driving back and forth within 3 m of where it
    // starts, roughly across the field (10 degrees either side) and facing anywhere: the steps
    // are 0 -> +v -> -v -> 0 -> -v -> +v -> 0, of v and of 2 v. The ball lies out of the way.
    const SPEED: f64 = 1.5;
    const PATTERN: [f64; 6] = [1.0, -1.0, 0.0, -1.0, 1.0, 0.0];
    sim.teleport_ball(Vec2::new(5.5, 4.2), Vec2::zeros());
    let mut rng = SplitMix64::new(seed);
    // Per robot: its heading, and the changes (time in ms, local velocity).
    let mut plans: Vec<(f64, Vec<(u64, Vec2)>)> = Vec::new();
    let mut end_ms = 0;
    for id in 0..6u32 {
        let start = Vec2::new(0.0, -3.75 + 1.5 * f64::from(id));
        let heading = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
        let course = rng.uniform(-0.17, 0.17) + if rng.chance(0.5) { std::f64::consts::PI } else { 0.0 };
        sim.teleport_robot(TeamColor::Blue, id, start, heading);
        let local_course = Vec2::new((course - heading).cos(), (course - heading).sin());
        // Held 1.8 to 2 s (the weakest robot's reversal takes 1.1 s), so that the steps fall at
        // every phase of the cameras' frames.
        let mut at_ms = 500;
        let mut changes = vec![(0, Vec2::zeros())];
        for _ in 0..cycles {
            for factor in PATTERN {
                changes.push((at_ms, local_course * (SPEED * factor)));
                at_ms += rng.uniform(1800.0, 2000.0).round() as u64;
            }
        }
        end_ms = end_ms.max(at_ms);
        plans.push((heading, changes));
    }

    let mut current = vec![Vec2::zeros(); plans.len()];
    let mut next_change = vec![0usize; plans.len()];
    let mut last_packet_s = f64::NEG_INFINITY;
    for ms in 0..end_ms {
        let now = sim.time();
        let mut changed = false;
        for (i, (_, changes)) in plans.iter().enumerate() {
            if let Some(&(_, velocity)) = changes.get(next_change[i]).filter(|c| c.0 == ms) {
                current[i] = velocity;
                next_change[i] += 1;
                changed = true;
            }
        }
        // A new command goes out at once; otherwise the floor repeats the newest.
        if changed || now - last_packet_s >= RADIO_PERIOD_S - 1e-9 {
            last_packet_s = now;
            let packet: Vec<RobotCommand> = current
                .iter()
                .enumerate()
                .map(|(id, v)| RobotCommand {
                    id: id as u8,
                    forward: v.x,
                    left: v.y,
                    ..RobotCommand::default()
                })
                .collect();
            for c in &packet {
                let motion = MotionRequest::Local {
                    forward: c.forward,
                    left: c.left,
                    angular: 0.0,
                };
                let command = ActuatorCommand {
                    motion,
                    ..ActuatorCommand::stop()
                };
                sim.command_robot(TeamColor::Blue, u32::from(c.id), command);
            }
            commands_file
                .packet(UNIX_ORIGIN_NS + (now * 1e9).round() as i64, &packet)
                .unwrap();
        }
        sim.step(STEP_US as f64 * 1e-6);
        // Received the moment the simulator sends them.
        let ns = UNIX_ORIGIN_NS + (sim.time() * 1e9).round() as i64;
        for packet in sim.camera_packets() {
            log.write_message(ns, MessageType::SslVision2014, &packet).unwrap();
        }
        assert_eq!(ms + 1, (sim.time() * 1e3).round() as u64);
    }
    log.finish().unwrap();
    (path, robot_truth(&sim), vision_latency)
}

/// The steps recording both robot tests read: 10 cycles (60 steps a robot, 2 minutes).
fn steps_recording() -> &'static (PathBuf, Vec<RobotTruth>, f64) {
    static RECORDING: OnceLock<(PathBuf, Vec<RobotTruth>, f64)> = OnceLock::new();
    RECORDING.get_or_init(|| record_steps(11, 10))
}

#[test]
fn every_robots_latency_and_acceleration_are_recovered_within_five_percent_from_a_realistic_recording() {
    let (path, truth, vision_latency) = steps_recording();
    // The robots differ: one latency and one acceleration for all would not pass.
    let spread = |f: fn(&RobotTruth) -> f64| {
        let values: Vec<f64> = truth.iter().map(f).collect();
        values.iter().copied().fold(f64::NEG_INFINITY, f64::max) / values.iter().copied().fold(f64::INFINITY, f64::min)
    };
    assert!(spread(|t| t.latency) > 1.15 && spread(|t| t.accel) > 1.15, "{truth:?}");
    let calibration = robots_from_log(path, *vision_latency).expect("a calibration");
    assert_eq!(calibration.robots.len(), truth.len(), "{calibration:?}");
    let mut worst: (f64, f64) = (0.0, 0.0);
    for t in truth {
        let fit = calibration
            .robots
            .iter()
            .find(|r| r.id == t.id)
            .expect("every robot fitted");
        let off = (fit.latency / t.latency - 1.0, fit.accel / t.accel - 1.0);
        println!(
            "robot {}: latency {:.2} ms (truth {:.2}, {:+.1} %), acceleration {:.3} m/s^2 (truth {:.3}, {:+.1} %), \
             lag {:.1} ms, {} of {} steps",
            t.id,
            fit.latency * 1e3,
            t.latency * 1e3,
            off.0 * 100.0,
            fit.accel,
            t.accel,
            off.1 * 100.0,
            fit.lag * 1e3,
            fit.steps,
            fit.steps_found
        );
        worst = (worst.0.max(off.0.abs()), worst.1.max(off.1.abs()));
        assert!(
            fit.steps >= 50,
            "robot {}: {} of {} steps",
            fit.id,
            fit.steps,
            fit.steps_found
        );
        // The realistic robots' lag is 50 ms.
        assert!((fit.lag - 0.05).abs() < 0.005, "robot {}: lag {}", fit.id, fit.lag);
    }
    println!(
        "worst: latency {:.1} %, acceleration {:.1} %",
        worst.0 * 100.0,
        worst.1 * 100.0
    );
    assert!(worst.0 <= 0.05 && worst.1 <= 0.05, "worst {worst:?}");
}

#[test]
fn supervisor_calibrate_prints_robot_lines_the_configuration_takes() {
    let (path, truth, vision_latency) = steps_recording();
    let text = integration_tests::config_text("calibrate_robots_cli", &[]);
    let config = integration_tests::scratch_file("calibrate_robots_cli", "stack.toml", &text);
    let out = integration_tests::supervisor()
        .args(["calibrate", "--log"])
        .arg(path)
        .arg("--config")
        .arg(&config)
        .output()
        .unwrap();
    let printed = String::from_utf8(out.stdout).unwrap();
    assert!(
        out.status.success(),
        "{printed}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // No kick in it: the ball says so, the robots are fitted all the same.
    assert!(
        printed.contains("The ball: ") && printed.contains("no kick to fit"),
        "{printed}"
    );
    assert!(printed.contains("| robot | latency (ms) |"), "{printed}");
    for t in truth {
        assert!(
            printed.contains(&format!("\n| {} | ", t.id)),
            "robot {} in {printed}",
            t.id
        );
    }
    let lines = &printed[printed.find("[estimator]\n").expect("the lines to paste")..];
    assert!(!lines.contains("ball_model"), "{lines}");
    let pasted = format!("{text}\n{lines}");
    let loaded = stack_config::parse(&pasted, std::path::Path::new("pasted.toml")).expect("the pasted lines load");
    assert_eq!(loaded.estimator.vision_latency_ms, vision_latency * 1e3);
    // The median robot's latency, the weakest robot's acceleration (rounded down), the lag.
    let mut latencies: Vec<f64> = truth.iter().map(|t| t.latency * 1e3).collect();
    latencies.sort_by(f64::total_cmp);
    let median = (latencies[2] + latencies[3]) / 2.0;
    let weakest = truth.iter().map(|t| t.accel).fold(f64::INFINITY, f64::min);
    let latency = loaded.estimator.command_latency_ms;
    assert!((latency / median - 1.0).abs() < 0.05, "{latency} ms against {median}");
    assert!(
        (loaded.estimator.robot_lag_ms - 50.0).abs() <= 5.0,
        "{}",
        loaded.estimator.robot_lag_ms
    );
    let accel = loaded.motion.max_accel;
    assert!(
        accel <= weakest * 1.01 && accel > weakest * 0.95,
        "{accel} against {weakest}"
    );
}
