//! What a recording holds: camera frames from an SSL log file, its vision records decoded as
//! the vision stage does, and the commands radio sent, from the commands file beside it.

use crate::robots::Sent;
use domain::game::Color;
use domain::vision::CameraDetections;
use proto::log::{LogError, LogReader, MessageType};
use radio::command_log::{read_command_log, sidecar_path, CommandLogError};
use stack_config::TeamColor;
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
    #[error(
        "{}: no commands file; the robots are fitted to the commands radio sent, which \
         `supervisor run --record-log` records beside the log",
        path.display()
    )]
    NoCommands { path: PathBuf },
    #[error("{}: not a readable commands file: {source}", path.display())]
    Commands { path: PathBuf, source: CommandLogError },
    #[error(
        "{}: no velocity step to fit in {commands} commands (a velocity held for 0.6 s, changed \
         at once by at least 0.5 m/s without turning and held for 0.3 s, the robot in sight)",
        path.display()
    )]
    NoSteps { path: PathBuf, commands: usize },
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

/// The commands radio sent while the SSL log at `log` was recorded (its commands file): our
/// team, and each robot command with its send time (s, the log's clock).
pub fn commands(log: &Path) -> Result<(Color, Vec<Sent>), RecordingError> {
    let path = sidecar_path(log);
    let file = match File::open(&path) {
        Ok(file) => file,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(RecordingError::NoCommands { path }),
        Err(source) => return Err(RecordingError::Open { path, source }),
    };
    let read = read_command_log(BufReader::new(file)).map_err(|source| RecordingError::Commands {
        path: path.clone(),
        source,
    })?;
    let team = match read.team {
        TeamColor::Blue => Color::Blue,
        TeamColor::Yellow => Color::Yellow,
    };
    let sent = read
        .commands
        .iter()
        .map(|c| Sent {
            t: c.sent_unix_ns as f64 * 1e-9,
            command: c.command,
        })
        .collect();
    Ok((team, sent))
}
