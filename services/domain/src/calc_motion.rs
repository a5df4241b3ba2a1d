//! CalcMotion2D: near-time-optimal motion to rest (algorithms.md section 1, seed section 2).
//!
//! Each axis is a double integrator with |a| <= A and |v| <= V. The 1D problem (reach `xf` with
//! zero velocity) is solved exactly as a sequence of at most three constant-acceleration phases.
//! The 2D problem splits the budgets between the two axes of a planning frame,
//! (A cos alpha, V cos alpha) for x and (A sin alpha, V sin alpha) for y, and searches alpha
//! until both axes take the same time (Kalmar-Nagy et al., 2004). The frame is not the field's:
//! the planner tries two frames defined by the problem (along the start velocity, along the
//! displacement) and keeps the faster plan, so the time does not depend on
//! how the problem lies on the field. An axis that starts above its share of V lowers the
//! other axis' speed cap, so |v| <= max(V, |v0|) holds for the vector. Orientation is a
//! separate 1D profile on the wrapped angle.
//!
//! Everything here is pure, deterministic and allocation-free: a trajectory is a small `Copy`
//! value holding its phases in a fixed array.

use crate::geometry::{wrap_angle, Vec2};
use std::f64::consts::{FRAC_1_SQRT_2, PI, TAU};

/// Limits are clamped to at least this, so a zero or NaN limit gives a very slow but finite
/// trajectory instead of a division by zero.
const MIN_LIMIT: f64 = 1e-9;
/// An infinite acceleration would make every phase 0 * inf; no robot comes near this.
const MAX_ACCEL: f64 = 1e6;
/// The search stops once the two axis times agree to this (s). This makes a straight line
/// from rest match the exact reference to 1e-9 s.
const SYNC_TOLERANCE: f64 = 1e-9;
/// `calc_motion_2d_quick` stops once the axis times agree to this (s): a trajectory at most
/// about a millisecond slower than the synchronised one in its frame, for a third fewer splits.
const QUICK_SYNC_TOLERANCE: f64 = 1e-3;
/// Hard cap on evaluated splits per frame (typically 4-7 are needed).
const MAX_SYNC_STEPS: usize = 16;
/// The split is searched as s = ln tan alpha, clamped to this: shares down to 1e-17 of the
/// budget, far below anything a plan needs.
const MAX_LOG_TAN: f64 = 40.0;

/// Acceleration and speed limits of one axis (magnitudes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits1D {
    /// Maximum |acceleration| (m/s^2 or rad/s^2).
    pub accel: f64,
    /// Maximum |velocity| (m/s or rad/s); may be `f64::INFINITY` for "no speed limit".
    pub speed: f64,
}

impl Limits1D {
    pub fn new(accel: f64, speed: f64) -> Self {
        Self { accel, speed }
    }

    /// The limits actually used: positive, finite acceleration; positive speed (infinity
    /// allowed). NaN maps to the minimum (`f64::max` ignores a NaN operand).
    #[inline(always)]
    fn sanitized(self) -> (f64, f64) {
        (
            if self.accel > MIN_LIMIT {
                self.accel.min(MAX_ACCEL)
            } else {
                MIN_LIMIT
            },
            self.speed.max(MIN_LIMIT),
        )
    }
}

/// The limits of a robot: linear (per trajectory, shared between the axes) and angular.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionLimits {
    /// m/s
    pub max_speed: f64,
    /// m/s^2
    pub max_accel: f64,
    /// rad/s
    pub max_angular_speed: f64,
    /// rad/s^2
    pub max_angular_accel: f64,
}

impl Default for MotionLimits {
    /// algorithms.md section 1 tunable defaults: V 3 m/s, A 3 m/s^2, 4pi rad/s, 4pi rad/s^2.
    fn default() -> Self {
        Self {
            max_speed: 3.0,
            max_accel: 3.0,
            max_angular_speed: 4.0 * PI,
            max_angular_accel: 4.0 * PI,
        }
    }
}

impl MotionLimits {
    /// The full linear budget as one axis would see it (a straight line).
    pub fn linear(&self) -> Limits1D {
        Limits1D::new(self.max_accel, self.max_speed)
    }

    pub fn angular(&self) -> Limits1D {
        Limits1D::new(self.max_angular_accel, self.max_angular_speed)
    }
}

/// One constant-acceleration piece of a 1D trajectory.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Phase {
    /// Time since the start of the trajectory at which the phase begins (s).
    pub start_time: f64,
    pub duration: f64,
    /// State at the start of the phase.
    pub position: f64,
    pub velocity: f64,
    pub accel: f64,
}

impl Phase {
    /// (x, v) after `dt` seconds into the phase: x = xi + vi t + a t^2 / 2.
    pub fn state_after(&self, dt: f64) -> (f64, f64) {
        (
            self.position + self.velocity * dt + 0.5 * self.accel * dt * dt,
            self.velocity + self.accel * dt,
        )
    }
}

/// The phase durations and (signed) accelerations of a 1D solution, before positions are
/// attached. Shared by the time-only and the full functions so they agree to the last bit.
#[derive(Clone, Copy)]
struct Profile {
    durations: [f64; 3],
    accels: [f64; 3],
}

impl Profile {
    #[inline(always)]
    fn total_time(&self) -> f64 {
        self.durations[0] + self.durations[1] + self.durations[2]
    }
}

/// Solves the 1D problem for a displacement `distance` from velocity `v0` (algorithms.md
/// section 1, "1D, time-optimal"). `accel` and `speed` must already be sanitized and
/// `inv_accel` be `1 / accel` (the split search calls this about 25 times per plan;
/// multiplying by a reciprocal is much cheaper than dividing).
#[inline(always)]
fn solve_profile(distance: f64, v0: f64, accel: f64, inv_accel: f64, speed: f64) -> Profile {
    // Signed distance covered by braking at full deceleration right now.
    let stop_distance = 0.5 * v0 * v0.abs() * inv_accel;
    let excess = distance - stop_distance;
    if excess == 0.0 {
        // Braking lands exactly on the target (also "already there at rest": 0 s).
        return Profile {
            durations: [v0.abs() * inv_accel, 0.0, 0.0],
            accels: [-accel.copysign(v0), 0.0, 0.0],
        };
    }
    // Mirror so the final approach is in the +x direction (sigma = +1).
    let sigma = if excess > 0.0 { 1.0 } else { -1.0 };
    let d = distance * sigma;
    let v = v0 * sigma;
    let a = accel * sigma;
    if v <= speed {
        // A negative v (moving away) needs no special case: phase 1 passes through zero.
        let peak = (accel * d + 0.5 * v * v).max(0.0).sqrt();
        if peak <= speed {
            // Triangle: accelerate to the peak, brake to rest.
            Profile {
                durations: [((peak - v) * inv_accel).max(0.0), peak * inv_accel, 0.0],
                accels: [a, -a, 0.0],
            }
        } else {
            // Trapezoid: accelerate to V, cruise, brake; the two ramps cover
            // (V^2 - v^2) / 2A + V^2 / 2A.
            let ramps = (2.0 * speed * speed - v * v) * 0.5 * inv_accel;
            let cruise = ((d - ramps) / speed).max(0.0);
            Profile {
                durations: [(speed - v) * inv_accel, cruise, speed * inv_accel],
                accels: [a, 0.0, -a],
            }
        }
    } else {
        // Faster than V towards the target: slow down to V, cruise, brake; the ramps cover
        // (v^2 - V^2) / 2A + V^2 / 2A = v^2 / 2A <= d, so the cruise is never negative (up to
        // rounding).
        let ramps = v * v * 0.5 * inv_accel;
        let cruise = ((d - ramps) / speed).max(0.0);
        Profile {
            durations: [(v - speed) * inv_accel, cruise, speed * inv_accel],
            accels: [-a, 0.0, -a],
        }
    }
}

