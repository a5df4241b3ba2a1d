//! Seeded robustness test of both decoders of the vision stage: 100,000 random and mutated
//! packets each into `decode_vision` and `RefereeTracker::apply`. No input may panic, and every
//! accepted one is turned into the frames exactly as the process publishes them, in which every
//! float must be finite (the invariant: non-finite network input is counted and dropped).

use domain::ball::BallModel;
use domain::random::SplitMix64;
use domain::vision::CameraDetections;
use domain::{Field, GameState};
use ipc_types::{
    BallDetectionFrame, CameraFrame, FieldFrame, FrameHeader, GameStateFrame, GeometryFrame, RobotDetectionFrame,
};
use prost::Message;
use proto::referee::{GameEvent, Point, Referee, TeamInfo};
use proto::vision::{
    BallModelChipFixedLoss, BallModelStraightTwoPhase, SslDetectionBall, SslDetectionFrame, SslDetectionRobot,
    SslFieldCircularArc, SslFieldLineSegment, SslGeometryCameraCalibration, SslGeometryData, SslGeometryFieldSize,
    SslGeometryModels, SslWrapperPacket, Vector2f,
};
use vision::{decode_vision, RefereeTracker, Rejected};

const CASES: usize = 100_000;
/// The process's default `max_packet_bytes`.
const MAX_BYTES: usize = 65_000;

// --- Valid seeds ---------------------------------------------------------------------------

fn robot(id: u32, x: f32, y: f32) -> SslDetectionRobot {
    SslDetectionRobot {
        confidence: 0.95,
        robot_id: Some(id),
        x,
        y,
        orientation: Some(1.25),
        pixel_x: 310.0,
        pixel_y: 220.5,
        height: Some(150.0),
    }
}

fn detection(camera_id: u32) -> SslDetectionFrame {
    SslDetectionFrame {
        frame_number: 4711,
        t_capture: 1_700_000_000.25,
        t_sent: 1_700_000_000.254,
        camera_id,
        balls: vec![
            SslDetectionBall {
                confidence: 0.93,
                area: Some(80),
                x: -120.5,
                y: 2040.0,
                z: Some(35.0),
                pixel_x: 100.0,
                pixel_y: 200.0,
            },
            SslDetectionBall {
                confidence: 0.4,
                area: None,
                x: 3000.0,
                y: -1000.0,
                z: None,
                pixel_x: 1.0,
                pixel_y: 2.0,
            },
        ],
        robots_yellow: vec![robot(0, 4250.0, 0.0), robot(5, 1500.0, -1200.0)],
        robots_blue: vec![
            robot(1, -1500.0, 10.0),
            robot(2, -1000.0, 1200.0),
            robot(3, -50.0, 60.0),
        ],
        t_capture_camera: Some(1_700_000_000.249_9),
    }
}

fn line(name: &str, p1: (f32, f32), p2: (f32, f32)) -> SslFieldLineSegment {
    SslFieldLineSegment {
        name: name.into(),
        p1: Vector2f { x: p1.0, y: p1.1 },
        p2: Vector2f { x: p2.0, y: p2.1 },
        thickness: 10.0,
        r#type: Some(1),
    }
}

/// Geometry as grSim sends it: no penalty area sizes, so the defense area comes from the lines.
fn geometry() -> SslGeometryData {
    SslGeometryData {
        field: SslGeometryFieldSize {
            field_length: 9000,
            field_width: 6000,
            goal_width: 1000,
            goal_depth: 180,
            boundary_width: 300,
            field_lines: vec![
                line("TopTouchLine", (-4500.0, 3000.0), (4500.0, 3000.0)),
                line("LeftPenaltyStretch", (-3500.0, -1000.0), (-3500.0, 1000.0)),
                line("RightPenaltyStretch", (3500.0, -1000.0), (3500.0, 1000.0)),
            ],
            field_arcs: vec![SslFieldCircularArc {
                name: "CenterCircle".into(),
                center: Vector2f { x: 0.0, y: 0.0 },
                radius: 500.0,
                a1: 0.0,
                a2: std::f32::consts::TAU,
                thickness: 10.0,
                r#type: None,
            }],
            penalty_area_depth: None,
            penalty_area_width: None,
            center_circle_radius: Some(500),
            line_thickness: Some(10),
            goal_center_to_penalty_mark: Some(6000),
            goal_height: Some(155),
            ball_radius: Some(21.5),
            max_robot_radius: Some(90.0),
            ..Default::default()
        },
        calib: vec![SslGeometryCameraCalibration {
            camera_id: 0,
            focal_length: 390.0,
            principal_point_x: 390.0,
            principal_point_y: 290.0,
            distortion: 0.2,
            q0: 0.7,
            q1: -0.7,
            q2: 0.01,
            q3: 0.02,
            tx: 10.0,
            ty: -20.0,
            tz: 4000.0,
            ..Default::default()
        }],
        models: Some(SslGeometryModels {
            straight_two_phase: Some(BallModelStraightTwoPhase {
                acc_slide: -3.0,
                acc_roll: -0.26,
                k_switch: 0.64,
            }),
            chip_fixed_loss: Some(BallModelChipFixedLoss {
                damping_xy_first_hop: 0.8,
                damping_xy_other_hops: 0.85,
                damping_z: 0.47,
            }),
        }),
    }
}

