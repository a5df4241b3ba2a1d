//! SSL log files (`SSL_LOG_FILE`), as read by the community's log players.
//!
//! Layout, all integers big-endian:
//!
//! ```text
//! header:  "SSL_LOG_FILE" (12 bytes) | int32 version = 1
//! record:  int64 receive time (ns since the Unix epoch) | int32 type | int32 size | payload
//! index:   a last record of type 6, time 0, whose payload is
//!          int64 offset of every earlier record | int64 distance from the end of the file
//!          back to the start of this record | "INDEXED"
//! ```
//!
//! Offsets in the index are absolute byte positions from the start of the file (the first record
//! is at 16). `.log.gz` files are the same bytes gzipped: wrap the reader in a gzip decoder.
//!
//! Malformed input yields a [`LogError`], never a panic, and no allocation larger than the bytes
//! actually present (payloads are read incrementally).

use prost::Message;
use std::fmt;
use std::io::{self, ErrorKind, Read, Seek, SeekFrom, Write};

/// The 12 magic bytes that open every log file.
pub const MAGIC: &[u8; 12] = b"SSL_LOG_FILE";
/// The only file format version.
pub const VERSION: i32 = 1;
/// Length of the file header (magic + version).
pub const FILE_HEADER_LEN: u64 = 16;
/// Length of a record header (timestamp + type + size).
pub const RECORD_HEADER_LEN: u64 = 16;
/// Largest accepted payload of an ordinary record; anything bigger is treated as corruption.
pub const MAX_PAYLOAD_LEN: u64 = 16 * 1024 * 1024;
/// Largest accepted index payload (8 bytes per record, so about 33 million records).
pub const MAX_INDEX_PAYLOAD_LEN: u64 = 256 * 1024 * 1024;
/// The 7 bytes that end an indexed file.
pub const INDEX_MARKER: &[u8; 7] = b"INDEXED";

/// Index payload bytes after the offsets: the int64 distance and the marker.
const INDEX_TRAILER_LEN: u64 = 8 + INDEX_MARKER.len() as u64;

/// What a record's payload contains.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(i32)]
pub enum MessageType {
    /// Empty record.
    Blank = 0,
    /// Unknown payload.
    Unknown = 1,
    /// Old (2010) SSL-Vision wrapper packet.
    SslVision2010 = 2,
    /// [`crate::referee::Referee`].
    SslRefbox2013 = 3,
    /// [`crate::vision::SslWrapperPacket`].
    SslVision2014 = 4,
    /// [`crate::tracked::TrackerWrapperPacket`].
    SslVisionTracker2020 = 5,
    /// The index record (see the module docs).
    SslIndex2021 = 6,
}

impl MessageType {
    /// The type for a raw wire value, `None` if unknown.
    pub fn from_i32(value: i32) -> Option<Self> {
        Some(match value {
            0 => Self::Blank,
            1 => Self::Unknown,
            2 => Self::SslVision2010,
            3 => Self::SslRefbox2013,
            4 => Self::SslVision2014,
            5 => Self::SslVisionTracker2020,
            6 => Self::SslIndex2021,
            _ => return None,
        })
    }
}

impl From<MessageType> for i32 {
    fn from(value: MessageType) -> i32 {
        value as i32
    }
}

impl TryFrom<i32> for MessageType {
    type Error = i32;

    fn try_from(value: i32) -> Result<Self, i32> {
        Self::from_i32(value).ok_or(value)
    }
}

