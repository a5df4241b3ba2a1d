use super::*;
use domain::random::SplitMix64;

fn limits() -> Limits {
    Limits {
        max_speed: 3.0,
        max_angular_speed: 10.0,
        max_kick_speed: 6.5,
    }
}

/// CRC-16/CCITT-FALSE straight from its definition, one message bit at a time as polynomial
/// division, independent of the table in the code under test.
fn reference_crc(bytes: &[u8]) -> u16 {
    let mut register: u16 = 0xFFFF;
    for byte in bytes {
        for bit in (0..8).rev() {
            let message_bit = (byte >> bit) & 1 == 1;
            let top_bit = register & 0x8000 != 0;
            register <<= 1;
            if message_bit != top_bit {
                register ^= 0x1021;
            }
        }
    }
    register
}

/// `body` with its checksum appended, as a valid frame ends.
fn sealed(mut body: Vec<u8>) -> Vec<u8> {
    let crc = reference_crc(&body);
    body.extend_from_slice(&crc.to_le_bytes());
    body
}

fn robot_entry(rng: &mut SplitMix64) -> RobotEntry {
    RobotEntry {
        id: rng.below(16) as u8,
        forward_mm_s: rng.next_u64() as i16,
        left_mm_s: rng.next_u64() as i16,
        angular_mrad_s: rng.next_u64() as i16,
        kick_speed: rng.below(usize::from(MAX_KICK_SPEED_UNITS) + 1) as u8,
        kick_armed: rng.next_u64() & 1 == 1,
        chip: rng.next_u64() & 1 == 1,
        dribbler: rng.byte(),
    }
}

#[test]
fn a_frame_with_several_robots_round_trips() {
    let commands = [
        RobotCommand {
            id: 0,
            forward: 1.0,
            left: 0.5,
            angular: -2.0,
            ..RobotCommand::default()
        },
        RobotCommand {
            id: 7,
            forward: -0.3,
            kick_speed: 5.0,
            dribbler: 1.0,
            ..RobotCommand::default()
        },
        RobotCommand {
            id: 15,
            chip_speed: 3.0,
            dribbler: 0.2,
            ..RobotCommand::default()
        },
    ];
    let bytes = encode_commands(&commands, &limits(), 4242);
    assert_eq!(bytes.len(), frame_len(3));
    let frame = decode_frame(&bytes).unwrap();
    assert_eq!(frame.sequence, 4242);
    let entry = |id, forward, left, angular, kick, chip, dribbler| RobotEntry {
        id,
        forward_mm_s: forward,
        left_mm_s: left,
        angular_mrad_s: angular,
        kick_speed: kick,
        kick_armed: kick > 0,
        chip,
        dribbler,
    };
    assert_eq!(
        frame.robots,
        vec![
            entry(0, 1000, 500, -2000, 0, false, 0),
            entry(7, -300, 0, 0, 100, false, 255),
            entry(15, 0, 0, 0, 60, true, 51),
        ]
    );
    assert_eq!(frame.robots[1].kick_speed_m_s(), 5.0);

    // Arbitrary valid entries survive the trip bit for bit.
    let mut rng = SplitMix64(0x5EED_0001);
    for _ in 0..1000 {
        let robots: Vec<RobotEntry> = (0..rng.below(MAX_ROBOTS_PER_FRAME + 1))
            .map(|_| robot_entry(&mut rng))
            .collect();
        let sequence = rng.next_u64() as u16;
        let frame = decode_frame(&encode_frame(sequence, &robots)).unwrap();
        assert_eq!(frame, Frame { sequence, robots });
    }
}