fn wrapper_seeds() -> Vec<Vec<u8>> {
    let wrapper = |detection: Option<SslDetectionFrame>, geometry: Option<SslGeometryData>| {
        SslWrapperPacket {
            detection,
            geometry,
            source: Some(1),
        }
        .encode_to_vec()
    };
    let mut with_sizes = geometry();
    with_sizes.field.penalty_area_depth = Some(1000);
    with_sizes.field.penalty_area_width = Some(2000);
    vec![
        wrapper(Some(detection(0)), None),
        wrapper(Some(detection(3)), None),
        wrapper(None, Some(geometry())),
        wrapper(Some(detection(1)), Some(with_sizes)),
    ]
}

fn referee_seeds() -> Vec<Vec<u8>> {
    let team = |name: &str, score, goalkeeper| TeamInfo {
        name: name.into(),
        score,
        red_cards: 0,
        yellow_card_times: vec![120_000_000],
        yellow_cards: 1,
        timeouts: 4,
        timeout_time: 300_000_000,
        goalkeeper,
        foul_counter: Some(2),
        can_place_ball: Some(true),
        max_allowed_bots: Some(11),
        ..Default::default()
    };
    let referee = |command: i32, counter: u32, designated: Option<Point>| Referee {
        packet_timestamp: 1_700_000_000_000_000,
        stage: 1,
        stage_time_left: Some(290_000_000),
        command,
        command_counter: counter,
        command_timestamp: 1_699_999_999_000_000,
        yellow: team("Yellow", 1, 0),
        blue: team("Blue", 2, 3),
        designated_position: designated,
        blue_team_on_positive_half: Some(false),
        next_command: Some(9),
        current_action_time_remaining: Some(10_000_000),
        game_events: vec![GameEvent {
            r#type: Some(6),
            origin: vec!["GC".into()],
            created_timestamp: Some(1_699_999_999_500_000),
            id: Some("event".into()),
            event: None,
        }],
        status_message: Some("ok".into()),
        ..Default::default()
    };
    vec![
        referee(2, 1, None),
        // BALL_PLACEMENT_BLUE with its target: the only floats of the packet.
        referee(16, 2, Some(Point { x: -1200.0, y: 800.5 })),
        referee(9, 3, Some(Point { x: 0.0, y: 0.0 })),
    ]
    .into_iter()
    .map(|r| r.encode_to_vec())
    .collect()
}

// --- Where the floats are ------------------------------------------------------------------

fn varint(bytes: &[u8], at: &mut usize) -> Option<u64> {
    let mut value = 0u64;
    for shift in (0..64).step_by(7) {
        let b = *bytes.get(*at)?;
        *at += 1;
        value |= u64::from(b & 0x7f) << shift;
        if b & 0x80 == 0 {
            return Some(value);
        }
    }
    None
}

/// Offsets and widths (4: float, 8: double) of the fixed-width values of a protobuf message,
/// descending into every length-delimited field that parses as a message. `None` when `bytes`
/// is not a well-formed message.
fn fixed_width_values(bytes: &[u8], base: usize, depth: u32, out: &mut Vec<(usize, usize)>) -> Option<()> {
    let mut at = 0;
    while at < bytes.len() {
        let key = varint(bytes, &mut at)?;
        match key & 7 {
            0 => {
                varint(bytes, &mut at)?;
            }
            1 | 5 => {
                let width = if key & 7 == 1 { 8 } else { 4 };
                if at + width > bytes.len() {
                    return None;
                }
                out.push((base + at, width));
                at += width;
            }
            2 => {
                let len = varint(bytes, &mut at)? as usize;
                let end = at.checked_add(len).filter(|&e| e <= bytes.len())?;
                if depth < 8 {
                    let mut inner = Vec::new();
                    if fixed_width_values(&bytes[at..end], base + at, depth + 1, &mut inner).is_some() {
                        out.extend(inner);
                    }
                }
                at = end;
            }
            _ => return None,
        }
    }
    Some(())
}

