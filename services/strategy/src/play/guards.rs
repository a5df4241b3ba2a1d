//! The secondary defenders' spots in open play. With `defense = "threats"` (seed 5.2) they
//! guard the second-level threats' spots in rank order, each taken by the nearest free robot
//! (the role assignment), and a robot that was blocking an opponent's shot when the ball is
//! passed to that opponent holds its spot (the seed's held task) until the primary defenders
//! stand on the new threat's line; with `defense = "ball-line"` (the ablation) they stand
//! goal-side of the opponents nearest our goal.

use crate::evaluation::threats::{second_level_guards, shot_guard, Block, ThreatScene, ThreatSource};
use crate::playbook::roles::Role;
use crate::playbook::scene::Scene;
use crate::playbook::{HeldGuard, Memory};
use crate::tactic::mark_spot;
use domain::debug::{DefenseShown, GuardShown};
use domain::{RobotState, Vec2};
use stack_config::Defense;

/// The primary defenders are in place within this (m) of their spots ...
const IN_PLACE: f64 = 0.15;
/// ... and a held task ends after this long (s) whatever they do.
const HELD_LIMIT: f64 = 1.5;

/// A secondary defender's spot: where, who must take it (a held task's robot), and which
/// opponent's shot or pass it blocks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuardSpot {
    pub pos: Vec2,
    pub holder: Option<u8>,
    pub guard: Option<(u8, Block)>,
    /// The robot that guarded the same opponent's shot or pass last frame.
    pub guarded_by: Option<u8>,
}

/// The spots, best first, for `field` (our robots but the keeper); starts and ends the held
/// task.
pub fn guard_spots(scene: &Scene, memory: &mut Memory, field: &[RobotState]) -> Vec<GuardSpot> {
    match scene.config.defense {
        Defense::BallLine => marked_opponents(scene)
            .iter()
            .map(|o| GuardSpot {
                pos: mark_spot(scene, o),
                holder: None,
                guard: None,
                guarded_by: None,
            })
            .collect(),
        Defense::Threats => threat_spots(scene, memory, field),
    }
}

fn threat_spots(scene: &Scene, memory: &mut Memory, field: &[RobotState]) -> Vec<GuardSpot> {
    follow_held(scene, memory, field);
    let config = &scene.config.threats;
    let our_keeper = scene.goalkeeper.and_then(|id| scene.robot(id)).map(|k| k.pos);
    let guards = second_level_guards(&ThreatScene {
        field: scene.field,
        first: scene.threat,
        theirs: scene.theirs(),
        their_keeper: scene.world.game.their_goalkeeper,
        our_keeper,
        config,
    });
    let held = memory.held_guard.and_then(|h| {
        let opponent = scene.theirs().iter().find(|o| o.id == h.opponent)?;
        Some(GuardSpot {
            pos: shot_guard(scene.field, opponent, config.reaction_s),
            holder: Some(h.robot),
            guard: Some((h.opponent, Block::Shot)),
            guarded_by: Some(h.robot),
        })
    });
    let mut spots: Vec<GuardSpot> = guards
        .iter()
        .map(|g| GuardSpot {
            pos: g.pos,
            holder: None,
            guard: Some((g.opponent, g.block)),
            guarded_by: memory
                .guarding
                .iter()
                .find(|&&(_, opponent, block)| (opponent, block) == (g.opponent, g.block))
                .map(|&(robot, _, _)| robot),
        })
        .collect();
    // The held spot goes where its robot's slot was, so that the other markers' slots keep
    // their hysteresis with their spots.
    if let (Some(spot), Some(h)) = (held, memory.held_guard) {
        spots.insert(usize::from(h.slot).min(spots.len()), spot);
    }
    spots
}

