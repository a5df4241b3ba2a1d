//! The referee's view of the game, as received (colours) and as our strategy sees it (ours and
//! theirs).

use crate::Vec2;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Color {
    Blue,
    Yellow,
}

impl Color {
    pub fn other(self) -> Color {
        match self {
            Color::Blue => Color::Yellow,
            Color::Yellow => Color::Blue,
        }
    }
}

/// A referee command as on the wire, with the team it names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RefereeCommand {
    #[default]
    Halt,
    Stop,
    NormalStart,
    ForceStart,
    PrepareKickoff(Color),
    PreparePenalty(Color),
    DirectFree(Color),
    IndirectFree(Color),
    Timeout(Color),
    Goal(Color),
    BallPlacement(Color),
    /// A value this build does not know: treated like STOP (the safe reading).
    Unknown(i32),
}

impl RefereeCommand {
    /// From the wire number of `Referee.command`.
    pub fn from_wire(value: i32) -> RefereeCommand {
        use Color::*;
        use RefereeCommand::*;
        match value {
            0 => Halt,
            1 => Stop,
            2 => NormalStart,
            3 => ForceStart,
            4 => PrepareKickoff(Yellow),
            5 => PrepareKickoff(Blue),
            6 => PreparePenalty(Yellow),
            7 => PreparePenalty(Blue),
            8 => DirectFree(Yellow),
            9 => DirectFree(Blue),
            10 => IndirectFree(Yellow),
            11 => IndirectFree(Blue),
            12 => Timeout(Yellow),
            13 => Timeout(Blue),
            14 => Goal(Yellow),
            15 => Goal(Blue),
            16 => BallPlacement(Yellow),
            17 => BallPlacement(Blue),
            other => Unknown(other),
        }
    }

    /// The wire number of this command.
    pub fn to_wire(self) -> i32 {
        use Color::*;
        use RefereeCommand::*;
        let by_color = |c: Color, yellow: i32| if c == Yellow { yellow } else { yellow + 1 };
        match self {
            Halt => 0,
            Stop => 1,
            NormalStart => 2,
            ForceStart => 3,
            PrepareKickoff(c) => by_color(c, 4),
            PreparePenalty(c) => by_color(c, 6),
            DirectFree(c) => by_color(c, 8),
            IndirectFree(c) => by_color(c, 10),
            Timeout(c) => by_color(c, 12),
            Goal(c) => by_color(c, 14),
            BallPlacement(c) => by_color(c, 16),
            Unknown(v) => v,
        }
    }
}

/// The referee state in absolute terms (colours, field coordinates), as vision publishes it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GameState {
    pub command: RefereeCommand,
    /// The command before the current one: NORMAL_START means "take the kickoff" only after a
    /// PREPARE_KICKOFF.
    pub previous_command: RefereeCommand,
    pub command_counter: u32,
    pub stage: i32,
    pub blue_score: u32,
    pub yellow_score: u32,
    pub blue_goalkeeper: u8,
    pub yellow_goalkeeper: u8,
    /// Ball placement target (m, vision coordinates).
    pub designated_position: Option<Vec2>,
    pub blue_on_positive_half: Option<bool>,
    /// False until a referee packet has been received.
    pub received: bool,
}

/// What the game asks of us right now, team-relative.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Situation {
    /// No robot may move.
    #[default]
    Halt,
    /// Keep 0.5 m from the ball, at most 1.5 m/s.
    Stop,
    /// Normal play: anyone may touch the ball.
    Play,
    /// Get into kickoff positions in our half.
    PrepareKickoff {
        ours: bool,
    },
    /// The kickoff may be taken (by the team named).
    Kickoff {
        ours: bool,
    },
    PreparePenalty {
        ours: bool,
    },
    Penalty {
        ours: bool,
    },
    FreeKick {
        ours: bool,
    },
    BallPlacement {
        ours: bool,
    },
    Timeout,
}

impl Situation {
    /// Reads the referee's command (and the one before it) from our colour's point of view.
    pub fn from_referee(game: &GameState, us: Color) -> Situation {
        use RefereeCommand::*;
        let ours = |c: Color| c == us;
        match game.command {
            Halt => Situation::Halt,
            Stop | Goal(_) | Unknown(_) => Situation::Stop,
            ForceStart => Situation::Play,
            NormalStart => match game.previous_command {
                PrepareKickoff(c) => Situation::Kickoff { ours: ours(c) },
                PreparePenalty(c) => Situation::Penalty { ours: ours(c) },
                _ => Situation::Play,
            },
            PrepareKickoff(c) => Situation::PrepareKickoff { ours: ours(c) },
            PreparePenalty(c) => Situation::PreparePenalty { ours: ours(c) },
            DirectFree(c) | IndirectFree(c) => Situation::FreeKick { ours: ours(c) },
            Timeout(_) => Situation::Timeout,
            BallPlacement(c) => Situation::BallPlacement { ours: ours(c) },
        }
    }

    /// Whether the STOP rules (speed limit, distance to the ball) apply to our robots.
    pub fn stop_rules_apply(self) -> bool {
        matches!(
            self,
            Situation::Stop
                | Situation::PrepareKickoff { .. }
                | Situation::PreparePenalty { .. }
                | Situation::BallPlacement { .. }
                | Situation::Timeout
        )
    }

    /// Whether we must keep the free-kick distance from the ball (their set piece).
    pub fn keep_off_ball(self) -> bool {
        self.stop_rules_apply()
            || matches!(
                self,
                Situation::FreeKick { ours: false }
                    | Situation::Kickoff { ours: false }
                    | Situation::Penalty { ours: false }
            )
    }
}

/// The game from our side, as strategy and motion see it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TeamGame {
    pub situation: Situation,
    pub command_counter: u32,
    pub our_score: u32,
    pub their_score: u32,
    pub our_goalkeeper: u8,
    pub their_goalkeeper: u8,
    /// Ball placement target, team-relative.
    pub designated_position: Option<Vec2>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wire_numbers_round_trip() {
        for v in 0..18 {
            assert_eq!(RefereeCommand::from_wire(v).to_wire(), v);
        }
        assert_eq!(RefereeCommand::from_wire(77), RefereeCommand::Unknown(77));
        assert_eq!(
            RefereeCommand::from_wire(5),
            RefereeCommand::PrepareKickoff(Color::Blue)
        );
    }

    fn situation(previous: RefereeCommand, command: RefereeCommand, us: Color) -> Situation {
        let game = GameState {
            command,
            previous_command: previous,
            ..GameState::default()
        };
        Situation::from_referee(&game, us)
    }

    #[test]
    fn normal_start_after_a_kickoff_is_that_teams_kickoff() {
        use RefereeCommand::*;
        let prep_blue = PrepareKickoff(Color::Blue);
        assert_eq!(
            situation(prep_blue, NormalStart, Color::Blue),
            Situation::Kickoff { ours: true }
        );
        assert_eq!(
            situation(prep_blue, NormalStart, Color::Yellow),
            Situation::Kickoff { ours: false }
        );
        assert_eq!(situation(Stop, NormalStart, Color::Yellow), Situation::Play);
        assert_eq!(
            situation(Stop, DirectFree(Color::Yellow), Color::Yellow),
            Situation::FreeKick { ours: true }
        );
        assert_eq!(situation(Stop, Unknown(99), Color::Yellow), Situation::Stop);
    }
}
