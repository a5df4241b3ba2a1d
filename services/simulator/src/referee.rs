//! The built-in game controller: a minimal automatic referee. It starts the game with a
//! kickoff, counts goals, restarts after a ball out with a free kick for the team that did not
//! touch it last, forces a start when a set piece is not taken in time, and takes operator
//! requests. Its state is sent as `Referee` packets (see `wire`).

use domain::game::{Color, GameState, RefereeCommand};
use domain::rules::BALL_MOVED_DISTANCE;
use domain::{Field, Vec2};
use stack_config::TeamColor;

/// `Referee.Stage` NORMAL_FIRST_HALF: the only stage this controller plays.
pub const STAGE_NORMAL_FIRST_HALF: i32 = 1;
/// Distance of a free kick spot from the touch line and the goal line after a ball out.
const FREE_KICK_LINE_DISTANCE: f64 = 0.2;
/// Without the ball moving this far for `NO_PROGRESS_S`, the game is restarted.
const NO_PROGRESS_DISTANCE: f64 = 0.1;
const NO_PROGRESS_S: f64 = 15.0;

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
    pub blue_on_positive_half: bool,
    /// Length of the (only) half, for `stage_time_left`.
    pub half_duration: f64,
}

/// What an operator at the game controller can ask for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OperatorRequest {
    Halt,
    Stop,
    ForceStart,
    NormalStart,
    /// A direct free kick for the team, from where the ball lies.
    FreeKick(TeamColor),
    /// Ball to the centre and PREPARE_KICKOFF for the team.
    Kickoff(TeamColor),
}

impl OperatorRequest {
    /// The operator's words, as `supervisor referee` sends them: `halt`, `stop`, `force-start`,
    /// `normal-start`, `free-kick blue|yellow`, `kickoff blue|yellow`.
    pub fn parse(text: &str) -> Result<OperatorRequest, String> {
        let words: Vec<&str> = text.split_whitespace().collect();
        let team = |word: Option<&&str>| match word.copied() {
            Some("blue") => Ok(TeamColor::Blue),
            Some("yellow") => Ok(TeamColor::Yellow),
            other => Err(format!(
                "expected a team, blue or yellow, got {:?}",
                other.unwrap_or("")
            )),
        };
        match words.first().copied() {
            Some("halt") if words.len() == 1 => Ok(OperatorRequest::Halt),
            Some("stop") if words.len() == 1 => Ok(OperatorRequest::Stop),
            Some("force-start") if words.len() == 1 => Ok(OperatorRequest::ForceStart),
            Some("normal-start") if words.len() == 1 => Ok(OperatorRequest::NormalStart),
            Some("free-kick") if words.len() == 2 => team(words.get(1)).map(OperatorRequest::FreeKick),
            Some("kickoff") if words.len() == 2 => team(words.get(1)).map(OperatorRequest::Kickoff),
            _ => Err(format!(
                "unknown operator request {text:?}: halt, stop, force-start, normal-start, free-kick TEAM, kickoff TEAM"
            )),
        }
    }
}

#[cfg(test)]
mod operator_tests {
    use super::*;

    #[test]
    fn the_operators_words_name_each_request() {
        let cases = [
            ("halt", Ok(OperatorRequest::Halt)),
            ("stop", Ok(OperatorRequest::Stop)),
            ("force-start", Ok(OperatorRequest::ForceStart)),
            ("normal-start", Ok(OperatorRequest::NormalStart)),
            ("free-kick yellow", Ok(OperatorRequest::FreeKick(TeamColor::Yellow))),
            (" kickoff  blue ", Ok(OperatorRequest::Kickoff(TeamColor::Blue))),
        ];
        for (text, expect) in cases {
            assert_eq!(OperatorRequest::parse(text), expect, "{text}");
        }
        for bad in ["", "halt now", "free-kick", "free-kick red", "goal"] {
            assert!(OperatorRequest::parse(bad).is_err(), "{bad}");
        }
    }
}

/// What the controller is waiting for.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// Issue `next` at `until`.
    Timed { until: f64, next: RefereeCommand },
    /// A kickoff or free kick: taken when the ball leaves `spot`; FORCE_START at `deadline`.
    SetPiece { spot: Vec2, deadline: f64 },
    /// The ball is in play: watch for goals, balls out and a lack of progress.
    Running,
    /// Stays until an operator request (HALT or STOP by the operator).
    Held,
}