/// `solve_profile` from unsanitized limits.
#[inline(always)]
fn profile_for(distance: f64, v0: f64, limits: Limits1D) -> Profile {
    let (accel, speed) = limits.sanitized();
    solve_profile(distance, v0, accel, 1.0 / accel, speed)
}

/// The time-optimal 1D duration from (x0, v0) to rest at `xf`, without building phases.
/// Always equal to `calc_motion_1d(x0, v0, xf, limits).duration()`.
#[inline]
pub fn time_1d(x0: f64, v0: f64, xf: f64, limits: Limits1D) -> f64 {
    profile_for(xf - x0, v0, limits).total_time()
}

/// A 1D time-optimal trajectory to rest: up to three constant-acceleration phases.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trajectory1D {
    phases: [Phase; 3],
    count: usize,
    duration: f64,
    start_position: f64,
    start_velocity: f64,
    end_position: f64,
    limits: Limits1D,
}

impl Trajectory1D {
    /// A trajectory that is already at rest at `position`.
    pub fn at_rest(position: f64) -> Self {
        Self {
            phases: [Phase::default(); 3],
            count: 0,
            duration: 0.0,
            start_position: position,
            start_velocity: 0.0,
            end_position: position,
            limits: Limits1D::new(MIN_LIMIT, MIN_LIMIT),
        }
    }

    fn build(x0: f64, v0: f64, distance: f64, limits: Limits1D) -> Self {
        let profile = profile_for(distance, v0, limits);
        let (accel, speed) = limits.sanitized();
        let mut phases = [Phase::default(); 3];
        let mut count = 0;
        let (mut time, mut position, mut velocity) = (0.0, x0, v0);
        for (&duration, &phase_accel) in profile.durations.iter().zip(&profile.accels) {
            if duration > 0.0 {
                let phase = Phase {
                    start_time: time,
                    duration,
                    position,
                    velocity,
                    accel: phase_accel,
                };
                (position, velocity) = phase.state_after(duration);
                phases[count] = phase;
                count += 1;
            }
            // Accumulated like `Profile::total_time`, so the duration matches `time_1d`.
            time += duration;
        }
        Self {
            phases,
            count,
            duration: time,
            start_position: x0,
            start_velocity: v0,
            end_position: position,
            limits: Limits1D::new(accel, speed),
        }
    }

    /// Total time to rest (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The non-empty phases, in order.
    pub fn phases(&self) -> &[Phase] {
        &self.phases[..self.count]
    }

    /// The (sanitized) limits the trajectory was planned with.
    pub fn limits(&self) -> Limits1D {
        self.limits
    }

    pub fn start_state(&self) -> (f64, f64) {
        (self.start_position, self.start_velocity)
    }

    /// Where the trajectory comes to rest (the target, up to rounding).
    pub fn end_position(&self) -> f64 {
        self.end_position
    }

    fn phase_at(&self, t: f64) -> Option<&Phase> {
        self.phases().iter().find(|p| t < p.start_time + p.duration)
    }

    /// (position, velocity) at time `t`: the start state before 0, at rest at the end from
    /// `duration()` on.
    pub fn state_at(&self, t: f64) -> (f64, f64) {
        if t.is_nan() || t <= 0.0 {
            return (self.start_position, self.start_velocity);
        }
        match self.phase_at(t) {
            Some(phase) => phase.state_after(t - phase.start_time),
            None => (self.end_position, 0.0),
        }
    }

    pub fn position_at(&self, t: f64) -> f64 {
        self.state_at(t).0
    }

    pub fn velocity_at(&self, t: f64) -> f64 {
        self.state_at(t).1
    }

    /// The commanded acceleration at `t` (that of the first phase before 0, zero at rest).
    pub fn accel_at(&self, t: f64) -> f64 {
        self.phase_at(t.max(0.0)).map_or(0.0, |p| p.accel)
    }
}

/// The time-optimal 1D trajectory from (x0, v0) to rest at `xf`.
pub fn calc_motion_1d(x0: f64, v0: f64, xf: f64, limits: Limits1D) -> Trajectory1D {
    Trajectory1D::build(x0, v0, xf - x0, limits)
}

/// A synchronised 2D trajectory: two independent 1D motions along the axes of a planning
/// frame, sharing the budget. The frame is chosen per problem (see `plan`), so `x` and `y`
/// are coordinates along `frame` and along `frame` turned by +90 degrees, not field axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trajectory2D {
    /// The motion along `frame`.
    pub x: Trajectory1D,
    /// The motion along `frame` turned counter-clockwise by 90 degrees.
    pub y: Trajectory1D,
    /// The unit vector of the first planning axis, in field coordinates.
    pub frame: Vec2,
}

impl Trajectory2D {
    /// Time until both axes are at rest (s).
    pub fn duration(&self) -> f64 {
        self.x.duration().max(self.y.duration())
    }

    /// The field vector with coordinates (`along`, `across`) in the planning frame.
    #[inline]
    pub fn to_field(&self, along: f64, across: f64) -> Vec2 {
        let f = self.frame;
        Vec2::new(f.x * along - f.y * across, f.y * along + f.x * across)
    }

    pub fn position_at(&self, t: f64) -> Vec2 {
        self.to_field(self.x.position_at(t), self.y.position_at(t))
    }

    pub fn velocity_at(&self, t: f64) -> Vec2 {
        self.to_field(self.x.velocity_at(t), self.y.velocity_at(t))
    }

    pub fn acceleration_at(&self, t: f64) -> Vec2 {
        self.to_field(self.x.accel_at(t), self.y.accel_at(t))
    }

    /// (position, velocity) at `t`.
    pub fn state_at(&self, t: f64) -> (Vec2, Vec2) {
        let (x, vx) = self.x.state_at(t);
        let (y, vy) = self.y.state_at(t);
        (self.to_field(x, y), self.to_field(vx, vy))
    }

    pub fn end_position(&self) -> Vec2 {
        self.to_field(self.x.end_position(), self.y.end_position())
    }
}

/// One evaluated budget split (cos alpha, sin alpha).
#[derive(Clone, Copy)]
struct Split {
    /// ln tan alpha
    log_tan: f64,
    cos: f64,
    sin: f64,
    /// Tx - Ty: increasing in alpha (x loses budget, y gains it).
    gap: f64,
    /// (Tx - Ty) / (Tx + Ty), the function whose root is searched (see `synchronise`).
    balance: f64,
    /// min(Tx, Ty): a lower bound of the synchronised time (see `synchronise`).
    lower: f64,
    /// max(Tx, Ty)
    time: f64,
}

/// The start of one axis, for `shared_speed_cap`: |v0| along it, its acceleration and its
/// speed cap.
#[derive(Clone, Copy)]
struct AxisStart {
    speed: f64,
    accel: f64,
    cap: f64,
}

