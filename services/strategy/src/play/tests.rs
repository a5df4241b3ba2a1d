//! Each play on a constructed scene: the rules' constraints of its game situation, and what
//! the team does in it.

use crate::playbook::Playbook;
use crate::Strategy;
use domain::calc_motion::MotionLimits;
use domain::game::TeamGame;
use domain::rules::STOP_BALL_DISTANCE;
use domain::{BallState, Field, Plan, RobotPlan, RobotState, Situation, Skill, Vec2, World, ROBOT};
use stack_config::StrategyConfig;

/// A scene: the situation, the ball, our robots and theirs as (id, x, y).
struct Scene {
    situation: Situation,
    ball: Vec2,
    ball_vel: Vec2,
    ours: Vec<(u8, f64, f64)>,
    theirs: Vec<(u8, f64, f64)>,
    designated: Option<Vec2>,
    max_robots: u8,
}

impl Scene {
    fn new(situation: Situation, ball: (f64, f64)) -> Scene {
        Scene {
            situation,
            ball: Vec2::new(ball.0, ball.1),
            ball_vel: Vec2::zeros(),
            // Six a side, Division B; our keeper is 0, theirs 0.
            ours: vec![
                (0, -4.2, 0.0),
                (1, -2.0, 1.0),
                (2, -2.0, -1.0),
                (3, 0.5, 1.5),
                (4, 0.5, -1.5),
                (5, 1.5, 0.0),
            ],
            theirs: vec![
                (0, 4.2, 0.0),
                (1, 2.0, 1.0),
                (2, 2.0, -1.0),
                (3, -0.5, 1.5),
                (4, -0.5, -1.5),
                (5, 1.0, 2.5),
            ],
            designated: None,
            max_robots: 6,
        }
    }

    fn world(&self, time: f64) -> World {
        let robot = |&(id, x, y): &(u8, f64, f64)| RobotState {
            id,
            pos: Vec2::new(x, y),
            ..RobotState::default()
        };
        World {
            time,
            ball: Some(BallState {
                pos: self.ball,
                vel: self.ball_vel,
                ..BallState::default()
            }),
            ours: self.ours.iter().map(robot).collect(),
            theirs: self.theirs.iter().map(robot).collect(),
            game: TeamGame {
                situation: self.situation,
                designated_position: self.designated,
                our_max_robots: self.max_robots,
                ..TeamGame::default()
            },
            field: Field::division_b(),
            ..World::default()
        }
    }
}

fn playbook() -> Playbook {
    Playbook::new(&StrategyConfig::default(), MotionLimits::default(), 7)
}

/// The plan for the scene after `frames` frames of it (the robots standing still).
fn plan(scene: &Scene, frames: usize) -> Plan {
    let mut playbook = playbook();
    let mut plan = Plan::default();
    for k in 0..frames.max(1) {
        let world = scene.world(1.0 + k as f64 / 60.0);
        plan = playbook.step(&world, world.time).0;
    }
    plan
}

fn robot_plan(plan: &Plan, id: u8) -> RobotPlan {
    *plan
        .robots
        .iter()
        .find(|p| p.id == id)
        .unwrap_or_else(|| panic!("no plan for {id}: {plan:?}"))
}

#[test]
fn halt_and_timeout_stop_every_robot() {
    for situation in [Situation::Halt, Situation::Timeout] {
        let plan = plan(&Scene::new(situation, (0.0, 0.0)), 1);
        assert_eq!(plan.robots.len(), 6);
        assert!(
            plan.robots.iter().all(|p| p.skill == Skill::Stop),
            "{situation:?}: {plan:?}"
        );
    }
}

#[test]
fn every_robot_gets_a_plan_in_every_situation() {
    use Situation::*;
    let all = [
        Stop,
        Play,
        PrepareKickoff { ours: true },
        PrepareKickoff { ours: false },
        Kickoff { ours: true },
        Kickoff { ours: false },
        PreparePenalty { ours: true },
        PreparePenalty { ours: false },
        Penalty { ours: true },
        Penalty { ours: false },
        FreeKick { ours: true },
        FreeKick { ours: false },
        BallPlacement { ours: true },
        BallPlacement { ours: false },
    ];
    for situation in all {
        let mut scene = Scene::new(situation, (1.0, 0.5));
        scene.designated = Some(Vec2::new(-1.0, -1.0));
        let plan = plan(&scene, 3);
        let mut ids: Vec<u8> = plan.robots.iter().map(|p| p.id).collect();
        ids.sort();
        assert_eq!(ids, vec![0, 1, 2, 3, 4, 5], "{situation:?}");
        for p in &plan.robots {
            assert!(p.target.x.is_finite() && p.target.y.is_finite(), "{situation:?}: {p:?}");
        }
    }
}

/// Whether a robot planned to stand at `p` keeps the STOP distance from the ball.
fn clear_of_ball(p: Vec2, ball: Vec2) -> bool {
    (p - ball).norm() >= STOP_BALL_DISTANCE + ROBOT.radius
}

