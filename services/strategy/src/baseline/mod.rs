//! The baseline strategy (`policy = "baseline"`): the stack's first, stateless one, kept to
//! measure the playbook against. A goalkeeper on the ball-goal line, the nearest robot takes
//! the ball and shoots at the goal side away from their keeper, two defenders between the ball
//! and our goal, supporters in fixed lanes.

use domain::rules::STOP_BALL_DISTANCE;
use domain::{Field, Plan, RobotPlan, RobotState, Situation, Skill, Vec2, World, ROBOT};
use stack_config::StrategyConfig;

/// The closest the robot centre gets to the ball centre.
const CONTACT: f64 = ROBOT.ball_contact_distance();
/// The STOP and free-kick distance, with a margin (motion keeps the rules' distance strictly).
const BALL_CLEARANCE: f64 = STOP_BALL_DISTANCE + 0.15;

pub fn plan(world: &World, config: &StrategyConfig) -> Plan {
    let goalkeeper = goalkeeper_id(world, config);
    let mut robots: Vec<&RobotState> = world.ours.iter().collect();
    robots.sort_by_key(|r| r.id);
    let field = &world.field;
    let ball = world.ball.map_or(Vec2::zeros(), |b| b.pos);
    let situation = world.game.situation;

    let mut plans = Vec::with_capacity(robots.len());
    if situation == Situation::Halt || world.stale {
        plans.extend(robots.iter().map(|r| RobotPlan {
            id: r.id,
            skill: Skill::Stop,
            ..RobotPlan::default()
        }));
        return Plan {
            time: world.time,
            robots: plans,
        };
    }

    if let Some(gk) = robots.iter().find(|r| r.id == goalkeeper) {
        plans.push(keeper(gk, ball, field));
    }
    let field_players: Vec<&RobotState> = robots.iter().copied().filter(|r| r.id != goalkeeper).collect();
    // The attacker is the field player nearest to the ball; the rest take fixed roles in order.
    let attacker = field_players
        .iter()
        .min_by(|a, b| (a.pos - ball).norm().total_cmp(&(b.pos - ball).norm()))
        .map(|r| r.id);
    let mut role = 0;
    for r in field_players {
        let is_attacker = Some(r.id) == attacker;
        let p = match situation {
            Situation::PrepareKickoff { ours } | Situation::Kickoff { ours } => kickoff_position(
                r,
                is_attacker,
                ours && matches!(situation, Situation::Kickoff { .. }),
                role,
                field,
                config,
            ),
            _ if is_attacker && may_touch_ball(situation) => attack(r, world, config),
            _ => support(r, role, ball, field, situation.keep_off_ball()),
        };
        if !is_attacker {
            role += 1;
        }
        plans.push(p);
    }
    Plan {
        time: world.time,
        robots: plans,
    }
}

fn goalkeeper_id(world: &World, config: &StrategyConfig) -> u8 {
    let named = world.game.our_goalkeeper;
    if world.ours.iter().any(|r| r.id == named) {
        named
    } else {
        config.default_goalkeeper
    }
}

fn may_touch_ball(s: Situation) -> bool {
    matches!(
        s,
        Situation::Play | Situation::FreeKick { ours: true } | Situation::Penalty { ours: true }
    )
}

fn face(from: Vec2, to: Vec2) -> f64 {
    let d = to - from;
    d.y.atan2(d.x)
}

fn go_to(id: u8, target: Vec2, orientation: f64) -> RobotPlan {
    RobotPlan {
        id,
        skill: Skill::GoTo,
        target,
        orientation,
        ..RobotPlan::default()
    }
}

/// On the line from the goal centre to the ball, just in front of the goal.
fn keeper(r: &RobotState, ball: Vec2, field: &Field) -> RobotPlan {
    let goal = field.our_goal();
    let to_ball = ball - goal;
    let dir = if to_ball.norm() > 1e-6 {
        to_ball.normalize()
    } else {
        Vec2::new(1.0, 0.0)
    };
    let depth = (field.defense_depth * 0.4).min(0.4);
    let mut target = goal + dir * depth;
    target.x = target.x.max(goal.x + 0.1);
    target.y = target.y.clamp(-field.goal_width / 2.0, field.goal_width / 2.0);
    go_to(r.id, target, face(target, ball))
}

