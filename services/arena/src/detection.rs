//! Tactic detection graded against the truth: while our free kick waits for its kick, every
//! world our stack's estimator publishes is run through `strategy`'s tactic detection, and each
//! scripted robot's detected tactic is compared with the one the scripted team says it runs.

use crate::game::{play_observing, GameError, GameSetup};
use domain::game::RefereeCommand;
use simulator::Tactic;
use std::collections::BTreeMap;
use strategy::evaluation::tactics::{OpponentTactic, TacticDetector, TacticModels};

/// How often detection agreed, per true tactic: (agreeing samples, samples). A mark agrees when
/// the detected mark follows the same robot of ours. `others` counts the scripted robots running
/// none of the four (an attacker, a supporter) and how often one of the four was detected for
/// them anyway.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Agreement {
    pub per_tactic: BTreeMap<&'static str, (usize, usize)>,
    /// The same over the samples where the robot stood nearly still (mostly at its place; one
    /// still at its STOP spot just after the command counts too).
    pub settled: BTreeMap<&'static str, (usize, usize)>,
    pub others: (usize, usize),
    /// (true tactic, detected: a tactic's name, "mark, another robot" or "none") -> samples
    /// standing still.
    pub confusion: BTreeMap<(&'static str, &'static str), usize>,
}

impl Agreement {
    pub fn add(&mut self, other: &Agreement) {
        for (mine, theirs) in [
            (&mut self.per_tactic, &other.per_tactic),
            (&mut self.settled, &other.settled),
        ] {
            for (name, (agree, n)) in theirs {
                let entry = mine.entry(name).or_default();
                entry.0 += agree;
                entry.1 += n;
            }
        }
        self.others.0 += other.others.0;
        self.others.1 += other.others.1;
        for (key, n) in &other.confusion {
            *self.confusion.entry(*key).or_default() += n;
        }
    }
}

/// The name of a defending tactic, and the detection it should give.
fn expected(tactic: Tactic) -> Option<(&'static str, OpponentTactic)> {
    match tactic {
        Tactic::Goalkeeper => Some(("goalkeeper", OpponentTactic::Goalkeeper)),
        Tactic::PrimaryDefense => Some(("primary defense", OpponentTactic::PrimaryDefense)),
        Tactic::Mark(id) => u8::try_from(id).ok().map(|id| ("mark", OpponentTactic::Mark(id))),
        Tactic::Wall => Some(("wall", OpponentTactic::Wall)),
        Tactic::Attacker | Tactic::Placer | Tactic::Support | Tactic::Off => None,
    }
}

/// A robot slower than this (m/s) stands still.
const SETTLED_SPEED: f64 = 0.3;

fn detected_name(tactic: OpponentTactic) -> &'static str {
    match tactic {
        OpponentTactic::Goalkeeper => "goalkeeper",
        OpponentTactic::PrimaryDefense => "primary defense",
        OpponentTactic::Mark(_) => "mark",
        OpponentTactic::Wall => "wall",
    }
}

/// Plays `setup` (our stack against a scripted team) and grades detection on every world of
/// our free kicks before their kick.
pub fn tactic_agreement(setup: &GameSetup, models: TacticModels) -> Result<Agreement, GameError> {
    let mut detector = TacticDetector::new(models);
    let mut agreement = Agreement::default();
    let mut last_world = f64::NAN;
    // When the free kick under way was given (s, simulator time).
    let mut given: Option<f64> = None;
    play_observing(setup, |sim, stacks| {
        let Some(stack) = stacks.first() else { return };
        let ours = simulator::referee::color(stack.color);
        let free_kick = matches!(
            sim.referee_state().command,
            RefereeCommand::DirectFree(c) | RefereeCommand::IndirectFree(c) if c == ours
        );
        if !free_kick {
            given = None;
            return;
        }
        // Until the first touch: then the ball is in play and the defenders leave their places.
        let since = *given.get_or_insert(sim.time());
        if sim.last_touch().is_some_and(|(_, at)| at >= since) {
            return;
        }
        let Some(world) = stack.world() else { return };
        if world.time == last_world {
            return;
        }
        last_world = world.time;
        let detected: BTreeMap<u8, Option<OpponentTactic>> = detector
            .update(world, world.time)
            .into_iter()
            .map(|t| (t.id, t.detected))
            .collect();
        for (id, tactic) in sim.opponent_tactics() {
            let Some(seen) = u8::try_from(id).ok().and_then(|id| detected.get(&id)) else {
                continue;
            };
            let Some((name, truth)) = expected(tactic) else {
                agreement.others.0 += usize::from(seen.is_some());
                agreement.others.1 += 1;
                continue;
            };
            let agree = usize::from(*seen == Some(truth));
            let in_place = sim
                .robot(stack.color.other(), id)
                .is_some_and(|r| r.vel.norm() < SETTLED_SPEED);
            let tally = |counts: &mut BTreeMap<&'static str, (usize, usize)>| {
                let entry = counts.entry(name).or_default();
                entry.0 += agree;
                entry.1 += 1;
            };
            tally(&mut agreement.per_tactic);
            if in_place {
                tally(&mut agreement.settled);
                let seen_name = match (*seen, truth) {
                    (None, _) => "none",
                    (Some(OpponentTactic::Mark(a)), OpponentTactic::Mark(b)) if a != b => "mark, another robot",
                    (Some(t), _) => detected_name(t),
                };
                *agreement.confusion.entry((name, seen_name)).or_default() += 1;
            }
        }
    })?;
    Ok(agreement)
}
