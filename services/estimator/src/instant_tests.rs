//! Capture instants and the cameras' clocks: one world per instant whatever the skew, order and
//! jitter of the cameras, each camera fused at its own capture time, and frames that cannot be
//! real rejected without changing the tracks.

use super::*;
use domain::random::SplitMix64;
use domain::vision::RobotDetection;

const PERIOD: f64 = 1.0 / 60.0;
/// The stack clock runs this far ahead of the vision clock (s) ...
const CLOCK: f64 = 100.0;
/// ... and a frame is received this long after its capture at the least (s).
const LATENCY: f64 = 0.004;

fn team() -> Team {
    Team {
        color: Color::Blue,
        goal_on_negative_x: true,
        frame_rate_hz: 60.0,
    }
}

/// Camera `camera`'s frame captured at `t` (vision clock), received at stack time `received`,
/// with blue robots (id, position).
fn frame(camera: u32, t: f64, received: f64, robots: &[(u8, Vec2)]) -> CameraDetections {
    CameraDetections {
        camera_id: camera,
        frame_number: (t / PERIOD).round() as u32,
        t_capture: t,
        received,
        balls: vec![],
        blue: robots
            .iter()
            .map(|&(id, pos)| RobotDetection {
                id,
                pos,
                orientation: Some(0.0),
                confidence: 0.9,
            })
            .collect(),
        yellow: vec![],
    }
}

/// The estimator driven as its process drives it: every frame pushed when it arrives (its
/// `received` time), and one timer that keeps the earliest wake-up asked for (the runtime cannot
/// cancel one) and polls the estimator when due.
struct Process {
    est: Estimator,
    timer: Option<f64>,
    /// Worlds published: stack time, and the capture time of their instant.
    worlds: Vec<(f64, f64)>,
    rejected: Vec<Rejected>,
}

impl Process {
    fn new(config: EstimatorConfig) -> Process {
        Process {
            est: Estimator::new(config, team()),
            timer: None,
            worlds: Vec::new(),
            rejected: Vec::new(),
        }
    }

    fn advance(&mut self, now: f64) {
        while let Some(due) = self.timer.filter(|&t| t <= now) {
            self.timer = None;
            let flush = self.est.poll(due);
            self.act(due, flush);
        }
    }

    fn arrive(&mut self, frame: CameraDetections) {
        let now = frame.received;
        self.advance(now);
        match self.est.push(frame, now) {
            Ok(flush) => self.act(now, flush),
            // A camera's first frames, not junk.
            Err(Rejected::Unconfirmed(_)) => {}
            Err(e) => self.rejected.push(e),
        }
    }

    fn act(&mut self, now: f64, flush: Flush) {
        if let Some(instant) = flush.publish {
            self.worlds.push((now, instant));
        }
        if let Some(wake) = flush.wait_until {
            self.timer = Some(self.timer.map_or(wake, |t| t.min(wake)));
        }
    }
}

// --- One world per instant -----------------------------------------------------------------

/// Four cameras capturing an instant every period, camera c `skews_ms[c]` after the instant;
/// each frame is received `LATENCY` plus up to `jitter_ms` later (uniform), and camera 3 loses
/// a frame with probability `loss`. Within an instant the cameras also take turns through all
/// 24 orders (a microsecond apart), so that equal arrival times come in every order.
#[derive(Debug, Clone, Copy)]
struct Stream {
    skews_ms: [f64; 4],
    jitter_ms: f64,
    loss: f64,
    camera_wait_ms: f64,
}

/// The `rank`-th of the 24 orders of four cameras: camera -> position.
fn order(rank: usize) -> [usize; 4] {
    let mut left = vec![0, 1, 2, 3];
    let mut positions = [0; 4];
    let mut rank = rank % 24;
    for (slot, radix) in [6, 2, 1, 1].into_iter().enumerate() {
        let camera = left.remove(rank / radix);
        rank %= radix;
        positions[camera] = slot;
    }
    positions
}

