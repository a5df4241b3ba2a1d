//! The built-in game controller, after the real one: two halves with a break (the teams change
//! sides), kickoffs, goals, balls out and fouls restarted with free kicks whose ball the team
//! that must place it brings to the spot (then the other team, then the controller itself),
//! penalties, timeouts, yellow cards for the fouls it sees in the truth (`fouls`) with a robot
//! fewer while a card runs, the no-progress rule, and operator requests. Its state goes out
//! as `Referee` packets with the game events (see `wire`).

pub mod fouls;
mod operator;

pub use fouls::{Foul, FoulKind};
pub use operator::OperatorRequest;

use crate::physics::{Ball, BallTouch, Robot};
use domain::game::{Color, GameState, RefereeCommand};
use domain::rules::BALL_MOVED_DISTANCE;
use domain::{Field, Vec2};
use fouls::{FoulWatch, Rules, Truth};
use stack_config::{BallPlacement, RefereeRules, TeamColor};

/// `Referee.Stage` values.
pub const STAGE_NORMAL_FIRST_HALF: i32 = 1;
pub const STAGE_NORMAL_HALF_TIME: i32 = 2;
pub const STAGE_NORMAL_SECOND_HALF: i32 = 4;
pub const STAGE_POST_GAME: i32 = 13;
/// Distance of a free kick spot from the touch line and the goal line after a ball out (m).
const FREE_KICK_LINE_DISTANCE: f64 = 0.2;
/// A free kick's spot is moved this far outside a defense area (m).
const FREE_KICK_DEFENSE_AREA_DISTANCE: f64 = 0.2;
/// Without the ball moving this far for `no_progress_s`, the game is restarted (m).
const NO_PROGRESS_DISTANCE: f64 = 0.1;
/// A ball within this of its spot (m), slower than `PLACED_BALL_SPEED` (m/s) and with the
/// placing team's robots `PLACED_CLEARANCE` (m, hull to ball) away from it is placed.
const PLACEMENT_TOLERANCE: f64 = 0.15;
const PLACED_BALL_SPEED: f64 = 0.1;
const PLACED_CLEARANCE: f64 = 0.05;
/// A penalty's ball slower than this (m/s) once it has moved has stopped: the penalty failed.
const PENALTY_STOPPED_SPEED: f64 = 0.05;
/// The longest a kickoff or penalty waits for the robots' formation after its delay (s).
pub const KICKOFF_READY_WAIT: f64 = 8.0;

/// How the controller is set up.
#[derive(Debug, Clone, PartialEq)]
pub struct RefereeSettings {
    pub kickoff_delay: f64,
    pub stop_duration: f64,
    pub free_kick_timeout: f64,
    pub packet_rate_hz: f64,
    pub first_kickoff: TeamColor,
    pub blue_name: String,
    pub yellow_name: String,
    /// In the first half; the teams change sides at halftime.
    pub blue_on_positive_half: bool,
    pub robots_per_team: u32,
    pub rules: RefereeRules,
}

/// The stage of the match.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    FirstHalf,
    HalfTime,
    SecondHalf,
    PostGame,
}

impl Stage {
    pub fn to_wire(self) -> i32 {
        match self {
            Stage::FirstHalf => STAGE_NORMAL_FIRST_HALF,
            Stage::HalfTime => STAGE_NORMAL_HALF_TIME,
            Stage::SecondHalf => STAGE_NORMAL_SECOND_HALF,
            Stage::PostGame => STAGE_POST_GAME,
        }
    }
}

/// How the game goes on after a STOP.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Restart {
    NormalStart,
    ForceStart,
    Kickoff(TeamColor),
    /// A free kick for `team` from `spot`, the ball placed there first.
    FreeKick {
        team: TeamColor,
        spot: Vec2,
        direct: bool,
    },
    Penalty(TeamColor),
}

impl Restart {
    /// The command it leads to, as `next_command` announces it.
    fn command(self) -> RefereeCommand {
        match self {
            Restart::NormalStart => RefereeCommand::NormalStart,
            Restart::ForceStart => RefereeCommand::ForceStart,
            Restart::Kickoff(team) => RefereeCommand::PrepareKickoff(color(team)),
            Restart::FreeKick { team, direct: true, .. } => RefereeCommand::DirectFree(color(team)),
            Restart::FreeKick { team, .. } => RefereeCommand::IndirectFree(color(team)),
            Restart::Penalty(team) => RefereeCommand::PreparePenalty(color(team)),
        }
    }
}

/// What the controller is waiting for.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// Go on with `next` at `until`.
    Timed { until: f64, next: Restart },
    /// `team` brings the ball to the free kick's spot by `deadline`.
    Placement {
        team: TeamColor,
        kick: Restart,
        spot: Vec2,
        from: Vec2,
        started: f64,
        deadline: f64,
        other_tried: bool,
    },
    /// A kickoff or free kick: taken when the ball leaves `spot`; FORCE_START at `deadline`.
    SetPiece {
        spot: Vec2,
        deadline: f64,
        taker: TeamColor,
    },
    /// A penalty taken by `taker` from `mark`, over by `deadline`.
    Penalty {
        taker: TeamColor,
        mark: Vec2,
        deadline: f64,
        moved: bool,
    },
    /// The ball is in play: watch for goals, balls out, fouls and a lack of progress.
    Running,
    /// Stays until an operator request (HALT or STOP by the operator).
    Held,
    /// `team`'s timeout; afterwards the game goes on with `resume`.
    Timeout { team: TeamColor, resume: Restart },
    /// The break between the halves, until `until`.
    Break { until: f64 },
    /// The match is over.
    Over,
}

