//! Their free kick: a wall on the ball's line to our goal at the free-kick distance, the
//! defenders at the area, markers on the opponents nearest our goal, the rest supporting.

use super::{defender_demands, defenders_for, Assignments};
use crate::playbook::roles::{Cost, Demand, Role};
use crate::playbook::scene::Scene;
use crate::playbook::Memory;
use crate::tactic::{mark_spot, wall_spot, Tactic};
use domain::RobotState;

pub fn run(scene: &Scene, memory: &mut Memory, field: &[RobotState]) -> Assignments {
    let n = field.len();
    let walls = match n {
        0 | 1 => 0,
        2..=4 => 1,
        _ => 2,
    };
    let defenders = defenders_for(n.saturating_sub(walls)).min(n - walls);
    let marked = marked(scene);
    let mut demands: Vec<Demand> = (0..walls)
        .map(|i| Demand::new(Role::Wall(i as u8), Cost::To(wall_spot(scene, i, walls))))
        .collect();
    demands.extend(defender_demands(scene, defenders));
    demands.extend(
        marked
            .iter()
            .enumerate()
            .map(|(i, o)| Demand::new(Role::Marker(i as u8), Cost::To(mark_spot(scene, o)))),
    );
    // Fewer opponents to mark than robots: the rest stand where they are (kept off the ball
    // by motion), every robot with a role.
    let spare = n.saturating_sub(demands.len());
    demands.extend((0..spare).map(|i| Demand::new(Role::Supporter(i as u8), Cost::Any)));
    let assigned = memory.roles.assign(scene, field, &demands);
    let defender_targets = super::defender_targets(scene, &assigned);
    assigned
        .iter()
        .map(|&(id, role)| {
            let target = match role {
                Role::Wall(i) => wall_spot(scene, usize::from(i), walls),
                Role::Defender(_) => super::target_of(&defender_targets, id)
                    .unwrap_or_else(|| scene.robot(id).map_or(scene.ball.pos, |r| r.pos)),
                Role::Marker(i) => mark_spot(scene, &marked[usize::from(i)]),
                _ => scene.robot(id).map_or(scene.ball.pos, |r| r.pos),
            };
            (id, role, Tactic::Position { target })
        })
        .collect()
}

/// Their robots that could receive the free kick, nearest our goal first: those open play
/// marks (not their keeper, not the kicker nearest the ball) that are on the field.
fn marked(scene: &Scene) -> Vec<RobotState> {
    let mut list = super::guards::marked_opponents(scene);
    list.retain(|r| scene.field.contains(r.pos, 0.0));
    list
}
