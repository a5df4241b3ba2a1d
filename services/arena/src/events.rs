//! What happened in a game, read from the simulator's truth after every physics step (never
//! from what a stack believes): referee commands, who has the ball, kicks as passes, shots and
//! clearances and how each pass ended, goals, balls out, collisions, the set pieces and how
//! each ended, and the referee's fouls, cards and ball placements (the built-in referee
//! judges those from the truth too).

use domain::game::Color;
use domain::rules::STOP_BALL_DISTANCE;
use domain::{Field, RefereeCommand, Vec2, ROBOT};
use simulator::{FoulKind, GameEvent, Robot, Simulator, TeamColor, TouchKind};
use std::fmt;

/// Robots touch when their centres are this close (m): two radii and a millimetre.
const TOUCHING: f64 = 2.0 * domain::ROBOT.radius + 0.001;
/// A collision faster than this (m/s, relative) is a foul by the rules.
pub const FOUL_COLLISION_SPEED: f64 = 1.5;
/// A robot whose hull comes this much nearer the ball than the rules' 0.5 m while they keep it
/// off (m) breaks them: a game controller's slack.
const KEEP_OFF_SLACK: f64 = 0.05;
/// ... once this long (s) has passed since the referee's command: time to get clear of a ball
/// that was near when it came.
const KEEP_OFF_GRACE_S: f64 = 1.0;
/// A kick whose line passes within this of a goal post (m) is a shot; between the posts it is
/// on target.
const SHOT_MARGIN: f64 = 0.3;
/// A kick from within this fraction of the field's half length of the kicker's own goal line
/// that is no shot is a clearance.
const CLEAR_FROM: f64 = 0.4;
/// The receiver's wait is read from positions sampled this often (s) over this long (s) ...
const HISTORY_STEP_S: f64 = 0.02;
const HISTORY_S: f64 = 3.0;
/// ... as the time it stood within this of where it took the ball (m).
const RECEPTION_RADIUS: f64 = 0.15;
/// A set piece's goal: scored this long after the set piece was given, at the latest (s).
pub const SET_PIECE_GOAL_S: f64 = 10.0;

/// A restart given to a team.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SetPieceKind {
    Kickoff,
    FreeKick,
    Penalty,
}

/// How a set piece ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SetPieceEnd {
    /// The team that took it scored within `SET_PIECE_GOAL_S`, the rivals never touching the
    /// ball.
    Goal,
    /// The rivals touched the ball first.
    Lost,
    /// The ball went out.
    Out,
    /// The referee stopped play (a foul, a goal against).
    Stopped,
    /// Not taken in time (FORCE_START).
    NotTaken,
    /// Still the taker's ball `SET_PIECE_GOAL_S` later, or when the game or trial ended.
    Kept,
}

/// How a kick was meant, judged from where it went.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KickKind {
    Pass,
    Shot { on_target: bool },
    Clear,
}

/// How a pass ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PassEnd {
    Completed { receiver: u32 },
    Intercepted { by: u32 },
    Out,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    Command {
        t: f64,
        command: RefereeCommand,
    },
    /// A robot other than the last one to touch it has the ball.
    Touch {
        t: f64,
        team: TeamColor,
        id: u32,
    },
    Kick {
        t: f64,
        team: TeamColor,
        id: u32,
        speed: f64,
        chip: bool,
        kind: KickKind,
    },
    Pass {
        t: f64,
        team: TeamColor,
        end: PassEnd,
    },
    Goal {
        t: f64,
        scored_by: TeamColor,
    },
    BallOut {
        t: f64,
        last_touch: Option<TeamColor>,
    },
    Collision {
        t: f64,
        a: (TeamColor, u32),
        b: (TeamColor, u32),
        speed: f64,
    },
    /// A robot nearer the ball than the rules allow in STOP or at the other team's set piece
    /// before the ball is in play (its hull, m).
    TooClose {
        t: f64,
        team: TeamColor,
        id: u32,
        distance: f64,
    },
    /// A foul the referee called.
    Foul {
        t: f64,
        team: TeamColor,
        id: Option<u32>,
        kind: FoulKind,
    },
    YellowCard {
        t: f64,
        team: TeamColor,
    },
    /// A completed pass's receiver had stood where it took the ball for `waited_s` before the
    /// ball came (0: it got there with the ball, or ran onto it).
    Reception {
        t: f64,
        team: TeamColor,
        id: u32,
        waited_s: f64,
    },
    /// A ball placement by `team` and how long it took.
    Placement {
        t: f64,
        team: TeamColor,
        succeeded: bool,
        taken_s: f64,
    },
    /// A set piece of `team` that began at `since` ended.
    SetPiece {
        t: f64,
        team: TeamColor,
        kind: SetPieceKind,
        since: f64,
        end: SetPieceEnd,
    },
}

