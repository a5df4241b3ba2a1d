//! Penalties, the shootout's included. Ours: the kicker lines up behind the ball and, on
//! NORMAL_START, shoots at the widest open part of the goal; everyone else 1 m behind the
//! ball. Theirs: the goalkeeper on the goal line (its tactic knows), everyone else 1 m
//! behind the ball as their kicker sees it.

use super::support;
use super::Assignments;
use crate::playbook::roles::{Cost, Demand, Role};
use crate::playbook::scene::{face, Scene, CONTACT};
use crate::playbook::Memory;
use crate::tactic::Tactic;
use domain::{RobotState, Situation, Vec2};

/// The rules' distance behind the ball (m), and a margin.
const BEHIND: f64 = 1.0 + 0.25;
/// Robots waiting behind the ball stand this far apart (m).
const SPACING: f64 = 0.4;

pub fn run(scene: &Scene, memory: &mut Memory, field: &[RobotState], ours: bool) -> Assignments {
    let ball = scene.ball.pos;
    let kick = scene.situation == (Situation::Penalty { ours: true });
    let mut demands = Vec::new();
    if ours {
        demands.push(Demand::new(
            Role::Attacker,
            Cost::To(ball - Vec2::new(CONTACT + 0.15, 0.0)),
        ));
    }
    // Behind the ball: toward our goal for ours, toward theirs for theirs.
    let behind_x = if ours { ball.x - BEHIND } else { ball.x + BEHIND };
    let spots: Vec<Vec2> = (0..field.len())
        .map(|i| {
            let k = i as f64;
            let y = (if i % 2 == 0 { 1.0 } else { -1.0 }) * (0.5 + (k / 2.0).floor()) * SPACING;
            scene
                .field
                .outside_defense_areas(scene.field.clamp(Vec2::new(behind_x, y), 0.2), 0.2)
        })
        .collect();
    demands.extend(
        spots
            .iter()
            .enumerate()
            .map(|(i, &p)| Demand::new(Role::Formation(i as u8), Cost::To(p))),
    );
    let assigned = memory.roles.assign(scene, field, &demands);
    assigned
        .iter()
        .map(|&(id, role)| {
            let tactic = match role {
                Role::Attacker if kick => {
                    let shooter = scene.robot(id).copied().unwrap_or_default();
                    let target =
                        support::shot_chance(scene, &shooter, ball).map_or(scene.field.their_goal(), |(_, s)| s.target);
                    Tactic::Kicker {
                        target,
                        speed: scene.config.shot_speed,
                        chip: false,
                        not_before: 0.0,
                    }
                }
                Role::Attacker => {
                    let aim = scene.field.their_goal();
                    let direction = (aim - ball).try_normalize(1e-9).unwrap_or(Vec2::new(1.0, 0.0));
                    Tactic::Pose {
                        target: ball - direction * (CONTACT + 0.15),
                        orientation: face(ball, aim),
                    }
                }
                Role::Formation(i) => Tactic::Position {
                    target: spots[usize::from(i)],
                },
                _ => Tactic::Stop,
            };
            (id, role, tactic)
        })
        .collect()
}
