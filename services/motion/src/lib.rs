//! Motion control: each robot's skill from the plan becomes a velocity command every world
//! frame, along a CalcMotion2D trajectory re-planned from the robot's current state (which is
//! the feedback), within the robot's limits and the rules. The target is first made legal
//! (`rules`), then the way there avoids the other robots, the ball when the rules ask, the
//! defense areas and the walls (`avoidance`: sampled intermediate destinations, the fastest
//! collision-free one wins, the direct trajectory whenever it is free), and a last safeguard
//! takes any imminent collision course out of the command. All of it is planned from the world
//! predicted to the moment the command acts (`prediction`: the commands still on their way,
//! the configured command latency). Pure and deterministic:
//! no I/O, no clock, no global random source; what carries over between frames is in
//! `MotionState`.

use domain::calc_motion::{calc_rotation, time_2d, MotionLimits};
use domain::rules::BALL_RADIUS;
use domain::{BallState, Plan, RobotCommand, RobotPlan, RobotState, Situation, Skill, Vec2, World, ROBOT};
use stack_config::MotionConfig;

pub mod avoidance;
pub mod ball_skills;
pub mod prediction;
/// The process adapter: iceoryx2, sockets and the stage loop around this library's logic.
pub mod process;
pub mod rules;

use avoidance::{choose, Disc, Obstacles, Request, Scope};
use ball_skills::{
    carry_limits, comes_toward, dribble, give_way, holding, kick, meet, GiveWay, KickBall, Meeting, MeetingRequest,
};
use domain::firmware::Tracking;
use domain::geometry::Pose;
use domain::intercept::InterceptKind;
use prediction::{predicted_world, InFlight};
use rules::{Rules, BALL_KEEP_OFF, ROBOT_RADIUS};

pub use rules::legal_target;

/// A ball at rest is collected with the robot's centre this far from it: the front presses
/// this much (m) into the ball's radius for the dribbler.
const COLLECT_PRESS: f64 = 0.0065;
const COLLECT_DISTANCE: f64 = ROBOT.front_distance + BALL_RADIUS - COLLECT_PRESS;
/// Below this distance the trajectory is replaced by a proportional approach (no chatter).
const SETTLE_DISTANCE: f64 = 0.03;
/// Two robots' centres closer than this collide.
pub const ROBOT_CONTACT: f64 = 2.0 * ROBOT_RADIUS;
/// The trajectories keep other robots' centres this far (two radii plus a margin for
/// prediction and tracking errors).
pub const ROBOT_CLEARANCE: f64 = ROBOT_CONTACT + 0.05;
/// ... and, further ahead, up to this much more: the other robot may not keep its velocity
/// (see `avoidance::UNCERTAIN_ACCEL`).
pub const PREDICTION_GROWTH: f64 = 0.06;
/// The trajectories keep the ball's centre this far while the rules ask to keep off it.
pub const BALL_CLEARANCE: f64 = BALL_KEEP_OFF + 0.02;
/// Their placement's line is kept off as discs this far apart (m): a disc of
/// `BALL_CLEARANCE` covers the line between two of them with 0.6 m to spare.
const KEEP_OFF_LINE_SPACING: f64 = 0.2;
/// The command's safeguard keeps other robots' centres this far (contact plus a margin).
pub const REACTIVE_FLOOR: f64 = ROBOT_CONTACT + 0.02;
/// The command asks for the velocity the trajectory has this long after the control period:
/// a robot ramps to a commanded velocity only after the actuation delay, and without the lead
/// it falls behind its trajectory (about 2.8 instead of 3 m/s^2 in the simulator) and
/// overshoots the target. Tuned so that the simulated robot accelerates as planned.
pub const VELOCITY_LEAD: f64 = 0.002;
/// The gain (1/s) of a turn's proportional end: with a command delay of tau the loop is well
/// damped while `TURN_GAIN * tau` stays below about 0.5, so up to 3 frames of delay.
const TURN_GAIN: f64 = 10.0;
/// A receiver with a pass time sets off so as to be at the pass target this long (s) before it.
pub const RECEIVE_EARLY: f64 = 0.3;
/// ... a receiver slower than this (m/s) is waiting, not on its way.
const RECEIVE_WAITING_SPEED: f64 = 0.2;
/// The seed of `MotionState::default()`.
pub const DEFAULT_SEED: u64 = 0x5EED_2014;

/// What motion knows besides the world: the newest plan and whether it is still usable.
#[derive(Debug, Clone, Copy)]
pub struct Inputs<'a> {
    pub world: &'a World,
    /// `None` when strategy has been silent for longer than the plan timeout: brake.
    pub plan: Option<&'a Plan>,
    /// Control period (s): the command holds until the next world frame.
    pub dt: f64,
    /// From this frame's world to the moment its commands act (s): radio, firmware and motors
    /// (`estimator.command_latency_ms`, which the estimator predicts our robots with too).
    pub command_latency: f64,
    /// The time constant of our robots' first-order velocity response (s,
    /// `estimator.robot_lag_ms`): they are predicted through it, and each command asks that
    /// much ahead of the trajectory (its velocity plus the lag times its acceleration), so the
    /// lagging robot still follows the trajectory.
    pub robot_lag: f64,
}

/// A robot's detour, remembered to be tried first next frame.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Detour {
    robot: u8,
    waypoint: Vec2,
    /// The switch time, from the frame it was chosen in (s).
    switch: f64,
    /// Where the robot was going when it last searched every way.
    searched_for: Vec2,
    /// Whether it kept (at least) the base clearances (`avoidance::Choice::free`).
    free: bool,
    /// Frames since the robot last searched every way.
    since_whole: u32,
}

/// A target that moved on by more than this (m) since the robot last searched every way asks
/// for a whole search: the ways near its detour may no longer be the best (a defender's spot
/// slides with the ball a few centimetres a frame).
const RETARGET: f64 = 0.2;

/// What motion remembers from one frame to the next: each robot's last detour (so the choice
/// does not flip between frames), the meetings with the ball and who gave way to it, the
/// commands still on their way, and the frame count that seeds the sampled waypoints.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionState {
    seed: u64,
    frame: u64,
    /// Each robot's last detour, in the order of the robots.
    detours: Vec<Detour>,
    /// (robot id, where it meets the ball) of the robots intercepting or receiving.
    meetings: Vec<(u8, Vec2)>,
    /// The robots that gave way to the ball.
    giving_way: Vec<u8>,
    /// The robots taking a resting ball on the dribbler for a kick (`takes_from_front`).
    taking: Vec<u8>,
    /// (robot id, `KickWay::turn`, the kick target it turned off) of the robots kicking.
    kick_turns: Vec<(u8, f64, Vec2)>,
    in_flight: InFlight,
}

impl Default for MotionState {
    fn default() -> Self {
        MotionState::new(DEFAULT_SEED)
    }
}

