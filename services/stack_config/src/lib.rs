//! The typed schema of a stack configuration file (`config/*.toml`).
//!
//! One file describes one stack: which processes the supervisor runs and how each stage is set
//! up. Every section denies unknown keys, and every error names the file and the dotted key, so
//! a typo on the field PC is a one-line message, not a silently ignored setting.

mod process;
mod referee;
mod simulator;
mod stages;

pub use process::{ProcessConfig, Processes, RestartPolicy};
pub use referee::{BallPlacement, RefereeRules};
pub use simulator::{Division, Personality, Preset, Realism, RealismOverrides, SimulatorConfig};
pub use stages::{
    BallModelConfig, Defense, EstimatorConfig, MotionConfig, PassValue, Policy, RadioBackend, RadioConfig,
    StrategyConfig, ThreatConfig, VisionConfig,
};

use serde::Deserialize;
use std::fmt;
use std::net::SocketAddr;
use std::path::{Path, PathBuf};

/// A whole stack: `[stack]`, `[supervisor]`, `[process.*]` and one section per stage.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StackConfig {
    pub stack: StackSection,
    #[serde(default)]
    pub supervisor: SupervisorConfig,
    #[serde(default)]
    pub process: Processes,
    #[serde(default)]
    pub vision: VisionConfig,
    #[serde(default)]
    pub estimator: EstimatorConfig,
    #[serde(default)]
    pub strategy: StrategyConfig,
    #[serde(default)]
    pub motion: MotionConfig,
    #[serde(default)]
    pub radio: RadioConfig,
    #[serde(default)]
    pub simulator: SimulatorConfig,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TeamColor {
    Blue,
    Yellow,
}

impl TeamColor {
    pub fn other(self) -> TeamColor {
        match self {
            TeamColor::Blue => TeamColor::Yellow,
            TeamColor::Yellow => TeamColor::Blue,
        }
    }
}

/// Identity of the stack.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StackSection {
    /// Names the stack's iceoryx2 prefix and control socket: two stacks with different names
    /// never share a service.
    pub name: String,
    pub team_color: TeamColor,
    /// Used until the referee says which half is ours (`blue_team_on_positive_half`).
    #[serde(default = "yes")]
    pub our_goal_on_negative_x: bool,
    /// The camera frame rate, and so the rate of world frames and of radio's floor.
    #[serde(default = "default_rate")]
    pub frame_rate_hz: f64,
}

impl StackSection {
    /// The iceoryx2 `[global] prefix` of this stack.
    pub fn ipc_prefix(&self) -> String {
        format!("ssl_{}_", self.name)
    }
}

/// `[supervisor]`: how processes are watched and where the control socket lives.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SupervisorConfig {
    /// A stage whose heartbeat is silent this long is killed and restarted (a hung stage).
    pub heartbeat_timeout_ms: u64,
    /// Time given to a stage to start publishing its heartbeat after a spawn.
    pub startup_grace_ms: u64,
    /// Time a stage gets to exit after SIGTERM before SIGKILL.
    pub stop_timeout_ms: u64,
    /// Control socket; default: `/tmp/ssl-stack/<name>.sock`.
    pub control_socket: Option<PathBuf>,
    /// Seconds between progress lines in a non-interactive run.
    pub progress_interval_s: f64,
    /// Nice value of the supervisor and so of every process it spawns (-20 highest, 19
    /// lowest): a busy field PC's other work (a viewer, a build) then waits for the stack.
    /// Lowering it below 0 needs root, CAP_SYS_NICE or RLIMIT_NICE; where refused, the stack
    /// runs at its current nice value and says so once.
    pub nice: i32,
}

impl Default for SupervisorConfig {
    fn default() -> Self {
        SupervisorConfig {
            heartbeat_timeout_ms: 500,
            startup_grace_ms: 3000,
            stop_timeout_ms: 2000,
            control_socket: None,
            progress_interval_s: 2.0,
            nice: -10,
        }
    }
}

fn yes() -> bool {
    true
}

fn default_rate() -> f64 {
    60.0
}

