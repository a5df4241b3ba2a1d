use super::{fill, finite, valid, FrameHeader};
use crate::{MAX_BALLS, MAX_ROBOTS};
use domain::vision::{BallDetection, CameraDetections, RobotDetection};
use domain::Vec2;
use iceoryx2::prelude::ZeroCopySend;

#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct BallDetectionFrame {
    pub x: f32,
    pub y: f32,
    pub z: f32,
    pub confidence: f32,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct RobotDetectionFrame {
    pub id: u32,
    pub has_orientation: u32,
    pub x: f32,
    pub y: f32,
    pub orientation: f32,
    pub confidence: f32,
}

/// One camera packet's detections (vision -> estimator), in metres, vision coordinates.
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
#[repr(C)]
#[type_name("ssl.CameraFrame.v1")]
pub struct CameraFrame {
    pub header: FrameHeader,
    pub t_capture: f64,
    pub camera_id: u32,
    pub frame_number: u32,
    pub ball_count: u32,
    pub blue_count: u32,
    pub yellow_count: u32,
    pub _reserved: u32,
    pub balls: [BallDetectionFrame; MAX_BALLS],
    pub blue: [RobotDetectionFrame; MAX_ROBOTS],
    pub yellow: [RobotDetectionFrame; MAX_ROBOTS],
}

const _: () = assert!(core::mem::size_of::<CameraFrame>() == 24 + 8 + 24 + 16 * MAX_BALLS + 2 * 24 * MAX_ROBOTS);
const _: () = assert!(core::mem::align_of::<CameraFrame>() == 8);

fn robot_frame(r: &RobotDetection) -> RobotDetectionFrame {
    RobotDetectionFrame {
        id: r.id as u32,
        has_orientation: r.orientation.is_some() as u32,
        x: r.pos.x as f32,
        y: r.pos.y as f32,
        orientation: r.orientation.unwrap_or(0.0) as f32,
        confidence: r.confidence as f32,
    }
}

fn robot_detection(r: &RobotDetectionFrame) -> RobotDetection {
    RobotDetection {
        id: r.id.min(u8::MAX as u32) as u8,
        pos: Vec2::new(finite(r.x as f64), finite(r.y as f64)),
        orientation: (r.has_orientation != 0).then_some(finite(r.orientation as f64)),
        confidence: finite(r.confidence as f64),
    }
}

impl CameraFrame {
    /// Fills a frame from detections; more than the capacity are dropped (highest index first).
    pub fn new(header: FrameHeader, d: &CameraDetections) -> CameraFrame {
        let mut f = CameraFrame {
            header,
            t_capture: d.t_capture,
            camera_id: d.camera_id,
            frame_number: d.frame_number,
            ..Default::default()
        };
        f.ball_count = fill(&mut f.balls, &d.balls, |b| BallDetectionFrame {
            x: b.pos.x as f32,
            y: b.pos.y as f32,
            z: b.z as f32,
            confidence: b.confidence as f32,
        });
        f.blue_count = fill(&mut f.blue, &d.blue, robot_frame);
        f.yellow_count = fill(&mut f.yellow, &d.yellow, robot_frame);
        f
    }
}

impl From<&CameraFrame> for CameraDetections {
    fn from(f: &CameraFrame) -> CameraDetections {
        CameraDetections {
            camera_id: f.camera_id,
            frame_number: f.frame_number,
            t_capture: finite(f.t_capture),
            received: f.header.origin_ns as f64 * 1e-9,
            balls: valid(&f.balls, f.ball_count)
                .iter()
                .map(|b| BallDetection {
                    pos: Vec2::new(finite(b.x as f64), finite(b.y as f64)),
                    z: finite(b.z as f64),
                    confidence: finite(b.confidence as f64),
                })
                .collect(),
            blue: valid(&f.blue, f.blue_count).iter().map(robot_detection).collect(),
            yellow: valid(&f.yellow, f.yellow_count).iter().map(robot_detection).collect(),
        }
    }
}
