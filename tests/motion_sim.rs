//! Motion in closed loop with the built-in simulator (`integration_tests::closed_loop`): the
//! acceptance runs of random poses among moving robots, STOP and their free kick.

use domain::game::Color;
use domain::rules::STOP_MAX_SPEED;
use domain::{BallInPlay, Plan, RobotPlan, Situation, Skill, Vec2, World, ROBOT};
use integration_tests::closed_loop::*;
use motion::rules::{Rules, BALL_KEEP_OFF};
use motion::{legal_target, MotionState, ROBOT_CONTACT};
use simulator::{BallMotion, OperatorRequest, Robot, Simulator, TeamColor, TouchKind};
use stack_config::{Preset, SimulatorConfig};

/// 100 random poses among six robots moving at 1 m/s (`drive_to_random_poses`). Asserted: the
/// driver never touches another robot (centre distance above 0.18 m at every physics step),
/// every pose is reached, and of the goals whose straight path is free (`straight_path_free`:
/// the CalcMotion2D trajectory from the start state keeps `ROBOT_CLEARANCE` from the movers as
/// they will really move) at least 90% are reached within 1.1 times `time_2d` from the start
/// state. More seeds: `cargo bench -p benches --bench motion_closed_loop`.
#[test]
fn a_robot_reaches_random_poses_among_moving_robots_without_collision_near_the_calc_motion_time() {
    const GOALS: usize = 100;
    let report = drive_to_random_poses(Trial::ideal(2014, 0), GOALS);
    println!("{}", report.summary());
    assert_eq!(report.collisions, 0, "closest centre distance {}", report.min_clearance);
    assert!(report.min_clearance > ROBOT_CONTACT);
    assert!(
        report.arrivals.iter().all(|a| a.actual.is_some()),
        "every goal is reached"
    );
    let counted = report.ratios(true);
    let within = counted.iter().filter(|r| **r <= 1.1).count();
    assert!(
        counted.len() >= 30,
        "enough goals with a free straight path: {}",
        counted.len()
    );
    assert!(
        within * 10 >= counted.len() * 9,
        "at least 90% within 10% of time_2d: {within}/{}",
        counted.len()
    );
}

/// Six robots 2.2 m around the ball, each driving at it at 2.5 m/s; their plans go through the
/// ball to its far side (one robot is told to kick it).
fn around_the_ball(sim: &mut Simulator, ball: Vec2) -> Vec<(u32, Vec2)> {
    keep_only(sim, &[0, 1, 2, 3, 4, 5], &[]);
    sim.teleport_ball(ball, Vec2::zeros());
    (0..6u32)
        .map(|id| {
            let angle = f64::from(id) * std::f64::consts::FRAC_PI_3 + 0.3;
            let out = Vec2::new(angle.cos(), angle.sin());
            let start = Placement::at_rest(TeamColor::Blue, id, ball + out * 2.2, angle + std::f64::consts::PI);
            teleport(sim, start.moving(-out * 2.5));
            (id, ball - out * 1.2)
        })
        .collect()
}

fn plans_through(targets: &[(u32, Vec2)], world: &World) -> Plan {
    let ball = world.ball.unwrap().pos;
    Plan {
        time: world.time,
        robots: targets
            .iter()
            .map(|&(id, target)| RobotPlan {
                id: id as u8,
                skill: if id == 5 { Skill::Kick } else { Skill::GoTo },
                target: if id == 4 { ball } else { target },
                orientation: 0.0,
                kick_target: Vec2::new(4.5, 0.0),
                kick_speed: 4.0,
                ..RobotPlan::default()
            })
            .collect(),
    }
}

