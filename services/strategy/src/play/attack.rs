//! Open play and our free kicks: the attacker shoots when the chance of scoring clears the
//! situation's threshold, else passes to the supporter whose pass location is worth most
//! (seed 3.1), the pass scheduled so that the ball and the receiver arrive together (seed
//! 3.2); supporters stand where future passes are worth most; defenders and markers defend.

use super::guards::{self, guard_spots, GuardSpot};
use super::support::{self, Support};
use super::{defender_demands, defenders_for, Assignments};
use crate::evaluation::shot::{open_intervals, GoalMouth, Shot};
use crate::evaluation::stn::{choose_kick, KickChoice, PassTimes};
use crate::playbook::roles::{Cost, Demand, Role};
use crate::playbook::scene::{Scene, CONTACT};
use crate::playbook::{KeptAim, Memory, PassPlan};
use crate::tactic::{clear_direction, clear_target, Tactic};
use crate::Debug;
use domain::debug::ShotShown;
use domain::rules::{SetPieceTimes, MAX_KICK_SPEED};
use domain::{RobotState, Situation, Vec2};
use stack_config::Defense;

/// A pass arrives at the receiver at least this fast (m/s: slower ones are easy to cut) ...
const MIN_ARRIVAL_SPEED: f64 = 1.0;
/// ... and at most this fast (the dribbler holds it).
const MAX_ARRIVAL_SPEED: f64 = 3.0;
/// The receiver may stand at the target this long before the ball (s), and be this late.
const RECEIVER_EARLY: f64 = 0.3;
const RECEIVER_LATE: f64 = 0.05;
/// From the lined-up wait to the kick (s): the short drive through the ball.
const KICK_DRIVE: f64 = 0.25;
/// A planned pass whose kick has not come this long (s) after its time is given up.
const KICK_PATIENCE: f64 = 2.0;
/// A kicked pass is over this long (s) after the ball should have arrived.
const PASS_OVERTIME: f64 = 1.0;
/// A moving ball is redirected toward a target at most this far (rad) from where it came from.
const REDIRECT_ANGLE: f64 = 1.0;
/// A ball moving this fast (m/s) is met (a redirect, a reception) rather than kicked.
const MOVING_BALL: f64 = 0.8;
/// An attacker this near the ball (m) keeps its aim (`keep_aim`) ...
const KEEP_AIM_NEAR: f64 = 0.5;
/// ... a shot's while the target is this far (m) inside an open interval ...
const SHOT_EDGE_MARGIN: f64 = 0.03;
/// ... and only an aim kept at most this long ago (s: a few frames; a stoppage is longer).
const KEEP_AIM_GAP: f64 = 0.1;

pub fn run(scene: &Scene, memory: &mut Memory, field: &[RobotState], debug: &mut Debug) -> Assignments {
    follow_pass(scene, memory, field);
    if their_ball(scene) {
        memory.defending_until = scene.now + DEFENDING_HOLD;
    }
    let spots = guard_spots(scene, memory, field);
    let demands = demands(scene, memory, field, &spots);
    let assigned = memory.roles.assign(scene, field, &demands);
    guards::remember(memory, &assigned, &spots);
    debug.defense = Some(guards::shown(scene, &assigned, &spots));
    let defender_targets = super::defender_targets(scene, &assigned);
    // Supporters first: the attacker's choice of pass reads their searches.
    let supporters: Vec<u8> = assigned
        .iter()
        .filter(|(_, r)| matches!(r, Role::Supporter(_)))
        .map(|(id, _)| *id)
        .collect();
    let attacker = super::holder(&assigned, Role::Attacker).and_then(|id| scene.robot(id).copied());
    let origin = attacker.map_or(scene.ball.pos, |a| meeting_point(scene, &a));
    let support = support::search(scene, memory, &supporters, attacker.map(|a| a.id), origin);
    debug.pass_samples = support.samples.clone();
    let mut out = Assignments::new();
    for &(id, role) in &assigned {
        let Some(robot) = scene.robot(id).copied() else {
            continue;
        };
        let tactic = match role {
            Role::Attacker => attacker_tactic(scene, memory, &robot, &support, debug),
            Role::Receiver => match memory.pass {
                Some(p) => Tactic::Receiver {
                    target: p.target,
                    arrival_time: if scene.config.pass_ahead {
                        p.receiver_arrives
                    } else {
                        0.0
                    },
                },
                None => Tactic::Position { target: robot.pos },
            },
            Role::Defender(_) => Tactic::Position {
                target: super::target_of(&defender_targets, id).unwrap_or(robot.pos),
            },
            Role::Marker(i) => Tactic::Position {
                target: spots.get(usize::from(i)).map_or(robot.pos, |s| s.pos),
            },
            Role::Supporter(_) => Tactic::Position {
                target: support.target_of(id).unwrap_or(robot.pos),
            },
            _ => Tactic::Position { target: robot.pos },
        };
        out.push((id, role, tactic));
    }
    out
}

