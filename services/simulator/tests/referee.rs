//! The built-in game controller: kickoffs, goals, balls out, free kicks, FORCE_START and
//! operator requests, as seen in the real `Referee` packets it sends.

mod common;

use common::{run, simulator};
use domain::game::{Color, RefereeCommand};
use domain::Vec2;
use proto::referee::{Command, Referee};
use proto::sim::{RobotCommand, RobotControl};
use simulator::{GameEvent, OperatorRequest, Simulator, TeamColor};
use stack_config::Division;

/// Runs `seconds`, collecting every referee packet sent.
fn collect_referee(sim: &mut Simulator, seconds: f64, packets: &mut Vec<Referee>) {
    run(sim, seconds, |sim| packets.extend(sim.referee_packet()));
}

fn commands(packets: &[Referee]) -> Vec<(u32, Command)> {
    let mut seen: Vec<(u32, Command)> = Vec::new();
    for p in packets {
        let entry = (p.command_counter, p.known_command().expect("a known command"));
        if seen.last() != Some(&entry) {
            seen.push(entry);
        }
    }
    seen
}

#[test]
fn the_game_starts_with_a_kickoff_then_normal_start() {
    let mut sim = simulator(false, Division::B, 1);
    let mut packets = Vec::new();
    collect_referee(&mut sim, 3.0, &mut packets);
    assert_eq!(
        commands(&packets),
        vec![(0, Command::PrepareKickoffBlue), (1, Command::NormalStart)]
    );
    // About 10 Hz, plus one on the change.
    assert!((30..=33).contains(&packets.len()), "{} packets in 3 s", packets.len());
    let first = &packets[0];
    assert_eq!(first.blue.name, "Blue");
    assert_eq!(first.yellow.name, "Yellow");
    assert_eq!((first.blue.goalkeeper, first.yellow.goalkeeper), (0, 0));
    // Our (blue) goal is at -x, so blue plays on the negative half.
    assert_eq!(first.blue_team_on_positive_half, Some(false));
    let normal_start = packets
        .iter()
        .find(|p| p.command == Command::NormalStart as i32)
        .unwrap();
    assert!(
        (normal_start.command_timestamp as f64 - 2.0e6).abs() <= 1000.0,
        "{}",
        normal_start.command_timestamp
    );
}

/// Our robot 1 shoots from just behind the centre spot at `speed` toward the +x goal.
fn shoot_from_centre(sim: &mut Simulator, speed: f32) {
    // Yellow (not scripted here) stands in the way at kickoff: take it off the field.
    for id in 0..6 {
        sim.set_robot_present(TeamColor::Yellow, id, false);
    }
    sim.teleport_robot(TeamColor::Blue, 1, Vec2::new(-0.0965 - 0.004, 0.0), 0.0);
    let control = RobotControl {
        robot_commands: vec![RobotCommand {
            id: 1,
            move_command: None,
            kick_speed: Some(speed),
            kick_angle: None,
            dribbler_speed: None,
        }],
    };
    run(sim, 0.05, |sim| {
        sim.apply_robot_control(TeamColor::Blue, &control);
    });
}

#[test]
fn a_shot_into_the_goal_is_counted_and_followed_by_a_kickoff_for_the_conceding_team() {
    let mut sim = simulator(false, Division::B, 1);
    let mut packets = Vec::new();
    collect_referee(&mut sim, 2.1, &mut packets);
    assert_eq!(sim.referee_state().command, RefereeCommand::NormalStart);
    shoot_from_centre(&mut sim, 6.5);
    collect_referee(&mut sim, 2.0, &mut packets);
    assert_eq!((sim.score(TeamColor::Blue), sim.score(TeamColor::Yellow)), (1, 0));
    assert!(matches!(
        sim.game_events(),
        [GameEvent::Goal {
            scored_by: TeamColor::Blue,
            ..
        }]
    ));
    collect_referee(&mut sim, 5.0, &mut packets);
    assert_eq!(
        commands(&packets),
        vec![
            (0, Command::PrepareKickoffBlue),
            (1, Command::NormalStart),
            (2, Command::Stop),
            (3, Command::PrepareKickoffYellow),
            (4, Command::NormalStart),
        ]
    );
    let stop = packets.iter().find(|p| p.command == Command::Stop as i32).unwrap();
    assert_eq!(stop.blue.score, 1);
    assert_eq!(stop.next_command, Some(Command::PrepareKickoffYellow as i32));
    // The ball was put back on the centre spot for the kickoff.
    assert!(sim.ball().pos.norm() < 1e-9, "{:?}", sim.ball().pos);
}

