//! The scripted team with the ball: the attacker shoots when the way to the goal is open,
//! passes to an open supporter (chipping over a robot in the way), and when pressed takes the
//! ball in its dribbler and carries it (less than the rules' metre) before it plays it; the
//! supporters spread in the rivals' half and receive a pass coming their way, redirecting it
//! at the goal in one touch when they can. How many robots defend which way is the
//! personality's `Shape`. Team frame, attacking +x.

use super::{angle_of, unit_or, Body, Intent, ScriptedOpponent, SHOT_RANGE, SHOT_SPEED};
use domain::geometry::{cross, distance_to_segment, wrap_angle};
use domain::Vec2;
use stack_config::Personality;

/// Chips leave at this elevation (rad): the ball lands `v^2 sin(2a) / g` away.
pub(super) const CHIP_ANGLE: f64 = std::f64::consts::FRAC_PI_4;
const GRAVITY: f64 = 9.81;
/// A rival within this of the ball's way (m, centre to line) blocks a shot or a pass.
const SHOT_LANE: f64 = 0.14;
const PASS_LANE: f64 = 0.22;
/// Passes go this far at most and this near at least (m).
const PASS_RANGE: (f64, f64) = (0.8, 4.5);
/// A chip clears a blocker at most this far from the ball (m) and lands at this fraction of
/// the way to the receiver.
const CHIP_BLOCKER_RANGE: f64 = 1.5;
const CHIP_LANDING: f64 = 0.75;
/// A rival this near the ball presses the attacker: it takes the ball in its dribbler.
const PRESSED: f64 = 0.6;
/// Dribbling: at most this far from where the ball was taken (m, the rules allow 1 m).
const DRIBBLE_LIMIT: f64 = 0.8;
/// A moving ball whose way passes this near a supporter, ahead of the ball, is its to receive.
const RECEIVE_REACH: f64 = 0.7;
const RECEIVE_MIN_SPEED: f64 = 0.5;
/// A receiver gives this far with the ball as it comes (m).
const RECEIVE_GIVE: f64 = 0.15;
/// A pass is redirected at the goal in one touch when the turn it takes is at most this (rad).
const REDIRECT_MAX_TURN: f64 = 0.9;
/// A supporter this near its spot is ready for a pass (m).
const RECEIVER_READY: f64 = 0.3;
/// The keeper this far off the goal's middle (m) picks the post to shoot at.
const KEEPER_OFF_CENTRE: f64 = 0.05;
/// Another robot takes over the attack only when this much nearer the ball (m).
const ATTACKER_HYSTERESIS: f64 = 0.3;

/// How many of the field robots do what, for a personality, at a rival set piece or not.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Shape {
    pub defenders: usize,
    /// Robots in the wall, the attacker's slot included.
    pub walls: usize,
    /// A robot marks the rival nearest the ball.
    pub presser: bool,
    /// The rest mark rivals (else they hold the defense area).
    pub marks: bool,
}

impl Shape {
    pub fn of(personality: Personality, wall_time: bool) -> Shape {
        let walls = usize::from(wall_time);
        match personality {
            Personality::Balanced => Shape {
                defenders: 1,
                walls,
                presser: false,
                marks: true,
            },
            Personality::Marking => Shape {
                defenders: 0,
                walls,
                presser: false,
                marks: true,
            },
            Personality::Zonal => Shape {
                defenders: 5,
                walls,
                presser: false,
                marks: false,
            },
            Personality::WallHeavy => Shape {
                defenders: 1,
                walls: if wall_time { 3 } else { 0 },
                presser: false,
                marks: true,
            },
            Personality::Aggressive => Shape {
                defenders: 1,
                walls,
                presser: !wall_time,
                marks: true,
            },
        }
    }
}

/// What the attacker decides with.
#[derive(Debug, Clone, Copy)]
pub(super) struct Play<'a> {
    pub robot: &'a Body,
    pub ball: Vec2,
    pub ball_vel: Vec2,
    pub own: &'a [Body],
    pub rivals: &'a [Body],
    /// The robot holds the ball in its dribbler.
    pub holding: bool,
}

/// A kick the attacker can make.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kick {
    Shot { aim: Vec2 },
    Pass { to: Vec2, speed: f64, chip: bool },
}