/// Take the ball and shoot: aim at the goal side away from their goalkeeper.
fn attack(r: &RobotState, world: &World, config: &StrategyConfig) -> RobotPlan {
    let field = &world.field;
    let ball = world.ball.map_or(Vec2::zeros(), |b| b.pos);
    let aim = shot_target(world);
    let behind = ball - (aim - ball).normalize() * CONTACT;
    RobotPlan {
        id: r.id,
        skill: Skill::Kick,
        target: field.outside_defense_areas(behind, 0.1),
        orientation: face(ball, aim),
        kick_target: aim,
        kick_speed: config.shot_speed,
        ..RobotPlan::default()
    }
}

fn shot_target(world: &World) -> Vec2 {
    let field = &world.field;
    let goal = field.their_goal();
    let half = field.goal_width / 2.0 - 0.1;
    let keeper = world
        .theirs
        .iter()
        .find(|r| r.id == world.game.their_goalkeeper)
        .map_or(0.0, |k| k.pos.y);
    Vec2::new(goal.x, if keeper > 0.0 { -half } else { half })
}

/// Defenders between the ball and our goal, then supporters spread across their half.
fn support(r: &RobotState, role: usize, ball: Vec2, field: &Field, keep_off_ball: bool) -> RobotPlan {
    let goal = field.our_goal();
    let target = match role {
        0 | 1 => {
            let dir = (ball - goal).try_normalize(1e-9).unwrap_or(Vec2::new(1.0, 0.0));
            let side = Vec2::new(-dir.y, dir.x) * if role == 0 { 0.15 } else { -0.15 };
            goal + dir * (field.defense_depth + 0.35) + side
        }
        _ => {
            let lane = [-0.3, 0.3, 0.0, -0.15, 0.15][(role - 2) % 5];
            Vec2::new(
                (ball.x + 1.5).clamp(-field.length / 4.0, field.length / 2.0 - field.defense_depth - 0.5),
                lane * field.width,
            )
        }
    };
    let mut target = field.clamp(field.outside_defense_areas(target, 0.15), 0.15);
    if keep_off_ball && (target - ball).norm() < BALL_CLEARANCE {
        let away = (target - ball).try_normalize(1e-9).unwrap_or((goal - ball).normalize());
        target = ball + away * BALL_CLEARANCE;
    }
    go_to(r.id, target, face(target, ball))
}

/// Our half, outside the centre circle, except our kicker at the ball once the kickoff is ours.
fn kickoff_position(
    r: &RobotState,
    is_attacker: bool,
    take_it: bool,
    role: usize,
    field: &Field,
    config: &StrategyConfig,
) -> RobotPlan {
    if is_attacker && take_it {
        let world_ball = Vec2::zeros();
        let aim = Vec2::new(field.length / 2.0, 0.0);
        return RobotPlan {
            id: r.id,
            skill: Skill::Kick,
            target: world_ball - Vec2::new(CONTACT, 0.0),
            orientation: 0.0,
            kick_target: aim,
            kick_speed: config.shot_speed.min(3.0),
            ..RobotPlan::default()
        };
    }
    let spots = [
        (-0.7, 0.0),
        (-1.5, 1.0),
        (-1.5, -1.0),
        (-2.5, 0.5),
        (-2.5, -0.5),
        (-1.0, 2.0),
        (-1.0, -2.0),
        (-3.0, 1.5),
        (-3.0, -1.5),
        (-2.0, 0.0),
    ];
    let spot = if is_attacker {
        spots[0]
    } else {
        spots[(role + 1) % spots.len()]
    };
    let target = field.clamp(Vec2::new(spot.0, spot.1), 0.2);
    go_to(r.id, target, 0.0)
}

#[cfg(test)]
mod tests;
