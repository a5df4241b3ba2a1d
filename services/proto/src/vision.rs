//! SSL-Vision messages: the wrapper packet with detection frames and field geometry.
//!
//! Distances are millimetres and angles radians, as on the wire.

use crate::known_opt;

/// Who produced an [`SslWrapperPacket`] (`SSL_Source`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum SslSource {
    /// Source not given.
    Unknown = 0,
    /// Some other producer.
    Other = 1,
    /// The real SSL-Vision system.
    SslVision = 2,
    /// A vision processor other than SSL-Vision.
    VisionProcessor = 3,
    /// The grSim simulator.
    Grsim = 4,
    /// The ER-Force simulator.
    ErforceSim = 5,
}

/// Top-level vision packet (`SSL_WrapperPacket`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct SslWrapperPacket {
    /// One camera's detections.
    #[prost(message, optional, tag = "1")]
    pub detection: Option<SslDetectionFrame>,
    /// Field geometry and calibration, sent a few times a second.
    #[prost(message, optional, tag = "2")]
    pub geometry: Option<SslGeometryData>,
    /// Raw [`SslSource`] value.
    #[prost(enumeration = "SslSource", optional, tag = "3")]
    pub source: Option<i32>,
}

impl SslWrapperPacket {
    /// The source, `None` if unset or unknown to this crate.
    pub fn known_source(&self) -> Option<SslSource> {
        known_opt(self.source)
    }
}

/// One camera frame (`SSL_DetectionFrame`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct SslDetectionFrame {
    /// Per-camera frame counter.
    #[prost(uint32, required, tag = "1")]
    pub frame_number: u32,
    /// Capture time, seconds (simulator time for grSim).
    #[prost(double, required, tag = "2")]
    pub t_capture: f64,
    /// Send time, seconds.
    #[prost(double, required, tag = "3")]
    pub t_sent: f64,
    /// Camera that produced this frame.
    #[prost(uint32, required, tag = "4")]
    pub camera_id: u32,
    /// Detected balls.
    #[prost(message, repeated, tag = "5")]
    pub balls: Vec<SslDetectionBall>,
    /// Detected yellow robots.
    #[prost(message, repeated, tag = "6")]
    pub robots_yellow: Vec<SslDetectionRobot>,
    /// Detected blue robots.
    #[prost(message, repeated, tag = "7")]
    pub robots_blue: Vec<SslDetectionRobot>,
    /// Capture time in the camera's own clock, seconds.
    #[prost(double, optional, tag = "8")]
    pub t_capture_camera: Option<f64>,
}

/// One ball detection (`SSL_DetectionBall`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct SslDetectionBall {
    /// Detection confidence.
    #[prost(float, required, tag = "1")]
    pub confidence: f32,
    /// Blob area, pixels.
    #[prost(uint32, optional, tag = "2")]
    pub area: Option<u32>,
    /// Position x, mm.
    #[prost(float, required, tag = "3")]
    pub x: f32,
    /// Position y, mm.
    #[prost(float, required, tag = "4")]
    pub y: f32,
    /// Height, mm.
    #[prost(float, optional, tag = "5")]
    pub z: Option<f32>,
    /// Image x, pixels.
    #[prost(float, required, tag = "6")]
    pub pixel_x: f32,
    /// Image y, pixels.
    #[prost(float, required, tag = "7")]
    pub pixel_y: f32,
}

/// One robot detection (`SSL_DetectionRobot`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct SslDetectionRobot {
    /// Detection confidence.
    #[prost(float, required, tag = "1")]
    pub confidence: f32,
    /// Robot id within its team.
    #[prost(uint32, optional, tag = "2")]
    pub robot_id: Option<u32>,
    /// Position x, mm.
    #[prost(float, required, tag = "3")]
    pub x: f32,
    /// Position y, mm.
    #[prost(float, required, tag = "4")]
    pub y: f32,
    /// Heading, rad.
    #[prost(float, optional, tag = "5")]
    pub orientation: Option<f32>,
    /// Image x, pixels.
    #[prost(float, required, tag = "6")]
    pub pixel_x: f32,
    /// Image y, pixels.
    #[prost(float, required, tag = "7")]
    pub pixel_y: f32,
    /// Height of the robot's marker, mm.
    #[prost(float, optional, tag = "8")]
    pub height: Option<f32>,
}

