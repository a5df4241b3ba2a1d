//! The fouls the built-in referee calls, read from the simulator's truth step by step (what the
//! robots did, never what a team reports): too fast in STOP, too near the other team's set
//! piece or placement, touching the ball in a defense area, crashes, double touches and too
//! many robots on the field.

use crate::physics::{BallTouch, Robot};
use domain::geometry::distance_to_segment;
use domain::rules::{STOP_BALL_DISTANCE, STOP_MAX_SPEED};
use domain::{Field, Vec2};
use stack_config::TeamColor;

/// Robots closing on each other faster than this (m/s, along the line between them) crash.
pub const CRASH_SPEED: f64 = 1.5;
/// A crash where the two came in at speeds closer than this (m/s) is drawn: both at fault.
pub const CRASH_DRAWN_DIFFERENCE: f64 = 0.3;
/// STOP's speed limit is called above the rules' 1.5 m/s plus this (m/s), as autorefs allow.
const STOP_SPEED_TOLERANCE: f64 = 0.1;
/// Keeping off the ball is called this much inside the rules' 0.5 m (m, hull to ball).
const KEEP_OFF_SLACK: f64 = 0.05;
/// Time after a command before its speed and distance rules are called (s): robots need it
/// to brake and to get clear.
pub const GRACE_S: f64 = 2.0;
/// A robot's touch after this long without touching the ball is a new contact (s): a ball
/// pushed along touches its robot on and off from step to step.
const NEW_CONTACT_GAP_S: f64 = 0.05;
/// A robot's same contact foul is not called again within this (s): pushing the ball along
/// in bounces is one offence, not one a bounce.
const CONTACT_FOUL_COOLDOWN_S: f64 = 2.0;
/// Time a team has to take a robot off after a yellow card (s).
pub const SUBSTITUTION_GRACE_S: f64 = 10.0;

/// What a robot did wrong.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FoulKind {
    /// Faster than allowed in STOP (m/s).
    StopSpeed { speed: f64 },
    /// Nearer the ball than allowed at the other team's set piece (hull to ball, m).
    TooCloseToKickPoint { distance: f64 },
    /// Near the ball or its path to the spot while the other team placed it.
    InterferedPlacement,
    /// Touched the ball inside the opponent's defense area.
    AttackerTouchedBallInDefenseArea,
    /// A robot other than the keeper touched the ball inside its own defense area: a penalty.
    DefenderInDefenseArea,
    /// Ran into `victim` (closing speed and how much faster it was, m/s).
    Crash { victim: u32, speed: f64, difference: f64 },
    /// A crash both robots are as much to blame for; each team gets one (`other`: the robot of
    /// the other team).
    CrashDrawn { other: u32, speed: f64, difference: f64 },
    /// The set piece's kicker touched the ball again before any other robot did.
    DoubleTouch,
    /// More robots on the field than a running yellow card allows.
    TooManyRobots { allowed: u32, on_field: u32 },
}

impl FoulKind {
    /// Every kind's name, in the order of [`FoulKind::index`].
    pub const NAMES: [&'static str; 9] = [
        "stop-speed",
        "too-close-to-kick",
        "interfered-placement",
        "attacker-in-defense-area",
        "defender-in-defense-area",
        "crash",
        "crash-drawn",
        "double-touch",
        "too-many-robots",
    ];

    /// The kind's place in [`FoulKind::NAMES`].
    pub fn index(&self) -> usize {
        match self {
            FoulKind::StopSpeed { .. } => 0,
            FoulKind::TooCloseToKickPoint { .. } => 1,
            FoulKind::InterferedPlacement => 2,
            FoulKind::AttackerTouchedBallInDefenseArea => 3,
            FoulKind::DefenderInDefenseArea => 4,
            FoulKind::Crash { .. } => 5,
            FoulKind::CrashDrawn { .. } => 6,
            FoulKind::DoubleTouch => 7,
            FoulKind::TooManyRobots { .. } => 8,
        }
    }

