//! End-to-end latency of the running stack: vision packet received -> radio packet sent, and
//! the radio's timing, from `supervisor run --duration` against the built-in simulator.
//!
//! `cargo bench -p benches --bench pipeline_latency [-- SECONDS]` (default 20 s).

use integration_tests::{config_text, scratch_file, supervisor};

fn main() {
    let seconds: f64 = std::env::args().skip(1).find_map(|a| a.parse().ok()).unwrap_or(20.0);
    let config = scratch_file("bench_latency", "stack.toml", &config_text("bench_latency", &[]));
    let summary_path = config.with_file_name("summary.json");
    let status = supervisor()
        .args(["run", "--config"])
        .arg(&config)
        .args(["--duration", &seconds.to_string(), "--summary-json"])
        .arg(&summary_path)
        .env("RUST_LOG", "warn")
        .stdout(std::process::Stdio::null())
        .status()
        .expect("supervisor runs");
    assert!(status.success(), "supervisor run failed: {status:?}");
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&summary_path).unwrap()).unwrap();
    let f = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
    let duration = f(&s["duration_s"]);
    println!("pipeline latency, {duration:.1} s against the built-in simulator");
    println!("| metric | value |");
    println!("|---|---|");
    println!(
        "| end-to-end latency p50 (vision packet in -> radio packet out) | {:.0} us |",
        f(&s["latency_us"]["p50"])
    );
    println!("| end-to-end latency p99 | {:.0} us |", f(&s["latency_us"]["p99"]));
    println!("| end-to-end latency max | {:.0} us |", f(&s["latency_us"]["max"]));
    println!("| radio packets per second | {:.1} |", f(&s["radio_ticks"]) / duration);
    println!("| radio longest gap | {:.1} ms |", f(&s["radio_max_gap_ms"]));
    println!("| stale commands sent | {} |", s["stale_commands_sent"]);
    for stage in ["vision", "estimator", "strategy", "motion", "radio"] {
        println!(
            "| {stage} frames per second | {:.1} |",
            f(&s["frames"][stage]) / duration
        );
    }
}
