//! Benchmarks of the stack. `cargo bench -p benches` runs them all:
//! - `pipeline_latency`: the whole stack against the built-in simulator, end-to-end latency
//!   and radio timing, printed as a table;
//! - `algorithms`: criterion timings of CalcMotion2D and an estimator update;
//! - `motion_quality`: CalcMotion2D and interception against their references;
//! - `estimation_quality`: the estimator against the simulator's truth;
//! - `motion_closed_loop`: motion driving simulated robots (random poses among movers, passes
//!   intercepted) over many seeds.
//!
//! This library holds what the quality benches print in their headers.

use std::time::{SystemTime, UNIX_EPOCH};

/// The CPU model and its logical CPU count, from /proc/cpuinfo.
pub fn machine() -> String {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = cpuinfo
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split(':').nth(1))
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|| "unknown CPU".into());
    let cpus = cpuinfo.lines().filter(|l| l.starts_with("processor")).count();
    format!("{model}, {cpus} logical CPUs")
}

/// Today (UTC) as YYYY-MM-DD (the civil-from-days algorithm of H. Hinnant).
pub fn date() -> String {
    let seconds = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs()) as i64;
    let z = seconds.div_euclid(86_400) + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
}