    /// The kind's name in logs and tables.
    pub fn name(&self) -> &'static str {
        Self::NAMES[self.index()]
    }

    /// Whether play stops for it (the others are counted and play goes on, as the rules say).
    pub fn stops_play(&self) -> bool {
        matches!(self, FoulKind::DefenderInDefenseArea | FoulKind::DoubleTouch)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Foul {
    pub kind: FoulKind,
    pub by: TeamColor,
    pub robot: Option<u32>,
    pub location: Vec2,
    pub time: f64,
}

/// What the game asks of the robots at this step, as the controller knows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rules {
    pub now: f64,
    /// The current command's counter and how long it has been in force (s).
    pub command_counter: u32,
    pub since_command: f64,
    /// STOP: nobody faster than 1.5 m/s.
    pub stop: bool,
    /// The team that must keep 0.5 m off the ball (the other team's set piece is pending).
    pub keep_off: Option<TeamColor>,
    /// The team placing the ball and the spot: the other keeps off the ball and its path.
    pub placement: Option<(TeamColor, Vec2)>,
    /// The ball is in play: its touches count.
    pub in_play: bool,
    pub blue_keeper: u32,
    pub yellow_keeper: u32,
    pub blue_on_positive_half: bool,
    /// Per team (blue, yellow): robots allowed on the field, yellow cards so far and when the
    /// newest one came (s).
    pub allowed: [u32; 2],
    pub cards: [u32; 2],
    pub newest_card: [Option<f64>; 2],
}

/// The truth at one step.
#[derive(Debug, Clone, Copy)]
pub struct Truth<'a> {
    pub ball: Vec2,
    pub robots: &'a [Robot],
    pub touches: &'a [BallTouch],
}

fn index(team: TeamColor) -> usize {
    match team {
        TeamColor::Blue => 0,
        TeamColor::Yellow => 1,
    }
}

type RobotKey = (TeamColor, u32);

