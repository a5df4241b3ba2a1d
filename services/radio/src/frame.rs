//! The compact radio frame for real robots (`bridge` and `serial` backends).
//!
//! The byte-by-byte layout, units and checksum are specified in `docs/radio-link.md`; robot
//! firmware authors implement a decoder from that document, and [`decode_frame`] is the
//! reference one. In short, version 1, little-endian throughout:
//!
//! ```text
//! A5 | version | sequence (u16) | robot count n | n x 10-byte robot entries | CRC-16 (u16)
//! entry: id | forward mm/s (i16) | left mm/s (i16) | angular mrad/s (i16) | kick | flags | dribbler
//! ```

use crate::wire::{clamp, Limits};
use domain::RobotCommand;

/// First byte of every frame: a receiver reading a byte stream resynchronises on it.
pub const START_BYTE: u8 = 0xA5;
/// Layout version; any change to the layout below gets a new one.
pub const VERSION: u8 = 1;
/// Start byte, version, sequence (2), robot count.
pub const HEADER_LEN: usize = 5;
/// Id, forward (2), left (2), angular (2), kick speed, flags, dribbler.
pub const ROBOT_ENTRY_LEN: usize = 10;
pub const CHECKSUM_LEN: usize = 2;
/// SSL robot ids are 0..15, so a frame never needs more entries than this.
pub const MAX_ROBOTS_PER_FRAME: usize = 16;
/// The kick speed byte counts in this unit (m/s).
pub const KICK_SPEED_UNIT_M_S: f64 = 0.05;
/// 6.5 m/s, the rules' limit on the ball speed after a kick, in kick speed units.
pub const MAX_KICK_SPEED_UNITS: u8 = 130;

/// Flags bit 0: kick (or chip) with the entry's kick speed as soon as the ball is at the kicker.
pub const FLAG_KICK_ARMED: u8 = 0b0000_0001;
/// Flags bit 1: the armed kick is a chip kick, not a flat one.
pub const FLAG_CHIP: u8 = 0b0000_0010;
const RESERVED_FLAGS: u8 = !(FLAG_KICK_ARMED | FLAG_CHIP);

// A full command frame from motion must fit in one radio frame.
const _: () = assert!(ipc_types::MAX_ROBOTS <= MAX_ROBOTS_PER_FRAME);

/// Length in bytes of a frame with `robots` entries.
pub const fn frame_len(robots: usize) -> usize {
    HEADER_LEN + robots * ROBOT_ENTRY_LEN + CHECKSUM_LEN
}

/// One robot's command as the frame carries it: integers in the frame's units.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RobotEntry {
    /// 0..15.
    pub id: u8,
    /// Along the robot's heading, mm/s.
    pub forward_mm_s: i16,
    /// To the robot's left, mm/s.
    pub left_mm_s: i16,
    /// Counter-clockwise, mrad/s.
    pub angular_mrad_s: i16,
    /// In units of [`KICK_SPEED_UNIT_M_S`], 0..=[`MAX_KICK_SPEED_UNITS`].
    pub kick_speed: u8,
    pub kick_armed: bool,
    pub chip: bool,
    /// 0 off .. 255 full speed.
    pub dribbler: u8,
}

impl RobotEntry {
    pub fn kick_speed_m_s(&self) -> f64 {
        f64::from(self.kick_speed) * KICK_SPEED_UNIT_M_S
    }

    fn flags(&self) -> u8 {
        let mut flags = 0;
        if self.kick_armed {
            flags |= FLAG_KICK_ARMED;
        }
        if self.chip {
            flags |= FLAG_CHIP;
        }
        flags
    }
}

/// A decoded frame.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Frame {
    /// Incremented by one per frame sent, wrapping from 65535 to 0.
    pub sequence: u16,
    pub robots: Vec<RobotEntry>,
}

/// Why a buffer is not a valid frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameError {
    /// Shorter than the smallest frame (header and checksum, no robots).
    TooShort {
        len: usize,
    },
    WrongStartByte {
        found: u8,
    },
    UnsupportedVersion {
        found: u8,
    },
    TooManyRobots {
        count: u8,
    },
    /// The length does not match the robot count.
    WrongLength {
        expected: usize,
        found: usize,
    },
    /// `computed` over the received bytes differs from the `received` checksum.
    ChecksumMismatch {
        computed: u16,
        received: u16,
    },
    RobotIdOutOfRange {
        entry: usize,
        id: u8,
    },
    KickSpeedOutOfRange {
        entry: usize,
        kick_speed: u8,
    },
    /// A flags bit without a meaning in this version is set.
    ReservedFlagsSet {
        entry: usize,
        flags: u8,
    },
}

