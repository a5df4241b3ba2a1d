//! `[simulator.referee]`: the built-in game controller's rules (times, limits, who places the
//! ball). The defaults are the SSL rules' except where a practice run would wait for minutes.

use crate::{positive, Violation};
use serde::Deserialize;

/// Who brings the ball to a free kick's spot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BallPlacement {
    /// The team that must place is asked (BALL_PLACEMENT), then the other one, and only when
    /// both fail the ball is put there (the game controller's automatic placement).
    #[default]
    Teams,
    /// The ball is put on the spot at once, as a human referee might.
    Automatic,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RefereeRules {
    /// Length of each half (s).
    pub half_duration_s: f64,
    /// Break between the halves (s; the rules' 300 s shortened for practice and the arena).
    pub halftime_s: f64,
    pub ball_placement: BallPlacement,
    /// Whether each team is asked to place the ball (the game controller's per-team "can place
    /// ball"): a team that cannot is skipped, as if it had failed.
    pub blue_places_ball: bool,
    pub yellow_places_ball: bool,
    /// Time a team has to place the ball (s).
    pub placement_time_s: f64,
    /// After this many failed placements a team is no longer asked to place.
    pub placement_failures_limit: u32,
    /// Every this many fouls of a team earn it a yellow card.
    pub fouls_per_yellow_card: u32,
    /// How long a yellow card takes one robot off (s).
    pub yellow_card_s: f64,
    /// The ball moving less than 0.1 m for this long (s) restarts the game.
    pub no_progress_s: f64,
    /// Time the penalty taker has from NORMAL_START (s).
    pub penalty_time_s: f64,
    /// Timeouts each team may take, and their total length (s).
    pub timeouts: u32,
    pub timeout_total_s: f64,
    /// Whether the referee calls fouls (STOP speed, the defense area, keeping off a set piece,
    /// collisions, double touches, too many robots).
    pub fouls: bool,
}

impl Default for RefereeRules {
    fn default() -> Self {
        RefereeRules {
            half_duration_s: 300.0,
            halftime_s: 10.0,
            ball_placement: BallPlacement::Teams,
            blue_places_ball: true,
            yellow_places_ball: true,
            placement_time_s: 30.0,
            placement_failures_limit: 5,
            fouls_per_yellow_card: 3,
            yellow_card_s: 120.0,
            no_progress_s: 10.0,
            penalty_time_s: 10.0,
            timeouts: 4,
            timeout_total_s: 300.0,
            fouls: true,
        }
    }
}

impl RefereeRules {
    pub(crate) fn validate(&self) -> Result<(), Violation> {
        positive("simulator.referee.half_duration_s", self.half_duration_s)?;
        positive("simulator.referee.halftime_s", self.halftime_s)?;
        positive("simulator.referee.placement_time_s", self.placement_time_s)?;
        positive("simulator.referee.yellow_card_s", self.yellow_card_s)?;
        positive("simulator.referee.no_progress_s", self.no_progress_s)?;
        positive("simulator.referee.penalty_time_s", self.penalty_time_s)?;
        positive("simulator.referee.timeout_total_s", self.timeout_total_s)?;
        if self.fouls_per_yellow_card == 0 {
            return Err(Violation::new(
                "simulator.referee.fouls_per_yellow_card",
                "must be positive, got 0",
            ));
        }
        Ok(())
    }
}