impl ScriptedOpponent {
    /// The team has the ball: its robot is the nearest to it.
    pub(super) fn has_ball(own: &[Body], rivals: &[Body], ball: Vec2) -> bool {
        let nearest = |robots: &[Body]| {
            robots
                .iter()
                .map(|r| (r.pos - ball).norm())
                .fold(f64::INFINITY, f64::min)
        };
        nearest(own) < nearest(rivals)
    }

    /// The field robot nearest the ball, keeping the last attacker unless another is clearly
    /// nearer, and never the kicker of the last set piece while it may not touch the ball.
    pub(super) fn choose_attacker(&mut self, field: &[&Body], ball: Vec2) -> Option<u32> {
        let distance = |r: &Body| (r.pos - ball).norm();
        let candidates: Vec<&&Body> = field.iter().filter(|r| Some(r.id) != self.barred).collect();
        let nearest = candidates.iter().min_by(|a, b| distance(a).total_cmp(&distance(b)))?;
        let keep = self
            .attacker_id
            .and_then(|id| candidates.iter().find(|r| r.id == id))
            .filter(|current| distance(current) < distance(nearest) + ATTACKER_HYSTERESIS);
        let chosen = keep.unwrap_or(nearest).id;
        self.attacker_id = Some(chosen);
        Some(chosen)
    }

    /// The attacker in play.
    pub(super) fn attack(&mut self, play: &Play) -> Intent {
        if !play.holding {
            if let Some(intent) = self.receive(play.robot, play.ball, play.ball_vel, play.rivals) {
                return intent;
            }
        }
        let kick = self.best_kick(play);
        if play.holding {
            return self.with_the_ball(play, kick);
        }
        self.dribble_from = None;
        let pressed = play.rivals.iter().any(|r| (r.pos - play.ball).norm() < PRESSED);
        match kick {
            Some(Kick::Shot { aim }) => self.approach_and_kick(play.robot, play.ball, aim, SHOT_SPEED),
            Some(Kick::Pass { to, speed, chip }) => {
                let mut intent = self.approach_and_kick(play.robot, play.ball, to, speed);
                intent.chip = chip;
                intent
            }
            None if pressed => self.take_ball(play.robot, play.ball),
            None => {
                let goal = Vec2::new(self.field.half_length(), 0.0);
                let speed = if (goal - play.ball).norm() < SHOT_RANGE {
                    SHOT_SPEED
                } else {
                    super::PUSH_SPEED
                };
                self.approach_and_kick(play.robot, play.ball, goal, speed)
            }
        }
    }

    /// Holding the ball: turn it toward the kick and kick, or carry it away from the press.
    fn with_the_ball(&mut self, play: &Play, kick: Option<Kick>) -> Intent {
        let robot = play.robot;
        let start = *self.dribble_from.get_or_insert(play.ball);
        let dribbled = (play.ball - start).norm();
        let goal = Vec2::new(self.field.half_length(), 0.0);
        // Out of options near the dribbling limit: play it toward the goal anyway.
        let kick = kick.or((dribbled > DRIBBLE_LIMIT * 0.8).then_some(Kick::Shot { aim: goal }));
        let Some(kick) = kick else {
            // Carry it toward the goal, away from the nearest rival.
            let nearest = play
                .rivals
                .iter()
                .min_by(|a, b| (a.pos - play.ball).norm().total_cmp(&(b.pos - play.ball).norm()));
            let away = nearest.map_or(Vec2::zeros(), |r| unit_or(play.ball - r.pos, Vec2::zeros()));
            let direction = unit_or(unit_or(goal - play.ball, Vec2::x()) + away, Vec2::x());
            let heading = Vec2::new(robot.orientation.cos(), robot.orientation.sin());
            let carry_to = play.ball + direction * 0.4;
            return Intent {
                target: carry_to - heading * self.touch_distance,
                orientation: robot.orientation,
                kick_speed: 0.0,
                dribble: true,
                chip: false,
            };
        };
        let (to, speed, chip) = match kick {
            Kick::Shot { aim } => (aim, SHOT_SPEED, false),
            Kick::Pass { to, speed, chip } => (to, speed, chip),
        };
        let wanted = angle_of(to - play.ball);
        let error = wrap_angle(wanted - robot.orientation);
        // Turn slowly with the ball (its grip), kick once facing the way.
        let step = error.clamp(-0.2, 0.2);
        let facing = error.abs() < 0.08;
        Intent {
            target: robot.pos,
            orientation: robot.orientation + step,
            kick_speed: if facing { speed } else { 0.0 },
            dribble: !facing,
            chip: facing && chip,
        }
    }

