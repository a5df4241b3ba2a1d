//! Tactic detection (seed section 4.1): for every opponent, how well each defending tactic
//! explains where it stands, P(p | M_t, W), and the tactic that explains it best once that
//! probability clears the tactic's threshold alpha_t. The models are our own (the seed does not
//! publish its formulas), products of smooth terms in distances shaped after the rules and the
//! usual SSL roles (`../shared/docs/algorithms.md` section 6):
//! - goalkeeper: inside its defense area, on the line from the ball to its goal;
//! - primary defense: on the perimeter of its defense area, covering that line (two or three
//!   defenders stand side by side, so the line term is wide);
//! - mark: 0.15-1 m from one of our robots, on its side toward the ball or their goal;
//! - wall: about the free-kick distance from the ball, between the ball and their goal.
//!
//! Goalkeeper and primary defense follow the ball; mark and wall follow our robots. Pure: the
//! world and the time come in, the smoothed probabilities are the only state.

use super::pass::{is_finite, logistic, signed_distance_to_box, their_defense_area};
pub use domain::debug::{OpponentTactic, TacticOdds, TacticShown};
use domain::geometry::{cross, distance_to_segment};
use domain::{RobotState, Vec2, World};
use std::collections::BTreeMap;

/// The models' shapes (m) and the thresholds alpha_t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TacticModels {
    /// Across the line from the ball to their goal: a goalkeeper within about this ...
    pub keeper_line: f64,
    /// ... primary defenders (side by side) within about this.
    pub defense_line: f64,
    /// Primary defenders stand this far outside their defense area, give or take `defense_spread`.
    pub defense_offset: f64,
    pub defense_spread: f64,
    /// A mark stands between these distances of the robot it follows ...
    pub mark_near: f64,
    pub mark_far: f64,
    /// ... which is not our robot nearest the ball within this (m): that one is walled.
    pub taker_distance: f64,
    /// A wall stands about this far from the ball, give or take `wall_spread`, and within
    /// `wall_line` of the line from the ball to their goal (a wall of several spreads across).
    pub wall_distance: f64,
    pub wall_spread: f64,
    pub wall_line: f64,
    /// alpha_t: a tactic is detected only above this probability.
    pub threshold: f64,
    /// The probabilities are smoothed over this time constant (s) ...
    pub smoothing: f64,
    /// ... and a moving robot is also judged where its velocity takes it this far ahead (s):
    /// one on its way to its place runs that place's tactic already.
    pub lookahead: f64,
}

impl Default for TacticModels {
    fn default() -> Self {
        TacticModels {
            keeper_line: 0.15,
            defense_line: 0.45,
            defense_offset: 0.12,
            defense_spread: 0.15,
            mark_near: 0.15,
            mark_far: 1.0,
            taker_distance: 0.6,
            wall_distance: 0.65,
            wall_spread: 0.15,
            wall_line: 0.45,
            threshold: 0.3,
            smoothing: 0.1,
            lookahead: 0.5,
        }
    }
}

/// The odds of an opponent at `p` in the world `world` (our frame: their goal at +x).
pub fn tactic_odds(p: Vec2, world: &World, models: &TacticModels) -> TacticOdds {
    let field = &world.field;
    let goal = Vec2::new(field.half_length(), 0.0);
    let ball = world.ball.map_or(Vec2::zeros(), |b| b.pos);
    let area = their_defense_area(field);
    let into_area = -signed_distance_to_box(p, area);
    let off_line = distance_to_segment(p, ball, goal);
    let goalkeeper = logistic(into_area / 0.03) * bell(off_line / models.keeper_line);
    let primary_defense = logistic(-into_area / 0.03)
        * bell((-into_area - models.defense_offset) / models.defense_spread)
        * bell(off_line / models.defense_line);
    // Our robot at the ball (a free kick's taker) is walled, not marked.
    let taker = world
        .ours
        .iter()
        .filter(|r| is_finite(r.pos) && (r.pos - ball).norm() < models.taker_distance)
        .min_by(|a, b| (a.pos - ball).norm().total_cmp(&(b.pos - ball).norm()))
        .map(|r| r.id);
    let (mark, marked) = world
        .ours
        .iter()
        .filter(|r| is_finite(r.pos) && Some(r.id) != taker)
        .map(|r| (mark_odds(p, r, ball, goal, models), Some(r.id)))
        .fold((0.0, None), |best, m| if m.0 > best.0 { m } else { best });
    let from_ball = p - ball;
    let toward_goal = (goal - ball).try_normalize(1e-9).unwrap_or(Vec2::x());
    let wall = bell((from_ball.norm() - models.wall_distance) / models.wall_spread)
        * logistic(from_ball.dot(&toward_goal) / 0.1)
        * bell(cross(from_ball, toward_goal).abs() / models.wall_line);
    TacticOdds {
        goalkeeper,
        primary_defense,
        mark,
        marked,
        wall,
    }
}