/// Something the referee does to the game besides commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RefereeAction {
    /// Place the ball here, at rest (the game controller's automatic ball placement).
    PlaceBall(Vec2),
}

/// The referee's state as it goes on the wire.
#[derive(Debug, Clone, PartialEq)]
pub struct RefereeSnapshot {
    /// Simulator time of this packet (s).
    pub time: f64,
    pub stage_time_left: f64,
    pub command: RefereeCommand,
    pub command_counter: u32,
    /// Simulator time of the command (s).
    pub command_time: f64,
    pub next_command: Option<RefereeCommand>,
    pub blue: TeamRecord,
    pub yellow: TeamRecord,
    pub blue_on_positive_half: bool,
    /// Time left to take the current set piece (s).
    pub action_time_remaining: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TeamRecord {
    pub name: String,
    pub score: u32,
    pub goalkeeper: u32,
}

/// A goal or a ball out, for tests and logs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GameEvent {
    Goal { scored_by: TeamColor, time: f64 },
    BallOut { last_touch: Option<TeamColor>, time: f64 },
    NoProgress { time: f64 },
}

#[derive(Debug, Clone)]
pub struct GameController {
    settings: RefereeSettings,
    field: Field,
    ball_radius: f64,
    command: RefereeCommand,
    previous_command: RefereeCommand,
    command_counter: u32,
    command_time: f64,
    next_command: Option<RefereeCommand>,
    phase: Phase,
    blue: TeamRecord,
    yellow: TeamRecord,
    last_touch: Option<TeamColor>,
    progress_anchor: (Vec2, f64),
    changed: bool,
    last_sent: Option<f64>,
    events: Vec<GameEvent>,
    /// Every robot stands in its own half (`set_kickoff_ready`): a kickoff is only started
    /// then, as a human referee would, or `KICKOFF_READY_WAIT` after its delay at the latest.
    kickoff_ready: bool,
}

/// The longest a kickoff waits for the robots to reach their halves after its delay (s).
pub const KICKOFF_READY_WAIT: f64 = 8.0;

pub fn color(team: TeamColor) -> Color {
    match team {
        TeamColor::Blue => Color::Blue,
        TeamColor::Yellow => Color::Yellow,
    }
}

impl GameController {
    /// A game about to start: the first kickoff is being prepared (the ball must be at the
    /// centre).
    pub fn new(settings: RefereeSettings, field: Field, ball_radius: f64) -> GameController {
        let first = settings.first_kickoff;
        let record = |name: &str| TeamRecord {
            name: name.to_string(),
            score: 0,
            goalkeeper: 0,
        };
        GameController {
            blue: record(&settings.blue_name),
            yellow: record(&settings.yellow_name),
            phase: Phase::Timed {
                until: settings.kickoff_delay,
                next: RefereeCommand::NormalStart,
            },
            settings,
            field,
            ball_radius,
            command: RefereeCommand::PrepareKickoff(color(first)),
            previous_command: RefereeCommand::Halt,
            command_counter: 0,
            command_time: 0.0,
            next_command: Some(RefereeCommand::NormalStart),
            last_touch: None,
            progress_anchor: (Vec2::zeros(), 0.0),
            changed: true,
            last_sent: None,
            events: Vec::new(),
            kickoff_ready: true,
        }
    }

    /// Whether every robot stands in its own half now (the simulator tells, every step).
    pub fn set_kickoff_ready(&mut self, ready: bool) {
        self.kickoff_ready = ready;
    }

    pub fn command(&self) -> RefereeCommand {
        self.command
    }

    pub fn previous_command(&self) -> RefereeCommand {
        self.previous_command
    }

    pub fn score(&self, team: TeamColor) -> u32 {
        match team {
            TeamColor::Blue => self.blue.score,
            TeamColor::Yellow => self.yellow.score,
        }
    }

    pub fn blue_on_positive_half(&self) -> bool {
        self.settings.blue_on_positive_half
    }

    /// Whether a kickoff or free kick is waiting to be taken (opponents keep their distance).
    pub fn set_piece_pending(&self) -> bool {
        matches!(self.phase, Phase::SetPiece { .. })
    }

    /// The goals and balls out so far.
    pub fn events(&self) -> &[GameEvent] {
        &self.events
    }

