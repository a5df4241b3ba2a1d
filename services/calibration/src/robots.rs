//! The robots' command latency, acceleration limit and velocity lag, from what the cameras saw
//! them do after the commands radio sent.
//!
//! The model is the stack's own (`domain::firmware`): a command acts a dead time after it was
//! sent (`estimator.command_latency_ms`), and the velocity then moves toward the commanded one
//! with a first-order response of time constant `estimator.robot_lag_ms`, at most at the
//! acceleration limit (`motion.max_accel`). After a velocity step of `D` (a command held, then
//! changed by `D` at once and held again) such a robot, settled in the old velocity, keeps it
//! for the dead time `T`, then accelerates at its limit `a` along the change (the first-order
//! demand `D / lag` is far above `a`) until `a lag` is left, which it closes exponentially.
//! Along the change its position is `c0 + v0 (t - T) + x(t - T)` with `x = a t^2 / 2` on the
//! ramp, then the exponential end: linear in the offset `c0` and the old velocity `v0`, which
//! are solved by least squares for every (`T`, `a`, lag) tried.
//!
//! 1. Steps: in each robot's commands, a velocity held for 0.6 s, changed at once by at least
//!    0.5 m/s without turning, and held for 0.3 s (the robot-frame command turned into the
//!    field by the robot's orientation as seen).
//! 2. Each step alone: the ramp, `T` on a grid and `a` by least squares up to half the step,
//!    the lag from the whole step, the ramp again up to where the lag rounds it.
//! 3. The robot: one dead time, acceleration, lag and fraction of the commanded change reached
//!    for all its steps (those that fitted alone like the others), least squares over them all
//!    together, each step with its own offset and old velocity. A step alone leaves them
//!    entangled: a later start makes up for a harder push (a millisecond for a few tenths of
//!    a per cent), a longer lag for a later start, a velocity reached a little short for
//!    either; steps of different sizes, each with its ramp, its end and its new velocity, pin
//!    them together. The fitted latency is the dead time before the response starts, apart
//!    from the lag, which shapes only the ramp's end.
//!
//! Positions are fitted, not differentiated: the fit is the smoothing, and every camera's
//! detections count, each at its own capture time (a missed detection is one point fewer).
//!
//! Times: commands are stamped with their send time on the SSL log's clock (its records'
//! reception times); a capture is placed on that clock as the estimator does, at its capture
//! time plus the smallest delay to its reception, less `estimator.vision_latency_ms` (the
//! smallest delay taken over windows, so that two clocks running at slightly different rates
//! stay aligned). With the vision latency configured, the fitted latency is what
//! `estimator.command_latency_ms` must be for the estimator's prediction of when a command
//! acts (the two added) to be right.

use domain::game::Color;
use domain::geometry::{rotate, wrap_angle};
use domain::vision::CameraDetections;
use domain::{RobotCommand, Vec2};
use nalgebra::{Matrix3, Vector3};

/// The capture-to-reception minimum is taken over windows this long (s) ...
const CLOCK_WINDOW_S: f64 = 10.0;
/// Robot ids a camera frame carries.
const MAX_ROBOTS: usize = 16;
/// Commands of a robot further apart than this (s) are no continuous stream (the robots'
/// watchdog stops them after 0.1 s).
const MAX_GAP_S: f64 = 0.1;
/// A command is held while the velocities stay within this of its first (m/s, rad/s) ...
const HOLD_TOLERANCE: f64 = 0.02;
/// ... and a step is a change of the commanded velocity of at least this (m/s) ...
const STEP_MIN: f64 = 0.5;
/// ... held this long before it (s: the robot settles in the old velocity) and after it ...
const HOLD_BEFORE_S: f64 = 0.6;
const HOLD_AFTER_S: f64 = 0.3;
/// ... turning at most this (rad/s), and the robot's orientation over the step within this
/// of its median (rad, nine detections in ten).
const MAX_TURN: f64 = 0.05;
const MAX_ORIENTATION_SPREAD: f64 = 0.1;
/// The detections before the step fitted (s; the old velocity).
const PRE_S: f64 = 0.3;
/// The dead time is searched up to this (s) ...
const MAX_LATENCY_S: f64 = 0.1;
/// ... on this grid, and then finer around the best (s).
const COARSE_STEP_S: f64 = 0.0005;
const FINE_STEP_S: f64 = 0.000_02;
/// The velocity around a detection, for where the ramp passes half the step: a line through
/// the detections this close (s).
const VELOCITY_HALF_WINDOW_S: f64 = 0.04;
/// The ramp is fitted up to this fraction of its length (the lag rounds its end) ...
const RAMP_USED: f64 = 0.9;
/// ... with this many detections before the response and in the ramp at the least ...
const MIN_SAMPLES: usize = 8;
/// ... and a ramp at least this long (s: a step the lag alone would close is no measure of the
/// acceleration).
const MIN_RAMP_S: f64 = 0.1;
/// The lag searched up to this (s), on this grid (s).
const MAX_LAG_S: f64 = 0.3;
const LAG_STEP_S: f64 = 0.0005;
/// The robot's acceleration is searched this fraction either side of its steps' median, to
/// this fraction of itself.
const ACCEL_SEARCH: f64 = 0.3;
/// A step whose own fit is further than this fraction from the median acceleration, or leaves
/// more than this times the median RMS, is no part of the robot's fit.
const STEP_ACCEL_SPREAD: f64 = 0.15;
const STEP_RMS_SPREAD: f64 = 1.5;
/// A step has settled in its new velocity this many lags after its ramp.
const SETTLED_LAGS: f64 = 5.0;
/// The whole steps: this many rounds of the lag (searched this far, s, either side of the
/// last) and the acceleration (this fraction either side) in turns ...
const WHOLE_ROUNDS: usize = 3;
const LAG_SEARCH_S: f64 = 0.04;
const WHOLE_ACCEL_SEARCH: f64 = 0.03;
const REACHED_SEARCH: f64 = 0.01;
/// ... each step's dead time searched this far either side of its ramp's (s), on this grid (s).
const START_SEARCH_S: f64 = 0.004;
const START_GRID_S: f64 = 0.0005;
/// The robot's dead time is searched this far either side of the last (s).
const LATENCY_SEARCH_S: f64 = 0.005;
/// A golden-section search ends at this fraction of its interval.
const GOLDEN_TOLERANCE: f64 = 1e-4;
/// A step is kept when the whole fit leaves at most this RMS (m: detection noise, not a bump).
const FIT_RMS_MAX_M: f64 = 0.006;

