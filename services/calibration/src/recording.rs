//! Camera frames from an SSL log file: its vision records decoded as the vision stage does.

use domain::vision::CameraDetections;
use proto::log::{LogError, LogReader, MessageType};
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

/// The largest vision packet taken (bytes), as the vision stage's default.
const MAX_PACKET_BYTES: usize = 64 * 1024;

#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    #[error("{}: {source}", path.display())]
    Open { path: PathBuf, source: std::io::Error },
    #[error("{}: not a readable SSL log ({source}); a .log.gz must be unpacked first", path.display())]
    Log { path: PathBuf, source: LogError },
    #[error("{}: no camera frames in it", path.display())]
    NoFrames { path: PathBuf },
    #[error(
        "{}: no kick to fit in {frames} camera frames (a ball lying still for a quarter of a second, \
         then kicked and running free for half a second)",
        path.display()
    )]
    NoKicks { path: PathBuf, frames: usize },
}

/// Every camera frame in the log, in file order. Records that do not decode (other message
/// types, malformed packets) are skipped.
pub fn camera_frames(path: &Path) -> Result<Vec<CameraDetections>, RecordingError> {
    let file = File::open(path).map_err(|source| RecordingError::Open {
        path: path.to_path_buf(),
        source,
    })?;
    let log_error = |source| RecordingError::Log {
        path: path.to_path_buf(),
        source,
    };
    let mut reader = LogReader::new(BufReader::new(file)).map_err(log_error)?;
    let mut frames = Vec::new();
    while let Some(record) = reader.read_record().map_err(log_error)? {
        if record.known_type() != Some(MessageType::SslVision2014) {
            continue;
        }
        let received = record.timestamp_ns as f64 * 1e-9;
        if let Ok(packet) = vision::decode_vision(&record.payload, received, MAX_PACKET_BYTES) {
            frames.extend(packet.detection);
        }
    }
    if frames.is_empty() {
        return Err(RecordingError::NoFrames {
            path: path.to_path_buf(),
        });
    }
    Ok(frames)
}
