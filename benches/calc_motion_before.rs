#![allow(dead_code)]
//! CalcMotion2D as it was before issue 9 item 5 (commit 7deac84, tests removed): the budget
//! split synchronised in the field frame, the speed limit per axis. The baseline that
//! `motion_quality` compares the current planner with, in the same run.
//!
//! Originally: near-time-optimal motion to rest (algorithms.md section 1, seed section 2).
//!
//! Each axis is a double integrator with |a| <= A and |v| <= V. The 1D problem (reach `xf` with
//! zero velocity) is solved exactly as a sequence of at most three constant-acceleration phases.
//! The 2D problem splits the budgets between the axes, (A cos alpha, V cos alpha) for x and
//! (A sin alpha, V sin alpha) for y, and bisects alpha until both axes take the same time
//! (Kalmar-Nagy et al., 2004). Orientation is a separate 1D profile on the wrapped angle.
//!
//! Everything here is pure, deterministic and allocation-free: a trajectory is a small `Copy`
//! value holding its phases in a fixed array.

use domain::geometry::{wrap_angle, Vec2};
use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, FRAC_PI_4, FRAC_PI_8, PI, TAU};

/// Limits are clamped to at least this, so a zero or NaN limit gives a very slow but finite
/// trajectory instead of a division by zero.
const MIN_LIMIT: f64 = 1e-9;
/// An infinite acceleration would make every phase 0 * inf; no robot comes near this.
const MAX_ACCEL: f64 = 1e6;
/// Bisection stops once the two axis times agree to this (s), as in algorithms.md section 1.
const BISECTION_TOLERANCE: f64 = 1e-4;
/// Hard cap on bisection iterations (the doc's 20-25 suffice when the axis times cross; more
/// only happen where an axis time jumps). The last step is pi/8 * 2^-29, about 7e-10 rad.
const MAX_BISECTION_ITERATIONS: usize = 30;
/// After the bisection, a few Illinois (safeguarded regula falsi) steps inside its final
/// bracket bring the two axis times together to this (s); the bisection alone would need about
/// 20 more iterations (~1 us) for it. This makes a straight line from rest match the exact
/// reference to 1e-9 s, and never makes a plan slower: the best alpha seen is kept.
const POLISH_TOLERANCE: f64 = 1e-10;
const MAX_POLISH_STEPS: usize = 6;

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
/// `inv_accel` be `1 / accel` (the bisection calls this ~60 times per plan; multiplying by a
/// reciprocal is much cheaper than dividing).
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

/// A synchronised 2D trajectory: two independent axes sharing the budget.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trajectory2D {
    pub x: Trajectory1D,
    pub y: Trajectory1D,
}

impl Trajectory2D {
    /// Time until both axes are at rest (s).
    pub fn duration(&self) -> f64 {
        self.x.duration().max(self.y.duration())
    }

    pub fn position_at(&self, t: f64) -> Vec2 {
        Vec2::new(self.x.position_at(t), self.y.position_at(t))
    }

    pub fn velocity_at(&self, t: f64) -> Vec2 {
        Vec2::new(self.x.velocity_at(t), self.y.velocity_at(t))
    }

    pub fn acceleration_at(&self, t: f64) -> Vec2 {
        Vec2::new(self.x.accel_at(t), self.y.accel_at(t))
    }

    /// (position, velocity) at `t`.
    pub fn state_at(&self, t: f64) -> (Vec2, Vec2) {
        let (x, vx) = self.x.state_at(t);
        let (y, vy) = self.y.state_at(t);
        (Vec2::new(x, y), Vec2::new(vx, vy))
    }

    pub fn end_position(&self) -> Vec2 {
        Vec2::new(self.x.end_position(), self.y.end_position())
    }
}

/// The per-axis limits for the budget split `(cos alpha, sin alpha)`.
#[inline(always)]
fn split_limits(accel: f64, speed: f64, cos: f64, sin: f64) -> (Limits1D, Limits1D) {
    (
        Limits1D::new(accel * cos, speed * cos),
        Limits1D::new(accel * sin, speed * sin),
    )
}

/// (step, cos step, sin step) of the bisection steps pi/8 * 2^-k. The search rotates
/// (cos alpha, sin alpha) by these with the angle-addition formulas instead of calling
/// `sin_cos` every iteration, which would cost about half of the time of a plan.
const BISECTION_STEPS: [(f64, f64, f64); MAX_BISECTION_ITERATIONS] = bisection_steps();

/// Taylor series of (cos x, sin x), for |x| <= pi/8 (terms below 1e-19 after 10).
const fn cos_sin_series(x: f64) -> (f64, f64) {
    let x2 = x * x;
    let (mut cos, mut sin) = (0.0, 0.0);
    let (mut cos_term, mut sin_term) = (1.0, x);
    let mut n = 1.0;
    let mut i = 0;
    while i < 12 {
        cos += cos_term;
        sin += sin_term;
        cos_term *= -x2 / (n * (n + 1.0));
        sin_term *= -x2 / ((n + 1.0) * (n + 2.0));
        n += 2.0;
        i += 1;
    }
    (cos, sin)
}

