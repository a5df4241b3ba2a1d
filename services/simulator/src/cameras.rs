//! The vision system: cameras looking down on overlapping parts of the field, each producing
//! noisy detections with its own frame numbers, and handing its frames over after a latency.
//! Frames are kept in SI units here; `wire` converts them to `SSL_DetectionFrame`s.

use crate::occlusion::{self, Body, Point3};
use domain::geometry::wrap_angle;
use domain::{Field, Vec2};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Normal};
use stack_config::TeamColor;

/// How the cameras are set up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraSettings {
    pub count: u8,
    pub rate_hz: f64,
    /// Width of the strip seen by two neighbouring cameras (m).
    pub overlap: f64,
    pub height: f64,
    pub position_noise: f64,
    pub orientation_noise: f64,
    pub miss_probability: f64,
    /// Capture-to-send delay (s).
    pub latency: f64,
    /// Camera 0 carries the geometry in every this many frames.
    pub geometry_interval_frames: u32,
    /// Each camera on its own clock: a random phase, and its rate off by up to this (ppm).
    pub clocks: Option<ClockSpread>,
    /// The ball hidden behind robots (their bodies as the cameras see them).
    pub occluders: Option<Body>,
    /// The ball's radius (m): the cameras look at its centre.
    pub ball_radius: f64,
    /// Probability that a frame holds a ghost ball.
    pub ghost_probability: f64,
}

/// How far the cameras' clocks differ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClockSpread {
    pub rate_ppm: f64,
}

/// The image size reported in pixel coordinates.
const IMAGE_WIDTH_PX: f64 = 780.0;
const IMAGE_HEIGHT_PX: f64 = 580.0;
/// Processing time varies a little from frame to frame (s, uniform on top of the latency).
const LATENCY_JITTER: f64 = 0.0005;

/// One camera and the part of the field it sees.
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    pub id: u32,
    /// Seen rectangle (field coordinates).
    pub min: Vec2,
    pub max: Vec2,
    /// Where the camera hangs (above this point, at the configured height).
    pub centre: Vec2,
    frame_number: u32,
}

/// A camera's capture clock: capture k happens at `phase + k / rate_hz` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaptureClock {
    pub phase: f64,
    pub rate_hz: f64,
    /// The index of its next capture.
    next: u64,
}

