//! The vision output: cameras, overlap, noise, latency, geometry, determinism, finiteness.

mod common;

use common::{run, setup, simulator};
use domain::Vec2;
use proto::vision::SslWrapperPacket;
use proto::Message;
use simulator::{Simulator, TeamColor};
use stack_config::{Division, SimulatorConfig};
use std::collections::BTreeSet;

fn collect_packets(sim: &mut Simulator, seconds: f64) -> Vec<SslWrapperPacket> {
    let mut packets = Vec::new();
    run(sim, seconds, |sim| packets.extend(sim.camera_packets()));
    packets
}

/// The cameras that reported blue robot `id` in the frames captured at `t_capture`.
fn cameras_seeing(packets: &[SslWrapperPacket], id: u32, t_capture: f64) -> BTreeSet<u32> {
    packets
        .iter()
        .filter_map(|p| p.detection.as_ref())
        .filter(|d| d.t_capture == t_capture && d.robots_blue.iter().any(|r| r.robot_id == Some(id)))
        .map(|d| d.camera_id)
        .collect()
}

fn noiseless(division: Division) -> Simulator {
    let mut setup = setup(false, division);
    setup.simulator = SimulatorConfig {
        noise_m: 0.0,
        orientation_noise_rad: 0.0,
        miss_probability: 0.0,
        ..setup.simulator
    };
    Simulator::new(setup, 1)
}

#[test]
fn four_cameras_each_send_their_own_numbered_frames_after_the_latency() {
    let mut sim = simulator(false, Division::B, 1);
    let packets = collect_packets(&mut sim, 1.0);
    let config = SimulatorConfig::default();
    let ids: BTreeSet<u32> = packets
        .iter()
        .map(|p| p.detection.as_ref().unwrap().camera_id)
        .collect();
    assert_eq!(ids, (0..4).collect());
    for camera in 0..4 {
        let frames: Vec<_> = packets
            .iter()
            .filter_map(|p| p.detection.as_ref())
            .filter(|d| d.camera_id == camera)
            .collect();
        // 60 Hz for one second (captures at 0, 1/60, ..., 59/60; the last may still be in flight).
        assert!(
            (59..=60).contains(&frames.len()),
            "camera {camera}: {} frames",
            frames.len()
        );
        assert!(frames.windows(2).all(|w| w[1].frame_number == w[0].frame_number + 1));
        for f in &frames {
            let latency = f.t_sent - f.t_capture;
            let nominal = config.vision_latency_ms / 1000.0;
            assert!(latency >= nominal && latency < nominal + 0.001, "latency {latency}");
        }
    }
}

#[test]
fn a_robot_in_an_overlap_region_is_seen_by_two_cameras() {
    let mut sim = noiseless(Division::B);
    // On the halfway line, well inside the top half: the strip two cameras share.
    sim.teleport_robot(TeamColor::Blue, 2, Vec2::new(0.05, 1.5), 0.3);
    // And one deep in a quadrant.
    sim.teleport_robot(TeamColor::Blue, 3, Vec2::new(-2.5, -1.8), 0.0);
    let packets = collect_packets(&mut sim, 0.1);
    let t_capture = 1.0 / 60.0;
    assert_eq!(cameras_seeing(&packets, 2, t_capture).len(), 2);
    assert_eq!(cameras_seeing(&packets, 3, t_capture).len(), 1);
    // Both cameras report the same true position (no noise configured), in millimetres.
    for p in packets
        .iter()
        .filter_map(|p| p.detection.as_ref())
        .filter(|d| d.t_capture == t_capture)
    {
        if let Some(r) = p.robots_blue.iter().find(|r| r.robot_id == Some(2)) {
            assert!((r.x - 50.0).abs() < 1e-3 && (r.y - 1500.0).abs() < 1e-3, "{r:?}");
            assert!((r.orientation.unwrap() - 0.3).abs() < 1e-6);
        }
    }
}

#[test]
fn detections_are_noisy_around_the_truth_and_sometimes_missed() {
    let mut setup = setup(false, Division::B);
    setup.simulator.miss_probability = 0.1;
    let mut sim = Simulator::new(setup, 7);
    sim.teleport_robot(TeamColor::Blue, 3, Vec2::new(-2.5, -1.8), 0.0);
    let packets = collect_packets(&mut sim, 5.0);
    let xs: Vec<f64> = packets
        .iter()
        .filter_map(|p| p.detection.as_ref())
        .flat_map(|d| {
            d.robots_blue
                .iter()
                .filter(|r| r.robot_id == Some(3))
                .map(|r| f64::from(r.x) / 1000.0)
        })
        .collect();
    let frames = packets
        .iter()
        .filter(|p| p.detection.as_ref().unwrap().camera_id == 0)
        .count();
    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
    let sigma = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64).sqrt();
    assert!((mean + 2.5).abs() < 0.001, "mean {mean}");
    assert!((sigma - 0.002).abs() < 0.0005, "sigma {sigma}");
    let missed = 1.0 - xs.len() as f64 / frames as f64;
    assert!((0.05..0.15).contains(&missed), "missed {missed}");
}