/// Something the referee does to the game besides commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RefereeAction {
    /// Place the ball here, at rest (the game controller's automatic ball placement).
    PlaceBall(Vec2),
    /// The teams changed sides at the end of the break: the handlers carry every robot to the
    /// same place in its team's new half (through the centre), and the ball to the centre
    /// mark. Robots cannot move in the break's HALT, so without them the second half's kickoff
    /// would find each team in the other's half, its keeper across the field.
    ChangeSides,
}

/// The referee's state as it goes on the wire.
#[derive(Debug, Clone, PartialEq)]
pub struct RefereeSnapshot {
    /// Simulator time of this packet (s).
    pub time: f64,
    pub stage: Stage,
    pub stage_time_left: f64,
    pub command: RefereeCommand,
    pub command_counter: u32,
    /// Simulator time of the command (s).
    pub command_time: f64,
    pub next_command: Option<RefereeCommand>,
    pub blue: TeamRecord,
    pub yellow: TeamRecord,
    pub blue_on_positive_half: bool,
    /// Ball placement target (m).
    pub designated_position: Option<Vec2>,
    /// Time left for the current set piece, placement or penalty (s).
    pub action_time_remaining: Option<f64>,
    /// The game events since play last started (why the game stands as it does).
    pub game_events: Vec<GameEvent>,
}

/// A team's account.
#[derive(Debug, Clone, PartialEq)]
pub struct TeamRecord {
    pub name: String,
    pub score: u32,
    pub goalkeeper: u32,
    pub fouls: u32,
    pub yellow_cards: u32,
    /// Time left on each running yellow card (s).
    pub card_times: Vec<f64>,
    pub placement_failures: u32,
    pub can_place_ball: bool,
    pub max_allowed_bots: u32,
    pub timeouts: u32,
    /// Timeout time left (s).
    pub timeout_time: f64,
}

/// What the referee saw and did, in the order it happened.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GameEvent {
    Goal {
        scored_by: TeamColor,
        time: f64,
        location: Vec2,
    },
    BallOut {
        last_touch: Option<TeamColor>,
        time: f64,
        location: Vec2,
        goal_line: bool,
    },
    NoProgress {
        time: f64,
        location: Vec2,
    },
    Foul(Foul),
    /// `team`'s fouls earned it a yellow card.
    YellowCard {
        team: TeamColor,
        time: f64,
    },
    PlacementSucceeded {
        by: TeamColor,
        time: f64,
        taken_s: f64,
        precision: f64,
        distance: f64,
    },
    PlacementFailed {
        by: TeamColor,
        time: f64,
        remaining: f64,
    },
    PenaltyFailed {
        by: TeamColor,
        time: f64,
        location: Vec2,
    },
}

impl GameEvent {
    pub fn time(&self) -> f64 {
        match *self {
            GameEvent::Goal { time, .. }
            | GameEvent::BallOut { time, .. }
            | GameEvent::NoProgress { time, .. }
            | GameEvent::YellowCard { time, .. }
            | GameEvent::PlacementSucceeded { time, .. }
            | GameEvent::PlacementFailed { time, .. }
            | GameEvent::PenaltyFailed { time, .. } => time,
            GameEvent::Foul(foul) => foul.time,
        }
    }
}

pub fn color(team: TeamColor) -> Color {
    match team {
        TeamColor::Blue => Color::Blue,
        TeamColor::Yellow => Color::Yellow,
    }
}

fn team_of(c: Color) -> TeamColor {
    match c {
        Color::Blue => TeamColor::Blue,
        Color::Yellow => TeamColor::Yellow,
    }
}

/// The truth the controller follows at each step.
#[derive(Debug, Clone, Copy)]
pub struct Step<'a> {
    pub now: f64,
    pub ball: &'a Ball,
    pub robots: &'a [Robot],
    pub touches: &'a [BallTouch],
    /// The robots stand as the prepared kickoff or penalty asks (the simulator judges): it is
    /// only started then, as a human referee would, or `KICKOFF_READY_WAIT` after its delay at
    /// the latest.
    pub formation_ready: bool,
}

