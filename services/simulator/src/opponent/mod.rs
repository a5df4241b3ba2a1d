//! The scripted opponent: a team inside the simulator that commands its own robots directly.
//! It defends with the four tactics the stack's tactic detection looks for (goalkeeper, primary
//! defense, mark, wall), attacks with one robot that goes to the ball and shoots at the other
//! goal, and obeys the referee. Each robot's true tactic is exposed, so tests can grade the
//! stack's tactic detection.
//!
//! Ball placement, penalties and leaving the field for a yellow card are in `restarts`.
//!
//! All decisions are made in the team's own frame (own goal at -x, attacking +x) and mirrored
//! back to the field, so the same code plays either half.

use crate::physics::{robot_front_touch_distance, ActuatorCommand, MotionRequest, PhysicsParams, Robot};
use crate::referee::color;
use domain::game::RefereeCommand;
use domain::geometry::{closest_point_on_segment, cross, wrap_angle};
use domain::rules::{STOP_BALL_DISTANCE, STOP_MAX_SPEED};
use domain::{Field, Vec2, ROBOT};
use stack_config::{Personality, TeamColor};
use std::collections::BTreeMap;
use std::f64::consts::PI;

mod attack;
mod restarts;
use attack::{Play, Shape, CHIP_ANGLE};
use restarts::PLACER_DRIBBLER_RPM;

/// The behaviour a scripted robot runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tactic {
    /// Stays in its defense area on the line from the ball to its goal.
    Goalkeeper,
    /// Stays on the perimeter of its defense area, covering the ball-goal line.
    PrimaryDefense,
    /// Follows the rival robot with this id, goal- and ball-side of it.
    Mark(u32),
    /// Stands at the free-kick distance on the line from the ball to its goal.
    Wall,
    /// Goes to the ball and shoots at the rival goal.
    Attacker,
    /// Brings the ball to the referee's spot for its team's free kick.
    Placer,
    /// Offers itself for a pass while its team has the ball, and receives it.
    Support,
    /// Off the field while a yellow card runs.
    Off,
}

impl Tactic {
    /// Goalkeeper and primary defense follow the ball; mark and wall follow robots.
    pub fn follows_ball(self) -> bool {
        matches!(self, Tactic::Goalkeeper | Tactic::PrimaryDefense)
    }
}

/// Distances the tactics keep (m).
const GOALKEEPER_DEPTH: f64 = 0.35;
const DEFENSE_MARGIN: f64 = 0.15;
const MARK_DISTANCE: f64 = 0.35;
const WALL_DISTANCE: f64 = 0.65;
/// STOP and rival set pieces: the rules' distance between the ball and the robot's hull, and
/// some margin.
const BALL_KEEP_OFF: f64 = STOP_BALL_DISTANCE + ROBOT.radius + 0.08;
/// A robot that must keep off the ball approaches that distance at most this fast per metre
/// still to go (1/s).
const KEEP_OFF_APPROACH_GAIN: f64 = 4.0;
/// The STOP speed limit with a margin for the controller's overshoot.
const STOP_SPEED: f64 = STOP_MAX_SPEED - 0.2;
/// The controller brakes at this deceleration, below the robots' limit to absorb latency.
const PLANNED_DECEL: f64 = 2.5;
const MAX_SPEED: f64 = 3.0;
const MAX_TURN_RATE: f64 = 8.0;
const SHOT_SPEED: f64 = 6.0;
/// Beyond this distance from the goal the attacker only pushes the ball forward.
const SHOT_RANGE: f64 = 4.5;
const PUSH_SPEED: f64 = 2.5;
const CLEAR_SPEED: f64 = 4.0;
/// The attacker lines up this far behind the ball before it drives through it (m), further
/// at its own set pieces.
const STAGING_MARGIN: f64 = 0.08;
const SET_PIECE_STAGING_MARGIN: f64 = 0.16;
/// Robots keeping off a moving ball keep off where it will be this much later (s).
const KEEP_OFF_LOOKAHEAD_S: f64 = 0.4;
/// Within this of another robot (m, centres) a robot closes on it at most `AVOID_GAIN` per
/// metre of gap between their hulls (1/s), and never faster than `AVOID_MAX_CLOSING` (m/s):
/// crashes are fouls above 1.5 m/s.
const AVOID_RANGE: f64 = 0.6;
const AVOID_GAIN: f64 = 3.0;
const AVOID_MAX_CLOSING: f64 = 0.8;
/// The scripted team decides this often (s), like a real team's 100 Hz loop.
pub const DECISION_PERIOD: f64 = 0.01;

/// What the game asks of the scripted team, from its own point of view.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Halt,
    Stop {
        rival_free_kick_next: bool,
    },
    KickoffFormation {
        own_kickoff: bool,
    },
    OwnSetPiece,
    RivalSetPiece,
    /// The team places the ball at the spot (team frame) ...
    OwnPlacement {
        spot: Vec2,
    },
    /// ... or keeps off the rivals' ball and its way to the spot.
    RivalPlacement {
        spot: Vec2,
    },
    /// A penalty being prepared (`taking`: under way) for the team (`own`) or the rivals.
    Penalty {
        own: bool,
        taking: bool,
    },
    Play,
}