/// STOP from the simulator's referee: six robots 2.2 m from the ball, driving at it at 2.5 m/s,
/// with plans through the ball (one told to kick it). From the first second on, at every
/// physics step: no robot faster than 1.5 m/s, no hull within 0.5 m of the ball; in the end
/// every robot is at its legal target (it went around, it did not just stop).
#[test]
fn during_stop_no_robot_exceeds_the_speed_limit_or_comes_near_the_ball() {
    let mut sim = simulator(11);
    let ball = Vec2::new(0.5, 0.3);
    let targets = around_the_ball(&mut sim, ball);
    sim.operator_request(OperatorRequest::Stop);
    let mut state = MotionState::default();
    let (mut max_speed, mut min_ball, mut min_robots) = (0.0_f64, f64::INFINITY, f64::INFINITY);
    let mut max_speed_first_second = 0.0_f64;
    run_ours(
        &mut sim,
        &mut state,
        Run {
            seconds: 8.0,
            situation: None,
            plans: &|w| plans_through(&targets, w),
            latency_error: 0.0,
        },
        &mut |sim, _| {
            let ours: Vec<&Robot> = sim.robots().iter().filter(|r| r.present).collect();
            let speed = ours.iter().map(|r| r.vel.norm()).fold(0.0, f64::max);
            if sim.time() < 1.0 {
                max_speed_first_second = max_speed_first_second.max(speed);
                return;
            }
            max_speed = max_speed.max(speed);
            let ball = sim.ball().pos;
            for (i, r) in ours.iter().enumerate() {
                min_ball = min_ball.min((r.pos - ball).norm());
                for o in &ours[i + 1..] {
                    min_robots = min_robots.min((r.pos - o.pos).norm());
                }
            }
        },
    );
    println!(
        "STOP: max speed {max_speed:.3} m/s after 1 s ({max_speed_first_second:.3} before); closest centre to the \
         ball {min_ball:.3} m (hull to ball {:.3} m); closest robots {min_robots:.3} m",
        min_ball - ROBOT.ball_contact_distance()
    );
    assert!(max_speed <= STOP_MAX_SPEED, "{max_speed}");
    assert!(min_ball >= BALL_KEEP_OFF, "hull within 0.5 m of the ball: {min_ball}");
    assert!(min_robots > ROBOT_CONTACT, "{min_robots}");
    // They went around the ball, not just stopped: every robot is at its legal target.
    let world = world_of(&sim, Situation::Stop);
    let rules = Rules::new(&world);
    let plan = plans_through(&targets, &world);
    for p in &plan.robots {
        let r = world.our_robot(p.id).unwrap();
        let wanted = if p.skill == Skill::Kick { ball } else { p.target };
        let legal = legal_target(wanted, r, &world, &rules);
        if p.skill != Skill::Kick {
            assert!(
                (r.pos - legal).norm() < 0.05,
                "robot {} at {:?}, not {legal:?}",
                p.id,
                r.pos
            );
        }
    }
}

/// Our robots under motion in the worlds the stack publishes: the simulator referee's
/// situation, normal play once its set piece's ball is in play (`BallInPlay`, followed every
/// control period as the estimator does).
struct AsTheStack {
    sim: Simulator,
    motion: MotionState,
    in_play: BallInPlay,
}

impl AsTheStack {
    /// Runs for `seconds` with `plans`, observing every physics step; returns the situation of
    /// the last world.
    fn run(&mut self, seconds: f64, plans: &dyn Fn(&World) -> Plan, observe: &mut dyn FnMut(&Simulator)) -> Situation {
        let sim = &mut self.sim;
        let end = sim.time() + seconds;
        let mut next_control = sim.time();
        let mut situation = Situation::Halt;
        while sim.time() < end - 1e-9 {
            next_control += CONTROL_DT;
            let referee = Situation::from_referee(&sim.referee_state(), Color::Blue);
            situation = self.in_play.follow(&world_of(sim, referee));
            let frame = Run {
                seconds: next_control - sim.time(),
                situation: Some(situation),
                plans,
                latency_error: 0.0,
            };
            run_ours(sim, &mut self.motion, frame, &mut |sim, _| observe(sim));
        }
        situation
    }
}

/// Their direct free kick from the simulator's referee, the same robots and plans: no hull
/// within 0.5 m of the ball until it is in play; once it has rolled off (the command stays
/// DIRECT_FREE, the worlds say normal play), our robots go for it: one of them touches it
/// within 3 s, while the referee still says DIRECT_FREE. (Robot 5, told to kick at their
/// goal, may score soon after; the referee then moves on, so the touch is where it is judged.)
#[test]
fn during_their_free_kick_our_robots_keep_off_the_ball_until_it_is_in_play() {
    let mut sim = simulator(13);
    let ball = Vec2::new(0.5, 0.3);
    let targets = around_the_ball(&mut sim, ball);
    sim.operator_request(OperatorRequest::FreeKick(TeamColor::Yellow));
    let mut stack = AsTheStack {
        sim,
        motion: MotionState::default(),
        in_play: BallInPlay::default(),
    };
    let plans = |w: &World| plans_through(&targets, w);
    let mut min_ball_before = f64::INFINITY;
    let before = stack.run(4.0, &plans, &mut |sim| {
        let ball = sim.ball().pos;
        let closest = sim.robots().iter().filter(|r| r.present).map(|r| (r.pos - ball).norm());
        min_ball_before = min_ball_before.min(closest.fold(f64::INFINITY, f64::min));
    });
    assert_eq!(before, Situation::FreeKick { ours: false });
    // The kick: the ball rolls off; the command stays DIRECT_FREE.
    let kicked_at = stack.sim.time();
    stack.sim.teleport_ball(stack.sim.ball().pos, Vec2::new(-0.6, 0.0));
    let ours_since_kick = |sim: &Simulator| {
        sim.last_touch()
            .filter(|(touch, at)| touch.team == TeamColor::Blue && *at > kicked_at)
            .map(|(touch, at)| (touch.id, at - kicked_at))
    };
    let mut touched = None;
    while touched.is_none() && stack.sim.time() < kicked_at + 3.0 {
        let worlds = stack.run(CONTROL_DT, &plans, &mut |_| {});
        let referee = Situation::from_referee(&stack.sim.referee_state(), Color::Blue);
        touched = ours_since_kick(&stack.sim).map(|touch| (touch, referee, worlds));
    }
    println!(
        "their free kick: closest centre to the ball {min_ball_before:.3} m before the kick; after it, our first \
         touch (robot, s after the kick), the referee and the worlds then: {touched:?}"
    );
    assert!(min_ball_before >= BALL_KEEP_OFF, "{min_ball_before}");
    let Some((_, referee, worlds)) = touched else {
        panic!("after the kick the ball is free, yet none of ours touched it within 3 s");
    };
    assert_eq!(referee, Situation::FreeKick { ours: false });
    assert_eq!(worlds, Situation::Play);
}

