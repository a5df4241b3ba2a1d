//! Where the defending robots stand: primary defenders at the edge of our defense area on the
//! first-level threat's line to the goal, markers goal-side of an opponent (with the ball-line
//! defense; the threat-based one guards `evaluation::threats`' spots), the wall in front of a
//! set piece's ball.

use super::goalkeeper::keeper_stand;
use crate::playbook::scene::Scene;
use domain::rules::BALL_RADIUS;
use domain::{RobotState, Vec2, ROBOT};
use stack_config::Defense;

/// Defenders stand this far (m) outside our defense area.
const DEFENDER_MARGIN: f64 = ROBOT.radius + 0.08;
/// Side by side, centre to centre (m): two robots and a ball's width between them is too much.
const SIDE_BY_SIDE: f64 = 2.0 * ROBOT.radius + 0.01;
/// A marker stands this far (m) from the opponent, toward the ball's way to our goal.
const MARK_DISTANCE: f64 = 0.35;
/// The wall stands this far (m) from the ball: the free-kick distance and a margin.
const WALL_DISTANCE: f64 = 0.65;

/// Defender `index` of `count`. With `defense = "threats"` (seed 5.1): covering what the
/// keeper leaves open of our goal as the first-level threat sees it (`cover_spot`); with
/// `defense = "ball-line"`, and where covering has no answer (a threat at the area or behind
/// our goal line), on the threat's line to the goal (`line_spot`).
pub fn defender_spot(scene: &Scene, index: usize, count: usize) -> Vec2 {
    let covering = match scene.config.defense {
        Defense::Threats => cover_spot(scene, index, count),
        Defense::BallLine => None,
    };
    let spot = covering.unwrap_or_else(|| line_spot(scene, index, count));
    let field = scene.field;
    field.outside_defense_areas(field.clamp(spot, ROBOT.radius), DEFENDER_MARGIN - 0.02)
}

/// On the line from the first-level threat to our goal's centre where it meets the defense
/// area grown by `DEFENDER_MARGIN`, side by side across the line.
fn line_spot(scene: &Scene, index: usize, count: usize) -> Vec2 {
    let field = scene.field;
    let goal = field.our_goal();
    let direction = (scene.threat.pos - goal)
        .try_normalize(1e-9)
        .unwrap_or(Vec2::new(1.0, 0.0));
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
    // A threat behind our goal line leaves the ray through neither edge: the front then.
    let exit = to_front.min(to_side);
    let centre = goal + direction * if exit.is_finite() { exit } else { depth };
    let across = Vec2::new(-direction.y, direction.x);
    let offset = (index as f64 - (count.max(1) - 1) as f64 / 2.0) * SIDE_BY_SIDE;
    centre + across * offset
}

/// A ball whose centre passes within this (m) of a robot's is stopped by it.
const BLOCK_RADIUS: f64 = ROBOT.radius + BALL_RADIUS;