/// The referee's state as the scripted team needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefereeView {
    pub command: RefereeCommand,
    pub previous_command: RefereeCommand,
    pub next_command: Option<RefereeCommand>,
    /// A kickoff or free kick has been given but not taken yet.
    pub set_piece_pending: bool,
    /// A penalty is under way (after its NORMAL_START, until it ends).
    pub penalty_running: bool,
    /// Where the ball must be placed (m, field frame), while it is.
    pub designated_position: Option<Vec2>,
    /// Robots the team may have on the field (fewer while a yellow card runs).
    pub max_allowed_bots: u32,
}

/// The state of the world the scripted team sees (the truth: it needs no vision).
#[derive(Debug, Clone, Copy)]
pub struct OpponentInputs<'a> {
    pub ball_pos: Vec2,
    pub ball_vel: Vec2,
    pub robots: &'a [Robot],
    /// The robot holding the ball in its dribbler, if one does.
    pub ball_holder: Option<(TeamColor, u32)>,
    /// The robot that touched the ball last.
    pub last_touch: Option<(TeamColor, u32)>,
    pub referee: RefereeView,
}

/// A robot's goal for this decision, in the team frame.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Intent {
    target: Vec2,
    orientation: f64,
    kick_speed: f64,
    /// Dribbler on (placing, receiving, dribbling).
    dribble: bool,
    /// The kick is a chip.
    chip: bool,
}

impl Intent {
    /// Stand at `target` facing `ball`, nothing more.
    fn watching(target: Vec2, ball: Vec2) -> Intent {
        Intent {
            target,
            orientation: angle_of(ball - target),
            kick_speed: 0.0,
            dribble: false,
            chip: false,
        }
    }
}

/// A robot in the team frame.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Body {
    id: u32,
    pos: Vec2,
    orientation: f64,
    vel: Vec2,
}

#[derive(Debug, Clone)]
pub struct ScriptedOpponent {
    team: TeamColor,
    /// -1 when the team's own goal is at +x: multiplies x into and out of the team frame.
    flip: f64,
    field: Field,
    touch_distance: f64,
    tactics: Vec<(u32, Tactic)>,
    /// Marker id -> marked rival id, kept while still sensible so markers do not swap.
    marks: BTreeMap<u32, u32>,
    /// The robots' command latency (s): every robot is seen where it will be when the command
    /// acts (at its velocity), so that the proportional control does not swing.
    latency: f64,
    personality: Personality,
    /// The robot that attacked at the last decision (kept unless another is clearly nearer).
    attacker_id: Option<u32>,
    /// Where the attacker took the ball in its dribbler (the rules limit dribbling to 1 m).
    dribble_from: Option<Vec2>,
    /// The receiver of the pass the attacker lines up for, and the post it shoots at (+1: +y).
    pass_to: Option<u32>,
    aim_side: f64,
    /// The team has the ball (its robot is the nearest to it).
    attacking: bool,
    /// How far behind the ball the attacker lines up before it kicks (m): further at its own
    /// set piece, where brushing the ball before the kick would make the kick a second touch.
    staging_margin: f64,
    /// The mode of the last decision.
    last_mode: Option<Mode>,
    /// The robot that took our last set piece, kept off the ball until another robot touches
    /// it (a second touch would be the rules' double touch).
    barred: Option<u32>,
}

impl ScriptedOpponent {
    pub fn new(team: TeamColor, own_goal_positive_x: bool, field: Field, params: &PhysicsParams) -> Self {
        ScriptedOpponent {
            team,
            flip: if own_goal_positive_x { -1.0 } else { 1.0 },
            field,
            touch_distance: robot_front_touch_distance(params),
            tactics: Vec::new(),
            marks: BTreeMap::new(),
            personality: Personality::Balanced,
            attacker_id: None,
            dribble_from: None,
            pass_to: None,
            aim_side: 1.0,
            attacking: false,
            staging_margin: STAGING_MARGIN,
            last_mode: None,
            barred: None,
            latency: params.robot.command_latency_us as f64 * 1e-6,
        }
    }

    pub fn team(&self) -> TeamColor {
        self.team
    }

    /// The team defending the way `personality` says.
    pub fn with_personality(mut self, personality: Personality) -> Self {
        self.personality = personality;
        self
    }

    /// The team defends the goal at positive x (the teams change sides at halftime).
    pub fn set_own_goal_positive_x(&mut self, own_goal_positive_x: bool) {
        self.flip = if own_goal_positive_x { -1.0 } else { 1.0 };
    }

    /// The tactic each scripted robot ran at the last decision, by robot id.
    pub fn tactics(&self) -> Vec<(u32, Tactic)> {
        self.tactics.clone()
    }

