use super::*;
use domain::vision::RobotDetection;
use domain::Vec2;

fn team() -> Team {
    Team {
        color: Color::Blue,
        goal_on_negative_x: true,
        frame_rate_hz: 60.0,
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
fn a_capture_instant_is_published_once_every_known_camera_reported() {
    let mut est = Estimator::new(EstimatorConfig::default(), team());
    // Learn that cameras 0 and 1 exist.
    est.push(frame(0, 0.0, &[]), 100.0);
    est.push(frame(1, 0.0, &[]), 100.0);
    est.world(100.0);
    assert!(
        matches!(est.push(frame(0, 1.0 / 60.0, &[]), 100.017), Flush::At(_)),
        "camera 1 still missing"
    );
    assert_eq!(est.push(frame(1, 1.0 / 60.0, &[]), 100.018), Flush::Now);
}

#[test]
fn a_missing_camera_delays_the_world_by_the_camera_wait_only() {
    let cfg = EstimatorConfig::default();
    let wait = cfg.camera_wait_ms * 1e-3;
    let mut est = Estimator::new(cfg, team());
    est.push(frame(0, 0.0, &[]), 100.0);
    est.push(frame(1, 0.0, &[]), 100.0);
    est.world(100.0);
    match est.push(frame(0, 1.0 / 60.0, &[]), 100.017) {
        Flush::At(t) => assert!((t - (100.017 + wait)).abs() < 1e-9),
        other => panic!("{other:?}"),
    }
    // The next instant of camera 0 closes the previous one at once, and waits for camera 1.
    assert!(matches!(
        est.push(frame(0, 2.0 / 60.0, &[]), 100.034),
        Flush::Closed { .. }
    ));
    assert!(est.pending(), "the new instant is kept for its other cameras");
}

#[test]
fn overlapping_cameras_are_fused_into_one_robot_near_the_truth() {
    let mut est = Estimator::new(EstimatorConfig::default(), team());
    let mut world = World::default();
    for k in 0..60 {
        let t = k as f64 / 60.0;
        let x = 1.0 + 0.5 * t; // 0.5 m/s along x
                               // Two cameras see the robot with opposite small errors.
        est.push(frame(0, t, &[(4, x + 0.004, 0.2)]), t + 100.0);
        est.push(frame(1, t, &[(4, x - 0.004, 0.2)]), t + 100.0);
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
    for k in 0..5 {
        let t = k as f64 / 60.0;
        est.push(frame(0, t, &[(1, 2.0, 1.0)]), t + 100.0);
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
    est.push(frame(0, 0.0, &[(1, 0.0, 0.0)]), 100.0);
    assert!(!est.world(100.0).stale);
    assert!(est.world(100.5).stale);
}
