//! The controller driven step by step with hand-made truth: each rule pinned by the commands
//! and events it gives.

use super::*;
use crate::physics::TouchKind;
use stack_config::Division;

fn settings(rules: RefereeRules) -> RefereeSettings {
    RefereeSettings {
        kickoff_delay: 2.0,
        stop_duration: 2.0,
        free_kick_timeout: 10.0,
        packet_rate_hz: 10.0,
        first_kickoff: TeamColor::Yellow,
        blue_name: "B".into(),
        yellow_name: "Y".into(),
        blue_on_positive_half: true,
        robots_per_team: 6,
        rules,
    }
}

fn controller_with(rules: RefereeRules) -> GameController {
    GameController::new(
        settings(rules),
        crate::field::for_division(Division::B),
        domain::rules::BALL_RADIUS,
        domain::ROBOT.radius,
    )
}

fn automatic() -> RefereeRules {
    RefereeRules {
        ball_placement: BallPlacement::Automatic,
        ..RefereeRules::default()
    }
}

fn controller() -> GameController {
    controller_with(automatic())
}

/// The truth of one step: the ball, the robots on the field and the touches.
struct Scene {
    ball: Ball,
    robots: Vec<Robot>,
    touches: Vec<BallTouch>,
}

impl Scene {
    fn ball_at(x: f64, y: f64) -> Scene {
        Scene {
            ball: Ball::at_rest(Vec2::new(x, y)),
            robots: Vec::new(),
            touches: Vec::new(),
        }
    }

    fn robot(mut self, team: TeamColor, id: u32, x: f64, y: f64, vel: (f64, f64)) -> Scene {
        let mut robot = Robot::new(team, id, Vec2::new(x, y), 0.0);
        robot.vel = Vec2::new(vel.0, vel.1);
        self.robots.push(robot);
        self
    }

    fn touch(mut self, team: TeamColor, id: u32) -> Scene {
        self.touches.push(BallTouch {
            team,
            id,
            kind: TouchKind::Bounce,
        });
        self
    }
}

fn update(gc: &mut GameController, now: f64, scene: &Scene) -> Option<RefereeAction> {
    gc.update(Step {
        now,
        ball: &scene.ball,
        robots: &scene.robots,
        touches: &scene.touches,
        formation_ready: true,
    })
}

/// Steps the controller from `from` to `to` every 10 ms with the same scene.
fn hold(gc: &mut GameController, from: f64, to: f64, scene: &Scene) -> Vec<RefereeAction> {
    let mut actions = Vec::new();
    let mut t = from;
    while t <= to + 1e-9 {
        actions.extend(update(gc, t, scene));
        t += 0.01;
    }
    actions
}

fn ball(x: f64, y: f64) -> Scene {
    Scene::ball_at(x, y)
}

fn fouls(gc: &GameController) -> Vec<(FoulKind, TeamColor)> {
    gc.events()
        .iter()
        .filter_map(|e| match e {
            GameEvent::Foul(f) => Some((f.kind, f.by)),
            _ => None,
        })
        .collect()
}

/// Plays the first kickoff and starts the ball rolling: the ball is in play at `t` 2.2.
fn in_play(gc: &mut GameController) {
    update(gc, 2.0, &ball(0.0, 0.0));
    update(gc, 2.2, &ball(0.2, 0.0));
    assert_eq!(gc.phase, Phase::Running);
}

#[test]
fn a_kickoff_waits_for_the_robots_to_reach_their_halves_but_not_forever() {
    let mut gc = controller();
    let scene = ball(0.0, 0.0);
    let step = |gc: &mut GameController, now, ready| {
        gc.update(Step {
            now,
            ball: &scene.ball,
            robots: &[],
            touches: &[],
            formation_ready: ready,
        })
    };
    step(&mut gc, 2.0, false);
    assert_eq!(
        gc.command(),
        RefereeCommand::PrepareKickoff(Color::Yellow),
        "still waiting"
    );
    step(&mut gc, 2.5, true);
    assert_eq!(gc.command(), RefereeCommand::NormalStart, "ready: started");
    let mut stuck = controller();
    step(&mut stuck, 2.0 + KICKOFF_READY_WAIT - 0.1, false);
    assert_eq!(stuck.command(), RefereeCommand::PrepareKickoff(Color::Yellow));
    step(&mut stuck, 2.0 + KICKOFF_READY_WAIT, false);
    assert_eq!(stuck.command(), RefereeCommand::NormalStart, "started at the latest");
}