#[test]
fn camera_zero_carries_the_geometry_every_tenth_frame() {
    let mut sim = simulator(false, Division::A, 1);
    let packets = collect_packets(&mut sim, 1.0);
    let with_geometry: Vec<_> = packets.iter().filter(|p| p.geometry.is_some()).collect();
    assert_eq!(with_geometry.len(), 6);
    for p in &with_geometry {
        let detection = p.detection.as_ref().unwrap();
        assert_eq!(detection.camera_id, 0);
        assert_eq!(detection.frame_number % 10, 0);
        let geometry = p.geometry.as_ref().unwrap();
        assert_eq!((geometry.field.field_length, geometry.field.field_width), (12000, 9000));
        assert_eq!(geometry.field.goal_width, 1800);
        assert!(geometry.models.as_ref().unwrap().straight_two_phase.is_some());
        assert_eq!(geometry.field.field_arcs.len(), 1);
    }
}

#[test]
fn a_flying_ball_is_seen_displaced_away_from_the_camera() {
    let mut sim = noiseless(Division::B);
    sim.teleport_robot(TeamColor::Blue, 3, Vec2::new(-2.0, -1.5), 0.0);
    sim.teleport_ball(Vec2::new(-2.0 + 0.0965 + 0.004, -1.5), Vec2::zeros());
    let chip = simulator::ActuatorCommand {
        kick_speed: 5.0,
        kick_angle: 1.0,
        ..Default::default()
    };
    let mut highest = (0.0, 0.0);
    let mut packets = Vec::new();
    run(&mut sim, 0.6, |sim| {
        sim.command_robot(TeamColor::Blue, 3, chip);
        if sim.ball().z > highest.0 {
            highest = (sim.ball().z, sim.ball().pos.x);
        }
        packets.extend(sim.camera_packets());
    });
    assert!(highest.0 > 0.5, "the ball flew {} m high", highest.0);
    // Camera 0 (the -x, -y quadrant, centred near (-2.4, -1.65)) sees the high ball farther
    // from its centre than it is.
    let seen: Vec<f64> = packets
        .iter()
        .filter_map(|p| p.detection.as_ref())
        .filter(|d| d.camera_id == 0)
        .flat_map(|d| d.balls.iter().map(|b| f64::from(b.x) / 1000.0))
        .collect();
    assert!(seen.iter().any(|&x| x > highest.1 + 0.05), "no parallax in {seen:?}");
}

fn encoded_run(seed: u64) -> Vec<Vec<u8>> {
    let mut sim = simulator(true, Division::B, seed);
    let mut bytes = Vec::new();
    run(&mut sim, 4.0, |sim| {
        bytes.extend(sim.camera_packets().iter().map(|p| p.encode_to_vec()));
        bytes.extend(sim.referee_packet().map(|p| p.encode_to_vec()));
    });
    bytes
}

#[test]
fn the_same_seed_gives_identical_packets_and_another_seed_does_not() {
    let first = encoded_run(42);
    assert!(first.len() > 900, "{} packets", first.len());
    assert_eq!(first, encoded_run(42));
    assert_ne!(first, encoded_run(43));
}

#[test]
fn no_output_ever_carries_a_nan_or_an_infinity() {
    let mut sim = simulator(true, Division::B, 5);
    // Our team sends nonsense now and then; the opponent plays.
    let bad = proto::sim::RobotControl {
        robot_commands: vec![proto::sim::RobotCommand {
            id: 2,
            move_command: Some(proto::sim::RobotMoveCommand {
                command: Some(proto::sim::robot_move_command::Command::LocalVelocity(
                    proto::sim::MoveLocalVelocity {
                        forward: f32::NAN,
                        left: f32::INFINITY,
                        angular: 1.0,
                    },
                )),
            }),
            kick_speed: Some(f32::NAN),
            kick_angle: Some(f32::INFINITY),
            dribbler_speed: Some(f32::NAN),
        }],
    };
    let mut detections = 0;
    run(&mut sim, 30.0, |sim| {
        let response = sim.apply_robot_control(TeamColor::Blue, &bad);
        assert!(!response.feedback.is_empty());
        for packet in sim.camera_packets() {
            let d = packet.detection.as_ref().unwrap();
            assert!(d.t_capture.is_finite() && d.t_sent.is_finite());
            for b in &d.balls {
                assert!(
                    [b.x, b.y, b.confidence, b.pixel_x, b.pixel_y]
                        .iter()
                        .all(|v| v.is_finite()),
                    "{b:?}"
                );
            }
            for r in d.robots_blue.iter().chain(&d.robots_yellow) {
                let values = [r.x, r.y, r.orientation.unwrap(), r.confidence, r.pixel_x, r.pixel_y];
                assert!(values.iter().all(|v| v.is_finite()), "{r:?}");
                detections += 1;
            }
        }
        if let Some(referee) = sim.referee_packet() {
            assert!(referee.stage_time_left.is_some());
        }
    });
    assert!(detections > 10_000);
    assert!(sim
        .robots()
        .iter()
        .all(|r| r.pos.x.is_finite() && r.pos.y.is_finite() && r.orientation.is_finite()));
    assert!(sim.ball().pos.x.is_finite() && sim.ball().pos.y.is_finite());
}