    /// Decides one command per present robot of the team.
    pub fn decide(&mut self, inputs: &OpponentInputs) -> Vec<(u32, ActuatorCommand)> {
        let mode = self.mode(&inputs.referee);
        let ball = self.to_team(inputs.ball_pos);
        let ball_vel = self.to_team(inputs.ball_vel);
        let mut own: Vec<Body> = inputs
            .robots
            .iter()
            .filter(|r| r.present && r.team == self.team)
            .map(|r| self.body(r))
            .collect();
        let rivals: Vec<Body> = inputs
            .robots
            .iter()
            .filter(|r| r.present && r.team != self.team)
            .map(|r| self.body(r))
            .collect();
        if mode == Mode::Halt {
            // Keep the roles, brake to a standstill.
            return own.iter().map(|r| (r.id, ActuatorCommand::stop())).collect();
        }
        self.follow_kicker(mode, inputs.last_touch);
        self.staging_margin = if mode == Mode::OwnSetPiece {
            SET_PIECE_STAGING_MARGIN
        } else {
            STAGING_MARGIN
        };
        self.attacking = Self::has_ball(&own, &rivals, ball);
        // While a yellow card runs, the highest ids leave the field.
        let allowed = (inputs.referee.max_allowed_bots as usize).max(1);
        let off: Vec<Body> = if own.len() > allowed {
            own.split_off(allowed)
        } else {
            Vec::new()
        };
        if let Some(barred) = self.barred {
            // The set piece's kicker plays on as a supporter that receives nothing: the next
            // robot attacks.
            if let Some(i) = own.iter().position(|r| r.id == barred) {
                let kicker = own.remove(i);
                own.push(kicker);
            }
        }
        self.assign_tactics(mode, &own, &rivals, ball);
        self.tactics.extend(off.iter().map(|r| (r.id, Tactic::Off)));
        let everyone: Vec<Body> = own.iter().chain(&off).chain(rivals.iter()).copied().collect();
        let team = self.team;
        let holding = |id: u32| inputs.ball_holder == Some((team, id));
        let mut commands = Vec::new();
        let mut wall_index = 0;
        let mut defense_index = 0;
        for robot in &own {
            let tactic = self.tactic_of(robot.id);
            let mut intent = match tactic {
                Tactic::Goalkeeper => self.goalkeeper(robot, ball, ball_vel, mode),
                Tactic::PrimaryDefense => {
                    defense_index += 1;
                    self.primary_defense(ball, defense_index - 1)
                }
                Tactic::Mark(target) => {
                    let marked = rivals.iter().find(|r| r.id == target).map_or(ball, |r| r.pos);
                    self.mark(marked, ball)
                }
                Tactic::Wall => {
                    wall_index += 1;
                    self.wall(ball, wall_index - 1)
                }
                Tactic::Attacker => {
                    // The penalty taker shoots as in play once the penalty is under way.
                    let playing = match mode {
                        Mode::Penalty {
                            own: true,
                            taking: true,
                        } => Mode::Play,
                        other => other,
                    };
                    let play = Play {
                        robot,
                        ball,
                        ball_vel,
                        own: &own,
                        rivals: &rivals,
                        holding: holding(robot.id),
                    };
                    match playing {
                        Mode::Play | Mode::OwnSetPiece => self.attack(&play),
                        other => self.attacker(robot, ball, other, &rivals),
                    }
                }
                Tactic::Support if self.barred == Some(robot.id) => self.support(robot, ball, Vec2::zeros(), &rivals),
                Tactic::Support => self.support(robot, ball, ball_vel, &rivals),
                Tactic::Placer => match mode {
                    Mode::OwnPlacement { spot } => self.placer(robot, ball, spot, holding(robot.id)),
                    _ => self.attacker(robot, ball, mode, &rivals),
                },
                Tactic::Off => continue,
            };
            let speed_limit = match (tactic, mode) {
                (Tactic::Placer, _) => self.placer_speed(robot, ball, holding(robot.id)),
                (_, Mode::Play | Mode::OwnSetPiece | Mode::RivalSetPiece) => MAX_SPEED,
                (Tactic::Attacker | Tactic::Goalkeeper, Mode::Penalty { taking: true, .. }) => MAX_SPEED,
                _ => STOP_SPEED,
            };
            // A rolling ball is kept off where it is about to be.
            let ball_ahead = ball + ball_vel * KEEP_OFF_LOOKAHEAD_S;
            if tactic != Tactic::Placer {
                self.apply_rules(&mut intent, tactic, mode, ball_ahead);
            }
            let keep_off = match mode {
                _ if Self::must_keep_off_ball(tactic, mode) => Some(match mode {
                    Mode::RivalPlacement { spot } => {
                        (closest_point_on_segment(robot.pos, ball_ahead, spot), BALL_KEEP_OFF)
                    }
                    _ => (ball_ahead, BALL_KEEP_OFF),
                }),
                // Our kicker walks round the ball to its place behind it, not through it.
                Mode::KickoffFormation { own_kickoff: true }
                | Mode::Penalty {
                    own: true,
                    taking: false,
                } => Some((ball, self.touch_distance + SET_PIECE_STAGING_MARGIN)),
                _ => None,
            };
            let carrying = matches!(tactic, Tactic::Placer | Tactic::Attacker) && holding(robot.id) && intent.dribble;
            let command = if carrying {
                self.carry(robot, &intent)
            } else {
                self.drive(robot, &intent, speed_limit, &everyone, keep_off)
            };
            commands.push((robot.id, command));
        }
        for (k, robot) in off.iter().enumerate() {
            let intent = self.leave_field(k);
            commands.push((robot.id, self.drive(robot, &intent, STOP_SPEED, &everyone, None)));
        }
        commands.sort_by_key(|(id, _)| *id);
        commands
    }