#[derive(Debug, Clone)]
pub struct GameController {
    settings: RefereeSettings,
    field: Field,
    ball_radius: f64,
    robot_radius: f64,
    stage: Stage,
    stage_end: f64,
    blue_on_positive_half: bool,
    command: RefereeCommand,
    previous_command: RefereeCommand,
    command_counter: u32,
    command_time: f64,
    next_command: Option<RefereeCommand>,
    phase: Phase,
    blue: TeamRecord,
    yellow: TeamRecord,
    last_touch: Option<(TeamColor, u32)>,
    progress_anchor: (Vec2, f64),
    changed: bool,
    last_sent: Option<f64>,
    last_update: f64,
    events: Vec<GameEvent>,
    /// Index into `events` of the first event since play last started.
    events_since_play: usize,
    /// When each team's newest yellow card came (s).
    newest_card: [Option<f64>; 2],
    fouls: FoulWatch,
}

impl GameController {
    /// A game about to start: the first kickoff is being prepared (the ball must be at the
    /// centre).
    pub fn new(settings: RefereeSettings, field: Field, ball_radius: f64, robot_radius: f64) -> GameController {
        let first = settings.first_kickoff;
        let record = |name: &str| TeamRecord {
            name: name.to_string(),
            score: 0,
            goalkeeper: 0,
            fouls: 0,
            yellow_cards: 0,
            card_times: Vec::new(),
            placement_failures: 0,
            can_place_ball: true,
            max_allowed_bots: settings.robots_per_team,
            timeouts: settings.rules.timeouts,
            timeout_time: settings.rules.timeout_total_s,
        };
        let mut controller = GameController {
            blue: record(&settings.blue_name),
            yellow: record(&settings.yellow_name),
            phase: Phase::Timed {
                until: settings.kickoff_delay,
                next: Restart::NormalStart,
            },
            stage: Stage::FirstHalf,
            stage_end: settings.rules.half_duration_s,
            blue_on_positive_half: settings.blue_on_positive_half,
            field,
            ball_radius,
            robot_radius,
            command: RefereeCommand::PrepareKickoff(color(first)),
            previous_command: RefereeCommand::Halt,
            command_counter: 0,
            command_time: 0.0,
            next_command: Some(RefereeCommand::NormalStart),
            last_touch: None,
            progress_anchor: (Vec2::zeros(), 0.0),
            changed: true,
            last_sent: None,
            last_update: 0.0,
            events: Vec::new(),
            events_since_play: 0,
            newest_card: [None; 2],
            fouls: FoulWatch::new(field, robot_radius),
            settings,
        };
        controller.blue.can_place_ball = controller.settings.rules.blue_places_ball;
        controller.yellow.can_place_ball = controller.settings.rules.yellow_places_ball;
        controller
    }

    pub fn command(&self) -> RefereeCommand {
        self.command
    }

    pub fn previous_command(&self) -> RefereeCommand {
        self.previous_command
    }

    pub fn stage(&self) -> Stage {
        self.stage
    }

    pub fn score(&self, team: TeamColor) -> u32 {
        self.record(team).score
    }

    pub fn record(&self, team: TeamColor) -> &TeamRecord {
        match team {
            TeamColor::Blue => &self.blue,
            TeamColor::Yellow => &self.yellow,
        }
    }

    fn record_mut(&mut self, team: TeamColor) -> &mut TeamRecord {
        match team {
            TeamColor::Blue => &mut self.blue,
            TeamColor::Yellow => &mut self.yellow,
        }
    }

    /// Whether blue defends the goal at positive x now (the teams change sides at halftime).
    pub fn blue_on_positive_half(&self) -> bool {
        self.blue_on_positive_half
    }

    /// Whether a kickoff, free kick or penalty is waiting to be taken (opponents keep their
    /// distance).
    pub fn set_piece_pending(&self) -> bool {
        matches!(self.phase, Phase::SetPiece { .. })
    }

    /// Whether a penalty is under way (after its NORMAL_START, until it ends).
    pub fn penalty_running(&self) -> bool {
        matches!(self.phase, Phase::Penalty { .. })
    }

    pub fn next_command(&self) -> Option<RefereeCommand> {
        self.next_command
    }

    /// The ball placement target while a team places the ball.
    pub fn designated_position(&self) -> Option<Vec2> {
        match self.phase {
            Phase::Placement { spot, .. } => Some(spot),
            _ => None,
        }
    }

    /// Everything the referee saw and did so far.
    pub fn events(&self) -> &[GameEvent] {
        &self.events
    }

    /// The referee state in the stack's terms.
    pub fn game_state(&self) -> GameState {
        GameState {
            command: self.command,
            previous_command: self.previous_command,
            command_counter: self.command_counter,
            stage: self.stage.to_wire(),
            blue_score: self.blue.score,
            yellow_score: self.yellow.score,
            blue_goalkeeper: self.blue.goalkeeper as u8,
            yellow_goalkeeper: self.yellow.goalkeeper as u8,
            designated_position: self.designated_position(),
            blue_on_positive_half: Some(self.blue_on_positive_half),
            blue_max_robots: self.blue.max_allowed_bots.min(u32::from(u8::MAX)) as u8,
            yellow_max_robots: self.yellow.max_allowed_bots.min(u32::from(u8::MAX)) as u8,
            received: true,
        }
    }

