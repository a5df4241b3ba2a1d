//! The referee's view of the game, as received (colours) and as our strategy sees it (ours and
//! theirs), and when a set piece's ball is in play.

use crate::rules::{SetPieceTimes, BALL_MOVED_DISTANCE};
use crate::{Field, Vec2, World};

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
    /// Each team's `max_allowed_bots` (fewer while yellow cards run); 0 when not sent.
    pub blue_max_robots: u8,
    pub yellow_max_robots: u8,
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

    /// Whether we must keep the free-kick distance from the ball (their set piece, whose ball
    /// is not in play: once it is, the situation is `Play`, see `BallInPlay`).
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

/// Says when the ball of a set piece (kickoff, free kick, penalty) is in play: once it has
/// moved `BALL_MOVED_DISTANCE` from where it lay when the set piece began, or once the set
/// piece's time has run out (`SetPieceTimes` of the field's division; a penalty's end is the
/// game controller's). The referee's command stays after the kick (DIRECT_FREE until the next
/// command), so the ball is watched. The estimator follows it as it builds each world, so that
/// strategy and motion read one situation; deterministic, the world carries the time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BallInPlay {
    current: Option<SetPiece>,
}

/// The set piece followed.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SetPiece {
    /// The command (its counter) and the situation that began it.
    counter: u32,
    situation: Situation,
    /// World time at which it was first seen.
    began: f64,
    /// Where the ball lay when it was first seen in it.
    spot: Option<Vec2>,
    moved: bool,
}

impl BallInPlay {
    /// Follows one world (the referee's situation, the ball, the time, the field) and returns
    /// the situation that holds: normal play once the set piece's ball is in play, else the
    /// world's own.
    pub fn follow(&mut self, world: &World) -> Situation {
        let situation = world.game.situation;
        let Some(limit) = time_limit(situation, &world.field) else {
            self.current = None;
            return situation;
        };
        let ball = world.ball.map(|b| b.pos).filter(|p| p.x.is_finite() && p.y.is_finite());
        let counter = world.game.command_counter;
        let piece = match &mut self.current {
            Some(p) if (p.counter, p.situation) == (counter, situation) => p,
            current => current.insert(SetPiece {
                counter,
                situation,
                began: world.time,
                spot: ball,
                moved: false,
            }),
        };
        match (piece.spot, ball) {
            (None, Some(b)) => piece.spot = Some(b),
            (Some(spot), Some(b)) if (b - spot).norm() > BALL_MOVED_DISTANCE => piece.moved = true,
            _ => {}
        }
        if piece.moved || world.time - piece.began >= limit {
            Situation::Play
        } else {
            situation
        }
    }
}

/// How long the set piece waits for its kick (s; infinite for a penalty), `None` for what is
/// no set piece.
fn time_limit(situation: Situation, field: &Field) -> Option<f64> {
    let times = SetPieceTimes::for_field(field);
    match situation {
        Situation::Kickoff { .. } => Some(times.kickoff),
        Situation::FreeKick { .. } => Some(times.free_kick),
        Situation::Penalty { .. } => Some(f64::INFINITY),
        _ => None,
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
    /// The robots we may have on the field (the referee's `max_allowed_bots`: fewer while a
    /// yellow card runs); 0 when the referee does not say.
    pub our_max_robots: u8,
    /// The free kick (ours or theirs) is indirect: no goal may be scored by its kicker.
    pub indirect_free_kick: bool,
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

    /// One frame: (world time, command counter, the referee's situation, ball x or none).
    type Frame = (f64, u32, Situation, Option<f64>);

    /// Follows the frames on `field` and returns the situation each holds.
    fn follow(field: Field, frames: &[Frame]) -> Vec<Situation> {
        let mut in_play = BallInPlay::default();
        frames
            .iter()
            .map(|&(time, counter, situation, ball)| {
                let world = World {
                    time,
                    ball: ball.map(|x| crate::BallState {
                        pos: Vec2::new(x, 1.0),
                        ..crate::BallState::default()
                    }),
                    game: TeamGame {
                        situation,
                        command_counter: counter,
                        ..TeamGame::default()
                    },
                    field,
                    ..World::default()
                };
                in_play.follow(&world)
            })
            .collect()
    }

    fn check(field: Field, frames: &[Frame], expect: &[Situation]) {
        assert_eq!(follow(field, frames), expect, "{frames:?}");
    }

    #[test]
    fn a_set_piece_is_in_play_once_its_ball_has_moved() {
        use Situation::*;
        let b = Field::division_b();
        for piece in [
            Kickoff { ours: true },
            Kickoff { ours: false },
            FreeKick { ours: true },
            FreeKick { ours: false },
            Penalty { ours: true },
        ] {
            // 5 cm is not yet moved; more is, and stays so when the ball rolls back.
            let frames = [
                (1.0, 4, piece, Some(0.0)),
                (1.1, 4, piece, Some(0.03)),
                (1.2, 4, piece, Some(0.05)),
                (1.3, 4, piece, Some(0.06)),
                (1.4, 4, piece, Some(0.0)),
            ];
            check(b, &frames, &[piece, piece, piece, Play, Play]);
        }
        let theirs = FreeKick { ours: false };
        // A new command is a new set piece, from where the ball lies then; what is no set piece
        // passes as it is.
        let frames = [
            (1.0, 4, theirs, Some(0.0)),
            (1.1, 4, theirs, Some(0.5)),
            (1.2, 5, theirs, Some(0.5)),
            (1.3, 5, theirs, Some(0.52)),
            (1.4, 6, Stop, Some(0.52)),
            (1.5, 7, Kickoff { ours: true }, Some(0.0)),
        ];
        check(
            b,
            &frames,
            &[theirs, Play, theirs, theirs, Stop, Kickoff { ours: true }],
        );
        // A ball unseen at the start: its spot is where it is first seen.
        let frames = [
            (1.0, 4, theirs, None),
            (1.1, 4, theirs, Some(2.0)),
            (1.2, 4, theirs, Some(2.04)),
            (1.3, 4, theirs, None),
            (1.4, 4, theirs, Some(2.1)),
        ];
        check(b, &frames, &[theirs, theirs, theirs, theirs, Play]);
    }

    #[test]
    fn a_set_piece_is_in_play_once_its_time_has_run_out() {
        use Situation::*;
        let (a, b) = (Field::division_a(), Field::division_b());
        let free_kick = |field, until: f64| {
            let ours = FreeKick { ours: true };
            follow(field, &[(2.0, 1, ours, Some(0.0)), (until, 1, ours, Some(0.0))])[1]
        };
        // Division A: 5 s for a free kick, Division B 10 s; a kickoff 10 s in both.
        assert_eq!(free_kick(a, 6.99), FreeKick { ours: true });
        assert_eq!(free_kick(a, 7.0), Play);
        assert_eq!(free_kick(b, 11.99), FreeKick { ours: true });
        assert_eq!(free_kick(b, 12.0), Play);
        let kickoff = Kickoff { ours: false };
        for field in [a, b] {
            let frames = [
                (0.0, 3, kickoff, Some(0.0)),
                (9.9, 3, kickoff, Some(0.0)),
                (10.0, 3, kickoff, None),
            ];
            check(field, &frames, &[kickoff, kickoff, Play]);
        }
        // A penalty waits for the game controller.
        let penalty = Penalty { ours: false };
        check(
            b,
            &[(0.0, 2, penalty, Some(0.0)), (60.0, 2, penalty, Some(0.0))],
            &[penalty, penalty],
        );
    }
}
