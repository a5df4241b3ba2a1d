//! `supervisor`: runs a stack, and controls a running one from another terminal.

mod run;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use supervisor::control::{self, Request, Response};
use supervisor::{EXIT_CONFIG, EXIT_NO_CALIBRATION, EXIT_NO_STACK};

#[derive(Parser)]
#[command(
    version,
    about = "Runs and controls an SSL stack: vision, estimator, strategy, motion, radio"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the stack in the foreground (Ctrl-C stops it, radio last).
    Run {
        /// Stack configuration (default: config/sim.toml, our team against the built-in simulator).
        #[arg(long)]
        config: Option<PathBuf>,
        /// Stop by itself after this many seconds and print a summary.
        #[arg(long)]
        duration: Option<f64>,
        /// Write the summary as JSON to this file.
        #[arg(long)]
        summary_json: Option<PathBuf>,
        /// Record the raw vision and referee packets as an SSL log file.
        #[arg(long)]
        record_log: Option<PathBuf>,
        /// Feed a recorded SSL log file into vision instead of the network (no simulator).
        #[arg(long)]
        replay_log: Option<PathBuf>,
        /// Replay speed: 1 is real time, 4 four times faster.
        #[arg(long, default_value_t = 1.0)]
        replay_speed: f64,
    },
    /// Show the running stack's stages.
    Status {
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long)]
        json: bool,
    },
    /// Hot-restart a stage from its binary on disk (e.g. a freshly built strategy).
    Restart {
        stage: String,
        #[arg(long)]
        config: Option<PathBuf>,
    },
    /// SIGKILL a stage, to rehearse a crash.
    Kill {
        stage: String,
        #[arg(long)]
        config: Option<PathBuf>,
    },
    /// Press a practice operator's button on the built-in simulator's referee: halt, stop,
    /// force-start, normal-start, free-kick TEAM, indirect-free-kick TEAM, kickoff TEAM,
    /// penalty TEAM, place TEAM X Y (metres), timeout TEAM (TEAM: blue or yellow).
    Referee {
        #[arg(required = true, num_args = 1..=4, allow_negative_numbers = true)]
        request: Vec<String>,
        #[arg(long)]
        config: Option<PathBuf>,
    },
    /// Stop the running stack.
    Stop {
        #[arg(long)]
        config: Option<PathBuf>,
    },
    /// Fit the ball model to the kicks in a recorded SSL log (`run --record-log`), and the
    /// robots' command latency, lag and acceleration to the velocity steps in the commands
    /// recorded beside it (`FILE.commands`), and print the configuration lines to paste.
    Calibrate {
        #[arg(long)]
        log: PathBuf,
        /// The configuration the recording was made with: its `estimator.vision_latency_ms`
        /// places the captures in time (default: the stack's default).
        #[arg(long)]
        config: Option<PathBuf>,
    },
    /// Run one stage in the foreground; `supervisor run` starts each stage this way. The stage
    /// reads its configuration from `SSL_STACK_CONFIG` (the simulator also takes `--config FILE`).
    Stage {
        stage: StageName,
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum StageName {
    Vision,
    Estimator,
    Strategy,
    Motion,
    Radio,
    Simulator,
}

fn run_stage(stage: StageName, args: Vec<String>) -> ExitCode {
    // `top` and `ps -o comm` show the stage, not `supervisor`.
    let name = format!("{stage:?}").to_lowercase();
    if let Ok(name) = std::ffi::CString::new(name) {
        // SAFETY: PR_SET_NAME reads a NUL-terminated string of at most 16 bytes (longer is cut).
        unsafe { libc::prctl(libc::PR_SET_NAME, name.as_ptr()) };
    }
    match stage {
        StageName::Vision => vision::process::main(),
        StageName::Estimator => estimator::process::main(),
        StageName::Strategy => strategy::process::main(),
        StageName::Motion => motion::process::main(),
        StageName::Radio => radio::process::main(),
        StageName::Simulator => simulator::process::main(args),
    }
}

fn default_config() -> PathBuf {
    PathBuf::from("config/sim.toml")
}

fn load(config: Option<PathBuf>) -> Result<(PathBuf, stack_config::StackConfig), ExitCode> {
    let path = config.unwrap_or_else(default_config);
    match stack_config::load(&path) {
        Ok(c) => Ok((path, c)),
        Err(e) => {
            eprintln!("error: {e}");
            Err(ExitCode::from(EXIT_CONFIG))
        }
    }
}

/// `supervisor calibrate`: the fit per kick and per robot, then the lines to paste.
fn calibrate(log: &std::path::Path, config: Option<PathBuf>) -> ExitCode {
    let vision_latency_ms = match config {
        Some(path) => match stack_config::load(&path) {
            Ok(c) => c.estimator.vision_latency_ms,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(EXIT_CONFIG);
            }
        },
        None => stack_config::EstimatorConfig::default().vision_latency_ms,
    };
    let calibration = match calibration::calibrate_log(log, vision_latency_ms * 1e-3) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_NO_CALIBRATION);
        }
    };
    match &calibration.ball {
        Ok(ball) => print_ball(log, ball),
        Err(e) => println!("The ball: {e}"),
    }
    println!();
    match &calibration.robots {
        Ok(robots) => print_robots(log, robots),
        Err(e) => println!("The robots: {e}"),
    }
    let lines = calibration.config_lines();
    if !lines.is_empty() {
        println!(
            "\nPaste into the stack's configuration (the keys into its own [estimator] and [motion] \
             sections where it has them)."
        );
        if calibration.ball.is_ok() {
            println!("The ball model is the medians over the kicks.");
        }
        if calibration.robots.is_ok() {
            println!(
                "The command latency and the lag are the median robot's (the captures placed by \
                 estimator.vision_latency_ms = {vision_latency_ms}), the acceleration the weakest \
                 robot's, so that every robot can follow the plans."
            );
        }
        println!("\n{lines}");
    }
    // A commands file that is there but cannot be read is an error even beside a ball fit.
    let unreadable = matches!(
        calibration.robots,
        Err(calibration::RecordingError::Commands { .. } | calibration::RecordingError::Open { .. })
    );
    if unreadable {
        if let Err(e) = &calibration.robots {
            eprintln!("error: {e}");
        }
        return ExitCode::from(EXIT_NO_CALIBRATION);
    }
    if lines.is_empty() {
        return ExitCode::from(EXIT_NO_CALIBRATION);
    }
    ExitCode::SUCCESS
}