/// One robot command of a packet radio sent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sent {
    /// Send time on the SSL log's clock (s).
    pub t: f64,
    pub command: RobotCommand,
}

/// A detection of one of our robots, its capture placed on the log's clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub pos: Vec2,
    pub orientation: Option<f64>,
}

/// Capture times onto the log's clock: `t + offset + drift (t - reference)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaptureClock {
    pub reference: f64,
    pub offset: f64,
    pub drift: f64,
}

impl CaptureClock {
    /// From the frames' capture and reception times: the smallest delay of each window, a line
    /// through them, less `vision_latency` (s). `None` without frames.
    pub fn from_frames(frames: &[CameraDetections], vision_latency: f64) -> Option<CaptureClock> {
        let first = frames.iter().map(|f| f.t_capture).fold(f64::INFINITY, f64::min);
        if !first.is_finite() {
            return None;
        }
        // (capture time, smallest delay) per window.
        let mut minima: Vec<(f64, f64)> = Vec::new();
        let mut windows: Vec<(i64, f64, f64)> = Vec::new();
        for f in frames {
            let window = ((f.t_capture - first) / CLOCK_WINDOW_S).floor() as i64;
            let delay = f.received - f.t_capture;
            match windows.iter_mut().find(|w| w.0 == window) {
                Some(w) if delay < w.2 => *w = (window, f.t_capture, delay),
                Some(_) => {}
                None => windows.push((window, f.t_capture, delay)),
            }
        }
        minima.extend(windows.iter().map(|w| (w.1 - first, w.2)));
        let (offset, drift) = line(&minima).unwrap_or((minima[0].1, 0.0));
        Some(CaptureClock {
            reference: first,
            offset: offset - vision_latency,
            drift,
        })
    }

    pub fn log_time(&self, t_capture: f64) -> f64 {
        t_capture + self.offset + self.drift * (t_capture - self.reference)
    }
}

/// One step fitted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepFit {
    pub id: u8,
    /// When the new command was first sent (log clock, s).
    pub t: f64,
    /// The change of the commanded velocity (m/s).
    pub change: f64,
    /// The step's own dead time with the robot's acceleration and lag (s; how far the steps
    /// agree), the robot's acceleration (m/s^2) and lag (s).
    pub latency: f64,
    pub accel: f64,
    pub lag: f64,
    /// The fit's RMS residual (m).
    pub rms: f64,
}

/// One robot: its dead time, acceleration and lag, fitted to all its steps together.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotFit {
    pub id: u8,
    pub latency: f64,
    pub accel: f64,
    pub lag: f64,
    /// How much of a commanded change of velocity it makes (1: all).
    pub reached: f64,
    /// Steps fitted, of those found.
    pub steps: usize,
    pub steps_found: usize,
}

/// Every robot with a fitted step.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotCalibration {
    /// By id.
    pub robots: Vec<RobotFit>,
    pub fits: Vec<StepFit>,
    /// Robots that were commanded but had no step to fit.
    pub unfitted: Vec<u8>,
}

impl RobotCalibration {
    /// What the estimator and motion predict every robot with: the median robot's latency and
    /// lag (s).
    pub fn command_latency(&self) -> f64 {
        median(self.robots.iter().map(|r| r.latency))
    }

    pub fn lag(&self) -> f64 {
        median(self.robots.iter().map(|r| r.lag))
    }

    /// What the planner may ask of every robot: the weakest one's acceleration (m/s^2).
    pub fn max_accel(&self) -> f64 {
        self.robots.iter().map(|r| r.accel).fold(f64::INFINITY, f64::min)
    }

    /// The `[estimator]` keys (without the table header).
    pub fn estimator_lines(&self) -> String {
        format!(
            "command_latency_ms = {:.1}\nrobot_lag_ms = {:.0}\n",
            self.command_latency() * 1e3,
            self.lag() * 1e3
        )
    }