fn team(c: TeamColor) -> &'static str {
    match c {
        TeamColor::Blue => "blue",
        TeamColor::Yellow => "yellow",
    }
}

/// One line of the event log: the same game gives the same bytes.
impl fmt::Display for Event {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Event::Command { t, command } => write!(f, "{t:.3} command {command:?}"),
            Event::Touch { t, team: c, id } => write!(f, "{t:.3} touch {} {id}", team(c)),
            Event::Kick {
                t,
                team: c,
                id,
                speed,
                chip,
                kind,
            } => {
                let kind = match kind {
                    KickKind::Pass => "pass",
                    KickKind::Shot { on_target: true } => "shot on-target",
                    KickKind::Shot { on_target: false } => "shot wide",
                    KickKind::Clear => "clear",
                };
                let how = if chip { "chip" } else { "kick" };
                write!(f, "{t:.3} {how} {} {id} {speed:.2} {kind}", team(c))
            }
            Event::Pass { t, team: c, end } => match end {
                PassEnd::Completed { receiver } => write!(f, "{t:.3} pass {} completed to {receiver}", team(c)),
                PassEnd::Intercepted { by } => write!(f, "{t:.3} pass {} intercepted by {by}", team(c)),
                PassEnd::Out => write!(f, "{t:.3} pass {} out", team(c)),
            },
            Event::Goal { t, scored_by } => write!(f, "{t:.3} goal {}", team(scored_by)),
            Event::BallOut { t, last_touch } => {
                write!(f, "{t:.3} out last touch {}", last_touch.map_or("none", team))
            }
            Event::TooClose {
                t,
                team: c,
                id,
                distance,
            } => {
                write!(f, "{t:.3} too-close {} {id} {distance:.3}", team(c))
            }
            Event::Collision { t, a, b, speed } => write!(
                f,
                "{t:.3} collision {} {} {} {} {speed:.2}",
                team(a.0),
                a.1,
                team(b.0),
                b.1
            ),
            Event::Foul { t, team: c, id, kind } => match id {
                Some(id) => write!(f, "{t:.3} foul {} {id} {}", team(c), kind.name()),
                None => write!(f, "{t:.3} foul {} {}", team(c), kind.name()),
            },
            Event::YellowCard { t, team: c } => write!(f, "{t:.3} yellow-card {}", team(c)),
            Event::Reception {
                t,
                team: c,
                id,
                waited_s,
            } => write!(f, "{t:.3} reception {} {id} waited {waited_s:.2}", team(c)),
            Event::Placement {
                t,
                team: c,
                succeeded,
                taken_s,
            } => {
                if succeeded {
                    write!(f, "{t:.3} placement {} placed in {taken_s:.1}", team(c))
                } else {
                    write!(f, "{t:.3} placement {} failed", team(c))
                }
            }
            Event::SetPiece {
                t,
                team: c,
                kind,
                since,
                end,
            } => write!(f, "{t:.3} set-piece {} {kind:?} from {since:.3} {end:?}", team(c)),
        }
    }
}

/// Per team: what the events add up to.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TeamStats {
    pub goals: u32,
    pub shots: u32,
    pub shots_on_target: u32,
    pub passes: u32,
    pub passes_completed: u32,
    pub clears: u32,
    /// Seconds with this team the last to touch the ball.
    pub possession_s: f64,
    /// Collisions with an opponent faster than the rules allow.
    pub fast_collisions: u32,
    /// Times a robot came nearer the ball than the rules allow in STOP or at the other team's
    /// set piece.
    pub too_close: u32,
    /// Fouls the referee called, by kind (`FoulKind::NAMES`).
    pub fouls: [u32; FoulKind::NAMES.len()],
    pub yellow_cards: u32,
    pub placements: u32,
    pub placements_failed: u32,
    /// Set pieces given (kickoffs, free kicks, penalties) and the goals scored from them.
    pub set_pieces: u32,
    pub set_piece_goals: u32,
    pub penalties: u32,
    pub penalty_goals: u32,
}

