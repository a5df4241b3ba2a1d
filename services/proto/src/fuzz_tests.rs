//! Property-style robustness test: seeded random and mutated inputs must never panic.

use crate::log::{LogIndex, LogReader, LogWriter, MessageType};
use crate::referee::{Command, Referee, TeamInfo};
use crate::sim::{robot_move_command, MoveLocalVelocity, RobotCommand, RobotControl};
use crate::sim::{RobotMoveCommand, SimulationSyncRequest};
use crate::tracked::TrackerWrapperPacket;
use crate::vision::{SslDetectionBall, SslDetectionFrame, SslDetectionRobot, SslWrapperPacket};
use domain::random::SplitMix64;
use prost::Message;
use std::io::Cursor;

const CASES: usize = 100_000;

fn seed_wrapper() -> Vec<u8> {
    let robot = SslDetectionRobot {
        confidence: 0.9,
        robot_id: Some(3),
        x: 1.0,
        y: 2.0,
        orientation: Some(0.5),
        pixel_x: 3.0,
        pixel_y: 4.0,
        height: None,
    };
    SslWrapperPacket {
        detection: Some(SslDetectionFrame {
            frame_number: 7,
            t_capture: 1.0,
            t_sent: 1.1,
            camera_id: 2,
            balls: vec![SslDetectionBall {
                confidence: 1.0,
                area: Some(5),
                x: 10.0,
                y: 20.0,
                z: None,
                pixel_x: 1.0,
                pixel_y: 2.0,
            }],
            robots_yellow: vec![robot.clone(), robot.clone()],
            robots_blue: vec![robot],
            t_capture_camera: None,
        }),
        geometry: None,
        source: Some(2),
    }
    .encode_to_vec()
}

fn seed_referee() -> Vec<u8> {
    let team = TeamInfo {
        name: "team".into(),
        yellow_card_times: vec![1, 300, 70_000],
        foul_counter: Some(2),
        hull_color: Some(1),
        ..Default::default()
    };
    Referee {
        packet_timestamp: 1_700_000_000_000_000,
        command: Command::DirectFreeBlue as i32,
        stage_time_left: Some(-5),
        yellow: team.clone(),
        blue: team,
        status_message: Some("hi".into()),
        ..Default::default()
    }
    .encode_to_vec()
}

fn seed_robot_control() -> Vec<u8> {
    let cmd = RobotCommand {
        id: 1,
        move_command: Some(RobotMoveCommand {
            command: Some(robot_move_command::Command::LocalVelocity(MoveLocalVelocity {
                forward: 1.0,
                left: 0.0,
                angular: 2.0,
            })),
        }),
        kick_speed: Some(3.0),
        kick_angle: None,
        dribbler_speed: None,
    };
    RobotControl {
        robot_commands: vec![cmd.clone(), cmd],
    }
    .encode_to_vec()
}

fn seed_log(wrapper: &[u8], referee: &[u8]) -> Vec<u8> {
    let mut writer = LogWriter::new(Vec::new()).unwrap();
    writer.write_record(1, MessageType::SslVision2014, wrapper).unwrap();
    writer.write_record(2, MessageType::SslRefbox2013, referee).unwrap();
    writer.write_record(3, MessageType::Blank, b"").unwrap();
    writer.finish().unwrap()
}

/// Applies 1..=4 random edits: bit flips, random bytes, varint-ish bytes, inserts, deletes,
/// truncation and duplicated slices (to create plausible but wrong lengths and tags).
fn mutate(rng: &mut SplitMix64, data: &mut Vec<u8>) {
    for _ in 0..1 + rng.below(4) {
        let len = data.len();
        match rng.below(7) {
            0 if len > 0 => {
                let i = rng.below(len);
                data[i] ^= 1 << rng.below(8);
            }
            1 if len > 0 => {
                let i = rng.below(len);
                data[i] = rng.byte();
            }
            2 if len > 0 => {
                // Bytes with the continuation bit set make long or overflowing varints.
                let i = rng.below(len);
                data[i] = 0x80 | rng.byte();
            }
            3 => {
                let i = rng.below(len + 1);
                data.insert(i, rng.byte());
            }
            4 if len > 0 => {
                data.remove(rng.below(len));
            }
            5 => data.truncate(rng.below(len + 1)),
            6 if len > 1 => {
                let start = rng.below(len);
                let end = start + rng.below(len - start) + 1;
                let slice = data[start..end].to_vec();
                let at = rng.below(data.len() + 1);
                data.splice(at..at, slice);
            }
            _ => data.push(rng.byte()),
        }
    }
}

