//! Conversions between the simulator's SI-unit state and the SSL wire messages: camera frames
//! and geometry out (mm), referee packets out (µs since the Unix epoch), robot and simulator
//! commands in (m, m/s, degrees for kick angles).

use crate::cameras::{CameraFrame, RobotSeen};
use crate::physics::{ActuatorCommand, BallParams, MotionRequest};
use crate::referee::{FoulKind, GameEvent, RefereeSnapshot, TeamRecord};
use domain::{Field, Vec2};
use proto::game_event::{
    BotCrashDrawn, BotCrashUnique, ByBot, ByTeam, Event, Goal, NoProgressInGame, PenaltyKickFailed, PlacementFailed,
    PlacementSucceeded, Team as GcTeam, TooManyRobots, Type, Vector2,
};
use proto::referee::{Point, Referee, TeamInfo};
use proto::sim::robot_move_command::Command as MoveCommand;
use proto::vision::{
    BallModelChipFixedLoss, BallModelStraightTwoPhase, SslDetectionBall, SslDetectionFrame, SslDetectionRobot,
    SslFieldCircularArc, SslFieldLineSegment, SslFieldShapeType, SslGeometryData, SslGeometryFieldSize,
    SslGeometryModels, SslSource, SslWrapperPacket, Vector2f,
};
use stack_config::TeamColor;

const MM: f64 = 1000.0;
/// Height of a robot's colour pattern, as SSL-Vision reports it (mm).
const ROBOT_HEIGHT_MM: f32 = 150.0;
/// Apparent size of the ball in the image (pixels).
const BALL_AREA_PX: u32 = 80;

fn mm(metres: f64) -> f32 {
    (metres * MM) as f32
}

fn mm_int(metres: f64) -> i32 {
    (metres * MM).round() as i32
}

fn point(x: f64, y: f64) -> Vector2f {
    Vector2f { x: mm(x), y: mm(y) }
}

/// One camera frame as SSL-Vision sends it, with the geometry if the frame carries it.
pub fn camera_packet(frame: &CameraFrame, geometry: Option<&SslGeometryData>) -> SslWrapperPacket {
    let robot = |r: &RobotSeen| SslDetectionRobot {
        confidence: r.confidence as f32,
        robot_id: Some(r.id),
        x: mm(r.pos.x),
        y: mm(r.pos.y),
        orientation: Some(r.orientation as f32),
        pixel_x: r.pixel.x as f32,
        pixel_y: r.pixel.y as f32,
        height: Some(ROBOT_HEIGHT_MM),
    };
    let detection = SslDetectionFrame {
        frame_number: frame.frame_number,
        t_capture: frame.t_capture,
        t_sent: frame.t_sent,
        camera_id: frame.camera_id,
        balls: frame
            .balls
            .iter()
            .map(|b| SslDetectionBall {
                confidence: b.confidence as f32,
                area: Some(BALL_AREA_PX),
                x: mm(b.pos.x),
                y: mm(b.pos.y),
                z: Some(0.0),
                pixel_x: b.pixel.x as f32,
                pixel_y: b.pixel.y as f32,
            })
            .collect(),
        robots_yellow: frame.yellow.iter().map(robot).collect(),
        robots_blue: frame.blue.iter().map(robot).collect(),
        t_capture_camera: None,
    };
    SslWrapperPacket {
        detection: Some(detection),
        geometry: if frame.with_geometry { geometry.cloned() } else { None },
        source: Some(SslSource::Other as i32),
    }
}

/// The name SSL-Vision gives a field shape.
fn shape_name(shape: SslFieldShapeType) -> &'static str {
    use SslFieldShapeType as Shape;
    match shape {
        Shape::Undefined => "Undefined",
        Shape::CenterCircle => "CenterCircle",
        Shape::TopTouchLine => "TopTouchLine",
        Shape::BottomTouchLine => "BottomTouchLine",
        Shape::LeftGoalLine => "LeftGoalLine",
        Shape::RightGoalLine => "RightGoalLine",
        Shape::HalfwayLine => "HalfwayLine",
        Shape::CenterLine => "CenterLine",
        Shape::LeftPenaltyStretch => "LeftPenaltyStretch",
        Shape::RightPenaltyStretch => "RightPenaltyStretch",
        Shape::LeftFieldLeftPenaltyStretch => "LeftFieldLeftPenaltyStretch",
        Shape::LeftFieldRightPenaltyStretch => "LeftFieldRightPenaltyStretch",
        Shape::RightFieldLeftPenaltyStretch => "RightFieldLeftPenaltyStretch",
        Shape::RightFieldRightPenaltyStretch => "RightFieldRightPenaltyStretch",
    }
}

