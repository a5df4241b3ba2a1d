//! The in-process game runner: deterministic for a seed, both teams played by the stack in
//! self-play, events read from the truth.

use arena::{play, play_watching, Event, GameSetup, KickKind, PassEnd, Scenario, Side};
use domain::game::{Color, RefereeCommand};
use integration_tests::workspace;
use simulator::TeamColor;
use stack_config::Personality;

/// A game of `seconds` between the run command's stack (config/sim.toml: the realistic
/// simulator) and `yellow`.
fn game(seed: u64, seconds: f64, yellow: Side) -> GameSetup {
    let config = stack_config::load(&workspace().join("config/sim.toml")).expect("config/sim.toml loads");
    GameSetup {
        seed,
        duration_s: seconds,
        simulator: config.simulator.clone(),
        blue: Side::Stack(Box::new(config)),
        yellow,
        scenario: None,
    }
}

/// `game`, our side played by the first strategy (`policy = "baseline"`): the scripted team's
/// own tests play against a yardstick that does not change as the playbook does.
fn against_baseline(seed: u64, seconds: f64, yellow: Side) -> GameSetup {
    let mut setup = game(seed, seconds, yellow);
    if let Side::Stack(config) = &mut setup.blue {
        config.strategy.policy = stack_config::Policy::Baseline;
    }
    setup
}

#[test]
fn the_same_seed_plays_the_same_game_byte_for_byte() {
    let first = play(&game(7, 20.0, Side::Scripted(Personality::Balanced))).unwrap();
    let again = play(&game(7, 20.0, Side::Scripted(Personality::Balanced))).unwrap();
    assert_eq!(first.log, again.log);
    println!("{}", first.log);
    // Something happened: the kickoff was taken, robots touched the ball.
    let touches = first.events.iter().filter(|e| matches!(e, Event::Touch { .. })).count();
    assert!(touches >= 2, "{}", first.log);
    let other = play(&game(8, 20.0, Side::Scripted(Personality::Balanced))).unwrap();
    assert_ne!(first.log, other.log);
}

#[test]
fn a_self_play_game_runs_with_both_teams_played_by_the_stack() {
    let config = stack_config::load(&workspace().join("config/sim.toml")).unwrap();
    let record = play(&game(3, 30.0, Side::Stack(Box::new(config)))).unwrap();
    println!("{}", record.log);
    // Each stack saw every camera period, and both teams played the ball.
    for (team, worlds) in &record.worlds {
        assert!(*worlds >= 1700, "{team:?}: {worlds} worlds in 30 s");
    }
    for team in [TeamColor::Blue, TeamColor::Yellow] {
        let touched = record
            .events
            .iter()
            .any(|e| matches!(e, Event::Touch { team: t, .. } | Event::Kick { team: t, .. } if *t == team));
        assert!(touched, "{team:?} never touched the ball:\n{}", record.log);
    }
    let kicks = record.events.iter().filter(|e| matches!(e, Event::Kick { .. })).count();
    let shots = record
        .events
        .iter()
        .filter(|e| {
            matches!(
                e,
                Event::Kick {
                    kind: KickKind::Shot { .. },
                    ..
                }
            )
        })
        .count();
    println!(
        "kicks {kicks}, shots {shots}, blue {:?}, yellow {:?}",
        record.blue, record.yellow
    );
}

#[test]
fn the_scripted_team_keeps_off_the_ball_when_the_rules_say_so() {
    // In STOP and at our set pieces, counted from a second after the referee's command (the
    // time to get clear of a ball that was near when it came), from the truth. What remains
    // (about one in 6 minutes of play: 9 in 18 games of 3 minutes, 2026-12-24) is a robot near
    // the ball when it went out, still inside 0.5 m a second later (our robots round it), or a
    // ball that came back off the wall and rolled at a robot faster than the STOP speed lets
    // it get away. Over 36 minutes, so that one game's two do not decide (6 games of 3 minutes
    // gave 2 or 4 as our stack's world changed a little).
    let mut breaches = Vec::new();
    for seed in 1..=12 {
        let record = play(&against_baseline(seed, 180.0, Side::Scripted(Personality::Balanced))).unwrap();
        breaches.extend(
            record
                .events
                .iter()
                .filter(|e| {
                    matches!(
                        e,
                        Event::TooClose {
                            team: TeamColor::Yellow,
                            ..
                        }
                    )
                })
                .map(|e| format!("seed {seed}: {e}")),
        );
    }
    assert!(breaches.len() <= 6, "{breaches:#?}");
}