impl MotionState {
    pub fn new(seed: u64) -> MotionState {
        MotionState {
            seed,
            frame: 0,
            detours: Vec::new(),
            meetings: Vec::new(),
            giving_way: Vec::new(),
            taking: Vec::new(),
            kick_turns: Vec::new(),
            in_flight: InFlight::default(),
        }
    }

    fn detour(&self, id: u8) -> Option<(Vec2, f64)> {
        self.detours
            .iter()
            .find(|d| d.robot == id)
            .map(|d| (d.waypoint, d.switch))
    }

    /// Robot `id`'s last whole search: the target it searched for, and how many frames ago.
    fn searched(&self, id: u8) -> Option<(Vec2, u32)> {
        self.detours
            .iter()
            .find(|d| d.robot == id)
            .map(|d| (d.searched_for, d.since_whole))
    }

    /// How far robot `id`'s search for a way to `target` looks this frame: whole when it is its
    /// turn (the `whole_searches` robots whose detours were searched whole longest ago, the
    /// earlier in the list on a tie), when it has no detour, or when its target moved on by
    /// more than `RETARGET` since its last whole search; else local, or jammed when its
    /// detour kept no clearance.
    fn scope(&self, id: u8, target: Vec2, whole_searches: usize) -> Scope {
        let Some(k) = self.detours.iter().position(|d| d.robot == id) else {
            return Scope::Whole;
        };
        let detour = &self.detours[k];
        let staler = self
            .detours
            .iter()
            .enumerate()
            .filter(|&(j, d)| d.since_whole > detour.since_whole || (d.since_whole == detour.since_whole && j < k))
            .count();
        if staler < whole_searches || (target - detour.searched_for).norm() > RETARGET {
            Scope::Whole
        } else if detour.free {
            Scope::Local
        } else {
            Scope::Jammed
        }
    }

    fn meeting(&self, id: u8) -> Option<Vec2> {
        self.meetings.iter().find(|m| m.0 == id).map(|m| m.1)
    }

    /// Robot `id`'s last way off the plan's direction, if it kicked toward about the same
    /// target (the turn means nothing for another).
    fn kick_turn(&self, id: u8, kick_target: Vec2) -> Option<f64> {
        self.kick_turns
            .iter()
            .find(|k| k.0 == id && (k.2 - kick_target).norm() < KICK_WAY_RETARGET)
            .map(|k| k.1)
    }

    fn robot_seed(&self, id: u8) -> u64 {
        let mut mix =
            domain::random::SplitMix64::new(self.seed ^ self.frame.wrapping_mul(0x100_0000_01B3) ^ u64::from(id) << 56);
        mix.next_u64()
    }
}

/// Commands for every robot we see; robots without a usable plan brake. Deterministic: the
/// same state and inputs give the same commands and the same next state.
pub fn control(state: &mut MotionState, inputs: Inputs<'_>, config: &MotionConfig) -> Vec<RobotCommand> {
    let tracking = Tracking {
        max_accel: config.max_accel,
        max_angular_accel: config.max_angular_accel,
        lag: inputs.robot_lag,
    };
    let ahead = predicted_world(inputs.world, &state.in_flight, inputs.command_latency, &tracking);
    let world = &ahead;
    let frame = Frame {
        world,
        rules: Rules::new(world),
        config,
        dt: inputs.dt,
        robot_lag: inputs.robot_lag,
    };
    // Our kickoff's or penalty's kicker waits at the ball while the others keep off it (the
    // rules let it in; coming in only after NORMAL_START cost seconds of the set piece).
    let kicker = set_piece_kicker(world, inputs.plan);
    let kicker_frame = Frame {
        rules: Rules {
            keep_off_ball: None,
            ..frame.rules
        },
        ..frame
    };
    let mut detours = Vec::with_capacity(world.ours.len());
    let mut meetings = Vec::new();
    let mut giving_way = Vec::new();
    let mut taking = Vec::new();
    let mut kick_turns = Vec::new();
    let commands: Vec<RobotCommand> = world
        .ours
        .iter()
        .map(|robot| {
            let plan = inputs.plan.and_then(|p| p.robots.iter().find(|r| r.id == robot.id));
            match plan {
                Some(p) if !frame.rules.halt && p.skill != Skill::Stop && finite(robot) => {
                    let memory = Memory {
                        meeting: state.meeting(robot.id),
                        gave_way: state.giving_way.contains(&robot.id),
                        taking: state.taking.contains(&robot.id),
                        kick_turn: state.kick_turn(robot.id, p.kick_target),
                    };
                    let is_kicker = kicker == Some(robot.id);
                    let frame = if is_kicker { &kicker_frame } else { &frame };
                    let mut aim = aim(robot, p, frame, memory);
                    // It goes round the ball to its place, never through it.
                    aim.avoid_ball |= is_kicker;
                    if let Some(point) = aim.meeting {
                        meetings.push((robot.id, point));
                    }
                    if aim.give_way.is_some() {
                        giving_way.push(robot.id);
                    }
                    if aim.taking {
                        taking.push(robot.id);
                    }
                    if let Some(turn) = aim.kick_turn {
                        kick_turns.push((robot.id, turn, p.kick_target));
                    }
                    let (command, detour) = drive(robot, &aim, frame, state);
                    detours.extend(detour);
                    command
                }
                _ => RobotCommand::stop(robot.id),
            }
        })
        .collect();
    state.detours = detours;
    state.meetings = meetings;
    state.giving_way = giving_way;
    state.taking = taking;
    state.kick_turns = kick_turns;
    state
        .in_flight
        .record(&commands, inputs.world.time, inputs.command_latency);
    state.frame = state.frame.wrapping_add(1);
    commands
}

/// The robot that may stand at the ball while our kickoff or penalty is prepared: the one
/// whose plan's target is nearest the ball, within the distance the others keep.
fn set_piece_kicker(world: &World, plan: Option<&Plan>) -> Option<u8> {
    let ours = matches!(
        world.game.situation,
        Situation::PrepareKickoff { ours: true } | Situation::PreparePenalty { ours: true }
    );
    let ball = world.ball?.pos;
    let distance = |p: &&RobotPlan| (p.target - ball).norm();
    plan.filter(|_| ours)?
        .robots
        .iter()
        .filter(|p| distance(p) < BALL_KEEP_OFF)
        .min_by(|a, b| distance(a).total_cmp(&distance(b)))
        .map(|p| p.id)
}

/// What every robot's command of one frame depends on besides its own plan and memory.
#[derive(Clone, Copy)]
struct Frame<'a> {
    world: &'a World,
    rules: Rules,
    config: &'a MotionConfig,
    /// Control period (s).
    dt: f64,
    /// See `Inputs::robot_lag`.
    robot_lag: f64,
}

impl Frame<'_> {
    /// The robots' limits under this frame's rules.
    fn limits(&self) -> MotionLimits {
        limits(self.config, &self.rules)
    }
}

fn finite(robot: &RobotState) -> bool {
    [
        robot.pos.x,
        robot.pos.y,
        robot.vel.x,
        robot.vel.y,
        robot.orientation,
        robot.angular_vel,
    ]
    .iter()
    .all(|v| v.is_finite())
}

