//! Threats to our goal (the seed's section 5). The first-level threat is where a shot on our
//! goal would come from next: the ball, or, when a pass is imminent, the opponent most likely
//! to receive it (the seed's equation 6), so that the keeper and the primary defenders go to
//! where the ball will be shot from instead of following it across the field. The
//! second-level threats are the other opponents, who could receive from the first-level one:
//! for each, a spot on its line to our goal that blocks its shot, placed so that our reaction
//! time cannot open the line, and the middle of its way from the first-level threat, which
//! blocks the pass; ranked by the seed's four criteria for the secondary defenders to take,
//! best first, each by the nearest free robot (the play's role assignment).
//!
//! The seed writes that the spot on the line to the goal "defends against passes" and the
//! midpoint "against shots"; geometrically the line to the goal is the shot's and the
//! midpoint the pass's, and that is how they are named and ranked here.

use crate::evaluation::shot::{best_shot_among, GoalMouth};
pub use domain::debug::Block;
use domain::rules::BALL_RADIUS;
use domain::{BallState, Field, RobotState, Vec2, ROBOT};
use stack_config::ThreatConfig;
use std::cmp::Ordering;

/// A ball whose way crosses our goal line within this (m) of a post is a shot, not a pass.
const MOUTH_MARGIN: f64 = 0.2;
/// A ball this near an opponent (m, centre to centre) is carried by it: no pass.
const CARRIED: f64 = 0.25;
/// The robot at the first-level threat (the ball's carrier) is the one within this (m) of it.
const AT_THREAT: f64 = 0.3;
/// A shot guard stands at least this far (m, centre to centre) from its opponent ...
const GUARD_DISTANCE: f64 = 0.35;
/// ... and a pass guard is kept only when the pass it blocks is at least this long (m).
const SHORTEST_PASS: f64 = 0.6;
/// A robot blocks a shot whose line passes within this (m) of its centre; the guard keeps
/// the line within this much of its centre while it reacts (the rest is the ball's width).
const BLOCK_MARGIN: f64 = ROBOT.radius;
/// The opponent sidesteps at most this hard while we react (m/s^2).
const SIDESTEP_ACCEL: f64 = 3.0;
/// Their pass and shot speeds (m/s) for the time an opponent needs to shoot.
const PASS_SPEED: f64 = 4.0;
const SHOT_SPEED: f64 = 6.0;

/// Where the first-level threat comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ThreatSource {
    #[default]
    Ball,
    /// The opponent (its id) about to receive an imminent pass.
    Receiver(u8),
}

/// The most immediate threat of a shot on our goal, and where it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstThreat {
    pub pos: Vec2,
    pub source: ThreatSource,
}

impl FirstThreat {
    pub fn ball(pos: Vec2) -> FirstThreat {
        FirstThreat {
            pos,
            source: ThreatSource::Ball,
        }
    }
}

/// The seed's risk of receiving (equation 6): `-|d| / |v| * (1 + c (1 - cos theta))`, d from
/// the ball to the opponent, v the ball's velocity, theta the angle between them. Greater
/// (nearer zero) for an opponent near the ball and ahead of its way. A ball at rest has no
/// receiver: minus infinity.
pub fn risk_of_receiving(ball: Vec2, ball_vel: Vec2, opponent: Vec2, c: f64) -> f64 {
    let speed = ball_vel.norm();
    if speed.is_nan() || speed <= 1e-9 {
        return f64::NEG_INFINITY;
    }
    let d = opponent - ball;
    let distance = d.norm();
    let cos = if distance > 1e-9 {
        d.dot(&ball_vel) / (distance * speed)
    } else {
        1.0
    };
    -(distance / speed) * (1.0 + c * (1.0 - cos))
}