const fn bisection_steps() -> [(f64, f64, f64); MAX_BISECTION_ITERATIONS] {
    let mut table = [(0.0, 0.0, 0.0); MAX_BISECTION_ITERATIONS];
    let mut step = FRAC_PI_8;
    let mut k = 0;
    while k < MAX_BISECTION_ITERATIONS {
        let (cos, sin) = cos_sin_series(step);
        table[k] = (step, cos, sin);
        step *= 0.5;
        k += 1;
    }
    table
}

/// One evaluated budget split.
#[derive(Clone, Copy)]
struct Split {
    alpha: f64,
    cos: f64,
    sin: f64,
    /// Tx - Ty: increasing in alpha (x loses budget, y gains it).
    gap: f64,
    /// max(Tx, Ty)
    time: f64,
}

/// One 2D problem: from (p0, v0) to rest at `target` within `limits`.
#[derive(Clone, Copy)]
struct Problem<'a> {
    p0: Vec2,
    v0: Vec2,
    target: Vec2,
    limits: &'a MotionLimits,
}

impl Problem<'_> {
    /// The axis times for the budget split (cos alpha, sin alpha).
    #[inline(always)]
    fn split(&self, alpha: f64, cos: f64, sin: f64) -> Split {
        let (p0, v0, target) = (self.p0, self.v0, self.target);
        let (lx, ly) = split_limits(self.limits.max_accel, self.limits.max_speed, cos, sin);
        let tx = time_1d(p0.x, v0.x, target.x, lx);
        let ty = time_1d(p0.y, v0.y, target.y, ly);
        Split {
            alpha,
            cos,
            sin,
            gap: tx - ty,
            time: tx.max(ty),
        }
    }

    /// An axis already at rest on its target takes 0 s whatever its budget, so the bisection
    /// would only drive alpha to its limit: the whole budget goes to the other axis directly.
    #[inline(always)]
    fn one_axis_done(&self) -> Option<Split> {
        let (p0, v0, target) = (self.p0, self.v0, self.target);
        let x_done = target.x - p0.x == 0.0 && v0.x == 0.0;
        let y_done = target.y - p0.y == 0.0 && v0.y == 0.0;
        if y_done {
            return Some(self.split(0.0, 1.0, 0.0));
        }
        if x_done {
            return Some(self.split(FRAC_PI_2, 0.0, 1.0));
        }
        None
    }
}

/// Bisection on alpha (algorithms.md section 1, "2D synchronisation"): start at pi/4 with a
/// step of pi/8, halve the step every iteration, move budget towards the slower axis, stop when
/// |Tx - Ty| < 1e-4 s. Then polish inside the final bracket (see `POLISH_TOLERANCE`). Returns
/// the best split seen (smallest max(Tx, Ty)); keeping the best rather than the last also
/// matters where an axis time jumps (the braking direction flips with the budget) and the two
/// times never meet.
#[inline(always)]
fn synchronise(p0: Vec2, v0: Vec2, target: Vec2, limits: &MotionLimits) -> Split {
    let problem = Problem { p0, v0, target, limits };
    let evaluate = |alpha: f64, cos: f64, sin: f64| problem.split(alpha, cos, sin);
    if let Some(done) = problem.one_axis_done() {
        return done;
    }

    let mut current = evaluate(FRAC_PI_4, FRAC_1_SQRT_2, FRAC_1_SQRT_2);
    let mut best = current;
    // The latest (hence closest) splits with Tx <= Ty (below the crossing) and Tx > Ty.
    let mut below: Option<Split> = None;
    let mut above: Option<Split> = None;
    for &(step, step_cos, step_sin) in &BISECTION_STEPS {
        if current.gap > 0.0 {
            above = Some(current);
        } else {
            below = Some(current);
        }
        // Also keep going until the crossing is bracketed, so the polish below has both ends
        // (rarely more than one extra step: the start was already within the tolerance).
        if current.gap.abs() < BISECTION_TOLERANCE && below.is_some() && above.is_some() {
            break;
        }
        // The slower axis gets more budget: alpha decreases (more for x) when Tx > Ty. The
        // direction is computed arithmetically because it is a coin flip for the branch
        // predictor, and a mispredicted branch costs as much as the rest of the iteration.
        let direction = -current.gap.signum();
        let signed_sin = direction * step_sin;
        let (cos, sin) = (
            current.cos * step_cos - current.sin * signed_sin,
            current.sin * step_cos + current.cos * signed_sin,
        );
        current = evaluate(current.alpha + direction * step, cos, sin);
        // A NaN time (NaN input) is taken too, so it propagates instead of being ignored.
        if current.time < best.time || current.time.is_nan() {
            best = current;
        }
    }

    // Illinois steps: interpolate the crossing linearly in the bracket; halve the kept end's
    // gap when the same end is replaced twice in a row, so convergence never stalls.
    if let (Some(mut low), Some(mut high)) = (below, above) {
        let mut last_replaced_high = None;
        for _ in 0..MAX_POLISH_STEPS {
            if best.gap.abs() < POLISH_TOLERANCE || low.gap >= 0.0 || high.gap <= 0.0 {
                break;
            }
            let alpha = low.alpha + (high.alpha - low.alpha) * low.gap / (low.gap - high.gap);
            let (sin, cos) = alpha.sin_cos();
            let trial = evaluate(alpha, cos, sin);
            if trial.time < best.time {
                best = trial;
            }
            let replaced_high = trial.gap > 0.0;
            if replaced_high {
                high = trial;
                if last_replaced_high == Some(true) {
                    low.gap *= 0.5;
                }
            } else {
                low = trial;
                if last_replaced_high == Some(false) {
                    high.gap *= 0.5;
                }
            }
            last_replaced_high = Some(replaced_high);
        }
    }
    best
}

