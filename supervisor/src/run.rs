//! `supervisor run`: spawn the processes, watch them, restart them, answer the control socket.

use ipc_types::{GameStateFrame, LatencyHistogram, RadioCounters, StageId, StageState, StatusFrame, Topic};
use runtime::{Input, Node};
use stack_config::{ProcessConfig, StackConfig};
use std::io::{BufRead, BufReader, IsTerminal, Write};
use std::os::unix::net::{UnixListener, UnixStream};
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::PathBuf;
use std::process::{Child, ExitCode, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};
use supervisor::control::{Request, Response};
use supervisor::liveness::{self, Silence};
use supervisor::policy::{Decision, Exit, RestartHistory};
use supervisor::report::{LatencyUs, Score, StageStatus, StatusReport, Summary};
use supervisor::{priority, Program, EXIT_ALREADY_RUNNING, EXIT_CONFIG};

const LOOP_PERIOD: Duration = Duration::from_millis(5);

pub struct Options {
    pub config_path: PathBuf,
    pub config: StackConfig,
    pub duration: Option<f64>,
    pub summary_json: Option<PathBuf>,
    pub logs: Logs,
}

/// SSL log files for the vision stage (and the commands file beside a recording, for radio).
#[derive(Debug, Clone, Default)]
pub struct Logs {
    pub record: Option<PathBuf>,
    pub replay: Option<PathBuf>,
    pub replay_speed: f64,
}

fn absolute(path: &std::path::Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

/// Where a process is in its life.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Life {
    Running,
    /// Waiting to be respawned at this time.
    Backoff(Instant),
    /// Stays down (policy `never`, or a clean exit under `on-failure`).
    Down,
    GaveUp,
}

/// Counters of one process, added up over its instances.
#[derive(Debug, Clone, Default)]
struct Totals {
    frames: u64,
    radio: RadioCounters,
    latency: LatencyHistogram,
}

struct Process {
    name: &'static str,
    program: Program,
    config: ProcessConfig,
    stage: Option<StageId>,
    status_input: Option<Input<StatusFrame>>,
    child: Option<Child>,
    life: Life,
    spawned_at: Instant,
    /// Start of the startup grace: the spawn, moved on by the supervisor's own stalls.
    grace_from: Instant,
    /// Last heartbeat of the current instance.
    heartbeat_at: Option<Instant>,
    /// The instance's run-queue wait when its last heartbeat came (or at its spawn).
    waited_at_heartbeat: Duration,
    last_status: Option<StatusFrame>,
    /// Counters of finished instances.
    finished: Totals,
    history: RestartHistory,
    restarts: u32,
    /// (time, frames) samples for the frame rate.
    rate_window: (Instant, u64, f64),
    /// A restart asked over the control socket: respawn at once when it has exited.
    hot_restart: bool,
    /// Who asked for the hot restart: answered once the new instance is spawned.
    restart_reply: Option<mpsc::Sender<Response>>,
    /// SIGTERM was sent; SIGKILL follows at this time if the process has not exited.
    kill_at: Option<Instant>,
}

impl Process {
    fn pid(&self) -> Option<u32> {
        self.child.as_ref().map(|c| c.id())
    }

    fn current_frames(&self) -> u64 {
        self.last_status.map_or(0, |s| s.frames)
    }

    /// Folds the current instance's counters into the totals when it ends.
    fn retire(&mut self) {
        if let Some(s) = self.last_status.take() {
            self.finished.frames += s.frames;
            let r = &mut self.finished.radio;
            r.ticks += s.radio.ticks;
            r.stale_sent += s.radio.stale_sent;
            r.stops += s.radio.stops;
            r.max_gap_ns = r.max_gap_ns.max(s.radio.max_gap_ns);
            self.finished.latency.merge(&s.radio.latency);
        }
        self.heartbeat_at = None;
    }

    fn state_name(&self) -> String {
        match self.life {
            Life::Running if !self.config.heartbeat => "running".into(),
            Life::Running => match &self.last_status {
                Some(s) => StageState::from_code(s.state).name().to_string(),
                None => "starting".into(),
            },
            Life::Backoff(_) => "backoff".into(),
            Life::Down => "down".into(),
            Life::GaveUp => "gave-up".into(),
        }
    }
}

