//! The goalkeeper: stands before the goal's centre toward the first-level threat (the ball,
//! or the receiver of an imminent pass); blocks the ball's
//! predicted path when it heads for the goal; stands in the way of a pass through the area;
//! clears a ball that rests or rolls slowly in the area, toward the open side of the field.
//! It never leaves the area.

use super::go_to;
use crate::playbook::scene::{bounded, face, Scene};
use domain::geometry::closest_point_on_segment;
use domain::{RobotPlan, RobotState, Situation, Skill, Vec2, ROBOT};

/// A ball slower than this (m/s) in our defense area is cleared.
pub const CLEAR_BALL_SPEED: f64 = 0.6;
/// A ball heading for the goal mouth (grown by this, m) within this time (s) is blocked.
const MOUTH_MARGIN: f64 = 0.15;
const SHOT_HORIZON: f64 = 2.0;
/// Clearances go this fast (m/s) ...
const CLEAR_SPEED: f64 = 4.5;
/// ... along the direction (within 70 degrees of straight up the field) that passes farthest
/// from their robots.
const CLEAR_CONE: f64 = 70.0 * std::f64::consts::PI / 180.0;
/// A clearance's line passing this far (m) from their robots is free enough.
const CLEAR_ROOM: f64 = 1.0;
/// The aim kept unless another is this much better (m of room) ...
const CLEAR_KEEP: f64 = 0.3;
/// ... this much once the kicker is this near the ball (m, centre to ball: lining up).
const CLEAR_KEEP_NEAR: f64 = 0.8;
const CLEAR_KICKER_AT: f64 = 0.35;
/// A kicker within this (m) of the ball prefers the directions it stands behind: the score
/// gains this (m of room) times the cosine to its side of the ball.
const CLEAR_KICKER_NEAR: f64 = 1.0;
const CLEAR_ALIGNED: f64 = 0.3;
/// The keeper stands this far (m) from the goal's centre toward the ball. (On the bisector
/// 0.45 m out it let in 50 % of the scripted attacks of `--scenario their-attack`, here 25 %:
/// docs/BENCHMARKS.md.)
const STAND_DISTANCE: f64 = ROBOT.radius + 0.15;

/// An opponent this near the ball (m, centre to centre) controls it: the keeper does not
/// go out to meet it.
const CONTROLLED_BALL: f64 = 0.5;

/// `clear` is the direction a clearance goes (the play keeps it from frame to frame).
pub fn goalkeeper(robot: &RobotState, scene: &Scene, clear: Vec2) -> RobotPlan {
    let field = scene.field;
    let ball = scene.ball;
    let goal = field.our_goal();
    let may_touch = matches!(
        scene.situation,
        Situation::Play | Situation::FreeKick { ours: true } | Situation::Kickoff { ours: true }
    );
    let in_area = field.in_our_defense_area(ball.pos, 0.0);
    if may_touch && in_area && ball.vel.norm() < CLEAR_BALL_SPEED {
        let target = clear_target(scene, ball.pos, clear);
        return RobotPlan {
            id: robot.id,
            skill: Skill::Kick,
            target: ball.pos,
            orientation: face(ball.pos, target),
            kick_target: target,
            kick_speed: CLEAR_SPEED,
            ..RobotPlan::default()
        };
    }
    let half_mouth = field.goal_width / 2.0;
    let penalty = matches!(
        scene.situation,
        Situation::PreparePenalty { ours: false } | Situation::Penalty { ours: false }
    );
    // Their penalty: on the goal line until the kick.
    let line_x = if penalty {
        goal.x + ROBOT.radius * 0.5
    } else {
        goal.x + ROBOT.radius + 0.02
    };
    if let Some(cross) = shot_crossing(scene, line_x, half_mouth + MOUTH_MARGIN) {
        // The point of the ball's path nearest to us, inside the area.
        let end = Vec2::new(line_x, cross.clamp(-half_mouth, half_mouth));
        let block = closest_point_on_segment(robot.pos, ball.pos, end);
        let block = keep_in_area(scene, block);
        // Motion's interception would meet the ball wherever it comes soonest, out of the
        // area too: the keeper goes to the point of the path in the area instead.
        return go_to(robot.id, block, face(block, ball.pos));
    }
    // A ball an opponent is dribbling or chasing is theirs: going out to meet it on its way
    // left the goal empty as they carried it toward the area.
    let opponent_controls = scene
        .theirs()
        .iter()
        .any(|o| (o.pos - ball.pos).norm() < CONTROLLED_BALL);
    if ball.vel.norm() > 0.5 && !opponent_controls {
        if let Some(meet) = meeting_in_area(scene, robot) {
            // A pass or a loose ball through the area: stand in its way there.
            return go_to(robot.id, meet, face(meet, ball.pos));
        }
    }
    let target = stand_point(scene, line_x, penalty);
    go_to(robot.id, target, face(target, ball.pos))
}

