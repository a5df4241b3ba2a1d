use super::*;
use proto::referee::{Referee, TeamInfo};
use proto::vision::{SslDetectionBall, SslDetectionFrame, SslDetectionRobot, SslWrapperPacket};

fn robot(id: u32, x: f32, y: f32) -> SslDetectionRobot {
    SslDetectionRobot {
        confidence: 0.9,
        robot_id: Some(id),
        x,
        y,
        orientation: Some(0.5),
        pixel_x: 0.0,
        pixel_y: 0.0,
        height: None,
    }
}

fn frame(balls: Vec<SslDetectionBall>, blue: Vec<SslDetectionRobot>) -> Vec<u8> {
    let detection = SslDetectionFrame {
        frame_number: 7,
        t_capture: 12.5,
        t_sent: 12.51,
        camera_id: 2,
        balls,
        robots_yellow: vec![],
        robots_blue: blue,
        t_capture_camera: None,
    };
    SslWrapperPacket {
        detection: Some(detection),
        geometry: None,
        source: None,
    }
    .encode_to_vec()
}

fn ball(x: f32, y: f32) -> SslDetectionBall {
    SslDetectionBall {
        confidence: 1.0,
        area: None,
        x,
        y,
        z: None,
        pixel_x: 0.0,
        pixel_y: 0.0,
    }
}

#[test]
fn detections_arrive_in_metres_with_camera_identity() {
    let bytes = frame(vec![ball(1000.0, -500.0)], vec![robot(3, 2000.0, 1500.0)]);
    let packet = decode_vision(&bytes, 100.0, 65_000).unwrap();
    let d = packet.detection.unwrap();
    assert_eq!(
        (d.camera_id, d.frame_number, d.t_capture, d.received),
        (2, 7, 12.5, 100.0)
    );
    assert_eq!(d.balls[0].pos, Vec2::new(1.0, -0.5));
    assert_eq!(d.blue[0].id, 3);
    assert_eq!(d.blue[0].pos, Vec2::new(2.0, 1.5));
}

#[test]
fn bad_packets_are_rejected_not_passed_on() {
    assert!(matches!(
        decode_vision(&[0xff, 0xff, 0xff], 0.0, 65_000),
        Err(Rejected::Malformed(_))
    ));
    assert!(matches!(
        decode_vision(&[0; 100], 0.0, 50),
        Err(Rejected::Oversized(100))
    ));
    let nan = frame(vec![ball(f32::NAN, 0.0)], vec![]);
    assert_eq!(
        decode_vision(&nan, 0.0, 65_000),
        Err(Rejected::OutOfRange("ball position"))
    );
    let far = frame(vec![], vec![robot(1, 1e9, 0.0)]);
    assert_eq!(
        decode_vision(&far, 0.0, 65_000),
        Err(Rejected::OutOfRange("robot position"))
    );
}

#[test]
fn robots_that_no_camera_can_see_reject_the_packet() {
    let copies = |n: usize, id: u32| vec![robot(id, 100.0, 200.0); n];
    let without_id = SslDetectionRobot {
        robot_id: None,
        ..robot(0, 0.0, 0.0)
    };
    // (blue robots, how many are kept, or why the packet is rejected)
    let cases = [
        (vec![robot(0, 0.0, 0.0), robot(15, 0.0, 0.0)], Ok(2)),
        // A pattern without an id is left out, the rest kept.
        (vec![without_id, robot(4, 0.0, 0.0)], Ok(1)),
        (vec![robot(16, 0.0, 0.0)], Err(Rejected::OutOfRange("robot id"))),
        (vec![robot(1 << 31, 0.0, 0.0)], Err(Rejected::OutOfRange("robot id"))),
        // As many as the ids, even of one id (a camera may mistake patterns) ...
        (copies(16, 3), Ok(16)),
        // ... but not more: 40 copies of one robot is no camera's view.
        (copies(17, 3), Err(Rejected::OutOfRange("robot count"))),
        (copies(40, 3), Err(Rejected::OutOfRange("robot count"))),
    ];
    for (blue, expected) in cases {
        let what = format!(
            "{} robots, ids {:?}",
            blue.len(),
            blue.iter().map(|r| r.robot_id).collect::<Vec<_>>()
        );
        let decoded = decode_vision(&frame(vec![], blue), 0.0, 65_000);
        let kept = decoded.map(|p| p.detection.expect("a detection").blue.len());
        assert_eq!(kept, expected, "{what}");
    }
}

fn referee(command: i32, counter: u32) -> Vec<u8> {
    let team = |score| TeamInfo {
        name: "t".into(),
        score,
        goalkeeper: 1,
        ..Default::default()
    };
    Referee {
        command,
        command_counter: counter,
        blue: team(2),
        yellow: team(1),
        blue_team_on_positive_half: Some(true),
        ..Default::default()
    }
    .encode_to_vec()
}

#[test]
fn a_new_command_is_recognised_by_its_counter() {
    let mut tracker = RefereeTracker::default();
    assert!(tracker.apply(&referee(5, 1), 65_000).unwrap()); // PREPARE_KICKOFF_BLUE
    assert!(
        !tracker.apply(&referee(5, 1), 65_000).unwrap(),
        "a repeated packet changes nothing"
    );
    assert!(tracker.apply(&referee(2, 2), 65_000).unwrap()); // NORMAL_START
    let s = tracker.state();
    assert_eq!(s.command, RefereeCommand::NormalStart);
    assert_eq!(
        s.previous_command,
        RefereeCommand::PrepareKickoff(domain::game::Color::Blue)
    );
    assert_eq!(
        (s.blue_score, s.yellow_score, s.blue_on_positive_half),
        (2, 1, Some(true))
    );
    assert!(
        tracker.apply(&referee(77, 3), 65_000).is_ok(),
        "an unknown command value still decodes"
    );
    assert_eq!(tracker.state().command, RefereeCommand::Unknown(77));
}