#[test]
fn at_stop_and_their_set_pieces_no_target_is_near_the_ball() {
    use Situation::*;
    for situation in [Stop, FreeKick { ours: false }, Kickoff { ours: false }] {
        let ball = if situation == (Kickoff { ours: false }) {
            (0.0, 0.0)
        } else {
            (0.6, 0.8)
        };
        let scene = Scene::new(situation, ball);
        let plan = plan(&scene, 3);
        for p in &plan.robots {
            assert!(
                p.skill != Skill::Kick && p.skill != Skill::Dribble,
                "{situation:?}: {p:?}"
            );
            assert!(clear_of_ball(p.target, scene.ball), "{situation:?}: {p:?}");
        }
    }
}

#[test]
fn at_their_free_kick_a_wall_stands_between_the_ball_and_our_goal() {
    let scene = Scene::new(Situation::FreeKick { ours: false }, (-1.5, 1.0));
    let plan = plan(&scene, 3);
    let goal = Field::division_b().our_goal();
    let on_line = |p: Vec2| domain::geometry::distance_to_segment(p, scene.ball, goal) < 0.2;
    let wall = plan
        .robots
        .iter()
        .filter(|p| p.id != 0 && on_line(p.target) && (p.target - scene.ball).norm() < 0.8)
        .count();
    assert!(wall >= 1, "{plan:?}");
}

#[test]
fn kickoff_formations_keep_our_half_and_the_centre_circle() {
    let field = Field::division_b();
    for ours in [true, false] {
        let scene = Scene::new(Situation::PrepareKickoff { ours }, (0.0, 0.0));
        let plan = plan(&scene, 3);
        let outside_circle = |p: Vec2| p.norm() >= field.center_circle_radius + ROBOT.radius;
        let inside: Vec<_> = plan.robots.iter().filter(|p| !outside_circle(p.target)).collect();
        // Ours: the kicker alone, behind the ball; theirs: nobody.
        assert_eq!(inside.len(), usize::from(ours), "ours {ours}: {plan:?}");
        for p in &plan.robots {
            assert!(p.target.x <= -ROBOT.radius + 1e-9 || !outside_circle(p.target), "{p:?}");
        }
    }
    // On NORMAL_START ours: the kicker kicks, a teammate receives.
    let plan = plan(&Scene::new(Situation::Kickoff { ours: true }, (0.0, 0.0)), 2);
    assert!(plan.robots.iter().any(|p| p.skill == Skill::Kick), "{plan:?}");
    assert!(plan.robots.iter().any(|p| p.skill == Skill::Receive), "{plan:?}");
}

#[test]
fn at_penalties_everyone_but_the_kicker_and_keeper_waits_a_metre_behind_the_ball() {
    let field = Field::division_b();
    for ours in [true, false] {
        let sign = if ours { 1.0 } else { -1.0 };
        let mark = sign * (field.length / 2.0 - field.goal_center_to_penalty_mark);
        let scene = Scene::new(Situation::PreparePenalty { ours }, (mark, 0.0));
        let plan = plan(&scene, 3);
        let kicker = plan
            .robots
            .iter()
            .filter(|p| p.id != 0 && (p.target - scene.ball).norm() < 0.5)
            .count();
        assert_eq!(kicker, usize::from(ours), "ours {ours}: {plan:?}");
        for p in plan
            .robots
            .iter()
            .filter(|p| p.id != 0 && (p.target - scene.ball).norm() >= 0.5)
        {
            let behind = if ours {
                scene.ball.x - p.target.x
            } else {
                p.target.x - scene.ball.x
            };
            assert!(behind >= 1.0, "ours {ours}: {p:?}");
        }
        if !ours {
            // Their penalty: our keeper on the goal line.
            let keeper = robot_plan(&plan, 0);
            assert!(
                (keeper.target.x - field.our_goal().x).abs() < ROBOT.radius,
                "{keeper:?}"
            );
        }
    }
    let plan = plan(&Scene::new(Situation::Penalty { ours: true }, (4.5 - 0.8, 0.0)), 2);
    assert!(plan.robots.iter().any(|p| p.skill == Skill::Kick), "{plan:?}");
}

#[test]
fn our_ball_placement_carries_the_ball_to_the_spot_and_the_others_keep_off() {
    let mut scene = Scene::new(Situation::BallPlacement { ours: true }, (1.0, 1.0));
    let spot = Vec2::new(-1.0, -1.0);
    scene.designated = Some(spot);
    let plan = plan(&scene, 3);
    let placers: Vec<_> = plan.robots.iter().filter(|p| p.skill == Skill::Dribble).collect();
    assert_eq!(placers.len(), 1, "{plan:?}");
    assert_eq!(placers[0].target, spot);
    for p in plan.robots.iter().filter(|p| p.skill != Skill::Dribble && p.id != 0) {
        let off_way = domain::geometry::distance_to_segment(p.target, scene.ball, spot);
        assert!(off_way >= 0.6, "{p:?}");
    }
    // At the spot it lets go and backs off.
    scene.ball = spot + Vec2::new(0.02, 0.0);
    scene.ours[5] = (5, spot.x - 0.12, spot.y);
    let plan = self::plan(&scene, 30);
    let placer = robot_plan(&plan, 5);
    assert_eq!(placer.skill, Skill::GoTo, "{placer:?}");
    assert!((placer.target - scene.ball).norm() > 0.3, "{placer:?}");
    assert_eq!(placer.dribbler, 0.0);
}