fn limits(config: &MotionConfig, rules: &Rules) -> MotionLimits {
    MotionLimits {
        max_speed: rules.max_speed(config.max_speed),
        max_accel: config.max_accel,
        max_angular_speed: config.max_angular_speed,
        max_angular_accel: config.max_angular_accel,
    }
}

/// Every robot on the field but `robot`, ours and theirs.
fn other_robots<'a>(robot: &RobotState, world: &'a World) -> impl Iterator<Item = &'a RobotState> {
    let id = robot.id;
    world.ours.iter().filter(move |o| o.id != id).chain(&world.theirs)
}

/// What a robot keeps clear of besides the world's rules: the ball on its way (going round
/// it), and whether it holds its ground against opponents (on its spot, not at the ball).
#[derive(Debug, Clone, Copy, Default)]
struct Caution {
    avoid_ball: bool,
    hold_ground: bool,
}

/// What the robot's trajectory must keep clear of: the other robots (keeping their velocity,
/// and braking; opponents where they are for a robot holding its ground), the ball while the
/// rules keep us off it (or, with `avoid_ball`, while the robot goes around it), the defense
/// areas it may not enter, the walls.
fn obstacles(robot: &RobotState, world: &World, rules: &Rules, caution: Caution) -> Obstacles {
    // Sized up front: two predictions a robot, the ball and a placement line (a flat map
    // would grow the vector five times a robot and frame).
    let mut discs: Vec<Disc> = Vec::with_capacity(2 * (world.ours.len() + world.theirs.len()) + 16);
    let ours = world.ours.iter().filter(|o| o.id != robot.id && finite(o));
    discs.extend(ours.flat_map(|o| Disc::robot(o.pos, o.vel, ROBOT_CLEARANCE, PREDICTION_GROWTH)));
    // A robot holding its ground does not give way to where an opponent is heading, only to
    // where it is: a defender on its spot backed off from every opponent running at it and
    // left the shot open (the foul of running into it is theirs).
    let theirs = world.theirs.iter().filter(|o| finite(o));
    discs.extend(theirs.flat_map(|o| {
        let vel = if caution.hold_ground { Vec2::zeros() } else { o.vel };
        Disc::robot(o.pos, vel, ROBOT_CLEARANCE, PREDICTION_GROWTH)
    }));
    if let Some(ball) = rules.keep_off_ball {
        discs.push(Disc {
            pos: ball.pos,
            vel: ball.vel,
            radius: BALL_CLEARANCE,
            growth: 0.0,
            rule: true,
            brake: None,
            until: f64::INFINITY,
        });
        // Their placement: the line to the placement spot too, as discs along it.
        if let Some((from, to)) = rules.keep_off_line {
            let steps = ((to - from).norm() / KEEP_OFF_LINE_SPACING).ceil() as usize;
            discs.extend((1..=steps).map(|k| Disc {
                pos: from + (to - from) * (k as f64 / steps as f64),
                vel: Vec2::zeros(),
                radius: BALL_CLEARANCE,
                growth: 0.0,
                rule: true,
                brake: None,
                until: f64::INFINITY,
            }));
        }
    } else if let Some(ball) = world.ball.filter(|_| caution.avoid_ball) {
        discs.push(Disc {
            pos: ball.pos,
            vel: ball.vel,
            radius: ball_skills::BALL_AVOID_DISTANCE,
            growth: 0.0,
            rule: false,
            brake: None,
            until: f64::INFINITY,
        });
    }
    Obstacles {
        discs,
        boxes: rules::keep_out_boxes(robot, world, rules::DEFENSE_PATH_MARGIN, rules::GOAL_WALL_PATH_MARGIN),
        region: Some(rules::allowed_region(world)),
    }
}

/// Where the robot heads for this frame, facing where, with what armed.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Aim {
    target: Vec2,
    orientation: f64,
    kick: f64,
    dribbler: f64,
    /// Where it meets the moving ball (intercept, receive).
    meeting: Option<Vec2>,
    /// A receiver giving way to a fast ball: replaces the trajectory's velocity along the path.
    give_way: Option<GiveWay>,
    /// The ball is on the dribbler: drive gently (`ball_skills::carry_limits`).
    carrying: bool,
    /// Keep off the ball on the way (a kicker going around it).
    avoid_ball: bool,
    /// The kick is a chip (the plan asked for one and its way was free).
    chip: bool,
    /// A pull at the ball: the target keeps only the trajectories' margins from the walls (as a
    /// kick's does), so that a ball by a wall is reached, and the command's safeguard lets the
    /// robot next to the one the ball rests against.
    at_ball: bool,
    /// A kick's way off the plan's direction (`KickWay::turn`), remembered for the next frame.
    kick_turn: Option<f64>,
    /// Turn about this point (the held ball) instead of driving to `target`: the ball stays
    /// where it is while the robot swings round it to `orientation`.
    pivot: Option<Vec2>,
    /// Taking a resting ball on the dribbler for a kick (`takes_from_front`), remembered.
    taking: bool,
}

impl Aim {
    /// To `target` facing `orientation`, nothing else asked.
    fn at(target: Vec2, orientation: f64, dribbler: f64) -> Aim {
        Aim {
            target,
            orientation,
            kick: 0.0,
            dribbler,
            chip: false,
            meeting: None,
            give_way: None,
            carrying: false,
            avoid_ball: false,
            at_ball: false,
            kick_turn: None,
            pivot: None,
            taking: false,
        }
    }

    /// To a meeting with the moving ball.
    fn meeting(m: &Meeting, dribbler: f64) -> Aim {
        Aim {
            kick: m.kick,
            meeting: Some(m.ball_point),
            ..Aim::at(m.target, m.orientation, dribbler)
        }
    }
}

/// What a robot's ball skill remembers from the last frame.
#[derive(Debug, Clone, Copy)]
struct Memory {
    meeting: Option<Vec2>,
    gave_way: bool,
    kick_turn: Option<f64>,
    /// It took the ball from where it was for a kick (`Aim::taking`).
    taking: bool,
}

