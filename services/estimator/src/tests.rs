use super::*;
use domain::geometry::rotate;
use domain::random::SplitMix64;
use domain::vision::RobotDetection;

fn team() -> Team {
    Team {
        color: Color::Blue,
        goal_on_negative_x: true,
        frame_rate_hz: 60.0,
    }
}

/// Pushes a real frame: only a camera's first frames, before its clock is confirmed, are not
/// used.
fn push(est: &mut Estimator, frame: CameraDetections, now: f64) {
    match est.push(frame, now) {
        Ok(_) | Err(Rejected::Unconfirmed(_)) => {}
        Err(e) => panic!("a real frame rejected: {e}"),
    }
}

fn frame(camera_id: u32, t_capture: f64, robots: &[(u8, f64, f64)]) -> CameraDetections {
    CameraDetections {
        camera_id,
        frame_number: (t_capture * 60.0) as u32,
        t_capture,
        received: t_capture + 100.0,
        balls: vec![],
        blue: robots
            .iter()
            .map(|&(id, x, y)| RobotDetection {
                id,
                pos: Vec2::new(x, y),
                orientation: Some(0.0),
                confidence: 1.0,
            })
            .collect(),
        yellow: vec![],
    }
}

#[test]
fn overlapping_cameras_are_fused_into_one_robot_near_the_truth() {
    let mut est = Estimator::new(EstimatorConfig::default(), team());
    let mut world = World::default();
    for k in 0..60 {
        let t = k as f64 / 60.0;
        let x = 1.0 + 0.5 * t; // 0.5 m/s along x
                               // Two cameras see the robot with opposite small errors.
        push(&mut est, frame(0, t, &[(4, x + 0.004, 0.2)]), t + 100.0);
        push(&mut est, frame(1, t, &[(4, x - 0.004, 0.2)]), t + 100.0);
        world = est.world(t + 100.0);
    }
    assert_eq!(world.ours.len(), 1, "one robot, not one per camera");
    let r = world.ours[0];
    assert!((r.pos.x - (1.0 + 0.5 * 59.0 / 60.0)).abs() < 0.01, "{r:?}");
    assert!((r.vel.x - 0.5).abs() < 0.1, "{r:?}");
    assert!(!world.stale);
}

#[test]
fn the_world_is_team_relative() {
    let mut est = Estimator::new(
        EstimatorConfig::default(),
        Team {
            goal_on_negative_x: false,
            ..team()
        },
    );
    for k in 0..10 {
        let t = k as f64 / 60.0;
        push(&mut est, frame(0, t, &[(1, 2.0, 1.0)]), t + 100.0);
    }
    let world = est.world(100.1);
    assert!(
        (world.ours[0].pos - Vec2::new(-2.0, -1.0)).norm() < 0.01,
        "{:?}",
        world.ours[0]
    );
}

#[test]
fn without_cameras_the_world_turns_stale() {
    let mut est = Estimator::new(EstimatorConfig::default(), team());
    for k in 0..10 {
        let t = k as f64 / 60.0;
        push(&mut est, frame(0, t, &[(1, 0.0, 0.0)]), t + 100.0);
    }
    assert!(!est.world(100.15).stale);
    assert!(est.world(100.65).stale);
}

// --- Ball phase and kicks -----------------------------------------------------------------------

const FRAME_S: f64 = 1.0 / 60.0;

/// A camera frame with blue robots (id, position, orientation) and at most one ball.
fn scene(t_capture: f64, blue: &[(u8, Vec2, f64)], ball: Option<Vec2>) -> CameraDetections {
    CameraDetections {
        camera_id: 0,
        frame_number: (t_capture * 60.0).round() as u32,
        t_capture,
        received: t_capture + 100.0,
        balls: ball
            .map(|pos| domain::vision::BallDetection {
                pos,
                z: 0.0,
                confidence: 0.9,
            })
            .into_iter()
            .collect(),
        blue: blue
            .iter()
            .map(|&(id, pos, orientation)| RobotDetection {
                id,
                pos,
                orientation: Some(orientation),
                confidence: 1.0,
            })
            .collect(),
        yellow: vec![],
    }
}

/// Deterministic detection noise: uniform in +-`amplitude` per axis.
struct Noise(SplitMix64);

