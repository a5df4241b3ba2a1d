//! Game controller messages (`Referee`).
//!
//! The proto's nested types (`Referee.Stage`, `Referee.Command`, `Referee.TeamInfo`,
//! `Referee.Point`) live directly in this module, so callers write `referee::Stage`,
//! `referee::Command::Halt`, `referee::TeamInfo`. Times are microseconds, positions mm.
//!
//! [`GameEvent`] lives in [`crate::game_event`]; events this crate does not know decode with
//! their type, origin, time and id.

pub use crate::game_event::GameEvent;
use crate::{known, known_opt};

/// Game stage (`Referee.Stage`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum Stage {
    /// Before the first half.
    NormalFirstHalfPre = 0,
    /// First half.
    NormalFirstHalf = 1,
    /// Half time.
    NormalHalfTime = 2,
    /// Before the second half.
    NormalSecondHalfPre = 3,
    /// Second half.
    NormalSecondHalf = 4,
    /// Break before extra time.
    ExtraTimeBreak = 5,
    /// Before the first extra half.
    ExtraFirstHalfPre = 6,
    /// First extra half.
    ExtraFirstHalf = 7,
    /// Extra half time.
    ExtraHalfTime = 8,
    /// Before the second extra half.
    ExtraSecondHalfPre = 9,
    /// Second extra half.
    ExtraSecondHalf = 10,
    /// Break before the penalty shootout.
    PenaltyShootoutBreak = 11,
    /// Penalty shootout.
    PenaltyShootout = 12,
    /// The game is over.
    PostGame = 13,
}

/// Referee command (`Referee.Command`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum Command {
    /// No robot may move.
    Halt = 0,
    /// Robots keep 500 mm from the ball, at most 1.5 m/s.
    Stop = 1,
    /// Continue the prepared kickoff or penalty.
    NormalStart = 2,
    /// Either team may play the ball.
    ForceStart = 3,
    /// Yellow prepares a kickoff.
    PrepareKickoffYellow = 4,
    /// Blue prepares a kickoff.
    PrepareKickoffBlue = 5,
    /// Yellow prepares a penalty.
    PreparePenaltyYellow = 6,
    /// Blue prepares a penalty.
    PreparePenaltyBlue = 7,
    /// Direct free kick for yellow.
    DirectFreeYellow = 8,
    /// Direct free kick for blue.
    DirectFreeBlue = 9,
    /// Indirect free kick for yellow (deprecated).
    IndirectFreeYellow = 10,
    /// Indirect free kick for blue (deprecated).
    IndirectFreeBlue = 11,
    /// Timeout for yellow.
    TimeoutYellow = 12,
    /// Timeout for blue.
    TimeoutBlue = 13,
    /// Yellow scored (deprecated).
    GoalYellow = 14,
    /// Blue scored (deprecated).
    GoalBlue = 15,
    /// Yellow places the ball at `designated_position`.
    BallPlacementYellow = 16,
    /// Blue places the ball at `designated_position`.
    BallPlacementBlue = 17,
}

/// Kind of match (`MatchType`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum MatchType {
    /// Not specified.
    UnknownMatch = 0,
    /// Group phase match.
    GroupPhase = 1,
    /// Elimination phase match.
    EliminationPhase = 2,
    /// Friendly match.
    Friendly = 3,
}

/// Colour of a team's robot hulls (`Referee.TeamInfo.HullColor`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum HullColor {
    /// Not specified.
    Unknown = 0,
    /// Dark hulls.
    Dark = 1,
    /// Light hulls.
    Light = 2,
}