    /// Drives the front, dribbler on, into the ball.
    fn take_ball(&self, robot: &Body, ball: Vec2) -> Intent {
        let to_ball = ball - robot.pos;
        let facing = angle_of(to_ball);
        let lined_up = wrap_angle(robot.orientation - facing).abs() < 0.2;
        let reach = if lined_up {
            self.touch_distance - 0.01
        } else {
            self.touch_distance + 0.05
        };
        Intent {
            target: ball - unit_or(to_ball, Vec2::x()) * reach,
            orientation: facing,
            kick_speed: 0.0,
            dribble: true,
            chip: false,
        }
    }

    /// A shot when its way is open and in range, else a pass to the most advanced open
    /// supporter (chipped when a robot near the ball stands in the way). The choice holds
    /// while it stays open (the post, the receiver), so the attacker does not dither.
    fn best_kick(&mut self, play: &Play) -> Option<Kick> {
        let ball = play.ball;
        let goal_x = self.field.half_length();
        let keeper_y = play.rivals.iter().find(|r| r.id == 0).map_or(0.0, |r| r.pos.y);
        if keeper_y.abs() > KEEPER_OFF_CENTRE {
            // The post away from the keeper.
            self.aim_side = -keeper_y.signum();
        }
        let side = self.field.goal_width / 2.0 - 0.12;
        let field_players: Vec<&Body> = play.rivals.iter().filter(|r| r.id != 0).collect();
        for sign in [self.aim_side, -self.aim_side] {
            let aim = Vec2::new(goal_x, side * sign);
            if (aim - ball).norm() < SHOT_RANGE && lane_clear(&field_players, ball, aim, SHOT_LANE) {
                self.pass_to = None;
                return Some(Kick::Shot { aim });
            }
        }
        let rivals: Vec<&Body> = play.rivals.iter().collect();
        let mut options: Vec<(u32, f64, Kick)> = Vec::new();
        let supporters = play
            .own
            .iter()
            .filter(|r| r.id != play.robot.id && r.id != 0 && self.tactic_of(r.id) == super::Tactic::Support);
        for receiver in supporters {
            // Passes go to where a supporter stands ready, not to one still on its way.
            let to = self.support_spot(receiver, ball, play.rivals);
            if (receiver.pos - to).norm() > RECEIVER_READY {
                continue;
            }
            let distance = (to - ball).norm();
            if !(PASS_RANGE.0..PASS_RANGE.1).contains(&distance) || to.x < ball.x - 0.3 {
                continue;
            }
            let kick = if lane_clear(&rivals, ball, to, PASS_LANE) {
                // Arrives at about 1.2 m/s after sliding and rolling, slow enough to take.
                let speed = (1.2 + 0.5 * distance).clamp(1.8, 4.5);
                Kick::Pass { to, speed, chip: false }
            } else if self.chip_clears(&rivals, ball, to) {
                let speed = (CHIP_LANDING * distance * GRAVITY / (2.0 * CHIP_ANGLE).sin()).sqrt();
                Kick::Pass { to, speed, chip: true }
            } else {
                continue;
            };
            // Forward and free of rivals.
            let space = rivals.iter().map(|r| (r.pos - to).norm()).fold(2.0, f64::min);
            options.push((receiver.id, to.x + space, kick));
        }
        let kept = options.iter().find(|(id, _, _)| Some(*id) == self.pass_to);
        let best = kept.or_else(|| options.iter().max_by(|a, b| a.1.total_cmp(&b.1)));
        self.pass_to = best.map(|(id, _, _)| *id);
        best.map(|(_, _, kick)| *kick)
    }