/// The odds of an opponent where it is and where it will be `models.lookahead` ahead at its
/// velocity, the better of the two for each tactic.
pub fn robot_tactic_odds(robot: &RobotState, world: &World, models: &TacticModels) -> TacticOdds {
    let here = tactic_odds(robot.pos, world, models);
    let ahead = robot.pos + robot.vel * models.lookahead;
    if is_finite(ahead) && ahead != robot.pos {
        here.max(&tactic_odds(ahead, world, models))
    } else {
        here
    }
}

/// A mark of `robot`: within the distance window, on its side toward the ball or their goal.
fn mark_odds(p: Vec2, robot: &RobotState, ball: Vec2, goal: Vec2, models: &TacticModels) -> f64 {
    let offset = p - robot.pos;
    let d = offset.norm();
    let window = logistic((d - models.mark_near) / 0.03) * logistic((models.mark_far - d) / 0.1);
    let side = |to: Vec2| {
        let towards = (to - robot.pos).try_normalize(1e-9);
        match (offset.try_normalize(1e-9), towards) {
            (Some(u), Some(v)) => u.dot(&v),
            _ => -1.0,
        }
    };
    window * logistic((side(ball).max(side(goal)) - 0.3) / 0.15)
}

/// Every opponent's odds, smoothed over frames, and its detected tactic.
#[derive(Debug, Clone, Default)]
pub struct TacticDetector {
    models: TacticModels,
    /// Each opponent's smoothed odds by id (an opponent unseen for a frame starts afresh).
    odds: BTreeMap<u8, TacticOdds>,
    /// The last update's time (s).
    last: Option<f64>,
}

impl TacticDetector {
    pub fn new(models: TacticModels) -> TacticDetector {
        TacticDetector {
            models,
            ..TacticDetector::default()
        }
    }

    /// Takes in the world at time `now` (s) and gives each opponent seen its smoothed odds and
    /// detected tactic. The first frame, or one after a gap of a second or more, starts the
    /// smoothing afresh.
    pub fn update(&mut self, world: &World, now: f64) -> Vec<TacticShown> {
        let dt = self.last.map_or(f64::INFINITY, |t| now - t);
        self.last = Some(now);
        let fresh = !(0.0..1.0).contains(&dt);
        let weight = if fresh {
            1.0
        } else {
            1.0 - (-dt / self.models.smoothing.max(1e-6)).exp()
        };
        let models = self.models;
        self.odds.retain(|id, _| world.theirs.iter().any(|r| r.id == *id));
        world
            .theirs
            .iter()
            .filter(|r| is_finite(r.pos))
            .map(|r| {
                let now_odds = robot_tactic_odds(r, world, &models);
                let odds = match self.odds.get(&r.id) {
                    Some(old) if !fresh => old.blend(&now_odds, weight),
                    _ => now_odds,
                };
                self.odds.insert(r.id, odds);
                TacticShown {
                    id: r.id,
                    odds,
                    detected: odds.detected(models.threshold),
                }
            })
            .collect()
    }

    /// The smoothed odds of opponent `id`, if it was seen.
    pub fn odds(&self, id: u8) -> Option<&TacticOdds> {
        self.odds.get(&id)
    }
}