#[test]
fn a_kickoff_not_taken_in_time_becomes_force_start() {
    let mut gc = controller();
    update(&mut gc, 2.0, &ball(0.0, 0.0));
    update(&mut gc, 11.9, &ball(0.0, 0.0));
    assert_eq!(gc.command(), RefereeCommand::NormalStart);
    assert_eq!(gc.game_state().command_counter, 1);
    update(&mut gc, 12.0, &ball(0.0, 0.0));
    assert_eq!(gc.command(), RefereeCommand::ForceStart);
}

#[test]
fn a_ball_out_over_the_touch_line_is_a_free_kick_for_the_other_team() {
    let mut gc = controller();
    in_play(&mut gc);
    update(&mut gc, 2.5, &ball(1.0, -2.0).touch(TeamColor::Blue, 1));
    let action = update(&mut gc, 3.0, &ball(1.0, -3.03));
    assert_eq!(action, Some(RefereeAction::PlaceBall(Vec2::new(1.0, -2.8))));
    assert_eq!(gc.command(), RefereeCommand::Stop);
    assert_eq!(
        gc.snapshot(3.0).next_command,
        Some(RefereeCommand::DirectFree(Color::Yellow))
    );
    update(&mut gc, 5.0, &ball(1.0, -2.8));
    assert_eq!(gc.command(), RefereeCommand::DirectFree(Color::Yellow));
}

#[test]
fn a_goal_is_scored_by_the_team_attacking_that_goal() {
    let mut gc = controller();
    in_play(&mut gc);
    // Blue defends +x, so a ball in the +x goal is yellow's goal.
    let action = update(&mut gc, 3.0, &ball(4.53, 0.1));
    assert_eq!(action, Some(RefereeAction::PlaceBall(Vec2::zeros())));
    assert_eq!((gc.score(TeamColor::Yellow), gc.score(TeamColor::Blue)), (1, 0));
    update(&mut gc, 5.0, &ball(0.0, 0.0));
    assert_eq!(gc.command(), RefereeCommand::PrepareKickoff(Color::Blue));
}

#[test]
fn packets_repeat_at_the_rate_and_on_every_change() {
    let mut gc = controller();
    assert!(gc.take_due_packet(0.0).is_some());
    assert!(gc.take_due_packet(0.05).is_none());
    assert!(gc.take_due_packet(0.1).is_some());
    gc.request(OperatorRequest::Halt, 0.12, Vec2::zeros());
    let packet = gc.take_due_packet(0.12).expect("a change is sent at once");
    assert_eq!(packet.command, RefereeCommand::Halt);
    assert_eq!(packet.command_counter, 1);
}

/// A ball out by blue with team placement: yellow is asked to place at the spot.
fn out_by_blue(rules: RefereeRules) -> GameController {
    let mut gc = controller_with(rules);
    in_play(&mut gc);
    update(&mut gc, 2.5, &ball(1.0, -2.0).touch(TeamColor::Blue, 1));
    assert_eq!(update(&mut gc, 3.0, &ball(1.0, -3.03)), None, "no teleport");
    update(&mut gc, 5.0, &ball(1.0, -3.03));
    gc
}

#[test]
fn the_team_that_must_place_is_asked_and_its_placement_ends_in_the_free_kick() {
    let mut gc = out_by_blue(RefereeRules::default());
    assert_eq!(gc.command(), RefereeCommand::BallPlacement(Color::Yellow));
    assert_eq!(gc.designated_position(), Some(Vec2::new(1.0, -2.8)));
    assert_eq!(gc.game_state().designated_position, Some(Vec2::new(1.0, -2.8)));
    // Still held in the placer's dribbler: not placed.
    let held = ball(1.0, -2.8).robot(TeamColor::Yellow, 2, 1.0 - 0.11, -2.8, (0.0, 0.0));
    update(&mut gc, 9.0, &held);
    assert_eq!(gc.command(), RefereeCommand::BallPlacement(Color::Yellow));
    // Released and backed off: placed; STOP, then the free kick.
    let clear = ball(1.05, -2.8).robot(TeamColor::Yellow, 2, 1.05 - 0.2, -2.8, (0.0, 0.0));
    update(&mut gc, 10.0, &clear);
    assert_eq!(gc.command(), RefereeCommand::Stop);
    assert!(matches!(
        gc.events().last(),
        Some(GameEvent::PlacementSucceeded { by: TeamColor::Yellow, taken_s, .. }) if (taken_s - 5.0).abs() < 1e-9
    ));
    update(&mut gc, 12.0, &clear);
    assert_eq!(gc.command(), RefereeCommand::DirectFree(Color::Yellow));
}

