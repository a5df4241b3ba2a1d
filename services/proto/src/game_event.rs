//! Game events (`GameEvent` of the game controller's `ssl_gc_game_event.proto`): why the
//! referee stopped the game, who fouled, how a ball placement went.
//!
//! The `oneof event` carries the events the built-in referee raises; every other event number
//! is skipped as an unknown field, so any event, old or new, decodes (its `type` still tells
//! what it was). Trap: the `Type` values are not the oneof's field numbers
//! (`PENALTY_KICK_FAILED` is type 43, field 45). Positions here are metres, not mm.

/// A position in metres: `ssl_gc_geometry.proto`'s `Vector2` has the tracker's fields.
pub use crate::tracked::Vector2;

/// Team of an event (`Team` of `ssl_gc_common.proto`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum Team {
    /// Not known.
    Unknown = 0,
    /// The yellow team.
    Yellow = 1,
    /// The blue team.
    Blue = 2,
}

/// A game event, its type, origin, time and id, and the event itself where this crate knows it.
#[derive(Clone, PartialEq, prost::Message)]
pub struct GameEvent {
    /// Raw [`Type`] value.
    #[prost(int32, optional, tag = "40")]
    pub r#type: Option<i32>,
    /// Who reported the event (autoref names, `GC`, ...).
    #[prost(string, repeated, tag = "41")]
    pub origin: Vec<String>,
    /// Creation time, µs since the Unix epoch.
    #[prost(uint64, optional, tag = "49")]
    pub created_timestamp: Option<u64>,
    /// Unique event id.
    #[prost(string, optional, tag = "50")]
    pub id: Option<String>,
    /// The event, if it is one this crate knows.
    #[prost(
        oneof = "Event",
        tags = "2, 3, 5, 6, 7, 8, 14, 15, 20, 21, 22, 28, 29, 31, 34, 38, 45"
    )]
    pub event: Option<Event>,
}

/// `GameEvent.Type` values of the events in [`Event`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, prost::Enumeration)]
#[repr(i32)]
pub enum Type {
    /// Not set.
    UnknownGameEventType = 0,
    /// The ball did not move enough for too long.
    NoProgressInGame = 2,
    /// A team did not place the ball in time.
    PlacementFailed = 3,
    /// A team placed the ball.
    PlacementSucceeded = 5,
    /// The ball crossed a touch line.
    BallLeftFieldTouchLine = 6,
    /// The ball crossed a goal line outside the goal.
    BallLeftFieldGoalLine = 7,
    /// A goal.
    Goal = 8,
    /// The kicker of a set piece touched the ball again before anyone else.
    AttackerDoubleTouchedBall = 14,
    /// An attacker touched the ball inside the opponent's defense area.
    AttackerTouchedBallInDefenseArea = 15,
    /// A robot came near the ball or its path during the other team's placement.
    BotInterferedPlacement = 20,
    /// Two robots crashed, both as fast.
    BotCrashDrawn = 21,
    /// A robot crashed into another one.
    BotCrashUnique = 22,
    /// A robot moved faster than allowed in STOP.
    BotTooFastInStop = 28,
    /// A robot came too near the ball at the other team's set piece.
    DefenderTooCloseToKickPoint = 29,
    /// A defender other than the keeper touched the ball inside its own defense area.
    DefenderInDefenseArea = 31,
    /// A team's fouls earned it a yellow card.
    MultipleFouls = 34,
    /// A team has more robots on the field than it may.
    TooManyRobots = 38,
    /// The penalty kick did not score.
    PenaltyKickFailed = 43,
}