/// The speed cap of the `slow` axis (starting within its cap) while the `fast` axis starts
/// above its own and sheds the excess at full deceleration.
///
/// Each axis' |v| stays below max(|v0| - a t, cap) (the fast one) and min(|v0| + a t, cap)
/// (the slow one), and the sum of their squares is convex on each piece between the corners,
/// so |v| can only peak at t = 0 (|v0|), where the fast axis is down to its cap (fine: the
/// shares of V^2 sum to V^2), or where the slow axis reaches its cap while the fast one still
/// brakes. Only the last can exceed `bound_sq`; the cap is lowered just enough that it does
/// not: the largest gain e with (u_f - e a_f / a_s)^2 + (u_s + e)^2 <= bound_sq.
#[inline(always)]
fn shared_speed_cap(fast: AxisStart, slow: AxisStart, bound_sq: f64) -> f64 {
    // The slow axis reaches its cap only after the fast one is down to its own.
    if (slow.cap - slow.speed) * fast.accel >= (fast.speed - fast.cap) * slow.accel {
        return slow.cap;
    }
    let k = fast.accel / slow.accel;
    let b = slow.speed - k * fast.speed;
    // <= 0: |v0|^2 is within the bound.
    let c = (fast.speed * fast.speed + slow.speed * slow.speed - bound_sq).min(0.0);
    let q = 1.0 + k * k;
    let root = (b * b - q * c).sqrt();
    // The larger root of q e^2 + 2 b e + c, in the form that does not cancel.
    let gain = if b > 0.0 { -c / (b + root) } else { (root - b) / q };
    slow.cap.min(slow.speed + gain)
}

/// `v` (field coordinates) in the frame whose first axis is the unit vector `frame`.
#[inline(always)]
fn into_frame(frame: Vec2, v: Vec2) -> Vec2 {
    Vec2::new(frame.x * v.x + frame.y * v.y, frame.x * v.y - frame.y * v.x)
}

/// One 2D problem in a planning frame: from the origin with velocity `v0` to rest at `delta`.
#[derive(Clone, Copy)]
struct Problem {
    /// The unit vector of the first axis, in field coordinates.
    frame: Vec2,
    delta: Vec2,
    v0: Vec2,
    accel: f64,
    speed: f64,
    /// max(V, |v0|)^2: no trajectory goes faster than this (V or its start speed).
    speed_bound_sq: f64,
}

impl Problem {
    /// The problem `(delta, v0)` (field coordinates) seen in the frame whose first axis is the
    /// unit vector `frame`.
    #[inline(always)]
    fn in_frame(frame: Vec2, delta: Vec2, v0: Vec2, limits: &MotionLimits) -> Self {
        let speed = limits.max_speed.max(MIN_LIMIT);
        Self {
            frame,
            delta: into_frame(frame, delta),
            v0: into_frame(frame, v0),
            accel: limits.max_accel,
            speed,
            speed_bound_sq: (speed * speed).max(v0.norm_squared()),
        }
    }

    /// The axis limits for the budget split (cos alpha, sin alpha): A and V split like the
    /// vector (cos, sin), and the speed cap of an axis lowered where the other sheds a start
    /// speed above its share (see `shared_speed_cap`), so |v| <= max(V, |v0|) holds for the
    /// vector, not just per axis.
    #[inline(always)]
    fn axis_limits(&self, cos: f64, sin: f64) -> (Limits1D, Limits1D) {
        let (ax, sx) = Limits1D::new(self.accel * cos, self.speed * cos).sanitized();
        let (ay, sy) = Limits1D::new(self.accel * sin, self.speed * sin).sanitized();
        let x = AxisStart {
            speed: self.v0.x.abs(),
            accel: ax,
            cap: sx,
        };
        let y = AxisStart {
            speed: self.v0.y.abs(),
            accel: ay,
            cap: sy,
        };
        let (sx, sy) = if x.speed > sx && y.speed < sy {
            (sx, shared_speed_cap(x, y, self.speed_bound_sq))
        } else if y.speed > sy && x.speed < sx {
            (shared_speed_cap(y, x, self.speed_bound_sq), sy)
        } else {
            (sx, sy)
        };
        (Limits1D::new(ax, sx), Limits1D::new(ay, sy))
    }

    /// The axis times for the budget split (cos alpha, sin alpha).
    #[inline(always)]
    fn split(&self, log_tan: f64, cos: f64, sin: f64) -> Split {
        let (lx, ly) = self.axis_limits(cos, sin);
        let tx = profile_for(self.delta.x, self.v0.x, lx).total_time();
        let ty = profile_for(self.delta.y, self.v0.y, ly).total_time();
        Split {
            log_tan,
            cos,
            sin,
            gap: tx - ty,
            balance: (tx - ty) / (tx + ty),
            lower: tx.min(ty),
            time: tx.max(ty),
        }
    }

    /// The split with tan alpha = exp(log_tan).
    #[inline(always)]
    fn split_at(&self, log_tan: f64) -> Split {
        let log_tan = log_tan.clamp(-MAX_LOG_TAN, MAX_LOG_TAN);
        let tan = log_tan.exp();
        let cos = 1.0 / (1.0 + tan * tan).sqrt();
        self.split(log_tan, cos, tan * cos)
    }

    /// An axis already at rest on its target takes 0 s whatever its budget, so the split search
    /// would only drive alpha to its limit: the whole budget goes to the other axis directly.
    #[inline(always)]
    fn one_axis_done(&self) -> Option<Split> {
        let x_done = self.delta.x == 0.0 && self.v0.x == 0.0;
        let y_done = self.delta.y == 0.0 && self.v0.y == 0.0;
        if y_done {
            return Some(self.split(f64::NEG_INFINITY, 1.0, 0.0));
        }
        if x_done {
            return Some(self.split(f64::INFINITY, 0.0, 1.0));
        }
        None
    }

    /// The even split, which `synchronise` starts from.
    #[inline(always)]
    fn even_split(&self) -> Split {
        self.split(0.0, FRAC_1_SQRT_2, FRAC_1_SQRT_2)
    }
}

/// Finds the split where both axes take the same time (algorithms.md section 1, "2D
/// synchronisation", there by bisection on alpha). The root is searched on the balance
/// b = (Tx - Ty) / (Tx + Ty) as a function of s = ln tan alpha: increasing, and near the root
/// about (ln Tx - ln Ty) / 2, nearly linear in s (an axis from rest takes
/// 2 sqrt(d / (A cos alpha)): slope 1/4 where acceleration dominates, about 1/2 where the
/// cruise does). From the even split a Newton step with slope 1/4, repeated with doubled
/// length until the root is bracketed, then Illinois steps (regula falsi halving the kept
/// end when the same end is replaced twice in a row); typically 4-7 splits instead of the
/// bisection's 16. Stops early once the frame cannot beat `to_beat`. Returns the best split
/// seen (smallest max(Tx, Ty)), which matters where an axis time jumps (the braking direction
/// flips with the budget) and the two times never meet.
#[inline(always)]
fn synchronise(problem: &Problem, to_beat: f64) -> Split {
    synchronise_within(problem, to_beat, SYNC_TOLERANCE)
}

/// `synchronise`, stopping once the axis times agree to `tolerance` (s).
#[inline(always)]
fn synchronise_within(problem: &Problem, to_beat: f64, tolerance: f64) -> Split {
    if let Some(done) = problem.one_axis_done() {
        return done;
    }
    let mut current = problem.even_split();
    let mut best = current;
    // The latest splits with h < 0 (alpha too small) and h > 0.
    let (mut low, mut high): (Option<Split>, Option<Split>) = (None, None);
    let mut last_replaced_high = None;
    let mut reach = 2.0;
    let mut lower = 0.0f64;
    for _ in 1..MAX_SYNC_STEPS {
        // Tx grows with alpha and Ty falls, so the synchronised time is at least the faster
        // axis' time of every split: once that reaches `to_beat`, this frame cannot win.
        lower = lower.max(current.lower);
        if current.gap.abs() < tolerance || !current.balance.is_finite() || lower >= to_beat {
            break;
        }
        let replaced_high = current.balance > 0.0;
        if replaced_high {
            high = Some(current);
        } else {
            low = Some(current);
        }
        let next = match (&mut low, &mut high) {
            (Some(lo), Some(hi)) => {
                if last_replaced_high == Some(replaced_high) {
                    // Illinois: the end kept twice weighs half.
                    if replaced_high {
                        lo.balance *= 0.5;
                    } else {
                        hi.balance *= 0.5;
                    }
                }
                let (lo, hi) = (*lo, *hi);
                lo.log_tan + (hi.log_tan - lo.log_tan) * lo.balance / (lo.balance - hi.balance)
            }
            _ => {
                let step = -2.0 * reach * current.balance;
                reach *= 2.0;
                current.log_tan + step
            }
        };
        last_replaced_high = Some(replaced_high);
        // Clamped at the ends without a root there: stop.
        if next.abs() >= MAX_LOG_TAN && current.log_tan.abs() >= MAX_LOG_TAN {
            break;
        }
        current = problem.split_at(next);
        // A NaN time (NaN input) is taken too, so it propagates instead of being ignored.
        if current.time < best.time || current.time.is_nan() {
            best = current;
        }
    }
    best
}

