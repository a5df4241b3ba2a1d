//! What strategy decided besides the plan, as plain data for a viewer: each robot's role, the
//! pass under way with its schedule (seed 3.2), the pass locations sampled and their values
//! (the seed's figure 2), the attacker's shot and its open angle (figure 3), each opponent's
//! detected tactic with the odds of each (figure 5).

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

/// A tactic an opponent may be running.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OpponentTactic {
    Goalkeeper,
    PrimaryDefense,
    /// Following our robot with this id.
    Mark(u8),
    Wall,
}

impl OpponentTactic {
    /// Goalkeeper and primary defense follow the ball; mark and wall follow our robots.
    pub fn follows_ball(self) -> bool {
        matches!(self, OpponentTactic::Goalkeeper | OpponentTactic::PrimaryDefense)
    }
}

/// How well each tactic explains one opponent's place: goalkeeper, primary defense, mark (and
/// of which of our robots), wall; each in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TacticOdds {
    pub goalkeeper: f64,
    pub primary_defense: f64,
    pub mark: f64,
    pub marked: Option<u8>,
    pub wall: f64,
}

impl TacticOdds {
    /// The tactic with the highest probability, if it clears `threshold`.
    pub fn detected(&self, threshold: f64) -> Option<OpponentTactic> {
        let candidates = [
            (self.goalkeeper, Some(OpponentTactic::Goalkeeper)),
            (self.primary_defense, Some(OpponentTactic::PrimaryDefense)),
            (self.mark, self.marked.map(OpponentTactic::Mark)),
            (self.wall, Some(OpponentTactic::Wall)),
        ];
        candidates
            .into_iter()
            .filter(|(p, tactic)| *p > threshold && tactic.is_some())
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .and_then(|(_, tactic)| tactic)
    }

    /// Each tactic's better odds of the two (the mark's with its robot).
    pub fn max(&self, other: &TacticOdds) -> TacticOdds {
        let (mark, marked) = if other.mark > self.mark {
            (other.mark, other.marked)
        } else {
            (self.mark, self.marked)
        };
        TacticOdds {
            goalkeeper: self.goalkeeper.max(other.goalkeeper),
            primary_defense: self.primary_defense.max(other.primary_defense),
            mark,
            marked,
            wall: self.wall.max(other.wall),
        }
    }

    /// These odds moved toward `new` by `weight` (0: unchanged, 1: `new`); the marked robot is
    /// the new one.
    pub fn blend(&self, new: &TacticOdds, weight: f64) -> TacticOdds {
        let mix = |old: f64, new: f64| old + (new - old) * weight;
        TacticOdds {
            goalkeeper: mix(self.goalkeeper, new.goalkeeper),
            primary_defense: mix(self.primary_defense, new.primary_defense),
            mark: mix(self.mark, new.mark),
            marked: new.marked,
            wall: mix(self.wall, new.wall),
        }
    }
}

/// One opponent's odds for each tactic and the tactic detected (the seed's figure 5 as data).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TacticShown {
    pub id: u8,
    pub odds: TacticOdds,
    pub detected: Option<OpponentTactic>,
}

/// What a second-level guard blocks (seed 5.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Block {
    /// The opponent's shot: on its line to our goal.
    Shot,
    /// The pass to it: halfway along its way from the first-level threat.
    Pass,
}

/// One secondary defender's spot: the opponent and what of it it blocks (none with the
/// ball-line defense's markers), the robot of ours sent there, whether as the held task.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuardShown {
    pub pos: Vec2,
    pub guarded: Option<(u8, Block)>,
    pub robot: Option<u8>,
    pub held: bool,
}

/// The open-play defense (the seed's figure 6 as data): the first-level threat, the
/// opponent it is when a pass is imminent, and the secondary defenders' spots, best first.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DefenseShown {
    pub threat: Vec2,
    pub receiver: Option<u8>,
    pub guards: Vec<GuardShown>,
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct StrategyDebug {
    pub roles: Vec<(u8, Role)>,
    pub pass: Option<PassShown>,
    /// Pass locations sampled this frame and their values.
    pub pass_samples: Vec<(Vec2, f64)>,
    pub shot: Option<ShotShown>,
    /// Every opponent's tactic odds and detection (seed 4.1).
    pub tactics: Vec<TacticShown>,
    /// The threats and who guards them, in open play (seed 5).
    pub defense: Option<DefenseShown>,
}
