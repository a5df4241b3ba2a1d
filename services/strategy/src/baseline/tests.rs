use super::*;
use domain::game::TeamGame;

fn scene(situation: Situation, ball: Vec2, ours: &[(u8, f64, f64)]) -> World {
    let mut world = crate::test_world::world(ball, ours, &[]);
    world.game = TeamGame {
        situation,
        ..TeamGame::default()
    };
    world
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

/// The world a set piece has come to: the referee's `situation` began at time 1 with the ball
/// at `spot`; `after` seconds later the ball lies at `now`. Its situation is what the
/// estimator publishes, followed by `BallInPlay`.
fn set_piece(situation: Situation, spot: Vec2, now: Vec2, after: f64) -> World {
    let mut in_play = domain::BallInPlay::default();
    let mut world = scene(situation, spot, &TEAM);
    world.game.situation = in_play.follow(&world);
    let mut later = scene(situation, now, &TEAM);
    later.time = world.time + after;
    later.game.situation = in_play.follow(&later);
    later
}

/// The set piece's world holds `expect`, and strategy plans for it what it plans for `expect`.
fn check(what: &str, world: &World, expect: Situation) {
    assert_eq!(world.game.situation, expect, "{what}");
    let as_expected = World {
        game: TeamGame {
            situation: expect,
            ..world.game
        },
        ..world.clone()
    };
    let config = StrategyConfig::default();
    assert_eq!(plan(world, &config), plan(&as_expected, &config), "{what}");
}

#[test]
fn after_a_set_piece_strategy_plans_normal_play_once_the_ball_is_in_play() {
    use Situation::{FreeKick, Kickoff, Play};
    let centre = Vec2::zeros();
    let kicked = Vec2::new(0.3, 0.1);
    let spot = Vec2::new(1.0, -1.0);
    let rolled = Vec2::new(1.2, -0.9);
    let cases = [
        ("our kickoff, kicked", Kickoff { ours: true }, centre, kicked, 0.3, Play),
        (
            "our kickoff, waiting",
            Kickoff { ours: true },
            centre,
            centre,
            5.0,
            Kickoff { ours: true },
        ),
        (
            "our kickoff, time out",
            Kickoff { ours: true },
            centre,
            centre,
            10.0,
            Play,
        ),
        (
            "their kickoff, kicked",
            Kickoff { ours: false },
            centre,
            kicked,
            0.3,
            Play,
        ),
        (
            "their free kick, kicked",
            FreeKick { ours: false },
            spot,
            rolled,
            0.5,
            Play,
        ),
        (
            "their free kick, waiting",
            FreeKick { ours: false },
            spot,
            spot,
            9.9,
            FreeKick { ours: false },
        ),
        (
            "their free kick, time out",
            FreeKick { ours: false },
            spot,
            spot,
            10.0,
            Play,
        ),
        (
            "our free kick, kicked",
            FreeKick { ours: true },
            spot,
            rolled,
            0.5,
            Play,
        ),
        (
            "our free kick, time out",
            FreeKick { ours: true },
            spot,
            spot,
            10.0,
            Play,
        ),
    ];
    for (what, situation, from, to, after, expect) in cases {
        check(what, &set_piece(situation, from, to, after), expect);
    }
}

#[test]
fn once_our_kickoff_is_in_play_the_supporters_leave_their_kickoff_spots() {
    let world = set_piece(
        Situation::Kickoff { ours: true },
        Vec2::zeros(),
        Vec2::new(0.3, 0.1),
        0.3,
    );
    let waiting = scene(Situation::Kickoff { ours: true }, Vec2::new(0.3, 0.1), &TEAM);
    let config = StrategyConfig::default();
    let (played, spots) = (plan(&world, &config), plan(&waiting, &config));
    // The goalkeeper (0) and the kicker (1, nearest the ball) aside, every robot moves on.
    for id in [2, 3] {
        let target = |p: &Plan| p.robots.iter().find(|r| r.id == id).unwrap().target;
        assert!(
            (target(&played) - target(&spots)).norm() > 0.5,
            "robot {id} stays on its spot"
        );
    }
}

#[test]
fn once_their_free_kick_is_in_play_our_attacker_goes_for_the_ball() {
    let spot = Vec2::new(1.0, -1.0);
    let world = set_piece(Situation::FreeKick { ours: false }, spot, Vec2::new(1.2, -0.9), 0.5);
    let waiting = scene(Situation::FreeKick { ours: false }, spot, &TEAM);
    assert_ne!(plan_of(&waiting, 1).skill, Skill::Kick, "kept off while it is theirs");
    assert_eq!(plan_of(&world, 1).skill, Skill::Kick);
}