/// The planning frames tried, both defined by the problem itself so that rotating the problem
/// rotates them along and the plan does not depend on the field's axes: along the start
/// velocity (the axis across starts at rest) and along the displacement (the axis across has
/// no distance to cover). The field frame serves only when there is neither a velocity nor a
/// displacement (nothing to do). The component across the defining vector is exactly zero, so
/// the collinear cases are the exact 1D solution (`Problem::one_axis_done`).
#[inline(always)]
fn frames(p0: Vec2, v0: Vec2, target: Vec2, limits: &MotionLimits) -> (Problem, Option<Problem>) {
    let delta = target - p0;
    let unit = |v: Vec2| {
        let norm = v.norm();
        (norm > 0.0 && norm.is_finite()).then(|| (v / norm, norm))
    };
    let along_v0 = unit(v0).map(|(frame, norm)| Problem {
        v0: Vec2::new(norm, 0.0),
        ..Problem::in_frame(frame, delta, v0, limits)
    });
    let along_delta = unit(delta).map(|(frame, norm)| Problem {
        delta: Vec2::new(norm, 0.0),
        ..Problem::in_frame(frame, delta, v0, limits)
    });
    match (along_v0, along_delta) {
        (Some(first), second) => (first, second),
        (None, Some(first)) => (first, None),
        (None, None) => (Problem::in_frame(Vec2::new(1.0, 0.0), delta, v0, limits), None),
    }
}

/// The faster of the two frames' plans. The second search stops as soon as it cannot beat the
/// first (see `synchronise`). Both frames are always searched: choosing by a condition on the
/// state would make the time jump with the target, which searches over targets (interception)
/// do not survive.
#[inline(always)]
fn plan(p0: Vec2, v0: Vec2, target: Vec2, limits: &MotionLimits) -> (Problem, Split) {
    let (first, second) = frames(p0, v0, target, limits);
    let mut best = (first, synchronise(&first, f64::INFINITY));
    if let Some(second) = second {
        let split = synchronise(&second, best.1.time);
        if split.time < best.1.time {
            best = (second, split);
        }
    }
    best
}

/// CalcMotion2D: the synchronised trajectory from (p0, v0) to rest at `target`.
pub fn calc_motion_2d(p0: Vec2, v0: Vec2, target: Vec2, limits: &MotionLimits) -> Trajectory2D {
    let (problem, split) = plan(p0, v0, target, limits);
    build(p0, &problem, split)
}

/// A cheaper CalcMotion2D for searches over many candidate trajectories (obstacle
/// avoidance): synchronised in the first frame `calc_motion_2d` tries only (along the start
/// velocity, or the displacement from rest), to within `QUICK_SYNC_TOLERANCE`, about a third
/// of the splits. Within the limits like every split (|v| <= max(V, |v0|)), and never faster
/// than `calc_motion_2d`, but up to a few per cent slower where the other frame would win:
/// candidates ranked against each other with it rank as well (a detour's command comes from
/// its quick first leg, re-planned every frame), while the direct trajectory, which wins
/// whenever it is free, wants `calc_motion_2d`.
pub fn calc_motion_2d_quick(p0: Vec2, v0: Vec2, target: Vec2, limits: &MotionLimits) -> Trajectory2D {
    let (first, _) = frames(p0, v0, target, limits);
    let split = synchronise_within(&first, f64::INFINITY, QUICK_SYNC_TOLERANCE);
    build(p0, &first, split)
}

/// The trajectory of `problem` from `p0` with the budget split `split`.
#[inline(always)]
fn build(p0: Vec2, problem: &Problem, split: Split) -> Trajectory2D {
    let (lx, ly) = problem.axis_limits(split.cos, split.sin);
    let start = into_frame(problem.frame, p0);
    Trajectory2D {
        x: Trajectory1D::build(start.x, problem.v0.x, problem.delta.x, lx),
        y: Trajectory1D::build(start.y, problem.v0.y, problem.delta.y, ly),
        frame: problem.frame,
    }
}

/// The duration of `calc_motion_2d(p0, v0, target, limits)` without building it.
pub fn time_2d(p0: Vec2, v0: Vec2, target: Vec2, limits: &MotionLimits) -> f64 {
    plan(p0, v0, target, limits).1.time
}

/// An upper bound of `time_2d(p0, v0, target, limits)` for a few percent of its cost: the
/// time of the even split in the first frame `time_2d` tries, which `time_2d` only ever
/// improves on (it keeps the best split it sees), or its exact split when one axis has nothing
/// to do. Computed with the same operations, so `time_2d(..) <= time_2d_upper_bound(..)` holds
/// exactly, not just up to rounding: a caller may skip `time_2d` where this bound proves the
/// answer (the translation under a longer rotation).
pub fn time_2d_upper_bound(p0: Vec2, v0: Vec2, target: Vec2, limits: &MotionLimits) -> f64 {
    let (first, _) = frames(p0, v0, target, limits);
    match first.one_axis_done() {
        Some(done) => done.time,
        None => first.even_split().time,
    }
}

/// The smallest `time_1d` from (0, v0) to rest at any target in [lo, hi] (`lo <= hi`).
///
/// The time to rest at a target is quasiconvex in the target: with convex dynamics and limits
/// the targets reachable at rest within T form an interval, which only grows with T (the
/// robot may wait there). So the minimum is at the target nearest the braking point (where
/// braking at full deceleration now ends), at a cost of one `time_1d`.
pub fn min_time_1d_between(v0: f64, lo: f64, hi: f64, limits: Limits1D) -> f64 {
    let (accel, speed) = limits.sanitized();
    let inv_accel = 1.0 / accel;
    let braking_point = 0.5 * v0 * v0.abs() * inv_accel;
    let nearest = braking_point.max(lo).min(hi);
    solve_profile(nearest, v0, accel, inv_accel, speed).total_time()
}

/// A set of targets, relative to the start position: within the box [x_min, x_max] x
/// [y_min, y_max] and within [along_min, along_max] along the unit vector `direction`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetRegion {
    pub x_min: f64,
    pub x_max: f64,
    pub y_min: f64,
    pub y_max: f64,
    pub direction: Vec2,
    pub along_min: f64,
    pub along_max: f64,
}

