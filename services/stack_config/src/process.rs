//! `[process.*]`: what the supervisor spawns and how it restarts it.

use crate::{positive_int, Violation};
use serde::Deserialize;

/// The processes of one stack. The five pipeline stages are always there (a missing section
/// means the defaults); the simulator only when its section enables it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Processes {
    #[serde(default)]
    pub vision: ProcessConfig,
    #[serde(default)]
    pub estimator: ProcessConfig,
    #[serde(default)]
    pub strategy: ProcessConfig,
    #[serde(default)]
    pub motion: ProcessConfig,
    #[serde(default)]
    pub radio: ProcessConfig,
    #[serde(default = "ProcessConfig::disabled")]
    pub simulator: ProcessConfig,
}

impl Default for Processes {
    fn default() -> Self {
        Processes {
            vision: ProcessConfig::default(),
            estimator: ProcessConfig::default(),
            strategy: ProcessConfig::default(),
            motion: ProcessConfig::default(),
            radio: ProcessConfig::default(),
            simulator: ProcessConfig::disabled(),
        }
    }
}

impl Processes {
    /// Name and configuration of every process, in start order (the simulator first, radio
    /// last); the supervisor stops them in the reverse order.
    pub fn in_start_order(&self) -> [(&'static str, &ProcessConfig); 6] {
        [
            ("simulator", &self.simulator),
            ("vision", &self.vision),
            ("estimator", &self.estimator),
            ("strategy", &self.strategy),
            ("motion", &self.motion),
            ("radio", &self.radio),
        ]
    }

    pub(crate) fn validate(&self) -> Result<(), Violation> {
        for (name, p) in self.in_start_order() {
            p.validate(&format!("process.{name}"))?;
        }
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RestartPolicy {
    /// Restart after a crash or a non-zero exit, not after a clean exit.
    OnFailure,
    /// Restart whatever the exit.
    Always,
    /// Never restart: the stage stays down (used to rehearse a failure).
    Never,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProcessConfig {
    #[serde(default = "yes")]
    pub enabled: bool,
    /// An executable to run instead of the stage built into the supervisor (`supervisor stage
    /// NAME`): a file name looked up beside the supervisor's own executable, or a path.
    #[serde(default)]
    pub binary: Option<String>,
    #[serde(default)]
    pub args: Vec<String>,
    #[serde(default = "default_policy")]
    pub restart: RestartPolicy,
    /// The first restart within the window is immediate; the next waits this long, and each
    /// further one twice as long as the one before, up to the ceiling. A window without
    /// restarts starts over.
    #[serde(default = "default_backoff_initial")]
    pub backoff_initial_ms: u64,
    #[serde(default = "default_backoff_max")]
    pub backoff_max_ms: u64,
    /// More than this many restarts within `restart_window_s` and the supervisor gives up.
    #[serde(default = "default_max_restarts")]
    pub max_restarts: u32,
    #[serde(default = "default_window")]
    pub restart_window_s: u64,
    /// Whether the process publishes a heartbeat that the supervisor watches.
    #[serde(default = "yes")]
    pub heartbeat: bool,
    /// Run the process under the real-time FIFO policy at this priority (1-99): it then always
    /// runs before ordinary work. Needs root, CAP_SYS_NICE or RLIMIT_RTPRIO.
    #[serde(default)]
    pub realtime_priority: Option<u8>,
}

fn yes() -> bool {
    true
}
fn default_policy() -> RestartPolicy {
    RestartPolicy::Always
}
fn default_backoff_initial() -> u64 {
    100
}
fn default_backoff_max() -> u64 {
    2000
}
fn default_max_restarts() -> u32 {
    100
}
fn default_window() -> u64 {
    60
}

impl Default for ProcessConfig {
    /// A pipeline stage built into the supervisor, with the default restart policy.
    fn default() -> Self {
        ProcessConfig {
            enabled: true,
            binary: None,
            args: vec![],
            restart: default_policy(),
            backoff_initial_ms: default_backoff_initial(),
            backoff_max_ms: default_backoff_max(),
            max_restarts: default_max_restarts(),
            restart_window_s: default_window(),
            heartbeat: true,
            realtime_priority: None,
        }
    }
}

impl ProcessConfig {
    fn disabled() -> ProcessConfig {
        ProcessConfig {
            enabled: false,
            heartbeat: false,
            ..ProcessConfig::default()
        }
    }

    fn validate(&self, key: &str) -> Result<(), Violation> {
        if self.binary.as_ref().is_some_and(|b| b.trim().is_empty()) {
            return Err(Violation::new(format!("{key}.binary"), "must name an executable"));
        }
        if self.backoff_max_ms < self.backoff_initial_ms {
            return Err(Violation::new(
                format!("{key}.backoff_max_ms"),
                "must not be smaller than backoff_initial_ms",
            ));
        }
        if self.realtime_priority.is_some_and(|p| !(1..=99).contains(&p)) {
            return Err(Violation::new(
                format!("{key}.realtime_priority"),
                "must be from 1 to 99",
            ));
        }
        positive_int(&format!("{key}.restart_window_s"), self.restart_window_s)
    }
}