impl TeamStats {
    pub fn all_fouls(&self) -> u32 {
        self.fouls.iter().sum()
    }
}

/// Where every robot was at a time (s).
type Snapshot = (f64, Vec<((TeamColor, u32), Vec2)>);

/// A set piece not yet ended.
#[derive(Debug, Clone, Copy, PartialEq)]
struct OpenSetPiece {
    team: TeamColor,
    kind: SetPieceKind,
    since: f64,
}

/// Watches the truth step by step and writes the events.
#[derive(Debug, Clone)]
pub struct Observer {
    field: Field,
    blue_on_positive_half: bool,
    events: Vec<Event>,
    command: Option<RefereeCommand>,
    /// When the current command came (s).
    command_since: f64,
    last_touch_time: f64,
    toucher: Option<(TeamColor, u32)>,
    pass: Option<(TeamColor, u32)>,
    referee_events: usize,
    touching: Vec<((TeamColor, u32), (TeamColor, u32))>,
    /// Each robot's velocity one step before: a collision's speed is the one it came in with
    /// (the physics has already pushed the two apart).
    velocities: Vec<((TeamColor, u32), Vec2)>,
    /// Robots too close to the ball at the last step.
    too_close: Vec<(TeamColor, u32)>,
    set_piece: Option<OpenSetPiece>,
    /// Every robot's position, sampled every `HISTORY_STEP_S` over the last `HISTORY_S`.
    history: std::collections::VecDeque<Snapshot>,
    last_time: f64,
    pub blue: TeamStats,
    pub yellow: TeamStats,
}

impl Observer {
    pub fn new(sim: &Simulator) -> Observer {
        Observer {
            field: *sim.field(),
            blue_on_positive_half: sim.setup().blue_on_positive_half(),
            events: Vec::new(),
            command: None,
            command_since: 0.0,
            last_touch_time: f64::NEG_INFINITY,
            toucher: None,
            pass: None,
            referee_events: 0,
            touching: Vec::new(),
            velocities: Vec::new(),
            too_close: Vec::new(),
            set_piece: None,
            history: std::collections::VecDeque::new(),
            last_time: sim.time(),
            blue: TeamStats::default(),
            yellow: TeamStats::default(),
        }
    }

    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// The event log: one line per event.
    pub fn log(&self) -> String {
        self.events.iter().map(|e| format!("{e}\n")).collect()
    }

    fn stats(&mut self, c: TeamColor) -> &mut TeamStats {
        match c {
            TeamColor::Blue => &mut self.blue,
            TeamColor::Yellow => &mut self.yellow,
        }
    }

    /// Reads the truth after a physics step.
    pub fn observe(&mut self, sim: &Simulator) {
        let t = sim.time();
        let game = sim.referee_state();
        // Possession counts while the ball is in play (a set piece's once it is taken).
        let in_play = matches!(
            game.command,
            RefereeCommand::NormalStart
                | RefereeCommand::ForceStart
                | RefereeCommand::DirectFree(_)
                | RefereeCommand::IndirectFree(_)
        );
        if let (Some((c, _)), true) = (self.toucher, in_play && !sim.set_piece_pending()) {
            self.stats(c).possession_s += t - self.last_time;
        }
        self.last_time = t;
        // The teams change sides at halftime.
        self.blue_on_positive_half = sim.blue_on_positive_half();
        self.touches(sim, t);
        // The referee's events first: a goal or a ball out ends the set piece as what it was
        // before the STOP it brings ends it as stopped.
        self.referee(sim);
        let command = game.command;
        if self.command != Some(command) {
            self.command = Some(command);
            self.command_since = t;
            self.events.push(Event::Command { t, command });
            self.follow_set_pieces(t, command, game.previous_command);
        }
        if let Some(open) = self.set_piece {
            if t - open.since >= SET_PIECE_GOAL_S {
                self.end_set_piece(t, SetPieceEnd::Kept);
            }
        }
        self.collisions(sim, t);
        self.keep_off(sim, t);
        self.remember_positions(sim, t);
    }