    /// Follows the game one step; returns what the referee does to the ball.
    pub fn update(&mut self, step: Step<'_>) -> Option<RefereeAction> {
        let now = step.now;
        let dt = (now - self.last_update).max(0.0);
        self.last_update = now;
        if let Some(&touch) = step.touches.last() {
            self.last_touch = Some((touch.team, touch.id));
        }
        self.run_clocks(dt);
        if let Some(action) = self.follow_stage(now) {
            return Some(action);
        }
        if self.watching_fouls() {
            let rules = self.foul_rules(now);
            let truth = Truth {
                ball: step.ball.pos,
                robots: step.robots,
                touches: step.touches,
            };
            // Every foul of the step is counted; the first that stops play restarts it.
            let mut action = None;
            for foul in self.fouls.observe(&rules, truth) {
                let restart = self.call_foul(foul, step.ball.pos);
                action = action.or(restart);
            }
            if action.is_some() {
                return action;
            }
        }
        let ball = step.ball.pos;
        match self.phase {
            Phase::Timed { until, next } => {
                let kickoff_waits = matches!(
                    self.command,
                    RefereeCommand::PrepareKickoff(_) | RefereeCommand::PreparePenalty(_)
                ) && !step.formation_ready
                    && now < until + KICKOFF_READY_WAIT;
                if now >= until && !kickoff_waits {
                    return self.restart(next, now, ball);
                }
                None
            }
            Phase::Placement { .. } => self.follow_placement(step),
            Phase::SetPiece { spot, deadline, .. } => {
                if (ball - spot).norm() > BALL_MOVED_DISTANCE {
                    self.fouls.set_piece_taken(self.last_touch);
                    self.start_running(now, ball);
                } else if now >= deadline {
                    self.issue(RefereeCommand::ForceStart, now);
                    self.start_running(now, ball);
                }
                None
            }
            Phase::Penalty { .. } => self.follow_penalty(step),
            Phase::Running => self.watch_play(now, step.ball),
            Phase::Held | Phase::Timeout { .. } | Phase::Break { .. } | Phase::Over => None,
        }
    }

    /// Yellow cards run while the game does; a timeout uses its team's time.
    fn run_clocks(&mut self, dt: f64) {
        let game_runs = matches!(
            self.phase,
            Phase::Running | Phase::SetPiece { .. } | Phase::Penalty { .. }
        );
        let robots = self.settings.robots_per_team;
        for team in [TeamColor::Blue, TeamColor::Yellow] {
            let record = self.record_mut(team);
            if game_runs {
                for t in &mut record.card_times {
                    *t -= dt;
                }
                record.card_times.retain(|t| *t > 0.0);
            }
            record.max_allowed_bots = robots.saturating_sub(record.card_times.len() as u32);
        }
        if let Phase::Timeout { team, resume } = self.phase {
            let record = self.record_mut(team);
            record.timeout_time = (record.timeout_time - dt).max(0.0);
            if record.timeout_time <= 0.0 {
                self.stop_then(resume, self.last_update);
            }
        }
    }

    /// The end of a half: halftime, the second half's kickoff, the end of the match.
    fn follow_stage(&mut self, now: f64) -> Option<RefereeAction> {
        match (self.stage, self.phase) {
            (Stage::FirstHalf, _) if now >= self.stage_end => {
                self.stage = Stage::HalfTime;
                self.stage_end = now + self.settings.rules.halftime_s;
                self.issue(RefereeCommand::Halt, now);
                self.next_command = None;
                self.phase = Phase::Break { until: self.stage_end };
                None
            }
            // The break ends on time whatever the operator did during it.
            (Stage::HalfTime, _) if now >= self.stage_end => {
                self.stage = Stage::SecondHalf;
                self.stage_end = now + self.settings.rules.half_duration_s;
                self.blue_on_positive_half = !self.blue_on_positive_half;
                self.last_touch = None;
                self.prepare_kickoff(self.settings.first_kickoff.other(), now);
                Some(RefereeAction::ChangeSides)
            }
            (Stage::SecondHalf, _) if now >= self.stage_end => {
                self.stage = Stage::PostGame;
                self.issue(RefereeCommand::Halt, now);
                self.next_command = None;
                self.phase = Phase::Over;
                None
            }
            _ => None,
        }
    }

    fn watching_fouls(&self) -> bool {
        self.settings.rules.fouls
            && !matches!(
                self.phase,
                Phase::Held | Phase::Timeout { .. } | Phase::Break { .. } | Phase::Over
            )
            && self.command != RefereeCommand::Halt
    }

    fn foul_rules(&self, now: f64) -> Rules {
        let keep_off = match self.phase {
            Phase::SetPiece { taker, .. } => Some(taker.other()),
            Phase::Timed { .. } => match self.command {
                RefereeCommand::PrepareKickoff(c) | RefereeCommand::PreparePenalty(c) => Some(team_of(c).other()),
                _ => None,
            },
            _ => None,
        };
        let placement = match self.phase {
            Phase::Placement { team, spot, .. } => Some((team, spot)),
            _ => None,
        };
        Rules {
            now,
            command_counter: self.command_counter,
            since_command: now - self.command_time,
            stop: self.command == RefereeCommand::Stop,
            keep_off,
            placement,
            in_play: matches!(self.phase, Phase::Running | Phase::Penalty { .. }),
            blue_keeper: self.blue.goalkeeper,
            yellow_keeper: self.yellow.goalkeeper,
            blue_on_positive_half: self.blue_on_positive_half,
            allowed: [self.blue.max_allowed_bots, self.yellow.max_allowed_bots],
            cards: [self.blue.yellow_cards, self.yellow.yellow_cards],
            newest_card: self.newest_card,
        }
    }