impl Noise {
    fn new(seed: u64) -> Noise {
        Noise(SplitMix64::new(seed))
    }

    fn vec(&mut self, amplitude: f64) -> Vec2 {
        Vec2::new(
            self.0.uniform(-amplitude, amplitude),
            self.0.uniform(-amplitude, amplitude),
        )
    }
}

fn unit(angle: f64) -> Vec2 {
    Vec2::new(angle.cos(), angle.sin())
}

/// A kick by our robot 0: the ball lies still in front of it for 0.5 s, then is kicked at
/// `v0` along the robot's heading, at `phase` (0..1) of a camera period. Returns the worlds
/// after every frame from the kick on, with the truth (position, velocity) at each world's
/// capture instant.
struct KickRun {
    worlds: Vec<Seen>,
    t_kick: f64,
}

/// One world of a kick run and the truth at its capture instant.
#[derive(Debug, Clone)]
struct Seen {
    world: World,
    pos: Vec2,
    vel: Vec2,
    phase: Option<BallPhase>,
    kick: Option<Kick>,
}

fn kick_run(v0: f64, heading: f64, phase: f64, frames_after: usize, command_known: bool) -> KickRun {
    let model = BallModel::default();
    let mut est = Estimator::new(EstimatorConfig::default(), team());
    let origin = Vec2::new(1.0, -0.5);
    let robot = (0u8, origin - unit(heading) * 0.1, heading);
    let mut noise = Noise::new(v0.to_bits() ^ heading.to_bits());
    let settle = 30;
    let t_kick = (settle as f64 - 1.0 + phase) * FRAME_S;
    if command_known {
        // Motion asked for the kick a little before.
        let kick = RobotCommand {
            kick_speed: v0,
            ..RobotCommand::stop(0)
        };
        est.set_commands(&[kick], t_kick + 100.0 - 0.03);
    }
    let truth = |t: f64| {
        if t <= t_kick {
            (origin, Vec2::zeros())
        } else {
            model.predict(
                origin,
                unit(heading) * v0,
                BallPhase::Sliding { kick_speed: v0 },
                t - t_kick,
            )
        }
    };
    let mut worlds = Vec::new();
    for k in 0..settle + frames_after {
        let t = k as f64 * FRAME_S;
        let ball = truth(t).0 + noise.vec(0.002);
        push(&mut est, scene(t, &[robot], Some(ball)), t + 100.0);
        let world = est.world(t + 100.0);
        if k >= settle {
            let at = est.world_capture_time(t + 100.0);
            let (pos, vel) = truth(at);
            // The world carries the phase the estimator predicts with.
            let phase = world.ball.map(|b| b.phase);
            assert_eq!(phase, est.ball_phase(t + 100.0));
            worlds.push(Seen {
                world,
                pos,
                vel,
                phase,
                kick: est.last_kick(),
            });
        }
    }
    KickRun { worlds, t_kick }
}

#[test]
fn a_kick_is_detected_within_two_frames_and_its_velocity_converges() {
    // (kick speed m/s, heading rad, moment of the kick within a camera period, our command known)
    let cases = [
        (2.0, 0.0, 0.2, false),
        (4.0, 1.0, 0.5, false),
        (6.5, -2.5, 0.8, false),
        (1.5, 3.0, 0.1, false),
        (5.0, 2.0, 0.95, false),
        (3.0, -0.7, 0.4, true),
        (6.0, 2.8, 0.6, true),
    ];
    for (v0, heading, phase, known) in cases {
        let case = format!("v0 {v0} heading {heading} phase {phase} command known {known}");
        let run = kick_run(v0, heading, phase, 20, known);
        assert!(run.t_kick > 0.0);
        // Detected within two frames after the kick, tentative at first, then confirmed.
        let detected = run
            .worlds
            .iter()
            .position(|w| w.kick.is_some())
            .expect("a kick is detected");
        assert!(detected < 2, "{case}: detected {} frames after the kick", detected + 1);
        let confirmed = run.worlds.iter().position(|w| w.kick.is_some_and(|k| k.confirmed));
        assert!(
            confirmed.is_some_and(|c| c <= detected + 3),
            "{case}: confirmed {confirmed:?}"
        );
        let kick = run.worlds.last().and_then(|w| w.kick).expect("kept");
        assert_eq!(kick.robot, Some((domain::Team::Ours, 0)), "{case}: the kicker");
        assert!(kick.confirmed && !kick.chip, "{case}: {kick:?}");
        // After six frames the velocity is within 0.15 m/s of the truth, after 20 within 0.05.
        let velocity_error = |frame: usize| {
            let seen = &run.worlds[frame - 1];
            (seen.world.ball.expect("a ball").vel - seen.vel).norm()
        };
        assert!(
            velocity_error(6) < 0.15,
            "{case}: {} m/s after 6 frames",
            velocity_error(6)
        );
        assert!(
            velocity_error(20) < 0.05,
            "{case}: {} m/s after 20 frames",
            velocity_error(20)
        );
        // The kick speed is known to a few cm/s, and the ball is said to slide.
        assert!((kick.speed - v0).abs() < 0.08, "{case}: kick speed {}", kick.speed);
        let estimated_time = kick.time - 100.0;
        assert!(
            (estimated_time - run.t_kick).abs() < 0.01,
            "{case}: kick at {estimated_time}"
        );
        match run.worlds[5].phase {
            Some(BallPhase::Sliding { kick_speed }) => assert!((kick_speed - v0).abs() < 0.08, "{case}"),
            other => panic!("{case}: phase {other:?}"),
        }
    }
}