    /// The `[motion]` keys: rounded down, so that no robot is asked for more than it can.
    pub fn motion_lines(&self) -> String {
        format!("max_accel = {:.2}\n", (self.max_accel() * 100.0).floor() / 100.0)
    }
}

/// The robots of `team` fitted to the commands `sent` to them and what the cameras saw in
/// `frames`, with the captures placed by `vision_latency` (s): `None` without a step to fit.
pub fn calibrate(
    frames: &[CameraDetections],
    team: Color,
    sent: &[Sent],
    vision_latency: f64,
) -> Option<RobotCalibration> {
    let clock = CaptureClock::from_frames(frames, vision_latency)?;
    let samples = robot_samples(frames, team, &clock);
    let mut robots = Vec::new();
    let mut fits = Vec::new();
    let mut unfitted = Vec::new();
    for id in 0..MAX_ROBOTS as u8 {
        let mut commands: Vec<Sent> = sent.iter().filter(|s| s.command.id == id).copied().collect();
        if commands.is_empty() {
            continue;
        }
        commands.sort_by(|a, b| a.t.total_cmp(&b.t));
        let found = steps(&commands);
        let along: Vec<Along> = found
            .iter()
            .filter_map(|step| along_step(&samples[usize::from(id)], step))
            .collect();
        let free: Vec<StepFit> = along.iter().filter_map(|a| fit_step(a, id)).collect();
        if free.is_empty() {
            unfitted.push(id);
            continue;
        }
        let Some((robot, fitted)) = fit_robot(id, &along, &free, found.len()) else {
            unfitted.push(id);
            continue;
        };
        robots.push(robot);
        fits.extend(fitted);
    }
    (!robots.is_empty()).then_some(RobotCalibration { robots, fits, unfitted })
}

/// Each robot's detections (by id) in time order, the most confident of a frame's for an id.
pub fn robot_samples(frames: &[CameraDetections], team: Color, clock: &CaptureClock) -> Vec<Vec<Sample>> {
    let mut samples = vec![Vec::new(); MAX_ROBOTS];
    for frame in frames {
        let robots = match team {
            Color::Blue => &frame.blue,
            Color::Yellow => &frame.yellow,
        };
        let t = clock.log_time(frame.t_capture);
        for (id, list) in samples.iter_mut().enumerate() {
            let best = robots
                .iter()
                .filter(|r| usize::from(r.id) == id)
                .max_by(|a, b| a.confidence.total_cmp(&b.confidence));
            if let Some(r) = best {
                list.push(Sample {
                    t,
                    pos: r.pos,
                    orientation: r.orientation,
                });
            }
        }
    }
    for list in &mut samples {
        list.sort_by(|a, b| a.t.total_cmp(&b.t));
    }
    samples
}

/// A velocity step in a robot's commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The first send of the new command (s).
    pub t: f64,
    pub before: RobotCommand,
    pub after: RobotCommand,
    /// Until when the new command holds (s).
    pub until: f64,
}

/// A command held: its first record, first and last send times.
struct Run {
    command: RobotCommand,
    start: f64,
    last: f64,
}

fn held(a: &RobotCommand, b: &RobotCommand) -> bool {
    (a.forward - b.forward).abs() <= HOLD_TOLERANCE
        && (a.left - b.left).abs() <= HOLD_TOLERANCE
        && (a.angular - b.angular).abs() <= HOLD_TOLERANCE
}

/// The steps in one robot's commands (in time order): a command held, then another, with no
/// gap in the stream between.
pub fn steps(commands: &[Sent]) -> Vec<Step> {
    let mut runs: Vec<Run> = Vec::new();
    for s in commands {
        match runs.last_mut() {
            Some(run) if held(&run.command, &s.command) && s.t - run.last <= MAX_GAP_S => run.last = s.t,
            _ => runs.push(Run {
                command: s.command,
                start: s.t,
                last: s.t,
            }),
        }
    }
    let mut found = Vec::new();
    for pair in runs.windows(2) {
        let (old, new) = (&pair[0], &pair[1]);
        let change = Vec2::new(
            new.command.forward - old.command.forward,
            new.command.left - old.command.left,
        );
        let continuous = new.start - old.last <= MAX_GAP_S;
        let still = old.command.angular.abs() <= MAX_TURN && new.command.angular.abs() <= MAX_TURN;
        if continuous
            && still
            && change.norm() >= STEP_MIN
            && new.start - old.start >= HOLD_BEFORE_S
            && new.last - new.start >= HOLD_AFTER_S
        {
            found.push(Step {
                t: new.start,
                before: old.command,
                after: new.command,
                until: new.last,
            });
        }
    }
    found
}

/// A step's detections along its change: (time after the send, position along the change).
#[derive(Debug, Clone, PartialEq)]
pub struct Along {
    pub t: f64,
    /// The change of the commanded velocity (m/s).
    pub size: f64,
    pub points: Vec<(f64, f64)>,
    /// Until when the new command holds (s after the send).
    pub end: f64,
}

