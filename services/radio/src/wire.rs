//! Robot commands on the wire: the simulation protocol, grSim's legacy packet, and the compact
//! frame for real robots (`crate::frame`).

use domain::RobotCommand;
use prost::Message;
use proto::grsim::{GrSimCommands, GrSimPacket, GrSimRobotCommand};
use proto::sim::{robot_move_command, MoveLocalVelocity, RobotControl, RobotControlResponse, RobotMoveCommand};
use stack_config::{RadioBackend, RadioConfig};

use crate::frame;

/// The robots' limits that every command is clamped to.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    pub max_speed: f64,
    pub max_angular_speed: f64,
    pub max_kick_speed: f64,
}

impl From<&RadioConfig> for Limits {
    fn from(c: &RadioConfig) -> Limits {
        Limits {
            max_speed: c.max_speed,
            max_angular_speed: c.max_angular_speed,
            max_kick_speed: c.max_kick_speed,
        }
    }
}

/// `c` within the limits. A non-finite number (a bug upstream) becomes 0: standing still is
/// the one safe reading of it, and it must not reach the clamping arithmetic as NaN.
pub(crate) fn clamp(c: &RobotCommand, l: &Limits) -> RobotCommand {
    let c = &RobotCommand {
        id: c.id,
        forward: finite_or_zero(c.forward),
        left: finite_or_zero(c.left),
        angular: finite_or_zero(c.angular),
        kick_speed: finite_or_zero(c.kick_speed),
        chip_speed: finite_or_zero(c.chip_speed),
        dribbler: finite_or_zero(c.dribbler),
    };
    let speed = (c.forward * c.forward + c.left * c.left).sqrt();
    let scale = if speed > l.max_speed { l.max_speed / speed } else { 1.0 };
    RobotCommand {
        id: c.id,
        forward: c.forward * scale,
        left: c.left * scale,
        angular: c.angular.clamp(-l.max_angular_speed, l.max_angular_speed),
        kick_speed: c.kick_speed.clamp(0.0, l.max_kick_speed),
        chip_speed: c.chip_speed.clamp(0.0, l.max_kick_speed),
        dribbler: c.dribbler.clamp(0.0, 1.0),
    }
}

fn finite_or_zero(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

/// Maximum dribbler speed in the simulation protocol's unit (rpm).
const DRIBBLER_RPM: f64 = 1000.0;
/// Angle of a chip kick (degrees).
pub const CHIP_ANGLE_DEG: f32 = 45.0;

/// Turns each send into the configured backend's bytes. Holds the frame sequence number, which
/// counts every packet encoded (every backend counts, only the real-robot frame carries it).
#[derive(Debug, Clone)]
pub struct Encoder {
    pub backend: RadioBackend,
    pub limits: Limits,
    /// Our team colour, for grSim.
    pub yellow: bool,
    pub next_sequence: u16,
}

impl Encoder {
    pub fn new(config: &RadioConfig, yellow: bool) -> Encoder {
        Encoder {
            backend: config.backend,
            limits: config.into(),
            yellow,
            next_sequence: 0,
        }
    }

    /// The commands as `encode` sends them: within the limits.
    pub fn clamped(&self, commands: &[RobotCommand]) -> Vec<RobotCommand> {
        commands.iter().map(|c| clamp(c, &self.limits)).collect()
    }

    /// One send's bytes, clamped to the limits. `time_s` is the send time (grSim's timestamp).
    pub fn encode(&mut self, commands: &[RobotCommand], time_s: f64) -> Vec<u8> {
        let sequence = self.next_sequence;
        self.next_sequence = sequence.wrapping_add(1);
        match self.backend {
            RadioBackend::Simulation => encode_simulation(commands, &self.limits),
            RadioBackend::Grsim => encode_grsim(commands, &self.limits, self.yellow, time_s),
            RadioBackend::Bridge | RadioBackend::Serial => frame::encode_commands(commands, &self.limits, sequence),
        }
    }
}

/// The simulation protocol's `RobotControl`.
fn encode_simulation(commands: &[RobotCommand], limits: &Limits) -> Vec<u8> {
    let clamped = commands.iter().map(|c| clamp(c, limits));
    RobotControl {
        robot_commands: clamped
            .map(|c| {
                let chip = c.chip_speed > 0.0;
                proto::sim::RobotCommand {
                    id: c.id as u32,
                    move_command: Some(RobotMoveCommand {
                        command: Some(robot_move_command::Command::LocalVelocity(MoveLocalVelocity {
                            forward: c.forward as f32,
                            left: c.left as f32,
                            angular: c.angular as f32,
                        })),
                    }),
                    kick_speed: Some(if chip { c.chip_speed } else { c.kick_speed } as f32),
                    kick_angle: Some(if chip { CHIP_ANGLE_DEG } else { 0.0 }),
                    dribbler_speed: Some((c.dribbler * DRIBBLER_RPM) as f32),
                }
            })
            .collect(),
    }
    .encode_to_vec()
}

/// grSim's legacy `grSim_Packet`.
fn encode_grsim(commands: &[RobotCommand], limits: &Limits, yellow: bool, time_s: f64) -> Vec<u8> {
    let clamped = commands.iter().map(|c| clamp(c, limits));
    GrSimPacket {
        commands: Some(GrSimCommands {
            timestamp: time_s,
            isteamyellow: yellow,
            robot_commands: clamped
                .map(|c| {
                    let chip_z = c.chip_speed * std::f64::consts::FRAC_1_SQRT_2;
                    GrSimRobotCommand {
                        id: c.id as u32,
                        kickspeedx: if c.chip_speed > 0.0 { chip_z } else { c.kick_speed } as f32,
                        kickspeedz: if c.chip_speed > 0.0 { chip_z } else { 0.0 } as f32,
                        veltangent: c.forward as f32,
                        velnormal: c.left as f32,
                        velangular: c.angular as f32,
                        spinner: c.dribbler > 0.0,
                        wheelsspeed: false,
                        ..Default::default()
                    }
                })
                .collect(),
        }),
        replacement: None,
    }
    .encode_to_vec()
}

/// Robot feedback from a `RobotControlResponse`: (robot id, ball on the dribbler).
pub fn decode_feedback(bytes: &[u8]) -> Option<Vec<(u8, bool)>> {
    let response = RobotControlResponse::decode(bytes).ok()?;
    Some(
        response
            .feedback
            .iter()
            .filter(|f| f.id < 16)
            .map(|f| (f.id as u8, f.dribbler_ball_contact.unwrap_or(false)))
            .collect(),
    )
}
