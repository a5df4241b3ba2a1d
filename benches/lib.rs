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

/// The 95 % Wilson score interval of a rate (`successes` of `n`), as fractions.
pub fn wilson(successes: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.96_f64;
    let n = n as f64;
    let p = successes as f64 / n;
    let centre = p + z * z / (2.0 * n);
    let spread = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    let scale = 1.0 + z * z / n;
    ((centre - spread) / scale, (centre + spread) / scale)
}

/// `job` applied to every item, on as many threads as the machine has: the results in the
/// items' order (each job must be independent of the others, as a seeded run is).
pub fn in_parallel<T: Sync, R: Send>(items: &[T], job: impl Fn(&T) -> R + Sync) -> Vec<R> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, items.len().max(1));
    let next = AtomicUsize::new(0);
    let mut results: Vec<Option<R>> = (0..items.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(item) = items.get(i) else { break done };
                        done.push((i, job(item)));
                    }
                })
            })
            .collect();
        for worker in workers {
            for (i, result) in worker.join().expect("a benchmark job panicked") {
                results[i] = Some(result);
            }
        }
    });
    results.into_iter().map(|r| r.expect("every job ran")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wilson_interval_holds_the_rate_and_narrows_with_more_trials() {
        let (lo, hi) = wilson(90, 100);
        assert!(lo < 0.9 && 0.9 < hi, "({lo}, {hi})");
        // Worked value: 90 of 100 gives (0.8256, 0.9448).
        assert!((lo - 0.8256).abs() < 1e-3 && (hi - 0.9448).abs() < 1e-3, "({lo}, {hi})");
        let (lo_more, hi_more) = wilson(900, 1000);
        assert!(hi_more - lo_more < hi - lo);
        assert_eq!(wilson(0, 0), (0.0, 1.0));
        assert!(wilson(0, 10).0.abs() < 1e-12 && wilson(10, 10).1 > 1.0 - 1e-12);
    }

    #[test]
    fn parallel_jobs_come_back_in_the_order_of_their_items() {
        let items: Vec<u64> = (0..37).collect();
        assert_eq!(
            in_parallel(&items, |i| i * i),
            items.iter().map(|i| i * i).collect::<Vec<_>>()
        );
        assert!(in_parallel(&[] as &[u64], |i| *i).is_empty());
    }
}