fn geometry_with_model(acc_slide: f64, acc_roll: f64, k_switch: f64) -> Vec<u8> {
    use proto::vision::{BallModelStraightTwoPhase, SslGeometryData, SslGeometryFieldSize, SslGeometryModels};
    SslWrapperPacket {
        detection: None,
        geometry: Some(SslGeometryData {
            field: SslGeometryFieldSize {
                field_length: 9000,
                field_width: 6000,
                goal_width: 1000,
                goal_depth: 180,
                boundary_width: 300,
                ..Default::default()
            },
            calib: vec![],
            models: Some(SslGeometryModels {
                straight_two_phase: Some(BallModelStraightTwoPhase {
                    acc_slide,
                    acc_roll,
                    k_switch,
                }),
                chip_fixed_loss: None,
            }),
        }),
        source: None,
    }
    .encode_to_vec()
}

#[test]
fn a_ball_model_with_an_infinite_deceleration_is_ignored() {
    let model = |bytes: Vec<u8>| decode_vision(&bytes, 0.0, 65_000).unwrap().geometry.unwrap().1;
    assert_eq!(
        model(geometry_with_model(-3.0, -0.26, 0.64)),
        Some(BallModel {
            acc_slide: -3.0,
            acc_roll: -0.26,
            k_switch: 0.64
        })
    );
    // `-inf < 0.0` holds: found by the fuzz test, the frame carried -inf to every stage.
    assert_eq!(model(geometry_with_model(f64::NEG_INFINITY, -0.26, 0.64)), None);
    assert_eq!(model(geometry_with_model(-3.0, f64::NEG_INFINITY, 0.64)), None);
    assert_eq!(model(geometry_with_model(f64::NAN, -0.26, 0.64)), None);
    assert_eq!(model(geometry_with_model(-3.0, -0.26, f64::NAN)), None);
}

fn geometry_field(field: proto::vision::SslGeometryFieldSize) -> Field {
    let packet = SslWrapperPacket {
        detection: None,
        geometry: Some(proto::vision::SslGeometryData {
            field,
            calib: vec![],
            models: None,
        }),
        source: None,
    };
    decode_vision(&packet.encode_to_vec(), 0.0, 65_000)
        .unwrap()
        .geometry
        .unwrap()
        .0
}

fn line(name: &str, p1: (f32, f32), p2: (f32, f32)) -> proto::vision::SslFieldLineSegment {
    use proto::vision::Vector2f;
    proto::vision::SslFieldLineSegment {
        name: name.into(),
        p1: Vector2f { x: p1.0, y: p1.1 },
        p2: Vector2f { x: p2.0, y: p2.1 },
        thickness: 10.0,
        r#type: None,
    }
}

#[test]
fn the_defense_area_comes_from_the_size_fields_or_else_from_the_named_lines() {
    use proto::vision::SslGeometryFieldSize;
    let base = SslGeometryFieldSize {
        field_length: 12000,
        field_width: 9000,
        goal_width: 1800,
        goal_depth: 180,
        boundary_width: 300,
        ..Default::default()
    };
    let sized = geometry_field(SslGeometryFieldSize {
        penalty_area_depth: Some(1800),
        penalty_area_width: Some(3600),
        ..base.clone()
    });
    assert_eq!(
        (sized.length, sized.width, sized.defense_depth, sized.defense_width),
        (12.0, 9.0, 1.8, 3.6)
    );
    // grSim omits the size fields: the penalty stretch lies at the area's depth, as wide as it.
    let lines = SslGeometryFieldSize {
        field_lines: vec![
            line("TopTouchLine", (-6000.0, 4500.0), (6000.0, 4500.0)),
            line("LeftPenaltyStretch", (-4200.0, -1800.0), (-4200.0, 1800.0)),
        ],
        ..base.clone()
    };
    let derived = geometry_field(lines);
    assert!(
        (derived.defense_depth - 1.8).abs() < 1e-9 && (derived.defense_width - 3.6).abs() < 1e-9,
        "{derived:?}"
    );
    // Neither: the Division B default stands in.
    let none = geometry_field(base);
    assert_eq!(none.defense_depth, Field::default().defense_depth);
}

#[test]
fn the_optional_sizes_are_read_and_default_when_absent() {
    use proto::vision::SslGeometryFieldSize;
    let base = SslGeometryFieldSize {
        field_length: 12000,
        field_width: 9000,
        boundary_width: 300,
        ..Default::default()
    };
    let sent = geometry_field(SslGeometryFieldSize {
        goal_height: Some(150),
        boundary_width_goal_line: Some(600),
        line_thickness: Some(20),
        goal_center_to_penalty_mark: Some(8000),
        ..base.clone()
    });
    let read = |f: Field| {
        (
            f.goal_height,
            f.boundary_width_goal_line,
            f.line_thickness,
            f.goal_center_to_penalty_mark,
        )
    };
    assert_eq!(read(sent), (0.15, 0.6, 0.02, 8.0));
    // Absent: the default's, and behind the goal lines the one boundary width.
    let d = Field::default();
    assert_eq!(
        read(geometry_field(base)),
        (d.goal_height, 0.3, d.line_thickness, d.goal_center_to_penalty_mark)
    );
}
