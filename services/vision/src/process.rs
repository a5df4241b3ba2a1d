//! The vision process: SSL-Vision and referee packets from UDP (or a recorded log) to camera,
//! geometry and game-state frames; optionally recording every packet as it arrives.

use crate::log_io::{Recorder, Replay, Stream};
use crate::net::open_socket;
use crate::{decode_vision, RefereeTracker};
use ipc_types::{CameraFrame, GameStateFrame, GeometryFrame, StageId, StageState, StatusFrame, Topic};
use runtime::{clock, Output, Runtime, RuntimeError, Stage, Wait, Wake};
use stack_config::VisionConfig;
use std::fs::File;
use std::net::UdpSocket;
use std::path::PathBuf;

pub fn main() -> std::process::ExitCode {
    runtime::main(StageId::Vision, run)
}

#[derive(Debug, Clone, Copy)]
enum Source {
    Vision,
    Referee,
}

fn env_path(name: &str) -> Option<PathBuf> {
    std::env::var_os(name).map(PathBuf::from)
}

fn log_error(what: &str, path: &std::path::Path, e: impl std::fmt::Display) -> RuntimeError {
    RuntimeError::Io(std::io::Error::other(format!("{what} {}: {e}", path.display())))
}

fn run(rt: &Runtime) -> Result<(), RuntimeError> {
    let cfg = &rt.config.vision;
    let replay = match env_path(runtime::REPLAY_LOG_ENV) {
        Some(path) => {
            let speed = std::env::var(runtime::REPLAY_SPEED_ENV)
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(1.0);
            let file = File::open(&path).map_err(|e| log_error("cannot open the replay log", &path, e))?;
            tracing::info!(log = %path.display(), speed, "replaying instead of listening to the network");
            Some(Replay::new(file, speed).map_err(|e| log_error("cannot read the replay log", &path, e))?)
        }
        None => None,
    };
    let recorder = match env_path(runtime::RECORD_LOG_ENV) {
        Some(path) => {
            let file = File::create(&path).map_err(|e| log_error("cannot create the log", &path, e))?;
            tracing::info!(log = %path.display(), "recording vision and referee packets");
            Some(Recorder::new(file).map_err(|e| log_error("cannot write the log", &path, e))?)
        }
        None => None,
    };
    // A replay is the only input: the network stays closed.
    let sockets = match replay {
        Some(_) => None,
        None => Some((
            open_socket(cfg.vision_bind, cfg.vision_group, cfg.multicast_interface)?,
            open_socket(cfg.referee_bind, cfg.referee_group, cfg.multicast_interface)?,
        )),
    };
    let mut stage = VisionStage {
        config: cfg.clone(),
        sockets: sockets.as_ref(),
        replay,
        recorder,
        cameras: rt.publish(Topic::Camera)?,
        geometry: rt.publish(Topic::Geometry)?,
        game_state: rt.publish(Topic::GameState)?,
        referee: RefereeTracker::default(),
        buffer: vec![0; 65_536],
        rejected: 0,
        last_packet_ns: 0,
    };
    let waits: Vec<Wait<'_, Source>> = match &sockets {
        Some((vision, referee)) => vec![
            Wait::socket(vision, Source::Vision),
            Wait::socket(referee, Source::Referee),
        ],
        None => vec![],
    };
    rt.run(&waits, &mut stage)
}

struct VisionStage<'a> {
    config: VisionConfig,
    sockets: Option<&'a (UdpSocket, UdpSocket)>,
    replay: Option<Replay<File>>,
    recorder: Option<Recorder<File>>,
    cameras: Output<CameraFrame>,
    geometry: Output<GeometryFrame>,
    game_state: Output<GameStateFrame>,
    referee: RefereeTracker,
    buffer: Vec<u8>,
    rejected: u64,
    last_packet_ns: u64,
}

fn unix_ns() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as i64)
}

