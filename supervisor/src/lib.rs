//! The supervisor's decisions, kept apart from the processes they act on: restart policy,
//! the control protocol, status and summary reports.

pub mod control;
pub mod liveness;
pub mod operator;
pub mod policy;
pub mod priority;
pub mod report;

use stack_config::{ConfigError, ProcessConfig, StackConfig};
use std::path::{Path, PathBuf};

/// Exit code for an unusable configuration (a wrong key, a missing binary).
pub const EXIT_CONFIG: u8 = 2;
/// Exit code of a control command that found no running stack to talk to.
pub const EXIT_NO_STACK: u8 = 3;
/// Exit code of `supervisor run` when a stack of that name is already running (its supervisor
/// answers, or stages of it are still alive).
pub const EXIT_ALREADY_RUNNING: u8 = 4;
/// Exit code of `supervisor calibrate` when the log cannot be read, the commands file beside it
/// is there but cannot be read, or they hold nothing to fit.
pub const EXIT_NO_CALIBRATION: u8 = 5;

/// What the supervisor executes for one process.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Program {
    pub path: PathBuf,
    pub args: Vec<String>,
}

/// Resolves what runs a process. Without a `binary` key the stage built into the supervisor
/// runs (`<own executable> stage NAME`), so one build of the supervisor package carries the whole
/// stack. A `binary` is a path (with a `/`) relative to the configuration file, or a file name
/// beside the supervisor's own executable.
pub fn resolve_program(
    config_file: &Path,
    process: &str,
    config: &ProcessConfig,
    own_exe: &Path,
) -> Result<Program, ConfigError> {
    let Some(binary) = &config.binary else {
        let mut args = vec!["stage".to_string(), process.to_string()];
        args.extend(config.args.iter().cloned());
        return Ok(Program {
            path: own_exe.to_path_buf(),
            args,
        });
    };
    let path = if binary.contains('/') {
        let p = PathBuf::from(binary);
        if p.is_absolute() {
            p
        } else {
            config_file.parent().unwrap_or(Path::new(".")).join(p)
        }
    } else {
        own_exe.parent().unwrap_or(Path::new(".")).join(binary)
    };
    if path.is_file() {
        Ok(Program {
            path,
            args: config.args.clone(),
        })
    } else {
        Err(ConfigError::Invalid {
            file: config_file.to_path_buf(),
            key: format!("process.{process}.binary"),
            message: format!("no executable at {}", path.display()),
        })
    }
}

/// Every enabled process's program, resolved, in start order.
pub fn resolve_all(
    config_file: &Path,
    config: &StackConfig,
    own_exe: &Path,
) -> Result<Vec<(&'static str, Program)>, ConfigError> {
    config
        .process
        .in_start_order()
        .into_iter()
        .filter(|(_, p)| p.enabled)
        .map(|(name, p)| resolve_program(config_file, name, p, own_exe).map(|program| (name, program)))
        .collect()
}

/// The control socket of a stack.
pub fn control_socket(config: &StackConfig) -> PathBuf {
    config
        .supervisor
        .control_socket
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("/tmp/ssl-stack/{}.sock", config.stack.name)))
}
