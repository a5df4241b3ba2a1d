//! Tracked detections (`TrackerWrapperPacket`), filtered by an external tracker.
//!
//! Unlike raw vision, positions here are **metres** and timestamps Unix seconds. `Vector2` and
//! `Vector3` are the tracker's own vectors (`x`=1, `y`=2, `z`=3, required floats).

use crate::known_opt;

/// Team colour (`Team`), also used by the simulation protocol's [`RobotId`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum Team {
    /// Colour not known.
    Unknown = 0,
    /// Yellow team.
    Yellow = 1,
    /// Blue team.
    Blue = 2,
}

/// What a tracker can detect (`Capability`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum Capability {
    /// Unknown capability.
    Unknown = 0,
    /// Tracks balls in the air.
    DetectFlyingBalls = 1,
    /// Tracks more than one ball.
    DetectMultipleBalls = 2,
    /// Reports kicks ([`KickedBall`]).
    DetectKickedBalls = 3,
}

/// A robot's identity: id and team colour (`RobotId`).
#[derive(Clone, PartialEq, Eq, Hash, prost::Message)]
pub struct RobotId {
    /// Robot number within its team.
    #[prost(uint32, optional, tag = "1")]
    pub id: Option<u32>,
    /// Raw [`Team`] value.
    #[prost(enumeration = "Team", optional, tag = "2")]
    pub team: Option<i32>,
}

impl RobotId {
    /// The team, `None` if unset or unknown to this crate.
    pub fn known_team(&self) -> Option<Team> {
        known_opt(self.team)
    }
}

/// A 2D vector, metres or m/s (`Vector2`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Vector2 {
    /// x component.
    #[prost(float, required, tag = "1")]
    pub x: f32,
    /// y component.
    #[prost(float, required, tag = "2")]
    pub y: f32,
}

/// A 3D vector, metres or m/s (`Vector3`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Vector3 {
    /// x component.
    #[prost(float, required, tag = "1")]
    pub x: f32,
    /// y component.
    #[prost(float, required, tag = "2")]
    pub y: f32,
    /// z component.
    #[prost(float, required, tag = "3")]
    pub z: f32,
}

/// Top-level tracker packet (`TrackerWrapperPacket`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct TrackerWrapperPacket {
    /// Unique id of this tracker instance.
    #[prost(string, required, tag = "1")]
    pub uuid: String,
    /// Human-readable tracker name.
    #[prost(string, optional, tag = "2")]
    pub source_name: Option<String>,
    /// The tracked state.
    #[prost(message, optional, tag = "3")]
    pub tracked_frame: Option<TrackedFrame>,
}

/// The tracked world at one instant (`TrackedFrame`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct TrackedFrame {
    /// Frame counter.
    #[prost(uint32, required, tag = "1")]
    pub frame_number: u32,
    /// Unix time, seconds.
    #[prost(double, required, tag = "2")]
    pub timestamp: f64,
    /// Tracked balls.
    #[prost(message, repeated, tag = "3")]
    pub balls: Vec<TrackedBall>,
    /// Tracked robots of both teams.
    #[prost(message, repeated, tag = "4")]
    pub robots: Vec<TrackedRobot>,
    /// The last kick, if any.
    #[prost(message, optional, tag = "5")]
    pub kicked_ball: Option<KickedBall>,
    /// Raw [`Capability`] values (proto2, not packed); prost's `capabilities()` yields known ones.
    #[prost(enumeration = "Capability", repeated, packed = "false", tag = "6")]
    pub capabilities: Vec<i32>,
}

/// A tracked ball (`TrackedBall`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct TrackedBall {
    /// Position, m.
    #[prost(message, required, tag = "1")]
    pub pos: Vector3,
    /// Velocity, m/s.
    #[prost(message, optional, tag = "2")]
    pub vel: Option<Vector3>,
    /// Visibility, 0..1.
    #[prost(float, optional, tag = "3")]
    pub visibility: Option<f32>,
}

/// A tracked robot (`TrackedRobot`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct TrackedRobot {
    /// Which robot.
    #[prost(message, required, tag = "1")]
    pub robot_id: RobotId,
    /// Position, m.
    #[prost(message, required, tag = "2")]
    pub pos: Vector2,
    /// Heading, rad.
    #[prost(float, required, tag = "3")]
    pub orientation: f32,
    /// Velocity, m/s.
    #[prost(message, optional, tag = "4")]
    pub vel: Option<Vector2>,
    /// Angular velocity, rad/s.
    #[prost(float, optional, tag = "5")]
    pub vel_angular: Option<f32>,
    /// Visibility, 0..1.
    #[prost(float, optional, tag = "6")]
    pub visibility: Option<f32>,
}

