//! Our ball placement: the robot soonest at the ball carries it to the designated spot, lets
//! it go and backs off; the others take their STOP positions, kept off the ball's way.

use super::stop;
use super::Assignments;
use crate::playbook::roles::{Cost, Demand, Role};
use crate::playbook::scene::Scene;
use crate::playbook::{Memory, Placement};
use crate::tactic::{PlacerStep, Tactic};
use domain::geometry::closest_point_on_segment;
use domain::RobotState;

/// The others keep this far (m) from the ball's way to the spot.
const KEEP_OFF: f64 = 0.7;

pub fn run(scene: &Scene, memory: &mut Memory, field: &[RobotState]) -> Assignments {
    let Some(spot) = scene.world.game.designated_position else {
        return stop::run(scene, memory, field);
    };
    let counter = scene.world.game.command_counter;
    let step = match memory.placement {
        Some(p) if p.command_counter == counter => p.step.next(scene.ball.pos, scene.ball_speed(), spot),
        _ => PlacerStep::default(),
    };
    memory.placement = Some(Placement {
        command_counter: counter,
        step,
    });
    let placer = memory
        .roles
        .assign(scene, field, &[Demand::new(Role::Placer, Cost::Ball)])
        .first()
        .map(|(id, _)| *id);
    let others: Vec<RobotState> = field.iter().filter(|r| Some(r.id) != placer).copied().collect();
    let mut out: Assignments = placer
        .map(|id| (id, Role::Placer, Tactic::BallPlacer { spot, step }))
        .into_iter()
        .collect();
    let ball = scene.ball.pos;
    for (id, role, tactic) in stop::run(scene, memory, &others) {
        let tactic = match tactic {
            Tactic::Position { target } => {
                let near = closest_point_on_segment(target, ball, spot);
                let away = (target - near)
                    .try_normalize(1e-9)
                    .unwrap_or(domain::Vec2::new(-1.0, 0.0));
                let target = if (target - near).norm() < KEEP_OFF {
                    scene.field.clamp(near + away * KEEP_OFF, 0.2)
                } else {
                    target
                };
                Tactic::Position { target }
            }
            t => t,
        };
        out.push((id, role, tactic));
    }
    out
}