impl Camera {
    pub fn sees(&self, p: Vec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    fn pixel(&self, p: Vec2) -> Vec2 {
        let size = self.max - self.min;
        Vec2::new(
            (p.x - self.min.x) / size.x * IMAGE_WIDTH_PX,
            (self.max.y - p.y) / size.y * IMAGE_HEIGHT_PX,
        )
    }
}

/// What the cameras look at: the true state at the capture instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Ball position and the height of its bottom above the carpet.
    pub ball: Option<(Vec2, f64)>,
    pub robots: Vec<SceneRobot>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneRobot {
    pub team: TeamColor,
    pub id: u32,
    pub pos: Vec2,
    pub orientation: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallSeen {
    pub pos: Vec2,
    pub confidence: f64,
    pub pixel: Vec2,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotSeen {
    pub id: u32,
    pub pos: Vec2,
    pub orientation: f64,
    pub confidence: f64,
    pub pixel: Vec2,
}

/// One camera's frame (SI units, simulator seconds).
#[derive(Debug, Clone, PartialEq)]
pub struct CameraFrame {
    pub camera_id: u32,
    pub frame_number: u32,
    pub t_capture: f64,
    pub t_sent: f64,
    pub balls: Vec<BallSeen>,
    pub blue: Vec<RobotSeen>,
    pub yellow: Vec<RobotSeen>,
    /// Whether this frame is sent together with the field geometry.
    pub with_geometry: bool,
}

/// A camera's capture instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capture {
    pub t: f64,
    /// The camera's index in `CameraSystem::cameras`.
    pub camera: usize,
}

/// All cameras, the frames in flight, and the noise source.
#[derive(Debug, Clone)]
pub struct CameraSystem {
    settings: CameraSettings,
    cameras: Vec<Camera>,
    /// One per camera.
    clocks: Vec<CaptureClock>,
    in_flight: Vec<CameraFrame>,
    rng: SmallRng,
    position_noise: Normal<f64>,
    orientation_noise: Normal<f64>,
}

impl CameraSystem {
    pub fn new(settings: CameraSettings, field: &Field, seed: u64) -> CameraSystem {
        let mut rng = SmallRng::seed_from_u64(seed);
        let cameras = layout(settings.count, settings.overlap, field);
        let clocks = cameras
            .iter()
            .map(|_| {
                let mut clock = CaptureClock {
                    phase: 0.0,
                    rate_hz: settings.rate_hz,
                    next: 0,
                };
                if let Some(spread) = settings.clocks {
                    clock.phase = rng.gen::<f64>() / settings.rate_hz;
                    let ppm = spread.rate_ppm;
                    if ppm > 0.0 {
                        clock.rate_hz *= 1.0 + rng.gen_range(-ppm..=ppm) * 1e-6;
                    }
                }
                clock
            })
            .collect();
        CameraSystem {
            settings,
            cameras,
            clocks,
            in_flight: Vec::new(),
            rng,
            position_noise: zero_mean_normal(settings.position_noise),
            orientation_noise: zero_mean_normal(settings.orientation_noise),
        }
    }

    pub fn cameras(&self) -> &[Camera] {
        &self.cameras
    }

    pub fn clocks(&self) -> &[CaptureClock] {
        &self.clocks
    }

    /// The capture instants in [from, to) of every camera, in time order (cameras capturing
    /// together in index order); each is consumed when returned.
    pub fn take_captures(&mut self, from: f64, to: f64) -> Vec<Capture> {
        let mut captures = Vec::new();
        for (index, clock) in self.clocks.iter_mut().enumerate() {
            loop {
                let t = clock.phase + clock.next as f64 / clock.rate_hz;
                if t >= to {
                    break;
                }
                clock.next += 1;
                if t >= from {
                    captures.push(Capture { t, camera: index });
                }
            }
        }
        captures.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.camera.cmp(&b.camera)));
        captures
    }

    /// Camera `index` takes a frame of `scene` at `t_capture`.
    pub fn capture(&mut self, index: usize, t_capture: f64, scene: &Scene) {
        let camera = self.cameras[index].clone();
        let mut balls = Vec::new();
        if let Some((pos, z)) = scene.ball {
            // A flying ball is seen where the line from the camera through it meets the
            // carpet: farther out from the camera, the higher it flies.
            let height = z.clamp(0.0, self.settings.height * 0.9);
            let seen_at =
                camera.centre + (pos - camera.centre) * (self.settings.height / (self.settings.height - height));
            if camera.sees(seen_at) && !self.hidden(&camera, pos, z, scene) && !self.missed() {
                let noisy = seen_at + self.noise_vector();
                balls.push(BallSeen {
                    pos: noisy,
                    confidence: 0.93,
                    pixel: camera.pixel(noisy),
                });
            }
        }
        if self.settings.ghost_probability > 0.0 && self.rng.gen::<f64>() < self.settings.ghost_probability {
            balls.push(self.ghost(&camera));
        }
        let mut blue = Vec::new();
        let mut yellow = Vec::new();
        for robot in &scene.robots {
            if !camera.sees(robot.pos) || self.missed() {
                continue;
            }
            let pos = robot.pos + self.noise_vector();
            let orientation = wrap_angle(robot.orientation + self.orientation_noise.sample(&mut self.rng));
            let seen = RobotSeen {
                id: robot.id,
                pos,
                orientation,
                confidence: 0.95,
                pixel: camera.pixel(pos),
            };
            match robot.team {
                TeamColor::Blue => blue.push(seen),
                TeamColor::Yellow => yellow.push(seen),
            }
        }
        let frame_number = camera.frame_number;
        self.cameras[index].frame_number = frame_number.wrapping_add(1);
        let jitter = self.rng.gen::<f64>() * LATENCY_JITTER;
        self.in_flight.push(CameraFrame {
            camera_id: camera.id,
            frame_number,
            t_capture,
            t_sent: t_capture + self.settings.latency + jitter,
            balls,
            blue,
            yellow,
            with_geometry: camera.id == 0 && frame_number.is_multiple_of(self.settings.geometry_interval_frames),
        });
    }