// --- Mutations -----------------------------------------------------------------------------

const F32_SPECIALS: [u32; 8] = [
    0x7fc0_0000, // NaN
    0xffc0_0001, // negative NaN with payload
    0x7f80_0000, // +inf
    0xff80_0000, // -inf
    0x7f7f_ffff, // f32::MAX
    0xff7f_ffff, // f32::MIN
    0x0000_0001, // smallest subnormal
    0x8000_0000, // -0.0
];

const F64_SPECIALS: [u64; 8] = [
    0x7ff8_0000_0000_0000, // NaN
    0xfff8_0000_0000_0001, // negative NaN with payload
    0x7ff0_0000_0000_0000, // +inf
    0xfff0_0000_0000_0000, // -inf
    0x7fef_ffff_ffff_ffff, // f64::MAX
    0xffef_ffff_ffff_ffff, // f64::MIN
    0x0000_0000_0000_0001, // smallest subnormal
    0x8000_0000_0000_0000, // -0.0
];

/// Overwrites one float or double of a well-formed message with a special bit pattern.
fn poison_float(rng: &mut SplitMix64, data: &mut [u8]) -> bool {
    let mut positions = Vec::new();
    if fixed_width_values(data, 0, 0, &mut positions).is_none() || positions.is_empty() {
        return false;
    }
    let (at, width) = positions[rng.below(positions.len())];
    if width == 4 {
        let bits = F32_SPECIALS[rng.below(F32_SPECIALS.len())];
        data[at..at + 4].copy_from_slice(&bits.to_le_bytes());
    } else {
        let bits = F64_SPECIALS[rng.below(F64_SPECIALS.len())];
        data[at..at + 8].copy_from_slice(&bits.to_le_bytes());
    }
    true
}

/// Applies 1..=3 edits: bit flips, random bytes, overlong varint bytes, inserts, deletes,
/// truncation, duplicated slices, splices with another seed, and special floats at the
/// positions of floats.
fn mutate(rng: &mut SplitMix64, data: &mut Vec<u8>, seeds: &[Vec<u8>]) {
    for _ in 0..1 + rng.below(3) {
        let len = data.len();
        match rng.below(10) {
            0 if len > 0 => {
                let i = rng.below(len);
                data[i] ^= 1 << rng.below(8);
            }
            1 if len > 0 => {
                let i = rng.below(len);
                data[i] = rng.byte();
            }
            2 if len > 0 => {
                let i = rng.below(len);
                data[i] = 0x80 | rng.byte();
            }
            3 => {
                let i = rng.below(len + 1);
                data.insert(i, rng.byte());
            }
            4 if len > 0 => {
                data.remove(rng.below(len));
            }
            5 => data.truncate(rng.below(len + 1)),
            6 if len > 1 => {
                let start = rng.below(len);
                let end = start + rng.below(len - start) + 1;
                let slice = data[start..end].to_vec();
                let at = rng.below(data.len() + 1);
                data.splice(at..at, slice);
            }
            7 => {
                // Splice: a prefix of this packet with a suffix of another seed.
                let other = &seeds[rng.below(seeds.len())];
                let cut = rng.below(len + 1);
                let from = rng.below(other.len() + 1);
                data.truncate(cut);
                data.extend_from_slice(&other[from..]);
            }
            // Special floats are the most likely to pass the protobuf layer: weight them up.
            _ => {
                if !poison_float(rng, data) {
                    data.push(rng.byte());
                }
            }
        }
    }
}

/// One input: pure noise now and then, otherwise a mutated seed (sometimes only poisoned
/// floats, which keeps the message well-formed).
fn input(rng: &mut SplitMix64, seeds: &[Vec<u8>]) -> Vec<u8> {
    match rng.below(20) {
        0 => (0..rng.below(200)).map(|_| rng.byte()).collect(),
        1..=5 => {
            let mut data = seeds[rng.below(seeds.len())].clone();
            for _ in 0..1 + rng.below(2) {
                poison_float(rng, &mut data);
            }
            data
        }
        _ => {
            let mut data = seeds[rng.below(seeds.len())].clone();
            mutate(rng, &mut data, seeds);
            data
        }
    }
}

