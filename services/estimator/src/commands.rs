//! Latency compensation for our robots with the commands already sent.
//!
//! Between the last detection of one of our robots and the time a world is predicted to, the
//! robot follows the velocity commands motion has published, not the velocity it had when it
//! was seen. The estimator keeps the newest commands of every robot and predicts that interval
//! with them: each command acts [`CommandModel`]'s latency after it was published, the robot's
//! velocity moves toward the commanded one within the acceleration limits (as the firmware
//! does), and the robot-local command is turned into the field frame with the orientation
//! predicted along (vision coordinates, before any mirroring).

use domain::firmware::{self, LocalVelocity, Tracking};
use domain::RobotCommand;

/// Commands kept per robot: at 60 Hz, 16 cover 0.27 s, more than the longest prediction
/// (0.2 s) plus the command timeout.
const HISTORY: usize = 16;
/// Longest integration step (s).
const MAX_STEP: f64 = 0.005;
const MAX_ROBOTS: usize = 16;

/// How commands reach the robots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandModel {
    /// From the publication of a command to the robot acting on it: radio and firmware (s).
    pub command_latency: f64,
    /// From the capture of a camera frame to its reception, at the least (s). The estimator's
    /// clock is the capture clock shifted by the smallest observed delay, so its "now" lies
    /// this much before the true one, and commands act this much later on it.
    pub vision_latency: f64,
    /// The robots' acceleration limits (m/s^2, rad/s^2).
    pub max_accel: f64,
    pub max_angular_accel: f64,
    /// The time constant of the robots' first-order velocity response (s; 0: none).
    pub lag: f64,
    /// A command older than this is no longer repeated (radio's command timeout): the robot
    /// brakes (s).
    pub timeout: f64,
}

impl From<&stack_config::StackConfig> for CommandModel {
    /// As the configuration has it: the estimator's latencies and lag, motion's limits, radio's
    /// timeout.
    fn from(config: &stack_config::StackConfig) -> Self {
        CommandModel {
            command_latency: config.estimator.command_latency_ms * 1e-3,
            vision_latency: config.estimator.vision_latency_ms * 1e-3,
            max_accel: config.motion.max_accel,
            max_angular_accel: config.motion.max_angular_accel,
            lag: config.estimator.robot_lag_ms * 1e-3,
            timeout: config.radio.command_timeout_ms * 1e-3,
        }
    }
}

impl Default for CommandModel {
    /// The built-in simulator's latencies (`simulator.command_latency_ms`,
    /// `simulator.vision_latency_ms`), motion's default limits and radio's timeout.
    fn default() -> Self {
        CommandModel {
            command_latency: 0.015,
            vision_latency: 0.004,
            max_accel: 3.0,
            max_angular_accel: 30.0,
            lag: 0.0,
            timeout: 0.1,
        }
    }
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Sent {
    /// Stack time of publication (s).
    at: f64,
    forward: f64,
    left: f64,
    angular: f64,
    kick_speed: f64,
    chip_speed: f64,
}

/// The newest commands of one robot, oldest first, in a ring.
#[derive(Debug, Clone, Copy, Default)]
struct Ring {
    sent: [Sent; HISTORY],
    /// Index of the oldest entry.
    start: usize,
    len: usize,
}

impl Ring {
    fn push(&mut self, s: Sent) {
        // Out-of-order or repeated publication times: keep the order by time.
        if let Some(newest) = self.get(self.len.wrapping_sub(1)) {
            if s.at < newest.at {
                return;
            }
            if s.at == newest.at {
                let i = (self.start + self.len - 1) % HISTORY;
                self.sent[i] = s;
                return;
            }
        }
        if self.len == HISTORY {
            self.sent[self.start] = s;
            self.start = (self.start + 1) % HISTORY;
        } else {
            self.sent[(self.start + self.len) % HISTORY] = s;
            self.len += 1;
        }
    }

    fn get(&self, i: usize) -> Option<Sent> {
        (i < self.len).then(|| self.sent[(self.start + i) % HISTORY])
    }
}

/// The kinematic state of a robot, in vision coordinates.
pub use domain::firmware::Kinematics;

/// Our robots' recent commands.
#[derive(Debug, Clone, Default)]
pub struct CommandHistory {
    robots: [Ring; MAX_ROBOTS],
}

impl CommandHistory {
    /// Commands published at stack time `at`.
    pub fn record(&mut self, commands: &[RobotCommand], at: f64) {
        if !at.is_finite() {
            return;
        }
        for c in commands {
            let Some(ring) = self.robots.get_mut(usize::from(c.id)) else {
                continue;
            };
            let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
            ring.push(Sent {
                at,
                forward: finite(c.forward),
                left: finite(c.left),
                angular: finite(c.angular),
                kick_speed: finite(c.kick_speed).max(0.0),
                chip_speed: finite(c.chip_speed).max(0.0),
            });
        }
    }