    /// The referee state in the stack's terms.
    pub fn game_state(&self) -> GameState {
        GameState {
            command: self.command,
            previous_command: self.previous_command,
            command_counter: self.command_counter,
            stage: STAGE_NORMAL_FIRST_HALF,
            blue_score: self.blue.score,
            yellow_score: self.yellow.score,
            blue_goalkeeper: self.blue.goalkeeper as u8,
            yellow_goalkeeper: self.yellow.goalkeeper as u8,
            designated_position: None,
            blue_on_positive_half: Some(self.settings.blue_on_positive_half),
            received: true,
        }
    }

    /// A robot of `team` touched the ball.
    pub fn ball_touched(&mut self, team: TeamColor) {
        self.last_touch = Some(team);
    }

    /// Follows the game at `now` with the ball where it is; returns what the referee does to
    /// the ball.
    pub fn update(&mut self, now: f64, ball: Vec2, ball_z: f64) -> Option<RefereeAction> {
        match self.phase {
            Phase::Timed { until, .. }
                if matches!(self.command, RefereeCommand::PrepareKickoff(_))
                    && !self.kickoff_ready
                    && now < until + KICKOFF_READY_WAIT =>
            {
                None
            }
            Phase::Timed { until, next } if now >= until => self.issue_automatic(next, now, ball),
            Phase::SetPiece { spot, deadline } => {
                if (ball - spot).norm() > BALL_MOVED_DISTANCE {
                    self.start_running(now, ball);
                    None
                } else if now >= deadline {
                    self.issue(RefereeCommand::ForceStart, now);
                    self.start_running(now, ball);
                    None
                } else {
                    None
                }
            }
            Phase::Running => self.watch_play(now, ball, ball_z),
            Phase::Timed { .. } | Phase::Held => None,
        }
    }

