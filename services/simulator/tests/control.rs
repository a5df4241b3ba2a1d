//! Inputs other than robot motion: simulator control (teleports), dribbler feedback, grSim
//! packets, commands for the scripted team, and stepping in odd increments.

mod common;

use common::{run, simulator};
use domain::Vec2;
use proto::sim::{
    RobotCommand, RobotControl, RobotId, SimulatorCommand, SimulatorControl, Team, TeleportBall, TeleportRobot,
};
use simulator::TeamColor;
use stack_config::Division;

fn teleport_robot(team: Team, id: u32, x: f32, y: f32, present: Option<bool>) -> TeleportRobot {
    TeleportRobot {
        id: RobotId {
            id: Some(id),
            team: Some(team as i32),
        },
        x: Some(x),
        y: Some(y),
        orientation: Some(0.0),
        v_x: None,
        v_y: None,
        v_angular: None,
        present,
        by_force: None,
    }
}

fn command(control: SimulatorControl) -> SimulatorCommand {
    SimulatorCommand {
        control: Some(control),
        config: None,
    }
}

#[test]
fn teleports_move_the_ball_and_robots_and_take_robots_off_the_field() {
    let mut sim = simulator(false, Division::B, 1);
    let ball = TeleportBall {
        x: Some(1.0),
        y: Some(-1.0),
        z: None,
        vx: Some(2.0),
        vy: Some(0.0),
        vz: None,
        teleport_safely: None,
        roll: Some(true),
        by_force: None,
    };
    let control = SimulatorControl {
        teleport_ball: Some(ball),
        teleport_robot: vec![
            teleport_robot(Team::Yellow, 4, -2.0, 2.0, None),
            teleport_robot(Team::Blue, 5, 0.0, 0.0, Some(false)),
            // A new robot beyond the configured team size.
            teleport_robot(Team::Blue, 9, -3.0, -2.0, Some(true)),
        ],
        simulation_speed: Some(2.0),
    };
    let response = sim.apply_simulator_command(&command(control));
    assert!(response.errors.is_empty(), "{:?}", response.errors);
    assert_eq!(sim.ball().pos, Vec2::new(1.0, -1.0));
    assert_eq!(sim.robot(TeamColor::Yellow, 4).unwrap().pos, Vec2::new(-2.0, 2.0));
    assert!(!sim.robot(TeamColor::Blue, 5).unwrap().present);
    assert!(sim.robot(TeamColor::Blue, 9).unwrap().present);
    assert_eq!(sim.simulation_speed(), 2.0);
    // A rolling teleport has no sliding phase: after 1 s it lost exactly |a_roll| * 1 s.
    let mut seen = std::collections::BTreeSet::new();
    run(&mut sim, 1.0, |sim| {
        for packet in sim.camera_packets() {
            seen.extend(packet.detection.unwrap().robots_blue.iter().filter_map(|r| r.robot_id));
        }
    });
    assert!((sim.ball().vel.x - (2.0 - 0.26)).abs() < 1e-9, "{:?}", sim.ball().vel);
    assert!(!seen.contains(&5), "a robot off the field is not seen");
    assert!(seen.contains(&9));
}

#[test]
fn bad_teleports_are_reported() {
    let mut sim = simulator(false, Division::B, 1);
    let mut no_team = teleport_robot(Team::Blue, 1, 0.0, 0.0, None);
    no_team.id.team = None;
    let control = SimulatorControl {
        teleport_ball: None,
        teleport_robot: vec![no_team, teleport_robot(Team::Blue, 40, 0.0, 0.0, None)],
        simulation_speed: Some(-1.0),
    };
    let response = sim.apply_simulator_command(&command(control));
    assert_eq!(response.errors.len(), 3, "{:?}", response.errors);
}