    /// Remembers the kicker of our set piece until another robot touches the ball or play
    /// stops.
    fn follow_kicker(&mut self, mode: Mode, last_touch: Option<(TeamColor, u32)>) {
        let taken = self.last_mode == Some(Mode::OwnSetPiece) && mode == Mode::Play;
        match last_touch {
            Some((team, id)) if taken && team == self.team => self.barred = Some(id),
            Some(touch) if self.barred.is_some_and(|b| touch != (self.team, b)) => self.barred = None,
            _ => {}
        }
        if mode != Mode::Play {
            self.barred = None;
        }
        self.last_mode = Some(mode);
    }

    fn mode(&self, referee: &RefereeView) -> Mode {
        let own = color(self.team);
        match referee.command {
            RefereeCommand::Halt => Mode::Halt,
            RefereeCommand::PrepareKickoff(c) => Mode::KickoffFormation { own_kickoff: c == own },
            RefereeCommand::PreparePenalty(c) => Mode::Penalty {
                own: c == own,
                taking: false,
            },
            RefereeCommand::NormalStart if referee.penalty_running => match referee.previous_command {
                RefereeCommand::PreparePenalty(c) => Mode::Penalty {
                    own: c == own,
                    taking: true,
                },
                _ => Mode::Play,
            },
            RefereeCommand::BallPlacement(c) => match referee.designated_position {
                Some(spot) if c == own => Mode::OwnPlacement {
                    spot: self.to_team(spot),
                },
                Some(spot) => Mode::RivalPlacement {
                    spot: self.to_team(spot),
                },
                None => Mode::Stop {
                    rival_free_kick_next: false,
                },
            },
            RefereeCommand::NormalStart if referee.set_piece_pending => match referee.previous_command {
                RefereeCommand::PrepareKickoff(c) if c == own => Mode::OwnSetPiece,
                RefereeCommand::PrepareKickoff(_) => Mode::KickoffFormation { own_kickoff: false },
                _ => Mode::Play,
            },
            RefereeCommand::DirectFree(c) | RefereeCommand::IndirectFree(c) if referee.set_piece_pending => {
                if c == own {
                    Mode::OwnSetPiece
                } else {
                    Mode::RivalSetPiece
                }
            }
            RefereeCommand::NormalStart
            | RefereeCommand::ForceStart
            | RefereeCommand::DirectFree(_)
            | RefereeCommand::IndirectFree(_) => Mode::Play,
            _ => Mode::Stop {
                rival_free_kick_next: matches!(
                    referee.next_command,
                    Some(RefereeCommand::DirectFree(c)) | Some(RefereeCommand::IndirectFree(c)) if c != own
                ),
            },
        }
    }

    fn tactic_of(&self, id: u32) -> Tactic {
        self.tactics
            .iter()
            .find(|(r, _)| *r == id)
            .map_or(Tactic::PrimaryDefense, |(_, t)| *t)
    }

