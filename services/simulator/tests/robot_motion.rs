//! Robots follow their commands within the configured limits, after the command latency, and
//! stop on their own when commands stop arriving.

mod common;

use common::{run, simulator, STEP};
use domain::Vec2;
use proto::sim::{
    robot_move_command, MoveGlobalVelocity, MoveLocalVelocity, RobotCommand, RobotControl, RobotMoveCommand,
};
use simulator::{ActuatorCommand, MotionRequest, TeamColor};
use stack_config::{Division, SimulatorConfig};

fn local(forward: f32, left: f32, angular: f32) -> RobotControl {
    let move_command = RobotMoveCommand {
        command: Some(robot_move_command::Command::LocalVelocity(MoveLocalVelocity {
            forward,
            left,
            angular,
        })),
    };
    RobotControl {
        robot_commands: vec![RobotCommand {
            id: 1,
            move_command: Some(move_command),
            kick_speed: None,
            kick_angle: None,
            dribbler_speed: None,
        }],
    }
}

#[test]
fn a_robot_accelerates_within_its_limits_up_to_its_speed_limit() {
    let mut sim = simulator(false, Division::B, 1);
    let limits = SimulatorConfig::default();
    sim.teleport_robot(TeamColor::Blue, 1, Vec2::new(-3.0, -2.5), 0.0);
    // Faster than the robot can go.
    let command = local(5.0, 0.0, 0.0);
    let mut previous = (Vec2::zeros(), 0.0);
    let mut max_accel: f64 = 0.0;
    let mut max_speed: f64 = 0.0;
    let mut speeds = Vec::new();
    run(&mut sim, 1.5, |sim| {
        let response = sim.apply_robot_control(TeamColor::Blue, &command);
        assert!(response.errors.is_empty(), "{:?}", response.errors);
        let robot = sim.robot(TeamColor::Blue, 1).unwrap();
        max_accel = max_accel.max((robot.vel - previous.0).norm() / STEP);
        max_speed = max_speed.max(robot.vel.norm());
        previous = (robot.vel, robot.angular_vel);
        speeds.push(robot.vel.norm());
    });
    assert!(
        max_accel <= limits.robot_max_accel * (1.0 + 1e-9),
        "accelerated at {max_accel} m/s^2"
    );
    assert!(
        max_accel > 0.99 * limits.robot_max_accel,
        "should use the full acceleration, got {max_accel}"
    );
    assert!(max_speed <= limits.robot_max_speed + 1e-9, "reached {max_speed} m/s");
    // Nothing moves during the command latency, then the speed grows linearly.
    let latency_steps = (limits.command_latency_ms / 1000.0 / STEP).round() as usize;
    assert!(
        speeds[..latency_steps].iter().all(|&s| s == 0.0),
        "moved before the latency: {:?}",
        &speeds[..10]
    );
    let after_half_second = speeds[latency_steps + 499];
    assert!(
        (after_half_second - 0.5 * limits.robot_max_accel).abs() < 0.01,
        "{after_half_second}"
    );
    assert!((speeds.last().unwrap() - limits.robot_max_speed).abs() < 1e-9);
    // Along its heading (orientation 0: +x).
    let robot = sim.robot(TeamColor::Blue, 1).unwrap();
    assert!(robot.vel.y.abs() < 1e-9 && robot.vel.x > 0.0);
}

#[test]
fn rotation_is_limited_in_rate_and_acceleration() {
    let mut sim = simulator(false, Division::B, 1);
    let limits = SimulatorConfig::default();
    let command = local(0.0, 0.0, 40.0);
    let mut previous = 0.0;
    let mut max_angular_accel: f64 = 0.0;
    run(&mut sim, 1.0, |sim| {
        sim.apply_robot_control(TeamColor::Blue, &command);
        let w = sim.robot(TeamColor::Blue, 1).unwrap().angular_vel;
        max_angular_accel = max_angular_accel.max((w - previous).abs() / STEP);
        previous = w;
    });
    assert!(max_angular_accel <= limits.robot_max_angular_accel * (1.0 + 1e-9));
    assert!(
        (previous - limits.robot_max_angular_speed).abs() < 1e-9,
        "spins at {previous}"
    );
}

