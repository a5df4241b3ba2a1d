//! Motion driving simulated robots, over many seeds (the acceptance runs of
//! `tests/motion_sim.rs` with more statistics): a resting ball kicked from around it, random
//! poses among six moving robots, and passes intercepted. Prints markdown tables; quality
//! figures are deterministic for the seeds, the timings are not (the runs share the machine's
//! threads).
//!
//! `cargo bench -p benches --bench motion_closed_loop [-- SEEDS [MOTION_SEED [MOTION_SEEDS]]
//! [--realistic] [--kicks]]` (`--kicks`: the kick table only, a second or two; default 8
//! seeds, motion seed 0, one motion seed, the `ideal` simulator;
//! `--realistic`: its `realistic` preset, robots, ball and kicks off the stack's models).
//! Another motion seed (motion's random
//! waypoints) plays the same seeds differently, and the figures move by chance: with 32 seeds
//! the free goals' p90 ranged over 1.027-1.038 for motion seeds 0-3 of one build. So compare
//! a change over several motion seeds (`-- 32 0 4`: one row per motion seed, then their mean
//! and range), never by one run.

use benches::{date, in_parallel, machine, wilson};
use domain::Skill;
use integration_tests::closed_loop::{
    drive_to_random_poses, kick_from, percentile, receive_passes, KickOutcome, KickStart, PassReport, PosesReport,
    Trial, KICK_SPEED, KICK_TIMEOUT, PASS_SLACK,
};
use simulator::TouchKind;
use stack_config::Preset;

const GOALS: usize = 100;
const PASSES: usize = 50;

/// The numeric arguments: seeds, the first motion seed, how many motion seeds.
fn numbers() -> Vec<u64> {
    std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .filter_map(|a| a.parse().ok())
        .collect()
}

/// The random-pose figures of some runs together.
struct Poses {
    arrived: usize,
    goals: usize,
    contacts: usize,
    closest: f64,
    free: usize,
    within: usize,
    free_p50: f64,
    free_p90: f64,
    blocked_p50: f64,
    control_us: f64,
}

impl Poses {
    fn of<'a>(reports: impl IntoIterator<Item = &'a PosesReport>) -> Poses {
        let (mut free, mut blocked, mut control) = (Vec::new(), Vec::new(), Vec::new());
        let mut figures = Poses {
            arrived: 0,
            goals: 0,
            contacts: 0,
            closest: f64::INFINITY,
            free: 0,
            within: 0,
            free_p50: 0.0,
            free_p90: 0.0,
            blocked_p50: 0.0,
            control_us: 0.0,
        };
        for report in reports {
            figures.arrived += report.arrivals.iter().filter(|a| a.actual.is_some()).count();
            figures.goals += report.arrivals.len();
            figures.contacts += report.collisions;
            figures.closest = figures.closest.min(report.min_clearance);
            free.extend(report.ratios(true));
            blocked.extend(report.ratios(false));
            control.push(report.control.mean_us());
        }
        for v in [&mut free, &mut blocked, &mut control] {
            v.sort_by(f64::total_cmp);
        }
        figures.free = free.len();
        figures.within = free.iter().filter(|r| **r <= 1.1).count();
        figures.free_p50 = percentile(&free, 0.5);
        figures.free_p90 = percentile(&free, 0.9);
        figures.blocked_p50 = percentile(&blocked, 0.5);
        figures.control_us = percentile(&control, 0.5);
        figures
    }

    fn within_percent(&self) -> f64 {
        100.0 * self.within as f64 / self.free.max(1) as f64
    }

    fn row(&self, label: &str) -> String {
        format!(
            "| {label} | {}/{} | {} | {:.3} | {} | {} ({:.1}%) | {:.3} | {:.3} | {:.3} | {:.1} |",
            self.arrived,
            self.goals,
            self.contacts,
            self.closest,
            self.free,
            self.within,
            self.within_percent(),
            self.free_p50,
            self.free_p90,
            self.blocked_p50,
            self.control_us,
        )
    }
}

