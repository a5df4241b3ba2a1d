//! The rules as constraints on motion (ssl-protocols.md "Field dimensions", algorithms.md
//! section 8): HALT stops, STOP caps the speed and keeps the ball at a distance, their set
//! pieces keep the ball at a distance until it is in play (then the world's situation is
//! normal play: `domain::BallInPlay`, followed by the estimator), the defense areas and the
//! field walls bound where a robot may go. `Rules` is what one frame asks; `legal_target` moves a target
//! where it is allowed; the avoidance checks the way there against the same rules.

use domain::geometry::{closest_point_on_segment, distance_to_segment};
use domain::rules::{STOP_BALL_DISTANCE, STOP_MAX_SPEED};
use domain::{BallState, RobotState, Situation, Vec2, World, ROBOT};

/// The robot's radius, which every margin below starts from.
pub const ROBOT_RADIUS: f64 = ROBOT.radius;
/// The STOP speed limit with a margin that keeps noisy estimates and tracking under it.
pub const STOP_SPEED: f64 = STOP_MAX_SPEED - 0.2;
/// STOP and their free kicks: the rules' distance between the robot and the ball, read
/// strictly (from the robot's hull to the ball's surface), as a distance between centres.
pub const BALL_KEEP_OFF: f64 = STOP_BALL_DISTANCE + ROBOT.ball_contact_distance();
/// Targets keep a little more than that (strategy places robots 0.65 m away).
pub const BALL_TARGET_DISTANCE: f64 = BALL_KEEP_OFF + 0.04;
/// Defense areas: a robot that may not enter keeps its whole hull outside; targets keep this
/// much more (centre outside the area grown by it).
pub const DEFENSE_TARGET_MARGIN: f64 = ROBOT_RADIUS + 0.05;
/// ... and trajectories keep the centre outside the area grown by this: 3 cm for tracking
/// errors (1 cm was measured too little in the closed-loop passes).
pub const DEFENSE_PATH_MARGIN: f64 = ROBOT_RADIUS + 0.03;
/// Targets keep the centre this far inside the walls (the run-off area is allowed).
pub const WALL_TARGET_MARGIN: f64 = ROBOT_RADIUS + 0.05;
/// ... and trajectories this far.
pub const WALL_PATH_MARGIN: f64 = ROBOT_RADIUS + 0.01;
/// Trajectories keep the centre this far from our goal's walls (the goalkeeper's), less than
/// from the field's: a ball resting at a post is collected with the centre 0.11 m from it.
pub const GOAL_WALL_PATH_MARGIN: f64 = ROBOT_RADIUS + 0.005;

/// What the rules ask of our robots in one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rules {
    /// HALT (or a stale world): no robot moves.
    pub halt: bool,
    /// The speed cap of the STOP rules, if they apply.
    pub speed_cap: Option<f64>,
    /// The ball every robot keeps `BALL_KEEP_OFF` from (STOP, their ball placement, or their
    /// set piece whose ball is not in play yet). Not during our own ball placement: our placer
    /// must get it.
    pub keep_off_ball: Option<BallState>,
    /// Their ball placement: we keep `BALL_KEEP_OFF` from the line between the ball and the
    /// placement position as well (ball, position).
    pub keep_off_line: Option<(Vec2, Vec2)>,
}

impl Rules {
    pub fn new(world: &World) -> Rules {
        let situation = world.game.situation;
        let ours_placing = situation == Situation::BallPlacement { ours: true };
        let keep_off = !ours_placing && situation.keep_off_ball();
        let keep_off_line = match (situation, world.ball, world.game.designated_position) {
            (Situation::BallPlacement { ours: false }, Some(ball), Some(spot)) => Some((ball.pos, spot)),
            _ => None,
        };
        Rules {
            halt: world.stale || situation == Situation::Halt,
            speed_cap: situation.stop_rules_apply().then_some(STOP_SPEED),
            keep_off_ball: if keep_off { world.ball } else { None },
            keep_off_line,
        }
    }

    pub fn max_speed(&self, configured: f64) -> f64 {
        self.speed_cap.map_or(configured, |cap| configured.min(cap))
    }
}

