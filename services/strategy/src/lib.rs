//! Strategy: `Strategy::step(&mut self, &World, now) -> (Plan, Debug)`. Reads the game state
//! and the world, and says what each robot does. Pure and seeded: no I/O, no clock (time is
//! passed in), the same worlds give the same plans.
//!
//! Two policies (`[strategy] policy`): `baseline`, the first stateless strategy, kept as the
//! yardstick; `playbook`, plays that assign tactics to robots for each game situation.

pub mod baseline;
pub mod evaluation;
/// The process adapter: iceoryx2, sockets and the stage loop around this library's logic.
pub mod process;

use domain::{Plan, World};
use stack_config::StrategyConfig;

pub use baseline::plan;

/// What strategy decided besides the plan, for a viewer (the seed's figures as data).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Debug {}

/// A team's mind from one world to the next.
pub struct Strategy {
    config: StrategyConfig,
}

impl Strategy {
    pub fn new(config: &StrategyConfig, _seed: u64) -> Strategy {
        Strategy { config: config.clone() }
    }

    /// The plan for `world`, made at stack time `now`.
    pub fn step(&mut self, world: &World, _now: f64) -> (Plan, Debug) {
        (baseline::plan(world, &self.config), Debug::default())
    }
}
