//! Accuracy of the perception path in one process: the simulator's camera packets, encoded as
//! on the wire, go through the vision stage's decoder and the frame the process publishes into
//! the estimator, and the worlds it produces are compared with the simulator's truth.
//!
//! The stack clock is the simulator's clock: a packet is received at the simulation time at
//! which it is taken out. The estimator maps capture times onto that clock by its smallest
//! observed delay, which is all it needs.

use domain::game::Color;
use domain::{Vec2, World};
use estimator::{Estimator, Flush, Team};
use ipc_types::{CameraFrame, FrameHeader};
use prost::Message;
use simulator::cameras::{layout, Camera};
use simulator::{ActuatorCommand, MotionRequest, Simulator, SimulatorSetup, TeamColor};
use stack_config::{EstimatorConfig, SimulatorConfig};
use std::collections::BTreeMap;
use vision::{decode_vision, RefereeTracker};

const SEED: u64 = 7;
const DURATION_S: f64 = 6.0;
/// Tracks are confirmed after three detections and the filters settle within a few frames;
/// worlds before this are not judged.
const WARM_UP_S: f64 = 0.5;
const MAX_PACKET_BYTES: usize = 65_000;
/// Gain of the test's own path follower (1/s): velocity command = path velocity + gain * error.
const FOLLOW_GAIN: f64 = 3.0;

/// Where a robot is driven: a reference position and velocity at every time.
#[derive(Debug, Clone, Copy)]
enum Path {
    Still(Vec2),
    /// From `centre - amplitude` to `centre + amplitude` and back, starting at rest.
    Line {
        centre: Vec2,
        amplitude: Vec2,
        omega: f64,
    },
    Circle {
        centre: Vec2,
        radius: f64,
        omega: f64,
    },
}

impl Path {
    fn at(self, t: f64) -> (Vec2, Vec2) {
        match self {
            Path::Still(p) => (p, Vec2::zeros()),
            Path::Line {
                centre,
                amplitude,
                omega,
            } => (
                centre - amplitude * (omega * t).cos(),
                amplitude * (omega * (omega * t).sin()),
            ),
            Path::Circle { centre, radius, omega } => {
                let (s, c) = (omega * t).sin_cos();
                (centre + Vec2::new(c, s) * radius, Vec2::new(-s, c) * (radius * omega))
            }
        }
    }
}

/// Six robots a team, on paths that cross the overlap strips of the four cameras (|x| <= 0.1,
/// |y| <= 0.1) and keep clear of each other and of the ball's lane (y = -1.2).
fn paths() -> Vec<(TeamColor, u32, Path)> {
    let v = Vec2::new;
    let line = |centre, amplitude, omega| Path::Line {
        centre,
        amplitude,
        omega,
    };
    let circle = |centre, radius, omega| Path::Circle { centre, radius, omega };
    use TeamColor::{Blue, Yellow};
    vec![
        // On y = 0: always seen by two cameras.
        (Blue, 0, Path::Still(v(-4.2, 0.0))),
        (Blue, 1, line(v(-1.5, 0.0), v(0.8, 0.0), 2.0)),
        // Across x = 0 at y = 2.5.
        (Blue, 2, line(v(0.0, 2.5), v(1.0, 0.0), 1.5)),
        (Blue, 3, circle(v(-2.6, 1.6), 0.6, 2.2)),
        (Blue, 4, line(v(-3.2, -2.0), v(0.0, 0.5), 2.5)),
        (Blue, 5, Path::Still(v(-0.8, 1.2))),
        (Yellow, 0, Path::Still(v(4.2, 0.0))),
        // Across y = 0 at x = 1.5.
        (Yellow, 1, line(v(1.5, 0.0), v(0.0, 0.8), 2.0)),
        // Across x = 0 at y = -2.5.
        (Yellow, 2, line(v(0.0, -2.5), v(1.0, 0.0), 1.5)),
        (Yellow, 3, circle(v(2.6, -1.6), 0.6, -2.2)),
        (Yellow, 4, line(v(2.8, 1.8), v(0.6, 0.0), 2.2)),
        // The centre: seen by all four cameras.
        (Yellow, 5, Path::Still(v(0.03, -0.04))),
    ]
}

/// The truth after one physics step.
#[derive(Debug, Clone)]
struct Truth {
    robots: Vec<(TeamColor, u32, Vec2)>,
    ball: Vec2,
}