/// The detections around a step along its change, if the robot holds its orientation.
pub fn along_step(samples: &[Sample], step: &Step) -> Option<Along> {
    let window: Vec<&Sample> = samples
        .iter()
        .filter(|s| s.t >= step.t - PRE_S && s.t <= step.until)
        .collect();
    let orientation = steady_orientation(&window)?;
    let local = |c: &RobotCommand| Vec2::new(c.forward, c.left);
    let change = rotate(local(&step.after) - local(&step.before), orientation);
    let size = change.norm();
    let along = change / size;
    let origin = window.first()?.pos;
    Some(Along {
        t: step.t,
        size,
        points: window
            .iter()
            .map(|s| (s.t - step.t, (s.pos - origin).dot(&along)))
            .collect(),
        end: step.until - step.t,
    })
}

/// The step fitted alone: dead time, acceleration and lag, if the robot did what the model
/// says.
pub fn fit_step(step: &Along, id: u8) -> Option<StepFit> {
    let (points, size, end) = (&step.points, step.size, step.end);
    // Where the ramp passes half the step: its first part is surely at the limit.
    let pre: Vec<(f64, f64)> = points.iter().copied().filter(|p| p.0 < 0.0).collect();
    if pre.len() < MIN_SAMPLES {
        return None;
    }
    let (_, v_before) = line(&pre)?;
    let half = points.iter().filter(|p| p.0 > 0.0).find_map(|&(t, _)| {
        let near: Vec<(f64, f64)> = points
            .iter()
            .copied()
            .filter(|p| (p.0 - t).abs() <= VELOCITY_HALF_WINDOW_S)
            .collect();
        let (_, v) = line(&near)?;
        (v - v_before >= 0.5 * size).then_some(t)
    })?;

    let first = fit_ramp(points, half)?;
    let lag = fit_lag(step, &first)?.lag;
    let ramp_end = first.latency + RAMP_USED * ramp_length(size, first.accel, lag);
    let ramp = fit_ramp(points, ramp_end.max(half))?;
    let whole = fit_lag(step, &ramp)?;
    let length = ramp_length(size, ramp.accel, whole.lag);
    let covered = ramp.latency + length < end;
    let good = ramp.accel > 0.0
        && ramp.latency > 0.0
        && ramp.latency < MAX_LATENCY_S
        && length >= MIN_RAMP_S
        && covered
        && ramp.before >= MIN_SAMPLES
        && ramp.during >= MIN_SAMPLES
        && whole.rms <= FIT_RMS_MAX_M;
    good.then_some(StepFit {
        id,
        t: step.t,
        change: size,
        latency: ramp.latency,
        accel: ramp.accel,
        lag: whole.lag,
        rms: whole.rms,
    })
}

/// The robot's orientation over the window, if it hardly turns.
fn steady_orientation(window: &[&Sample]) -> Option<f64> {
    let angles: Vec<f64> = window.iter().filter_map(|s| s.orientation).collect();
    let reference = *angles.first()?;
    // Around the first, so that a robot facing -x is not torn across the wrap.
    let centred = median(angles.iter().map(|a| wrap_angle(a - reference)));
    // Most detections, not all: one noisy orientation does not make a turn.
    let mut off: Vec<f64> = angles
        .iter()
        .map(|a| wrap_angle(a - reference - centred).abs())
        .collect();
    off.sort_by(f64::total_cmp);
    let spread = off[(off.len() * 9 / 10).min(off.len() - 1)];
    (spread <= MAX_ORIENTATION_SPREAD).then(|| wrap_angle(reference + centred))
}

/// How long the ramp of a step of `size` at `accel` lasts with `lag` (s).
fn ramp_length(size: f64, accel: f64, lag: f64) -> f64 {
    (size - accel * lag) / accel
}

/// The ramp fitted up to `end` (s after the send).
#[derive(Debug, Clone, Copy)]
struct Ramp {
    latency: f64,
    accel: f64,
    /// Detections before the response and in the ramp.
    before: usize,
    during: usize,
}

/// `s = c0 + v0 (t - T) + a max(0, t - T)^2 / 2` on the points up to `end`, least squares for
/// each `T` of the grid, the best `T` refined on a finer one.
fn fit_ramp(points: &[(f64, f64)], end: f64) -> Option<Ramp> {
    let used: Vec<(f64, f64)> = points.iter().copied().filter(|p| p.0 <= end).collect();
    let search = |from: f64, to: f64, step: f64| {
        let mut best: Option<(f64, f64, Vector3<f64>)> = None;
        let mut t0 = from;
        while t0 <= to {
            if let Some((sse, c)) = ramp_least_squares(&used, t0) {
                if best.is_none_or(|b| sse < b.0) {
                    best = Some((sse, t0, c));
                }
            }
            t0 += step;
        }
        best
    };
    let coarse = search(0.0, MAX_LATENCY_S.min(end), COARSE_STEP_S)?;
    let fine = search(coarse.1 - COARSE_STEP_S, coarse.1 + COARSE_STEP_S, FINE_STEP_S)
        .filter(|f| f.0 <= coarse.0)
        .unwrap_or(coarse);
    let (_, latency, c) = fine;
    let before = used.iter().filter(|p| p.0 < latency).count();
    Some(Ramp {
        latency,
        accel: c[2],
        before,
        during: used.len() - before,
    })
}