#[test]
fn a_global_velocity_command_ignores_the_orientation() {
    let mut sim = simulator(false, Division::B, 1);
    sim.teleport_robot(TeamColor::Blue, 1, Vec2::new(-2.0, -2.0), 2.0);
    let move_command = RobotMoveCommand {
        command: Some(robot_move_command::Command::GlobalVelocity(MoveGlobalVelocity {
            x: 0.0,
            y: 1.0,
            angular: 0.0,
        })),
    };
    let control = RobotControl {
        robot_commands: vec![RobotCommand {
            id: 1,
            move_command: Some(move_command),
            kick_speed: None,
            kick_angle: None,
            dribbler_speed: None,
        }],
    };
    run(&mut sim, 1.0, |sim| {
        sim.apply_robot_control(TeamColor::Blue, &control);
    });
    let robot = sim.robot(TeamColor::Blue, 1).unwrap();
    assert!(
        robot.vel.x.abs() < 1e-9 && (robot.vel.y - 1.0).abs() < 1e-9,
        "{:?}",
        robot.vel
    );
    assert!((robot.orientation - 2.0).abs() < 1e-9);
}

#[test]
fn the_watchdog_stops_a_robot_that_hears_nothing() {
    let mut sim = simulator(false, Division::B, 1);
    let limits = SimulatorConfig::default();
    sim.teleport_robot(TeamColor::Blue, 1, Vec2::new(-3.0, -2.5), 0.0);
    let forward = ActuatorCommand {
        motion: MotionRequest::Local {
            forward: 1.0,
            left: 0.0,
            angular: 0.0,
        },
        ..ActuatorCommand::default()
    };
    run(&mut sim, 0.5, |sim| {
        sim.command_robot(TeamColor::Blue, 1, forward);
    });
    assert!((sim.robot(TeamColor::Blue, 1).unwrap().vel.x - 1.0).abs() < 1e-9);
    // Still driving shortly after the last command ...
    run(&mut sim, limits.robot_watchdog_ms / 1000.0, |_| {});
    assert!((sim.robot(TeamColor::Blue, 1).unwrap().vel.x - 1.0).abs() < 1e-9);
    // ... then braking at the acceleration limit to a standstill.
    run(&mut sim, 0.5, |_| {});
    assert_eq!(sim.robot(TeamColor::Blue, 1).unwrap().vel, Vec2::zeros());
}

#[test]
fn robots_do_not_drive_through_each_other_or_the_walls() {
    let mut sim = simulator(false, Division::B, 1);
    sim.teleport_robot(TeamColor::Blue, 1, Vec2::new(-2.0, -2.0), 0.0);
    sim.teleport_robot(TeamColor::Yellow, 1, Vec2::new(-1.0, -2.0), 0.0);
    let toward = |vx: f64| ActuatorCommand {
        motion: MotionRequest::Global {
            vx,
            vy: 0.0,
            angular: 0.0,
        },
        ..ActuatorCommand::default()
    };
    run(&mut sim, 1.5, |sim| {
        sim.command_robot(TeamColor::Blue, 1, toward(2.0));
        let blue = sim.robot(TeamColor::Blue, 1).unwrap().pos;
        let yellow = sim.robot(TeamColor::Yellow, 1).unwrap().pos;
        assert!((blue - yellow).norm() > 0.18 - 1e-6, "overlap: {blue:?} {yellow:?}");
    });
    // The blue robot pushed the yellow one.
    assert!(sim.robot(TeamColor::Yellow, 1).unwrap().pos.x > -0.5);
    run(&mut sim, 4.0, |sim| {
        sim.command_robot(TeamColor::Blue, 1, toward(3.0));
    });
    let wall_x = sim.field().wall_x();
    for team in [TeamColor::Blue, TeamColor::Yellow] {
        let robot = sim.robot(team, 1).unwrap();
        assert!(robot.pos.x <= wall_x - 0.09 + 1e-9, "{team:?} at {:?}", robot.pos);
    }
}