/// The frames of `instants` instants of a stream in the order they arrive. Camera c sees
/// robot c standing still.
fn arrivals(stream: Stream, instants: usize, seed: u64) -> Vec<CameraDetections> {
    let mut rng = SplitMix64::new(seed);
    let mut frames = Vec::new();
    for k in 0..instants {
        let positions = order(k);
        for (c, &skew_ms) in stream.skews_ms.iter().enumerate() {
            let t = k as f64 * PERIOD + skew_ms * 1e-3;
            let jitter = rng.uniform(0.0, stream.jitter_ms * 1e-3);
            if c == 3 && rng.chance(stream.loss) {
                continue;
            }
            let received = CLOCK + t + LATENCY + jitter + positions[c] as f64 * 1e-6;
            let robot = (c as u8, Vec2::new(c as f64 - 1.5, 0.5));
            frames.push(frame(c as u32, t, received, &[robot]));
        }
    }
    frames.sort_by(|a, b| a.received.total_cmp(&b.received));
    frames
}

/// Runs a stream through the process and checks that every capture instant got exactly one
/// world once the cameras' clocks were confirmed (at most one before); returns how many
/// frames were fused late since.
fn check_one_world_per_instant(stream: Stream, seed: u64) -> u64 {
    const INSTANTS: usize = 600;
    let config = EstimatorConfig {
        cameras: 4,
        camera_wait_ms: stream.camera_wait_ms,
        ..EstimatorConfig::default()
    };
    let warm_up_instants = 2 * config.confirm_frames as usize;
    let warm_up = warm_up_instants as f64 * PERIOD;
    let mut process = Process::new(config);
    let mut late_at_start = None;
    for frame in arrivals(stream, INSTANTS, seed) {
        if frame.t_capture >= warm_up {
            late_at_start.get_or_insert(process.est.counters().late);
        }
        process.arrive(frame);
    }
    process.advance(f64::INFINITY);
    let mut worlds = vec![0; INSTANTS];
    for &(_, instant) in &process.worlds {
        worlds[(instant / PERIOD + 1e-6).floor() as usize] += 1;
    }
    let wrong: Vec<(usize, i32)> = worlds
        .iter()
        .copied()
        .enumerate()
        .filter(|&(k, n)| n > 1 || (n == 0 && k >= warm_up_instants))
        .collect();
    assert!(
        wrong.is_empty(),
        "{stream:?} seed {seed}: (instant, worlds) not one world: {wrong:?}"
    );
    assert!(process.rejected.is_empty(), "{stream:?}: {:?}", process.rejected);
    process.est.counters().late - late_at_start.unwrap_or(0)
}

#[test]
fn every_capture_instant_gets_exactly_one_world_whatever_the_skew_order_and_jitter() {
    let stream = |skews_ms, jitter_ms, loss, camera_wait_ms| Stream {
        skews_ms,
        jitter_ms,
        loss,
        camera_wait_ms,
    };
    // (stream, whether frames come after their instant's world)
    let cases = [
        // Synchronised cameras, arriving together in every order.
        (stream([0.0; 4], 0.0, 0.0, 6.0), false),
        // Skewed by up to 5 ms, with jitter.
        (stream([0.0, 5.0, 2.5, 4.0], 1.0, 0.0, 6.0), false),
        (stream([5.0, 0.0, 5.0, 0.0], 3.0, 0.0, 6.0), true),
        // Spread over most of a period, waited for.
        (stream([0.0, 4.0, 8.0, 12.0], 2.0, 0.0, 16.0), false),
        // ... not waited for: the late ones are fused without a world.
        (stream([0.0, 4.0, 8.0, 12.0], 2.0, 0.0, 6.0), true),
        // Camera 3 loses a frame in ten: those instants close at the wait.
        (stream([0.0, 1.0, 2.0, 3.0], 2.0, 0.1, 6.0), false),
        // Jitter of almost a period: instants overlap on arrival.
        (stream([0.0, 5.0, 2.0, 4.0], 15.0, 0.0, 6.0), true),
    ];
    for (seed, (stream, late_expected)) in cases.into_iter().enumerate() {
        let late = check_one_world_per_instant(stream, seed as u64);
        println!("{stream:?}: {late} frames fused late");
        assert_eq!(late > 0, late_expected, "{stream:?}: {late} frames fused late");
    }
}

