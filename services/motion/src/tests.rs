use super::*;
use domain::game::TeamGame;
use domain::{BallState, Field, Situation};

fn world(situation: Situation, robot: RobotState) -> World {
    World {
        time: 0.0,
        ball: Some(BallState {
            pos: Vec2::new(1.0, 0.0),
            ..BallState::default()
        }),
        ours: vec![robot],
        theirs: vec![],
        game: TeamGame {
            situation,
            our_goalkeeper: 9,
            ..TeamGame::default()
        },
        field: Field::division_b(),
        stale: false,
    }
}

fn go_to(target: Vec2) -> Plan {
    Plan {
        time: 0.0,
        robots: vec![RobotPlan {
            id: 1,
            skill: Skill::GoTo,
            target,
            ..RobotPlan::default()
        }],
    }
}

fn command(world: &World, plan: Option<&Plan>) -> RobotCommand {
    control(
        Inputs {
            world,
            plan,
            dt: 1.0 / 60.0,
        },
        &MotionConfig::default(),
    )[0]
}

fn robot_at(x: f64, y: f64) -> RobotState {
    RobotState {
        id: 1,
        pos: Vec2::new(x, y),
        ..RobotState::default()
    }
}

#[test]
fn a_robot_at_rest_accelerates_toward_its_target_within_the_limit() {
    let w = world(Situation::Play, robot_at(-2.0, 0.0));
    let c = command(&w, Some(&go_to(Vec2::new(-2.0, 2.0))));
    assert!(c.left > 0.0 && c.forward.abs() < 1e-6, "{c:?}");
    let speed = (c.forward.powi(2) + c.left.powi(2)).sqrt();
    assert!(
        speed <= 3.0 / 60.0 + 1e-9,
        "one period of acceleration at most: {speed}"
    );
}

#[test]
fn velocities_are_in_the_robots_own_frame() {
    let robot = RobotState {
        orientation: std::f64::consts::FRAC_PI_2,
        ..robot_at(-2.0, 0.0)
    };
    let c = command(&world(Situation::Play, robot), Some(&go_to(Vec2::new(-2.0, 2.0))));
    assert!(
        c.forward > 0.0 && c.left.abs() < 1e-6,
        "facing +y, so +y is forward: {c:?}"
    );
}

#[test]
fn during_stop_the_speed_stays_under_the_rule() {
    let robot = RobotState {
        vel: Vec2::new(0.0, 2.5),
        ..robot_at(-2.0, -2.0)
    };
    let c = command(&world(Situation::Stop, robot), Some(&go_to(Vec2::new(-2.0, 2.0))));
    assert!((c.forward.powi(2) + c.left.powi(2)).sqrt() <= 1.5);
}

#[test]
fn without_a_plan_or_in_halt_the_robots_brake() {
    let w = world(Situation::Play, robot_at(0.0, 0.0));
    assert!(command(&w, None).is_stop());
    let halted = world(Situation::Halt, robot_at(0.0, 0.0));
    assert!(command(&halted, Some(&go_to(Vec2::new(2.0, 0.0)))).is_stop());
}

#[test]
fn a_field_player_never_heads_into_the_defense_area() {
    let w = world(Situation::Play, robot_at(-2.0, 0.0));
    let inside = Vec2::new(-4.3, 0.0);
    let target = legal_target(inside, &w.ours[0], &w);
    assert!(!w.field.in_our_defense_area(target, 0.05), "{target:?}");
}

#[test]
fn a_robot_in_the_way_is_passed_beside() {
    let mut w = world(Situation::Play, robot_at(-2.0, 0.0));
    w.theirs.push(RobotState {
        id: 1,
        pos: Vec2::new(-1.0, 0.0),
        ..RobotState::default()
    });
    let waypoint = avoid(&w.ours[0], Vec2::new(0.0, 0.0), &w);
    assert!((waypoint - Vec2::new(-1.0, 0.0)).norm() >= CLEARANCE, "{waypoint:?}");
}
