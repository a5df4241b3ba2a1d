//! The simulated ball against the closed forms of the stack's ball model (domain::ball).

mod common;

use common::{run, simulator, STEP};
use domain::ball::{BallModel, ChipModel};
use domain::Vec2;
use simulator::{ActuatorCommand, BallMotion, MotionRequest, TeamColor};
use simulator::{OperatorRequest, Simulator};

/// A Division A field with no opponent and the referee halted: nothing but physics touches
/// the ball (a kickoff would put it back on the centre spot).
fn field_to_ourselves() -> Simulator {
    let mut sim = simulator(false, Division::A, 1);
    sim.operator_request(OperatorRequest::Halt);
    sim
}
use stack_config::Division;

/// Rolls a ball from `start` at `v0` along +x and returns (distance to rest, time to rest) and
/// the distance after `probe_time`.
fn roll_out(v0: f64, probe_time: f64) -> (f64, f64, f64) {
    // Division A leaves 12 m of length; y = -4 keeps the ball clear of the robots.
    let mut sim = field_to_ourselves();
    let start = Vec2::new(-5.5, -4.0);
    sim.teleport_ball(start, Vec2::new(v0, 0.0));
    let mut rest_time = None;
    let mut probe_distance = None;
    let mut t = 0.0;
    run(&mut sim, 30.0, |sim| {
        t += STEP;
        if probe_distance.is_none() && t >= probe_time - 1e-9 {
            probe_distance = Some(sim.ball().pos.x - start.x);
        }
        if rest_time.is_none() && sim.ball().vel.norm() == 0.0 {
            rest_time = Some(t);
        }
    });
    let ball = sim.ball();
    assert!((ball.pos.y - start.y).abs() < 1e-9, "a straight kick stays on its line");
    (
        ball.pos.x - start.x,
        rest_time.expect("the ball comes to rest"),
        probe_distance.unwrap(),
    )
}

#[test]
fn ball_travel_distance_and_time_match_the_two_phase_closed_forms() {
    let model = BallModel::default();
    for v0 in [0.8, 2.0, 3.2] {
        let probe = model.switch_time(v0) + 0.5;
        let (distance, time, probe_distance) = roll_out(v0, probe);
        let expected_distance = model.total_distance(v0);
        let expected_time = model.rest_time(v0);
        assert!(
            (distance / expected_distance - 1.0).abs() < 0.02,
            "v0 {v0}: distance {distance} vs {expected_distance}"
        );
        assert!(
            (time / expected_time - 1.0).abs() < 0.02,
            "v0 {v0}: time {time} vs {expected_time}"
        );
        let expected_probe = model.distance_at(v0, probe);
        assert!(
            (probe_distance / expected_probe - 1.0).abs() < 0.02,
            "v0 {v0}: distance after {probe} s {probe_distance} vs {expected_probe}"
        );
    }
}

#[test]
fn a_ball_kicked_by_a_robot_slides_then_rolls_like_the_model() {
    let mut sim = field_to_ourselves();
    let model = BallModel::default();
    let robot_pos = Vec2::new(-5.0, -4.0);
    sim.teleport_robot(TeamColor::Blue, 3, robot_pos, 0.0);
    // Just in front of the kicker.
    sim.teleport_ball(robot_pos + Vec2::new(0.075 + 0.0215 + 0.01, 0.0), Vec2::zeros());
    let kick = ActuatorCommand {
        kick_speed: 3.0,
        ..ActuatorCommand::default()
    };
    let mut kicked_at = None;
    let mut switch_speed = None;
    let mut t = 0.0;
    run(&mut sim, 15.0, |sim| {
        t += STEP;
        if kicked_at.is_none() {
            sim.command_robot(TeamColor::Blue, 3, kick);
            if sim.ball().vel.norm() > 0.0 {
                kicked_at = Some((t, sim.ball().pos.x));
            }
        } else if t < 0.3 {
            // Back off so the robot does not touch the ball again.
            let back = MotionRequest::Local {
                forward: -1.0,
                left: 0.0,
                angular: 0.0,
            };
            sim.command_robot(
                TeamColor::Blue,
                3,
                ActuatorCommand {
                    motion: back,
                    ..ActuatorCommand::default()
                },
            );
        }
        if switch_speed.is_none() && sim.ball().motion == BallMotion::Rolling {
            switch_speed = Some(sim.ball().vel.norm());
        }
    });
    let (_, kick_x) = kicked_at.expect("the kicker fired");
    let switch_speed = switch_speed.expect("the ball started rolling");
    assert!(
        (switch_speed / model.switch_speed(3.0) - 1.0).abs() < 0.02,
        "switch at {switch_speed}"
    );
    let distance = sim.ball().pos.x - kick_x;
    let expected = model.total_distance(3.0);
    assert!(
        (distance / expected - 1.0).abs() < 0.02,
        "kicked ball went {distance} m, model {expected}"
    );
}

#[test]
fn a_chip_lands_and_rolls_where_the_chip_model_predicts() {
    let chip = ChipModel::default();
    let mut sim = field_to_ourselves();
    let robot_pos = Vec2::new(-5.0, -4.0);
    sim.teleport_robot(TeamColor::Blue, 3, robot_pos, 0.0);
    let ball_start = robot_pos + Vec2::new(0.075 + 0.0215 + 0.005, 0.0);
    sim.teleport_ball(ball_start, Vec2::zeros());
    let (speed, angle) = (4.0f64, 40.0f64);
    let chip_command = ActuatorCommand {
        kick_speed: speed,
        kick_angle: angle.to_radians(),
        ..ActuatorCommand::default()
    };
    let mut kicked_at = None;
    let mut t = 0.0;
    let mut max_height: f64 = 0.0;
    let mut after_kick = Vec::new();
    run(&mut sim, 3.0, |sim| {
        t += STEP;
        match kicked_at {
            None => {
                sim.command_robot(TeamColor::Blue, 3, chip_command);
                if sim.ball().z > 0.0 {
                    kicked_at = Some(t);
                }
            }
            Some(kick_time) => after_kick.push((t - kick_time, sim.ball().pos, sim.ball().z)),
        }
        max_height = max_height.max(sim.ball().z);
    });
    assert!(kicked_at.is_some(), "the chip kicker fired");
    let (vxy, vz) = (speed * angle.to_radians().cos(), speed * angle.to_radians().sin());
    let apex = vz * vz / (2.0 * chip.gravity);
    assert!((max_height / apex - 1.0).abs() < 0.02, "apex {max_height} vs {apex}");
    // The kick step already moved the ball by one step of flight.
    for probe in [0.3, 0.9, 2.0] {
        let &(elapsed, pos, z) = after_kick
            .iter()
            .find(|(elapsed, _, _)| *elapsed >= probe - 1e-9)
            .expect("probe inside the run");
        let expected = chip.predict(ball_start, Vec2::new(vxy, 0.0), vz, elapsed + STEP);
        let travelled = pos.x - ball_start.x;
        let expected_travel = expected.position.x - ball_start.x;
        assert!(
            (travelled / expected_travel - 1.0).abs() < 0.02,
            "after {elapsed} s: {travelled} m vs {expected_travel} m"
        );
        assert!(
            (z - expected.position.z).abs() < 0.01,
            "after {elapsed} s: height {z} vs {}",
            expected.position.z
        );
    }
}