// --- Fused at their own capture times ------------------------------------------------------

#[test]
fn each_camera_is_fused_at_its_own_capture_time() {
    // (camera 1 captures this long after camera 0, ms; speed of the robot both see, m/s)
    for (skew_ms, speed) in [(5.0, 2.0), (3.0, 3.0), (12.0, 1.0)] {
        let mut process = Process::new(EstimatorConfig {
            cameras: 2,
            camera_wait_ms: skew_ms + 2.0,
            ..EstimatorConfig::default()
        });
        let truth = |t: f64| Vec2::new(-2.0 + speed * t, 0.3);
        let mut worst = (0.0f64, 0.0f64);
        for k in 0..120 {
            for (camera, skew) in [(0, 0.0), (1, skew_ms * 1e-3)] {
                let t = k as f64 * PERIOD + skew;
                // Opposite half-millimetre errors of the two cameras.
                let error = Vec2::new(0.0005, 0.0) * if (k + camera) % 2 == 0 { 1.0 } else { -1.0 };
                process.arrive(frame(camera, t, CLOCK + t + LATENCY, &[(3, truth(t) + error)]));
            }
            let now = CLOCK + k as f64 * PERIOD + skew_ms * 1e-3 + LATENCY;
            if k >= 60 {
                let published = process.worlds.last().map_or(0.0, |w| w.0);
                assert!((published - now).abs() < 1e-9, "published when the second camera came");
                let world = process.est.world(now);
                let robot = world.our_robot(3).expect("robot 3");
                let at = process.est.world_capture_time(now);
                worst.0 = worst.0.max((robot.pos - truth(at)).norm());
                worst.1 = worst.1.max((robot.vel.x - speed).abs());
            }
        }
        // Fused at the first camera's time instead, the second camera's detections would be
        // speed * skew off (5 to 10 mm) and so would the estimate.
        assert!(
            worst.0 < 0.0015 && worst.1 < 0.05,
            "skew {skew_ms} ms, {speed} m/s: {:.2} mm, {:.3} m/s off",
            worst.0 * 1e3,
            worst.1
        );
    }
}

#[test]
fn a_frame_after_its_instants_world_is_fused_without_a_second_world() {
    let mut process = Process::new(EstimatorConfig {
        cameras: 2,
        ..EstimatorConfig::default()
    });
    let wait = EstimatorConfig::default().camera_wait_ms * 1e-3;
    // Robot 1 is seen by camera 1 only, moving at 1 m/s.
    let seen = |t: f64| [(1u8, Vec2::new(t, -1.0))];
    let instant = |process: &mut Process, k: usize, delay: f64| {
        let t = k as f64 * PERIOD;
        process.arrive(frame(0, t, CLOCK + t + LATENCY, &[(0, Vec2::new(1.0, 1.0))]));
        process.arrive(frame(1, t, CLOCK + t + LATENCY + delay, &seen(t)));
    };
    for k in 0..20 {
        instant(&mut process, k, 0.0);
    }
    let worlds = process.worlds.len();
    assert!(
        worlds >= 15,
        "{worlds} worlds: one per instant once the clocks are confirmed"
    );
    // Camera 1's frame of instant 20 comes after the wait: the world goes out without it ...
    let t = 20.0 * PERIOD;
    let late_at = CLOCK + t + LATENCY + wait + 0.002;
    process.arrive(frame(0, t, CLOCK + t + LATENCY, &[(0, Vec2::new(1.0, 1.0))]));
    process.advance(late_at);
    assert_eq!(process.worlds.len(), worlds + 1);
    assert_eq!(process.worlds[worlds], (CLOCK + t + LATENCY + wait, t), "at the wait");
    let before = process.est.world(late_at).our_robot(1).expect("robot 1").pos;
    // ... and the late frame is fused, with no world of its own.
    let late = process.est.counters().late;
    process.arrive(frame(1, t, late_at, &seen(t)));
    assert_eq!(process.worlds.len(), worlds + 1, "no second world for instant 20");
    assert_eq!(process.est.counters().late, late + 1);
    let after = process.est.world(late_at).our_robot(1).expect("robot 1").pos;
    let truth = seen(process.est.world_capture_time(late_at))[0].1;
    assert!(
        (after - truth).norm() < 0.002 && (after - before).norm() < 0.01,
        "{before:?} -> {after:?}, truth {truth:?}"
    );
    // The next instants are on time again: one world each.
    for k in 21..30 {
        instant(&mut process, k, 0.0);
    }
    assert_eq!(process.worlds.len(), worlds + 10);
}

