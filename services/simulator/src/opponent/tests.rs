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

fn decide_at(team: &mut ScriptedOpponent, ball: Vec2, referee: RefereeView) -> Vec<(u32, Tactic)> {
    let all = robots(&six_yellow(), &six_blue());
    let inputs = OpponentInputs {
        ball_pos: ball,
        ball_vel: Vec2::zeros(),
        robots: &all,
        ball_holder: None,
        last_touch: None,
        referee,
    };
    assert_eq!(team.decide(&inputs).len(), 6);
    team.tactics()
}

/// How many robots run each tactic: goalkeeper, primary defense, attacker, wall, mark, support.
fn counts(tactics: &[(u32, Tactic)]) -> [usize; 6] {
    let mut counts = [0; 6];
    for (_, t) in tactics {
        counts[match t {
            Tactic::Goalkeeper => 0,
            Tactic::PrimaryDefense => 1,
            Tactic::Attacker => 2,
            Tactic::Wall => 3,
            Tactic::Mark(_) => 4,
            Tactic::Support => 5,
            other => panic!("{other:?} in play"),
        }] += 1;
    }
    counts
}

#[test]
fn in_play_the_team_keeps_goal_defends_attacks_and_marks() {
    let mut team = opponent();
    // Blue (robot 3 at 0.1, -0.3) is nearer the ball than any yellow robot: yellow defends.
    let tactics = decide_at(&mut team, Vec2::new(0.5, 0.5), view(RefereeCommand::ForceStart, false));
    assert_eq!(tactics[0], (0, Tactic::Goalkeeper));
    // The yellow robot nearest the ball attacks, the first of the others by id defends.
    assert_eq!(tactics[1], (1, Tactic::Attacker));
    assert_eq!(tactics[2], (2, Tactic::PrimaryDefense));
    let mut marked: Vec<u32> = tactics[3..]
        .iter()
        .map(|(_, t)| match t {
            Tactic::Mark(id) => *id,
            other => panic!("a marker expected, got {other:?}"),
        })
        .collect();
    // Yellow defends +x: the three blue robots nearest to it are marked, never the keeper.
    marked.sort();
    assert_eq!(marked, vec![3, 4, 5]);
}

#[test]
fn at_a_rival_free_kick_one_robot_forms_the_wall() {
    let mut team = opponent();
    let ball = Vec2::new(1.0, -1.0);
    let tactics = decide_at(
        &mut team,
        ball,
        view(RefereeCommand::DirectFree(domain::game::Color::Blue), true),
    );
    assert_eq!(tactics[1], (1, Tactic::Wall), "the robot nearest the ball");
    assert_eq!(counts(&tactics), [1, 1, 0, 1, 3, 0]);
    // The wall stands on the line from the ball to yellow's goal (+x), 0.65 m from the ball.
    let wall = team.wall(team.to_team(ball), 0);
    let field_target = team.to_team(wall.target);
    let toward_goal = (Vec2::new(4.5, 0.0) - ball).normalize();
    assert!((field_target - (ball + toward_goal * WALL_DISTANCE)).norm() < 1e-9);
}