    /// Frames whose send time has come (t_sent <= now), in send order.
    pub fn take_due(&mut self, now: f64) -> Vec<CameraFrame> {
        let (mut due, waiting): (Vec<_>, Vec<_>) = self.in_flight.drain(..).partition(|f| f.t_sent <= now);
        self.in_flight = waiting;
        due.sort_by(|a, b| a.t_sent.total_cmp(&b.t_sent));
        due
    }

    /// Whether a robot stands between the camera and the ball's centre.
    fn hidden(&self, camera: &Camera, pos: Vec2, z: f64, scene: &Scene) -> bool {
        let Some(body) = &self.settings.occluders else {
            return false;
        };
        let eye = Point3 {
            xy: camera.centre,
            z: self.settings.height,
        };
        let ball = Point3 {
            xy: pos,
            z: z + self.settings.ball_radius,
        };
        scene
            .robots
            .iter()
            .any(|robot| occlusion::hides(body, robot.pos, robot.orientation, eye, ball))
    }

    /// A ball detection where there is none (a reflection, an orange shirt at the edge).
    fn ghost(&mut self, camera: &Camera) -> BallSeen {
        let pos = Vec2::new(
            self.rng.gen_range(camera.min.x..=camera.max.x),
            self.rng.gen_range(camera.min.y..=camera.max.y),
        );
        BallSeen {
            pos,
            confidence: self.rng.gen_range(0.3..=0.9),
            pixel: camera.pixel(pos),
        }
    }

    fn missed(&mut self) -> bool {
        self.settings.miss_probability > 0.0 && self.rng.gen::<f64>() < self.settings.miss_probability
    }

    fn noise_vector(&mut self) -> Vec2 {
        Vec2::new(
            self.position_noise.sample(&mut self.rng),
            self.position_noise.sample(&mut self.rng),
        )
    }
}

/// A Gaussian of the given sigma; a sigma that is not a non-negative number means no noise.
fn zero_mean_normal(sigma: f64) -> Normal<f64> {
    let sigma = if sigma.is_finite() && sigma > 0.0 { sigma } else { 0.0 };
    Normal::new(0.0, sigma).expect("a finite, non-negative sigma is valid")
}

/// Splits the area inside the boundary walls into a grid of `count` cells (two rows when the
/// count is even and at least 4, one row otherwise) and grows each cell by half the overlap
/// toward its neighbours.
pub fn layout(count: u8, overlap: f64, field: &Field) -> Vec<Camera> {
    let count = u32::from(count.max(1));
    let rows = if count >= 4 && count.is_multiple_of(2) { 2 } else { 1 };
    let columns = count / rows;
    let (wall_x, wall_y) = (field.wall_x(), field.wall_y());
    let cell = Vec2::new(2.0 * wall_x / columns as f64, 2.0 * wall_y / rows as f64);
    let mut cameras = Vec::new();
    for row in 0..rows {
        for column in 0..columns {
            let min = Vec2::new(-wall_x + column as f64 * cell.x, -wall_y + row as f64 * cell.y);
            let max = min + cell;
            let grow = |edge: f64, outer: f64| {
                if (edge - outer).abs() < 1e-9 {
                    0.0
                } else {
                    overlap / 2.0
                }
            };
            cameras.push(Camera {
                id: row * columns + column,
                min: Vec2::new(min.x - grow(min.x, -wall_x), min.y - grow(min.y, -wall_y)),
                max: Vec2::new(max.x + grow(max.x, wall_x), max.y + grow(max.y, wall_y)),
                centre: (min + max) / 2.0,
                frame_number: 0,
            });
        }
    }
    cameras
}