struct Supervisor {
    options: Options,
    node: Node,
    processes: Vec<Process>,
    game_state: Input<GameStateFrame>,
    score: Score,
    referee_command: String,
    started: Instant,
    stop_requested: bool,
    calls: mpsc::Receiver<ControlCall>,
    /// The last time a stage was killed for a silent heartbeat.
    last_hang_kill: Option<Instant>,
}

/// A request that came in on the control socket, and where its answer goes.
struct ControlCall {
    request: Request,
    reply: mpsc::Sender<Response>,
}

/// Answers the control socket on threads of its own, so that no client (a silent one, a slow
/// one) ever holds up reaping, respawning or the heartbeat checks of the main loop.
fn serve_control(listener: UnixListener, calls: mpsc::Sender<ControlCall>, answer_within: Duration) {
    std::thread::spawn(move || {
        for stream in listener.incoming() {
            let Ok(stream) = stream else { continue };
            let calls = calls.clone();
            std::thread::spawn(move || answer(stream, &calls, answer_within));
        }
    });
}

fn answer(stream: UnixStream, calls: &mpsc::Sender<ControlCall>, answer_within: Duration) {
    let _ = stream.set_read_timeout(Some(Duration::from_secs(10)));
    let mut line = String::new();
    if BufReader::new(&stream).read_line(&mut line).is_err() {
        return;
    }
    let response = match serde_json::from_str::<Request>(&line) {
        Ok(request) => {
            let (reply, answered) = mpsc::channel();
            if calls.send(ControlCall { request, reply }).is_err() {
                return;
            }
            answered
                .recv_timeout(answer_within)
                .unwrap_or_else(|_| Response::Error {
                    message: "the supervisor did not answer in time".into(),
                })
        }
        Err(e) => Response::Error {
            message: format!("bad request: {e}"),
        },
    };
    let mut text = serde_json::to_string(&response).unwrap_or_default();
    text.push('\n');
    let _ = (&stream).write_all(text.as_bytes());
}

fn exit_of(status: std::process::ExitStatus) -> Exit {
    match (status.code(), status.signal()) {
        (Some(0), _) => Exit::Clean,
        (Some(code), _) => Exit::Failed(code),
        (None, Some(sig)) => Exit::Signal(sig),
        (None, None) => Exit::Failed(-1),
    }
}

fn signal(pid: u32, sig: i32) {
    // SAFETY: kill(2) on a pid we spawned and have not reaped yet.
    unsafe {
        libc::kill(pid as i32, sig);
    }
}

/// Forwards a child's output line by line, prefixed with the stage's name.
fn forward(name: &'static str, pipe: impl std::io::Read + Send + 'static) {
    std::thread::spawn(move || {
        for line in BufReader::new(pipe).lines().map_while(Result::ok) {
            eprintln!("[{name:<9}] {line}");
        }
    });
}

