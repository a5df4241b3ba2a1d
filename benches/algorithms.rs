//! Criterion timings of the hot algorithms: the CalcMotion2D time query that strategy calls
//! thousands of times a frame, a full trajectory, and an estimator update for 22 robots.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use domain::calc_motion::{calc_motion_2d, time_2d, MotionLimits};
use domain::vision::{CameraDetections, RobotDetection};
use domain::Vec2;
use estimator::{Estimator, Team};

/// Deterministic pseudo-random numbers (xorshift), so every run times the same cases.
struct Cases(u64);
impl Cases {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn vec(&mut self, scale: f64) -> Vec2 {
        Vec2::new((self.next() - 0.5) * scale, (self.next() - 0.5) * scale)
    }
}

fn motion(c: &mut Criterion) {
    let limits = MotionLimits::default();
    let mut cases = Cases(0x5eed);
    let problems: Vec<(Vec2, Vec2, Vec2)> = (0..1024)
        .map(|_| (cases.vec(9.0), cases.vec(4.0), cases.vec(9.0)))
        .collect();
    let mut i = 0;
    c.bench_function("calc_motion time_2d", |b| {
        b.iter(|| {
            i = (i + 1) % problems.len();
            let (p0, v0, target) = problems[i];
            time_2d(black_box(p0), black_box(v0), black_box(target), &limits)
        })
    });
    c.bench_function("calc_motion calc_motion_2d", |b| {
        b.iter(|| {
            i = (i + 1) % problems.len();
            let (p0, v0, target) = problems[i];
            calc_motion_2d(black_box(p0), black_box(v0), black_box(target), &limits)
        })
    });
}

fn estimator_update(c: &mut Criterion) {
    let team = Team {
        color: domain::game::Color::Blue,
        goal_on_negative_x: true,
        frame_rate_hz: 60.0,
    };
    let mut estimator = Estimator::new(stack_config::EstimatorConfig::default(), team);
    let robots = |k: u32| -> Vec<RobotDetection> {
        (0..11)
            .map(|id| RobotDetection {
                id,
                pos: Vec2::new(id as f64 * 0.3 + k as f64 * 0.01, 1.0),
                orientation: Some(0.1),
                confidence: 1.0,
            })
            .collect()
    };
    let mut k = 0u32;
    c.bench_function("estimator update, 22 robots and a ball, one camera", |b| {
        b.iter(|| {
            k += 1;
            let t = k as f64 / 60.0;
            let frame = CameraDetections {
                camera_id: 0,
                frame_number: k,
                t_capture: t,
                received: t + 100.0,
                balls: vec![domain::vision::BallDetection {
                    pos: Vec2::new(0.01 * k as f64 % 3.0, 0.0),
                    z: 0.0,
                    confidence: 1.0,
                }],
                blue: robots(k),
                yellow: robots(k),
            };
            let _ = black_box(estimator.push(frame, t + 100.0));
            black_box(estimator.world(t + 100.0))
        })
    });
}

criterion_group!(benches, motion, estimator_update);
criterion_main!(benches);