/// Everything that can go wrong reading or writing a log.
#[derive(Debug)]
#[non_exhaustive]
pub enum LogError {
    /// The underlying reader or writer failed.
    Io(io::Error),
    /// The file does not start with `SSL_LOG_FILE` (or is shorter than the header).
    BadHeader,
    /// The header's version is not [`VERSION`].
    UnsupportedVersion(i32),
    /// The file ends inside the record starting at `offset`.
    Truncated {
        /// Byte offset of the record.
        offset: u64,
    },
    /// The record at `offset` declares a negative payload size.
    NegativeSize {
        /// Byte offset of the record.
        offset: u64,
        /// The declared size.
        size: i32,
    },
    /// The record at `offset` declares (or would need) a payload larger than allowed.
    TooLarge {
        /// Byte offset of the record (for the writer: where it would have started).
        offset: u64,
        /// The payload size.
        size: u64,
        /// The limit that applies to this record type.
        max: u64,
    },
    /// Index records are written only by [`LogWriter::finish`].
    IndexRecordNotAllowed,
    /// The file ends with `INDEXED` but the index is inconsistent.
    BadIndex(&'static str),
}

impl fmt::Display for LogError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io(e) => write!(f, "log I/O error: {e}"),
            Self::BadHeader => write!(f, "not an SSL log file (missing SSL_LOG_FILE header)"),
            Self::UnsupportedVersion(v) => write!(f, "unsupported SSL log file version {v}"),
            Self::Truncated { offset } => write!(f, "log truncated inside record at byte {offset}"),
            Self::NegativeSize { offset, size } => {
                write!(f, "record at byte {offset} has negative size {size}")
            }
            Self::TooLarge { offset, size, max } => {
                write!(f, "record at byte {offset} has size {size}, more than the limit {max}")
            }
            Self::IndexRecordNotAllowed => {
                write!(f, "index records are written by LogWriter::finish only")
            }
            Self::BadIndex(why) => write!(f, "invalid log index: {why}"),
        }
    }
}

impl std::error::Error for LogError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io(e) => Some(e),
            _ => None,
        }
    }
}

impl From<io::Error> for LogError {
    fn from(e: io::Error) -> Self {
        Self::Io(e)
    }
}

/// One record of a log file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogRecord {
    /// Byte offset of the record's header in the file.
    pub offset: u64,
    /// Receive time, ns since the Unix epoch (0 for the index).
    pub timestamp_ns: i64,
    /// Raw message type; see [`LogRecord::known_type`].
    pub message_type: i32,
    /// The payload, usually a serialized protobuf message.
    pub payload: Vec<u8>,
}

impl LogRecord {
    /// The message type, `None` if unknown to this crate.
    pub fn known_type(&self) -> Option<MessageType> {
        MessageType::from_i32(self.message_type)
    }

    /// Decodes the payload as protobuf message `M`.
    pub fn decode<M: Message + Default>(&self) -> Result<M, prost::DecodeError> {
        M::decode(self.payload.as_slice())
    }

    /// Total length of the record on disk, header included.
    pub fn encoded_len(&self) -> u64 {
        RECORD_HEADER_LEN + self.payload.len() as u64
    }
}

/// The payload limit for a record type.
fn max_payload_len(message_type: i32) -> u64 {
    if message_type == MessageType::SslIndex2021 as i32 {
        MAX_INDEX_PAYLOAD_LEN
    } else {
        MAX_PAYLOAD_LEN
    }
}