/// Field size, camera calibrations and ball models (`SSL_GeometryData`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct SslGeometryData {
    /// Field dimensions and markings.
    #[prost(message, required, tag = "1")]
    pub field: SslGeometryFieldSize,
    /// One calibration per camera.
    #[prost(message, repeated, tag = "2")]
    pub calib: Vec<SslGeometryCameraCalibration>,
    /// Ball motion models.
    #[prost(message, optional, tag = "3")]
    pub models: Option<SslGeometryModels>,
}

/// Field dimensions in mm (`SSL_GeometryFieldSize`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct SslGeometryFieldSize {
    /// Length between goal lines, mm.
    #[prost(int32, required, tag = "1")]
    pub field_length: i32,
    /// Width between touch lines, mm.
    #[prost(int32, required, tag = "2")]
    pub field_width: i32,
    /// Inner goal width, mm.
    #[prost(int32, required, tag = "3")]
    pub goal_width: i32,
    /// Inner goal depth, mm.
    #[prost(int32, required, tag = "4")]
    pub goal_depth: i32,
    /// Run-off area width, mm.
    #[prost(int32, required, tag = "5")]
    pub boundary_width: i32,
    /// Straight field markings.
    #[prost(message, repeated, tag = "6")]
    pub field_lines: Vec<SslFieldLineSegment>,
    /// Arc field markings.
    #[prost(message, repeated, tag = "7")]
    pub field_arcs: Vec<SslFieldCircularArc>,
    /// Defense area depth, mm.
    #[prost(int32, optional, tag = "8")]
    pub penalty_area_depth: Option<i32>,
    /// Defense area width, mm.
    #[prost(int32, optional, tag = "9")]
    pub penalty_area_width: Option<i32>,
    /// Centre circle radius, mm.
    #[prost(int32, optional, tag = "10")]
    pub center_circle_radius: Option<i32>,
    /// Line thickness, mm.
    #[prost(int32, optional, tag = "11")]
    pub line_thickness: Option<i32>,
    /// Distance from goal centre to penalty mark, mm.
    #[prost(int32, optional, tag = "12")]
    pub goal_center_to_penalty_mark: Option<i32>,
    /// Goal height, mm.
    #[prost(int32, optional, tag = "13")]
    pub goal_height: Option<i32>,
    /// Ball radius, mm.
    #[prost(float, optional, tag = "14")]
    pub ball_radius: Option<f32>,
    /// Maximum robot radius, mm.
    #[prost(float, optional, tag = "15")]
    pub max_robot_radius: Option<f32>,
    /// Run-off behind the goal lines, mm.
    #[prost(int32, optional, tag = "16")]
    pub boundary_width_goal_line: Option<i32>,
    /// Width of the substitution area, mm.
    #[prost(int32, optional, tag = "17")]
    pub goal_substitution_area_width: Option<i32>,
}

/// A 2D float vector (`Vector2f`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Vector2f {
    /// x component.
    #[prost(float, required, tag = "1")]
    pub x: f32,
    /// y component.
    #[prost(float, required, tag = "2")]
    pub y: f32,
}

/// Which marking a line or arc is (`SSL_FieldShapeType`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum SslFieldShapeType {
    /// Not specified.
    Undefined = 0,
    /// Centre circle.
    CenterCircle = 1,
    /// Touch line at +y.
    TopTouchLine = 2,
    /// Touch line at -y.
    BottomTouchLine = 3,
    /// Goal line at -x.
    LeftGoalLine = 4,
    /// Goal line at +x.
    RightGoalLine = 5,
    /// Halfway line (x = 0).
    HalfwayLine = 6,
    /// Centre line (y = 0).
    CenterLine = 7,
    /// Front edge of the -x defense area.
    LeftPenaltyStretch = 8,
    /// Front edge of the +x defense area.
    RightPenaltyStretch = 9,
    /// -y side of the -x defense area.
    LeftFieldLeftPenaltyStretch = 10,
    /// +y side of the -x defense area.
    LeftFieldRightPenaltyStretch = 11,
    /// -y side of the +x defense area.
    RightFieldLeftPenaltyStretch = 12,
    /// +y side of the +x defense area.
    RightFieldRightPenaltyStretch = 13,
}