#[test]
fn after_a_yellow_card_a_robot_leaves_the_field() {
    let field = Field::division_b();
    let mut scene = Scene::new(Situation::Play, (1.0, 0.0));
    scene.max_robots = 5;
    let plan = plan(&scene, 2);
    let off: Vec<_> = plan
        .robots
        .iter()
        .filter(|p| !field.contains(p.target, -ROBOT.radius))
        .collect();
    assert_eq!(off.len(), 1, "{plan:?}");
    assert_ne!(off[0].id, 0, "the keeper stays");
}

#[test]
fn the_keeper_clears_a_ball_resting_in_our_defense_area() {
    let scene = Scene::new(Situation::Play, (-4.0, 0.3));
    let keeper = robot_plan(&plan(&scene, 1), 0);
    assert_eq!(keeper.skill, Skill::Kick, "{keeper:?}");
    assert!(keeper.kick_target.x > scene.ball.x + 1.0, "{keeper:?}");
    // Not at STOP: then it only stands in goal.
    let scene = Scene::new(Situation::Stop, (-4.0, 0.3));
    assert_eq!(robot_plan(&plan(&scene, 1), 0).skill, Skill::GoTo);
}

/// A ball resting in our defense area is the keeper's alone: the attacker, which may not go
/// in, does not try to kick it (it circled the area's edge turning at its limit) but waits
/// out of the area, at least 0.5 m off the keeper's clearance.
#[test]
fn the_attacker_leaves_a_ball_resting_in_our_defense_area_to_the_keeper() {
    use crate::playbook::roles::Role;
    let field = Field::division_b();
    let scene = Scene::new(Situation::Play, (-4.0, 0.3));
    let roles = roles(&scene, 2);
    let (attacker, _) = *roles.iter().find(|(_, r)| *r == Role::Attacker).expect("an attacker");
    assert_ne!(attacker, 0, "{roles:?}");
    let resting = plan(&scene, 2);
    let attack = robot_plan(&resting, attacker);
    assert_eq!(attack.skill, Skill::GoTo, "{attack:?}");
    assert!(!field.in_our_defense_area(attack.target, ROBOT.radius), "{attack:?}");
    let clearance = robot_plan(&resting, 0).kick_target;
    let off = domain::geometry::distance_to_segment(attack.target, scene.ball, clearance);
    assert!(off >= 0.5, "{off} m off the clearance to {clearance:?}: {attack:?}");
    // Rolling out of the area, it is the attacker's to take again.
    let mut rolling = Scene::new(Situation::Play, (-4.0, 0.3));
    rolling.ball_vel = Vec2::new(2.0, 0.0);
    let roles = super::tests::roles(&rolling, 2);
    let (attacker, _) = *roles.iter().find(|(_, r)| *r == Role::Attacker).expect("an attacker");
    assert_ne!(robot_plan(&plan(&rolling, 2), attacker).skill, Skill::GoTo);
}

/// A robot sent to a spot faces the ball from where it is, not from the spot: a marker's or
/// supporter's spot jumps (the threats' ranks, the pass values change), and a heading worked
/// out from the spot flipped by half a turn with it. Their robot 3 has the ball; whichever of
/// ours is sent to a spot on the far side of the ball still faces the ball from its place.
#[test]
fn a_robot_on_its_way_to_a_spot_faces_the_ball_from_where_it_is() {
    let scene = Scene::new(Situation::Play, (-0.39, 1.5));
    let world = scene.world(1.0);
    let plan = plan(&scene, 3);
    let mut checked = 0;
    for p in plan.robots.iter().filter(|p| p.skill == Skill::GoTo && p.id != 0) {
        let robot = world.ours.iter().find(|r| r.id == p.id).unwrap();
        if (p.target - robot.pos).norm() < 0.3 {
            continue;
        }
        let to_ball = scene.ball - robot.pos;
        let error = domain::geometry::wrap_angle(p.orientation - to_ball.y.atan2(to_ball.x));
        assert!(error.abs() < 1e-9, "robot {}: {p:?}", p.id);
        checked += 1;
    }
    assert!(checked >= 2, "{plan:?}");
}

/// With the ball at rest in the field the keeper stands just before the goal's centre on the
/// ball's line to it (the defenders stand on that line at the edge of the area), wherever the
/// ball is: straight in front, on a wing, near the goal line.
#[test]
fn the_keeper_stands_before_the_goal_on_the_balls_line_to_it() {
    let field = Field::division_b();
    let goal = field.our_goal();
    for ball in [(-1.0, 0.0), (-2.5, 1.5), (-3.0, -2.0), (-4.0, 2.5), (0.5, -1.0)] {
        let scene = Scene::new(Situation::Play, ball);
        let keeper = robot_plan(&plan(&scene, 1), 0);
        let from_goal = keeper.target - goal;
        let to_ball = scene.ball - goal;
        let off_line = (from_goal.x * to_ball.y - from_goal.y * to_ball.x).abs() / to_ball.norm();
        assert!(field.in_our_defense_area(keeper.target, 0.0), "{ball:?}: {keeper:?}");
        assert!(
            from_goal.norm() < 0.35 && keeper.target.x > goal.x + ROBOT.radius,
            "{ball:?}: {keeper:?}"
        );
        // On the line, but for the post's side near the goal line (the keeper stays in front of it).
        assert!(off_line < 0.1, "{ball:?}: {off_line} m off the line: {keeper:?}");
    }
}