#[test]
fn each_personality_spreads_the_team_over_the_tactics_its_own_way() {
    // [goalkeeper, primary defense, attacker, wall, mark, support] in play and at a rival free kick.
    let cases = [
        (Personality::Balanced, [1, 1, 1, 0, 3, 0], [1, 1, 0, 1, 3, 0]),
        (Personality::Marking, [1, 0, 1, 0, 4, 0], [1, 0, 0, 1, 4, 0]),
        (Personality::Zonal, [1, 4, 1, 0, 0, 0], [1, 4, 0, 1, 0, 0]),
        (Personality::WallHeavy, [1, 1, 1, 0, 3, 0], [1, 1, 0, 3, 1, 0]),
        (Personality::Aggressive, [1, 1, 1, 0, 3, 0], [1, 1, 0, 1, 3, 0]),
    ];
    let free_kick = view(RefereeCommand::DirectFree(domain::game::Color::Blue), true);
    for (personality, in_play, at_free_kick) in cases {
        let mut team = opponent().with_personality(personality);
        let play = decide_at(&mut team, Vec2::new(0.5, 0.5), view(RefereeCommand::ForceStart, false));
        assert_eq!(counts(&play), in_play, "{personality:?} in play: {play:?}");
        let mut team = opponent().with_personality(personality);
        let set_piece = decide_at(&mut team, Vec2::new(1.0, -1.0), free_kick);
        assert_eq!(
            counts(&set_piece),
            at_free_kick,
            "{personality:?} at their free kick: {set_piece:?}"
        );
    }
    // The aggressive presser marks the rival nearest the ball (blue 1 at -1.3, 0.9), whom
    // the balanced team leaves alone (it marks those nearest its goal).
    let marked = |personality| -> Vec<u32> {
        let mut team = opponent().with_personality(personality);
        let play = decide_at(&mut team, Vec2::new(-1.3, 1.2), view(RefereeCommand::ForceStart, false));
        play.iter()
            .filter_map(|(_, t)| match t {
                Tactic::Mark(id) => Some(*id),
                _ => None,
            })
            .collect()
    };
    assert!(marked(Personality::Aggressive).contains(&1));
    assert!(!marked(Personality::Balanced).contains(&1));
}

#[test]
fn with_the_ball_the_markers_offer_themselves_for_passes() {
    let mut team = opponent();
    // Yellow robot 1 (1.5, -0.5) is the nearest to this ball.
    let tactics = decide_at(&mut team, Vec2::new(1.6, -0.6), view(RefereeCommand::ForceStart, false));
    assert_eq!(counts(&tactics), [1, 1, 1, 0, 0, 3], "{tactics:?}");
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

#[test]
fn in_stop_a_robot_keeps_off_a_ball_by_the_line_or_gone_out() {
    let team = opponent();
    let (half_length, half_width) = (team.field.half_length(), team.field.half_width());
    let stop = Mode::Stop {
        rival_free_kick_next: false,
    };
    let placement = |spot| Mode::RivalPlacement { spot };
    // (mode, ball, where the robot was going): by the touch line, out over it, out in a
    // corner, out beside each goal by its defense area, their placement along the line.
    let cases = [
        (stop, Vec2::new(1.0, half_width - 0.05), Vec2::new(1.1, half_width)),
        (
            stop,
            Vec2::new(-1.0, half_width + 0.15),
            Vec2::new(-1.0, half_width - 0.1),
        ),
        (
            stop,
            Vec2::new(half_length + 0.1, half_width + 0.1),
            Vec2::new(half_length, half_width),
        ),
        (stop, Vec2::new(-half_length - 0.1, 1.2), Vec2::new(-half_length, 1.2)),
        (stop, Vec2::new(half_length + 0.1, -1.2), Vec2::new(half_length, -1.2)),
        (
            placement(Vec2::new(1.0, half_width - 0.3)),
            Vec2::new(1.0, half_width + 0.1),
            Vec2::new(1.2, half_width),
        ),
    ];
    for (mode, ball, target) in cases {
        for tactic in [Tactic::Attacker, Tactic::Mark(1), Tactic::Support] {
            let mut intent = Intent::watching(target, ball);
            team.apply_rules(&mut intent, tactic, mode, ball);
            let p = intent.target;
            let off = match mode {
                Mode::RivalPlacement { spot } => (p - closest_point_on_segment(p, ball, spot)).norm(),
                _ => (p - ball).norm(),
            };
            let what = format!("{tactic:?} {mode:?}, ball {ball:?}: {p:?} at {off}");
            assert!(off >= BALL_KEEP_OFF - 1e-6, "{what}");
            assert!(
                p.y.abs() <= half_width + 0.1 + 1e-9 && p.x.abs() <= half_length + 0.1 + 1e-9,
                "{what}"
            );
            assert_eq!(team.outside_own_defense_area(p, 0.0), p, "{what}");
            assert_eq!(team.outside_rival_defense_area(p, 0.0), p, "{what}");
        }
    }
}
