//! The simulation protocol (ER-Force simulator, grSim): robot control, simulator control and
//! lockstep stepping.
//!
//! Units: metres, m/s, rad/s; `kick_angle` is degrees, `dribbler_speed` rpm. The robot identity
//! type is shared with the tracker protocol ([`RobotId`], [`Team`]): same wire format.

pub use crate::tracked::{RobotId, Team};
use crate::vision::SslDetectionFrame;

/// Commands for the robots of one team (`RobotControl`), sent to port 10301/10302.
#[derive(Clone, PartialEq, prost::Message)]
pub struct RobotControl {
    /// One command per robot.
    #[prost(message, repeated, tag = "1")]
    pub robot_commands: Vec<RobotCommand>,
}

/// One robot's command (`RobotCommand`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct RobotCommand {
    /// Robot id.
    #[prost(uint32, required, tag = "1")]
    pub id: u32,
    /// How to move.
    #[prost(message, optional, tag = "2")]
    pub move_command: Option<RobotMoveCommand>,
    /// Kick speed, m/s (0 or unset: no kick).
    #[prost(float, optional, tag = "3")]
    pub kick_speed: Option<f32>,
    /// Kick angle, degrees; unset or 0 is a flat kick.
    #[prost(float, optional, tag = "4")]
    pub kick_angle: Option<f32>,
    /// Dribbler speed, rpm.
    #[prost(float, optional, tag = "5")]
    pub dribbler_speed: Option<f32>,
}

/// A movement command, one of three forms (`RobotMoveCommand`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct RobotMoveCommand {
    /// The chosen form (`oneof command`).
    #[prost(oneof = "robot_move_command::Command", tags = "1, 2, 3")]
    pub command: Option<robot_move_command::Command>,
}

/// The `oneof` inside [`RobotMoveCommand`].
pub mod robot_move_command {
    /// The movement forms of [`super::RobotMoveCommand`] (`oneof command`).
    #[derive(Clone, PartialEq, prost::Oneof)]
    pub enum Command {
        /// Per-wheel velocities.
        #[prost(message, tag = "1")]
        WheelVelocity(super::MoveWheelVelocity),
        /// Velocity in the robot's frame.
        #[prost(message, tag = "2")]
        LocalVelocity(super::MoveLocalVelocity),
        /// Velocity in the field frame.
        #[prost(message, tag = "3")]
        GlobalVelocity(super::MoveGlobalVelocity),
    }
}

/// Wheel velocities, m/s (`MoveWheelVelocity`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct MoveWheelVelocity {
    /// Front right wheel.
    #[prost(float, required, tag = "1")]
    pub front_right: f32,
    /// Back right wheel.
    #[prost(float, required, tag = "2")]
    pub back_right: f32,
    /// Back left wheel.
    #[prost(float, required, tag = "3")]
    pub back_left: f32,
    /// Front left wheel.
    #[prost(float, required, tag = "4")]
    pub front_left: f32,
}

/// Velocity in the robot's frame (`MoveLocalVelocity`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct MoveLocalVelocity {
    /// Forward, m/s.
    #[prost(float, required, tag = "1")]
    pub forward: f32,
    /// Left, m/s.
    #[prost(float, required, tag = "2")]
    pub left: f32,
    /// Counter-clockwise, rad/s.
    #[prost(float, required, tag = "3")]
    pub angular: f32,
}

/// Velocity in the field frame (`MoveGlobalVelocity`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct MoveGlobalVelocity {
    /// x, m/s.
    #[prost(float, required, tag = "1")]
    pub x: f32,
    /// y, m/s.
    #[prost(float, required, tag = "2")]
    pub y: f32,
    /// Counter-clockwise, rad/s.
    #[prost(float, required, tag = "3")]
    pub angular: f32,
}

/// Reply to [`RobotControl`] (`RobotControlResponse`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct RobotControlResponse {
    /// Problems with the commands.
    #[prost(message, repeated, tag = "1")]
    pub errors: Vec<SimulatorError>,
    /// Per-robot feedback.
    #[prost(message, repeated, tag = "2")]
    pub feedback: Vec<RobotFeedback>,
}

/// One robot's feedback (`RobotFeedback`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct RobotFeedback {
    /// Robot id.
    #[prost(uint32, required, tag = "1")]
    pub id: u32,
    /// The ball touches the dribbler.
    #[prost(bool, optional, tag = "2")]
    pub dribbler_ball_contact: Option<bool>,
    /// Simulator-specific data.
    #[prost(message, optional, tag = "3")]
    pub custom: Option<Any>,
}

/// `google.protobuf.Any`: a serialized message and its type URL.
#[derive(Clone, PartialEq, Eq, Hash, prost::Message)]
pub struct Any {
    /// Type URL, e.g. `type.googleapis.com/package.Message`.
    #[prost(string, tag = "1")]
    pub type_url: String,
    /// The serialized message.
    #[prost(bytes = "vec", tag = "2")]
    pub value: Vec<u8>,
}