/// Whether the robot may be inside our defense area (the goalkeeper only; theirs never).
fn may_enter_our_area(robot: &RobotState, world: &World) -> bool {
    robot.id == world.game.our_goalkeeper
}

/// Keeps the target legal: inside the walls, outside the defense areas (ours only for the
/// goalkeeper, theirs always), and `BALL_TARGET_DISTANCE` from the ball while it must be kept
/// off (from the whole line to the placement position during their ball placement). When the
/// constraints conflict (a ball near an area corner), the legal point nearest to the target
/// on the circle around the kept-off point is taken.
pub fn legal_target(target: Vec2, robot: &RobotState, world: &World, rules: &Rules) -> Vec2 {
    let target = if target.x.is_finite() && target.y.is_finite() {
        target
    } else {
        robot.pos
    };
    let bounded = |p: Vec2| bounded(p, robot, world, WALL_TARGET_MARGIN);
    let t = bounded(target);
    // What is kept off: a point (the ball) or a segment (their placement).
    let (a, b) = match (rules.keep_off_line, rules.keep_off_ball) {
        (Some(line), _) => line,
        (None, Some(ball)) => (ball.pos, ball.pos),
        (None, None) => return t,
    };
    let far_enough = |p: Vec2| distance_to_segment(p, a, b) >= BALL_TARGET_DISTANCE - 1e-9;
    if far_enough(t) {
        return t;
    }
    let nearest = closest_point_on_segment(t, a, b);
    let away = (t - nearest)
        .try_normalize(1e-9)
        .or_else(|| (robot.pos - nearest).try_normalize(1e-9))
        .unwrap_or(Vec2::new(-1.0, 0.0));
    let pushed = bounded(nearest + away * BALL_TARGET_DISTANCE);
    if far_enough(pushed) {
        return pushed;
    }
    // Around the kept-off point, the legal point nearest to the wanted target.
    const DIRECTIONS: usize = 32;
    (0..DIRECTIONS)
        .map(|k| {
            let angle = k as f64 * std::f64::consts::TAU / DIRECTIONS as f64;
            bounded(nearest + Vec2::new(angle.cos(), angle.sin()) * BALL_TARGET_DISTANCE)
        })
        .filter(|p| far_enough(*p))
        .min_by(|a, b| (a - target).norm().total_cmp(&(b - target).norm()))
        .unwrap_or(pushed)
}

/// `p` within the walls less `wall_margin` and out of the defense areas it may not enter.
fn bounded(p: Vec2, robot: &RobotState, world: &World, wall_margin: f64) -> Vec2 {
    let field = &world.field;
    let (wall_x, wall_y) = (field.wall_x() - wall_margin, field.wall_y() - wall_margin);
    let p = Vec2::new(p.x.clamp(-wall_x, wall_x), p.y.clamp(-wall_y, wall_y));
    if may_enter_our_area(robot, world) && field.in_our_defense_area(p, 0.0) {
        // The goalkeeper keeps its place in our area (never in theirs).
        p
    } else {
        field.outside_defense_areas(p, DEFENSE_TARGET_MARGIN)
    }
}

/// The target of a robot driving through the ball (a kick, a touch): as near the walls as its
/// trajectories may go, so that a ball by a wall is reached, where `legal_target`'s wider
/// margin would stop it short.
pub fn through_ball_target(target: Vec2, robot: &RobotState, world: &World) -> Vec2 {
    let target = if target.x.is_finite() && target.y.is_finite() {
        target
    } else {
        robot.pos
    };
    bounded(target, robot, world, WALL_PATH_MARGIN)
}