/// 50 passes of random speed and direction, each to a receiver standing off the ball's path
/// with time to get there (`receive_passes`): at least 95% are intercepted, with the receive
/// skill (facing the ball, dribbler on) and with the intercept skill (facing their goal, kicker
/// armed); the receiver never enters a defense area or leaves the field, also in the 1.5 s
/// after the touch; most received balls are held by the dribbler.
#[test]
fn passes_of_random_speed_and_direction_are_intercepted() {
    for (skill, seed) in [(Skill::Receive, 50), (Skill::Intercept, 51)] {
        let report = receive_passes(Trial::ideal(seed, 0), 50, skill);
        println!("{skill:?}: {}", report.summary());
        assert_eq!(report.outcomes.len(), 50);
        assert!(report.intercepted() * 100 >= 95 * 50, "{skill:?}: {}", report.summary());
        assert_eq!(report.violations, 0, "{skill:?}: {}", report.summary());
        if skill == Skill::Receive {
            // Giving way makes the dribbler hold most balls (without it, 16 of these 50).
            let caught = report
                .outcomes
                .iter()
                .filter(|o| o.touch == Some(TouchKind::Dribble))
                .count();
            assert!(caught >= 20, "{}", report.summary());
        }
    }
}

/// The dribble skill collects a ball lying in the field (facing it first) and carries it to
/// the target: in the end the dribbler holds it within 5 cm of the target, and from the first catch on the ball
/// never leaves the robot's front by more than a few centimetres. Three starts: behind the
/// ball, beside it, and facing away from it.
#[test]
fn a_robot_collects_the_ball_and_carries_it_to_the_target() {
    let target = Vec2::new(2.5, -1.0);
    for (seed, start, heading) in [
        (21, Vec2::new(-1.0, -0.5), 0.0),
        (22, Vec2::new(1.0, 2.0), -1.0),
        (23, Vec2::new(2.0, 1.5), 0.5),
    ] {
        let mut sim = simulator(seed);
        keep_only(&mut sim, &[1], &[]);
        teleport(&mut sim, Placement::at_rest(TeamColor::Blue, 1, start, heading));
        sim.teleport_ball(Vec2::new(1.0, 1.0), Vec2::zeros());
        let mut state = MotionState::default();
        let plan = move |w: &World| Plan {
            time: w.time,
            robots: vec![RobotPlan {
                id: 1,
                skill: Skill::Dribble,
                target,
                orientation: -0.5,
                dribbler: 1.0,
                ..RobotPlan::default()
            }],
        };
        let (mut caught_at, mut farthest_after_catch) = (None, 0.0_f64);
        run_ours(
            &mut sim,
            &mut state,
            Run {
                seconds: 10.0,
                situation: Some(Situation::Play),
                plans: &plan,
                latency_error: 0.0,
            },
            &mut |sim, _| {
                let held = matches!(sim.ball().motion, BallMotion::Held { id: 1, .. });
                if held && caught_at.is_none() {
                    caught_at = Some(sim.time());
                }
                if caught_at.is_some() {
                    let r = sim.robot(TeamColor::Blue, 1).unwrap();
                    farthest_after_catch = farthest_after_catch.max((sim.ball().pos - r.pos).norm());
                }
            },
        );
        let robot = sim.robot(TeamColor::Blue, 1).unwrap();
        let ball = sim.ball();
        println!(
            "start {start:?}: caught at {caught_at:?} s, ball {:.3?} (target {target:?}), farthest from the robot after \
             the catch {farthest_after_catch:.3} m",
            ball.pos
        );
        assert!(caught_at.is_some(), "{start:?}: never caught");
        assert!(
            matches!(ball.motion, BallMotion::Held { id: 1, .. }),
            "{start:?}: held at the end"
        );
        assert!((ball.pos - target).norm() < 0.05, "{start:?}: ball at {:?}", ball.pos);
        assert!(
            (robot.orientation + 0.5).abs() < 0.1,
            "{start:?}: facing {}",
            robot.orientation
        );
        assert!(farthest_after_catch < 0.13, "{start:?}: {farthest_after_catch}");
    }
}