/// The roles in priority order: the attacker (the pass's passer, or after the kick its
/// receiver), the receiver of a planned pass, defenders, then supporters and markers.
fn demands(scene: &Scene, memory: &Memory, field: &[RobotState], spots: &[GuardSpot]) -> Vec<Demand> {
    let mut demands = Vec::with_capacity(field.len());
    match memory.pass {
        Some(p) if p.kicked_at.is_some() => demands.push(Demand::new(Role::Attacker, Cost::Robot(p.receiver))),
        Some(p) => {
            demands.push(Demand::new(Role::Attacker, Cost::Robot(p.passer)));
            demands.push(Demand::new(Role::Receiver, Cost::Robot(p.receiver)));
        }
        None => demands.push(Demand::new(
            Role::Attacker,
            memory.barred.map_or(Cost::Ball, Cost::BallExcept),
        )),
    }
    let n = field.len();
    let mut defense = defender_demands(scene, defenders_for(n)).into_iter();
    let defending = scene.now < memory.defending_until;
    // A held task's robot keeps its spot; the others go to the nearest free robot, the
    // hysteresis to the robot that guarded the same opponent last frame: the slots are the
    // threats' ranks, and as the ranks changed a marker kept its slot and was sent to
    // another opponent every few frames, turning round and round on the way.
    let guard = |i: u8| {
        let spot = spots[usize::from(i)];
        let demand = Demand::new(Role::Marker(i), spot.holder.map_or(Cost::To(spot.pos), Cost::Robot));
        match spot.guard {
            Some(_) => demand.kept_by(spot.guarded_by),
            None => demand,
        }
    };
    let mut marker = 0u8;
    let mut supporter = 0u8;
    // A defender, a supporter, the second defender, then supporters with markers between
    // them once there are more than enough to attack with (11 a side). While they have the
    // ball, markers instead of supporters: their goals came from passes received unmarked.
    if let Some(d) = defense.next() {
        demands.push(d);
    }
    // Against the threats both primary defenders come before any marker while they have the
    // ball: the second one, filled last, was often still on its way when they shot.
    if defending && scene.config.defense == Defense::Threats {
        demands.extend(defense.by_ref());
    }
    if defending && !spots.is_empty() {
        demands.push(guard(marker));
        marker += 1;
    } else {
        demands.push(Demand::new(Role::Supporter(supporter), Cost::Any));
        supporter += 1;
    }
    demands.extend(defense);
    while demands.len() < n {
        let enough = defending || (supporter >= 3 && marker < supporter - 2);
        let want_marker = enough && usize::from(marker) < spots.len();
        if want_marker {
            demands.push(guard(marker));
            marker += 1;
        } else {
            demands.push(Demand::new(Role::Supporter(supporter), Cost::Any));
            supporter += 1;
        }
    }
    demands
}

/// Once they have had the ball, the team defends for at least this long (s): no flicker
/// between marking and supporting as the ball goes from robot to robot.
const DEFENDING_HOLD: f64 = 0.5;