    /// Counts the foul (every `fouls_per_yellow_card` of a team earn a card) and stops play
    /// for the fouls that stop it.
    fn call_foul(&mut self, foul: Foul, ball: Vec2) -> Option<RefereeAction> {
        self.events.push(GameEvent::Foul(foul));
        let per_card = self.settings.rules.fouls_per_yellow_card;
        let card_s = self.settings.rules.yellow_card_s;
        let record = self.record_mut(foul.by);
        record.fouls += 1;
        if record.fouls.is_multiple_of(per_card) {
            record.yellow_cards += 1;
            record.card_times.push(card_s);
            let i = usize::from(foul.by == TeamColor::Yellow);
            self.newest_card[i] = Some(foul.time);
            self.events.push(GameEvent::YellowCard {
                team: foul.by,
                time: foul.time,
            });
            self.changed = true;
        }
        if !foul.kind.stops_play() || !matches!(self.phase, Phase::Running | Phase::Penalty { .. }) {
            return None;
        }
        let other = foul.by.other();
        if foul.kind == FoulKind::DefenderInDefenseArea {
            return self.award_penalty(other, foul.time);
        }
        let spot = self.free_kick_spot(ball);
        self.award_free_kick(other, spot, foul.time)
    }

    /// An operator request at `now`.
    pub fn request(&mut self, request: OperatorRequest, now: f64, ball: Vec2) -> Option<RefereeAction> {
        // The clocks have run up to now in the phase before the request.
        self.run_clocks((now - self.last_update).max(0.0));
        self.last_update = self.last_update.max(now);
        let next_before = self.next_command.take();
        match request {
            OperatorRequest::Halt => {
                self.issue(RefereeCommand::Halt, now);
                self.phase = Phase::Held;
            }
            OperatorRequest::Stop => {
                self.issue(RefereeCommand::Stop, now);
                self.phase = Phase::Held;
            }
            OperatorRequest::ForceStart => {
                self.issue(RefereeCommand::ForceStart, now);
                self.start_running(now, ball);
            }
            OperatorRequest::NormalStart => {
                return self.restart(Restart::NormalStart, now, ball);
            }
            OperatorRequest::FreeKick(team) => {
                self.issue(RefereeCommand::DirectFree(color(team)), now);
                self.start_set_piece(team, now, ball);
            }
            OperatorRequest::IndirectFreeKick(team) => {
                self.issue(RefereeCommand::IndirectFree(color(team)), now);
                self.start_set_piece(team, now, ball);
            }
            OperatorRequest::Kickoff(team) => {
                self.prepare_kickoff(team, now);
                return Some(RefereeAction::PlaceBall(Vec2::zeros()));
            }
            OperatorRequest::Penalty(team) => return self.award_penalty(team, now),
            OperatorRequest::Place { team, spot } => {
                let spot = self.field.clamp(spot, FREE_KICK_LINE_DISTANCE);
                return self.begin_placement(
                    team,
                    Restart::FreeKick {
                        team,
                        spot,
                        direct: true,
                    },
                    spot,
                    now,
                    ball,
                );
            }
            OperatorRequest::Timeout(team) => {
                let resume = self.resumption();
                let record = self.record_mut(team);
                if record.timeouts > 0 && record.timeout_time > 0.0 {
                    record.timeouts -= 1;
                    self.issue(RefereeCommand::Timeout(color(team)), now);
                    self.phase = Phase::Timeout { team, resume };
                } else {
                    // Refused: the game goes on as it was.
                    self.next_command = next_before;
                }
            }
        }
        None
    }

    /// How the game goes on after an interruption (a timeout) of the current phase.
    fn resumption(&self) -> Restart {
        match self.phase {
            Phase::Timed { next, .. } => next,
            Phase::Placement { kick, .. } => kick,
            Phase::SetPiece { spot, taker, .. } => match self.command {
                RefereeCommand::IndirectFree(_) => Restart::FreeKick {
                    team: taker,
                    spot,
                    direct: false,
                },
                RefereeCommand::DirectFree(_) => Restart::FreeKick {
                    team: taker,
                    spot,
                    direct: true,
                },
                _ => Restart::Kickoff(taker),
            },
            Phase::Timeout { resume, .. } => resume,
            Phase::Running | Phase::Penalty { .. } | Phase::Held | Phase::Break { .. } | Phase::Over => {
                Restart::ForceStart
            }
        }
    }

