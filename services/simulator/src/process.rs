//! `simulator`: the built-in simulator as a process of the stack on UDP, in real time or, with
//! `simulator.lockstep`, driven by our team's commands (one camera period per `RobotControl`).
//!
//! Configuration: the stack file named by `--config FILE` or `SSL_STACK_CONFIG`. Exits 0 on
//! SIGTERM/SIGINT, 2 when the configuration cannot be loaded, 1 on any other error.

use crate::net::{Lockstep, RealTime};
use crate::{Simulator, SimulatorSetup};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

const CONFIG_ENV: &str = "SSL_STACK_CONFIG";
/// The loop turns this often: the physics steps 1 ms, cameras run at 60 Hz.
const TURN: Duration = Duration::from_millis(1);
const STATUS_EVERY: Duration = Duration::from_secs(5);

static STOP: AtomicBool = AtomicBool::new(false);

extern "C" fn request_stop(_signal: libc::c_int) {
    STOP.store(true, Ordering::SeqCst);
}

fn install_signal_handlers() {
    let handler = request_stop as extern "C" fn(libc::c_int);
    for signal in [libc::SIGTERM, libc::SIGINT] {
        // SAFETY: the handler only stores to an atomic, which is async-signal-safe.
        unsafe {
            libc::signal(signal, handler as libc::sighandler_t);
        }
    }
}

fn config_path(args: Vec<String>) -> Result<PathBuf, String> {
    let mut args = args.into_iter();
    if let Some(arg) = args.next() {
        let path = match arg.strip_prefix("--config=") {
            Some(path) => Some(path.to_string()),
            None if arg == "--config" => args.next(),
            None => return Err(format!("unknown argument `{arg}` (usage: simulator [--config FILE])")),
        };
        return path
            .map(PathBuf::from)
            .ok_or_else(|| "--config needs a file".to_string());
    }
    std::env::var_os(CONFIG_ENV)
        .map(PathBuf::from)
        .ok_or_else(|| format!("no configuration: pass --config FILE or set {CONFIG_ENV}"))
}

/// The simulator's `main`; `args` are its command-line arguments (`--config FILE`).
pub fn main(args: Vec<String>) -> ExitCode {
    // Like the stages: info unless RUST_LOG says otherwise.
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info"));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .init();
    let config = match config_path(args).and_then(|path| stack_config::load(&path).map_err(|e| e.to_string())) {
        Ok(config) => config,
        Err(message) => {
            eprintln!("simulator: {message}");
            return ExitCode::from(2);
        }
    };
    install_signal_handlers();
    match run(SimulatorSetup::from(&config)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("simulator: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn run(setup: SimulatorSetup) -> anyhow::Result<()> {
    if setup.simulator.lockstep {
        run_lockstep(setup)
    } else {
        run_real_time(setup)
    }
}

fn unix_now_us() -> anyhow::Result<u64> {
    let unix_now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH)?;
    Ok(unix_now.as_micros() as u64)
}

fn run_real_time(setup: SimulatorSetup) -> anyhow::Result<()> {
    let mut real_time = RealTime::open(setup)?;
    let start = Instant::now();
    real_time.simulator.set_unix_time_origin(unix_now_us()?);
    tracing::info!(
        opponent = ?real_time.simulator.opponent_team(),
        division = ?real_time.simulator.setup().simulator.division,
        "simulator running"
    );
    let mut next_status = start + STATUS_EVERY;
    let mut log = GameLog::default();
    while !STOP.load(Ordering::SeqCst) {
        real_time.turn(start.elapsed().as_secs_f64())?;
        let simulator = &real_time.simulator;
        log.update(simulator);
        if Instant::now() >= next_status {
            next_status += STATUS_EVERY;
            let state = simulator.referee_state();
            tracing::info!(
                time_s = format!("{:.1}", simulator.time()),
                blue = state.blue_score,
                yellow = state.yellow_score,
                command = ?state.command,
                "score"
            );
        }
        std::thread::sleep(TURN);
    }
    tracing::info!("stopping on signal");
    Ok(())
}

/// Lockstep: no sleeping to the wall clock; the loop waits on the control sockets and steps one
/// camera period per command of our team (or per timeout without one).
fn run_lockstep(setup: SimulatorSetup) -> anyhow::Result<()> {
    let our_team = setup.our_team;
    let mut lockstep = Lockstep::open(setup)?;
    let start = Instant::now();
    lockstep.simulator.set_unix_time_origin(unix_now_us()?);
    tracing::info!(
        opponent = ?lockstep.simulator.opponent_team(),
        division = ?lockstep.simulator.setup().simulator.division,
        driven_by = ?our_team,
        step_ms = format!("{:.3}", lockstep.period() * 1e3),
        timeout_ms = format!("{:.1}", lockstep.timeout().as_secs_f64() * 1e3),
        "simulator running in lockstep: one camera period per RobotControl of our team"
    );
    let status_every = STATUS_EVERY.as_secs_f64();
    let mut next_status = status_every;
    let mut log = GameLog::default();
    while !STOP.load(Ordering::SeqCst) {
        lockstep.turn()?;
        let simulator = &lockstep.simulator;
        log.update(simulator);
        // Compared in whole microseconds: a whole number of periods lands on the status time.
        if simulator.time() + 1e-6 >= next_status {
            next_status += status_every;
            let state = simulator.referee_state();
            let wall = start.elapsed().as_secs_f64();
            tracing::info!(
                time_s = format!("{:.1}", simulator.time()),
                wall_s = format!("{wall:.1}"),
                speed_up = format!("{:.1}", simulator.time() / wall.max(1e-9)),
                steps_on_timeout = lockstep.steps_on_timeout(),
                blue = state.blue_score,
                yellow = state.yellow_score,
                command = ?state.command,
                "score"
            );
        }
    }
    tracing::info!(
        time_s = format!("{:.1}", lockstep.simulator.time()),
        wall_s = format!("{:.1}", start.elapsed().as_secs_f64()),
        steps_on_command = lockstep.steps_on_command(),
        steps_on_timeout = lockstep.steps_on_timeout(),
        "stopping on signal"
    );
    Ok(())
}

/// Logs referee changes (debug) and game events (info) as they happen.
#[derive(Default)]
struct GameLog {
    last_command: Option<u32>,
    events_logged: usize,
}

impl GameLog {
    fn update(&mut self, simulator: &Simulator) {
        let state = simulator.referee_state();
        if self.last_command != Some(state.command_counter) {
            self.last_command = Some(state.command_counter);
            tracing::debug!(command = ?state.command, counter = state.command_counter, "referee");
        }
        for event in &simulator.game_events()[self.events_logged..] {
            tracing::info!(
                ?event,
                blue = state.blue_score,
                yellow = state.yellow_score,
                "game event"
            );
        }
        self.events_logged = simulator.game_events().len();
    }
}
