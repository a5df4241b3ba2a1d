//! How much of the defending goal the attack sees open: in every control frame (60 Hz) of
//! play in which yellow has the ball in blue's half (a yellow robot nearest it), the share of
//! blue's goal (at negative x) that a ball leaving where the ball is could reach past blue's
//! robots, from the simulator's truth. The median and the tail say how well a defense stands
//! between the ball and the goal while the attack builds up, apart from whether the shot goes
//! in.

use crate::game::{play_observing, GameError, GameRecord, GameSetup};
use domain::game::RefereeCommand;
use domain::rules::BALL_RADIUS;
use domain::{Field, Vec2, ROBOT};
use simulator::TeamColor;
use strategy::evaluation::shot::{open_intervals, GoalMouth};

/// A control frame's length (s): the share is sampled once per frame.
const FRAME: f64 = 1.0 / 60.0;

/// The share (0..1) of `field`'s goal at negative x that a straight ball from `ball` reaches
/// past discs of robots at `blockers`; `None` where the goal is not in front of the ball.
pub fn uncovered_share(ball: Vec2, blockers: &[Vec2], field: &Field) -> Option<f64> {
    let mouth = GoalMouth::ours(field);
    let radius = ROBOT.radius + BALL_RADIUS;
    let angle = |obstacles: &[Vec2]| -> f64 {
        open_intervals(ball, &mouth, obstacles, radius)
            .iter()
            .map(|o| o.angle)
            .sum()
    };
    let whole = angle(&[]);
    (whole > 1e-3).then(|| angle(blockers) / whole)
}

/// Plays `setup` and samples the uncovered share of blue's goal in every frame of play in
/// which yellow has the ball in blue's half.
pub fn cover_while_attacked(setup: &GameSetup) -> Result<(GameRecord, Vec<f64>), GameError> {
    let mut shares = Vec::new();
    let mut next = 0.0;
    let record = play_observing(setup, |sim, _| {
        let t = sim.time();
        if t < next {
            return;
        }
        next = t + FRAME;
        if !matches!(
            sim.referee_state().command,
            RefereeCommand::NormalStart | RefereeCommand::ForceStart
        ) {
            return;
        }
        let ball = sim.ball().pos;
        let field = sim.field();
        if !(ball.x < 0.0 && ball.x > -field.half_length()) {
            return;
        }
        let present = || sim.robots().iter().filter(|r| r.present);
        let nearest = present().min_by(|a, b| (a.pos - ball).norm().total_cmp(&(b.pos - ball).norm()));
        if nearest.is_none_or(|r| r.team != TeamColor::Yellow) {
            return;
        }
        let blue: Vec<Vec2> = present().filter(|r| r.team == TeamColor::Blue).map(|r| r.pos).collect();
        shares.extend(uncovered_share(ball, &blue, field));
    })?;
    Ok((record, shares))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_uncovered_share_is_the_goal_left_open_by_the_robots_in_the_way() {
        let field = Field::division_b();
        let ball = Vec2::new(-2.5, 0.0);
        let share = |blockers: &[Vec2]| uncovered_share(ball, blockers, &field).unwrap();
        assert!((share(&[]) - 1.0).abs() < 1e-12);
        // A robot right before the ball on its line to the goal shuts it; one beside the line
        // half of it; one behind the ball none.
        assert!(share(&[Vec2::new(-2.75, 0.0)]) < 1e-9);
        let beside = share(&[Vec2::new(-3.5, 0.25)]);
        assert!(beside > 0.3 && beside < 0.8, "{beside}");
        assert!((share(&[Vec2::new(-2.0, 0.0)]) - 1.0).abs() < 1e-12);
        // Behind the goal line there is no goal to see.
        assert_eq!(uncovered_share(Vec2::new(-4.6, 0.0), &[], &field), None);
    }
}
