//! The supervisor's promises: stages do not outlive it, a stack is never started twice, a
//! crashing stage backs off, and no control client can hold up supervision.

use integration_tests::wire::config_with_tap;
use integration_tests::{config_text, now_ns, pid, scratch_file, stage, supervisor, Stack};
use std::os::unix::net::UnixStream;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const MS: u64 = 1_000_000;
const STAGES: [&str; 6] = ["simulator", "vision", "estimator", "strategy", "motion", "radio"];

/// Whether a process still runs (a zombie waiting for its reaper has exited).
fn alive(pid: u64) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .ok()
        .and_then(|s| s.rsplit(')').next().map(|rest| rest.trim_start().starts_with('Z')))
        .is_some_and(|zombie| !zombie)
}

fn wait_until(what: &str, timeout: Duration, done: impl Fn() -> bool) {
    let start = Instant::now();
    while !done() {
        assert!(start.elapsed() < timeout, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(2));
    }
}

#[test]
fn the_stages_stop_when_their_supervisor_dies_and_radio_leaves_the_robots_stopped() {
    let (text, tap) = config_with_tap("it_orphans", &[]);
    let mut stack = Stack::start_config("it_orphans", &text, 60.0, &[]);
    let status = stack.status().unwrap();
    let pids: Vec<(&str, u64)> = STAGES.iter().map(|s| (*s, pid(&status, s).expect("running"))).collect();
    tap.wait_past(now_ns() + 100 * MS, Duration::from_secs(5));
    let killed_at = now_ns();
    stack.kill_supervisor();
    for (name, pid) in &pids {
        wait_until(&format!("{name} (pid {pid}) to exit"), Duration::from_secs(5), || {
            !alive(*pid)
        });
    }
    let packets = tap.packets_after_flush(Duration::from_secs(5));
    let after: Vec<_> = packets.iter().filter(|p| p.at_ns >= killed_at).collect();
    let last = after.last().expect("radio sent after the supervisor died");
    assert!(last.is_stop(), "radio's last packet stops the robots");
    let moving_late = after
        .iter()
        .filter(|p| p.at_ns > killed_at + 100 * MS && !p.is_stop())
        .count();
    assert_eq!(moving_late, 0, "moving commands later than the command timeout");
    assert!(
        last.at_ns <= killed_at + 100 * MS,
        "radio stopped sending {} ms after its supervisor died",
        (last.at_ns - killed_at) / MS
    );
}

fn run_args(config: &std::path::Path) -> Command {
    let mut cmd = supervisor();
    cmd.args(["run", "--duration", "1", "--config"]).arg(config);
    cmd
}

#[test]
fn a_second_run_of_a_running_stack_is_refused() {
    let stack = Stack::start("it_twice", &[], 60.0);
    let out = run_args(&stack.config).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(4), "{stderr}");
    assert!(stderr.contains("already running"), "{stderr}");
    let summary = stack.stop();
    assert_eq!(summary["restarts"]["radio"], 0, "the first stack ran on: {summary:#}");
}