#[test]
fn our_kick_command_gives_the_velocity_from_the_first_frame() {
    // The same kicks with and without our command: with it, the first world after the
    // detection already moves at about the kick speed.
    for (v0, heading, phase) in [(3.0, 0.5, 0.3), (6.0, -2.0, 0.5), (4.5, 3.0, 0.1)] {
        let first_error = |known: bool| {
            let run = kick_run(v0, heading, phase, 3, known);
            let seen = run.worlds.iter().find(|w| w.kick.is_some()).expect("detected");
            (seen.world.ball.expect("a ball").vel - seen.vel).norm()
        };
        let (with, without) = (first_error(true), first_error(false));
        assert!(
            with < 0.6 && with < 0.5 * without,
            "v0 {v0}: {with} m/s with the command, {without} without"
        );
    }
}

#[test]
fn a_kicked_ball_slides_then_rolls_from_k_times_the_kick_speed() {
    let model = BallModel::default();
    // (kick speed, seconds after the kick, sliding expected); t_sw = 0.12 v0.
    let cases = [
        (1.5, 0.12, true),
        (1.5, 0.3, false),
        (3.0, 0.3, true),
        (3.0, 0.45, false),
        (6.0, 0.65, true),
        (6.0, 0.8, false),
    ];
    for (v0, after, sliding) in cases {
        let frames = (after / FRAME_S).round() as usize + 2;
        let run = kick_run(v0, 0.3, 0.5, frames, false);
        let Seen {
            world, pos, vel, phase, ..
        } = run
            .worlds
            .iter()
            .find(|w| w.world.time - 100.0 - run.t_kick >= after)
            .cloned()
            .expect("long enough");
        let case = format!("v0 {v0}, {after} s after the kick");
        let switch = model.switch_time(v0);
        assert!(
            (switch - after).abs() > 0.04,
            "{case}: too close to the switch at {switch} s"
        );
        assert_eq!(
            matches!(phase, Some(BallPhase::Sliding { .. })),
            sliding,
            "{case}: {phase:?}"
        );
        // Predicted 0.5 s ahead in that phase, the ball is within 5 cm of the truth.
        let ball = world.ball.expect("a ball");
        let (predicted, _) = model.predict(ball.pos, ball.vel, phase.expect("on the ground"), 0.5);
        let (truth, _) = model.predict(pos, vel, BallPhase::Sliding { kick_speed: v0 }, 0.5);
        assert!(
            (predicted - truth).norm() < 0.05,
            "{case}: {} m off",
            (predicted - truth).norm()
        );
    }
}