    fn remember_positions(&mut self, sim: &Simulator, t: f64) {
        if self
            .history
            .back()
            .is_some_and(|(at, _)| t - at < HISTORY_STEP_S - 1e-9)
        {
            return;
        }
        let positions = sim
            .robots()
            .iter()
            .filter(|r| r.present)
            .map(|r| ((r.team, r.id), r.pos))
            .collect();
        self.history.push_back((t, positions));
        while self.history.front().is_some_and(|(at, _)| t - at > HISTORY_S) {
            self.history.pop_front();
        }
    }

    /// How long `robot` had stood within `RECEPTION_RADIUS` of where it is now, at `t`.
    fn waited_at(&self, sim: &Simulator, robot: (TeamColor, u32), t: f64) -> f64 {
        let Some(now) = sim.robot(robot.0, robot.1).map(|r| r.pos) else {
            return 0.0;
        };
        let mut since = t;
        for (at, positions) in self.history.iter().rev() {
            let near = positions
                .iter()
                .find(|(key, _)| *key == robot)
                .is_some_and(|(_, p)| (p - now).norm() <= RECEPTION_RADIUS);
            if !near {
                break;
            }
            since = *at;
        }
        t - since
    }

    /// The game is over at `t`: a set piece still open ends as kept.
    pub fn finish(&mut self, t: f64) {
        self.end_set_piece(t, SetPieceEnd::Kept);
    }

    /// A set piece begins when its ball may be played (the free kick's command, the kickoff's
    /// or the penalty's NORMAL_START); the referee stopping play or giving FORCE_START ends it.
    fn follow_set_pieces(&mut self, t: f64, command: RefereeCommand, previous: RefereeCommand) {
        let team_of = |c: Color| match c {
            Color::Blue => TeamColor::Blue,
            Color::Yellow => TeamColor::Yellow,
        };
        let begun = match (command, previous) {
            (RefereeCommand::DirectFree(c) | RefereeCommand::IndirectFree(c), _) => {
                Some((team_of(c), SetPieceKind::FreeKick))
            }
            (RefereeCommand::NormalStart, RefereeCommand::PrepareKickoff(c)) => {
                Some((team_of(c), SetPieceKind::Kickoff))
            }
            (RefereeCommand::NormalStart, RefereeCommand::PreparePenalty(c)) => {
                Some((team_of(c), SetPieceKind::Penalty))
            }
            _ => None,
        };
        if let Some((team, kind)) = begun {
            self.end_set_piece(t, SetPieceEnd::Stopped);
            let stats = self.stats(team);
            stats.set_pieces += 1;
            stats.penalties += u32::from(kind == SetPieceKind::Penalty);
            self.set_piece = Some(OpenSetPiece { team, kind, since: t });
            return;
        }
        match command {
            RefereeCommand::ForceStart => self.end_set_piece(t, SetPieceEnd::NotTaken),
            RefereeCommand::NormalStart => {}
            _ => self.end_set_piece(t, SetPieceEnd::Stopped),
        }
    }

    fn end_set_piece(&mut self, t: f64, end: SetPieceEnd) {
        let Some(open) = self.set_piece.take() else { return };
        if end == SetPieceEnd::Goal {
            let stats = self.stats(open.team);
            stats.set_piece_goals += 1;
            stats.penalty_goals += u32::from(open.kind == SetPieceKind::Penalty);
        }
        self.events.push(Event::SetPiece {
            t,
            team: open.team,
            kind: open.kind,
            since: open.since,
            end,
        });
    }