/// The first-level threat: the ball, unless a pass is imminent (the ball rolls at least
/// `pass_min_speed`, no opponent carries it, not toward our goal's mouth, and the opponent
/// ahead of it with the highest risk of receiving is above `imminent_risk`); then that
/// opponent. Opponents behind
/// the ball (its passer) do not receive it: near the ball, equation 6 would rate them high.
pub fn first_level_threat(
    ball: &BallState,
    theirs: &[RobotState],
    field: &Field,
    config: &ThreatConfig,
) -> FirstThreat {
    let at_ball = FirstThreat::ball(ball.pos);
    let speed = ball.vel.norm();
    // A ball on an opponent's dribbler, or pushed ahead of it, is carried, not passed.
    let carried = theirs.iter().any(|o| (o.pos - ball.pos).norm() < CARRIED);
    if speed.is_nan() || speed < config.pass_min_speed || carried || heads_at_our_goal(ball, field) {
        return at_ball;
    }
    theirs
        .iter()
        .filter(|o| (o.pos - ball.pos).dot(&ball.vel) > 0.0)
        .map(|o| (o, risk_of_receiving(ball.pos, ball.vel, o.pos, config.receive_risk_c)))
        .filter(|(_, risk)| *risk > config.imminent_risk)
        .max_by(|(a, ra), (b, rb)| ra.total_cmp(rb).then(b.id.cmp(&a.id)))
        .map_or(at_ball, |(o, _)| FirstThreat {
            pos: o.pos,
            source: ThreatSource::Receiver(o.id),
        })
}

/// Whether the ball's way crosses our goal line within the mouth (and a margin).
fn heads_at_our_goal(ball: &BallState, field: &Field) -> bool {
    let goal_x = field.our_goal().x;
    if ball.vel.x >= 0.0 || ball.pos.x <= goal_x {
        return false;
    }
    let t = (goal_x - ball.pos.x) / ball.vel.x;
    let y = ball.pos.y + ball.vel.y * t;
    y.abs() <= field.goal_width / 2.0 + MOUTH_MARGIN
}

/// A place to defend a second-level threat from, with what ranks it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guard {
    pub opponent: u8,
    pub block: Block,
    pub pos: Vec2,
    /// The opponent is within `near_goal_m` of our goal line.
    pub near: bool,
    /// Its widest open angle on our goal (rad), past their own robots and our keeper.
    pub open_angle: f64,
    /// The pass to it and its shot from there (s).
    pub time_to_shoot: f64,
}

/// What the second-level threats are judged on.
pub struct ThreatScene<'a> {
    pub field: &'a Field,
    pub first: FirstThreat,
    pub theirs: &'a [RobotState],
    /// Their goalkeeper's id (never a threat to our goal).
    pub their_keeper: u8,
    /// Our goalkeeper's place, if it plays: it shadows part of every shot.
    pub our_keeper: Option<Vec2>,
    pub config: &'a ThreatConfig,
}

/// Every second-level guard, best first: for each opponent on the field that is not their
/// keeper nor at the first-level threat, its shot guard and (for a pass long enough to cut)
/// its pass guard, ranked by `rank`.
pub fn second_level_guards(scene: &ThreatScene) -> Vec<Guard> {
    let field = scene.field;
    let mouth = GoalMouth::ours(field);
    let goal = field.our_goal();
    let first = scene.first;
    let mut guards = Vec::with_capacity(2 * scene.theirs.len());
    for o in scene.theirs {
        let at_threat = match first.source {
            ThreatSource::Receiver(id) => id == o.id,
            ThreatSource::Ball => (o.pos - first.pos).norm() < AT_THREAT,
        };
        if o.id == scene.their_keeper || at_threat || !field.contains(o.pos, 0.0) {
            continue;
        }
        let others = scene.theirs.iter().filter(|r| r.id != o.id).map(|r| r.pos);
        let open_angle = best_shot_among(
            o.pos,
            &mouth,
            others.chain(scene.our_keeper),
            ROBOT.radius + BALL_RADIUS,
        )
        .map_or(0.0, |s| s.open_angle);
        let pass = (o.pos - first.pos).norm();
        let time_to_shoot = pass / PASS_SPEED + (goal - o.pos).norm() / SHOT_SPEED;
        let near = o.pos.x - goal.x < scene.config.near_goal_m;
        let guard = |block, pos| Guard {
            opponent: o.id,
            block,
            pos: keep_out(field, pos),
            near,
            open_angle,
            time_to_shoot,
        };
        guards.push(guard(Block::Shot, shot_guard(field, o, scene.config.reaction_s)));
        if pass >= SHORTEST_PASS {
            guards.push(guard(Block::Pass, 0.5 * (o.pos + first.pos)));
        }
    }
    let enough = scene.config.open_angle_enough_rad;
    guards.sort_by(|a, b| rank(a, b, enough));
    guards
}