fn ramp_least_squares(points: &[(f64, f64)], t0: f64) -> Option<(f64, Vector3<f64>)> {
    let row = |t: f64| {
        let dt = t - t0;
        Vector3::new(1.0, dt, 0.5 * dt.max(0.0).powi(2))
    };
    let mut normal = Matrix3::zeros();
    let mut rhs = Vector3::zeros();
    for &(t, s) in points {
        let x = row(t);
        normal += x * x.transpose();
        rhs += x * s;
    }
    let c = normal.lu().solve(&rhs)?;
    let sse = points.iter().map(|&(t, s)| (row(t).dot(&c) - s).powi(2)).sum();
    Some((sse, c))
}

/// The whole step's fit for the best lag.
#[derive(Debug, Clone, Copy)]
struct Whole {
    lag: f64,
    rms: f64,
}

/// The lag that makes the model (dead time and acceleration of `ramp`) fit the whole step best,
/// the offset and the velocity before refitted for each.
fn fit_lag(step: &Along, ramp: &Ramp) -> Option<Whole> {
    let used = step.points.iter().filter(|p| p.0 <= step.end).count();
    let mut best: Option<(f64, f64)> = None;
    let mut lag = 0.0;
    while lag <= MAX_LAG_S {
        let model = Response {
            latency: ramp.latency,
            accel: ramp.accel,
            lag,
            reached: 1.0,
        };
        if let Some(sse) = whole_sse(step, &model) {
            if best.is_none_or(|b| sse < b.0) {
                best = Some((sse, lag));
            }
        }
        lag += LAG_STEP_S;
    }
    let (sse, lag) = best?;
    Some(Whole {
        lag,
        rms: (sse / used as f64).sqrt(),
    })
}

/// The robot from its steps fitted alone (`free`, each of `along`'s that fitted): one dead
/// time, acceleration, lag and fraction of the change reached for all the steps that fitted
/// like the others, least squares over them together. The ramps alone (the lag not yet known)
/// give the first acceleration and dead times, the velocities before and after the first
/// fraction reached; then the whole steps give all four, each in turn with the dead time
/// profiled out (it is what the others trade against most).
fn fit_robot(id: u8, along: &[Along], free: &[StepFit], found: usize) -> Option<(RobotFit, Vec<StepFit>)> {
    let accel_guess = median(free.iter().map(|f| f.accel));
    let lag_guess = median(free.iter().map(|f| f.lag));
    let rms_usual = median(free.iter().map(|f| f.rms));
    // Least squares follow the worst step: a step the robot did not do as the others (a
    // bump, a slip) is left out.
    let kept: Vec<(&StepFit, &Along)> = free
        .iter()
        .filter(|f| (f.accel / accel_guess - 1.0).abs() <= STEP_ACCEL_SPREAD && f.rms <= STEP_RMS_SPREAD * rms_usual)
        .filter_map(|f| Some((f, along.iter().find(|a| a.t == f.t)?)))
        .collect();
    // Each step's ramp, up to where the guesses say the lag rounds it.
    let ramps: Vec<Vec<(f64, f64)>> = kept
        .iter()
        .map(|(f, step)| {
            let end = f.latency + RAMP_USED * ramp_length(step.size, accel_guess, lag_guess);
            step.points.iter().copied().filter(|p| p.0 <= end).collect()
        })
        .collect();
    let ramps_total = |accel: f64| -> f64 {
        ramps
            .iter()
            .map(|points| dead_time(points, accel).map_or(f64::INFINITY, |d| d.0))
            .sum()
    };
    let accel = golden_section(
        ramps_total,
        (1.0 - ACCEL_SEARCH) * accel_guess,
        (1.0 + ACCEL_SEARCH) * accel_guess,
    );
    let starts: Vec<Option<f64>> = ramps.iter().map(|p| dead_time(p, accel).map(|d| d.1)).collect();
    // How much of a commanded change the robot makes (its speed against the command's), at
    // first from the velocities before and after, where the step has settled.
    let reached = median(kept.iter().zip(&starts).filter_map(|((_, step), start)| {
        let settled = (*start)? + ramp_length(step.size, accel, lag_guess) + SETTLED_LAGS * lag_guess;
        let before: Vec<(f64, f64)> = step.points.iter().copied().filter(|p| p.0 < 0.0).collect();
        let after: Vec<(f64, f64)> = step
            .points
            .iter()
            .copied()
            .filter(|p| p.0 > settled && p.0 <= step.end)
            .collect();
        if after.len() < MIN_SAMPLES {
            return None;
        }
        Some((line(&after)?.1 - line(&before)?.1) / step.size)
    }));
    let kept: Vec<(&StepFit, &Along)> = kept
        .into_iter()
        .zip(&starts)
        .filter(|(_, start)| start.is_some())
        .map(|(k, _)| k)
        .collect();
    // One dead time for all the steps: the robot's firmware takes as long every time.
    let total = |m: &Response| -> f64 {
        kept.iter()
            .map(|(_, step)| whole_sse(step, m).unwrap_or(f64::INFINITY))
            .sum()
    };
    // The dead time is profiled out: it is what the others trade against most.
    let with_latency = |m: Response| {
        let latency = golden_section(
            |l| total(&Response { latency: l, ..m }),
            (m.latency - LATENCY_SEARCH_S).max(0.0),
            m.latency + LATENCY_SEARCH_S,
        );
        Response { latency, ..m }
    };
    let mut model = with_latency(Response {
        latency: median(starts.iter().flatten().copied()),
        accel,
        lag: lag_guess,
        reached: if reached.is_finite() { reached } else { 1.0 },
    });
    for _ in 0..WHOLE_ROUNDS {
        let m = model;
        let lag = golden_section(
            |lag| total(&with_latency(Response { lag, ..m })),
            (m.lag - LAG_SEARCH_S).max(0.0),
            m.lag + LAG_SEARCH_S,
        );
        let m = with_latency(Response { lag, ..m });
        let accel = golden_section(
            |accel| total(&with_latency(Response { accel, ..m })),
            (1.0 - WHOLE_ACCEL_SEARCH) * m.accel,
            (1.0 + WHOLE_ACCEL_SEARCH) * m.accel,
        );
        let m = with_latency(Response { accel, ..m });
        let reached = golden_section(
            |reached| total(&with_latency(Response { reached, ..m })),
            (1.0 - REACHED_SEARCH) * m.reached,
            (1.0 + REACHED_SEARCH) * m.reached,
        );
        model = with_latency(Response { reached, ..m });
    }
    let Response {
        latency,
        accel,
        lag,
        reached,
    } = model;
    // Each step's own dead time with them, to show how far the steps agree.
    let fitted: Vec<StepFit> = kept
        .iter()
        .filter_map(|(f, step)| {
            let (sse, own) = best_start(step, &model)?;
            let used = step.points.iter().filter(|p| p.0 <= step.end).count();
            Some(StepFit {
                latency: own,
                accel,
                lag,
                rms: (sse / used as f64).sqrt(),
                ..**f
            })
        })
        .collect();
    let length = kept
        .iter()
        .map(|(_, step)| ramp_length(step.size * reached, accel, lag))
        .fold(f64::INFINITY, f64::min);
    let good = latency > 0.0 && latency < MAX_LATENCY_S && length >= MIN_RAMP_S && !fitted.is_empty();
    good.then_some((
        RobotFit {
            id,
            latency,
            accel,
            lag,
            reached,
            steps: fitted.len(),
            steps_found: found,
        },
        fitted,
    ))
}