#[derive(Default)]
struct Outcomes {
    ok: usize,
    err: usize,
}

impl Outcomes {
    fn record<T, E>(&mut self, result: Result<T, E>) {
        match result {
            Ok(_) => self.ok += 1,
            Err(_) => self.err += 1,
        }
    }
}

fn read_whole_log(bytes: &[u8]) -> Result<usize, crate::log::LogError> {
    let mut count = 0;
    let mut reader = LogReader::new(Cursor::new(bytes))?;
    let _ = reader.read_index();
    for record in reader {
        let record = record?;
        // Also push log payloads through the decoders, as a log player would.
        match record.known_type() {
            Some(MessageType::SslVision2014) => drop(record.decode::<SslWrapperPacket>()),
            Some(MessageType::SslRefbox2013) => drop(record.decode::<Referee>()),
            Some(MessageType::SslVisionTracker2020) => drop(record.decode::<TrackerWrapperPacket>()),
            Some(MessageType::SslIndex2021) => drop(LogIndex::from_record(&record)),
            _ => {}
        }
        count += 1;
    }
    Ok(count)
}

#[test]
fn random_and_mutated_inputs_never_panic() {
    let wrapper = seed_wrapper();
    let referee = seed_referee();
    let control = seed_robot_control();
    let log = seed_log(&wrapper, &referee);
    // The seeds themselves are valid.
    assert!(SslWrapperPacket::decode(wrapper.as_slice()).is_ok());
    assert!(Referee::decode(referee.as_slice()).is_ok());
    assert!(RobotControl::decode(control.as_slice()).is_ok());
    assert_eq!(read_whole_log(&log).unwrap(), 4);

    let seeds = [&wrapper, &referee, &control, &log];
    let mut rng = SplitMix64(0x9e37_79b9_7f4a_7c15);
    let mut wrapper_outcomes = Outcomes::default();
    let mut referee_outcomes = Outcomes::default();
    let mut control_outcomes = Outcomes::default();
    let mut log_outcomes = Outcomes::default();

    for case in 0..CASES {
        let mut data = if case % 4 == 0 {
            // Pure noise of random length.
            (0..rng.below(200)).map(|_| rng.byte()).collect()
        } else {
            seeds[rng.below(seeds.len())].clone()
        };
        mutate(&mut rng, &mut data);

        wrapper_outcomes.record(SslWrapperPacket::decode(data.as_slice()));
        referee_outcomes.record(Referee::decode(data.as_slice()));
        control_outcomes.record(RobotControl::decode(data.as_slice()));
        drop(SimulationSyncRequest::decode(data.as_slice()));
        drop(TrackerWrapperPacket::decode(data.as_slice()));

        // Noise almost never has a valid log header; give it one half of the time.
        if case % 2 == 0 && !data.starts_with(b"SSL_LOG_FILE") {
            let mut with_header = b"SSL_LOG_FILE\x00\x00\x00\x01".to_vec();
            with_header.extend_from_slice(&data);
            data = with_header;
        }
        log_outcomes.record(read_whole_log(&data));
        drop(LogIndex::read(&mut Cursor::new(&data)));
    }

    // Both paths were exercised: the mutations are neither all harmless nor all fatal.
    for (name, o) in [
        ("wrapper", &wrapper_outcomes),
        ("referee", &referee_outcomes),
        ("robot control", &control_outcomes),
        ("log", &log_outcomes),
    ] {
        assert!(o.ok > CASES / 100, "{name}: only {} decoded", o.ok);
        assert!(o.err > CASES / 100, "{name}: only {} errors", o.err);
    }
}
