use super::{fill, finite, keep_finite, valid, Checked, FrameHeader};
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

pin_layout!(BallDetectionFrame, size 16, { x: 0, y: 4, z: 8, confidence: 12 });
pin_layout!(RobotDetectionFrame, size 24, {
    id: 0,
    has_orientation: 4,
    x: 8,
    y: 12,
    orientation: 16,
    confidence: 20,
});
pin_layout!(CameraFrame, size 56 + 16 * MAX_BALLS + 2 * 24 * MAX_ROBOTS, {
    header: 0,
    t_capture: 24,
    camera_id: 32,
    frame_number: 36,
    ball_count: 40,
    blue_count: 44,
    yellow_count: 48,
    _reserved: 52,
    balls: 56,
    blue: 56 + 16 * MAX_BALLS,
    yellow: 56 + 16 * MAX_BALLS + 24 * MAX_ROBOTS,
});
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
        pos: Vec2::new(r.x as f64, r.y as f64),
        orientation: (r.has_orientation != 0).then_some(r.orientation as f64),
        confidence: r.confidence as f64,
    }
}

fn robot_numbers(r: &RobotDetection) -> [f64; 4] {
    [r.pos.x, r.pos.y, r.orientation.unwrap_or(0.0), r.confidence]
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

impl From<&CameraFrame> for Checked<CameraDetections> {
    /// Robots and balls with a non-finite number are dropped and counted.
    fn from(f: &CameraFrame) -> Checked<CameraDetections> {
        let balls = keep_finite(
            valid(&f.balls, f.ball_count).iter().map(|b| BallDetection {
                pos: Vec2::new(b.x as f64, b.y as f64),
                z: b.z as f64,
                confidence: b.confidence as f64,
            }),
            |b| [b.pos.x, b.pos.y, b.z, b.confidence],
        );
        let robots = |list, count| keep_finite(valid(list, count).iter().map(robot_detection), robot_numbers);
        let (blue, yellow) = (robots(&f.blue, f.blue_count), robots(&f.yellow, f.yellow_count));
        Checked {
            value: CameraDetections {
                camera_id: f.camera_id,
                frame_number: f.frame_number,
                t_capture: finite(f.t_capture),
                received: f.header.origin_ns as f64 * 1e-9,
                balls: balls.value,
                blue: blue.value,
                yellow: yellow.value,
            },
            dropped: balls.dropped + blue.dropped + yellow.dropped,
        }
    }
}

impl From<&CameraFrame> for CameraDetections {
    /// As `Checked<CameraDetections>`, without the count.
    fn from(f: &CameraFrame) -> CameraDetections {
        Checked::<CameraDetections>::from(f).value
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use domain::vision::{BallDetection, RobotDetection};

    fn robot(id: u8, x: f64) -> RobotDetection {
        RobotDetection {
            id,
            pos: Vec2::new(x, 1.0),
            orientation: Some(0.5),
            confidence: 0.9,
        }
    }

    fn detections() -> CameraDetections {
        CameraDetections {
            camera_id: 2,
            balls: vec![
                BallDetection {
                    pos: Vec2::new(1.0, 2.0),
                    z: 0.0,
                    confidence: 0.8,
                },
                BallDetection {
                    pos: Vec2::new(-1.0, 0.5),
                    z: 0.0,
                    confidence: 0.7,
                },
            ],
            blue: vec![robot(1, 1.0), robot(2, 2.0)],
            yellow: vec![robot(3, -1.0)],
            ..CameraDetections::default()
        }
    }

    /// What is left of a frame (ball x, blue ids, yellow ids) and how many were dropped.
    type Left = (Vec<f64>, Vec<u8>, Vec<u8>, u32);

    /// Corrupts numbers of the frame of `detections()`, then reads it.
    fn read_with(corrupt: impl Fn(&mut CameraFrame)) -> Left {
        let mut frame = CameraFrame::new(FrameHeader::default(), &detections());
        corrupt(&mut frame);
        let read = Checked::<CameraDetections>::from(&frame);
        let ids = |list: &[RobotDetection]| list.iter().map(|r| r.id).collect();
        let d = &read.value;
        (
            d.balls.iter().map(|b| b.pos.x).collect(),
            ids(&d.blue),
            ids(&d.yellow),
            read.dropped,
        )
    }

    #[test]
    fn a_non_finite_number_drops_that_robot_or_ball_and_counts_it() {
        type Corrupt = fn(&mut CameraFrame);
        let cases: [(&str, Corrupt, Left); 7] = [
            ("nothing", |_| {}, (vec![1.0, -1.0], vec![1, 2], vec![3], 0)),
            (
                "ball 0 x",
                |f| f.balls[0].x = f32::NAN,
                (vec![-1.0], vec![1, 2], vec![3], 1),
            ),
            (
                "ball 1 z",
                |f| f.balls[1].z = f32::INFINITY,
                (vec![1.0], vec![1, 2], vec![3], 1),
            ),
            (
                "blue 2 y",
                |f| f.blue[1].y = f32::NEG_INFINITY,
                (vec![1.0, -1.0], vec![1], vec![3], 1),
            ),
            (
                "blue 1 orientation",
                |f| f.blue[0].orientation = f32::NAN,
                (vec![1.0, -1.0], vec![2], vec![3], 1),
            ),
            (
                "yellow 3 confidence",
                |f| f.yellow[0].confidence = f32::NAN,
                (vec![1.0, -1.0], vec![1, 2], vec![], 1),
            ),
            (
                "an orientation not sent is not read",
                |f| {
                    f.yellow[0].has_orientation = 0;
                    f.yellow[0].orientation = f32::NAN;
                },
                (vec![1.0, -1.0], vec![1, 2], vec![3], 0),
            ),
        ];
        for (what, corrupt, expect) in cases {
            assert_eq!(read_with(corrupt), expect, "{what}");
        }
    }
}
