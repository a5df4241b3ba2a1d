//! The whole stack under the supervisor, against the built-in simulator: crashes, hangs and
//! hot restarts while the radio keeps streaming.

use integration_tests::{now_ns, pid, stage, Stack};
use std::time::Duration;

const STAGES: [&str; 5] = ["vision", "estimator", "strategy", "motion", "radio"];
/// Three periods of the 60 Hz floor: a repeat comes a period and the repeat margin (4 ms) after
/// the last fresh command, late by however long a shared two-core machine takes to wake the
/// radio (up to 10 ms seen). A floor that waited for upstream would show a stage's restart
/// (hundreds of milliseconds).
const MAX_GAP_MS: f64 = 3.0 * 1000.0 / 60.0;
const COME_BACK: Duration = Duration::from_secs(15);

/// Kills `name` and waits until a new process of it publishes again.
fn kill_and_wait(stack: &Stack, name: &str) {
    let before = stack.status().expect("status");
    let old_pid = pid(&before, name).expect("stage running");
    let out = stack.cli(&["kill", name]);
    assert!(
        out.status.success(),
        "kill {name}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    stack.wait_for(&format!("{name} to come back and publish"), COME_BACK, |s| {
        let st = stage(s, name);
        pid(s, name).is_some_and(|p| p != old_pid) && st["frames"].as_u64().unwrap_or(0) > 0
    });
}

#[test]
fn every_killed_stage_comes_back_while_radio_keeps_its_rate() {
    let stack = Stack::start("it_kill_each", &[], 120.0);
    for name in STAGES {
        kill_and_wait(&stack, name);
    }
    // Radio's own restart (spawn, open the services) is a gap in the floor; two seconds of the
    // new radio keep that gap a small part of the run the rate is checked over.
    stack.wait_for("the new radio to run two seconds", COME_BACK, |s| {
        stage(s, "radio")["uptime_s"].as_f64().unwrap_or(0.0) >= 2.0
    });
    let summary = stack.stop();
    for name in STAGES {
        assert!(
            summary["restarts"][name].as_u64().unwrap() >= 1,
            "{name} restarted: {summary:#}"
        );
    }
    assert_eq!(summary["stale_commands_sent"], 0, "{summary:#}");
    let gap = summary["radio_max_gap_ms"].as_f64().unwrap();
    assert!(gap <= MAX_GAP_MS, "radio gap {gap} ms over three periods: {summary:#}");
    // The 60 Hz floor held over the whole run, radio's restart included.
    let expected = 60.0 * summary["duration_s"].as_f64().unwrap();
    assert!(
        summary["radio_ticks"].as_u64().unwrap() as f64 >= 0.8 * expected,
        "{summary:#}"
    );
    assert!(summary["latency_us"]["p50"].as_f64().unwrap() > 0.0, "{summary:#}");
}

#[test]
fn killing_motion_for_good_makes_radio_send_stops_within_the_timeout() {
    let stack = Stack::start("it_motion_down", &[("motion", "restart = \"never\"")], 60.0);
    let killed_at = now_ns();
    assert!(stack.cli(&["kill", "motion"]).status.success());
    let status = stack.wait_for("radio to send stop commands", Duration::from_secs(5), |s| {
        s["radio_stopping_since_ns"].as_u64().unwrap_or(0) > 0
    });
    let since = status["radio_stopping_since_ns"].as_u64().unwrap();
    let delay_ms = since.saturating_sub(killed_at) as f64 / 1e6;
    // The newest command ages out after 100 ms; the next floor tick sends the stop.
    assert!(
        delay_ms <= 100.0 + MAX_GAP_MS,
        "stops began {delay_ms} ms after the kill"
    );
    assert_eq!(stage(&status, "motion")["state"], "down");
    let summary = stack.stop();
    assert_eq!(summary["stale_commands_sent"], 0);
    assert!(summary["radio_stops_sent"].as_u64().unwrap() > 0);
}

