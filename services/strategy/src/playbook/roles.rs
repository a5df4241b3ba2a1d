//! Role assignment by cost with hysteresis: a play lists the roles it wants in priority
//! order, each robot's cost for a role is its time to get there, and a robot keeps its role
//! from the last frame unless another is sooner by more than the hysteresis. Without it two
//! robots at similar distances swap the attacker back and forth and neither gets the ball.

use super::scene::Scene;
use domain::{RobotState, Vec2};

pub use domain::debug::Role;

/// How a robot's cost for a role is measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cost {
    /// The time to reach this point (CalcMotion2D).
    To(Vec2),
    /// The time to reach the ball (the minimum-time intercept of a moving one).
    Ball,
    /// The same, for every robot but this one (the kicker of our set piece, barred from a
    /// second touch).
    BallExcept(u8),
    /// Only this robot (a role already committed to, like a pass's receiver).
    Robot(u8),
    /// Any robot: the hysteresis alone decides (slots whose place depends on who fills them).
    Any,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Demand {
    pub role: Role,
    pub cost: Cost,
    pub kept: Kept,
}

/// Which robot a demand's hysteresis favours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kept {
    /// The one that held this role (or one interchangeable with it) last frame.
    ByRole,
    /// This one, if any: for a role whose meaning moves from frame to frame (a marker's slot is
    /// a rank, and the opponent at that rank changes).
    ByRobot(Option<u8>),
}

impl Demand {
    pub fn new(role: Role, cost: Cost) -> Demand {
        Demand {
            role,
            cost,
            kept: Kept::ByRole,
        }
    }

    /// The hysteresis goes to `robot` (to none for `None`), not to the role's last holder.
    pub fn kept_by(self, robot: Option<u8>) -> Demand {
        Demand {
            kept: Kept::ByRobot(robot),
            ..self
        }
    }
}

/// Who held which role last frame.
#[derive(Debug, Clone, Default)]
pub struct Roles {
    held: Vec<(u8, Role)>,
}

impl Roles {
    /// Fills `demands` in order from `robots` (each at most once; roles left over when robots
    /// run out are dropped), remembering the result for the next frame.
    pub fn assign(&mut self, scene: &Scene, robots: &[RobotState], demands: &[Demand]) -> Vec<(u8, Role)> {
        let hysteresis = scene.config.role_hysteresis_s;
        let mut free: Vec<&RobotState> = robots.iter().collect();
        let mut assigned = Vec::with_capacity(demands.len());
        for demand in demands {
            let cost = |r: &RobotState| {
                let base = match demand.cost {
                    Cost::To(p) => scene.time_to(r, p),
                    Cost::Ball => scene.ball_reach(r, &scene.limits).0,
                    Cost::BallExcept(id) if id == r.id => f64::INFINITY,
                    Cost::BallExcept(_) => scene.ball_reach(r, &scene.limits).0,
                    Cost::Robot(id) if id == r.id => 0.0,
                    Cost::Robot(_) => f64::INFINITY,
                    Cost::Any => 0.0,
                };
                let kept = match demand.kept {
                    Kept::ByRole => self
                        .held
                        .iter()
                        .any(|&(id, role)| id == r.id && interchangeable(role, demand.role)),
                    Kept::ByRobot(robot) => robot == Some(r.id),
                };
                // NaN (a robot with a broken state) sorts last.
                let cost = if kept { base - hysteresis } else { base };
                if cost.is_nan() {
                    f64::INFINITY
                } else {
                    cost
                }
            };
            // Each robot's cost once (a CalcMotion2D time or an interception each).
            let best = free
                .iter()
                .enumerate()
                .map(|(i, r)| (i, r.id, cost(r)))
                .filter(|(_, _, c)| c.is_finite())
                .min_by(|(_, a_id, a), (_, b_id, b)| a.total_cmp(b).then(a_id.cmp(b_id)))
                .map(|(i, _, _)| i);
            if let Some(i) = best {
                assigned.push((free.remove(i).id, demand.role));
            }
        }
        // Forget what these robots held before; remember the roles of robots assigned
        // elsewhere this frame (a play may assign in two rounds).
        self.held.retain(|(id, _)| !robots.iter().any(|r| r.id == *id));
        self.held.extend(assigned.iter().copied());
        assigned
    }