/// Whether they have the ball: on an opponent's dribbler, kicked by one of theirs and still
/// under way, or at an opponent's front with none of ours near.
fn their_ball(scene: &Scene) -> bool {
    let world = scene.world;
    if world.possession.is_some_and(|(team, _)| team == domain::Team::Theirs) {
        return true;
    }
    let kicked = world
        .last_kick
        .is_some_and(|k| k.robot.is_some_and(|(team, _)| team == domain::Team::Theirs) && scene.now - k.time < 1.5);
    if kicked && scene.ball_speed() >= MOVING_BALL {
        return true;
    }
    let ball = scene.ball.pos;
    let near = |r: &RobotState, d: f64| (r.pos - ball).norm() < d;
    scene.theirs().iter().any(|o| near(o, CONTACT + 0.1)) && !scene.ours.iter().any(|r| near(r, 0.5))
}

/// Where the attacker will have the ball: where it lies, or where it meets a moving one.
fn meeting_point(scene: &Scene, attacker: &RobotState) -> Vec2 {
    if scene.ball_speed() < MOVING_BALL {
        scene.ball.pos
    } else {
        scene.ball_reach(attacker, &scene.limits).1
    }
}

/// The pass under way: seen kicked, completed, or failed.
fn follow_pass(scene: &Scene, memory: &mut Memory, field: &[RobotState]) {
    let Some(mut pass) = memory.pass else {
        return;
    };
    let robot = |id| field.iter().find(|r| r.id == id).copied();
    let (Some(passer), Some(receiver)) = (robot(pass.passer), robot(pass.receiver)) else {
        memory.pass = None;
        return;
    };
    let ball = scene.ball;
    let now = scene.now;
    // Our set piece's ball came into play: its kick was the pass's.
    if pass.kicked_at.is_none() && memory.barred == Some(pass.passer) {
        pass.kicked_at = Some(now);
    }
    match pass.kicked_at {
        None => {
            let to_target = (pass.target - ball.pos).try_normalize(1e-9);
            let heading = ball.vel.try_normalize(1e-9);
            let toward = matches!((to_target, heading), (Some(a), Some(b)) if a.dot(&b) > 0.85);
            let left_passer = (ball.pos - passer.pos).norm() > CONTACT + 0.04;
            // The estimator's kick by the passer, or the ball seen on its way.
            let detected = scene.world.last_kick.is_some_and(|k| {
                k.robot == Some((domain::Team::Ours, pass.passer)) && k.time >= pass.planned_at && toward
            });
            if detected || (ball.vel.norm() > MOVING_BALL && toward && left_passer) {
                pass.kicked_at = Some(now);
            } else if now > pass.kick_at.max(pass.planned_at) + KICK_PATIENCE {
                memory.pass = None;
                return;
            }
        }
        Some(_) => {
            let received = (ball.pos - receiver.pos).norm() < CONTACT + 0.06 && (ball.vel - receiver.vel).norm() < 1.0;
            let lost = scene
                .theirs()
                .iter()
                .any(|o| (o.pos - ball.pos).norm() < CONTACT + 0.04);
            let dead = ball.vel.norm() < 0.2 && (ball.pos - receiver.pos).norm() > 0.5;
            if received || lost || dead || deflected(&ball, &pass, &receiver) || now > pass.ball_arrives + PASS_OVERTIME
            {
                memory.pass = None;
                return;
            }
        }
    }
    memory.pass = Some(pass);
}

/// A kicked pass's ball heading away from the target by more than this (rad) was deflected ...
const DEFLECTED_ANGLE: f64 = 0.6;
/// ... unless it is this near (m) the receiver, which takes it where it comes.
const DEFLECTED_NEAR_RECEIVER: f64 = 0.5;