/// "mean (min-max)" of a figure over the motion seeds' rows.
fn spread(rows: &[Poses], figure: impl Fn(&Poses) -> f64, decimals: usize) -> String {
    let values: Vec<f64> = rows.iter().map(figure).collect();
    let mean = values.iter().sum::<f64>() / values.len().max(1) as f64;
    let (min, max) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(*v), hi.max(*v))
    });
    format!("{mean:.decimals$} ({min:.decimals$}-{max:.decimals$})")
}

fn main() {
    let numbers = numbers();
    let seeds = numbers.first().copied().unwrap_or(8);
    let first_motion_seed = numbers.get(1).copied().unwrap_or(0);
    let motion_seeds: Vec<u64> = (first_motion_seed..)
        .take(numbers.get(2).map_or(1, |&n| n.max(1) as usize))
        .collect();
    let preset = if std::env::args().any(|a| a == "--realistic") {
        Preset::Realistic
    } else {
        Preset::Ideal
    };
    let trial = |(motion_seed, seed): (u64, u64)| Trial {
        seed,
        motion_seed,
        preset,
    };
    println!("# Motion in closed loop with the simulator\n");
    println!("- simulator preset: {preset:?}");
    println!("- machine: {}", machine());
    println!("- date: {} (UTC)", date());
    println!("- motion seeds: {motion_seeds:?}\n");
    let runs: Vec<(u64, u64)> = motion_seeds
        .iter()
        .flat_map(|&m| (1..=seeds).map(move |seed| (m, seed)))
        .collect();
    kicks(&runs, &trial);
    if std::env::args().any(|a| a == "--kicks") {
        return;
    }

    println!("## Random poses among six robots moving at 1 m/s ({GOALS} poses a seed)\n");
    println!(
        "`free`: goals whose straight CalcMotion2D path keeps clear of the movers; `ratio`: time taken / \
         `time_2d` from the start state; `within 10%` counts free goals.\n"
    );
    let poses = in_parallel(&runs, |&(motion_seed, seed)| {
        drive_to_random_poses(trial((motion_seed, seed)), GOALS)
    });
    let first = if motion_seeds.len() == 1 { "seed" } else { "motion seed" };
    println!("| {first} | arrived | contacts | closest (m) | free | within 10% | ratio p50 | ratio p90 | blocked p50 | control (us) |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let per_motion_seed: Vec<Poses> = motion_seeds
        .iter()
        .map(|&m| Poses::of(runs.iter().zip(&poses).filter(|((rm, _), _)| *rm == m).map(|(_, p)| p)))
        .collect();
    if motion_seeds.len() == 1 {
        for ((_, seed), report) in runs.iter().zip(&poses) {
            println!("{}", Poses::of([report]).row(&seed.to_string()));
        }
        println!("{}\n", per_motion_seed[0].row("all"));
    } else {
        for (m, figures) in motion_seeds.iter().zip(&per_motion_seed) {
            println!("{}", figures.row(&m.to_string()));
        }
        println!(
            "\nOver the {} motion seeds, mean (range): free ratio p90 {}, blocked p50 {}, within 10% {} %, \
             contacts {}, arrived {} of {}.\n",
            motion_seeds.len(),
            spread(&per_motion_seed, |p| p.free_p90, 3),
            spread(&per_motion_seed, |p| p.blocked_p50, 3),
            spread(&per_motion_seed, Poses::within_percent, 1),
            spread(&per_motion_seed, |p| p.contacts as f64, 1),
            per_motion_seed.iter().map(|p| p.arrived).sum::<usize>(),
            per_motion_seed.iter().map(|p| p.goals).sum::<usize>(),
        );
    }

    println!("## Passes intercepted ({PASSES} passes a seed and skill)\n");
    println!(
        "Random speed (2-6 m/s) and direction; the receiver starts at rest 0.3-1.5 m off the path with at least \
         {PASS_SLACK} s of slack. Receive: facing the ball, dribbler on; Intercept: facing their goal, kicker armed. \
         `caught`: held by the dribbler; `kicked`: redirected; the interval is Wilson's (95 %) over every motion seed.\n"
    );
    println!("| skill | seeds x motion seeds | intercepted | 95 % interval | caught | kicked | bounced | steps in an area or beyond the walls | control (us) |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for skill in [Skill::Receive, Skill::Intercept] {
        let reports: Vec<PassReport> = in_parallel(&runs, |&(motion_seed, seed)| {
            receive_passes(trial((motion_seed, seed)), PASSES, skill)
        });
        let count = |kind| {
            reports
                .iter()
                .map(|r| r.outcomes.iter().filter(|o| o.touch == Some(kind)).count())
                .sum::<usize>()
        };
        let played: usize = reports.iter().map(|r| r.outcomes.len()).sum();
        let intercepted: usize = reports.iter().map(PassReport::intercepted).sum();
        let violations: usize = reports.iter().map(|r| r.violations).sum();
        let mut control_us: Vec<f64> = reports.iter().map(|r| r.control.mean_us()).collect();
        control_us.sort_by(f64::total_cmp);
        let (lo, hi) = wilson(intercepted, played);
        println!(
            "| {skill:?} | {seeds} x {} | {intercepted}/{played} ({:.1}%) | {:.1}-{:.1}% | {} | {} | {} | {violations} | {:.1} |",
            motion_seeds.len(),
            100.0 * intercepted as f64 / played.max(1) as f64,
            100.0 * lo,
            100.0 * hi,
            count(TouchKind::Dribble),
            count(TouchKind::Kick),
            count(TouchKind::Bounce),
            percentile(&control_us, 0.5)
        );
    }
}

/// The kick of a resting ball from around it: time to the kick by bearing and distance.
fn kicks(runs: &[(u64, u64)], trial: &(dyn Fn((u64, u64)) -> Trial + Sync)) {
    const BEARINGS: [f64; 5] = [0.0, 45.0, 90.0, 135.0, 180.0];
    const DISTANCES: [f64; 2] = [0.3, 0.6];
    println!(
        "## A resting ball kicked from around it ({} starts a cell)\n",
        runs.len()
    );
    println!(
        "The robot at rest facing the ball, `bearing` round it from straight behind for a kick at {KICK_SPEED} m/s \
         toward +x; the cell: the median time to the kick (s), how many kicked within {KICK_TIMEOUT} s, and the \
         largest error of the ball's way 50 ms after the kick (rad).\n"
    );
    println!("| distance | {} |", BEARINGS.map(|b| format!("{b}")).join(" | "));
    println!("|---|{}", "---|".repeat(BEARINGS.len()));
    for distance in DISTANCES {
        let cells: Vec<String> = BEARINGS
            .iter()
            .map(|&bearing| {
                let start = KickStart {
                    bearing: bearing.to_radians(),
                    distance,
                };
                let outcomes: Vec<KickOutcome> = in_parallel(runs, |&run| kick_from(trial(run), start));
                let mut times: Vec<f64> = outcomes.iter().filter_map(|o| o.kicked).collect();
                times.sort_by(f64::total_cmp);
                let worst = outcomes
                    .iter()
                    .filter(|o| o.kicked.is_some())
                    .map(|o| o.direction_error)
                    .fold(0.0, f64::max);
                let median = if times.is_empty() {
                    "-".to_string()
                } else {
                    format!("{:.2}", percentile(&times, 0.5))
                };
                format!("{median} ({}/{}, {worst:.2})", times.len(), outcomes.len())
            })
            .collect();
        println!("| {distance} m | {} |", cells.join(" | "));
    }
    println!();
}