/// The game controller's packet (`Referee`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Referee {
    /// Send time, µs since the Unix epoch.
    #[prost(uint64, required, tag = "1")]
    pub packet_timestamp: u64,
    /// Raw [`Stage`] value.
    #[prost(enumeration = "Stage", required, tag = "2")]
    pub stage: i32,
    /// Time left in the stage, µs (negative when overdue).
    #[prost(sint64, optional, tag = "3")]
    pub stage_time_left: Option<i64>,
    /// Raw [`Command`] value.
    #[prost(enumeration = "Command", required, tag = "4")]
    pub command: i32,
    /// Incremented on every new command: compare this, not `command`, to detect a new one.
    #[prost(uint32, required, tag = "5")]
    pub command_counter: u32,
    /// When the command was issued, µs since the Unix epoch.
    #[prost(uint64, required, tag = "6")]
    pub command_timestamp: u64,
    /// Yellow team state.
    #[prost(message, required, tag = "7")]
    pub yellow: TeamInfo,
    /// Blue team state.
    #[prost(message, required, tag = "8")]
    pub blue: TeamInfo,
    /// Ball placement target, mm.
    #[prost(message, optional, tag = "9")]
    pub designated_position: Option<Point>,
    /// Whether blue defends the positive-x half.
    #[prost(bool, optional, tag = "10")]
    pub blue_team_on_positive_half: Option<bool>,
    /// Raw [`Command`] value that will follow the current one.
    #[prost(enumeration = "Command", optional, tag = "12")]
    pub next_command: Option<i32>,
    /// Time left for the current action, µs.
    #[prost(int64, optional, tag = "15")]
    pub current_action_time_remaining: Option<i64>,
    /// Game events since the last command.
    #[prost(message, repeated, tag = "16")]
    pub game_events: Vec<GameEvent>,
    /// Events proposed by autorefs.
    #[prost(message, repeated, tag = "17")]
    pub game_event_proposals: Vec<GameEventProposalGroup>,
    /// Id of this game controller instance.
    #[prost(string, optional, tag = "18")]
    pub source_identifier: Option<String>,
    /// Raw [`MatchType`] value.
    #[prost(enumeration = "MatchType", optional, tag = "19")]
    pub match_type: Option<i32>,
    /// Free-text message for the teams.
    #[prost(string, optional, tag = "20")]
    pub status_message: Option<String>,
}

impl Referee {
    /// The stage, `None` if unknown to this crate.
    pub fn known_stage(&self) -> Option<Stage> {
        known(self.stage)
    }

    /// The command, `None` if unknown to this crate.
    pub fn known_command(&self) -> Option<Command> {
        known(self.command)
    }

    /// The next command, `None` if unset or unknown to this crate.
    pub fn known_next_command(&self) -> Option<Command> {
        known_opt(self.next_command)
    }

    /// The match type, `None` if unset or unknown to this crate.
    pub fn known_match_type(&self) -> Option<MatchType> {
        known_opt(self.match_type)
    }
}

/// One team's state (`Referee.TeamInfo`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct TeamInfo {
    /// Team name.
    #[prost(string, required, tag = "1")]
    pub name: String,
    /// Goals scored.
    #[prost(uint32, required, tag = "2")]
    pub score: u32,
    /// Red cards received.
    #[prost(uint32, required, tag = "3")]
    pub red_cards: u32,
    /// Time left on each active yellow card, µs.
    #[prost(uint32, repeated, packed = "true", tag = "4")]
    pub yellow_card_times: Vec<u32>,
    /// Yellow cards received.
    #[prost(uint32, required, tag = "5")]
    pub yellow_cards: u32,
    /// Timeouts left.
    #[prost(uint32, required, tag = "6")]
    pub timeouts: u32,
    /// Timeout time left, µs.
    #[prost(uint32, required, tag = "7")]
    pub timeout_time: u32,
    /// Goalkeeper's robot id.
    #[prost(uint32, required, tag = "8")]
    pub goalkeeper: u32,
    /// Fouls committed.
    #[prost(uint32, optional, tag = "9")]
    pub foul_counter: Option<u32>,
    /// Failed ball placements.
    #[prost(uint32, optional, tag = "10")]
    pub ball_placement_failures: Option<u32>,
    /// Whether the team may place the ball.
    #[prost(bool, optional, tag = "12")]
    pub can_place_ball: Option<bool>,
    /// Robots allowed on the field.
    #[prost(uint32, optional, tag = "13")]
    pub max_allowed_bots: Option<u32>,
    /// The team wants to substitute a robot.
    #[prost(bool, optional, tag = "14")]
    pub bot_substitution_intent: Option<bool>,
    /// The ball placement failure limit was reached.
    #[prost(bool, optional, tag = "15")]
    pub ball_placement_failures_reached: Option<bool>,
    /// A substitution is allowed now.
    #[prost(bool, optional, tag = "16")]
    pub bot_substitution_allowed: Option<bool>,
    /// Substitutions left.
    #[prost(uint32, optional, tag = "17")]
    pub bot_substitutions_left: Option<u32>,
    /// Time left for the current substitution, µs.
    #[prost(uint32, optional, tag = "18")]
    pub bot_substitution_time_left: Option<u32>,
    /// Raw [`HullColor`] value.
    #[prost(enumeration = "HullColor", optional, tag = "19")]
    pub hull_color: Option<i32>,
}

impl TeamInfo {
    /// The hull colour, `None` if unset or unknown to this crate.
    pub fn known_hull_color(&self) -> Option<HullColor> {
        known_opt(self.hull_color)
    }
}