/// The field geometry with named lines, the centre circle, the penalty-area fields and the
/// ball models.
pub fn geometry(field: &Field, ball: &BallParams, max_robot_radius: f64) -> SslGeometryData {
    let (hl, hw) = (field.half_length(), field.half_width());
    let (depth, half_defense) = (field.defense_depth, field.defense_width / 2.0);
    let thickness = mm(field.line_thickness);
    let line = |name: SslFieldShapeType, from: (f64, f64), to: (f64, f64)| SslFieldLineSegment {
        name: shape_name(name).to_string(),
        p1: point(from.0, from.1),
        p2: point(to.0, to.1),
        thickness,
        r#type: Some(name as i32),
    };
    use SslFieldShapeType as Shape;
    let field_lines = vec![
        line(Shape::TopTouchLine, (-hl, hw), (hl, hw)),
        line(Shape::BottomTouchLine, (-hl, -hw), (hl, -hw)),
        line(Shape::LeftGoalLine, (-hl, -hw), (-hl, hw)),
        line(Shape::RightGoalLine, (hl, -hw), (hl, hw)),
        line(Shape::HalfwayLine, (0.0, -hw), (0.0, hw)),
        line(Shape::CenterLine, (-hl, 0.0), (hl, 0.0)),
        line(
            Shape::LeftPenaltyStretch,
            (-hl + depth, -half_defense),
            (-hl + depth, half_defense),
        ),
        line(
            Shape::RightPenaltyStretch,
            (hl - depth, -half_defense),
            (hl - depth, half_defense),
        ),
        line(
            Shape::LeftFieldLeftPenaltyStretch,
            (-hl, -half_defense),
            (-hl + depth, -half_defense),
        ),
        line(
            Shape::LeftFieldRightPenaltyStretch,
            (-hl, half_defense),
            (-hl + depth, half_defense),
        ),
        line(
            Shape::RightFieldLeftPenaltyStretch,
            (hl, half_defense),
            (hl - depth, half_defense),
        ),
        line(
            Shape::RightFieldRightPenaltyStretch,
            (hl, -half_defense),
            (hl - depth, -half_defense),
        ),
    ];
    let centre_circle = SslFieldCircularArc {
        name: shape_name(Shape::CenterCircle).to_string(),
        center: point(0.0, 0.0),
        radius: mm(field.center_circle_radius),
        a1: 0.0,
        a2: std::f32::consts::TAU,
        thickness,
        r#type: Some(Shape::CenterCircle as i32),
    };
    SslGeometryData {
        field: SslGeometryFieldSize {
            field_length: mm_int(field.length),
            field_width: mm_int(field.width),
            goal_width: mm_int(field.goal_width),
            goal_depth: mm_int(field.goal_depth),
            boundary_width: mm_int(field.boundary_width),
            field_lines,
            field_arcs: vec![centre_circle],
            penalty_area_depth: Some(mm_int(field.defense_depth)),
            penalty_area_width: Some(mm_int(field.defense_width)),
            center_circle_radius: Some(mm_int(field.center_circle_radius)),
            line_thickness: Some(mm_int(field.line_thickness)),
            goal_center_to_penalty_mark: Some(mm_int(field.goal_center_to_penalty_mark)),
            goal_height: Some(mm_int(field.goal_height)),
            ball_radius: Some(mm(ball.radius)),
            max_robot_radius: Some(mm(max_robot_radius)),
            boundary_width_goal_line: Some(mm_int(field.boundary_width_goal_line)),
            goal_substitution_area_width: None,
        },
        calib: Vec::new(),
        models: Some(SslGeometryModels {
            straight_two_phase: Some(BallModelStraightTwoPhase {
                acc_slide: ball.acc_slide,
                acc_roll: ball.acc_roll,
                k_switch: ball.k_switch,
            }),
            chip_fixed_loss: Some(BallModelChipFixedLoss {
                damping_xy_first_hop: ball.damping_xy_first_hop,
                damping_xy_other_hops: ball.damping_xy_other_hops,
                damping_z: ball.damping_z,
            }),
        }),
    }
}