#[test]
fn a_ball_out_over_the_touch_line_gives_the_other_team_a_free_kick_then_force_start() {
    let mut sim = simulator(false, Division::B, 1);
    run(&mut sim, 2.1, |_| {});
    // A blue robot sends the ball out over the bottom touch line.
    sim.teleport_robot(TeamColor::Blue, 1, Vec2::new(1.0, -2.0), -std::f64::consts::FRAC_PI_2);
    sim.teleport_ball(Vec2::new(1.0, -2.0 - 0.0965 - 0.004), Vec2::zeros());
    let mut packets = Vec::new();
    let control = RobotControl {
        robot_commands: vec![RobotCommand {
            id: 1,
            move_command: None,
            kick_speed: Some(3.0),
            kick_angle: None,
            dribbler_speed: None,
        }],
    };
    run(&mut sim, 0.05, |sim| {
        sim.apply_robot_control(TeamColor::Blue, &control);
    });
    collect_referee(&mut sim, 1.0, &mut packets);
    assert_eq!(sim.referee_state().command, RefereeCommand::Stop);
    assert!(matches!(
        sim.game_events(),
        [GameEvent::BallOut {
            last_touch: Some(TeamColor::Blue),
            ..
        }]
    ));
    // Placed 0.2 m inside the touch line where it left, at rest.
    let ball = sim.ball();
    assert!(
        (ball.pos.y + 2.8).abs() < 1e-9 && (ball.pos.x - 1.0).abs() < 0.05,
        "{:?}",
        ball.pos
    );
    collect_referee(&mut sim, 1.5, &mut packets);
    assert_eq!(sim.referee_state().command, RefereeCommand::DirectFree(Color::Yellow));
    // Nobody takes it: FORCE_START 10 s after the free kick was given.
    let given_at = sim.current_referee_packet().command_timestamp as f64 * 1e-6;
    let until_just_before = given_at + 9.9 - sim.time();
    collect_referee(&mut sim, until_just_before, &mut packets);
    assert_eq!(sim.referee_state().command, RefereeCommand::DirectFree(Color::Yellow));
    collect_referee(&mut sim, 0.2, &mut packets);
    assert_eq!(sim.referee_state().command, RefereeCommand::ForceStart);
    let counters: Vec<u32> = commands(&packets).iter().map(|(c, _)| *c).collect();
    assert!(counters.windows(2).all(|w| w[1] == w[0] + 1), "{counters:?}");
}

#[test]
fn operator_requests_are_sent_at_once_with_a_new_counter() {
    let mut sim = simulator(false, Division::B, 1);
    run(&mut sim, 0.5, |sim| {
        sim.referee_packet();
    });
    sim.operator_request(OperatorRequest::Halt);
    let halt = sim.referee_packet().expect("a change is sent at once");
    assert_eq!((halt.known_command(), halt.command_counter), (Some(Command::Halt), 1));
    // HALT stays until the operator says otherwise.
    run(&mut sim, 5.0, |_| {});
    assert_eq!(sim.referee_state().command, RefereeCommand::Halt);
    sim.operator_request(OperatorRequest::FreeKick(TeamColor::Blue));
    assert_eq!(
        sim.referee_packet().unwrap().known_command(),
        Some(Command::DirectFreeBlue)
    );
    sim.operator_request(OperatorRequest::Stop);
    sim.operator_request(OperatorRequest::ForceStart);
    let packet = sim.referee_packet().unwrap();
    assert_eq!(
        (packet.known_command(), packet.command_counter),
        (Some(Command::ForceStart), 4)
    );
}