/// The plan's skill made concrete for this frame (`ball_skills` for the ball).
fn aim(robot: &RobotState, plan: &RobotPlan, frame: &Frame<'_>, memory: Memory) -> Aim {
    let meeting = memory.meeting;
    let world = frame.world;
    let limits = &frame.limits();
    let Some(ball) = world.ball else {
        return Aim::at(plan.target, plan.orientation, plan.dribbler);
    };
    let allowed = |p: Vec2| rules::may_stand(p, robot, world);
    let request = |kind| MeetingRequest {
        robot,
        ball: &ball,
        model: world.ball_model,
        field: &world.field,
        limits,
        kind,
        kick_target: plan.kick_target,
        kick_speed: plan.kick_speed,
        previous: meeting,
        allowed: &allowed,
        gave_way: memory.gave_way,
    };
    let meet_ball = |kind| meet(&request(kind));
    let kicker = Kicker {
        robot,
        plan,
        world,
        limits,
        previous_turn: memory.kick_turn,
        taking: memory.taking,
    };
    // Receiving and dribbling need the dribbler whatever the plan says.
    let dribbler = if plan.dribbler > 0.0 { plan.dribbler } else { 1.0 };
    match plan.skill {
        Skill::Intercept => match meet_ball(InterceptKind::Redirect) {
            Some(m) => Aim::meeting(&m, plan.dribbler),
            // A slow ball: take it like a kick (or, without a kick, collect it).
            None if plan.kick_speed > 0.0 => kick_aim(&kicker, &ball),
            None => {
                let step = dribble(robot, &ball, Pose::new(ball.pos, plan.orientation), COLLECT_DISTANCE);
                Aim::at(step.target, step.orientation, dribbler)
            }
        },
        Skill::Receive => {
            if let Some(g) = give_way(&request(InterceptKind::Receive)) {
                // On the path and facing the ball: keep to the path, move back along it.
                let along = (robot.pos - ball.pos).dot(&g.direction);
                return Aim {
                    meeting: meeting.map(|_| ball.pos + g.direction * (along - domain::intercept::KICKER_OFFSET)),
                    give_way: Some(g),
                    ..Aim::at(
                        ball.pos + g.direction * along,
                        (-g.direction.y).atan2(-g.direction.x),
                        dribbler,
                    )
                };
            }
            let coming = comes_toward(&ball, robot.pos) || comes_toward(&ball, plan.target);
            match meet_ball(InterceptKind::Receive).filter(|_| coming) {
                Some(m) => Aim::meeting(&m, dribbler),
                // Not passed yet: be at the pass target by its time (not much earlier: an early
                // receiver shows the defense where the pass goes), facing the ball.
                None => {
                    let from_target = ball.pos - plan.target;
                    let needed = time_2d(robot.pos, robot.vel, plan.target, limits);
                    // Only a robot at rest waits: one on its way carries on (else it would
                    // brake whenever it runs a little ahead of its trajectory).
                    let at_rest = robot.vel.norm() < RECEIVE_WAITING_SPEED;
                    let early =
                        at_rest && plan.arrival_time > 0.0 && world.time + needed + RECEIVE_EARLY < plan.arrival_time;
                    let target = if early { robot.pos } else { plan.target };
                    Aim::at(target, from_target.y.atan2(from_target.x), dribbler)
                }
            }
        }
        Skill::Dribble => {
            // A moving ball is received first (it is collected where it comes to rest).
            let moving = (!holding(robot, &ball))
                .then(|| meet_ball(InterceptKind::Receive))
                .flatten();
            if let Some(m) = moving {
                return Aim::meeting(&m, dribbler);
            }
            let step = dribble(robot, &ball, Pose::new(plan.target, plan.orientation), COLLECT_DISTANCE);
            Aim {
                carrying: step.carrying,
                ..Aim::at(step.target, step.orientation, dribbler)
            }
        }
        Skill::Kick => {
            // A ball rolling at the kicker's side of the line is met and redirected; going
            // behind it would mean going round a ball that keeps coming.
            let redirect = (plan.kick_speed > 0.0 && rolls_at_kicker(robot, &ball, plan.kick_target))
                .then(|| meet_ball(InterceptKind::Redirect))
                .flatten();
            match redirect {
                Some(m) => Aim::meeting(&m, plan.dribbler),
                None => kick_aim(&kicker, &ball),
            }
        }
        Skill::GoTo | Skill::Stop => Aim::at(plan.target, plan.orientation, plan.dribbler),
    }
}

/// A ball rolling against the kick, within this (rad) of straight at the kicker, is
/// redirected (met on its path facing the target) ...
const KICK_REDIRECT_ANGLE: f64 = 75.0 * std::f64::consts::PI / 180.0;
/// ... and within this (rad) when the robot is already ahead of it on its way (caught up
/// with, it comes at the robot); one rolling away or further across is caught up with.
const KICK_REDIRECT_AHEAD_ANGLE: f64 = 100.0 * std::f64::consts::PI / 180.0;
/// A rolling ball is predicted at most this far ahead (s) for a kick's approach.
const KICK_LEAD_HORIZON: f64 = 1.5;

/// Whether the ball rolls on the ground at the front of `robot` kicking it to `kick_target`.
fn rolls_at_kicker(robot: &RobotState, ball: &BallState, kick_target: Vec2) -> bool {
    let speed = ball.vel.norm();
    let Some(aim) = (kick_target - ball.pos).try_normalize(1e-9) else {
        return false;
    };
    let ahead = (robot.pos - ball.pos).dot(&ball.vel) > 0.0;
    let limit = if ahead {
        KICK_REDIRECT_AHEAD_ANGLE
    } else {
        KICK_REDIRECT_ANGLE
    };
    rolling(ball) && (-ball.vel / speed).dot(&aim) >= limit.cos()
}

/// A ball on the ground moving fast enough to be met rather than collected where it lies.
fn rolling(ball: &BallState) -> bool {
    ball.vel.norm() >= ball_skills::MOVING_BALL_SPEED && ball.z <= ball_skills::FLYING_HEIGHT
}

/// Where a rolling ball will be when the robot gets to it: predicted by the ball model to the
/// time the robot needs to its approach point behind it (a few fixed-point steps); a ball at
/// rest or in the air as it is. A kick aimed at where the ball was trails it for as long as it rolls.
fn ball_ahead(kicker: &Kicker<'_>, ball: &BallState) -> BallState {
    let Kicker {
        robot,
        plan,
        world,
        limits,
        ..
    } = *kicker;
    if !rolling(ball) {
        return *ball;
    }
    let aim = (plan.kick_target - ball.pos).try_normalize(1e-9).unwrap_or(Vec2::x());
    // No further than where it leaves the field: beyond, there is no ball to play.
    let speed = ball.vel.norm();
    // (A ball is out once wholly over the line.)
    let exit =
        domain::intercept::FieldRect::from_field(&world.field, BALL_RADIUS).exit_distance(ball.pos, ball.vel / speed);
    let horizon = world
        .ball_model
        .path(speed, ball.phase)
        .time_to_distance(exit)
        .unwrap_or(KICK_LEAD_HORIZON)
        .min(KICK_LEAD_HORIZON);
    let mut t = 0.0;
    let mut ahead = *ball;
    for _ in 0..3 {
        let (pos, vel) = world.ball_model.predict(ball.pos, ball.vel, ball.phase, t);
        ahead = BallState { pos, vel, ..*ball };
        let approach = pos - aim * (domain::intercept::KICKER_OFFSET + ball_skills::KICK_APPROACH);
        t = time_2d(robot.pos, robot.vel, approach, limits).min(horizon);
    }
    ahead
}

/// What a kick's aim is worked out from, besides the ball.
#[derive(Clone, Copy)]
struct Kicker<'a> {
    robot: &'a RobotState,
    plan: &'a RobotPlan,
    world: &'a World,
    limits: &'a MotionLimits,
    /// Last frame's `KickWay::turn`.
    previous_turn: Option<f64>,
    /// It took the ball from where it was last frame (`Memory::taking`).
    taking: bool,
}