/// A referee packet; simulator seconds become Unix microseconds from `unix_origin_us` on.
pub fn referee_packet(snapshot: &RefereeSnapshot, unix_origin_us: u64) -> Referee {
    let unix_us = |t: f64| unix_origin_us.saturating_add((t.max(0.0) * 1e6).round() as u64);
    let micros = |s: f64| (s.max(0.0) * 1e6).round() as u32;
    let team = |record: &TeamRecord| TeamInfo {
        name: record.name.clone(),
        score: record.score,
        red_cards: 0,
        yellow_card_times: record.card_times.iter().map(|&t| micros(t)).collect(),
        yellow_cards: record.yellow_cards,
        timeouts: record.timeouts,
        timeout_time: micros(record.timeout_time),
        goalkeeper: record.goalkeeper,
        foul_counter: Some(record.fouls),
        ball_placement_failures: Some(record.placement_failures),
        can_place_ball: Some(record.can_place_ball),
        max_allowed_bots: Some(record.max_allowed_bots),
        bot_substitution_intent: None,
        ball_placement_failures_reached: None,
        bot_substitution_allowed: None,
        bot_substitutions_left: None,
        bot_substitution_time_left: None,
        hull_color: None,
    };
    Referee {
        packet_timestamp: unix_us(snapshot.time),
        stage: snapshot.stage.to_wire(),
        stage_time_left: Some((snapshot.stage_time_left * 1e6).round() as i64),
        command: snapshot.command.to_wire(),
        command_counter: snapshot.command_counter,
        command_timestamp: unix_us(snapshot.command_time),
        yellow: team(&snapshot.yellow),
        blue: team(&snapshot.blue),
        designated_position: snapshot.designated_position.map(|p| Point { x: mm(p.x), y: mm(p.y) }),
        blue_team_on_positive_half: Some(snapshot.blue_on_positive_half),
        next_command: snapshot.next_command.map(|c| c.to_wire()),
        current_action_time_remaining: snapshot.action_time_remaining.map(|t| (t * 1e6).round() as i64),
        game_events: snapshot
            .game_events
            .iter()
            .filter_map(|e| game_event(e, unix_us(e.time())))
            .collect(),
        game_event_proposals: Vec::new(),
        source_identifier: Some("ssl-stack built-in simulator".to_string()),
        match_type: Some(proto::referee::MatchType::Friendly as i32),
        status_message: None,
    }
}

fn gc_team(team: TeamColor) -> i32 {
    match team {
        TeamColor::Blue => GcTeam::Blue as i32,
        TeamColor::Yellow => GcTeam::Yellow as i32,
    }
}

fn metres(p: Vec2) -> Option<Vector2> {
    Some(Vector2 {
        x: p.x as f32,
        y: p.y as f32,
    })
}

