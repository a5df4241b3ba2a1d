//! The vision process: SSL-Vision and referee packets from UDP to camera, geometry and
//! game-state frames.

use ipc_types::{CameraFrame, GameStateFrame, GeometryFrame, StageId, StageState, StatusFrame, Topic};
use runtime::{clock, Output, Runtime, RuntimeError, Stage, Wait, Wake};
use stack_config::VisionConfig;
use std::net::{Ipv4Addr, SocketAddr, UdpSocket};
use vision::{decode_vision, RefereeTracker};

fn main() -> std::process::ExitCode {
    runtime::main(StageId::Vision, run)
}

#[derive(Debug, Clone, Copy)]
enum Source {
    Vision,
    Referee,
}

/// Binds a socket and joins its multicast group on the configured interface, with an error
/// that names both when the join fails.
fn open_socket(
    bind: SocketAddr,
    group: Option<Ipv4Addr>,
    interface: Option<Ipv4Addr>,
) -> Result<UdpSocket, RuntimeError> {
    let socket =
        UdpSocket::bind(bind).map_err(|e| std::io::Error::new(e.kind(), format!("cannot bind {bind}: {e}")))?;
    if let (Some(group), Some(interface)) = (group, interface) {
        socket.join_multicast_v4(&group, &interface).map_err(|e| {
            std::io::Error::new(
                e.kind(),
                format!("cannot join multicast group {group} on interface {interface}: {e}"),
            )
        })?;
    }
    socket.set_nonblocking(true)?;
    Ok(socket)
}

fn run(rt: &Runtime) -> Result<(), RuntimeError> {
    let cfg = &rt.config.vision;
    let vision_socket = open_socket(cfg.vision_bind, cfg.vision_group, cfg.multicast_interface)?;
    let referee_socket = open_socket(cfg.referee_bind, cfg.referee_group, cfg.multicast_interface)?;
    let mut stage = VisionStage {
        config: cfg.clone(),
        vision_socket: &vision_socket,
        referee_socket: &referee_socket,
        cameras: rt.publish(Topic::Camera)?,
        geometry: rt.publish(Topic::Geometry)?,
        game_state: rt.publish(Topic::GameState)?,
        referee: RefereeTracker::default(),
        buffer: vec![0; 65_536],
        rejected: 0,
        last_packet_ns: 0,
    };
    let waits = [
        Wait::socket(&vision_socket, Source::Vision),
        Wait::socket(&referee_socket, Source::Referee),
    ];
    rt.run(&waits, &mut stage)
}

struct VisionStage<'a> {
    config: VisionConfig,
    vision_socket: &'a UdpSocket,
    referee_socket: &'a UdpSocket,
    cameras: Output<CameraFrame>,
    geometry: Output<GeometryFrame>,
    game_state: Output<GameStateFrame>,
    referee: RefereeTracker,
    buffer: Vec<u8>,
    rejected: u64,
    last_packet_ns: u64,
}

impl VisionStage<'_> {
    fn reject(&mut self, what: &str, e: vision::Rejected) {
        self.rejected += 1;
        // Log the first few and then every hundredth: a flood of garbage must not flood the log.
        if self.rejected <= 5 || self.rejected.is_multiple_of(100) {
            tracing::warn!(rejected = self.rejected, "{what} packet rejected: {e}");
        }
    }

    fn read_vision(&mut self) {
        while let Ok((n, _)) = self.vision_socket.recv_from(&mut self.buffer) {
            let received_ns = clock::now_ns();
            self.last_packet_ns = received_ns;
            match decode_vision(
                &self.buffer[..n],
                clock::ns_to_s(received_ns),
                self.config.max_packet_bytes,
            ) {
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
    }

    fn read_referee(&mut self) {
        while let Ok((n, _)) = self.referee_socket.recv_from(&mut self.buffer) {
            let received_ns = clock::now_ns();
            match self.referee.apply(&self.buffer[..n], self.config.max_packet_bytes) {
                Ok(changed) => {
                    if changed {
                        tracing::info!(command = ?self.referee.state().command, counter = self.referee.state().command_counter, "referee");
                    }
                    // Published on every packet: a late subscriber learns the state within 100 ms.
                    let state = *self.referee.state();
                    self.game_state.publish(received_ns, |h| GameStateFrame::new(h, &state));
                }
                Err(e) => self.reject("referee", e),
            }
        }
    }
}

impl Stage for VisionStage<'_> {
    type Event = Source;

    fn on_wake(&mut self, wake: Wake<Source>, _now_ns: u64) -> Option<u64> {
        match wake {
            Wake::Input(Source::Vision) => self.read_vision(),
            Wake::Input(Source::Referee) => self.read_referee(),
            Wake::Missed(_) | Wake::Timer => {}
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
}
