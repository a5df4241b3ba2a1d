use super::*;
use prost::Message;

const MS: u64 = 1_000_000;

/// The timings below are written for a 4 ms repeat margin.
fn config() -> RadioConfig {
    RadioConfig {
        robot_ids: vec![0, 1],
        repeat_margin_ms: 4.0,
        ..RadioConfig::default()
    }
}

fn moving(id: u8) -> Vec<RobotCommand> {
    vec![RobotCommand {
        id,
        forward: 1.0,
        ..RobotCommand::default()
    }]
}

fn frame(seq: u64, origin_ms: u64, commands: Vec<RobotCommand>) -> Received {
    Received {
        seq,
        origin_ns: origin_ms * MS,
        commands,
    }
}

/// A radio and its audit driven as the process drives them: every frame is recorded by the
/// audit on arrival, every packet the decision hands out is "sent" and audited.
struct Rig {
    radio: Radio,
    audit: Audit,
    sent: Vec<(u64, Packet)>,
}

impl Rig {
    fn new() -> Rig {
        Rig {
            radio: Radio::new(&config()),
            audit: Audit::new(&config()),
            sent: vec![],
        }
    }

    fn arrive(&mut self, f: Received, now_ns: u64) -> SendKind {
        self.audit.received(&f);
        let packet = self.radio.on_commands(f, now_ns);
        self.send(packet, now_ns)
    }

    /// Runs the floor from `from_ns` to `to_ns`, waking when the radio asks to.
    fn floor(&mut self, to_ns: u64) {
        loop {
            let t = self.radio.next_send_ns();
            if t > to_ns {
                break;
            }
            let packet = self.radio.on_tick(t).expect("due when asked for");
            self.send(packet, t);
        }
    }

    fn send(&mut self, packet: Packet, now_ns: u64) -> SendKind {
        self.audit.sent(&packet, now_ns);
        let kind = packet.kind;
        self.sent.push((now_ns, packet));
        kind
    }
}

#[test]
fn a_new_frame_is_sent_at_once_and_its_latency_recorded_from_its_vision_origin() {
    let mut rig = Rig::new();
    assert_eq!(rig.arrive(frame(1, 95, moving(0)), 101 * MS), SendKind::Fresh);
    assert_eq!(rig.audit.counters.latency.max_ns, 6 * MS);
    assert_eq!(rig.audit.counters.fresh, 1);
}

#[test]
fn the_floor_repeats_while_fresh_then_sends_stops() {
    let mut rig = Rig::new();
    rig.arrive(frame(1, 100, moving(0)), 100 * MS);
    assert_eq!(rig.radio.on_tick(110 * MS), None, "within a period nothing is due");
    rig.floor(300 * MS);
    for (t, packet) in &rig.sent[1..] {
        let age = t - 100 * MS;
        let expected = if age <= 100 * MS {
            SendKind::Repeat
        } else {
            SendKind::Stop
        };
        assert_eq!(packet.kind, expected, "at age {} ms", age / MS);
    }
    let c = rig.audit.counters;
    assert_eq!(c.stale_sent, 0);
    // Repeats at 20.7 ms (a period and the margin), then every period until the age passes 100.
    assert!(c.repeats == 5 && c.stops >= 5, "{c:?}");
    assert!(c.max_gap_ns <= 17 * MS + 4 * MS, "period and margin: {c:?}");
    assert!(c.stopping_since_ns > 200 * MS);
}

#[test]
fn repeats_come_only_when_a_new_command_is_overdue_by_the_margin() {
    // Commands every period with up to 3 ms of jitter (less than the 4 ms margin): no repeat.
    let mut rig = Rig::new();
    let period = 1e9 / 60.0;
    let mut jitter = domain::random::SplitMix64::new(7);
    for i in 0..120u64 {
        let at = (100.0 * MS as f64 + i as f64 * period + jitter.uniform(0.0, 3.0) * MS as f64) as u64;
        if i > 0 {
            rig.floor(at);
        }
        rig.arrive(frame(i + 1, at / MS, moving(0)), at);
    }
    let c = rig.audit.counters;
    assert_eq!((c.fresh, c.repeats, c.stops), (120, 0, 0), "{c:?}");
    // A command 6 ms late gets one repeat first.
    let last = rig.sent.last().unwrap().0;
    rig.floor(last + (period as u64) + 6 * MS);
    assert_eq!(rig.audit.counters.repeats, 1);
}

#[test]
fn a_frame_whose_vision_origin_is_old_is_never_sent() {
    let mut rig = Rig::new();
    // Published by motion just now, but from a world of a camera picture 150 ms old.
    assert_eq!(rig.arrive(frame(1, 100, moving(1)), 250 * MS), SendKind::Stop);
    let (_, packet) = rig.sent.last().unwrap();
    assert!(packet.commands.iter().all(|c| c.is_stop()));
    // A frame from before any camera was heard has no origin at all.
    assert_eq!(rig.arrive(frame(2, 0, moving(1)), 260 * MS), SendKind::Stop);
    assert_eq!(rig.audit.counters.stale_sent, 0);
}

/// Decisions a broken radio might make; the audit counts every one of them.
#[test]
fn the_audit_catches_broken_decisions() {
    let check = |what: &str, packet: Packet, now_ms: u64| {
        let mut audit = Audit::new(&config());
        audit.received(&frame(7, 100, moving(0)));
        audit.sent(&packet, now_ms * MS);
        assert_eq!(audit.counters.stale_sent, 1, "{what}");
    };
    let repeat = |commands, from| Packet {
        kind: SendKind::Repeat,
        commands,
        from,
    };
    check("repeats the frame past the timeout", repeat(moving(0), Some(7)), 260);
    check("sends commands it never received", repeat(moving(3), Some(7)), 120);
    check("names no frame", repeat(moving(0), None), 120);
    check("names a frame it never received", repeat(moving(0), Some(8)), 120);
    check(
        "labels moving commands as stops",
        Packet {
            kind: SendKind::Stop,
            commands: moving(0),
            from: None,
        },
        120,
    );
    // And the same audit passes the right decision.
    let mut audit = Audit::new(&config());
    audit.received(&frame(7, 100, moving(0)));
    audit.sent(&repeat(moving(0), Some(7)), 190 * MS);
    audit.sent(&Radio::new(&config()).stop_packet(), 260 * MS);
    assert_eq!(audit.counters.stale_sent, 0);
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