/// The kick skill, from starts all around the ball (in front of it too, where the robot must
/// go around it): the robot kicks it, toward the target within 3 degrees and near the asked
/// speed, without pushing it away first (it is still within 5 cm of its spot at the kick).
#[test]
fn a_robot_kicks_the_ball_toward_the_target_from_any_side() {
    let spot = Vec2::new(0.5, -0.5);
    let goal = Vec2::new(4.5, 0.0);
    let aim = (goal - spot).normalize();
    for k in 0..8 {
        let angle = f64::from(k) * std::f64::consts::FRAC_PI_4;
        let start = spot + Vec2::new(angle.cos(), angle.sin()) * 1.0;
        let mut sim = simulator(30 + k as u64);
        keep_only(&mut sim, &[1], &[]);
        teleport(&mut sim, Placement::at_rest(TeamColor::Blue, 1, start, angle));
        sim.teleport_ball(spot, Vec2::zeros());
        let mut state = MotionState::default();
        let plan = move |w: &World| Plan {
            time: w.time,
            robots: vec![RobotPlan {
                id: 1,
                skill: Skill::Kick,
                kick_target: goal,
                kick_speed: 4.0,
                ..RobotPlan::default()
            }],
        };
        let mut kick = None;
        let mut moved_before = 0.0_f64;
        run_ours(
            &mut sim,
            &mut state,
            Run {
                seconds: 6.0,
                situation: Some(Situation::Play),
                plans: &plan,
                latency_error: 0.0,
            },
            &mut |sim, _| {
                if kick.is_some() {
                    return;
                }
                match sim.last_touch() {
                    Some((touch, _)) if touch.kind == TouchKind::Kick => kick = Some(sim.ball().vel),
                    _ => moved_before = moved_before.max((sim.ball().pos - spot).norm()),
                }
            },
        );
        let r = sim.robot(TeamColor::Blue, 1).unwrap();
        let vel = kick.unwrap_or_else(|| {
            panic!(
                "start {start:?}: no kick; robot at {:?} facing {:.2}, ball at {:?}",
                r.pos,
                r.orientation,
                sim.ball().pos
            )
        });
        let error = (vel.normalize().dot(&aim)).clamp(-1.0, 1.0).acos().to_degrees();
        println!(
            "start {k}: kick {:.2} m/s, {error:.2} degrees off, ball moved {moved_before:.3} m before",
            vel.norm()
        );
        assert!(error < 3.0, "start {k}: {error} degrees off");
        assert!((vel.norm() - 4.0).abs() < 0.4, "start {k}: {} m/s", vel.norm());
        assert!(
            moved_before < 0.05,
            "start {k}: pushed {moved_before} m before the kick"
        );
    }
}

/// A kick with no speed (a passer waiting for its kick time) goes round the ball to line up
/// behind it and waits there: from the wrong side too, it never touches the ball.
#[test]
fn a_kick_with_no_speed_lines_up_behind_the_ball_without_touching_it() {
    let spot = Vec2::new(0.5, 0.0);
    let target = Vec2::new(-2.0, 0.0);
    for start in [Vec2::new(-0.5, 0.0), Vec2::new(0.5, 1.0), Vec2::new(1.5, 0.3)] {
        let mut sim = simulator(43);
        keep_only(&mut sim, &[1], &[]);
        teleport(&mut sim, Placement::at_rest(TeamColor::Blue, 1, start, 0.0));
        sim.teleport_ball(spot, Vec2::zeros());
        let plan = move |w: &World| Plan {
            time: w.time,
            robots: vec![RobotPlan {
                id: 1,
                skill: Skill::Kick,
                kick_target: target,
                ..RobotPlan::default()
            }],
        };
        play_for(&mut sim, 4.0, &plan, &mut |_, _| {});
        let robot = sim.robot(TeamColor::Blue, 1).unwrap();
        let ball = sim.ball();
        assert!(
            sim.last_touch().is_none(),
            "from {start:?}: touched {:?}",
            sim.last_touch()
        );
        assert!(
            (ball.pos - spot).norm() < 0.01,
            "from {start:?}: the ball moved to {:?}",
            ball.pos
        );
        // Behind it as seen from the target: on the +x side, on the line.
        assert!(
            robot.pos.x > spot.x + 0.1 && robot.pos.y.abs() < 0.05,
            "from {start:?}: at {:?}",
            robot.pos
        );
    }
}

/// A chip: the plan's `chip_speed` (and no flat kick) lifts the ball over an opponent standing
/// 0.6 m in front of it, which a flat kick would hit; it lands beyond without touching it.
#[test]
fn a_chip_kick_lifts_the_ball_over_a_robot_in_the_way() {
    let spot = Vec2::new(0.0, 0.0);
    let target = Vec2::new(3.0, 0.0);
    let mut sim = simulator(41);
    keep_only(&mut sim, &[1], &[2]);
    teleport(
        &mut sim,
        Placement::at_rest(TeamColor::Blue, 1, Vec2::new(-0.5, 0.0), 0.0),
    );
    teleport(
        &mut sim,
        Placement::at_rest(TeamColor::Yellow, 2, Vec2::new(0.6, 0.0), 0.0),
    );
    sim.teleport_ball(spot, Vec2::zeros());
    let plan = move |w: &World| Plan {
        time: w.time,
        robots: vec![RobotPlan {
            id: 1,
            skill: Skill::Kick,
            kick_target: target,
            chip_speed: 3.0,
            ..RobotPlan::default()
        }],
    };
    let (mut highest, mut touched_by_them) = (0.0_f64, false);
    play_for(&mut sim, 4.0, &plan, &mut |sim, _| {
        highest = highest.max(sim.ball().z);
        touched_by_them |= matches!(sim.last_touch(), Some((t, _)) if t.team == TeamColor::Yellow);
    });
    let ball = sim.ball();
    println!("chip: highest {highest:.3} m, ball at {:.2?}", ball.pos);
    assert!(highest > 0.15, "never above a robot: {highest} m");
    assert!(!touched_by_them, "the opponent touched it");
    assert!(ball.pos.x > 1.0, "landed short: {:?}", ball.pos);
}