fn truth(sim: &Simulator) -> Truth {
    Truth {
        robots: sim
            .robots()
            .iter()
            .filter(|r| r.present)
            .map(|r| (r.team, r.id, r.pos))
            .collect(),
        ball: sim.ball().pos,
    }
}

/// The truth at time `t` (s), interpolated between the physics steps around it as the
/// simulator's cameras do; `history[i]` holds the truth at i ms.
fn truth_at(history: &[Truth], t: f64) -> Truth {
    let i = (t * 1000.0).floor() as usize;
    let fraction = t * 1000.0 - i as f64;
    let (a, b) = (&history[i], &history[(i + 1).min(history.len() - 1)]);
    let lerp = |p: Vec2, q: Vec2| p + (q - p) * fraction;
    Truth {
        robots: a
            .robots
            .iter()
            .zip(&b.robots)
            .map(|(&(team, id, p), &(_, _, q))| (team, id, lerp(p, q)))
            .collect(),
        ball: lerp(a.ball, b.ball),
    }
}

/// Root mean square and maximum of position errors (m).
#[derive(Debug, Default, Clone, Copy)]
struct Errors {
    count: usize,
    sum_sq: f64,
    max: f64,
}

impl Errors {
    fn add(&mut self, e: f64) {
        self.count += 1;
        self.sum_sq += e * e;
        self.max = self.max.max(e);
    }

    fn rms(&self) -> f64 {
        (self.sum_sq / self.count as f64).sqrt()
    }
}

fn cameras_seeing(cameras: &[Camera], p: Vec2) -> usize {
    cameras.iter().filter(|c| c.sees(p)).count()
}

/// The frame the vision process publishes and the detections the estimator process reads from
/// it (f32 positions, the receive time carried as `origin_ns`).
fn through_ipc(d: &domain::vision::CameraDetections) -> domain::vision::CameraDetections {
    let origin_ns = (d.received * 1e9).round() as u64;
    let header = FrameHeader {
        seq: 1,
        origin_ns,
        publish_ns: origin_ns,
    };
    (&CameraFrame::new(header, d)).into()
}

