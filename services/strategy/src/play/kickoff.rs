//! Kickoffs. Every robot in our half, outside the centre circle; at ours one robot at the
//! ball, which on NORMAL_START passes to the supporter with the most room (a pass the
//! attack play then follows: the receiver takes it).

use super::Assignments;
use crate::playbook::roles::{Cost, Demand, Role};
use crate::playbook::scene::{Scene, CONTACT};
use crate::playbook::{Memory, PassPlan};
use crate::tactic::Tactic;
use domain::{RobotState, Situation, Vec2};

/// Formation spots (x, y) in our half as fractions of the half-length and half-width, in the
/// order they are filled: two defenders before the goal, two supporters wide for the pass,
/// then the rest.
const SPOTS: [(f64, f64); 11] = [
    (-0.55, 0.15),
    (-0.55, -0.15),
    (-0.2, 0.55),
    (-0.2, -0.55),
    (-0.4, 0.0),
    (-0.35, 0.8),
    (-0.35, -0.8),
    (-0.7, 0.45),
    (-0.7, -0.45),
    (-0.15, 0.25),
    (-0.85, 0.0),
];
/// The kickoff pass arrives this fast (m/s).
/// (At 1.5 m/s, 21 % of our passes were completed in 20 arena games; at 3.0 m/s, 67 %.)
const PASS_ARRIVAL: f64 = 3.0;

pub fn run(scene: &Scene, memory: &mut Memory, field: &[RobotState], ours: bool) -> Assignments {
    let take = scene.situation == (Situation::Kickoff { ours: true });
    let mut demands = Vec::new();
    if ours {
        demands.push(Demand::new(Role::Attacker, Cost::To(kick_spot())));
    }
    let spots: Vec<Vec2> = SPOTS.iter().map(|&(x, y)| spot(scene, x, y)).collect();
    demands.extend(
        spots
            .iter()
            .enumerate()
            .map(|(i, &p)| Demand::new(Role::Formation(i as u8), Cost::To(p))),
    );
    let assigned = memory.roles.assign(scene, field, &demands);
    let wide: Vec<RobotState> = assigned
        .iter()
        .filter(|(_, r)| matches!(r, Role::Formation(2) | Role::Formation(3)))
        .filter_map(|(id, _)| scene.robot(*id).copied())
        .collect();
    // The one with the most room, kept once chosen (a kicker going round the ball for one
    // and then the other never kicks).
    let chosen = memory
        .pass
        .and_then(|p| wide.iter().find(|r| r.id == p.receiver).copied());
    let receiver = take
        .then(|| {
            chosen.or_else(|| {
                wide.iter()
                    .max_by(|a, b| room(scene, a).total_cmp(&room(scene, b)))
                    .copied()
            })
        })
        .flatten();
    assigned
        .iter()
        .map(|&(id, role)| {
            let tactic = match role {
                Role::Attacker if take => match receiver {
                    Some(r) => kickoff_pass(scene, memory, id, &r),
                    None => Tactic::Kicker {
                        target: scene.field.their_goal(),
                        speed: 3.0,
                        chip: false,
                        not_before: 0.0,
                    },
                },
                Role::Attacker => Tactic::Pose {
                    target: kick_spot(),
                    orientation: 0.0,
                },
                Role::Formation(i) if receiver.is_some_and(|r| r.id == id) => Tactic::Receiver {
                    target: spots[usize::from(i)],
                    arrival_time: 0.0,
                },
                Role::Formation(i) => Tactic::Position {
                    target: spots[usize::from(i)],
                },
                _ => Tactic::Stop,
            };
            (id, role, tactic)
        })
        .collect()
}

/// Behind the ball at the centre, facing their goal.
fn kick_spot() -> Vec2 {
    Vec2::new(-(CONTACT + 0.12), 0.0)
}

fn spot(scene: &Scene, x: f64, y: f64) -> Vec2 {
    let f = scene.field;
    let mut p = Vec2::new(x * f.length / 2.0, y * f.width / 2.0);
    // Outside the centre circle with a margin.
    let keep = f.center_circle_radius + 0.25;
    if p.norm() < keep {
        p = p.try_normalize(1e-9).unwrap_or(Vec2::new(-1.0, 0.0)) * keep;
    }
    p.x = p.x.min(-0.2);
    f.outside_defense_areas(p, 0.2)
}

/// The distance from `r` to their nearest robot.
fn room(scene: &Scene, r: &RobotState) -> f64 {
    scene
        .theirs()
        .iter()
        .map(|o| (o.pos - r.pos).norm())
        .fold(f64::INFINITY, f64::min)
}

fn kickoff_pass(scene: &Scene, memory: &mut Memory, passer: u8, receiver: &RobotState) -> Tactic {
    let ball = scene.ball.pos;
    let distance = (receiver.pos - ball).norm();
    let model = scene.world.ball_model;
    let speed = model.kick_speed_for(distance, PASS_ARRIVAL).min(5.0);
    let travel = model.kicked(speed).time_to_distance(distance).unwrap_or(2.0);
    if memory.pass.is_none_or(|p| p.receiver != receiver.id) {
        memory.pass = Some(PassPlan {
            passer,
            receiver: receiver.id,
            target: receiver.pos,
            kick_speed: speed,
            chip: false,
            kick_at: scene.now,
            ball_arrives: scene.now + travel + 0.5,
            receiver_arrives: scene.now,
            receiver_leaves: scene.now,
            value: 0.0,
            planned_at: scene.now,
            kicked_at: None,
        });
    }
    let target = memory.pass.map_or(receiver.pos, |p| p.target);
    Tactic::Kicker {
        target,
        speed,
        chip: false,
        not_before: 0.0,
    }
}