    /// The packet due at `now`: on every change, else at the packet rate.
    pub fn take_due_packet(&mut self, now: f64) -> Option<RefereeSnapshot> {
        let period = 1.0 / self.settings.packet_rate_hz;
        let due = self.changed || self.last_sent.is_none_or(|sent| now - sent >= period - 1e-9);
        if !due {
            return None;
        }
        self.changed = false;
        self.last_sent = Some(now);
        Some(self.snapshot(now))
    }

    pub fn snapshot(&self, now: f64) -> RefereeSnapshot {
        RefereeSnapshot {
            time: now,
            stage: self.stage,
            stage_time_left: self.stage_end - now,
            command: self.command,
            command_counter: self.command_counter,
            command_time: self.command_time,
            next_command: self.next_command,
            blue: self.blue.clone(),
            yellow: self.yellow.clone(),
            blue_on_positive_half: self.blue_on_positive_half,
            designated_position: self.designated_position(),
            action_time_remaining: match self.phase {
                Phase::SetPiece { deadline, .. }
                | Phase::Placement { deadline, .. }
                | Phase::Penalty { deadline, .. } => Some((deadline - now).max(0.0)),
                _ => None,
            },
            game_events: self.events[self.events_since_play..].to_vec(),
        }
    }

    fn issue(&mut self, command: RefereeCommand, now: f64) {
        self.previous_command = self.command;
        self.command = command;
        self.command_counter = self.command_counter.wrapping_add(1);
        self.command_time = now;
        self.changed = true;
        if matches!(
            command,
            RefereeCommand::NormalStart
                | RefereeCommand::ForceStart
                | RefereeCommand::DirectFree(_)
                | RefereeCommand::IndirectFree(_)
        ) {
            self.events_since_play = self.events.len();
        }
        // A kicker's second touch counts only until the next command.
        self.fouls.set_piece_taken(None);
    }

    /// Goes on with `restart` now.
    fn restart(&mut self, restart: Restart, now: f64, ball: Vec2) -> Option<RefereeAction> {
        self.next_command = None;
        match restart {
            Restart::NormalStart => {
                let prepared = self.command;
                self.issue(RefereeCommand::NormalStart, now);
                // A ball pushed off its spot while the teams formed up is put back on it.
                let (spot, action) = match prepared {
                    RefereeCommand::PrepareKickoff(_) => self.back_on(Vec2::zeros(), ball),
                    RefereeCommand::PreparePenalty(c) => self.back_on(self.penalty_mark(team_of(c)), ball),
                    _ => (ball, None),
                };
                match prepared {
                    RefereeCommand::PrepareKickoff(c) => self.start_set_piece(team_of(c), now, spot),
                    RefereeCommand::PreparePenalty(c) => {
                        self.phase = Phase::Penalty {
                            taker: team_of(c),
                            mark: spot,
                            deadline: now + self.settings.rules.penalty_time_s,
                            moved: false,
                        };
                    }
                    _ => self.start_running(now, ball),
                }
                return action;
            }
            Restart::ForceStart => {
                self.issue(RefereeCommand::ForceStart, now);
                self.start_running(now, ball);
            }
            Restart::Kickoff(team) => self.prepare_kickoff(team, now),
            Restart::FreeKick { team, spot, direct } => {
                if self.placed(ball, spot) {
                    self.issue(restart.command(), now);
                    self.start_set_piece(team, now, ball);
                } else {
                    return self.begin_placement(team, Restart::FreeKick { team, spot, direct }, spot, now, ball);
                }
            }
            Restart::Penalty(team) => {
                self.issue(RefereeCommand::PreparePenalty(color(team)), now);
                self.next_command = Some(RefereeCommand::NormalStart);
                self.phase = Phase::Timed {
                    until: now + self.settings.kickoff_delay,
                    next: Restart::NormalStart,
                };
            }
        }
        None
    }

    fn placed(&self, ball: Vec2, spot: Vec2) -> bool {
        (ball - spot).norm() <= PLACEMENT_TOLERANCE
    }

    fn can_place(&self, team: TeamColor) -> bool {
        let record = self.record(team);
        self.settings.rules.ball_placement == BallPlacement::Teams
            && record.can_place_ball
            && record.placement_failures < self.settings.rules.placement_failures_limit
    }

    /// Asks `team` to place the ball for `kick`; a team that cannot place is skipped (the
    /// other one places, the kick stays `team`'s); when neither can, the controller places it.
    fn begin_placement(
        &mut self,
        team: TeamColor,
        kick: Restart,
        spot: Vec2,
        now: f64,
        ball: Vec2,
    ) -> Option<RefereeAction> {
        let placer = [team, team.other()].into_iter().find(|t| self.can_place(*t));
        let Some(placer) = placer else {
            return self.place_automatically(kick, spot, now);
        };
        self.issue(RefereeCommand::BallPlacement(color(placer)), now);
        self.next_command = Some(kick.command());
        self.phase = Phase::Placement {
            team: placer,
            kick,
            spot,
            from: ball,
            started: now,
            deadline: now + self.settings.rules.placement_time_s,
            other_tried: placer != team,
        };
        None
    }