#[test]
fn the_keeper_blocks_the_predicted_path_of_a_shot_not_the_ball_goal_line() {
    let field = Field::division_b();
    let mut scene = Scene::new(Situation::Play, (-2.5, 1.5));
    // Toward the lower post: the ball-goal line would put the keeper above the centre.
    let aim = Vec2::new(field.our_goal().x, -0.4);
    scene.ball_vel = (aim - scene.ball).normalize() * 4.0;
    let keeper = robot_plan(&plan(&scene, 1), 0);
    let off_path = domain::geometry::distance_to_segment(keeper.target, scene.ball, aim);
    assert!(off_path < 0.05, "{keeper:?}");
    assert!(keeper.target.y < 0.0, "{keeper:?}");
}

#[test]
fn the_baseline_policy_stays_selectable() {
    let config = StrategyConfig {
        policy: stack_config::Policy::Baseline,
        ..StrategyConfig::default()
    };
    let world = Scene::new(Situation::Play, (1.0, 0.0)).world(1.0);
    let mut strategy = Strategy::new(&config, MotionLimits::default(), 1);
    assert_eq!(strategy.step(&world, 1.0).0, crate::baseline::plan(&world, &config));
}

#[test]
fn a_field_from_the_network_too_small_for_the_plays_does_not_panic_them() {
    use Situation::*;
    let mut tiny = Field::division_b();
    tiny.length = 1.5;
    tiny.width = 1.0;
    tiny.goal_width = 0.1;
    tiny.defense_width = 0.15;
    tiny.defense_depth = 0.1;
    for situation in [
        Play,
        Stop,
        FreeKick { ours: false },
        PreparePenalty { ours: false },
        Kickoff { ours: true },
    ] {
        let mut scene = Scene::new(situation, (0.2, 0.1));
        scene.max_robots = 4;
        let mut world = scene.world(1.0);
        world.field = tiny;
        let (plan, _) = playbook().step(&world, 1.0);
        assert_eq!(plan.robots.len(), 6, "{situation:?}");
    }
}

#[test]
fn the_keeper_stays_in_the_area_when_a_pass_crosses_in_front_of_it() {
    let field = Field::division_b();
    let mut scene = Scene::new(Situation::Play, (-2.5, 1.2));
    scene.ball_vel = Vec2::new(-0.5, -1.5);
    let keeper = robot_plan(&plan(&scene, 1), 0);
    assert!(field.in_our_defense_area(keeper.target, 0.0), "{keeper:?}");
}

#[test]
fn the_robot_sent_off_stays_off_when_the_ball_rolls_up_to_it() {
    let field = Field::division_b();
    let mut scene = Scene::new(Situation::Play, (1.0, 0.0));
    scene.max_robots = 5;
    let mut playbook = playbook();
    let world = scene.world(1.0);
    let first = playbook.step(&world, 1.0).0;
    let off = first
        .robots
        .iter()
        .find(|p| !field.contains(p.target, -ROBOT.radius))
        .expect("one leaves")
        .id;
    // It got there; now the ball rolls next to it.
    let target = robot_plan(&first, off).target;
    if let Some(r) = scene.ours.iter_mut().find(|r| r.0 == off) {
        *r = (off, target.x, target.y);
    }
    scene.ball = Vec2::new(target.x, target.y.signum() * (field.width / 2.0 - 0.3));
    let world = scene.world(1.1);
    let later = playbook.step(&world, 1.1).0;
    let still_off: Vec<u8> = later
        .robots
        .iter()
        .filter(|p| !field.contains(p.target, -ROBOT.radius))
        .map(|p| p.id)
        .collect();
    assert_eq!(still_off, vec![off]);
}

#[test]
fn our_set_piece_kicker_leaves_the_ball_to_another_robot_until_someone_touches_it() {
    let mut scene = Scene::new(Situation::FreeKick { ours: true }, (1.0, 0.0));
    scene.ours[5] = (5, 0.8, 0.0);
    let mut playbook = playbook();
    let world = scene.world(1.0);
    let plan = playbook.step(&world, 1.0).0;
    assert_eq!(robot_plan(&plan, 5).skill, Skill::Kick, "{plan:?}");
    // Kicked: the ball rolls on, in play, the kicker still nearest to it.
    scene.situation = Situation::Play;
    scene.ball = Vec2::new(1.3, 0.0);
    scene.ball_vel = Vec2::new(0.5, 0.0);
    scene.ours[5] = (5, 1.1, 0.0);
    for k in 1..10 {
        let world = scene.world(1.0 + f64::from(k) / 60.0);
        let plan = playbook.step(&world, world.time).0;
        let kicker = robot_plan(&plan, 5);
        assert!(
            !matches!(kicker.skill, Skill::Kick | Skill::Dribble | Skill::Intercept),
            "frame {k}: {kicker:?}"
        );
    }
}