/// Reads as many bytes as possible into `buf`; returns how many (less than `buf.len()` at EOF).
fn read_full<R: Read>(reader: &mut R, buf: &mut [u8]) -> io::Result<usize> {
    let mut filled = 0;
    while filled < buf.len() {
        match reader.read(&mut buf[filled..]) {
            Ok(0) => break,
            Ok(n) => filled += n,
            Err(e) if e.kind() == ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(filled)
}

/// Reads one record starting at `offset`; `Ok(None)` on a clean end of file.
fn read_record_at<R: Read>(reader: &mut R, offset: u64) -> Result<Option<LogRecord>, LogError> {
    let mut header = [0u8; RECORD_HEADER_LEN as usize];
    match read_full(reader, &mut header)? {
        0 => return Ok(None),
        n if n < header.len() => return Err(LogError::Truncated { offset }),
        _ => {}
    }
    let timestamp_ns = i64::from_be_bytes(header[0..8].try_into().expect("8 bytes"));
    let message_type = i32::from_be_bytes(header[8..12].try_into().expect("4 bytes"));
    let size = i32::from_be_bytes(header[12..16].try_into().expect("4 bytes"));
    let size = u64::try_from(size).map_err(|_| LogError::NegativeSize { offset, size })?;
    let max = max_payload_len(message_type);
    if size > max {
        return Err(LogError::TooLarge { offset, size, max });
    }
    // Grow with the data actually present, so a lying size cannot force a huge allocation.
    let mut payload = Vec::with_capacity(size.min(64 * 1024) as usize);
    reader.take(size).read_to_end(&mut payload)?;
    if payload.len() as u64 != size {
        return Err(LogError::Truncated { offset });
    }
    Ok(Some(LogRecord {
        offset,
        timestamp_ns,
        message_type,
        payload,
    }))
}

/// Sequential reader of a log file: an iterator of `Result<LogRecord, LogError>`.
///
/// The index record, if present, is yielded like any other (type 6); parse it with
/// [`LogIndex::from_record`]. After the first error the iterator ends.
#[derive(Debug)]
pub struct LogReader<R> {
    inner: R,
    position: u64,
    done: bool,
}

impl<R: Read> LogReader<R> {
    /// Reads and checks the file header.
    pub fn new(mut inner: R) -> Result<Self, LogError> {
        let mut header = [0u8; FILE_HEADER_LEN as usize];
        if read_full(&mut inner, &mut header)? < header.len() || &header[..12] != MAGIC {
            return Err(LogError::BadHeader);
        }
        let version = i32::from_be_bytes(header[12..16].try_into().expect("4 bytes"));
        if version != VERSION {
            return Err(LogError::UnsupportedVersion(version));
        }
        Ok(Self {
            inner,
            position: FILE_HEADER_LEN,
            done: false,
        })
    }

    /// Reads the next record; `Ok(None)` at the end of the file.
    pub fn read_record(&mut self) -> Result<Option<LogRecord>, LogError> {
        let record = read_record_at(&mut self.inner, self.position)?;
        if let Some(r) = &record {
            self.position += r.encoded_len();
        }
        Ok(record)
    }

    /// Byte offset of the next record.
    pub fn position(&self) -> u64 {
        self.position
    }

    /// Returns the underlying reader.
    pub fn into_inner(self) -> R {
        self.inner
    }
}

impl<R: Read + Seek> LogReader<R> {
    /// Reads the index at the end of the file, keeping the reading position unchanged.
    pub fn read_index(&mut self) -> Result<Option<LogIndex>, LogError> {
        let index = LogIndex::read(&mut self.inner);
        self.inner.seek(SeekFrom::Start(self.position))?;
        index
    }

    /// Continues reading at the record starting at `offset` (e.g. from [`LogIndex::offsets`]).
    pub fn seek_to_record(&mut self, offset: u64) -> Result<(), LogError> {
        self.inner.seek(SeekFrom::Start(offset))?;
        self.position = offset;
        self.done = false;
        Ok(())
    }
}

impl<R: Read> Iterator for LogReader<R> {
    type Item = Result<LogRecord, LogError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        match self.read_record() {
            Ok(Some(record)) => Some(Ok(record)),
            Ok(None) => {
                self.done = true;
                None
            }
            Err(e) => {
                self.done = true;
                Some(Err(e))
            }
        }
    }
}

/// A parsed index record.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogIndex {
    /// Offsets of every record before the index, in file order.
    pub offsets: Vec<u64>,
    /// Offset of the index record itself.
    pub index_offset: u64,
}

