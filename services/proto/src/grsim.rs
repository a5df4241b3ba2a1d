//! grSim's legacy command protocol (`grSim_Packet`, UDP port 20011) and its robot status reply.
//!
//! Units: metres, m/s, rad/s, except [`GrSimRobotReplacement::dir`] which is **degrees**.

/// Top-level command packet (`grSim_Packet`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct GrSimPacket {
    /// Robot commands for one team.
    #[prost(message, optional, tag = "1")]
    pub commands: Option<GrSimCommands>,
    /// Teleport the ball and robots.
    #[prost(message, optional, tag = "2")]
    pub replacement: Option<GrSimReplacement>,
}

/// One team's robot commands (`grSim_Commands`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct GrSimCommands {
    /// Sender's time, seconds.
    #[prost(double, required, tag = "1")]
    pub timestamp: f64,
    /// `true` for the yellow team, `false` for blue.
    #[prost(bool, required, tag = "2")]
    pub isteamyellow: bool,
    /// One command per robot.
    #[prost(message, repeated, tag = "3")]
    pub robot_commands: Vec<GrSimRobotCommand>,
}

/// One robot's command (`grSim_Robot_Command`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct GrSimRobotCommand {
    /// Robot id.
    #[prost(uint32, required, tag = "1")]
    pub id: u32,
    /// Kick speed along the ground, m/s.
    #[prost(float, required, tag = "2")]
    pub kickspeedx: f32,
    /// Kick speed upwards (chip), m/s.
    #[prost(float, required, tag = "3")]
    pub kickspeedz: f32,
    /// Forward velocity, m/s.
    #[prost(float, required, tag = "4")]
    pub veltangent: f32,
    /// Leftward velocity, m/s.
    #[prost(float, required, tag = "5")]
    pub velnormal: f32,
    /// Angular velocity, rad/s.
    #[prost(float, required, tag = "6")]
    pub velangular: f32,
    /// Dribbler on.
    #[prost(bool, required, tag = "7")]
    pub spinner: bool,
    /// Use `wheel1..4` instead of the body velocities.
    #[prost(bool, required, tag = "8")]
    pub wheelsspeed: bool,
    /// Wheel 1 speed.
    #[prost(float, optional, tag = "9")]
    pub wheel1: Option<f32>,
    /// Wheel 2 speed.
    #[prost(float, optional, tag = "10")]
    pub wheel2: Option<f32>,
    /// Wheel 3 speed.
    #[prost(float, optional, tag = "11")]
    pub wheel3: Option<f32>,
    /// Wheel 4 speed.
    #[prost(float, optional, tag = "12")]
    pub wheel4: Option<f32>,
}

/// Teleport request (`grSim_Replacement`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct GrSimReplacement {
    /// New ball state.
    #[prost(message, optional, tag = "1")]
    pub ball: Option<GrSimBallReplacement>,
    /// New robot poses.
    #[prost(message, repeated, tag = "2")]
    pub robots: Vec<GrSimRobotReplacement>,
}

/// Ball teleport (`grSim_BallReplacement`); unset fields keep their value.
#[derive(Clone, PartialEq, prost::Message)]
pub struct GrSimBallReplacement {
    /// Position x, m.
    #[prost(double, optional, tag = "1")]
    pub x: Option<f64>,
    /// Position y, m.
    #[prost(double, optional, tag = "2")]
    pub y: Option<f64>,
    /// Velocity x, m/s.
    #[prost(double, optional, tag = "3")]
    pub vx: Option<f64>,
    /// Velocity y, m/s.
    #[prost(double, optional, tag = "4")]
    pub vy: Option<f64>,
}

/// Robot teleport (`grSim_RobotReplacement`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct GrSimRobotReplacement {
    /// Position x, m.
    #[prost(double, required, tag = "1")]
    pub x: f64,
    /// Position y, m.
    #[prost(double, required, tag = "2")]
    pub y: f64,
    /// Heading, **degrees**.
    #[prost(double, required, tag = "3")]
    pub dir: f64,
    /// Robot id.
    #[prost(uint32, required, tag = "4")]
    pub id: u32,
    /// `true` for a yellow robot.
    #[prost(bool, required, tag = "5")]
    pub yellowteam: bool,
    /// Put the robot on (`true`) or off (`false`) the field.
    #[prost(bool, optional, tag = "6")]
    pub turnon: Option<bool>,
}

/// Status of all robots of one team (`Robots_Status`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct RobotsStatus {
    /// One entry per robot.
    #[prost(message, repeated, tag = "1")]
    pub robots_status: Vec<RobotStatus>,
}