/// One robot 0.25 m from the ball in STOP, its spot 0.65 m beyond the ball on the other side
/// (`toward`): the closest its centre comes to the ball after the first second, and where it
/// ends. Before issue 9 it passed the ball at 0.43 m (centre; hull 0.32 m) in the open field.
fn leaving_the_ball(ball: Vec2, toward: Vec2) -> (f64, Vec2) {
    let mut sim = simulator(5);
    keep_only(&mut sim, &[0], &[]);
    sim.teleport_ball(ball, Vec2::zeros());
    let toward = toward.normalize();
    teleport(
        &mut sim,
        Placement::at_rest(TeamColor::Blue, 0, ball - toward * 0.25, 0.0),
    );
    let spot = ball + toward * 0.65;
    let plans = move |w: &World| Plan {
        time: w.time,
        robots: vec![RobotPlan {
            id: 0,
            skill: Skill::GoTo,
            target: spot,
            ..RobotPlan::default()
        }],
    };
    let mut closest = f64::INFINITY;
    run_ours(
        &mut sim,
        &mut MotionState::default(),
        Run {
            seconds: 6.0,
            situation: Some(Situation::Stop),
            plans: &plans,
            latency_error: 0.0,
        },
        &mut |sim, _| {
            if sim.time() >= 1.0 {
                let r = sim.robot(TeamColor::Blue, 0).unwrap();
                closest = closest.min((r.pos - sim.ball().pos).norm());
            }
        },
    );
    (closest, sim.robot(TeamColor::Blue, 0).unwrap().pos)
}

/// Leaving the ball in STOP goes outward first, then around, wherever the ball lies: in the
/// open, by a line, in a corner, by their defense area. After the first second no hull is
/// within 0.5 m of the ball, and the robot ends at its (legal) spot.
#[test]
fn a_robot_leaving_the_ball_in_stop_goes_out_first_then_around() {
    let cases = [
        ("open field", Vec2::new(0.5, 0.3), Vec2::new(1.0, 0.0)),
        ("by the touch line", Vec2::new(-1.0, 2.85), Vec2::new(0.3, -1.0)),
        ("in a corner", Vec2::new(4.35, -2.85), Vec2::new(-1.0, 1.0)),
        ("along the goal line", Vec2::new(4.4, 2.0), Vec2::new(0.0, -1.0)),
        ("by their defense area", Vec2::new(3.2, 0.3), Vec2::new(-1.0, -0.2)),
    ];
    for (name, ball, toward) in cases {
        let (closest, end) = leaving_the_ball(ball, toward);
        println!("{name}: closest centre to the ball after 1 s {closest:.3} m, ends at {end:?}");
        assert!(
            closest >= BALL_KEEP_OFF,
            "{name}: came within {closest} m of the ball (centre)"
        );
        let spot = ball + toward.normalize() * 0.65;
        assert!((end - spot).norm() < 0.05, "{name}: ended at {end:?}, not at {spot:?}");
    }
}

/// Where the ball rests, and where it is to be kicked to.
struct Blocked {
    name: &'static str,
    ball: Vec2,
    kick_target: Vec2,
    /// An opponent standing still there.
    opponent: Option<Vec2>,
    /// Expected: within 6 s the ball is 1 m or more from where it lay.
    cleared: bool,
}

/// What became of a blocked ball: when our robot first touched it (s), and how far the ball
/// is from where it lay in the end (m).
struct Outcome {
    first_touch: Option<f64>,
    moved: f64,
}

/// Our blue robots under motion in normal play for `seconds` with `plans` (the simulator's
/// true latency told to motion), observing every physics step.
fn play_for(
    sim: &mut Simulator,
    seconds: f64,
    plans: &dyn Fn(&World) -> Plan,
    observe: &mut dyn FnMut(&Simulator, &MotionState),
) {
    run_ours(
        sim,
        &mut MotionState::default(),
        Run {
            seconds,
            situation: Some(Situation::Play),
            plans,
            latency_error: 0.0,
        },
        observe,
    );
}

/// Robot `id` told to kick the ball to `kick_target` at 4 m/s, every frame.
fn kick_plan(id: u8, kick_target: Vec2) -> impl Fn(&World) -> Plan {
    move |w: &World| Plan {
        time: w.time,
        robots: vec![RobotPlan {
            id,
            skill: Skill::Kick,
            kick_target,
            kick_speed: 4.0,
            ..RobotPlan::default()
        }],
    }
}

