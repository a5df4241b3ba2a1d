//! One world per capture instant, seen from outside (issue 8, items 8 and 13): a stack without
//! its simulator hears four cameras from this test over UDP, each sending at its own capture
//! time, skewed by up to 5 ms, plus up to 4 ms of jitter (so they come in every order, and now
//! and then a camera after the estimator's 6 ms wait), and, in the second case, ten hostile
//! packets a period beside them. The estimator's published worlds (the frame count of its
//! status) grow by one per instant sent.

mod hostile;

use domain::random::SplitMix64;
use integration_tests::{config_text, stage, Stack};
use prost::Message;
use proto::vision::{SslDetectionBall, SslDetectionFrame, SslDetectionRobot, SslWrapperPacket};
use std::net::UdpSocket;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

const PERIOD: Duration = Duration::from_nanos(16_666_667);
/// Camera c captures this long after the instant (ms), and sends up to `JITTER_MS` later.
const SKEWS_MS: [f64; 4] = [0.0, 5.0, 2.5, 4.0];
const JITTER_MS: f64 = 4.0;
/// Instants counted, once the stack runs: four seconds.
const MEASURED: u64 = 240;

/// Camera `camera`'s packet of instant `k`: three robots in its quadrant, and the ball.
fn packet(camera: u32, k: u64) -> SslWrapperPacket {
    let (sx, sy) = (
        [1.0, -1.0, -1.0, 1.0][camera as usize],
        [1.0, 1.0, -1.0, -1.0][camera as usize],
    );
    let robot = |id: u32| SslDetectionRobot {
        confidence: 0.95,
        robot_id: Some(id),
        x: sx * (800.0 + 600.0 * id as f32),
        y: sy * 1500.0,
        orientation: Some(0.0),
        ..Default::default()
    };
    let t_capture = 1000.0 + k as f64 * PERIOD.as_secs_f64() + SKEWS_MS[camera as usize] * 1e-3;
    SslWrapperPacket {
        detection: Some(SslDetectionFrame {
            frame_number: k as u32,
            t_capture,
            t_sent: t_capture + 0.004,
            camera_id: camera,
            balls: if camera == 0 {
                vec![SslDetectionBall {
                    confidence: 0.9,
                    x: 500.0,
                    y: 400.0,
                    ..Default::default()
                }]
            } else {
                vec![]
            },
            robots_blue: (0..3).map(|i| robot(camera * 3 + i)).collect(),
            robots_yellow: vec![],
            t_capture_camera: None,
        }),
        geometry: None,
        source: None,
    }
}

/// Sends instant after instant at the camera rate until stopped; counts the instants sent.
struct Cameras {
    stop: Arc<AtomicBool>,
    sent: Arc<AtomicU64>,
    thread: Option<JoinHandle<()>>,
}

impl Cameras {
    fn start(target: String, hostile_seed: Option<u64>) -> Cameras {
        let (stop, sent) = (Arc::new(AtomicBool::new(false)), Arc::new(AtomicU64::new(0)));
        let (stop_, sent_) = (stop.clone(), sent.clone());
        let thread = std::thread::spawn(move || {
            let socket = UdpSocket::bind("127.0.0.1:0").expect("a socket");
            let mut order = SplitMix64::new(3);
            let mut junk = hostile_seed.map(SplitMix64::new);
            let start = Instant::now();
            for k in 0u32.. {
                if stop_.load(Ordering::Relaxed) {
                    break;
                }
                // Paced by the cameras: instant k is captured k periods after the start, and
                // each camera sends at its capture time plus jitter; the junk comes any time.
                let instant = start + PERIOD * k;
                let real: Vec<SslWrapperPacket> = (0..4).map(|c| packet(c, u64::from(k))).collect();
                let mut sends: Vec<(Duration, Vec<u8>)> = real
                    .iter()
                    .zip(SKEWS_MS)
                    .map(|(p, skew)| {
                        let delay = (skew + order.uniform(0.0, JITTER_MS)) * 1e-3;
                        (Duration::from_secs_f64(delay), p.encode_to_vec())
                    })
                    .collect();
                if let Some(rng) = &mut junk {
                    for bytes in hostile::hostile(rng, &real) {
                        sends.push((PERIOD.mul_f64(rng.unit()), bytes));
                    }
                }
                sends.sort_by_key(|s| s.0);
                for (delay, bytes) in sends {
                    std::thread::sleep((instant + delay).saturating_duration_since(Instant::now()));
                    let _ = socket.send_to(&bytes, &target);
                }
                sent_.fetch_add(1, Ordering::Relaxed);
            }
        });
        Cameras {
            stop,
            sent,
            thread: Some(thread),
        }
    }

