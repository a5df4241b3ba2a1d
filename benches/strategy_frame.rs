//! Strategy's frame time in a game of 11 against 11: the built-in simulator (division A, the
//! scripted opponent, the simulator's referee with its free kicks and placements), our
//! playbook and `motion::control` in closed loop at 60 Hz on one thread. Only
//! `Strategy::step` is timed, each frame twice over: its first run (what the loop pays, with
//! whatever the shared machine does meanwhile) and the best of `REPEATS` runs from the same
//! state (the frame's own cost). Prints p50, p99 and max per seed, overall and for the frames
//! of our free kicks (where the pass searches run from a set piece).
//!
//! `cargo bench -p benches --bench strategy_frame -- [SECONDS] [SEEDS] [REPEATS]` (default
//! 60 s, 3 seeds, 3 repeats).

use benches::{date, machine};
use domain::{BallInPlay, Situation};
use integration_tests::closed_loop::{inputs, percentile, send_ours, world_of, CONTROL_DT, PHYSICS_DT};
use motion::MotionState;
use simulator::{Simulator, SimulatorSetup, TeamColor};
use stack_config::{Division, MotionConfig, SimulatorConfig, StrategyConfig};
use std::time::Instant;
use strategy::Strategy;

/// One game's frame times (us): first runs and best of the repeats, all frames and those of
/// our free kicks.
#[derive(Default)]
struct Times {
    first: Vec<f64>,
    best: Vec<f64>,
    free_kick_first: Vec<f64>,
    free_kick_best: Vec<f64>,
}

fn play(seconds: f64, seed: u64, repeats: usize) -> Times {
    let config = SimulatorConfig {
        division: Division::A,
        robots_per_team: 11,
        ..SimulatorConfig::default()
    };
    let mut sim = Simulator::new(SimulatorSetup::new(config, TeamColor::Blue), seed);
    let motion_config = MotionConfig::default();
    let mut strategy = Strategy::new(&StrategyConfig::default(), strategy::limits(&motion_config), seed);
    let mut state = MotionState::new(seed);
    let mut ball_in_play = BallInPlay::default();
    let mut times = Times::default();
    let mut next_control = sim.time();
    while sim.time() < seconds {
        if sim.time() >= next_control - 1e-9 {
            next_control += CONTROL_DT;
            let referee = Situation::from_referee(&sim.referee_state(), domain::game::Color::Blue);
            let mut world = world_of(&sim, referee);
            world.game.situation = ball_in_play.follow(&world);
            let before = strategy.clone();
            let start = Instant::now();
            let (plan, _) = strategy.step(&world, world.time);
            let first = start.elapsed().as_secs_f64() * 1e6;
            let mut best = first;
            for _ in 1..repeats {
                let mut again = before.clone();
                let start = Instant::now();
                let (repeated, _) = again.step(&world, world.time);
                best = best.min(start.elapsed().as_secs_f64() * 1e6);
                assert!(repeated == plan, "strategy is not deterministic");
            }
            times.first.push(first);
            times.best.push(best);
            if world.game.situation == (Situation::FreeKick { ours: true }) {
                times.free_kick_first.push(first);
                times.free_kick_best.push(best);
            }
            let commands = motion::control(&mut state, inputs(&sim, &world, &plan), &motion_config);
            send_ours(&mut sim, &commands);
        }
        sim.step(PHYSICS_DT);
    }
    times
}

fn row(name: &str, values: &mut [f64]) {
    if values.is_empty() {
        println!("| {name} | 0 | - | - | - |");
        return;
    }
    values.sort_by(f64::total_cmp);
    println!(
        "| {name} | {} | {:.0} | {:.0} | {:.0} |",
        values.len(),
        percentile(values, 0.5),
        percentile(values, 0.99),
        values[values.len() - 1]
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let number = |i: usize, default: f64| args.get(i).and_then(|a| a.parse().ok()).unwrap_or(default);
    let (seconds, seeds, repeats) = (number(0, 60.0), number(1, 3.0) as u64, number(2, 3.0) as usize);
    println!("# Strategy frame time, 11 against 11 (division A), playbook");
    println!();
    println!("- machine: {}", machine());
    println!("- date: {} (UTC)", date());
    println!("- {seconds} simulated s per seed, {repeats} runs per frame (best of them: the frame's own cost)");
    println!();
    println!("| seed, frames | n | p50 us | p99 us | max us |");
    println!("|---|---|---|---|---|");
    let mut all_best = Vec::new();
    let mut all_free_kick = Vec::new();
    for seed in 1..=seeds {
        let mut t = play(seconds, seed, repeats.max(1));
        row(&format!("seed {seed}, first run"), &mut t.first);
        row(&format!("seed {seed}, best of {repeats}"), &mut t.best);
        row(
            &format!("seed {seed}, our free kicks, first run"),
            &mut t.free_kick_first,
        );
        all_best.extend_from_slice(&t.best);
        all_free_kick.extend_from_slice(&t.free_kick_best);
    }
    row("all seeds, best", &mut all_best);
    row("all seeds, our free kicks, best", &mut all_free_kick);
}
