//! Lockstep (`simulator.lockstep`): the simulation advances one camera period per RobotControl
//! packet of our team, or per timeout without one, and never follows the wall clock.

mod common;

use common::process::{
    config_file, free_port, kill, log_lines, spawn, spawn_logging, wait_for_line, wait_with_timeout, TIMEOUT,
};
use proto::Message;
use stack_config::{Division, SimulatorConfig};
use std::io::ErrorKind;
use std::net::UdpSocket;
use std::time::{Duration, Instant};

const PERIOD: f64 = 1.0 / 60.0;

/// Loopback sockets standing in for vision, the game controller's listener and our radio.
struct Stack {
    vision: UdpSocket,
    referee: UdpSocket,
    radio: UdpSocket,
    blue_control: u16,
}

impl Stack {
    fn bind() -> Stack {
        let bind = || {
            let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
            socket.set_read_timeout(Some(TIMEOUT)).unwrap();
            socket
        };
        Stack {
            vision: bind(),
            referee: bind(),
            radio: bind(),
            blue_control: free_port(),
        }
    }

    /// A lockstep `[simulator]` section with one camera (one packet per step) at 60 Hz.
    fn section(&self, timeout_ms: f64) -> String {
        format!(
            "lockstep = true\nlockstep_timeout_ms = {timeout_ms}\ncameras = 1\ncamera_rate_hz = 60.0\n\
             vision_target = \"{}\"\nreferee_target = \"{}\"\nblue_control_bind = \"127.0.0.1:{}\"\n\
             yellow_control_bind = \"127.0.0.1:{}\"\ncontrol_bind = \"127.0.0.1:{}\"",
            self.vision.local_addr().unwrap(),
            self.referee.local_addr().unwrap(),
            self.blue_control,
            free_port(),
            free_port(),
        )
    }

    fn send_command(&self) {
        let control = proto::sim::RobotControl {
            robot_commands: vec![proto::sim::RobotCommand {
                id: 1,
                move_command: None,
                kick_speed: None,
                kick_angle: None,
                dribbler_speed: None,
            }],
        };
        self.radio
            .send_to(&control.encode_to_vec(), ("127.0.0.1", self.blue_control))
            .unwrap();
    }

    /// The next camera frame, `None` if none comes within the socket's read timeout.
    fn camera_frame(&self) -> Option<proto::vision::SslDetectionFrame> {
        let mut buffer = vec![0u8; 65_536];
        match self.vision.recv(&mut buffer) {
            Ok(len) => {
                let packet = proto::vision::SslWrapperPacket::decode(&buffer[..len]).expect("a wrapper packet");
                Some(packet.detection.expect("a detection frame"))
            }
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => None,
            Err(e) => panic!("receive on the vision socket: {e}"),
        }
    }
}

/// Every datagram waiting on `socket` (it stops at the first read timeout).
fn drain(socket: &UdpSocket, timeout: Duration) -> Vec<Vec<u8>> {
    socket.set_read_timeout(Some(timeout)).unwrap();
    let mut buffer = vec![0u8; 65_536];
    let mut datagrams = Vec::new();
    while let Ok(len) = socket.recv(&mut buffer) {
        datagrams.push(buffer[..len].to_vec());
    }
    datagrams
}

#[test]
fn lockstep_is_off_by_default_with_a_50_ms_timeout() {
    let config = SimulatorConfig::default();
    assert!(!config.lockstep);
    assert_eq!(config.lockstep_timeout_ms, 50.0);
}

#[test]
fn a_lockstep_timeout_that_is_not_positive_is_refused() {
    let config = config_file("lockstep-bad", "lockstep = true\nlockstep_timeout_ms = 0.0");
    let (status, stderr) = wait_with_timeout(spawn(&config));
    std::fs::remove_file(&config).ok();
    assert_eq!(status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("simulator.lockstep_timeout_ms"), "{stderr}");
}