    /// Robot 0 keeps the goal (the referee names it); of the field robots the one nearest the
    /// ball attacks (or forms the wall at a rival free kick, or places the ball), the first
    /// by id defend the area, and the rest mark rival robots, in the numbers the personality
    /// gives. With the ball, the markers offer themselves for passes instead.
    fn assign_tactics(&mut self, mode: Mode, own: &[Body], rivals: &[Body], ball: Vec2) {
        let wall_time = matches!(
            mode,
            Mode::RivalSetPiece
                | Mode::Stop {
                    rival_free_kick_next: true
                }
        );
        let shape = Shape::of(self.personality, wall_time);
        let mut tactics = Vec::new();
        let mut field: Vec<&Body> = Vec::new();
        for robot in own {
            if robot.id == 0 {
                tactics.push((0, Tactic::Goalkeeper));
            } else {
                field.push(robot);
            }
        }
        let attacker = self.choose_attacker(&field, ball);
        field.retain(|r| Some(r.id) != attacker);
        if let Some(id) = attacker {
            let tactic = match mode {
                _ if wall_time => Tactic::Wall,
                Mode::OwnPlacement { .. } => Tactic::Placer,
                _ => Tactic::Attacker,
            };
            tactics.push((id, tactic));
        }
        let mut markers = Vec::new();
        let mut walls = usize::from(attacker.is_some() && wall_time);
        let mut defenders = 0;
        let presser = shape.presser.then(|| {
            rivals
                .iter()
                .filter(|r| r.id != 0)
                .min_by(|a, b| (a.pos - ball).norm().total_cmp(&(b.pos - ball).norm()))
                .map(|r| r.id)
        });
        let mut presser = presser.flatten();
        let attacking = self.attacking && matches!(mode, Mode::Play | Mode::OwnSetPiece);
        for robot in field {
            if defenders < shape.defenders {
                defenders += 1;
                tactics.push((robot.id, Tactic::PrimaryDefense));
            } else if walls < shape.walls {
                walls += 1;
                tactics.push((robot.id, Tactic::Wall));
            } else if let Some(target) = presser.take() {
                tactics.push((robot.id, Tactic::Mark(target)));
            } else if !shape.marks {
                tactics.push((robot.id, Tactic::PrimaryDefense));
            } else if attacking {
                tactics.push((robot.id, Tactic::Support));
            } else {
                markers.push(robot.id);
            }
        }
        // Rivals worth marking: not their goalkeeper, not the free-kick taker (the wall covers
        // it), the most dangerous (nearest to our goal) first.
        let own_goal = Vec2::new(-self.field.half_length(), 0.0);
        let kicker = wall_time
            .then(|| {
                rivals
                    .iter()
                    .min_by(|a, b| (a.pos - ball).norm().total_cmp(&(b.pos - ball).norm()))
            })
            .flatten()
            .map(|r| r.id);
        let pressed = tactics.iter().find_map(|(_, t)| match t {
            Tactic::Mark(target) => Some(*target),
            _ => None,
        });
        let mut threats: Vec<&Body> = rivals
            .iter()
            .filter(|r| r.id != 0 && Some(r.id) != kicker && Some(r.id) != pressed)
            .collect();
        threats.sort_by(|a, b| (a.pos - own_goal).norm().total_cmp(&(b.pos - own_goal).norm()));
        threats.truncate(markers.len());
        let threat_ids: Vec<u32> = threats.iter().map(|r| r.id).collect();
        // Keep earlier pairings that still make sense, then give the free markers the nearest
        // free threats.
        self.marks
            .retain(|marker, target| markers.contains(marker) && threat_ids.contains(target));
        for &marker in &markers {
            if self.marks.contains_key(&marker) {
                continue;
            }
            let Some(marker_pos) = own.iter().find(|r| r.id == marker).map(|r| r.pos) else {
                continue;
            };
            let free = threats
                .iter()
                .filter(|t| !self.marks.values().any(|&v| v == t.id))
                .min_by(|a, b| (a.pos - marker_pos).norm().total_cmp(&(b.pos - marker_pos).norm()));
            if let Some(target) = free {
                self.marks.insert(marker, target.id);
            }
        }
        for marker in markers {
            let tactic = match self.marks.get(&marker) {
                Some(&target) => Tactic::Mark(target),
                None if wall_time => Tactic::Wall,
                None => Tactic::PrimaryDefense,
            };
            tactics.push((marker, tactic));
        }
        tactics.sort_by_key(|(id, _)| *id);
        self.tactics = tactics;
    }

    fn goalkeeper(&self, robot: &Body, ball: Vec2, ball_vel: Vec2, mode: Mode) -> Intent {
        let goal = Vec2::new(-self.field.half_length(), 0.0);
        let facing = angle_of(ball - robot.pos);
        let in_play = matches!(mode, Mode::Play | Mode::OwnSetPiece);
        // A slow ball in our defense area: clear it away from the goal.
        if in_play && self.in_own_defense_area(ball, 0.0) && ball_vel.norm() < 1.0 {
            let away = unit_or(ball - goal, Vec2::x());
            return self.approach_and_kick(robot, ball, ball + away * 3.0, CLEAR_SPEED);
        }
        let mut target = goal + unit_or(ball - goal, Vec2::x()) * GOALKEEPER_DEPTH;
        // A shot on its way: stand where it crosses the goal line.
        if ball_vel.x < -0.5 && ball.x > goal.x {
            let crossing = ball.y + ball_vel.y * (goal.x - ball.x) / ball_vel.x;
            if crossing.abs() < self.field.goal_width / 2.0 + 0.1 {
                let half = self.field.goal_width / 2.0;
                target = Vec2::new(goal.x + 0.12, crossing.clamp(-half, half));
            }
        }
        target.x = target.x.max(goal.x + 0.1);
        Intent {
            target,
            orientation: facing,
            kick_speed: 0.0,
            dribble: false,
            chip: false,
        }
    }

    /// The point where the line from the goal centre to the ball leaves the defense area grown
    /// by a margin; further defenders stand beside it along the perimeter.
    fn primary_defense(&self, ball: Vec2, index: usize) -> Intent {
        let goal = Vec2::new(-self.field.half_length(), 0.0);
        let direction = unit_or(ball - goal, Vec2::x());
        let depth = self.field.defense_depth + DEFENSE_MARGIN;
        let half_width = self.field.defense_width / 2.0 + DEFENSE_MARGIN;
        let through_front = if direction.x > 1e-9 {
            depth / direction.x
        } else {
            f64::INFINITY
        };
        let through_side = if direction.y.abs() > 1e-9 {
            half_width / direction.y.abs()
        } else {
            f64::INFINITY
        };
        let mut target = goal + direction * through_front.min(through_side);
        if index > 0 {
            let side = if index % 2 == 1 { 1.0 } else { -1.0 };
            let step = 0.2 * index.div_ceil(2) as f64;
            target += Vec2::new(-direction.y, direction.x) * (side * step);
        }
        target = self.outside_own_defense_area(target, DEFENSE_MARGIN);
        Intent::watching(target, ball)
    }