/// Where the ball's path crosses the line x = `line_x` (its y), if it gets there within
/// `SHOT_HORIZON` and within `half_width` of the goal's centre.
fn shot_crossing(scene: &Scene, line_x: f64, half_width: f64) -> Option<f64> {
    let ball = scene.ball;
    if ball.vel.x >= -0.3 {
        return None;
    }
    let distance_x = ball.pos.x - line_x;
    if distance_x < -0.05 {
        return None;
    }
    let speed = ball.vel.norm();
    let along = distance_x / (-ball.vel.x / speed);
    let path = scene.world.ball_model.path(speed, ball.phase);
    let t = path.time_to_distance(along)?;
    let y = ball.pos.y + ball.vel.y / speed * along;
    (t <= SHOT_HORIZON && y.abs() <= half_width).then_some(y)
}

/// The first point of the ball's path inside our defense area that the keeper reaches before
/// the ball, if the path runs through the area.
fn meeting_in_area(scene: &Scene, robot: &RobotState) -> Option<Vec2> {
    let ball = scene.ball;
    let speed = ball.vel.norm();
    if speed < 1e-3 {
        return None;
    }
    let direction = ball.vel / speed;
    let path = scene.world.ball_model.path(speed, ball.phase);
    let reach = path.total_distance().min(scene.field.length);
    (1..=30)
        .map(|k| reach * f64::from(k) / 30.0)
        .filter(|&s| scene.field.in_our_defense_area(ball.pos + direction * s, -0.05))
        .find(|&s| {
            path.time_to_distance(s)
                .is_some_and(|t| scene.time_to(robot, ball.pos + direction * s) + 0.1 < t)
        })
        .map(|s| keep_in_area(scene, ball.pos + direction * s))
}

/// Where the keeper stands in open play when no ball comes at the goal (the primary
/// defenders cover what it leaves open).
pub fn keeper_stand(scene: &Scene) -> Vec2 {
    stand_point(scene, scene.field.our_goal().x + ROBOT.radius + 0.02, false)
}

/// On the line from the goal's centre to the first-level threat (the ball, or the receiver of
/// an imminent pass), `STAND_DISTANCE` from the centre, in front of the goal line (the
/// defenders stand on the same line at the edge of the area); at their penalty on the goal
/// line where the bisector of the mouth's angle at the ball meets it.
fn stand_point(scene: &Scene, line_x: f64, on_line: bool) -> Vec2 {
    let field = scene.field;
    let goal = field.our_goal();
    let half = field.goal_width / 2.0;
    let from = if on_line { scene.ball.pos } else { scene.threat.pos };
    if on_line {
        let (left, right) = (Vec2::new(goal.x, half), Vec2::new(goal.x, -half));
        let (dl, dr) = ((left - from).norm(), (right - from).norm());
        // The bisector meets the mouth where it divides it in the ratio of the distances.
        let on_mouth = left + (right - left) * (dl / (dl + dr).max(1e-9));
        return Vec2::new(line_x, bounded(on_mouth.y, -half + ROBOT.radius, half - ROBOT.radius));
    }
    let toward = (from - goal).try_normalize(1e-9).unwrap_or(Vec2::new(1.0, 0.0));
    let mut p = goal + toward * STAND_DISTANCE;
    p.x = p.x.max(line_x);
    p.y = bounded(p.y, -half - ROBOT.radius, half + ROBOT.radius);
    keep_in_area(scene, p)
}