/// The dead time near the model's that fits the step best with the model's acceleration, lag
/// and velocity reached: (sum of squares, dead time).
fn best_start(step: &Along, model: &Response) -> Option<(f64, f64)> {
    let sse = |latency: f64| whole_sse(step, &Response { latency, ..*model }).unwrap_or(f64::INFINITY);
    let mut best = (f64::INFINITY, model.latency);
    let mut t0 = model.latency - START_SEARCH_S;
    while t0 <= model.latency + START_SEARCH_S {
        let e = sse(t0);
        if e < best.0 {
            best = (e, t0);
        }
        t0 += START_GRID_S;
    }
    let t0 = golden_section(sse, best.1 - START_GRID_S, best.1 + START_GRID_S);
    let e = sse(t0);
    (e.is_finite()).then_some((e.min(best.0), if e <= best.0 { t0 } else { best.1 }))
}

/// The dead time that fits a ramp at `accel` best, the offset and the old velocity by least
/// squares: (sum of squares, dead time).
fn dead_time(points: &[(f64, f64)], accel: f64) -> Option<(f64, f64)> {
    let sse = |t0: f64| {
        let residual: Vec<(f64, f64)> = points
            .iter()
            .map(|&(t, s)| (t - t0, s - 0.5 * accel * (t - t0).max(0.0).powi(2)))
            .collect();
        let (c0, v0) = line(&residual)?;
        Some(residual.iter().map(|&(t, s)| (c0 + v0 * t - s).powi(2)).sum::<f64>())
    };
    let search = |from: f64, to: f64, grid: f64| {
        let mut best: Option<(f64, f64)> = None;
        let mut t0 = from;
        while t0 <= to {
            if let Some(e) = sse(t0) {
                if best.is_none_or(|b| e < b.0) {
                    best = Some((e, t0));
                }
            }
            t0 += grid;
        }
        best
    };
    let coarse = search(0.0, MAX_LATENCY_S, COARSE_STEP_S)?;
    search(coarse.1 - COARSE_STEP_S, coarse.1 + COARSE_STEP_S, FINE_STEP_S)
        .filter(|f| f.0 <= coarse.0)
        .or(Some(coarse))
}

/// How a robot answers a step: the model fitted to its steps.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Response {
    /// Dead time (s), acceleration (m/s^2), lag (s).
    latency: f64,
    accel: f64,
    lag: f64,
    /// The fraction of a commanded change of velocity the robot makes.
    reached: f64,
}

/// The sum of squares of the whole step's model (dead time, ramp, exponential end, the new
/// velocity), the offset and the old velocity by least squares.
fn whole_sse(step: &Along, m: &Response) -> Option<f64> {
    let size = step.size * m.reached;
    // A step the lag alone closes (or no acceleration at all) is no ramp.
    let length = ramp_length(size, m.accel, m.lag);
    if length.is_nan() || length <= 0.0 {
        return None;
    }
    let residual: Vec<(f64, f64)> = step
        .points
        .iter()
        .filter(|p| p.0 <= step.end)
        .map(|&(t, s)| (t - m.latency, s - extra(t - m.latency, size, m.accel, m.lag)))
        .collect();
    let (c0, v0) = line(&residual)?;
    Some(residual.iter().map(|&(t, s)| (c0 + v0 * t - s).powi(2)).sum())
}