#[test]
fn a_ball_that_appears_rolling_or_lies_still_is_rolling() {
    let model = BallModel::default();
    // (velocity the ball appears with)
    for vel in [Vec2::zeros(), Vec2::new(1.2, 0.4), Vec2::new(-0.3, -2.0)] {
        let mut est = Estimator::new(EstimatorConfig::default(), team());
        let start = Vec2::new(-1.0, 0.5);
        let mut noise = Noise::new(7);
        let mut last = None;
        for k in 0..40 {
            let t = k as f64 * FRAME_S;
            let (pos, _) = model.predict(start, vel, BallPhase::Rolling, t);
            push(&mut est, scene(t, &[], Some(pos + noise.vec(0.002))), t + 100.0);
            last = Some((est.world(t + 100.0), est.ball_phase(t + 100.0), t));
        }
        let (world, phase, t) = last.expect("worlds");
        assert_eq!(phase, Some(BallPhase::Rolling), "{vel:?}");
        assert!(est.last_kick().is_none(), "{vel:?}: {:?}", est.last_kick());
        let (truth_vel_pos, truth_vel) = model.predict(start, vel, BallPhase::Rolling, t);
        let ball = world.ball.expect("a ball");
        assert!((ball.pos - truth_vel_pos).norm() < 0.003, "{vel:?}");
        assert!((ball.vel - truth_vel).norm() < 0.05, "{vel:?}: {:?}", ball.vel);
    }
}

#[test]
fn one_displaced_detection_next_to_a_robot_is_no_kick() {
    // (displacement of one detection, m): a glitch, then the ball is seen where it lies.
    for jump in [0.02, 0.05, 0.2] {
        let mut est = Estimator::new(EstimatorConfig::default(), team());
        let ball = Vec2::new(0.5, 0.5);
        let robot = (3u8, Vec2::new(0.4, 0.5), 0.0);
        let mut noise = Noise::new(11);
        for k in 0..60 {
            let t = k as f64 * FRAME_S;
            let seen = if k == 40 { ball + Vec2::new(0.0, jump) } else { ball };
            push(&mut est, scene(t, &[robot], Some(seen + noise.vec(0.002))), t + 100.0);
            est.world(t + 100.0);
        }
        let t = 59.0 * FRAME_S + 100.0;
        let world = est.world(t);
        assert_eq!(est.kicks(), 0, "jump {jump}");
        assert!(!est.last_kick().is_some_and(|k| k.confirmed), "jump {jump}");
        assert_eq!(est.ball_phase(t), Some(BallPhase::Rolling), "jump {jump}");
        let b = world.ball.expect("a ball");
        assert!(
            (b.pos - ball).norm() < 0.004 && b.vel.norm() < 0.05,
            "jump {jump}: {b:?}"
        );
    }
}

#[test]
fn a_ball_placed_elsewhere_starts_over_at_rest() {
    // (distance the ball is moved, m): within the gate (0.5 m), but faster than any kick.
    for jump in [0.25, 0.45] {
        let mut est = Estimator::new(EstimatorConfig::default(), team());
        let (before, after) = (Vec2::new(-0.2, 0.0), Vec2::new(-0.2 + jump, 0.0));
        let robot = (1u8, Vec2::new(-0.35, 0.0), 0.0);
        let mut noise = Noise::new(3);
        for k in 0..40 {
            let t = k as f64 * FRAME_S;
            let ball = if k < 20 { before } else { after };
            push(&mut est, scene(t, &[robot], Some(ball + noise.vec(0.002))), t + 100.0);
            let world = est.world(t + 100.0);
            // Seen there twice (a ghost is seen once), the track starts over there.
            if k >= 21 {
                let b = world.ball.expect("a ball");
                assert!((b.pos - after).norm() < 0.01, "jump {jump}, frame {k}: {b:?}");
                assert!(b.vel.norm() < 0.3, "jump {jump}, frame {k}: {b:?}");
            }
        }
        assert!(est.last_kick().is_none(), "jump {jump}: {:?}", est.last_kick());
        assert_eq!(est.ball_phase(39.0 * FRAME_S + 100.0), Some(BallPhase::Rolling));
    }
}

// --- Latency compensation with our commands -----------------------------------------------------

