//! Service names and the iceoryx2 configuration of one stack.

use iceoryx2::config::Config;
use iceoryx2::prelude::{FileName, SemanticString};

/// The publish-subscribe services of the pipeline. Each has an event service of the same name
/// beside it, so consumers sleep in a WaitSet until their input arrives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Topic {
    /// One frame per camera packet (vision -> estimator).
    Camera,
    Geometry,
    GameState,
    /// The estimated world (estimator -> strategy, motion).
    World,
    /// Strategy's plan (strategy -> motion).
    Plan,
    /// What strategy decided besides the plan (strategy -> viewers).
    StrategyDebug,
    /// Velocity commands (motion -> radio).
    Commands,
    /// Robot feedback (radio -> estimator, strategy).
    Feedback,
    /// A stage's heartbeat and counters (stage -> supervisor).
    Status(StageId),
}

pub use crate::frames::StageId;

/// Samples a subscriber may hold before the oldest is overwritten: cameras arrive in bursts of
/// up to eight packets per capture instant; for every other topic the newest frame wins.
pub const TOPIC_CAPACITY: usize = 16;

impl Topic {
    pub fn service_name(self) -> String {
        match self {
            Topic::Camera => "ssl/camera".into(),
            Topic::Geometry => "ssl/geometry".into(),
            Topic::GameState => "ssl/game_state".into(),
            Topic::World => "ssl/world".into(),
            Topic::Plan => "ssl/plan".into(),
            Topic::StrategyDebug => "ssl/strategy_debug".into(),
            Topic::Commands => "ssl/commands".into(),
            Topic::Feedback => "ssl/feedback".into(),
            Topic::Status(stage) => format!("ssl/status/{}", stage.name()),
        }
    }

    /// How many samples a subscriber buffers. Camera frames queue (several cameras per capture
    /// instant); every other topic is "latest wins".
    pub fn subscriber_buffer(self) -> usize {
        match self {
            Topic::Camera => TOPIC_CAPACITY,
            _ => 2,
        }
    }
}

/// The iceoryx2 configuration every process of the stack uses: defaults with the stack's own
/// prefix, so two stacks (or parallel tests) never share services or shared-memory files.
pub fn ipc_config(prefix: &str) -> Result<Config, InvalidPrefix> {
    let mut config = Config::default();
    config.global.prefix = FileName::new(prefix.as_bytes()).map_err(|_| InvalidPrefix(prefix.to_string()))?;
    Ok(config)
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{0}` is not a valid iceoryx2 prefix (a file name of letters, digits, '_' and '-')")]
pub struct InvalidPrefix(pub String);