    fn sent(&self) -> u64 {
        self.sent.load(Ordering::Relaxed)
    }
}

impl Drop for Cameras {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The `key = "127.0.0.1:PORT"` of a configuration text.
fn address(text: &str, key: &str) -> String {
    let line = text
        .lines()
        .find(|l| l.starts_with(&format!("{key} = ")))
        .unwrap_or_else(|| panic!("{key} in the configuration"));
    line.split('"').nth(1).expect("a quoted address").to_string()
}

/// Runs a stack fed by the test's cameras; returns (instants sent, worlds published) over
/// `MEASURED` instants once it runs, and the inputs vision and the estimator rejected.
fn worlds_per_instant(name: &str, hostile_seed: Option<u64>) -> (u64, u64, u64) {
    let mut text = config_text(name, &[("simulator", "enabled = false")]);
    text.push_str("\n[estimator]\ncameras = 4\n");
    let vision = address(&text, "vision_bind");
    // Radio's commands land here instead of at the simulator.
    let _robots = UdpSocket::bind(address(&text, "target")).expect("the radio target is free");
    let cameras = Cameras::start(vision, hostile_seed);
    let stack = Stack::start_config(name, &text, 60.0, &[]);
    let worlds = |s: &serde_json::Value| stage(s, "estimator")["frames"].as_u64().unwrap_or(0);
    // Past the estimator's first frames (clocks and tracks confirmed).
    let first = stack.wait_for("worlds", Duration::from_secs(10), |s| worlds(s) > 30);
    let (sent_first, worlds_first) = (cameras.sent(), worlds(&first));
    let timeout = Duration::from_secs(30);
    let last = stack.wait_for("the measured instants", timeout, |_| {
        cameras.sent() >= sent_first + MEASURED
    });
    let (sent, published) = (cameras.sent() - sent_first, worlds(&last) - worlds_first);
    let rejected = ["vision", "estimator"]
        .iter()
        .map(|s| {
            stage(&last, s)["rejected"]
                .as_u64()
                .expect("status reports rejected inputs")
        })
        .sum();
    drop(cameras);
    stack.stop();
    (sent, published, rejected)
}

/// Worlds within 5% of the instants sent: the status is sampled every 50 ms, and a stall of
/// the sender longer than the vision timeout (100 ms) makes the estimator publish predicted
/// worlds in between. Before the fix: 65-85 worlds a second for 60 instants without junk, 3
/// times as many with it.
fn check(name: &str, hostile_seed: Option<u64>) {
    let (sent, published, rejected) = worlds_per_instant(name, hostile_seed);
    let ratio = published as f64 / sent as f64;
    println!("{name}: {published} worlds for {sent} instants ({ratio:.3}), {rejected} inputs rejected");
    assert!((0.95..=1.05).contains(&ratio), "{published} worlds for {sent} instants");
    if hostile_seed.is_some() {
        // Ten junk packets an instant: the status shows them rejected.
        assert!(rejected > sent, "only {rejected} rejected beside {sent} instants");
    }
}

#[test]
fn four_skewed_cameras_over_udp_give_one_world_per_instant() {
    check("it_instants", None);
}

#[test]
fn hostile_packets_beside_them_add_no_world() {
    check("it_instants_hostile", Some(0x0bad_5eed));
}