/// Our robot told to kick the resting ball, starting 1 m off, for `seconds`.
fn kick_blocked(case: &Blocked, seconds: f64) -> Outcome {
    let mut sim = simulator(3);
    keep_only(&mut sim, &[0], &[]);
    if let Some(at) = case.opponent {
        sim.set_robot_present(TeamColor::Yellow, 0, true);
        teleport(
            &mut sim,
            Placement::at_rest(TeamColor::Yellow, 0, at, std::f64::consts::PI),
        );
    }
    sim.teleport_ball(case.ball, Vec2::zeros());
    let field = *sim.field();
    let start = Vec2::new(
        (case.ball.x - 1.0).clamp(-field.half_length(), field.half_length()),
        (case.ball.y * 0.7).clamp(-field.half_width(), field.half_width()),
    );
    teleport(&mut sim, Placement::at_rest(TeamColor::Blue, 0, start, 0.0));
    let kick_target = case.kick_target;
    let plans = kick_plan(0, kick_target);
    let began = sim.time();
    let mut touched = None;
    run_ours(
        &mut sim,
        &mut MotionState::default(),
        Run {
            seconds,
            situation: Some(Situation::Play),
            plans: &plans,
            latency_error: 0.0,
        },
        &mut |sim, _| {
            let ours = sim.last_touch().filter(|(t, _)| t.team == TeamColor::Blue && t.id == 0);
            if let (None, Some((_, at))) = (touched, ours) {
                touched = Some(at - began);
            }
        },
    );
    Outcome {
        first_touch: touched,
        moved: (sim.ball().pos - case.ball).norm(),
    }
}

/// The attacker gets to a ball whose approach is blocked: with the point behind it beyond a
/// wall, in the walls' corner, in their defense area, inside our goal post (our goalkeeper),
/// or in an opponent resting against the ball, it comes another way (a turned kick, a touch,
/// or pulling the ball off with the dribbler) and touches the ball within 3 s. Before issue 9
/// it waited behind the ball in the first three; before the pull, in the last two. Where
/// `cleared`, the ball is also at least 1 m away after 6 s. Still open: in the corner and before their area the
/// robot touches the ball but does not get it out (it stays within 0.1 m of its spot).
#[test]
fn the_attacker_gets_to_a_ball_whose_approach_is_blocked() {
    let goal = Vec2::new(4.5, 0.0);
    let cases = [
        Blocked {
            name: "against the wall",
            ball: Vec2::new(1.0, 3.28),
            kick_target: goal,
            opponent: None,
            cleared: true,
        },
        Blocked {
            name: "in the walls' corner",
            ball: Vec2::new(4.77, 3.27),
            kick_target: goal,
            opponent: None,
            cleared: false,
        },
        Blocked {
            name: "before their defense area, passed back",
            ball: Vec2::new(3.45, 0.3),
            kick_target: Vec2::new(0.0, 0.3),
            opponent: None,
            cleared: false,
        },
        // Robot 0 is our goalkeeper: it may enter our area, where the ball lies at our post's
        // end, the point behind it inside the post.
        Blocked {
            name: "against our goal post, cleared by the keeper",
            ball: Vec2::new(-4.478, 0.505),
            kick_target: Vec2::new(0.0, 2.0),
            opponent: None,
            cleared: true,
        },
        // The ball 0.14 m from an opponent's centre, on the way to their goal.
        Blocked {
            name: "against an opponent",
            ball: Vec2::new(1.0, 0.0),
            kick_target: goal,
            opponent: Some(Vec2::new(1.14, 0.0)),
            cleared: true,
        },
    ];
    let failed: Vec<String> = cases
        .iter()
        .filter_map(|case| {
            let outcome = kick_blocked(case, 6.0);
            println!(
                "{}: first touch {:?} s, the ball {:.2} m from its spot after 6 s",
                case.name, outcome.first_touch, outcome.moved
            );
            let touched = outcome.first_touch.is_some_and(|t| t <= 3.0);
            let cleared = !case.cleared || outcome.moved >= 1.0;
            (!touched || !cleared).then(|| format!("{} (touched in 3 s: {touched}, cleared: {cleared})", case.name))
        })
        .collect();
    assert!(failed.is_empty(), "{failed:?}");
}

/// A ball rolling at `speed` in direction `heading` (rad) from the centre, our robot starting
/// at `offset` from it at rest, told to kick it at their goal: when (s) it kicked, if it did,
/// and how far (degrees) the kicked ball's direction is from the goal's.
fn kick_rolling(preset: Preset, heading: f64, speed: f64, offset: Vec2) -> (Option<f64>, f64) {
    let goal = Vec2::new(4.5, 0.0);
    let mut sim = simulator_with(
        40,
        SimulatorConfig {
            preset,
            ..SimulatorConfig::default()
        },
    );
    keep_only(&mut sim, &[1], &[]);
    teleport(&mut sim, Placement::at_rest(TeamColor::Blue, 1, offset, 0.0));
    sim.teleport_ball(Vec2::zeros(), Vec2::new(heading.cos(), heading.sin()) * speed);
    let plan = kick_plan(1, goal);
    let began = sim.time();
    let mut kick = None;
    play_for(&mut sim, 3.0, &plan, &mut |sim, _| {
        let kicked = sim.last_touch().filter(|(t, _)| t.kind == TouchKind::Kick);
        if let (None, Some((_, at))) = (kick, kicked) {
            kick = Some((at - began, sim.ball().vel, sim.ball().pos));
        }
    });
    kick.map_or((None, 180.0), |(at, vel, pos)| {
        let aim = (goal - pos).normalize();
        (Some(at), vel.normalize().dot(&aim).clamp(-1.0, 1.0).acos().to_degrees())
    })
}