/// The seed's order, best first: an opponent near our goal; a guard that blocks a shot; a
/// wider open angle (up to `enough`: wider ones are equal); a sooner shot. Then by id, so
/// that equal guards keep one order.
pub fn rank(a: &Guard, b: &Guard, enough: f64) -> Ordering {
    let blocks_shot = |g: &Guard| g.block == Block::Shot;
    b.near
        .cmp(&a.near)
        .then(blocks_shot(b).cmp(&blocks_shot(a)))
        .then(b.open_angle.min(enough).total_cmp(&a.open_angle.min(enough)))
        .then(a.time_to_shoot.total_cmp(&b.time_to_shoot))
        .then(a.opponent.cmp(&b.opponent))
}

/// The spot on `opponent`'s line to our goal's centre that keeps the line blocked while we
/// react: in `reaction_s` the opponent sidesteps by delta (its speed across the line and
/// `SIDESTEP_ACCEL`), which moves the line at distance s from it by delta (L - s) / L; the
/// guard stands where that stays within `BLOCK_MARGIN`, and at least `GUARD_DISTANCE` off.
/// (Once it reacts it needs less than the opponent's move: it is nearer the goal, where the
/// line moves less.) Kept where a defender may stand.
pub fn shot_guard(field: &Field, opponent: &RobotState, reaction_s: f64) -> Vec2 {
    let goal = field.our_goal();
    let to_goal = goal - opponent.pos;
    let length = to_goal.norm();
    let Some(toward) = to_goal.try_normalize(1e-9) else {
        return goal;
    };
    let across = opponent.vel - toward * opponent.vel.dot(&toward);
    let sidestep = across.norm() * reaction_s + 0.5 * SIDESTEP_ACCEL * reaction_s * reaction_s;
    let reacting = if sidestep > BLOCK_MARGIN {
        length * (1.0 - BLOCK_MARGIN / sidestep)
    } else {
        0.0
    };
    keep_out(field, opponent.pos + toward * reacting.max(GUARD_DISTANCE).min(length))
}

