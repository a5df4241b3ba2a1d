//! The commands file: what radio sent, beside an SSL log recorded by `supervisor run
//! --record-log FILE` (as `FILE.commands`), so that `supervisor calibrate` can set the robots'
//! motion against the commands that caused it.
//!
//! The format, version 1, is text, one line each:
//!
//! ```text
//! ssl-stack-commands 1 blue local
//! # send_unix_ns id forward left angular kick_speed chip_speed dribbler
//! 1712345678901234567 3 1.5 0 0 0 0 0
//! ```
//!
//! - A header: the magic `ssl-stack-commands`, the version, our team colour (`blue` or
//!   `yellow`: the robots the commands are for, as the cameras see them) and the frame of the
//!   velocities (`local`: forward and left in the robot's own frame, as every backend sends
//!   them).
//! - Then one record per robot command of each packet sent: the packet's send time in
//!   nanoseconds since the Unix epoch (the clock of an SSL log's record timestamps), the
//!   robot id, forward and left (m/s), angular (rad/s, counter-clockwise), flat and chip kick
//!   speed (m/s) and the dribbler (0 to 1), as clamped to the robot limits: what went out.
//! - Lines starting with `#` and blank lines are comments. A restarted radio appends a blank
//!   line and a new header of the same team; a record cut short by a crash (the last line of a
//!   file, unterminated, or a line right before a new header) is skipped and counted.

use domain::RobotCommand;
use stack_config::TeamColor;
use std::io::{self, BufRead, Read, Write};
use std::path::{Path, PathBuf};

pub const MAGIC: &str = "ssl-stack-commands";
pub const VERSION: u32 = 1;
/// The frame every command's velocity is given in.
const LOCAL: &str = "local";
const COLUMNS: &str = "# send_unix_ns id forward left angular kick_speed chip_speed dribbler";
/// Fields of a record.
const FIELDS: usize = 8;
/// A longer line is no record of this format (bytes).
const MAX_LINE: u64 = 512;

/// The commands file beside the SSL log at `log`: its name with `.commands` appended.
pub fn sidecar_path(log: &Path) -> PathBuf {
    let mut name = log.as_os_str().to_owned();
    name.push(".commands");
    PathBuf::from(name)
}

/// One robot command of a packet radio sent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SentCommand {
    /// The packet's send time (ns since the Unix epoch).
    pub sent_unix_ns: i64,
    pub command: RobotCommand,
}

/// A commands file as read.
#[derive(Debug, Clone, PartialEq)]
pub struct CommandLog {
    pub team: TeamColor,
    /// In file order.
    pub commands: Vec<SentCommand>,
    /// Records cut short by a crash, skipped.
    pub cut_off: usize,
}

#[derive(Debug, thiserror::Error)]
pub enum CommandLogError {
    #[error("{0}")]
    Io(#[from] io::Error),
    #[error("empty: no `{MAGIC}` header")]
    Empty,
    #[error("line {line}: not a commands file (it starts `{start}`, not `{MAGIC}`)")]
    NotCommands { line: usize, start: String },
    #[error("line {line}: version {found}; this build reads version {VERSION}")]
    Version { line: usize, found: String },
    #[error("line {line}: bad header: {reason}")]
    Header { line: usize, reason: String },
    #[error("line {line}: bad record: {reason}")]
    Record { line: usize, reason: String },
}

/// Writes a commands file: the header when made, then every packet as it goes out.
#[derive(Debug)]
pub struct CommandLogWriter<W: Write> {
    out: W,
    line: String,
}

impl<W: Write> CommandLogWriter<W> {
    /// A writer for `team`'s commands. `appending`: `out` continues a file that already holds
    /// some (a restarted radio): a blank line first ends a record a crash may have cut.
    pub fn new(mut out: W, team: TeamColor, appending: bool) -> io::Result<Self> {
        let team = match team {
            TeamColor::Blue => "blue",
            TeamColor::Yellow => "yellow",
        };
        let gap = if appending { "\n" } else { "" };
        write!(out, "{gap}{MAGIC} {VERSION} {team} {LOCAL}\n{COLUMNS}\n")?;
        out.flush()?;
        Ok(CommandLogWriter {
            out,
            line: String::new(),
        })
    }