/// Whether the ball of a kicked pass no longer goes to the target: touched on its way (a
/// teammate's run through it, an opponent's brush), it rolls elsewhere. The receiver went on
/// waiting at the target as the attacker while the deflected ball rolled loose to them.
fn deflected(ball: &domain::BallState, pass: &PassPlan, receiver: &RobotState) -> bool {
    let (Some(heading), Some(to_target)) = (
        ball.vel.try_normalize(MOVING_BALL * 0.5),
        (pass.target - ball.pos).try_normalize(1e-9),
    ) else {
        return false;
    };
    (ball.pos - receiver.pos).norm() > DEFLECTED_NEAR_RECEIVER && heading.dot(&to_target) < DEFLECTED_ANGLE.cos()
}

/// What the attacker does: `choose_attack`, its aim at a shot or a kick that is no pass kept
/// from frame to frame near the ball (`keep_aim`).
fn attacker_tactic(
    scene: &Scene,
    memory: &mut Memory,
    robot: &RobotState,
    support: &Support,
    debug: &mut Debug,
) -> Tactic {
    // A ball the keeper clears (slow in our defense area) is the keeper's: the attacker,
    // which may not go in, waits off the clearance's line on its own side, ready for what
    // comes out. Told to kick it, it circled the area's edge for seconds, turning at its
    // limit; waiting at the edge nearest the ball, it stood in the clearance's way.
    let slow = scene.ball_speed() < crate::tactic::CLEAR_BALL_SPEED;
    if slow && scene.field.in_our_defense_area(scene.ball.pos, 0.0) {
        return Tactic::Position {
            target: beside_the_clearance(scene, memory, robot),
        };
    }
    let (tactic, aim) = choose_attack(scene, memory, robot, support, debug);
    keep_aim(scene, memory, robot, tactic, aim)
}

/// The attacker waits this far out along the keeper's clearance (m) and this far off its
/// line.
const CLEARANCE_OUT: f64 = 1.2;
const CLEARANCE_BESIDE: f64 = 0.6;

/// Where the attacker waits while the keeper clears: beside the clearance's line (the
/// keeper's last aim, else straight away from our goal), on the attacker's side of it.
fn beside_the_clearance(scene: &Scene, memory: &Memory, robot: &RobotState) -> Vec2 {
    let ball = scene.ball.pos;
    let out = memory
        .clear_aim
        .or_else(|| (ball - scene.field.our_goal()).try_normalize(1e-9))
        .unwrap_or(Vec2::x());
    let across = Vec2::new(-out.y, out.x);
    let side = if (robot.pos - ball).dot(&across) >= 0.0 {
        1.0
    } else {
        -1.0
    };
    scene
        .field
        .clamp(ball + out * CLEARANCE_OUT + across * (side * CLEARANCE_BESIDE), 0.3)
}

/// What an attacker's kick is aimed at, for keeping its aim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum AimKind {
    /// A shot whose chance clears the threshold.
    Shot,
    /// A kick with no better use: at the goal from afar, to the best pass location without a
    /// pass, or a clearance.
    Punt,
    /// A pass, a redirect, a collection: not kept here (a pass is kept in `Memory::pass`).
    Other,
}

/// Near the ball the attacker keeps last frame's aim while the kick stays of the same kind
/// (and a shot's target stays open): the middle of the widest open interval, a punt's target
/// and the shot/punt choice itself swing from frame to frame as robots move, and each swing
/// sent the kicker round the ball again (a kick came 1.8 s after the attacker reached the
/// ball, median, and an opponent took the ball first in twice as many of those visits).
fn keep_aim(scene: &Scene, memory: &mut Memory, robot: &RobotState, tactic: Tactic, aim: AimKind) -> Tactic {
    let Tactic::Kicker {
        target,
        speed,
        chip,
        not_before,
    } = tactic
    else {
        memory.attack_aim = None;
        return tactic;
    };
    if aim == AimKind::Other {
        memory.attack_aim = None;
        return tactic;
    }
    let near = (robot.pos - scene.ball.pos).norm() < KEEP_AIM_NEAR;
    let still_open = |kept: Vec2| aim == AimKind::Punt || shot_open(scene, robot, kept);
    // The kept kick whole, its speed and chip with its target: a punt at their goal goes at
    // the shot's speed, one to a pass location or a clearance slower.
    let (target, speed, chip) = memory
        .attack_aim
        .filter(|k| {
            // Last frame's only: an aim from before a stoppage (a punt at their goal kept
            // into our indirect free kick) is not this kick's.
            let fresh = (0.0..KEEP_AIM_GAP).contains(&(scene.now - k.at));
            fresh && near && k.robot == robot.id && k.shot == (aim == AimKind::Shot) && still_open(k.target)
        })
        .map_or((target, speed, chip), |k| (k.target, k.speed, k.chip));
    memory.attack_aim = Some(KeptAim {
        robot: robot.id,
        target,
        speed,
        chip,
        shot: aim == AimKind::Shot,
        at: scene.now,
    });
    Tactic::Kicker {
        target,
        speed,
        chip,
        not_before,
    }
}