/// A game event as the game controller sends it (positions in metres there); a drawn crash
/// is two fouls (one a team) but one message, sent with the blue team's.
pub fn game_event(event: &GameEvent, created_us: u64) -> Option<proto::game_event::GameEvent> {
    let by_bot = |team: TeamColor, robot: Option<u32>, location: Vec2, value: Option<f64>| ByBot {
        by_team: gc_team(team),
        by_bot: robot,
        location: metres(location),
        value: value.map(|v| v as f32),
    };
    let (kind, body) = match *event {
        GameEvent::Goal {
            scored_by, location, ..
        } => (
            Type::Goal,
            Event::Goal(Goal {
                by_team: gc_team(scored_by),
                kicking_bot: None,
                location: metres(location),
                kicking_team: None,
            }),
        ),
        GameEvent::BallOut {
            last_touch,
            location,
            goal_line,
            ..
        } => {
            let body = ByBot {
                by_team: last_touch.map_or(GcTeam::Unknown as i32, gc_team),
                by_bot: None,
                location: metres(location),
                value: None,
            };
            if goal_line {
                (Type::BallLeftFieldGoalLine, Event::BallLeftFieldGoalLine(body))
            } else {
                (Type::BallLeftFieldTouchLine, Event::BallLeftFieldTouchLine(body))
            }
        }
        GameEvent::NoProgress { location, .. } => (
            Type::NoProgressInGame,
            Event::NoProgressInGame(NoProgressInGame {
                location: metres(location),
                time: None,
            }),
        ),
        GameEvent::YellowCard { team, .. } => (
            Type::MultipleFouls,
            Event::MultipleFouls(ByTeam { by_team: gc_team(team) }),
        ),
        GameEvent::PlacementSucceeded {
            by,
            taken_s,
            precision,
            distance,
            ..
        } => (
            Type::PlacementSucceeded,
            Event::PlacementSucceeded(PlacementSucceeded {
                by_team: gc_team(by),
                time_taken: Some(taken_s as f32),
                precision: Some(precision as f32),
                distance: Some(distance as f32),
            }),
        ),
        GameEvent::PlacementFailed { by, remaining, .. } => (
            Type::PlacementFailed,
            Event::PlacementFailed(PlacementFailed {
                by_team: gc_team(by),
                remaining_distance: Some(remaining as f32),
            }),
        ),
        GameEvent::PenaltyFailed { by, location, .. } => (
            Type::PenaltyKickFailed,
            Event::PenaltyKickFailed(PenaltyKickFailed {
                by_team: gc_team(by),
                location: metres(location),
            }),
        ),
        GameEvent::Foul(foul) => {
            let plain = |value| by_bot(foul.by, foul.robot, foul.location, value);
            match foul.kind {
                FoulKind::StopSpeed { speed } => (Type::BotTooFastInStop, Event::BotTooFastInStop(plain(Some(speed)))),
                FoulKind::TooCloseToKickPoint { distance } => (
                    Type::DefenderTooCloseToKickPoint,
                    Event::DefenderTooCloseToKickPoint(plain(Some(distance))),
                ),
                FoulKind::InterferedPlacement => {
                    (Type::BotInterferedPlacement, Event::BotInterferedPlacement(plain(None)))
                }
                FoulKind::AttackerTouchedBallInDefenseArea => (
                    Type::AttackerTouchedBallInDefenseArea,
                    Event::AttackerTouchedBallInDefenseArea(plain(None)),
                ),
                FoulKind::DefenderInDefenseArea => {
                    (Type::DefenderInDefenseArea, Event::DefenderInDefenseArea(plain(None)))
                }
                FoulKind::DoubleTouch => (
                    Type::AttackerDoubleTouchedBall,
                    Event::AttackerDoubleTouchedBall(plain(None)),
                ),
                FoulKind::Crash {
                    victim,
                    speed,
                    difference,
                } => (
                    Type::BotCrashUnique,
                    Event::BotCrashUnique(BotCrashUnique {
                        by_team: gc_team(foul.by),
                        violator: foul.robot,
                        victim: Some(victim),
                        location: metres(foul.location),
                        crash_speed: Some(speed as f32),
                        speed_diff: Some(difference as f32),
                    }),
                ),
                FoulKind::CrashDrawn { .. } if foul.by == TeamColor::Yellow => return None,
                FoulKind::CrashDrawn {
                    other,
                    speed,
                    difference,
                } => (
                    Type::BotCrashDrawn,
                    Event::BotCrashDrawn(BotCrashDrawn {
                        bot_yellow: Some(other),
                        bot_blue: foul.robot,
                        location: metres(foul.location),
                        crash_speed: Some(speed as f32),
                        speed_diff: Some(difference as f32),
                    }),
                ),
                FoulKind::TooManyRobots { allowed, on_field } => (
                    Type::TooManyRobots,
                    Event::TooManyRobots(TooManyRobots {
                        by_team: gc_team(foul.by),
                        num_robots_allowed: Some(allowed as i32),
                        num_robots_on_field: Some(on_field as i32),
                        ball_location: metres(foul.location),
                    }),
                ),
            }
        }
    };
    Some(proto::game_event::GameEvent {
        r#type: Some(kind as i32),
        origin: vec!["GC".to_string()],
        created_timestamp: Some(created_us),
        id: None,
        event: Some(body),
    })
}