/// A configuration file that cannot be used. Displays as one line naming the file and the key.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    #[error("{file}: cannot read: {message}")]
    Unreadable { file: PathBuf, message: String },
    #[error("{file}: key `{key}`: {message}")]
    Invalid {
        file: PathBuf,
        key: String,
        message: String,
    },
}

impl ConfigError {
    pub fn key(&self) -> Option<&str> {
        match self {
            ConfigError::Unreadable { .. } => None,
            ConfigError::Invalid { key, .. } => Some(key),
        }
    }
}

/// A semantic problem found after parsing: which key, and what is wrong with it.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    pub key: String,
    pub message: String,
}

impl Violation {
    pub fn new(key: impl Into<String>, message: impl fmt::Display) -> Violation {
        Violation {
            key: key.into(),
            message: message.to_string(),
        }
    }
}

/// Reads and validates a stack configuration file.
pub fn load(file: &Path) -> Result<StackConfig, ConfigError> {
    let text = std::fs::read_to_string(file).map_err(|e| ConfigError::Unreadable {
        file: file.to_path_buf(),
        message: e.to_string(),
    })?;
    parse(&text, file)
}

/// Parses and validates configuration text; `file` is only used in error messages.
pub fn parse(text: &str, file: &Path) -> Result<StackConfig, ConfigError> {
    let invalid = |key: String, message: String| ConfigError::Invalid {
        file: file.to_path_buf(),
        key,
        message,
    };
    let deserializer = toml::Deserializer::new(text);
    let config: StackConfig = serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let key = e.path().to_string();
        let message = one_line(e.inner().message());
        let key = if key == "." { "(top level)".to_string() } else { key };
        invalid(key, message)
    })?;
    config.validate().map_err(|v| invalid(v.key, v.message))?;
    Ok(config)
}

fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}

impl StackConfig {
    /// Checks what the types cannot: positive rates, sane limits, loopback-only test setups.
    pub fn validate(&self) -> Result<(), Violation> {
        if self.stack.name.is_empty()
            || !self
                .stack
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(Violation::new(
                "stack.name",
                "must be non-empty ASCII letters, digits, '-' or '_'",
            ));
        }
        if self.stack.name.len() > 40 {
            return Err(Violation::new("stack.name", "must be at most 40 characters"));
        }
        positive("stack.frame_rate_hz", self.stack.frame_rate_hz)?;
        positive_int("supervisor.heartbeat_timeout_ms", self.supervisor.heartbeat_timeout_ms)?;
        positive_int("supervisor.stop_timeout_ms", self.supervisor.stop_timeout_ms)?;
        positive("supervisor.progress_interval_s", self.supervisor.progress_interval_s)?;
        if !(-20..=19).contains(&self.supervisor.nice) {
            return Err(Violation::new(
                "supervisor.nice",
                format!("must be from -20 to 19, got {}", self.supervisor.nice),
            ));
        }
        self.process.validate()?;
        self.vision.validate()?;
        self.estimator.validate()?;
        self.strategy.validate()?;
        self.motion.validate()?;
        self.radio.validate()?;
        self.simulator.validate()?;
        Ok(())
    }

    /// Every address this configuration sends to.
    pub fn destinations(&self) -> Vec<(String, SocketAddr)> {
        let mut out = vec![("radio.target".to_string(), self.radio.target)];
        if self.process.simulator.enabled {
            out.push(("simulator.vision_target".to_string(), self.simulator.vision_target));
            out.push(("simulator.referee_target".to_string(), self.simulator.referee_target));
        }
        out
    }
}

pub(crate) fn positive(key: &str, value: f64) -> Result<(), Violation> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Violation::new(key, format!("must be a positive number, got {value}")))
    }
}

pub(crate) fn non_negative(key: &str, value: f64) -> Result<(), Violation> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Violation::new(key, format!("must not be negative, got {value}")))
    }
}

pub(crate) fn positive_int(key: &str, value: u64) -> Result<(), Violation> {
    if value > 0 {
        Ok(())
    } else {
        Err(Violation::new(key, "must be positive, got 0"))
    }
}

#[cfg(test)]
mod tests;
