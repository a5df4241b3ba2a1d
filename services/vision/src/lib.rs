//! The vision stage's logic: SSL-Vision and referee packets in, domain values out. Pure apart
//! from [`net::open_socket`], which the process in `main.rs` uses to open its sockets; the
//! process owns them and the IPC.
//!
//! **Architecture Invariant:** network input never panics this stage and never poisons the
//! state: a malformed, truncated, oversized or non-finite packet is rejected and counted.

use domain::ball::BallModel;
use domain::vision::{BallDetection, CameraDetections, RobotDetection};
use domain::{Field, GameState, RefereeCommand, Vec2};
use ipc_types::MAX_ROBOTS;
use prost::Message;

pub mod net;
/// The process adapter: iceoryx2, sockets and the stage loop around this library's logic.
pub mod process;

/// Positions further than this from the field centre (m) are not from any real field.
const MAX_COORDINATE_M: f64 = 30.0;

/// Why a packet was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Rejected {
    #[error("packet of {0} bytes is larger than the limit")]
    Oversized(usize),
    #[error("not a valid protobuf message: {0}")]
    Malformed(String),
    #[error("non-finite or out-of-range value in {0}")]
    OutOfRange(&'static str),
}

/// What one SSL-Vision wrapper packet carried.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct VisionPacket {
    pub detection: Option<CameraDetections>,
    pub geometry: Option<(Field, Option<BallModel>)>,
}

fn metres(mm: f32) -> Option<f64> {
    let m = mm as f64 / 1000.0;
    (m.is_finite() && m.abs() <= MAX_COORDINATE_M).then_some(m)
}

/// Decodes an `SSL_WrapperPacket` received at stack time `received` (s). Detections that no
/// camera can make (non-finite or off-field positions, robot ids beyond 15, more robots of a
/// team than ids) reject the packet; whether its camera and capture time are real is the
/// estimator's to judge.
pub fn decode_vision(bytes: &[u8], received: f64, max_bytes: usize) -> Result<VisionPacket, Rejected> {
    if bytes.len() > max_bytes {
        return Err(Rejected::Oversized(bytes.len()));
    }
    let packet = proto::vision::SslWrapperPacket::decode(bytes).map_err(|e| Rejected::Malformed(e.to_string()))?;
    let mut out = VisionPacket::default();
    if let Some(d) = &packet.detection {
        out.detection = Some(detections(d, received)?);
    }
    if let Some(g) = &packet.geometry {
        out.geometry = Some(geometry(g)?);
    }
    Ok(out)
}