    /// The controller puts the ball on the spot and gives the robots STOP to get clear.
    fn place_automatically(&mut self, kick: Restart, spot: Vec2, now: f64) -> Option<RefereeAction> {
        self.stop_then(kick, now);
        Some(RefereeAction::PlaceBall(spot))
    }

    fn follow_placement(&mut self, step: Step<'_>) -> Option<RefereeAction> {
        let Phase::Placement {
            team,
            kick,
            spot,
            from,
            started,
            deadline,
            other_tried,
        } = self.phase
        else {
            return None;
        };
        let now = step.now;
        let ball = step.ball;
        let clear = step
            .robots
            .iter()
            .filter(|r| r.present && r.team == team)
            .all(|r| (r.pos - ball.pos).norm() - self.robot_radius >= PLACED_CLEARANCE);
        let precision = (ball.pos - spot).norm();
        if precision <= PLACEMENT_TOLERANCE && ball.vel.norm() < PLACED_BALL_SPEED && ball.z < 0.01 && clear {
            self.events.push(GameEvent::PlacementSucceeded {
                by: team,
                time: now,
                taken_s: now - started,
                precision,
                distance: (spot - from).norm(),
            });
            self.stop_then(kick, now);
            return None;
        }
        if now < deadline {
            return None;
        }
        self.events.push(GameEvent::PlacementFailed {
            by: team,
            time: now,
            remaining: precision,
        });
        self.record_mut(team).placement_failures += 1;
        let other = team.other();
        if !other_tried && self.can_place(other) {
            // A failed placement hands the kick to the other team, which places it.
            let kick = with_taker(kick, other);
            self.issue(RefereeCommand::BallPlacement(color(other)), now);
            self.next_command = Some(kick.command());
            self.phase = Phase::Placement {
                team: other,
                kick,
                spot,
                from: ball.pos,
                started: now,
                deadline: now + self.settings.rules.placement_time_s,
                other_tried: true,
            };
            None
        } else {
            self.place_automatically(kick, spot, now)
        }
    }

    fn follow_penalty(&mut self, step: Step<'_>) -> Option<RefereeAction> {
        let Phase::Penalty {
            taker,
            mark,
            deadline,
            moved,
        } = self.phase
        else {
            return None;
        };
        let now = step.now;
        let ball = step.ball;
        if let Some(action) = self.watch_goal_and_out(now, ball, true) {
            return Some(action);
        }
        if !matches!(self.phase, Phase::Penalty { .. }) {
            return None;
        }
        let moved = moved || (ball.pos - mark).norm() > BALL_MOVED_DISTANCE;
        let held = matches!(ball.motion, crate::physics::BallMotion::Held { .. });
        let stopped = moved && !held && ball.vel.norm() < PENALTY_STOPPED_SPEED;
        if stopped || now >= deadline {
            self.events.push(GameEvent::PenaltyFailed {
                by: taker,
                time: now,
                location: ball.pos,
            });
            let spot = self.free_kick_spot(ball.pos);
            return self.award_free_kick(taker.other(), spot, now);
        }
        self.phase = Phase::Penalty {
            taker,
            mark,
            deadline,
            moved,
        };
        None
    }

    fn prepare_kickoff(&mut self, team: TeamColor, now: f64) {
        self.issue(RefereeCommand::PrepareKickoff(color(team)), now);
        self.next_command = Some(RefereeCommand::NormalStart);
        self.phase = Phase::Timed {
            until: now + self.settings.kickoff_delay,
            next: Restart::NormalStart,
        };
    }

    fn start_set_piece(&mut self, taker: TeamColor, now: f64, ball: Vec2) {
        self.phase = Phase::SetPiece {
            spot: ball,
            deadline: now + self.settings.free_kick_timeout,
            taker,
        };
    }

    fn start_running(&mut self, now: f64, ball: Vec2) {
        self.phase = Phase::Running;
        self.progress_anchor = (ball, now);
    }

    /// STOP now, then `next` after the stop duration.
    fn stop_then(&mut self, next: Restart, now: f64) {
        self.issue(RefereeCommand::Stop, now);
        self.next_command = Some(next.command());
        self.phase = Phase::Timed {
            until: now + self.settings.stop_duration,
            next,
        };
    }

    /// A free kick for `team` from `spot`: STOP, and the ball placed (by a team, or at once by
    /// the controller when it places automatically).
    fn award_free_kick(&mut self, team: TeamColor, spot: Vec2, now: f64) -> Option<RefereeAction> {
        self.stop_then(
            Restart::FreeKick {
                team,
                spot,
                direct: true,
            },
            now,
        );
        self.last_touch = None;
        if self.settings.rules.ball_placement == BallPlacement::Automatic {
            return Some(RefereeAction::PlaceBall(spot));
        }
        None
    }

    /// A penalty for `team`: STOP, the ball on the mark in front of the goal it attacks.
    fn award_penalty(&mut self, team: TeamColor, now: f64) -> Option<RefereeAction> {
        let mark = self.penalty_mark(team);
        self.stop_then(Restart::Penalty(team), now);
        self.last_touch = None;
        Some(RefereeAction::PlaceBall(mark))
    }

