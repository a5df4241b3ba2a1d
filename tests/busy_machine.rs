//! The stack on a busy machine: beside CPU hogs that keep every core busy, the supervisor tells
//! a starved stage from a hung one (no restart) and the stack's priority keeps the radio's
//! stream whole. Its own test binary: the hogs would slow every other test beside them.

use integration_tests::Stack;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Four runnable threads per core: more than a build and a simulator beside the stack.
const HOGS_PER_CORE: usize = 4;

/// Busy threads at the ordinary priority, until `stop` is set.
fn hogs(stop: &Arc<AtomicBool>) -> Vec<std::thread::JoinHandle<u64>> {
    let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
    (0..HOGS_PER_CORE * cores)
        .map(|_| {
            let stop = stop.clone();
            std::thread::spawn(move || {
                let mut spins = 0u64;
                while !stop.load(Ordering::Relaxed) {
                    spins = std::hint::black_box(spins.wrapping_add(1));
                }
                spins
            })
        })
        .collect()
}

#[test]
fn beside_cpu_hogs_nothing_restarts_and_the_radio_keeps_streaming() {
    // The latency-critical path under the real-time policy, as config/sim.toml has it.
    let stack = Stack::start(
        "it_busy",
        &[
            ("vision", "realtime_priority = 10"),
            ("estimator", "realtime_priority = 10"),
            ("motion", "realtime_priority = 10"),
            ("radio", "realtime_priority = 20"),
        ],
        120.0,
    );
    let before = stack.status().unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let threads = hogs(&stop);
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(20) {
        std::thread::sleep(Duration::from_millis(200));
    }
    stop.store(true, Ordering::Relaxed);
    let spins: u64 = threads.into_iter().map(|t| t.join().unwrap()).sum();
    assert!(spins > 0, "the hogs ran");
    let summary = stack.stop();
    println!("{summary:#}");
    for (stage, restarts) in summary["restarts"].as_object().unwrap() {
        assert_eq!(restarts, 0, "{stage} was restarted: {summary:#}");
    }
    let gap = summary["radio_max_gap_ms"].as_f64().unwrap();
    assert!(gap < 50.0, "the radio fell silent for {gap} ms: {summary:#}");
    let frames = |s: &serde_json::Value| s["summary"]["frames"]["motion"].as_u64().unwrap_or(0);
    let worlds = summary["frames"]["motion"].as_u64().unwrap() - frames(&before);
    assert!(
        worlds as f64 > 0.8 * 60.0 * 20.0,
        "motion kept working: {worlds} frames in 20 s"
    );
}

/// Runs a busy loop for `burst` under SCHED_FIFO on `cpu`: nothing of ordinary priority runs
/// on that core meanwhile (the stack and its supervisor included).
fn real_time_burst(cpu: usize, burst: Duration) -> std::thread::JoinHandle<()> {
    std::thread::spawn(move || {
        // SAFETY: affinity and policy of the calling thread, with structs we own.
        unsafe {
            let mut set: libc::cpu_set_t = std::mem::zeroed();
            libc::CPU_SET(cpu, &mut set);
            assert_eq!(libc::sched_setaffinity(0, size_of::<libc::cpu_set_t>(), &set), 0);
            let param = libc::sched_param { sched_priority: 1 };
            let rc = libc::sched_setscheduler(0, libc::SCHED_FIFO, &param);
            assert_eq!(
                rc,
                0,
                "real-time hogs need root or CAP_SYS_NICE: {}",
                std::io::Error::last_os_error()
            );
        }
        let start = Instant::now();
        while start.elapsed() < burst {
            std::hint::spin_loop();
        }
    })
}

#[test]
fn a_stack_starved_for_longer_than_the_heartbeat_timeout_is_not_taken_for_hung() {
    let stack = Stack::start("it_starved", &[], 120.0);
    let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
    for _ in 0..3 {
        // 700 ms without a CPU for anyone: longer than the 500 ms heartbeat timeout.
        let bursts: Vec<_> = (0..cores)
            .map(|cpu| real_time_burst(cpu, Duration::from_millis(700)))
            .collect();
        for b in bursts {
            b.join().unwrap();
        }
        std::thread::sleep(Duration::from_millis(1500));
    }
    let summary = stack.stop();
    for (stage, restarts) in summary["restarts"].as_object().unwrap() {
        assert_eq!(restarts, 0, "{stage} was restarted: {summary:#}");
    }
    let gap = summary["radio_max_gap_ms"].as_f64().unwrap();
    assert!(gap > 500.0, "the bursts starved the stack ({gap} ms radio gap)");
}
