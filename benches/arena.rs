//! The arena: seeded games in process (`arena::play`), in parallel over the cores, and the
//! table of what happened in them, read from the simulator's truth.
//!
//! `cargo bench -p benches --bench arena -- [--games N] [--seed S] [--half-minutes M]
//! [--blue PLAYER] [--yellow PLAYER] [--preset realistic|ideal] [--scenario NAME
//! [--trial-seconds T]] [--json FILE]`
//!
//! `playbook` is our stack with `config/sim.toml` (the realistic simulator), `baseline` the same
//! with `[strategy] policy = "baseline"` (the first strategy), and `playbook-no-ahead`,
//! `playbook-c1`, `playbook-ball-line` the playbook's ablations (the receiver goes at once;
//! pass values from c1 alone; a ball-following defense instead of the threats); `scripted` the
//! built-in scripted opponent (`balanced`), or one of its personalities by name: `marking`,
//! `zonal`, `wall-heavy`, `aggressive`. Game g plays seed S + g: two halves of M simulated minutes
//! (default 1), the teams changing sides at the break. `--scenario` plays `--games` trials of
//! one situation instead (`our-free-kick`, `their-free-kick`, `their-attack`, `their-passing-attack`, `ball-in-our-area`;
//! blue is "our"),
//! each `--trial-seconds` (10) long from a spot drawn from its seed, and prints how they ended.

use arena::{cover_while_attacked, play, Event, GameRecord, GameSetup, Scenario, SetPieceEnd, Side, TeamStats};
use benches::{date, machine, wilson};
use integration_tests::workspace;
use simulator::FoulKind;
use stack_config::{Defense, PassValue, Personality, Policy, Preset};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

struct Args {
    games: usize,
    seed: u64,
    half_minutes: f64,
    blue: String,
    yellow: String,
    preset: Option<Preset>,
    scenario: Option<Scenario>,
    trial_seconds: f64,
    json: Option<std::path::PathBuf>,
}

fn args() -> Args {
    let mut args = Args {
        games: 8,
        seed: 1,
        half_minutes: 1.0,
        blue: "playbook".into(),
        yellow: "scripted".into(),
        preset: None,
        scenario: None,
        trial_seconds: 10.0,
        json: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut value = || it.next().unwrap_or_else(|| panic!("{a} needs a value"));
        match a.as_str() {
            "--games" => args.games = value().parse().expect("--games N"),
            "--seed" => args.seed = value().parse().expect("--seed S"),
            "--half-minutes" => args.half_minutes = value().parse().expect("--half-minutes M"),
            "--blue" => args.blue = value(),
            "--yellow" => args.yellow = value(),
            "--json" => args.json = Some(value().into()),
            "--trial-seconds" => args.trial_seconds = value().parse().expect("--trial-seconds T"),
            "--scenario" => {
                let name = value();
                args.scenario = Some(Scenario::from_name(&name).unwrap_or_else(|| {
                    panic!("--scenario {}, got {name}", Scenario::ALL.map(Scenario::name).join("|"))
                }))
            }
            "--preset" => {
                args.preset = Some(match value().as_str() {
                    "realistic" => Preset::Realistic,
                    "ideal" => Preset::Ideal,
                    other => panic!("--preset realistic|ideal, got {other}"),
                })
            }
            // `cargo bench` passes `--bench`.
            _ => {}
        }
    }
    args
}

fn side(name: &str) -> Side {
    match name {
        "scripted" => Side::Scripted(Personality::Balanced),
        "playbook" | "baseline" | "playbook-no-ahead" | "playbook-c1" | "playbook-ball-line" => {
            let path = workspace().join("config/sim.toml");
            let mut config = stack_config::load(&path).unwrap_or_else(|e| panic!("{e}"));
            let strategy = &mut config.strategy;
            match name {
                "baseline" => strategy.policy = Policy::Baseline,
                "playbook-no-ahead" => strategy.pass_ahead = false,
                "playbook-c1" => strategy.pass_value = PassValue::C1Only,
                "playbook-ball-line" => strategy.defense = Defense::BallLine,
                _ => strategy.policy = Policy::Playbook,
            }
            Side::Stack(Box::new(config))
        }
        other => match Personality::from_name(other) {
            Some(personality) => Side::Scripted(personality),
            None => panic!(
                "unknown player {other}: playbook, baseline, playbook-no-ahead, playbook-c1, playbook-ball-line, scripted or a scripted personality ({})",
                Personality::ALL.map(Personality::name).join(", ")
            ),
        },
    }
}