/// An error reported by the simulator (`SimulatorError`).
#[derive(Clone, PartialEq, Eq, Hash, prost::Message)]
pub struct SimulatorError {
    /// Machine-readable code.
    #[prost(string, optional, tag = "1")]
    pub code: Option<String>,
    /// Human-readable message.
    #[prost(string, optional, tag = "2")]
    pub message: Option<String>,
}

/// Simulator control packet (`SimulatorCommand`), sent to port 10300.
#[derive(Clone, PartialEq, prost::Message)]
pub struct SimulatorCommand {
    /// Teleports and speed.
    #[prost(message, optional, tag = "1")]
    pub control: Option<SimulatorControl>,
    /// Configuration (opaque here).
    #[prost(message, optional, tag = "2")]
    pub config: Option<SimulatorConfig>,
}

/// Teleports and simulation speed (`SimulatorControl`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct SimulatorControl {
    /// Move the ball.
    #[prost(message, optional, tag = "1")]
    pub teleport_ball: Option<TeleportBall>,
    /// Move robots.
    #[prost(message, repeated, tag = "2")]
    pub teleport_robot: Vec<TeleportRobot>,
    /// Speed factor (1 = real time).
    #[prost(float, optional, tag = "3")]
    pub simulation_speed: Option<f32>,
}

/// Simulator configuration (`SimulatorConfig`); fields are not modelled and skipped on decode.
#[derive(Clone, PartialEq, Eq, Hash, prost::Message)]
pub struct SimulatorConfig {}

/// Ball teleport (`TeleportBall`); unset fields keep their value.
#[derive(Clone, PartialEq, prost::Message)]
pub struct TeleportBall {
    /// Position x, m.
    #[prost(float, optional, tag = "1")]
    pub x: Option<f32>,
    /// Position y, m.
    #[prost(float, optional, tag = "2")]
    pub y: Option<f32>,
    /// Height, m.
    #[prost(float, optional, tag = "3")]
    pub z: Option<f32>,
    /// Velocity x, m/s.
    #[prost(float, optional, tag = "4")]
    pub vx: Option<f32>,
    /// Velocity y, m/s.
    #[prost(float, optional, tag = "5")]
    pub vy: Option<f32>,
    /// Velocity z, m/s.
    #[prost(float, optional, tag = "6")]
    pub vz: Option<f32>,
    /// Move robots out of the way if needed.
    #[prost(bool, optional, tag = "7")]
    pub teleport_safely: Option<bool>,
    /// The ball rolls (no slide phase).
    #[prost(bool, optional, tag = "8")]
    pub roll: Option<bool>,
    /// Move by applying force instead of teleporting.
    #[prost(bool, optional, tag = "9")]
    pub by_force: Option<bool>,
}

/// Robot teleport (`TeleportRobot`); unset fields keep their value.
#[derive(Clone, PartialEq, prost::Message)]
pub struct TeleportRobot {
    /// Which robot.
    #[prost(message, required, tag = "1")]
    pub id: RobotId,
    /// Position x, m.
    #[prost(float, optional, tag = "2")]
    pub x: Option<f32>,
    /// Position y, m.
    #[prost(float, optional, tag = "3")]
    pub y: Option<f32>,
    /// Heading, rad.
    #[prost(float, optional, tag = "4")]
    pub orientation: Option<f32>,
    /// Velocity x, m/s.
    #[prost(float, optional, tag = "5")]
    pub v_x: Option<f32>,
    /// Velocity y, m/s.
    #[prost(float, optional, tag = "6")]
    pub v_y: Option<f32>,
    /// Angular velocity, rad/s.
    #[prost(float, optional, tag = "7")]
    pub v_angular: Option<f32>,
    /// Put the robot on (`true`) or off (`false`) the field.
    #[prost(bool, optional, tag = "8")]
    pub present: Option<bool>,
    /// Move by applying force instead of teleporting.
    #[prost(bool, optional, tag = "9")]
    pub by_force: Option<bool>,
}

/// Reply to [`SimulatorCommand`] (`SimulatorResponse`).
#[derive(Clone, PartialEq, Eq, Hash, prost::Message)]
pub struct SimulatorResponse {
    /// Problems; empty on success.
    #[prost(message, repeated, tag = "1")]
    pub errors: Vec<SimulatorError>,
}

/// Lockstep request: apply commands, then advance by `sim_step` (`SimulationSyncRequest`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct SimulationSyncRequest {
    /// Step length, s.
    #[prost(float, optional, tag = "1")]
    pub sim_step: Option<f32>,
    /// Simulator control to apply.
    #[prost(message, optional, tag = "2")]
    pub simulator_command: Option<SimulatorCommand>,
    /// Robot commands to apply.
    #[prost(message, optional, tag = "3")]
    pub robot_control: Option<RobotControl>,
}