// --- Every float of a published frame ------------------------------------------------------

// The helpers destructure without `..`: a field added to a frame does not compile here until
// it is checked.

fn assert_finite(what: &str, value: f64, input: &[u8]) {
    assert!(
        value.is_finite(),
        "{what} = {value} in a published frame, from input {input:02x?}"
    );
}

fn assert_camera_frame_finite(f: &CameraFrame, input: &[u8]) {
    let CameraFrame {
        header: _,
        t_capture,
        camera_id: _,
        frame_number: _,
        ball_count: _,
        blue_count: _,
        yellow_count: _,
        _reserved: _,
        balls,
        blue,
        yellow,
    } = f;
    assert_finite("t_capture", *t_capture, input);
    for BallDetectionFrame { x, y, z, confidence } in balls {
        for (what, v) in [
            ("ball x", x),
            ("ball y", y),
            ("ball z", z),
            ("ball confidence", confidence),
        ] {
            assert_finite(what, f64::from(*v), input);
        }
    }
    for RobotDetectionFrame {
        id: _,
        has_orientation: _,
        x,
        y,
        orientation,
        confidence,
    } in blue.iter().chain(yellow.iter())
    {
        for (what, v) in [
            ("robot x", x),
            ("robot y", y),
            ("robot orientation", orientation),
            ("robot confidence", confidence),
        ] {
            assert_finite(what, f64::from(*v), input);
        }
    }
}

fn assert_geometry_frame_finite(f: &GeometryFrame, input: &[u8]) {
    let GeometryFrame {
        header: _,
        field,
        has_ball_model: _,
        _reserved: _,
        acc_slide,
        acc_roll,
        k_switch,
    } = f;
    let FieldFrame {
        length,
        width,
        goal_width,
        goal_depth,
        goal_height,
        boundary_width,
        boundary_width_goal_line,
        defense_depth,
        defense_width,
        center_circle_radius,
        line_thickness,
        goal_center_to_penalty_mark,
    } = field;
    for (what, v) in [
        ("field length", length),
        ("field width", width),
        ("goal width", goal_width),
        ("goal depth", goal_depth),
        ("goal height", goal_height),
        ("boundary width", boundary_width),
        ("boundary width at the goal line", boundary_width_goal_line),
        ("defense depth", defense_depth),
        ("defense width", defense_width),
        ("centre circle radius", center_circle_radius),
        ("line thickness", line_thickness),
        ("goal centre to penalty mark", goal_center_to_penalty_mark),
        ("acc_slide", acc_slide),
        ("acc_roll", acc_roll),
        ("k_switch", k_switch),
    ] {
        assert_finite(what, *v, input);
    }
}

fn assert_game_state_frame_finite(f: &GameStateFrame, input: &[u8]) {
    let GameStateFrame {
        header: _,
        command: _,
        previous_command: _,
        command_counter: _,
        stage: _,
        blue_score: _,
        yellow_score: _,
        blue_goalkeeper: _,
        yellow_goalkeeper: _,
        blue_on_positive_half: _,
        has_designated_position: _,
        designated_x,
        designated_y,
        received: _,
        blue_max_robots: _,
        yellow_max_robots: _,
        _reserved: _,
    } = f;
    assert_finite("designated x", *designated_x, input);
    assert_finite("designated y", *designated_y, input);
}

fn header(seq: u64) -> FrameHeader {
    FrameHeader {
        seq,
        origin_ns: 5_000_000_000 + seq,
        publish_ns: 5_000_000_100 + seq,
    }
}

/// The frames the process publishes for a decoded wrapper packet, as in `read_vision`.
fn publish_vision(
    seq: u64,
    detection: Option<&CameraDetections>,
    geometry: Option<&(Field, Option<BallModel>)>,
    input: &[u8],
) {
    if let Some(d) = detection {
        assert_camera_frame_finite(&CameraFrame::new(header(seq), d), input);
    }
    if let Some((field, model)) = geometry {
        assert_geometry_frame_finite(&GeometryFrame::new(header(seq), field, model.as_ref()), input);
    }
}

/// The frame the process publishes after every accepted referee packet, as in `read_referee`.
fn publish_referee(seq: u64, state: &GameState, input: &[u8]) {
    assert_game_state_frame_finite(&GameStateFrame::new(header(seq), state), input);
}

#[derive(Debug, Default)]
struct Tally {
    ok: usize,
    oversized: usize,
    malformed: usize,
    out_of_range: usize,
}

