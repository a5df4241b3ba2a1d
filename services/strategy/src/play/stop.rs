//! STOP (and their ball placement): everyone to a ready position, the ball kept 0.5 m off
//! (motion holds the distance and the speed limit): one robot ready at the ball on its goal
//! side, the defenders, the supporters at their pass locations.

use super::support;
use super::{defender_demands, defenders_for, Assignments};
use crate::playbook::roles::{Cost, Demand, Role};
use crate::playbook::scene::Scene;
use crate::playbook::Memory;
use crate::tactic::Tactic;
use domain::{RobotState, Vec2};

/// The ready robot stands this far (m) from the ball, between it and our goal.
const READY_DISTANCE: f64 = 0.7;

pub fn run(scene: &Scene, memory: &mut Memory, field: &[RobotState]) -> Assignments {
    let defenders = defenders_for(field.len());
    let mut demands = vec![Demand::new(Role::Attacker, Cost::Ball)];
    demands.extend(defender_demands(scene, defenders));
    demands.extend((0..field.len() as u8).map(|i| Demand::new(Role::Supporter(i), Cost::Any)));
    let assigned = memory.roles.assign(scene, field, &demands);
    let supporters: Vec<u8> = assigned
        .iter()
        .filter(|(_, r)| matches!(r, Role::Supporter(_)))
        .map(|(id, _)| *id)
        .collect();
    let ready = super::holder(&assigned, Role::Attacker);
    let support = support::search(scene, memory, &supporters, ready, scene.ball.pos);
    let defender_targets = super::defender_targets(scene, &assigned);
    assigned
        .iter()
        .map(|&(id, role)| {
            let target = match role {
                Role::Attacker => ready_spot(scene),
                Role::Defender(_) => super::target_of(&defender_targets, id)
                    .unwrap_or_else(|| scene.robot(id).map_or(Vec2::zeros(), |r| r.pos)),
                _ => support
                    .target_of(id)
                    .or_else(|| scene.robot(id).map(|r| r.pos))
                    .unwrap_or(Vec2::zeros()),
            };
            (id, role, Tactic::Position { target })
        })
        .collect()
}

/// On the ball's line to our goal, `READY_DISTANCE` from it.
pub fn ready_spot(scene: &Scene) -> Vec2 {
    let ball = scene.ball.pos;
    let to_goal = (scene.field.our_goal() - ball)
        .try_normalize(1e-9)
        .unwrap_or(Vec2::new(-1.0, 0.0));
    scene
        .field
        .outside_defense_areas(scene.field.clamp(ball + to_goal * READY_DISTANCE, 0.15), 0.2)
}