impl TargetRegion {
    /// The targets within `radius` of the segment [a, b] (absolute positions), seen from `p0`;
    /// `direction` points from `p0` to the segment's middle (+x when they coincide).
    pub fn around_segment(p0: Vec2, a: Vec2, b: Vec2, radius: f64) -> Self {
        let (a, b) = (a - p0, b - p0);
        let middle = 0.5 * (a + b);
        let length = middle.norm();
        let direction = if length > 1e-9 {
            middle / length
        } else {
            Vec2::new(1.0, 0.0)
        };
        let (along_a, along_b) = (direction.dot(&a), direction.dot(&b));
        Self {
            x_min: a.x.min(b.x) - radius,
            x_max: a.x.max(b.x) + radius,
            y_min: a.y.min(b.y) - radius,
            y_max: a.y.max(b.y) + radius,
            direction,
            along_min: along_a.min(along_b) - radius,
            along_max: along_a.max(along_b) + radius,
        }
    }
}

/// A lower bound of `time_2d(p0, v0, target, limits)` over every target of `region` (relative
/// to `p0`), at the cost of three `time_1d`: whatever split CalcMotion2D picks, its trajectory
/// ends at rest on the target, and so does its projection on any direction, as a 1D motion
/// within some acceleration and speed limits; the 1D time-optimal time within those limits
/// (minimised over the region's range along that direction, see `min_time_1d_between`) is a
/// lower bound.
/// - Whatever the planning frame, |a| <= A (the axis shares are A cos alpha and A sin alpha,
///   up to the clamps of the sanitised limits) and |v| <= max(V, |v0|) (see
///   `Problem::axis_limits`), so both hold along the field's axes and along any direction.
///
/// Along the line to the target this is the straight-line time, exact from rest; the result
/// is shaved by 1e-9 relative to stay below `time_2d` despite rounding.
pub fn time_2d_lower_bound(v0: Vec2, region: &TargetRegion, limits: &MotionLimits) -> f64 {
    let (_, speed) = limits.linear().sanitized();
    // The raw A, not clamped at MAX_ACCEL: each axis share is clamped separately, so |a| may
    // reach sqrt(2) MAX_ACCEL; and an axis share clamped up to MIN_LIMIT adds to |a|.
    let raw_accel = if limits.max_accel > MIN_LIMIT {
        limits.max_accel.min(std::f64::consts::SQRT_2 * MAX_ACCEL)
    } else {
        MIN_LIMIT
    };
    let line_accel = raw_accel.hypot(MIN_LIMIT);
    // Likewise an axis speed cap clamped up to MIN_LIMIT.
    let line_speed = (v0.norm_squared().max(speed * speed) + 2.0 * MIN_LIMIT * MIN_LIMIT).sqrt();
    // `min_time_1d_between` without its sanitising, which could clamp line_accel.
    let inv_accel = 1.0 / line_accel;
    let fastest_within = |v: f64, lo: f64, hi: f64| {
        let nearest = (0.5 * v * v.abs() * inv_accel).max(lo).min(hi);
        solve_profile(nearest, v, line_accel, inv_accel, line_speed).total_time()
    };
    let x = fastest_within(v0.x, region.x_min, region.x_max);
    let y = fastest_within(v0.y, region.y_min, region.y_max);
    let line = fastest_within(region.direction.dot(&v0), region.along_min, region.along_max);
    let bound = x.max(y).max(line);
    bound - 1e-9 * (1.0 + bound)
}

/// `calc_rotation(theta0, omega0, theta_target, limits).duration()` without building the
/// trajectory (the same operations, so the same value to the last bit).
pub fn rotation_time(theta0: f64, omega0: f64, theta_target: f64, limits: &MotionLimits) -> f64 {
    let angular = limits.angular();
    let direct = wrap_angle(theta_target - theta0);
    let mut best_time = profile_for(direct, omega0, angular).total_time();
    if omega0 != 0.0 {
        for other in [direct - TAU, direct + TAU] {
            let time = profile_for(other, omega0, angular).total_time();
            if time < best_time {
                best_time = time;
            }
        }
    }
    best_time
}