/// Our robot 2 drives at `before` (robot-local forward, left) with orientation `orientation`;
/// 20 ms before the last detection motion publishes `after`, which acts 10 ms later (before
/// the last detection). The world is asked for 0.1 s after the last detection. Returns the
/// position errors (m) with and without the commands given to the estimator.
fn latency_case(orientation: f64, before: Vec2, after: Vec2, mirrored: bool) -> (f64, f64) {
    let model = CommandModel {
        command_latency: 0.01,
        vision_latency: 0.0,
        max_accel: 4.0,
        max_angular_accel: 50.0,
        lag: 0.0,
        timeout: 0.1,
    };
    let frames = 60;
    let t_last = (frames - 1) as f64 * FRAME_S;
    let published = t_last - 0.02;
    let acts = published + model.command_latency;
    let start = Vec2::new(-1.0, 0.3);
    // The truth: the robot's velocity ramps to the new command at the acceleration limit.
    let world_velocity = |local: Vec2| rotate(local, orientation);
    let truth = |t: f64| {
        let v0 = world_velocity(before);
        if t <= acts {
            return start + v0 * t;
        }
        let at_change = start + v0 * acts;
        let change = world_velocity(after) - v0;
        let ramp = change.norm() / model.max_accel;
        let tau = t - acts;
        if tau <= ramp {
            at_change + v0 * tau + change / change.norm() * (0.5 * model.max_accel * tau * tau)
        } else {
            at_change + v0 * ramp + change * (0.5 * ramp) + world_velocity(after) * (tau - ramp)
        }
    };
    let error = |with_commands: bool| {
        let mut est = Estimator::new(
            EstimatorConfig::default(),
            Team {
                goal_on_negative_x: !mirrored,
                ..team()
            },
        );
        est.set_command_model(model);
        let mut noise = Noise::new(5);
        for k in 0..frames {
            let t = k as f64 * FRAME_S;
            if with_commands {
                // Commands at the frame rate, as motion sends them: the old one until the change.
                let local = if t >= published { after } else { before };
                let c = RobotCommand {
                    id: 2,
                    forward: local.x,
                    left: local.y,
                    ..RobotCommand::default()
                };
                est.set_commands(&[c], t + 100.0);
            }
            if with_commands && t < published && t + FRAME_S >= published {
                let c = RobotCommand {
                    id: 2,
                    forward: after.x,
                    left: after.y,
                    ..RobotCommand::default()
                };
                est.set_commands(&[c], published + 100.0);
            }
            push(
                &mut est,
                scene(t, &[(2, truth(t) + noise.vec(0.001), orientation)], None),
                t + 100.0,
            );
            est.world(t + 100.0);
        }
        let now = t_last + 100.0 + 0.1;
        let world = est.world(now);
        let at = est.world_capture_time(now);
        let robot = world.our_robot(2).expect("our robot");
        let expected = mirror::point(truth(at), mirrored);
        (robot.pos - expected).norm()
    };
    (error(true), error(false))
}

#[test]
fn our_robots_are_predicted_with_the_commands_already_sent() {
    use std::f64::consts::{FRAC_PI_2, PI};
    let v = Vec2::new;
    // (orientation, local velocity before, after, mirrored)
    let cases = [
        (0.0, v(1.5, 0.0), v(0.0, 0.0), false),
        (FRAC_PI_2, v(1.0, 0.0), v(1.0, 1.0), false),
        (-2.0, v(0.0, 1.2), v(-1.0, 0.0), false),
        (PI, v(2.0, 0.0), v(0.0, 0.0), true),
        (0.7, v(0.0, 0.0), v(1.5, -0.5), true),
    ];
    for (orientation, before, after, mirrored) in cases {
        let (with, without) = latency_case(orientation, before, after, mirrored);
        let case = format!("orientation {orientation}, {before:?} -> {after:?}, mirrored {mirrored}");
        // What remains is the filter's lag at the last detection (the change acted 10 ms
        // before it): 2-6 mm here, against 2-2.5 cm without the commands.
        assert!(with < 0.008, "{case}: {with} m off with the commands");
        assert!(with < 0.3 * without, "{case}: {with} m with, {without} m without");
    }
}

#[test]
fn without_fresh_commands_our_robots_keep_their_filtered_velocity() {
    let mut est = Estimator::new(EstimatorConfig::default(), team());
    // A stop published long ago, and a command for a robot that is not on the field.
    est.set_commands(&[RobotCommand::stop(1)], 100.0);
    est.set_commands(
        &[RobotCommand {
            id: 9,
            forward: 2.0,
            ..RobotCommand::default()
        }],
        100.9,
    );
    for k in 0..60 {
        let t = k as f64 * FRAME_S;
        push(&mut est, scene(t, &[(1, Vec2::new(t, 0.0), 0.0)], None), t + 100.0);
        est.world(t + 100.0);
    }
    let now = 59.0 * FRAME_S + 100.1;
    let world = est.world(now);
    let at = est.world_capture_time(now);
    let r = world.our_robot(1).expect("robot 1");
    assert!((r.pos.x - at).abs() < 0.003 && (r.vel.x - 1.0).abs() < 0.05, "{r:?}");
}