    fn mark(&self, marked: Vec2, ball: Vec2) -> Intent {
        let goal = Vec2::new(-self.field.half_length(), 0.0);
        // Between the marked robot and both the ball (pass) and our goal (shot).
        let blend = unit_or(ball - marked, Vec2::zeros()) + unit_or(goal - marked, Vec2::zeros());
        let target = marked + unit_or(blend, unit_or(goal - marked, -Vec2::x())) * MARK_DISTANCE;
        Intent::watching(target, ball)
    }

    fn wall(&self, ball: Vec2, index: usize) -> Intent {
        let goal = Vec2::new(-self.field.half_length(), 0.0);
        let toward_goal = unit_or(goal - ball, -Vec2::x());
        let side = Vec2::new(-toward_goal.y, toward_goal.x);
        let offset = if index == 0 {
            0.0
        } else {
            0.19 * index.div_ceil(2) as f64 * if index % 2 == 1 { 1.0 } else { -1.0 }
        };
        let target = ball + toward_goal * WALL_DISTANCE + side * offset;
        Intent::watching(target, ball)
    }

    fn attacker(&self, robot: &Body, ball: Vec2, mode: Mode, rivals: &[Body]) -> Intent {
        let rival_goal = Vec2::new(self.field.half_length(), 0.0);
        match mode {
            Mode::KickoffFormation { own_kickoff: true } => {
                // Clear of the ball: lining up for the kick must not brush it.
                let target = ball - Vec2::x() * (self.touch_distance + SET_PIECE_STAGING_MARGIN + 0.04);
                Intent {
                    target,
                    orientation: 0.0,
                    kick_speed: 0.0,
                    dribble: false,
                    chip: false,
                }
            }
            Mode::Play | Mode::OwnSetPiece => {
                // Aim at the side of the goal away from their goalkeeper.
                let keeper_y = rivals.iter().find(|r| r.id == 0).map_or(0.0, |r| r.pos.y);
                let aim_y = (self.field.goal_width / 2.0 - 0.12).copysign(-keeper_y);
                let aim = Vec2::new(rival_goal.x, if keeper_y == 0.0 { 0.0 } else { aim_y });
                let speed = if (aim - ball).norm() < SHOT_RANGE {
                    SHOT_SPEED
                } else {
                    PUSH_SPEED
                };
                self.approach_and_kick(robot, ball, aim, speed)
            }
            _ => {
                // Waiting: between the ball and our goal, at the distance the rules ask for.
                let goal = Vec2::new(-self.field.half_length(), 0.0);
                let target = ball + unit_or(goal - ball, -Vec2::x()) * (BALL_KEEP_OFF + 0.05);
                Intent::watching(target, ball)
            }
        }
    }

    /// Gets behind the ball on the line to `aim` and drives through it with the kicker armed.
    fn approach_and_kick(&self, robot: &Body, ball: Vec2, aim: Vec2, kick_speed: f64) -> Intent {
        let direction = unit_or(aim - ball, Vec2::x());
        let orientation = angle_of(direction);
        let from_ball = robot.pos - ball;
        let behind = -from_ball.dot(&direction);
        let lateral = cross(direction, from_ball).abs();
        let facing_error = wrap_angle(robot.orientation - orientation).abs();
        // Lined up as closely as a robot acting 15 ms after its command holds a line.
        if behind > 0.0
            && lateral < 0.045
            && facing_error < 0.2
            && behind < self.touch_distance + self.staging_margin + 0.07
        {
            return Intent {
                target: ball + direction * 0.1,
                orientation,
                kick_speed,
                dribble: false,
                chip: false,
            };
        }
        let staging = ball - direction * (self.touch_distance + self.staging_margin);
        let target = if behind < 0.05 {
            // On the wrong side: go round the ball instead of pushing it back.
            let side = Vec2::new(-direction.y, direction.x) * cross(direction, from_ball).signum();
            ball + side * 0.25 - direction * 0.15
        } else {
            staging
        };
        Intent {
            target,
            orientation,
            kick_speed: 0.0,
            dribble: false,
            chip: false,
        }
    }

