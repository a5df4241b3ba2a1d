//! Motion on a loop with command delay, in closed loop with the built-in simulator
//! (`integration_tests::closed_loop`): the simulator's robots act on a command only after its
//! command latency, as real robots do (radio, firmware, motors), and motion is configured with
//! that latency.

use domain::random::SplitMix64;
use domain::{Plan, RobotPlan, Skill, Vec2};
use integration_tests::closed_loop::*;
use motion::MotionState;
use simulator::{Simulator, TeamColor};
use stack_config::{MotionConfig, RealismOverrides, SimulatorConfig};
use std::f64::consts::PI;

/// The robot's orientation is settled when it stays this close to its target (rad) ...
const SETTLED_ERROR: f64 = 0.05;
/// ... turning slower than this (rad/s).
const SETTLED_SPEED: f64 = 0.5;

/// A start of the turn: the orientation error and the angular speed the robot has.
#[derive(Debug, Clone, Copy)]
struct TurnStart {
    error: f64,
    angular_vel: f64,
}

/// How a turn went: the first time (s) from which the robot stayed settled to the end of the
/// run, if it did.
fn settle_time(sim: &mut Simulator, start: TurnStart, seconds: f64, latency_error: f64) -> Option<f64> {
    let target_orientation = 0.3;
    let pos = Vec2::new(-1.0, 0.5);
    teleport(
        sim,
        Placement::at_rest(TeamColor::Blue, 0, pos, target_orientation + start.error).spinning(start.angular_vel),
    );
    let plans = move |world: &domain::World| Plan {
        time: world.time,
        robots: vec![RobotPlan {
            id: 0,
            skill: Skill::GoTo,
            target: pos,
            orientation: target_orientation,
            ..RobotPlan::default()
        }],
    };
    let began = sim.time();
    let mut settled_since: Option<f64> = None;
    let mut state = MotionState::default();
    run_ours(
        sim,
        &mut state,
        Run {
            seconds,
            situation: Some(domain::Situation::Play),
            plans: &plans,
            latency_error,
        },
        &mut |sim, _| {
            let robot = sim.robot(TeamColor::Blue, 0).unwrap();
            let error = domain::geometry::wrap_angle(robot.orientation - target_orientation);
            let settled = error.abs() < SETTLED_ERROR && robot.angular_vel.abs() < SETTLED_SPEED;
            match (settled, settled_since) {
                (true, None) => settled_since = Some(sim.time() - began),
                (false, Some(_)) => settled_since = None,
                _ => {}
            }
        },
    );
    settled_since
}

/// The simulator with a command latency of `frames` control periods.
fn with_delay(frames: u32) -> Simulator {
    let sim = simulator_with(
        9,
        SimulatorConfig {
            command_latency_ms: f64::from(frames) * 1000.0 * CONTROL_DT,
            ..SimulatorConfig::default()
        },
    );
    let mut sim = sim;
    keep_only(&mut sim, &[0], &[]);
    sim
}

/// 100 random starts: orientation error up to pi, angular speed up to motion's limit either way.
fn random_starts() -> Vec<TurnStart> {
    let limit = MotionConfig::default().max_angular_speed;
    let mut rng = SplitMix64::new(2026);
    (0..100)
        .map(|_| TurnStart {
            error: rng.uniform(-PI, PI),
            angular_vel: rng.uniform(-limit, limit),
        })
        .collect()
}

/// Every start settles within `within` seconds with `frames` of command delay, motion told
/// the delay less `misjudged_frames`.
fn check(frames: u32, misjudged_frames: u32, within: f64) {
    let mut sim = with_delay(frames);
    let starts = random_starts();
    let latency_error = -f64::from(misjudged_frames) * CONTROL_DT;
    let times: Vec<Option<f64>> = starts
        .iter()
        .map(|&s| settle_time(&mut sim, s, within + 1.0, latency_error))
        .collect();
    let late: Vec<_> = starts
        .iter()
        .zip(&times)
        .filter(|(_, t)| t.is_none_or(|t| t > within))
        .collect();
    let worst = times.iter().map(|t| t.unwrap_or(f64::INFINITY)).fold(0.0, f64::max);
    println!("{frames} frames of delay, {misjudged_frames} unknown to motion: worst settle time {worst:.3} s");
    assert!(
        late.is_empty(),
        "{frames} frames of delay, {misjudged_frames} unknown: {} of 100 starts not settled within {within} s, e.g. {:?}",
        late.len(),
        &late[..late.len().min(3)]
    );
}

/// From any start the orientation settles within 1 s, with 0, 1, 2 and 3 frames of command
/// delay that motion knows of (its configured latency). Planned from the world as seen instead
/// (no prediction), 24 of the 100 starts take longer than 1 s with one frame.
#[test]
fn the_orientation_settles_within_a_second_from_any_start_with_up_to_three_frames_of_delay() {
    for frames in 0..=3 {
        check(frames, 0, 1.0);
    }
}

/// With the latency misjudged by a frame the turn still settles, a little later: the turn's
/// proportional end (with the plain bang-bang profile, 85 of the 100 starts are still swinging
/// after 1.5 s with one frame of delay motion does not know of).
#[test]
fn the_orientation_still_settles_when_the_latency_is_misjudged_by_a_frame() {
    for frames in 1..=3 {
        check(frames, 1, 1.5);
    }
}

