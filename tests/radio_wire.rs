//! Radio judged by what arrives on the wire (a relay between radio and the simulator): stale
//! commands never go out, whoever publishes them, and the 60 Hz floor keeps in phase with the
//! command stream instead of doubling it.

use domain::RobotCommand;
use integration_tests::wire::{config_with_tap, Tap, WirePacket};
use integration_tests::{now_ns, pid, stage, Stack};
use ipc_types::{CommandFrame, Topic};
use std::time::Duration;

const MS: u64 = 1_000_000;
const TIMEOUT_MS: u64 = 100;
/// One period of the floor and its margin.
const PERIOD_MS: u64 = 17 + 4;

fn moving_packets(packets: &[WirePacket], from_ns: u64) -> Vec<u64> {
    packets
        .iter()
        .filter(|p| p.at_ns >= from_ns && !p.is_stop())
        .map(|p| (p.at_ns - from_ns) / MS)
        .collect()
}

#[test]
fn a_frozen_motion_leaves_only_stops_on_the_wire_after_the_timeout() {
    let (text, tap) = config_with_tap("it_wire_frozen", &[]);
    let stack = Stack::start_config("it_wire_frozen", &text, 60.0, &[]);
    let motion = pid(&stack.status().unwrap(), "motion").unwrap();
    tap.wait_past(now_ns() + 200 * MS, Duration::from_secs(5));
    let frozen_at = now_ns();
    // SAFETY: SIGSTOP to a stage of our own stack.
    unsafe { libc::kill(motion as i32, libc::SIGSTOP) };
    // Well before the supervisor's heartbeat check replaces motion (500 ms).
    tap.wait_past(frozen_at + 400 * MS, Duration::from_secs(5));
    let packets = tap.packets();
    assert!(
        !moving_packets(&packets, frozen_at.saturating_sub(300 * MS)).is_empty(),
        "robots were moving before the freeze"
    );
    let late = moving_packets(&packets, frozen_at + (TIMEOUT_MS + PERIOD_MS) * MS);
    assert!(late.is_empty(), "moving commands {late:?} ms after the timeout");
    let after = packets.iter().filter(|p| p.at_ns >= frozen_at + 150 * MS).count();
    assert!(after >= 10, "stops keep streaming: {after} packets");
    // SAFETY: as above.
    unsafe { libc::kill(motion as i32, libc::SIGCONT) };
    let summary = stack.stop();
    assert_eq!(summary["stale_commands_sent"], 0, "{summary:#}");
}

/// A robot command for a robot motion does not drive (it is down anyway).
fn drive(id: u8) -> RobotCommand {
    RobotCommand {
        id,
        forward: 1.0,
        ..RobotCommand::default()
    }
}

#[test]
fn a_command_frame_with_an_old_vision_origin_is_never_sent() {
    let name = "it_wire_old_origin";
    let (text, tap) = config_with_tap(name, &[("motion", "restart = \"never\"")]);
    let stack = Stack::start_config(name, &text, 60.0, &[]);
    assert!(stack.cli(&["kill", "motion"]).status.success());
    stack.wait_for("motion down and radio sending stops", Duration::from_secs(5), |s| {
        stage(s, "motion")["state"] == "down" && s["radio_stopping_since_ns"].as_u64().unwrap_or(0) > 0
    });
    // The test stands in for motion on the stack's command topic.
    let node = runtime::open_node("fake_motion", &format!("ssl_{name}_")).unwrap();
    let commands = runtime::publish_on::<CommandFrame>(&node, Topic::Commands).unwrap();
    let check = |origin_ns: u64| -> bool {
        let sent_at = now_ns();
        commands.publish(origin_ns, |h| CommandFrame::new(h, &[drive(9)]));
        tap.wait_past(sent_at + 60 * MS, Duration::from_secs(5));
        tap.packets()
            .iter()
            .filter(|p| p.at_ns >= sent_at)
            .any(|p| p.commands().iter().any(|c| c.id == 9 && c.forward > 0.5))
    };
    assert!(
        !check(now_ns() - 1_000 * MS),
        "a frame whose picture is a second old moved robot 9"
    );
    assert!(!check(0), "a frame with no vision origin moved robot 9");
    assert!(check(now_ns()), "a fresh frame reaches the wire (the check can see it)");
    let summary = stack.stop();
    assert_eq!(summary["stale_commands_sent"], 0, "{summary:#}");
}

#[test]
fn the_floor_keeps_in_phase_with_the_commands() {
    let (text, tap): (String, Tap) = config_with_tap("it_wire_phase", &[]);
    let stack = Stack::start_config("it_wire_phase", &text, 60.0, &[]);
    let from = now_ns();
    tap.wait_past(from + 5_000 * MS, Duration::from_secs(15));
    let packets: Vec<WirePacket> = tap.packets().into_iter().filter(|p| p.at_ns >= from).collect();
    let span_s = (packets.last().unwrap().at_ns - packets[0].at_ns) as f64 / 1e9;
    let rate = (packets.len() - 1) as f64 / span_s;
    // A repeat of the old command just before the new one shows as two packets close together.
    let close = packets.windows(2).filter(|w| w[1].at_ns - w[0].at_ns < 3 * MS).count();
    let identical = packets.windows(2).filter(|w| w[1].bytes == w[0].bytes).count();
    let summary = stack.stop();
    println!(
        "{} packets in {span_s:.1} s: {rate:.1} per second, {close} within 3 ms of the previous, {identical} identical to it",
        packets.len()
    );
    assert!(
        (54.0..=66.0).contains(&rate),
        "{rate:.1} packets per second on the wire: {summary:#}"
    );
    assert!(
        close as f64 <= 0.02 * packets.len() as f64,
        "{close} of {} packets came within 3 ms of the previous",
        packets.len()
    );
}