impl VisionStage<'_> {
    fn reject(&mut self, what: &str, e: crate::Rejected) {
        self.rejected += 1;
        // Log the first few and then every hundredth: a flood of garbage must not flood the log.
        if self.rejected <= 5 || self.rejected.is_multiple_of(100) {
            tracing::warn!(rejected = self.rejected, "{what} packet rejected: {e}");
        }
    }

    /// One packet as it arrived, from the network or a replay.
    fn handle(&mut self, stream: Stream, bytes: &[u8], received_ns: u64) {
        if let Some(recorder) = &mut self.recorder {
            if let Err(e) = recorder.record(unix_ns(), stream, bytes) {
                tracing::error!("recording stopped: {e}");
            }
        }
        match stream {
            Stream::Vision => self.on_vision(bytes, received_ns),
            Stream::Referee => self.on_referee(bytes, received_ns),
        }
    }

    fn on_vision(&mut self, bytes: &[u8], received_ns: u64) {
        self.last_packet_ns = received_ns;
        match decode_vision(bytes, clock::ns_to_s(received_ns), self.config.max_packet_bytes) {
            Ok(packet) => {
                if let Some(d) = &packet.detection {
                    self.cameras.publish(received_ns, |h| CameraFrame::new(h, d));
                }
                if let Some((field, model)) = &packet.geometry {
                    self.geometry
                        .publish(received_ns, |h| GeometryFrame::new(h, field, model.as_ref()));
                }
            }
            Err(e) => self.reject("vision", e),
        }
    }

    fn on_referee(&mut self, bytes: &[u8], received_ns: u64) {
        match self.referee.apply(bytes, self.config.max_packet_bytes) {
            Ok(changed) => {
                if changed {
                    let s = self.referee.state();
                    tracing::info!(command = ?s.command, counter = s.command_counter, "referee");
                }
                // Published on every packet: a late subscriber learns the state within 100 ms.
                let state = *self.referee.state();
                self.game_state.publish(received_ns, |h| GameStateFrame::new(h, &state));
            }
            Err(e) => self.reject("referee", e),
        }
    }

    fn read(&mut self, stream: Stream) {
        let Some((vision, referee)) = self.sockets else { return };
        let socket = match stream {
            Stream::Vision => vision,
            Stream::Referee => referee,
        };
        let mut buffer = std::mem::take(&mut self.buffer);
        while let Ok((n, _)) = socket.recv_from(&mut buffer) {
            self.handle(stream, &buffer[..n], clock::now_ns());
        }
        self.buffer = buffer;
    }

    /// Feeds the replay's due packets; returns when the next one is due.
    fn replay(&mut self, now_ns: u64) -> Option<u64> {
        let replay = self.replay.as_mut()?;
        let due = replay.due(now_ns);
        let next = replay.next_due_ns(now_ns);
        if next.is_none() {
            tracing::info!(errors = replay.errors, "replay finished");
        }
        for (stream, bytes) in due {
            self.handle(stream, &bytes, clock::now_ns());
        }
        next
    }
}

impl Stage for VisionStage<'_> {
    type Event = Source;

    fn start(&mut self, now_ns: u64) -> Option<u64> {
        self.replay.is_some().then_some(now_ns)
    }

    fn on_wake(&mut self, wake: Wake<Source>, now_ns: u64) -> Option<u64> {
        match wake {
            Wake::Input(Source::Vision) => self.read(Stream::Vision),
            Wake::Input(Source::Referee) => self.read(Stream::Referee),
            Wake::Timer => return self.replay(now_ns),
            Wake::Missed(_) => {}
        }
        None
    }

    fn status(&self, status: &mut StatusFrame) -> StageState {
        status.frames = self.cameras.published();
        status.rejected = self.rejected;
        let silent = clock::now_ns().saturating_sub(self.last_packet_ns) > 500_000_000;
        if self.last_packet_ns == 0 {
            StageState::Starting
        } else if silent {
            StageState::Degraded
        } else {
            StageState::Running
        }
    }

    fn on_shutdown(&mut self, _now_ns: u64) {
        if let Some(recorder) = self.recorder.take() {
            let records = recorder.records;
            match recorder.finish() {
                Ok(_) => tracing::info!(records, "log written with its index"),
                Err(e) => tracing::error!("could not finish the log: {e}"),
            }
        }
    }
}