/// A row of the table: its name and the per-game value.
type Row = (&'static str, fn(&TeamStats) -> f64);

/// Mean and the half-width of its 95 % interval (normal approximation).
fn mean_interval(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (mean, f64::NAN);
    }
    let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, 1.96 * (variance / n).sqrt())
}

fn per_game(records: &[GameRecord], value: impl Fn(&TeamStats) -> f64, blue: bool) -> String {
    let values: Vec<f64> = records
        .iter()
        .map(|r| value(if blue { &r.blue } else { &r.yellow }))
        .collect();
    let (mean, half) = mean_interval(&values);
    format!("{mean:.2} ± {half:.2}")
}

fn passes(records: &[GameRecord], blue: bool) -> String {
    let pick = |r: &GameRecord| if blue { r.blue } else { r.yellow };
    let attempted: u32 = records.iter().map(|r| pick(r).passes).sum();
    let completed: u32 = records.iter().map(|r| pick(r).passes_completed).sum();
    if attempted == 0 {
        return "0".into();
    }
    let (lo, hi) = wilson(completed as usize, attempted as usize);
    format!(
        "{completed} / {attempted} ({:.0} %, {:.0}-{:.0} %)",
        100.0 * f64::from(completed) / f64::from(attempted),
        (lo * 100.0).max(0.0),
        hi * 100.0
    )
}

/// How long receivers stood where they took the ball before it came: the arrival difference
/// of ball and receiver (0: they came together).
fn receptions(records: &[GameRecord], team: simulator::TeamColor) -> String {
    let mut waits: Vec<f64> = records
        .iter()
        .flat_map(|r| &r.events)
        .filter_map(|e| match e {
            Event::Reception { team: t, waited_s, .. } if *t == team => Some(*waited_s),
            _ => None,
        })
        .collect();
    if waits.is_empty() {
        return "-".into();
    }
    waits.sort_by(f64::total_cmp);
    let at = |q: f64| waits[((waits.len() - 1) as f64 * q).round() as usize];
    format!("{:.2}, {:.2} (n {})", at(0.5), at(0.9), waits.len())
}