/// A detected kick (`KickedBall`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct KickedBall {
    /// Kick position, m.
    #[prost(message, required, tag = "1")]
    pub pos: Vector2,
    /// Initial velocity, m/s.
    #[prost(message, required, tag = "2")]
    pub vel: Vector3,
    /// Kick time, Unix seconds.
    #[prost(double, required, tag = "3")]
    pub start_timestamp: f64,
    /// Predicted stop time, Unix seconds.
    #[prost(double, optional, tag = "4")]
    pub stop_timestamp: Option<f64>,
    /// Predicted stop position, m.
    #[prost(message, optional, tag = "5")]
    pub stop_pos: Option<Vector2>,
    /// The kicker.
    #[prost(message, optional, tag = "6")]
    pub robot_id: Option<RobotId>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::{assert_wire, decode, Wire};

    fn v2(x: f32, y: f32) -> (Vector2, Wire) {
        (Vector2 { x, y }, Wire::new().float(1, x).float(2, y))
    }

    fn v3(x: f32, y: f32, z: f32) -> (Vector3, Wire) {
        (Vector3 { x, y, z }, Wire::new().float(1, x).float(2, y).float(3, z))
    }

    fn robot_id(id: u32, team: Team) -> (RobotId, Wire) {
        (
            RobotId {
                id: Some(id),
                team: Some(team as i32),
            },
            Wire::new().uint(1, id.into()).int(2, team as i64),
        )
    }

    #[test]
    fn vectors_and_robot_id() {
        let (v, w) = v2(1.5, -2.0);
        assert_wire(&v, w);
        let (v, w) = v3(1.5, -2.0, 0.25);
        assert_wire(&v, w);
        let (id, w) = robot_id(7, Team::Blue);
        assert_wire(&id, w);
        assert_eq!(id.known_team(), Some(Team::Blue));
        assert_wire(&RobotId::default(), Wire::new());
    }

    fn frame() -> (TrackedFrame, Wire) {
        let (ball_pos, ball_pos_w) = v3(1.0, 2.0, 0.1);
        let (ball_vel, ball_vel_w) = v3(3.0, 0.0, 1.0);
        let ball = TrackedBall {
            pos: ball_pos,
            vel: Some(ball_vel.clone()),
            visibility: Some(0.75),
        };
        let ball_w = Wire::new()
            .message(1, ball_pos_w)
            .message(2, ball_vel_w.clone())
            .float(3, 0.75);
        assert_wire(&ball, ball_w.clone());

        let (id, id_w) = robot_id(3, Team::Yellow);
        let (pos, pos_w) = v2(-1.0, 0.5);
        let (vel, vel_w) = v2(0.2, 0.3);
        let robot = TrackedRobot {
            robot_id: id.clone(),
            pos: pos.clone(),
            orientation: 3.0,
            vel: Some(vel),
            vel_angular: Some(-1.0),
            visibility: Some(1.0),
        };
        let robot_w = Wire::new()
            .message(1, id_w.clone())
            .message(2, pos_w.clone())
            .float(3, 3.0)
            .message(4, vel_w)
            .float(5, -1.0)
            .float(6, 1.0);
        assert_wire(&robot, robot_w.clone());

        let kick = KickedBall {
            pos: pos.clone(),
            vel: ball_vel,
            start_timestamp: 1_700_000_000.5,
            stop_timestamp: Some(1_700_000_002.0),
            stop_pos: Some(pos),
            robot_id: Some(id),
        };
        let kick_w = Wire::new()
            .message(1, pos_w.clone())
            .message(2, ball_vel_w)
            .double(3, 1_700_000_000.5)
            .double(4, 1_700_000_002.0)
            .message(5, pos_w)
            .message(6, id_w);
        assert_wire(&kick, kick_w.clone());

        let frame = TrackedFrame {
            frame_number: 99,
            timestamp: 1_700_000_001.0,
            balls: vec![ball],
            robots: vec![robot],
            kicked_ball: Some(kick),
            capabilities: vec![
                Capability::DetectFlyingBalls as i32,
                Capability::DetectKickedBalls as i32,
            ],
        };
        // Repeated enum in proto2 without [packed=true]: one key per element.
        let frame_w = Wire::new()
            .uint(1, 99)
            .double(2, 1_700_000_001.0)
            .message(3, ball_w)
            .message(4, robot_w)
            .message(5, kick_w)
            .int(6, 1)
            .int(6, 3);
        (frame, frame_w)
    }

    #[test]
    fn tracker_wrapper_matches_the_field_numbers() {
        let (frame, frame_w) = frame();
        assert_wire(&frame, frame_w.clone());
        let packet = TrackerWrapperPacket {
            uuid: "b7c1".into(),
            source_name: Some("autoref".into()),
            tracked_frame: Some(frame),
        };
        let w = Wire::new().string(1, "b7c1").string(2, "autoref").message(3, frame_w);
        assert_wire(&packet, w);
    }

    #[test]
    fn unknown_capabilities_and_teams_are_kept_raw() {
        let w = Wire::new()
            .uint(1, 1)
            .double(2, 0.0)
            .int(6, 2)
            .int(6, 17)
            .message(4, Wire::new().message(1, Wire::new().uint(1, 4).int(2, 9)))
            .unknown_fields();
        let frame: TrackedFrame = decode(w);
        assert_eq!(frame.capabilities, vec![2, 17]);
        let known: Vec<Capability> = frame.capabilities().collect();
        assert_eq!(known, vec![Capability::DetectMultipleBalls]);
        assert_eq!(frame.robots[0].robot_id.team, Some(9));
        assert_eq!(frame.robots[0].robot_id.known_team(), None);
    }

    #[test]
    fn packed_capabilities_are_accepted_too() {
        // A proto3-style (packed) writer must still be understood.
        let w = Wire::new().uint(1, 1).double(2, 0.0).packed_uints(6, &[1, 2]);
        let frame: TrackedFrame = decode(w);
        assert_eq!(frame.capabilities, vec![1, 2]);
    }
}