/// The events this crate encodes and decodes (`GameEvent.event`).
#[derive(Clone, PartialEq, prost::Oneof)]
pub enum Event {
    /// `no_progress_in_game`.
    #[prost(message, tag = "2")]
    NoProgressInGame(NoProgressInGame),
    /// `placement_failed`.
    #[prost(message, tag = "3")]
    PlacementFailed(PlacementFailed),
    /// `placement_succeeded`.
    #[prost(message, tag = "5")]
    PlacementSucceeded(PlacementSucceeded),
    /// `ball_left_field_touch_line`.
    #[prost(message, tag = "6")]
    BallLeftFieldTouchLine(ByBot),
    /// `ball_left_field_goal_line`.
    #[prost(message, tag = "7")]
    BallLeftFieldGoalLine(ByBot),
    /// `goal`.
    #[prost(message, tag = "8")]
    Goal(Goal),
    /// `attacker_double_touched_ball`.
    #[prost(message, tag = "14")]
    AttackerDoubleTouchedBall(ByBot),
    /// `attacker_touched_ball_in_defense_area` (`value`: distance into the area, m).
    #[prost(message, tag = "15")]
    AttackerTouchedBallInDefenseArea(ByBot),
    /// `bot_interfered_placement`.
    #[prost(message, tag = "20")]
    BotInterferedPlacement(ByBot),
    /// `bot_crash_drawn`.
    #[prost(message, tag = "21")]
    BotCrashDrawn(BotCrashDrawn),
    /// `bot_crash_unique`.
    #[prost(message, tag = "22")]
    BotCrashUnique(BotCrashUnique),
    /// `bot_too_fast_in_stop` (`value`: speed, m/s).
    #[prost(message, tag = "28")]
    BotTooFastInStop(ByBot),
    /// `defender_too_close_to_kick_point` (`value`: distance, m).
    #[prost(message, tag = "29")]
    DefenderTooCloseToKickPoint(ByBot),
    /// `defender_in_defense_area` (`value`: distance into the area, m).
    #[prost(message, tag = "31")]
    DefenderInDefenseArea(ByBot),
    /// `multiple_fouls`.
    #[prost(message, tag = "34")]
    MultipleFouls(ByTeam),
    /// `too_many_robots`.
    #[prost(message, tag = "38")]
    TooManyRobots(TooManyRobots),
    /// `penalty_kick_failed`.
    #[prost(message, tag = "45")]
    PenaltyKickFailed(PenaltyKickFailed),
}

/// The shape many events share: a team, its robot, where, and one number (a speed or a
/// distance, named in [`Event`]).
#[derive(Clone, PartialEq, prost::Message)]
pub struct ByBot {
    /// Raw [`Team`] value.
    #[prost(enumeration = "Team", required, tag = "1")]
    pub by_team: i32,
    /// The robot's id.
    #[prost(uint32, optional, tag = "2")]
    pub by_bot: Option<u32>,
    /// Where it happened.
    #[prost(message, optional, tag = "3")]
    pub location: Option<Vector2>,
    /// Speed or distance, as the event names it.
    #[prost(float, optional, tag = "4")]
    pub value: Option<f32>,
}

/// An event about a whole team.
#[derive(Clone, PartialEq, prost::Message)]
pub struct ByTeam {
    /// Raw [`Team`] value.
    #[prost(enumeration = "Team", required, tag = "1")]
    pub by_team: i32,
}

/// `Goal`.
#[derive(Clone, PartialEq, prost::Message)]
pub struct Goal {
    /// The team that scored.
    #[prost(enumeration = "Team", required, tag = "1")]
    pub by_team: i32,
    /// The robot that kicked last.
    #[prost(uint32, optional, tag = "2")]
    pub kicking_bot: Option<u32>,
    /// Where the ball entered the goal.
    #[prost(message, optional, tag = "3")]
    pub location: Option<Vector2>,
    /// The team that kicked last.
    #[prost(enumeration = "Team", optional, tag = "6")]
    pub kicking_team: Option<i32>,
}

/// `BotCrashUnique`: `violator` ran into `victim`.
#[derive(Clone, PartialEq, prost::Message)]
pub struct BotCrashUnique {
    /// The violator's team.
    #[prost(enumeration = "Team", required, tag = "1")]
    pub by_team: i32,
    /// The robot at fault.
    #[prost(uint32, optional, tag = "2")]
    pub violator: Option<u32>,
    /// The robot run into.
    #[prost(uint32, optional, tag = "3")]
    pub victim: Option<u32>,
    /// Where.
    #[prost(message, optional, tag = "4")]
    pub location: Option<Vector2>,
    /// Relative speed along the line between them (m/s).
    #[prost(float, optional, tag = "5")]
    pub crash_speed: Option<f32>,
    /// How much faster the violator was (m/s).
    #[prost(float, optional, tag = "6")]
    pub speed_diff: Option<f32>,
}

/// `BotCrashDrawn`: both as much at fault.
#[derive(Clone, PartialEq, prost::Message)]
pub struct BotCrashDrawn {
    /// The yellow robot.
    #[prost(uint32, optional, tag = "1")]
    pub bot_yellow: Option<u32>,
    /// The blue robot.
    #[prost(uint32, optional, tag = "2")]
    pub bot_blue: Option<u32>,
    /// Where.
    #[prost(message, optional, tag = "3")]
    pub location: Option<Vector2>,
    /// Relative speed along the line between them (m/s).
    #[prost(float, optional, tag = "4")]
    pub crash_speed: Option<f32>,
    /// Difference of their speeds (m/s).
    #[prost(float, optional, tag = "5")]
    pub speed_diff: Option<f32>,
}