#[test]
fn a_frozen_stage_is_detected_by_its_heartbeat_and_restarted() {
    let stack = Stack::start("it_frozen", &[], 60.0);
    let status = stack.status().unwrap();
    let frozen = pid(&status, "strategy").unwrap();
    // SAFETY: SIGSTOP to a process of our own stack.
    unsafe { libc::kill(frozen as i32, libc::SIGSTOP) };
    let after = stack.wait_for("the frozen strategy to be replaced", COME_BACK, |s| {
        pid(s, "strategy").is_some_and(|p| p != frozen) && stage(s, "strategy")["frames"].as_u64().unwrap_or(0) > 0
    });
    assert_eq!(stage(&after, "strategy")["restarts"], 1);
    let summary = stack.stop();
    assert_eq!(summary["stale_commands_sent"], 0);
}

#[test]
fn fifty_kill_cycles_leave_the_shared_memory_at_its_baseline() {
    // Crashes rehearsed back to back: without the backoff a restart is immediate.
    let no_backoff = "backoff_initial_ms = 0";
    let stack = Stack::start(
        "it_shm",
        &[
            ("estimator", no_backoff),
            ("strategy", no_backoff),
            ("motion", no_backoff),
        ],
        300.0,
    );
    let baseline = stack.shm_files();
    assert!(baseline > 0, "the stack's shared memory is visible under /dev/shm");
    for cycle in 0..50 {
        kill_and_wait(&stack, ["estimator", "strategy", "motion"][cycle % 3]);
    }
    assert_eq!(stack.shm_files(), baseline, "files in /dev/shm after 50 kill cycles");
    stack.stop();
}

#[test]
fn status_restart_kill_and_stop_work_from_a_second_process() {
    let stack = Stack::start("it_cli", &[], 60.0);
    let table = stack.cli(&["status"]);
    let text = String::from_utf8_lossy(&table.stdout);
    for name in STAGES {
        assert!(text.contains(name), "status table lists {name}:\n{text}");
    }
    let old = pid(&stack.status().unwrap(), "strategy").unwrap();
    let out = stack.cli(&["restart", "strategy"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let status = stack.wait_for("strategy to publish after its hot restart", COME_BACK, |s| {
        pid(s, "strategy").is_some_and(|p| p != old) && stage(s, "strategy")["frames"].as_u64().unwrap_or(0) > 0
    });
    assert_eq!(stage(&status, "strategy")["restarts"], 1);
    assert_eq!(stage(&status, "motion")["restarts"], 0, "nothing else restarts");
    assert!(!stack.cli(&["kill", "no-such-stage"]).status.success());
    kill_and_wait(&stack, "estimator");
    let summary = stack.stop();
    assert_eq!(summary["restarts"]["strategy"], 1);
    assert_eq!(summary["restarts"]["estimator"], 1);
}

#[test]
fn the_operators_referee_buttons_reach_the_game_and_the_status() {
    let stack = Stack::start("it_operator", &[], 60.0);
    for (button, command) in [
        (&["halt"][..], "Halt"),
        (&["free-kick", "yellow"][..], "DirectFree(Yellow)"),
        // A negative coordinate is a number, not a flag.
        (&["place", "yellow", "1.0", "-1.5"][..], "BallPlacement(Yellow)"),
        (&["stop"][..], "Stop"),
    ] {
        let mut args = vec!["referee"];
        args.extend_from_slice(button);
        let out = stack.cli(&args);
        assert!(
            out.status.success(),
            "referee {button:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        stack.wait_for(&format!("the referee to say {command}"), Duration::from_secs(5), |s| {
            s["referee_command"] == command
        });
    }
    let wrong = stack.cli(&["referee", "goal"]);
    assert!(!wrong.status.success(), "an unknown button is refused");
    assert!(String::from_utf8_lossy(&wrong.stderr).contains("unknown operator request"));
    stack.stop();
}
