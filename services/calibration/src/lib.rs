//! Calibration: the models the stack predicts with, fitted to what a real field did.
//!
//! `supervisor calibrate --log FILE` reads an SSL log (`supervisor run --record-log`, or any
//! log player's file), fits the two-phase ball model to the kicks in it (`ball`), and prints
//! the `[estimator.ball_model]` lines to paste into the stack's configuration. The fitting
//! works on domain types alone; `recording` turns a log into camera frames.

pub mod ball;
pub mod recording;

pub use ball::{calibrate, BallCalibration, FreeRun, RunFit};
pub use recording::{camera_frames, RecordingError};

/// The ball model fitted to the kicks in the SSL log at `path`.
pub fn ball_from_log(path: &std::path::Path) -> Result<BallCalibration, RecordingError> {
    let frames = camera_frames(path)?;
    let count = frames.len();
    calibrate(&frames).ok_or_else(|| RecordingError::NoKicks {
        path: path.to_path_buf(),
        frames: count,
    })
}