#[test]
fn a_run_is_refused_while_stages_of_the_stack_live_without_a_supervisor() {
    let name = "it_leftover";
    let config = scratch_file(name, "stack.toml", &config_text(name, &[]));
    // A stage left over (here started by hand, as a dead supervisor would have left it).
    let mut leftover = supervisor()
        .args(["stage", "strategy"])
        .env(runtime::CONFIG_ENV, &config)
        .env("RUST_LOG", "warn")
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let prefix = format!("ssl_{name}_");
    wait_until("the leftover stage's node", Duration::from_secs(10), || {
        runtime::live_nodes(&prefix).is_ok_and(|n| !n.is_empty())
    });
    let out = run_args(&config).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(4), "{stderr}");
    assert!(
        stderr.contains(&format!("strategy (pid {})", leftover.id())),
        "names the stage and its pid: {stderr}"
    );
    leftover.kill().unwrap();
    leftover.wait().unwrap();
    let out = run_args(&config).output().unwrap();
    assert!(
        out.status.success(),
        "runs once the leftover is gone: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_stage_that_exits_at_start_is_restarted_after_growing_delays() {
    let name = "it_backoff";
    let text = config_text(
        name,
        &[("strategy", "binary = \"/bin/sh\"\nargs = [\"-c\", \"exit 3\"]")],
    );
    let config = scratch_file(name, "stack.toml", &text);
    let mut run = supervisor()
        .args(["run", "--duration", "4", "--config"])
        .arg(&config)
        .env("RUST_LOG", "warn")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // The times at which the restart count went up, as `status` saw them.
    let mut seen: Vec<(f64, u64)> = vec![];
    let start = Instant::now();
    while start.elapsed() < Duration::from_millis(3500) {
        let out = supervisor()
            .args(["status", "--json", "--config"])
            .arg(&config)
            .output()
            .unwrap();
        if let Ok(s) = serde_json::from_slice::<serde_json::Value>(&out.stdout) {
            let restarts = stage(&s, "strategy")["restarts"].as_u64().unwrap_or(0);
            if seen.last().is_none_or(|&(_, r)| r != restarts) {
                seen.push((start.elapsed().as_secs_f64(), restarts));
            }
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(run.wait().unwrap().code().is_some());
    let restarts = seen.last().map_or(0, |&(_, r)| r);
    // 0, 100, 200, 400, 800, 1600 ms: six restarts in about three seconds, not thousands.
    assert!((4..=7).contains(&restarts), "{restarts} restarts: {seen:?}");
    let gaps: Vec<f64> = seen.windows(2).skip(1).map(|w| w[1].0 - w[0].0).collect();
    for pair in gaps.windows(2) {
        assert!(
            pair[1] > 1.4 * pair[0],
            "each delay about twice the one before: {seen:?}"
        );
    }
}

/// Kills `name` and returns how long it took to be back and publishing.
fn time_to_come_back(stack: &Stack, name: &str) -> Duration {
    let old = pid(&stack.status().unwrap(), name).unwrap();
    let start = Instant::now();
    assert!(stack.cli(&["kill", name]).status.success());
    stack.wait_for(&format!("{name} back"), Duration::from_secs(15), |s| {
        pid(s, name).is_some_and(|p| p != old) && stage(s, name)["frames"].as_u64().unwrap_or(0) > 0
    });
    start.elapsed()
}

#[test]
fn a_silent_control_client_does_not_hold_up_supervision() {
    let stack = Stack::start("it_silent_client", &[], 60.0);
    let alone = time_to_come_back(&stack, "estimator");
    let socket = format!("/tmp/ssl-stack-test/{}.sock", stack.name);
    let _silent = UnixStream::connect(&socket).expect("connects");
    let beside_silent = time_to_come_back(&stack, "estimator");
    // A supervisor that waited on the client would lose its 2 s read timeout per connection.
    assert!(
        beside_silent < alone + Duration::from_millis(500),
        "back in {beside_silent:?} beside a silent client, {alone:?} without"
    );
    // A hot restart waiting for a frozen stage to exit holds up nothing either.
    let frozen = pid(&stack.status().unwrap(), "strategy").unwrap();
    // SAFETY: SIGSTOP to a stage of our own stack; the restart's SIGKILL ends it.
    unsafe { libc::kill(frozen as i32, libc::SIGSTOP) };
    let restart = {
        let config = stack.config.clone();
        std::thread::spawn(move || {
            supervisor()
                .args(["restart", "strategy", "--config"])
                .arg(config)
                .output()
                .unwrap()
        })
    };
    let during_restart = time_to_come_back(&stack, "motion");
    let out = restart.join().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(
        during_restart < alone + Duration::from_millis(500),
        "motion back in {during_restart:?} while a restart waited for strategy, {alone:?} alone"
    );
    let summary = stack.stop();
    assert_eq!(summary["restarts"]["strategy"], 1, "{summary:#}");
}