#[test]
fn the_dribbler_reports_ball_contact_and_holds_the_ball() {
    let mut sim = simulator(false, Division::B, 1);
    sim.teleport_robot(TeamColor::Blue, 2, Vec2::new(-2.0, -2.0), 0.0);
    sim.teleport_ball(Vec2::new(-2.0 + 0.0965 + 0.004, -2.0), Vec2::zeros());
    let dribble = RobotControl {
        robot_commands: vec![RobotCommand {
            id: 2,
            move_command: None,
            kick_speed: None,
            kick_angle: None,
            dribbler_speed: Some(5000.0),
        }],
    };
    let mut last = None;
    run(&mut sim, 0.1, |sim| {
        last = Some(sim.apply_robot_control(TeamColor::Blue, &dribble))
    });
    let response = last.unwrap();
    assert_eq!(response.feedback.len(), 6);
    let contact = |id: u32| {
        response
            .feedback
            .iter()
            .find(|f| f.id == id)
            .unwrap()
            .dribbler_ball_contact
    };
    assert_eq!(contact(2), Some(true));
    assert_eq!(contact(1), Some(false));
    assert_eq!(sim.ball().held_by(), Some((TeamColor::Blue, 2)));
}

#[test]
fn commands_for_the_scripted_team_are_refused() {
    let mut sim = simulator(true, Division::B, 1);
    let control = RobotControl {
        robot_commands: vec![RobotCommand {
            id: 1,
            move_command: None,
            kick_speed: Some(5.0),
            kick_angle: None,
            dribbler_speed: None,
        }],
    };
    let response = sim.apply_robot_control(TeamColor::Yellow, &control);
    assert_eq!(response.errors.len(), 1);
    assert_eq!(response.errors[0].code.as_deref(), Some("team_scripted"));
    let response = sim.apply_robot_control(TeamColor::Blue, &control);
    assert!(response.errors.is_empty());
    let unknown = RobotControl {
        robot_commands: vec![RobotCommand {
            id: 12,
            move_command: None,
            kick_speed: None,
            kick_angle: None,
            dribbler_speed: None,
        }],
    };
    assert_eq!(sim.apply_robot_control(TeamColor::Blue, &unknown).errors.len(), 1);
}

#[test]
fn a_grsim_packet_drives_a_robot_and_replaces_the_ball() {
    let mut sim = simulator(false, Division::B, 1);
    let robot_command = proto::grsim::GrSimRobotCommand {
        id: 3,
        kickspeedx: 0.0,
        kickspeedz: 0.0,
        veltangent: 0.0,
        velnormal: 1.0,
        velangular: 0.0,
        spinner: false,
        wheelsspeed: false,
        wheel1: None,
        wheel2: None,
        wheel3: None,
        wheel4: None,
    };
    let packet = proto::grsim::GrSimPacket {
        commands: Some(proto::grsim::GrSimCommands {
            timestamp: 0.0,
            isteamyellow: true,
            robot_commands: vec![robot_command],
        }),
        replacement: Some(proto::grsim::GrSimReplacement {
            ball: Some(proto::grsim::GrSimBallReplacement {
                x: Some(0.5),
                y: Some(0.5),
                vx: None,
                vy: None,
            }),
            robots: vec![proto::grsim::GrSimRobotReplacement {
                x: 2.0,
                y: -1.0,
                dir: 90.0,
                id: 3,
                yellowteam: true,
                turnon: None,
            }],
        }),
    };
    run(&mut sim, 0.5, |sim| sim.apply_grsim_packet(&packet));
    let robot = sim.robot(TeamColor::Yellow, 3).unwrap();
    // The replacement is repeated every step, so the robot stays put but is asked to move left
    // (its left is -x at 90 degrees).
    assert_eq!(robot.pos, Vec2::new(2.0, -1.0));
    assert!((robot.orientation - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert_eq!(sim.ball().pos, Vec2::new(0.5, 0.5));
    let only_commands = proto::grsim::GrSimPacket {
        replacement: None,
        ..packet
    };
    run(&mut sim, 0.5, |sim| sim.apply_grsim_packet(&only_commands));
    let robot = sim.robot(TeamColor::Yellow, 3).unwrap();
    assert!(
        (robot.vel.x + 1.0).abs() < 1e-9 && robot.vel.y.abs() < 1e-9,
        "{:?}",
        robot.vel
    );
}

#[test]
fn stepping_in_frame_sized_increments_does_not_drift() {
    let mut sim = simulator(false, Division::B, 1);
    for _ in 0..600 {
        sim.step(1.0 / 60.0);
    }
    assert!((sim.time() - 10.0).abs() < 1e-9, "{}", sim.time());
    sim.step(0.0004);
    assert!((sim.time() - 10.0).abs() < 1e-9);
    sim.step(0.0006);
    assert!((sim.time() - 10.001).abs() < 1e-9, "{}", sim.time());
}
