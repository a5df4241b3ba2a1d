//! The scripted opponent: a team inside the simulator that commands its own robots directly.
//! It defends with the four tactics the stack's tactic detection looks for (goalkeeper, primary
//! defense, mark, wall), attacks with one robot that goes to the ball and shoots at the other
//! goal, and obeys the referee. Each robot's true tactic is exposed, so tests can grade the
//! stack's tactic detection.
//!
//! All decisions are made in the team's own frame (own goal at -x, attacking +x) and mirrored
//! back to the field, so the same code plays either half.

use crate::physics::{robot_front_touch_distance, ActuatorCommand, MotionRequest, PhysicsParams, Robot};
use crate::referee::color;
use domain::game::RefereeCommand;
use domain::geometry::{cross, wrap_angle};
use domain::rules::{STOP_BALL_DISTANCE, STOP_MAX_SPEED};
use domain::{Field, Vec2, ROBOT};
use stack_config::TeamColor;
use std::collections::BTreeMap;
use std::f64::consts::PI;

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
/// The scripted team decides this often (s), like a real team's 100 Hz loop.
pub const DECISION_PERIOD: f64 = 0.01;

/// What the game asks of the scripted team, from its own point of view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Halt,
    Stop { rival_free_kick_next: bool },
    KickoffFormation { own_kickoff: bool },
    OwnSetPiece,
    RivalSetPiece,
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
}

/// The state of the world the scripted team sees (the truth: it needs no vision).
#[derive(Debug, Clone, Copy)]
pub struct OpponentInputs<'a> {
    pub ball_pos: Vec2,
    pub ball_vel: Vec2,
    pub robots: &'a [Robot],
    pub referee: RefereeView,
}

/// A robot's goal for this decision, in the team frame.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Intent {
    target: Vec2,
    orientation: f64,
    kick_speed: f64,
}