/// A game of 11 against 11 (division A, the scripted opponent, the simulator's referee) with
/// the playbook and motion in closed loop at the simulator's default 15 ms command latency,
/// both seeded with `motion_seed` (in the default preset every simulator seed plays the same
/// game; the seeds of motion's sampled detours and strategy's pass searches make them
/// differ): the longest time (s) any of our robots turned faster than half motion's angular
/// limit, from the simulator's truth at every physics step.
fn longest_fast_turn(seconds: f64, motion_seed: u64) -> (f64, u8) {
    let config = SimulatorConfig {
        division: stack_config::Division::A,
        robots_per_team: 11,
        ..SimulatorConfig::default()
    };
    let mut sim = Simulator::new(simulator::SimulatorSetup::new(config, TeamColor::Blue), 14);
    let strategy_config = stack_config::StrategyConfig::default();
    let motion_config = MotionConfig::default();
    let mut strategy = strategy::Strategy::new(&strategy_config, strategy::limits(&motion_config), motion_seed);
    let fast = motion_config.max_angular_speed / 2.0;
    let mut ball_in_play = domain::BallInPlay::default();
    let mut state = motion_state(motion_seed);
    let mut fast_since = [None::<f64>; 16];
    let mut longest = (0.0, 0u8);
    let mut next_control = sim.time();
    while sim.time() < seconds {
        if sim.time() >= next_control - 1e-9 {
            next_control += CONTROL_DT;
            let referee = domain::Situation::from_referee(&sim.referee_state(), domain::game::Color::Blue);
            let mut world = world_of(&sim, referee);
            world.game.situation = ball_in_play.follow(&world);
            let (plan, _) = strategy.step(&world, world.time);
            let commands = motion::control(&mut state, inputs(&sim, &world, &plan), &motion_config);
            send_ours(&mut sim, &commands);
        }
        sim.step(PHYSICS_DT);
        for r in sim.robots().iter().filter(|r| r.present && r.team == TeamColor::Blue) {
            let since = &mut fast_since[r.id as usize % 16];
            if r.angular_vel.abs() > fast {
                let start = *since.get_or_insert(sim.time());
                if sim.time() - start > longest.0 {
                    longest = (sim.time() - start, r.id as u8);
                }
            } else {
                *since = None;
            }
        }
    }
    longest
}

/// The robots that spun for tens of seconds against opponents: in a 60 s game none of ours
/// turns faster than half its angular limit for more than a second (a half turn at that speed
/// takes a quarter of one). With the playbook's markers and supporters facing the ball from
/// their spots (which jump as threats and pass values change) this game had a marker spin
/// for 1.22 s; over motion seeds 1-30 the median was 0.77 s, 7 games over a second (0.26 s and
/// 1 now, `docs/BENCHMARKS.md`: motion seed 21, a kicker before their area at 1.01 s).
#[test]
fn in_a_game_of_11_against_11_no_robot_spins() {
    let (longest, id) = longest_fast_turn(60.0, 14);
    println!("longest turn above half the angular limit: {longest:.3} s (robot {id})");
    assert!(longest <= 1.0, "robot {id} turned fast for {longest} s");
}

/// A robot with the realistic preset's 50 ms first-order velocity lag driven 2.5 m from rest,
/// motion told the lag (`robot_lag`) or not: (the time to arrive over the planned time, the
/// farthest it got past the target (m)), from the simulator's truth.
fn drive_lagging(motion_knows_the_lag: bool) -> (f64, f64) {
    let config = SimulatorConfig {
        realism: RealismOverrides {
            robot_lag_ms: Some(50.0),
            ..RealismOverrides::default()
        },
        ..SimulatorConfig::default()
    };
    let mut sim = simulator_with(5, config);
    keep_only(&mut sim, &[1], &[]);
    let me = sim.robot(TeamColor::Blue, 1).unwrap().clone();
    let goal = me.pos + Vec2::new(2.5, 0.0);
    let plan = Plan {
        time: 0.0,
        robots: vec![RobotPlan {
            id: 1,
            skill: Skill::GoTo,
            target: goal,
            orientation: me.orientation,
            ..RobotPlan::default()
        }],
    };
    let config = MotionConfig::default();
    let planned = domain::calc_motion::time_2d(me.pos, me.vel, goal, &limits(&config));
    let (mut state, start) = (MotionState::new(1), sim.time());
    let (mut next_control, mut past, mut arrived) = (start, 0.0f64, None);
    while sim.time() < start + 3.0 * planned && arrived.is_none() {
        if sim.time() >= next_control - 1e-9 {
            next_control += CONTROL_DT;
            let world = world_of(&sim, domain::Situation::Play);
            let mut inputs = inputs(&sim, &world, &plan);
            if !motion_knows_the_lag {
                inputs.robot_lag = 0.0;
            }
            let commands = motion::control(&mut state, inputs, &config);
            send_ours(&mut sim, &commands);
        }
        sim.step(PHYSICS_DT);
        let me = sim.robot(TeamColor::Blue, 1).unwrap();
        past = past.max(me.pos.x - goal.x);
        if (me.pos - goal).norm() < 0.02 && me.vel.norm() < 0.05 {
            arrived = Some(sim.time() - start);
        }
    }
    (arrived.map_or(f64::INFINITY, |t| t / planned), past)
}

/// Real robots answer their commands with a lag (a first-order response of about 50 ms): told
/// of it, motion commands ahead of it and predicts its robots through it, and the robot
/// arrives within 10 % of the planned time, 2 cm past the target at most. Told nothing, the
/// same robot accelerated at half the planned rate and overshot 2 m by 0.66 m.
#[test]
fn a_lagging_robot_keeps_to_its_trajectory_when_motion_knows_the_lag() {
    let (ratio, past) = drive_lagging(true);
    assert!(
        ratio < 1.1 && past < 0.02,
        "arrived after {ratio} of the planned time, {past} m past"
    );
    let (ratio, past) = drive_lagging(false);
    assert!(
        ratio > 1.3 && past > 0.2,
        "without the lag: {ratio} of the planned time, {past} m past"
    );
}