/// The minimum of `f` over [lo, hi], which has one there (golden-section search).
fn golden_section(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (lo, hi);
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    while b - a > GOLDEN_TOLERANCE * (hi - lo) {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - ratio * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + ratio * (b - a);
            fd = f(d);
        }
    }
    (a + b) / 2.0
}

/// The displacement along a step of `size` beyond keeping the old velocity, `t` after the
/// response started: the ramp at `accel`, then the exponential end with `lag`.
fn extra(t: f64, size: f64, accel: f64, lag: f64) -> f64 {
    if t <= 0.0 {
        return 0.0;
    }
    let ramp = ramp_length(size, accel, lag);
    if t <= ramp {
        return 0.5 * accel * t * t;
    }
    let at_end = 0.5 * accel * ramp * ramp;
    let after = t - ramp;
    // The velocity beyond the old one: `size - accel lag exp(-after / lag)`.
    let tail = if lag > 0.0 {
        size * after - accel * lag * lag * (1.0 - (-after / lag).exp())
    } else {
        size * after
    };
    at_end + tail
}

/// The least-squares line through the points: (value at 0, slope).
fn line(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let n = points.len() as f64;
    if points.len() < 2 {
        return None;
    }
    let mean_t = points.iter().map(|p| p.0).sum::<f64>() / n;
    let mean_s = points.iter().map(|p| p.1).sum::<f64>() / n;
    let (mut stt, mut sts) = (0.0, 0.0);
    for &(t, s) in points {
        stt += (t - mean_t).powi(2);
        sts += (t - mean_t) * (s - mean_s);
    }
    if stt <= 0.0 {
        return None;
    }
    let slope = sts / stt;
    Some((mean_s - slope * mean_t, slope))
}