/// CalcMotion2D: the synchronised trajectory from (p0, v0) to rest at `target`.
pub fn calc_motion_2d(p0: Vec2, v0: Vec2, target: Vec2, limits: &MotionLimits) -> Trajectory2D {
    let split = synchronise(p0, v0, target, limits);
    let (lx, ly) = split_limits(limits.max_accel, limits.max_speed, split.cos, split.sin);
    Trajectory2D {
        x: calc_motion_1d(p0.x, v0.x, target.x, lx),
        y: calc_motion_1d(p0.y, v0.y, target.y, ly),
    }
}

/// The duration of `calc_motion_2d(p0, v0, target, limits)` without building it.
pub fn time_2d(p0: Vec2, v0: Vec2, target: Vec2, limits: &MotionLimits) -> f64 {
    synchronise(p0, v0, target, limits).time
}

/// An upper bound of `time_2d(p0, v0, target, limits)` for a few percent of its cost: the
/// time of the bisection's first split (an even one), which `time_2d` only ever improves on
/// (it keeps the best split it sees), or `time_2d` itself when one axis has nothing to do.
/// Computed with the same operations, so `time_2d(..) <= time_2d_upper_bound(..)` holds
/// exactly, not just up to rounding: a caller may skip `time_2d` where this bound proves the
/// answer (the translation under a longer rotation).
pub fn time_2d_upper_bound(p0: Vec2, v0: Vec2, target: Vec2, limits: &MotionLimits) -> f64 {
    let problem = Problem { p0, v0, target, limits };
    match problem.one_axis_done() {
        Some(done) => done.time,
        None => problem.split(FRAC_PI_4, FRAC_1_SQRT_2, FRAC_1_SQRT_2).time,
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
/// - Along the x (y) axis the split gives at most the full A and V, but an axis that starts
///   faster than its share of V only brakes to that share: |v_x| <= max(V, |v0.x|).
/// - Along any direction, |a| <= A (the shares are A cos alpha and A sin alpha; up to the
///   clamps of the sanitised limits) and |v|^2 <= max(|v0|^2, V^2 + max(v0.x^2, v0.y^2)) (each
///   axis is at most max(|v0 axis|, its share of V), and the shares of V^2 sum to V^2).
///
/// Along the line to the target this is the straight-line time, exact from rest; the result
/// is shaved by 1e-9 relative to stay below `time_2d` despite rounding.
pub fn time_2d_lower_bound(v0: Vec2, region: &TargetRegion, limits: &MotionLimits) -> f64 {
    let (accel, speed) = limits.linear().sanitized();
    let x = min_time_1d_between(
        v0.x,
        region.x_min,
        region.x_max,
        Limits1D::new(accel, speed.max(v0.x.abs())),
    );
    let y = min_time_1d_between(
        v0.y,
        region.y_min,
        region.y_max,
        Limits1D::new(accel, speed.max(v0.y.abs())),
    );
    // The raw A, not clamped at MAX_ACCEL: each axis share is clamped separately, so |a| may
    // reach sqrt(2) MAX_ACCEL; and an axis share clamped up to MIN_LIMIT adds to |a|.
    let raw_accel = if limits.max_accel > MIN_LIMIT {
        limits.max_accel.min(std::f64::consts::SQRT_2 * MAX_ACCEL)
    } else {
        MIN_LIMIT
    };
    let line_accel = raw_accel.hypot(MIN_LIMIT);
    let line_speed = (v0
        .norm_squared()
        .max(speed * speed + v0.x.abs().max(v0.y.abs()).powi(2))
        + 2.0 * MIN_LIMIT * MIN_LIMIT)
        .sqrt();
    let w = region.direction.dot(&v0);
    let braking_point = 0.5 * w * w.abs() / line_accel;
    let nearest = braking_point.max(region.along_min).min(region.along_max);
    let line = solve_profile(nearest, w, line_accel, 1.0 / line_accel, line_speed).total_time();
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