fn kick_aim(kicker: &Kicker<'_>, ball: &BallState) -> Aim {
    let Kicker { robot, plan, world, .. } = *kicker;
    if plan.kick_speed <= 0.0 && plan.chip_speed <= 0.0 {
        // A kick with no speed is one waiting for its time: lined up behind the ball, going
        // round it (never through it: a touch would be the set piece's kick).
        let aim = (plan.kick_target - ball.pos)
            .try_normalize(1e-9)
            .unwrap_or(Vec2::new(1.0, 0.0));
        let behind = ball.pos - aim * (domain::intercept::KICKER_OFFSET + ball_skills::KICK_APPROACH);
        return Aim {
            avoid_ball: true,
            ..Aim::at(behind, aim.y.atan2(aim.x), plan.dribbler)
        };
    }
    if ball_skills::holding(robot, ball) && ball.z <= ball_skills::FLYING_HEIGHT {
        // The plan's kick unless a robot right by the ball stands in its way (`kick_way`
        // then turns it or pulls the ball off first): a ball swung round and kicked into
        // the robot it rests against stays where it is.
        let direction = (plan.kick_target - ball.pos).try_normalize(1e-9).unwrap_or(Vec2::x());
        let others: Vec<Vec2> = other_robots(robot, world).map(|o| o.pos).collect();
        // After a turned way the plan's comes back only with `HELD_WAY_MARGIN` to spare: on
        // the edge of `gets_away` the ball's jitter would switch between the two every frame.
        let turned = kicker.previous_turn.is_some_and(|turn| turn != 0.0);
        let margin = if turned { HELD_WAY_MARGIN } else { 0.0 };
        let way = if gets_away(ball.pos, direction, &others, margin) {
            KickWay {
                target: plan.kick_target,
                speed: plan.kick_speed.max(plan.chip_speed),
                touch: false,
                pull: None,
                turn: Some(0.0),
            }
        } else {
            kick_way(kicker, ball)
        };
        let aim = match way.pull {
            Some(away) => pull_aim(robot, ball, away),
            None => held_kick_aim(kicker, ball, &way),
        };
        // Still taking it: a ball that slips off mid-swing is taken again, not gone round.
        return Aim {
            taking: world.game.situation == Situation::Play,
            ..aim
        };
    }
    let ahead = ball_ahead(kicker, ball);
    let way = kick_way(kicker, &ahead);
    if let Some(away) = way.pull {
        return pull_aim(robot, &ahead, away);
    }
    // Only for the plan's own way: one turned round a robot by the ball is not swung into.
    if way.turn == Some(0.0) && takes_from_front(kicker, ball) {
        let step = dribble(robot, ball, Pose::new(ball.pos, robot.orientation), COLLECT_DISTANCE);
        return Aim {
            at_ball: true,
            taking: true,
            ..Aim::at(step.target, step.orientation, 1.0)
        };
    }
    let direction = (way.target - ahead.pos).try_normalize(1e-9).unwrap_or(Vec2::zeros());
    let kick_ball = KickBall {
        now: ball.pos,
        vel: if rolling(ball) { ball.vel } else { Vec2::zeros() },
        ahead: ahead.pos,
    };
    let step = kick(robot, kick_ball, way.target, way.speed);
    let ball = &BallState {
        pos: step.ball,
        ..ahead
    };
    // A touch pushes the ball just off its place: the robot goes no further than the contact
    // and a little, not through the ball toward what blocked the way.
    let pressed = -PRESSED_CONTACT;
    let target = if way.touch && step.kick > 0.0 {
        ball.pos + direction * pressed
    } else if step.kick > 0.0 {
        // Through the ball, but short of a robot standing right beyond it (down to a touch's
        // press): a target in its contact zone could not be reached, and the robot would
        // hover. (A moving one is left to the avoidance: shortening the drive for it only
        // makes our robot dither in its way.)
        let clear = |p: Vec2| {
            let mut standing = other_robots(robot, world).filter(|o| o.vel.norm() < PULL_BLOCKER_SPEED);
            standing.all(|o| (o.pos - p).norm() >= ROBOT_CONTACT + TOUCH_INSET)
        };
        let depth = |k: u32| {
            ball_skills::KICK_FOLLOW_THROUGH + (pressed - ball_skills::KICK_FOLLOW_THROUGH) * f64::from(k) / 8.0
        };
        let through = |k: u32| ball.pos + direction * depth(k);
        (0..8).map(through).find(|&p| clear(p)).unwrap_or(through(8))
    } else {
        step.target
    };
    Aim {
        kick: step.kick,
        avoid_ball: step.avoid_ball,
        // A chip goes over what is in the way: only the plan's own, not a turned touch.
        chip: plan.chip_speed > 0.0 && plan.kick_speed <= 0.0 && !way.touch,
        kick_turn: way.turn,
        ..Aim::at(target, step.orientation, plan.dribbler)
    }
}

/// A held ball is kicked once the robot faces the target within this (rad): it leaves along
/// the heading (0.05 rad is 0.2 m at 4 m).
const HELD_KICK_HEADING: f64 = 0.05;

/// A ball held on the dribbler is turned with, not gone round: the robot swings round the
/// ball (`Aim::pivot`, the dribbler on) until it faces the kick's way, then kicks. Going round to
/// get behind it let the ball go, and an opponent pressing at the ball took it while the robot
/// circled; turning on the spot swings the ball round the robot's centre, and the dribbler's
/// grip holds that only slowly.
fn held_kick_aim(kicker: &Kicker<'_>, ball: &BallState, way: &KickWay) -> Aim {
    let Kicker { robot, plan, world, .. } = *kicker;
    let heading = (way.target - ball.pos)
        .try_normalize(1e-9)
        .unwrap_or_else(|| domain::geometry::unit_from_angle(robot.orientation));
    let orientation = heading.y.atan2(heading.x);
    let ready = domain::geometry::wrap_angle(orientation - robot.orientation).abs() < HELD_KICK_HEADING;
    let kick = Aim {
        kick: if ready { way.speed } else { 0.0 },
        carrying: true,
        chip: plan.chip_speed > 0.0 && plan.kick_speed <= 0.0 && !way.touch,
        kick_turn: way.turn,
        ..Aim::at(robot.pos, orientation, 1.0)
    };
    match swing(robot, ball.pos, orientation, world) {
        Some(orientation) => Aim {
            orientation,
            pivot: Some(ball.pos),
            ..kick
        },
        // No room to swing either way: turn on the spot, slowly (`carrying`).
        None => kick,
    }
}

/// A swing round a held ball is clear when the robot's centre keeps this far (m) from every
/// other robot's along its arc, checked every `SWING_STEP` (rad).
const SWING_CLEARANCE: f64 = ROBOT_CONTACT + 0.02;
const SWING_STEP: f64 = 0.2;
/// A swing the long way round is commanded at most this far ahead (rad): a heading further
/// than half a turn would be read as the short way.
const SWING_LEAD: f64 = 2.5;

