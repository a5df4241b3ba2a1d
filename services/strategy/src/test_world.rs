//! Worlds for unit tests: the ball at rest and robots standing as (id, x, y), Division B.

use domain::{BallState, Field, RobotState, Vec2, World};

/// Robots standing still at (id, x, y).
pub fn robots(at: &[(u8, f64, f64)]) -> Vec<RobotState> {
    at.iter()
        .map(|&(id, x, y)| RobotState {
            id,
            pos: Vec2::new(x, y),
            ..RobotState::default()
        })
        .collect()
}

/// The ball at rest at `ball`, our robots and theirs standing still, at time 1 s.
pub fn world(ball: Vec2, ours: &[(u8, f64, f64)], theirs: &[(u8, f64, f64)]) -> World {
    World {
        time: 1.0,
        ball: Some(BallState {
            pos: ball,
            ..BallState::default()
        }),
        ours: robots(ours),
        theirs: robots(theirs),
        field: Field::division_b(),
        stale: false,
        ..World::default()
    }
}