fn main() {
    let args = args();
    let mut config = stack_config::load(&workspace().join("config/sim.toml")).unwrap_or_else(|e| panic!("{e}"));
    if let Some(preset) = args.preset {
        config.simulator.preset = preset;
    }
    let setups: Vec<GameSetup> = (0..args.games)
        .map(|g| GameSetup {
            seed: args.seed + g as u64,
            duration_s: match args.scenario {
                Some(_) => args.trial_seconds,
                None => 2.0 * args.half_minutes * 60.0,
            },
            simulator: config.simulator.clone(),
            blue: side(&args.blue),
            yellow: side(&args.yellow),
            scenario: args.scenario,
        })
        .collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let records = Mutex::new(vec![None; setups.len()]);
    // Their attacks: the uncovered share of our goal in each frame they have the ball.
    let uncovered = Mutex::new(Vec::new());
    let started = Instant::now();
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| loop {
                let g = next.fetch_add(1, Ordering::Relaxed);
                let Some(setup) = setups.get(g) else { break };
                let record = if setup
                    .scenario
                    .is_some_and(|s| s.attacker() == simulator::TeamColor::Yellow && s != Scenario::TheirFreeKick)
                {
                    let (record, shares) = cover_while_attacked(setup).expect("a game with our stack");
                    uncovered.lock().unwrap().extend(shares);
                    record
                } else {
                    play(setup).expect("a game with our stack")
                };
                let finished = done.fetch_add(1, Ordering::Relaxed) + 1;
                eprintln!(
                    "[{finished}/{}] seed {}: {} : {}",
                    setups.len(),
                    setup.seed,
                    record.blue.goals,
                    record.yellow.goals
                );
                records.lock().unwrap()[g] = Some(record);
            });
        }
    });
    let wall = started.elapsed().as_secs_f64();
    let records: Vec<GameRecord> = records.into_inner().unwrap().into_iter().flatten().collect();
    let simulated: f64 = records.iter().map(|r| r.simulated_s).sum();

    println!("# Arena: {} (blue) against {} (yellow)\n", args.blue, args.yellow);
    println!("- machine: {}", machine());
    println!("- date: {} (UTC)", date());
    println!(
        "- {} {}, seeds {}-{}, simulator preset {:?}",
        records.len(),
        match args.scenario {
            Some(s) => format!("trials of {} s of the scenario {}", args.trial_seconds, s.name()),
            None => format!("games of two halves of {} simulated minutes", args.half_minutes),
        },
        args.seed,
        args.seed + args.games as u64 - 1,
        config.simulator.preset
    );
    println!(
        "- {:.0} simulated s in {wall:.1} s on {threads} threads: {:.1}x real time, {:.1}x per core\n",
        simulated,
        simulated / wall,
        simulated / wall / threads as f64
    );
    if let Some(scenario) = args.scenario {
        scenario_table(scenario, &records);
        let mut shares = uncovered.into_inner().unwrap();
        if !shares.is_empty() {
            shares.sort_by(f64::total_cmp);
            let at = |q: f64| shares[((shares.len() - 1) as f64 * q).round() as usize];
            println!(
                "| blue's goal uncovered seen from the ball while yellow has it in blue's half, median / p90 (frames) | {:.2} / {:.2} ({}) |",
                at(0.5),
                at(0.9),
                shares.len()
            );
        }
        return;
    }
    let (mut wins, mut draws, mut losses) = (0, 0, 0);
    for r in &records {
        match r.blue.goals.cmp(&r.yellow.goals) {
            std::cmp::Ordering::Greater => wins += 1,
            std::cmp::Ordering::Equal => draws += 1,
            std::cmp::Ordering::Less => losses += 1,
        }
    }
    println!("Blue: {wins} wins, {draws} draws, {losses} losses.\n");
    println!("| per game (mean ± 95 %) | blue | yellow |");
    println!("|---|---|---|");
    let rows: [Row; 15] = [
        ("goals", |s| f64::from(s.goals)),
        ("shots", |s| f64::from(s.shots)),
        ("shots on target", |s| f64::from(s.shots_on_target)),
        ("clearances", |s| f64::from(s.clears)),
        ("possession, ball in play (s)", |s| s.possession_s),
        ("set pieces (kickoffs, free kicks, penalties)", |s| {
            f64::from(s.set_pieces)
        }),
        ("set-piece goals (within 10 s, rivals not touching)", |s| {
            f64::from(s.set_piece_goals)
        }),
        ("penalties", |s| f64::from(s.penalties)),
        ("ball placements", |s| f64::from(s.placements)),
        ("ball placements failed", |s| f64::from(s.placements_failed)),
        ("fouls called by the referee", |s| f64::from(s.all_fouls())),
        ("yellow cards", |s| f64::from(s.yellow_cards)),
        ("collisions above 1.5 m/s (observer)", |s| f64::from(s.fast_collisions)),
        ("too close to the ball, STOP or their set piece (observer)", |s| {
            f64::from(s.too_close)
        }),
        ("passes completed", |s| f64::from(s.passes_completed)),
    ];
    for (name, value) in rows {
        println!(
            "| {name} | {} | {} |",
            per_game(&records, value, true),
            per_game(&records, value, false)
        );
    }
    for (kind, name) in FoulKind::NAMES.iter().enumerate() {
        let total = |blue: bool| -> u32 {
            records
                .iter()
                .map(|r| if blue { r.blue.fouls[kind] } else { r.yellow.fouls[kind] })
                .sum()
        };
        println!("| fouls: {name} (all games) | {} | {} |", total(true), total(false));
    }
    println!(
        "| passes completed / attempted (Wilson 95 %) | {} | {} |",
        passes(&records, true),
        passes(&records, false)
    );
    println!(
        "| receiver's wait for the ball, completed passes (median, p90 s) | {} | {} |",
        receptions(&records, simulator::TeamColor::Blue),
        receptions(&records, simulator::TeamColor::Yellow)
    );
    if let Some(path) = args.json {
        let games: Vec<serde_json::Value> = records
            .iter()
            .zip(&setups)
            .map(|(r, s)| {
                let team = |t: &TeamStats| {
                    serde_json::json!({
                        "goals": t.goals, "shots": t.shots, "shots_on_target": t.shots_on_target,
                        "passes": t.passes, "passes_completed": t.passes_completed, "clears": t.clears,
                        "possession_s": t.possession_s, "fast_collisions": t.fast_collisions, "too_close": t.too_close,
                        "set_pieces": t.set_pieces, "set_piece_goals": t.set_piece_goals, "penalties": t.penalties,
                        "penalty_goals": t.penalty_goals, "placements": t.placements,
                        "placements_failed": t.placements_failed, "yellow_cards": t.yellow_cards,
                        "fouls": FoulKind::NAMES.iter().zip(t.fouls).map(|(n, c)| (n.to_string(), c)).collect::<std::collections::BTreeMap<_, _>>(),
                    })
                };
                serde_json::json!({"seed": s.seed, "simulated_s": r.simulated_s, "blue": team(&r.blue), "yellow": team(&r.yellow)})
            })
            .collect();
        let out = serde_json::json!({"blue": args.blue, "yellow": args.yellow, "games": games, "wall_s": wall});
        std::fs::write(&path, serde_json::to_string_pretty(&out).unwrap()).expect("--json FILE is writable");
    }
}