    /// Whether the rules keep this robot 0.5 m from the ball now (STOP, the rivals' set pieces,
    /// kickoff preparation except for our own kicker).
    fn must_keep_off_ball(tactic: Tactic, mode: Mode) -> bool {
        let own_kicker = tactic == Tactic::Attacker
            && matches!(
                mode,
                Mode::KickoffFormation { own_kickoff: true } | Mode::Penalty { own: true, .. }
            );
        match mode {
            // Their ball and its way to the spot: everyone, the keeper too.
            Mode::RivalPlacement { .. } => true,
            Mode::Stop { .. }
            | Mode::RivalSetPiece
            | Mode::KickoffFormation { .. }
            | Mode::OwnPlacement { .. }
            | Mode::Penalty { .. } => !own_kicker && tactic != Tactic::Goalkeeper && tactic != Tactic::Placer,
            Mode::Halt | Mode::OwnSetPiece | Mode::Play => false,
        }
    }

    /// Rules that hold whatever the tactic: stay out of the defense areas (except our
    /// goalkeeper), keep off the ball when the rules say so, and the kickoff formation.
    fn apply_rules(&self, intent: &mut Intent, tactic: Tactic, mode: Mode, ball: Vec2) {
        let half_length = self.field.half_length();
        if tactic != Tactic::Goalkeeper {
            intent.target = self.outside_own_defense_area(intent.target, 0.1);
        } else {
            let depth = self.field.defense_depth - 0.1;
            let half_width = self.field.defense_width / 2.0 - 0.1;
            intent.target.x = intent.target.x.clamp(-half_length + 0.1, -half_length + depth);
            intent.target.y = intent.target.y.clamp(-half_width, half_width);
        }
        intent.target = self.outside_rival_defense_area(intent.target, 0.25);
        let own_kicker = tactic == Tactic::Attacker && mode == (Mode::KickoffFormation { own_kickoff: true });
        if Self::must_keep_off_ball(tactic, mode) {
            // Off the ball, or off the whole way of a placed ball.
            let near = match mode {
                Mode::RivalPlacement { spot } => closest_point_on_segment(intent.target, ball, spot),
                _ => ball,
            };
            let offset = intent.target - near;
            if offset.norm() < BALL_KEEP_OFF {
                let goal = Vec2::new(-half_length, 0.0);
                intent.target = near + unit_or(offset, unit_or(goal - ball, -Vec2::x())) * BALL_KEEP_OFF;
            }
            intent.kick_speed = 0.0;
        }
        if let Mode::Penalty { own, .. } = mode {
            self.penalty_formation(intent, tactic, own, ball);
        }
        if matches!(mode, Mode::KickoffFormation { .. }) && !own_kicker {
            intent.target.x = intent.target.x.min(-0.15);
            let circle = self.field.center_circle_radius + 0.15;
            if intent.target.norm() < circle {
                intent.target = unit_or(intent.target, -Vec2::x()) * circle;
                intent.target.x = intent.target.x.min(-0.15);
            }
        }
        // Stay on the field (a little run-off is fine).
        let max_x = half_length + 0.1;
        let max_y = self.field.half_width() + 0.1;
        let on_field = |p: Vec2| Vec2::new(p.x.clamp(-max_x, max_x), p.y.clamp(-max_y, max_y));
        let off_field = intent.target;
        intent.target = on_field(intent.target);
        // A ball by the line or out: the way off it led off the field, and the clamp back
        // onto it put the target inside the distance (three robots stood 0.45 m off a ball
        // gone out in STOP). Then the first of the other ways off it that stays on the field
        // and out of both areas.
        if Self::must_keep_off_ball(tactic, mode) && (intent.target - off_field).norm() > 1e-9 {
            let from_ball = |p: Vec2| match mode {
                Mode::RivalPlacement { spot } => (p - closest_point_on_segment(p, ball, spot)).norm(),
                _ => (p - ball).norm(),
            };
            if from_ball(intent.target) < BALL_KEEP_OFF - 1e-6 {
                let away = unit_or(off_field - ball, -Vec2::x());
                let ways = [
                    Vec2::new(-away.y, away.x),
                    Vec2::new(away.y, -away.x),
                    unit_or(-ball, -Vec2::x()),
                ];
                let allowed = |p: Vec2| {
                    from_ball(p) >= BALL_KEEP_OFF - 1e-6
                        && self.outside_rival_defense_area(p, 0.25) == p
                        && (tactic == Tactic::Goalkeeper || self.outside_own_defense_area(p, 0.1) == p)
                };
                let reach = BALL_KEEP_OFF + 0.02;
                if let Some(p) = ways.iter().map(|&d| on_field(ball + d * reach)).find(|&p| allowed(p)) {
                    intent.target = p;
                }
            }
        }
    }