/// The orientation profile from (theta0, omega0) to rest at `theta_target` (algorithms.md
/// section 1, "Orientation"). Plans on the wrapped difference; when the robot already spins,
/// also tries the other way round (difference -/+ 2pi) and keeps the faster. Positions along
/// the returned trajectory are unwrapped angles starting at `theta0`; wrap them for display.
pub fn calc_rotation(theta0: f64, omega0: f64, theta_target: f64, limits: &MotionLimits) -> Trajectory1D {
    let angular = limits.angular();
    let direct = wrap_angle(theta_target - theta0);
    let mut best_delta = direct;
    // From rest the wrapped difference (|d| <= pi) is always the shorter way.
    if omega0 != 0.0 {
        let mut best_time = profile_for(direct, omega0, angular).total_time();
        for other in [direct - TAU, direct + TAU] {
            let time = profile_for(other, omega0, angular).total_time();
            if time < best_time {
                best_time = time;
                best_delta = other;
            }
        }
    }
    Trajectory1D::build(theta0, omega0, best_delta, angular)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::angle_diff;
    use crate::random::SplitMix64;

    /// algorithms.md section 1, "Exact reference for tests".
    fn straight_line_reference(d: f64, accel: f64, speed: f64) -> f64 {
        if d <= speed * speed / accel {
            2.0 * (d / accel).sqrt()
        } else {
            d / speed + speed / accel
        }
    }

    fn limits(accel: f64, speed: f64) -> MotionLimits {
        MotionLimits {
            max_accel: accel,
            max_speed: speed,
            ..MotionLimits::default()
        }
    }

    #[test]
    fn one_dimension_from_rest_matches_exact_reference() {
        let lim = Limits1D::new(3.0, 3.0);
        for &d in &[1e-6, 0.01, 0.5, 2.9, 3.0, 3.1, 5.0, 9.0, 12.0] {
            let reference = straight_line_reference(d, 3.0, 3.0);
            assert!((time_1d(0.0, 0.0, d, lim) - reference).abs() < 1e-9);
            assert!((time_1d(1.0, 0.0, 1.0 - d, lim) - reference).abs() < 1e-9);
            let traj = calc_motion_1d(0.0, 0.0, d, lim);
            assert!((traj.duration() - reference).abs() < 1e-9);
            assert!((traj.end_position() - d).abs() < 1e-12);
        }
    }

    #[test]
    fn two_dimensions_from_rest_match_exact_reference_in_any_direction() {
        let mut rng = SplitMix64(7);
        for _ in 0..2000 {
            let (accel, speed) = (rng.uniform(0.5, 6.0), rng.uniform(0.5, 4.0));
            let p0 = Vec2::new(rng.uniform(-6.0, 6.0), rng.uniform(-4.5, 4.5));
            let target = Vec2::new(rng.uniform(-6.0, 6.0), rng.uniform(-4.5, 4.5));
            let lim = limits(accel, speed);
            let reference = straight_line_reference((target - p0).norm(), accel, speed);
            let t = time_2d(p0, Vec2::zeros(), target, &lim);
            assert!((t - reference).abs() < 1e-9, "{p0:?} -> {target:?}: {t} vs {reference}");
        }
        // Axis-aligned and diagonal with the default limits.
        let lim = MotionLimits::default();
        for target in [Vec2::new(4.0, 0.0), Vec2::new(0.0, -0.3), Vec2::new(2.0, 2.0)] {
            let reference = straight_line_reference(target.norm(), 3.0, 3.0);
            let traj = calc_motion_2d(Vec2::zeros(), Vec2::zeros(), target, &lim);
            assert!((traj.duration() - reference).abs() < 1e-9);
            // From rest the path is the straight segment.
            let mid = traj.position_at(0.5 * traj.duration());
            assert!(crate::geometry::distance_to_segment(mid, Vec2::zeros(), target) < 1e-6);
        }
    }

    #[test]
    fn one_dimension_profiles_cover_every_branch() {
        let lim = Limits1D::new(2.0, 1.0);
        // Triangle from rest: 0.25 m needs peak sqrt(2 * 0.25) = 0.707 < 1.
        let t = calc_motion_1d(0.0, 0.0, 0.25, lim);
        assert_eq!(t.phases().len(), 2);
        assert!((t.duration() - 2.0 * (0.25f64 / 2.0).sqrt()).abs() < 1e-12);
        // Trapezoid: cruise at exactly V.
        let t = calc_motion_1d(0.0, 0.0, 5.0, lim);
        assert_eq!(t.phases().len(), 3);
        assert!((t.phases()[1].velocity - 1.0).abs() < 1e-12);
        assert_eq!(t.phases()[1].accel, 0.0);
        // Above V towards the target: decelerate to V first.
        let t = calc_motion_1d(0.0, 2.5, 10.0, lim);
        assert_eq!(t.phases()[0].accel, -2.0);
        assert!((t.phases()[1].velocity - 1.0).abs() < 1e-12);
        assert!((t.end_position() - 10.0).abs() < 1e-9);
        // Target behind a fast robot: brake through zero and come back.
        let t = calc_motion_1d(0.0, 2.5, -1.0, lim);
        assert_eq!(t.phases()[0].accel, -2.0);
        assert!(t.state_at(1.0).0 > 1.0, "keeps going forward while braking");
        assert!((t.end_position() + 1.0).abs() < 1e-9);
        // Overshoot: too fast to stop before the target.
        let t = calc_motion_1d(0.0, 2.0, 0.5, lim);
        assert!((t.end_position() - 0.5).abs() < 1e-9);
        assert!(t.duration() > 1.0);
        // Braking lands exactly on the target: one phase.
        let t = calc_motion_1d(0.0, 2.0, 1.0, lim);
        assert_eq!(t.phases().len(), 1);
        assert!((t.duration() - 1.0).abs() < 1e-12);
        // Already there.
        let t = calc_motion_1d(3.0, 0.0, 3.0, lim);
        assert_eq!(t.duration(), 0.0);
        assert_eq!(t.phases().len(), 0);
        assert_eq!(t.state_at(1.0), (3.0, 0.0));
        assert_eq!(t.accel_at(0.0), 0.0);
    }

    #[test]
    fn one_dimension_is_mirror_symmetric() {
        let mut rng = SplitMix64(11);
        for _ in 0..10_000 {
            let lim = Limits1D::new(rng.uniform(0.5, 6.0), rng.uniform(0.5, 4.0));
            let (x0, v0, xf) = (rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
            let a = time_1d(x0, v0, xf, lim);
            let b = time_1d(-x0, -v0, -xf, lim);
            assert!((a - b).abs() < 1e-9 * (1.0 + a), "{a} vs {b}");
        }
    }

    #[test]
    fn state_is_clamped_outside_the_trajectory() {
        let traj = calc_motion_1d(1.0, -0.5, 2.0, Limits1D::new(3.0, 3.0));
        assert_eq!(traj.state_at(-1.0), (1.0, -0.5));
        assert_eq!(traj.accel_at(-1.0), 3.0);
        let end = traj.state_at(traj.duration() + 10.0);
        assert!((end.0 - 2.0).abs() < 1e-12 && end.1 == 0.0);
        assert_eq!(traj.accel_at(traj.duration() + 10.0), 0.0);
    }

    #[test]
    fn degenerate_inputs_stay_finite() {
        let lim = MotionLimits::default();
        let p = Vec2::new(1.0, -2.0);
        // Already there.
        let traj = calc_motion_2d(p, Vec2::zeros(), p, &lim);
        assert_eq!(traj.duration(), 0.0);
        assert_eq!(traj.position_at(0.3), p);
        assert_eq!(time_2d(p, Vec2::zeros(), p, &lim), 0.0);
        // At the target but moving: brake and come back.
        let traj = calc_motion_2d(p, Vec2::new(2.0, 0.0), p, &lim);
        assert!(traj.duration() > 0.0 && traj.duration().is_finite());
        assert!((traj.end_position() - p).norm() < 1e-9);
        // Zero, negative and NaN limits give a very slow but finite trajectory.
        for bad in [0.0, -1.0, f64::NAN] {
            let lim = limits(bad, bad);
            let t = time_2d(Vec2::zeros(), Vec2::new(0.1, 0.0), Vec2::new(1e-3, 0.0), &lim);
            assert!(t.is_finite() && t > 0.0, "{bad}: {t}");
            let traj = calc_motion_2d(Vec2::zeros(), Vec2::zeros(), Vec2::new(1e-3, 0.0), &lim);
            assert!(traj.position_at(1.0).x.is_finite());
        }
        // No speed limit.
        let lim = limits(3.0, f64::INFINITY);
        let t = time_2d(Vec2::zeros(), Vec2::zeros(), Vec2::new(12.0, 0.0), &lim);
        assert!((t - 4.0).abs() < 1e-9);
    }

    #[test]
    fn rotation_takes_the_wrapped_short_way_from_rest() {
        let lim = MotionLimits::default();
        let traj = calc_rotation(3.0, 0.0, -3.0, &lim);
        // -3 - 3 wraps to 2pi - 6 = +0.283: rotate positively across +pi.
        assert!(traj.state_at(0.01).1 > 0.0);
        assert!(angle_diff(traj.end_position(), -3.0).abs() < 1e-9);
        let expected = time_1d(0.0, 0.0, TAU - 6.0, lim.angular());
        assert!((traj.duration() - expected).abs() < 1e-12);
    }

    #[test]
    fn rotation_goes_the_other_way_round_when_spinning_fast() {
        let lim = MotionLimits::default();
        // Spinning at -4pi rad/s: stopping takes 2pi, so turning +0.5 the short way means
        // braking through a full turn and coming back 6.8 rad, while -5.78 is on the way.
        let traj = calc_rotation(0.0, -4.0 * PI, 0.5, &lim);
        let short_way = time_1d(0.0, -4.0 * PI, 0.5, lim.angular());
        let long_way = time_1d(0.0, -4.0 * PI, 0.5 - TAU, lim.angular());
        assert!(long_way < short_way);
        assert!((traj.duration() - long_way).abs() < 1e-12);
        assert!((traj.end_position() - (0.5 - TAU)).abs() < 1e-9);
        assert!(angle_diff(traj.end_position(), 0.5).abs() < 1e-9);
        // Spinning slowly towards the target keeps the direct way.
        let traj = calc_rotation(0.0, 1.0, 0.5, &lim);
        assert!((traj.end_position() - 0.5).abs() < 1e-9);
    }

    /// Checks one random case; returns the number of acceleration samples taken.
    fn check_case(p0: Vec2, v0: Vec2, target: Vec2, lim: &MotionLimits) {
        let traj = calc_motion_2d(p0, v0, target, lim);
        let duration = traj.duration();
        let context = format!("p0 {p0:?} v0 {v0:?} target {target:?} lim {lim:?}");
        assert!(duration.is_finite() && duration >= 0.0, "{context}");
        assert_eq!(time_2d(p0, v0, target, lim), duration, "{context}");

        // Starts where it is, ends at rest on the target.
        assert!((traj.position_at(0.0) - p0).norm() < 1e-12, "{context}");
        assert!((traj.velocity_at(0.0) - v0).norm() < 1e-12, "{context}");
        let final_error = (traj.position_at(duration) - target).norm();
        assert!(final_error < 1e-3, "{context}: final error {final_error}");
        let left = (duration - 1e-7).max(0.0);
        assert!(traj.velocity_at(left).norm() < 1e-2, "{context}");
        assert!(traj.velocity_at(duration).norm() < 1e-2, "{context}");

        // The axis budgets split A and V: (A cos, A sin) has norm A.
        let (ax, ay) = (traj.x.limits().accel, traj.y.limits().accel);
        assert!(((ax * ax + ay * ay).sqrt() - lim.max_accel).abs() < 1e-9 * lim.max_accel);

        // |a| never above A, per axis never above its budget; speed never above the larger of
        // the axis budget and the initial speed of that axis.
        let accel_bound = lim.max_accel * (1.0 + 1e-9);
        let speed_bound = lim.max_speed.max(v0.norm()) * (1.0 + 1e-9) + 1e-12;
        let check_at = |t: f64| {
            let a = traj.acceleration_at(t);
            assert!(a.norm() <= accel_bound, "{context}: |a| {} at {t}", a.norm());
            assert!(traj.x.accel_at(t).abs() <= ax * (1.0 + 1e-12), "{context}");
            assert!(traj.y.accel_at(t).abs() <= ay * (1.0 + 1e-12), "{context}");
            let v = traj.velocity_at(t);
            let (vx, vy) = (traj.x.velocity_at(t), traj.y.velocity_at(t));
            let vx_bound = traj.x.limits().speed.max(traj.x.start_state().1.abs()) * (1.0 + 1e-9) + 1e-12;
            let vy_bound = traj.y.limits().speed.max(traj.y.start_state().1.abs()) * (1.0 + 1e-9) + 1e-12;
            assert!(vx.abs() <= vx_bound && vy.abs() <= vy_bound, "{context} at {t}");
            assert!(v.norm() <= speed_bound, "{context}: |v| {} at {t}", v.norm());
        };
        const SAMPLES: usize = 16;
        for i in 0..=SAMPLES {
            check_at(duration * i as f64 / SAMPLES as f64);
        }
        for axis in [&traj.x, &traj.y] {
            for phase in axis.phases() {
                check_at(phase.start_time + 0.5 * phase.duration);
                // Continuity across phase boundaries.
                let end = phase.start_time + phase.duration;
                if end < axis.duration() {
                    let eps = 1e-9;
                    let (xa, va) = axis.state_at(end - eps);
                    let (xb, vb) = axis.state_at(end + eps);
                    assert!((xa - xb).abs() < 1e-6 && (va - vb).abs() < 1e-6, "{context}");
                }
            }
        }
    }

    #[test]
    fn random_cases_reach_the_target_within_limits() {
        let mut rng = SplitMix64(2014);
        for case in 0..100_000 {
            let lim = limits(rng.uniform(0.5, 6.0), rng.uniform(0.5, 4.0));
            let p0 = Vec2::new(rng.uniform(-6.0, 6.0), rng.uniform(-4.5, 4.5));
            let mut v0 = crate::geometry::from_polar(rng.uniform(0.0, 1.5 * lim.max_speed), rng.uniform(-PI, PI));
            let target = match case % 10 {
                // Already there, or nearly.
                0 => p0,
                1 => p0 + Vec2::new(rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)),
                // Behind a fast-moving robot.
                2 => p0 - v0 * rng.uniform(0.1, 1.0),
                _ => Vec2::new(rng.uniform(-6.0, 6.0), rng.uniform(-4.5, 4.5)),
            };
            if case % 7 == 0 {
                v0 = Vec2::zeros();
            }
            check_case(p0, v0, target, &lim);
        }
    }

    /// Random starts and targets like `random_cases_reach_the_target_within_limits` (speeds up
    /// to 1.5 V, targets at the start, next to it, behind a fast robot or anywhere).
    fn random_start_and_target(rng: &mut SplitMix64, case: usize) -> (Vec2, Vec2, Vec2, MotionLimits) {
        let lim = limits(rng.uniform(0.5, 6.0), rng.uniform(0.5, 4.0));
        let p0 = Vec2::new(rng.uniform(-6.0, 6.0), rng.uniform(-4.5, 4.5));
        let mut v0 = crate::geometry::from_polar(rng.uniform(0.0, 1.5 * lim.max_speed), rng.uniform(-PI, PI));
        let target = match case % 10 {
            0 => p0,
            1 => p0 + Vec2::new(rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01)),
            2 => p0 - v0 * rng.uniform(0.1, 1.0),
            3 => p0 + v0 * rng.uniform(0.1, 1.0),
            _ => Vec2::new(rng.uniform(-6.0, 6.0), rng.uniform(-4.5, 4.5)),
        };
        if case.is_multiple_of(7) {
            v0 = Vec2::zeros();
        }
        (p0, v0, target, lim)
    }

    /// The relaxation behind `time_2d_lower_bound`, checked: never above `time_2d`, whether
    /// the region is the target alone or a segment through it (up to 1 m) with a margin.
    #[test]
    fn the_lower_bound_is_below_time_2d() {
        let mut rng = SplitMix64(0x10_b0);
        let mut tight = 0;
        const CASES: usize = 200_000;
        for case in 0..CASES {
            let (p0, v0, target, lim) = random_start_and_target(&mut rng, case);
            let exact = time_2d(p0, v0, target, &lim);
            let point = TargetRegion::around_segment(p0, target, target, 0.0);
            let bound = time_2d_lower_bound(v0, &point, &lim);
            assert!(
                bound <= exact,
                "case {case}: {p0:?} {v0:?} -> {target:?}: {bound} > {exact}"
            );
            tight += usize::from(bound >= 0.9 * exact);
            let (a, b) = (
                target + crate::geometry::from_polar(rng.uniform(0.0, 1.0), rng.uniform(-PI, PI)),
                target + crate::geometry::from_polar(rng.uniform(0.0, 1.0), rng.uniform(-PI, PI)),
            );
            let fraction = rng.unit();
            let on_segment = a + (b - a) * fraction;
            let region = TargetRegion::around_segment(p0, a, b, rng.uniform(0.0, 0.2));
            let bound = time_2d_lower_bound(v0, &region, &lim);
            for inside in [on_segment, a, b] {
                let exact = time_2d(p0, v0, inside, &lim);
                assert!(
                    bound <= exact,
                    "case {case}: {p0:?} {v0:?} -> {region:?}: {bound} > {exact}"
                );
            }
        }
        // Useful too: within 10% for most targets.
        assert!(tight > CASES / 2, "{tight} / {CASES} within 10%");
        // Straight from rest it is the exact time.
        let lim = MotionLimits::default();
        let target = Vec2::new(2.0, 1.0);
        let bound = time_2d_lower_bound(
            Vec2::zeros(),
            &TargetRegion::around_segment(Vec2::zeros(), target, target, 0.0),
            &lim,
        );
        assert!((bound - time_2d(Vec2::zeros(), Vec2::zeros(), target, &lim)).abs() < 1e-8);
    }

    #[test]
    fn the_upper_bound_is_above_time_2d_exactly() {
        let mut rng = SplitMix64(0x0b_0e);
        for case in 0..100_000 {
            let (p0, v0, target, lim) = random_start_and_target(&mut rng, case);
            let exact = time_2d(p0, v0, target, &lim);
            let bound = time_2d_upper_bound(p0, v0, target, &lim);
            assert!(
                bound >= exact,
                "case {case}: {p0:?} {v0:?} -> {target:?}: {bound} < {exact}"
            );
        }
        // Exact when an axis has nothing to do.
        let lim = MotionLimits::default();
        let (p0, target) = (Vec2::new(1.0, 2.0), Vec2::new(3.0, 2.0));
        let v0 = Vec2::new(-0.5, 0.0);
        assert_eq!(time_2d_upper_bound(p0, v0, target, &lim), time_2d(p0, v0, target, &lim));
    }

    /// Every instant where either axis changes phase, both sides: |v|^2 is convex between
    /// them (both accelerations constant), so its maxima are among these.
    fn corners(traj: &Trajectory2D) -> Vec<f64> {
        let mut times = vec![0.0, traj.duration()];
        for axis in [&traj.x, &traj.y] {
            for phase in axis.phases() {
                let end = phase.start_time + phase.duration;
                times.extend([phase.start_time, end * (1.0 - 1e-12), end, end * (1.0 + 1e-12)]);
            }
        }
        times
    }

    /// The speed limit holds for the vector: |v| <= V from any start within V; from a start
    /// above V the speed never exceeds the start speed (the robot sheds it, and no axis gains
    /// speed faster than the other loses it).
    #[test]
    fn speed_limit_holds_for_the_vector() {
        let mut rng = SplitMix64(0x5_beed);
        let mut above = 0;
        for case in 0..200_000 {
            let speed = [2.0, 3.0, rng.uniform(0.5, 4.0)][case % 3];
            let lim = limits(rng.uniform(0.5, 6.0), speed);
            let p0 = Vec2::new(rng.uniform(-6.0, 6.0), rng.uniform(-4.5, 4.5));
            let v0 = crate::geometry::from_polar(rng.uniform(0.0, 3.0), rng.uniform(-PI, PI));
            let target = match case % 4 {
                0 => p0 + crate::geometry::from_polar(rng.uniform(0.0, 1.0), rng.uniform(-PI, PI)),
                1 => p0 + v0 * rng.uniform(-1.0, 2.0),
                _ => Vec2::new(rng.uniform(-6.0, 6.0), rng.uniform(-4.5, 4.5)),
            };
            let traj = calc_motion_2d(p0, v0, target, &lim);
            let bound = speed.max(v0.norm()) * (1.0 + 1e-9) + 1e-12;
            above += usize::from(v0.norm() > speed);
            let even = (0..=64).map(|i| traj.duration() * i as f64 / 64.0);
            for t in corners(&traj).into_iter().chain(even) {
                let v = traj.velocity_at(t).norm();
                assert!(
                    v <= bound,
                    "case {case}: {p0:?} {v0:?} -> {target:?} V {speed}: |v| {v} at {t}"
                );
            }
        }
        assert!(above > 10_000, "{above} starts above V");
    }

    /// The quick plan is a plan: to rest at the target, within the speed bound, never faster
    /// than `calc_motion_2d` and rarely much slower.
    #[test]
    fn the_quick_plan_reaches_the_target_within_limits_a_little_slower_at_most() {
        let mut rng = SplitMix64(0x9_1c4);
        let mut ratios = Vec::new();
        for case in 0..100_000 {
            let (p0, v0, target, lim) = random_start_and_target(&mut rng, case);
            let quick = calc_motion_2d_quick(p0, v0, target, &lim);
            let full = calc_motion_2d(p0, v0, target, &lim);
            let context = format!("case {case}: {p0:?} {v0:?} -> {target:?}");
            assert!(
                quick.duration() >= full.duration(),
                "{context}: {} < {}",
                quick.duration(),
                full.duration()
            );
            let (end, rest) = quick.state_at(quick.duration());
            assert!(
                (end - target).norm() < 1e-6 && rest.norm() < 1e-6,
                "{context}: ends at {end:?} {rest:?}"
            );
            let bound = lim.max_speed.max(v0.norm()) * (1.0 + 1e-9) + 1e-12;
            for t in corners(&quick) {
                assert!(
                    quick.velocity_at(t).norm() <= bound,
                    "{context}: |v| above {bound} at {t}"
                );
            }
            if full.duration() > 0.05 {
                ratios.push(quick.duration() / full.duration());
            }
        }
        ratios.sort_by(f64::total_cmp);
        let at = |q: f64| ratios[((ratios.len() - 1) as f64 * q) as usize];
        // Measured: p50 1.0000, p90 1.0009, p99 1.009, worst 1.06.
        let (p50, p90, p99, worst) = (at(0.5), at(0.9), at(0.99), at(1.0));
        assert!(
            p50 < 1.001 && p90 < 1.005 && p99 < 1.03 && worst < 1.1,
            "p50 {p50} p90 {p90} p99 {p99} worst {worst}"
        );
    }

    /// The plan does not depend on the field's axes: rotating start, velocity and target
    /// together gives the same time, with or without a speed limit.
    #[test]
    fn rotating_the_problem_keeps_the_time() {
        let mut rng = SplitMix64(0x0_7a7e);
        let mut worst = 0.0f64;
        for case in 0..100_000 {
            let (p0, v0, target, mut lim) = random_start_and_target(&mut rng, case);
            if case % 2 == 0 {
                lim.max_speed = f64::INFINITY;
            }
            let angle = rng.uniform(-PI, PI);
            let turn = |v: Vec2| crate::geometry::rotate(v, angle);
            let time = time_2d(p0, v0, target, &lim);
            let turned = time_2d(turn(p0), turn(v0), turn(target), &lim);
            worst = worst.max((time - turned).abs());
            assert!(
                (time - turned).abs() < 1e-9,
                "case {case}: {p0:?} {v0:?} -> {target:?} {lim:?} turned by {angle}: {time} vs {turned}"
            );
            // The trajectory turns along.
            let traj = calc_motion_2d(turn(p0), turn(v0), turn(target), &lim);
            let half = 0.5 * traj.duration();
            let straight = calc_motion_2d(p0, v0, target, &lim);
            assert!(
                (traj.position_at(half) - turn(straight.position_at(half))).norm() < 1e-6,
                "case {case}"
            );
        }
        assert!(worst < 1e-9, "{worst}");
    }

    /// The minimum over an interval is at the target nearest the braking point: no sampled
    /// target of the interval is faster.
    #[test]
    fn min_time_1d_between_is_the_minimum_over_the_interval() {
        let mut rng = SplitMix64(0x1d);
        for case in 0..20_000 {
            let lim = Limits1D::new(rng.uniform(0.5, 6.0), rng.uniform(0.5, 4.0));
            let v0 = rng.uniform(-6.0, 6.0);
            let (a, b) = (rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
            let (lo, hi) = (a.min(b), a.max(b));
            let min = min_time_1d_between(v0, lo, hi, lim);
            for i in 0..=200 {
                let x = lo + (hi - lo) * i as f64 / 200.0;
                let t = time_1d(0.0, v0, x, lim);
                assert!(min <= t + 1e-12, "case {case}: {v0} [{lo}, {hi}]: {min} > {t} at {x}");
            }
            // And it is reached: the nearest target to the braking point is in the interval.
            // (Up to the cusp at the braking point itself, where the time grows like the
            // square root of the distance: a rounding error of 1e-16 m there is 1e-8 s.)
            let braking = 0.5 * v0 * v0.abs() / lim.accel;
            let at_nearest = time_1d(0.0, v0, braking.clamp(lo, hi), lim);
            assert!(
                min <= at_nearest + 1e-12 && at_nearest - min < 1e-6,
                "case {case}: {min} vs {at_nearest}"
            );
        }
    }

    #[test]
    fn rotation_time_is_the_rotation_duration_to_the_bit() {
        let mut rng = SplitMix64(0x0707);
        let lim = MotionLimits::default();
        for _ in 0..50_000 {
            let (theta0, target) = (rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0));
            let omega0 = if rng.unit() < 0.2 {
                0.0
            } else {
                rng.uniform(-15.0, 15.0)
            };
            assert_eq!(
                rotation_time(theta0, omega0, target, &lim),
                calc_rotation(theta0, omega0, target, &lim).duration()
            );
        }
    }
}