#[test]
fn a_failed_placement_goes_to_the_other_team_then_to_the_controller() {
    let mut gc = out_by_blue(RefereeRules::default());
    let lying = ball(1.0, -3.03);
    hold(&mut gc, 5.01, 34.9, &lying);
    assert_eq!(gc.command(), RefereeCommand::BallPlacement(Color::Yellow));
    hold(&mut gc, 34.91, 35.1, &lying);
    assert_eq!(
        gc.command(),
        RefereeCommand::BallPlacement(Color::Blue),
        "the other team's turn"
    );
    assert_eq!(gc.record(TeamColor::Yellow).placement_failures, 1);
    assert_eq!(
        gc.snapshot(35.1).next_command,
        Some(RefereeCommand::DirectFree(Color::Blue)),
        "and its free kick"
    );
    let actions = hold(&mut gc, 35.11, 65.2, &lying);
    assert_eq!(
        actions,
        vec![RefereeAction::PlaceBall(Vec2::new(1.0, -2.8))],
        "placed by the controller"
    );
    assert_eq!(gc.command(), RefereeCommand::Stop);
    update(&mut gc, 68.0, &ball(1.0, -2.8));
    assert_eq!(gc.command(), RefereeCommand::DirectFree(Color::Blue));
    assert_eq!(gc.record(TeamColor::Blue).placement_failures, 1);
}

#[test]
fn a_team_that_cannot_place_is_skipped_and_keeps_its_free_kick() {
    let rules = RefereeRules {
        yellow_places_ball: false,
        ..RefereeRules::default()
    };
    let gc = out_by_blue(rules);
    assert_eq!(gc.command(), RefereeCommand::BallPlacement(Color::Blue));
    assert_eq!(
        gc.snapshot(5.0).next_command,
        Some(RefereeCommand::DirectFree(Color::Yellow))
    );
    assert!(!gc.snapshot(5.0).yellow.can_place_ball);
}

#[test]
fn a_robot_too_fast_in_stop_is_a_foul_once_per_stop_after_the_grace() {
    let mut gc = controller();
    gc.request(OperatorRequest::Stop, 1.0, Vec2::zeros());
    gc.phase = Phase::Timed {
        until: 100.0,
        next: Restart::ForceStart,
    };
    let fast = ball(0.0, 0.0).robot(TeamColor::Blue, 3, -2.0, 0.0, (1.8, 0.0));
    hold(&mut gc, 1.0, 2.9, &fast);
    assert!(fouls(&gc).is_empty(), "within the grace");
    hold(&mut gc, 3.0, 5.0, &fast);
    assert!(
        matches!(fouls(&gc)[..], [(FoulKind::StopSpeed { .. }, TeamColor::Blue)]),
        "{:?}",
        fouls(&gc)
    );
    let slow = ball(0.0, 0.0).robot(TeamColor::Yellow, 3, 2.0, 0.0, (1.5, 0.0));
    hold(&mut gc, 5.0, 6.0, &slow);
    assert_eq!(fouls(&gc).len(), 1, "1.5 m/s is allowed");
}

#[test]
fn a_robot_too_near_the_other_teams_free_kick_is_a_foul() {
    let mut gc = controller();
    gc.request(OperatorRequest::FreeKick(TeamColor::Blue), 1.0, Vec2::new(1.0, 1.0));
    let near = ball(1.0, 1.0).robot(TeamColor::Yellow, 4, 1.4, 1.0, (0.0, 0.0)).robot(
        TeamColor::Blue,
        2,
        0.85,
        1.0,
        (0.0, 0.0),
    );
    hold(&mut gc, 1.0, 3.5, &near);
    assert!(
        matches!(fouls(&gc)[..], [(FoulKind::TooCloseToKickPoint { distance }, TeamColor::Yellow)] if (distance - 0.31).abs() < 0.01),
        "only the defending robot: {:?}",
        fouls(&gc)
    );
}