#[test]
fn a_game_plays_two_halves_and_the_referee_restarts_it_with_placements_from_the_truth() {
    let mut placed_by_scripted = 0;
    let mut halves = 0;
    let mut set_pieces = 0;
    for seed in 1..=2 {
        let record = play(&game(seed, 120.0, Side::Scripted(Personality::Balanced))).unwrap();
        // The break: HALT, then the second half's kickoff for yellow (blue had the first).
        let halt = record
            .events
            .iter()
            .position(|e| matches!(e, Event::Command { command: RefereeCommand::Halt, t } if *t >= 60.0))
            .unwrap_or_else(|| panic!("no halftime:\n{}", record.log));
        let second_kickoff = record.events[halt..].iter().any(|e| {
            matches!(
                e,
                Event::Command { command: RefereeCommand::PrepareKickoff(Color::Yellow), t } if *t >= 70.0
            )
        });
        halves += usize::from(second_kickoff);
        placed_by_scripted += record
            .events
            .iter()
            .filter(|e| {
                matches!(
                    e,
                    Event::Placement {
                        team: TeamColor::Yellow,
                        succeeded: true,
                        ..
                    }
                )
            })
            .count();
        set_pieces += record
            .events
            .iter()
            .filter(|e| matches!(e, Event::SetPiece { .. }))
            .count();
        assert!(
            record.simulated_s >= 130.0,
            "two halves and the break: {}",
            record.simulated_s
        );
    }
    assert_eq!(halves, 2, "the second half starts with the other team's kickoff");
    assert!(set_pieces >= 4, "{set_pieces} set pieces");
    assert!(placed_by_scripted >= 1, "the scripted team never placed the ball");
}

/// The scripted team attacks: it passes (and completes passes), chips, holds the ball in its
/// dribbler in play, and shoots after receiving a pass; read from the truth over five games
/// (chips over a blocker are rare: about one in four minutes).
#[test]
fn the_scripted_team_attacks_with_passes_chips_and_shots_after_receiving() {
    let (mut completed, mut chips, mut shots_after_receiving) = (0, 0, 0);
    let mut held_in_play_s = 0.0;
    for seed in 1..=5 {
        let record = play_watching(
            &against_baseline(seed, 240.0, Side::Scripted(Personality::Balanced)),
            |sim| {
                let in_play = matches!(
                    sim.referee_state().command,
                    RefereeCommand::NormalStart | RefereeCommand::ForceStart
                );
                if in_play && sim.ball().held_by().is_some_and(|(team, _)| team == TeamColor::Yellow) {
                    held_in_play_s += 0.001;
                }
            },
        )
        .unwrap();
        let mut received: Option<(f64, u32)> = None;
        let mut pass_kick: Option<f64> = None;
        for event in &record.events {
            match *event {
                Event::Kick {
                    t,
                    team: TeamColor::Yellow,
                    chip,
                    kind,
                    id,
                    ..
                } => {
                    chips += usize::from(chip);
                    let after_pass = received.is_some_and(|(at, receiver)| receiver == id && t - at < 2.0);
                    if matches!(kind, KickKind::Shot { .. }) && after_pass {
                        shots_after_receiving += 1;
                    }
                    pass_kick = Some(t);
                }
                Event::Pass {
                    t,
                    team: TeamColor::Yellow,
                    end: PassEnd::Completed { receiver },
                } => {
                    completed += 1;
                    received = pass_kick.map(|_| (t, receiver));
                }
                _ => {}
            }
        }
    }
    let summary = format!(
        "{completed} passes completed, {chips} chips, {shots_after_receiving} shots after receiving, \
         the ball held in a yellow dribbler in play for {held_in_play_s:.2} s"
    );
    assert!(completed >= 4, "{summary}");
    assert!(chips >= 1, "{summary}");
    assert!(shots_after_receiving >= 1, "{summary}");
    assert!(held_in_play_s > 0.5, "{summary}");
}