#[test]
fn a_passer_waiting_for_its_kick_time_lines_up_with_a_kick_of_no_speed() {
    use crate::tactic::{plan as tactic_plan, Tactic};
    let scene = Scene::new(Situation::Play, (1.0, 0.0));
    let world = scene.world(1.0);
    let config = StrategyConfig::default();
    let view = crate::playbook::scene::Scene::new(&world, &config, MotionLimits::default(), None);
    let robot = world.ours[5];
    let kick = |not_before| Tactic::Kicker {
        target: Vec2::new(2.0, 2.0),
        speed: 3.0,
        chip: false,
        not_before,
    };
    let waiting = tactic_plan(&robot, &kick(2.0), &view);
    assert_eq!(
        (waiting.skill, waiting.kick_speed, waiting.chip_speed),
        (Skill::Kick, 0.0, 0.0)
    );
    let kicking = tactic_plan(&robot, &kick(0.5), &view);
    assert_eq!((kicking.skill, kicking.kick_speed), (Skill::Kick, 3.0));
}

#[test]
fn the_keepers_clearance_keeps_its_aim_while_the_opponents_shift_a_little() {
    let mut scene = Scene::new(Situation::Play, (-3.65, -0.34));
    // Opponents on both sides of the way out: either side is about as free.
    scene.theirs = vec![(0, 4.2, 0.0), (1, -2.6, 0.9), (2, -2.6, -1.5), (3, -1.5, 0.0)];
    let mut playbook = playbook();
    let mut aims = Vec::new();
    for k in 0..20 {
        let wobble = if k % 2 == 0 { 0.1 } else { -0.1 };
        scene.theirs[1] = (1, -2.6, 0.9 + wobble);
        scene.theirs[2] = (2, -2.6, -1.5 + wobble);
        let world = scene.world(1.0 + f64::from(k) / 60.0);
        let keeper = robot_plan(&playbook.step(&world, world.time).0, 0);
        assert_eq!(keeper.skill, Skill::Kick, "{keeper:?}");
        aims.push(keeper.kick_target);
    }
    assert!(aims.windows(2).all(|w| (w[0] - w[1]).norm() < 1e-9), "{aims:?}");
}

/// The kicker of our free kick, once the ball is in play, may not touch it again before
/// another robot has: standing near the ball it backs away from it, whatever role it holds
/// (as a supporter it had driven through the ball it had just nudged: a double touch).
#[test]
fn our_set_pieces_kicker_backs_away_from_the_ball_it_put_in_play() {
    let mut playbook = playbook();
    let mut scene = Scene::new(Situation::FreeKick { ours: true }, (1.0, 0.0));
    scene.ours[5] = (5, 0.8, 0.0);
    for k in 0..5 {
        let world = scene.world(1.0 + k as f64 / 60.0);
        playbook.step(&world, world.time);
    }
    // The ball rolled off a little; the kicker stands 0.2 m from it.
    let mut scene = Scene::new(Situation::Play, (1.1, 0.0));
    scene.ours[5] = (5, 0.9, 0.0);
    let world = scene.world(1.2);
    let plan = playbook.step(&world, world.time).0;
    let kicker = robot_plan(&plan, 5);
    assert_ne!(kicker.skill, Skill::Kick, "{kicker:?}");
    assert!((kicker.target - scene.ball).norm() >= 0.45, "{kicker:?}");
    assert!(kicker.target.x < 0.9, "it backs away, not past the ball: {kicker:?}");
}

/// The roles after `frames` frames of the scene.
fn roles(scene: &Scene, frames: usize) -> Vec<(u8, crate::playbook::roles::Role)> {
    let mut playbook = playbook();
    let mut roles = Vec::new();
    for k in 0..frames.max(1) {
        let world = scene.world(1.0 + k as f64 / 60.0);
        roles = playbook.step(&world, world.time).1.roles;
    }
    roles
}

/// In open play, while they have the ball, the robots not attacking or defending the goal
/// mark their robots nearest our goal (their goals came from passes received unmarked); while
/// we have it, they support (six a side: no markers). The one marked first is the opponent
/// nearest our goal but the one at the ball.
#[test]
fn while_they_have_the_ball_our_supporters_mark() {
    use crate::playbook::roles::Role;
    let markers = |roles: &[(u8, Role)]| roles.iter().filter(|(_, r)| matches!(r, Role::Marker(_))).count();
    // Their robot 3 at (-0.5, 1.5) has the ball at its front; none of ours is near.
    let theirs = Scene::new(Situation::Play, (-0.39, 1.5));
    let defending = roles(&theirs, 3);
    assert_eq!(markers(&defending), 2, "{defending:?}");
    let plan = plan(&theirs, 3);
    let (marker, _) = *defending.iter().find(|(_, r)| *r == Role::Marker(0)).unwrap();
    let spot = robot_plan(&plan, marker).target;
    assert!(
        (spot - Vec2::new(-0.5, -1.5)).norm() < 0.4,
        "marks their robot 4: {spot:?}"
    );
    // Our robot 5 at (1.5, 0) has it.
    let ours = Scene::new(Situation::Play, (1.61, 0.0));
    assert_eq!(markers(&roles(&ours, 3)), 0);
}