/// The heading to command for swinging round `center` to `orientation`: the short way if the
/// robot's centre keeps clear of the other robots, the areas it may not enter and the walls
/// along its arc, else the long way if that does, else none.
fn swing(robot: &RobotState, center: Vec2, orientation: f64, world: &World) -> Option<f64> {
    let short = domain::geometry::wrap_angle(orientation - robot.orientation);
    let arm = robot.pos - center;
    // The swing bypasses the trajectory's safeguards: its arc keeps to where the robot may
    // stand (out of the areas it may not enter, inside the walls) itself.
    let clear = |delta: f64| {
        let steps = (delta.abs() / SWING_STEP).ceil() as usize;
        (1..=steps).all(|k| {
            let at = center + domain::geometry::rotate(arm, delta * k as f64 / steps as f64);
            rules::may_stand(at, robot, world)
                && other_robots(robot, world).all(|o| (o.pos - at).norm() >= SWING_CLEARANCE)
        })
    };
    let long = short - std::f64::consts::TAU.copysign(short);
    if clear(short) {
        Some(orientation)
    } else if clear(long) {
        Some(robot.orientation + long.clamp(-SWING_LEAD, SWING_LEAD))
    } else {
        None
    }
}

/// A resting ball with the robot this far round it (rad) from behind, for the kick, is taken
/// on the dribbler from the robot's side and swung round (`held_kick_aim`) rather than gone
/// round; one the robot took last frame down to `FRONT_TAKE_KEPT`. Going round a ball from in front costs a second, and the ball is free
/// for the opponent all that time.
const FRONT_TAKE_BEARING: f64 = 100.0 * std::f64::consts::PI / 180.0;
const FRONT_TAKE_KEPT: f64 = 70.0 * std::f64::consts::PI / 180.0;

/// Whether the kick takes the ball from where the robot is (`FRONT_TAKE_BEARING`): in play
/// only (a set piece's kicker may touch the ball once), a ball on the ground and slow.
fn takes_from_front(kicker: &Kicker<'_>, ball: &BallState) -> bool {
    let Kicker { robot, plan, world, .. } = *kicker;
    if world.game.situation != Situation::Play || rolling(ball) || ball.z > ball_skills::FLYING_HEIGHT {
        return false;
    }
    let (Some(aim), Some(from_ball)) = (
        (plan.kick_target - ball.pos).try_normalize(1e-9),
        (robot.pos - ball.pos).try_normalize(1e-9),
    ) else {
        return false;
    };
    let bearing = (-from_ball.dot(&aim)).clamp(-1.0, 1.0).acos();
    bearing > FRONT_TAKE_BEARING || (kicker.taking && bearing > FRONT_TAKE_KEPT)
}

/// A kick as it is made: toward `target` at `speed`; `touch` when it is a touch toward open
/// space instead of the plan's kick; `pull` when no kick that sends the ball forward can be
/// made from where it lies: the direction (from the ball) to pull it off in first.
#[derive(Debug, Clone, Copy)]
struct KickWay {
    target: Vec2,
    speed: f64,
    touch: bool,
    pull: Option<Vec2>,
    /// How far the way is turned off the plan's direction (rad), for a way forward.
    turn: Option<f64>,
}

/// A pulled ball is carried this far (m) at a time: the robot backs off with it until a kick
/// that sends it forward is free.
const PULL_DISTANCE: f64 = 0.4;
/// The robot collects a ball to pull once it is within this (rad) of the pull side.
const PULL_SIDE: f64 = 0.3;
/// A pull's collecting point keeps this far (m) inside where trajectories may go.
const PULL_INSET: f64 = 0.01;
/// A ball is pulled only while the robots within this of it (m) move slower than this (m/s).
const PULL_BLOCKER_DISTANCE: f64 = 0.4;
const PULL_BLOCKER_SPEED: f64 = 0.2;

/// Pulling the ball off what blocks every forward kick: from the free side (`away`, from the
/// ball), facing it, the dribbler on; collected, it is carried back along `away`.
fn pull_aim(robot: &RobotState, ball: &BallState, away: Vec2) -> Aim {
    let facing = (-away).y.atan2(-away.x);
    let from = (robot.pos - ball.pos).try_normalize(1e-9).unwrap_or(away);
    let on_the_free_side = from.dot(&away) > PULL_SIDE.cos();
    if holding(robot, ball) || on_the_free_side {
        let step = dribble(
            robot,
            ball,
            Pose::new(ball.pos + away * PULL_DISTANCE, facing),
            COLLECT_DISTANCE,
        );
        return Aim {
            carrying: step.carrying,
            at_ball: true,
            ..Aim::at(step.target, step.orientation, 1.0)
        };
    }
    Aim {
        avoid_ball: true,
        ..Aim::at(ball.pos + away * ball_skills::COLLECT_STANDOFF, facing, 0.0)
    }
}

/// A kick's way is remembered for a kick target that moves less than this (m) a frame.
const KICK_WAY_RETARGET: f64 = 0.3;
/// Kick directions tried when the plan's is blocked: every `KICK_WAY_STEP` either way.
const KICK_WAY_STEP: f64 = std::f64::consts::PI / 12.0;
/// Within this of the plan's direction (rad) the kick keeps the plan's speed; further round,
/// it is a touch toward open space at `TOUCH_SPEED` (m/s), after which the ball is free.
const KICK_WAY_KEEPS_SPEED: f64 = std::f64::consts::PI / 6.0;
const TOUCH_SPEED: f64 = 1.5;
/// A touch presses the robot's front this far (m) into the ball: its centre then comes this
/// close to the ball's.
const TOUCH_PRESS: f64 = 0.03;
const PRESSED_CONTACT: f64 = domain::intercept::KICKER_OFFSET - TOUCH_PRESS;
/// A kick's way is blocked by a robot within this (m) of the ball along it.
const KICK_WAY_BALL_PATH: f64 = 0.12;
/// The contact point of a blocked kick's way round keeps this far (m) inside where
/// trajectories may go.
const TOUCH_INSET: f64 = 0.02;

