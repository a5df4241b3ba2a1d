//! The radio process: command frames to the robots (or the simulator), on arrival and on a
//! 60 Hz floor of its own; optionally appending every packet sent to a commands file.

mod link;

use crate::command_log::CommandLogWriter;
use crate::{decode_feedback, Audit, Encoder, Packet, Radio, Received};
use ipc_types::{CommandFrame, FeedbackFrame, StageId, StageState, StatusFrame, Topic};
use link::Link;
use runtime::{clock, Input, Output, Runtime, RuntimeError, Stage, Wait, Wake};
use stack_config::TeamColor;
use std::fs::{File, OpenOptions};
use std::io::BufWriter;
use std::path::Path;

pub fn main() -> std::process::ExitCode {
    runtime::main(StageId::Radio, run)
}

#[derive(Debug, Clone, Copy)]
enum Source {
    Commands,
    Feedback,
}

fn run(rt: &Runtime) -> Result<(), RuntimeError> {
    let cfg = &rt.config.radio;
    let link = Link::open(cfg)?;
    tracing::info!("sending by {}", link.describe(cfg));
    let commands = rt.subscribe::<CommandFrame>(Topic::Commands)?;
    let recorder = match std::env::var_os(runtime::RECORD_COMMANDS_ENV) {
        Some(path) => Some(open_recorder(Path::new(&path), rt.config.stack.team_color)?),
        None => None,
    };
    let mut stage = RadioStage {
        radio: Radio::new(cfg),
        audit: Audit::new(cfg),
        encoder: Encoder::new(cfg, rt.config.stack.team_color == TeamColor::Yellow),
        link: &link,
        commands: &commands,
        feedback: rt.publish(Topic::Feedback)?,
        send_errors: 0,
        buffer: vec![0; 65_536],
        recorder,
    };
    let mut waits = vec![Wait::input(&commands, Source::Commands)];
    if let Some(socket) = link.feedback_socket() {
        waits.push(Wait::socket(socket, Source::Feedback));
    }
    rt.run(&waits, &mut stage)
}

/// The commands file, appended to: a restarted radio continues the recording.
fn open_recorder(path: &Path, team: TeamColor) -> Result<CommandLogWriter<BufWriter<File>>, RuntimeError> {
    let error =
        |e: std::io::Error| RuntimeError::Io(std::io::Error::other(format!("commands file {}: {e}", path.display())));
    let file = OpenOptions::new().create(true).append(true).open(path).map_err(error)?;
    let appending = file.metadata().map_err(error)?.len() > 0;
    tracing::info!(file = %path.display(), "recording the commands sent");
    CommandLogWriter::new(BufWriter::new(file), team, appending).map_err(error)
}

fn unix_ns() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as i64)
}

struct RadioStage<'a> {
    radio: Radio,
    audit: Audit,
    encoder: Encoder,
    link: &'a Link,
    commands: &'a Input<CommandFrame>,
    feedback: Output<FeedbackFrame>,
    send_errors: u64,
    buffer: Vec<u8>,
    recorder: Option<CommandLogWriter<BufWriter<File>>>,
}

impl RadioStage<'_> {
    fn send(&mut self, packet: &Packet, now_ns: u64) {
        let bytes = self.encoder.encode(&packet.commands, clock::ns_to_s(now_ns));
        match self.link.send(&bytes) {
            // Counted from what went out, at the time it went out.
            Ok(()) => {
                self.audit.sent(packet, clock::now_ns());
                // Stamped on the SSL log's clock (its records' Unix time), after the send.
                if let Some(recorder) = &mut self.recorder {
                    if let Err(e) = recorder.packet(unix_ns(), &self.encoder.clamped(&packet.commands)) {
                        tracing::error!("recording the commands stopped: {e}");
                        self.recorder = None;
                    }
                }
            }
            Err(e) => {
                // The peer may not be up yet (connection refused on loopback), a serial port's
                // buffer may be full: keep streaming, the next packet supersedes this one.
                self.send_errors += 1;
                if self.send_errors <= 3 || self.send_errors.is_multiple_of(1000) {
                    tracing::warn!(errors = self.send_errors, "send failed: {e}");
                }
            }
        }
    }
}

impl Stage for RadioStage<'_> {
    type Event = Source;

    fn on_wake(&mut self, wake: Wake<Source>, now_ns: u64) -> Option<u64> {
        match wake {
            Wake::Input(Source::Commands) => {
                if let Some(frame) = self.commands.latest() {
                    let received = Received {
                        seq: frame.header.seq,
                        origin_ns: frame.header.origin_ns,
                        commands: frame.commands().collect(),
                    };
                    self.audit.received(&received);
                    let packet = self.radio.on_commands(received, clock::now_ns());
                    self.send(&packet, now_ns);
                }
            }
            Wake::Input(Source::Feedback) => {
                if let Some(socket) = self.link.feedback_socket() {
                    while let Ok(n) = socket.recv(&mut self.buffer) {
                        if let Some(contacts) = decode_feedback(&self.buffer[..n]) {
                            self.feedback.publish(now_ns, |h| FeedbackFrame::new(h, &contacts));
                        }
                    }
                }
            }
            Wake::Timer => {
                if let Some(packet) = self.radio.on_tick(clock::now_ns()) {
                    self.send(&packet, now_ns);
                }
            }
            Wake::Missed(_) => {}
        }
        Some(self.radio.next_send_ns())
    }

    fn status(&self, status: &mut StatusFrame) -> StageState {
        let counters = self.audit.counters;
        status.frames = counters.ticks;
        status.radio = counters;
        status.last_latency_ns = 0;
        if counters.fresh == 0 {
            StageState::Starting
        } else if counters.stopping_since_ns != 0 {
            StageState::Degraded
        } else {
            StageState::Running
        }
    }

    fn on_shutdown(&mut self, now_ns: u64) {
        // Leave the robots standing: a few stop packets, in case one is lost.
        let stop = self.radio.stop_packet();
        for _ in 0..3 {
            self.send(&stop, now_ns);
        }
        tracing::info!("sent stop commands");
    }
}