/// A robot in the team frame.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Body {
    id: u32,
    pos: Vec2,
    orientation: f64,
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
            latency: params.robot.command_latency_us as f64 * 1e-6,
        }
    }

    pub fn team(&self) -> TeamColor {
        self.team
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
        let own: Vec<Body> = inputs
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
        self.assign_tactics(mode, &own, &rivals, ball);
        let everyone: Vec<Body> = own.iter().chain(rivals.iter()).copied().collect();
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
                Tactic::Attacker => self.attacker(robot, ball, mode, &rivals),
            };
            self.apply_rules(&mut intent, tactic, mode, ball);
            let speed_limit = if matches!(mode, Mode::Stop { .. } | Mode::KickoffFormation { .. }) {
                STOP_SPEED
            } else {
                MAX_SPEED
            };
            let keep_off_ball = Self::must_keep_off_ball(tactic, mode);
            let command = self.drive(robot, &intent, speed_limit, &everyone, keep_off_ball.then_some(ball));
            commands.push((robot.id, command));
        }
        commands
    }

    fn mode(&self, referee: &RefereeView) -> Mode {
        let own = color(self.team);
        match referee.command {
            RefereeCommand::Halt => Mode::Halt,
            RefereeCommand::PrepareKickoff(c) => Mode::KickoffFormation { own_kickoff: c == own },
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

    /// Robot 0 keeps the goal (the referee names it), the next defends the area, the next
    /// attacks (or forms the wall at a rival free kick), and the rest mark rival robots.
    fn assign_tactics(&mut self, mode: Mode, own: &[Body], rivals: &[Body], ball: Vec2) {
        let wall_time = matches!(
            mode,
            Mode::RivalSetPiece
                | Mode::Stop {
                    rival_free_kick_next: true
                }
        );
        let mut tactics = Vec::new();
        let mut markers = Vec::new();
        let mut field_rank = 0;
        for robot in own {
            if robot.id == 0 {
                tactics.push((0, Tactic::Goalkeeper));
                continue;
            }
            let tactic = match field_rank {
                0 => Some(Tactic::PrimaryDefense),
                1 if wall_time => Some(Tactic::Wall),
                1 => Some(Tactic::Attacker),
                _ => None,
            };
            field_rank += 1;
            match tactic {
                Some(tactic) => tactics.push((robot.id, tactic)),
                None => markers.push(robot.id),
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
        let mut threats: Vec<&Body> = rivals.iter().filter(|r| r.id != 0 && Some(r.id) != kicker).collect();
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
        Intent {
            target,
            orientation: angle_of(ball - target),
            kick_speed: 0.0,
        }
    }

    fn mark(&self, marked: Vec2, ball: Vec2) -> Intent {
        let goal = Vec2::new(-self.field.half_length(), 0.0);
        // Between the marked robot and both the ball (pass) and our goal (shot).
        let blend = unit_or(ball - marked, Vec2::zeros()) + unit_or(goal - marked, Vec2::zeros());
        let target = marked + unit_or(blend, unit_or(goal - marked, -Vec2::x())) * MARK_DISTANCE;
        Intent {
            target,
            orientation: angle_of(ball - target),
            kick_speed: 0.0,
        }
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
        Intent {
            target,
            orientation: angle_of(ball - target),
            kick_speed: 0.0,
        }
    }

    fn attacker(&self, robot: &Body, ball: Vec2, mode: Mode, rivals: &[Body]) -> Intent {
        let rival_goal = Vec2::new(self.field.half_length(), 0.0);
        match mode {
            Mode::KickoffFormation { own_kickoff: true } => {
                let target = ball - Vec2::x() * (self.touch_distance + 0.12);
                Intent {
                    target,
                    orientation: 0.0,
                    kick_speed: 0.0,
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
                Intent {
                    target,
                    orientation: angle_of(ball - target),
                    kick_speed: 0.0,
                }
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
        if behind > 0.0 && lateral < 0.045 && facing_error < 0.2 && behind < self.touch_distance + 0.15 {
            return Intent {
                target: ball + direction * 0.1,
                orientation,
                kick_speed,
            };
        }
        let staging = ball - direction * (self.touch_distance + 0.08);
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
        }
    }

    /// Whether the rules keep this robot 0.5 m from the ball now (STOP, the rivals' set pieces,
    /// kickoff preparation except for our own kicker).
    fn must_keep_off_ball(tactic: Tactic, mode: Mode) -> bool {
        let own_kicker = tactic == Tactic::Attacker && mode == (Mode::KickoffFormation { own_kickoff: true });
        let rules_say_so = matches!(
            mode,
            Mode::Stop { .. } | Mode::RivalSetPiece | Mode::KickoffFormation { .. }
        );
        rules_say_so && !own_kicker && tactic != Tactic::Goalkeeper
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
            let offset = intent.target - ball;
            if offset.norm() < BALL_KEEP_OFF {
                let goal = Vec2::new(-half_length, 0.0);
                intent.target = ball + unit_or(offset, unit_or(goal - ball, -Vec2::x())) * BALL_KEEP_OFF;
            }
            intent.kick_speed = 0.0;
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
        intent.target.x = intent.target.x.clamp(-max_x, max_x);
        intent.target.y = intent.target.y.clamp(-max_y, max_y);
    }

    /// A global velocity toward the target: braking in time, away from nearby robots and, when
    /// it must keep off, from the ball.
    fn drive(
        &self,
        robot: &Body,
        intent: &Intent,
        speed_limit: f64,
        everyone: &[Body],
        keep_off: Option<Vec2>,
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
        }
        if let Some(ball) = keep_off {
            let away = robot.pos - ball;
            let gap = away.norm();
            if gap > 1e-9 {
                let out = away / gap;
                // Toward the ring it must keep off, only as fast as it can stop on it (its own
                // lag and latency carry it on); a target across the ball is reached around it,
                // on the side the robot was going.
                let inward = velocity.dot(&-out);
                let allowed = ((gap - BALL_KEEP_OFF) * KEEP_OFF_APPROACH_GAIN).max(0.0);
                if inward > allowed {
                    let excess = inward - allowed;
                    velocity += out * excess;
                    if (intent.target - ball).dot(&away) < 0.0 {
                        let tangent = Vec2::new(-out.y, out.x);
                        let side = if velocity.dot(&tangent) >= 0.0 { 1.0 } else { -1.0 };
                        velocity += tangent * (side * excess);
                    }
                }
                if gap < BALL_KEEP_OFF {
                    velocity += out * ((BALL_KEEP_OFF - gap) / BALL_KEEP_OFF * 2.0);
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
            kick_angle: 0.0,
            dribbler_rpm: 0.0,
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
mod tests {
    use super::*;
    use stack_config::Division;

    fn opponent() -> ScriptedOpponent {
        let field = crate::field::for_division(Division::B);
        ScriptedOpponent::new(TeamColor::Yellow, true, field, &PhysicsParams::default())
    }

    fn robots(yellow: &[(u32, Vec2)], blue: &[(u32, Vec2)]) -> Vec<Robot> {
        let mut all: Vec<Robot> = blue
            .iter()
            .map(|&(id, p)| Robot::new(TeamColor::Blue, id, p, 0.0))
            .collect();
        all.extend(yellow.iter().map(|&(id, p)| Robot::new(TeamColor::Yellow, id, p, PI)));
        all
    }

    fn view(command: RefereeCommand, pending: bool) -> RefereeView {
        RefereeView {
            command,
            previous_command: RefereeCommand::Stop,
            next_command: None,
            set_piece_pending: pending,
        }
    }

    fn six_yellow() -> Vec<(u32, Vec2)> {
        (0..6)
            .map(|i| (i, Vec2::new(1.0 + 0.5 * i as f64, 0.3 * i as f64 - 0.8)))
            .collect()
    }

    fn six_blue() -> Vec<(u32, Vec2)> {
        (0..6)
            .map(|i| (i, Vec2::new(-2.0 + 0.7 * i as f64, 1.5 - 0.6 * i as f64)))
            .collect()
    }

    #[test]
    fn in_play_the_team_keeps_goal_defends_attacks_and_marks() {
        let mut team = opponent();
        let all = robots(&six_yellow(), &six_blue());
        let inputs = OpponentInputs {
            ball_pos: Vec2::new(0.5, 0.5),
            ball_vel: Vec2::zeros(),
            robots: &all,
            referee: view(RefereeCommand::ForceStart, false),
        };
        let commands = team.decide(&inputs);
        assert_eq!(commands.len(), 6);
        let tactics = team.tactics();
        assert_eq!(tactics[0], (0, Tactic::Goalkeeper));
        assert_eq!(tactics[1], (1, Tactic::PrimaryDefense));
        assert_eq!(tactics[2], (2, Tactic::Attacker));
        let marked: Vec<u32> = tactics[3..]
            .iter()
            .map(|(_, t)| match t {
                Tactic::Mark(id) => *id,
                other => panic!("a marker expected, got {other:?}"),
            })
            .collect();
        // Yellow defends +x: the three blue robots nearest to it are marked, never the keeper.
        let mut sorted = marked.clone();
        sorted.sort();
        assert_eq!(sorted, vec![3, 4, 5]);
    }

    #[test]
    fn at_a_rival_free_kick_one_robot_forms_the_wall() {
        let mut team = opponent();
        let all = robots(&six_yellow(), &six_blue());
        let ball = Vec2::new(1.0, -1.0);
        let inputs = OpponentInputs {
            ball_pos: ball,
            ball_vel: Vec2::zeros(),
            robots: &all,
            referee: view(RefereeCommand::DirectFree(domain::game::Color::Blue), true),
        };
        team.decide(&inputs);
        let tactics = team.tactics();
        assert_eq!(tactics[2], (2, Tactic::Wall));
        assert!(tactics.iter().filter(|(_, t)| matches!(t, Tactic::Mark(_))).count() == 3);
        // The wall stands on the line from the ball to yellow's goal (+x), 0.65 m from the ball.
        let wall = team.wall(team.to_team(ball), 0);
        let field_target = team.to_team(wall.target);
        let toward_goal = (Vec2::new(4.5, 0.0) - ball).normalize();
        assert!((field_target - (ball + toward_goal * WALL_DISTANCE)).norm() < 1e-9);
    }

    #[test]
    fn halt_stops_every_robot() {
        let mut team = opponent();
        let all = robots(&six_yellow(), &six_blue());
        let inputs = OpponentInputs {
            ball_pos: Vec2::zeros(),
            ball_vel: Vec2::zeros(),
            robots: &all,
            referee: view(RefereeCommand::Halt, false),
        };
        assert!(team.decide(&inputs).iter().all(|(_, c)| *c == ActuatorCommand::stop()));
    }

    #[test]
    fn primary_defense_stands_on_the_defense_area_edge_on_the_ball_line() {
        let team = opponent();
        // Team frame: own goal at -4.5; ball straight ahead.
        let intent = team.primary_defense(Vec2::new(0.0, 0.0), 0);
        assert!((intent.target - Vec2::new(-4.5 + 1.0 + DEFENSE_MARGIN, 0.0)).norm() < 1e-9);
        let intent = team.primary_defense(Vec2::new(-4.4, 3.0), 0);
        assert!(
            (intent.target.y - (1.0 + DEFENSE_MARGIN)).abs() < 1e-9,
            "{:?}",
            intent.target
        );
    }
}
