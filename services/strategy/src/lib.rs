//! Strategy: `Strategy::step(&mut self, &World, now) -> (Plan, Debug)`. Reads the game state
//! and the world, and says what each robot does. Pure and seeded: no I/O, no clock (time is
//! passed in), the same worlds and seed give the same plans.
//!
//! Two policies (`[strategy] policy`): `playbook` (`playbook/`: plays in `play/` assign the
//! tactics of `tactic/` to robots by role, weighing their choices with `evaluation/`), and
//! `baseline`, the first stateless strategy, kept as the yardstick.

pub mod baseline;
pub mod evaluation;
pub mod play;
pub mod playbook;
/// The process adapter: iceoryx2, sockets and the stage loop around this library's logic.
pub mod process;
pub mod tactic;
#[cfg(test)]
mod test_world;

use domain::calc_motion::MotionLimits;
use domain::{Plan, World};
use playbook::Playbook;
use stack_config::{MotionConfig, Policy, StackConfig, StrategyConfig};

pub use baseline::plan;

/// What strategy decided besides the plan, for a viewer (the seed's figures as data).
pub use domain::debug::StrategyDebug as Debug;

/// A team's mind from one world to the next.
#[derive(Clone)]
pub enum Strategy {
    Baseline(StrategyConfig),
    Playbook(Box<Playbook>),
}

impl Strategy {
    /// The configured policy, with our robots' limits and the seed of its random searches.
    pub fn new(config: &StrategyConfig, limits: MotionLimits, seed: u64) -> Strategy {
        match config.policy {
            Policy::Baseline => Strategy::Baseline(config.clone()),
            Policy::Playbook => Strategy::Playbook(Box::new(Playbook::new(config, limits, seed))),
        }
    }

    /// The strategy of a stack's configuration (its motion limits are our robots').
    pub fn for_stack(config: &StackConfig, seed: u64) -> Strategy {
        Strategy::new(&config.strategy, limits(&config.motion), seed)
    }

    /// The plan for `world`, made at stack time `now`.
    pub fn step(&mut self, world: &World, now: f64) -> (Plan, Debug) {
        match self {
            Strategy::Baseline(config) => (baseline::plan(world, config), Debug::default()),
            Strategy::Playbook(playbook) => playbook.step(world, now),
        }
    }
}

/// Our robots' limits as motion drives them.
pub fn limits(config: &MotionConfig) -> MotionLimits {
    MotionLimits {
        max_speed: config.max_speed,
        max_accel: config.max_accel,
        max_angular_speed: config.max_angular_speed,
        max_angular_accel: config.max_angular_accel,
    }
}
