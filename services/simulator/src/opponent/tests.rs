//! The scripted team's decisions from hand-made scenes.

use super::*;
use stack_config::Division;

fn opponent() -> ScriptedOpponent {
    let field = crate::field::for_division(Division::B);
    ScriptedOpponent::new(TeamColor::Yellow, true, field, &PhysicsParams::default())
}

fn robots(yellow: &[(u32, Vec2)], blue: &[(u32, Vec2)]) -> Vec<Robot> {
    let mut all: Vec<Robot> = blue
        .iter()
        .map(|&(id, p)| Robot::new(TeamColor::Blue, id, p, 0.0))
        .collect();
    all.extend(yellow.iter().map(|&(id, p)| Robot::new(TeamColor::Yellow, id, p, PI)));
    all
}

fn view(command: RefereeCommand, pending: bool) -> RefereeView {
    RefereeView {
        command,
        previous_command: RefereeCommand::Stop,
        next_command: None,
        set_piece_pending: pending,
        penalty_running: false,
        designated_position: None,
        max_allowed_bots: 6,
    }
}

fn six_yellow() -> Vec<(u32, Vec2)> {
    (0..6)
        .map(|i| (i, Vec2::new(1.0 + 0.5 * i as f64, 0.3 * i as f64 - 0.8)))
        .collect()
}

fn six_blue() -> Vec<(u32, Vec2)> {
    (0..6)
        .map(|i| (i, Vec2::new(-2.0 + 0.7 * i as f64, 1.5 - 0.6 * i as f64)))
        .collect()
}

#[test]
fn in_play_the_team_keeps_goal_defends_attacks_and_marks() {
    let mut team = opponent();
    let all = robots(&six_yellow(), &six_blue());
    let inputs = OpponentInputs {
        ball_pos: Vec2::new(0.5, 0.5),
        ball_vel: Vec2::zeros(),
        robots: &all,
        ball_holder: None,
        last_touch: None,
        referee: view(RefereeCommand::ForceStart, false),
    };
    let commands = team.decide(&inputs);
    assert_eq!(commands.len(), 6);
    let tactics = team.tactics();
    assert_eq!(tactics[0], (0, Tactic::Goalkeeper));
    assert_eq!(tactics[1], (1, Tactic::PrimaryDefense));
    assert_eq!(tactics[2], (2, Tactic::Attacker));
    let marked: Vec<u32> = tactics[3..]
        .iter()
        .map(|(_, t)| match t {
            Tactic::Mark(id) => *id,
            other => panic!("a marker expected, got {other:?}"),
        })
        .collect();
    // Yellow defends +x: the three blue robots nearest to it are marked, never the keeper.
    let mut sorted = marked.clone();
    sorted.sort();
    assert_eq!(sorted, vec![3, 4, 5]);
}

#[test]
fn at_a_rival_free_kick_one_robot_forms_the_wall() {
    let mut team = opponent();
    let all = robots(&six_yellow(), &six_blue());
    let ball = Vec2::new(1.0, -1.0);
    let inputs = OpponentInputs {
        ball_pos: ball,
        ball_vel: Vec2::zeros(),
        robots: &all,
        ball_holder: None,
        last_touch: None,
        referee: view(RefereeCommand::DirectFree(domain::game::Color::Blue), true),
    };
    team.decide(&inputs);
    let tactics = team.tactics();
    assert_eq!(tactics[2], (2, Tactic::Wall));
    assert!(tactics.iter().filter(|(_, t)| matches!(t, Tactic::Mark(_))).count() == 3);
    // The wall stands on the line from the ball to yellow's goal (+x), 0.65 m from the ball.
    let wall = team.wall(team.to_team(ball), 0);
    let field_target = team.to_team(wall.target);
    let toward_goal = (Vec2::new(4.5, 0.0) - ball).normalize();
    assert!((field_target - (ball + toward_goal * WALL_DISTANCE)).norm() < 1e-9);
}

#[test]
fn halt_stops_every_robot() {
    let mut team = opponent();
    let all = robots(&six_yellow(), &six_blue());
    let inputs = OpponentInputs {
        ball_pos: Vec2::zeros(),
        ball_vel: Vec2::zeros(),
        robots: &all,
        ball_holder: None,
        last_touch: None,
        referee: view(RefereeCommand::Halt, false),
    };
    assert!(team.decide(&inputs).iter().all(|(_, c)| *c == ActuatorCommand::stop()));
}

#[test]
fn primary_defense_stands_on_the_defense_area_edge_on_the_ball_line() {
    let team = opponent();
    // Team frame: own goal at -4.5; ball straight ahead.
    let intent = team.primary_defense(Vec2::new(0.0, 0.0), 0);
    assert!((intent.target - Vec2::new(-4.5 + 1.0 + DEFENSE_MARGIN, 0.0)).norm() < 1e-9);
    let intent = team.primary_defense(Vec2::new(-4.4, 3.0), 0);
    assert!(
        (intent.target.y - (1.0 + DEFENSE_MARGIN)).abs() < 1e-9,
        "{:?}",
        intent.target
    );
}