/// A field position in mm (`Referee.Point`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct Point {
    /// x, mm.
    #[prost(float, required, tag = "1")]
    pub x: f32,
    /// y, mm.
    #[prost(float, required, tag = "2")]
    pub y: f32,
}

/// Events proposed together by autorefs (`GameEventProposalGroup`).
#[derive(Clone, PartialEq, prost::Message)]
pub struct GameEventProposalGroup {
    /// The proposed events.
    #[prost(message, repeated, tag = "1")]
    pub game_events: Vec<GameEvent>,
    /// Whether the game controller accepted the proposal.
    #[prost(bool, optional, tag = "2")]
    pub accepted: Option<bool>,
    /// Proposal id.
    #[prost(string, optional, tag = "3")]
    pub id: Option<String>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::{assert_wire, decode, Wire};
    use prost::Message;

    fn team(name: &str) -> (TeamInfo, Wire) {
        let team = TeamInfo {
            name: name.into(),
            score: 2,
            red_cards: 0,
            yellow_card_times: vec![120_000_000, 5],
            yellow_cards: 1,
            timeouts: 4,
            timeout_time: 300_000_000,
            goalkeeper: 0,
            foul_counter: Some(3),
            ball_placement_failures: Some(1),
            can_place_ball: Some(true),
            max_allowed_bots: Some(11),
            bot_substitution_intent: Some(false),
            ball_placement_failures_reached: Some(false),
            bot_substitution_allowed: Some(true),
            bot_substitutions_left: Some(5),
            bot_substitution_time_left: Some(10_000_000),
            hull_color: Some(HullColor::Dark as i32),
        };
        let wire = Wire::new()
            .string(1, name)
            .uint(2, 2)
            .uint(3, 0)
            .packed_uints(4, &[120_000_000, 5])
            .uint(5, 1)
            .uint(6, 4)
            .uint(7, 300_000_000)
            .uint(8, 0)
            .uint(9, 3)
            .uint(10, 1)
            .bool(12, true)
            .uint(13, 11)
            .bool(14, false)
            .bool(15, false)
            .bool(16, true)
            .uint(17, 5)
            .uint(18, 10_000_000)
            .int(19, 1);
        (team, wire)
    }

    fn event() -> (GameEvent, Wire) {
        let event = GameEvent {
            r#type: Some(41),
            origin: vec!["GC".into(), "TIGERs AutoRef".into()],
            created_timestamp: Some(1_700_000_000_000_000),
            id: Some("ev-1".into()),
            event: None,
        };
        let wire = Wire::new()
            .int(40, 41)
            .string(41, "GC")
            .string(41, "TIGERs AutoRef")
            .uint(49, 1_700_000_000_000_000)
            .string(50, "ev-1");
        (event, wire)
    }

    fn referee() -> (Referee, Wire) {
        let (yellow, yellow_w) = team("ER-Force");
        let (blue, blue_w) = team("TIGERs");
        let (event, event_w) = event();
        let msg = Referee {
            packet_timestamp: 1_700_000_000_123_456,
            stage: Stage::NormalSecondHalf as i32,
            stage_time_left: Some(-1_500_000),
            command: Command::BallPlacementBlue as i32,
            command_counter: 17,
            command_timestamp: 1_700_000_000_000_001,
            yellow,
            blue,
            designated_position: Some(Point { x: -1000.0, y: 250.5 }),
            blue_team_on_positive_half: Some(true),
            next_command: Some(Command::DirectFreeBlue as i32),
            current_action_time_remaining: Some(-30_000_000),
            game_events: vec![event.clone()],
            game_event_proposals: vec![GameEventProposalGroup {
                game_events: vec![event],
                accepted: Some(false),
                id: Some("p-1".into()),
            }],
            source_identifier: Some("gc-1".into()),
            match_type: Some(MatchType::EliminationPhase as i32),
            status_message: Some("robot substitution".into()),
        };
        let wire = Wire::new()
            .uint(1, 1_700_000_000_123_456)
            .int(2, 4)
            .sint(3, -1_500_000)
            .int(4, 17)
            .uint(5, 17)
            .uint(6, 1_700_000_000_000_001)
            .message(7, yellow_w)
            .message(8, blue_w)
            .message(9, Wire::new().float(1, -1000.0).float(2, 250.5))
            .bool(10, true)
            .int(12, 9)
            .int(15, -30_000_000)
            .message(16, event_w.clone())
            .message(17, Wire::new().message(1, event_w).bool(2, false).string(3, "p-1"))
            .string(18, "gc-1")
            .int(19, 2)
            .string(20, "robot substitution");
        (msg, wire)
    }

