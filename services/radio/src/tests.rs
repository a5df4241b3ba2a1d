use super::*;
use prost::Message;

const MS: u64 = 1_000_000;

fn radio() -> Radio {
    Radio::new(&RadioConfig {
        robot_ids: vec![0, 1],
        ..RadioConfig::default()
    })
}

fn moving(id: u8) -> Vec<RobotCommand> {
    vec![RobotCommand {
        id,
        forward: 1.0,
        ..RobotCommand::default()
    }]
}

#[test]
fn a_new_frame_is_sent_at_once_and_its_latency_recorded() {
    let mut r = radio();
    let p = r.on_commands(moving(0), 100 * MS, 95 * MS, 101 * MS);
    assert_eq!(p.kind, SendKind::Fresh);
    assert_eq!(r.counters.latency.max_ns, 6 * MS);
}

#[test]
fn the_floor_repeats_while_fresh_then_sends_stops() {
    let mut r = radio();
    r.on_commands(moving(0), 100 * MS, 100 * MS, 100 * MS);
    assert_eq!(r.on_tick(110 * MS), None, "within a period nothing is due");
    let mut t = 100 * MS;
    let mut kinds = vec![];
    while t < 300 * MS {
        t = r.next_send_ns();
        kinds.push((t, r.on_tick(t).expect("due").kind));
    }
    for (t, kind) in kinds {
        let age = t - 100 * MS;
        let expected = if age <= 100 * MS {
            SendKind::Repeat
        } else {
            SendKind::Stop
        };
        assert_eq!(kind, expected, "at age {} ms", age / MS);
    }
    assert_eq!(r.counters.stale_sent, 0);
    assert!(r.counters.max_gap_ns <= 17 * MS);
    assert!(r.counters.stopping_since_ns > 200 * MS);
}

#[test]
fn an_old_frame_arriving_late_is_not_sent() {
    let mut r = radio();
    let p = r.on_commands(moving(1), 100 * MS, 100 * MS, 250 * MS);
    assert_eq!(p.kind, SendKind::Stop);
    assert!(p.commands.iter().all(|c| c.is_stop()));
    assert_eq!(r.counters.stale_sent, 0);
}

#[test]
fn commands_are_clamped_to_the_limits_on_the_wire() {
    let wild = RobotCommand {
        id: 3,
        forward: 30.0,
        left: 40.0,
        angular: 100.0,
        kick_speed: 12.0,
        ..RobotCommand::default()
    };
    let limits = Limits {
        max_speed: 3.0,
        max_angular_speed: 10.0,
        max_kick_speed: 6.5,
    };
    let mut encoder = Encoder {
        backend: stack_config::RadioBackend::Simulation,
        limits,
        yellow: false,
        next_sequence: 0,
    };
    let bytes = encoder.encode(&[wild], 0.0);
    let decoded = proto::sim::RobotControl::decode(bytes.as_slice()).unwrap();
    let c = &decoded.robot_commands[0];
    assert_eq!(c.id, 3);
    assert_eq!(c.kick_speed, Some(6.5));
    let Some(proto::sim::robot_move_command::Command::LocalVelocity(v)) = &c.move_command.as_ref().unwrap().command
    else {
        panic!("local velocity expected")
    };
    assert!(((v.forward.powi(2) + v.left.powi(2)).sqrt() - 3.0).abs() < 1e-5);
    assert_eq!(v.angular, 10.0);
}

#[test]
fn non_finite_numbers_go_out_as_zero_on_the_simulation_protocol() {
    let broken = RobotCommand {
        id: 2,
        forward: f64::INFINITY,
        left: f64::NAN,
        angular: f64::NEG_INFINITY,
        kick_speed: f64::NAN,
        ..RobotCommand::default()
    };
    let mut encoder = Encoder::new(&RadioConfig::default(), false);
    let bytes = encoder.encode(&[broken], 0.0);
    let decoded = proto::sim::RobotControl::decode(bytes.as_slice()).unwrap();
    let c = &decoded.robot_commands[0];
    assert_eq!(c.kick_speed, Some(0.0));
    let Some(proto::sim::robot_move_command::Command::LocalVelocity(v)) = &c.move_command.as_ref().unwrap().command
    else {
        panic!("local velocity expected")
    };
    assert_eq!((v.forward, v.left, v.angular), (0.0, 0.0, 0.0));
}