/// A scenario's trials start where its seed puts the ball, with the situation it names.
#[test]
fn a_scenario_plays_its_situation_from_the_spot_its_seed_draws() {
    for seed in 1..=2 {
        let mut setup = game(seed, 10.0, Side::Scripted(Personality::WallHeavy));
        setup.scenario = Some(Scenario::OurFreeKick);
        let mut start = None;
        let record = play_watching(&setup, |sim| {
            start.get_or_insert((sim.ball().pos, sim.referee_state().command));
        })
        .unwrap();
        let (ball, command) = start.unwrap();
        let spot = Scenario::OurFreeKick.spot(seed, 3.0);
        assert!((ball - spot).norm() < 1e-6 && spot.x > 1.4, "{ball:?} {spot:?}");
        assert_eq!(command, RefereeCommand::DirectFree(Color::Blue));
        assert!((record.simulated_s - 10.0).abs() < 0.01, "{}", record.simulated_s);
        // Blue's free kick is followed to its end, or still open at the trial's end.
        let set_pieces: Vec<&Event> = record
            .events
            .iter()
            .filter(|e| matches!(e, Event::SetPiece { .. }))
            .collect();
        assert!(
            set_pieces.iter().all(|e| matches!(
                e,
                Event::SetPiece {
                    team: TeamColor::Blue,
                    ..
                }
            )),
            "{}",
            record.log
        );
    }
    assert_ne!(Scenario::OurFreeKick.spot(1, 3.0), Scenario::OurFreeKick.spot(2, 3.0));
}

/// The ball at rest in our defense area, play on: the trial starts with the ball where its
/// seed puts it in blue's area, and the playbook's keeper clears it (a kick of blue's from
/// the area) in most trials; the baseline's keeper, which never clears, does not.
#[test]
fn a_ball_resting_in_our_area_is_cleared_by_the_keeper() {
    let field = domain::Field::division_b();
    let cleared = |policy: stack_config::Policy| {
        (1..=6)
            .filter(|&seed| {
                let mut setup = game(seed, 4.0, Side::Scripted(Personality::Balanced));
                setup.scenario = Some(Scenario::BallInOurArea);
                if let Side::Stack(config) = &mut setup.blue {
                    config.strategy.policy = policy;
                }
                let mut start = None;
                let record = play_watching(&setup, |sim| {
                    start.get_or_insert((sim.ball().pos, sim.referee_state().command));
                })
                .unwrap();
                let (ball, command) = start.unwrap();
                assert!(field.in_our_defense_area(ball, 0.0), "{ball:?}");
                assert_eq!(command, RefereeCommand::ForceStart);
                record
                    .events
                    .iter()
                    .any(|e| matches!(e, Event::Kick { team: TeamColor::Blue, t, .. } if *t <= 3.0))
            })
            .count()
    };
    let (playbook, baseline) = (
        cleared(stack_config::Policy::Playbook),
        cleared(stack_config::Policy::Baseline),
    );
    println!("cleared within 3 s: playbook {playbook} of 6, baseline {baseline} of 6");
    assert!(
        playbook >= 2 && playbook > baseline,
        "playbook {playbook}, baseline {baseline}"
    );
}

/// Tactic detection graded against the scripted team's true tactics on a few trials of our
/// free kick (`cargo bench -p benches --bench tactic_detection` plays 200 a personality): the
/// keeper is found in more than 95 % of the worlds, and the wall in more than 90 % of those
/// where it stands still.
#[test]
fn tactic_detection_finds_their_keeper_and_wall_at_our_free_kick() {
    let mut total = arena::Agreement::default();
    for seed in 1..=3 {
        let mut setup = game(seed, 6.0, Side::Scripted(Personality::Balanced));
        setup.scenario = Some(Scenario::OurFreeKick);
        let agreement =
            arena::tactic_agreement(&setup, strategy::evaluation::tactics::TacticModels::default()).unwrap();
        total.add(&agreement);
    }
    let rate = |tally: &std::collections::BTreeMap<&str, (usize, usize)>, name: &str| {
        let (agree, n) = tally.get(name).copied().unwrap_or((0, 0));
        assert!(n > 100, "{name}: {n} samples");
        agree as f64 / n as f64
    };
    println!("{total:?}");
    assert!(rate(&total.per_tactic, "goalkeeper") > 0.95, "{total:?}");
    assert!(rate(&total.settled, "wall") > 0.9, "{total:?}");
}
