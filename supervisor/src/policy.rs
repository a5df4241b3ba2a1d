//! When to restart a process: policy, exponential backoff with a ceiling, and a bound on the
//! restarts within a window. Pure: times are passed in (s).

use stack_config::{ProcessConfig, RestartPolicy};
use std::collections::VecDeque;
use std::time::Duration;

/// How a process ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// Exit code 0.
    Clean,
    /// A non-zero exit code.
    Failed(i32),
    /// Killed by a signal (a crash, or the supervisor's SIGKILL of a hung stage).
    Signal(i32),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Decision {
    Restart {
        after: Duration,
    },
    /// The policy says no restart.
    StayDown,
    /// Too many restarts within the window: give up loudly.
    GiveUp,
}

/// The restart history of one process.
#[derive(Debug, Clone, Default)]
pub struct RestartHistory {
    recent: VecDeque<f64>,
}

impl RestartHistory {
    /// Decides about a process that ended at time `now`, and records a restart if there is one.
    pub fn decide(&mut self, config: &ProcessConfig, exit: Exit, now: f64) -> Decision {
        let wanted = match config.restart {
            RestartPolicy::Always => true,
            RestartPolicy::OnFailure => exit != Exit::Clean,
            RestartPolicy::Never => false,
        };
        if !wanted {
            return Decision::StayDown;
        }
        let window = config.restart_window_s as f64;
        while self.recent.front().is_some_and(|&t| now - t > window) {
            self.recent.pop_front();
        }
        if self.recent.len() >= config.max_restarts as usize {
            return Decision::GiveUp;
        }
        // The first restart in a window is immediate: a single crash must not stall the loop.
        let after = match self.recent.len() {
            0 => Duration::ZERO,
            n => {
                let ms = config.backoff_initial_ms.saturating_mul(1u64 << (n - 1).min(20));
                Duration::from_millis(ms.min(config.backoff_max_ms))
            }
        };
        self.recent.push_back(now);
        Decision::Restart { after }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(restart: RestartPolicy) -> ProcessConfig {
        toml::from_str::<ProcessConfig>(&format!(
            "binary = 'x'\nrestart = '{}'\nbackoff_initial_ms = 100\nbackoff_max_ms = 350\nmax_restarts = 4\nrestart_window_s = 10",
            match restart {
                RestartPolicy::Always => "always",
                RestartPolicy::OnFailure => "on-failure",
                RestartPolicy::Never => "never",
            }
        ))
        .unwrap()
    }

    fn check(restart: RestartPolicy, exits: &[(Exit, f64)], expect: &[Decision]) {
        let cfg = config(restart);
        let mut history = RestartHistory::default();
        let got: Vec<Decision> = exits.iter().map(|&(e, t)| history.decide(&cfg, e, t)).collect();
        assert_eq!(got, expect);
    }

    fn after(ms: u64) -> Decision {
        Decision::Restart {
            after: Duration::from_millis(ms),
        }
    }

    #[test]
    fn backoff_doubles_up_to_the_ceiling_then_gives_up() {
        let crash = Exit::Signal(9);
        check(
            RestartPolicy::Always,
            &[(crash, 0.0), (crash, 1.0), (crash, 2.0), (crash, 3.0), (crash, 4.0)],
            &[after(0), after(100), after(200), after(350), Decision::GiveUp],
        );
    }

    #[test]
    fn the_window_forgets_old_restarts() {
        let crash = Exit::Failed(1);
        check(
            RestartPolicy::Always,
            &[(crash, 0.0), (crash, 1.0), (crash, 20.0)],
            &[after(0), after(100), after(0)],
        );
    }

    #[test]
    fn policies_decide_by_the_kind_of_exit() {
        check(
            RestartPolicy::OnFailure,
            &[(Exit::Clean, 0.0), (Exit::Failed(3), 1.0)],
            &[Decision::StayDown, after(0)],
        );
        check(RestartPolicy::Never, &[(Exit::Signal(9), 0.0)], &[Decision::StayDown]);
        check(RestartPolicy::Always, &[(Exit::Clean, 0.0)], &[after(0)]);
    }
}