/// Where to kick to, and how hard: the plan's kick, unless no robot can stand behind the ball
/// for it (a wall, the walls' corner, a defense area, our goal's walls for the goalkeeper,
/// another robot) or the ball or the drive through it would meet a robot right next to it;
/// then the nearest direction round the ball whose way is free: a kick turned a little, or
/// a touch toward open space. With no forward way (a ball resting against an opponent or at
/// our post), the ball is pulled off with the dribbler first. Waiting for the way to clear
/// would leave the ball where it is for as long as the opponent likes.
fn kick_way(kicker: &Kicker<'_>, ball_state: &BallState) -> KickWay {
    let Kicker { robot, plan, world, .. } = *kicker;
    let ball = ball_state.pos;
    let planned = KickWay {
        target: plan.kick_target,
        // A chip's speed where the plan asks for one (`Aim::chip` makes the kick a chip).
        speed: plan.kick_speed.max(plan.chip_speed),
        touch: false,
        pull: None,
        turn: None,
    };
    let Some(wanted) = (plan.kick_target - ball).try_normalize(1e-9) else {
        return planned;
    };
    let others: Vec<Vec2> = other_robots(robot, world).map(|o| o.pos).collect();
    // Where trajectories may go: inside the walls' margin, out of the areas it may not enter.
    let (low, high) = rules::allowed_region(world);
    let areas = rules::keep_out_boxes(robot, world, rules::DEFENSE_PATH_MARGIN, rules::GOAL_WALL_PATH_MARGIN);
    let within = |p: Vec2, (a, b): (Vec2, Vec2)| p.x > a.x && p.x < b.x && p.y > a.y && p.y < b.y;
    let out_of_areas = |p: Vec2| !areas.iter().any(|&area| within(p, area));
    let reachable = |p: Vec2, inset: f64, clearance: f64| {
        let inset = Vec2::new(inset, inset);
        within(p, (low + inset, high - inset)) && out_of_areas(p) && others.iter().all(|o| (o - p).norm() >= clearance)
    };
    // The robot's centre at the contact (`clearance` from other robots: a kick's, or a pull's
    // as near as the command's safeguard lets a pull come), and as far as a touch presses on: the walls' margin may take the press (a
    // ball by a wall is reached through it), an area or a goal wall not; the approach point
    // keeps the trajectories' clearance.
    let approach_free = |direction: Vec2, inset: f64, clearance: f64| {
        let contact = ball - direction * domain::intercept::KICKER_OFFSET;
        reachable(contact, inset, clearance)
            && out_of_areas(ball - direction * PRESSED_CONTACT)
            && reachable(contact - direction * ball_skills::KICK_APPROACH, 0.0, ROBOT_CLEARANCE)
    };
    // ... and a kick's ball gets past the robots next to it (a ball resting against one is
    // not kicked into it).
    let ball_gets_away = |direction: Vec2| gets_away(ball, direction, &others, 0.0);
    // A touch's press stops short of the robots' contact.
    let press_clear = |direction: Vec2| {
        let pressed = ball - direction * PRESSED_CONTACT;
        others
            .iter()
            .all(|o| (o - pressed).norm() >= ROBOT_CONTACT + TOUCH_INSET)
    };
    let kick_free = |direction: Vec2, inset: f64| {
        approach_free(direction, inset, ROBOT_CLEARANCE) && press_clear(direction) && ball_gets_away(direction)
    };
    let turns = (1..=12)
        .flat_map(|k| [k as f64, -(k as f64)])
        .map(|k| k * KICK_WAY_STEP);
    // With room to spare first; in a corner, wherever it fits at all.
    let mut tries = [TOUCH_INSET, 0.0]
        .into_iter()
        .flat_map(|inset| std::iter::once(0.0).chain(turns.clone()).map(move |turn| (inset, turn)));
    let first = tries.find(|&(inset, turn)| kick_free(domain::geometry::rotate(wanted, turn), inset));
    // Last frame's way while it stays free and is of the kind of the nearest free way (a
    // turned kick, or a touch, forward): the free way nearest the plan's changes with every
    // step of the robots by the ball, and a kicker chasing its heading spun round and round
    // two metres from the ball. The plan's own way, once free, is always taken.
    let kind = |turn: f64| match turn.abs() {
        0.0 => 0,
        t if t <= KICK_WAY_KEEPS_SPEED => 1,
        t if t <= std::f64::consts::FRAC_PI_2 => 2,
        _ => 3,
    };
    let kept = |turn: f64| {
        first.is_some_and(|(_, nearest)| kind(turn) == kind(nearest) && kind(turn) < 3)
            && [TOUCH_INSET, 0.0]
                .into_iter()
                .any(|inset| kick_free(domain::geometry::rotate(wanted, turn), inset))
    };
    let free = kicker
        .previous_turn
        .filter(|&turn| kept(turn))
        .map(|turn| (0.0, turn))
        .or(first);
    // A way's target lies as far off as the plan's: the kick of a rolling ball lines up with
    // the ball where it is now, and a target a metre from where the ball is met pointed the
    // robot anywhere while the ball was still far from there.
    let reach = (plan.kick_target - ball).norm().max(1.0);
    let touch = |turn: f64| KickWay {
        target: ball + domain::geometry::rotate(wanted, turn) * reach,
        speed: TOUCH_SPEED,
        touch: true,
        pull: None,
        turn: Some(turn),
    };
    match free {
        Some((_, 0.0)) => KickWay {
            turn: Some(0.0),
            ..planned
        },
        Some((_, turn)) if turn.abs() <= KICK_WAY_KEEPS_SPEED => KickWay {
            target: ball + domain::geometry::rotate(wanted, turn) * reach,
            turn: Some(turn),
            ..planned
        },
        Some((_, turn)) if turn.abs() <= std::f64::consts::FRAC_PI_2 => touch(turn),
        // Every forward way is blocked: pull the ball off toward the side nearest the wanted
        // direction where the robot fits in front of it (a kick's approach the other way), if
        // it rests against what blocks it (a rolling ball gets away by itself and the way
        // changes as it rolls; next to a moving robot the ball is contested, and pulling it
        // from under that robot's nose only makes the two collide).
        _ => {
            let near_ball_still = other_robots(robot, world)
                .filter(|o| (o.pos - ball).norm() < PULL_BLOCKER_DISTANCE)
                .all(|o| o.vel.norm() < PULL_BLOCKER_SPEED);
            let resting = ball_state.vel.norm() < ball_skills::MOVING_BALL_SPEED && near_ball_still;
            let pull = std::iter::once(0.0)
                .chain(turns)
                .filter(|_| resting)
                .map(|turn| domain::geometry::rotate(wanted, turn))
                .find(|&away| approach_free(-away, PULL_INSET, REACTIVE_FLOOR));
            match free {
                Some((_, turn)) if pull.is_none() => touch(turn),
                _ => KickWay { pull, ..planned },
            }
        }
    }
}

/// Whether a ball kicked from `ball` along `direction` gets past the robots at `others`
/// (none within `KICK_WAY_BALL_PATH` of it along the way), with `margin` (m) to spare.
fn gets_away(ball: Vec2, direction: Vec2, others: &[Vec2], margin: f64) -> bool {
    others.iter().all(|&o| {
        let along = (o - ball).dot(&direction);
        along <= 0.0
            || (o - ball - direction * along.min(KICK_WAY_BALL_PATH)).norm()
                >= ROBOT_RADIUS + BALL_RADIUS + TOUCH_INSET + margin
    })
}

/// A held ball's kick goes back to the plan's way after a turned one with this much room (m).
const HELD_WAY_MARGIN: f64 = 0.02;

/// A robot this near its target (m), not at the ball (a defender, a marker, a supporter or a
/// receiver waiting on its spot), holds its ground against opponents.
const HOLD_GROUND: f64 = 0.3;