impl LogIndex {
    /// Parses an index record (as yielded by [`LogReader`]) and checks it is self-consistent.
    pub fn from_record(record: &LogRecord) -> Result<Self, LogError> {
        if record.message_type != MessageType::SslIndex2021 as i32 {
            return Err(LogError::BadIndex("record is not of type SSL_INDEX_2021"));
        }
        let payload = record.payload.as_slice();
        let len = payload.len() as u64;
        if len < INDEX_TRAILER_LEN || !(len - INDEX_TRAILER_LEN).is_multiple_of(8) {
            return Err(LogError::BadIndex("payload length is not 8n + 15"));
        }
        let (offset_bytes, trailer) = payload.split_at(payload.len() - INDEX_TRAILER_LEN as usize);
        let (distance, marker) = trailer.split_at(8);
        if marker != INDEX_MARKER {
            return Err(LogError::BadIndex("payload does not end with INDEXED"));
        }
        // The index is the last record, so the distance back from the end is its own length.
        let distance = i64::from_be_bytes(distance.try_into().expect("8 bytes"));
        if u64::try_from(distance).ok() != Some(record.encoded_len()) {
            return Err(LogError::BadIndex("distance does not match the index record"));
        }
        let offsets = offset_bytes
            .chunks_exact(8)
            .map(|chunk| {
                let offset = i64::from_be_bytes(chunk.try_into().expect("8 bytes"));
                match u64::try_from(offset) {
                    Ok(o) if o >= FILE_HEADER_LEN && o + RECORD_HEADER_LEN <= record.offset => Ok(o),
                    _ => Err(LogError::BadIndex("record offset outside the file")),
                }
            })
            .collect::<Result<Vec<u64>, LogError>>()?;
        Ok(Self {
            offsets,
            index_offset: record.offset,
        })
    }

    /// Finds and parses the index at the end of a seekable log; `Ok(None)` if it has none.
    ///
    /// Leaves the reader's position anywhere; [`LogReader::read_index`] restores it.
    pub fn read<R: Read + Seek>(reader: &mut R) -> Result<Option<Self>, LogError> {
        let file_len = reader.seek(SeekFrom::End(0))?;
        let min_len = FILE_HEADER_LEN + RECORD_HEADER_LEN + INDEX_TRAILER_LEN;
        if file_len < min_len {
            return Ok(None);
        }
        reader.seek(SeekFrom::Start(file_len - INDEX_TRAILER_LEN))?;
        let mut trailer = [0u8; INDEX_TRAILER_LEN as usize];
        reader.read_exact(&mut trailer)?;
        if &trailer[8..] != INDEX_MARKER {
            return Ok(None);
        }
        let distance = i64::from_be_bytes(trailer[..8].try_into().expect("8 bytes"));
        let distance = match u64::try_from(distance) {
            Ok(d) if (RECORD_HEADER_LEN + INDEX_TRAILER_LEN..=file_len - FILE_HEADER_LEN).contains(&d) => d,
            _ => return Err(LogError::BadIndex("distance points outside the file")),
        };
        let index_offset = file_len - distance;
        reader.seek(SeekFrom::Start(index_offset))?;
        let record =
            read_record_at(reader, index_offset)?.ok_or(LogError::BadIndex("no record at the indexed position"))?;
        if record.encoded_len() != distance {
            return Err(LogError::BadIndex("index record does not end the file"));
        }
        Self::from_record(&record).map(Some)
    }
}

/// Writes a log file: the header on creation, then records, then optionally the index.
///
/// Dropping the writer without [`LogWriter::finish`] leaves a valid file without index. After an
/// I/O error the file is likely corrupt and the writer should be discarded.
#[derive(Debug)]
pub struct LogWriter<W: Write> {
    inner: W,
    position: u64,
    offsets: Vec<u64>,
}

impl<W: Write> LogWriter<W> {
    /// Writes the file header.
    pub fn new(mut inner: W) -> Result<Self, LogError> {
        inner.write_all(MAGIC)?;
        inner.write_all(&VERSION.to_be_bytes())?;
        Ok(Self {
            inner,
            position: FILE_HEADER_LEN,
            offsets: Vec::new(),
        })
    }