/// A straight field marking (`SSL_FieldLineSegment`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct SslFieldLineSegment {
    /// Marking name, e.g. `LeftPenaltyStretch`.
    #[prost(string, required, tag = "1")]
    pub name: String,
    /// Start point, mm.
    #[prost(message, required, tag = "2")]
    pub p1: Vector2f,
    /// End point, mm.
    #[prost(message, required, tag = "3")]
    pub p2: Vector2f,
    /// Line thickness, mm.
    #[prost(float, required, tag = "4")]
    pub thickness: f32,
    /// Raw [`SslFieldShapeType`] value.
    #[prost(enumeration = "SslFieldShapeType", optional, tag = "5")]
    pub r#type: Option<i32>,
}

impl SslFieldLineSegment {
    /// The shape type, `None` if unset or unknown to this crate.
    pub fn known_type(&self) -> Option<SslFieldShapeType> {
        known_opt(self.r#type)
    }
}

/// An arc field marking (`SSL_FieldCircularArc`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct SslFieldCircularArc {
    /// Marking name, e.g. `CenterCircle`.
    #[prost(string, required, tag = "1")]
    pub name: String,
    /// Centre, mm.
    #[prost(message, required, tag = "2")]
    pub center: Vector2f,
    /// Radius, mm.
    #[prost(float, required, tag = "3")]
    pub radius: f32,
    /// Start angle, rad (the arc runs counter-clockwise to `a2`).
    #[prost(float, required, tag = "4")]
    pub a1: f32,
    /// End angle, rad.
    #[prost(float, required, tag = "5")]
    pub a2: f32,
    /// Line thickness, mm.
    #[prost(float, required, tag = "6")]
    pub thickness: f32,
    /// Raw [`SslFieldShapeType`] value.
    #[prost(enumeration = "SslFieldShapeType", optional, tag = "7")]
    pub r#type: Option<i32>,
}

impl SslFieldCircularArc {
    /// The shape type, `None` if unset or unknown to this crate.
    pub fn known_type(&self) -> Option<SslFieldShapeType> {
        known_opt(self.r#type)
    }
}

/// One camera's calibration (`SSL_GeometryCameraCalibration`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct SslGeometryCameraCalibration {
    /// Camera id.
    #[prost(uint32, required, tag = "1")]
    pub camera_id: u32,
    /// Focal length, pixels.
    #[prost(float, required, tag = "2")]
    pub focal_length: f32,
    /// Principal point x, pixels.
    #[prost(float, required, tag = "3")]
    pub principal_point_x: f32,
    /// Principal point y, pixels.
    #[prost(float, required, tag = "4")]
    pub principal_point_y: f32,
    /// Radial distortion coefficient.
    #[prost(float, required, tag = "5")]
    pub distortion: f32,
    /// Rotation quaternion component 0.
    #[prost(float, required, tag = "6")]
    pub q0: f32,
    /// Rotation quaternion component 1.
    #[prost(float, required, tag = "7")]
    pub q1: f32,
    /// Rotation quaternion component 2.
    #[prost(float, required, tag = "8")]
    pub q2: f32,
    /// Rotation quaternion component 3.
    #[prost(float, required, tag = "9")]
    pub q3: f32,
    /// Translation x.
    #[prost(float, required, tag = "10")]
    pub tx: f32,
    /// Translation y.
    #[prost(float, required, tag = "11")]
    pub ty: f32,
    /// Translation z.
    #[prost(float, required, tag = "12")]
    pub tz: f32,
    /// Camera position in world x, mm.
    #[prost(float, optional, tag = "13")]
    pub derived_camera_world_tx: Option<f32>,
    /// Camera position in world y, mm.
    #[prost(float, optional, tag = "14")]
    pub derived_camera_world_ty: Option<f32>,
    /// Camera position in world z, mm.
    #[prost(float, optional, tag = "15")]
    pub derived_camera_world_tz: Option<f32>,
    /// Image width, pixels.
    #[prost(uint32, optional, tag = "16")]
    pub pixel_image_width: Option<u32>,
    /// Image height, pixels.
    #[prost(uint32, optional, tag = "17")]
    pub pixel_image_height: Option<u32>,
}