    /// Robots nearer the ball than the rules allow: in STOP everyone, at a set piece before
    /// the ball is in play the team not taking it; from `KEEP_OFF_GRACE_S` after the command.
    fn keep_off(&mut self, sim: &Simulator, t: f64) {
        if t - self.command_since < KEEP_OFF_GRACE_S {
            self.too_close.clear();
            return;
        }
        let game = sim.referee_state();
        let pending = sim.set_piece_pending();
        let taker = match (game.command, game.previous_command) {
            (RefereeCommand::PrepareKickoff(c), _)
            | (RefereeCommand::DirectFree(c), _)
            | (RefereeCommand::IndirectFree(c), _)
            | (RefereeCommand::NormalStart, RefereeCommand::PrepareKickoff(c))
                if pending =>
            {
                Some(match c {
                    Color::Blue => TeamColor::Blue,
                    Color::Yellow => TeamColor::Yellow,
                })
            }
            _ => None,
        };
        let stop = game.command == RefereeCommand::Stop;
        let ball = sim.ball().pos;
        let mut close = Vec::new();
        for robot in sim.robots().iter().filter(|r| r.present) {
            let must = stop || taker.is_some_and(|c| c != robot.team);
            let distance = (robot.pos - ball).norm() - ROBOT.radius;
            if !must || distance >= STOP_BALL_DISTANCE - KEEP_OFF_SLACK {
                continue;
            }
            let key = (robot.team, robot.id);
            if !self.too_close.contains(&key) {
                self.stats(robot.team).too_close += 1;
                self.events.push(Event::TooClose {
                    t,
                    team: robot.team,
                    id: robot.id,
                    distance,
                });
            }
            close.push(key);
        }
        self.too_close = close;
    }

    fn touches(&mut self, sim: &Simulator, t: f64) {
        let Some((touch, at)) = sim.last_touch() else { return };
        if at <= self.last_touch_time {
            return;
        }
        self.last_touch_time = at;
        let who = (touch.team, touch.id);
        if self.toucher != Some(who) {
            if let Some((passer_team, passer)) = self.pass.take() {
                let end = if touch.team == passer_team {
                    PassEnd::Completed { receiver: touch.id }
                } else {
                    PassEnd::Intercepted { by: touch.id }
                };
                if (passer_team, passer) != who {
                    if matches!(end, PassEnd::Completed { .. }) {
                        self.stats(passer_team).passes_completed += 1;
                    }
                    self.events.push(Event::Pass {
                        t,
                        team: passer_team,
                        end,
                    });
                    if let PassEnd::Completed { receiver } = end {
                        let waited_s = self.waited_at(sim, (touch.team, receiver), t);
                        self.events.push(Event::Reception {
                            t,
                            team: touch.team,
                            id: receiver,
                            waited_s,
                        });
                    }
                }
            }
            self.toucher = Some(who);
            self.events.push(Event::Touch {
                t,
                team: touch.team,
                id: touch.id,
            });
            if self.set_piece.is_some_and(|open| open.team != touch.team) {
                self.end_set_piece(t, SetPieceEnd::Lost);
            }
        }
        if matches!(touch.kind, TouchKind::Kick | TouchKind::Chip) {
            let ball = sim.ball();
            let kind = self.kick_kind(touch.team, ball.pos, ball.vel);
            match kind {
                KickKind::Pass => {
                    self.stats(touch.team).passes += 1;
                    self.pass = Some(who);
                }
                KickKind::Shot { on_target } => {
                    let stats = self.stats(touch.team);
                    stats.shots += 1;
                    stats.shots_on_target += u32::from(on_target);
                    self.pass = None;
                }
                KickKind::Clear => {
                    self.stats(touch.team).clears += 1;
                    self.pass = None;
                }
            }
            self.events.push(Event::Kick {
                t,
                team: touch.team,
                id: touch.id,
                speed: ball.vel.norm(),
                chip: touch.kind == TouchKind::Chip,
                kind,
            });
            // The kicker's own next touch starts nothing new.
            self.toucher = Some(who);
        }
    }

    /// A kick by `kicker` of the ball at `pos` leaving at `vel`: toward the goal it attacks a
    /// shot, from near its own goal a clearance, else a pass.
    fn kick_kind(&self, kicker: TeamColor, pos: Vec2, vel: Vec2) -> KickKind {
        let defends_positive = (kicker == TeamColor::Blue) == self.blue_on_positive_half;
        let attacked_x = if defends_positive {
            -self.field.half_length()
        } else {
            self.field.half_length()
        };
        let toward = (attacked_x - pos.x) * vel.x > 0.0;
        if toward && vel.x.abs() > 1e-9 {
            let y = pos.y + vel.y * (attacked_x - pos.x) / vel.x;
            let half_goal = self.field.goal_width / 2.0;
            if y.abs() <= half_goal + SHOT_MARGIN {
                return KickKind::Shot {
                    on_target: y.abs() <= half_goal,
                };
            }
        }
        let own_line = -attacked_x;
        if (pos.x - own_line).abs() < CLEAR_FROM * self.field.half_length() {
            KickKind::Clear
        } else {
            KickKind::Pass
        }
    }