#[test]
fn a_one_robot_frame_has_exactly_the_documented_bytes() {
    // The worked example of docs/radio-link.md.
    let command = RobotCommand {
        id: 3,
        forward: 1.5,
        left: -0.25,
        angular: 2.0,
        kick_speed: 4.0,
        chip_speed: 0.0,
        dribbler: 0.4,
    };
    let bytes = encode_commands(&[command], &limits(), 258);
    let body = [
        0xA5, // start byte
        0x01, // version
        0x02, 0x01, // sequence 258
        0x01, // one robot
        0x03, // id 3
        0xDC, 0x05, // forward 1500 mm/s
        0x06, 0xFF, // left -250 mm/s
        0xD0, 0x07, // angular 2000 mrad/s
        0x50, // kick 80 x 0.05 = 4.0 m/s
        0x01, // flags: kick armed, flat
        0x66, // dribbler 102 = round(0.4 x 255)
    ];
    assert_eq!(reference_crc(&body), 0x952E);
    let mut expected = body.to_vec();
    expected.extend_from_slice(&[0x2E, 0x95]); // CRC 0x952E, low byte first
    assert_eq!(bytes, expected);
}

#[test]
fn the_checksum_is_crc16_ccitt_false() {
    assert_eq!(crc16_ccitt_false(b"123456789"), 0x29B1, "the catalogue's check value");
    assert_eq!(reference_crc(b"123456789"), 0x29B1);
    assert_eq!(crc16_ccitt_false(&[]), 0xFFFF);
    let mut rng = SplitMix64(0x5EED_0002);
    for _ in 0..2000 {
        let buffer: Vec<u8> = (0..rng.below(300)).map(|_| rng.byte()).collect();
        assert_eq!(crc16_ccitt_false(&buffer), reference_crc(&buffer), "{buffer:02x?}");
    }
}

#[test]
fn kicks_are_capped_at_six_and_a_half_metres_per_second() {
    let kick = |kick_speed, chip_speed, limits: &Limits| {
        let c = RobotCommand {
            id: 1,
            kick_speed,
            chip_speed,
            ..RobotCommand::default()
        };
        quantize(&c, limits)
    };
    let flat = kick(12.0, 0.0, &limits());
    assert_eq!((flat.kick_speed, flat.kick_armed, flat.chip), (130, true, false));
    assert_eq!(flat.kick_speed_m_s(), 6.5);
    let chip = kick(0.0, 12.0, &limits());
    assert_eq!((chip.kick_speed, chip.kick_armed, chip.chip), (130, true, true));
    // Limits above the rules' 6.5 m/s do not raise the frame's cap.
    let loose = Limits {
        max_kick_speed: 10.0,
        ..limits()
    };
    assert_eq!(kick(12.0, 0.0, &loose).kick_speed, MAX_KICK_SPEED_UNITS);
    // Rounding never goes past a lower configured limit.
    let strict = Limits {
        max_kick_speed: 3.02,
        ..limits()
    };
    assert_eq!(kick(3.02, 0.0, &strict).kick_speed, 60);
    let none = kick(0.0, 0.0, &limits());
    assert_eq!((none.kick_speed, none.kick_armed, none.chip), (0, false, false));
    assert_eq!(kick(-3.0, -1.0, &limits()).kick_speed, 0, "negative speeds are no kick");
}

#[test]
fn velocities_are_clamped_to_the_limits() {
    let fast = RobotCommand {
        id: 2,
        forward: 100.0,
        angular: -100.0,
        ..RobotCommand::default()
    };
    let entry = quantize(&fast, &limits());
    assert_eq!(entry.forward_mm_s, 3000);
    assert_eq!(entry.angular_mrad_s, -10_000);
    // The speed limit holds for the velocity vector, its direction kept.
    let diagonal = RobotCommand {
        id: 2,
        forward: 100.0,
        left: -100.0,
        ..RobotCommand::default()
    };
    let entry = quantize(&diagonal, &limits());
    assert_eq!((entry.forward_mm_s, entry.left_mm_s), (2121, -2121));
}

#[test]
fn integers_saturate_instead_of_wrapping() {
    // Limits beyond what an i16 can carry (32.767 m/s, 32.767 rad/s).
    let huge = Limits {
        max_speed: 100.0,
        max_angular_speed: 100.0,
        max_kick_speed: 6.5,
    };
    let forward = quantize(
        &RobotCommand {
            forward: 40.0,
            angular: 50.0,
            ..RobotCommand::default()
        },
        &huge,
    );
    assert_eq!((forward.forward_mm_s, forward.angular_mrad_s), (i16::MAX, i16::MAX));
    let backward = quantize(
        &RobotCommand {
            left: -40.0,
            angular: -50.0,
            ..RobotCommand::default()
        },
        &huge,
    );
    assert_eq!((backward.left_mm_s, backward.angular_mrad_s), (i16::MIN, i16::MIN));
}

