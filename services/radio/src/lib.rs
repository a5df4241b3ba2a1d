//! Radio's logic: when to send what to the robots, and how it looks on the wire.
//!
//! **Architecture Invariant:** radio never sends a command older than the command timeout. A
//! new command frame is sent the moment it arrives; with none in time, the newest is repeated at
//! the configured floor rate while it is fresh, and stop commands are sent once it is stale.

/// The process adapter: iceoryx2, sockets and the stage loop around this library's logic.
pub mod process;

pub mod frame;
mod wire;

pub use wire::{decode_feedback, Encoder, Limits};

use domain::RobotCommand;
use ipc_types::RadioCounters;
use stack_config::RadioConfig;

/// What one send carries and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Packet {
    pub kind: SendKind,
    pub commands: Vec<RobotCommand>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SendKind {
    Fresh,
    Repeat,
    Stop,
}

#[derive(Debug, Clone)]
struct Newest {
    commands: Vec<RobotCommand>,
    /// Monotonic time motion published the frame (ns): its age is measured from here.
    published_ns: u64,
}

pub struct Radio {
    period_ns: u64,
    timeout_ns: u64,
    /// Robots that get stop commands even if no command named them yet.
    robot_ids: Vec<u8>,
    newest: Option<Newest>,
    pub counters: RadioCounters,
}

impl Radio {
    pub fn new(config: &RadioConfig) -> Radio {
        Radio {
            period_ns: (1e9 / config.rate_hz) as u64,
            timeout_ns: (config.command_timeout_ms * 1e6) as u64,
            robot_ids: config.robot_ids.clone(),
            newest: None,
            counters: RadioCounters::default(),
        }
    }

    /// A new command frame: sent at once. `origin_ns` is its vision packet's receive time.
    pub fn on_commands(
        &mut self,
        commands: Vec<RobotCommand>,
        published_ns: u64,
        origin_ns: u64,
        now_ns: u64,
    ) -> Packet {
        for c in &commands {
            if !self.robot_ids.contains(&c.id) {
                self.robot_ids.push(c.id);
            }
        }
        self.newest = Some(Newest { commands, published_ns });
        let packet = self.packet_at(now_ns);
        // A frame with no vision origin (a world made before any camera was heard) has no latency.
        if packet.kind == SendKind::Fresh && origin_ns > 0 {
            self.counters.latency.record(now_ns.saturating_sub(origin_ns));
        }
        self.sent(&packet, now_ns);
        packet
    }

    /// The floor: when nothing was sent for a period, repeat the newest or send stops.
    pub fn on_tick(&mut self, now_ns: u64) -> Option<Packet> {
        if self.counters.ticks > 0 && now_ns < self.next_send_ns() {
            return None;
        }
        let mut packet = self.packet_at(now_ns);
        if packet.kind == SendKind::Fresh {
            packet.kind = SendKind::Repeat;
        }
        self.sent(&packet, now_ns);
        Some(packet)
    }

    /// The latest time the next packet must go out.
    pub fn next_send_ns(&self) -> u64 {
        self.counters.last_send_ns + self.period_ns
    }

    /// Stop commands for every robot this radio knows (sent on shutdown, too).
    pub fn stop_packet(&self) -> Packet {
        Packet {
            kind: SendKind::Stop,
            commands: self.robot_ids.iter().map(|&id| RobotCommand::stop(id)).collect(),
        }
    }

    fn packet_at(&self, now_ns: u64) -> Packet {
        match &self.newest {
            Some(n) if now_ns.saturating_sub(n.published_ns) <= self.timeout_ns => Packet {
                kind: SendKind::Fresh,
                commands: n.commands.clone(),
            },
            _ => self.stop_packet(),
        }
    }

    fn sent(&mut self, packet: &Packet, now_ns: u64) {
        let c = &mut self.counters;
        if c.ticks > 0 {
            c.max_gap_ns = c.max_gap_ns.max(now_ns.saturating_sub(c.last_send_ns));
        }
        c.ticks += 1;
        c.last_send_ns = now_ns;
        match packet.kind {
            SendKind::Fresh => c.fresh += 1,
            SendKind::Repeat => c.repeats += 1,
            SendKind::Stop => c.stops += 1,
        }
        if packet.kind == SendKind::Stop {
            if c.stopping_since_ns == 0 {
                c.stopping_since_ns = now_ns;
            }
        } else {
            c.stopping_since_ns = 0;
            // Checked independently of `packet_at`: the invariant is counted, not assumed.
            let age = self
                .newest
                .as_ref()
                .map_or(u64::MAX, |n| now_ns.saturating_sub(n.published_ns));
            if age > self.timeout_ns {
                c.stale_sent += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests;
