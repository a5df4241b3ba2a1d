//! The hostile packets of issue 8, item 13, made from real camera packets: shared by the tests
//! that send them beside the cameras.

use domain::random::SplitMix64;
use prost::Message;
use proto::vision::SslWrapperPacket;

/// Ten hostile packets made from a period's real ones, each kind of the mix at least once:
/// random bytes, truncations, bit flips, NaN and huge values, 40 copies of one robot id, camera
/// ids up to 2^31, capture times jumping back by up to 10^6 s (and ahead).
pub fn hostile(rng: &mut SplitMix64, real: &[SslWrapperPacket]) -> Vec<Vec<u8>> {
    (0..10)
        .map(|i| {
            let mut packet = real[rng.below(real.len())].clone();
            let kind = if i < 8 { i } else { rng.below(8) };
            let d = packet.detection.as_mut().expect("camera packets carry detections");
            match kind {
                0 => return (0..1 + rng.below(300)).map(|_| rng.byte()).collect(),
                1 => {
                    let mut bytes = packet.encode_to_vec();
                    bytes.truncate(rng.below(bytes.len()));
                    return bytes;
                }
                2 => {
                    let mut bytes = packet.encode_to_vec();
                    for _ in 0..1 + rng.below(3) {
                        let at = rng.below(bytes.len());
                        bytes[at] ^= 1 << rng.below(8);
                    }
                    return bytes;
                }
                3 => {
                    let value = [f32::NAN, f32::INFINITY, 1e30, -1e12][rng.below(4)];
                    match (d.robots_blue.first_mut(), rng.below(3)) {
                        (Some(r), 0) => r.x = value,
                        (_, 1) if !d.balls.is_empty() => d.balls[0].y = value,
                        _ => d.t_capture = [f64::NAN, 1e300, -1e300][rng.below(3)],
                    }
                }
                4 => {
                    let robot = d.robots_yellow.first().or(d.robots_blue.first()).cloned();
                    d.robots_yellow = vec![robot.unwrap_or_default(); 40];
                }
                5 => d.camera_id = 4 + (rng.next_u64() % (1 << 31)) as u32,
                6 => d.t_capture -= rng.uniform(0.0, 1e6),
                _ => d.t_capture += rng.uniform(0.0, 1e6),
            }
            packet.encode_to_vec()
        })
        .collect()
}