// --- What cannot be real -------------------------------------------------------------------

/// Two cameras, each seeing one robot moving at 1 m/s, for 40 instants; before camera 0's
/// frame of instant 20 the `odd` packets (made from that real frame) arrive. Returns the world
/// at the end of every instant, the estimator and what it rejected.
fn run_with(odd: &dyn Fn(&CameraDetections) -> Vec<CameraDetections>) -> (Vec<World>, Estimator, Vec<Rejected>) {
    let mut process = Process::new(EstimatorConfig {
        cameras: 2,
        ..EstimatorConfig::default()
    });
    let mut worlds = Vec::new();
    for k in 0..40 {
        let t = k as f64 * PERIOD;
        let now = CLOCK + t + LATENCY;
        let real = [
            frame(0, t, now, &[(0, Vec2::new(t, 1.0))]),
            frame(1, t, now, &[(1, Vec2::new(-t, -1.0))]),
        ];
        if k == 20 {
            for f in odd(&real[0]) {
                process.arrive(f);
            }
        }
        for f in real {
            process.arrive(f);
        }
        process.advance(now + 0.001);
        worlds.push(process.est.world(now));
    }
    (worlds, process.est, process.rejected)
}

type Odd = Box<dyn Fn(&CameraDetections) -> Vec<CameraDetections>>;

