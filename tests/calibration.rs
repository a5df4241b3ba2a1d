//! The ball-model calibration against a recording of the realistic simulator: kicks from rest
//! in every direction, recorded as an SSL log as `supervisor run --record-log` writes it, and
//! fitted back; the simulator's drawn truth is known.

use calibration::ball_from_log;
use domain::random::SplitMix64;
use domain::Vec2;
use proto::log::{LogWriter, MessageType};
use simulator::physics::ActuatorCommand;
use simulator::{Simulator, SimulatorSetup};
use stack_config::{Division, Preset, SimulatorConfig, TeamColor};
use std::path::PathBuf;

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
}