/// Whether `target` on their goal line lies in an open interval seen from the ball, at least
/// `SHOT_EDGE_MARGIN` inside it.
fn shot_open(scene: &Scene, shooter: &RobotState, target: Vec2) -> bool {
    let obstacles: Vec<Vec2> = scene
        .ours
        .iter()
        .filter(|r| r.id != shooter.id)
        .chain(scene.theirs())
        .map(|r| r.pos)
        .collect();
    let mouth = GoalMouth::their(scene.field);
    open_intervals(scene.ball.pos, &mouth, &obstacles, CONTACT)
        .iter()
        .any(|i| {
            let (low, high) = (i.start.y.min(i.end.y), i.start.y.max(i.end.y));
            target.y > low + SHOT_EDGE_MARGIN && target.y < high - SHOT_EDGE_MARGIN
        })
}

/// What the attacker does, and what kind of aim it is: go on with the planned pass, or choose
/// between a shot and a pass.
fn choose_attack(
    scene: &Scene,
    memory: &mut Memory,
    robot: &RobotState,
    support: &Support,
    debug: &mut Debug,
) -> (Tactic, AimKind) {
    let from = meeting_point(scene, robot);
    let moving = scene.ball_speed() >= MOVING_BALL;
    // One touch only when the ball comes at the robot's front roughly from where it aims: a
    // ball from behind cannot be redirected, it is kicked once caught up with.
    let redirectable = |at: Vec2, target: Vec2| {
        let back = -scene.ball.vel;
        moving && back.norm() > 1e-9 && back.angle(&(target - at)) < REDIRECT_ANGLE
    };
    let threshold = if pressed(scene, robot) {
        scene.config.pressed_shot_threshold
    } else {
        scene.config.shot_threshold
    };
    match memory.pass {
        // After the kick the attacker is the receiver: it redirects the pass at the goal in
        // one touch when the shot from its meeting point is good enough and the angle allows
        // (the seed's c'3), else it receives (and then shoots or passes on).
        Some(p) if p.kicked_at.is_some() => {
            let one_touch = support::shot_chance(scene, robot, from)
                .filter(|(chance, shot)| *chance >= threshold && redirectable(from, shot.target));
            let tactic = match one_touch {
                Some((_, shot)) => Tactic::Redirect {
                    target: shot.target,
                    speed: scene.config.shot_speed,
                },
                None => Tactic::Receiver {
                    target: p.target,
                    arrival_time: 0.0,
                },
            };
            return (tactic, AimKind::Other);
        }
        Some(mut p) => {
            // Pressed, the passer kicks at once: waiting for the receiver would lose the ball.
            // The kick time is brought forward for good: a passer told to kick, then to wait
            // again as the press flickers, starts its drive and bumps the ball.
            let wait = scene.config.pass_ahead && !pressed(scene, robot) && !moving;
            if !wait && p.kick_at > scene.now {
                p.kick_at = scene.now;
                memory.pass = Some(p);
            }
            let tactic = Tactic::Kicker {
                target: p.target,
                speed: p.kick_speed,
                chip: p.chip,
                not_before: p.kick_at - KICK_DRIVE,
            };
            return (tactic, AimKind::Other);
        }
        None => {}
    }
    let shot = support::shot_chance(scene, robot, from);
    debug.shot = shot.map(|(chance, s)| ShotShown {
        from,
        target: s.target,
        open_angle: s.open_angle,
        total_open_angle: s.total_open_angle,
        chance,
    });
    let chance = shot.map_or(0.0, |(p, _)| p);
    let indirect = scene.situation == (Situation::FreeKick { ours: true }) && scene.world.game.indirect_free_kick;
    let best_pass = support.best();
    let shoot = |shot: Shot| {
        if redirectable(from, shot.target) {
            Tactic::Redirect {
                target: shot.target,
                speed: scene.config.shot_speed,
            }
        } else {
            Tactic::Kicker {
                target: shot.target,
                speed: scene.config.shot_speed,
                chip: false,
                not_before: 0.0,
            }
        }
    };
    // A chance that clears the situation's threshold is taken: a pass's value is the model's
    // (its receptions came true far less often than it promised), the shot is now.
    if let (false, Some((_, s))) = (indirect, shot) {
        if chance >= threshold {
            return (shoot(s), AimKind::Shot);
        }
    }
    if let (true, false, Some((_, s))) = (moving, indirect, shot) {
        // A loose ball in their half is shot at once: collecting it first gives their robots
        // the time to take it.
        if from.x > 0.0 {
            return (shoot(s), AimKind::Other);
        }
    }
    if moving {
        // Take the ball first: passes leave from a controlled ball (passed on the move, they
        // were completed a quarter as often).
        let facing = best_pass.map_or(scene.field.their_goal(), |b| b.target);
        return (Tactic::Collect { facing }, AimKind::Other);
    }
    let passes = support.ranked();
    for candidate in passes.iter().filter(|c| c.value >= scene.config.pass_threshold) {
        let request = PassRequest {
            passer: robot,
            from,
            search_limit: kick_time_left(scene, memory),
        };
        if let Some(plan) = plan_pass(scene, &request, candidate) {
            memory.pass = Some(plan);
            let wait = scene.config.pass_ahead && !moving;
            let tactic = Tactic::Kicker {
                target: plan.target,
                speed: plan.kick_speed,
                chip: plan.chip,
                not_before: if wait { plan.kick_at - KICK_DRIVE } else { 0.0 },
            };
            return (tactic, AimKind::Other);
        }
    }
    let punt = match (indirect, shot) {
        (false, Some((_, s))) => shoot(s),
        _ => Tactic::Kicker {
            target: best_pass.map_or_else(
                || {
                    clear_target(
                        scene,
                        scene.ball.pos,
                        clear_direction(scene, scene.ball.pos, memory.clear_aim, Some(robot.pos)),
                    )
                },
                |b| b.target,
            ),
            speed: 3.5,
            chip: false,
            not_before: 0.0,
        },
    };
    (punt, AimKind::Punt)
}