/// One robot's status (`Robot_Status`).
#[derive(Clone, PartialEq, Eq, Hash, prost::Message)]
pub struct RobotStatus {
    /// Robot id.
    #[prost(int32, required, tag = "1")]
    pub robot_id: i32,
    /// The ball breaks the infrared barrier (ball at the kicker).
    #[prost(bool, required, tag = "2")]
    pub infrared: bool,
    /// A flat kick was executed.
    #[prost(bool, required, tag = "3")]
    pub flat_kick: bool,
    /// A chip kick was executed.
    #[prost(bool, required, tag = "4")]
    pub chip_kick: bool,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::{assert_wire, decode, Wire};

    fn robot_command() -> (GrSimRobotCommand, Wire) {
        let cmd = GrSimRobotCommand {
            id: 4,
            kickspeedx: 3.5,
            kickspeedz: 0.0,
            veltangent: 1.0,
            velnormal: -0.5,
            velangular: 2.0,
            spinner: true,
            wheelsspeed: false,
            wheel1: Some(1.0),
            wheel2: Some(2.0),
            wheel3: Some(3.0),
            wheel4: Some(4.0),
        };
        let w = Wire::new()
            .uint(1, 4)
            .float(2, 3.5)
            .float(3, 0.0)
            .float(4, 1.0)
            .float(5, -0.5)
            .float(6, 2.0)
            .bool(7, true)
            .bool(8, false)
            .float(9, 1.0)
            .float(10, 2.0)
            .float(11, 3.0)
            .float(12, 4.0);
        (cmd, w)
    }

    #[test]
    fn commands_match_the_field_numbers() {
        let (cmd, cmd_w) = robot_command();
        assert_wire(&cmd, cmd_w.clone());
        let commands = GrSimCommands {
            timestamp: 12.25,
            isteamyellow: true,
            robot_commands: vec![cmd.clone(), cmd],
        };
        let commands_w = Wire::new()
            .double(1, 12.25)
            .bool(2, true)
            .message(3, cmd_w.clone())
            .message(3, cmd_w);
        assert_wire(&commands, commands_w.clone());

        let ball = GrSimBallReplacement {
            x: Some(0.5),
            y: Some(-0.25),
            vx: Some(1.0),
            vy: None,
        };
        let ball_w = Wire::new().double(1, 0.5).double(2, -0.25).double(3, 1.0);
        assert_wire(&ball, ball_w.clone());
        let robot = GrSimRobotReplacement {
            x: -1.0,
            y: 2.0,
            dir: 90.0,
            id: 3,
            yellowteam: false,
            turnon: Some(true),
        };
        let robot_w = Wire::new()
            .double(1, -1.0)
            .double(2, 2.0)
            .double(3, 90.0)
            .uint(4, 3)
            .bool(5, false)
            .bool(6, true);
        assert_wire(&robot, robot_w.clone());
        let replacement = GrSimReplacement {
            ball: Some(ball),
            robots: vec![robot],
        };
        let replacement_w = Wire::new().message(1, ball_w).message(2, robot_w);
        assert_wire(&replacement, replacement_w.clone());

        let packet = GrSimPacket {
            commands: Some(commands),
            replacement: Some(replacement),
        };
        assert_wire(&packet, Wire::new().message(1, commands_w).message(2, replacement_w));
    }

    #[test]
    fn robots_status_matches_the_field_numbers() {
        let status = RobotsStatus {
            robots_status: vec![
                RobotStatus {
                    robot_id: 0,
                    infrared: true,
                    flat_kick: false,
                    chip_kick: false,
                },
                RobotStatus {
                    robot_id: 10,
                    infrared: false,
                    flat_kick: true,
                    chip_kick: true,
                },
            ],
        };
        let w = Wire::new()
            .message(1, Wire::new().int(1, 0).bool(2, true).bool(3, false).bool(4, false))
            .message(1, Wire::new().int(1, 10).bool(2, false).bool(3, true).bool(4, true));
        assert_wire(&status, w);
    }

    #[test]
    fn unknown_fields_are_skipped() {
        let (cmd, cmd_w) = robot_command();
        let w = Wire::new()
            .message(
                1,
                Wire::new()
                    .double(1, 1.0)
                    .bool(2, false)
                    .message(3, cmd_w.unknown_fields()),
            )
            .unknown_fields();
        let packet: GrSimPacket = decode(w);
        assert_eq!(packet.commands.unwrap().robot_commands, vec![cmd]);
        assert_eq!(packet.replacement, None);
    }
}