/// Lockstep reply (`SimulationSyncResponse`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct SimulationSyncResponse {
    /// Vision frames produced during the step.
    #[prost(message, repeated, tag = "1")]
    pub detection: Vec<SslDetectionFrame>,
    /// Reply to the robot commands.
    #[prost(message, optional, tag = "2")]
    pub robot_control_response: Option<RobotControlResponse>,
}

#[cfg(test)]
mod tests {
    use super::robot_move_command::Command;
    use super::*;
    use crate::wire::{assert_wire, decode, Wire};

    fn robot_control() -> (RobotControl, Wire) {
        let wheel = RobotCommand {
            id: 1,
            move_command: Some(RobotMoveCommand {
                command: Some(Command::WheelVelocity(MoveWheelVelocity {
                    front_right: 1.0,
                    back_right: 2.0,
                    back_left: 3.0,
                    front_left: 4.0,
                })),
            }),
            kick_speed: Some(6.5),
            kick_angle: Some(45.0),
            dribbler_speed: Some(1000.0),
        };
        let wheel_w = Wire::new()
            .uint(1, 1)
            .message(
                2,
                Wire::new().message(1, Wire::new().float(1, 1.0).float(2, 2.0).float(3, 3.0).float(4, 4.0)),
            )
            .float(3, 6.5)
            .float(4, 45.0)
            .float(5, 1000.0);
        let local = RobotCommand {
            id: 2,
            move_command: Some(RobotMoveCommand {
                command: Some(Command::LocalVelocity(MoveLocalVelocity {
                    forward: 1.5,
                    left: -0.5,
                    angular: 3.0,
                })),
            }),
            kick_speed: None,
            kick_angle: None,
            dribbler_speed: None,
        };
        let local_w = Wire::new().uint(1, 2).message(
            2,
            Wire::new().message(2, Wire::new().float(1, 1.5).float(2, -0.5).float(3, 3.0)),
        );
        let global = RobotCommand {
            id: 3,
            move_command: Some(RobotMoveCommand {
                command: Some(Command::GlobalVelocity(MoveGlobalVelocity {
                    x: 0.25,
                    y: 0.5,
                    angular: -1.0,
                })),
            }),
            kick_speed: Some(0.0),
            kick_angle: None,
            dribbler_speed: None,
        };
        let global_w = Wire::new()
            .uint(1, 3)
            .message(
                2,
                Wire::new().message(3, Wire::new().float(1, 0.25).float(2, 0.5).float(3, -1.0)),
            )
            .float(3, 0.0);
        let control = RobotControl {
            robot_commands: vec![wheel, local, global],
        };
        let w = Wire::new().message(1, wheel_w).message(1, local_w).message(1, global_w);
        (control, w)
    }

    #[test]
    fn robot_control_with_each_move_form() {
        let (control, w) = robot_control();
        assert_wire(&control, w);
        assert_wire(&RobotMoveCommand { command: None }, Wire::new());
    }

    #[test]
    fn last_oneof_member_on_the_wire_wins() {
        // protobuf semantics: a later oneof member replaces an earlier one.
        let w = Wire::new()
            .message(1, Wire::new().float(1, 9.0))
            .message(3, Wire::new().float(1, 1.0).float(2, 2.0).float(3, 3.0));
        let cmd: RobotMoveCommand = decode(w);
        assert_eq!(
            cmd.command,
            Some(Command::GlobalVelocity(MoveGlobalVelocity {
                x: 1.0,
                y: 2.0,
                angular: 3.0
            }))
        );
    }

    fn response() -> (RobotControlResponse, Wire) {
        let resp = RobotControlResponse {
            errors: vec![SimulatorError {
                code: Some("BAD_ID".into()),
                message: Some("robot 12 unknown".into()),
            }],
            feedback: vec![RobotFeedback {
                id: 4,
                dribbler_ball_contact: Some(true),
                custom: Some(Any {
                    type_url: "type.googleapis.com/x.Y".into(),
                    value: vec![8, 1],
                }),
            }],
        };
        let w = Wire::new()
            .message(1, Wire::new().string(1, "BAD_ID").string(2, "robot 12 unknown"))
            .message(
                2,
                Wire::new()
                    .uint(1, 4)
                    .bool(2, true)
                    .message(3, Wire::new().string(1, "type.googleapis.com/x.Y").bytes(2, &[8, 1])),
            );
        (resp, w)
    }

    #[test]
    fn robot_control_response_and_any() {
        let (resp, w) = response();
        assert_wire(&resp, w);
        // proto3 Any: empty strings/bytes are not on the wire.
        assert_wire(&Any::default(), Wire::new());
    }

