//! The built-in game controller: kickoffs, goals, balls out, free kicks, FORCE_START and
//! operator requests, as seen in the real `Referee` packets it sends; ball placement, penalties
//! and yellow cards played out with the scripted opponent, judged from the truth.

mod common;

use common::{run, simulator, simulator_with};
use domain::game::{Color, RefereeCommand};
use domain::Vec2;
use proto::referee::{Command, Referee};
use proto::sim::{RobotCommand, RobotControl};
use simulator::{GameEvent, OperatorRequest, Simulator, TeamColor};
use stack_config::{BallPlacement, Division, Preset};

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
    // The referee places the ball itself here (the teams' placement: below).
    let mut sim = simulator_with(1, |c| {
        c.scripted_opponent = false;
        c.referee.ball_placement = BallPlacement::Automatic;
    });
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

fn yellow_on_field(sim: &Simulator) -> usize {
    let field = sim.field();
    sim.robots()
        .iter()
        .filter(|r| r.present && r.team == TeamColor::Yellow && field.contains(r.pos, -0.09))
        .count()
}

/// The scripted team (yellow) brings the ball out over the touch line back to the spot and
/// takes its free kick, in both presets; the packet names the spot and why.
#[test]
fn the_scripted_team_places_the_ball_for_its_free_kick() {
    for preset in [Preset::Ideal, Preset::Realistic] {
        let mut sim = simulator_with(2, |c| c.preset = preset);
        run(&mut sim, 2.5, |_| {});
        sim.operator_request(OperatorRequest::ForceStart);
        // Out over the top touch line with nobody touching it, from yellow's half: yellow's.
        sim.teleport_ball(Vec2::new(1.0, 3.05), Vec2::zeros());
        let mut packets = Vec::new();
        collect_referee(&mut sim, 2.2, &mut packets);
        assert!(
            matches!(sim.game_events(), [GameEvent::BallOut { .. }]),
            "{preset:?}: {:?}",
            sim.game_events()
        );
        assert_eq!(
            sim.referee_state().command,
            RefereeCommand::BallPlacement(Color::Yellow)
        );
        let spot = Vec2::new(1.0, 2.8);
        let placing = packets.last().unwrap();
        let designated = placing.designated_position.as_ref().expect("the spot is sent");
        assert_eq!((designated.x, designated.y), (1000.0, 2800.0));
        assert_eq!(
            placing.game_events[0].known_type(),
            Some(proto::game_event::Type::BallLeftFieldTouchLine)
        );
        let mut placed_at = None;
        run(&mut sim, 30.0, |sim| {
            if placed_at.is_none() && sim.referee_state().command == RefereeCommand::DirectFree(Color::Yellow) {
                placed_at = Some(sim.ball().pos);
            }
        });
        let placed =
            placed_at.unwrap_or_else(|| panic!("{preset:?}: no free kick after 30 s: {:?}", sim.game_events()));
        assert!((placed - spot).norm() < 0.15, "{preset:?}: the ball at {placed:?}");
        assert!(
            sim.game_events().iter().any(|e| matches!(
                e,
                GameEvent::PlacementSucceeded {
                    by: TeamColor::Yellow,
                    ..
                }
            )),
            "{preset:?}"
        );
    }
}

/// Blue (nobody drives it here) is asked first and fails: after its 30 s the scripted team
/// places the ball and the kick is its.
#[test]
fn a_team_that_fails_to_place_loses_the_free_kick_to_the_team_that_places() {
    let mut sim = simulator_with(2, |_| {});
    run(&mut sim, 2.5, |_| {});
    sim.operator_request(OperatorRequest::Place {
        team: TeamColor::Blue,
        spot: Vec2::new(1.0, -1.0),
    });
    run(&mut sim, 29.9, |_| {});
    assert_eq!(sim.referee_state().command, RefereeCommand::BallPlacement(Color::Blue));
    run(&mut sim, 0.2, |_| {});
    assert_eq!(
        sim.referee_state().command,
        RefereeCommand::BallPlacement(Color::Yellow)
    );
    assert_eq!(sim.team_record(TeamColor::Blue).placement_failures, 1);
    let mut kick = None;
    run(&mut sim, 30.0, |sim| {
        kick = kick.or(match sim.referee_state().command {
            c @ RefereeCommand::DirectFree(_) => Some((c, sim.ball().pos)),
            _ => None,
        });
    });
    let (command, ball) = kick.expect("a free kick after the placement");
    assert_eq!(command, RefereeCommand::DirectFree(Color::Yellow));
    assert!((ball - Vec2::new(1.0, -1.0)).norm() < 0.15, "{ball:?}");
}