impl std::fmt::Display for FrameError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            FrameError::TooShort { len } => {
                write!(
                    f,
                    "{len} bytes is shorter than the smallest frame ({} bytes)",
                    frame_len(0)
                )
            }
            FrameError::WrongStartByte { found } => {
                write!(f, "start byte is {found:#04x}, expected {START_BYTE:#04x}")
            }
            FrameError::UnsupportedVersion { found } => write!(f, "version {found} is not {VERSION}"),
            FrameError::TooManyRobots { count } => {
                write!(f, "robot count {count} is above {MAX_ROBOTS_PER_FRAME}")
            }
            FrameError::WrongLength { expected, found } => {
                write!(f, "{found} bytes, but the robot count makes {expected}")
            }
            FrameError::ChecksumMismatch { computed, received } => {
                write!(f, "checksum is {received:#06x}, the bytes give {computed:#06x}")
            }
            FrameError::RobotIdOutOfRange { entry, id } => write!(f, "entry {entry}: robot id {id} is not below 16"),
            FrameError::KickSpeedOutOfRange { entry, kick_speed } => write!(
                f,
                "entry {entry}: kick speed {kick_speed} is above {MAX_KICK_SPEED_UNITS} (6.5 m/s)"
            ),
            FrameError::ReservedFlagsSet { entry, flags } => {
                write!(f, "entry {entry}: reserved flag bits set in {flags:#010b}")
            }
        }
    }
}

impl std::error::Error for FrameError {}

/// A command in the frame's units: clamped to `limits` (and to 6.5 m/s kicks whatever the
/// limits say), non-finite numbers as zero, integers saturated rather than wrapped.
pub fn quantize(command: &RobotCommand, limits: &Limits) -> RobotEntry {
    let c = clamp(command, limits);
    let chip = c.chip_speed > 0.0;
    let kick_m_s = if chip { c.chip_speed } else { c.kick_speed };
    // Rounding may go up, never past the configured limit: a kick too fast is a foul.
    let limit_units = (limits.max_kick_speed / KICK_SPEED_UNIT_M_S + 1e-9).floor();
    let kick_units = (kick_m_s / KICK_SPEED_UNIT_M_S)
        .round()
        .min(limit_units)
        .clamp(0.0, f64::from(MAX_KICK_SPEED_UNITS)) as u8;
    RobotEntry {
        id: c.id,
        forward_mm_s: saturating_i16(c.forward * 1000.0),
        left_mm_s: saturating_i16(c.left * 1000.0),
        angular_mrad_s: saturating_i16(c.angular * 1000.0),
        kick_speed: kick_units,
        kick_armed: kick_units > 0,
        chip: chip && kick_units > 0,
        dribbler: (c.dribbler * 255.0).round().clamp(0.0, 255.0) as u8,
    }
}

fn saturating_i16(value: f64) -> i16 {
    if value.is_nan() {
        return 0;
    }
    value.round().clamp(f64::from(i16::MIN), f64::from(i16::MAX)) as i16
}

/// The frame for `commands`, each quantized (see [`quantize`]).
pub fn encode_commands(commands: &[RobotCommand], limits: &Limits, sequence: u16) -> Vec<u8> {
    let robots: Vec<RobotEntry> = commands.iter().map(|c| quantize(c, limits)).collect();
    encode_frame(sequence, &robots)
}