/// The held task: it begins when the ball is passed to an opponent whose shot one of ours was
/// blocking (the first-level threat became that opponent), and ends when the threat moves on,
/// the primary defenders are in place, or after `HELD_LIMIT`.
fn follow_held(scene: &Scene, memory: &mut Memory, field: &[RobotState]) {
    let source = scene.threat.source;
    if let ThreatSource::Receiver(opponent) = source {
        let began = memory.threat_source != source;
        let blocker = memory
            .guarding
            .iter()
            .find(|(_, o, block)| *o == opponent && *block == Block::Shot)
            .map(|(robot, _, _)| *robot);
        if let (true, Some(robot)) = (began, blocker) {
            // The slot it guarded from: its role keeps meaning its spot.
            let slot = memory.roles.held().iter().find_map(|&(id, role)| match role {
                Role::Marker(i) if id == robot => Some(i),
                _ => None,
            });
            memory.held_guard = Some(HeldGuard {
                robot,
                opponent,
                slot: slot.unwrap_or(0),
                since: scene.now,
            });
        }
    }
    if let Some(h) = memory.held_guard {
        let moved_on = source != ThreatSource::Receiver(h.opponent);
        let over = scene.now - h.since > HELD_LIMIT;
        let gone = !field.iter().any(|r| r.id == h.robot);
        if moved_on || over || gone || primary_in_place(scene, memory, field) {
            memory.held_guard = None;
        }
    }
    memory.threat_source = source;
}

/// Whether every primary defender's spot against this frame's threat has one of the robots
/// that held the defenders' roles last frame on it (of those still on the field).
fn primary_in_place(scene: &Scene, memory: &Memory, field: &[RobotState]) -> bool {
    let on_field: Vec<(u8, Role)> = memory
        .roles
        .held()
        .iter()
        .copied()
        .filter(|(id, _)| field.iter().any(|r| r.id == *id))
        .collect();
    let targets = super::defender_targets(scene, &on_field);
    targets
        .iter()
        .all(|&(id, spot)| scene.robot(id).is_some_and(|r| (r.pos - spot).norm() < IN_PLACE))
}

/// Forgets what open play's defense followed (outside open play it would start a held task
/// from a stale guard on the first frame back).
pub fn forget(memory: &mut Memory) {
    memory.guarding.clear();
    memory.held_guard = None;
    memory.threat_source = ThreatSource::Ball;
}

/// Remembers which robot guards which opponent's shot or pass this frame (for the held task).
pub fn remember(memory: &mut Memory, assigned: &[(u8, Role)], spots: &[GuardSpot]) {
    memory.guarding = assigned
        .iter()
        .filter_map(|&(id, role)| match role {
            Role::Marker(i) => spots
                .get(usize::from(i))
                .and_then(|s| s.guard)
                .map(|(opponent, block)| (id, opponent, block)),
            _ => None,
        })
        .collect();
}

/// The threats and the guards for the debug frame: every spot, with the robot sent there.
pub fn shown(scene: &Scene, assigned: &[(u8, Role)], spots: &[GuardSpot]) -> DefenseShown {
    let robot_at = |i: usize| {
        assigned
            .iter()
            .find(|(_, role)| *role == Role::Marker(i as u8))
            .map(|(id, _)| *id)
    };
    DefenseShown {
        threat: scene.threat.pos,
        receiver: match scene.threat.source {
            ThreatSource::Receiver(id) => Some(id),
            ThreatSource::Ball => None,
        },
        guards: spots
            .iter()
            .enumerate()
            .map(|(i, s)| GuardShown {
                pos: s.pos,
                guarded: s.guard,
                robot: robot_at(i),
                held: s.holder.is_some(),
            })
            .collect(),
    }
}

/// Their robots worth marking, most dangerous first: not their keeper, not the one at the
/// ball, nearest our goal.
pub(super) fn marked_opponents(scene: &Scene) -> Vec<RobotState> {
    let goal = scene.field.our_goal();
    let keeper = scene.world.game.their_goalkeeper;
    let at_ball = scene
        .theirs()
        .iter()
        .min_by(|a, b| {
            (a.pos - scene.ball.pos)
                .norm()
                .total_cmp(&(b.pos - scene.ball.pos).norm())
        })
        .map(|r| r.id);
    let mut list: Vec<RobotState> = scene
        .theirs()
        .iter()
        .filter(|r| r.id != keeper && Some(r.id) != at_ball)
        .copied()
        .collect();
    list.sort_by(|a, b| (a.pos - goal).norm().total_cmp(&(b.pos - goal).norm()));
    list
}