/// Where a robot inside the kept-off zone heads first: straight out of it, away from the ball
/// (or their placement's line), to the nearest legal point at the target distance; by a line
/// or in a corner, the legal point nearest to straight out. Outside the zone, `target` itself.
/// Going for a target on the far side from inside would pass the ball closer than the rules
/// allow; from outside, the trajectories keep off the zone all the way round.
pub fn way_out(target: Vec2, robot: &RobotState, world: &World, rules: &Rules) -> Vec2 {
    let (a, b) = match (rules.keep_off_line, rules.keep_off_ball) {
        (Some(line), _) => line,
        (None, Some(ball)) => (ball.pos, ball.pos),
        (None, None) => return target,
    };
    let nearest = closest_point_on_segment(robot.pos, a, b);
    let from_zone = robot.pos - nearest;
    if from_zone.norm() >= crate::BALL_CLEARANCE {
        return target;
    }
    let away = from_zone
        .try_normalize(1e-9)
        .or_else(|| (nearest - target).try_normalize(1e-9))
        .unwrap_or(Vec2::new(-1.0, 0.0));
    legal_target(nearest + away * BALL_TARGET_DISTANCE, robot, world, rules)
}

/// Whether the robot may stand at `p`: `legal_target` leaves it where it is (walls, defense
/// areas; the ball is not considered).
pub fn may_stand(p: Vec2, robot: &RobotState, world: &World) -> bool {
    let open = Rules {
        halt: false,
        speed_cap: None,
        keep_off_ball: None,
        keep_off_line: None,
    };
    (legal_target(p, robot, world, &open) - p).norm() < 1e-6
}

/// The defense areas the robot may not enter, grown by `m` (m).
pub fn forbidden_areas_grown(robot: &RobotState, world: &World, m: f64) -> impl Iterator<Item = (Vec2, Vec2)> {
    let field = world.field;
    let half_y = field.defense_width / 2.0 + m;
    let front = field.length / 2.0 - field.defense_depth - m;
    // Unbounded behind the goal line: the goal and the run-off behind the area belong to it.
    let far = field.length;
    let ours = (Vec2::new(-far, -half_y), Vec2::new(-front, half_y));
    let theirs = (Vec2::new(front, -half_y), Vec2::new(far, half_y));
    let keeper = may_enter_our_area(robot, world);
    (!keeper).then_some(ours).into_iter().chain(std::iter::once(theirs))
}

/// Our goal's walls as boxes grown by `m` (m) beyond their faces, for the robot that may enter
/// our area: for every other robot, and for their goal, the areas' boxes (which run on behind
/// the goal lines) hold the walls already.
pub fn goal_walls_grown(robot: &RobotState, world: &World, m: f64) -> impl Iterator<Item = (Vec2, Vec2)> {
    let grow = domain::field::GOAL_WALL_THICKNESS / 2.0 + m;
    let walls = may_enter_our_area(robot, world).then(|| world.field.goal_walls(-1.0));
    walls.into_iter().flatten().map(move |(a, b)| {
        (
            Vec2::new(a.x.min(b.x) - grow, a.y.min(b.y) - grow),
            Vec2::new(a.x.max(b.x) + grow, a.y.max(b.y) + grow),
        )
    })
}

/// At most this many boxes keep a robot out: two defense areas, or one and our goal's walls.
const MAX_KEEP_OUT_BOXES: usize = 4;

/// The boxes (min, max) the robot's centre must keep out of: the defense areas it may not
/// enter grown by `area_margin`, our goal's walls by `wall_margin` (m). In a vector sized up
/// front: collected from the chained iterators it grew once per robot, three times a frame,
/// and the reallocations were 8 % of motion's instructions.
pub fn keep_out_boxes(robot: &RobotState, world: &World, area_margin: f64, wall_margin: f64) -> Vec<(Vec2, Vec2)> {
    let mut boxes = Vec::with_capacity(MAX_KEEP_OUT_BOXES);
    boxes.extend(forbidden_areas_grown(robot, world, area_margin));
    boxes.extend(goal_walls_grown(robot, world, wall_margin));
    boxes
}

/// The rectangle the robot's centre must stay in (the walls).
pub fn allowed_region(world: &World) -> (Vec2, Vec2) {
    let field = &world.field;
    let hx = field.wall_x() - WALL_PATH_MARGIN;
    let hy = field.wall_y() - WALL_PATH_MARGIN;
    (Vec2::new(-hx, -hy), Vec2::new(hx, hy))
}