impl Supervisor {
    fn spawn(&mut self, index: usize) {
        let config_path =
            std::fs::canonicalize(&self.options.config_path).unwrap_or_else(|_| self.options.config_path.clone());
        let p = &mut self.processes[index];
        let mut command = std::process::Command::new(&p.program.path);
        command
            .args(&p.program.args)
            .env(runtime::CONFIG_ENV, &config_path)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .env(runtime::SUPERVISOR_PID_ENV, std::process::id().to_string())
            // Own process group: a Ctrl-C in the terminal reaches the supervisor only, which
            // then stops the stages in order.
            .process_group(0);
        let supervisor_pid = std::process::id() as i32;
        // SAFETY: between fork and exec only async-signal-safe calls: prctl, getppid, _exit.
        unsafe {
            command.pre_exec(move || {
                // When the supervisor dies, the kernel sends SIGTERM: stages stop cleanly (radio
                // with stop commands) instead of running on as orphans.
                if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                if libc::getppid() != supervisor_pid {
                    libc::_exit(1); // the supervisor died before the line above
                }
                Ok(())
            });
        }
        if p.name == "radio" {
            if let Some(record) = &self.options.logs.record {
                command.env(
                    runtime::RECORD_COMMANDS_ENV,
                    absolute(&radio::command_log::sidecar_path(record)),
                );
            }
        }
        if p.name == "vision" {
            let logs = &self.options.logs;
            if let Some(record) = &logs.record {
                command.env(runtime::RECORD_LOG_ENV, absolute(record));
            }
            if let Some(replay) = &logs.replay {
                command
                    .env(runtime::REPLAY_LOG_ENV, absolute(replay))
                    .env(runtime::REPLAY_SPEED_ENV, logs.replay_speed.to_string());
            }
        }
        match command.spawn() {
            Ok(mut child) => {
                if let Some(out) = child.stdout.take() {
                    forward(p.name, out);
                }
                if let Some(err) = child.stderr.take() {
                    forward(p.name, err);
                }
                tracing::info!(stage = p.name, pid = child.id(), "spawned");
                if let Some(level) = p.config.realtime_priority {
                    if let Err(e) = priority::set_realtime(child.id(), level) {
                        tracing::warn!(stage = p.name, "{e}");
                    }
                }
                if let Some(reply) = p.restart_reply.take() {
                    let _ = reply.send(Response::Done {
                        message: format!("restarted {} (now pid {})", p.name, child.id()),
                    });
                }
                p.waited_at_heartbeat = liveness::run_queue_wait(child.id()).unwrap_or_default();
                p.child = Some(child);
                p.life = Life::Running;
                p.spawned_at = Instant::now();
                p.grace_from = p.spawned_at;
                p.heartbeat_at = None;
                p.kill_at = None;
            }
            Err(e) => {
                tracing::error!(stage = p.name, "cannot spawn {}: {e}", p.program.path.display());
                if let Some(reply) = p.restart_reply.take() {
                    let _ = reply.send(Response::Error {
                        message: format!("cannot spawn {}: {e}", p.program.path.display()),
                    });
                }
                p.life = Life::GaveUp;
            }
        }
    }

    /// Reaps exited children and decides about their restart.
    fn reap(&mut self) {
        let now = Instant::now();
        let t = now.duration_since(self.started).as_secs_f64();
        let mut cleaned = false;
        for p in &mut self.processes {
            let Some(child) = p.child.as_mut() else { continue };
            let Ok(Some(status)) = child.try_wait() else { continue };
            p.child = None;
            p.retire();
            if !cleaned {
                // Free the dead process's ports and shared memory before anyone respawns.
                let n = runtime::cleanup_dead_nodes(&self.node);
                tracing::debug!(cleaned = n, "dead nodes removed");
                cleaned = true;
            }
            let exit = exit_of(status);
            p.kill_at = None;
            if self.stop_requested {
                p.life = Life::Down;
                continue;
            }
            if std::mem::take(&mut p.hot_restart) {
                p.restarts += 1;
                p.life = Life::Backoff(now);
                tracing::info!(stage = p.name, "hot restart");
                continue;
            }
            match p.history.decide(&p.config, exit, t) {
                Decision::Restart { after } => {
                    p.restarts += 1;
                    tracing::warn!(
                        stage = p.name,
                        ?exit,
                        restart_in_ms = after.as_millis() as u64,
                        "exited; restarting"
                    );
                    p.life = Life::Backoff(now + after);
                }
                Decision::StayDown => {
                    tracing::warn!(stage = p.name, ?exit, "exited; policy keeps it down");
                    p.life = Life::Down;
                }
                Decision::GiveUp => {
                    tracing::error!(
                        stage = p.name,
                        ?exit,
                        "exited too often within {} s: giving up",
                        p.config.restart_window_s
                    );
                    p.life = Life::GaveUp;
                }
            }
        }
    }

    fn respawn_due(&mut self) {
        let now = Instant::now();
        for i in 0..self.processes.len() {
            if let Life::Backoff(at) = self.processes[i].life {
                if now >= at && !self.stop_requested {
                    self.spawn(i);
                }
            }
        }
    }

