//! Where the defending robots stand: primary defenders at the edge of our defense area on the
//! ball's line to the goal, markers goal-side of an opponent, the wall in front of a set
//! piece's ball. (Threat-based defense, the seed's section 5, refines these: issue 12.)

use crate::playbook::scene::Scene;
use domain::{RobotState, Vec2, ROBOT};

/// Defenders stand this far (m) outside our defense area.
const DEFENDER_MARGIN: f64 = ROBOT.radius + 0.08;
/// Side by side, centre to centre (m): two robots and a ball's width between them is too much.
const SIDE_BY_SIDE: f64 = 2.0 * ROBOT.radius + 0.01;
/// A marker stands this far (m) from the opponent, toward the ball's way to our goal.
const MARK_DISTANCE: f64 = 0.35;
/// The wall stands this far (m) from the ball: the free-kick distance and a margin.
const WALL_DISTANCE: f64 = 0.65;

/// Defender `index` of `count`: on the line from the ball to our goal's centre where it meets
/// the defense area grown by `DEFENDER_MARGIN`, side by side across the line.
pub fn defender_spot(scene: &Scene, index: usize, count: usize) -> Vec2 {
    let field = scene.field;
    let goal = field.our_goal();
    let ball = scene.ball.pos;
    let direction = (ball - goal).try_normalize(1e-9).unwrap_or(Vec2::new(1.0, 0.0));
    let (depth, half) = (
        field.defense_depth + DEFENDER_MARGIN,
        field.defense_width / 2.0 + DEFENDER_MARGIN,
    );
    // Where the ray from the goal leaves the grown rectangle.
    let to_front = if direction.x > 1e-9 {
        depth / direction.x
    } else {
        f64::INFINITY
    };
    let to_side = if direction.y.abs() > 1e-9 {
        half / direction.y.abs()
    } else {
        f64::INFINITY
    };
    // A ball behind our goal line leaves the ray through neither edge: the front then.
    let exit = to_front.min(to_side);
    let centre = goal + direction * if exit.is_finite() { exit } else { depth };
    let across = Vec2::new(-direction.y, direction.x);
    let offset = (index as f64 - (count.max(1) - 1) as f64 / 2.0) * SIDE_BY_SIDE;
    let spot = centre + across * offset;
    field.outside_defense_areas(field.clamp(spot, ROBOT.radius), DEFENDER_MARGIN - 0.02)
}

/// Goal-side of `opponent`: between it and the point it would shoot at or receive from.
pub fn mark_spot(scene: &Scene, opponent: &RobotState) -> Vec2 {
    let field = scene.field;
    let goal = field.our_goal();
    // Between the opponent and our goal, leaning toward the ball (cutting the pass).
    let to_goal = (goal - opponent.pos)
        .try_normalize(1e-9)
        .unwrap_or(Vec2::new(-1.0, 0.0));
    let to_ball = (scene.ball.pos - opponent.pos).try_normalize(1e-9).unwrap_or(to_goal);
    let lean = (to_goal * 0.6 + to_ball * 0.4).try_normalize(1e-9).unwrap_or(to_goal);
    let spot = opponent.pos + lean * MARK_DISTANCE;
    field.outside_defense_areas(field.clamp(spot, ROBOT.radius), DEFENDER_MARGIN - 0.02)
}

/// Wall robot `index` of `count`: `WALL_DISTANCE` from the ball on its line to our goal, side
/// by side.
pub fn wall_spot(scene: &Scene, index: usize, count: usize) -> Vec2 {
    let field = scene.field;
    let ball = scene.ball.pos;
    let direction = (field.our_goal() - ball)
        .try_normalize(1e-9)
        .unwrap_or(Vec2::new(-1.0, 0.0));
    let across = Vec2::new(-direction.y, direction.x);
    let offset = (index as f64 - (count.max(1) - 1) as f64 / 2.0) * SIDE_BY_SIDE;
    let spot = ball + direction * WALL_DISTANCE + across * offset;
    field.outside_defense_areas(field.clamp(spot, ROBOT.radius), DEFENDER_MARGIN - 0.02)
}