    fn referee(&mut self, sim: &Simulator) {
        let events = sim.game_events();
        for event in &events[self.referee_events..] {
            match *event {
                GameEvent::Goal { scored_by, time, .. } => {
                    self.stats(scored_by).goals += 1;
                    // A pass that ends in a goal ends there.
                    self.pass = None;
                    self.events.push(Event::Goal { t: time, scored_by });
                    let end = match self.set_piece {
                        Some(open) if open.team == scored_by && time - open.since <= SET_PIECE_GOAL_S => {
                            SetPieceEnd::Goal
                        }
                        _ => SetPieceEnd::Stopped,
                    };
                    self.end_set_piece(time, end);
                }
                GameEvent::BallOut { last_touch, time, .. } => {
                    if let Some((passer, _)) = self.pass.take() {
                        self.events.push(Event::Pass {
                            t: time,
                            team: passer,
                            end: PassEnd::Out,
                        });
                    }
                    self.events.push(Event::BallOut { t: time, last_touch });
                    self.end_set_piece(time, SetPieceEnd::Out);
                }
                GameEvent::Foul(foul) => {
                    self.stats(foul.by).fouls[foul.kind.index()] += 1;
                    self.events.push(Event::Foul {
                        t: foul.time,
                        team: foul.by,
                        id: foul.robot,
                        kind: foul.kind,
                    });
                }
                GameEvent::YellowCard { team, time } => {
                    self.stats(team).yellow_cards += 1;
                    self.events.push(Event::YellowCard { t: time, team });
                }
                GameEvent::PlacementSucceeded { by, time, taken_s, .. } => {
                    self.stats(by).placements += 1;
                    self.events.push(Event::Placement {
                        t: time,
                        team: by,
                        succeeded: true,
                        taken_s,
                    });
                }
                GameEvent::PlacementFailed { by, time, .. } => {
                    let stats = self.stats(by);
                    stats.placements += 1;
                    stats.placements_failed += 1;
                    self.events.push(Event::Placement {
                        t: time,
                        team: by,
                        succeeded: false,
                        taken_s: f64::NAN,
                    });
                }
                GameEvent::PenaltyFailed { time, .. } => self.end_set_piece(time, SetPieceEnd::Stopped),
                GameEvent::NoProgress { .. } => {}
            }
        }
        self.referee_events = events.len();
    }