#[test]
fn simulated_cameras_through_vision_and_estimator_match_the_truth_within_the_noise() {
    // The scripted opponent is off: the test drives both teams on fixed paths, so that no
    // robot meets another or the ball whatever the opponent's tactics become.
    let config = SimulatorConfig {
        scripted_opponent: false,
        ..SimulatorConfig::default()
    };
    let noise = config.noise_m;
    // One detection has a Gaussian error of `noise` per axis: a 2D error of RMS sqrt(2) noise.
    // The filtered and fused estimate must do no worse than one raw detection, with room for
    // the lag of robots that accelerate at up to 3 m/s^2: 2 noise, sqrt(2) times a detection.
    let bound = 2.0 * noise;
    let field = simulator::field::for_division(config.division);
    let cameras = layout(config.cameras, config.camera_overlap_m, &field);
    let mut sim = Simulator::new(SimulatorSetup::new(config, TeamColor::Blue), SEED);
    let paths = paths();
    for &(team, id, path) in &paths {
        sim.teleport_robot(team, id, path.at(0.0).0, 0.0);
    }
    // The ball rolls along y = -1.2 for 2.87 m and comes to rest in the strip around x = 0.
    sim.teleport_ball(Vec2::new(-2.85, -1.2), Vec2::new(1.8, 0.0));
    let present = |team| {
        let mut ids: Vec<u8> = sim
            .robots()
            .iter()
            .filter(|r| r.present && r.team == team)
            .map(|r| r.id as u8)
            .collect();
        ids.sort_unstable();
        ids
    };
    let (blue_ids, yellow_ids) = (present(TeamColor::Blue), present(TeamColor::Yellow));
    assert_eq!((blue_ids.len(), yellow_ids.len()), (6, 6));

    let mut estimator = Estimator::new(
        EstimatorConfig::default(),
        Team {
            color: Color::Blue,
            goal_on_negative_x: true,
            frame_rate_hz: 60.0,
        },
    );
    let mut referee = RefereeTracker::default();
    let mut history = vec![truth(&sim)];
    let mut offset = f64::INFINITY;
    let mut last_capture = f64::NEG_INFINITY;
    let mut robots: BTreeMap<(u8, u32), Errors> = BTreeMap::new();
    let (mut all, mut overlap, mut ball, mut ball_overlap) = (
        Errors::default(),
        Errors::default(),
        Errors::default(),
        Errors::default(),
    );
    // Detections of one robot (or the ball) by more than one camera in one capture instant.
    let (mut duplicated_robots, mut duplicated_balls) = (0, 0);
    let (mut instants, mut completed) = (0, 0);
    let (mut geometry_seen, mut worlds) = (false, 0);
    let mut top_speed: BTreeMap<(u8, u32), f64> = BTreeMap::new();

    for k in 1..=(DURATION_S * 60.0) as usize {
        // Commands at the camera rate, like radio; each robot follows its path.
        let t = sim.time();
        for &(team, id, path) in &paths {
            let (p, v) = path.at(t);
            let pos = sim.robot(team, id).expect("on the field").pos;
            let cmd = v + (p - pos) * FOLLOW_GAIN;
            let command = ActuatorCommand {
                motion: MotionRequest::Global {
                    vx: cmd.x,
                    vy: cmd.y,
                    angular: 0.0,
                },
                ..ActuatorCommand::stop()
            };
            assert!(sim.command_robot(team, id, command));
        }
        // One camera period, physics step by physics step, keeping the truth of every step.
        let end_ms = (k as f64 * 1000.0 / 60.0).round() as usize;
        while history.len() <= end_ms {
            sim.step(0.001);
            history.push(truth(&sim));
            assert!((sim.time() * 1000.0 - (history.len() - 1) as f64).abs() < 1e-6);
        }
        let now = sim.time();
        for r in sim.robots() {
            let fastest = top_speed.entry((r.team as u8, r.id)).or_insert(0.0f64);
            *fastest = fastest.max(r.vel.norm());
        }

        if let Some(packet) = sim.referee_packet() {
            referee
                .apply(&packet.encode_to_vec(), MAX_PACKET_BYTES)
                .expect("the simulator's referee packets decode");
            estimator.set_game_state(*referee.state());
        }
        let packets = sim.camera_packets();
        let mut seen: BTreeMap<(u64, u8, u8), usize> = BTreeMap::new();
        let mut last_flush = None;
        for packet in &packets {
            let bytes = packet.encode_to_vec();
            let decoded = decode_vision(&bytes, now, MAX_PACKET_BYTES).expect("the simulator's camera packets decode");
            if let Some((field, model)) = decoded.geometry {
                estimator.set_geometry(field, model);
                geometry_seen = true;
            }
            let Some(d) = decoded.detection else { continue };
            let d = through_ipc(&d);
            let instant = (d.t_capture * 1e6).round() as u64;
            for (team, list) in [(0, &d.blue), (1, &d.yellow)] {
                for r in list.iter() {
                    *seen.entry((instant, team, r.id)).or_default() += 1;
                }
            }
            if d.balls.len() == 1 {
                *seen.entry((instant, 2, 0)).or_default() += 1;
            }
            offset = offset.min(d.received - d.t_capture);
            last_capture = last_capture.max(d.t_capture);
            last_flush = Some(estimator.push(d, now));
        }
        duplicated_robots += seen.iter().filter(|(key, &n)| key.1 < 2 && n > 1).count();
        duplicated_balls += seen.iter().filter(|(key, &n)| key.1 == 2 && n > 1).count();
        if last_flush.is_none() {
            continue;
        }
        instants += 1;
        // The last camera of the instant completes it: nothing waits for a deadline.
        completed += usize::from(last_flush == Some(Flush::Now));
        // Every camera of this period is in: publish as the process does when the instant
        // completes.
        let world: World = estimator.world(now);
        if now < WARM_UP_S {
            continue;
        }
        worlds += 1;
        assert!(!world.stale, "world at {now} s is stale");
        // The world holds at the capture instant the estimator predicts to: `now` mapped back
        // by the clock offset, no earlier than the newest capture.
        let at = last_capture + (now - offset - last_capture).clamp(0.0, 0.2);
        let truth = truth_at(&history, at);

        // Our goal is at -x (the referee says blue is on the negative half): not mirrored, so
        // the world is in vision coordinates.
        assert!(estimator.our_goal_on_negative_x());
        for (team, listed, expected) in [
            (TeamColor::Blue, &world.ours, &blue_ids),
            (TeamColor::Yellow, &world.theirs, &yellow_ids),
        ] {
            let mut ids: Vec<u8> = listed.iter().map(|r| r.id).collect();
            ids.sort_unstable();
            assert_eq!(&ids, expected, "{team:?} robots at {now} s: every robot exactly once");
            for r in listed.iter() {
                let &(_, _, true_pos) = truth
                    .robots
                    .iter()
                    .find(|&&(tm, id, _)| tm == team && id == u32::from(r.id))
                    .expect("a robot of the simulator");
                let error = (r.pos - true_pos).norm();
                robots.entry((team as u8, u32::from(r.id))).or_default().add(error);
                all.add(error);
                if cameras_seeing(&cameras, true_pos) >= 2 {
                    overlap.add(error);
                }
            }
        }
        let b = world.ball.unwrap_or_else(|| panic!("no ball in the world at {now} s"));
        let error = (b.pos - truth.ball).norm();
        ball.add(error);
        if cameras_seeing(&cameras, truth.ball) >= 2 {
            ball_overlap.add(error);
        }
    }

    println!("noise {noise} m, bound {bound} m (RMS), {worlds} worlds judged, {instants} capture instants");
    println!(
        "robots: RMS {:.5} m max {:.5} m over {} positions; in an overlap: RMS {:.5} m over {}",
        all.rms(),
        all.max,
        all.count,
        overlap.rms(),
        overlap.count
    );
    for ((team, id), e) in &robots {
        let team = if *team == TeamColor::Blue as u8 {
            "blue"
        } else {
            "yellow"
        };
        println!("  {team} {id}: RMS {:.5} m max {:.5} m", e.rms(), e.max);
    }
    println!(
        "ball: RMS {:.5} m max {:.5} m over {}; in an overlap: RMS {:.5} m over {}",
        ball.rms(),
        ball.max,
        ball.count,
        ball_overlap.rms(),
        ball_overlap.count
    );
    println!("duplicate detections merged: robots {duplicated_robots}, ball {duplicated_balls}");

    assert!(geometry_seen, "camera 0 sent the geometry");
    // The half came from the referee, not only from the estimator's default.
    assert_eq!(referee.state().blue_on_positive_half, Some(false));
    // The robots on paths really moved (the slowest path peaks at 1.25 m/s).
    for &(team, id, path) in &paths {
        if !matches!(path, Path::Still(_)) {
            let fastest = top_speed[&(team as u8, id)];
            assert!(fastest > 1.0, "{team:?} {id} reached only {fastest} m/s");
        }
    }
    assert!(worlds >= 300, "{worlds} worlds judged");
    assert_eq!(
        completed, instants,
        "every capture instant completed by its last camera"
    );
    // Overlapping cameras really did report the same objects, and the world still listed each
    // once (checked above) and placed it within the noise (checked here).
    assert!(
        duplicated_robots >= 3 * worlds,
        "{duplicated_robots} duplicate robot detections"
    );
    assert!(duplicated_balls >= 20, "{duplicated_balls} duplicate ball detections");
    assert!(overlap.count >= 3 * worlds && ball_overlap.count >= 20);
    assert!(all.rms() < bound, "robot RMS error {} m over {bound} m", all.rms());
    assert!(overlap.rms() < bound, "robot RMS error in overlaps {} m", overlap.rms());
    for ((team, id), e) in &robots {
        assert!(
            e.rms() < bound,
            "robot {team}/{id}: RMS error {} m over {bound} m",
            e.rms()
        );
    }
    // Merged means fused: yellow 5 in the centre, seen by all four cameras, is placed more
    // precisely than blue 5, standing as still in the view of one camera (sqrt(4) = 2 in theory).
    let (fused, single) = (
        robots[&(TeamColor::Yellow as u8, 5)],
        robots[&(TeamColor::Blue as u8, 5)],
    );
    let still = |team, id| match paths.iter().find(|p| p.0 == team && p.1 == id) {
        Some(&(_, _, Path::Still(p))) => p,
        other => panic!("{other:?} stands still"),
    };
    assert_eq!(cameras_seeing(&cameras, still(TeamColor::Yellow, 5)), 4);
    assert_eq!(cameras_seeing(&cameras, still(TeamColor::Blue, 5)), 1);
    assert!(
        fused.rms() < 0.8 * single.rms(),
        "four cameras {} m, one camera {} m",
        fused.rms(),
        single.rms()
    );
    assert!(ball.rms() < bound, "ball RMS error {} m over {bound} m", ball.rms());
    assert!(
        ball_overlap.rms() < bound,
        "ball RMS error in overlaps {} m",
        ball_overlap.rms()
    );
}