/// Whether an opponent is about to take the ball from `robot`.
fn pressed(scene: &Scene, robot: &RobotState) -> bool {
    let ours = scene.ball_reach(robot, &scene.limits).0;
    scene
        .theirs()
        .iter()
        .any(|o| (o.pos - scene.ball.pos).norm() < 0.5 || scene.ball_reach(o, &scene.limits).0 < ours + 0.3)
}

/// The pass to `candidate` as a schedule (pass-ahead), or none when no kick speed makes one.
/// A pass to plan: by whom, from where the ball will be, and how long the kick may wait (s).
struct PassRequest<'a> {
    passer: &'a RobotState,
    from: Vec2,
    search_limit: f64,
}

/// How long (s) our free kick may still wait for its kick: its time runs from the command, and
/// a margin is left for the kick itself; unbounded in play.
fn kick_time_left(scene: &Scene, memory: &Memory) -> f64 {
    match scene.situation {
        Situation::FreeKick { ours: true } => {
            let limit = SetPieceTimes::for_field(scene.field).free_kick;
            (limit - (scene.now - memory.situation_began.1) - 1.0).max(0.0)
        }
        _ => f64::INFINITY,
    }
}

fn plan_pass(scene: &Scene, request: &PassRequest, candidate: &support::Candidate) -> Option<PassPlan> {
    let passer = request.passer;
    let receiver = scene.robot(candidate.receiver)?;
    let ball = request.from;
    let direction = (candidate.target - ball).try_normalize(1e-9)?;
    let pose = ball - direction * (CONTACT + 0.08);
    let times = PassTimes {
        passer_to_kick_pose: scene.time_to(passer, pose),
        kick_delay: KICK_DRIVE,
        ball_travel: 0.0,
        receiver_travel: scene.time_to(receiver, candidate.target),
        receiver_early: RECEIVER_EARLY,
        receiver_late: RECEIVER_LATE,
        search_limit: request.search_limit,
    };
    let choice = KickChoice {
        distance: (candidate.target - ball).norm(),
        ball_model: &scene.world.ball_model,
        min_arrival_speed: MIN_ARRIVAL_SPEED,
        max_arrival_speed: MAX_ARRIVAL_SPEED,
        max_kick_speed: MAX_KICK_SPEED - 0.5,
        times,
    };
    let (speed, schedule) = choose_kick(&choice)?;
    let now = scene.now;
    Some(PassPlan {
        passer: passer.id,
        receiver: receiver.id,
        target: candidate.target,
        kick_speed: speed,
        chip: false,
        kick_at: now + schedule.kick,
        ball_arrives: now + schedule.ball_arrives,
        receiver_arrives: now + schedule.receiver_arrives,
        receiver_leaves: now + schedule.receiver_leaves,
        value: candidate.value,
        planned_at: now,
        kicked_at: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use domain::calc_motion::MotionLimits;
    use domain::{BallState, World};
    use stack_config::StrategyConfig;

    /// A pass kicked from (0, 0) to robot 2 waiting at (2, 1); the ball now at `ball` moving at
    /// `vel`: whether the pass is still under way after one frame.
    fn under_way(ball: Vec2, vel: Vec2) -> bool {
        let robot = |id, x, y| RobotState {
            id,
            pos: Vec2::new(x, y),
            ..RobotState::default()
        };
        let ours = vec![robot(1, -0.2, 0.0), robot(2, 2.0, 1.0), robot(3, 0.8, 0.2)];
        let world = World {
            time: 10.0,
            ball: Some(BallState {
                pos: ball,
                vel,
                ..BallState::default()
            }),
            ours: ours.clone(),
            ..World::default()
        };
        let config = StrategyConfig::default();
        let scene = Scene::new(&world, &config, MotionLimits::default(), None);
        let mut memory = Memory {
            pass: Some(PassPlan {
                passer: 1,
                receiver: 2,
                target: Vec2::new(2.0, 1.0),
                kick_speed: 3.0,
                chip: false,
                kick_at: 9.6,
                ball_arrives: 10.6,
                receiver_arrives: 10.6,
                receiver_leaves: 10.3,
                value: 0.3,
                planned_at: 9.0,
                kicked_at: Some(9.6),
            }),
            ..Memory::default()
        };
        follow_pass(&scene, &mut memory, &ours);
        memory.pass.is_some()
    }

    /// A pass goes on while its ball rolls toward the target; once a teammate's run deflects it
    /// elsewhere, it is over (the receiver stops waiting and the nearest robot goes for the
    /// ball), except right at the receiver, which takes the ball where it comes.
    #[test]
    fn a_deflected_pass_is_over() {
        let toward = Vec2::new(2.0, 1.0).normalize();
        assert!(under_way(Vec2::new(0.8, 0.4), toward * 2.0), "on its way");
        assert!(
            !under_way(Vec2::new(0.8, 0.4), Vec2::new(0.3, -0.8)),
            "deflected across"
        );
        assert!(!under_way(Vec2::new(0.8, 0.4), -toward), "deflected back");
        assert!(
            under_way(Vec2::new(1.7, 0.8), Vec2::new(0.8, 0.7)),
            "at the receiver, a little off the line"
        );
    }
}
