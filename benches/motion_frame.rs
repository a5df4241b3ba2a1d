//! Motion's frame time in a game of 11 against 11: the built-in simulator (division A, the
//! scripted opponent moving all of its robots, the simulator's referee), strategy and
//! `motion::control` in closed loop at 60 Hz on one thread. Only the `motion::control` call is
//! timed. Prints p50, p99 and max per seed, and the closed-loop figures that must not get
//! worse while motion gets faster (collisions between our robots and theirs, the nearest
//! approach, the goals).
//!
//! Each frame is timed twice over: its first run (what the 60 Hz loop pays, with whatever the
//! shared machine does meanwhile), and the best of `REPEATS` runs from the same state (the
//! frame's own cost: a run the machine interrupted is not the best, so this p99 is the
//! motion's, not the neighbours'; the repeats find the caches warm). Motion is deterministic,
//! so every repeat computes the same commands.
//!
//! `cargo bench -p benches --bench motion_frame -- [SECONDS] [SEEDS] [MOTION_SEED] [REPEATS]
//! [--beside N]` (default 60 s, 3 seeds, motion seed 0, 3 repeats). With `--beside N`, a
//! second motion with `whole_searches_per_frame = N` runs beside the one that plays, on the
//! very same scenes (its own memory, its commands dropped), the two timed in turns: the pair
//! compares on one run of a noisy machine. The contacts are chaotic per game:
//! another motion seed (the seed of its random waypoints) plays equally good games that
//! differ, which shows how far the totals spread by chance.
//! Under `valgrind --tool=callgrind` a short run (`-- 5 1 0 1`) is enough for a profile.

use domain::{BallInPlay, Situation};
use integration_tests::closed_loop::{inputs, percentile, send_ours, world_of, CONTROL_DT, PHYSICS_DT};
use motion::{MotionState, ROBOT_CONTACT};
use simulator::{Simulator, SimulatorSetup, TeamColor};
use stack_config::{Division, MotionConfig, SimulatorConfig, StrategyConfig};
use std::time::Instant;

/// One seeded game's figures.
struct Game {
    /// Wall time of every frame's first `motion::control` call (us).
    first_us: Vec<f64>,
    /// The best of each frame's repeated calls (us).
    best_us: Vec<f64>,
    /// With `--beside`: the best of each frame's calls of the playing motion and of the one
    /// beside it, taken in turns (us).
    paired_us: Vec<(f64, f64)>,
    /// Physics steps at which one of ours touched another robot (centres closer than contact),
    /// counted once per contact.
    contacts: usize,
    /// The nearest any of ours came to another robot (centre to centre, m).
    nearest: f64,
    goals: (u32, u32),
}

/// How a run is played: its length, the game and motion seeds, and how often each frame runs.
#[derive(Clone, Copy)]
struct Run {
    seconds: f64,
    motion_seed: u64,
    repeats: usize,
    /// `whole_searches_per_frame` of the motion run beside the playing one.
    beside: Option<usize>,
}

