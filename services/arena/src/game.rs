//! One game in process: the simulator stepped 1 ms at a time, its camera and referee packets
//! handed to each team's stack as bytes, each stack's radio packet applied as the simulator's
//! robot control, and the truth watched for events. Two halves with the break between them
//! (the teams change sides), as the built-in referee plays them. Deterministic: the same setup
//! gives the same event log, byte for byte.

use crate::events::{Event, Observer, TeamStats};
use crate::scenario::Scenario;
use crate::stack::TeamStack;
use prost::Message;
use proto::sim::RobotControl;
use simulator::{Simulator, SimulatorSetup, Stage, TeamColor};
use stack_config::{Personality, SimulatorConfig, StackConfig};

/// The physics step the runner observes at (s).
const STEP_S: f64 = 0.001;

/// Who plays a side.
#[derive(Debug, Clone)]
pub enum Side {
    /// Our stack with this configuration (its team colour and goal side are set by the game).
    Stack(Box<StackConfig>),
    /// The built-in simulator's scripted opponent, defending the way the personality says.
    Scripted(Personality),
}

/// A game to play.
#[derive(Debug, Clone)]
pub struct GameSetup {
    pub seed: u64,
    /// Playing time (s): two halves of half of it, the break (`simulator.referee.halftime_s`)
    /// between them.
    pub duration_s: f64,
    /// The simulator (its preset, field, robots); its seed and opponent are the game's.
    pub simulator: SimulatorConfig,
    /// Blue defends the goal at negative x.
    pub blue: Side,
    pub yellow: Side,
    /// Play one situation for `duration_s` (no halves) instead of a match.
    pub scenario: Option<Scenario>,
}

/// What a game gave.
#[derive(Debug, Clone)]
pub struct GameRecord {
    pub events: Vec<Event>,
    /// The event log, one line per event.
    pub log: String,
    pub blue: TeamStats,
    pub yellow: TeamStats,
    pub simulated_s: f64,
    /// Worlds each stack published (its estimator's), by colour.
    pub worlds: Vec<(TeamColor, u64)>,
}

#[derive(Debug, thiserror::Error)]
pub enum GameError {
    #[error("a game needs our stack on at least one side")]
    NoStack,
}

/// Plays the game.
pub fn play(setup: &GameSetup) -> Result<GameRecord, GameError> {
    play_watching(setup, |_| {})
}

/// Plays the game, showing `watch` the simulator after every step (to look closer at a game,
/// or to measure what the events do not).
pub fn play_watching(setup: &GameSetup, mut watch: impl FnMut(&Simulator)) -> Result<GameRecord, GameError> {
    play_observing(setup, |sim, _| watch(sim))
}

/// Plays the game, showing `watch` the simulator and the stacks (their worlds and strategy's
/// decisions) after every step.
pub fn play_observing(
    setup: &GameSetup,
    mut watch: impl FnMut(&Simulator, &[TeamStack]),
) -> Result<GameRecord, GameError> {
    let (mut stacks, our_team, scripted) = match (&setup.blue, &setup.yellow) {
        (Side::Stack(b), Side::Stack(y)) => (
            vec![
                stack(b, TeamColor::Blue, setup.seed),
                stack(y, TeamColor::Yellow, setup.seed),
            ],
            TeamColor::Blue,
            None,
        ),
        (Side::Stack(b), Side::Scripted(p)) => (vec![stack(b, TeamColor::Blue, setup.seed)], TeamColor::Blue, Some(*p)),
        (Side::Scripted(p), Side::Stack(y)) => (
            vec![stack(y, TeamColor::Yellow, setup.seed)],
            TeamColor::Yellow,
            Some(*p),
        ),
        (Side::Scripted(_), Side::Scripted(_)) => return Err(GameError::NoStack),
    };
    let mut config = SimulatorConfig {
        scripted_opponent: scripted.is_some(),
        opponent: scripted.unwrap_or_default(),
        seed: setup.seed,
        ..setup.simulator.clone()
    };
    config.referee.half_duration_s = match setup.scenario {
        // A trial ends before any half would.
        Some(_) => setup.duration_s + 1.0,
        None => setup.duration_s / 2.0,
    };
    let mut sim_setup = SimulatorSetup::new(config, our_team);
    // Blue defends negative x whichever side is ours.
    sim_setup.our_goal_on_negative_x = our_team == TeamColor::Blue;
    let mut sim = Simulator::new(sim_setup, setup.seed);
    if let Some(scenario) = setup.scenario {
        scenario.prepare(&mut sim, setup.seed);
    }
    let mut observer = Observer::new(&sim);
    let over = |sim: &Simulator| match setup.scenario {
        Some(_) => sim.time() >= setup.duration_s,
        None => sim.stage() == Stage::PostGame,
    };
    while !over(&sim) {
        sim.step(STEP_S);
        observer.observe(&sim);
        watch(&sim, &stacks);
        let now = sim.time();
        let mut radio = Vec::new();
        for packet in sim.camera_packets() {
            let bytes = packet.encode_to_vec();
            for s in &mut stacks {
                radio.extend(s.on_camera(&bytes, now).map(|p| (s.color, p)));
            }
        }
        if let Some(referee) = sim.referee_packet() {
            let bytes = referee.encode_to_vec();
            for s in &mut stacks {
                s.on_referee(&bytes);
            }
        }
        for s in &mut stacks {
            radio.extend(s.poll(now).map(|p| (s.color, p)));
        }
        for (team, bytes) in radio {
            if let Ok(control) = RobotControl::decode(bytes.as_slice()) {
                sim.apply_robot_control(team, &control);
            }
        }
    }
    observer.finish(sim.time());
    Ok(GameRecord {
        events: observer.events().to_vec(),
        log: observer.log(),
        blue: observer.blue,
        yellow: observer.yellow,
        simulated_s: sim.time(),
        worlds: stacks.iter().map(|s| (s.color, s.worlds)).collect(),
    })
}

/// The stack of `config` playing `color` (blue defends negative x), motion seeded by the game.
fn stack(config: &StackConfig, color: TeamColor, seed: u64) -> TeamStack {
    let mut config = config.clone();
    config.stack.team_color = color;
    config.stack.our_goal_on_negative_x = color == TeamColor::Blue;
    TeamStack::new(&config, color, seed ^ u64::from(color == TeamColor::Yellow))
}