#[test]
fn non_finite_inputs_become_zero() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let c = RobotCommand {
            id: 5,
            forward: bad,
            left: bad,
            angular: bad,
            kick_speed: bad,
            chip_speed: bad,
            dribbler: bad,
        };
        assert_eq!(
            quantize(&c, &limits()),
            RobotEntry {
                id: 5,
                ..RobotEntry::default()
            },
            "{bad}"
        );
    }
    // One bad number does not spoil the others.
    let c = RobotCommand {
        id: 5,
        forward: f64::NAN,
        left: 1.0,
        ..RobotCommand::default()
    };
    let entry = quantize(&c, &limits());
    assert_eq!((entry.forward_mm_s, entry.left_mm_s), (0, 1000));
}

#[test]
fn frames_leave_out_ids_above_15_and_entries_past_16() {
    let mut robots: Vec<RobotEntry> = (0..20)
        .map(|i| RobotEntry {
            id: i % 16,
            ..Default::default()
        })
        .collect();
    robots.insert(
        0,
        RobotEntry {
            id: 16,
            ..Default::default()
        },
    );
    robots[1].kick_speed = 200;
    let frame = decode_frame(&encode_frame(1, &robots)).unwrap();
    assert_eq!(frame.robots.len(), MAX_ROBOTS_PER_FRAME);
    assert_eq!(frame.robots[0].id, 0);
    assert_eq!(frame.robots[0].kick_speed, MAX_KICK_SPEED_UNITS);
}

#[test]
fn the_decoder_rejects_each_kind_of_corruption() {
    let command = RobotCommand {
        id: 9,
        forward: 0.5,
        kick_speed: 2.0,
        ..RobotCommand::default()
    };
    let good = encode_commands(&[command, RobotCommand::stop(10)], &limits(), 77);
    assert!(decode_frame(&good).is_ok());
    let edited = |at: usize, value: u8| {
        let mut bytes = good.clone();
        bytes[at] = value;
        bytes
    };
    // An edit with the checksum made to match again, to reach the checks behind it.
    let resealed = |at: usize, value: u8| sealed(edited(at, value)[..good.len() - CHECKSUM_LEN].to_vec());

    assert_eq!(decode_frame(&[]), Err(FrameError::TooShort { len: 0 }));
    assert_eq!(decode_frame(&good[..6]), Err(FrameError::TooShort { len: 6 }));
    assert_eq!(
        decode_frame(&edited(0, 0x5A)),
        Err(FrameError::WrongStartByte { found: 0x5A })
    );
    assert_eq!(
        decode_frame(&edited(1, 2)),
        Err(FrameError::UnsupportedVersion { found: 2 })
    );
    assert_eq!(
        decode_frame(&edited(4, 17)),
        Err(FrameError::TooManyRobots { count: 17 })
    );
    assert_eq!(
        decode_frame(&good[..good.len() - 1]),
        Err(FrameError::WrongLength {
            expected: frame_len(2),
            found: frame_len(2) - 1
        })
    );
    let mut longer = good.clone();
    longer.push(0);
    assert_eq!(
        decode_frame(&longer),
        Err(FrameError::WrongLength {
            expected: frame_len(2),
            found: frame_len(2) + 1
        })
    );
    assert_eq!(
        decode_frame(&edited(4, 1)),
        Err(FrameError::WrongLength {
            expected: frame_len(1),
            found: frame_len(2)
        })
    );
    let received = u16::from_le_bytes([good[good.len() - 2], good[good.len() - 1]]);
    // A single flipped bit anywhere in the body or the checksum.
    for (at, &byte) in good.iter().enumerate() {
        for bit in 0..8 {
            let corrupted = edited(at, byte ^ (1 << bit));
            assert!(decode_frame(&corrupted).is_err(), "bit {bit} of byte {at}");
        }
    }
    match decode_frame(&edited(6, good[6] ^ 0x10)) {
        Err(FrameError::ChecksumMismatch { received: r, computed }) => {
            assert_eq!(r, received);
            assert_ne!(computed, received);
        }
        other => panic!("checksum mismatch expected, got {other:?}"),
    }
    let second_entry = HEADER_LEN + ROBOT_ENTRY_LEN;
    assert_eq!(
        decode_frame(&resealed(second_entry, 16)),
        Err(FrameError::RobotIdOutOfRange { entry: 1, id: 16 })
    );
    assert_eq!(
        decode_frame(&resealed(HEADER_LEN + 7, 131)),
        Err(FrameError::KickSpeedOutOfRange {
            entry: 0,
            kick_speed: 131
        })
    );
    assert_eq!(
        decode_frame(&resealed(second_entry + 8, 0b0000_0100)),
        Err(FrameError::ReservedFlagsSet {
            entry: 1,
            flags: 0b0000_0100
        })
    );
    // Every error explains itself in one line.
    for error in [
        FrameError::TooShort { len: 0 },
        FrameError::ChecksumMismatch {
            computed: 1,
            received: 2,
        },
    ] {
        let text = error.to_string();
        assert!(!text.is_empty() && !text.contains('\n'), "{text}");
    }
}

