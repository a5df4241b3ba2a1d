//! What an operator at the game controller can ask for, in the words `supervisor referee`
//! sends.

use domain::Vec2;
use stack_config::TeamColor;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OperatorRequest {
    Halt,
    Stop,
    ForceStart,
    NormalStart,
    /// A direct free kick for the team, from where the ball lies.
    FreeKick(TeamColor),
    /// An indirect free kick for the team, from where the ball lies.
    IndirectFreeKick(TeamColor),
    /// Ball to the centre and PREPARE_KICKOFF for the team.
    Kickoff(TeamColor),
    /// A penalty for the team.
    Penalty(TeamColor),
    /// The team places the ball at `spot` (m) for its free kick.
    Place {
        team: TeamColor,
        spot: Vec2,
    },
    /// A timeout for the team.
    Timeout(TeamColor),
}

const USAGE: &str = "halt, stop, force-start, normal-start, free-kick TEAM, indirect-free-kick TEAM, \
                     kickoff TEAM, penalty TEAM, place TEAM X Y (m), timeout TEAM";

impl OperatorRequest {
    /// The operator's words: `halt`, `stop`, `force-start`, `normal-start`, `free-kick TEAM`,
    /// `indirect-free-kick TEAM`, `kickoff TEAM`, `penalty TEAM`, `place TEAM X Y`,
    /// `timeout TEAM` (TEAM: blue or yellow; X, Y in metres).
    pub fn parse(text: &str) -> Result<OperatorRequest, String> {
        let words: Vec<&str> = text.split_whitespace().collect();
        let team = || match words.get(1).copied() {
            Some("blue") => Ok(TeamColor::Blue),
            Some("yellow") => Ok(TeamColor::Yellow),
            other => Err(format!(
                "expected a team, blue or yellow, got {:?}",
                other.unwrap_or("")
            )),
        };
        let metres = |i: usize| {
            let word = words.get(i).copied().unwrap_or("");
            word.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("expected a position in metres, got {word:?}"))
        };
        let with_team = |make: fn(TeamColor) -> OperatorRequest| team().map(make);
        match (words.first().copied(), words.len()) {
            (Some("halt"), 1) => Ok(OperatorRequest::Halt),
            (Some("stop"), 1) => Ok(OperatorRequest::Stop),
            (Some("force-start"), 1) => Ok(OperatorRequest::ForceStart),
            (Some("normal-start"), 1) => Ok(OperatorRequest::NormalStart),
            (Some("free-kick"), 2) => with_team(OperatorRequest::FreeKick),
            (Some("indirect-free-kick"), 2) => with_team(OperatorRequest::IndirectFreeKick),
            (Some("kickoff"), 2) => with_team(OperatorRequest::Kickoff),
            (Some("penalty"), 2) => with_team(OperatorRequest::Penalty),
            (Some("timeout"), 2) => with_team(OperatorRequest::Timeout),
            (Some("place"), 4) => Ok(OperatorRequest::Place {
                team: team()?,
                spot: Vec2::new(metres(2)?, metres(3)?),
            }),
            _ => Err(format!("unknown operator request {text:?}: {USAGE}")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_operators_words_name_each_request() {
        let cases = [
            ("halt", OperatorRequest::Halt),
            ("stop", OperatorRequest::Stop),
            ("force-start", OperatorRequest::ForceStart),
            ("normal-start", OperatorRequest::NormalStart),
            ("free-kick yellow", OperatorRequest::FreeKick(TeamColor::Yellow)),
            (
                "indirect-free-kick blue",
                OperatorRequest::IndirectFreeKick(TeamColor::Blue),
            ),
            (" kickoff  blue ", OperatorRequest::Kickoff(TeamColor::Blue)),
            ("penalty yellow", OperatorRequest::Penalty(TeamColor::Yellow)),
            ("timeout blue", OperatorRequest::Timeout(TeamColor::Blue)),
            (
                "place blue 1.5 -2",
                OperatorRequest::Place {
                    team: TeamColor::Blue,
                    spot: Vec2::new(1.5, -2.0),
                },
            ),
        ];
        for (text, expect) in cases {
            assert_eq!(OperatorRequest::parse(text), Ok(expect), "{text}");
        }
        for bad in [
            "",
            "halt now",
            "free-kick",
            "free-kick red",
            "goal",
            "place blue 1",
            "place blue x 2",
            "place blue nan 0",
        ] {
            assert!(OperatorRequest::parse(bad).is_err(), "{bad}");
        }
    }
}