#[test]
fn one_odd_packet_changes_no_track_and_resets_nothing() {
    let moved = |dt: f64| -> Odd {
        Box::new(move |f| {
            vec![CameraDetections {
                t_capture: f.t_capture + dt,
                ..f.clone()
            }]
        })
    };
    let edited = |edit: fn(&mut CameraDetections)| -> Odd {
        Box::new(move |f| {
            let mut odd = f.clone();
            edit(&mut odd);
            vec![odd]
        })
    };
    // (what, the odd packet, what it is rejected as: none when the real frame replaces it)
    let cases: [(&str, Odd, Option<Rejected>); 10] = [
        (
            "a capture time a second old",
            moved(-1.0),
            Some(Rejected::Older {
                camera: 0,
                seconds: 1.0,
            }),
        ),
        (
            "a capture time 10^6 s old",
            moved(-1e6),
            Some(Rejected::Older {
                camera: 0,
                seconds: 1e6,
            }),
        ),
        (
            "a capture time a second in the future",
            moved(1.0),
            Some(Rejected::Ahead {
                camera: 0,
                seconds: 1.0,
            }),
        ),
        (
            "a capture time two periods in the future",
            moved(2.0 * PERIOD),
            Some(Rejected::Ahead {
                camera: 0,
                seconds: 2.0 * PERIOD,
            }),
        ),
        (
            "a camera id beyond the configured cameras",
            edited(|f| f.camera_id = 1 << 31),
            Some(Rejected::UnknownCamera(1 << 31)),
        ),
        ("a copy", edited(|_| {}), Some(Rejected::Duplicate(0))),
        (
            "a truncated copy, replaced by the real frame",
            edited(|f| f.blue.clear()),
            None,
        ),
        (
            "a twin with a robot moved, replaced by the real frame",
            edited(|f| f.blue[0].pos.x += 0.2),
            None,
        ),
        (
            "a twin with a robot turned",
            edited(|f| f.blue[0].orientation = Some(2.0)),
            None,
        ),
        ("a twin captured 5 ms later", moved(0.005), None),
    ];
    let (clean, clean_est, _) = run_with(&|_| vec![]);
    for (what, odd, expected) in cases {
        let (worlds, est, rejected) = run_with(&odd);
        // The odd packet comes first: the real frame is the conflict's second half.
        let expected: Vec<Rejected> = expected.into_iter().collect();
        let same = rejected.len() == expected.len()
            && rejected.iter().zip(&expected).all(|(r, e)| match (r, e) {
                (Rejected::Older { seconds: a, .. }, Rejected::Older { seconds: b, .. })
                | (Rejected::Ahead { seconds: a, .. }, Rejected::Ahead { seconds: b, .. }) => (a - b).abs() < 0.05 * b,
                _ => r == e,
            });
        assert!(same, "{what}: rejected {rejected:?}, expected {expected:?}");
        let counters = est.counters();
        assert_eq!(counters.rejected, 1, "{what}: counted");
        assert_eq!(counters.restarts, 0, "{what}");
        assert_eq!(
            counters.instants,
            clean_est.counters().instants,
            "{what}: one world per instant"
        );
        // Clocks are confirmed after five frames, tracks after three detections.
        for (k, (w, c)) in worlds.iter().zip(&clean).enumerate().skip(8) {
            assert_eq!(w.ours.len(), 2, "{what}, instant {k}: {:?}", w.ours);
            for (r, rc) in w.ours.iter().zip(&c.ours) {
                assert!(
                    (r.pos - rc.pos).norm() < 1e-3,
                    "{what}, instant {k}: {r:?} against {rc:?}"
                );
            }
        }
        // The clock that maps capture times onto the stack was not dragged.
        let now = CLOCK + 39.0 * PERIOD + 0.05;
        assert_eq!(est.world_capture_time(now), clean_est.world_capture_time(now), "{what}");
    }
}

/// Packets another source sends beside a real frame of instant k.
type Beside = dyn Fn(usize, &CameraDetections) -> Vec<CameraDetections>;

/// Two cameras on the vision clock for 60 instants, each seeing one robot moving at 1 m/s
/// (the world at the end of every instant), and `other(k, real frame)`: packets another source
/// sends with the real frame of instant k.
fn run_beside(other: &Beside) -> (Vec<World>, Process) {
    let mut process = Process::new(EstimatorConfig {
        cameras: 8,
        ..EstimatorConfig::default()
    });
    let mut worlds = Vec::new();
    for k in 0..60 {
        let t = k as f64 * PERIOD;
        let now = CLOCK + t + LATENCY;
        for (camera, robot) in [(0, (0, Vec2::new(t, 1.0))), (1, (1, Vec2::new(-t, -1.0)))] {
            let real = frame(camera, t, now, &[robot]);
            for f in other(k, &real) {
                process.arrive(f);
            }
            process.arrive(real);
        }
        process.advance(now + 0.001);
        worlds.push(process.est.world(now));
    }
    (worlds, process)
}

