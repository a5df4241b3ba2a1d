//! The supervisor's decisions, kept apart from the processes they act on: restart policy,
//! the control protocol, status and summary reports.

pub mod control;
pub mod operator;
pub mod policy;
pub mod report;

use stack_config::{ConfigError, StackConfig};
use std::path::{Path, PathBuf};

/// Exit code for an unusable configuration (a wrong key, a missing binary).
pub const EXIT_CONFIG: u8 = 2;

/// Resolves a process's binary: a path (with a `/`) relative to the configuration file, or a
/// file name beside the supervisor's own executable.
pub fn resolve_binary(config_file: &Path, process: &str, binary: &str, own_dir: &Path) -> Result<PathBuf, ConfigError> {
    let path = if binary.contains('/') {
        let p = PathBuf::from(binary);
        if p.is_absolute() {
            p
        } else {
            config_file.parent().unwrap_or(Path::new(".")).join(p)
        }
    } else {
        own_dir.join(binary)
    };
    if path.is_file() {
        Ok(path)
    } else {
        Err(ConfigError::Invalid {
            file: config_file.to_path_buf(),
            key: format!("process.{process}.binary"),
            message: format!("no executable at {}", path.display()),
        })
    }
}

/// Every enabled process's binary, resolved, in start order.
pub fn resolve_all(
    config_file: &Path,
    config: &StackConfig,
    own_dir: &Path,
) -> Result<Vec<(&'static str, PathBuf)>, ConfigError> {
    config
        .process
        .in_start_order()
        .into_iter()
        .filter(|(_, p)| p.enabled)
        .map(|(name, p)| resolve_binary(config_file, name, &p.binary, own_dir).map(|path| (name, path)))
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