    /// Every rival in the way stands near the ball (the chip flies over it) and the landing
    /// stretch is clear.
    fn chip_clears(&self, rivals: &[&Body], ball: Vec2, to: Vec2) -> bool {
        let landing = ball + (to - ball) * CHIP_LANDING;
        let blockers_near = rivals
            .iter()
            .filter(|r| distance_to_segment(r.pos, ball, to) < PASS_LANE)
            .all(|r| (r.pos - ball).norm() < CHIP_BLOCKER_RANGE && (r.pos - ball).norm() > 0.3);
        blockers_near && lane_clear(rivals, landing, to, PASS_LANE)
    }

    /// A ball coming this robot's way: redirect it at the goal in one touch when the turn is
    /// small and the way open, else take it in the dribbler, giving with it.
    fn receive(&self, robot: &Body, ball: Vec2, ball_vel: Vec2, rivals: &[Body]) -> Option<Intent> {
        let speed = ball_vel.norm();
        if speed <= RECEIVE_MIN_SPEED {
            return None;
        }
        let direction = ball_vel / speed;
        let ahead = (robot.pos - ball).dot(&direction);
        let off_line = cross(direction, robot.pos - ball).abs();
        if ahead <= 0.0 || off_line >= RECEIVE_REACH {
            return None;
        }
        let meet = ball + direction * ahead;
        let goal = Vec2::new(self.field.half_length(), 0.0);
        let to_goal = angle_of(goal - meet);
        let back_along = angle_of(-direction);
        let turn = wrap_angle(to_goal - back_along).abs();
        let field_players: Vec<&Body> = rivals.iter().filter(|r| r.id != 0).collect();
        let open = lane_clear(&field_players, meet, goal, SHOT_LANE) && (goal - meet).norm() < SHOT_RANGE;
        if turn < REDIRECT_MAX_TURN && open {
            // One touch: face between the ball's way back and the goal, kicker armed.
            let heading = back_along + wrap_angle(to_goal - back_along) * 0.5;
            let front = Vec2::new(heading.cos(), heading.sin());
            return Some(Intent {
                target: meet - front * self.touch_distance,
                orientation: heading,
                kick_speed: SHOT_SPEED,
                dribble: false,
                chip: false,
            });
        }
        // Meet it a little back along its way, giving with it, so the dribbler takes it
        // instead of bouncing it off.
        let give = if (meet - ball).norm() < 0.5 { RECEIVE_GIVE } else { 0.0 };
        Some(Intent {
            target: meet + direction * (self.touch_distance + give),
            orientation: back_along,
            kick_speed: 0.0,
            dribble: true,
            chip: false,
        })
    }

    /// A supporter: receives a ball coming its way, else waits open in the rivals' half,
    /// facing the ball.
    pub(super) fn support(&self, robot: &Body, ball: Vec2, ball_vel: Vec2, rivals: &[Body]) -> Intent {
        if let Some(intent) = self.receive(robot, ball, ball_vel, rivals) {
            return intent;
        }
        let target = self.support_spot(robot, ball, rivals);
        Intent::watching(target, ball)
    }

    /// Where a supporter offers itself: open space in the rivals' half, on its side of the
    /// ball, away from the nearest rival.
    fn support_spot(&self, robot: &Body, ball: Vec2, rivals: &[Body]) -> Vec2 {
        let lane = if robot.pos.y >= ball.y { 1.0 } else { -1.0 };
        let mut target = Vec2::new(
            (ball.x + 1.5).clamp(-0.5, self.field.half_length() - self.field.defense_depth - 0.4),
            (ball.y + lane * 1.4).clamp(-self.field.half_width() + 0.3, self.field.half_width() - 0.3),
        );
        if let Some(r) = rivals
            .iter()
            .min_by(|a, b| (a.pos - target).norm().total_cmp(&(b.pos - target).norm()))
        {
            let gap = (target - r.pos).norm();
            if gap < 0.6 {
                target += unit_or(target - r.pos, Vec2::y()) * (0.6 - gap);
            }
        }
        target
    }
}

/// No robot within `width` of the segment from `from` to `to`.
fn lane_clear(robots: &[&Body], from: Vec2, to: Vec2, width: f64) -> bool {
    robots.iter().all(|r| distance_to_segment(r.pos, from, to) >= width)
}
