//! The scripted opponent: its tactics are the four defending tactics (plus an attacker), it
//! obeys the referee, and it plays well enough to score against a team that does nothing.

mod common;

use common::{run, simulator, simulator_with};
use domain::game::RefereeCommand;
use domain::Vec2;
use simulator::{OperatorRequest, Simulator, Tactic, TeamColor};
use stack_config::{BallPlacement, Division};

fn yellow_robots(sim: &Simulator) -> Vec<(u32, Vec2, Vec2)> {
    sim.robots()
        .iter()
        .filter(|r| r.team == TeamColor::Yellow && r.present)
        .map(|r| (r.id, r.pos, r.vel))
        .collect()
}

fn position_of(sim: &Simulator, team: TeamColor, id: u32) -> Vec2 {
    sim.robot(team, id).unwrap().pos
}

/// Yellow (scripted) defends the goal at +x.
const YELLOW_GOAL: Vec2 = Vec2::new(4.5, 0.0);

#[test]
fn during_our_free_kick_the_opponent_keeps_goal_defends_marks_and_walls() {
    let mut sim = simulator(true, Division::B, 1);
    assert_eq!(sim.opponent_team(), Some(TeamColor::Yellow));
    run(&mut sim, 0.5, |_| {});
    // Our attackers spread over their half; the ball at our free-kick spot.
    let ball = Vec2::new(1.0, -1.5);
    sim.teleport_ball(ball, Vec2::zeros());
    sim.teleport_robot(TeamColor::Blue, 1, ball + Vec2::new(-0.2, 0.0), 0.0);
    sim.teleport_robot(TeamColor::Blue, 2, Vec2::new(2.5, 1.5), 0.0);
    sim.teleport_robot(TeamColor::Blue, 3, Vec2::new(3.0, -0.3), 0.0);
    sim.teleport_robot(TeamColor::Blue, 4, Vec2::new(1.5, 0.8), 0.0);
    sim.teleport_robot(TeamColor::Blue, 5, Vec2::new(-1.0, 2.0), 0.0);
    sim.operator_request(OperatorRequest::FreeKick(TeamColor::Blue));
    run(&mut sim, 4.0, |_| {});
    assert_eq!(
        sim.referee_state().command,
        RefereeCommand::DirectFree(domain::game::Color::Blue)
    );
    let tactics = sim.opponent_tactics();
    assert_eq!(tactics.len(), 6);
    for (id, tactic) in &tactics {
        let pos = position_of(&sim, TeamColor::Yellow, *id);
        match tactic {
            Tactic::Goalkeeper => {
                assert!(
                    pos.x > 4.5 - 1.0 && pos.y.abs() < 1.0,
                    "goalkeeper outside the defense area: {pos:?}"
                );
            }
            Tactic::PrimaryDefense => {
                // On the perimeter of the defense area (x = 3.5, |y| <= 1, plus margin) ...
                let on_front = (pos.x - (3.5 - 0.15)).abs() < 0.1 && pos.y.abs() < 1.2;
                let on_side = (pos.y.abs() - 1.15).abs() < 0.1 && pos.x > 3.3;
                assert!(on_front || on_side, "primary defense at {pos:?}");
                // ... on the line from the goal to the ball.
                let direction = (ball - YELLOW_GOAL).normalize();
                let offset = pos - YELLOW_GOAL;
                assert!(
                    (direction.x * offset.y - direction.y * offset.x).abs() < 0.1,
                    "off the ball line: {pos:?}"
                );
            }
            Tactic::Wall => {
                let distance = (pos - ball).norm();
                assert!((0.55..0.75).contains(&distance), "wall {distance} m from the ball");
                assert!(
                    (pos - YELLOW_GOAL).norm() < (ball - YELLOW_GOAL).norm(),
                    "wall on the goal side"
                );
            }
            Tactic::Mark(target) => {
                let marked = position_of(&sim, TeamColor::Blue, *target);
                let distance = (pos - marked).norm();
                assert!(
                    (0.2..0.6).contains(&distance),
                    "marker {id} is {distance} m from blue {target}"
                );
                assert_ne!(*target, 1, "the free-kick taker is left to the wall");
            }
            Tactic::Attacker | Tactic::Placer | Tactic::Support | Tactic::Off => {
                panic!("no {tactic:?} during our free kick")
            }
        }
    }
    let count = |f: fn(&Tactic) -> bool| tactics.iter().filter(|(_, t)| f(t)).count();
    assert_eq!(count(|t| *t == Tactic::Goalkeeper), 1);
    assert_eq!(count(|t| *t == Tactic::Wall), 1);
    assert_eq!(count(|t| matches!(t, Tactic::Mark(_))), 3);
    // Nobody within 0.5 m of the ball before it is kicked.
    for (id, pos, _) in yellow_robots(&sim) {
        assert!((pos - ball).norm() - 0.09 >= 0.5, "yellow {id} too close");
    }
}

#[test]
fn in_play_the_opponent_has_an_attacker_that_goes_to_the_ball() {
    let mut sim = simulator(true, Division::B, 1);
    run(&mut sim, 2.5, |_| {});
    sim.operator_request(OperatorRequest::ForceStart);
    let ball = Vec2::new(1.5, 1.0);
    sim.teleport_ball(ball, Vec2::zeros());
    let attacker = sim
        .opponent_tactics()
        .iter()
        .find(|(_, t)| *t == Tactic::Attacker)
        .map(|(id, _)| *id);
    let attacker = attacker.expect("an attacker in play");
    let start = (position_of(&sim, TeamColor::Yellow, attacker) - ball).norm();
    let mut closest = start;
    run(&mut sim, 2.0, |sim| {
        let pos = sim.robot(TeamColor::Yellow, attacker).unwrap().pos;
        closest = closest.min((pos - sim.ball().pos).norm());
    });
    assert!(
        closest < 0.15,
        "the attacker got no closer than {closest} m (from {start})"
    );
    assert!(
        sim.ball().vel.norm() > 0.0 || (sim.ball().pos - ball).norm() > 0.1,
        "it played the ball"
    );
}

