use super::*;
use domain::game::TeamGame;
use domain::geometry::wrap_angle;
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
        ..World::default()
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
        &mut MotionState::default(),
        Inputs {
            world,
            plan,
            dt: 1.0 / 60.0,
            command_latency: 0.0,
            robot_lag: 0.0,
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
        speed <= 3.0 * (1.0 / 60.0 + VELOCITY_LEAD) + 1e-9,
        "one period (and the lead) of acceleration at most: {speed}"
    );
}

#[test]
fn velocities_are_in_the_robots_own_frame() {
    use std::f64::consts::FRAC_PI_2;
    let robot = RobotState {
        orientation: FRAC_PI_2,
        ..robot_at(-2.0, 0.0)
    };
    let mut plan = go_to(Vec2::new(-2.0, 2.0));
    plan.robots[0].orientation = FRAC_PI_2;
    let c = command(&world(Situation::Play, robot), Some(&plan));
    assert!(
        c.forward > 0.0 && c.left.abs() < 1e-9,
        "facing +y, so +y is forward: {c:?}"
    );
    // Turning (toward 0 here), the command is in the frame of the heading halfway through the
    // period in which it acts.
    plan.robots[0].orientation = 0.0;
    let c = command(&world(Situation::Play, robot), Some(&plan));
    let heading = FRAC_PI_2 + c.angular * (1.0 / 120.0);
    let (sin, cos) = heading.sin_cos();
    let field = Vec2::new(c.forward * cos - c.left * sin, c.forward * sin + c.left * cos);
    assert!(
        c.angular < 0.0 && field.x.abs() < 1e-9 && field.y > 0.0,
        "{c:?} -> {field:?}"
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

fn robot(id: u8, x: f64, y: f64) -> RobotState {
    RobotState {
        id,
        pos: Vec2::new(x, y),
        ..RobotState::default()
    }
}

fn rules_of(w: &World) -> Rules {
    Rules::new(w)
}

fn with_ball(mut w: World, x: f64, y: f64) -> World {
    w.ball = Some(BallState {
        pos: Vec2::new(x, y),
        ..BallState::default()
    });
    w
}

/// The trajectory a robot at `from` takes toward `plan` over `seconds`, integrating its own
/// commands perfectly (no simulator): the positions at every control period.
fn closed_loop(mut w: World, plan: &Plan, seconds: f64) -> Vec<Vec2> {
    let dt = 1.0 / 60.0;
    let mut state = MotionState::default();
    let mut path = vec![w.ours[0].pos];
    for _ in 0..(seconds / dt) as usize {
        let c = control(
            &mut state,
            Inputs {
                world: &w,
                plan: Some(plan),
                dt,
                command_latency: 0.0,
                robot_lag: 0.0,
            },
            &MotionConfig::default(),
        )[0];
        let r = &mut w.ours[0];
        let (sin, cos) = r.orientation.sin_cos();
        let v = Vec2::new(c.forward * cos - c.left * sin, c.forward * sin + c.left * cos);
        r.pos += (r.vel + v) * (dt / 2.0);
        r.vel = v;
        r.orientation = wrap_angle(r.orientation + c.angular * dt);
        r.angular_vel = c.angular;
        for o in w.theirs.iter_mut() {
            o.pos += o.vel * dt;
        }
        w.time += dt;
        path.push(w.ours[0].pos);
    }
    path
}

#[test]
fn targets_are_made_legal_by_the_rules() {
    use Situation::*;
    let f = Field::division_b();
    let gk = 9;
    type Check = fn(&Field, Vec2, Vec2) -> bool;
    let unchanged: Check = |_, wanted, got| (got - wanted).norm() < 1e-12;
    let off_ball: Check = |_, _, got| (got - Vec2::new(1.0, 0.0)).norm() >= rules::BALL_TARGET_DISTANCE - 1e-9;
    let outside_areas: Check =
        |f, _, got| !f.in_our_defense_area(got, ROBOT_RADIUS) && !f.in_their_defense_area(got, ROBOT_RADIUS);
    let inside_walls: Check = |f, _, got| f.contains(got, -(f.boundary_width - ROBOT_RADIUS));
    // (what, situation, robot id, wanted target, check)
    let cases: [(&str, Situation, u8, Vec2, Check); 12] = [
        (
            "field player into our area",
            Play,
            1,
            Vec2::new(-4.3, 0.0),
            outside_areas,
        ),
        (
            "field player into their area",
            Play,
            1,
            Vec2::new(4.0, 0.5),
            outside_areas,
        ),
        ("goalkeeper in our area", Play, gk, Vec2::new(-4.3, 0.2), unchanged),
        (
            "goalkeeper into their area",
            Play,
            gk,
            Vec2::new(4.3, 0.0),
            outside_areas,
        ),
        ("beyond the touch line wall", Play, 1, Vec2::new(0.0, 3.6), inside_walls),
        ("beyond the goal line wall", Play, 1, Vec2::new(-5.0, 2.5), inside_walls),
        ("onto the ball in play", Play, 1, Vec2::new(1.0, 0.0), unchanged),
        ("onto the ball in STOP", Stop, 1, Vec2::new(1.0, 0.05), off_ball),
        (
            "onto the ball in their free kick",
            FreeKick { ours: false },
            1,
            Vec2::new(1.1, 0.0),
            off_ball,
        ),
        (
            "onto the ball in our free kick",
            FreeKick { ours: true },
            1,
            Vec2::new(1.1, 0.0),
            unchanged,
        ),
        (
            "onto the ball in their kickoff",
            Kickoff { ours: false },
            1,
            Vec2::new(1.0, -0.2),
            off_ball,
        ),
        (
            "onto the ball in ball placement",
            BallPlacement { ours: false },
            1,
            Vec2::new(0.9, 0.0),
            off_ball,
        ),
    ];
    for (what, situation, id, wanted, check) in cases {
        let w = world(situation, robot(id, -1.0, 1.0));
        let got = legal_target(wanted, &w.ours[0], &w, &rules_of(&w));
        assert!(check(&f, wanted, got), "{what}: {wanted:?} -> {got:?}");
        for check in [outside_areas, inside_walls] {
            if id != gk {
                assert!(check(&f, wanted, got), "{what}: every target is legal: {got:?}");
            }
        }
    }
}

#[test]
fn targets_may_use_the_run_off_up_to_each_walls_margin() {
    // Division A has 0.6 m behind the goal lines, 0.3 m beyond the touch lines.
    let check = |field: Field, wanted: Vec2, expect: Vec2| {
        let w = World {
            field,
            ..world(Situation::Play, robot(1, 0.0, 0.0))
        };
        let got = legal_target(wanted, &w.ours[0], &w, &rules_of(&w));
        assert!((got - expect).norm() < 1e-9, "{wanted:?}: {got:?}, expected {expect:?}");
    };
    let margin = rules::WALL_TARGET_MARGIN;
    let a = Field::division_a();
    check(a, Vec2::new(6.4, 3.0), Vec2::new(6.4, 3.0));
    check(a, Vec2::new(7.0, 3.0), Vec2::new(6.6 - margin, 3.0));
    check(a, Vec2::new(0.0, 5.0), Vec2::new(0.0, 4.8 - margin));
    let b = Field::division_b();
    check(b, Vec2::new(4.7, 2.0), Vec2::new(4.8 - margin, 2.0));
}

#[test]
fn a_ball_next_to_an_area_corner_still_gives_a_legal_target() {
    // The ball 0.2 m off the corner of their area, in STOP: pushing the target straight away
    // from the ball would land in the area; a point on the circle around the ball is taken.
    let corners = [(3.3, 1.2), (3.3, -1.2), (-3.3, 0.0), (4.4, 2.9), (0.0, -2.95)];
    for (x, y) in corners {
        for wanted in [Vec2::new(x, y), Vec2::new(x + 0.1, y - 0.1), Vec2::new(4.0, 0.0)] {
            let w = with_ball(world(Situation::Stop, robot(1, 0.0, 0.0)), x, y);
            let got = legal_target(wanted, &w.ours[0], &w, &rules_of(&w));
            let f = &w.field;
            assert!(
                (got - Vec2::new(x, y)).norm() >= rules::BALL_TARGET_DISTANCE - 1e-9,
                "{got:?}"
            );
            assert!(!f.in_our_defense_area(got, ROBOT_RADIUS) && !f.in_their_defense_area(got, ROBOT_RADIUS));
            assert!(f.contains(got, -(f.boundary_width - ROBOT_RADIUS)), "{got:?}");
        }
    }
    let w = world(Situation::Play, robot(1, 0.5, 0.5));
    let nan = legal_target(Vec2::new(f64::NAN, 0.0), &w.ours[0], &w, &rules_of(&w));
    assert_eq!(nan, Vec2::new(0.5, 0.5), "a NaN target holds the position");
}

#[test]
fn inside_the_kept_off_zone_the_way_out_comes_first() {
    // (robot, ball, wanted target, where the robot heads)
    let d = rules::BALL_TARGET_DISTANCE;
    let cases = [
        // Inside: straight out, away from the ball, whatever the target.
        ((0.25, 0.0), (0.5, 0.0), (1.2, 0.0), Vec2::new(0.5 - d, 0.0)),
        ((0.5, 0.3), (0.5, 0.0), (0.5, -1.0), Vec2::new(0.5, d)),
        // Outside: the target itself (the trajectory goes round).
        ((-0.5, 0.0), (0.5, 0.0), (1.2, 0.0), Vec2::new(1.2, 0.0)),
    ];
    for ((rx, ry), (bx, by), (tx, ty), expect) in cases {
        let w = with_ball(world(Situation::Stop, robot(1, rx, ry)), bx, by);
        let got = rules::way_out(Vec2::new(tx, ty), &w.ours[0], &w, &rules_of(&w));
        assert!(
            (got - expect).norm() < 1e-9,
            "robot ({rx}, {ry}): {got:?}, expected {expect:?}"
        );
    }
    // In a corner straight out is beyond the walls: the legal point nearest to it, out of the zone.
    let w = with_ball(world(Situation::Stop, robot(1, 4.6, 2.95)), 4.4, 2.8);
    let got = rules::way_out(Vec2::new(3.0, 1.0), &w.ours[0], &w, &rules_of(&w));
    assert!((got - Vec2::new(4.4, 2.8)).norm() >= d - 1e-9, "{got:?}");
    assert!(
        w.field.contains(got, -(w.field.boundary_width - ROBOT_RADIUS)),
        "{got:?}"
    );
    // In open play nothing is kept off.
    let w = with_ball(world(Situation::Play, robot(1, 0.25, 0.0)), 0.5, 0.0);
    let target = Vec2::new(1.2, 0.0);
    assert_eq!(rules::way_out(target, &w.ours[0], &w, &rules_of(&w)), target);
}

#[test]
fn each_situation_sets_its_rules() {
    use Situation::*;
    // (situation, halt, speed cap, keep off the ball)
    let cases = [
        (Halt, true, None, false),
        (Stop, false, Some(rules::STOP_SPEED), true),
        (Play, false, None, false),
        (PrepareKickoff { ours: true }, false, Some(rules::STOP_SPEED), true),
        (Kickoff { ours: true }, false, None, false),
        (Kickoff { ours: false }, false, None, true),
        (FreeKick { ours: true }, false, None, false),
        (FreeKick { ours: false }, false, None, true),
        (Penalty { ours: false }, false, None, true),
        // Our placer must get to the ball; theirs: we keep off it (and off its line).
        (BallPlacement { ours: true }, false, Some(rules::STOP_SPEED), false),
        (BallPlacement { ours: false }, false, Some(rules::STOP_SPEED), true),
        (Timeout, false, Some(rules::STOP_SPEED), true),
    ];
    for (situation, halt, cap, keep_off) in cases {
        let r = rules_of(&world(situation, robot_at(0.0, 0.0)));
        assert_eq!(
            (r.halt, r.speed_cap, r.keep_off_ball.is_some()),
            (halt, cap, keep_off),
            "{situation:?}"
        );
        assert!(rules::STOP_SPEED < 1.5 && r.max_speed(3.0) <= 3.0);
    }
    let mut stale = world(Situation::Play, robot_at(0.0, 0.0));
    stale.stale = true;
    assert!(rules_of(&stale).halt, "a stale world brakes");
}

#[test]
fn their_free_kick_keeps_us_off_the_ball_until_it_is_in_play() {
    // The worlds as the estimator publishes them: their situation follows `BallInPlay`.
    // (ball x, command counter, the referee's situation, still kept off)
    use Situation::*;
    let theirs = FreeKick { ours: false };
    let steps = [
        (1.0, 4, theirs, true),
        (1.03, 4, theirs, true),
        (1.049, 4, theirs, true),
        (1.06, 4, theirs, false),
        (1.0, 4, theirs, false), // in play stays in play, even if the ball rolls back
        (1.5, 5, theirs, true),  // a new free kick (new command) from where the ball is now
        (1.5, 6, Play, false),
        (1.5, 7, Kickoff { ours: false }, true),
        (1.5, 7, Kickoff { ours: false }, true),
        (1.5, 8, Stop, true),
    ];
    let mut in_play = domain::BallInPlay::default();
    for (i, &(x, counter, situation, kept)) in steps.iter().enumerate() {
        let mut w = with_ball(world(situation, robot_at(0.0, 0.0)), x, 0.0);
        w.game.command_counter = counter;
        w.game.situation = in_play.follow(&w);
        assert_eq!(
            rules_of(&w).keep_off_ball.is_some(),
            kept,
            "step {i}: {situation:?} ball at {x}"
        );
    }
}

#[test]
fn during_stop_no_command_exceeds_the_rule_from_any_start() {
    for (vx, vy) in [(0.0, 0.0), (3.0, 0.0), (-2.0, 2.0), (0.5, -1.4), (0.0, 3.5)] {
        for target in [Vec2::new(3.0, 2.0), Vec2::new(-3.0, -2.0), Vec2::new(1.0, 0.0)] {
            let r = RobotState {
                vel: Vec2::new(vx, vy),
                ..robot_at(-1.0, -1.0)
            };
            let c = command(&world(Situation::Stop, r), Some(&go_to(target)));
            assert!(
                c.forward.hypot(c.left) <= rules::STOP_SPEED + 1e-9,
                "{vx},{vy} -> {target:?}: {c:?}"
            );
        }
    }
}

#[test]
fn the_direct_trajectory_wins_when_it_is_free() {
    use domain::calc_motion::calc_motion_2d;
    // (our robot, target, other robot): none of them is in the way.
    let cases = [
        ((-2.0, 0.0), (2.0, 0.0), (0.0, 1.0)),
        ((-2.0, 0.0), (2.0, 0.0), (3.0, 0.0)),
        ((0.0, -2.0), (0.0, 2.0), (0.6, 0.0)),
        ((1.0, 1.0), (1.0, 1.0), (2.0, 2.0)),
    ];
    for ((x, y), (tx, ty), (ox, oy)) in cases {
        let mut w = world(Situation::Play, robot_at(x, y));
        w.theirs.push(robot(3, ox, oy));
        let target = Vec2::new(tx, ty);
        let c = command(&w, Some(&go_to(target)));
        let limits = limits(&MotionConfig::default(), &rules_of(&w));
        let expected = if (target - Vec2::new(x, y)).norm() < SETTLE_DISTANCE {
            Vec2::zeros()
        } else {
            calc_motion_2d(Vec2::new(x, y), Vec2::zeros(), target, &limits).velocity_at(1.0 / 60.0 + VELOCITY_LEAD)
        };
        assert!(
            (Vec2::new(c.forward, c.left) - expected).norm() < 1e-12,
            "{c:?} vs {expected:?}"
        );
    }
}

#[test]
fn between_its_whole_searches_a_robot_keeps_a_free_detour_and_else_searches_near_it() {
    use avoidance::{choose, Request};
    use domain::calc_motion::calc_motion_2d_quick;
    // Our robot at rest goes past an opponent standing between it and its target.
    let (start, target) = (Vec2::new(-2.0, 0.0), Vec2::new(2.0, 0.0));
    let scene = |others: &[(f64, f64)]| {
        let mut w = world(Situation::Play, robot_at(start.x, start.y));
        w.theirs = others
            .iter()
            .enumerate()
            .map(|(k, &(x, y))| robot(3 + k as u8, x, y))
            .collect();
        let rules = rules_of(&w);
        let mut obstacles = obstacles(&w.ours[0], &w, &rules, Caution::default());
        obstacles.relax(start, target, ROBOT_CONTACT + 0.005);
        (obstacles, limits(&MotionConfig::default(), &rules))
    };
    let dt = 1.0 / 60.0;
    let choice = |(obstacles, limits): &(Obstacles, MotionLimits), previous, scope| {
        choose(&Request {
            pos: start,
            vel: Vec2::zeros(),
            target,
            limits,
            obstacles,
            dt,
            lead: dt,
            previous,
            scope,
            seed: 7,
        })
    };
    let one = scene(&[(0.0, 0.0)]);
    let whole = choice(&one, None, Scope::Whole);
    let waypoint = whole.waypoint.expect("a detour");
    assert!(whole.free, "{whole:?}");
    assert_eq!(
        choice(&one, None, Scope::Local),
        whole,
        "without a detour a local search is whole"
    );
    let previous = Some((waypoint, whole.switch_time));
    // Still free: kept, its switch a frame nearer.
    let kept = choice(&one, previous, Scope::Local);
    assert!(kept.free && kept.waypoint == Some(waypoint), "{kept:?}");
    assert!((kept.switch_time - (whole.switch_time - dt)).abs() < 1e-12, "{kept:?}");
    // An opponent on the kept way's second leg, as it passes the first: a neighbour of the
    // kept way goes round both.
    let leg = calc_motion_2d_quick(start, Vec2::zeros(), waypoint, &one.1);
    let (p, v) = leg.state_at(whole.switch_time);
    let on_way = calc_motion_2d_quick(p, v, target, &one.1).position_at(0.7);
    let near = scene(&[(0.0, 0.0), (on_way.x, on_way.y)]);
    let repaired = choice(&near, previous, Scope::Local);
    let moved = repaired.waypoint.map(|w| (w - waypoint).norm());
    assert!(
        repaired.free && moved.is_some_and(|m| m > 0.1 && m < 0.31),
        "{repaired:?}"
    );
    // On its first leg, nothing by the kept way is free: a whole search finds a way.
    let on_way = leg.position_at(0.5 * whole.switch_time);
    let blocked = scene(&[(0.0, 0.0), (on_way.x, on_way.y)]);
    let searched = choice(&blocked, previous, Scope::Local);
    assert!(searched.free, "{searched:?}");
    assert_eq!(searched, choice(&blocked, previous, Scope::Whole));
    // ... unless the robot was jammed already: it waits for its turn, on the best way near.
    let jammed = choice(&blocked, previous, Scope::Jammed);
    assert!(!jammed.free && jammed != searched, "{jammed:?}");
}

#[test]
fn the_robots_with_detours_take_turns_at_the_whole_search() {
    let target = Vec2::new(1.0, 0.0);
    let detour = |robot| Detour {
        robot,
        waypoint: Vec2::zeros(),
        switch: 0.5,
        searched_for: target,
        // Robot 4's detour kept no clearance: between its turns it is jammed.
        free: robot != 4,
        since_whole: 0,
    };
    let moved = target + Vec2::new(0.0, RETARGET + 0.01);
    for per_frame in [1, 2, 3, 4] {
        let mut state = MotionState::new(1);
        state.detours = (1..=4).map(detour).collect();
        let mut last_whole = [0usize; 6];
        for frame in 1..=24 {
            // Robot 2's detour goes and comes back (a direct way for a while): the others'
            // turns go on.
            if frame == 9 {
                state.detours.retain(|d| d.robot != 2);
            }
            if frame == 12 {
                // A robot without a detour searches whole: its new detour comes from one.
                state.detours.insert(0, detour(2));
                last_whole[2] = frame - 1;
            }
            let ids: Vec<u8> = state.detours.iter().map(|d| d.robot).collect();
            let scopes: Vec<Scope> = ids.iter().map(|&id| state.scope(id, target, per_frame)).collect();
            let whole = scopes.iter().filter(|s| **s == Scope::Whole).count();
            assert_eq!(
                whole,
                per_frame.min(ids.len()),
                "{per_frame} a frame, frame {frame}: {scopes:?}"
            );
            for (&id, &scope) in ids.iter().zip(&scopes) {
                let between = if id == 4 { Scope::Jammed } else { Scope::Local };
                assert!(scope == Scope::Whole || scope == between, "robot {id}: {scope:?}");
                assert_eq!(
                    state.scope(id, moved, per_frame),
                    Scope::Whole,
                    "robot {id}'s target moved on"
                );
                if scope == Scope::Whole {
                    last_whole[usize::from(id)] = frame;
                }
                // Every robot's turn comes round within as many frames as the robots need.
                let round = ids.len().div_ceil(per_frame);
                assert!(
                    frame - last_whole[usize::from(id)] < round + 3,
                    "robot {id} at frame {frame}"
                );
            }
            assert_eq!(
                state.scope(9, target, per_frame),
                Scope::Whole,
                "a robot without a detour"
            );
            for (d, scope) in state.detours.iter_mut().zip(&scopes) {
                d.since_whole = if *scope == Scope::Whole { 0 } else { d.since_whole + 1 };
            }
        }
    }
}

#[test]
fn blocked_paths_are_detoured_and_the_detour_is_clear() {
    use avoidance::{choose, Request};
    // (what, start, target, obstacle position, obstacle velocity)
    let cases = [
        ("standing robot", (-2.0, 0.0), (2.0, 0.0), (0.0, 0.0), (0.0, 0.0)),
        (
            "robot slightly off the line",
            (-2.0, 0.0),
            (2.0, 0.0),
            (0.0, 0.1),
            (0.0, 0.0),
        ),
        ("crossing robot", (-2.0, 0.0), (2.0, 0.0), (-0.5, -1.0), (0.0, 1.0)),
        ("oncoming robot", (-2.0, 0.5), (2.0, 0.5), (1.5, 0.5), (-1.0, 0.0)),
        (
            "robot coming at a robot at its target",
            (1.0, 1.0),
            (1.0, 1.0),
            (0.4, 1.0),
            (1.0, 0.0),
        ),
    ];
    for (what, (x, y), (tx, ty), (ox, oy), (vx, vy)) in cases {
        let mut w = world(Situation::Play, robot_at(x, y));
        w.theirs.push(RobotState {
            vel: Vec2::new(vx, vy),
            ..robot(3, ox, oy)
        });
        let rules = rules_of(&w);
        let limits = limits(&MotionConfig::default(), &rules);
        let mut obstacles = obstacles(&w.ours[0], &w, &rules, Caution::default());
        let (start, target) = (Vec2::new(x, y), Vec2::new(tx, ty));
        obstacles.relax(start, target, ROBOT_CONTACT + 0.005);
        let request = Request {
            pos: start,
            vel: Vec2::zeros(),
            target,
            limits: &limits,
            obstacles: &obstacles,
            dt: 1.0 / 60.0,
            lead: 1.0 / 60.0,
            previous: None,
            scope: Scope::Whole,
            seed: 7,
        };
        let choice = choose(&request);
        assert!(choice.free && choice.waypoint.is_some(), "{what}: {choice:?}");
        assert_eq!(choose(&request), choice, "{what}: deterministic");
        let direct = domain::calc_motion::time_2d(start, Vec2::zeros(), target, &limits);
        assert!(
            choice.total_time >= direct - 1e-3,
            "{what}: {} < {direct}",
            choice.total_time
        );
        if direct > 1.0 {
            assert!(
                choice.total_time < direct * 1.35,
                "{what}: {} vs {direct}",
                choice.total_time
            );
        }
    }
}

#[test]
fn a_robot_drives_around_a_standing_robot_in_closed_loop() {
    // A perfect robot executing its own commands passes a blocker on its straight line and
    // arrives; it never comes within contact of it.
    for (ox, oy) in [(0.0, 0.0), (0.0, 0.08), (-0.5, -0.05)] {
        let mut w = world(Situation::Play, robot_at(-2.0, 0.0));
        w.theirs.push(robot(3, ox, oy));
        let path = closed_loop(w, &go_to(Vec2::new(2.0, 0.0)), 4.0);
        let closest = path
            .iter()
            .map(|p| (p - Vec2::new(ox, oy)).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(closest > ROBOT_CONTACT + 0.02, "closest {closest}");
        assert!((path.last().unwrap() - Vec2::new(2.0, 0.0)).norm() < 0.02);
    }
}

#[test]
fn paths_keep_off_the_ball_and_out_of_the_defense_areas() {
    // (what, situation, robot id, start, target, ball, clearance check)
    type Check = fn(&World, Vec2) -> bool;
    type Case = (&'static str, Situation, u8, (f64, f64), (f64, f64), (f64, f64), Check);
    let off_ball: Check = |w, p| (p - w.ball.unwrap().pos).norm() >= rules::BALL_KEEP_OFF;
    let out_of_ours: Check = |w, p| !w.field.in_our_defense_area(p, ROBOT_RADIUS);
    let out_of_theirs: Check = |w, p| !w.field.in_their_defense_area(p, ROBOT_RADIUS);
    let cases: [Case; 5] = [
        (
            "through the ball in STOP",
            Situation::Stop,
            1,
            (-1.5, 0.0),
            (2.5, 0.1),
            (0.5, 0.0),
            off_ball,
        ),
        (
            "through the ball in their free kick",
            Situation::FreeKick { ours: false },
            1,
            (-1.0, 1.0),
            (2.0, -1.0),
            (0.5, 0.0),
            off_ball,
        ),
        (
            "across our area",
            Situation::Play,
            1,
            (-4.2, -1.5),
            (-4.2, 1.5),
            (0.0, 0.0),
            out_of_ours,
        ),
        (
            "across their area",
            Situation::Play,
            1,
            (4.2, 1.5),
            (4.2, -1.5),
            (0.0, 0.0),
            out_of_theirs,
        ),
        (
            "goalkeeper across their area",
            Situation::Play,
            9,
            (4.2, 1.5),
            (4.2, -1.5),
            (0.0, 0.0),
            out_of_theirs,
        ),
    ];
    for (what, situation, id, (x, y), (tx, ty), (bx, by), check) in cases {
        let w = with_ball(world(situation, robot(id, x, y)), bx, by);
        let plan = Plan {
            time: 0.0,
            robots: vec![RobotPlan {
                id,
                skill: Skill::GoTo,
                target: Vec2::new(tx, ty),
                ..RobotPlan::default()
            }],
        };
        let path = closed_loop(w.clone(), &plan, 6.0);
        for p in &path {
            assert!(check(&w, *p), "{what}: {p:?}");
        }
        let end = *path.last().unwrap();
        let legal = legal_target(Vec2::new(tx, ty), &w.ours[0], &w, &rules_of(&w));
        assert!((end - legal).norm() < 0.03, "{what}: ends at {end:?}, not {legal:?}");
    }
}

#[test]
fn a_robot_caught_near_the_ball_when_stop_begins_moves_away() {
    for (x, y) in [(0.8, 0.0), (1.0, 0.3), (1.2, -0.3)] {
        let w = world(Situation::Stop, robot_at(x, y));
        // The plan asks for the ball's spot; the robot must back off, not close in.
        let path = closed_loop(w.clone(), &go_to(Vec2::new(1.0, 0.0)), 2.0);
        let ball = Vec2::new(1.0, 0.0);
        let mut d = (path[0] - ball).norm();
        for p in &path[1..] {
            let now = (p - ball).norm();
            assert!(now >= d - 1e-6, "never closer: {now} < {d}");
            d = now;
        }
        assert!(d >= rules::BALL_TARGET_DISTANCE - 0.03, "ends {d} away");
    }
}

#[test]
fn control_is_deterministic_for_the_same_state_and_inputs() {
    let mut w = world(Situation::Play, robot_at(-2.0, 0.0));
    w.theirs = (0..6)
        .map(|i| robot(i, -1.0 + 0.5 * f64::from(i), 0.1 * f64::from(i) - 0.3))
        .collect();
    let plan = go_to(Vec2::new(2.0, 0.2));
    let run = || {
        let mut state = MotionState::new(11);
        (0..30)
            .map(|_| {
                control(
                    &mut state,
                    Inputs {
                        world: &w,
                        plan: Some(&plan),
                        dt: 1.0 / 60.0,
                        command_latency: 0.0,
                        robot_lag: 0.0,
                    },
                    &MotionConfig::default(),
                )[0]
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(run(), run());
}

#[test]
fn the_safeguard_takes_out_imminent_collision_courses_only() {
    use avoidance::{keep_clear, Disc, REACTIVE_TIME};
    let floor = REACTIVE_FLOOR;
    // (what, our velocity, other robot's position and velocity, whether the command changes)
    let cases = [
        ("head-on, 0.3 s away", (2.0, 0.0), (0.9, 0.0), (-1.0, 0.0), true),
        ("crossing our way", (2.0, 0.0), (0.6, -0.5), (0.0, 1.0), true),
        ("head-on but far", (1.0, 0.0), (3.0, 0.0), (0.0, 0.0), false),
        ("passing beside", (2.0, 0.0), (0.6, 0.3), (0.0, 0.0), false),
        ("moving apart", (-1.0, 0.0), (0.4, 0.0), (0.5, 0.0), false),
    ];
    for (what, (vx, vy), (ox, oy), (ovx, ovy), changes) in cases {
        let discs: Vec<Disc> = Disc::robot(
            Vec2::new(ox, oy),
            Vec2::new(ovx, ovy),
            ROBOT_CLEARANCE,
            PREDICTION_GROWTH,
        )
        .collect();
        let v = Vec2::new(vx, vy);
        let out = keep_clear(Vec2::zeros(), v, &discs, floor);
        assert_eq!((out - v).norm() > 1e-9, changes, "{what}: {v:?} -> {out:?}");
        // Whatever it does, the straight relative motion then stays at the floor or outside.
        let relative = out - Vec2::new(ovx, ovy);
        let closest = (0..=100)
            .map(|k| (Vec2::new(ox, oy) - relative * (k as f64 * REACTIVE_TIME / 100.0)).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(closest >= floor - 1e-6, "{what}: closest {closest}");
    }
    // Already closer than the floor: the command moves out, whatever was asked.
    let discs: Vec<Disc> = Disc::robot(Vec2::new(0.19, 0.0), Vec2::zeros(), ROBOT_CLEARANCE, 0.0).collect();
    let out = keep_clear(Vec2::zeros(), Vec2::new(0.5, 0.0), &discs, floor);
    assert!(out.x < 0.0, "{out:?}");
}

#[test]
fn moving_robots_are_also_predicted_braking_and_less_sure_further_ahead() {
    use avoidance::{Disc, Margin, Obstacles, BRAKING_HORIZON, UNCERTAIN_ACCEL};
    use domain::calc_motion::calc_motion_2d;
    let standing: Vec<Disc> = Disc::robot(Vec2::zeros(), Vec2::zeros(), 0.23, 0.06).collect();
    assert_eq!(standing.len(), 1);
    let moving: Vec<Disc> = Disc::robot(Vec2::zeros(), Vec2::new(1.0, 0.0), 0.23, 0.06).collect();
    assert_eq!(moving.len(), 2);
    assert_eq!(
        (moving[1].brake, moving[1].until),
        (Some(UNCERTAIN_ACCEL), BRAKING_HORIZON)
    );
    // Crossing the other's lane just behind it, about 0.3 s from now: keeping its velocity it
    // has gone on by then (free), braking it has stopped 0.125 m ahead and is in the way.
    let limits = MotionLimits::default();
    let crossing = calc_motion_2d(
        Vec2::new(-0.05, -1.0),
        Vec2::new(0.0, 3.0),
        Vec2::new(-0.05, 1.0),
        &limits,
    );
    let only_keeps = Obstacles {
        discs: vec![moving[0]],
        ..Obstacles::default()
    };
    let both = Obstacles {
        discs: moving.clone(),
        ..Obstacles::default()
    };
    assert!(only_keeps.first_hit(&crossing, 0.0, 1.0, Margin::Base).is_none());
    assert!(both.first_hit(&crossing, 0.0, 1.0, Margin::Base).is_some());
    // A pass 0.26 m from a standing robot 0.5 s ahead keeps the base clearance, not the grown.
    let pass = calc_motion_2d(
        Vec2::new(-1.5, 0.26),
        Vec2::new(3.0, 0.0),
        Vec2::new(1.5, 0.26),
        &limits,
    );
    let one = Obstacles {
        discs: standing,
        ..Obstacles::default()
    };
    assert!(one.first_hit(&pass, 0.0, 1.0, Margin::Base).is_none());
    assert!(one.first_hit(&pass, 0.0, 1.0, Margin::Grown).is_some());
}

#[test]
fn the_work_per_robot_and_frame_is_bounded() {
    use avoidance::{Request, MAX_CANDIDATES, MAX_WAYPOINTS, SWITCH_TIMES};
    let w = world(Situation::Play, robot_at(0.0, 0.0));
    let rules = rules_of(&w);
    let limits = limits(&MotionConfig::default(), &rules);
    let obstacles = obstacles(&w.ours[0], &w, &rules, Caution::default());
    for previous in [None, Some((Vec2::new(1.0, 1.0), 0.5))] {
        for target in [Vec2::new(3.0, 0.0), Vec2::zeros()] {
            let request = Request {
                pos: Vec2::zeros(),
                vel: Vec2::new(1.0, 0.0),
                target,
                limits: &limits,
                obstacles: &obstacles,
                dt: 1.0 / 60.0,
                lead: 1.0 / 60.0,
                previous,
                scope: Scope::Whole,
                seed: 3,
            };
            let points = avoidance::waypoints(&request);
            assert!(points.len() <= MAX_WAYPOINTS);
            let candidates = 1 + points.len() * (SWITCH_TIMES.len() + 1) + 1;
            assert!(candidates <= MAX_CANDIDATES, "{candidates}");
            assert_eq!(points, avoidance::waypoints(&request), "seeded, so the same every time");
        }
    }
}

#[test]
fn a_receiver_sets_off_so_as_to_be_at_the_pass_target_by_its_time() {
    // The ball lies still at (1, 0): not passed yet. About 1.6 s from the robot to the target.
    let w = world(Situation::Play, robot_at(-1.0, -1.0));
    let receive = |arrival_time: f64| Plan {
        time: 0.0,
        robots: vec![RobotPlan {
            id: 1,
            skill: Skill::Receive,
            target: Vec2::new(-1.0, 1.0),
            arrival_time,
            ..RobotPlan::default()
        }],
    };
    let speed = |c: RobotCommand| Vec2::new(c.forward, c.left).norm();
    // Far ahead of its time: it waits (and turns to the ball).
    let waiting = command(&w, Some(&receive(10.0)));
    assert!(speed(waiting) < 1e-6, "{waiting:?}");
    assert!(waiting.dribbler > 0.0);
    // Its time is near, past, or not given: it goes.
    for arrival in [1.8, 1.0, 0.0] {
        let going = command(&w, Some(&receive(arrival)));
        assert!(speed(going) > 0.01, "arrival {arrival}: {going:?}");
    }
}

#[test]
fn during_their_ball_placement_targets_keep_off_the_line_to_the_spot() {
    use domain::geometry::distance_to_segment;
    let robot = robot_at(0.0, 1.0);
    let mut w = with_ball(world(Situation::BallPlacement { ours: false }, robot), 1.0, 0.0);
    w.game.designated_position = Some(Vec2::new(3.0, 0.0));
    let rules = rules_of(&w);
    assert_eq!(rules.keep_off_line, Some((Vec2::new(1.0, 0.0), Vec2::new(3.0, 0.0))));
    for wanted in [
        Vec2::new(2.0, 0.2),
        Vec2::new(3.1, 0.0),
        Vec2::new(1.0, -0.1),
        Vec2::new(2.0, 0.0),
    ] {
        let legal = legal_target(wanted, &robot, &w, &rules);
        let distance = distance_to_segment(legal, Vec2::new(1.0, 0.0), Vec2::new(3.0, 0.0));
        assert!(
            distance >= rules::BALL_TARGET_DISTANCE - 1e-9,
            "{wanted:?} -> {legal:?}"
        );
    }
    // Our own placement: the placer may go to the ball.
    let mut ours = with_ball(world(Situation::BallPlacement { ours: true }, robot), 1.0, 0.0);
    ours.game.designated_position = Some(Vec2::new(3.0, 0.0));
    let rules = rules_of(&ours);
    assert_eq!((rules.keep_off_ball, rules.keep_off_line), (None, None));
    let at_ball = Vec2::new(0.9, 0.0);
    assert_eq!(legal_target(at_ball, &robot, &ours, &rules), at_ball);
}

#[test]
fn the_last_safeguard_keeps_a_robot_out_of_an_area_it_runs_at() {
    use avoidance::keep_out;
    let area = (Vec2::new(1.0, -1.0), Vec2::new(2.0, 1.0));
    let dt = 1.0 / 60.0;
    // Far away, or moving along the edge or away: untouched.
    for (pos, v) in [
        (Vec2::new(-2.0, 0.0), Vec2::new(2.0, 0.0)),
        (Vec2::new(0.9, 0.0), Vec2::new(0.0, 1.5)),
        (Vec2::new(0.9, 0.0), Vec2::new(-1.0, 0.3)),
    ] {
        assert_eq!(keep_out(pos, v, &[area], 3.0, dt), v, "{pos:?} {v:?}");
    }
    // Close and fast toward it: only what it can brake from before the edge is left of the
    // approach; the speed along the edge stays.
    let kept = keep_out(Vec2::new(0.95, 0.0), Vec2::new(2.0, 0.5), &[area], 3.0, dt);
    assert!(kept.x > 0.0 && kept.x < 0.51 && kept.y == 0.5, "{kept:?}");
    let stop_distance = kept.x * dt + kept.x * kept.x / 6.0;
    assert!((stop_distance - 0.05).abs() < 1e-9, "{stop_distance}");
    // Within the margin already: nothing deeper, the rest stays.
    let inside = keep_out(Vec2::new(1.02, 0.0), Vec2::new(1.0, 0.7), &[area], 3.0, dt);
    assert_eq!(inside, Vec2::new(0.0, 0.7));
    // In closed loop, a robot told to drive through their defense area never has its hull in it.
    let w = world(Situation::Play, robot_at(2.0, 0.2));
    let path = closed_loop(w.clone(), &go_to(Vec2::new(4.4, -0.1)), 4.0);
    assert!(path.len() > 100);
    for p in path {
        assert!(!w.field.in_their_defense_area(p, rules::ROBOT_RADIUS), "{p:?}");
    }
}

/// How `kick_way` takes a resting ball at `ball` toward `kick_target`, robot 1 at (0, 0) (the
/// goalkeeper when `keeper`), with their robots `theirs` standing there.
#[derive(Debug, PartialEq)]
enum Way {
    AsPlanned,
    Turned,
    Touch,
    Pull,
}

fn check_kick_way(ball: Vec2, kick_target: Vec2, theirs: &[Vec2], keeper: bool, expect: Way) -> KickWay {
    let ours = robot_at(0.0, 0.0);
    let mut w = world(Situation::Play, ours);
    w.theirs = theirs
        .iter()
        .enumerate()
        .map(|(i, p)| robot(i as u8, p.x, p.y))
        .collect();
    if keeper {
        w.game.our_goalkeeper = 1;
    }
    let plan = kick_toward(kick_target);
    let resting = BallState {
        pos: ball,
        ..BallState::default()
    };
    let limits = MotionLimits::default();
    let way = kick_way(&kicker_of(&w, &plan, &limits), &resting);
    let got = match way.pull {
        Some(_) => Way::Pull,
        None if way.touch => Way::Touch,
        None if (way.target - kick_target).norm() < 1e-9 => Way::AsPlanned,
        None => Way::Turned,
    };
    assert_eq!(
        got, expect,
        "ball {ball:?} toward {kick_target:?} among {theirs:?}: {way:?}"
    );
    way
}

#[test]
fn a_kick_whose_ball_or_robot_cannot_get_through_turns_touches_or_pulls_the_ball_off() {
    let goal = Vec2::new(4.5, 0.0);
    // In the open, or with an opponent well ahead: as planned (the kick may hit it; strategy's
    // choice).
    check_kick_way(Vec2::new(1.0, 0.0), goal, &[], false, Way::AsPlanned);
    check_kick_way(Vec2::new(1.0, 0.0), goal, &[Vec2::new(1.6, 0.0)], false, Way::AsPlanned);
    // An opponent right ahead, a little off the line: the ball would hit it, so the kick
    // turns away from it.
    check_kick_way(Vec2::new(1.0, 0.0), goal, &[Vec2::new(1.15, 0.1)], false, Way::Turned);
    // The ball resting against an opponent on the line: no kick or touch gets it past, so it
    // is pulled off, away from the opponent.
    let ball = Vec2::new(1.0, 0.0);
    let opponent = Vec2::new(1.14, 0.0);
    let way = check_kick_way(ball, goal, &[opponent], false, Way::Pull);
    let away = way.pull.unwrap();
    assert!(
        away.dot(&(opponent - ball)) < 0.0,
        "pulled toward the opponent: {away:?}"
    );
    // At our post's end, where the goalkeeper cannot stand behind it: pulled toward the kick.
    let ball = Vec2::new(-4.469, 0.507);
    let clear_to = Vec2::new(0.0, 2.0);
    let way = check_kick_way(ball, clear_to, &[], true, Way::Pull);
    assert!(
        (way.pull.unwrap() - (clear_to - ball).normalize()).norm() < 1e-9,
        "{way:?}"
    );
    // ... where any other robot, kept out of our area, is told nothing new.
    check_kick_way(ball, clear_to, &[], false, Way::AsPlanned);
}

/// A robot standing on its spot does not give way to where an opponent is heading, only to
/// where it is: a defender that backed off from every opponent running at it left the shot
/// open. A teammate's way it still clears.
#[test]
fn a_robot_on_its_spot_holds_its_ground_against_an_opponent_running_at_it() {
    let runner = RobotState {
        id: 4,
        pos: Vec2::new(-1.2, 0.0),
        vel: Vec2::new(-2.0, 0.0),
        ..RobotState::default()
    };
    let speed = |c: RobotCommand| (c.forward.powi(2) + c.left.powi(2)).sqrt();
    let mut against_opponent = world(Situation::Play, robot_at(-2.0, 0.0));
    against_opponent.theirs = vec![runner];
    let held = command(&against_opponent, Some(&go_to(Vec2::new(-2.0, 0.0))));
    let mut against_teammate = world(Situation::Play, robot_at(-2.0, 0.0));
    against_teammate.ours.push(runner);
    let cleared = command(&against_teammate, Some(&go_to(Vec2::new(-2.0, 0.0))));
    assert!(speed(held) < 0.05, "{held:?}");
    assert!(speed(cleared) > 0.1, "{cleared:?}");
}

/// The way of a kick with last frame's `previous_turn`: robot 1 at (0, 0), the ball at rest at
/// (1, 0) toward their goal, their robots `theirs`.
fn kick_way_after(previous_turn: Option<f64>, theirs: &[Vec2]) -> KickWay {
    let mut w = world(Situation::Play, robot_at(0.0, 0.0));
    w.theirs = theirs
        .iter()
        .enumerate()
        .map(|(i, p)| robot(i as u8, p.x, p.y))
        .collect();
    let plan = kick_toward(Vec2::new(4.5, 0.0));
    let limits = MotionLimits::default();
    let kicker = Kicker {
        previous_turn,
        ..kicker_of(&w, &plan, &limits)
    };
    kick_way(&kicker, &w.ball.unwrap())
}

/// Robot 1's plan to kick at 4 m/s toward `kick_target`.
fn kick_toward(kick_target: Vec2) -> RobotPlan {
    RobotPlan {
        id: 1,
        skill: Skill::Kick,
        kick_target,
        kick_speed: 4.0,
        ..RobotPlan::default()
    }
}

/// The kicker of `plan`: our first robot in `world`, with nothing remembered.
fn kicker_of<'a>(world: &'a World, plan: &'a RobotPlan, limits: &'a MotionLimits) -> Kicker<'a> {
    Kicker {
        robot: &world.ours[0],
        plan,
        world,
        limits,
        previous_turn: None,
        taking: false,
    }
}

/// Of the free ways round a robot by the ball, a kicker keeps last frame's while it stays free
/// (the plan's own, once free, comes first): the nearest free way changes with every step of
/// the robots by the ball, and a kicker chasing its heading spun round and round at the
/// angular limit two metres from the ball.
#[test]
fn a_kick_keeps_its_way_round_a_blocker_while_that_way_stays_free() {
    let step = KICK_WAY_STEP;
    let blocker = [Vec2::new(1.15, 0.1)];
    let first = kick_way_after(None, &blocker).turn.unwrap();
    assert!(first != 0.0, "the plan's way is blocked");
    // Another free way, further round from the blocker: kept.
    let other = first + first.signum() * step;
    assert_eq!(kick_way_after(Some(other), &blocker).turn, Some(other));
    // A way into the blocker is not kept, nor one of another kind than the nearest free way
    // (a touch, a way backward), nor any once the plan's way is free.
    for not_kept in [step, 3.0 * first, 9.0 * first] {
        assert_eq!(kick_way_after(Some(not_kept), &blocker).turn, Some(first), "{not_kept}");
    }
    assert_eq!(kick_way_after(Some(other), &[]).turn, Some(0.0));
    // Through `control`, frame to frame: the way is remembered for the next frame, kept
    // there, and forgotten for another kick target.
    let mut w = world(Situation::Play, robot_at(0.0, 0.0));
    w.theirs = vec![robot(0, blocker[0].x, blocker[0].y)];
    let goal = Vec2::new(4.5, 0.0);
    let frame = |state: &mut MotionState, kick_target: Vec2| {
        let plan = Plan {
            time: 0.0,
            robots: vec![kick_toward(kick_target)],
        };
        let inputs = Inputs {
            world: &w,
            plan: Some(&plan),
            dt: 1.0 / 60.0,
            command_latency: 0.0,
            robot_lag: 0.0,
        };
        control(state, inputs, &MotionConfig::default());
        state.kick_turns.iter().map(|k| k.1).collect::<Vec<_>>()
    };
    let mut state = MotionState::default();
    assert_eq!(frame(&mut state, goal), [first]);
    state.kick_turns = vec![(1, other, goal)];
    assert_eq!(frame(&mut state, goal), [other]);
    state.kick_turns = vec![(1, other, goal + Vec2::new(0.0, 0.5))];
    assert_eq!(frame(&mut state, goal), [first]);
}

/// A kick of a rolling ball goes for where the ball will be when the robot gets there, but no
/// further than where it leaves the field (beyond there is no ball to play, and the ways round
/// a point past the touch line changed every frame); and the robot faces about the way it
/// kicks along, a touch's too.
#[test]
fn a_kick_of_a_rolling_ball_meets_it_on_the_field_facing_its_way() {
    let plan = kick_toward(Vec2::new(4.5, 0.0));
    let limits = MotionLimits::default();
    let rolling = |x: f64, y: f64, vx: f64, vy: f64| BallState {
        pos: Vec2::new(x, y),
        vel: Vec2::new(vx, vy),
        ..BallState::default()
    };
    // Toward the touch line (y = 3): met on it (at most wholly over it), not beyond.
    let w = world(Situation::Play, robot_at(0.0, 0.0));
    let ball = rolling(1.0, 2.5, 0.0, 2.0);
    let ahead = ball_ahead(&kicker_of(&w, &plan, &limits), &ball).pos;
    assert!(
        ahead.y > 2.6 && ahead.y <= w.field.width / 2.0 + BALL_RADIUS + 1e-9,
        "{ahead:?}"
    );
    // Rolling away from the robot toward an opponent a little off its path: touched round it,
    // and faced so from the start.
    let mut w = world(Situation::Play, robot_at(-1.0, 0.0));
    let ball = rolling(0.0, 0.0, 1.0, 0.0);
    let ahead = ball_ahead(&kicker_of(&w, &plan, &limits), &ball);
    w.theirs = vec![robot(0, ahead.pos.x + 0.18, ahead.pos.y + 0.04)];
    let kicker = kicker_of(&w, &plan, &limits);
    let way = kick_way(&kicker, &ahead);
    assert!(way.touch, "{way:?}");
    let along = way.target - ahead.pos;
    let faced = kick_aim(&kicker, &ball).orientation;
    let off = wrap_angle(faced - along.y.atan2(along.x));
    // Lined up with the ball where it is now, the robot's heading is off the way by the roll
    // still to come seen from the way's target: 0.2 rad here (0.43 with the touch's target a
    // metre from the meeting point).
    assert!(
        off.abs() < 0.25,
        "faces {faced}, {off} off the way {way:?}, the ball met at {:?}",
        ahead.pos
    );
}

/// A robot holding the ball swings round it to kick behind itself: turning, and moving
/// sideways so that the point where the ball sits does not move (`pivot`); with a robot on
/// the arc of the short way it swings the long way, and with robots on both arcs it turns on
/// the spot.
#[test]
fn a_robot_holding_the_ball_swings_round_it_clear_of_other_robots() {
    // (the other robots, which way it turns: +1 counterclockwise, -1 clockwise, 0 on the spot)
    let check = |theirs: &[Vec2], expect: f64| {
        let mut w = with_ball(world(Situation::Play, robot_at(0.0, 0.0)), COLLECT_DISTANCE, 0.0);
        // Facing +x, the kick toward (-3, -0.3): the short way is clockwise.
        w.theirs = theirs
            .iter()
            .enumerate()
            .map(|(i, p)| robot(i as u8, p.x, p.y))
            .collect();
        let plan = Plan {
            time: 0.0,
            robots: vec![kick_toward(Vec2::new(-3.0, -0.3))],
        };
        let c = command(&w, Some(&plan));
        let swing = if c.left.abs() > 1e-6 { c.angular.signum() } else { 0.0 };
        assert_eq!(swing, expect, "{theirs:?}: {c:?}");
        if expect != 0.0 {
            // The ball's point (COLLECT_DISTANCE ahead) moves at forward, left + angular * d.
            let ball_point_speed = Vec2::new(c.forward, c.left + c.angular * COLLECT_DISTANCE).norm();
            assert!(ball_point_speed < 1e-6, "{theirs:?}: {c:?}");
        } else {
            assert!(
                c.angular.abs() > 0.0 && c.angular.abs() <= ball_skills::CARRY_ANGULAR_SPEED + 1e-9,
                "{c:?}"
            );
        }
    };
    check(&[], -1.0);
    // Clockwise, the robot's centre swings round the ball through (d, d): above it.
    check(&[Vec2::new(COLLECT_DISTANCE, 0.2)], 1.0);
    check(
        &[Vec2::new(COLLECT_DISTANCE, -0.2), Vec2::new(COLLECT_DISTANCE, 0.2)],
        0.0,
    );
}