#[test]
fn touching_the_ball_in_a_defense_area_is_a_foul_and_a_defender_there_gives_a_penalty() {
    // Yellow defends -x. A blue touch in yellow's area is counted, play goes on.
    let mut gc = controller();
    in_play(&mut gc);
    update(
        &mut gc,
        3.0,
        &ball(-4.0, 0.2)
            .robot(TeamColor::Blue, 1, -3.85, 0.2, (0.0, 0.0))
            .touch(TeamColor::Blue, 1),
    );
    assert_eq!(
        fouls(&gc),
        vec![(FoulKind::AttackerTouchedBallInDefenseArea, TeamColor::Blue)]
    );
    assert_eq!(gc.phase, Phase::Running);
    // A yellow field player inside its own area touches the ball: penalty for blue.
    let action = update(
        &mut gc,
        4.0,
        &ball(-4.0, 0.3)
            .robot(TeamColor::Yellow, 3, -4.1, 0.3, (0.0, 0.0))
            .touch(TeamColor::Yellow, 3),
    );
    assert_eq!(
        fouls(&gc).last(),
        Some(&(FoulKind::DefenderInDefenseArea, TeamColor::Yellow))
    );
    // Blue attacks the -x goal: the mark 6 m in front of it.
    assert_eq!(action, Some(RefereeAction::PlaceBall(Vec2::new(1.5, 0.0))));
    update(&mut gc, 6.0, &ball(1.5, 0.0));
    assert_eq!(gc.command(), RefereeCommand::PreparePenalty(Color::Blue));
    // The keeper (id 0) may.
    let mut keeper = controller();
    in_play(&mut keeper);
    update(
        &mut keeper,
        3.0,
        &ball(-4.0, 0.3)
            .robot(TeamColor::Yellow, 0, -4.1, 0.3, (0.0, 0.0))
            .touch(TeamColor::Yellow, 0),
    );
    assert!(fouls(&keeper).is_empty());
}

#[test]
fn a_penalty_that_stops_short_fails_and_one_that_goes_in_scores() {
    let penalty = |end: Scene| {
        let mut gc = controller();
        gc.request(OperatorRequest::Penalty(TeamColor::Blue), 1.0, Vec2::zeros());
        update(&mut gc, 3.0, &ball(1.5, 0.0));
        update(&mut gc, 5.0, &ball(1.5, 0.0));
        assert_eq!(gc.command(), RefereeCommand::NormalStart);
        assert!(matches!(gc.phase, Phase::Penalty { .. }));
        let mut rolling = ball(0.0, 0.0);
        rolling.ball.vel = Vec2::new(-2.0, 0.0);
        update(&mut gc, 6.0, &rolling);
        update(&mut gc, 7.0, &end);
        gc
    };
    let stopped = penalty(ball(-3.0, 0.0));
    assert!(matches!(
        stopped.events().last(),
        Some(GameEvent::PenaltyFailed {
            by: TeamColor::Blue,
            ..
        })
    ));
    assert_eq!(
        stopped.snapshot(7.0).next_command,
        Some(RefereeCommand::DirectFree(Color::Yellow))
    );
    let scored = penalty(ball(-4.55, 0.0));
    assert_eq!(scored.score(TeamColor::Blue), 1);
}

#[test]
fn a_crash_is_the_faster_robots_foul_unless_both_came_as_fast() {
    let crash = |blue_speed: f64, yellow_speed: f64| {
        let mut gc = controller();
        in_play(&mut gc);
        let apart = ball(3.0, 2.0)
            .robot(TeamColor::Blue, 1, 0.0, 0.0, (blue_speed, 0.0))
            .robot(TeamColor::Yellow, 2, 0.3, 0.0, (-yellow_speed, 0.0));
        update(&mut gc, 3.0, &apart);
        let touching = ball(3.0, 2.0).robot(TeamColor::Blue, 1, 0.0, 0.0, (0.0, 0.0)).robot(
            TeamColor::Yellow,
            2,
            0.18,
            0.0,
            (0.0, 0.0),
        );
        update(&mut gc, 3.01, &touching);
        fouls(&gc)
    };
    assert!(matches!(
        crash(2.0, 0.0)[..],
        [(FoulKind::Crash { victim: 2, .. }, TeamColor::Blue)]
    ));
    assert!(matches!(
        crash(0.3, 1.6)[..],
        [(FoulKind::Crash { victim: 1, .. }, TeamColor::Yellow)]
    ));
    assert_eq!(crash(0.9, 0.9).len(), 2, "drawn: one for each team");
    assert!(crash(0.7, 0.7).is_empty(), "1.4 m/s is no crash");
}