impl Tally {
    fn rejected(&mut self, e: &Rejected) {
        match e {
            Rejected::Oversized(_) => self.oversized += 1,
            Rejected::Malformed(_) => self.malformed += 1,
            Rejected::OutOfRange(_) => self.out_of_range += 1,
        }
    }
}

#[test]
fn the_seeds_decode_into_finite_frames() {
    for seed in wrapper_seeds() {
        let packet = decode_vision(&seed, 10.0, MAX_BYTES).expect("valid wrapper");
        assert!(packet.detection.is_some() || packet.geometry.is_some());
        publish_vision(1, packet.detection.as_ref(), packet.geometry.as_ref(), &seed);
        let mut floats = Vec::new();
        fixed_width_values(&seed, 0, 0, &mut floats).expect("a well-formed message");
        assert!(
            floats.len() >= 10,
            "the walker finds the floats of the seed: {floats:?}"
        );
    }
    let mut tracker = RefereeTracker::default();
    for seed in referee_seeds() {
        tracker.apply(&seed, MAX_BYTES).expect("valid referee packet");
        publish_referee(1, tracker.state(), &seed);
    }
    let designated = tracker
        .state()
        .designated_position
        .expect("the last seed names a position");
    assert_eq!((designated.x, designated.y), (0.0, 0.0));
}

#[test]
fn random_and_mutated_vision_packets_never_publish_a_non_finite_number() {
    let seeds = wrapper_seeds();
    let mut rng = SplitMix64(0x5eed_0f15_1000_0001);
    let mut tally = Tally::default();
    let (mut detections, mut geometries, mut models) = (0, 0, 0);
    for case in 0..CASES {
        let bytes = input(&mut rng, &seeds);
        let received = case as f64 / 60.0;
        match decode_vision(&bytes, received, MAX_BYTES) {
            Ok(packet) => {
                tally.ok += 1;
                detections += usize::from(packet.detection.is_some());
                geometries += usize::from(packet.geometry.is_some());
                models += usize::from(packet.geometry.as_ref().is_some_and(|(_, m)| m.is_some()));
                publish_vision(case as u64, packet.detection.as_ref(), packet.geometry.as_ref(), &bytes);
            }
            Err(e) => tally.rejected(&e),
        }
    }
    // Oversized packets never reach the decoder.
    let huge = vec![0u8; MAX_BYTES + 1];
    assert_eq!(
        decode_vision(&huge, 0.0, MAX_BYTES),
        Err(Rejected::Oversized(MAX_BYTES + 1))
    );
    println!("vision: {tally:?}, detections {detections}, geometries {geometries}, ball models {models}");
    // The mutations must keep exercising the success path and the range checks, or this test
    // would pass without testing anything.
    assert!(tally.ok >= CASES / 10, "too few inputs decoded: {tally:?}");
    assert!(
        detections >= CASES / 20 && geometries >= CASES / 20,
        "{detections} {geometries}"
    );
    assert!(models >= CASES / 50, "{models} geometries with a ball model");
    assert!(
        tally.out_of_range >= CASES / 50,
        "non-finite values rarely reached the checks: {tally:?}"
    );
    assert!(tally.malformed >= CASES / 20, "{tally:?}");
}

#[test]
fn random_and_mutated_referee_packets_never_publish_a_non_finite_number() {
    let seeds = referee_seeds();
    let mut rng = SplitMix64(0x5eed_0f15_1000_0002);
    let mut tally = Tally::default();
    let mut designated = 0;
    // One tracker for the whole run, as in the process: state carries over between packets.
    let mut tracker = RefereeTracker::default();
    for case in 0..CASES {
        let bytes = input(&mut rng, &seeds);
        match tracker.apply(&bytes, MAX_BYTES) {
            Ok(_) => {
                tally.ok += 1;
                designated += usize::from(tracker.state().designated_position.is_some());
                publish_referee(case as u64, tracker.state(), &bytes);
            }
            Err(e) => tally.rejected(&e),
        }
        // A fresh tracker now and then: the first packet takes another path.
        if case % 1000 == 999 {
            tracker = RefereeTracker::default();
        }
    }
    println!("referee: {tally:?}, with a designated position {designated}");
    assert!(tally.ok >= CASES / 10, "too few inputs decoded: {tally:?}");
    assert!(
        designated >= CASES / 50,
        "{designated} packets with a designated position"
    );
    assert!(tally.malformed >= CASES / 20, "{tally:?}");
}
