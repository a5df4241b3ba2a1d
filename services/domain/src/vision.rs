//! One camera's detections, in vision coordinates (m, absolute field, not team-relative).

use crate::Vec2;

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BallDetection {
    pub pos: Vec2,
    pub z: f64,
    pub confidence: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RobotDetection {
    pub id: u8,
    pub pos: Vec2,
    pub orientation: Option<f64>,
    pub confidence: f64,
}

/// The detections of one camera packet.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CameraDetections {
    pub camera_id: u32,
    pub frame_number: u32,
    /// Capture time on the vision system's clock (s).
    pub t_capture: f64,
    /// Stack time (s, monotonic) at which the packet was received.
    pub received: f64,
    pub balls: Vec<BallDetection>,
    pub blue: Vec<RobotDetection>,
    pub yellow: Vec<RobotDetection>,
}