#[test]
fn the_kicker_touching_again_before_anyone_else_is_a_double_touch() {
    let mut gc = controller();
    gc.request(OperatorRequest::FreeKick(TeamColor::Blue), 1.0, Vec2::new(1.0, 1.0));
    update(&mut gc, 1.5, &ball(1.0, 1.0).touch(TeamColor::Blue, 4));
    update(&mut gc, 1.51, &ball(1.1, 1.0));
    assert_eq!(gc.phase, Phase::Running, "taken");
    let action = update(&mut gc, 2.0, &ball(1.5, 1.0).touch(TeamColor::Blue, 4));
    assert_eq!(fouls(&gc), vec![(FoulKind::DoubleTouch, TeamColor::Blue)]);
    assert_eq!(action, Some(RefereeAction::PlaceBall(Vec2::new(1.5, 1.0))));
    assert_eq!(
        gc.snapshot(2.0).next_command,
        Some(RefereeCommand::DirectFree(Color::Yellow))
    );
    // Someone else in between: no foul.
    let mut fine = controller();
    fine.request(OperatorRequest::FreeKick(TeamColor::Blue), 1.0, Vec2::new(1.0, 1.0));
    update(&mut fine, 1.5, &ball(1.0, 1.0).touch(TeamColor::Blue, 4));
    update(&mut fine, 1.51, &ball(1.1, 1.0));
    update(&mut fine, 1.8, &ball(1.3, 1.0).touch(TeamColor::Blue, 2));
    update(&mut fine, 2.0, &ball(1.5, 1.0).touch(TeamColor::Blue, 4));
    assert!(fouls(&fine).is_empty());
}

#[test]
fn every_third_foul_is_a_yellow_card_that_takes_a_robot_off_while_it_runs() {
    let mut gc = controller();
    in_play(&mut gc);
    // The same robot's contact foul again within 2 s is the same offence.
    for t in [3.0, 3.5, 5.5, 8.0] {
        update(&mut gc, t, &ball(-4.0, 0.2).touch(TeamColor::Blue, 1));
    }
    let blue = gc.record(TeamColor::Blue).clone();
    assert_eq!((blue.fouls, blue.yellow_cards), (3, 1));
    assert!(matches!(
        gc.events().last(),
        Some(GameEvent::YellowCard {
            team: TeamColor::Blue,
            ..
        })
    ));
    update(&mut gc, 8.5, &ball(0.0, 1.0));
    assert_eq!(gc.record(TeamColor::Blue).max_allowed_bots, 5);
    // Six blue robots still on the field 10 s after the card: too many robots.
    let six = (0..6).fold(ball(0.0, 1.0), |s, id| {
        s.robot(TeamColor::Blue, id, -1.0, f64::from(id) * 0.3, (0.0, 0.0))
    });
    gc.progress_anchor = (Vec2::zeros(), 100.0);
    hold(&mut gc, 8.6, 17.9, &six);
    assert_eq!(fouls(&gc).len(), 3, "within the grace");
    hold(&mut gc, 18.0, 19.0, &six);
    assert!(matches!(
        fouls(&gc).last(),
        Some((
            FoulKind::TooManyRobots {
                allowed: 5,
                on_field: 6
            },
            TeamColor::Blue
        ))
    ));
    assert_eq!(fouls(&gc).len(), 4, "once per card");
    // The card runs out after 120 s of play (the STOPs of the no-progress rule between do not
    // count).
    hold(&mut gc, 19.0, 123.0, &ball(0.0, 1.0));
    assert_eq!(gc.record(TeamColor::Blue).max_allowed_bots, 5);
    hold(&mut gc, 123.0, 153.0, &ball(0.0, 1.0));
    assert_eq!(gc.record(TeamColor::Blue).max_allowed_bots, 6);
}

