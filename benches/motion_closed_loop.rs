//! Motion driving simulated robots, over many seeds (the acceptance runs of
//! `tests/motion_sim.rs` with more statistics): random poses among six moving robots, and passes
//! intercepted. Prints markdown tables; quality figures are deterministic for the seeds, the
//! timings are not.
//!
//! `cargo bench -p benches --bench motion_closed_loop [-- SEEDS [MOTION_SEED]]` (default 8
//! seeds, motion seed 0). Another motion seed (motion's random waypoints) shows how far the
//! figures move by chance: compare a change with that spread, not with one run.

use benches::{date, machine};
use domain::Skill;
use integration_tests::closed_loop::{drive_to_random_poses, percentile, receive_passes, PASS_SLACK};
use simulator::TouchKind;

const GOALS: usize = 100;
const PASSES: usize = 50;

/// The numeric arguments: seeds, then the motion seed.
fn numbers() -> Vec<u64> {
    std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .filter_map(|a| a.parse().ok())
        .collect()
}

fn main() {
    let numbers = numbers();
    let seeds = numbers.first().copied().unwrap_or(8);
    let motion_seed = numbers.get(1).copied().unwrap_or(0);
    println!("# Motion in closed loop with the simulator\n");
    println!("- machine: {}", machine());
    println!("- date: {} (UTC)", date());
    println!("- motion seed: {motion_seed}\n");
    println!("## Random poses among six robots moving at 1 m/s ({GOALS} poses a seed)\n");
    println!(
        "`free`: goals whose straight CalcMotion2D path keeps clear of the movers; `ratio`: time taken / \
         `time_2d` from the start state; `within 10%` counts free goals.\n"
    );
    println!("| seed | arrived | contacts | closest (m) | free | within 10% | ratio p50 | ratio p90 | blocked p50 | control (us) |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let (mut all_free, mut all_blocked) = (Vec::new(), Vec::new());
    let (mut arrived, mut total, mut contacts, mut closest) = (0, 0, 0, f64::INFINITY);
    let mut control_us = Vec::new();
    for seed in 1..=seeds {
        let report = drive_to_random_poses(seed, GOALS, motion_seed);
        let free = report.ratios(true);
        let blocked = report.ratios(false);
        let reached = report.arrivals.iter().filter(|a| a.actual.is_some()).count();
        let within = free.iter().filter(|r| **r <= 1.1).count();
        let us = report.control.mean_us();
        println!(
            "| {seed} | {reached}/{} | {} | {:.3} | {} | {within} ({:.1}%) | {:.3} | {:.3} | {:.3} | {us:.1} |",
            report.arrivals.len(),
            report.collisions,
            report.min_clearance,
            free.len(),
            100.0 * within as f64 / free.len().max(1) as f64,
            percentile(&free, 0.5),
            percentile(&free, 0.9),
            percentile(&blocked, 0.5),
        );
        arrived += reached;
        total += report.arrivals.len();
        contacts += report.collisions;
        closest = closest.min(report.min_clearance);
        control_us.push(us);
        all_free.extend(free);
        all_blocked.extend(blocked);
    }
    all_free.sort_by(f64::total_cmp);
    all_blocked.sort_by(f64::total_cmp);
    control_us.sort_by(f64::total_cmp);
    let within = all_free.iter().filter(|r| **r <= 1.1).count();
    println!(
        "| all | {arrived}/{total} | {contacts} | {closest:.3} | {} | {within} ({:.1}%) | {:.3} | {:.3} | {:.3} | {:.1} |\n",
        all_free.len(),
        100.0 * within as f64 / all_free.len().max(1) as f64,
        percentile(&all_free, 0.5),
        percentile(&all_free, 0.9),
        percentile(&all_blocked, 0.5),
        percentile(&control_us, 0.5),
    );

    println!("## Passes intercepted ({PASSES} passes a seed and skill)\n");
    println!(
        "Random speed (2-6 m/s) and direction; the receiver starts at rest 0.3-1.5 m off the path with at least \
         {PASS_SLACK} s of slack. Receive: facing the ball, dribbler on; Intercept: facing their goal, kicker armed. \
         `caught`: held by the dribbler; `kicked`: redirected.\n"
    );
    println!("| skill | seeds | intercepted | caught | kicked | bounced | steps in an area or beyond the walls | control (us) |");
    println!("|---|---|---|---|---|---|---|---|");
    for skill in [Skill::Receive, Skill::Intercept] {
        let (mut played, mut intercepted, mut caught, mut kicked, mut bounced, mut violations) = (0, 0, 0, 0, 0, 0);
        let mut control_us = Vec::new();
        for seed in 1..=seeds {
            let report = receive_passes(seed, PASSES, skill, motion_seed);
            let count = |kind| report.outcomes.iter().filter(|o| o.touch == Some(kind)).count();
            played += report.outcomes.len();
            intercepted += report.intercepted();
            caught += count(TouchKind::Dribble);
            kicked += count(TouchKind::Kick);
            bounced += count(TouchKind::Bounce);
            violations += report.violations;
            control_us.push(report.control.mean_us());
        }
        control_us.sort_by(f64::total_cmp);
        println!(
            "| {skill:?} | {seeds} | {intercepted}/{played} ({:.1}%) | {caught} | {kicked} | {bounced} | {violations} | {:.1} |",
            100.0 * intercepted as f64 / played.max(1) as f64,
            percentile(&control_us, 0.5)
        );
    }
}