    /// The penalty mark in front of the goal `team` attacks.
    fn penalty_mark(&self, team: TeamColor) -> Vec2 {
        let attacked_sign = if (team == TeamColor::Blue) == self.blue_on_positive_half {
            -1.0
        } else {
            1.0
        };
        Vec2::new(
            attacked_sign * (self.field.half_length() - self.field.goal_center_to_penalty_mark),
            0.0,
        )
    }

    /// The ball's spot for a set piece, and the placement that puts it back there when it
    /// was pushed off.
    fn back_on(&self, spot: Vec2, ball: Vec2) -> (Vec2, Option<RefereeAction>) {
        if (ball - spot).norm() > BALL_MOVED_DISTANCE {
            (spot, Some(RefereeAction::PlaceBall(spot)))
        } else {
            (ball, None)
        }
    }

    /// Where a free kick for a foul at `ball` is taken: inside the field lines and outside both
    /// defense areas.
    fn free_kick_spot(&self, ball: Vec2) -> Vec2 {
        let mut spot = self.field.clamp(ball, FREE_KICK_LINE_DISTANCE);
        let margin = FREE_KICK_DEFENSE_AREA_DISTANCE;
        if self.field.in_our_defense_area(spot, margin) || self.field.in_their_defense_area(spot, margin) {
            let x = self.field.half_length() - self.field.defense_depth - margin;
            spot.x = x.copysign(spot.x);
        }
        spot
    }

    fn watch_play(&mut self, now: f64, ball: &Ball) -> Option<RefereeAction> {
        if let Some(action) = self.watch_goal_and_out(now, ball, false) {
            return Some(action);
        }
        if self.phase != Phase::Running {
            return None;
        }
        let (anchor, since) = self.progress_anchor;
        if (ball.pos - anchor).norm() > NO_PROGRESS_DISTANCE {
            self.progress_anchor = (ball.pos, now);
        } else if now - since > self.settings.rules.no_progress_s {
            self.events.push(GameEvent::NoProgress {
                time: now,
                location: ball.pos,
            });
            self.stop_then(Restart::ForceStart, now);
        }
        None
    }

    /// Goals and balls out; `penalty`: a ball out ends the penalty, it is not restarted as an out.
    fn watch_goal_and_out(&mut self, now: f64, ball: &Ball, penalty: bool) -> Option<RefereeAction> {
        let half_length = self.field.half_length();
        let half_width = self.field.half_width();
        let pos = ball.pos;
        let beyond_goal_line = pos.x.abs() > half_length + self.ball_radius;
        let beyond_touch_line = pos.y.abs() > half_width + self.ball_radius;
        if beyond_goal_line && pos.y.abs() < self.field.goal_width / 2.0 && ball.z < self.field.goal_height {
            // The team defending this goal concedes.
            let positive_goal = pos.x > 0.0;
            let defender = if positive_goal == self.blue_on_positive_half {
                TeamColor::Blue
            } else {
                TeamColor::Yellow
            };
            let scorer = defender.other();
            self.record_mut(scorer).score += 1;
            self.events.push(GameEvent::Goal {
                scored_by: scorer,
                time: now,
                location: pos,
            });
            self.stop_then(Restart::Kickoff(defender), now);
            self.last_touch = None;
            return Some(RefereeAction::PlaceBall(Vec2::zeros()));
        }
        if !(beyond_goal_line || beyond_touch_line) {
            return None;
        }
        if penalty {
            if let Phase::Penalty { taker, .. } = self.phase {
                self.events.push(GameEvent::PenaltyFailed {
                    by: taker,
                    time: now,
                    location: pos,
                });
                let spot = self.free_kick_spot(pos);
                return self.award_free_kick(taker.other(), spot, now);
            }
        }
        let spot = if beyond_goal_line {
            Vec2::new(
                (half_length - FREE_KICK_LINE_DISTANCE).copysign(pos.x),
                (half_width - FREE_KICK_LINE_DISTANCE).copysign(pos.y),
            )
        } else {
            let limit = half_length - FREE_KICK_LINE_DISTANCE;
            Vec2::new(
                pos.x.clamp(-limit, limit),
                (half_width - FREE_KICK_LINE_DISTANCE).copysign(pos.y),
            )
        };
        let last_touch = self.last_touch.map(|(team, _)| team);
        let kicker = match last_touch {
            Some(team) => team.other(),
            // Nobody touched it: the team whose half it left gets the ball.
            None => {
                if (pos.x > 0.0) == self.blue_on_positive_half {
                    TeamColor::Blue
                } else {
                    TeamColor::Yellow
                }
            }
        };
        self.events.push(GameEvent::BallOut {
            last_touch,
            time: now,
            location: pos,
            goal_line: beyond_goal_line,
        });
        self.award_free_kick(kicker, spot, now)
    }
}

/// `kick` taken by `team` instead.
fn with_taker(kick: Restart, team: TeamColor) -> Restart {
    match kick {
        Restart::FreeKick { spot, direct, .. } => Restart::FreeKick { team, spot, direct },
        other => other,
    }
}

#[cfg(test)]
mod tests;