    /// One packet's commands, sent at `sent_unix_ns`, written and flushed at once: one write
    /// per packet, so a crash leaves at most the packet being written incomplete.
    pub fn packet(&mut self, sent_unix_ns: i64, commands: &[RobotCommand]) -> io::Result<()> {
        use std::fmt::Write as _;
        self.line.clear();
        for c in commands {
            // `{}` of an f64 reads back to the same number.
            let _ = writeln!(
                self.line,
                "{sent_unix_ns} {} {} {} {} {} {} {}",
                c.id, c.forward, c.left, c.angular, c.kick_speed, c.chip_speed, c.dribbler
            );
        }
        self.out.write_all(self.line.as_bytes())?;
        self.out.flush()
    }

    pub fn into_inner(self) -> W {
        self.out
    }
}

/// What one line of the file is.
enum Line {
    Comment,
    Header(TeamColor),
    Record(SentCommand),
}

/// The line before the current one.
enum Previous {
    /// A comment, a blank line or a header (or the start of the file).
    Other,
    Record,
    Bad(CommandLogError),
}

/// Reads a commands file; any line it cannot read is an error naming the line, except a
/// record cut short by a crash.
pub fn read_command_log(mut input: impl BufRead) -> Result<CommandLog, CommandLogError> {
    let mut team: Option<TeamColor> = None;
    let mut commands = Vec::new();
    let mut cut_off = 0;
    let mut previous = Previous::Other;
    let mut bytes = Vec::new();
    let mut number = 0;
    loop {
        bytes.clear();
        let read = input.by_ref().take(MAX_LINE + 1).read_until(b'\n', &mut bytes)?;
        if read == 0 {
            break;
        }
        number += 1;
        let terminated = bytes.last() == Some(&b'\n');
        if !terminated && read as u64 > MAX_LINE {
            return Err(CommandLogError::Record {
                line: number,
                reason: format!("longer than {MAX_LINE} bytes"),
            });
        }
        if !terminated && team.is_some() {
            // Radio ends every line it writes: an unterminated last one is where a crash cut
            // the file, whatever is left of it.
            if let Previous::Bad(e) = previous {
                return Err(e);
            }
            cut_off += 1;
            break;
        }
        let parsed = std::str::from_utf8(&bytes)
            .map_err(|_| CommandLogError::Record {
                line: number,
                reason: "not text".into(),
            })
            .and_then(|text| parse_line(text.trim_end_matches(['\n', '\r']), number, team.is_some()));
        previous = match (parsed, previous) {
            (Ok(Line::Header(t)), before) => {
                // A restarted radio writes a blank line before its header: a record right
                // before it was cut short by the crash.
                match before {
                    Previous::Record => {
                        commands.pop();
                        cut_off += 1;
                    }
                    Previous::Bad(_) => cut_off += 1,
                    Previous::Other => {}
                }
                if team.is_some_and(|first| first != t) {
                    return Err(CommandLogError::Header {
                        line: number,
                        reason: "another team than the first header's".into(),
                    });
                }
                team = Some(t);
                Previous::Other
            }
            (_, Previous::Bad(e)) => return Err(e),
            (Ok(Line::Record(c)), _) => {
                commands.push(c);
                Previous::Record
            }
            (Ok(Line::Comment), _) => Previous::Other,
            (Err(e @ CommandLogError::Record { .. }), _) => Previous::Bad(e),
            (Err(e), _) => return Err(e),
        };
    }
    if let Previous::Bad(e) = previous {
        return Err(e);
    }
    let team = team.ok_or(CommandLogError::Empty)?;
    Ok(CommandLog {
        team,
        commands,
        cut_off,
    })
}

fn parse_line(text: &str, line: usize, have_header: bool) -> Result<Line, CommandLogError> {
    let trimmed = text.trim();
    if trimmed.is_empty() || trimmed.starts_with('#') {
        return Ok(Line::Comment);
    }
    let fields: Vec<&str> = trimmed.split_ascii_whitespace().collect();
    if fields[0] == MAGIC {
        return parse_header(&fields, line);
    }
    if !have_header {
        return Err(CommandLogError::NotCommands {
            line,
            start: trimmed.chars().take(24).collect(),
        });
    }
    parse_record(&fields, line).map(Line::Record)
}

fn parse_header(fields: &[&str], line: usize) -> Result<Line, CommandLogError> {
    let header = |reason: &str| CommandLogError::Header {
        line,
        reason: reason.into(),
    };
    match fields.get(1) {
        Some(v) if v.parse::<u32>().ok() == Some(VERSION) => {}
        Some(v) => {
            return Err(CommandLogError::Version {
                line,
                found: v.to_string(),
            })
        }
        None => return Err(header("no version")),
    }
    let team = match fields.get(2) {
        Some(&"blue") => TeamColor::Blue,
        Some(&"yellow") => TeamColor::Yellow,
        _ => return Err(header("the team must be `blue` or `yellow`")),
    };
    if fields.get(3) != Some(&LOCAL) || fields.len() != 4 {
        return Err(header("expected `local` velocities and nothing after"));
    }
    Ok(Line::Header(team))
}

fn parse_record(fields: &[&str], line: usize) -> Result<SentCommand, CommandLogError> {
    let bad = |reason: String| CommandLogError::Record { line, reason };
    if fields.len() != FIELDS {
        return Err(bad(format!("{} fields, expected {FIELDS}", fields.len())));
    }
    let sent_unix_ns = fields[0]
        .parse::<i64>()
        .map_err(|_| bad(format!("send time `{}` is no integer of nanoseconds", fields[0])))?;
    let id = fields[1]
        .parse::<u8>()
        .map_err(|_| bad(format!("robot id `{}`", fields[1])))?;
    let mut numbers = [0.0; FIELDS - 2];
    for (value, text) in numbers.iter_mut().zip(&fields[2..]) {
        *value = text
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(format!("`{text}` is no finite number")))?;
    }
    let [forward, left, angular, kick_speed, chip_speed, dribbler] = numbers;
    Ok(SentCommand {
        sent_unix_ns,
        command: RobotCommand {
            id,
            forward,
            left,
            angular,
            kick_speed,
            chip_speed,
            dribbler,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn command(id: u8, forward: f64) -> RobotCommand {
        RobotCommand {
            id,
            forward,
            left: -0.25,
            angular: 1.0 / 3.0,
            kick_speed: 4.5,
            chip_speed: 0.0,
            dribbler: 0.5,
        }
    }

    fn written(team: TeamColor, packets: &[(i64, Vec<RobotCommand>)]) -> Vec<u8> {
        let mut writer = CommandLogWriter::new(Vec::new(), team, false).unwrap();
        for (t, commands) in packets {
            writer.packet(*t, commands).unwrap();
        }
        writer.into_inner()
    }

    fn read(bytes: &[u8]) -> Result<CommandLog, CommandLogError> {
        read_command_log(bytes)
    }

    #[test]
    fn what_is_written_reads_back_exactly() {
        let packets = vec![
            (1_712_345_678_901_234_567, vec![command(0, 1.5), command(7, -0.1)]),
            (1_712_345_678_917_901_234, vec![]),
            (1_712_345_678_934_567_890, vec![command(15, 3.0e-17)]),
        ];
        let bytes = written(TeamColor::Yellow, &packets);
        let text = String::from_utf8(bytes.clone()).unwrap();
        assert!(text.starts_with("ssl-stack-commands 1 yellow local\n#"), "{text}");
        let log = read(&bytes).unwrap();
        assert_eq!((log.team, log.cut_off), (TeamColor::Yellow, 0));
        let expected: Vec<SentCommand> = packets
            .iter()
            .flat_map(|(t, cs)| {
                cs.iter().map(|&command| SentCommand {
                    sent_unix_ns: *t,
                    command,
                })
            })
            .collect();
        assert_eq!(log.commands, expected);
        assert_eq!(
            sidecar_path(Path::new("/x/kicks.log")),
            Path::new("/x/kicks.log.commands")
        );
    }

    #[test]
    fn a_restart_appends_and_a_record_cut_by_a_crash_is_skipped() {
        let mut bytes = written(TeamColor::Blue, &[(10, vec![command(1, 1.0)])]);
        // A crash in the middle of a record, then a restarted radio appending.
        bytes.extend_from_slice(b"20 1 0.5");
        let mut again = CommandLogWriter::new(bytes, TeamColor::Blue, true).unwrap();
        again.packet(30, &[command(1, 2.0)]).unwrap();
        let mut bytes = again.into_inner();
        let log = read(&bytes).unwrap();
        let times: Vec<i64> = log.commands.iter().map(|c| c.sent_unix_ns).collect();
        assert_eq!((times, log.cut_off), (vec![10, 30], 1));
        // Cut at the very end, even where what is left would read as a record.
        let mut ends = bytes.clone();
        ends.extend_from_slice(b"40 1 0 0 0 0 0 0.2");
        let log = read(&ends).unwrap();
        assert_eq!((log.commands.len(), log.cut_off), (2, 2));
        // Cut where what is left reads as a record, then restarted: that record is dropped.
        bytes.extend_from_slice(b"50 1 0 0 0 0 0 0.2");
        let mut again = CommandLogWriter::new(bytes, TeamColor::Blue, true).unwrap();
        again.packet(60, &[command(1, 2.0)]).unwrap();
        let log = read(&again.into_inner()).unwrap();
        let times: Vec<i64> = log.commands.iter().map(|c| c.sent_unix_ns).collect();
        assert_eq!((times, log.cut_off), (vec![10, 30, 60], 2));
    }

    #[test]
    fn malformed_or_short_files_are_errors_naming_the_line() {
        let good = String::from_utf8(written(TeamColor::Blue, &[(10, vec![command(1, 1.0)])])).unwrap();
        let cases: Vec<(String, &str)> = vec![
            (String::new(), "empty"),
            ("# only a comment\n".into(), "empty"),
            ("SSL_LOG_FILE\0\0\0\x01".into(), "not a commands file"),
            ("hello\n".into(), "line 1: not a commands file"),
            ("ssl-stack-commands 2 blue local\n".into(), "line 1: version 2"),
            ("ssl-stack-commands\n".into(), "line 1: bad header: no version"),
            (
                "ssl-stack-commands 1 green local\n".into(),
                "line 1: bad header: the team",
            ),
            (
                "ssl-stack-commands 1 blue global\n".into(),
                "line 1: bad header: expected `local`",
            ),
            (format!("{good}10 1 1.0\n"), "line 4: bad record: 3 fields"),
            (
                format!("{good}10 1 1 0 0 0 0 NaN\n"),
                "line 4: bad record: `NaN` is no finite",
            ),
            (format!("{good}1e3 1 1 0 0 0 0 0\n"), "line 4: bad record: send time"),
            (
                format!("{good}10 300 1 0 0 0 0 0\n"),
                "line 4: bad record: robot id `300`",
            ),
            (
                format!("{good}10 1 x 0 0 0 0 0\n10 1 1 0 0 0 0 0\n"),
                "line 4: bad record",
            ),
            (
                format!("{good}ssl-stack-commands 1 yellow local\n"),
                "line 4: bad header: another team",
            ),
            (
                format!("{good}{}\n", "9".repeat(600)),
                "line 4: bad record: longer than 512",
            ),
        ];
        for (text, expected) in cases {
            let message = match read(text.as_bytes()) {
                Ok(log) => panic!("{text:?} read as {log:?}"),
                Err(e) => e.to_string(),
            };
            assert!(message.contains(expected), "{text:?}: {message}");
        }
        // Bytes that are no text, in a record.
        let mut bytes = good.into_bytes();
        bytes.extend_from_slice(b"10 1 \xff 0 0 0 0 0\n10 1 1 0 0 0 0 0\n");
        assert!(read(&bytes)
            .unwrap_err()
            .to_string()
            .contains("line 4: bad record: not text"));
    }
}
