use super::FrameHeader;
use domain::{GameState, RefereeCommand, Vec2};
use iceoryx2::prelude::ZeroCopySend;

/// The referee state as received (vision -> all), absolute colours and coordinates.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("ssl.GameStateFrame.v2")]
pub struct GameStateFrame {
    pub header: FrameHeader,
    /// `Referee.command` wire value.
    pub command: i32,
    pub previous_command: i32,
    pub command_counter: u32,
    pub stage: i32,
    pub blue_score: u32,
    pub yellow_score: u32,
    pub blue_goalkeeper: u32,
    pub yellow_goalkeeper: u32,
    /// -1 unknown, 0 false, 1 true.
    pub blue_on_positive_half: i32,
    pub has_designated_position: u32,
    pub designated_x: f64,
    pub designated_y: f64,
    pub received: u32,
    /// `max_allowed_bots` of each team, 0 when the referee does not send it.
    pub blue_max_robots: u8,
    pub yellow_max_robots: u8,
    pub _reserved: [u8; 2],
}

pin_layout!(GameStateFrame, size 88, {
    header: 0,
    command: 24,
    previous_command: 28,
    command_counter: 32,
    stage: 36,
    blue_score: 40,
    yellow_score: 44,
    blue_goalkeeper: 48,
    yellow_goalkeeper: 52,
    blue_on_positive_half: 56,
    has_designated_position: 60,
    designated_x: 64,
    designated_y: 72,
    received: 80,
    blue_max_robots: 84,
    yellow_max_robots: 85,
    _reserved: 86,
});

impl GameStateFrame {
    pub fn new(header: FrameHeader, g: &GameState) -> GameStateFrame {
        GameStateFrame {
            header,
            command: g.command.to_wire(),
            previous_command: g.previous_command.to_wire(),
            command_counter: g.command_counter,
            stage: g.stage,
            blue_score: g.blue_score,
            yellow_score: g.yellow_score,
            blue_goalkeeper: g.blue_goalkeeper as u32,
            yellow_goalkeeper: g.yellow_goalkeeper as u32,
            blue_on_positive_half: g.blue_on_positive_half.map_or(-1, |b| b as i32),
            has_designated_position: g.designated_position.is_some() as u32,
            designated_x: g.designated_position.map_or(0.0, |p| p.x),
            designated_y: g.designated_position.map_or(0.0, |p| p.y),
            received: g.received as u32,
            blue_max_robots: g.blue_max_robots,
            yellow_max_robots: g.yellow_max_robots,
            _reserved: [0; 2],
        }
    }
}

impl From<&GameStateFrame> for GameState {
    fn from(f: &GameStateFrame) -> GameState {
        GameState {
            command: RefereeCommand::from_wire(f.command),
            previous_command: RefereeCommand::from_wire(f.previous_command),
            command_counter: f.command_counter,
            stage: f.stage,
            blue_score: f.blue_score,
            yellow_score: f.yellow_score,
            blue_goalkeeper: f.blue_goalkeeper.min(15) as u8,
            yellow_goalkeeper: f.yellow_goalkeeper.min(15) as u8,
            // A non-finite position is none: no made-up spot at the centre.
            designated_position: (f.has_designated_position != 0)
                .then(|| Vec2::new(f.designated_x, f.designated_y))
                .filter(|p| p.x.is_finite() && p.y.is_finite()),
            blue_on_positive_half: match f.blue_on_positive_half {
                0 => Some(false),
                1 => Some(true),
                _ => None,
            },
            blue_max_robots: f.blue_max_robots,
            yellow_max_robots: f.yellow_max_robots,
            received: f.received != 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_non_finite_placement_position_reads_as_none() {
        let game = GameState {
            designated_position: Some(Vec2::new(1.0, -2.0)),
            ..GameState::default()
        };
        for (x, expect) in [
            (1.0, Some(Vec2::new(1.0, -2.0))),
            (f64::NAN, None),
            (f64::INFINITY, None),
        ] {
            let mut frame = GameStateFrame::new(FrameHeader::default(), &game);
            frame.designated_x = x;
            assert_eq!(GameState::from(&frame).designated_position, expect, "x = {x}");
        }
    }
}
