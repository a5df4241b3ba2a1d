//! What the supervisor reports: the live status table and the end-of-run summary.

use ipc_types::LatencyHistogram;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageStatus {
    pub stage: String,
    pub pid: Option<u32>,
    /// starting, running, degraded, stopping, down, backoff, gave-up.
    pub state: String,
    pub restarts: u32,
    pub uptime_s: f64,
    /// Output frames per second over the last second.
    pub frame_rate_hz: f64,
    /// Frames published by the current process.
    pub frames: u64,
    /// Inputs the current process rejected: malformed or impossible packets and frames,
    /// entities with non-finite numbers.
    #[serde(default)]
    pub rejected: u64,
    /// Stage latency (origin to publish), or radio's end-to-end p50 (ms).
    pub latency_ms: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StatusReport {
    pub stack: String,
    pub uptime_s: f64,
    /// The referee's current command, e.g. `PrepareKickoff(Blue)`; empty before any packet.
    pub referee_command: String,
    pub stages: Vec<StageStatus>,
    /// Monotonic time (ns) since which radio has been sending stop commands; 0 when it is not.
    pub radio_stopping_since_ns: u64,
    pub summary: Summary,
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LatencyUs {
    pub p50: f64,
    pub p99: f64,
    pub max: f64,
}

impl LatencyUs {
    pub fn from_histogram(h: &LatencyHistogram) -> LatencyUs {
        let us = |ns: Option<u64>| ns.map_or(0.0, |v| v as f64 / 1000.0);
        LatencyUs {
            p50: us(h.quantile_ns(0.5)),
            p99: us(h.quantile_ns(0.99)),
            max: h.max_ns as f64 / 1000.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Score {
    pub blue: u32,
    pub yellow: u32,
}

/// The end-of-run summary (`--summary-json`); counters add up over every process instance.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Summary {
    pub duration_s: f64,
    pub radio_ticks: u64,
    /// Longest gap between radio packets within one radio process.
    pub radio_max_gap_ms: f64,
    pub stale_commands_sent: u64,
    pub radio_stops_sent: u64,
    pub restarts: BTreeMap<String, u32>,
    pub frames: BTreeMap<String, u64>,
    /// Vision packet received -> radio packet sent.
    pub latency_us: LatencyUs,
    pub score: Score,
}

impl StatusReport {
    /// The table `supervisor status` prints.
    pub fn table(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "stack {}  up {:.0} s  score blue {} : {} yellow  referee {}",
            self.stack, self.uptime_s, self.summary.score.blue, self.summary.score.yellow, self.referee_command
        );
        let _ = writeln!(
            out,
            "{:<10} {:>8} {:<9} {:>8} {:>9} {:>8} {:>10} {:>9}",
            "stage", "pid", "state", "restarts", "uptime_s", "rate_hz", "latency_ms", "rejected"
        );
        for s in &self.stages {
            let _ = writeln!(
                out,
                "{:<10} {:>8} {:<9} {:>8} {:>9.1} {:>8.1} {:>10} {:>9}",
                s.stage,
                s.pid.map_or("-".to_string(), |p| p.to_string()),
                s.state,
                s.restarts,
                s.uptime_s,
                s.frame_rate_hz,
                s.latency_ms.map_or("-".to_string(), |l| format!("{l:.2}")),
                s.rejected,
            );
        }
        let l = &self.summary.latency_us;
        let _ = write!(
            out,
            "radio: {} packets, max gap {:.1} ms, stale sent {}, latency p50 {:.0} us p99 {:.0} us max {:.0} us",
            self.summary.radio_ticks,
            self.summary.radio_max_gap_ms,
            self.summary.stale_commands_sent,
            l.p50,
            l.p99,
            l.max
        );
        out
    }

    /// One line for logs and the live status line.
    pub fn line(&self) -> String {
        let stages: Vec<String> = self.stages.iter().map(|s| format!("{}:{}", s.stage, s.state)).collect();
        format!(
            "t={:.0}s score {}:{} {} radio {:.0} Hz gap {:.1} ms p50 {:.0} us | {}",
            self.uptime_s,
            self.summary.score.blue,
            self.summary.score.yellow,
            self.referee_command,
            self.stages
                .iter()
                .find(|s| s.stage == "radio")
                .map_or(0.0, |s| s.frame_rate_hz),
            self.summary.radio_max_gap_ms,
            self.summary.latency_us.p50,
            stages.join(" ")
        )
    }
}
