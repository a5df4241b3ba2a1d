//! Tactic detection (seed 4.1) graded against the scripted team's true tactics: trials of our
//! free kick in their half (`--scenario our-free-kick`), every personality, each world our
//! estimator publishes before the kick run through the detection (`arena::tactic_agreement`).
//!
//! `cargo bench -p benches --bench tactic_detection -- [TRIALS] [SECONDS]` (default 200
//! trials of 6 s a personality, seeds 1..=TRIALS, the `realistic` preset of config/sim.toml).

use arena::{tactic_agreement, Agreement, GameSetup, Scenario, Side};
use benches::{date, in_parallel, machine, wilson};
use integration_tests::workspace;
use stack_config::Personality;
use strategy::evaluation::tactics::TacticModels;

fn main() {
    let args: Vec<f64> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let trials = args.first().copied().unwrap_or(200.0) as u64;
    let seconds = args.get(1).copied().unwrap_or(6.0);
    let config = stack_config::load(&workspace().join("config/sim.toml")).unwrap_or_else(|e| panic!("{e}"));
    println!(
        "# Tactic detection against the scripted team's true tactics\n\n- machine: {}\n- date: {} (UTC)\n- {trials} trials of {seconds} s of our free kick (`our-free-kick`) a personality, seeds 1-{trials}, preset {:?}\n",
        machine(),
        date(),
        config.simulator.preset
    );
    println!("Samples: every world before the kick (all), and those where the robot moved under 0.3 m/s (still).\n");
    println!("| personality, samples | goalkeeper | primary defense | mark (the same robot of ours) | wall | none of the four, detected as one |");
    println!("|---|---|---|---|---|---|");
    let rate = |(agree, n): (usize, usize)| {
        if n == 0 {
            return "-".to_string();
        }
        let (low, high) = wilson(agree, n);
        format!(
            "{agree} / {n} ({:.1} %, {:.1}-{:.1})",
            100.0 * agree as f64 / n as f64,
            100.0 * low,
            100.0 * high
        )
    };
    let mut confusion = std::collections::BTreeMap::new();
    for personality in Personality::ALL {
        let setups: Vec<GameSetup> = (1..=trials)
            .map(|seed| GameSetup {
                seed,
                duration_s: seconds,
                simulator: config.simulator.clone(),
                blue: Side::Stack(Box::new(config.clone())),
                yellow: Side::Scripted(personality),
                scenario: Some(Scenario::OurFreeKick),
            })
            .collect();
        let mut total = Agreement::default();
        for agreement in in_parallel(&setups, |s| {
            tactic_agreement(s, TacticModels::default()).expect("a trial")
        }) {
            total.add(&agreement);
        }
        for (samples, tally) in [("all", &total.per_tactic), ("still", &total.settled)] {
            let of = |name: &str| tally.get(name).copied().unwrap_or((0, 0));
            println!(
                "| `{}`, {samples} | {} | {} | {} | {} | {} |",
                personality.name(),
                rate(of("goalkeeper")),
                rate(of("primary defense")),
                rate(of("mark")),
                rate(of("wall")),
                rate(total.others)
            );
        }
        for (key, n) in &total.confusion {
            *confusion.entry(*key).or_insert(0) += n;
        }
    }
    println!("\nWhat was detected for robots standing still, every personality together (samples):\n");
    println!("| true tactic | detected | samples |");
    println!("|---|---|---|");
    for ((truth, seen), n) in &confusion {
        println!("| {truth} | {seen} | {n} |");
    }
}