fn print_ball(log: &std::path::Path, calibration: &calibration::BallCalibration) {
    println!(
        "The ball: {} kicks fitted of {} found in {}",
        calibration.fits.len(),
        calibration.runs_found,
        log.display()
    );
    println!("| kick speed (m/s) | slide (m/s^2) | roll (m/s^2) | switch fraction | fit RMS (mm) |");
    println!("|---|---|---|---|---|");
    for fit in &calibration.fits {
        println!(
            "| {:.2} | {:.3} | {:.4} | {:.3} | {:.1} |",
            fit.kick_speed,
            fit.acc_slide,
            fit.acc_roll,
            fit.switch_speed / fit.kick_speed,
            fit.rms * 1000.0
        );
    }
}

fn print_robots(log: &std::path::Path, calibration: &calibration::RobotCalibration) {
    println!(
        "The robots: {} fitted to the velocity steps in {}",
        calibration.robots.len(),
        radio::command_log::sidecar_path(log).display()
    );
    println!("| robot | latency (ms) | acceleration (m/s^2) | lag (ms) | change reached (%) | steps fitted |");
    println!("|---|---|---|---|---|---|");
    for r in &calibration.robots {
        println!(
            "| {} | {:.1} | {:.2} | {:.1} | {:.1} | {} of {} |",
            r.id,
            r.latency * 1e3,
            r.accel,
            r.lag * 1e3,
            r.reached * 100.0,
            r.steps,
            r.steps_found
        );
    }
    if !calibration.unfitted.is_empty() {
        let ids: Vec<String> = calibration.unfitted.iter().map(|id| id.to_string()).collect();
        println!("Commanded, but no step to fit: robot {}", ids.join(", "));
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Command::Stage { stage, args } = cli.command {
        // Each stage sets up its own logging.
        return run_stage(stage, args);
    }
    runtime::init_logging();
    let (config, request) = match cli.command {
        Command::Run {
            config,
            duration,
            summary_json,
            record_log,
            replay_log,
            replay_speed,
        } => {
            let (path, cfg) = match load(config) {
                Ok(v) => v,
                Err(code) => return code,
            };
            if let Some(d) = duration.filter(|d| !(d.is_finite() && *d > 0.0)) {
                eprintln!("error: --duration must be a positive number of seconds, got {d}");
                return ExitCode::from(EXIT_CONFIG);
            }
            if !(replay_speed.is_finite() && replay_speed > 0.0) {
                eprintln!("error: --replay-speed must be a positive number, got {replay_speed}");
                return ExitCode::from(EXIT_CONFIG);
            }
            if let Some(log) = replay_log.as_ref().filter(|l| !l.is_file()) {
                eprintln!("error: --replay-log {}: no such file", log.display());
                return ExitCode::from(EXIT_CONFIG);
            }
            let logs = run::Logs {
                record: record_log,
                replay: replay_log,
                replay_speed,
            };
            return run::run(run::Options {
                config_path: path,
                config: cfg,
                duration,
                summary_json,
                logs,
            });
        }
        Command::Status { config, json } => (config, (Request::Status, json)),
        Command::Restart { stage, config } => (config, (Request::Restart { stage }, false)),
        Command::Kill { stage, config } => (config, (Request::Kill { stage }, false)),
        Command::Stop { config } => (config, (Request::Stop, false)),
        Command::Stage { .. } => unreachable!("handled above"),
        Command::Calibrate { log, config } => return calibrate(&log, config),
        Command::Referee { request, config } => {
            let (_, cfg) = match load(config) {
                Ok(v) => v,
                Err(code) => return code,
            };
            return match supervisor::operator::press(&cfg, &request.join(" ")) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::FAILURE
                }
            };
        }
    };
    let (request, json) = request;
    let (_, cfg) = match load(config) {
        Ok(v) => v,
        Err(code) => return code,
    };
    match control::request(&supervisor::control_socket(&cfg), &request) {
        Ok(Response::Status(report)) => {
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&report).expect("a report serialises")
                );
            } else {
                println!("{}", report.table());
            }
            ExitCode::SUCCESS
        }
        Ok(Response::Done { message }) => {
            println!("{message}");
            ExitCode::SUCCESS
        }
        Ok(Response::Error { message }) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(EXIT_NO_STACK)
        }
    }
}