    fn simulator_command() -> (SimulatorCommand, Wire) {
        let cmd = SimulatorCommand {
            control: Some(SimulatorControl {
                teleport_ball: Some(TeleportBall {
                    x: Some(1.0),
                    y: Some(2.0),
                    z: Some(0.0),
                    vx: Some(-1.0),
                    vy: Some(0.5),
                    vz: Some(0.0),
                    teleport_safely: Some(true),
                    roll: Some(false),
                    by_force: Some(false),
                }),
                teleport_robot: vec![TeleportRobot {
                    id: RobotId {
                        id: Some(5),
                        team: Some(Team::Yellow as i32),
                    },
                    x: Some(-2.0),
                    y: Some(1.0),
                    orientation: Some(3.0),
                    v_x: Some(0.0),
                    v_y: Some(0.25),
                    v_angular: Some(1.0),
                    present: Some(true),
                    by_force: Some(false),
                }],
                simulation_speed: Some(2.0),
            }),
            config: Some(SimulatorConfig {}),
        };
        let w = Wire::new()
            .message(
                1,
                Wire::new()
                    .message(
                        1,
                        Wire::new()
                            .float(1, 1.0)
                            .float(2, 2.0)
                            .float(3, 0.0)
                            .float(4, -1.0)
                            .float(5, 0.5)
                            .float(6, 0.0)
                            .bool(7, true)
                            .bool(8, false)
                            .bool(9, false),
                    )
                    .message(
                        2,
                        Wire::new()
                            .message(1, Wire::new().uint(1, 5).int(2, 1))
                            .float(2, -2.0)
                            .float(3, 1.0)
                            .float(4, 3.0)
                            .float(5, 0.0)
                            .float(6, 0.25)
                            .float(7, 1.0)
                            .bool(8, true)
                            .bool(9, false),
                    )
                    .float(3, 2.0),
            )
            .message(2, Wire::new());
        (cmd, w)
    }

    #[test]
    fn simulator_command_and_response() {
        let (cmd, w) = simulator_command();
        assert_wire(&cmd, w);
        let resp = SimulatorResponse {
            errors: vec![SimulatorError {
                code: None,
                message: Some("no".into()),
            }],
        };
        assert_wire(&resp, Wire::new().message(1, Wire::new().string(2, "no")));
        assert_wire(&SimulatorResponse::default(), Wire::new());
    }

    #[test]
    fn simulator_config_skips_its_contents() {
        // Real configs carry geometry and robot specs; we only need them not to break decoding.
        let w = Wire::new().message(
            2,
            Wire::new()
                .message(1, Wire::new().int(1, 9000))
                .uint(4, 1)
                .unknown_fields(),
        );
        let cmd: SimulatorCommand = decode(w);
        assert_eq!(cmd.config, Some(SimulatorConfig {}));
        assert_eq!(cmd.control, None);
    }

    #[test]
    fn sync_request_and_response() {
        let (cmd, cmd_w) = simulator_command();
        let (control, control_w) = robot_control();
        let req = SimulationSyncRequest {
            sim_step: Some(0.01),
            simulator_command: Some(cmd),
            robot_control: Some(control),
        };
        let req_w = Wire::new().float(1, 0.01).message(2, cmd_w).message(3, control_w);
        assert_wire(&req, req_w);

        let (resp, resp_w) = response();
        let frame = SslDetectionFrame {
            frame_number: 1,
            t_capture: 0.5,
            t_sent: 0.5,
            camera_id: 0,
            balls: vec![],
            robots_yellow: vec![],
            robots_blue: vec![],
            t_capture_camera: None,
        };
        let frame_w = Wire::new().uint(1, 1).double(2, 0.5).double(3, 0.5).uint(4, 0);
        let sync = SimulationSyncResponse {
            detection: vec![frame.clone(), frame],
            robot_control_response: Some(resp),
        };
        let sync_w = Wire::new()
            .message(1, frame_w.clone())
            .message(1, frame_w)
            .message(2, resp_w);
        assert_wire(&sync, sync_w);
    }

    #[test]
    fn robot_control_with_unknown_fields_and_move_forms() {
        // Field 4 in RobotMoveCommand could be a future move form: it is skipped.
        let w = Wire::new()
            .message(
                1,
                Wire::new()
                    .uint(1, 8)
                    .message(2, Wire::new().message(4, Wire::new().float(1, 1.0)))
                    .unknown_fields(),
            )
            .unknown_fields();
        let control: RobotControl = decode(w);
        assert_eq!(control.robot_commands.len(), 1);
        assert_eq!(control.robot_commands[0].id, 8);
        assert_eq!(
            control.robot_commands[0].move_command,
            Some(RobotMoveCommand { command: None })
        );
    }
}
