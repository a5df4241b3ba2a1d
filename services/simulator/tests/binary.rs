//! The `simulator` binary: configuration errors, loopback-only targets, packets on UDP, replies
//! to control packets, and a clean exit on SIGTERM.

mod common;

use common::process::{config_file, free_port, kill, spawn, wait_with_timeout, TIMEOUT};
use proto::Message;
use std::net::UdpSocket;

#[test]
fn a_bad_configuration_exits_2_with_one_line_naming_the_key() {
    let config = config_file("bad", "camera_rate_hz = -5.0");
    let (status, stderr) = wait_with_timeout(spawn(&config));
    std::fs::remove_file(&config).ok();
    assert_eq!(status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(stderr.contains("simulator.camera_rate_hz"), "{stderr}");
}

#[test]
fn a_target_off_the_machine_is_refused() {
    let config = config_file("offsite", "vision_target = \"192.0.2.7:10020\"");
    let (status, stderr) = wait_with_timeout(spawn(&config));
    std::fs::remove_file(&config).ok();
    assert_eq!(status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("simulator.vision_target"), "{stderr}");
}

#[test]
fn it_sends_vision_and_referee_answers_robot_control_and_exits_0_on_sigterm() {
    let vision = UdpSocket::bind("127.0.0.1:0").unwrap();
    let referee = UdpSocket::bind("127.0.0.1:0").unwrap();
    let team = UdpSocket::bind("127.0.0.1:0").unwrap();
    for socket in [&vision, &referee, &team] {
        socket.set_read_timeout(Some(TIMEOUT)).unwrap();
    }
    let blue_control = free_port();
    let section = format!(
        "vision_target = \"{}\"\nreferee_target = \"{}\"\nblue_control_bind = \"127.0.0.1:{blue_control}\"\n\
         yellow_control_bind = \"127.0.0.1:{}\"\ncontrol_bind = \"127.0.0.1:{}\"",
        vision.local_addr().unwrap(),
        referee.local_addr().unwrap(),
        free_port(),
        free_port(),
    );
    let config = config_file("run", &section);
    let child = spawn(&config);
    let mut buffer = vec![0u8; 65_536];

    let mut cameras = std::collections::BTreeSet::new();
    while cameras.len() < 4 {
        let len = vision.recv(&mut buffer).expect("camera packets arrive");
        let packet = proto::vision::SslWrapperPacket::decode(&buffer[..len]).expect("a wrapper packet");
        cameras.insert(packet.detection.expect("a detection frame").camera_id);
    }
    let len = referee.recv(&mut buffer).expect("referee packets arrive");
    let packet = proto::referee::Referee::decode(&buffer[..len]).expect("a referee packet");
    assert_eq!(packet.blue.name, "Blue");
    assert!(packet.packet_timestamp > 1_600_000_000_000_000, "Unix microseconds");

    let control = proto::sim::RobotControl {
        robot_commands: vec![proto::sim::RobotCommand {
            id: 1,
            move_command: None,
            kick_speed: None,
            kick_angle: None,
            dribbler_speed: None,
        }],
    };
    team.send_to(&control.encode_to_vec(), ("127.0.0.1", blue_control))
        .unwrap();
    let len = team
        .recv(&mut buffer)
        .expect("a RobotControlResponse comes back to the sender");
    let response = proto::sim::RobotControlResponse::decode(&buffer[..len]).unwrap();
    assert!(response.errors.is_empty(), "{:?}", response.errors);
    assert_eq!(response.feedback.len(), 6);

    kill(child.id(), libc::SIGTERM);
    let (status, stderr) = wait_with_timeout(child);
    std::fs::remove_file(&config).ok();
    assert_eq!(status.code(), Some(0), "{stderr}");
}
