use super::*;
use domain::game::TeamGame;
use domain::BallState;

fn scene(situation: Situation, ball: Vec2, ours: &[(u8, f64, f64)]) -> World {
    World {
        time: 1.0,
        ball: Some(BallState {
            pos: ball,
            ..BallState::default()
        }),
        ours: ours
            .iter()
            .map(|&(id, x, y)| RobotState {
                id,
                pos: Vec2::new(x, y),
                ..RobotState::default()
            })
            .collect(),
        theirs: vec![],
        game: TeamGame {
            situation,
            ..TeamGame::default()
        },
        field: Field::division_b(),
        stale: false,
        ..World::default()
    }
}

fn plan_of(world: &World, id: u8) -> RobotPlan {
    *plan(world, &StrategyConfig::default())
        .robots
        .iter()
        .find(|p| p.id == id)
        .expect("every robot gets a plan")
}

const TEAM: [(u8, f64, f64); 4] = [(0, -4.0, 0.0), (1, 0.5, 0.5), (2, -1.0, 1.0), (3, -2.0, -1.0)];

#[test]
fn halt_stops_every_robot() {
    let world = scene(Situation::Halt, Vec2::zeros(), &TEAM);
    assert!(plan(&world, &StrategyConfig::default())
        .robots
        .iter()
        .all(|p| p.skill == Skill::Stop));
}

#[test]
fn the_goalkeeper_stands_between_ball_and_goal_in_the_defense_area() {
    let world = scene(Situation::Play, Vec2::new(-2.0, 1.5), &TEAM);
    let keeper = plan_of(&world, 0);
    assert!(world.field.in_our_defense_area(keeper.target, 0.0), "{keeper:?}");
    assert!(keeper.target.y > 0.0, "shifted toward the ball side: {keeper:?}");
}

#[test]
fn in_play_the_nearest_field_player_kicks_toward_their_goal() {
    let world = scene(Situation::Play, Vec2::new(1.0, 0.5), &TEAM);
    let attacker = plan_of(&world, 1);
    assert_eq!(attacker.skill, Skill::Kick);
    assert!(
        attacker.kick_target.x > 4.0 && attacker.kick_speed > 0.0,
        "{attacker:?}"
    );
    assert!((attacker.target - Vec2::new(1.0, 0.5)).norm() < 0.15);
}

#[test]
fn during_stop_nobody_is_sent_near_the_ball() {
    let world = scene(Situation::Stop, Vec2::new(-2.5, 0.0), &TEAM);
    for p in plan(&world, &StrategyConfig::default())
        .robots
        .iter()
        .filter(|p| p.id != 0)
    {
        assert_ne!(p.skill, Skill::Kick);
        assert!((p.target - Vec2::new(-2.5, 0.0)).norm() >= 0.5, "{p:?}");
    }
}

#[test]
fn kickoff_positions_are_in_our_half() {
    let world = scene(Situation::PrepareKickoff { ours: false }, Vec2::zeros(), &TEAM);
    for p in plan(&world, &StrategyConfig::default()).robots {
        assert!(p.target.x < 0.0, "{p:?}");
    }
}