/// Follows the truth and calls fouls; each kind at most once per team and command where the
/// rules count one offence, not every step of it.
#[derive(Debug, Clone)]
pub struct FoulWatch {
    field: Field,
    robot_radius: f64,
    last_touch: Vec<(RobotKey, f64)>,
    touching: Vec<(RobotKey, RobotKey)>,
    /// Each robot's velocity one step before: a crash's speed is the one it came in with.
    velocities: Vec<(RobotKey, Vec2)>,
    /// (kind name, team, command counter) already called.
    called: Vec<(&'static str, TeamColor, u32)>,
    /// The robot that took the set piece, until another robot touches the ball.
    kicker: Option<RobotKey>,
    /// Cards already followed by a too-many-robots call.
    cards_called: [u32; 2],
    /// When each robot's contact fouls were last called (kind name, robot, s).
    contact_fouls: Vec<(&'static str, RobotKey, f64)>,
}

impl FoulWatch {
    pub fn new(field: Field, robot_radius: f64) -> FoulWatch {
        FoulWatch {
            field,
            robot_radius,
            last_touch: Vec::new(),
            touching: Vec::new(),
            velocities: Vec::new(),
            called: Vec::new(),
            kicker: None,
            cards_called: [0; 2],
            contact_fouls: Vec::new(),
        }
    }

    /// The set piece was taken by `kicker`: its next contact before anyone else's is a foul.
    pub fn set_piece_taken(&mut self, kicker: Option<(TeamColor, u32)>) {
        self.kicker = kicker;
    }

    /// The fouls of this step.
    pub fn observe(&mut self, rules: &Rules, truth: Truth<'_>) -> Vec<Foul> {
        let mut fouls = Vec::new();
        self.contacts(rules, truth, &mut fouls);
        self.speeds_and_distances(rules, truth, &mut fouls);
        self.crashes(rules, truth, &mut fouls);
        self.robot_count(rules, truth, &mut fouls);
        fouls
    }

    /// Whether `(name, team)` was not called yet under this command (and marks it called).
    fn first_call(&mut self, name: &'static str, team: TeamColor, rules: &Rules) -> bool {
        let key = (name, team, rules.command_counter);
        if self.called.contains(&key) {
            return false;
        }
        self.called.retain(|(_, _, counter)| *counter == rules.command_counter);
        self.called.push(key);
        true
    }

    /// The sign of x of the goal `team` defends.
    fn goal_sign(rules: &Rules, team: TeamColor) -> f64 {
        if (team == TeamColor::Blue) == rules.blue_on_positive_half {
            1.0
        } else {
            -1.0
        }
    }

    fn in_defense_area(&self, p: Vec2, goal_sign: f64) -> bool {
        if goal_sign > 0.0 {
            self.field.in_their_defense_area(p, 0.0)
        } else {
            self.field.in_our_defense_area(p, 0.0)
        }
    }

    fn contacts(&mut self, rules: &Rules, truth: Truth<'_>, fouls: &mut Vec<Foul>) {
        for touch in truth.touches {
            let key = (touch.team, touch.id);
            let new_contact = self
                .last_touch
                .iter()
                .find(|(k, _)| *k == key)
                .is_none_or(|(_, t)| rules.now - t > NEW_CONTACT_GAP_S);
            self.last_touch.retain(|(k, _)| *k != key);
            self.last_touch.push((key, rules.now));
            if !new_contact || !rules.in_play {
                continue;
            }
            let robot = truth.robots.iter().find(|r| r.team == touch.team && r.id == touch.id);
            let at = robot.map_or(truth.ball, |r| r.pos);
            let foul = |kind| Foul {
                kind,
                by: touch.team,
                robot: Some(touch.id),
                location: at,
                time: rules.now,
            };
            match self.kicker {
                Some(kicker) if kicker == key => {
                    fouls.push(foul(FoulKind::DoubleTouch));
                    self.kicker = None;
                }
                Some(_) => self.kicker = None,
                None => {}
            }
            let own = Self::goal_sign(rules, touch.team);
            if self.in_defense_area(truth.ball, -own)
                && self.contact_foul_due(FoulKind::AttackerTouchedBallInDefenseArea, key, rules.now)
            {
                fouls.push(foul(FoulKind::AttackerTouchedBallInDefenseArea));
            }
            let keeper = match touch.team {
                TeamColor::Blue => rules.blue_keeper,
                TeamColor::Yellow => rules.yellow_keeper,
            };
            let robot_inside = robot.is_some_and(|r| self.in_defense_area(r.pos, own));
            if touch.id != keeper
                && robot_inside
                && self.in_defense_area(truth.ball, own)
                && self.contact_foul_due(FoulKind::DefenderInDefenseArea, key, rules.now)
            {
                fouls.push(foul(FoulKind::DefenderInDefenseArea));
            }
        }
    }

    /// Whether `robot`'s contact foul of `kind` is not in its cooldown (and starts it).
    fn contact_foul_due(&mut self, kind: FoulKind, robot: RobotKey, now: f64) -> bool {
        let name = kind.name();
        self.contact_fouls.retain(|(_, _, t)| now - t < CONTACT_FOUL_COOLDOWN_S);
        if self.contact_fouls.iter().any(|(n, r, _)| *n == name && *r == robot) {
            return false;
        }
        self.contact_fouls.push((name, robot, now));
        true
    }

    fn speeds_and_distances(&mut self, rules: &Rules, truth: Truth<'_>, fouls: &mut Vec<Foul>) {
        if rules.since_command < GRACE_S {
            return;
        }
        for robot in truth.robots.iter().filter(|r| r.present) {
            // A robot taken off the field for a card keeps no distance.
            let on_field = self.field.contains(robot.pos, -self.robot_radius);
            let foul = |kind| Foul {
                kind,
                by: robot.team,
                robot: Some(robot.id),
                location: robot.pos,
                time: rules.now,
            };
            let speed = robot.vel.norm();
            if rules.stop
                && speed > STOP_MAX_SPEED + STOP_SPEED_TOLERANCE
                && self.first_call("stop-speed", robot.team, rules)
            {
                fouls.push(foul(FoulKind::StopSpeed { speed }));
            }
            let distance = (robot.pos - truth.ball).norm() - self.robot_radius;
            if rules.keep_off == Some(robot.team)
                && on_field
                && distance < STOP_BALL_DISTANCE - KEEP_OFF_SLACK
                && self.first_call("too-close-to-kick", robot.team, rules)
            {
                fouls.push(foul(FoulKind::TooCloseToKickPoint { distance }));
            }
            if let Some((placer, spot)) = rules.placement {
                let to_path = distance_to_segment(robot.pos, truth.ball, spot) - self.robot_radius;
                if robot.team != placer
                    && on_field
                    && to_path < STOP_BALL_DISTANCE - KEEP_OFF_SLACK
                    && self.first_call("interfered-placement", robot.team, rules)
                {
                    fouls.push(foul(FoulKind::InterferedPlacement));
                }
            }
        }
    }

    /// Robots of opposite teams coming into contact: the closing speed along the line between
    /// them decides, and the one that came in faster is at fault unless both were as fast.
    fn crashes(&mut self, rules: &Rules, truth: Truth<'_>, fouls: &mut Vec<Foul>) {
        let robots: Vec<&Robot> = truth.robots.iter().filter(|r| r.present).collect();
        let contact = 2.0 * self.robot_radius + 0.001;
        let mut touching = Vec::new();
        for (i, a) in robots.iter().enumerate() {
            for b in &robots[i + 1..] {
                let offset = b.pos - a.pos;
                if a.team == b.team || offset.norm() > contact {
                    continue;
                }
                let pair = ((a.team, a.id), (b.team, b.id));
                touching.push(pair);
                if self.touching.contains(&pair) || offset.norm() < 1e-9 {
                    continue;
                }
                let before =
                    |key: RobotKey, now: Vec2| self.velocities.iter().find(|(k, _)| *k == key).map_or(now, |(_, v)| *v);
                let line = offset / offset.norm();
                let a_in = before(pair.0, a.vel).dot(&line);
                let b_in = -before(pair.1, b.vel).dot(&line);
                let speed = a_in + b_in;
                if speed <= CRASH_SPEED {
                    continue;
                }
                let location = a.pos + offset / 2.0;
                let difference = a_in - b_in;
                if difference.abs() < CRASH_DRAWN_DIFFERENCE {
                    for (me, other) in [(a, b), (b, a)] {
                        fouls.push(Foul {
                            kind: FoulKind::CrashDrawn {
                                other: other.id,
                                speed,
                                difference: difference.abs(),
                            },
                            by: me.team,
                            robot: Some(me.id),
                            location,
                            time: rules.now,
                        });
                    }
                } else {
                    let (violator, victim) = if difference > 0.0 { (a, b) } else { (b, a) };
                    fouls.push(Foul {
                        kind: FoulKind::Crash {
                            victim: victim.id,
                            speed,
                            difference: difference.abs(),
                        },
                        by: violator.team,
                        robot: Some(violator.id),
                        location,
                        time: rules.now,
                    });
                }
            }
        }
        self.touching = touching;
        self.velocities = robots.iter().map(|r| ((r.team, r.id), r.vel)).collect();
    }

    /// A team keeping more robots on the field than its cards allow, once per card, after the
    /// time it has to take one off.
    fn robot_count(&mut self, rules: &Rules, truth: Truth<'_>, fouls: &mut Vec<Foul>) {
        for team in [TeamColor::Blue, TeamColor::Yellow] {
            let i = index(team);
            let Some(card_time) = rules.newest_card[i] else {
                continue;
            };
            if self.cards_called[i] >= rules.cards[i] || rules.now - card_time < SUBSTITUTION_GRACE_S {
                continue;
            }
            let on_field = truth
                .robots
                .iter()
                .filter(|r| r.present && r.team == team && self.field.contains(r.pos, -self.robot_radius))
                .count() as u32;
            if on_field > rules.allowed[i] {
                self.cards_called[i] = rules.cards[i];
                fouls.push(Foul {
                    kind: FoulKind::TooManyRobots {
                        allowed: rules.allowed[i],
                        on_field,
                    },
                    by: team,
                    robot: None,
                    location: truth.ball,
                    time: rules.now,
                });
            }
        }
    }
}