fn finite_or_zero(value: Option<f32>) -> f64 {
    value.map(f64::from).filter(|v| v.is_finite()).unwrap_or(0.0)
}

/// A simulation-protocol robot command as the robot's firmware executes it.
pub fn actuator_command(command: &proto::sim::RobotCommand) -> ActuatorCommand {
    let motion = match command.move_command.as_ref().and_then(|m| m.command.as_ref()) {
        Some(MoveCommand::LocalVelocity(v)) => MotionRequest::Local {
            forward: f64::from(v.forward),
            left: f64::from(v.left),
            angular: f64::from(v.angular),
        },
        Some(MoveCommand::GlobalVelocity(v)) => MotionRequest::Global {
            vx: f64::from(v.x),
            vy: f64::from(v.y),
            angular: f64::from(v.angular),
        },
        Some(MoveCommand::WheelVelocity(w)) => crate::physics::robot::local_velocity_from_wheels(
            [w.front_right, w.back_right, w.back_left, w.front_left].map(f64::from),
        ),
        None => MotionRequest::default(),
    };
    ActuatorCommand {
        motion,
        kick_speed: finite_or_zero(command.kick_speed).max(0.0),
        kick_angle: finite_or_zero(command.kick_angle).clamp(0.0, 90.0).to_radians(),
        dribbler_rpm: finite_or_zero(command.dribbler_speed).max(0.0),
    }
}

/// A grSim robot command: tangent/normal velocities, and a chip when it has a vertical speed.
pub fn grsim_actuator_command(command: &proto::grsim::GrSimRobotCommand) -> ActuatorCommand {
    let finite = |v: f32| if v.is_finite() { f64::from(v) } else { 0.0 };
    let (kick_x, kick_z) = (finite(command.kickspeedx).max(0.0), finite(command.kickspeedz).max(0.0));
    ActuatorCommand {
        motion: MotionRequest::Local {
            forward: finite(command.veltangent),
            left: finite(command.velnormal),
            angular: finite(command.velangular),
        },
        kick_speed: kick_x.hypot(kick_z),
        kick_angle: if kick_z > 0.0 { kick_z.atan2(kick_x) } else { 0.0 },
        dribbler_rpm: if command.spinner { 1000.0 } else { 0.0 },
    }
}

pub fn simulator_error(code: &str, message: impl Into<String>) -> proto::sim::SimulatorError {
    proto::sim::SimulatorError {
        code: Some(code.to_string()),
        message: Some(message.into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stack_config::Division;

    #[test]
    fn geometry_is_in_millimetres_with_named_lines() {
        let field = crate::field::for_division(Division::A);
        let data = geometry(&field, &BallParams::default(), domain::ROBOT.radius);
        assert_eq!((data.field.field_length, data.field.field_width), (12000, 9000));
        assert_eq!(data.field.boundary_width_goal_line, Some(600));
        assert_eq!(data.field.penalty_area_width, Some(3600));
        assert_eq!(data.field.field_lines.len(), 12);
        let right_stretch = data
            .field
            .field_lines
            .iter()
            .find(|l| l.name == "RightPenaltyStretch")
            .expect("named line");
        assert_eq!((right_stretch.p1.x, right_stretch.p1.y), (4200.0, -1800.0));
        assert_eq!(data.field.field_arcs[0].name, "CenterCircle");
        assert_eq!(data.models.unwrap().straight_two_phase.unwrap().acc_roll, -0.26);
    }

    #[test]
    fn kick_angles_are_degrees_and_bad_numbers_are_ignored() {
        let command = proto::sim::RobotCommand {
            id: 3,
            move_command: None,
            kick_speed: Some(f32::NAN),
            kick_angle: Some(45.0),
            dribbler_speed: Some(-5.0),
        };
        let actuator = actuator_command(&command);
        assert_eq!(actuator.kick_speed, 0.0);
        assert!((actuator.kick_angle - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        assert_eq!(actuator.dribbler_rpm, 0.0);
    }
}