/// The command of one robot, and the detour it chose (to try first next frame).
fn drive(robot: &RobotState, aim: &Aim, frame: &Frame<'_>, state: &MotionState) -> (RobotCommand, Option<Detour>) {
    let (world, rules, config, dt) = (frame.world, &frame.rules, frame.config, frame.dt);
    if let Some(center) = aim.pivot {
        return (pivot(robot, center, aim, &frame.limits(), dt + frame.robot_lag), None);
    }
    let limits = if aim.carrying {
        carry_limits(&frame.limits())
    } else {
        frame.limits()
    };
    let target = if (aim.kick > 0.0 || aim.at_ball) && rules.keep_off_ball.is_none() {
        rules::through_ball_target(aim.target, robot, world)
    } else {
        rules::way_out(legal_target(aim.target, robot, world, rules), robot, world, rules)
    };
    let caution = Caution {
        avoid_ball: aim.avoid_ball,
        hold_ground: aim.meeting.is_none()
            && aim.kick <= 0.0
            && !aim.at_ball
            && !aim.carrying
            && (target - robot.pos).norm() < HOLD_GROUND,
    };
    let mut obstacles = obstacles(robot, world, rules, caution);
    obstacles.relax(robot.pos, target, ROBOT_CONTACT + 0.005);
    let scope = state.scope(robot.id, target, config.whole_searches_per_frame);
    let choice = choose(&Request {
        pos: robot.pos,
        vel: robot.vel,
        target,
        limits: &limits,
        obstacles: &obstacles,
        dt,
        lead: dt + VELOCITY_LEAD,
        previous: state.detour(robot.id),
        scope,
        seed: state.robot_seed(robot.id),
    });
    let velocity = if choice.waypoint.is_none() && (target - robot.pos).norm() < SETTLE_DISTANCE {
        (target - robot.pos) * config.position_gain
    } else {
        choice.velocity + choice.acceleration * frame.robot_lag
    };
    let velocity = match aim.give_way {
        Some(GiveWay { direction, speed }) => velocity - direction * velocity.dot(&direction) + direction * speed,
        None => velocity,
    };
    // The last safeguard: no imminent collision course with a robot (or into the ball's zone).
    // A pull collects the ball from next to the robot it rests against: closer than usual.
    let floor = if aim.at_ball {
        ROBOT_CONTACT + 0.005
    } else {
        REACTIVE_FLOOR
    };
    let velocity = avoidance::keep_clear(robot.pos, velocity, &obstacles.discs, floor);
    // ... and none into an area it may not enter (its hull, with a centimetre to spare).
    let areas = rules::keep_out_boxes(robot, world, ROBOT_RADIUS + 0.01, ROBOT_RADIUS);
    let velocity = avoidance::keep_out(robot.pos, velocity, &areas, limits.max_accel, dt);
    let velocity = if velocity.norm() > limits.max_speed {
        velocity.normalize() * limits.max_speed
    } else {
        velocity
    };
    let angular = turn(robot, aim.orientation, &limits, dt);
    // The command is in the robot's frame while the robot turns: convert it with the heading
    // the robot has halfway through the period in which the command acts (`robot` is as
    // predicted to the start of that period).
    let heading = robot.orientation + angular * (dt / 2.0);
    let (sin, cos) = heading.sin_cos();
    let command = RobotCommand {
        id: robot.id,
        forward: velocity.x * cos + velocity.y * sin,
        left: -velocity.x * sin + velocity.y * cos,
        angular,
        kick_speed: if aim.chip { 0.0 } else { aim.kick },
        chip_speed: if aim.chip { aim.kick } else { 0.0 },
        dribbler: aim.dribbler,
    };
    let detour = choice
        .waypoint
        .filter(|_| choice.switch_time > dt)
        .map(|waypoint| Detour {
            robot: robot.id,
            waypoint,
            switch: choice.switch_time,
            searched_for: match (scope, state.searched(robot.id)) {
                (Scope::Local | Scope::Jammed, Some((searched_for, _))) => searched_for,
                _ => target,
            },
            free: choice.free,
            since_whole: match (scope, state.searched(robot.id)) {
                (Scope::Local | Scope::Jammed, Some((_, since))) => since.saturating_add(1),
                _ => 0,
            },
        });
    (command, detour)
}

/// A robot swinging round a held ball turns at most this fast (rad/s) and accelerates its
/// turn at most this hard (rad/s^2): the ball stays put as long as the wheels follow the turn,
/// and a robot that lags its turn drags the ball sideways.
const PIVOT_ANGULAR_SPEED: f64 = 6.0;
const PIVOT_ANGULAR_ACCEL: f64 = 20.0;
/// It closes a gap to the ball at this rate (1/s).
const PIVOT_PRESS_GAIN: f64 = 5.0;

/// The command that turns the robot to `aim.orientation` about `center` (a point ahead of
/// it): in the robot's frame the centre stays where it is, so the sideways speed is the turn
/// rate times its distance ahead, whatever the heading. The turn is commanded `lead` (s) ahead
/// (the control period and the robot's lag), so that the robot ramps its turn at the limit.
fn pivot(robot: &RobotState, center: Vec2, aim: &Aim, limits: &MotionLimits, lead: f64) -> RobotCommand {
    let limits = MotionLimits {
        max_angular_speed: limits.max_angular_speed.min(PIVOT_ANGULAR_SPEED),
        max_angular_accel: limits.max_angular_accel.min(PIVOT_ANGULAR_ACCEL),
        ..*limits
    };
    let angular = turn(robot, aim.orientation, &limits, lead);
    let ahead = domain::geometry::rotate(center - robot.pos, -robot.orientation)
        .x
        .max(0.0);
    RobotCommand {
        id: robot.id,
        // Pressing the front onto the ball as it swings: `holding` counts a ball a little
        // off the front, and a swing round a ball not touched yet leaves it behind.
        forward: (ahead - COLLECT_DISTANCE) * PIVOT_PRESS_GAIN,
        left: -angular * ahead,
        angular,
        kick_speed: if aim.chip { 0.0 } else { aim.kick },
        chip_speed: if aim.chip { aim.kick } else { 0.0 },
        dribbler: aim.dribbler,
    }
}

/// The angular velocity to command: CalcMotion's rotation, re-planned every frame, but no
/// faster toward the target than `TURN_GAIN` times the error. A bang-bang profile re-planned
/// every frame is a relay, and a relay with any delay it does not know of (the latency
/// misjudged by a frame) overshoots and swings for ever; the proportional end settles.
fn turn(robot: &RobotState, orientation: f64, limits: &MotionLimits, dt: f64) -> f64 {
    let rotation = calc_rotation(robot.orientation, robot.angular_vel, orientation, limits);
    let planned = rotation.velocity_at(dt);
    let error = rotation.end_position() - robot.orientation;
    let towards = planned * error > 0.0;
    let angular = if towards {
        planned.signum() * planned.abs().min(TURN_GAIN * error.abs())
    } else {
        planned
    };
    angular.clamp(-limits.max_angular_speed, limits.max_angular_speed)
}

#[cfg(test)]
mod tests;