/// A ball at rest in our defense area must be cleared this soon (s; issue 11).
const CLEAR_WITHIN_S: f64 = 3.0;

/// How the trials of a scenario ended: goals of the favoured team and of the other, shots,
/// and for a free kick how the set piece ended, each with Wilson's interval.
fn scenario_table(scenario: Scenario, records: &[GameRecord]) {
    let n = records.len();
    let attacker_blue = scenario.attacker() == simulator::TeamColor::Blue;
    let pick = |r: &GameRecord, attacker: bool| if attacker == attacker_blue { r.blue } else { r.yellow };
    let share = |k: usize| {
        let (lo, hi) = wilson(k, n);
        format!(
            "{k} / {n} ({:.0} %, {:.0}-{:.0} %)",
            100.0 * k as f64 / n as f64,
            lo * 100.0,
            hi * 100.0
        )
    };
    let count = |f: &dyn Fn(&GameRecord) -> bool| records.iter().filter(|r| f(r)).count();
    println!("| trials ending in (Wilson 95 %) | |");
    println!("|---|---|");
    println!(
        "| a goal by {} (the favoured side) | {} |",
        if attacker_blue { "blue" } else { "yellow" },
        share(count(&|r| pick(r, true).goals > 0))
    );
    println!(
        "| a goal by the other side | {} |",
        share(count(&|r| pick(r, false).goals > 0))
    );
    println!(
        "| a shot by the favoured side | {} |",
        share(count(&|r| pick(r, true).shots > 0))
    );
    println!(
        "| a shot on target by the favoured side | {} |",
        share(count(&|r| pick(r, true).shots_on_target > 0))
    );
    println!(
        "| a pass by the favoured side | {} |",
        share(count(&|r| pick(r, true).passes > 0))
    );
    if scenario == Scenario::BallInOurArea {
        // Cleared: a kick of blue's (the keeper's clearance, or any) within 3 s of the start.
        let cleared = |r: &GameRecord| {
            r.events
                .iter()
                .any(|e| matches!(e, Event::Kick { t, team: simulator::TeamColor::Blue, .. } if *t <= CLEAR_WITHIN_S))
        };
        println!(
            "| the ball cleared by blue within {CLEAR_WITHIN_S} s | {} |",
            share(count(&cleared))
        );
        return;
    }
    if !matches!(scenario, Scenario::TheirAttack | Scenario::TheirPassingAttack) {
        let ends = [
            (SetPieceEnd::Goal, "the set piece scored"),
            (SetPieceEnd::Lost, "the set piece lost (the rivals touched first)"),
            (SetPieceEnd::Out, "the set piece out"),
            (SetPieceEnd::Stopped, "the set piece stopped by the referee"),
            (SetPieceEnd::NotTaken, "the set piece not taken in time"),
            (
                SetPieceEnd::Kept,
                "the set piece still the taker's after 10 s or at the end",
            ),
        ];
        for (end, name) in ends {
            let k = count(&|r| {
                r.events
                    .iter()
                    .find_map(|e| match e {
                        Event::SetPiece { end, .. } => Some(*end),
                        _ => None,
                    })
                    .is_some_and(|first| first == end)
            });
            println!("| {name} | {} |", share(k));
        }
    }
}
