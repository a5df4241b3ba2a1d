//! Motion's frame time in a game of 11 against 11: the built-in simulator (division A, the
//! scripted opponent moving all of its robots, the simulator's referee), strategy and
//! `motion::control` in closed loop at 60 Hz on one thread. Only the `motion::control` call is
//! timed. Prints p50, p99 and max per seed, and the closed-loop figures that must not get
//! worse while motion gets faster (collisions between our robots and theirs, the nearest
//! approach, the goals).
//!
//! `cargo bench -p benches --bench motion_frame -- [SECONDS] [SEEDS] [MOTION_SEED]` (default
//! 60 s, 3 seeds, motion seed 0). The contacts are chaotic per game: another motion seed (the
//! seed of its random waypoints) plays equally good games that differ, which shows how far
//! the totals spread by chance.
//! Under `valgrind --tool=callgrind` a short run (`-- 5 1`) is enough for a profile.

use domain::{BallInPlay, Situation};
use integration_tests::closed_loop::{inputs, percentile, send_ours, world_of, CONTROL_DT, PHYSICS_DT};
use motion::{MotionState, ROBOT_CONTACT};
use simulator::{Simulator, SimulatorSetup, TeamColor};
use stack_config::{Division, MotionConfig, SimulatorConfig, StrategyConfig};
use std::time::Instant;

/// One seeded game's figures.
struct Game {
    /// Wall time of every `motion::control` call (us).
    frame_us: Vec<f64>,
    /// Physics steps at which one of ours touched another robot (centres closer than contact),
    /// counted once per contact.
    contacts: usize,
    /// The nearest any of ours came to another robot (centre to centre, m).
    nearest: f64,
    goals: (u32, u32),
}

fn play(seconds: f64, seed: u64, motion_seed: u64) -> Game {
    let config = SimulatorConfig {
        division: Division::A,
        robots_per_team: 11,
        ..SimulatorConfig::default()
    };
    let mut sim = Simulator::new(SimulatorSetup::new(config, TeamColor::Blue), seed);
    let strategy_config = StrategyConfig::default();
    let motion_config = MotionConfig::default();
    let mut ball_in_play = BallInPlay::default();
    let mut state = MotionState::new(motion::DEFAULT_SEED ^ seed ^ motion_seed.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let mut game = Game {
        frame_us: Vec::new(),
        contacts: 0,
        nearest: f64::INFINITY,
        goals: (0, 0),
    };
    // Pairs in contact at the last step: [our id][their team][their id].
    let mut touching = [[[false; 16]; 2]; 16];
    let mut next_control = sim.time();
    while sim.time() < seconds {
        if sim.time() >= next_control - 1e-9 {
            next_control += CONTROL_DT;
            let referee = Situation::from_referee(&sim.referee_state(), domain::game::Color::Blue);
            let mut world = world_of(&sim, referee);
            world.game.situation = ball_in_play.follow(&world);
            let plan = strategy::plan(&world, &strategy_config);
            let start = Instant::now();
            let commands = motion::control(&mut state, inputs(&sim, &world, &plan), &motion_config);
            game.frame_us.push(start.elapsed().as_secs_f64() * 1e6);
            if std::env::var("TRACE").is_ok() {
                eprintln!("FRAME {}", start.elapsed().as_nanos());
            }
            send_ours(&mut sim, &commands);
        }
        sim.step(PHYSICS_DT);
        let robots: Vec<_> = sim.robots().iter().filter(|r| r.present).cloned().collect();
        for ours in robots.iter().filter(|r| r.team == TeamColor::Blue) {
            for other in robots.iter().filter(|o| o.team != TeamColor::Blue || o.id > ours.id) {
                let gap = (ours.pos - other.pos).norm();
                game.nearest = game.nearest.min(gap);
                let pair = &mut touching[ours.id as usize % 16][usize::from(other.team == TeamColor::Blue)]
                    [other.id as usize % 16];
                if gap < ROBOT_CONTACT && !*pair {
                    game.contacts += 1;
                }
                *pair = gap < ROBOT_CONTACT;
            }
        }
    }
    game.goals = (sim.score(TeamColor::Blue), sim.score(TeamColor::Yellow));
    game
}

fn main() {
    let args: Vec<f64> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let seconds = args.first().copied().unwrap_or(60.0);
    let seeds = args.get(1).copied().unwrap_or(3.0) as u64;
    let motion_seed = args.get(2).copied().unwrap_or(0.0) as u64;
    println!(
        "# motion's frame, 11 against 11 (built-in simulator, default preset), {seconds} s a game, motion seed {motion_seed}\n\n{}, {}\n",
        benches::machine(),
        benches::date()
    );
    println!("| seed | frames | p50 (us) | p99 (us) | max (us) | contacts | nearest (m) | goals (us:them) |");
    println!("|---|---|---|---|---|---|---|---|");
    let mut all = Vec::new();
    let (mut contacts, mut conceded) = (0, 0);
    for seed in 1..=seeds {
        let mut game = play(seconds, seed, motion_seed);
        contacts += game.contacts;
        conceded += game.goals.1;
        game.frame_us.sort_by(f64::total_cmp);
        println!(
            "| {seed} | {} | {:.0} | {:.0} | {:.0} | {} | {:.3} | {}:{} |",
            game.frame_us.len(),
            percentile(&game.frame_us, 0.5),
            percentile(&game.frame_us, 0.99),
            game.frame_us.last().copied().unwrap_or(0.0),
            game.contacts,
            game.nearest,
            game.goals.0,
            game.goals.1
        );
        all.extend(game.frame_us);
    }
    all.sort_by(f64::total_cmp);
    println!(
        "| all | {} | {:.0} | {:.0} | {:.0} | {contacts} | | {conceded} conceded |",
        all.len(),
        percentile(&all, 0.5),
        percentile(&all, 0.99),
        all.last().copied().unwrap_or(0.0)
    );
}