/// Our kick is in the world from the moment its command acts, before any camera frame shows
/// the ball move; a commanded kick that does not happen shows only until the cameras have seen
/// the ball still for `PENDING_KICK_WINDOW`.
#[test]
fn our_kick_is_in_the_world_before_the_cameras_show_it() {
    let model = BallModel::default();
    let (v0, heading) = (5.0, 0.4);
    let origin = Vec2::new(1.0, -0.5);
    let robot = (0u8, origin - unit(heading) * 0.1, heading);
    let latency = CommandModel::default().command_latency + CommandModel::default().vision_latency;
    let settle = 30;
    // Between two captures.
    let t_kick = (settle as f64 - 0.5) * FRAME_S;
    for kicked in [true, false] {
        let mut est = Estimator::new(EstimatorConfig::default(), team());
        let mut noise = Noise::new(9);
        let truth = |t: f64| {
            if kicked && t > t_kick {
                let sliding = BallPhase::Sliding { kick_speed: v0 };
                model.predict(origin, unit(heading) * v0, sliding, t - t_kick)
            } else {
                (origin, Vec2::zeros())
            }
        };
        let frame = |est: &mut Estimator, k: usize, noise: &mut Noise| {
            let t = k as f64 * FRAME_S;
            push(est, scene(t, &[robot], Some(truth(t).0 + noise.vec(0.002))), t + 100.0);
            est.world(t + 100.0)
        };
        for k in 0..settle {
            frame(&mut est, k, &mut noise);
        }
        // The command is published so that it acts at the kick.
        let kick = RobotCommand {
            kick_speed: v0,
            ..RobotCommand::stop(0)
        };
        est.set_commands(&[kick], t_kick + 100.0 - latency);
        let now = t_kick + 0.008;
        let ball = est.world(now + 100.0).ball.expect("a ball");
        let (pos, vel) = truth(now);
        let kick_vel = unit(heading) * v0;
        assert!((ball.vel - kick_vel).norm() < 0.1, "kicked {kicked}: {:?}", ball.vel);
        assert_eq!(ball.phase, BallPhase::Sliding { kick_speed: v0 });
        if kicked {
            assert!(
                (ball.pos - pos).norm() < 0.01 && (ball.vel - vel).norm() < 0.1,
                "{ball:?}"
            );
        } else {
            // The cameras see the ball lie still: the phantom kick is gone within the window.
            let frames = (PENDING_KICK_WINDOW / FRAME_S).ceil() as usize + 1;
            let world = (settle..settle + frames).map(|k| frame(&mut est, k, &mut noise)).last();
            let ball = world.and_then(|w| w.ball).expect("a ball");
            assert!(ball.vel.norm() < 0.2 && (ball.pos - origin).norm() < 0.01, "{ball:?}");
        }
    }
}

// --- A ball the cameras lose: in a dribbler, behind a robot, a ghost ---------------------------

/// Where a ball touching the front of a robot at `pos` facing `orientation` is.
fn on_front(pos: Vec2, orientation: f64) -> Vec2 {
    pos + unit(orientation) * (domain::ROBOT.front_distance + domain::rules::BALL_RADIUS)
}

/// Runs frames 0..`frames` of our robot 0 at `robot(t)` and the ball at `ball(t)` (`None`:
/// hidden from the cameras); calls `check(k, t, world, truth)` after each frame.
fn hidden_run(
    frames: usize,
    robot: impl Fn(f64) -> (Vec2, f64),
    ball: impl Fn(usize, f64) -> Option<Vec2>,
    mut check: impl FnMut(usize, &Estimator, &World),
) {
    let mut est = Estimator::new(EstimatorConfig::default(), team());
    let mut noise = Noise::new(5);
    for k in 0..frames {
        let t = k as f64 * FRAME_S;
        let (pos, orientation) = robot(t);
        let seen = ball(k, t).map(|b| b + noise.vec(0.002));
        push(&mut est, scene(t, &[(0, pos, orientation)], seen), t + 100.0);
        let world = est.world(t + 100.0);
        check(k, &est, &world);
    }
}

