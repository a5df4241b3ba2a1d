//! The one stage runtime every pipeline stage uses.
//!
//! A stage is a value stepped with the current time and its newest inputs. The runtime does the
//! rest: it reads the configuration the supervisor hands over (`SSL_STACK_CONFIG`), opens the
//! stack's iceoryx2 services, sleeps in a WaitSet on the stage's input events, sockets and
//! timers (no busy loop), notices a silent upstream with a deadline, publishes a heartbeat, and
//! returns cleanly on SIGTERM.
//!
//! ```text
//! main -> runtime::main(StageId, run) -> run(&Runtime) opens ports -> Runtime::run(waits, stage)
//! ```

pub mod clock;
mod ports;
mod stage_loop;

pub use ports::{Input, Output};
pub use stage_loop::{Stage, Wait, Wake};

use ipc_types::{StageId, StageState, StatusFrame, Topic};
use stack_config::StackConfig;
use std::path::PathBuf;
use std::process::ExitCode;

/// The environment variable naming the stack configuration file, set by the supervisor.
pub const CONFIG_ENV: &str = "SSL_STACK_CONFIG";

/// Set by `supervisor run --record-log FILE` for the vision stage: record raw packets there.
pub const RECORD_LOG_ENV: &str = "SSL_STACK_RECORD_LOG";
/// Set by `supervisor run --record-log FILE` for the radio stage: append the commands it sends
/// there (`FILE.commands`, `radio::command_log`).
pub const RECORD_COMMANDS_ENV: &str = "SSL_STACK_RECORD_COMMANDS";
/// Set by `supervisor run --replay-log FILE`: vision replays that log instead of the network.
pub const REPLAY_LOG_ENV: &str = "SSL_STACK_REPLAY_LOG";
/// Replay speed factor (1 = real time).
pub const REPLAY_SPEED_ENV: &str = "SSL_STACK_REPLAY_SPEED";
/// Set by the supervisor to its own pid: a stage whose parent is no longer that process stops
/// (the supervisor died; the kernel's parent-death signal is the first line, this the second).
pub const SUPERVISOR_PID_ENV: &str = "SSL_STACK_SUPERVISOR_PID";

/// Exit code of a process whose configuration is unusable.
pub const EXIT_CONFIG: u8 = 2;

