//! Scenarios: one situation played again and again instead of a whole game, each trial from
//! its own seed (where the ball lies), so that a change to one part of a strategy is measured
//! where it acts. Blue is the side under test, defending the goal at negative x.

use domain::random::SplitMix64;
use domain::Vec2;
use simulator::{OperatorRequest, Simulator, TeamColor};

/// A situation to play from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scenario {
    /// Blue's direct free kick in yellow's half.
    OurFreeKick,
    /// Yellow's direct free kick in blue's half.
    TheirFreeKick,
    /// Yellow's robot with the ball in blue's half, play on (FORCE_START).
    TheirAttack,
    /// Yellow's robot with the ball at the halfway line, out of its shooting range: its
    /// attack goes through a pass forward, play on (FORCE_START).
    TheirPassingAttack,
    /// The ball at rest in blue's defense area, play on: blue's keeper must clear it.
    BallInOurArea,
}

/// Seed stream of the scenario's spots, apart from the game's other draws.
const SPOT_STREAM: u64 = 0x5ce7_a210_0000_0001;

impl Scenario {
    pub const ALL: [Scenario; 5] = [
        Scenario::OurFreeKick,
        Scenario::TheirFreeKick,
        Scenario::TheirAttack,
        Scenario::TheirPassingAttack,
        Scenario::BallInOurArea,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Scenario::OurFreeKick => "our-free-kick",
            Scenario::TheirFreeKick => "their-free-kick",
            Scenario::TheirAttack => "their-attack",
            Scenario::TheirPassingAttack => "their-passing-attack",
            Scenario::BallInOurArea => "ball-in-our-area",
        }
    }

    pub fn from_name(name: &str) -> Option<Scenario> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The team the situation favours: its goal within the trial is the scenario's goal.
    pub fn attacker(self) -> TeamColor {
        match self {
            Scenario::OurFreeKick | Scenario::BallInOurArea => TeamColor::Blue,
            Scenario::TheirFreeKick | Scenario::TheirAttack | Scenario::TheirPassingAttack => TeamColor::Yellow,
        }
    }

    /// Where the ball lies for the trial of `seed`: 1.5-3 m into the defending team's half
    /// (for the passing attack 0-1 m short of it: beyond the scripted team's 4.5 m shooting
    /// range in Division B), anywhere across but 0.3 m off the touch lines.
    pub fn spot(self, seed: u64, half_width: f64) -> Vec2 {
        let mut draws = SplitMix64::new(seed ^ SPOT_STREAM);
        let depth = match self {
            Scenario::TheirPassingAttack => draws.uniform(-1.0, 0.0),
            _ => draws.uniform(1.5, 3.0),
        };
        let y = draws.uniform(-(half_width - 0.3), half_width - 0.3);
        match self.attacker() {
            // Blue attacks +x.
            TeamColor::Blue => Vec2::new(depth, y),
            TeamColor::Yellow => Vec2::new(-depth, y),
        }
    }

    /// Where the ball lies in blue's defense area for the trial of `seed`: anywhere in it but
    /// 0.1 m off its edges and the goal line.
    pub fn area_spot(seed: u64, field: &domain::Field) -> Vec2 {
        let mut draws = SplitMix64::new(seed ^ SPOT_STREAM);
        let goal_line = -field.length / 2.0;
        let x = draws.uniform(goal_line + 0.1, goal_line + field.defense_depth - 0.1);
        let y = draws.uniform(-(field.defense_width / 2.0 - 0.1), field.defense_width / 2.0 - 0.1);
        Vec2::new(x, y)
    }

    /// Sets the situation up at the start of a game.
    pub fn prepare(self, sim: &mut Simulator, seed: u64) {
        let spot = match self {
            Scenario::BallInOurArea => Self::area_spot(seed, sim.field()),
            _ => self.spot(seed, sim.field().half_width()),
        };
        sim.teleport_ball(spot, Vec2::zeros());
        match self {
            Scenario::OurFreeKick => sim.operator_request(OperatorRequest::FreeKick(TeamColor::Blue)),
            Scenario::TheirFreeKick => sim.operator_request(OperatorRequest::FreeKick(TeamColor::Yellow)),
            Scenario::BallInOurArea => sim.operator_request(OperatorRequest::ForceStart),
            Scenario::TheirAttack | Scenario::TheirPassingAttack => {
                // A yellow robot just behind the ball, facing blue's goal.
                let behind = spot + Vec2::new(0.12, 0.0);
                sim.teleport_robot(TeamColor::Yellow, 2, behind, std::f64::consts::PI);
                sim.operator_request(OperatorRequest::ForceStart);
            }
        }
    }
}