/// A penalty for the scripted team: its taker behind the ball on the mark, the others a metre
/// behind it, then the kick, which scores or fails, and the game goes on.
#[test]
fn the_scripted_team_forms_up_for_its_penalty_and_takes_it() {
    let mut sim = simulator_with(4, |_| {});
    run(&mut sim, 2.5, |_| {});
    sim.operator_request(OperatorRequest::Penalty(TeamColor::Yellow));
    run(&mut sim, 2.1, |_| {});
    assert_eq!(
        sim.referee_state().command,
        RefereeCommand::PreparePenalty(Color::Yellow)
    );
    // Yellow attacks the -x goal: the mark 6 m in front of it.
    let mark = Vec2::new(1.5, 0.0);
    assert!((sim.ball().pos - mark).norm() < 1e-9);
    // NORMAL_START comes once the formation stands (blue, doing nothing here, stands in its
    // kickoff formation a metre behind the ball as yellow sees it).
    let mut formed = None;
    run(&mut sim, 12.0, |sim| {
        if formed.is_none() && sim.referee_state().command == RefereeCommand::NormalStart {
            formed = Some(sim.robots().to_vec());
        }
    });
    let formed = formed.expect("NORMAL_START");
    for (id, pos) in formed
        .iter()
        .filter(|r| r.team == TeamColor::Yellow)
        .map(|r| (r.id, r.pos))
    {
        let distance = (pos - mark).norm();
        if distance < 0.4 {
            assert!(pos.x > mark.x, "the taker {id} behind the ball: {pos:?}");
        } else if id != 0 {
            assert!(pos.x > mark.x + 1.0, "yellow {id} not a metre behind the ball: {pos:?}");
        }
    }
    run(&mut sim, 12.0, |_| {});
    let over = sim.game_events().iter().any(|e| {
        matches!(
            e,
            GameEvent::Goal {
                scored_by: TeamColor::Yellow,
                ..
            } | GameEvent::PenaltyFailed {
                by: TeamColor::Yellow,
                ..
            }
        )
    });
    assert!(over, "{:?}", sim.game_events());
}

/// A yellow card (one foul is enough here): the scripted team takes a robot off the field while
/// it runs, so the referee sees no more robots than allowed.
#[test]
fn a_yellow_card_takes_a_scripted_robot_off_the_field() {
    let mut sim = simulator_with(5, |c| c.referee.fouls_per_yellow_card = 1);
    run(&mut sim, 2.5, |_| {});
    let ball = Vec2::new(-1.0, 1.0);
    sim.teleport_ball(ball, Vec2::zeros());
    sim.operator_request(OperatorRequest::FreeKick(TeamColor::Blue));
    // A yellow robot held 0.3 m from blue's free kick past the grace: a foul, a card.
    run(&mut sim, 2.2, |sim| {
        sim.teleport_robot(TeamColor::Yellow, 3, ball + Vec2::new(0.3, 0.0), 0.0)
    });
    let record = sim.team_record(TeamColor::Yellow).clone();
    assert_eq!(
        (record.fouls, record.yellow_cards, record.max_allowed_bots),
        (1, 1, 5),
        "{:?}",
        sim.game_events()
    );
    assert_eq!(yellow_on_field(&sim), 6);
    run(&mut sim, 10.0, |_| {});
    assert_eq!(yellow_on_field(&sim), 5, "one robot went off");
    assert!(
        !sim.game_events().iter().any(|e| matches!(
            e,
            GameEvent::Foul(simulator::Foul {
                kind: simulator::FoulKind::TooManyRobots { .. },
                ..
            })
        )),
        "{:?}",
        sim.game_events()
    );
}

#[test]
fn at_the_break_the_handlers_carry_every_robot_to_its_teams_new_half() {
    let mut sim = simulator_with(1, |config| {
        config.referee.half_duration_s = 2.0;
        config.referee.halftime_s = 1.0;
    });
    // Both teams' robots stay where the first half's kickoff put them: nobody commands ours,
    // and the scripted team stands still in the break's HALT.
    run(&mut sim, 2.5, |_| {});
    assert_eq!(sim.referee_state().command, RefereeCommand::Halt);
    let before: Vec<(Vec2, bool)> = sim.robots().iter().map(|r| (r.pos, r.present)).collect();
    let blue_positive = sim.blue_on_positive_half();
    run(&mut sim, 0.6, |_| {});
    assert_ne!(sim.blue_on_positive_half(), blue_positive, "the sides changed");
    assert!(matches!(sim.referee_state().command, RefereeCommand::PrepareKickoff(_)));
    for (robot, (pos, present)) in sim.robots().iter().zip(before) {
        if !present {
            continue;
        }
        let moved = (robot.pos + pos).norm();
        assert!(
            moved < 0.05,
            "{:?} {} at {:?}, was at {:?}",
            robot.team,
            robot.id,
            robot.pos,
            pos
        );
        let own_half = if (robot.team == TeamColor::Blue) == sim.blue_on_positive_half() {
            1.0
        } else {
            -1.0
        };
        assert!(
            robot.pos.x * own_half >= -0.1,
            "{:?} {} in its own half: {:?}",
            robot.team,
            robot.id,
            robot.pos
        );
    }
    assert!(sim.ball().pos.norm() < 1e-9, "the ball on the centre mark");
}
