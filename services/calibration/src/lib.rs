//! Calibration: the models the stack predicts with, fitted to what a real field did.
//!
//! `supervisor calibrate --log FILE` reads an SSL log (`supervisor run --record-log`, or any
//! log player's file), fits the two-phase ball model to the kicks in it (`ball`) and, when radio
//! recorded the commands it sent beside it (`FILE.commands`, `radio::command_log`), the robots'
//! command latency, velocity lag and acceleration limit to the velocity steps in them
//! (`robots`), and prints the configuration lines to paste. The fitting works on domain types
//! alone; `recording` turns the files into camera frames and commands.

pub mod ball;
pub mod recording;
pub mod robots;

pub use ball::{calibrate, BallCalibration, FreeRun, RunFit};
pub use recording::{camera_frames, commands, RecordingError};
pub use robots::{RobotCalibration, RobotFit, StepFit};

use std::path::Path;

/// The ball model fitted to the kicks in the SSL log at `path`.
pub fn ball_from_log(path: &Path) -> Result<BallCalibration, RecordingError> {
    let frames = camera_frames(path)?;
    ball_from_frames(path, &frames)
}

fn ball_from_frames(
    path: &Path,
    frames: &[domain::vision::CameraDetections],
) -> Result<BallCalibration, RecordingError> {
    calibrate(frames).ok_or_else(|| RecordingError::NoKicks {
        path: path.to_path_buf(),
        frames: frames.len(),
    })
}

/// The robots fitted to the SSL log at `path` and the commands file beside it, the captures
/// placed with the configured `vision_latency` (s, `estimator.vision_latency_ms`).
pub fn robots_from_log(path: &Path, vision_latency: f64) -> Result<RobotCalibration, RecordingError> {
    let frames = camera_frames(path)?;
    robots_from_frames(path, &frames, vision_latency)
}

fn robots_from_frames(
    path: &Path,
    frames: &[domain::vision::CameraDetections],
    vision_latency: f64,
) -> Result<RobotCalibration, RecordingError> {
    let (team, sent) = commands(path)?;
    let count = sent.len();
    robots::calibrate(frames, team, &sent, vision_latency).ok_or_else(|| RecordingError::NoSteps {
        path: radio::command_log::sidecar_path(path),
        commands: count,
    })
}

/// Both parts of a calibration: each fitted, or why not.
#[derive(Debug)]
pub struct LogCalibration {
    pub frames: usize,
    pub ball: Result<BallCalibration, RecordingError>,
    pub robots: Result<RobotCalibration, RecordingError>,
}

impl LogCalibration {
    /// The configuration lines of what was fitted (empty if nothing was).
    pub fn config_lines(&self) -> String {
        let mut out = String::new();
        if let Ok(robots) = &self.robots {
            out.push_str("[estimator]\n");
            out.push_str(&robots.estimator_lines());
        }
        if let Ok(ball) = &self.ball {
            if !out.is_empty() {
                out.push('\n');
            }
            out.push_str(&ball.config_lines());
        }
        if let Ok(robots) = &self.robots {
            out.push_str("\n[motion]\n");
            out.push_str(&robots.motion_lines());
        }
        out
    }
}

/// The ball and the robots fitted to the SSL log at `path` (and its commands file): an error
/// only when the log itself cannot be read.
pub fn calibrate_log(path: &Path, vision_latency: f64) -> Result<LogCalibration, RecordingError> {
    let frames = camera_frames(path)?;
    Ok(LogCalibration {
        frames: frames.len(),
        ball: ball_from_frames(path, &frames),
        robots: robots_from_frames(path, &frames, vision_latency),
    })
}