/// A rolling ball is kicked where the robot meets it, not chased where it was: from beside
/// it, whichever way it rolls (toward the kick, across, away), the robot kicks it within
/// 2 s (3 s when it rolls away at 1.2 m/s: it has to be caught up with), toward the target
/// within 20 degrees. Before, the robot aimed behind where the ball was: balls rolling
/// against the kick (135 and 180 degrees) and fast ones across were never kicked in 3 s.
#[test]
fn a_robot_kicks_a_rolling_ball_toward_the_target() {
    let mut failed = Vec::new();
    for preset in [Preset::Ideal, Preset::Realistic] {
        for k in 0..8 {
            let heading = f64::from(k) * std::f64::consts::FRAC_PI_4;
            for (speed, side) in [(0.8, 0.6), (1.2, -0.6)] {
                let (at, error) = kick_rolling(preset, heading, speed, Vec2::new(0.0, side));
                let degrees = heading.to_degrees();
                println!("{preset:?}: rolling {degrees:.0} deg at {speed} m/s, robot {side} m aside: kicked at {at:?} s, {error:.1} degrees off");
                let away = heading.cos() > 0.1 && speed > 1.0;
                let limit = if away { 2.5 } else { 2.0 };
                if !at.is_some_and(|t| t <= limit) || error > 20.0 {
                    failed.push(format!(
                        "{preset:?} {degrees:.0} deg {speed} m/s: {at:?} s, {error:.1} deg"
                    ));
                }
            }
        }
    }
    assert!(failed.is_empty(), "{failed:?}");
}

/// While our kickoff is prepared, the robot planned to the ball (the kicker) waits lined up
/// behind it, going round it from the far side without touching it, while every other robot
/// keeps the STOP distance (one planned 0.3 m from the ball stops 0.5 m off). Before, motion
/// kept the kicker off too: it came in only after NORMAL_START, seconds of the kickoff lost.
#[test]
fn at_our_kickoff_preparation_the_kicker_waits_at_the_ball_and_the_others_keep_off() {
    let mut sim = simulator(17);
    keep_only(&mut sim, &[1, 2], &[]);
    let spot = Vec2::new(-0.21, 0.0);
    // The kicker starts on the wrong side of the ball: it must go round it.
    teleport(
        &mut sim,
        Placement::at_rest(TeamColor::Blue, 1, Vec2::new(0.6, 0.1), 0.0),
    );
    teleport(
        &mut sim,
        Placement::at_rest(TeamColor::Blue, 2, Vec2::new(-1.0, -1.0), 0.0),
    );
    sim.teleport_ball(Vec2::zeros(), Vec2::zeros());
    let plans = move |w: &World| Plan {
        time: w.time,
        robots: vec![
            RobotPlan {
                id: 1,
                skill: Skill::GoTo,
                target: spot,
                ..RobotPlan::default()
            },
            RobotPlan {
                id: 2,
                skill: Skill::GoTo,
                target: Vec2::new(-0.3, -0.05),
                ..RobotPlan::default()
            },
        ],
    };
    let mut touched = false;
    let mut closest_other = f64::INFINITY;
    run_ours(
        &mut sim,
        &mut MotionState::default(),
        Run {
            seconds: 4.0,
            situation: Some(Situation::PrepareKickoff { ours: true }),
            plans: &plans,
            latency_error: 0.0,
        },
        &mut |sim, _| {
            touched |= sim.last_touch().is_some();
            let other = sim.robot(TeamColor::Blue, 2).unwrap();
            closest_other = closest_other.min((other.pos - sim.ball().pos).norm());
        },
    );
    let kicker = sim.robot(TeamColor::Blue, 1).unwrap().pos;
    println!("kicker at {kicker:?} (spot {spot:?}), the other's closest centre to the ball {closest_other:.3} m, touched {touched}");
    assert!(
        (kicker - spot).norm() < 0.05,
        "the kicker at {kicker:?}, not at {spot:?}"
    );
    assert!(!touched, "the ball was touched while the kickoff was prepared");
    assert!(closest_other >= BALL_KEEP_OFF, "{closest_other}");
}

