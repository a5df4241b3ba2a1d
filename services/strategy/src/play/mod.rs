//! Plays: one per game situation, each saying which roles it wants (in priority order) and
//! what tactic each filled role runs. `run` picks the play; before it, the goalkeeper keeps
//! goal and the robots beyond the referee's count (a yellow card) leave the field.
//!
//! | situation | play |
//! |---|---|
//! | HALT, timeout | every robot stops |
//! | STOP, their ball placement | `stop`: ready positions, 0.5 m off the ball (motion keeps it) |
//! | normal and force start, our free kick | `attack`: shoot, pass with pass-ahead, support, defend |
//! | their free kick | `defend`: a wall, defenders, markers |
//! | kickoffs | `kickoff` |
//! | penalties (the shootout included) | `penalty` |
//! | our ball placement | `placement` |

mod attack;
mod defend;
mod guards;
mod kickoff;
mod penalty;
mod placement;
mod stop;
mod support;

use crate::playbook::roles::{Cost, Demand, Role};
use crate::playbook::scene::{bounded, Scene};
use crate::playbook::Memory;
use crate::tactic::{clear_direction, defender_spot, Tactic};
use crate::Debug;
use domain::{RobotState, Situation, Vec2};

/// Our set piece's barred kicker within this (m, centre to ball) of the ball backs away to
/// this far first.
const BARRED_CLEARANCE: f64 = 0.4;
const BARRED_BACK_OFF: f64 = 0.5;

/// The plays' output: which robot holds which role, doing what.
pub type Assignments = Vec<(u8, Role, Tactic)>;

pub fn run(scene: &Scene, memory: &mut Memory, debug: &mut Debug) -> Assignments {
    if matches!(scene.situation, Situation::Halt | Situation::Timeout) {
        memory.pass = None;
        return scene
            .ours
            .iter()
            .map(|r| (r.id, Role::Formation(0), Tactic::Stop))
            .collect();
    }
    follow_set_piece(scene, memory);
    let mut out = Assignments::new();
    let keeper = scene.goalkeeper;
    if let Some(id) = keeper {
        let at = scene.robot(id).map(|k| k.pos);
        let clear = clear_direction(scene, scene.ball.pos, memory.clear_aim, at);
        memory.clear_aim = Some(clear);
        out.push((id, Role::Goalkeeper, Tactic::Goalkeeper { clear }));
    }
    let mut field: Vec<RobotState> = scene.ours.iter().filter(|r| Some(r.id) != keeper).copied().collect();
    let allowed = scene.allowed.saturating_sub(usize::from(keeper.is_some()));
    let mut off = 0;
    let was_off = |id: u8| {
        memory
            .roles
            .held()
            .iter()
            .any(|&(r, role)| r == id && matches!(role, Role::Off(_)))
    };
    // The one nearest to leaving (the touch line), not a robot at the ball; one already off
    // stays off (else a rolling ball would swap who is out, two on the field meanwhile).
    let score = |r: &RobotState| off_side_score(scene, r) + if was_off(r.id) { 100.0 } else { 0.0 };
    let mut leaving = Vec::new();
    while field.len() > allowed {
        let i = (0..field.len())
            .max_by(|&a, &b| score(&field[a]).total_cmp(&score(&field[b])))
            .unwrap_or(0);
        let r = field.remove(i);
        out.push((
            r.id,
            Role::Off(off),
            Tactic::Off {
                target: off_target(scene, &r),
            },
        ));
        leaving.push(r);
        off += 1;
    }
    // Remembered for the next frame's choice.
    let offs: Vec<Demand> = leaving
        .iter()
        .enumerate()
        .map(|(i, r)| Demand::new(Role::Off(i as u8), Cost::Robot(r.id)))
        .collect();
    memory.roles.assign(scene, &leaving, &offs);
    let mut play = match scene.situation {
        Situation::Play | Situation::FreeKick { ours: true } => attack::run(scene, memory, &field, debug),
        Situation::FreeKick { ours: false } => defend::run(scene, memory, &field),
        Situation::PrepareKickoff { ours } | Situation::Kickoff { ours } => kickoff::run(scene, memory, &field, ours),
        Situation::PreparePenalty { ours } | Situation::Penalty { ours } => penalty::run(scene, memory, &field, ours),
        Situation::BallPlacement { ours: true } => placement::run(scene, memory, &field),
        Situation::Stop | Situation::BallPlacement { ours: false } | Situation::Halt | Situation::Timeout => {
            stop::run(scene, memory, &field)
        }
    };
    if !matches!(
        scene.situation,
        Situation::Play | Situation::FreeKick { ours: true } | Situation::Kickoff { ours: true }
    ) {
        memory.pass = None;
    }
    if !matches!(scene.situation, Situation::BallPlacement { ours: true }) {
        memory.placement = None;
    }
    if !matches!(scene.situation, Situation::Play | Situation::FreeKick { ours: true }) {
        guards::forget(memory);
    }
    // The kicker of our set piece may not touch the ball again before another robot has: near
    // it, whatever its role, it first backs away from the ball (a supporter's way could run
    // through it: a double touch).
    if let Some(kicker) = memory.barred.and_then(|id| scene.robot(id).copied()) {
        let ball = scene.ball.pos;
        let away = kicker.pos - ball;
        if away.norm() < BARRED_CLEARANCE {
            let direction = away.try_normalize(1e-9).unwrap_or(Vec2::new(-1.0, 0.0));
            let target = scene
                .field
                .clamp(ball + direction * BARRED_BACK_OFF, domain::ROBOT.radius);
            for (id, _, tactic) in play.iter_mut() {
                if *id == kicker.id {
                    *tactic = Tactic::Position { target };
                }
            }
        }
    }
    out.extend(play);
    out
}