/// Robot `id`'s kick target after `frames` frames of the scene from time `t0`.
fn kick_target_after(scene: &Scene, playbook: &mut Playbook, id: u8, (frames, t0): (usize, f64)) -> Vec2 {
    let mut aim = Vec2::zeros();
    for k in 0..frames {
        let world = scene.world(t0 + k as f64 / 60.0);
        aim = robot_plan(&playbook.step(&world, world.time).0, id).kick_target;
    }
    aim
}

/// The keeper lined up at a ball at rest in our area keeps its clearance's aim when another
/// way out becomes freer (an opponent walking into the first way but not onto it), where a
/// keeper deciding afresh would turn to the other way: turning there, it circled the ball
/// while the aim swung by a radian and cleared within 3 s in half the trials.
#[test]
fn the_keeper_at_the_ball_keeps_its_clearance_aim() {
    let mut scene = Scene::new(Situation::Play, (-3.65, -0.34));
    let aim_after = |scene: &Scene, playbook: &mut Playbook, frames: usize, t0: f64| {
        kick_target_after(scene, playbook, 0, (frames, t0))
    };
    // Our keeper right behind the ball for a clearance down the right; the others away.
    scene.ours = vec![
        (0, -3.87, -0.21),
        (1, 0.0, 2.5),
        (2, 0.5, -2.5),
        (3, 1.0, 0.0),
        (4, 2.0, 1.0),
        (5, 2.0, -1.0),
    ];
    scene.theirs = vec![(0, 4.2, 0.0), (1, -1.0, 2.0), (2, 3.0, 0.0)];
    let mut playbook = playbook();
    let first = aim_after(&scene, &mut playbook, 10, 1.0);
    // An opponent walks toward the first way out.
    let toward = scene.ball + (first - scene.ball) * 0.5;
    scene.theirs[2] = (2, toward.x + 0.5, toward.y - 0.6);
    let kept = aim_after(&scene, &mut playbook, 10, 2.0);
    let fresh = aim_after(&scene, &mut crate::play::tests::playbook(), 1, 2.0);
    println!("first {first:?} kept {kept:?} fresh {fresh:?}");
    assert!(
        (fresh - first).norm() > 0.3,
        "afresh the keeper would turn: {fresh:?} against {first:?}"
    );
    assert!(
        (kept - first).norm() < 1e-9,
        "the keeper at the ball keeps its aim: {kept:?} against {first:?}"
    );
}

/// The attacker at the ball keeps its shot's aim while that side of the goal stays open, when
/// their keeper's step makes the other side the wider one, where an attacker deciding afresh
/// would aim there: the aim swinging between the posts sent the kicker round the ball again
/// and again (in games, a kick came 1.8 s after the attacker reached the ball, median). Only
/// last frame's aim is kept, not one from before a gap.
#[test]
fn the_attacker_at_the_ball_keeps_its_shots_aim_while_that_side_stays_open() {
    let mut scene = Scene::new(Situation::Play, (3.0, 0.0));
    let aim_after = |scene: &Scene, playbook: &mut Playbook, frames: usize, t0: f64| {
        kick_target_after(scene, playbook, 5, (frames, t0))
    };
    // Our attacker right behind the ball, their keeper a little off the middle of the goal.
    scene.ours[5] = (5, 2.8, 0.0);
    scene.theirs[0] = (0, 4.3, 0.06);
    let mut playbook = playbook();
    let first = aim_after(&scene, &mut playbook, 10, 1.0);
    let mut stale = crate::play::tests::playbook();
    aim_after(&scene, &mut stale, 10, 1.0);
    // The keeper steps across: the other side is now the wider.
    scene.theirs[0] = (0, 4.3, -0.06);
    let kept = aim_after(&scene, &mut playbook, 10, 1.0 + 10.0 / 60.0);
    let fresh = aim_after(&scene, &mut crate::play::tests::playbook(), 1, 2.0);
    // An aim from a second ago (before a stoppage) is not this kick's.
    let after_a_gap = aim_after(&scene, &mut stale, 1, 2.0);
    println!("first {first:?} kept {kept:?} fresh {fresh:?} after a gap {after_a_gap:?}");
    assert!(
        (after_a_gap - fresh).norm() < 1e-9,
        "an old aim is not kept: {after_a_gap:?} against {fresh:?}"
    );
    assert!(first.x > 4.4 && first.y < 0.0, "a shot at the wider side: {first:?}");
    assert!(
        fresh.y > 0.0,
        "afresh the attacker would aim at the other side: {fresh:?}"
    );
    assert!(
        (kept - first).norm() < 1e-9,
        "the attacker at the ball keeps its aim: {kept:?} against {first:?}"
    );
    // Their keeper steps onto the kept side: that side is shut, and the aim leaves it.
    scene.theirs[0] = (0, 4.35, first.y);
    let shut = aim_after(&scene, &mut playbook, 1, 1.0 + 20.0 / 60.0);
    assert!(
        (shut - first).norm() > 0.1,
        "a shut side is not kept: {shut:?} against {first:?}"
    );
}