    /// An operator request at `now`.
    pub fn request(&mut self, request: OperatorRequest, now: f64, ball: Vec2) -> Option<RefereeAction> {
        self.next_command = None;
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
                let after_kickoff = matches!(self.command, RefereeCommand::PrepareKickoff(_));
                self.issue(RefereeCommand::NormalStart, now);
                if after_kickoff {
                    self.start_set_piece(now, ball);
                } else {
                    self.start_running(now, ball);
                }
            }
            OperatorRequest::FreeKick(team) => {
                self.issue(RefereeCommand::DirectFree(color(team)), now);
                self.start_set_piece(now, ball);
            }
            OperatorRequest::Kickoff(team) => {
                self.prepare_kickoff(team, now);
                return Some(RefereeAction::PlaceBall(Vec2::zeros()));
            }
        }
        None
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
            stage_time_left: self.settings.half_duration - now,
            command: self.command,
            command_counter: self.command_counter,
            command_time: self.command_time,
            next_command: self.next_command,
            blue: self.blue.clone(),
            yellow: self.yellow.clone(),
            blue_on_positive_half: self.settings.blue_on_positive_half,
            action_time_remaining: match self.phase {
                Phase::SetPiece { deadline, .. } => Some((deadline - now).max(0.0)),
                _ => None,
            },
        }
    }

    fn issue(&mut self, command: RefereeCommand, now: f64) {
        self.previous_command = self.command;
        self.command = command;
        self.command_counter = self.command_counter.wrapping_add(1);
        self.command_time = now;
        self.changed = true;
    }

    fn issue_automatic(&mut self, command: RefereeCommand, now: f64, ball: Vec2) -> Option<RefereeAction> {
        self.next_command = None;
        match command {
            RefereeCommand::PrepareKickoff(c) => self.prepare_kickoff(team_of(c), now),
            RefereeCommand::NormalStart | RefereeCommand::DirectFree(_) => {
                self.issue(command, now);
                self.start_set_piece(now, ball);
            }
            _ => {
                self.issue(command, now);
                self.start_running(now, ball);
            }
        }
        None
    }

    fn prepare_kickoff(&mut self, team: TeamColor, now: f64) {
        self.issue(RefereeCommand::PrepareKickoff(color(team)), now);
        self.next_command = Some(RefereeCommand::NormalStart);
        self.phase = Phase::Timed {
            until: now + self.settings.kickoff_delay,
            next: RefereeCommand::NormalStart,
        };
    }

    fn start_set_piece(&mut self, now: f64, ball: Vec2) {
        self.phase = Phase::SetPiece {
            spot: ball,
            deadline: now + self.settings.free_kick_timeout,
        };
    }

    fn start_running(&mut self, now: f64, ball: Vec2) {
        self.phase = Phase::Running;
        self.progress_anchor = (ball, now);
    }

    /// STOP now, then `next` after the stop duration.
    fn stop_then(&mut self, next: RefereeCommand, now: f64) {
        self.issue(RefereeCommand::Stop, now);
        self.next_command = Some(next);
        self.phase = Phase::Timed {
            until: now + self.settings.stop_duration,
            next,
        };
    }

    fn watch_play(&mut self, now: f64, ball: Vec2, ball_z: f64) -> Option<RefereeAction> {
        let half_length = self.field.half_length();
        let half_width = self.field.half_width();
        let beyond_goal_line = ball.x.abs() > half_length + self.ball_radius;
        let beyond_touch_line = ball.y.abs() > half_width + self.ball_radius;
        if beyond_goal_line && ball.y.abs() < self.field.goal_width / 2.0 && ball_z < self.field.goal_height {
            // The team defending this goal concedes.
            let positive_goal = ball.x > 0.0;
            let defender = if positive_goal == self.settings.blue_on_positive_half {
                TeamColor::Blue
            } else {
                TeamColor::Yellow
            };
            let scorer = defender.other();
            match scorer {
                TeamColor::Blue => self.blue.score += 1,
                TeamColor::Yellow => self.yellow.score += 1,
            }
            self.events.push(GameEvent::Goal {
                scored_by: scorer,
                time: now,
            });
            self.stop_then(RefereeCommand::PrepareKickoff(color(defender)), now);
            self.last_touch = None;
            return Some(RefereeAction::PlaceBall(Vec2::zeros()));
        }
        if beyond_goal_line || beyond_touch_line {
            let spot = if beyond_goal_line {
                Vec2::new(
                    (half_length - FREE_KICK_LINE_DISTANCE).copysign(ball.x),
                    (half_width - FREE_KICK_LINE_DISTANCE).copysign(ball.y),
                )
            } else {
                let limit = half_length - FREE_KICK_LINE_DISTANCE;
                Vec2::new(
                    ball.x.clamp(-limit, limit),
                    (half_width - FREE_KICK_LINE_DISTANCE).copysign(ball.y),
                )
            };
            let kicker = match self.last_touch {
                Some(team) => team.other(),
                // Nobody touched it: the team whose half it left gets the ball.
                None => {
                    if (ball.x > 0.0) == self.settings.blue_on_positive_half {
                        TeamColor::Blue
                    } else {
                        TeamColor::Yellow
                    }
                }
            };
            self.events.push(GameEvent::BallOut {
                last_touch: self.last_touch,
                time: now,
            });
            self.stop_then(RefereeCommand::DirectFree(color(kicker)), now);
            self.last_touch = None;
            return Some(RefereeAction::PlaceBall(spot));
        }
        let (anchor, since) = self.progress_anchor;
        if (ball - anchor).norm() > NO_PROGRESS_DISTANCE {
            self.progress_anchor = (ball, now);
        } else if now - since > NO_PROGRESS_S {
            self.events.push(GameEvent::NoProgress { time: now });
            self.stop_then(RefereeCommand::ForceStart, now);
        }
        None
    }
}