#[test]
fn random_and_mutated_buffers_never_panic_the_decoder() {
    let mut rng = SplitMix64(0x5EED_0003);
    let mut decoded = 0;
    for round in 0..100_000 {
        let robots: Vec<RobotEntry> = (0..rng.below(MAX_ROBOTS_PER_FRAME + 1))
            .map(|_| robot_entry(&mut rng))
            .collect();
        let valid = encode_frame(rng.next_u64() as u16, &robots);
        let buffer = match round % 4 {
            // Noise of any length, sometimes starting like a frame.
            0 => {
                let mut noise: Vec<u8> = (0..rng.below(200)).map(|_| rng.byte()).collect();
                if rng.next_u64() & 1 == 1 && noise.len() >= 2 {
                    noise[0] = START_BYTE;
                    noise[1] = VERSION;
                }
                noise
            }
            // A valid frame with a few bytes changed.
            1 => {
                let mut bytes = valid;
                for _ in 0..=rng.below(4) {
                    let at = rng.below(bytes.len());
                    bytes[at] = rng.byte();
                }
                bytes
            }
            // Cut short or run on.
            2 => {
                let mut bytes = valid;
                if rng.next_u64() & 1 == 1 {
                    bytes.truncate(rng.below(bytes.len()));
                } else {
                    bytes.extend((0..=rng.below(20)).map(|_| rng.byte()));
                }
                bytes
            }
            // Changed and resealed: the checksum passes and the fields are checked.
            _ => {
                let mut body = valid[..valid.len() - CHECKSUM_LEN].to_vec();
                let at = rng.below(body.len());
                body[at] = rng.byte();
                sealed(body)
            }
        };
        if let Ok(frame) = decode_frame(&buffer) {
            // Whatever decodes is a frame the encoder writes the same way: nothing is lost.
            assert_eq!(encode_frame(frame.sequence, &frame.robots), buffer);
            decoded += 1;
        }
    }
    assert!(decoded > 1000, "the resealed quarter mostly decodes, got {decoded}");
}

#[test]
fn the_sequence_number_increments_per_packet_and_wraps() {
    let config = stack_config::RadioConfig {
        backend: stack_config::RadioBackend::Bridge,
        ..stack_config::RadioConfig::default()
    };
    let mut encoder = crate::Encoder::new(&config, false);
    encoder.next_sequence = u16::MAX - 1;
    let sequences: Vec<u16> = (0..3)
        .map(|_| {
            decode_frame(&encoder.encode(&[RobotCommand::stop(0)], 0.0))
                .unwrap()
                .sequence
        })
        .collect();
    assert_eq!(sequences, [u16::MAX - 1, u16::MAX, 0]);
}