/// Every frame's debug shows each opponent's tactic odds and detection (the seed's figure 5
/// as data): here their keeper in its area on the ball's line to the goal.
#[test]
fn the_debug_shows_each_opponents_detected_tactic() {
    let scene = Scene::new(Situation::Play, (2.0, 0.0));
    let mut playbook = playbook();
    let world = scene.world(1.0);
    let (_, debug) = playbook.step(&world, world.time);
    assert_eq!(debug.tactics.len(), scene.theirs.len(), "{:?}", debug.tactics);
    let keeper = debug.tactics.iter().find(|t| t.id == 0).expect("their keeper");
    assert_eq!(
        keeper.detected,
        Some(domain::debug::OpponentTactic::Goalkeeper),
        "{keeper:?}"
    );
}

/// The uncovered share of our goal as the ball sees it (0..1) with the keeper where it stands
/// and `count` defenders where the defense puts them, for a ball at rest at `ball`.
fn uncovered(config: &StrategyConfig, ball: (f64, f64), count: usize) -> f64 {
    use crate::evaluation::shot::{open_intervals, GoalMouth};
    use crate::tactic::{defender_spot, keeper_stand};
    use domain::rules::BALL_RADIUS;
    let world = Scene::new(Situation::Play, ball).world(1.0);
    let scene = crate::playbook::scene::Scene::new(&world, config, MotionLimits::default(), None);
    let mouth = GoalMouth::ours(&world.field);
    let from = Vec2::new(ball.0, ball.1);
    let radius = ROBOT.radius + BALL_RADIUS;
    let mut blockers: Vec<Vec2> = (0..count).map(|i| defender_spot(&scene, i, count)).collect();
    blockers.push(keeper_stand(&scene));
    let open: f64 = open_intervals(from, &mouth, &blockers, radius)
        .iter()
        .map(|o| o.angle)
        .sum();
    let whole: f64 = open_intervals(from, &mouth, &[], radius).iter().map(|o| o.angle).sum();
    open / whole
}

/// The seed's primary defense (5.1) on constructed geometry: from balls 1.2-3 m before our
/// goal (outside the area and a margin), the keeper where it stands and two defenders covering the open angles beside it
/// leave at most 3 % of the goal open; the defenders on the ball-goal line beside one another
/// (the ablation) leave far more; one defender less open than none.
#[test]
fn the_keeper_and_the_defenders_cover_the_goal_as_the_ball_sees_it() {
    let threats = StrategyConfig::default();
    let ball_line = StrategyConfig {
        defense: stack_config::Defense::BallLine,
        ..StrategyConfig::default()
    };
    let goal = Field::division_b().our_goal();
    let (mut worst, mut worst_line, mut worst_one, mut worst_none) = (0.0_f64, 0.0_f64, 0.0_f64, 1.0_f64);
    for i in 0..=15 {
        for j in -8..=8 {
            let ball = (-3.3 + 0.2 * f64::from(i), 0.25 * f64::from(j));
            let distance = (Vec2::new(ball.0, ball.1) - goal).norm();
            if !(1.2..=3.0).contains(&distance)
                || Field::division_b().in_our_defense_area(Vec2::new(ball.0, ball.1), 0.15)
            {
                continue;
            }
            worst = worst.max(uncovered(&threats, ball, 2));
            worst_line = worst_line.max(uncovered(&ball_line, ball, 2));
            worst_one = worst_one.max(uncovered(&threats, ball, 1));
            worst_none = worst_none.min(uncovered(&threats, ball, 0));
        }
    }
    println!("uncovered, worst: two covering {worst:.3}, two on the line {worst_line:.3}, one {worst_one:.3}; the keeper alone at least {worst_none:.3}");
    assert!(worst <= 0.03, "{worst}");
    assert!(worst_line > 3.0 * worst.max(0.05), "{worst_line}");
    assert!(worst_one < worst_none, "{worst_one} {worst_none}");
}