#[cfg(test)]
mod tests {
    use super::*;
    use stack_config::Division;

    fn settings() -> CameraSettings {
        CameraSettings {
            count: 4,
            rate_hz: 60.0,
            overlap: 0.2,
            height: 4.0,
            position_noise: 0.0,
            orientation_noise: 0.0,
            miss_probability: 0.0,
            latency: 0.004,
            geometry_interval_frames: 10,
            clocks: None,
            occluders: None,
            ball_radius: 0.0215,
            ghost_probability: 0.0,
        }
    }

    #[test]
    fn four_cameras_see_the_quadrants_with_an_overlap_strip() {
        let field = crate::field::for_division(Division::B);
        let cameras = layout(4, 0.2, &field);
        assert_eq!(cameras.len(), 4);
        let seeing = |p: Vec2| cameras.iter().filter(|c| c.sees(p)).map(|c| c.id).collect::<Vec<_>>();
        assert_eq!(seeing(Vec2::new(-2.0, -1.5)), vec![0]);
        assert_eq!(seeing(Vec2::new(2.0, 1.5)), vec![3]);
        assert_eq!(seeing(Vec2::new(0.05, 1.5)).len(), 2);
        assert_eq!(seeing(Vec2::new(0.05, 0.05)).len(), 4);
        assert_eq!(seeing(Vec2::new(0.15, 1.5)).len(), 1);
        // The whole area inside the walls is covered.
        assert_eq!(seeing(Vec2::new(-4.79, 3.29)).len(), 1);
    }

    #[test]
    fn captures_follow_the_frame_rate_and_leave_after_the_latency() {
        let field = crate::field::for_division(Division::B);
        let mut system = CameraSystem::new(settings(), &field, 3);
        let times = |captures: Vec<Capture>| captures.iter().map(|c| (c.t, c.camera)).collect::<Vec<_>>();
        // All four capture together, in camera order.
        assert_eq!(
            times(system.take_captures(0.0, 0.001)),
            vec![(0.0, 0), (0.0, 1), (0.0, 2), (0.0, 3)]
        );
        assert!(system.take_captures(0.001, 0.016).is_empty());
        assert_eq!(system.take_captures(0.016, 0.017).len(), 4);
        let scene = Scene {
            ball: Some((Vec2::new(1.0, 1.0), 0.0)),
            robots: vec![],
        };
        for camera in 0..4 {
            system.capture(camera, 1.0, &scene);
        }
        assert!(system.take_due(1.0039).is_empty());
        let frames = system.take_due(1.0045);
        assert_eq!(frames.len(), 4);
        assert_eq!(frames.iter().map(|f| f.balls.len()).sum::<usize>(), 1);
        assert!(frames.iter().all(|f| f.frame_number == 0 && f.t_capture == 1.0));
    }

    #[test]
    fn a_flying_ball_is_seen_displaced_away_from_the_camera() {
        let field = crate::field::for_division(Division::B);
        let mut system = CameraSystem::new(settings(), &field, 3);
        let centre = system.cameras()[3].centre;
        let true_pos = centre + Vec2::new(1.0, 0.0);
        system.capture(
            3,
            0.0,
            &Scene {
                ball: Some((true_pos, 1.0)),
                robots: vec![],
            },
        );
        let frames = system.take_due(1.0);
        let seen = frames.iter().find(|f| f.camera_id == 3).unwrap().balls[0].pos;
        // Similar triangles: 1 m out at 1 m height under a 4 m camera appears 4/3 m out.
        assert!((seen - (centre + Vec2::new(4.0 / 3.0, 0.0))).norm() < 1e-9, "{seen:?}");
    }