/// Follows our set pieces: when one's ball comes into play, its kicker is barred from the ball
/// until another robot touches it; and when each situation began.
fn follow_set_piece(scene: &Scene, memory: &mut Memory) {
    let situation = scene.situation;
    let counter = scene.world.game.command_counter;
    let ours = matches!(
        memory.previous_situation,
        Situation::FreeKick { ours: true } | Situation::Kickoff { ours: true } | Situation::Penalty { ours: true }
    );
    if ours && situation == Situation::Play {
        memory.barred = holder(memory.roles.held(), Role::Attacker);
    }
    if let Some(kicker) = memory.barred {
        let ball = scene.ball.pos;
        let near = |r: &RobotState| (r.pos - ball).norm() < crate::playbook::scene::CONTACT + 0.03;
        let began = memory.situation_began.1;
        let kicked_by_other = scene
            .world
            .last_kick
            .is_some_and(|k| k.time > began && k.robot.is_some_and(|(_, id)| id != kicker));
        let touched_by_other = scene.ours.iter().filter(|r| r.id != kicker).any(near)
            || scene.theirs().iter().any(near)
            || kicked_by_other;
        if touched_by_other || situation != Situation::Play {
            memory.barred = None;
        }
    }
    if situation != memory.previous_situation || counter != memory.situation_began.0 {
        memory.situation_began = (counter, scene.now);
    }
    memory.previous_situation = situation;
}

/// How readily a robot leaves: near the touch line and far from the ball.
fn off_side_score(scene: &Scene, r: &RobotState) -> f64 {
    let to_line = scene.field.width / 2.0 - r.pos.y.abs();
    (r.pos - scene.ball.pos).norm() * 0.3 - to_line
}

/// Just beyond the nearer touch line, its whole body off the field.
fn off_target(scene: &Scene, r: &RobotState) -> Vec2 {
    let f = scene.field;
    let side = if r.pos.y >= 0.0 { 1.0 } else { -1.0 };
    let beyond = (f.boundary_width - 0.14).max(domain::ROBOT.radius + 0.03);
    let x = bounded(r.pos.x, -f.length / 2.0 + 1.0, f.length / 2.0 - 1.0);
    Vec2::new(x, side * (f.width / 2.0 + beyond))
}

/// How many primary defenders a play keeps for `field` field players.
pub fn defenders_for(field: usize) -> usize {
    match field {
        0 | 1 => 0,
        2 | 3 => 1,
        _ => 2,
    }
}

/// The defenders' demands (their spots against the first-level threat).
pub fn defender_demands(scene: &Scene, count: usize) -> Vec<Demand> {
    (0..count)
        .map(|i| Demand::new(Role::Defender(i as u8), Cost::To(defender_spot(scene, i, count))))
        .collect()
}

/// Each primary defender's spot (`defender_spot`), by robot: of two, each takes the spot
/// that keeps them from crossing (the pairing with the shorter ways; the spots swap sides as
/// the threat moves, and two defenders crossing in front of the goal left it open).
pub fn defender_targets(scene: &Scene, assigned: &[(u8, Role)]) -> Vec<(u8, Vec2)> {
    let mut defenders: Vec<(u8, u8)> = assigned
        .iter()
        .filter_map(|&(id, role)| match role {
            Role::Defender(i) => Some((i, id)),
            _ => None,
        })
        .collect();
    defenders.sort_unstable();
    let count = defenders.len();
    let mut targets: Vec<(u8, Vec2)> = defenders
        .iter()
        .map(|&(i, id)| (id, defender_spot(scene, usize::from(i), count)))
        .collect();
    if let [(a, sa), (b, sb)] = targets[..] {
        let way = |id: u8, to: Vec2| scene.robot(id).map_or(0.0, |r| (r.pos - to).norm());
        if way(a, sb) + way(b, sa) < way(a, sa) + way(b, sb) {
            targets = vec![(a, sb), (b, sa)];
        }
    }
    targets
}

/// The target given to robot `id`.
pub fn target_of(targets: &[(u8, Vec2)], id: u8) -> Option<Vec2> {
    targets.iter().find(|(r, _)| *r == id).map(|(_, p)| *p)
}

/// The robot holding `role` in `assigned`.
pub fn holder(assigned: &[(u8, Role)], role: Role) -> Option<u8> {
    assigned.iter().find(|(_, r)| *r == role).map(|(id, _)| *id)
}

#[cfg(test)]
mod tests;