/// The seed's held task (5.2): the robot guarding an opponent's shot keeps guarding it when
/// the ball is passed to that opponent (now the first-level threat), until the primary
/// defenders stand on the new threat's line. The debug frame shows the threat and the guards.
#[test]
fn the_guard_of_a_receivers_shot_holds_it_until_the_primary_defenders_are_in_place() {
    // Their robot 3 has the ball on the touch line's side, their 4 waits nearer our goal.
    let mut scene = Scene::new(Situation::Play, (1.05, -1.5));
    scene.theirs[3] = (3, 1.2, -1.5);
    let mut playbook = playbook();
    let mut time = 1.0;
    let mut step = |scene: &Scene| {
        time += 1.0 / 60.0;
        playbook.step(&scene.world(time), time)
    };
    // Their robot 4, nearest our goal, is guarded first.
    let mut before = step(&scene);
    for _ in 0..10 {
        before = step(&scene);
    }
    let defense = before.1.defense.clone().expect("open play shows its defense");
    assert_eq!(defense.receiver, None);
    let first = defense.guards[0];
    assert_eq!(first.guarded, Some((4, domain::debug::Block::Shot)), "{defense:?}");
    let guard = first.robot.expect("a robot guards the first spot");
    // The pass to robot 4: the threat becomes it, and the guard holds its shot.
    scene.ball = Vec2::new(0.8, -1.5);
    scene.ball_vel = Vec2::new(-4.0, 0.0);
    let (mut plan, mut debug) = step(&scene);
    // It holds while the defenders are away (the ball on its way).
    for _ in 0..5 {
        scene.ball.x -= 4.0 / 60.0;
        (plan, debug) = step(&scene);
    }
    let defense = debug.defense.clone().expect("open play shows its defense");
    assert_eq!(defense.receiver, Some(4), "{defense:?}");
    let held = *defense.guards.iter().find(|g| g.held).expect("a held guard");
    assert!(held.held && held.robot == Some(guard), "{defense:?}");
    assert_eq!(held.guarded, Some((4, domain::debug::Block::Shot)));
    assert!((robot_plan(&plan, guard).target - held.pos).norm() < 1e-9);
    // The primary defenders come to their spots: the task ends.
    let defenders: Vec<(u8, Vec2)> = debug
        .roles
        .iter()
        .filter(|(_, r)| matches!(r, crate::playbook::roles::Role::Defender(_)))
        .map(|&(id, _)| (id, robot_plan(&plan, id).target))
        .collect();
    assert_eq!(defenders.len(), 2, "{:?}", debug.roles);
    for (id, spot) in defenders {
        let ours = scene.ours.iter_mut().find(|r| r.0 == id).unwrap();
        *ours = (id, spot.x, spot.y);
    }
    scene.ball.x -= 4.0 / 60.0;
    let (_, debug) = step(&scene);
    let defense = debug.defense.expect("open play shows its defense");
    assert_eq!(defense.receiver, Some(4));
    assert!(defense.guards.iter().all(|g| !g.held), "{defense:?}");
}

/// Two primary defenders each take the spot nearer them, whichever role number they hold:
/// the spots swap sides as the threat moves, and crossing in front of the goal opened it.
#[test]
fn the_two_defenders_take_the_spots_that_keep_them_from_crossing() {
    use crate::playbook::roles::Role;
    use crate::tactic::defender_spot;
    let world = Scene::new(Situation::Play, (-2.0, 1.0)).world(1.0);
    let config = StrategyConfig::default();
    let mut scene = crate::playbook::scene::Scene::new(&world, &config, MotionLimits::default(), None);
    let (s0, s1) = (defender_spot(&scene, 0, 2), defender_spot(&scene, 1, 2));
    assert!((s0 - s1).norm() > 0.15, "{s0:?} {s1:?}");
    // Robot 1 stands on spot 1 and holds Defender(0); robot 2 on spot 0 holds Defender(1).
    for (id, at) in [(1, s1), (2, s0)] {
        scene.ours.iter_mut().find(|r| r.id == id).unwrap().pos = at;
    }
    let targets = super::defender_targets(&scene, &[(1, Role::Defender(0)), (2, Role::Defender(1))]);
    assert_eq!(targets, vec![(1, s1), (2, s0)]);
    // Standing the other way round, they keep the numbers' spots.
    for (id, at) in [(1, s0), (2, s1)] {
        scene.ours.iter_mut().find(|r| r.id == id).unwrap().pos = at;
    }
    let targets = super::defender_targets(&scene, &[(1, Role::Defender(0)), (2, Role::Defender(1))]);
    assert_eq!(targets, vec![(1, s0), (2, s1)]);
}

/// Their two robots waiting nearer our goal than the ball, at about the same threat, their
/// ranks changing every frame: each is guarded by the same robot throughout (the guard's
/// hysteresis follows the opponent; on the rank's slot the two guards swapped every frame).
#[test]
fn each_opponent_keeps_its_guard_while_their_ranks_change() {
    let mut scene = Scene::new(Situation::Play, (1.05, -1.5));
    scene.theirs[3] = (3, 1.2, -1.5);
    scene.theirs[4] = (4, -0.5, -1.2);
    scene.theirs[5] = (5, -0.5, 1.2);
    let mut playbook = playbook();
    let mut guards_of = Vec::new();
    for k in 0..30 {
        let wobble = if k % 2 == 0 { 0.03 } else { -0.03 };
        scene.theirs[4].1 = -0.5 + wobble;
        scene.theirs[5].1 = -0.5 - wobble;
        let time = 1.0 + f64::from(k) / 60.0;
        let (_, debug) = playbook.step(&scene.world(time), time);
        let defense = debug.defense.expect("open play shows its defense");
        let guard = |opponent: u8| {
            defense
                .guards
                .iter()
                .find(|g| g.guarded.is_some_and(|(o, _)| o == opponent))
                .and_then(|g| g.robot)
        };
        guards_of.push((guard(4), guard(5)));
    }
    let (four, five) = guards_of[0];
    assert!(four.is_some() && five.is_some() && four != five, "{guards_of:?}");
    assert!(guards_of.iter().all(|&g| g == (four, five)), "{guards_of:?}");
}