/// Our robot 1 at the origin facing +x with the ball on its front, an opponent standing
/// `opponent` (if any), told to kick to `target` at 4 m/s: when it kicked (s), how far
/// (degrees) the ball's direction was from the target's, and the farthest the ball got from
/// the robot's front before the kick (m).
fn kick_held(target: Vec2, opponent: Option<Vec2>) -> (Option<f64>, f64, f64) {
    let mut sim = simulator_with(
        41,
        SimulatorConfig {
            preset: Preset::Realistic,
            ..SimulatorConfig::default()
        },
    );
    let blockers: &[u32] = if opponent.is_some() { &[0] } else { &[] };
    keep_only(&mut sim, &[1], blockers);
    teleport(&mut sim, Placement::at_rest(TeamColor::Blue, 1, Vec2::zeros(), 0.0));
    if let Some(at) = opponent {
        teleport(
            &mut sim,
            Placement::at_rest(TeamColor::Yellow, 0, at, std::f64::consts::PI),
        );
    }
    sim.teleport_ball(Vec2::new(ROBOT.front_distance + 0.0215 + 0.002, 0.0), Vec2::zeros());
    let plan = kick_plan(1, target);
    let began = sim.time();
    let (mut kick, mut loose) = (None, 0.0_f64);
    play_for(&mut sim, 3.0, &plan, &mut |sim, _| {
        if kick.is_some() {
            return;
        }
        if sim.last_touch().is_some_and(|(t, _)| t.kind == TouchKind::Kick) {
            kick = Some((sim.time() - began, sim.ball().vel, sim.ball().pos));
            return;
        }
        let r = sim.robot(TeamColor::Blue, 1).unwrap();
        let front = r.pos + domain::geometry::unit_from_angle(r.orientation) * ROBOT.front_distance;
        loose = loose.max((sim.ball().pos - front).norm());
    });
    match kick {
        Some((at, vel, pos)) => {
            let aim = (target - pos).normalize();
            let error = vel.normalize().dot(&aim).clamp(-1.0, 1.0).acos().to_degrees();
            (Some(at), error, loose)
        }
        None => (None, 180.0, loose),
    }
}

/// A robot with the ball on its dribbler kicks it toward a target to its side or behind it by
/// turning with the ball, not by going round it: within 2 s, within 6 degrees, the ball never
/// more than 5 cm from its front meanwhile, also with an opponent standing beside the ball; at
/// -90 degrees that opponent stands in the kick's way, and the kick is turned past it (10-45
/// degrees off the target). Before, it let the ball go (0.2 m and more from its front) to get
/// behind it; in games, with an opponent pressing there, it circled and lost the ball.
#[test]
fn a_robot_holding_the_ball_turns_with_it_and_kicks() {
    let mut failed = Vec::new();
    for degrees in [45.0_f64, 90.0, 135.0, 180.0, -120.0, -90.0] {
        let a = degrees.to_radians();
        let target = Vec2::new(3.0 * a.cos(), 3.0 * a.sin());
        for opponent in [None, Some(Vec2::new(0.15, -0.2))] {
            let (at, error, loose) = kick_held(target, opponent);
            println!("target at {degrees} deg, opponent {opponent:?}: kicked at {at:?} s, {error:.1} deg off, ball up to {loose:.3} m from the front");
            let in_the_way = degrees == -90.0 && opponent.is_some();
            let aimed = if in_the_way {
                (10.0..=45.0).contains(&error)
            } else {
                error <= 6.0
            };
            if !at.is_some_and(|t| t <= 2.0) || !aimed || loose > 0.05 {
                failed.push(format!(
                    "{degrees} deg {opponent:?}: {at:?} s, {error:.1} deg, {loose:.3} m"
                ));
            }
        }
    }
    assert!(failed.is_empty(), "{failed:?}");
}

/// From in front of a resting ball in play, the kicker takes it on its dribbler and swings
/// round it (the ball kept where it lay) instead of going round it: against the `realistic`
/// preset (a 50 ms lag, a dribbler that loses the ball above 3 m/s^2), the ball is on the
/// dribbler before the kick, within 6 cm of its spot until the kick, and leaves within
/// 0.12 rad of the aim. Turning on the spot instead swings the ball round the robot's centre
/// (it moves 0.2 m), going round never takes it.
#[test]
fn a_kicker_in_front_of_the_ball_takes_it_and_swings_round_it() {
    for (seed, bearing) in [(1, 120.0_f64), (2, 150.0), (3, 180.0), (4, -150.0)] {
        for distance in [0.3, 0.6] {
            let trial = Trial {
                seed,
                motion_seed: seed,
                preset: Preset::Realistic,
            };
            let start = KickStart {
                bearing: bearing.to_radians(),
                distance,
            };
            let kick = kick_from(trial, start);
            println!("{start:?}: {kick:?}");
            assert!(kick.kicked.is_some(), "{start:?}: no kick");
            assert!(kick.dribbled, "{start:?}: not taken on the dribbler");
            assert!(kick.moved < 0.06, "{start:?}: the ball moved {:.3} m", kick.moved);
            assert!(
                kick.direction_error < 0.12,
                "{start:?}: {:.3} rad off",
                kick.direction_error
            );
            assert!((kick.speed - KICK_SPEED).abs() < 0.5, "{start:?}: {} m/s", kick.speed);
        }
    }
}
