//! Hung or only starved? A stage's heartbeat can be late because the stage stopped making
//! progress (a deadlock, an endless loop, SIGSTOP) or because a busy machine did not schedule
//! it. Only the first is a reason to kill it. The kernel tells them apart: the time a task spent
//! runnable but waiting for a CPU (`/proc/PID/schedstat`, second field) is time it could not
//! have used to send a heartbeat.

use std::time::Duration;

/// How long a stage has been silent, and how much of that it spent waiting for a CPU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Silence {
    /// Since its last heartbeat (or its spawn, before the first).
    pub since_heartbeat: Duration,
    /// Of that, runnable but not running (0 where the kernel does not say).
    pub waiting_for_cpu: Duration,
}

impl Silence {
    /// The part of the silence in which the stage could have run.
    pub fn could_run(&self) -> Duration {
        self.since_heartbeat.saturating_sub(self.waiting_for_cpu)
    }

    pub fn is_hung(&self, timeout: Duration) -> bool {
        self.could_run() > timeout
    }
}

/// Which one silent stage to kill, if any: the one silent longest while it could run, and none
/// while an earlier kill for silence is less than `timeout` old. Several silent stages at once
/// are more likely a starved machine than several hangs, so they go one at a time.
pub fn choose_hung<K: Copy>(
    silent: &[(K, Silence)],
    timeout: Duration,
    since_last_kill: Option<Duration>,
) -> Option<K> {
    if since_last_kill.is_some_and(|d| d < timeout) {
        return None;
    }
    silent
        .iter()
        .filter(|(_, s)| s.is_hung(timeout))
        .max_by_key(|(_, s)| s.could_run())
        .map(|&(k, _)| k)
}

/// The run-queue wait (ns) in the text of `/proc/PID/schedstat`: "on-cpu waiting timeslices".
pub fn parse_schedstat_wait(text: &str) -> Option<u64> {
    text.split_whitespace().nth(1)?.parse().ok()
}

/// The time the process's main thread has spent runnable but waiting for a CPU, since it
/// started; `None` where the kernel has no schedstat (or the process is gone).
pub fn run_queue_wait(pid: u32) -> Option<Duration> {
    let text = std::fs::read_to_string(format!("/proc/{pid}/schedstat")).ok()?;
    parse_schedstat_wait(&text).map(Duration::from_nanos)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ms(v: u64) -> Duration {
        Duration::from_millis(v)
    }

    fn silence(since: u64, waiting: u64) -> Silence {
        Silence {
            since_heartbeat: ms(since),
            waiting_for_cpu: ms(waiting),
        }
    }

    #[test]
    fn a_stage_that_waited_for_the_cpu_is_starved_not_hung() {
        assert!(!silence(900, 600).is_hung(ms(500)));
        assert!(silence(900, 100).is_hung(ms(500)));
        assert!(
            silence(600, 0).is_hung(ms(500)),
            "a SIGSTOPped stage never waits for a CPU"
        );
    }

    #[test]
    fn at_most_one_stage_is_killed_per_timeout() {
        let timeout = ms(500);
        let silent = [
            ("vision", silence(700, 0)),
            ("motion", silence(900, 0)),
            ("radio", silence(900, 800)),
        ];
        assert_eq!(
            choose_hung(&silent, timeout, None),
            Some("motion"),
            "the longest able to run"
        );
        assert_eq!(choose_hung(&silent, timeout, Some(ms(200))), None, "a kill 200 ms ago");
        assert_eq!(choose_hung(&silent, timeout, Some(ms(600))), Some("motion"));
        assert_eq!(choose_hung(&[("radio", silence(900, 800))], timeout, None), None);
    }

    #[test]
    fn schedstat_gives_the_run_queue_wait() {
        assert_eq!(parse_schedstat_wait("626052 4100 2\n"), Some(4100));
        assert_eq!(parse_schedstat_wait(""), None);
        assert_eq!(parse_schedstat_wait("12"), None);
        let own = run_queue_wait(std::process::id());
        assert!(own.is_some(), "this kernel has /proc/PID/schedstat");
    }
}