#[test]
fn a_ball_hidden_in_a_dribbler_goes_where_the_robot_goes_and_leaves_in_a_kick() {
    // At rest for 0.5 s, then 0.5 m/s along +y turning at 1 rad/s; the ball on its front all
    // along, seen for the first 0.5 s only; at frame 90 a 3 m/s kick along the heading, the
    // ball in the robot's shadow for three frames.
    let robot = |t: f64| {
        let moving = (t - 0.5).clamp(0.0, 1.0);
        (Vec2::new(0.0, 0.5 * moving), moving)
    };
    let kick_at = 90;
    let t_kick = kick_at as f64 * FRAME_S;
    let truth = move |t: f64| {
        let (pos, orientation) = robot(t.min(t_kick));
        let front = on_front(pos, orientation);
        front + unit(orientation) * (3.0 * (t - t_kick).max(0.0))
    };
    let mut kicked_seen = false;
    hidden_run(
        kick_at + 12,
        robot,
        |k, t| (k < 30 || k >= kick_at + 3).then(|| truth(t)),
        |k, est, world| {
            let ball = world.ball.map(|b| b.pos);
            if (33..kick_at).contains(&k) {
                // Hidden for three frames and on, past the 300 ms a ball unseen is kept: where
                // the dribbler has it.
                let at = est.world_capture_time(k as f64 * FRAME_S + 100.0);
                let error = ball.map(|b| (b - truth(at)).norm());
                assert!(error.is_some_and(|e| e < 0.02), "frame {k}: {error:?}");
            }
            if k >= kick_at + 5 {
                let kick = est.last_kick().expect("the kick seen");
                assert_eq!(kick.robot, Some((domain::Team::Ours, 0)));
                kicked_seen = true;
                let at = est.world_capture_time(k as f64 * FRAME_S + 100.0);
                let error = ball.map(|b| (b - truth(at)).norm());
                assert!(error.is_some_and(|e| e < 0.05), "frame {k}: {error:?}");
            }
        },
    );
    assert!(kicked_seen);
}

#[test]
fn a_robot_that_drives_onto_a_hidden_ball_carries_it() {
    // The ball rests 0.3 m ahead, seen for 0.3 s; from 0.5 s the robot drives at it at 0.5 m/s,
    // stops touching it, then turns a quarter in 1 s.
    let start = Vec2::new(0.3, 0.0);
    let touch = start.x - (domain::ROBOT.front_distance + domain::rules::BALL_RADIUS);
    let arrive = 0.5 + touch / 0.5;
    let robot = move |t: f64| {
        let x = (0.5 * (t - 0.5)).clamp(0.0, touch);
        let turned = (t - arrive - 0.1).clamp(0.0, 1.0) * std::f64::consts::FRAC_PI_2;
        (Vec2::new(x, 0.0), turned)
    };
    hidden_run(
        150,
        robot,
        |k, _| (k < 18).then_some(start),
        |k, est, world| {
            let t = k as f64 * FRAME_S;
            if t > arrive + 0.05 {
                let at = est.world_capture_time(t + 100.0);
                let (pos, orientation) = robot(at);
                let error = world.ball.map(|b| (b.pos - on_front(pos, orientation)).norm());
                assert!(error.is_some_and(|e| e < 0.02), "frame {k}: {error:?}");
            }
        },
    );
}

/// A pass at 3 m/s caught on the front of a robot at rest facing it, hidden from the cameras
/// from 4 cm before the touch on: the world has the ball on the robot's front from the catch
/// on. Before, the check for a catch waited until the ball had been unseen for three frames,
/// by which time the coasted ball was past the front plate, and the world sent it on through
/// the robot at the pass's speed.
#[test]
fn a_pass_caught_out_of_sight_is_on_the_receivers_front() {
    let touch = domain::ROBOT.front_distance + domain::rules::BALL_RADIUS;
    let truth = move |t: f64| Vec2::new((1.5 - 3.0 * t).max(touch), 0.0);
    let caught = (1.5 - touch) / 3.0;
    hidden_run(
        60,
        |_| (Vec2::zeros(), 0.0),
        |_, t| (truth(t).x > touch + 0.04).then(|| truth(t)),
        |k, est, world| {
            let t = k as f64 * FRAME_S;
            if t > caught + 0.03 {
                let at = est.world_capture_time(t + 100.0);
                let error = world.ball.map(|b| (b.pos - truth(at)).norm());
                assert!(error.is_some_and(|e| e < 0.03), "frame {k}: {error:?} {:?}", world.ball);
            }
        },
    );
}

