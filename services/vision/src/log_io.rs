//! Recording and replaying SSL log files (`SSL_LOG_FILE`, version 1, with the index record),
//! so that a game can be recorded live and fed back through the stack later.

use proto::log::{LogError, LogReader, LogRecord, LogWriter, MessageType};
use std::io::{Read, Write};

/// Which stream a packet arrived on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stream {
    /// `SSL_WrapperPacket` (vision).
    Vision,
    /// `Referee` (game controller).
    Referee,
}

impl Stream {
    fn message_type(self) -> MessageType {
        match self {
            Stream::Vision => MessageType::SslVision2014,
            Stream::Referee => MessageType::SslRefbox2013,
        }
    }
}

/// Writes raw packets as they arrive. A write error stops the recording (logged once by the
/// caller through the returned error), never the stage.
pub struct Recorder<W: Write> {
    writer: Option<LogWriter<W>>,
    pub records: u64,
}

impl<W: Write> Recorder<W> {
    pub fn new(inner: W) -> Result<Recorder<W>, LogError> {
        Ok(Recorder {
            writer: Some(LogWriter::new(inner)?),
            records: 0,
        })
    }

    /// Records one packet received at `unix_ns` (ns since the Unix epoch, as the format wants).
    pub fn record(&mut self, unix_ns: i64, stream: Stream, payload: &[u8]) -> Result<(), LogError> {
        let Some(writer) = self.writer.as_mut() else {
            return Ok(());
        };
        match writer.write_record(unix_ns, stream.message_type(), payload) {
            Ok(_) => {
                self.records += 1;
                Ok(())
            }
            Err(e) => {
                self.writer = None;
                Err(e)
            }
        }
    }

    /// Appends the index so that log players can seek; returns the writer.
    pub fn finish(mut self) -> Result<Option<W>, LogError> {
        self.writer.take().map(|w| w.finish()).transpose()
    }
}

/// Feeds a recorded log back at its own pace, scaled by `speed` (2.0 = twice as fast).
pub struct Replay<R: Read> {
    reader: LogReader<R>,
    speed: f64,
    /// (first record's timestamp, stack time it is replayed at).
    origin: Option<(i64, u64)>,
    next: Option<LogRecord>,
    pub errors: u64,
}

impl<R: Read> Replay<R> {
    pub fn new(inner: R, speed: f64) -> Result<Replay<R>, LogError> {
        let mut replay = Replay {
            reader: LogReader::new(inner)?,
            speed: speed.max(1e-3),
            origin: None,
            next: None,
            errors: 0,
        };
        replay.advance();
        Ok(replay)
    }

    /// Reads the next vision or referee record, skipping others (index, tracker, unknown).
    fn advance(&mut self) {
        self.next = None;
        loop {
            match self.reader.next() {
                Some(Ok(r))
                    if matches!(
                        r.known_type(),
                        Some(MessageType::SslVision2014 | MessageType::SslRefbox2013)
                    ) =>
                {
                    self.next = Some(r);
                    return;
                }
                Some(Ok(_)) => continue,
                Some(Err(_)) => {
                    // A truncated tail (a recorder killed mid-write) ends the replay.
                    self.errors += 1;
                    return;
                }
                None => return,
            }
        }
    }

    /// The stack time (ns) at which the next record is due; `None` when the log is over.
    pub fn next_due_ns(&mut self, now_ns: u64) -> Option<u64> {
        let next = self.next.as_ref()?;
        let (log0, stack0) = *self.origin.get_or_insert((next.timestamp_ns, now_ns));
        let offset = (next.timestamp_ns.saturating_sub(log0)).max(0) as f64 / self.speed;
        Some(stack0 + offset as u64)
    }

    /// Every record due at `now_ns`, in log order.
    pub fn due(&mut self, now_ns: u64) -> Vec<(Stream, Vec<u8>)> {
        let mut out = Vec::new();
        while self.next_due_ns(now_ns).is_some_and(|t| t <= now_ns) {
            let record = self.next.take().expect("due implies a record");
            let stream = if record.known_type() == Some(MessageType::SslRefbox2013) {
                Stream::Referee
            } else {
                Stream::Vision
            };
            out.push((stream, record.payload));
            self.advance();
        }
        out
    }

    pub fn finished(&self) -> bool {
        self.next.is_none()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: u64 = 1_000_000;

    #[test]
    fn a_recording_replays_in_order_at_the_requested_speed() {
        let mut recorder = Recorder::new(Vec::new()).unwrap();
        recorder.record(1_000_000_000, Stream::Vision, b"cam-a").unwrap();
        recorder.record(1_010_000_000, Stream::Referee, b"ref").unwrap();
        recorder.record(1_020_000_000, Stream::Vision, b"cam-b").unwrap();
        let bytes = recorder.finish().unwrap().unwrap();

        let mut replay = Replay::new(bytes.as_slice(), 2.0).unwrap();
        let start = 500 * MS;
        assert_eq!(replay.due(start), vec![(Stream::Vision, b"cam-a".to_vec())]);
        assert_eq!(
            replay.next_due_ns(start),
            Some(start + 5 * MS),
            "10 ms of log at double speed"
        );
        assert!(replay.due(start + 4 * MS).is_empty());
        assert_eq!(
            replay.due(start + 10 * MS),
            vec![(Stream::Referee, b"ref".to_vec()), (Stream::Vision, b"cam-b".to_vec())]
        );
        assert!(replay.finished(), "the index record is not replayed");
        assert_eq!(replay.errors, 0);
    }

    #[test]
    fn a_truncated_log_replays_what_is_complete() {
        let mut recorder = Recorder::new(Vec::new()).unwrap();
        recorder.record(1, Stream::Vision, b"whole").unwrap();
        recorder.record(2, Stream::Vision, b"cut off").unwrap();
        let mut bytes = recorder.finish().unwrap().unwrap();
        bytes.truncate(16 + 16 + 5 + 16 + 3);
        let mut replay = Replay::new(bytes.as_slice(), 1.0).unwrap();
        assert_eq!(replay.due(u64::MAX / 2), vec![(Stream::Vision, b"whole".to_vec())]);
        assert!(replay.finished());
        assert_eq!(replay.errors, 1);
    }
}