    /// Reads heartbeats; kills a stage whose heartbeat stopped while it could run (hung or
    /// frozen), one at a time. A stage that was only waiting for a CPU is starved, not hung.
    fn watch_heartbeats(&mut self) {
        let now = Instant::now();
        let timeout = Duration::from_millis(self.options.config.supervisor.heartbeat_timeout_ms);
        let grace = Duration::from_millis(self.options.config.supervisor.startup_grace_ms);
        let mut silent = Vec::new();
        for (index, p) in self.processes.iter_mut().enumerate() {
            let Some(input) = &p.status_input else { continue };
            let pid = p.pid();
            let mut beat = false;
            input.drain(|s| {
                // Only the current instance's heartbeats count (history may replay the old one's).
                if Some(s.pid) == pid {
                    p.last_status = Some(*s);
                    beat = true;
                }
            });
            let Some(pid) = pid else { continue };
            let waited = liveness::run_queue_wait(pid).unwrap_or_default();
            if beat {
                p.heartbeat_at = Some(now);
                p.waited_at_heartbeat = waited;
            }
            if p.life != Life::Running || !p.config.heartbeat || p.kill_at.is_some() {
                continue;
            }
            let (since, allowed) = match p.heartbeat_at {
                Some(at) => (now.duration_since(at), timeout),
                None => (now.duration_since(p.grace_from), grace),
            };
            let silence = Silence {
                since_heartbeat: since,
                waiting_for_cpu: waited.saturating_sub(p.waited_at_heartbeat),
            };
            if silence.since_heartbeat > allowed {
                // Normalised so that one timeout applies to the starting and the running.
                let scale = |d: Duration| d.mul_f64(timeout.as_secs_f64() / allowed.as_secs_f64());
                silent.push((
                    index,
                    Silence {
                        since_heartbeat: scale(silence.since_heartbeat),
                        waiting_for_cpu: scale(silence.waiting_for_cpu),
                    },
                ));
            }
        }
        let since_last_kill = self.last_hang_kill.map(|at| now.duration_since(at));
        let Some(index) = liveness::choose_hung(&silent, timeout, since_last_kill) else {
            if let Some((index, s)) = silent.iter().find(|(_, s)| !s.is_hung(timeout)) {
                let p = &self.processes[*index];
                tracing::debug!(
                    stage = p.name,
                    waiting_ms = s.waiting_for_cpu.as_millis() as u64,
                    "heartbeat late, but the stage was waiting for a CPU: starved, not hung"
                );
            }
            return;
        };
        let p = &mut self.processes[index];
        if let Some(pid) = p.pid() {
            let s = silent.iter().find(|(i, _)| *i == index).map(|(_, s)| *s);
            tracing::error!(
                stage = p.name,
                pid,
                "heartbeat missing for {} ms while it could run: killing the hung stage",
                s.map_or(0, |s| s.could_run().as_millis() as u64)
            );
            signal(pid, libc::SIGKILL);
            p.kill_at = Some(now); // wait for the reap, not another kill
            self.last_hang_kill = Some(now);
        }
    }

    /// A turn of the loop that came much later than asked was a machine that did not run the
    /// supervisor (load, a paused VM): the stages' heartbeat clocks stop for that time too,
    /// as nobody could watch them, and most likely they did not run either.
    fn excuse_own_stall(&mut self, turn: Duration) {
        let stall = turn.saturating_sub(LOOP_PERIOD * 4);
        if stall.is_zero() {
            return;
        }
        if stall > Duration::from_millis(100) {
            tracing::warn!(stall_ms = stall.as_millis() as u64, "the supervisor itself did not run");
        }
        let now = Instant::now();
        for p in &mut self.processes {
            if let Some(at) = p.heartbeat_at.as_mut() {
                *at = (*at + stall).min(now);
            }
            p.grace_from = (p.grace_from + stall).min(now);
        }
    }

    /// SIGKILLs processes that did not exit in time after a SIGTERM of a hot restart.
    fn enforce_stop_deadlines(&mut self) {
        let now = Instant::now();
        for p in &mut self.processes {
            if let (Some(at), Some(pid)) = (p.kill_at, p.pid()) {
                if p.hot_restart && now >= at {
                    tracing::warn!(stage = p.name, "did not stop in time for its restart: SIGKILL");
                    signal(pid, libc::SIGKILL);
                    p.kill_at = Some(now + Duration::from_secs(3600)); // once
                }
            }
        }
    }