#[test]
fn the_halves_change_sides_and_the_second_starts_with_the_other_kickoff() {
    let rules = RefereeRules {
        half_duration_s: 20.0,
        halftime_s: 5.0,
        ..automatic()
    };
    let mut gc = controller_with(rules);
    in_play(&mut gc);
    assert_eq!(gc.snapshot(10.0).stage_time_left, 10.0);
    update(&mut gc, 20.0, &ball(1.0, 0.0));
    assert_eq!((gc.stage(), gc.command()), (Stage::HalfTime, RefereeCommand::Halt));
    assert!(gc.blue_on_positive_half());
    let action = update(&mut gc, 25.0, &ball(1.0, 0.0));
    assert_eq!(action, Some(RefereeAction::ChangeSides), "the robots carried over");
    assert_eq!(gc.stage(), Stage::SecondHalf);
    assert!(!gc.blue_on_positive_half(), "sides changed");
    assert_eq!(
        gc.command(),
        RefereeCommand::PrepareKickoff(Color::Blue),
        "yellow had the first"
    );
    update(&mut gc, 45.0, &ball(1.0, 0.0));
    assert_eq!((gc.stage(), gc.command()), (Stage::PostGame, RefereeCommand::Halt));
}

#[test]
fn a_timeout_uses_the_teams_time_and_ends_in_stop() {
    let rules = RefereeRules {
        timeout_total_s: 3.0,
        ..automatic()
    };
    let mut gc = controller_with(rules);
    in_play(&mut gc);
    gc.request(OperatorRequest::Timeout(TeamColor::Yellow), 3.0, Vec2::zeros());
    assert_eq!(gc.command(), RefereeCommand::Timeout(Color::Yellow));
    assert_eq!(gc.record(TeamColor::Yellow).timeouts, 3);
    hold(&mut gc, 3.0, 5.9, &ball(0.2, 0.0));
    assert_eq!(gc.command(), RefereeCommand::Timeout(Color::Yellow));
    hold(&mut gc, 5.91, 6.1, &ball(0.2, 0.0));
    assert_eq!(gc.command(), RefereeCommand::Stop, "its time is used up");
    assert_eq!(gc.record(TeamColor::Yellow).timeout_time, 0.0);
}

#[test]
fn a_ball_that_does_not_move_for_the_no_progress_time_restarts_the_game() {
    let mut gc = controller();
    in_play(&mut gc);
    hold(&mut gc, 2.3, 12.1, &ball(0.25, 0.0));
    assert_eq!(
        gc.command(),
        RefereeCommand::NormalStart,
        "moved 0.05 m in 9.9 s: not yet"
    );
    hold(&mut gc, 12.11, 12.3, &ball(0.25, 0.0));
    assert_eq!(gc.command(), RefereeCommand::Stop);
    assert!(matches!(gc.events().last(), Some(GameEvent::NoProgress { .. })));
    assert_eq!(gc.snapshot(12.3).next_command, Some(RefereeCommand::ForceStart));
}

#[test]
fn the_packet_carries_the_events_since_play_last_started() {
    let mut gc = controller();
    in_play(&mut gc);
    update(&mut gc, 2.5, &ball(1.0, -2.0).touch(TeamColor::Blue, 1));
    update(&mut gc, 3.0, &ball(1.0, -3.03));
    assert!(matches!(gc.snapshot(3.0).game_events[..], [GameEvent::BallOut { .. }]));
    hold(&mut gc, 3.0, 5.0, &ball(1.0, -2.8));
    update(&mut gc, 5.5, &ball(1.3, -2.8));
    gc.request(OperatorRequest::ForceStart, 6.0, Vec2::zeros());
    assert!(gc.snapshot(6.0).game_events.is_empty());
}

/// Blue asked at t 1 s to place the ball lying at the centre at `spot`.
fn blue_places_to(spot: Vec2) -> GameController {
    let mut gc = controller_with(RefereeRules::default());
    gc.request(
        OperatorRequest::Place {
            team: TeamColor::Blue,
            spot,
        },
        1.0,
        Vec2::zeros(),
    );
    gc
}