/// What the binary relies on: stepping one camera period sends every camera's frame of that
/// period in the same step, captured one period after the previous one.
#[test]
fn stepping_one_camera_period_yields_one_frame_per_camera_in_simulation_time() {
    let mut sim = common::simulator(true, Division::B, 1);
    for n in 1..=600u32 {
        sim.step(PERIOD);
        let packets = sim.camera_packets();
        assert_eq!(packets.len(), 4, "step {n}");
        for packet in packets {
            let frame = packet.detection.unwrap();
            assert!(
                (frame.t_capture - f64::from(n - 1) * PERIOD).abs() < 1e-9,
                "step {n}: {frame:?}"
            );
            assert!(frame.t_sent > frame.t_capture && frame.t_sent <= sim.time(), "step {n}");
            assert_eq!(frame.frame_number, n - 1);
        }
    }
    assert!((sim.time() - 10.0).abs() < 1e-9, "{}", sim.time());
}

#[test]
fn in_lockstep_every_robot_control_advances_the_simulation_by_one_camera_period() {
    const N: u32 = 120;
    let stack = Stack::bind();
    // A timeout far beyond the test: every step here is one of our commands.
    let config = config_file("lockstep-commands", &stack.section(600_000.0));
    let mut child = spawn_logging(&config, "info");
    let lines = log_lines(&mut child);
    // The line comes after the sockets are bound, so no command is lost.
    let started = wait_for_line(&lines, "lockstep");
    assert!(started.contains("600000.0"), "the timeout is logged: {started}");

    let wall = Instant::now();
    stack.send_command();
    let first = stack.camera_frame().expect("the first command sends a frame");
    let mut last = first.clone();
    for n in 1..=N {
        stack.send_command();
        last = stack.camera_frame().expect("each command sends a frame");
        assert_eq!(last.frame_number, first.frame_number + n);
    }
    let wall = wall.elapsed();
    let advanced = last.t_capture - first.t_capture;
    assert!(
        (advanced - f64::from(N) * PERIOD).abs() <= PERIOD,
        "advanced {advanced} s of simulation for {N} commands in {wall:?}"
    );

    // Without commands nothing moves (the timeout is ten minutes away).
    stack.vision.set_read_timeout(Some(Duration::from_millis(300))).unwrap();
    assert_eq!(stack.camera_frame(), None, "a frame without a command");

    // Every command was answered, and the referee ran on simulation time.
    let responses = drain(&stack.radio, Duration::from_millis(300));
    assert_eq!(responses.len() as u32, N + 1);
    for response in &responses {
        let response = proto::sim::RobotControlResponse::decode(&response[..]).unwrap();
        assert!(response.errors.is_empty(), "{:?}", response.errors);
    }
    let stamps: Vec<u64> = drain(&stack.referee, Duration::from_millis(300))
        .iter()
        .map(|p| proto::referee::Referee::decode(&p[..]).unwrap().packet_timestamp)
        .collect();
    let span = (stamps.last().unwrap() - stamps.first().unwrap()) as f64 * 1e-6;
    let stepped = f64::from(N + 1) * PERIOD;
    assert!(
        span <= stepped && span >= stepped - 0.1 - 2.0 * PERIOD,
        "referee packets span {span} s of the {stepped} s stepped"
    );

    kill(child.id(), libc::SIGTERM);
    let (status, _) = wait_with_timeout(child);
    std::fs::remove_file(&config).ok();
    assert_eq!(status.code(), Some(0));
}

#[test]
fn in_lockstep_without_commands_it_steps_once_per_timeout() {
    let stack = Stack::bind();
    let config = config_file("lockstep-timeout", &stack.section(5.0));
    let child = spawn(&config);
    let first = stack.camera_frame().expect("frames come without any command");
    let mut previous = first.clone();
    for _ in 0..30 {
        let frame = stack.camera_frame().expect("frames keep coming without any command");
        assert_eq!(frame.frame_number, previous.frame_number + 1);
        assert!(
            (frame.t_capture - previous.t_capture - PERIOD).abs() < 1e-9,
            "{} after {}",
            frame.t_capture,
            previous.t_capture
        );
        previous = frame;
    }
    kill(child.id(), libc::SIGTERM);
    let (status, stderr) = wait_with_timeout(child);
    std::fs::remove_file(&config).ok();
    assert_eq!(status.code(), Some(0), "{stderr}");
}