    /// Writes one record and returns its offset.
    pub fn write_record(
        &mut self,
        timestamp_ns: i64,
        message_type: MessageType,
        payload: &[u8],
    ) -> Result<u64, LogError> {
        self.write_raw_record(timestamp_ns, message_type as i32, payload)
    }

    /// Writes one record with a raw type number (e.g. copied from another log).
    pub fn write_raw_record(&mut self, timestamp_ns: i64, message_type: i32, payload: &[u8]) -> Result<u64, LogError> {
        if message_type == MessageType::SslIndex2021 as i32 {
            return Err(LogError::IndexRecordNotAllowed);
        }
        let offset = self.write_unchecked(timestamp_ns, message_type, payload)?;
        self.offsets.push(offset);
        Ok(offset)
    }

    /// Serializes `message` and writes it as one record; returns its offset.
    pub fn write_message<M: Message>(
        &mut self,
        timestamp_ns: i64,
        message_type: MessageType,
        message: &M,
    ) -> Result<u64, LogError> {
        self.write_record(timestamp_ns, message_type, &message.encode_to_vec())
    }

    /// Offsets of the records written so far.
    pub fn offsets(&self) -> &[u64] {
        &self.offsets
    }

    /// Bytes written so far, i.e. the offset of the next record.
    pub fn position(&self) -> u64 {
        self.position
    }

    /// Appends the index record, flushes, and returns the underlying writer.
    pub fn finish(mut self) -> Result<W, LogError> {
        let payload_len = self.offsets.len() as u64 * 8 + INDEX_TRAILER_LEN;
        let distance = RECORD_HEADER_LEN + payload_len;
        let mut payload = Vec::with_capacity(payload_len as usize);
        for &offset in &self.offsets {
            // Offsets never exceed i64::MAX: no writer produces 8 EiB.
            payload.extend_from_slice(&(offset as i64).to_be_bytes());
        }
        payload.extend_from_slice(&(distance as i64).to_be_bytes());
        payload.extend_from_slice(INDEX_MARKER);
        self.write_unchecked(0, MessageType::SslIndex2021 as i32, &payload)?;
        self.inner.flush()?;
        Ok(self.inner)
    }

    /// Flushes and returns the underlying writer, without an index.
    pub fn finish_without_index(mut self) -> Result<W, LogError> {
        self.inner.flush()?;
        Ok(self.inner)
    }

