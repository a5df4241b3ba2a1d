//! The arena: games played in one process, deterministically, and what happened in them.
//!
//! - `stack`: one team's stack (vision decoding, estimator, strategy, motion, radio encoding),
//!   the stages' own library code stepped in lockstep instead of woken by iceoryx2.
//! - `game`: the built-in simulator and one or two stacks (or the scripted opponent), stepped
//!   1 ms at a time; the same seed gives the same event log, byte for byte.
//! - `scenario`: one situation (our free kick, theirs, their attack) set up for trials.
//! - `cover`: how much of blue's goal the attack sees open while yellow has the ball.
//! - `events`: touches, kicks (passes, shots, clearances), how passes ended, goals, balls out,
//!   collisions and the referee's commands, all read from the simulator's truth.

pub mod cover;
pub mod detection;
pub mod events;
pub mod game;
pub mod scenario;
pub mod stack;

pub use cover::{cover_while_attacked, uncovered_share};
pub use detection::{tactic_agreement, Agreement};
pub use events::{Event, KickKind, Observer, PassEnd, SetPieceEnd, SetPieceKind, TeamStats};
pub use game::{play, play_observing, play_watching, GameError, GameRecord, GameSetup, Side};
pub use scenario::Scenario;
pub use stack::TeamStack;
