//! What strategy decided besides the plan, as plain data for a viewer: each robot's role, the
//! pass under way with its schedule (seed 3.2), the pass locations sampled and their values
//! (the seed's figure 2), the attacker's shot and its open angle (figure 3).

use crate::Vec2;

/// A place in a play. The numbered ones are slots of one kind (defender 0, defender 1, ...).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Role {
    Goalkeeper,
    Attacker,
    Receiver,
    Placer,
    Defender(u8),
    Wall(u8),
    Marker(u8),
    Supporter(u8),
    Formation(u8),
    Off(u8),
}

/// A pass from its planning until the receiver has the ball; times on the stack clock (s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PassShown {
    pub passer: u8,
    pub receiver: u8,
    pub target: Vec2,
    pub kick_speed: f64,
    pub chip: bool,
    /// The pass location's value (seed 3.1).
    pub value: f64,
    pub kick_at: f64,
    pub ball_arrives: f64,
    pub receiver_leaves: f64,
    pub receiver_arrives: f64,
    /// When the kick was seen, if it was.
    pub kicked_at: Option<f64>,
}

/// A shot: where it aims from where.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ShotShown {
    pub from: Vec2,
    pub target: Vec2,
    /// The widest open interval's angle at `from`, and all open intervals' together (rad).
    pub open_angle: f64,
    pub total_open_angle: f64,
    /// The chance of scoring the shooter was given.
    pub chance: f64,
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct StrategyDebug {
    pub roles: Vec<(u8, Role)>,
    pub pass: Option<PassShown>,
    /// Pass locations sampled this frame and their values.
    pub pass_samples: Vec<(Vec2, f64)>,
    pub shot: Option<ShotShown>,
}