    #[test]
    fn asynchronous_cameras_capture_each_on_its_own_clock() {
        let field = crate::field::for_division(Division::B);
        let clocked = CameraSettings {
            clocks: Some(ClockSpread { rate_ppm: 100.0 }),
            ..settings()
        };
        let mut system = CameraSystem::new(clocked, &field, 3);
        let captures = system.take_captures(0.0, 10.0);
        let period = 1.0 / 60.0;
        for camera in 0..4 {
            let times: Vec<f64> = captures.iter().filter(|c| c.camera == camera).map(|c| c.t).collect();
            // Its first capture within a period, then steadily at its own rate, near 60 Hz.
            assert!(times[0] < period, "{}", times[0]);
            let own_period = (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64;
            let off = (own_period / period - 1.0).abs();
            assert!(off > 0.0 && off <= 100e-6, "{own_period}");
        }
        // In time order, and no two cameras at the same instant.
        assert!(captures.windows(2).all(|w| w[0].t < w[1].t), "{:?}", &captures[..8]);
        let phases: Vec<f64> = system.clocks().iter().map(|c| c.phase).collect();
        assert_eq!(
            CameraSystem::new(clocked, &field, 3)
                .clocks()
                .iter()
                .map(|c| c.phase)
                .collect::<Vec<_>>(),
            phases
        );
        // Synchronous cameras all capture together.
        let together = CameraSystem::new(settings(), &field, 3).take_captures(0.0, 10.0);
        assert!(together.chunks(4).all(|c| c.iter().all(|x| x.t == c[0].t)));
    }

    /// The balls camera 3 reports of a ball just behind a robot (from camera 3's centre),
    /// over 200 frames.
    fn balls_seen(occluders: Option<Body>, ghost_probability: f64) -> Vec<BallSeen> {
        let field = crate::field::for_division(Division::B);
        let seeing = CameraSettings {
            occluders,
            ghost_probability,
            ..settings()
        };
        let mut system = CameraSystem::new(seeing, &field, 5);
        let centre = system.cameras()[3].centre;
        let robot = centre + Vec2::new(-1.0, 0.0);
        let scene = Scene {
            ball: Some((robot + Vec2::new(-0.12, 0.0), 0.0)),
            robots: vec![SceneRobot {
                team: TeamColor::Yellow,
                id: 0,
                pos: robot,
                orientation: 0.0,
            }],
        };
        for k in 0..200 {
            system.capture(3, k as f64 / 60.0, &scene);
        }
        system.take_due(10.0).into_iter().flat_map(|f| f.balls).collect()
    }

    const BODY: Body = Body {
        radius: 0.09,
        front_distance: 0.075,
        height: 0.15,
        cover: 0.0,
    };

    #[test]
    fn a_ball_behind_a_robot_is_hidden_from_the_camera_beyond_it() {
        assert_eq!(balls_seen(None, 0.0).len(), 200);
        assert!(balls_seen(Some(BODY), 0.0).is_empty());
    }

    #[test]
    fn ghost_balls_appear_now_and_then_anywhere_in_the_view() {
        // Hidden, the real ball leaves only the ghosts.
        let ghosts = balls_seen(Some(BODY), 0.05);
        // 200 frames at 5 %: 10 expected, 2-22 is beyond four sigma.
        assert!((2..=22).contains(&ghosts.len()), "{}", ghosts.len());
        let field = crate::field::for_division(Division::B);
        let camera = &layout(4, 0.2, &field)[3];
        assert!(ghosts.iter().all(|g| camera.sees(g.pos)));
        let spread = ghosts.iter().map(|g| g.pos.x).fold(f64::NEG_INFINITY, f64::max)
            - ghosts.iter().map(|g| g.pos.x).fold(f64::INFINITY, f64::min);
        assert!(spread > 1.0, "{spread}");
        assert!(balls_seen(Some(BODY), 0.0).is_empty());
    }
}