/// e^(-x^2 / 2): 1 at 0, 0.61 at 1, 0.14 at 2.
fn bell(x: f64) -> f64 {
    (-0.5 * x * x).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Our free kick in their half (Division B, their goal at x = 4.5): the ball, our robots
    /// and theirs as (id, x, y).
    fn world(ball: Vec2, ours: &[(u8, f64, f64)], theirs: &[(u8, Vec2)]) -> World {
        let theirs: Vec<(u8, f64, f64)> = theirs.iter().map(|&(id, p)| (id, p.x, p.y)).collect();
        crate::test_world::world(ball, ours, &theirs)
    }

    /// The tactic detected for an opponent standing at `at`.
    fn check(ball: Vec2, ours: &[(u8, f64, f64)], at: Vec2, expect: Option<OpponentTactic>) {
        let world = world(ball, ours, &[(0, at)]);
        let odds = tactic_odds(at, &world, &TacticModels::default());
        let detected = odds.detected(TacticModels::default().threshold);
        assert_eq!(detected, expect, "at {at:?}: {odds:?}");
    }

    const BALL: Vec2 = Vec2::new(2.0, 1.0);
    const OURS: [(u8, f64, f64); 3] = [(1, 1.8, 1.1), (2, 3.0, -1.5), (3, 0.5, -2.0)];

    fn toward_goal(from: Vec2) -> Vec2 {
        (Vec2::new(4.5, 0.0) - from).normalize()
    }

    #[test]
    fn each_model_explains_the_place_its_tactic_takes() {
        let goal = Vec2::new(4.5, 0.0);
        // In the area on the ball's line to the goal.
        check(
            BALL,
            &OURS,
            goal - toward_goal(BALL) * 0.35,
            Some(OpponentTactic::Goalkeeper),
        );
        // Just outside the area on that line, and a defender beside it.
        let on_line = Vec2::new(4.5 - 1.0 - 0.12, (1.0 + 0.12) * 1.0 / 2.5);
        check(BALL, &OURS, on_line, Some(OpponentTactic::PrimaryDefense));
        check(
            BALL,
            &OURS,
            on_line + Vec2::new(0.0, -0.2),
            Some(OpponentTactic::PrimaryDefense),
        );
        // 0.65 m from the ball toward the goal, and a second wall robot beside it.
        let wall = BALL + toward_goal(BALL) * 0.65;
        check(BALL, &OURS, wall, Some(OpponentTactic::Wall));
        let across = Vec2::new(-toward_goal(BALL).y, toward_goal(BALL).x);
        check(BALL, &OURS, wall + across * 0.19, Some(OpponentTactic::Wall));
        // 0.35 m goal-side of our robot 2.
        let ours2 = Vec2::new(3.0, -1.5);
        check(
            BALL,
            &OURS,
            ours2 + toward_goal(ours2) * 0.35,
            Some(OpponentTactic::Mark(2)),
        );
        // Far from all of it: nothing.
        check(BALL, &OURS, Vec2::new(-2.0, 2.5), None);
        // Behind our robot, away from the ball and the goal: no mark.
        let ours3 = Vec2::new(0.5, -2.0);
        check(BALL, &OURS, ours3 - toward_goal(ours3) * 0.4, None);
    }

    /// Each model's direction on its own: nearer the place its tactic takes, more probable.
    #[test]
    fn each_models_probability_falls_off_away_from_its_place() {
        let models = TacticModels::default();
        let w = world(BALL, &OURS, &[]);
        let odds = |p: Vec2| tactic_odds(p, &w, &models);
        let wall = BALL + toward_goal(BALL) * 0.65;
        assert!(odds(wall).wall > odds(wall + toward_goal(BALL) * 0.3).wall);
        assert!(odds(wall).wall > odds(BALL - toward_goal(BALL) * 0.65).wall);
        let keeper = Vec2::new(4.5, 0.0) - toward_goal(BALL) * 0.35;
        assert!(odds(keeper).goalkeeper > odds(keeper + Vec2::new(0.0, 0.3)).goalkeeper);
        let ours2 = Vec2::new(3.0, -1.5);
        let mark = ours2 + toward_goal(ours2) * 0.35;
        assert!(odds(mark).mark > odds(ours2 + toward_goal(ours2) * 1.5).mark);
    }

    /// A robot passing through a tactic's place for one frame does not take its tactic: the
    /// odds are smoothed over `smoothing`; one that stays does, within a few frames.
    #[test]
    fn a_detection_follows_a_robot_that_stays_not_one_passing_through() {
        let mut detector = TacticDetector::new(TacticModels::default());
        let wall = BALL + toward_goal(BALL) * 0.65;
        let far = Vec2::new(-2.0, 2.5);
        let detected =
            |d: &mut TacticDetector, at: Vec2, t: f64| d.update(&world(BALL, &OURS, &[(4, at)]), t)[0].detected;
        assert_eq!(detected(&mut detector, far, 0.0), None);
        assert_eq!(detected(&mut detector, wall, 1.0 / 60.0), None, "one frame at the wall");
        assert_eq!(detected(&mut detector, far, 2.0 / 60.0), None);
        let mut last = None;
        for k in 3..12 {
            last = detected(&mut detector, wall, k as f64 / 60.0);
        }
        assert_eq!(last, Some(OpponentTactic::Wall), "{:?}", detector.odds(4));
    }
}