    fn report(&mut self) -> StatusReport {
        let now = Instant::now();
        let mut summary = Summary {
            duration_s: now.duration_since(self.started).as_secs_f64(),
            score: self.score,
            ..Summary::default()
        };
        let mut latency = LatencyHistogram::default();
        let mut stopping_since = 0;
        let mut stages = Vec::new();
        for p in &mut self.processes {
            if !p.config.enabled {
                continue;
            }
            let frames = p.current_frames();
            let total = p.finished.frames + frames;
            let (t0, f0, rate) = p.rate_window;
            let elapsed = now.duration_since(t0).as_secs_f64();
            if elapsed >= 1.0 {
                let new_rate = total.saturating_sub(f0) as f64 / elapsed;
                p.rate_window = (now, total, new_rate);
            }
            summary.restarts.insert(p.name.to_string(), p.restarts);
            summary.frames.insert(p.name.to_string(), total);
            let mut stage_latency = p
                .last_status
                .map(|s| s.last_latency_ns)
                .filter(|&l| l > 0)
                .map(|l| l as f64 / 1e6);
            if p.stage == Some(StageId::Radio) {
                let mut radio = p.finished.radio;
                let mut hist = p.finished.latency;
                if let Some(s) = &p.last_status {
                    radio.ticks += s.radio.ticks;
                    radio.stale_sent += s.radio.stale_sent;
                    radio.stops += s.radio.stops;
                    radio.max_gap_ns = radio.max_gap_ns.max(s.radio.max_gap_ns);
                    hist.merge(&s.radio.latency);
                    stopping_since = s.radio.stopping_since_ns;
                }
                summary.radio_ticks = radio.ticks;
                summary.radio_max_gap_ms = radio.max_gap_ns as f64 / 1e6;
                summary.stale_commands_sent = radio.stale_sent;
                summary.radio_stops_sent = radio.stops;
                stage_latency = hist.quantile_ns(0.5).map(|l| l as f64 / 1e6);
                latency = hist;
            }
            stages.push(StageStatus {
                stage: p.name.to_string(),
                pid: p.pid(),
                state: p.state_name(),
                restarts: p.restarts,
                uptime_s: if p.life == Life::Running {
                    now.duration_since(p.spawned_at).as_secs_f64()
                } else {
                    0.0
                },
                frame_rate_hz: rate,
                frames,
                rejected: p.last_status.map_or(0, |s| s.rejected),
                latency_ms: stage_latency,
            });
        }
        summary.latency_us = LatencyUs::from_histogram(&latency);
        StatusReport {
            stack: self.options.config.stack.name.clone(),
            uptime_s: summary.duration_s,
            referee_command: self.referee_command.clone(),
            stages,
            radio_stopping_since_ns: stopping_since,
            summary,
        }
    }

    fn find(&self, stage: &str) -> Option<usize> {
        self.processes.iter().position(|p| p.name == stage && p.config.enabled)
    }

    /// Answers a control request, or returns `None` when the answer comes later through
    /// `reply` (a hot restart is answered once the new instance runs).
    fn handle(&mut self, request: Request, reply: &mpsc::Sender<Response>) -> Option<Response> {
        let done = |message: String| Some(Response::Done { message });
        let error = |message: String| Some(Response::Error { message });
        match request {
            Request::Status => Some(Response::Status(self.report())),
            Request::Stop => {
                self.stop_requested = true;
                done("stopping".into())
            }
            Request::Kill { stage } => match self.find(&stage).and_then(|i| self.processes[i].pid()) {
                Some(pid) => {
                    signal(pid, libc::SIGKILL);
                    done(format!("killed {stage} (pid {pid})"))
                }
                None => error(format!("no running stage `{stage}`")),
            },
            Request::Restart { stage } => {
                let Some(i) = self.find(&stage) else {
                    return error(format!("no stage `{stage}` in this stack"));
                };
                let stop_timeout = Duration::from_millis(self.options.config.supervisor.stop_timeout_ms);
                let p = &mut self.processes[i];
                if p.restart_reply.is_some() {
                    return error(format!("{stage} is already restarting"));
                }
                p.restart_reply = Some(reply.clone());
                match p.pid() {
                    Some(pid) => {
                        p.hot_restart = true;
                        p.kill_at = Some(Instant::now() + stop_timeout);
                        signal(pid, libc::SIGTERM);
                    }
                    None => {
                        p.life = Life::Backoff(Instant::now());
                        p.restarts += 1;
                    }
                }
                None
            }
        }
    }

    /// Handles the control requests that came in since the last turn.
    fn serve(&mut self) {
        while let Ok(ControlCall { request, reply }) = self.calls.try_recv() {
            if let Some(response) = self.handle(request, &reply) {
                let _ = reply.send(response);
            }
        }
    }