/// `p` in the field and out of both defense areas (where a defender may stand).
fn keep_out(field: &Field, p: Vec2) -> Vec2 {
    field.outside_defense_areas(field.clamp(p, ROBOT.radius), ROBOT.radius + 0.06)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_world::robots;

    /// Their robots standing at (x, y), numbered from 0.
    fn theirs(at: &[(f64, f64)]) -> Vec<RobotState> {
        let numbered: Vec<(u8, f64, f64)> = at.iter().enumerate().map(|(i, &(x, y))| (i as u8, x, y)).collect();
        robots(&numbered)
    }

    fn moving(x: f64, y: f64, vx: f64, vy: f64) -> BallState {
        BallState {
            pos: Vec2::new(x, y),
            vel: Vec2::new(vx, vy),
            ..BallState::default()
        }
    }

    /// Equation 6 ranks an opponent higher the nearer the ball it is and the more squarely
    /// ahead of the ball's way.
    #[test]
    fn the_risk_of_receiving_grows_with_nearness_and_with_being_ahead_of_the_ball() {
        let ball = Vec2::zeros();
        let v = Vec2::new(3.0, 0.0);
        let risk = |x: f64, y: f64| risk_of_receiving(ball, v, Vec2::new(x, y), 10.0);
        // Straight ahead: nearer is riskier.
        assert!(risk(1.0, 0.0) > risk(2.0, 0.0));
        // At the same distance: more squarely ahead is riskier.
        assert!(risk(2.0, 0.0) > risk(2.0f64.sqrt(), 2.0f64.sqrt()));
        assert!(risk(2.0f64.sqrt(), 2.0f64.sqrt()) > risk(0.0, 2.0));
        // Equation 6 itself: 2 m straight ahead at 3 m/s; 2 m square to the way.
        assert!((risk(2.0, 0.0) + 2.0 / 3.0).abs() < 1e-12);
        assert!((risk(0.0, 2.0) + 2.0 / 3.0 * 11.0).abs() < 1e-12);
        // A faster ball makes every opponent riskier; a resting one none.
        assert!(risk_of_receiving(ball, 2.0 * v, Vec2::new(2.0, 0.0), 10.0) > risk(2.0, 0.0));
        assert_eq!(
            risk_of_receiving(ball, Vec2::zeros(), Vec2::new(1.0, 0.0), 10.0),
            f64::NEG_INFINITY
        );
    }

    fn check_first(ball: BallState, at: &[(f64, f64)], expect: ThreatSource) {
        let theirs = theirs(at);
        let threat = first_level_threat(&ball, &theirs, &Field::division_b(), &ThreatConfig::default());
        assert_eq!(threat.source, expect, "{ball:?} among {at:?}");
        let expected_pos = match expect {
            ThreatSource::Ball => ball.pos,
            ThreatSource::Receiver(id) => theirs.iter().find(|o| o.id == id).unwrap().pos,
        };
        assert_eq!(threat.pos, expected_pos);
    }

    /// The first-level threat is the ball unless a pass is imminent: then the opponent it
    /// goes to. `world` numbers their robots from 0.
    #[test]
    fn the_first_level_threat_is_the_receiver_of_an_imminent_pass_else_the_ball() {
        // A pass across our half at 3 m/s toward robot 1, 2 m ahead of it.
        let pass = moving(-1.0, 1.5, 0.0, -3.0);
        check_first(
            pass,
            &[(-1.0, 2.0), (-1.0, -0.5), (1.0, -0.5)],
            ThreatSource::Receiver(1),
        );
        // The passer behind the ball does not receive it; nobody ahead: the ball.
        check_first(pass, &[(-1.0, 1.7)], ThreatSource::Ball);
        // A ball pushed ahead of its dribbler is carried, not passed.
        check_first(pass, &[(-1.0, 1.62), (-1.0, -0.5)], ThreatSource::Ball);
        // A ball too slow, or going at our goal, or with nobody near its way in time: the ball.
        check_first(moving(-1.0, 1.5, 0.0, -0.3), &[(-1.0, -0.5)], ThreatSource::Ball);
        check_first(moving(-2.0, 0.0, -3.0, 0.1), &[(-4.0, 0.0)], ThreatSource::Ball);
        check_first(pass, &[(2.0, 1.5)], ThreatSource::Ball);
        // A passer just off a fast ball, behind it, does not receive it (near the ball,
        // equation 6 alone would rate it high).
        check_first(moving(-1.0, 1.5, 0.0, -6.0), &[(-1.0, 1.8)], ThreatSource::Ball);
        // Straight ahead but too far to receive soon (6 m at 3 m/s: below the threshold); at
        // 3 m it is the receiver.
        check_first(moving(2.0, 2.0, -3.0, 0.0), &[(-4.0, 2.0)], ThreatSource::Ball);
        check_first(moving(2.0, 2.0, -3.0, 0.0), &[(-1.0, 2.0)], ThreatSource::Receiver(0));
        // Of two ahead, the one more squarely in the way.
        check_first(pass, &[(-0.3, -0.5), (-1.0, -1.0)], ThreatSource::Receiver(1));
    }

    fn guards_for(first: FirstThreat, at: &[(f64, f64)]) -> Vec<Guard> {
        let field = Field::division_b();
        second_level_guards(&ThreatScene {
            field: &field,
            first,
            theirs: &theirs(at),
            their_keeper: 99,
            our_keeper: None,
            config: &ThreatConfig::default(),
        })
    }

    /// The seed's four criteria in order: near our goal first; then guards that block a shot
    /// before those that block a pass; then the wider open angle (wider than enough counts
    /// equal); then the sooner shot.
    #[test]
    fn second_level_guards_rank_by_the_seeds_four_criteria_in_order() {
        let g = |opponent, block, near, open_angle, time_to_shoot| Guard {
            opponent,
            block,
            pos: Vec2::zeros(),
            near,
            open_angle,
            time_to_shoot,
        };
        let enough = 0.15;
        let order = |a: Guard, b: Guard| rank(&a, &b, enough);
        // Near beats everything after it.
        assert_eq!(
            order(g(1, Block::Pass, true, 0.0, 9.0), g(2, Block::Shot, false, 1.0, 0.1)),
            Ordering::Less
        );
        // Then a shot guard beats a pass guard of a wider angle and a sooner shot.
        assert_eq!(
            order(g(1, Block::Shot, true, 0.01, 9.0), g(2, Block::Pass, true, 1.0, 0.1)),
            Ordering::Less
        );
        // Then the wider angle, up to enough.
        assert_eq!(
            order(g(1, Block::Shot, true, 0.12, 9.0), g(2, Block::Shot, true, 0.05, 0.1)),
            Ordering::Less
        );
        // Both wider than enough: the sooner shot.
        assert_eq!(
            order(g(1, Block::Shot, true, 0.2, 9.0), g(2, Block::Shot, true, 0.9, 0.1)),
            Ordering::Greater
        );
        // On a scene: robot 0 in our half, robot 1 far in theirs; the ball at robot 2.
        let guards = guards_for(
            FirstThreat::ball(Vec2::new(0.5, 2.0)),
            &[(-2.0, -1.0), (3.0, -1.0), (0.5, 2.1)],
        );
        let listed: Vec<(u8, Block)> = guards.iter().map(|g| (g.opponent, g.block)).collect();
        assert_eq!(
            listed,
            [(0, Block::Shot), (0, Block::Pass), (1, Block::Shot), (1, Block::Pass)],
            "the ball's carrier is no second-level threat"
        );
    }

    /// A shot guard is on the opponent's line to our goal: near a standing opponent, farther
    /// toward our goal from one moving across the line (so that the line stays blocked while
    /// we react); a pass guard is halfway along the pass.
    #[test]
    fn a_shot_guard_stands_on_the_line_to_our_goal_farther_back_from_an_opponent_moving_across() {
        let field = Field::division_b();
        let goal = field.our_goal();
        let standing = RobotState {
            pos: Vec2::new(-1.5, 1.5),
            ..RobotState::default()
        };
        let toward = (goal - standing.pos).normalize();
        let across = RobotState {
            vel: Vec2::new(-toward.y, toward.x) * 2.0,
            ..standing
        };
        let on_line = |p: Vec2| domain::geometry::distance_to_segment(p, standing.pos, goal) < 1e-9;
        let still = shot_guard(&field, &standing, 0.1);
        let moving = shot_guard(&field, &across, 0.1);
        assert!(on_line(still) && on_line(moving), "{still:?} {moving:?}");
        assert!(((still - standing.pos).norm() - GUARD_DISTANCE).abs() < 1e-9);
        assert!((moving - standing.pos).norm() > (still - standing.pos).norm() + 0.3);
        // No reaction time: it may stand close again.
        assert!(((shot_guard(&field, &across, 0.0) - standing.pos).norm() - GUARD_DISTANCE).abs() < 1e-9);
        let first = FirstThreat::ball(Vec2::new(1.5, -1.5));
        let guards = guards_for(first, &[(-1.5, 1.5)]);
        let pass = guards.iter().find(|g| g.block == Block::Pass).unwrap();
        assert!((pass.pos - Vec2::new(0.0, 0.0)).norm() < 1e-9, "{pass:?}");
    }
}