#[test]
fn under_stop_the_opponent_keeps_off_the_ball_and_slows_down() {
    let mut sim = simulator(true, Division::B, 1);
    run(&mut sim, 2.5, |_| {});
    sim.operator_request(OperatorRequest::ForceStart);
    sim.teleport_ball(Vec2::new(2.0, 0.0), Vec2::zeros());
    run(&mut sim, 1.5, |_| {});
    sim.operator_request(OperatorRequest::Stop);
    // Two seconds to comply (rules), then at most 1.5 m/s and 0.5 m from the ball throughout.
    run(&mut sim, 2.0, |_| {});
    run(&mut sim, 5.0, |sim| {
        let ball = sim.ball().pos;
        for (id, pos, vel) in yellow_robots(sim) {
            assert!(vel.norm() <= 1.5, "yellow {id} at {} m/s under STOP", vel.norm());
            assert!(
                (pos - ball).norm() - 0.09 >= 0.5,
                "yellow {id} {} m from the ball",
                (pos - ball).norm()
            );
        }
    });
}

#[test]
fn under_halt_the_opponent_stands_still() {
    let mut sim = simulator(true, Division::B, 1);
    run(&mut sim, 2.5, |_| {});
    sim.operator_request(OperatorRequest::ForceStart);
    sim.teleport_ball(Vec2::new(2.0, 1.0), Vec2::zeros());
    let mut moving = false;
    run(&mut sim, 1.0, |sim| {
        moving |= yellow_robots(sim).iter().any(|(_, _, v)| v.norm() > 0.5)
    });
    assert!(moving, "the opponent plays before the HALT");
    sim.operator_request(OperatorRequest::Halt);
    run(&mut sim, 2.0, |_| {});
    let frozen: Vec<Vec2> = yellow_robots(&sim).iter().map(|(_, p, _)| *p).collect();
    run(&mut sim, 3.0, |_| {});
    let after: Vec<Vec2> = yellow_robots(&sim).iter().map(|(_, p, _)| *p).collect();
    assert_eq!(frozen, after);
}

#[test]
fn against_a_team_that_does_nothing_the_opponent_scores_and_the_game_restarts() {
    // The ball put on its spots by the referee: a team that does nothing never places it.
    let mut sim = simulator_with(3, |c| c.referee.ball_placement = BallPlacement::Automatic);
    let mut scored_at = None;
    let mut kickoff_after = false;
    for _ in 0..900 {
        run(&mut sim, 0.1, |_| {});
        if scored_at.is_none() && sim.score(TeamColor::Yellow) > 0 {
            scored_at = Some(sim.time());
        }
        // After the goal, the kickoff is ours, from the centre.
        kickoff_after |= scored_at.is_some()
            && sim.referee_state().command == RefereeCommand::PrepareKickoff(domain::game::Color::Blue)
            && sim.ball().pos.norm() < 1e-9;
    }
    assert!(scored_at.is_some(), "the scripted attacker did not score in 90 s");
    assert!(kickoff_after, "no kickoff after the goal");
    assert_eq!(sim.score(TeamColor::Blue), 0);
}

#[test]
fn at_our_kickoff_the_opponent_waits_in_its_half_outside_the_centre_circle() {
    let mut sim = simulator(true, Division::B, 1);
    run(&mut sim, 2.5, |_| {});
    sim.operator_request(OperatorRequest::ForceStart);
    sim.teleport_ball(Vec2::new(-2.0, 1.0), Vec2::zeros());
    // Let the opponent come forward into our half first.
    run(&mut sim, 3.0, |_| {});
    assert!(
        yellow_robots(&sim).iter().any(|(_, pos, _)| pos.x < 0.0),
        "someone came forward"
    );
    sim.operator_request(OperatorRequest::Kickoff(TeamColor::Blue));
    run(&mut sim, 6.0, |_| {});
    assert_eq!(sim.referee_state().command, RefereeCommand::NormalStart);
    for (id, pos, _) in yellow_robots(&sim) {
        assert!(pos.x >= 0.09, "yellow {id} in our half at {pos:?}");
        assert!(
            pos.norm() >= 0.5 + 0.09,
            "yellow {id} inside the centre circle at {pos:?}"
        );
    }
}

#[test]
fn the_opponent_takes_its_own_kickoff_after_normal_start() {
    let mut sim = simulator(true, Division::B, 1);
    sim.operator_request(OperatorRequest::Kickoff(TeamColor::Yellow));
    run(&mut sim, 1.9, |_| {});
    assert!(
        sim.ball().pos.norm() < 1e-9,
        "nobody touches the ball before NORMAL_START"
    );
    let kicker = sim
        .opponent_tactics()
        .iter()
        .find(|(_, t)| *t == Tactic::Attacker)
        .unwrap()
        .0;
    assert!(
        position_of(&sim, TeamColor::Yellow, kicker).norm() < 0.35,
        "the kicker waits at the ball"
    );
    run(&mut sim, 1.5, |_| {});
    // Taken (a shot or a pass to a supporter), forward: yellow attacks the goal at -x.
    assert!(
        sim.ball().pos.norm() > 0.3 && sim.ball().pos.x < 0.0,
        "the kickoff was taken: ball at {:?}",
        sim.ball().pos
    );
}