fn detections(d: &proto::vision::SslDetectionFrame, received: f64) -> Result<CameraDetections, Rejected> {
    if !d.t_capture.is_finite() {
        return Err(Rejected::OutOfRange("t_capture"));
    }
    let robot = |r: &proto::vision::SslDetectionRobot| -> Result<Option<RobotDetection>, Rejected> {
        let (Some(x), Some(y)) = (metres(r.x), metres(r.y)) else {
            return Err(Rejected::OutOfRange("robot position"));
        };
        let Some(id) = r.robot_id else {
            return Ok(None); // a robot without an id cannot be tracked
        };
        // SSL-Vision's patterns give ids 0 to 15, the capacity of a camera frame.
        if id as usize >= MAX_ROBOTS {
            return Err(Rejected::OutOfRange("robot id"));
        }
        Ok(Some(RobotDetection {
            id: id as u8,
            pos: Vec2::new(x, y),
            orientation: r.orientation.map(|o| o as f64).filter(|o| o.is_finite()),
            confidence: if r.confidence.is_finite() {
                r.confidence as f64
            } else {
                0.0
            },
        }))
    };
    let robots = |list: &[proto::vision::SslDetectionRobot]| -> Result<Vec<RobotDetection>, Rejected> {
        // More robots of a team than there are ids is no camera's view.
        if list.len() > MAX_ROBOTS {
            return Err(Rejected::OutOfRange("robot count"));
        }
        list.iter().filter_map(|r| robot(r).transpose()).collect()
    };
    let balls = d
        .balls
        .iter()
        .map(|b| match (metres(b.x), metres(b.y), b.z.map_or(Some(0.0), metres)) {
            (Some(x), Some(y), Some(z)) => Ok(BallDetection {
                pos: Vec2::new(x, y),
                z,
                confidence: if b.confidence.is_finite() {
                    b.confidence as f64
                } else {
                    0.0
                },
            }),
            _ => Err(Rejected::OutOfRange("ball position")),
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(CameraDetections {
        camera_id: d.camera_id,
        frame_number: d.frame_number,
        t_capture: d.t_capture,
        received,
        balls,
        blue: robots(&d.robots_blue)?,
        yellow: robots(&d.robots_yellow)?,
    })
}

/// The defense area from the named field lines, for vision systems (grSim) that omit the size
/// fields: the penalty stretch runs along the goal line's parallel at the area's depth.
fn defense_area_from_lines(g: &proto::vision::SslGeometryFieldSize) -> Option<(f64, f64)> {
    let half_length = g.field_length as f64 / 2000.0;
    g.field_lines
        .iter()
        .find(|l| l.name == "LeftPenaltyStretch" || l.name == "RightPenaltyStretch")
        .and_then(|l| {
            let depth = half_length - (l.p1.x as f64 / 1000.0).abs();
            let width = ((l.p1.y - l.p2.y) as f64 / 1000.0).abs();
            (depth.is_finite() && width.is_finite() && depth > 0.0 && width > 0.0).then_some((depth, width))
        })
}

fn geometry(g: &proto::vision::SslGeometryData) -> Result<(Field, Option<BallModel>), Rejected> {
    let f = &g.field;
    let m = |mm: i32| mm as f64 / 1000.0;
    if f.field_length <= 0 || f.field_width <= 0 || f.field_length > 30_000 || f.field_width > 30_000 {
        return Err(Rejected::OutOfRange("field size"));
    }
    let default = Field::default();
    let (defense_depth, defense_width) = match (f.penalty_area_depth, f.penalty_area_width) {
        (Some(d), Some(w)) if d > 0 && w > 0 => (m(d), m(w)),
        _ => defense_area_from_lines(f).unwrap_or((default.defense_depth, default.defense_width)),
    };
    // An optional size that is absent or not positive reads as the default's.
    let optional = |mm: Option<i32>, default: f64| mm.filter(|&v| v > 0).map_or(default, m);
    let boundary_width = m(f.boundary_width.max(0));
    let field = Field {
        length: m(f.field_length),
        width: m(f.field_width),
        goal_width: m(f.goal_width.max(0)),
        goal_depth: m(f.goal_depth.max(0)),
        goal_height: optional(f.goal_height, default.goal_height),
        boundary_width,
        // Older vision systems have one boundary width for all four sides.
        boundary_width_goal_line: optional(f.boundary_width_goal_line, boundary_width),
        defense_depth,
        defense_width,
        center_circle_radius: optional(f.center_circle_radius, default.center_circle_radius),
        line_thickness: optional(f.line_thickness, default.line_thickness),
        goal_center_to_penalty_mark: optional(f.goal_center_to_penalty_mark, default.goal_center_to_penalty_mark),
    };
    let model = g
        .models
        .as_ref()
        .and_then(|models| models.straight_two_phase.as_ref())
        .and_then(|s| {
            // Negative, finite decelerations: an infinite one passes `< 0.0` but is no model.
            let deceleration = |a: f64| a.is_finite() && a < 0.0;
            let plausible =
                deceleration(s.acc_slide) && deceleration(s.acc_roll) && s.k_switch > 0.0 && s.k_switch < 1.0;
            plausible.then_some(BallModel {
                acc_slide: s.acc_slide,
                acc_roll: s.acc_roll,
                k_switch: s.k_switch,
            })
        });
    Ok((field, model))
}

/// Follows the referee: a new command is recognised by its `command_counter`, not its value.
#[derive(Debug, Clone, Default)]
pub struct RefereeTracker {
    state: GameState,
}

impl RefereeTracker {
    pub fn state(&self) -> &GameState {
        &self.state
    }

    /// Applies a `Referee` packet; returns whether anything strategy cares about changed.
    pub fn apply(&mut self, bytes: &[u8], max_bytes: usize) -> Result<bool, Rejected> {
        if bytes.len() > max_bytes {
            return Err(Rejected::Oversized(bytes.len()));
        }
        let r = proto::referee::Referee::decode(bytes).map_err(|e| Rejected::Malformed(e.to_string()))?;
        let before = self.state;
        let s = &mut self.state;
        let command = RefereeCommand::from_wire(r.command);
        if !s.received || r.command_counter != s.command_counter {
            if s.received && command != s.command {
                s.previous_command = s.command;
            }
            s.command = command;
            s.command_counter = r.command_counter;
        }
        s.stage = r.stage;
        s.blue_score = r.blue.score;
        s.yellow_score = r.yellow.score;
        s.blue_goalkeeper = r.blue.goalkeeper.min(15) as u8;
        s.yellow_goalkeeper = r.yellow.goalkeeper.min(15) as u8;
        s.designated_position = r
            .designated_position
            .as_ref()
            .and_then(|p| Some(Vec2::new(metres(p.x)?, metres(p.y)?)));
        s.blue_on_positive_half = r.blue_team_on_positive_half;
        s.blue_max_robots = r.blue.max_allowed_bots.map_or(0, |n| n.min(u32::from(u8::MAX)) as u8);
        s.yellow_max_robots = r.yellow.max_allowed_bots.map_or(0, |n| n.min(u32::from(u8::MAX)) as u8);
        s.received = true;
        Ok(before != *s)
    }
}

pub mod log_io;
#[cfg(test)]
mod tests;
