//! The built-in simulator of the stack: an SSL field with two teams of omnidirectional robots,
//! a ball that slides, rolls and flies, cameras that see it like SSL-Vision, an automatic game
//! controller (halves, placements, penalties, fouls and cards), and a scripted opponent team.
//!
//! The library is a lockstep simulator: [`Simulator::new`] builds a game for a seed,
//! [`Simulator::step`] advances it by the time the caller chooses, and the caller feeds commands
//! in ([`Simulator::apply_robot_control`], [`Simulator::apply_simulator_command`]) and takes
//! packets out ([`Simulator::camera_packets`], [`Simulator::referee_packet`]). It never reads a
//! clock or a global random source, so a seed and a sequence of calls give identical packets.
//! The `simulator` binary runs it over UDP ([`net`]): in real time, or in lockstep with the
//! commands of our team (`simulator.lockstep`).

pub mod cameras;
pub mod field;
pub mod net;
pub mod occlusion;
pub mod opponent;
pub mod physics;
/// The process adapter: iceoryx2, sockets and the stage loop around this library's logic.
pub mod process;
pub mod referee;
mod simulator;
pub mod wire;

pub use opponent::Tactic;
pub use physics::{ActuatorCommand, Ball, BallMotion, BallTouch, MotionRequest, Robot, TouchKind};
pub use referee::{Foul, FoulKind, GameEvent, OperatorRequest, Stage, TeamRecord};
pub use simulator::{Simulator, SimulatorSetup};
pub use stack_config::TeamColor;
