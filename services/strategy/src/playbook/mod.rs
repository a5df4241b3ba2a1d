//! The playbook policy: each frame the play for the game situation lists the roles it wants,
//! the roles go to robots by cost with hysteresis (`roles`), and each robot's tactic becomes
//! its plan. What must last from frame to frame (a pass under way, a placement, the pass
//! searches, who held which role) is the `Memory`.

pub mod roles;
pub mod scene;

use crate::evaluation::pass::PassSearch;
use crate::evaluation::tactics::TacticDetector;
use crate::evaluation::threats::{Block, ThreatSource};
use crate::play;
use crate::tactic::{self, PlacerStep, Tactic};
use crate::Debug;
use domain::calc_motion::MotionLimits;
use domain::debug::PassShown;
use domain::{Plan, RobotPlan, Situation, Vec2, World};
use roles::{Role, Roles};
use scene::Scene;
use stack_config::StrategyConfig;
use std::collections::BTreeMap;

/// A pass from its planning until the receiver has the ball (or it failed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassPlan {
    pub passer: u8,
    pub receiver: u8,
    pub target: Vec2,
    pub kick_speed: f64,
    pub chip: bool,
    /// Stack times from the schedule: the kick, the ball's and the receiver's arrival.
    pub kick_at: f64,
    pub ball_arrives: f64,
    pub receiver_arrives: f64,
    pub receiver_leaves: f64,
    pub value: f64,
    /// When it was planned, and when the kick was seen.
    pub planned_at: f64,
    pub kicked_at: Option<f64>,
}

/// Our ball placement in progress: for which referee command, by whom, how far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    pub command_counter: u32,
    pub step: PlacerStep,
}

/// What the playbook carries from one frame to the next.
#[derive(Debug, Clone, Default)]
pub struct Memory {
    pub roles: Roles,
    pub pass: Option<PassPlan>,
    /// One pass-location search per robot that may receive, seeded from the strategy's seed.
    pub searches: BTreeMap<u8, PassSearch>,
    pub placement: Option<Placement>,
    /// Where the ball was last seen (an unseen ball is taken to lie there).
    pub last_ball: Option<Vec2>,
    /// The kicker of our last set piece, which may not touch the ball again until another
    /// robot has (a double touch is a foul).
    pub barred: Option<u8>,
    /// Last frame's situation, and when (stack time) the current one began with which
    /// referee command.
    pub previous_situation: Situation,
    pub situation_began: (u32, f64),
    /// The direction our clearances go, kept from frame to frame.
    pub clear_aim: Option<Vec2>,
    /// Until when (stack time) open play defends: they had the ball.
    pub defending_until: f64,
    /// The attacker's aim at a shot or a punt, kept from frame to frame near the ball.
    pub attack_aim: Option<KeptAim>,
    /// Each opponent's tactic (seed 4.1), smoothed over frames.
    pub tactics: TacticDetector,
    /// Last frame's first-level threat, who guarded which opponent's shot or pass (robot,
    /// opponent, block), and the held task (seed 5.2).
    pub threat_source: ThreatSource,
    pub guarding: Vec<(u8, u8, Block)>,
    pub held_guard: Option<HeldGuard>,
    pub seed: u64,
}

impl Memory {
    /// The pass search of robot `id`, made on first use with a seed of its own.
    pub fn search(&mut self, id: u8) -> &mut PassSearch {
        let seed = self.seed;
        self.searches
            .entry(id)
            .or_insert_with(|| PassSearch::new(seed ^ (u64::from(id) + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15)))
    }
}

/// An attacker's kick kept from frame to frame: by whom, where to, how hard (a chip or not),
/// whether a shot, and when (stack time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeptAim {
    pub robot: u8,
    pub target: Vec2,
    pub speed: f64,
    pub chip: bool,
    pub shot: bool,
    pub at: f64,
}

/// The seed's held task: `robot` keeps blocking `opponent`'s shot after the ball was passed to
/// it, from `since` (stack time) until the primary defenders are in place.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldGuard {
    pub robot: u8,
    pub opponent: u8,
    /// The robot's marker slot when the task began.
    pub slot: u8,
    pub since: f64,
}

#[derive(Clone)]
pub struct Playbook {
    config: StrategyConfig,
    limits: MotionLimits,
    memory: Memory,
}

impl Playbook {
    pub fn new(config: &StrategyConfig, limits: MotionLimits, seed: u64) -> Playbook {
        Playbook {
            config: config.clone(),
            limits,
            memory: Memory {
                seed,
                ..Memory::default()
            },
        }
    }

    pub fn step(&mut self, world: &World, now: f64) -> (Plan, Debug) {
        let mut scene = Scene::new(world, &self.config, self.limits, self.memory.last_ball);
        scene.now = now;
        if let Some(b) = world.ball {
            self.memory.last_ball = Some(b.pos);
        }
        let mut debug = Debug::default();
        let assigned: Vec<(u8, Role, Tactic)> = if world.stale {
            scene
                .ours
                .iter()
                .map(|r| (r.id, Role::Formation(0), Tactic::Stop))
                .collect()
        } else {
            play::run(&scene, &mut self.memory, &mut debug)
        };
        let robots: Vec<RobotPlan> = assigned
            .iter()
            .filter_map(|(id, _, t)| scene.robot(*id).map(|r| tactic::plan(r, t, &scene)))
            .collect();
        debug.roles = assigned.iter().map(|&(id, role, _)| (id, role)).collect();
        debug.tactics = self.memory.tactics.update(world, now);
        debug.pass = self.memory.pass.map(|p| PassShown {
            passer: p.passer,
            receiver: p.receiver,
            target: p.target,
            kick_speed: p.kick_speed,
            chip: p.chip,
            value: p.value,
            kick_at: p.kick_at,
            ball_arrives: p.ball_arrives,
            receiver_leaves: p.receiver_leaves,
            receiver_arrives: p.receiver_arrives,
            kicked_at: p.kicked_at,
        });
        (
            Plan {
                time: world.time,
                robots,
            },
            debug,
        )
    }
}