fn keep_in_area(scene: &Scene, p: Vec2) -> Vec2 {
    let field = scene.field;
    let inset = ROBOT.radius;
    let max_x = field.our_goal().x + field.defense_depth - inset;
    let max_y = field.defense_width / 2.0 - inset;
    Vec2::new(
        bounded(p.x, field.our_goal().x + ROBOT.radius * 0.5, max_x),
        bounded(p.y, -max_y, max_y),
    )
}

/// The clearance's direction from `from`, up the field (within `CLEAR_CONE`): among the
/// directions whose line (three metres out) passes at least `CLEAR_ROOM` from their robots,
/// the one most directly away from our goal; else the one that passes farthest from them.
/// The `previous` direction keeps `CLEAR_KEEP` of a lead (`CLEAR_KEEP_NEAR` once the `kicker`
/// is at the ball), and a kicker near the ball prefers the directions it already stands
/// behind (`CLEAR_ALIGNED`): a kicker whose aim swings from frame to frame circles the ball
/// and never kicks (the keeper with a ball at rest in our area cleared it within 3 s in half
/// the trials, its aim moving round by a radian as the opponents came).
pub fn clear_direction(scene: &Scene, from: Vec2, previous: Option<Vec2>, kicker: Option<Vec2>) -> Vec2 {
    let samples = 15;
    // The kicker's side of the ball, seen from the ball toward where it kicks from behind.
    let near = kicker.filter(|k| (k - from).norm() < CLEAR_KICKER_NEAR);
    let behind = near.and_then(|k| (from - k).try_normalize(1e-9));
    let keep = if near.is_some_and(|k| (k - from).norm() < CLEAR_KICKER_AT) {
        CLEAR_KEEP_NEAR
    } else {
        CLEAR_KEEP
    };
    let away = (from - scene.field.our_goal())
        .try_normalize(1e-9)
        .unwrap_or(Vec2::new(1.0, 0.0));
    let score = |direction: Vec2| {
        let target = scene.field.clamp(from + direction * 3.0, 0.3);
        let room = scene
            .theirs()
            .iter()
            .map(|o| domain::geometry::distance_to_segment(o.pos, from, target))
            .fold(f64::INFINITY, f64::min)
            .min(CLEAR_ROOM);
        let aligned = behind.map_or(0.0, |b| CLEAR_ALIGNED * direction.dot(&b));
        room + 0.1 * direction.dot(&away) + aligned
    };
    let best = (0..samples)
        .map(|k| {
            let angle = -CLEAR_CONE + 2.0 * CLEAR_CONE * f64::from(k) / f64::from(samples - 1);
            Vec2::new(angle.cos(), angle.sin())
        })
        .max_by(|a, b| score(*a).total_cmp(&score(*b)))
        .unwrap_or(Vec2::new(1.0, 0.0));
    match previous.filter(|p| p.x.is_finite() && p.y.is_finite() && p.x >= CLEAR_CONE.cos() - 1e-9) {
        Some(p) if score(p) + keep >= score(best) => p,
        _ => best,
    }
}

/// The point three metres out along `direction` from `from`, in the field.
pub fn clear_target(scene: &Scene, from: Vec2, direction: Vec2) -> Vec2 {
    scene.field.clamp(from + direction * 3.0, 0.3)
}