/// The seed's primary defense with the keeper where it stands (`keeper_stand`: near the
/// goal's centre, on the threat's line to it): seen from the threat, the keeper's shadow
/// leaves an open angle on either side of it between it and a post; one defender stands on
/// the bisector of each (the seed's third case) where that meets the edge of the grown area,
/// or a single defender on the wider one. When the keeper's shadow reaches past a post, the
/// angle left on the other side has both defenders, side by side. `None` for a threat inside
/// the grown area or at our goal line.
fn cover_spot(scene: &Scene, index: usize, count: usize) -> Option<Vec2> {
    let field = scene.field;
    let goal = field.our_goal();
    let threat = scene.threat.pos;
    let area = grown_area(scene);
    // No keeper: nobody covers the middle, the ball's line is the better guess.
    if threat.x <= goal.x + 0.05 || inside(threat, area) || count == 0 || scene.goalkeeper.is_none() {
        return None;
    }
    let half = field.goal_width / 2.0;
    let angle_to = |p: Vec2| (p - threat).y.atan2((p - threat).x);
    // Angles measured from the direction to the goal's centre (no wrap near +-pi: the goal is
    // in front of the threat).
    let centre = angle_to(goal);
    let relative = |p: Vec2| domain::geometry::wrap_angle(angle_to(p) - centre);
    let (a, b) = (relative(Vec2::new(goal.x, -half)), relative(Vec2::new(goal.x, half)));
    let (low, high) = (a.min(b), a.max(b));
    let keeper = keeper_stand(scene);
    let keeper_distance = (keeper - threat).norm().max(BLOCK_RADIUS);
    let shadow = (BLOCK_RADIUS / keeper_distance).asin();
    let k = relative(keeper);
    // The open angles beside the keeper: (from, to), relative to the centre direction.
    let sides = [(low, (k - shadow).min(high)), ((k + shadow).max(low), high)];
    let width = |(from, to): (f64, f64)| to - from;
    let on_edge = |angle: f64| {
        let direction = domain::geometry::unit_from_angle(centre + angle);
        entry(threat, direction, area).map(|d| threat + direction * d)
    };
    let bisector = |(from, to): (f64, f64)| 0.5 * (from + to);
    let open: Vec<(f64, f64)> = sides.into_iter().filter(|s| width(*s) > 1e-3).collect();
    if open.is_empty() {
        return None;
    }
    // `n` spots side by side across the way from the threat, centred on `middle`.
    let beside = |middle: Vec2, n: usize| -> Option<Vec<Vec2>> {
        let across = (middle - threat).try_normalize(1e-9).map(|d| Vec2::new(-d.y, d.x))?;
        let centre = (n.max(1) - 1) as f64 / 2.0;
        Some(
            (0..n)
                .map(|i| middle + across * ((i as f64 - centre) * SIDE_BY_SIDE))
                .collect(),
        )
    };
    let spots = if let ([left, right], true) = (open.as_slice(), count >= 2) {
        let (l, r) = (on_edge(bisector(*left))?, on_edge(bisector(*right))?);
        if (l - r).norm() < SIDE_BY_SIDE {
            // Nearer than side by side (a threat right at the area): side by side round
            // their middle.
            let out = (l - r).try_normalize(1e-9)?;
            let middle = 0.5 * (l + r);
            let first = middle + out * (SIDE_BY_SIDE / 2.0);
            let mut spots = vec![first, middle - out * (SIDE_BY_SIDE / 2.0)];
            spots.extend((2..count).map(|i| first + out * (SIDE_BY_SIDE * (i - 1) as f64)));
            spots
        } else {
            // More than two (none in a game): beside the first.
            let mut spots = vec![l, r];
            let out = (l - r).normalize();
            spots.extend((2..count).map(|i| l + out * (SIDE_BY_SIDE * (i - 1) as f64)));
            spots
        }
    } else {
        // One defender, or one open angle: every defender on the widest, side by side.
        let widest = open.iter().copied().max_by(|x, y| width(*x).total_cmp(&width(*y)))?;
        beside(on_edge(bisector(widest))?, count)?
    };
    spots.get(index).copied()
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

/// An axis-aligned box (min, max).
type Box2 = (Vec2, Vec2);

/// Our defense area grown by `DEFENDER_MARGIN` (to well behind the goal line): where the
/// defenders' centres stand on its edge.
fn grown_area(scene: &Scene) -> Box2 {
    let f = scene.field;
    let goal_x = f.our_goal().x;
    let half = f.defense_width / 2.0 + DEFENDER_MARGIN;
    (
        Vec2::new(goal_x - f.boundary_width - 1.0, -half),
        Vec2::new(goal_x + f.defense_depth + DEFENDER_MARGIN, half),
    )
}

fn inside(p: Vec2, (min, max): Box2) -> bool {
    p.x > min.x && p.x < max.x && p.y > min.y && p.y < max.y
}

/// The distance along the ray from `from` (outside `b`) in `direction` where it enters `b`.
fn entry(from: Vec2, direction: Vec2, (min, max): Box2) -> Option<f64> {
    let (mut lo, mut hi) = (0.0_f64, f64::INFINITY);
    for (p, d, a, b) in [(from.x, direction.x, min.x, max.x), (from.y, direction.y, min.y, max.y)] {
        if d.abs() < 1e-12 {
            if p < a || p > b {
                return None;
            }
        } else {
            let (t1, t2) = ((a - p) / d, (b - p) / d);
            lo = lo.max(t1.min(t2));
            hi = hi.min(t1.max(t2));
        }
    }
    (lo <= hi).then_some(lo)
}