/// Ball motion models (`SSL_GeometryModels`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct SslGeometryModels {
    /// Model for rolling and sliding balls.
    #[prost(message, optional, tag = "1")]
    pub straight_two_phase: Option<BallModelStraightTwoPhase>,
    /// Model for chipped balls.
    #[prost(message, optional, tag = "2")]
    pub chip_fixed_loss: Option<BallModelChipFixedLoss>,
}

/// Two-phase straight ball model: sliding then rolling (`BallModelStraightTwoPhase`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct BallModelStraightTwoPhase {
    /// Sliding acceleration, m/s^2 (negative).
    #[prost(double, required, tag = "1")]
    pub acc_slide: f64,
    /// Rolling acceleration, m/s^2 (negative).
    #[prost(double, required, tag = "2")]
    pub acc_roll: f64,
    /// Fraction of the kick speed at which sliding turns into rolling.
    #[prost(double, required, tag = "3")]
    pub k_switch: f64,
}

/// Chip ball model with fixed damping per hop (`BallModelChipFixedLoss`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct BallModelChipFixedLoss {
    /// Horizontal damping on the first hop.
    #[prost(double, required, tag = "1")]
    pub damping_xy_first_hop: f64,
    /// Horizontal damping on later hops.
    #[prost(double, required, tag = "2")]
    pub damping_xy_other_hops: f64,
    /// Vertical damping per hop.
    #[prost(double, required, tag = "3")]
    pub damping_z: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::{assert_wire, decode, Wire};
    use prost::Message;

    fn ball() -> SslDetectionBall {
        SslDetectionBall {
            confidence: 0.9,
            area: Some(78),
            x: -1200.5,
            y: 300.25,
            z: Some(10.0),
            pixel_x: 320.0,
            pixel_y: 240.5,
        }
    }

    fn ball_wire() -> Wire {
        Wire::new()
            .float(1, 0.9)
            .uint(2, 78)
            .float(3, -1200.5)
            .float(4, 300.25)
            .float(5, 10.0)
            .float(6, 320.0)
            .float(7, 240.5)
    }

    fn robot(id: u32) -> SslDetectionRobot {
        SslDetectionRobot {
            confidence: 1.0,
            robot_id: Some(id),
            x: 100.0,
            y: -200.0,
            orientation: Some(1.5),
            pixel_x: 10.0,
            pixel_y: 20.0,
            height: Some(150.0),
        }
    }

    fn robot_wire(id: u32) -> Wire {
        Wire::new()
            .float(1, 1.0)
            .uint(2, id.into())
            .float(3, 100.0)
            .float(4, -200.0)
            .float(5, 1.5)
            .float(6, 10.0)
            .float(7, 20.0)
            .float(8, 150.0)
    }

    fn frame() -> SslDetectionFrame {
        SslDetectionFrame {
            frame_number: 4242,
            t_capture: 12.5,
            t_sent: 12.75,
            camera_id: 3,
            balls: vec![ball()],
            robots_yellow: vec![robot(1), robot(2)],
            robots_blue: vec![robot(7)],
            t_capture_camera: Some(11.0),
        }
    }

    fn frame_wire() -> Wire {
        Wire::new()
            .uint(1, 4242)
            .double(2, 12.5)
            .double(3, 12.75)
            .uint(4, 3)
            .message(5, ball_wire())
            .message(6, robot_wire(1))
            .message(6, robot_wire(2))
            .message(7, robot_wire(7))
            .double(8, 11.0)
    }

    fn vec2(x: f32, y: f32) -> (Vector2f, Wire) {
        (Vector2f { x, y }, Wire::new().float(1, x).float(2, y))
    }

    #[test]
    fn detection_ball_robot_and_frame_match_the_field_numbers() {
        assert_wire(&ball(), ball_wire());
        assert_wire(&robot(5), robot_wire(5));
        assert_wire(&frame(), frame_wire());
    }

    #[test]
    fn optional_fields_absent_are_not_on_the_wire() {
        let minimal = SslDetectionBall {
            confidence: 0.5,
            area: None,
            x: 1.0,
            y: 2.0,
            z: None,
            pixel_x: 3.0,
            pixel_y: 4.0,
        };
        let wire = Wire::new()
            .float(1, 0.5)
            .float(3, 1.0)
            .float(4, 2.0)
            .float(6, 3.0)
            .float(7, 4.0);
        assert_wire(&minimal, wire);
    }

    #[test]
    fn vector_line_and_arc() {
        let (p, p_wire) = vec2(-4500.0, 3000.0);
        assert_wire(&p, p_wire.clone());
        let (q, q_wire) = vec2(4500.0, 3000.0);
        let line = SslFieldLineSegment {
            name: "TopTouchLine".into(),
            p1: p.clone(),
            p2: q,
            thickness: 10.0,
            r#type: Some(SslFieldShapeType::TopTouchLine as i32),
        };
        let line_wire = Wire::new()
            .string(1, "TopTouchLine")
            .message(2, p_wire.clone())
            .message(3, q_wire)
            .float(4, 10.0)
            .int(5, 2);
        assert_wire(&line, line_wire);
        assert_eq!(line.known_type(), Some(SslFieldShapeType::TopTouchLine));

        let arc = SslFieldCircularArc {
            name: "CenterCircle".into(),
            center: p,
            radius: 500.0,
            a1: 0.0,
            a2: 6.25,
            thickness: 10.0,
            r#type: Some(SslFieldShapeType::CenterCircle as i32),
        };
        let arc_wire = Wire::new()
            .string(1, "CenterCircle")
            .message(2, p_wire)
            .float(3, 500.0)
            .float(4, 0.0)
            .float(5, 6.25)
            .float(6, 10.0)
            .int(7, 1);
        assert_wire(&arc, arc_wire);
    }

    fn field_size() -> (SslGeometryFieldSize, Wire) {
        let (p, p_wire) = vec2(0.0, -3000.0);
        let (q, q_wire) = vec2(0.0, 3000.0);
        let line = SslFieldLineSegment {
            name: "HalfwayLine".into(),
            p1: p.clone(),
            p2: q,
            thickness: 10.0,
            r#type: Some(SslFieldShapeType::HalfwayLine as i32),
        };
        let line_wire = Wire::new()
            .string(1, "HalfwayLine")
            .message(2, p_wire.clone())
            .message(3, q_wire)
            .float(4, 10.0)
            .int(5, 6);
        let arc = SslFieldCircularArc {
            name: "CenterCircle".into(),
            center: p,
            radius: 500.0,
            a1: 0.0,
            a2: 3.0,
            thickness: 10.0,
            r#type: None,
        };
        let arc_wire = Wire::new()
            .string(1, "CenterCircle")
            .message(2, p_wire)
            .float(3, 500.0)
            .float(4, 0.0)
            .float(5, 3.0)
            .float(6, 10.0);
        let size = SslGeometryFieldSize {
            field_length: 9000,
            field_width: 6000,
            goal_width: 1000,
            goal_depth: 180,
            boundary_width: 300,
            field_lines: vec![line],
            field_arcs: vec![arc],
            penalty_area_depth: Some(1000),
            penalty_area_width: Some(2000),
            center_circle_radius: Some(500),
            line_thickness: Some(10),
            goal_center_to_penalty_mark: Some(6000),
            goal_height: Some(160),
            ball_radius: Some(21.5),
            max_robot_radius: Some(90.0),
            boundary_width_goal_line: Some(300),
            goal_substitution_area_width: Some(-1),
        };
        let wire = Wire::new()
            .int(1, 9000)
            .int(2, 6000)
            .int(3, 1000)
            .int(4, 180)
            .int(5, 300)
            .message(6, line_wire)
            .message(7, arc_wire)
            .int(8, 1000)
            .int(9, 2000)
            .int(10, 500)
            .int(11, 10)
            .int(12, 6000)
            .int(13, 160)
            .float(14, 21.5)
            .float(15, 90.0)
            .int(16, 300)
            .int(17, -1);
        (size, wire)
    }

    fn calibration() -> (SslGeometryCameraCalibration, Wire) {
        let calib = SslGeometryCameraCalibration {
            camera_id: 2,
            focal_length: 500.0,
            principal_point_x: 390.0,
            principal_point_y: 290.0,
            distortion: 0.5,
            q0: 0.1,
            q1: 0.2,
            q2: 0.3,
            q3: 0.4,
            tx: 1.0,
            ty: 2.0,
            tz: 3500.0,
            derived_camera_world_tx: Some(-2250.0),
            derived_camera_world_ty: Some(1500.0),
            derived_camera_world_tz: Some(4000.0),
            pixel_image_width: Some(780),
            pixel_image_height: Some(580),
        };
        let wire = Wire::new()
            .uint(1, 2)
            .float(2, 500.0)
            .float(3, 390.0)
            .float(4, 290.0)
            .float(5, 0.5)
            .float(6, 0.1)
            .float(7, 0.2)
            .float(8, 0.3)
            .float(9, 0.4)
            .float(10, 1.0)
            .float(11, 2.0)
            .float(12, 3500.0)
            .float(13, -2250.0)
            .float(14, 1500.0)
            .float(15, 4000.0)
            .uint(16, 780)
            .uint(17, 580);
        (calib, wire)
    }

    fn models() -> (SslGeometryModels, Wire) {
        let models = SslGeometryModels {
            straight_two_phase: Some(BallModelStraightTwoPhase {
                acc_slide: -3.0,
                acc_roll: -0.26,
                k_switch: 0.64,
            }),
            chip_fixed_loss: Some(BallModelChipFixedLoss {
                damping_xy_first_hop: 0.75,
                damping_xy_other_hops: 0.95,
                damping_z: 0.5,
            }),
        };
        let wire = Wire::new()
            .message(1, Wire::new().double(1, -3.0).double(2, -0.26).double(3, 0.64))
            .message(2, Wire::new().double(1, 0.75).double(2, 0.95).double(3, 0.5));
        (models, wire)
    }

    #[test]
    fn geometry_parts_match_the_field_numbers() {
        let (size, size_wire) = field_size();
        assert_wire(&size, size_wire);
        let (calib, calib_wire) = calibration();
        assert_wire(&calib, calib_wire);
        let (models, models_wire) = models();
        assert_wire(&models, models_wire);
        let straight = models.straight_two_phase.clone().unwrap();
        assert_wire(&straight, Wire::new().double(1, -3.0).double(2, -0.26).double(3, 0.64));
    }

    #[test]
    fn wrapper_with_detection_and_geometry() {
        let (size, size_wire) = field_size();
        let (calib, calib_wire) = calibration();
        let (models, models_wire) = models();
        let geometry = SslGeometryData {
            field: size,
            calib: vec![calib],
            models: Some(models),
        };
        let geometry_wire = Wire::new()
            .message(1, size_wire)
            .message(2, calib_wire)
            .message(3, models_wire);
        assert_wire(&geometry, geometry_wire.clone());

        let packet = SslWrapperPacket {
            detection: Some(frame()),
            geometry: Some(geometry),
            source: Some(SslSource::Grsim as i32),
        };
        let wire = Wire::new().message(1, frame_wire()).message(2, geometry_wire).int(3, 4);
        assert_wire(&packet, wire);
        assert_eq!(packet.known_source(), Some(SslSource::Grsim));
    }

    #[test]
    fn wrapper_tolerates_unknown_fields_and_enum_values() {
        let wire = Wire::new()
            .message(1, frame_wire().unknown_fields())
            .int(3, 42)
            .unknown_fields();
        let packet: SslWrapperPacket = decode(wire);
        assert_eq!(packet.detection, Some(frame()));
        assert_eq!(packet.source, Some(42));
        assert_eq!(packet.known_source(), None);
        // prost's own accessor falls back to the first variant.
        assert_eq!(packet.source(), SslSource::Unknown);
        // Unknown fields are dropped, the unknown enum value is kept.
        assert_eq!(
            packet.encode_to_vec(),
            Wire::new().message(1, frame_wire()).int(3, 42).build()
        );
    }

    #[test]
    fn empty_packet_and_truncated_packet() {
        let empty = SslWrapperPacket::decode(&[][..]).unwrap();
        assert_eq!(empty.detection, None);
        assert_eq!(empty.known_source(), None);
        let bytes = Wire::new().message(1, frame_wire()).build();
        assert!(SslWrapperPacket::decode(&bytes[..bytes.len() - 1]).is_err());
    }
}