    pub fn held(&self) -> &[(u8, Role)] {
        &self.held
    }
}

/// Whether a robot that held `held` keeps the hysteresis for `wanted`: the same role, or
/// any primary defender's for another (the play pairs the defenders with their spots by
/// distance, so which of them is number 0 changes nothing; counted apart, the two swapped
/// nine times in ten seconds as their spots crossed, each swap sending a robot across the
/// goal).
fn interchangeable(held: Role, wanted: Role) -> bool {
    held == wanted || matches!((held, wanted), (Role::Defender(_), Role::Defender(_)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use domain::calc_motion::MotionLimits;
    use domain::{BallState, World};
    use stack_config::StrategyConfig;

    /// Robot `id` at rest at (x, y).
    fn at(id: u8, x: f64, y: f64) -> RobotState {
        RobotState {
            id,
            pos: Vec2::new(x, y),
            ..RobotState::default()
        }
    }

    /// The attacker over frames in which two robots close on a resting ball at nearly the
    /// same distance, their lead changing every frame.
    fn attackers(hysteresis: f64) -> Vec<u8> {
        let config = StrategyConfig {
            role_hysteresis_s: hysteresis,
            ..StrategyConfig::default()
        };
        let mut roles = Roles::default();
        (0..20)
            .map(|k| {
                let wobble = if k % 2 == 0 { 0.02 } else { -0.02 };
                let robots = vec![at(1, -1.0 - wobble, 0.0), at(2, 1.0 - wobble, 0.0)];
                let world = World {
                    ball: Some(BallState::default()),
                    ours: robots.clone(),
                    ..World::default()
                };
                let scene = Scene::new(&world, &config, MotionLimits::default(), None);
                let demands = [
                    Demand::new(Role::Attacker, Cost::Ball),
                    Demand::new(Role::Supporter(0), Cost::Any),
                ];
                let assigned = roles.assign(&scene, &robots, &demands);
                assigned
                    .iter()
                    .find(|(_, r)| *r == Role::Attacker)
                    .map(|(id, _)| *id)
                    .unwrap()
            })
            .collect()
    }

    #[test]
    fn a_robot_keeps_its_role_until_another_is_clearly_sooner() {
        let swaps = |list: &[u8]| list.windows(2).filter(|w| w[0] != w[1]).count();
        // Without hysteresis the attacker swaps every frame; with it, never.
        assert_eq!(swaps(&attackers(0.0)), 19);
        assert_eq!(swaps(&attackers(0.3)), 0);
    }

    /// Two markers between two opponents' guard spots 0.6 m apart, each a little nearer its
    /// own; between two frames the opponents' ranks swap, so the slot each marker held now
    /// guards the other opponent. Who guarded that opponent keeps it (`kept_by`); with the
    /// hysteresis on the slot the two swapped.
    #[test]
    fn a_marker_keeps_its_opponent_when_the_threats_ranks_swap() {
        let config = StrategyConfig::default();
        let (a, b) = (Vec2::new(-2.0, 1.0), Vec2::new(-2.0, 1.6));
        let robots = vec![at(1, -2.3, 1.25), at(2, -1.7, 1.35)];
        let world = World {
            ball: Some(BallState::default()),
            ours: robots.clone(),
            ..World::default()
        };
        let scene = Scene::new(&world, &config, MotionLimits::default(), None);
        let holder = |assigned: &[(u8, Role)], slot: u8| {
            assigned
                .iter()
                .find(|(_, r)| *r == Role::Marker(slot))
                .map(|(id, _)| *id)
        };
        // Who guards b before the swap and after it.
        let guards_of_b = |by_opponent: bool| {
            let mut roles = Roles::default();
            let first = [
                Demand::new(Role::Marker(0), Cost::To(a)),
                Demand::new(Role::Marker(1), Cost::To(b)),
            ];
            let before = roles.assign(&scene, &robots, &first);
            let kept = |demand: Demand, guarded_by| {
                if by_opponent {
                    demand.kept_by(guarded_by)
                } else {
                    demand
                }
            };
            let second = [
                kept(Demand::new(Role::Marker(0), Cost::To(b)), holder(&before, 1)),
                kept(Demand::new(Role::Marker(1), Cost::To(a)), holder(&before, 0)),
            ];
            let after = roles.assign(&scene, &robots, &second);
            (holder(&before, 1), holder(&after, 0))
        };
        let (before, after) = guards_of_b(true);
        assert_eq!(before, after, "the marker of each opponent keeps it");
        let (before, after) = guards_of_b(false);
        assert_ne!(before, after, "the slot's hysteresis swaps them");
    }

    /// Their kickoff's slow shot rolls at our attacker, which stands in its path drifting a
    /// little sideways (as avoidance moves it), a teammate 1.2 m behind it on the same line:
    /// the ball comes to the attacker first and it keeps the role. Before, the intercept (at
    /// rest on the path before the ball) was missed by centimetres, the attacker's reach jumped
    /// to a point behind its teammate, the role went to the teammate, and the ball rolled past
    /// both.
    #[test]
    fn the_robot_in_the_balls_path_keeps_the_attacker_role() {
        let config = StrategyConfig::default();
        let limits = MotionLimits {
            max_speed: 2.5,
            max_accel: 3.0,
            ..MotionLimits::default()
        };
        let in_path = RobotState {
            id: 5,
            pos: Vec2::new(-1.65, 0.04),
            vel: Vec2::new(-0.02, -0.26),
            ..RobotState::default()
        };
        let behind = RobotState {
            id: 3,
            pos: Vec2::new(-2.83, -0.32),
            vel: Vec2::new(-1.13, 0.40),
            ..RobotState::default()
        };
        let robots = vec![in_path, behind];
        let world = World {
            ball: Some(BallState {
                pos: Vec2::new(-1.18, 0.04),
                vel: Vec2::new(-1.51, 0.05),
                ..BallState::default()
            }),
            ours: robots.clone(),
            ..World::default()
        };
        let scene = Scene::new(&world, &config, limits, None);
        let (reach, at) = scene.ball_reach(&in_path, &limits);
        assert!(reach < 0.4, "the ball is at the robot in {reach} s (at {at:?})");
        let demands = [
            Demand::new(Role::Attacker, Cost::Ball),
            Demand::new(Role::Supporter(0), Cost::Any),
        ];
        let assigned = Roles::default().assign(&scene, &robots, &demands);
        assert_eq!(assigned[0], (5, Role::Attacker));
    }

    #[test]
    fn roles_are_filled_in_priority_order_and_a_committed_role_goes_to_its_robot() {
        let config = StrategyConfig::default();
        let robots: Vec<RobotState> = (1..=3)
            .map(|id| RobotState {
                id,
                pos: Vec2::new(f64::from(id), 0.0),
                ..RobotState::default()
            })
            .collect();
        let world = World {
            ball: Some(BallState::default()),
            ours: robots.clone(),
            ..World::default()
        };
        let scene = Scene::new(&world, &config, MotionLimits::default(), None);
        let demands = [
            Demand::new(Role::Receiver, Cost::Robot(3)),
            Demand::new(Role::Attacker, Cost::Ball),
            Demand::new(Role::Defender(0), Cost::To(Vec2::new(-3.0, 0.0))),
            Demand::new(Role::Supporter(0), Cost::Any),
        ];
        let assigned = Roles::default().assign(&scene, &robots, &demands);
        assert_eq!(
            assigned,
            vec![(3, Role::Receiver), (1, Role::Attacker), (2, Role::Defender(0))]
        );
    }
}