    #[test]
    fn parts_match_the_field_numbers() {
        let (t, w) = team("A");
        assert_wire(&t, w);
        let (e, w) = event();
        assert_wire(&e, w);
        assert_wire(&Point { x: 1.0, y: -2.0 }, Wire::new().float(1, 1.0).float(2, -2.0));
        let group = GameEventProposalGroup {
            game_events: vec![],
            accepted: Some(true),
            id: None,
        };
        assert_wire(&group, Wire::new().bool(2, true));
    }

    #[test]
    fn referee_matches_the_field_numbers() {
        let (msg, wire) = referee();
        assert_wire(&msg, wire);
        assert_eq!(msg.known_stage(), Some(Stage::NormalSecondHalf));
        assert_eq!(msg.known_command(), Some(Command::BallPlacementBlue));
        assert_eq!(msg.known_next_command(), Some(Command::DirectFreeBlue));
        assert_eq!(msg.known_match_type(), Some(MatchType::EliminationPhase));
        assert_eq!(msg.yellow.known_hull_color(), Some(HullColor::Dark));
    }

    #[test]
    fn unpacked_yellow_card_times_are_accepted() {
        let w = Wire::new().string(1, "x").uint(4, 7).uint(4, 8);
        let t: TeamInfo = decode(w);
        assert_eq!(t.yellow_card_times, vec![7, 8]);
    }

    #[test]
    fn unknown_command_stage_and_fields_still_decode() {
        let (_, yellow_w) = team("Y");
        let (_, blue_w) = team("B");
        let w = Wire::new()
            .uint(1, 5)
            .int(2, 99)
            .int(4, 77)
            .uint(5, 3)
            .uint(6, 4)
            .message(7, yellow_w.int(19, 8).unknown_fields())
            .message(8, blue_w)
            .int(12, -3)
            .int(19, 12)
            .unknown_fields()
            // Fields 11, 13 and 14 are reserved: a sender using them must not break us.
            .uint(11, 1)
            .string(13, "old")
            .uint(14, 2);
        let msg: Referee = decode(w);
        assert_eq!(msg.command, 77);
        assert_eq!(msg.known_command(), None);
        assert_eq!(msg.stage, 99);
        assert_eq!(msg.known_stage(), None);
        assert_eq!(msg.next_command, Some(-3));
        assert_eq!(msg.known_next_command(), None);
        assert_eq!(msg.known_match_type(), None);
        assert_eq!(msg.command_counter, 3);
        assert_eq!(msg.yellow.name, "Y");
        assert_eq!(msg.yellow.known_hull_color(), None);
        assert_eq!(msg.blue.name, "B");
        // prost's accessor falls back to HALT, the safe default.
        assert_eq!(msg.command(), Command::Halt);
    }

    #[test]
    fn game_event_with_unknown_type_and_event_payload_decodes() {
        // type 999 is unknown; field 43 (a oneof event message) and 44 carry payloads we skip.
        let boundary = Wire::new().int(1, 2).message(2, Wire::new().float(1, 1.0));
        let w = Wire::new()
            .int(40, 999)
            .message(43, boundary)
            .string(41, "GC")
            .message(44, Wire::new().uint(1, 1))
            .uint(49, 42)
            .string(50, "x");
        let event: GameEvent = decode(w.clone());
        assert_eq!(event.r#type, Some(999));
        assert_eq!(event.origin, vec!["GC".to_string()]);
        assert_eq!(event.created_timestamp, Some(42));
        assert_eq!(event.id.as_deref(), Some("x"));

        // And inside a whole referee packet.
        let (mut msg, _) = referee();
        msg.game_events = vec![];
        let mut bytes = msg.encode_to_vec();
        bytes.extend(Wire::new().message(16, w).build());
        let decoded = Referee::decode(bytes.as_slice()).unwrap();
        assert_eq!(decoded.game_events.len(), 1);
        assert_eq!(decoded.game_events[0].r#type, Some(999));
    }

    #[test]
    fn missing_required_fields_default() {
        // prost does not enforce proto2 `required`: absent fields read as defaults.
        let msg: Referee = decode(Wire::new().uint(5, 9));
        assert_eq!(msg.command_counter, 9);
        assert_eq!(msg.known_command(), Some(Command::Halt));
        assert_eq!(msg.yellow, TeamInfo::default());
    }
}
