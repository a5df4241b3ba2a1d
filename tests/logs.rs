//! SSL log files: what the stack records is a valid `SSL_LOG_FILE` (checked by a reader written
//! here from the format description, not the project's own), radio writes the commands it
//! sent beside it, and a replay through the stack reproduces the recorded vision payloads
//! byte for byte.

use integration_tests::{stage, Stack};
use std::path::Path;
use std::time::Duration;

/// One record as the format description defines it.
#[derive(Debug, Clone, PartialEq)]
struct Record {
    offset: usize,
    timestamp_ns: i64,
    kind: i32,
    payload: Vec<u8>,
}

fn be_i64(b: &[u8]) -> i64 {
    i64::from_be_bytes(b[..8].try_into().unwrap())
}

fn be_i32(b: &[u8]) -> i32 {
    i32::from_be_bytes(b[..4].try_into().unwrap())
}

/// An independent reader: 12 bytes `SSL_LOG_FILE`, int32 version 1, then records of int64
/// timestamp, int32 type, int32 size and the payload, all big-endian.
fn read_log(path: &Path) -> Vec<Record> {
    let bytes = std::fs::read(path).expect("log file exists");
    assert_eq!(&bytes[..12], b"SSL_LOG_FILE", "header");
    assert_eq!(be_i32(&bytes[12..]), 1, "version");
    let mut at = 16;
    let mut records = Vec::new();
    while at + 16 <= bytes.len() {
        let size = be_i32(&bytes[at + 12..]) as usize;
        assert!(at + 16 + size <= bytes.len(), "record at {at} is complete");
        records.push(Record {
            offset: at,
            timestamp_ns: be_i64(&bytes[at..]),
            kind: be_i32(&bytes[at + 8..]),
            payload: bytes[at + 16..at + 16 + size].to_vec(),
        });
        at += 16 + size;
    }
    assert_eq!(at, bytes.len(), "no trailing bytes");
    records
}

/// Checks the index record (type 6, last): offsets of every record, the distance back to the
/// index record's start, and the 7 bytes `INDEXED`.
fn check_index(path: &Path, records: &[Record]) {
    let file_len = std::fs::metadata(path).unwrap().len() as usize;
    let index = records.last().expect("records");
    assert_eq!(index.kind, 6, "the index is the last record");
    assert_eq!(index.timestamp_ns, 0);
    let p = &index.payload;
    assert_eq!(&p[p.len() - 7..], b"INDEXED");
    let distance = be_i64(&p[p.len() - 15..]) as usize;
    assert_eq!(
        file_len - distance,
        index.offset,
        "distance from the end back to the index record"
    );
    let offsets: Vec<usize> = p[..p.len() - 15].chunks(8).map(|c| be_i64(c) as usize).collect();
    let starts: Vec<usize> = records[..records.len() - 1].iter().map(|r| r.offset).collect();
    assert_eq!(offsets, starts, "the index points at every record");
}

fn payloads(records: &[Record], kind: i32) -> Vec<Vec<u8>> {
    records
        .iter()
        .filter(|r| r.kind == kind)
        .map(|r| r.payload.clone())
        .collect()
}

const VISION_2014: i32 = 4;
const REFBOX_2013: i32 = 3;

#[test]
fn a_recorded_game_is_a_valid_log_and_replays_byte_for_byte() {
    let dir = std::env::temp_dir().join("ssl-stack-tests").join("it_logs");
    std::fs::create_dir_all(&dir).unwrap();
    let recorded = dir.join("recorded.log");
    let replayed = dir.join("replayed.log");
    let _ = std::fs::remove_file(&recorded);
    let _ = std::fs::remove_file(&replayed);
    let commands = radio::command_log::sidecar_path(&recorded);
    // A stale file from elsewhere is started afresh, not appended to.
    std::fs::write(&commands, "left over\n").unwrap();

    // Record a few seconds of the simulated game.
    let stack = Stack::start_with(
        "it_log_record",
        &[],
        60.0,
        &["--record-log", recorded.to_str().unwrap()],
    );
    stack.wait_for("two seconds of game", Duration::from_secs(20), |s| {
        stage(s, "estimator")["frames"].as_u64().unwrap_or(0) > 120
    });
    stack.stop();
    let original = read_log(&recorded);
    check_index(&recorded, &original);
    let vision = payloads(&original, VISION_2014);
    let referee = payloads(&original, REFBOX_2013);
    assert!(
        vision.len() > 200 && !referee.is_empty(),
        "{} vision, {} referee records",
        vision.len(),
        referee.len()
    );
    assert!(
        original
            .windows(2)
            .all(|w| w[0].timestamp_ns <= w[1].timestamp_ns || w[1].kind == 6),
        "in arrival order"
    );

    // Beside it, the commands radio sent: our team's, stamped on the log's clock, moving
    // robots, and stops at the end.
    let sent = radio::command_log::read_command_log(std::io::BufReader::new(
        std::fs::File::open(&commands).expect("a commands file beside the log"),
    ))
    .expect("a readable commands file");
    assert_eq!(sent.team, stack_config::TeamColor::Blue);
    assert!(sent.commands.len() > 200, "{} commands", sent.commands.len());
    let (first, last) = (original[0].timestamp_ns, original[original.len() - 2].timestamp_ns);
    let times: Vec<i64> = sent.commands.iter().map(|c| c.sent_unix_ns).collect();
    assert!(times.windows(2).all(|w| w[0] <= w[1]), "in send order");
    let during = times.iter().filter(|&&t| t >= first && t <= last).count();
    assert!(
        during * 4 >= times.len() * 3,
        "{during} of {} sent while the log records",
        times.len()
    );
    assert!(sent.commands.iter().any(|c| !c.command.is_stop()), "no robot was moved");
    assert!(
        sent.commands.last().unwrap().command.is_stop(),
        "radio stops the robots last"
    );

    // Replay it through the stack, four times faster, recording what vision receives.
    let args = [
        "--replay-log",
        recorded.to_str().unwrap(),
        "--replay-speed",
        "4",
        "--record-log",
        replayed.to_str().unwrap(),
    ];
    let stack = Stack::start_with("it_log_replay", &[], 60.0, &args);
    let expected_frames = vision.len() as u64;
    let status = stack.wait_for("the whole log to be replayed", Duration::from_secs(30), |s| {
        stage(s, "vision")["frames"].as_u64().unwrap_or(0) >= expected_frames
    });
    assert!(
        stage(&status, "simulator").is_null(),
        "no simulator runs during a replay"
    );
    stack.stop();
    let again = read_log(&replayed);
    check_index(&replayed, &again);
    assert_eq!(payloads(&again, VISION_2014), vision, "vision payloads byte for byte");
    assert_eq!(payloads(&again, REFBOX_2013), referee, "referee payloads byte for byte");
}