fn team_of(c: Color) -> TeamColor {
    match c {
        Color::Blue => TeamColor::Blue,
        Color::Yellow => TeamColor::Yellow,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stack_config::Division;

    fn controller() -> GameController {
        let settings = RefereeSettings {
            kickoff_delay: 2.0,
            stop_duration: 2.0,
            free_kick_timeout: 10.0,
            packet_rate_hz: 10.0,
            first_kickoff: TeamColor::Yellow,
            blue_name: "B".into(),
            yellow_name: "Y".into(),
            blue_on_positive_half: true,
            half_duration: 300.0,
        };
        GameController::new(
            settings,
            crate::field::for_division(Division::B),
            domain::rules::BALL_RADIUS,
        )
    }

    #[test]
    fn a_kickoff_waits_for_the_robots_to_reach_their_halves_but_not_forever() {
        let mut gc = controller();
        gc.set_kickoff_ready(false);
        gc.update(2.0, Vec2::zeros(), 0.0);
        assert_eq!(
            gc.command(),
            RefereeCommand::PrepareKickoff(Color::Yellow),
            "still waiting"
        );
        gc.set_kickoff_ready(true);
        gc.update(2.5, Vec2::zeros(), 0.0);
        assert_eq!(gc.command(), RefereeCommand::NormalStart, "ready: started");
        let mut stuck = controller();
        stuck.set_kickoff_ready(false);
        stuck.update(2.0 + KICKOFF_READY_WAIT - 0.1, Vec2::zeros(), 0.0);
        assert_eq!(stuck.command(), RefereeCommand::PrepareKickoff(Color::Yellow));
        stuck.update(2.0 + KICKOFF_READY_WAIT, Vec2::zeros(), 0.0);
        assert_eq!(stuck.command(), RefereeCommand::NormalStart, "started at the latest");
    }

    #[test]
    fn the_game_starts_with_a_kickoff_and_normal_start_after_the_delay() {
        let mut gc = controller();
        assert_eq!(gc.command(), RefereeCommand::PrepareKickoff(Color::Yellow));
        gc.update(1.9, Vec2::zeros(), 0.0);
        assert_eq!(gc.command(), RefereeCommand::PrepareKickoff(Color::Yellow));
        gc.update(2.0, Vec2::zeros(), 0.0);
        assert_eq!(gc.command(), RefereeCommand::NormalStart);
        assert_eq!(gc.game_state().command_counter, 1);
    }

    #[test]
    fn a_kickoff_not_taken_in_time_becomes_force_start() {
        let mut gc = controller();
        gc.update(2.0, Vec2::zeros(), 0.0);
        gc.update(11.9, Vec2::zeros(), 0.0);
        assert_eq!(gc.command(), RefereeCommand::NormalStart);
        gc.update(12.0, Vec2::zeros(), 0.0);
        assert_eq!(gc.command(), RefereeCommand::ForceStart);
    }

    #[test]
    fn a_ball_out_over_the_touch_line_is_a_free_kick_for_the_other_team() {
        let mut gc = controller();
        gc.update(2.0, Vec2::zeros(), 0.0);
        gc.update(2.5, Vec2::new(0.5, 0.0), 0.0);
        gc.ball_touched(TeamColor::Blue);
        let action = gc.update(3.0, Vec2::new(1.0, -3.03), 0.0);
        assert_eq!(action, Some(RefereeAction::PlaceBall(Vec2::new(1.0, -2.8))));
        assert_eq!(gc.command(), RefereeCommand::Stop);
        assert_eq!(
            gc.snapshot(3.0).next_command,
            Some(RefereeCommand::DirectFree(Color::Yellow))
        );
        gc.update(5.0, Vec2::new(1.0, -2.8), 0.0);
        assert_eq!(gc.command(), RefereeCommand::DirectFree(Color::Yellow));
    }

    #[test]
    fn a_goal_is_scored_by_the_team_attacking_that_goal() {
        let mut gc = controller();
        gc.update(2.0, Vec2::zeros(), 0.0);
        gc.update(2.1, Vec2::new(0.2, 0.0), 0.0);
        // Blue defends +x, so a ball in the +x goal is yellow's goal.
        let action = gc.update(3.0, Vec2::new(4.53, 0.1), 0.0);
        assert_eq!(action, Some(RefereeAction::PlaceBall(Vec2::zeros())));
        assert_eq!((gc.score(TeamColor::Yellow), gc.score(TeamColor::Blue)), (1, 0));
        gc.update(5.0, Vec2::zeros(), 0.0);
        assert_eq!(gc.command(), RefereeCommand::PrepareKickoff(Color::Blue));
    }

    #[test]
    fn packets_repeat_at_the_rate_and_on_every_change() {
        let mut gc = controller();
        assert!(gc.take_due_packet(0.0).is_some());
        assert!(gc.take_due_packet(0.05).is_none());
        assert!(gc.take_due_packet(0.1).is_some());
        gc.request(OperatorRequest::Halt, 0.12, Vec2::zeros());
        let packet = gc.take_due_packet(0.12).expect("a change is sent at once");
        assert_eq!(packet.command, RefereeCommand::Halt);
        assert_eq!(packet.command_counter, 1);
    }
}
