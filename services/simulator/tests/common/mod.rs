//! Helpers shared by the simulator's integration tests.
#![allow(dead_code)]

pub mod process;

use simulator::{Simulator, SimulatorSetup, TeamColor};
use stack_config::{Division, SimulatorConfig};

/// The physics step: tests step exactly this much to observe every step.
pub const STEP: f64 = 0.001;

/// Our team is blue (goal at -x); the scripted opponent, if any, plays yellow.
pub fn setup(scripted_opponent: bool, division: Division) -> SimulatorSetup {
    let config = SimulatorConfig {
        scripted_opponent,
        division,
        ..SimulatorConfig::default()
    };
    SimulatorSetup::new(config, TeamColor::Blue)
}

pub fn simulator(scripted_opponent: bool, division: Division, seed: u64) -> Simulator {
    Simulator::new(setup(scripted_opponent, division), seed)
}

/// A Division B game against the scripted opponent, the simulator configured by `configure`.
pub fn simulator_with(seed: u64, configure: impl FnOnce(&mut SimulatorConfig)) -> Simulator {
    let mut config = SimulatorConfig::default();
    configure(&mut config);
    Simulator::new(SimulatorSetup::new(config, TeamColor::Blue), seed)
}

/// Steps `seconds` in physics steps, calling `each` after every step.
pub fn run(sim: &mut Simulator, seconds: f64, mut each: impl FnMut(&mut Simulator)) {
    let steps = (seconds / STEP).round() as usize;
    for _ in 0..steps {
        sim.step(STEP);
        each(sim);
    }
}