/// Why a stage could not run.
#[derive(Debug, thiserror::Error)]
pub enum RuntimeError {
    #[error("{CONFIG_ENV} is not set: stages are started by the supervisor (or set it to a config file)")]
    NoConfig,
    #[error(transparent)]
    Config(#[from] stack_config::ConfigError),
    #[error("iceoryx2: {0}")]
    Ipc(String),
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

impl RuntimeError {
    pub(crate) fn ipc(what: &str, e: impl std::fmt::Debug) -> RuntimeError {
        RuntimeError::Ipc(format!("{what}: {e:?}"))
    }
}

/// A running stage process: its configuration, its iceoryx2 node and its heartbeat.
pub struct Runtime {
    pub stage: StageId,
    pub config: StackConfig,
    pub config_path: PathBuf,
    node: iceoryx2::node::Node<iceoryx2::service::ipc::Service>,
    status: Output<StatusFrame>,
    started_ns: u64,
    /// The supervisor that started this stage, if one did.
    supervisor_pid: Option<i32>,
}

impl Runtime {
    /// Loads the configuration named by `SSL_STACK_CONFIG` and opens the stage's node.
    pub fn from_env(stage: StageId) -> Result<Runtime, RuntimeError> {
        let path = std::env::var_os(CONFIG_ENV)
            .map(PathBuf::from)
            .ok_or(RuntimeError::NoConfig)?;
        let config = stack_config::load(&path)?;
        Runtime::new(stage, config, path)
    }

    pub fn new(stage: StageId, config: StackConfig, config_path: PathBuf) -> Result<Runtime, RuntimeError> {
        let node = open_node(stage.name(), &config.stack.ipc_prefix())?;
        let status = ports::open_output(&node, Topic::Status(stage))?;
        Ok(Runtime {
            stage,
            config,
            config_path,
            node,
            status,
            started_ns: clock::now_ns(),
            supervisor_pid: supervisor_pid(),
        })
    }

    /// Whether the supervisor that started this stage is gone (the stage was re-parented).
    pub fn orphaned(&self) -> bool {
        self.supervisor_pid.is_some_and(|pid| parent_pid() != pid)
    }

    /// Subscribes to a topic (history of one: a restarted stage gets the latest frame).
    pub fn subscribe<T: ports::Frame>(&self, topic: Topic) -> Result<Input<T>, RuntimeError> {
        ports::open_input(&self.node, topic)
    }

    /// Opens a publisher on a topic; its samples reach running subscribers, old and new.
    pub fn publish<T: ports::Frame>(&self, topic: Topic) -> Result<Output<T>, RuntimeError> {
        ports::open_output(&self.node, topic)
    }

    pub(crate) fn publish_status(&self, state: StageState, fill: impl FnOnce(&mut StatusFrame)) {
        let mut frame = StatusFrame {
            pid: std::process::id(),
            state: state as u32,
            started_ns: self.started_ns,
            ..StatusFrame::default()
        };
        fill(&mut frame);
        self.status
            .publish(clock::now_ns(), |header| StatusFrame { header, ..frame });
    }
}

fn supervisor_pid() -> Option<i32> {
    std::env::var(SUPERVISOR_PID_ENV).ok().and_then(|s| s.parse().ok())
}

fn parent_pid() -> i32 {
    // SAFETY: getppid(2) has no preconditions and cannot fail.
    unsafe { libc::getppid() }
}

/// A live iceoryx2 node of a stack: which process holds it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LiveNode {
    pub name: String,
    pub pid: i32,
}

/// The live nodes of the stack with this prefix, other than this process's own: a stack whose
/// stages still run (its supervisor may be dead) must not get a second set beside them.
pub fn live_nodes(prefix: &str) -> Result<Vec<LiveNode>, RuntimeError> {
    use iceoryx2::node::{NodeState, NodeView};
    let ipc = ipc_types::ipc_config(prefix).map_err(|e| RuntimeError::Ipc(e.to_string()))?;
    let own = std::process::id() as i32;
    let mut live = Vec::new();
    Node::list(&ipc, |state| {
        if let NodeState::Alive(view) = state {
            if let Some(details) = view.details() {
                let pid = details.process_id().value();
                if pid != own {
                    live.push(LiveNode {
                        name: details.name().as_str().to_string(),
                        pid,
                    });
                }
            }
        }
        iceoryx2::prelude::CallbackProgression::Continue
    })
    .map_err(|e| RuntimeError::ipc("list nodes", e))?;
    live.sort_by_key(|n| n.pid);
    Ok(live)
}

/// Removes every file a stack with this prefix left in iceoryx2's directories and in
/// `/dev/shm`, and returns how many. Only for a stack with no live node at all (check
/// [`live_nodes`] first): then nothing uses them, and a fresh start is safer than a cleanup
/// that cannot repair a service whose creator died half-way (it stays "in creation" for
/// everyone after).
pub fn remove_stack_files(prefix: &str) -> Result<usize, RuntimeError> {
    let ipc = ipc_types::ipc_config(prefix).map_err(|e| RuntimeError::Ipc(e.to_string()))?;
    let global = &ipc.global;
    let dirs = [
        PathBuf::from(global.root_path().to_string()),
        PathBuf::from(global.service_dir().to_string()),
        PathBuf::from(global.node_dir().to_string()),
        PathBuf::from("/dev/shm"),
    ];
    let ours = |entry: &std::fs::DirEntry| entry.file_name().to_string_lossy().starts_with(prefix);
    let mut removed = 0;
    for dir in &dirs {
        let Ok(entries) = std::fs::read_dir(dir) else { continue };
        for entry in entries.filter_map(Result::ok) {
            let path = entry.path();
            if ours(&entry) && path.is_file() {
                std::fs::remove_file(&path)?;
                removed += 1;
            } else if path.is_dir() && dir == &dirs[2] {
                // A node's own directory (named by its id) holds only its stack's files.
                let inside: Vec<_> = std::fs::read_dir(&path)?.filter_map(Result::ok).collect();
                if !inside.is_empty() && inside.iter().all(ours) {
                    removed += inside.len();
                    std::fs::remove_dir_all(&path)?;
                }
            }
        }
    }
    Ok(removed)
}

/// The stack's iceoryx2 node type.
pub type Node = iceoryx2::node::Node<iceoryx2::service::ipc::Service>;

/// Opens a named node in the stack's iceoryx2 configuration (its prefix).
pub fn open_node(name: &str, prefix: &str) -> Result<Node, RuntimeError> {
    let ipc = ipc_types::ipc_config(prefix).map_err(|e| RuntimeError::Ipc(e.to_string()))?;
    let name = iceoryx2::prelude::NodeName::new(name).map_err(|e| RuntimeError::ipc("node name", e))?;
    iceoryx2::prelude::NodeBuilder::new()
        .name(&name)
        .config(&ipc)
        .create::<iceoryx2::service::ipc::Service>()
        .map_err(|e| RuntimeError::ipc("create node", e))
}

/// Subscribes on a node that is not a stage's (the supervisor's).
pub fn subscribe_on<T: ports::Frame>(node: &Node, topic: Topic) -> Result<Input<T>, RuntimeError> {
    ports::open_input(node, topic)
}

/// Publishes on a node that is not a stage's (a test standing in for a stage).
pub fn publish_on<T: ports::Frame>(node: &Node, topic: Topic) -> Result<Output<T>, RuntimeError> {
    ports::open_output(node, topic)
}

/// Removes what dead processes of this stack left behind (nodes, ports, shared memory).
/// Returns how many dead nodes were cleaned.
pub fn cleanup_dead_nodes(node: &Node) -> u64 {
    let state = node.try_cleanup_dead_nodes();
    state.cleanups
}

/// The whole `main` of a stage: logging, configuration (exit code 2 when unusable), then `run`.
/// Exit codes: 0 after SIGTERM/SIGINT, 1 on a runtime failure, 2 on a configuration error.
pub fn main(stage: StageId, run: impl FnOnce(&Runtime) -> Result<(), RuntimeError>) -> ExitCode {
    init_logging();
    let runtime = match Runtime::from_env(stage) {
        Ok(rt) => rt,
        Err(e @ (RuntimeError::Config(_) | RuntimeError::NoConfig)) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_CONFIG);
        }
        Err(e) => {
            eprintln!("error: {}: {e}", stage.name());
            return ExitCode::FAILURE;
        }
    };
    if runtime.orphaned() {
        // The supervisor died between spawning this process and now.
        eprintln!("error: {}: the supervisor that started it is gone", stage.name());
        return ExitCode::FAILURE;
    }
    tracing::info!(stage = stage.name(), pid = std::process::id(), "started");
    match run(&runtime) {
        Ok(()) => {
            tracing::info!(stage = stage.name(), "stopped");
            ExitCode::SUCCESS
        }
        Err(e) => {
            tracing::error!(stage = stage.name(), "{e}");
            ExitCode::FAILURE
        }
    }
}

/// `tracing` to stderr, filtered by `RUST_LOG` (default `info`); iceoryx2's own log is quieted
/// to warnings so that stage logs stay readable.
pub fn init_logging() {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info"));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_target(false)
        .try_init();
    iceoryx2::prelude::set_log_level(iceoryx2::prelude::LogLevel::Error);
}
