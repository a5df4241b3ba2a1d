//! The radio's packets as they leave the stack: a UDP relay between radio and the simulator
//! records every packet with its arrival time and forwards it, so tests judge what went out on
//! the wire, not what a counter says.

use prost::Message;
use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// One radio packet as the robots (here the simulator) get it.
#[derive(Debug, Clone)]
pub struct WirePacket {
    /// CLOCK_MONOTONIC arrival time (ns).
    pub at_ns: u64,
    pub bytes: Vec<u8>,
}

/// What one robot was told to do by a packet of the simulation protocol.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WireCommand {
    pub id: u32,
    pub forward: f32,
    pub left: f32,
    pub angular: f32,
    pub kick_speed: f32,
}

impl WireCommand {
    pub fn is_stop(&self) -> bool {
        self.forward == 0.0 && self.left == 0.0 && self.angular == 0.0 && self.kick_speed == 0.0
    }
}

impl WirePacket {
    /// The robot commands of a simulation-protocol packet (`radio.backend = "simulation"`).
    pub fn commands(&self) -> Vec<WireCommand> {
        use proto::sim::robot_move_command::Command;
        let control = proto::sim::RobotControl::decode(self.bytes.as_slice()).expect("radio sends RobotControl");
        control
            .robot_commands
            .iter()
            .map(|c| {
                let (forward, left, angular) = match c.move_command.as_ref().and_then(|m| m.command.as_ref()) {
                    Some(Command::LocalVelocity(v)) => (v.forward, v.left, v.angular),
                    _ => (0.0, 0.0, 0.0),
                };
                WireCommand {
                    id: c.id,
                    forward,
                    left,
                    angular,
                    kick_speed: c.kick_speed.unwrap_or(0.0),
                }
            })
            .collect()
    }

    pub fn is_stop(&self) -> bool {
        self.commands().iter().all(WireCommand::is_stop)
    }
}

/// What `Tap::packets_after_flush` sends itself: no radio packet looks like it.
const FLUSH_MARKER: &[u8] = b"tap: flush marker";

/// A relay on a free loopback port: point `radio.target` at [`Tap::addr`].
pub struct Tap {
    pub addr: SocketAddr,
    packets: Arc<Mutex<Vec<WirePacket>>>,
    stop: Arc<AtomicBool>,
}

impl Tap {
    /// Records and forwards to `forward` (the simulator's control port), if any.
    pub fn start(forward: Option<SocketAddr>) -> Tap {
        let socket = UdpSocket::bind("127.0.0.1:0").expect("a loopback port");
        socket.set_read_timeout(Some(Duration::from_millis(20))).unwrap();
        let addr = socket.local_addr().unwrap();
        let packets = Arc::new(Mutex::new(Vec::new()));
        let stop = Arc::new(AtomicBool::new(false));
        let (recorded, stopped) = (packets.clone(), stop.clone());
        std::thread::spawn(move || {
            let out = UdpSocket::bind("127.0.0.1:0").unwrap();
            let mut buffer = vec![0u8; 65_536];
            while !stopped.load(Ordering::Relaxed) {
                let Ok(n) = socket.recv(&mut buffer) else { continue };
                let at_ns = crate::now_ns();
                if let Some(to) = forward.filter(|_| buffer[..n] != *FLUSH_MARKER) {
                    let _ = out.send_to(&buffer[..n], to);
                }
                recorded.lock().unwrap().push(WirePacket {
                    at_ns,
                    bytes: buffer[..n].to_vec(),
                });
            }
        });
        Tap { addr, packets, stop }
    }

    /// Every packet so far.
    pub fn packets(&self) -> Vec<WirePacket> {
        let packets = self.packets.lock().unwrap();
        packets.iter().filter(|p| p.bytes != FLUSH_MARKER).cloned().collect()
    }

    /// Every packet that reached the tap's socket before this call, once the recording thread
    /// has read them all: a marker sent now queues behind them, so when it is recorded, so are
    /// they (a stage that has exited may have left its last packets unread).
    pub fn packets_after_flush(&self, timeout: Duration) -> Vec<WirePacket> {
        let before = self.packets.lock().unwrap().len();
        let socket = UdpSocket::bind("127.0.0.1:0").expect("a loopback port");
        socket.send_to(FLUSH_MARKER, self.addr).expect("the marker is sent");
        let deadline = crate::now_ns() + timeout.as_nanos() as u64;
        while !self.packets.lock().unwrap()[before..]
            .iter()
            .any(|p| p.bytes == FLUSH_MARKER)
        {
            assert!(
                crate::now_ns() < deadline,
                "the tap did not record its marker within {timeout:?}"
            );
            std::thread::sleep(Duration::from_millis(5));
        }
        self.packets()
    }

    /// Polls until a packet arrived at or after `at_ns`; panics after `timeout`.
    pub fn wait_past(&self, at_ns: u64, timeout: Duration) {
        let deadline = crate::now_ns() + timeout.as_nanos() as u64;
        while crate::now_ns() < deadline {
            if self.packets.lock().unwrap().last().is_some_and(|p| p.at_ns >= at_ns) {
                return;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        panic!("no radio packet on the wire past the awaited time within {timeout:?}");
    }
}

impl Drop for Tap {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

/// A test configuration whose radio sends through a [`Tap`] that forwards to the simulator.
pub fn config_with_tap(name: &str, process_extra: &[(&str, &str)]) -> (String, Tap) {
    let text = crate::config_text(name, process_extra);
    let blue = text
        .lines()
        .find_map(|l| l.strip_prefix("blue_control_bind = \""))
        .and_then(|l| l.strip_suffix('"'))
        .expect("the simulator's blue control port");
    let tap = Tap::start(Some(blue.parse().unwrap()));
    let text = text.replacen(
        &format!("[radio]\ntarget = \"{blue}\""),
        &format!("[radio]\ntarget = \"{}\"", tap.addr),
        1,
    );
    assert!(text.contains(&tap.addr.to_string()), "radio points at the tap");
    (text, tap)
}