#[test]
fn a_second_vision_source_or_stray_copies_never_take_over() {
    let with_clock = |offset: f64| {
        move |k: usize, f: &CameraDetections| -> Vec<CameraDetections> {
            let mut other = f.clone();
            other.t_capture += offset;
            other.blue[0].pos.y += 2.0;
            if k >= 10 {
                vec![other]
            } else {
                vec![]
            }
        }
    };
    // Another field's vision system, its clock ahead or behind ours, from instant 10 on.
    let ahead = with_clock(1000.0);
    let behind = with_clock(-50.0);
    // Now and then a copy of a real frame with an unused camera id, one robot displaced.
    let stray = |k: usize, f: &CameraDetections| -> Vec<CameraDetections> {
        let mut copy = f.clone();
        copy.camera_id = 5;
        copy.blue[0].pos.x += 0.1;
        if k % 7 == 3 && f.camera_id == 0 {
            vec![copy]
        } else {
            vec![]
        }
    };
    let cases: [(&str, &Beside); 3] = [
        ("a second vision system ahead", &ahead),
        ("a second vision system behind", &behind),
        ("stray copies with camera id 5", &stray),
    ];
    let (clean, clean_process) = run_beside(&|_, _| vec![]);
    for (what, other) in cases {
        let (worlds, process) = run_beside(other);
        assert_eq!(process.est.counters().restarts, 0, "{what}");
        assert_eq!(
            process.worlds, clean_process.worlds,
            "{what}: the same worlds at the same times"
        );
        for (k, (w, c)) in worlds.iter().zip(&clean).enumerate().skip(8) {
            assert_eq!(w.ours.len(), 2, "{what}, instant {k}: {:?}", w.ours);
            for (r, rc) in w.ours.iter().zip(&c.ours) {
                assert!(
                    (r.pos - rc.pos).norm() < 1e-9,
                    "{what}, instant {k}: {r:?} against {rc:?}"
                );
            }
        }
        assert!(!process.rejected.is_empty() || what.starts_with("stray"), "{what}");
    }
}

#[test]
fn a_vision_restart_is_believed_once_consistent_over_several_frames() {
    // The vision system restarts at instant 20: its clock starts again at 0.
    let confirm = EstimatorConfig::default().confirm_frames as usize;
    let mut process = Process::new(EstimatorConfig {
        cameras: 2,
        ..EstimatorConfig::default()
    });
    let mut first_world_after = None;
    for k in 0..60 {
        let now = CLOCK + k as f64 * PERIOD + LATENCY;
        let t = if k < 20 { k as f64 } else { (k - 20) as f64 } * PERIOD;
        let published = process.worlds.len();
        for camera in 0..2 {
            let x = 0.5 + 0.1 * camera as f64;
            process.arrive(frame(camera, t, now, &[(camera as u8, Vec2::new(x, 0.0))]));
        }
        process.advance(now + 0.001);
        if k >= 20 && first_world_after.is_none() && process.worlds.len() > published {
            first_world_after = Some(k - 20);
        }
    }
    let counters = process.est.counters();
    assert_eq!(counters.restarts, 1);
    // The frames of the new clock wait for `confirm_frames` of one camera, then the other is
    // confirmed on that clock too.
    assert_eq!(first_world_after, Some(confirm - 1), "{counters:?}");
    let world = process.est.world(CLOCK + 59.0 * PERIOD + LATENCY);
    assert_eq!(world.ours.len(), 2, "{:?}", world.ours);
    let offset = CLOCK + 20.0 * PERIOD + LATENCY;
    assert!((process.est.world_capture_time(offset + 39.0 * PERIOD) - 39.0 * PERIOD).abs() < 1e-3);
}

#[test]
fn a_robot_reported_twice_by_one_camera_is_fused_once_where_it_is() {
    let mut process = Process::new(EstimatorConfig {
        cameras: 1,
        ..EstimatorConfig::default()
    });
    for k in 0..40 {
        let t = k as f64 * PERIOD;
        let at = Vec2::new(1.0 + t, 0.0);
        // From instant 20 on, the camera also mistakes another pattern for robot 2.
        let robots = if k < 20 {
            vec![(2, at)]
        } else {
            vec![(2, at + Vec2::new(0.0, 0.3)), (2, at)]
        };
        process.arrive(frame(0, t, CLOCK + t + LATENCY, &robots));
    }
    let now = CLOCK + 39.0 * PERIOD + LATENCY;
    let robot = *process.est.world(now).our_robot(2).expect("robot 2");
    assert!(
        (robot.pos - Vec2::new(1.0 + 39.0 * PERIOD, 0.0)).norm() < 1e-3,
        "{robot:?}"
    );
    assert_eq!(process.est.counters().outliers, 20, "the other detection each time");
}