    fn write_unchecked(&mut self, timestamp_ns: i64, message_type: i32, payload: &[u8]) -> Result<u64, LogError> {
        let offset = self.position;
        let size = payload.len() as u64;
        let max = max_payload_len(message_type);
        if size > max {
            return Err(LogError::TooLarge { offset, size, max });
        }
        let mut header = [0u8; RECORD_HEADER_LEN as usize];
        header[0..8].copy_from_slice(&timestamp_ns.to_be_bytes());
        header[8..12].copy_from_slice(&message_type.to_be_bytes());
        // `size <= max < i32::MAX`, checked above.
        header[12..16].copy_from_slice(&(size as i32).to_be_bytes());
        self.inner.write_all(&header)?;
        self.inner.write_all(payload)?;
        self.position += RECORD_HEADER_LEN + size;
        Ok(offset)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::referee::{Command, Referee};
    use std::io::Cursor;

    const HEADER: &[u8; 16] = b"SSL_LOG_FILE\x00\x00\x00\x01";

    /// Builds a record's bytes by hand from the format description.
    fn record_bytes(timestamp_ns: i64, message_type: i32, payload: &[u8]) -> Vec<u8> {
        let mut out = Vec::new();
        out.extend_from_slice(&timestamp_ns.to_be_bytes());
        out.extend_from_slice(&message_type.to_be_bytes());
        out.extend_from_slice(&(payload.len() as i32).to_be_bytes());
        out.extend_from_slice(payload);
        out
    }

    fn sample_log(with_index: bool) -> Vec<u8> {
        let mut writer = LogWriter::new(Vec::new()).unwrap();
        writer.write_record(1_000, MessageType::SslVision2014, b"abc").unwrap();
        writer.write_record(2_000, MessageType::SslRefbox2013, b"").unwrap();
        writer.write_raw_record(-5, 42, &[0xff; 300]).unwrap();
        if with_index {
            writer.finish().unwrap()
        } else {
            writer.finish_without_index().unwrap()
        }
    }

    #[test]
    fn header_bytes_are_exact() {
        let bytes = LogWriter::new(Vec::new()).unwrap().finish_without_index().unwrap();
        assert_eq!(bytes, HEADER);
        assert_eq!(&bytes[..12], b"SSL_LOG_FILE");
        assert_eq!(&bytes[12..], [0, 0, 0, 1]);
    }

    #[test]
    fn records_are_written_big_endian() {
        let mut writer = LogWriter::new(Vec::new()).unwrap();
        let offset = writer
            .write_record(0x0102_0304_0506_0708, MessageType::SslVision2014, b"xyz")
            .unwrap();
        assert_eq!(offset, 16);
        assert_eq!(writer.position(), 16 + 16 + 3);
        let bytes = writer.finish_without_index().unwrap();
        let mut expected = HEADER.to_vec();
        expected.extend_from_slice(&[1, 2, 3, 4, 5, 6, 7, 8, 0, 0, 0, 4, 0, 0, 0, 3]);
        expected.extend_from_slice(b"xyz");
        assert_eq!(bytes, expected);
    }

    #[test]
    fn round_trip_without_index() {
        let bytes = sample_log(false);
        let records: Vec<LogRecord> = LogReader::new(bytes.as_slice())
            .unwrap()
            .collect::<Result<_, _>>()
            .unwrap();
        assert_eq!(records.len(), 3);
        assert_eq!(
            records[0],
            LogRecord {
                offset: 16,
                timestamp_ns: 1_000,
                message_type: 4,
                payload: b"abc".to_vec()
            }
        );
        assert_eq!(records[0].known_type(), Some(MessageType::SslVision2014));
        assert_eq!(records[1].offset, 16 + 19);
        assert_eq!(records[1].known_type(), Some(MessageType::SslRefbox2013));
        assert!(records[1].payload.is_empty());
        assert_eq!(records[2].offset, 16 + 19 + 16);
        assert_eq!(records[2].timestamp_ns, -5);
        assert_eq!(records[2].message_type, 42);
        assert_eq!(records[2].known_type(), None);
        assert_eq!(records[2].payload, vec![0xff; 300]);
        assert_eq!(LogIndex::read(&mut Cursor::new(&bytes)).unwrap(), None);
    }

    #[test]
    fn index_record_bytes_follow_the_format() {
        let bytes = sample_log(true);
        let offsets = [16i64, 35, 51];
        let index_start = 16 + 19 + 16 + 316;
        let payload_len = 3 * 8 + 8 + 7;
        let distance = 16 + payload_len as i64;
        let mut payload = Vec::new();
        for o in offsets {
            payload.extend_from_slice(&o.to_be_bytes());
        }
        payload.extend_from_slice(&distance.to_be_bytes());
        payload.extend_from_slice(b"INDEXED");
        assert_eq!(&bytes[index_start..], record_bytes(0, 6, &payload).as_slice());
        assert_eq!(bytes.len() as i64 - distance, index_start as i64);
        assert!(bytes.ends_with(b"INDEXED"));
    }

    #[test]
    fn index_points_at_each_record_start() {
        let bytes = sample_log(true);
        let mut reader = LogReader::new(Cursor::new(bytes.clone())).unwrap();
        let index = reader.read_index().unwrap().expect("index present");
        assert_eq!(index.offsets, vec![16, 35, 51]);
        assert_eq!(index.index_offset, 16 + 19 + 16 + 316);
        // Reading the index did not move the sequential reader.
        assert_eq!(reader.position(), 16);

        let records: Vec<LogRecord> = reader.by_ref().collect::<Result<_, _>>().unwrap();
        assert_eq!(records.len(), 4, "three records plus the index record");
        let last = records.last().unwrap();
        assert_eq!(last.known_type(), Some(MessageType::SslIndex2021));
        assert_eq!(last.timestamp_ns, 0);
        assert_eq!(LogIndex::from_record(last).unwrap(), index);
        for (record, &offset) in records.iter().zip(&index.offsets) {
            assert_eq!(record.offset, offset);
        }

        // Random access through the index, backwards.
        for (i, &offset) in index.offsets.iter().enumerate().rev() {
            reader.seek_to_record(offset).unwrap();
            let record = reader.next().unwrap().unwrap();
            assert_eq!(record, records[i]);
        }
    }

    #[test]
    fn empty_log_with_index() {
        let bytes = LogWriter::new(Vec::new()).unwrap().finish().unwrap();
        assert_eq!(bytes.len(), 16 + 16 + 15);
        let index = LogIndex::read(&mut Cursor::new(&bytes)).unwrap().unwrap();
        assert!(index.offsets.is_empty());
        assert_eq!(index.index_offset, 16);
    }

    #[test]
    fn protobuf_payloads_decode() {
        let referee = Referee {
            command: Command::Stop as i32,
            command_counter: 3,
            ..Default::default()
        };
        let mut writer = LogWriter::new(Vec::new()).unwrap();
        writer.write_message(7, MessageType::SslRefbox2013, &referee).unwrap();
        let bytes = writer.finish().unwrap();
        let record = LogReader::new(bytes.as_slice()).unwrap().next().unwrap().unwrap();
        let decoded: Referee = record.decode().unwrap();
        assert_eq!(decoded, referee);
    }

    #[test]
    fn writer_refuses_index_records_and_oversized_payloads() {
        let mut writer = LogWriter::new(Vec::new()).unwrap();
        assert!(matches!(
            writer.write_record(0, MessageType::SslIndex2021, b""),
            Err(LogError::IndexRecordNotAllowed)
        ));
        let big = vec![0u8; MAX_PAYLOAD_LEN as usize + 1];
        assert!(matches!(
            writer.write_record(0, MessageType::Unknown, &big),
            Err(LogError::TooLarge { offset: 16, .. })
        ));
        assert_eq!(writer.position(), 16, "nothing written on refusal");
        assert!(writer.offsets().is_empty());
    }

    #[test]
    fn bad_headers_are_errors() {
        assert!(matches!(LogReader::new(&b""[..]), Err(LogError::BadHeader)));
        assert!(matches!(
            LogReader::new(&b"SSL_LOG_FILE\x00\x00"[..]),
            Err(LogError::BadHeader)
        ));
        assert!(matches!(
            LogReader::new(&b"SSL_LOG_FILF\x00\x00\x00\x01"[..]),
            Err(LogError::BadHeader)
        ));
        assert!(matches!(
            LogReader::new(&b"SSL_LOG_FILE\x00\x00\x00\x02"[..]),
            Err(LogError::UnsupportedVersion(2))
        ));
    }

    fn read_all(bytes: &[u8]) -> Vec<Result<LogRecord, LogError>> {
        LogReader::new(bytes).unwrap().collect()
    }

    #[test]
    fn truncated_records_are_errors() {
        let full = sample_log(false);
        // Cut inside the second record's header, then inside its successor's payload.
        for (cut, bad_offset) in [(16 + 19 + 5, 35u64), (full.len() - 1, 51)] {
            let results = read_all(&full[..cut]);
            let err = results.last().unwrap().as_ref().unwrap_err();
            assert!(
                matches!(err, LogError::Truncated { offset } if *offset == bad_offset),
                "{err}"
            );
            assert!(results[..results.len() - 1].iter().all(Result::is_ok));
        }
    }

    #[test]
    fn negative_and_absurd_sizes_are_errors() {
        let mut bytes = HEADER.to_vec();
        bytes.extend_from_slice(&record_bytes(1, 4, b"ok"));
        let mut negative = bytes.clone();
        negative.extend_from_slice(&[0; 8]);
        negative.extend_from_slice(&4i32.to_be_bytes());
        negative.extend_from_slice(&(-1i32).to_be_bytes());
        let results = read_all(&negative);
        assert!(results[0].is_ok());
        assert!(matches!(
            results[1],
            Err(LogError::NegativeSize { offset: 34, size: -1 })
        ));
        assert_eq!(results.len(), 2, "the iterator stops after an error");

        let mut absurd = bytes.clone();
        absurd.extend_from_slice(&[0; 8]);
        absurd.extend_from_slice(&4i32.to_be_bytes());
        absurd.extend_from_slice(&(16 * 1024 * 1024 + 1i32).to_be_bytes());
        let results = read_all(&absurd);
        assert!(matches!(
            results[1],
            Err(LogError::TooLarge {
                offset: 34,
                size: 16_777_217,
                ..
            })
        ));

        // Exactly 16 MiB is accepted (here truncated, so it must report truncation instead).
        let mut limit = bytes;
        limit.extend_from_slice(&[0; 8]);
        limit.extend_from_slice(&4i32.to_be_bytes());
        limit.extend_from_slice(&(16 * 1024 * 1024i32).to_be_bytes());
        let results = read_all(&limit);
        assert!(matches!(results[1], Err(LogError::Truncated { offset: 34 })));
    }

    #[test]
    fn inconsistent_indexes_are_errors() {
        let good = sample_log(true);
        let len = good.len();

        // Distance larger than the file.
        let mut bad = good.clone();
        bad[len - 15..len - 7].copy_from_slice(&(len as i64).to_be_bytes());
        assert!(matches!(
            LogIndex::read(&mut Cursor::new(&bad)),
            Err(LogError::BadIndex(_))
        ));

        // Distance pointing into the middle of a record payload.
        let mut bad = good.clone();
        bad[len - 15..len - 7].copy_from_slice(&100i64.to_be_bytes());
        assert!(LogIndex::read(&mut Cursor::new(&bad)).is_err());

        // An offset outside the file.
        let mut bad = good.clone();
        let first_offset = len - 15 - 3 * 8;
        bad[first_offset..first_offset + 8].copy_from_slice(&(-8i64).to_be_bytes());
        assert!(matches!(
            LogIndex::read(&mut Cursor::new(&bad)),
            Err(LogError::BadIndex(_))
        ));

        // Wrong record type at the indexed position.
        let mut bad = good.clone();
        let type_at = len - (16 + 39) + 8;
        bad[type_at..type_at + 4].copy_from_slice(&4i32.to_be_bytes());
        assert!(matches!(
            LogIndex::read(&mut Cursor::new(&bad)),
            Err(LogError::BadIndex(_))
        ));

        // Not a type-6 record at all.
        let records = read_all(&good);
        let first = records[0].as_ref().unwrap();
        assert!(LogIndex::from_record(first).is_err());
    }

    #[test]
    fn errors_display_and_expose_io_source() {
        use std::error::Error;
        let io = LogError::from(io::Error::other("disk"));
        assert!(io.source().is_some());
        assert!(io.to_string().contains("disk"));
        let t = LogError::Truncated { offset: 7 };
        assert!(t.source().is_none());
        assert!(t.to_string().contains('7'));
    }

    #[test]
    fn message_type_numbers() {
        for v in 0..=6 {
            let t = MessageType::from_i32(v).unwrap();
            assert_eq!(i32::from(t), v);
            assert_eq!(MessageType::try_from(v), Ok(t));
        }
        assert_eq!(MessageType::from_i32(7), None);
        assert_eq!(MessageType::try_from(-1), Err(-1));
        assert_eq!(MessageType::SslVisionTracker2020 as i32, 5);
    }
}
