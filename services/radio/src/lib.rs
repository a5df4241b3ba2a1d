//! Radio's logic: when to send what to the robots, and how it looks on the wire.
//!
//! **Architecture Invariant:** radio never sends a command older than the command timeout,
//! counting its age from the vision packet it descends from. A new command frame is sent the
//! moment it arrives; when none came for a period and a margin, the newest is repeated at the
//! floor rate while it is fresh, and stop commands are sent once it is stale. [`Radio`] decides;
//! [`Audit`] counts what went out, independently of the decision.

/// The process adapter: iceoryx2, sockets and the stage loop around this library's logic.
pub mod process;

pub mod command_log;
pub mod frame;
mod wire;

pub use wire::{decode_feedback, Encoder, Limits, CHIP_ANGLE_DEG};

use domain::RobotCommand;
use ipc_types::RadioCounters;
use stack_config::RadioConfig;

/// A command frame as radio received it from motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Received {
    /// The frame's sequence number (its publisher's count).
    pub seq: u64,
    /// Receive time of the vision packet the frame descends from (ns; 0: none, e.g. a world
    /// made before any camera was heard): a command is as old as the picture behind it.
    pub origin_ns: u64,
    pub commands: Vec<RobotCommand>,
}

impl Received {
    fn age_ns(&self, now_ns: u64) -> u64 {
        match self.origin_ns {
            0 => u64::MAX,
            origin => now_ns.saturating_sub(origin),
        }
    }
}

/// What one send carries and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Packet {
    pub kind: SendKind,
    pub commands: Vec<RobotCommand>,
    /// The sequence number of the command frame the commands are from (none for stops).
    pub from: Option<u64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SendKind {
    Fresh,
    Repeat,
    Stop,
}

/// Radio's decision: what to send when. It knows nothing of the counters.
pub struct Radio {
    period_ns: u64,
    margin_ns: u64,
    timeout_ns: u64,
    /// Robots that get stop commands even if no command named them yet.
    robot_ids: Vec<u8>,
    newest: Option<Received>,
    /// Time and kind of the last packet handed out.
    last: Option<(u64, SendKind)>,
}

impl Radio {
    pub fn new(config: &RadioConfig) -> Radio {
        Radio {
            period_ns: (1e9 / config.rate_hz) as u64,
            margin_ns: (config.repeat_margin_ms * 1e6) as u64,
            timeout_ns: (config.command_timeout_ms * 1e6) as u64,
            robot_ids: config.robot_ids.clone(),
            newest: None,
            last: None,
        }
    }

    /// A new command frame: sent at once, or stops if it is already too old.
    pub fn on_commands(&mut self, frame: Received, now_ns: u64) -> Packet {
        for c in &frame.commands {
            if !self.robot_ids.contains(&c.id) {
                self.robot_ids.push(c.id);
            }
        }
        self.newest = Some(frame);
        self.packet_at(now_ns, SendKind::Fresh)
    }

    /// The floor: when nothing new came for a period (and a margin, after a new command), the
    /// newest command again while it is fresh, else stops.
    pub fn on_tick(&mut self, now_ns: u64) -> Option<Packet> {
        if now_ns < self.next_send_ns() {
            return None;
        }
        Some(self.packet_at(now_ns, SendKind::Repeat))
    }

    /// When the floor sends next if no new command comes first.
    pub fn next_send_ns(&self) -> u64 {
        match self.last {
            None => 0,
            // New commands keep their own rhythm: repeat only once one is clearly overdue.
            Some((at, SendKind::Fresh)) => at + self.period_ns + self.margin_ns,
            Some((at, _)) => at + self.period_ns,
        }
    }

    /// Stop commands for every robot this radio knows (sent on shutdown, too).
    pub fn stop_packet(&self) -> Packet {
        Packet {
            kind: SendKind::Stop,
            commands: self.robot_ids.iter().map(|&id| RobotCommand::stop(id)).collect(),
            from: None,
        }
    }

    fn packet_at(&mut self, now_ns: u64, kind: SendKind) -> Packet {
        let packet = match &self.newest {
            Some(n) if n.age_ns(now_ns) <= self.timeout_ns => Packet {
                kind,
                commands: n.commands.clone(),
                from: Some(n.seq),
            },
            _ => self.stop_packet(),
        };
        self.last = Some((now_ns, packet.kind));
        packet
    }
}

/// Frames remembered by the audit: a packet names one of the newest few.
const AUDITED_FRAMES: usize = 8;

/// Radio's counters, kept from what actually went out, apart from the decision: a packet that
/// moves a robot is stale unless it carries exactly the commands of a frame radio received
/// whose vision origin is within the timeout. A wrong decision shows up here.
#[derive(Debug, Clone)]
pub struct Audit {
    timeout_ns: u64,
    received: std::collections::VecDeque<Received>,
    pub counters: RadioCounters,
}

impl Audit {
    pub fn new(config: &RadioConfig) -> Audit {
        Audit {
            timeout_ns: (config.command_timeout_ms * 1e6) as u64,
            received: std::collections::VecDeque::with_capacity(AUDITED_FRAMES),
            counters: RadioCounters::default(),
        }
    }

    /// A command frame as it arrived, before any decision about it.
    pub fn received(&mut self, frame: &Received) {
        if self.received.len() == AUDITED_FRAMES {
            self.received.pop_front();
        }
        self.received.push_back(frame.clone());
    }

    /// A packet that went out at `now_ns`.
    pub fn sent(&mut self, packet: &Packet, now_ns: u64) {
        let c = &mut self.counters;
        if c.ticks > 0 {
            c.max_gap_ns = c.max_gap_ns.max(now_ns.saturating_sub(c.last_send_ns));
        }
        c.ticks += 1;
        c.last_send_ns = now_ns;
        let source = packet
            .from
            .and_then(|seq| self.received.iter().rev().find(|f| f.seq == seq))
            .filter(|f| f.commands == packet.commands);
        let age_ns = source.map(|f| f.age_ns(now_ns));
        // Stops may go out any time; anything that moves a robot must be a received frame's
        // commands, younger than the timeout.
        let moves = packet.commands.iter().any(|cmd| !cmd.is_stop());
        if moves && age_ns.is_none_or(|age| age > self.timeout_ns) {
            c.stale_sent += 1;
        }
        match packet.kind {
            SendKind::Fresh => {
                c.fresh += 1;
                if let Some(age) = age_ns.filter(|&a| a != u64::MAX) {
                    c.latency.record(age);
                }
            }
            SendKind::Repeat => c.repeats += 1,
            SendKind::Stop => c.stops += 1,
        }
        if packet.kind == SendKind::Stop {
            if c.stopping_since_ns == 0 {
                c.stopping_since_ns = now_ns;
            }
        } else {
            c.stopping_since_ns = 0;
        }
    }
}

#[cfg(test)]
mod tests;