    /// Robots of opposite teams coming into contact, and how fast.
    fn collisions(&mut self, sim: &Simulator, t: f64) {
        let robots: Vec<&Robot> = sim.robots().iter().filter(|r| r.present).collect();
        let mut touching = Vec::new();
        for (i, a) in robots.iter().enumerate() {
            for b in &robots[i + 1..] {
                if a.team == b.team || (a.pos - b.pos).norm() > TOUCHING {
                    continue;
                }
                let pair = ((a.team, a.id), (b.team, b.id));
                if !self.touching.contains(&pair) {
                    let before = |key: (TeamColor, u32), now: Vec2| {
                        self.velocities.iter().find(|(k, _)| *k == key).map_or(now, |(_, v)| *v)
                    };
                    let (va, vb) = (before(pair.0, a.vel), before(pair.1, b.vel));
                    let speed = (va - vb).norm();
                    if speed > FOUL_COLLISION_SPEED {
                        // The faster robot is the one to blame.
                        let culprit = if va.norm() >= vb.norm() { a.team } else { b.team };
                        self.stats(culprit).fast_collisions += 1;
                    }
                    self.events.push(Event::Collision {
                        t,
                        a: pair.0,
                        b: pair.1,
                        speed,
                    });
                }
                touching.push(pair);
            }
        }
        self.touching = touching;
        self.velocities = robots.iter().map(|r| ((r.team, r.id), r.vel)).collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use simulator::{ActuatorCommand, OperatorRequest, SimulatorSetup};
    use stack_config::SimulatorConfig;
    use std::f64::consts::FRAC_PI_2;

    /// Steps the simulator `seconds` in 1 ms steps, each robot given its command every step.
    fn run(sim: &mut Simulator, observer: &mut Observer, seconds: f64, commands: &[(u32, ActuatorCommand)]) {
        for _ in 0..(seconds * 1000.0).round() as usize {
            for &(id, command) in commands {
                sim.command_robot(TeamColor::Blue, id, command);
            }
            sim.step(0.001);
            observer.observe(sim);
        }
    }

    /// Two robots a side, no scripted opponent, and an observer from the start.
    fn two_a_side() -> (Simulator, Observer) {
        let config = SimulatorConfig {
            scripted_opponent: false,
            robots_per_team: 2,
            ..SimulatorConfig::default()
        };
        let sim = Simulator::new(SimulatorSetup::new(config, TeamColor::Blue), 1);
        let observer = Observer::new(&sim);
        (sim, observer)
    }

    #[test]
    fn a_pass_after_a_ball_out_is_followed_to_its_receiver() {
        let (mut sim, mut observer) = two_a_side();
        // In play, the ball rolls out over the touch line first.
        sim.operator_request(OperatorRequest::ForceStart);
        sim.teleport_ball(Vec2::new(0.0, 2.8), Vec2::new(0.0, 1.5));
        run(&mut sim, &mut observer, 1.0, &[]);
        sim.operator_request(OperatorRequest::ForceStart);
        // Blue 0 passes sideways to blue 1, who waits facing it with its dribbler on.
        let touch = domain::ROBOT.front_distance + domain::rules::BALL_RADIUS + 0.005;
        sim.teleport_robot(TeamColor::Blue, 0, Vec2::new(0.0, -1.0), FRAC_PI_2);
        sim.teleport_robot(TeamColor::Blue, 1, Vec2::new(0.0, 1.0), -FRAC_PI_2);
        sim.teleport_ball(Vec2::new(0.0, -1.0 + touch), Vec2::zeros());
        let kick = ActuatorCommand {
            kick_speed: 2.0,
            ..ActuatorCommand::stop()
        };
        let receive = ActuatorCommand {
            dribbler_rpm: 3000.0,
            ..ActuatorCommand::stop()
        };
        run(&mut sim, &mut observer, 0.05, &[(0, kick), (1, receive)]);
        run(
            &mut sim,
            &mut observer,
            2.0,
            &[(0, ActuatorCommand::stop()), (1, receive)],
        );
        let log = observer.log();
        assert!(log.contains("out last touch"), "{log}");
        assert!(log.contains("kick blue 0 2.00 pass"), "{log}");
        assert!(log.contains("pass blue completed to 1"), "{log}");
        assert_eq!((observer.blue.passes, observer.blue.passes_completed), (1, 1));
    }

    #[test]
    fn a_free_kick_shot_into_the_goal_is_a_set_piece_goal() {
        let (mut sim, mut observer) = two_a_side();
        // Yellow's robots stand off the field: the goal is open.
        for id in 0..2 {
            sim.set_robot_present(TeamColor::Yellow, id, false);
        }
        let touch = domain::ROBOT.front_distance + domain::rules::BALL_RADIUS + 0.005;
        sim.teleport_robot(TeamColor::Blue, 1, Vec2::new(2.5 - touch, 0.0), 0.0);
        sim.teleport_ball(Vec2::new(2.5, 0.0), Vec2::zeros());
        sim.operator_request(OperatorRequest::FreeKick(TeamColor::Blue));
        let shot = ActuatorCommand {
            kick_speed: 5.0,
            ..ActuatorCommand::stop()
        };
        run(&mut sim, &mut observer, 0.05, &[(1, shot)]);
        run(&mut sim, &mut observer, 2.0, &[(1, ActuatorCommand::stop())]);
        let log = observer.log();
        assert!(log.contains("goal blue"), "{log}");
        assert!(log.contains("set-piece blue FreeKick"), "{log}");
        assert!(
            observer.events().iter().any(|e| matches!(
                e,
                Event::SetPiece {
                    end: SetPieceEnd::Goal,
                    ..
                }
            )),
            "{log}"
        );
        assert_eq!((observer.blue.set_pieces, observer.blue.set_piece_goals), (1, 1));
    }
}
