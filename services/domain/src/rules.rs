//! The rules' numbers the algorithms obey, named once (ssl-protocols.md "Field dimensions",
//! algorithms.md section 8). Field sizes are in [`crate::Field`], the robot in
//! [`crate::robot::ROBOT`]; what the stages add to these (margins) is theirs.

/// The ball's radius (m): 43 mm diameter.
pub const BALL_RADIUS: f64 = 0.0215;
/// No kick may be faster (m/s).
pub const MAX_KICK_SPEED: f64 = 6.5;
/// During STOP no robot moves faster (m/s).
pub const STOP_MAX_SPEED: f64 = 1.5;
/// During STOP every robot, and during the other team's set piece until its ball is in play
/// every robot of ours, keeps this far from the ball (m, hull to ball).
pub const STOP_BALL_DISTANCE: f64 = 0.5;
/// A set piece's ball is in play once it has moved this far from where it lay (m).
pub const BALL_MOVED_DISTANCE: f64 = 0.05;

/// How long a set piece waits for its kick before the ball is in play anyway (s), as today's
/// official game controller ships (algorithms.md section 8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SetPieceTimes {
    pub kickoff: f64,
    pub free_kick: f64,
}

impl SetPieceTimes {
    pub const DIVISION_A: SetPieceTimes = SetPieceTimes {
        kickoff: 10.0,
        free_kick: 5.0,
    };
    pub const DIVISION_B: SetPieceTimes = SetPieceTimes {
        kickoff: 10.0,
        free_kick: 10.0,
    };

    /// The times of the division the field belongs to: Division A plays on the larger field
    /// (12 m x 9 m against 9 m x 6 m), so a field longer than midway between them is A's.
    pub fn for_field(field: &crate::Field) -> SetPieceTimes {
        let midway = (crate::Field::division_a().length + crate::Field::division_b().length) / 2.0;
        if field.length > midway {
            SetPieceTimes::DIVISION_A
        } else {
            SetPieceTimes::DIVISION_B
        }
    }
}

impl Default for SetPieceTimes {
    fn default() -> Self {
        SetPieceTimes::DIVISION_B
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Field;

    #[test]
    fn the_field_tells_the_division_and_its_free_kick_time() {
        let cases = [
            (Field::division_a(), 5.0),
            (Field::division_b(), 10.0),
            (Field::default(), 10.0),
        ];
        for (field, free_kick) in cases {
            let times = SetPieceTimes::for_field(&field);
            assert_eq!((times.kickoff, times.free_kick), (10.0, free_kick), "{field:?}");
        }
    }
}