    /// Stops the stages in order, radio after the others so that its last packets are stops,
    /// the simulator last.
    fn shutdown(&mut self) {
        self.stop_requested = true;
        let order = ["strategy", "motion", "estimator", "vision", "radio", "simulator"];
        let timeout = Duration::from_millis(self.options.config.supervisor.stop_timeout_ms);
        for name in order {
            let Some(p) = self.processes.iter_mut().find(|p| p.name == name) else {
                continue;
            };
            let Some(child) = p.child.as_mut() else { continue };
            signal(child.id(), libc::SIGTERM);
            let deadline = Instant::now() + timeout;
            loop {
                match child.try_wait() {
                    Ok(Some(_)) | Err(_) => break,
                    Ok(None) if Instant::now() > deadline => {
                        tracing::warn!(stage = name, "did not stop in time: SIGKILL");
                        let _ = child.kill();
                        let _ = child.wait();
                        break;
                    }
                    Ok(None) => std::thread::sleep(Duration::from_millis(2)),
                }
            }
            p.child = None;
            p.life = Life::Down;
        }
        runtime::cleanup_dead_nodes(&self.node);
    }
}

/// Why `supervisor run` must not start this stack: its supervisor still answers, or stages of
/// it are alive (a supervisor that died and left them, or stages started by hand).
fn already_running(config: &StackConfig, socket: &std::path::Path) -> anyhow::Result<Option<String>> {
    let name = &config.stack.name;
    if UnixStream::connect(socket).is_ok() {
        return Ok(Some(format!(
            "a stack named `{name}` is already running: its supervisor answers on {} \
             (`supervisor stop --config FILE` stops it)",
            socket.display()
        )));
    }
    // Only stages (and a supervisor) count: an observer of the stack's frames may come first.
    let live: Vec<runtime::LiveNode> = runtime::live_nodes(&config.stack.ipc_prefix())?
        .into_iter()
        .filter(|n| StageId::from_name(&n.name).is_some() || n.name == "supervisor")
        .collect();
    if live.is_empty() {
        return Ok(None);
    }
    let list: Vec<String> = live.iter().map(|n| format!("{} (pid {})", n.name, n.pid)).collect();
    Ok(Some(format!(
        "stages of a stack named `{name}` are still running without their supervisor: {}; \
         stop them (`kill {}`) or give this stack another `stack.name`",
        list.join(", "),
        live.iter().map(|n| n.pid.to_string()).collect::<Vec<_>>().join(" ")
    )))
}