fn median(values: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => v[n / 2],
        _ => (v[n / 2 - 1] + v[n / 2]) / 2.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use domain::firmware::{self, Kinematics, LocalVelocity, Tracking};
    use domain::random::SplitMix64;
    use domain::vision::RobotDetection;

    /// The log clock's reading at simulation time 0 (s), and the cameras' delay to it (s).
    const ORIGIN: f64 = 1.7e9;
    const DELAY: f64 = 0.004;

    /// Robot 3 of the blue team in the stack's own firmware model, with a dead time, driven by
    /// `changes` (time in ms, robot-frame velocity) and seen at 60 Hz by one camera with
    /// `noise` (m, one sigma): the frames and the commands sent (each change, and every 16 ms).
    fn drive(truth: (f64, Tracking), changes: &[(u64, Vec2)], noise: f64) -> (Vec<CameraDetections>, Vec<Sent>) {
        let (latency, tracking) = truth;
        let heading = 0.7;
        let mut state = Kinematics {
            pos: Vec2::new(-1.0, 0.5),
            vel: Vec2::zeros(),
            orientation: heading,
            angular_vel: 0.0,
        };
        let mut rng = SplitMix64::new(9);
        let (mut frames, mut sent) = (Vec::new(), Vec::new());
        let end = changes.last().map_or(0, |c| c.0) + 2000;
        let command_at = |ms: u64| changes.iter().rev().find(|c| c.0 <= ms).map_or(Vec2::zeros(), |c| c.1);
        let mut last_send = None;
        for ms in 0..end {
            let t = ms as f64 * 1e-3;
            let current = command_at(ms);
            if last_send.is_none_or(|l| ms - l >= 16) || changes.iter().any(|c| c.0 == ms) {
                last_send = Some(ms);
                sent.push(Sent {
                    t: ORIGIN + t,
                    command: RobotCommand {
                        id: 3,
                        forward: current.x,
                        left: current.y,
                        ..RobotCommand::default()
                    },
                });
            }
            // What acts now was sent a dead time ago (whole milliseconds here).
            let acting = command_at(ms.saturating_sub((latency * 1e3).round() as u64));
            let local = LocalVelocity {
                forward: acting.x,
                left: acting.y,
                angular: 0.0,
            };
            if ms % 17 == 5 {
                let pos = state.pos + Vec2::new(rng.normal(), rng.normal()) * noise;
                frames.push(CameraDetections {
                    t_capture: t,
                    received: ORIGIN + t + DELAY + rng.uniform(0.0, 0.001),
                    blue: vec![RobotDetection {
                        id: 3,
                        pos,
                        orientation: Some(heading + rng.normal() * 0.01),
                        confidence: 0.9,
                    }],
                    ..CameraDetections::default()
                });
            }
            state = firmware::step(state, Some(local), 0.001, &tracking);
        }
        (frames, sent)
    }

    /// Steps of 1.5 and 3 m/s along the robot's left, held 1.8 to 2 s.
    fn changes(cycles: usize) -> Vec<(u64, Vec2)> {
        let mut at = 1000;
        let mut out = Vec::new();
        for k in 0..cycles * 6 {
            let factor = [1.0, -1.0, 0.0, -1.0, 1.0, 0.0][k % 6];
            out.push((at, Vec2::new(0.3, 1.5) * factor));
            at += 1800 + (k as u64 * 37) % 200;
        }
        out
    }

    #[test]
    fn the_firmware_models_latency_acceleration_and_lag_come_back() {
        let tracking = Tracking {
            max_accel: 3.2,
            max_angular_accel: 30.0,
            lag: 0.04,
        };
        let (frames, sent) = drive((0.017, tracking), &changes(4), 0.001);
        let calibration = calibrate(&frames, Color::Blue, &sent, DELAY).expect("a calibration");
        assert!(calibration.unfitted.is_empty());
        let robot = calibration.robots[0];
        assert_eq!((robot.id, robot.steps_found), (3, 24));
        assert!(robot.steps >= 20, "{robot:?}");
        assert!((robot.latency - 0.017).abs() < 0.0005, "{robot:?}");
        assert!((robot.accel / 3.2 - 1.0).abs() < 0.01, "{robot:?}");
        assert!((robot.lag - 0.04).abs() < 0.004, "{robot:?}");
        assert!((robot.reached - 1.0).abs() < 0.005, "{robot:?}");
        assert_eq!(
            calibration.estimator_lines(),
            format!(
                "command_latency_ms = {:.1}\nrobot_lag_ms = {:.0}\n",
                robot.latency * 1e3,
                robot.lag * 1e3
            )
        );
        assert_eq!(
            calibration.motion_lines(),
            format!("max_accel = {:.2}\n", (robot.accel * 100.0).floor() / 100.0)
        );
        // The yellow team has no robot 3: nothing to fit.
        assert!(calibrate(&frames, Color::Yellow, &sent, DELAY).is_none());
    }

    #[test]
    fn a_configured_vision_latency_is_taken_out_of_the_dead_time() {
        let tracking = Tracking {
            max_accel: 4.0,
            max_angular_accel: 30.0,
            lag: 0.0,
        };
        let (frames, sent) = drive((0.012, tracking), &changes(2), 0.0005);
        // Told the cameras take 2 ms less than they do, the dead time is 2 ms longer.
        let calibration = calibrate(&frames, Color::Blue, &sent, DELAY - 0.002).expect("a calibration");
        let robot = calibration.robots[0];
        assert!((robot.latency - 0.014).abs() < 0.0005, "{robot:?}");
        assert!(robot.lag < 0.003, "{robot:?}");
    }

    fn held_command(t: f64, forward: f64, angular: f64) -> Sent {
        Sent {
            t,
            command: RobotCommand {
                id: 1,
                forward,
                angular,
                ..RobotCommand::default()
            },
        }
    }

    #[test]
    fn a_step_is_a_change_between_two_held_commands_of_a_continuous_stream() {
        let stream = |f: &dyn Fn(f64) -> (f64, f64), until: f64| -> Vec<Sent> {
            (0..(until * 60.0) as usize)
                .map(|k| {
                    let t = k as f64 / 60.0;
                    let (forward, angular) = f(t);
                    held_command(t, forward, angular)
                })
                .collect()
        };
        let found = steps(&stream(&|t| (if t < 1.0 { 0.0 } else { 1.0 }, 0.0), 2.0));
        assert_eq!(found.len(), 1);
        assert!((found[0].t - 1.0).abs() < 0.02 && found[0].after.forward == 1.0);
        // Too small, held too briefly before or after, turning, or after a gap: none.
        assert!(steps(&stream(&|t| (if t < 1.0 { 0.0 } else { 0.4 }, 0.0), 2.0)).is_empty());
        assert!(steps(&stream(&|t| (if t < 0.4 { 0.0 } else { 1.0 }, 0.0), 2.0)).is_empty());
        assert!(steps(&stream(&|t| (if t < 1.0 { 0.0 } else { 1.0 }, 0.0), 1.2)).is_empty());
        assert!(steps(&stream(&|t| (if t < 1.0 { 0.0 } else { 1.0 }, 1.0), 2.0)).is_empty());
        let mut gap = stream(&|t| (if t < 1.0 { 0.0 } else { 1.0 }, 0.0), 2.0);
        gap.retain(|s| !(0.8..1.0).contains(&s.t));
        assert!(steps(&gap).is_empty());
        // A ramp of small changes is no step either.
        assert!(steps(&stream(&|t| ((t - 0.5).clamp(0.0, 1.0) * 2.0, 0.0), 3.0)).is_empty());
    }

    #[test]
    fn captures_are_placed_on_the_log_clock_through_a_drift() {
        // The log clock runs 50 ppm fast against the cameras' and lies 1.7e9 s ahead.
        let frames: Vec<CameraDetections> = (0..6000)
            .map(|k| {
                let t = 100.0 + k as f64 / 60.0;
                CameraDetections {
                    t_capture: t,
                    received: ORIGIN + t * (1.0 + 50e-6) + DELAY + 0.0005 * ((k % 7) as f64),
                    ..CameraDetections::default()
                }
            })
            .collect();
        let clock = CaptureClock::from_frames(&frames, DELAY).unwrap();
        for t in [100.0, 150.0, 199.0] {
            let expected = ORIGIN + t * (1.0 + 50e-6);
            assert!(
                (clock.log_time(t) - expected).abs() < 1e-5,
                "{t}: {}",
                clock.log_time(t) - expected
            );
        }
        assert!(CaptureClock::from_frames(&[], DELAY).is_none());
    }
}