/// The bytes of a frame. Always a valid frame: entries with an id of 16 or more are left out,
/// so are entries past [`MAX_ROBOTS_PER_FRAME`], and kick speeds are capped at 6.5 m/s.
pub fn encode_frame(sequence: u16, robots: &[RobotEntry]) -> Vec<u8> {
    let robots: Vec<&RobotEntry> = robots
        .iter()
        .filter(|r| usize::from(r.id) < MAX_ROBOTS_PER_FRAME)
        .take(MAX_ROBOTS_PER_FRAME)
        .collect();
    let mut bytes = Vec::with_capacity(frame_len(robots.len()));
    bytes.push(START_BYTE);
    bytes.push(VERSION);
    bytes.extend_from_slice(&sequence.to_le_bytes());
    bytes.push(robots.len() as u8);
    for r in robots {
        bytes.push(r.id);
        bytes.extend_from_slice(&r.forward_mm_s.to_le_bytes());
        bytes.extend_from_slice(&r.left_mm_s.to_le_bytes());
        bytes.extend_from_slice(&r.angular_mrad_s.to_le_bytes());
        bytes.push(r.kick_speed.min(MAX_KICK_SPEED_UNITS));
        bytes.push(r.flags());
        bytes.push(r.dribbler);
    }
    let checksum = crc16_ccitt_false(&bytes);
    bytes.extend_from_slice(&checksum.to_le_bytes());
    bytes
}

/// Parses one whole frame (exactly its bytes, nothing before or after).
pub fn decode_frame(bytes: &[u8]) -> Result<Frame, FrameError> {
    let len = bytes.len();
    if len < frame_len(0) {
        return Err(FrameError::TooShort { len });
    }
    if bytes[0] != START_BYTE {
        return Err(FrameError::WrongStartByte { found: bytes[0] });
    }
    if bytes[1] != VERSION {
        return Err(FrameError::UnsupportedVersion { found: bytes[1] });
    }
    let count = bytes[4];
    if usize::from(count) > MAX_ROBOTS_PER_FRAME {
        return Err(FrameError::TooManyRobots { count });
    }
    let expected = frame_len(usize::from(count));
    if len != expected {
        return Err(FrameError::WrongLength { expected, found: len });
    }
    let (body, checksum) = bytes.split_at(len - CHECKSUM_LEN);
    let received = u16::from_le_bytes([checksum[0], checksum[1]]);
    let computed = crc16_ccitt_false(body);
    if computed != received {
        return Err(FrameError::ChecksumMismatch { computed, received });
    }
    let robots = body[HEADER_LEN..]
        .chunks_exact(ROBOT_ENTRY_LEN)
        .enumerate()
        .map(|(entry, e)| decode_entry(entry, e))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Frame {
        sequence: u16::from_le_bytes([bytes[2], bytes[3]]),
        robots,
    })
}

fn decode_entry(entry: usize, e: &[u8]) -> Result<RobotEntry, FrameError> {
    let i16_at = |at: usize| i16::from_le_bytes([e[at], e[at + 1]]);
    let (id, kick_speed, flags) = (e[0], e[7], e[8]);
    if usize::from(id) >= MAX_ROBOTS_PER_FRAME {
        return Err(FrameError::RobotIdOutOfRange { entry, id });
    }
    if kick_speed > MAX_KICK_SPEED_UNITS {
        return Err(FrameError::KickSpeedOutOfRange { entry, kick_speed });
    }
    if flags & RESERVED_FLAGS != 0 {
        return Err(FrameError::ReservedFlagsSet { entry, flags });
    }
    Ok(RobotEntry {
        id,
        forward_mm_s: i16_at(1),
        left_mm_s: i16_at(3),
        angular_mrad_s: i16_at(5),
        kick_speed,
        kick_armed: flags & FLAG_KICK_ARMED != 0,
        chip: flags & FLAG_CHIP != 0,
        dribbler: e[9],
    })
}

/// CRC-16/CCITT-FALSE: polynomial 0x1021, initial value 0xFFFF, no reflection, no final XOR
/// (check value 0x29B1 for the ASCII bytes "123456789").
pub fn crc16_ccitt_false(bytes: &[u8]) -> u16 {
    bytes.iter().fold(0xFFFF, |crc, &byte| {
        (crc << 8) ^ CRC_TABLE[usize::from((crc >> 8) as u8 ^ byte)]
    })
}

const CRC_POLYNOMIAL: u16 = 0x1021;

/// The register's next value for each byte that meets its high byte: eight shifts at once.
const CRC_TABLE: [u16; 256] = {
    let mut table = [0u16; 256];
    let mut index = 0;
    while index < 256 {
        let mut crc = (index as u16) << 8;
        let mut shift = 0;
        while shift < 8 {
            crc = if crc & 0x8000 != 0 {
                (crc << 1) ^ CRC_POLYNOMIAL
            } else {
                crc << 1
            };
            shift += 1;
        }
        table[index] = crc;
        index += 1;
    }
    table
};

#[cfg(test)]
mod tests;