pub fn run(options: Options) -> ExitCode {
    match try_run(options) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn try_run(options: Options) -> anyhow::Result<ExitCode> {
    // Resolved once: a rebuild replaces the file at this path, and a hot restart runs the new one.
    let own_exe = std::env::current_exe()?;
    let programs = match supervisor::resolve_all(&options.config_path, &options.config, &own_exe) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(EXIT_CONFIG));
        }
    };
    let prefix = options.config.stack.ipc_prefix();
    let socket_path = supervisor::control_socket(&options.config);
    if let Some(refusal) = already_running(&options.config, &socket_path)? {
        eprintln!("error: {refusal}");
        return Ok(ExitCode::from(EXIT_ALREADY_RUNNING));
    }
    match priority::lower_own_nice(options.config.supervisor.nice) {
        Ok(nice) => tracing::debug!(nice, "scheduling priority"),
        Err(e) => tracing::warn!("{e}"),
    }
    if runtime::live_nodes(&prefix)?.is_empty() {
        // Nobody uses the stack's services: start from a clean slate.
        let removed = runtime::remove_stack_files(&prefix)?;
        if removed > 0 {
            tracing::info!(removed, "removed the files an earlier run left behind");
        }
    }
    let node = runtime::open_node("supervisor", &prefix)?;
    let stale = runtime::cleanup_dead_nodes(&node);
    if stale > 0 {
        tracing::info!(stale, "removed resources of dead processes from an earlier run");
    }
    if let Some(dir) = socket_path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let _ = std::fs::remove_file(&socket_path);
    let listener = UnixListener::bind(&socket_path)
        .map_err(|e| anyhow::anyhow!("control socket {}: {e}", socket_path.display()))?;
    let (calls_in, calls) = mpsc::channel();
    let stop_timeout = Duration::from_millis(options.config.supervisor.stop_timeout_ms);
    serve_control(listener, calls_in, stop_timeout + Duration::from_secs(5));

    if let Some(record) = &options.logs.record {
        // Radio appends to the commands file (a restarted radio continues it): this run's
        // recording starts it afresh, as vision does the log.
        let commands = radio::command_log::sidecar_path(record);
        std::fs::File::create(&commands).map_err(|e| anyhow::anyhow!("commands file {}: {e}", commands.display()))?;
    }
    let mut processes = Vec::new();
    for (name, program) in programs {
        if name == "simulator" && options.logs.replay.is_some() {
            // A replay is the field: the simulator would be a second one.
            continue;
        }
        let config = options
            .config
            .process
            .in_start_order()
            .into_iter()
            .find(|(n, _)| *n == name)
            .map(|(_, c)| c.clone())
            .expect("resolved from the same list");
        let stage = StageId::from_name(name);
        let status_input = match stage {
            Some(s) => Some(runtime::subscribe_on::<StatusFrame>(&node, Topic::Status(s))?),
            None => None,
        };
        processes.push(Process {
            name,
            program,
            config,
            stage,
            status_input,
            child: None,
            life: Life::Down,
            spawned_at: Instant::now(),
            grace_from: Instant::now(),
            heartbeat_at: None,
            last_status: None,
            finished: Totals::default(),
            history: RestartHistory::default(),
            restarts: 0,
            rate_window: (Instant::now(), 0, 0.0),
            hot_restart: false,
            restart_reply: None,
            kill_at: None,
            waited_at_heartbeat: Duration::ZERO,
        });
    }
    let game_state = runtime::subscribe_on::<GameStateFrame>(&node, Topic::GameState)?;
    let mut sup = Supervisor {
        options,
        node,
        processes,
        game_state,
        score: Score::default(),
        referee_command: String::new(),
        started: Instant::now(),
        stop_requested: false,
        calls,
        last_hang_kill: None,
    };
    for i in 0..sup.processes.len() {
        sup.spawn(i);
    }
    let interactive = std::io::stderr().is_terminal() && sup.options.duration.is_none();
    let progress = Duration::from_secs_f64(sup.options.config.supervisor.progress_interval_s);
    let mut next_progress = Instant::now() + progress;
    let mut last_turn = Instant::now();
    loop {
        // Returns an error on SIGINT/SIGTERM: the clean shutdown path.
        if sup.node.wait(LOOP_PERIOD).is_err() {
            tracing::info!("termination requested");
            break;
        }
        let turn = Instant::now();
        sup.excuse_own_stall(turn.duration_since(last_turn));
        last_turn = turn;
        sup.reap();
        sup.respawn_due();
        sup.enforce_stop_deadlines();
        sup.watch_heartbeats();
        if let Some(g) = sup.game_state.latest() {
            sup.score = Score {
                blue: g.blue_score,
                yellow: g.yellow_score,
            };
            sup.referee_command = format!("{:?}", domain::RefereeCommand::from_wire(g.command));
        }
        sup.serve();
        if sup.stop_requested {
            break;
        }
        if Instant::now() >= next_progress {
            next_progress += progress;
            let line = sup.report().line();
            if interactive {
                eprint!("\r\x1b[2K{line}");
            } else {
                tracing::info!("{line}");
            }
        }
        if sup
            .options
            .duration
            .is_some_and(|d| sup.started.elapsed().as_secs_f64() >= d)
        {
            break;
        }
    }
    let report = sup.report();
    sup.shutdown();
    let _ = std::fs::remove_file(&socket_path);
    let summary = StatusReport {
        summary: Summary {
            duration_s: sup.started.elapsed().as_secs_f64(),
            ..report.summary.clone()
        },
        ..report
    };
    println!("{}", summary.table());
    if let Some(path) = &sup.options.summary_json {
        std::fs::write(path, serde_json::to_string_pretty(&summary.summary)?)?;
    }
    let gave_up = sup.processes.iter().any(|p| p.life == Life::GaveUp);
    Ok(if gave_up { ExitCode::FAILURE } else { ExitCode::SUCCESS })
}