#[test]
fn a_robot_near_the_path_of_the_other_teams_placement_is_a_foul() {
    let mut gc = blue_places_to(Vec2::new(2.0, 0.0));
    assert_eq!(gc.command(), RefereeCommand::BallPlacement(Color::Blue));
    // Yellow stands beside the ball's way from (0, 0) to the spot; blue's own robots may.
    let scene = ball(0.0, 0.0).robot(TeamColor::Yellow, 2, 1.0, 0.3, (0.0, 0.0)).robot(
        TeamColor::Blue,
        1,
        0.5,
        0.1,
        (0.0, 0.0),
    );
    hold(&mut gc, 1.0, 3.5, &scene);
    assert_eq!(fouls(&gc), vec![(FoulKind::InterferedPlacement, TeamColor::Yellow)]);
    // 0.7 m off the way is far enough.
    let mut clear = blue_places_to(Vec2::new(2.0, 0.0));
    hold(
        &mut clear,
        1.0,
        3.5,
        &ball(0.0, 0.0).robot(TeamColor::Yellow, 2, 1.0, 0.7, (0.0, 0.0)),
    );
    assert!(fouls(&clear).is_empty(), "{:?}", fouls(&clear));
}

#[test]
fn an_indirect_free_kick_is_taken_like_a_direct_one() {
    let mut gc = controller();
    gc.request(
        OperatorRequest::IndirectFreeKick(TeamColor::Yellow),
        1.0,
        Vec2::new(1.0, 1.0),
    );
    assert_eq!(gc.command(), RefereeCommand::IndirectFree(Color::Yellow));
    assert!(gc.set_piece_pending());
    update(&mut gc, 1.5, &ball(1.0, 1.0).touch(TeamColor::Yellow, 3));
    update(&mut gc, 1.6, &ball(1.1, 1.0));
    assert!(!gc.set_piece_pending(), "in play once it moved");
    assert_eq!(gc.phase, Phase::Running);
}

#[test]
fn the_break_ends_on_time_whatever_the_operator_pressed_during_it() {
    let rules = RefereeRules {
        half_duration_s: 20.0,
        halftime_s: 5.0,
        ..automatic()
    };
    let mut gc = controller_with(rules);
    in_play(&mut gc);
    update(&mut gc, 20.0, &ball(1.0, 0.0));
    assert_eq!(gc.stage(), Stage::HalfTime);
    gc.request(OperatorRequest::Stop, 22.0, Vec2::new(1.0, 0.0));
    update(&mut gc, 25.0, &ball(1.0, 0.0));
    assert_eq!(gc.stage(), Stage::SecondHalf);
    assert_eq!(gc.command(), RefereeCommand::PrepareKickoff(Color::Blue));
}

#[test]
fn after_a_timeout_the_pending_free_kick_is_taken_again() {
    let rules = RefereeRules {
        timeout_total_s: 2.0,
        ..automatic()
    };
    let mut gc = controller_with(rules);
    gc.request(OperatorRequest::FreeKick(TeamColor::Blue), 1.0, Vec2::new(1.0, 1.0));
    gc.request(OperatorRequest::Timeout(TeamColor::Yellow), 2.0, Vec2::new(1.0, 1.0));
    hold(&mut gc, 2.0, 4.1, &ball(1.0, 1.0));
    assert_eq!(gc.command(), RefereeCommand::Stop);
    assert_eq!(
        gc.snapshot(4.1).next_command,
        Some(RefereeCommand::DirectFree(Color::Blue))
    );
    hold(&mut gc, 4.1, 6.2, &ball(1.0, 1.0));
    assert_eq!(gc.command(), RefereeCommand::DirectFree(Color::Blue));
    // A timeout refused (none left) leaves the announced command as it was.
    let mut none_left = controller_with(RefereeRules {
        timeouts: 0,
        ..automatic()
    });
    let before = none_left.snapshot(0.5).next_command;
    none_left.request(OperatorRequest::Timeout(TeamColor::Blue), 0.5, Vec2::zeros());
    assert_eq!(none_left.snapshot(0.5).next_command, before);
    assert_eq!(none_left.command(), RefereeCommand::PrepareKickoff(Color::Yellow));
}