    /// A global velocity toward the target: braking in time, away from nearby robots and, when
    /// it must keep off, from a ring of the given radius round the ball.
    fn drive(
        &self,
        robot: &Body,
        intent: &Intent,
        speed_limit: f64,
        everyone: &[Body],
        keep_off: Option<(Vec2, f64)>,
    ) -> ActuatorCommand {
        let error = intent.target - robot.pos;
        let distance = error.norm();
        let speed = (2.0 * PLANNED_DECEL * distance)
            .sqrt()
            .min(speed_limit)
            .min(distance * 8.0);
        let mut velocity = if distance > 0.005 {
            error / distance * speed
        } else {
            Vec2::zeros()
        };
        for other in everyone.iter().filter(|o| o.pos != robot.pos) {
            let away = robot.pos - other.pos;
            let gap = away.norm();
            if gap < 0.3 && velocity.dot(&-away) > 0.0 {
                velocity += away / gap * ((0.3 - gap) / 0.3 * 1.5);
            }
            // Close on another robot no faster than it could brake to a touch, and never at a
            // crash's speed: go round it instead.
            if gap < AVOID_RANGE {
                let out = away / gap;
                let closing = velocity.dot(&-out);
                let allowed = ((gap - 2.0 * ROBOT.radius) * AVOID_GAIN).clamp(0.0, AVOID_MAX_CLOSING);
                if closing > allowed {
                    let excess = closing - allowed;
                    let tangent = Vec2::new(-out.y, out.x);
                    let side = if velocity.dot(&tangent) >= 0.0 { 1.0 } else { -1.0 };
                    velocity += out * excess + tangent * (side * excess);
                }
            }
        }
        if let Some((ball, ring)) = keep_off {
            let away = robot.pos - ball;
            let gap = away.norm();
            if gap > 1e-9 {
                let out = away / gap;
                // Toward the ring it must keep off, only as fast as it can stop on it (its own
                // lag and latency carry it on); a target across the ball is reached around it,
                // on the side the robot was going.
                let inward = velocity.dot(&-out);
                let allowed = ((gap - ring) * KEEP_OFF_APPROACH_GAIN).max(0.0);
                if inward > allowed {
                    let excess = inward - allowed;
                    velocity += out * excess;
                    if (intent.target - ball).dot(&away) < 0.0 {
                        let tangent = Vec2::new(-out.y, out.x);
                        let side = if velocity.dot(&tangent) >= 0.0 { 1.0 } else { -1.0 };
                        velocity += tangent * (side * excess);
                    }
                }
                if gap < ring {
                    velocity += out * ((ring - gap) / ring * 2.0);
                }
            }
        }
        let norm = velocity.norm();
        if norm > speed_limit {
            velocity *= speed_limit / norm;
        }
        let angular = (wrap_angle(intent.orientation - robot.orientation) * 6.0).clamp(-MAX_TURN_RATE, MAX_TURN_RATE);
        let field_velocity = self.to_team(velocity);
        let field_angular = angular * self.flip;
        ActuatorCommand {
            motion: MotionRequest::Global {
                vx: field_velocity.x,
                vy: field_velocity.y,
                angular: field_angular,
            },
            kick_speed: intent.kick_speed,
            kick_angle: if intent.chip { CHIP_ANGLE } else { 0.0 },
            dribbler_rpm: if intent.dribble { PLACER_DRIBBLER_RPM } else { 0.0 },
        }
    }

    fn in_own_defense_area(&self, p: Vec2, margin: f64) -> bool {
        crate::field::in_defense_area(&self.field, p, -1.0, margin)
    }

    fn outside_own_defense_area(&self, p: Vec2, margin: f64) -> Vec2 {
        push_out_of_defense_area(&self.field, p, -1.0, margin)
    }

    fn outside_rival_defense_area(&self, p: Vec2, margin: f64) -> Vec2 {
        push_out_of_defense_area(&self.field, p, 1.0, margin)
    }

    /// Field frame <-> team frame (the mirror is its own inverse); also for velocities.
    fn to_team(&self, p: Vec2) -> Vec2 {
        Vec2::new(p.x * self.flip, p.y)
    }

    fn angle_to_team(&self, angle: f64) -> f64 {
        if self.flip < 0.0 {
            wrap_angle(PI - angle)
        } else {
            angle
        }
    }

    fn body(&self, robot: &Robot) -> Body {
        Body {
            id: robot.id,
            pos: self.to_team(robot.pos + robot.vel * self.latency),
            orientation: self.angle_to_team(robot.orientation + robot.angular_vel * self.latency),
            vel: self.to_team(robot.vel),
        }
    }
}

/// Moves a point out of the defense area on the side of `sign`, grown by `margin`, through the
/// nearest edge.
fn push_out_of_defense_area(field: &Field, p: Vec2, sign: f64, margin: f64) -> Vec2 {
    if !crate::field::in_defense_area(field, p, sign, margin) {
        return p;
    }
    let front_x = (field.half_length() - field.defense_depth - margin) * sign;
    let side_y = (field.defense_width / 2.0 + margin).copysign(if p.y == 0.0 { 1.0 } else { p.y });
    if (p.x - front_x).abs() <= (p.y - side_y).abs() {
        Vec2::new(front_x, p.y)
    } else {
        Vec2::new(p.x, side_y)
    }
}

fn unit_or(v: Vec2, fallback: Vec2) -> Vec2 {
    let norm = v.norm();
    if norm > 1e-9 {
        v / norm
    } else {
        fallback
    }
}

fn angle_of(v: Vec2) -> f64 {
    v.y.atan2(v.x)
}

#[cfg(test)]
mod tests;
