//! Support: each supporter's pass-location search (seed 3.1), run from where the attacker
//! will have the ball, so that supporters stand where a pass would be worth most and the
//! attacker can pick the best of them; and the attacker's own chance of scoring.

use crate::evaluation::pass::{goal_chance, PassParams, PassScene, SearchParams};
use crate::evaluation::shot::Shot;
use crate::playbook::scene::Scene;
use crate::playbook::Memory;
use domain::{RobotState, Vec2};
use stack_config::PassValue as ValueMode;

/// A supporter's best pass location this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    pub receiver: u8,
    pub target: Vec2,
    pub value: f64,
}

#[derive(Debug, Clone, Default)]
pub struct Support {
    candidates: Vec<Candidate>,
    /// Every sampled location and its value (the seed's figure 2, for the debug frame).
    pub samples: Vec<(Vec2, f64)>,
}

impl Support {
    pub fn target_of(&self, id: u8) -> Option<Vec2> {
        self.candidates.iter().find(|c| c.receiver == id).map(|c| c.target)
    }

    pub fn best(&self) -> Option<Candidate> {
        self.candidates
            .iter()
            .copied()
            .max_by(|a, b| a.value.total_cmp(&b.value))
    }

    /// Best first.
    pub fn ranked(&self) -> Vec<Candidate> {
        let mut list = self.candidates.clone();
        list.sort_by(|a, b| b.value.total_cmp(&a.value));
        list
    }
}

/// The pass parameters for the configured value mode.
pub fn params(scene: &Scene) -> PassParams {
    PassParams {
        c1_only: scene.config.pass_value == ValueMode::C1Only,
        // The attacker's passes arrive at 1-3 m/s; valued at the middle of that.
        receive_speed: 2.0,
        ..PassParams::default()
    }
}

/// Runs the searches of `supporters` for a pass from `origin` by `passer`.
pub fn search(scene: &Scene, memory: &mut Memory, supporters: &[u8], passer: Option<u8>, origin: Vec2) -> Support {
    let params = params(scene);
    let settings = SearchParams::default();
    let mut support = Support::default();
    for &id in supporters {
        let Some(receiver) = scene.robot(id).copied() else {
            continue;
        };
        // Teammates for c5: the others where they are, and the supporters already placed
        // where they are going (so two supporters do not pick one spot).
        let mut teammates: Vec<RobotState> = scene
            .ours
            .iter()
            .filter(|r| r.id != id && Some(r.id) != passer)
            .copied()
            .collect();
        teammates.extend(support.candidates.iter().map(|c| RobotState {
            id: c.receiver,
            pos: c.target,
            ..RobotState::default()
        }));
        let pass_scene = pass_scene(scene, origin, (&receiver, &teammates), &params);
        let search = memory.search(id);
        if let Some((target, value)) = search.step(&pass_scene, &settings) {
            support.samples.extend_from_slice(search.samples());
            support.candidates.push(Candidate {
                receiver: id,
                target,
                value: value.value,
            });
        }
    }
    support
}

/// The chance (0..1) that `shooter` scores from `from` with a shot now, and the shot: the
/// seed's P(goal | receive, x) with every other robot in the way.
pub fn shot_chance(scene: &Scene, shooter: &RobotState, from: Vec2) -> Option<(f64, Shot)> {
    let params = params(scene);
    let teammates: Vec<RobotState> = scene.ours.iter().filter(|r| r.id != shooter.id).copied().collect();
    let at = RobotState { pos: from, ..*shooter };
    goal_chance(&pass_scene(scene, from, (&at, &teammates), &params), from)
}

/// The evaluation's view of a pass from `origin` to `receiver` among `teammates`
/// (opponents and limits from the scene; theirs are taken to be ours).
fn pass_scene<'a>(
    scene: &'a Scene,
    origin: Vec2,
    (receiver, teammates): (&'a RobotState, &'a [RobotState]),
    params: &'a PassParams,
) -> PassScene<'a> {
    PassScene {
        ball: origin,
        receiver,
        teammates,
        opponents: scene.theirs(),
        their_keeper: Some(scene.world.game.their_goalkeeper),
        field: scene.field,
        ball_model: &scene.world.ball_model,
        our_limits: &scene.limits,
        their_limits: &scene.limits,
        params,
    }
}