    /// The newest flat kick robot `id` was told to make whose command began to act within
    /// `(from, to]` (capture clock; `offset` from it to the stack clock): (act time, kick
    /// speed). A chip is not included: it flies, and is followed when seen.
    pub fn kick_begun(&self, id: u8, (from, to): (f64, f64), offset: f64, model: &CommandModel) -> Option<(f64, f64)> {
        let ring = self.robots.get(usize::from(id))?;
        let delay = model.command_latency + model.vision_latency - offset;
        (0..ring.len)
            .rev()
            .filter_map(|i| ring.get(i))
            .map(|s| (s.at + delay, s.kick_speed))
            .find(|&(acts, speed)| speed > 0.0 && acts > from && acts <= to)
    }

    /// The kick robot `id` was told to make by a command acting within `(from, to)` (capture
    /// clock, s; `offset` from it to the stack clock), the newest first: (flat kick speed, chip
    /// speed), m/s.
    pub fn kick(&self, id: u8, (from, to): (f64, f64), offset: f64, model: &CommandModel) -> Option<(f64, f64)> {
        let ring = self.robots.get(usize::from(id))?;
        let delay = model.command_latency + model.vision_latency - offset;
        (0..ring.len)
            .rev()
            .filter_map(|i| ring.get(i))
            .filter(|s| {
                let acts = s.at + delay;
                acts <= to && acts + model.timeout >= from
            })
            .find(|s| s.kick_speed > 0.0 || s.chip_speed > 0.0)
            .map(|s| (s.kick_speed, s.chip_speed))
    }

    pub fn clear(&mut self) {
        self.robots = [Ring::default(); MAX_ROBOTS];
    }

    /// Robot `id` predicted from `from` to `to` (capture clock, s) with its commands, or `None`
    /// when none of its commands acts then (it is not ours to command, or motion is silent).
    /// `offset` maps the capture clock onto the stack clock (stack = capture + offset).
    pub fn predict(
        &self,
        id: u8,
        start: Kinematics,
        (from, to): (f64, f64),
        clock: (f64, &CommandModel),
    ) -> Option<Kinematics> {
        let (offset, model) = clock;
        let ring = self.robots.get(usize::from(id))?;
        if to.is_nan() || from.is_nan() || to <= from {
            return None;
        }
        // When a command acts, on the capture clock.
        let delay = model.command_latency + model.vision_latency - offset;
        let acts = |i: usize| ring.get(i).map_or(f64::INFINITY, |s| s.at + delay);
        // Only commands that act by `to`, and one of them recently, say what the robot does;
        // otherwise motion is silent or the robot is not ours to command.
        let last = (0..ring.len).rev().find(|&i| acts(i) <= to)?;
        if acts(last) < from - model.timeout {
            return None;
        }
        let mut next = (0..ring.len).find(|&i| acts(i) > from).unwrap_or(ring.len);
        let mut active = next.checked_sub(1);
        let (mut state, mut t) = (start, from);
        while t < to {
            while next < ring.len && acts(next) <= t {
                active = Some(next);
                next += 1;
            }
            let boundary = acts(next).min(to);
            let end = if boundary - t <= MAX_STEP {
                boundary
            } else {
                t + MAX_STEP
            };
            // Before the first command acts the robot keeps its own velocity; an expired
            // command is no longer sent and the robot brakes.
            let target = active.and_then(|i| ring.get(i)).map(|c| {
                if t - (c.at + delay) > model.timeout {
                    Sent::default()
                } else {
                    c
                }
            });
            state = step(state, target, end - t, model);
            t = end;
        }
        Some(state)
    }
}

/// One step of the firmware's velocity control (`domain::firmware`).
fn step(s: Kinematics, target: Option<Sent>, dt: f64, model: &CommandModel) -> Kinematics {
    let command = target.map(|c| LocalVelocity {
        forward: c.forward,
        left: c.left,
        angular: c.angular,
    });
    let tracking = Tracking {
        max_accel: model.max_accel,
        max_angular_accel: model.max_angular_accel,
        lag: model.lag,
    };
    firmware::step(s, command, dt, &tracking)
}