/// ... but a ball rolling into the robot's back out of sight is not put on its front, and one
/// seen rolling across just before the front plate is followed where it goes.
#[test]
fn a_ball_hidden_at_a_robots_back_or_seen_passing_its_front_is_not_caught() {
    let touch = domain::ROBOT.front_distance + domain::rules::BALL_RADIUS;
    let front = Vec2::new(touch, 0.0);
    // From behind at 2 m/s, hidden from 0.25 m behind the robot's centre on.
    let behind = |t: f64| Vec2::new(-1.0 + 2.0 * t, 0.0);
    hidden_run(
        50,
        |_| (Vec2::zeros(), 0.0),
        |_, t| (behind(t).x < -0.25).then(|| behind(t)),
        |k, _, world| {
            // Once its way is past the robot, it is not held at the front.
            if k as f64 * FRAME_S > 0.65 {
                let ball = world.ball.map(|b| b.pos);
                assert!(ball.is_none_or(|b| (b - front).norm() > 0.05), "frame {k}: {ball:?}");
            }
        },
    );
    // Across the front 5 mm before the plate at 2 m/s, seen all along.
    let across = move |t: f64| Vec2::new(touch + 0.005, -0.6 + 2.0 * t);
    hidden_run(
        36,
        |_| (Vec2::zeros(), 0.0),
        |_, t| Some(across(t)),
        |k, est, world| {
            let t = k as f64 * FRAME_S;
            if t > 0.3 {
                let at = est.world_capture_time(t + 100.0);
                let error = world.ball.map(|b| (b.pos - across(at)).norm());
                assert!(error.is_some_and(|e| e < 0.03), "frame {k}: {error:?}");
            }
        },
    );
}

#[test]
fn a_ghost_ball_seen_once_never_takes_the_track() {
    // The ball rests at (0.5, 0.5), unseen from frame 20; frame 32 holds one ghost at (-2, 1);
    // from frame 33 the ball is seen again, moved to (1.5, 0.5) while unseen.
    let ghost = Vec2::new(-2.0, 1.0);
    let moved = Vec2::new(1.5, 0.5);
    hidden_run(
        45,
        |_| (Vec2::new(-3.0, -2.0), 0.0),
        |k, _| match k {
            0..20 => Some(Vec2::new(0.5, 0.5)),
            32 => Some(ghost),
            33.. => Some(moved),
            _ => None,
        },
        |k, _, world| {
            if let Some(b) = world.ball {
                assert!((b.pos - ghost).norm() > 0.5, "frame {k}: {b:?}");
            }
            if k >= 35 {
                let b = world.ball.expect("the ball");
                assert!((b.pos - moved).norm() < 0.01, "frame {k}: {b:?}");
            }
        },
    );
}

#[test]
fn a_configured_ball_model_stands_against_the_geometrys() {
    let calibrated = stack_config::BallModelConfig {
        acc_slide: -2.5,
        acc_roll: -0.3,
        k_switch: 0.7,
    };
    let vision_says = BallModel {
        acc_slide: -3.5,
        acc_roll: -0.2,
        k_switch: 0.6,
    };
    let config = EstimatorConfig {
        ball_model: Some(calibrated),
        ..EstimatorConfig::default()
    };
    let mut est = Estimator::new(config, team());
    est.set_geometry(Field::default(), Some(vision_says));
    let model = *est.ball_model();
    assert_eq!((model.acc_slide, model.acc_roll, model.k_switch), (-2.5, -0.3, 0.7));
    // Unconfigured, the geometry's model is taken.
    let mut est = Estimator::new(EstimatorConfig::default(), team());
    est.set_geometry(Field::default(), Some(vision_says));
    assert_eq!(*est.ball_model(), vision_says);
}