/// `PlacementFailed`.
#[derive(Clone, PartialEq, prost::Message)]
pub struct PlacementFailed {
    /// The team that failed.
    #[prost(enumeration = "Team", required, tag = "1")]
    pub by_team: i32,
    /// How far the ball was from the spot (m).
    #[prost(float, optional, tag = "2")]
    pub remaining_distance: Option<f32>,
}

/// `PlacementSucceeded`.
#[derive(Clone, PartialEq, prost::Message)]
pub struct PlacementSucceeded {
    /// The team that placed.
    #[prost(enumeration = "Team", required, tag = "1")]
    pub by_team: i32,
    /// Time it took (s).
    #[prost(float, optional, tag = "2")]
    pub time_taken: Option<f32>,
    /// Distance of the ball from the spot (m).
    #[prost(float, optional, tag = "3")]
    pub precision: Option<f32>,
    /// How far the ball was brought (m).
    #[prost(float, optional, tag = "4")]
    pub distance: Option<f32>,
}

/// `NoProgressInGame`.
#[derive(Clone, PartialEq, prost::Message)]
pub struct NoProgressInGame {
    /// Where the ball lay.
    #[prost(message, optional, tag = "1")]
    pub location: Option<Vector2>,
    /// How long it lay there (s).
    #[prost(float, optional, tag = "2")]
    pub time: Option<f32>,
}

/// `TooManyRobots`.
#[derive(Clone, PartialEq, prost::Message)]
pub struct TooManyRobots {
    /// The team with too many robots.
    #[prost(enumeration = "Team", required, tag = "1")]
    pub by_team: i32,
    /// Robots it may have on the field.
    #[prost(int32, optional, tag = "2")]
    pub num_robots_allowed: Option<i32>,
    /// Robots it has on the field.
    #[prost(int32, optional, tag = "3")]
    pub num_robots_on_field: Option<i32>,
    /// Where the ball was.
    #[prost(message, optional, tag = "4")]
    pub ball_location: Option<Vector2>,
}

/// `PenaltyKickFailed`.
#[derive(Clone, PartialEq, prost::Message)]
pub struct PenaltyKickFailed {
    /// The team that took the penalty.
    #[prost(enumeration = "Team", required, tag = "1")]
    pub by_team: i32,
    /// Where the ball was when it failed.
    #[prost(message, optional, tag = "2")]
    pub location: Option<Vector2>,
}

impl GameEvent {
    /// The type, `None` if unset or unknown to this crate.
    pub fn known_type(&self) -> Option<Type> {
        crate::known_opt(self.r#type)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::{assert_wire, Wire};

    #[test]
    fn a_crash_goes_on_the_wire_under_its_oneof_number_not_its_type() {
        let event = GameEvent {
            r#type: Some(Type::BotCrashUnique as i32),
            origin: vec!["GC".into()],
            created_timestamp: Some(7),
            id: None,
            event: Some(Event::BotCrashUnique(BotCrashUnique {
                by_team: Team::Blue as i32,
                violator: Some(3),
                victim: Some(1),
                location: Some(Vector2 { x: 1.0, y: -0.5 }),
                crash_speed: Some(2.0),
                speed_diff: Some(0.5),
            })),
        };
        let crash = Wire::new()
            .int(1, 2)
            .uint(2, 3)
            .uint(3, 1)
            .message(4, Wire::new().float(1, 1.0).float(2, -0.5))
            .float(5, 2.0)
            .float(6, 0.5);
        // prost writes fields in the order of their numbers: the oneof's 22 before 40.
        let wire = Wire::new().message(22, crash).int(40, 22).string(41, "GC").uint(49, 7);
        assert_wire(&event, wire);
    }

    #[test]
    fn a_failed_penalty_is_type_43_in_field_45() {
        let event = GameEvent {
            r#type: Some(Type::PenaltyKickFailed as i32),
            origin: vec![],
            created_timestamp: None,
            id: None,
            event: Some(Event::PenaltyKickFailed(PenaltyKickFailed {
                by_team: Team::Yellow as i32,
                location: None,
            })),
        };
        assert_wire(&event, Wire::new().message(45, Wire::new().int(1, 1)).int(40, 43));
        assert_eq!(event.known_type(), Some(Type::PenaltyKickFailed));
    }
}