fn play(run: Run, seed: u64) -> Game {
    let Run {
        seconds,
        motion_seed,
        repeats,
        beside,
    } = run;
    let config = SimulatorConfig {
        division: Division::A,
        robots_per_team: 11,
        ..SimulatorConfig::default()
    };
    let mut sim = Simulator::new(SimulatorSetup::new(config, TeamColor::Blue), seed);
    let strategy_config = StrategyConfig::default();
    let motion_config = MotionConfig::default();
    let beside_config = MotionConfig {
        whole_searches_per_frame: beside.unwrap_or(1),
        ..MotionConfig::default()
    };
    let mut ball_in_play = BallInPlay::default();
    let mut state = MotionState::new(motion::DEFAULT_SEED ^ seed ^ motion_seed.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let mut beside_state = state.clone();
    let mut game = Game {
        first_us: Vec::new(),
        best_us: Vec::new(),
        paired_us: Vec::new(),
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
            let inputs = inputs(&sim, &world, &plan);
            let before = state.clone();
            let start = Instant::now();
            let commands = motion::control(&mut state, inputs, &motion_config);
            let first = start.elapsed();
            if std::env::var("TRACE").is_ok() {
                eprintln!("FRAME {}", first.as_nanos());
            }
            let mut best = first;
            for _ in 1..repeats {
                let mut again = before.clone();
                let start = Instant::now();
                let repeated = motion::control(&mut again, inputs, &motion_config);
                best = best.min(start.elapsed());
                assert!(repeated == commands && again == state, "motion is not deterministic");
            }
            if beside.is_some() {
                let (mut ours, mut theirs) = (f64::INFINITY, f64::INFINITY);
                let before_beside = beside_state.clone();
                for _ in 0..repeats {
                    let mut again = before.clone();
                    let start = Instant::now();
                    motion::control(&mut again, inputs, &motion_config);
                    ours = ours.min(start.elapsed().as_secs_f64());
                    beside_state = before_beside.clone();
                    let start = Instant::now();
                    motion::control(&mut beside_state, inputs, &beside_config);
                    theirs = theirs.min(start.elapsed().as_secs_f64());
                }
                game.paired_us.push((ours * 1e6, theirs * 1e6));
            }
            game.first_us.push(first.as_secs_f64() * 1e6);
            game.best_us.push(best.as_secs_f64() * 1e6);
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

/// p50, p99 and max of some frame times (us), sorted here.
fn spread(times: &mut [f64]) -> String {
    times.sort_by(f64::total_cmp);
    format!(
        "{:.0} | {:.0} | {:.0}",
        percentile(times, 0.5),
        percentile(times, 0.99),
        times.last().copied().unwrap_or(0.0)
    )
}

fn main() {
    // `--beside N` and its value apart; the rest are the positional numbers.
    let mut words: Vec<String> = std::env::args().skip(1).collect();
    let beside = words.iter().position(|a| a == "--beside").map(|at| {
        let n: usize = words
            .get(at + 1)
            .and_then(|n| n.parse().ok())
            .filter(|&n| n >= 1)
            .expect("--beside N: whole searches a frame, at least 1");
        words.drain(at..at + 2);
        n
    });
    let args: Vec<f64> = words.iter().filter_map(|a| a.parse().ok()).collect();
    let run = Run {
        seconds: args.first().copied().unwrap_or(60.0),
        motion_seed: args.get(2).copied().unwrap_or(0.0) as u64,
        repeats: (args.get(3).copied().unwrap_or(3.0) as usize).max(1),
        beside,
    };
    let seeds = args.get(1).copied().unwrap_or(3.0) as u64;
    println!(
        "# motion's frame, 11 against 11 (built-in simulator, default preset), {} s a game, motion seed {}, \
         each frame also run {} times from the same state\n\n{}, {}\n",
        run.seconds,
        run.motion_seed,
        run.repeats,
        benches::machine(),
        benches::date()
    );
    println!(
        "| seed | frames | first run p50 (us) | p99 | max | best of {} p50 (us) | p99 | max | contacts | nearest (m) | goals (us:them) |",
        run.repeats
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let (mut first, mut best, mut paired) = (Vec::new(), Vec::new(), Vec::new());
    let (mut contacts, mut conceded) = (0, 0);
    for seed in 1..=seeds {
        let mut game = play(run, seed);
        contacts += game.contacts;
        conceded += game.goals.1;
        println!(
            "| {seed} | {} | {} | {} | {} | {:.3} | {}:{} |",
            game.first_us.len(),
            spread(&mut game.first_us),
            spread(&mut game.best_us),
            game.contacts,
            game.nearest,
            game.goals.0,
            game.goals.1
        );
        first.extend(game.first_us);
        best.extend(game.best_us);
        paired.extend(game.paired_us);
    }
    println!(
        "| all | {} | {} | {} | {contacts} | | {conceded} conceded |",
        first.len(),
        spread(&mut first),
        spread(&mut best)
    );
    if let Some(n) = run.beside {
        let (mut ours, mut theirs): (Vec<f64>, Vec<f64>) = paired.into_iter().unzip();
        println!(
            "\nThe same scenes, each frame timed in turns (best of {}): whole searches a frame 1 (default) \
             against {n}\n\n| whole searches a frame | p50 (us) | p99 | max |\n|---|---|---|---|\n\
             | 1 | {} |\n| {n} | {} |",
            run.repeats,
            spread(&mut ours),
            spread(&mut theirs)
        );
    }
}
