//! Quality of the motion algorithms, printed as markdown tables (algorithms.md section 9):
//!
//! 1. CalcMotion2D time against the true time optimum (no speed limit, see `optimum`);
//! 2. final position error, final speed, acceleration and speed along a million random
//!    CalcMotion2D trajectories, against the limits;
//! 3. the time per `time_2d` call against the 2 us goal;
//! 4. interception: the minimum-time intercept against a 1 ms ground truth (algorithms.md
//!    section 3), false feasible / infeasible rates, the maximum slack against the grid's.
//!
//! `cargo bench -p benches --bench motion_quality`. Every case comes from fixed seeds, so two
//! runs print the same quality numbers (timings aside).

use domain::random::SplitMix64;
use std::hint::black_box;
use std::time::Instant;

use benches::{date, machine};

#[path = "calc_motion_before.rs"]
mod before;

use domain::calc_motion::{calc_motion_2d, time_1d, time_2d, Limits1D, MotionLimits};
use domain::geometry::{distance_to_segment, from_polar};
use domain::intercept::{max_slack_intercept, min_time_intercept, FRAME};
use domain::intercept_truth::{ground_truth, random_query, GroundTruth};
use domain::Vec2;
use std::f64::consts::PI;

/// Uniform in the division A playing area (12 x 9 m).
fn in_field(rng: &mut SplitMix64) -> Vec2 {
    Vec2::new(rng.uniform(-6.0, 6.0), rng.uniform(-4.5, 4.5))
}

/// Uniform in the disc of radius `r`.
fn in_disc(rng: &mut SplitMix64, r: f64) -> Vec2 {
    from_polar(r * rng.unit().sqrt(), rng.uniform(-PI, PI))
}

/// The value at quantile `q` (0..1) of sorted `values` (nearest rank).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}

fn sorted(mut values: Vec<f64>) -> Vec<f64> {
    values.sort_by(f64::total_cmp);
    values
}

/// The true time optimum of the 2D double integrator to rest under |a| <= A (2D norm), without
/// a speed limit.
///
/// Feasibility at a fixed T is a convex question. With u~(s) = u(T (1 - s)) / A, reaching the
/// target at rest means y = (P / T^2, Q / T) lies in A K, where P = xf - x0 - v0 T, Q = -v0 and
/// K = {(int_0^1 s u~ ds, int_0^1 u~ ds) : |u~| <= 1} (convex, compact). By duality that holds
/// iff A h(z) >= z . y for every z in R^4, where h, the support function of K, is
/// h(a, b) = int_0^1 |s a + b| ds (closed form below). So T is feasible iff
/// min { h(z) : z . y = 1 } >= 1 / A, a smooth convex minimisation in 3 dimensions (BFGS). An
/// infeasible T is proven by any z with h(z) < 1 / A; at the optimum the minimiser is the
/// Pontryagin costate: u(t) = A (s a + b) / |s a + b| with s = 1 - t / T, i.e. the form
/// A (alpha t + beta, gamma t + delta) / |.| of the TSOCS paper (arXiv 1707.04617). The
/// smallest feasible T is found by bisection (feasibility is monotonic: one can wait at rest),
/// starting from T_calc, which is feasible by construction.
mod optimum {
    use super::*;

    pub type V4 = [f64; 4];

    fn dot(a: &V4, b: &V4) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
    }

    fn norm3(v: &[f64; 3]) -> f64 {
        (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
    }

    /// Gauss-Legendre nodes and weights on [0, 1].
    pub struct GaussLegendre {
        nodes: Vec<(f64, f64)>,
    }

    impl GaussLegendre {
        pub fn new(n: usize) -> Self {
            let mut nodes = Vec::with_capacity(n);
            for i in 0..n {
                let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
                let mut derivative = 1.0;
                for _ in 0..100 {
                    let (mut p0, mut p1) = (1.0, x);
                    for k in 2..=n {
                        let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                        p0 = p1;
                        p1 = p2;
                    }
                    derivative = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                    let dx = p1 / derivative;
                    x -= dx;
                    if dx.abs() < 1e-16 {
                        break;
                    }
                }
                let weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
                nodes.push((0.5 * (x + 1.0), 0.5 * weight));
            }
            Self { nodes }
        }
    }

    /// h(a, b) = int_0^1 |s a + b| ds and its gradient (int s u ds, int u ds), u the unit
    /// vector of s a + b. Closed form in the frame of the segment s a + b: with
    /// s a + b = |a| (sigma e + rho n), r = sqrt(sigma^2 + rho^2) and
    /// A(sigma) = asinh(sigma / |rho|): int r = (sigma r + rho^2 A) / 2,
    /// int sigma / r = r, int rho / r = rho A, int sigma^2 / r = (sigma r - rho^2 A) / 2.
    /// A segment short compared with its distance from the origin (smooth integrand, but the
    /// closed form would cancel) is integrated by Gauss-Legendre instead.
    pub fn support(z: &V4, gl: &GaussLegendre) -> (f64, V4) {
        let a = Vec2::new(z[0], z[1]);
        let b = Vec2::new(z[2], z[3]);
        let length = a.norm();
        let closest = distance_to_segment(Vec2::zeros(), b, a + b);
        if length == 0.0 {
            let nb = b.norm();
            if nb == 0.0 {
                return (0.0, [0.0; 4]);
            }
            let u = b / nb;
            return (nb, [0.5 * u.x, 0.5 * u.y, u.x, u.y]);
        }
        if length < 0.5 * closest {
            let (mut h, mut ga, mut gb) = (0.0, Vec2::zeros(), Vec2::zeros());
            for &(s, w) in &gl.nodes {
                let p = a * s + b;
                let r = p.norm();
                let u = p / r;
                h += w * r;
                ga += u * (w * s);
                gb += u * w;
            }
            return (h, [ga.x, ga.y, gb.x, gb.y]);
        }
        let e = a / length;
        let n = Vec2::new(-e.y, e.x);
        let s0 = b.dot(&e) / length;
        let rho = b.dot(&n) / length;
        let s1 = s0 + 1.0;
        let rho2 = rho * rho;
        let r = |s: f64| (s * s + rho2).sqrt();
        let asinh = |s: f64| if rho == 0.0 { 0.0 } else { (s / rho.abs()).asinh() };
        let (r0, r1, a0, a1) = (r(s0), r(s1), asinh(s0), asinh(s1));
        let h = length * 0.5 * ((s1 * r1 + rho2 * a1) - (s0 * r0 + rho2 * a0));
        let gb = e * (r1 - r0) + n * (rho * (a1 - a0));
        let ga = e * (0.5 * ((s1 * r1 - rho2 * a1) - (s0 * r0 - rho2 * a0))) + n * (rho * (r1 - r0)) - gb * s0;
        (h, [ga.x, ga.y, gb.x, gb.y])
    }

    /// The same integrals by the midpoint rule (validation only), split at the point of the
    /// segment closest to the origin, where u may turn fast or jump.
    pub fn support_by_quadrature(z: &V4, steps: usize) -> (f64, V4) {
        let a = Vec2::new(z[0], z[1]);
        let b = Vec2::new(z[2], z[3]);
        let (mut h, mut ga, mut gb) = (0.0, Vec2::zeros(), Vec2::zeros());
        let split = if a.norm_squared() > 0.0 {
            (-a.dot(&b) / a.norm_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        for (from, to) in [(0.0, split), (split, 1.0)] {
            let n = ((to - from) * steps as f64).ceil() as usize;
            let ds = (to - from) / n.max(1) as f64;
            for i in 0..n {
                let s = from + (i as f64 + 0.5) * ds;
                let p = a * s + b;
                let r = p.norm();
                h += r * ds;
                if r > 0.0 {
                    ga += p / r * (s * ds);
                    gb += p / r * ds;
                }
            }
        }
        (h, [ga.x, ga.y, gb.x, gb.y])
    }

    /// The affine slice {z : z . y = 1} = z0 + span(basis).
    struct Slice {
        z0: V4,
        basis: [V4; 3],
    }

    impl Slice {
        fn new(y: &V4) -> Self {
            let n2 = dot(y, y);
            let z0 = y.map(|v| v / n2);
            let norm = n2.sqrt();
            let unit = y.map(|v| v / norm);
            let skip = (0..4).max_by(|&i, &j| unit[i].abs().total_cmp(&unit[j].abs())).unwrap();
            let mut basis = [[0.0; 4]; 3];
            for (count, i) in (0..4).filter(|&i| i != skip).enumerate() {
                let mut v = [0.0; 4];
                v[i] = 1.0;
                for previous in std::iter::once(&unit).chain(basis[..count].iter()) {
                    let d = dot(&v, previous);
                    for k in 0..4 {
                        v[k] -= d * previous[k];
                    }
                }
                let length = dot(&v, &v).sqrt();
                basis[count] = v.map(|x| x / length);
            }
            Self { z0, basis }
        }

        fn point(&self, q: &[f64; 3]) -> V4 {
            let mut z = self.z0;
            for (qi, b) in q.iter().zip(&self.basis) {
                for k in 0..4 {
                    z[k] += qi * b[k];
                }
            }
            z
        }

        fn project(&self, g: &V4) -> [f64; 3] {
            [dot(g, &self.basis[0]), dot(g, &self.basis[1]), dot(g, &self.basis[2])]
        }
    }

    /// min h(z) subject to z . y = 1 by BFGS with an Armijo line search, from `warm` (rescaled
    /// onto the slice) when given. Stops early once h < `stop_below` (an infeasibility proof).
    /// Returns (h, z) of the best point.
    pub fn minimize(y: &V4, warm: Option<&V4>, stop_below: f64, gl: &GaussLegendre) -> (f64, V4) {
        let slice = Slice::new(y);
        let mut q = [0.0; 3];
        if let Some(w) = warm {
            let wy = dot(w, y);
            if wy > 0.0 {
                let d: V4 = std::array::from_fn(|k| w[k] / wy - slice.z0[k]);
                q = slice.project(&d);
            }
        }
        let evaluate = |q: &[f64; 3]| {
            let z = slice.point(q);
            let (h, g) = support(&z, gl);
            (h, slice.project(&g), z)
        };
        let (mut f, mut g, mut z) = evaluate(&q);
        let scale = dot(&z, &z).sqrt().max(1e-12);
        let identity = |s: f64| [[s, 0.0, 0.0], [0.0, s, 0.0], [0.0, 0.0, s]];
        let mut inverse = identity(scale);
        for iteration in 0..400 {
            if f < stop_below || norm3(&g) == 0.0 {
                break;
            }
            let mut d: [f64; 3] = std::array::from_fn(|i| -(0..3).map(|j| inverse[i][j] * g[j]).sum::<f64>());
            let mut slope: f64 = (0..3).map(|i| d[i] * g[i]).sum();
            if slope >= 0.0 {
                inverse = identity(scale);
                d = g.map(|x| -x * scale);
                slope = (0..3).map(|i| d[i] * g[i]).sum();
            }
            let mut step = 1.0;
            let mut accepted = None;
            for _ in 0..80 {
                let trial: [f64; 3] = std::array::from_fn(|i| q[i] + step * d[i]);
                let (ft, gt, zt) = evaluate(&trial);
                if ft <= f + 1e-4 * step * slope {
                    accepted = Some((trial, ft, gt, zt));
                    break;
                }
                step *= 0.5;
            }
            let Some((trial, ft, gt, zt)) = accepted else {
                break; // No more progress at double precision: converged.
            };
            let s: [f64; 3] = std::array::from_fn(|i| trial[i] - q[i]);
            let yk: [f64; 3] = std::array::from_fn(|i| gt[i] - g[i]);
            let sy: f64 = (0..3).map(|i| s[i] * yk[i]).sum();
            if sy > 1e-300 {
                if iteration == 0 {
                    let yy: f64 = yk.iter().map(|v| v * v).sum();
                    inverse = identity(sy / yy);
                }
                // H <- (I - rho s y^T) H (I - rho y s^T) + rho s s^T
                let rho = 1.0 / sy;
                let hy: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| inverse[i][j] * yk[j]).sum());
                let yhy: f64 = (0..3).map(|i| yk[i] * hy[i]).sum();
                let mut next = inverse;
                for i in 0..3 {
                    for j in 0..3 {
                        next[i][j] += -rho * (hy[i] * s[j] + s[i] * hy[j]) + (rho * rho * yhy + rho) * s[i] * s[j];
                    }
                }
                inverse = next;
            }
            let improvement = f - ft;
            (q, f, g, z) = (trial, ft, gt, zt);
            if improvement <= 1e-16 * f && norm3(&s) <= 1e-14 * scale {
                break;
            }
        }
        (f, z)
    }

    /// The reference for one case.
    pub struct Optimum {
        /// The smallest feasible T (s), the upper end of the final bracket.
        pub time: f64,
        /// The dual minimiser at `time`: the control is A dir(s a + b), s = 1 - t / T.
        pub costate: V4,
        /// |A grad h(z) - y| at `time`, as position (m) and velocity (m/s) errors of the control.
        pub residual: (f64, f64),
        /// T_calc was found infeasible (a bug in one of the two).
        pub upper_bound_infeasible: bool,
    }

    pub struct Reference {
        gl: GaussLegendre,
    }

    impl Reference {
        pub fn new() -> Self {
            Self {
                gl: GaussLegendre::new(24),
            }
        }

        fn target(delta: Vec2, v0: Vec2, t: f64) -> V4 {
            let p = delta - v0 * t;
            [p.x / (t * t), p.y / (t * t), -v0.x / t, -v0.y / t]
        }

        /// Feasibility at `t` (with the minimiser, warm-started from `warm`).
        fn feasible(&self, delta: Vec2, v0: Vec2, accel: f64, t: f64, warm: &mut Option<V4>) -> bool {
            let y = Self::target(delta, v0, t);
            let (h, z) = minimize(&y, warm.as_ref(), 1.0 / accel, &self.gl);
            *warm = Some(z);
            accel * h >= 1.0
        }

        /// The optimum from (p0, v0) to rest at `target` under |a| <= `accel`, bracketed from
        /// `upper` (a feasible time, e.g. CalcMotion2D's).
        pub fn solve(&self, p0: Vec2, v0: Vec2, target: Vec2, accel: f64, upper: f64) -> Optimum {
            let delta = target - p0;
            let mut warm = None;
            let mut hi = upper;
            let mut upper_bound_infeasible = false;
            while !self.feasible(delta, v0, accel, hi, &mut warm) {
                upper_bound_infeasible = true;
                hi *= 1.1;
            }
            let mut hi_costate = warm.unwrap();
            let mut lo = 0.5 * hi;
            while lo > 1e-9 * hi && self.feasible(delta, v0, accel, lo, &mut warm) {
                hi = lo;
                hi_costate = warm.unwrap();
                lo *= 0.5;
            }
            for _ in 0..80 {
                if hi - lo <= 1e-12 * hi {
                    break;
                }
                let mid = 0.5 * (lo + hi);
                if self.feasible(delta, v0, accel, mid, &mut warm) {
                    hi = mid;
                    hi_costate = warm.unwrap();
                } else {
                    lo = mid;
                }
            }
            let y = Self::target(delta, v0, hi);
            let (_, g) = support(&hi_costate, &self.gl);
            let position = (Vec2::new(accel * g[0] - y[0], accel * g[1] - y[1])).norm() * hi * hi;
            let velocity = (Vec2::new(accel * g[2] - y[2], accel * g[3] - y[3])).norm() * hi;
            Optimum {
                time: hi,
                costate: hi_costate,
                residual: (position, velocity),
                upper_bound_infeasible,
            }
        }
    }

    /// Integrates the costate's control u(t) = A dir(s a + b) (midpoint rule, `steps` steps)
    /// from (p0, v0) over [0, T]; returns (final position error, final speed).
    pub fn simulate(p0: Vec2, v0: Vec2, target: Vec2, accel: f64, optimum: &Optimum, steps: usize) -> (f64, f64) {
        let (a, b) = (
            Vec2::new(optimum.costate[0], optimum.costate[1]),
            Vec2::new(optimum.costate[2], optimum.costate[3]),
        );
        let dt = optimum.time / steps as f64;
        let (mut x, mut v) = (p0, v0);
        for i in 0..steps {
            let s = 1.0 - (i as f64 + 0.5) * dt / optimum.time;
            let p = a * s + b;
            let n = p.norm();
            let u = if n > 0.0 { p * (accel / n) } else { Vec2::zeros() };
            x += v * dt + u * (0.5 * dt * dt);
            v += u * dt;
        }
        ((x - target).norm(), v.norm())
    }
}

// ---------------------------------------------------------------------------------------------
// 1. CalcMotion2D against the optimum

struct OptimumStats {
    /// T_calc / T_opt - 1 per case.
    ratios: Vec<f64>,
    /// T_scan / T_opt - 1: the best budget split of a dense scan over alpha.
    scan_ratios: Vec<f64>,
    /// The worst case: (ratio, p0, v0, target, T_scan / T_opt - 1).
    worst: (f64, Vec2, Vec2, Vec2, f64),
    violations: usize,
    upper_bound_infeasible: usize,
    worst_residual: (f64, f64),
}

/// min over alpha of max(Tx, Ty) for the budget split (A cos alpha, A sin alpha), by a dense
/// scan of alpha: the best that the synchronisation scheme itself can do (no speed limit).
fn best_split_time(p0: Vec2, v0: Vec2, target: Vec2, accel: f64) -> f64 {
    const STEPS: usize = 20_000;
    let mut best = f64::INFINITY;
    for i in 0..=STEPS {
        let alpha = (i as f64 / STEPS as f64) * std::f64::consts::FRAC_PI_2;
        let (sin, cos) = alpha.sin_cos();
        let tx = time_1d(p0.x, v0.x, target.x, Limits1D::new(accel * cos, f64::INFINITY));
        let ty = time_1d(p0.y, v0.y, target.y, Limits1D::new(accel * sin, f64::INFINITY));
        best = best.min(tx.max(ty));
    }
    best
}

fn compare_with_optimum(
    reference: &optimum::Reference,
    seed: u64,
    cases: usize,
    accel: f64,
    near: bool,
) -> OptimumStats {
    let mut rng = SplitMix64(seed);
    let limits = MotionLimits {
        max_accel: accel,
        max_speed: f64::INFINITY,
        ..MotionLimits::default()
    };
    let mut stats = OptimumStats {
        ratios: Vec::with_capacity(cases),
        scan_ratios: Vec::with_capacity(cases),
        worst: (f64::NEG_INFINITY, Vec2::zeros(), Vec2::zeros(), Vec2::zeros(), 0.0),
        violations: 0,
        upper_bound_infeasible: 0,
        worst_residual: (0.0, 0.0),
    };
    while stats.ratios.len() < cases {
        let p0 = in_field(&mut rng);
        let target = if near {
            p0 + in_disc(&mut rng, 1.0)
        } else {
            in_field(&mut rng)
        };
        let v0 = in_disc(&mut rng, 2.0);
        if (target - p0).norm() < 1e-3 && v0.norm() < 1e-3 {
            continue;
        }
        let t_calc = time_2d(p0, v0, target, &limits);
        let opt = reference.solve(p0, v0, target, accel, t_calc);
        let ratio = t_calc / opt.time - 1.0;
        let scan = best_split_time(p0, v0, target, accel) / opt.time - 1.0;
        stats.ratios.push(ratio);
        stats.scan_ratios.push(scan);
        if ratio > stats.worst.0 {
            stats.worst = (ratio, p0, v0, target, scan);
        }
        if t_calc < opt.time * (1.0 - 1e-9) {
            stats.violations += 1;
        }
        stats.upper_bound_infeasible += usize::from(opt.upper_bound_infeasible);
        stats.worst_residual.0 = stats.worst_residual.0.max(opt.residual.0);
        stats.worst_residual.1 = stats.worst_residual.1.max(opt.residual.1);
    }
    stats
}

fn optimum_section() {
    let reference = optimum::Reference::new();
    println!("## CalcMotion2D time vs the true optimum\n");
    println!(
        "Reference: the exact no-speed-limit optimum under |a| <= A (2D norm): bisection on T, \
         feasibility at each T by convex duality (min of the support function \
         h(a, b) = int_0^1 |s a + b| ds on the slice z . y = 1, BFGS), whose minimiser is the \
         Pontryagin costate u(t) = A (s a + b) / |s a + b| (arXiv 1707.04617). CalcMotion2D runs \
         with max_speed = infinity; p0 and target uniform in the 12 x 9 m field (or target within \
         1 m), v0 uniform in the disc of 2 m/s.\n"
    );

    // Validation of the reference.
    let gl = optimum::GaussLegendre::new(24);
    let mut rng = SplitMix64(0x00C1_05ED);
    let mut closed_form_error = 0.0f64;
    for i in 0..2000 {
        let mut z: optimum::V4 = std::array::from_fn(|_| rng.uniform(-3.0, 3.0));
        if i % 4 == 0 {
            // Segments through the origin (bang-bang along a line) and short far segments.
            let s = rng.unit();
            z[2] = -s * z[0];
            z[3] = -s * z[1];
        } else if i % 4 == 1 {
            z[0] *= 1e-3;
            z[1] *= 1e-3;
        }
        let (h, g) = optimum::support(&z, &gl);
        let (hq, gq) = optimum::support_by_quadrature(&z, 200_000);
        let scale = 1.0 + hq.abs();
        closed_form_error = closed_form_error.max((h - hq).abs() / scale);
        for k in 0..4 {
            closed_form_error = closed_form_error.max((g[k] - gq[k]).abs());
        }
    }
    let accel = 3.0;
    let limits = MotionLimits {
        max_accel: accel,
        max_speed: f64::INFINITY,
        ..MotionLimits::default()
    };
    let mut straight_error = 0.0f64;
    let mut collinear_error = 0.0f64;
    let mut simulated = (0.0f64, 0.0f64);
    let mut rng = SplitMix64(0x117E);
    for i in 0..500 {
        let p0 = in_field(&mut rng);
        let direction = from_polar(1.0, rng.uniform(-PI, PI));
        let d = rng.uniform(0.01, 8.0);
        let target = p0 + direction * d;
        // From rest: T = 2 sqrt(d / A).
        let upper = time_2d(p0, Vec2::zeros(), target, &limits);
        let opt = reference.solve(p0, Vec2::zeros(), target, accel, upper * 1.05);
        straight_error = straight_error.max((opt.time / (2.0 * (d / accel).sqrt()) - 1.0).abs());
        // Moving along the line (either way): the 1D time-optimal profile.
        let v = rng.uniform(-2.0, 2.0);
        let one_d = time_1d(0.0, v, d, Limits1D::new(accel, f64::INFINITY));
        let opt = reference.solve(p0, direction * v, target, accel, one_d * 1.05);
        collinear_error = collinear_error.max((opt.time / one_d - 1.0).abs());
        // The costate's control, integrated independently, for generic cases.
        if i < 200 {
            let v0 = in_disc(&mut rng, 2.0);
            let target = in_field(&mut rng);
            let upper = time_2d(p0, v0, target, &limits);
            let opt = reference.solve(p0, v0, target, accel, upper);
            let (position, speed) = optimum::simulate(p0, v0, target, accel, &opt, 200_000);
            simulated.0 = simulated.0.max(position);
            simulated.1 = simulated.1.max(speed);
        }
    }

    let rows = [
        ("A = 3 m/s^2, field-wide", 0x0DDB_A110, 4000, 3.0, false),
        ("A = 3 m/s^2, target within 1 m", 0x5407, 2000, 3.0, true),
        ("A = 5 m/s^2, field-wide", 0xFA57, 2000, 5.0, false),
    ];
    let mut results = Vec::new();
    let mut worst_residual = (0.0f64, 0.0f64);
    let (mut violations, mut infeasible_upper) = (0, 0);
    let started = Instant::now();
    for (name, seed, cases, accel, near) in rows {
        let stats = compare_with_optimum(&reference, seed, cases, accel, near);
        worst_residual.0 = worst_residual.0.max(stats.worst_residual.0);
        worst_residual.1 = worst_residual.1.max(stats.worst_residual.1);
        violations += stats.violations;
        infeasible_upper += stats.upper_bound_infeasible;
        results.push((name, sorted(stats.ratios), sorted(stats.scan_ratios), stats.worst));
    }
    let elapsed = started.elapsed().as_secs_f64();

    println!("Validation of the reference:\n");
    println!("| check | result |");
    println!("|---|---|");
    println!(
        "| closed-form h and gradient vs 200k-point quadrature, 2000 random z | max error {closed_form_error:.1e} |"
    );
    println!("| straight line from rest vs 2 sqrt(d/A), 500 cases | max relative error {straight_error:.1e} |");
    println!("| collinear v0 vs the 1D optimum, 500 cases | max relative error {collinear_error:.1e} |");
    println!(
        "| costate control integrated (200k steps) from p0, v0, 200 cases | max final position error {:.1e} m, max final speed {:.1e} m/s |",
        simulated.0, simulated.1
    );
    println!(
        "| KKT residual of the costate control at T_opt, all cases below | max {:.1e} m, {:.1e} m/s |",
        worst_residual.0, worst_residual.1
    );
    println!("| T_calc < T_opt (impossible: CalcMotion2D obeys |a| <= A) | {violations} cases |");
    println!("| T_calc found infeasible by the reference | {infeasible_upper} cases |");
    println!();
    println!("(T_calc / T_opt - 1; {elapsed:.1} s for the reference)\n");
    println!("| cases | planner | n | median | p95 | p99 | max |");
    println!("|---|---|---|---|---|---|---|");
    for (name, ratios, scan, _) in &results {
        for (planner, values) in [("CalcMotion2D", ratios), ("best split, dense alpha scan", scan)] {
            println!(
                "| {name} | {planner} | {} | {:.3}% | {:.3}% | {:.3}% | {:.3}% |",
                values.len(),
                100.0 * quantile(values, 0.5),
                100.0 * quantile(values, 0.95),
                100.0 * quantile(values, 0.99),
                100.0 * quantile(values, 1.0)
            );
        }
    }
    println!(
        "\nGoals: median within 1%, p99 within 5%. The dense scan (20001 values of alpha, \
         min of max(Tx, Ty)) shows what the synchronisation scheme itself can reach.\n"
    );
    println!("| cases | worst case: p0, v0, target | CalcMotion2D | best split |");
    println!("|---|---|---|---|");
    for (name, _, _, (ratio, p0, v0, target, scan)) in &results {
        println!(
            "| {name} | ({:.3}, {:.3}), ({:.3}, {:.3}), ({:.3}, {:.3}) | +{:.2}% | +{:.2}% |",
            p0.x,
            p0.y,
            v0.x,
            v0.y,
            target.x,
            target.y,
            100.0 * ratio,
            100.0 * scan
        );
    }
    println!();
}

// ---------------------------------------------------------------------------------------------
// 2. Trajectories against the limits

fn trajectory_section() {
    const TRAJECTORIES: usize = 1_000_000;
    const SAMPLES: usize = 32;
    let limits = MotionLimits::default();
    let mut rng = SplitMix64(0x7247_EC70);
    let (mut position_error, mut final_speed, mut accel_ratio, mut speed_ratio) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut samples = 0usize;
    // Trajectories starting below V: the largest |v| / V and how many exceed V by > 1%.
    let (mut below_v, mut below_v_ratio, mut below_v_exceeding) = (0usize, 0.0f64, 0usize);
    let mut below_v_worst = (Vec2::zeros(), Vec2::zeros(), Vec2::zeros());
    let old_limits = before_limits(&limits);
    let (mut before_ratio, mut before_below_v_ratio) = (0.0f64, 0.0f64);
    for _ in 0..TRAJECTORIES {
        let p0 = in_field(&mut rng);
        let target = if rng.chance(0.2) {
            p0 + in_disc(&mut rng, 0.3)
        } else {
            in_field(&mut rng)
        };
        let v0 = in_disc(&mut rng, 3.5);
        let traj = calc_motion_2d(p0, v0, target, &limits);
        let duration = traj.duration();
        // Where and how fast the phases end (the end state itself is clamped to rest).
        let axis_end = |axis: &domain::calc_motion::Trajectory1D| match axis.phases().last() {
            Some(phase) => phase.state_after(phase.duration),
            None => axis.start_state(),
        };
        let ((x, vx), (y, vy)) = (axis_end(&traj.x), axis_end(&traj.y));
        let (end, end_velocity) = (traj.to_field(x, y), traj.to_field(vx, vy));
        position_error = position_error.max((end - target).norm());
        final_speed = final_speed.max(end_velocity.norm());
        let speed_bound = limits.max_speed.max(v0.norm());
        let mut trajectory_speed = 0.0f64;
        let mut check = |t: f64| {
            accel_ratio = accel_ratio.max(traj.acceleration_at(t).norm() / limits.max_accel);
            trajectory_speed = trajectory_speed.max(traj.velocity_at(t).norm());
            samples += 1;
        };
        for i in 0..=SAMPLES {
            check(duration * i as f64 / SAMPLES as f64);
        }
        // Speed peaks sit on phase boundaries: sample both sides of each, and the midpoints.
        for axis in [&traj.x, &traj.y] {
            for phase in axis.phases() {
                check(phase.start_time);
                check(phase.start_time + 0.5 * phase.duration);
                check(phase.start_time + phase.duration * (1.0 - 1e-12));
            }
        }
        speed_ratio = speed_ratio.max(trajectory_speed / speed_bound);
        // The planner before, sampled the same way (its axes are the field's).
        let old = before::calc_motion_2d(p0, v0, target, &old_limits);
        let mut old_speed = 0.0f64;
        let mut old_check = |t: f64| old_speed = old_speed.max(old.velocity_at(t).norm());
        for i in 0..=SAMPLES {
            old_check(old.duration() * i as f64 / SAMPLES as f64);
        }
        for axis in [&old.x, &old.y] {
            for phase in axis.phases() {
                old_check(phase.start_time);
                old_check(phase.start_time + phase.duration * (1.0 - 1e-12));
            }
        }
        before_ratio = before_ratio.max(old_speed / speed_bound);
        if v0.norm() <= limits.max_speed {
            before_below_v_ratio = before_below_v_ratio.max(old_speed / limits.max_speed);
            below_v += 1;
            if trajectory_speed / limits.max_speed > below_v_ratio {
                below_v_ratio = trajectory_speed / limits.max_speed;
                below_v_worst = (p0, v0, target);
            }
            below_v_exceeding += usize::from(trajectory_speed > 1.01 * limits.max_speed);
        }
    }
    println!("## CalcMotion2D trajectories vs the limits\n");
    println!(
        "{TRAJECTORIES} random trajectories, default limits (V = 3 m/s, A = 3 m/s^2), p0 and target \
         uniform in the field (20%: target within 0.3 m), v0 uniform in the disc of 3.5 m/s; \
         {samples} samples ({SAMPLES} + 1 evenly spaced instants, every phase's start, midpoint and end).\n"
    );
    println!("| quantity | max | limit |");
    println!("|---|---|---|");
    println!("| final position error (end of the phases) | {position_error:.2e} m | 0 |");
    println!("| final speed (end of the phases) | {final_speed:.2e} m/s | 0 |");
    println!("| \\|a\\| / A | {accel_ratio:.12} | 1 |");
    println!("| \\|v\\| / max(V, \\|v0\\|) | {speed_ratio:.6} (before: {before_ratio:.6}) | 1 |");
    println!(
        "| \\|v\\| / V, the {below_v} trajectories with \\|v0\\| <= V | {below_v_ratio:.6} ({below_v_exceeding} above 1.01; before: {before_below_v_ratio:.6}) | 1 |"
    );
    let (p0, v0, target) = below_v_worst;
    println!(
        "\nThe speed limit holds for the vector: an axis that starts above its share of V sheds it while \
         the other axis' speed cap is lowered so that |v| stays within max(V, |v0|) (before, the limit held \
         per axis only). Fastest start within V: p0 ({:.3}, {:.3}), v0 ({:.3}, {:.3}), target ({:.3}, {:.3}).",
        p0.x, p0.y, v0.x, v0.y, target.x, target.y
    );
    println!();
}

// ---------------------------------------------------------------------------------------------
// 3. Time per time_2d call

fn timing_section() {
    const CASES: usize = 4096;
    const CALLS_PER_BATCH: usize = 1 << 20;
    const BATCHES: usize = 9;
    let limits = MotionLimits::default();
    let old_limits = before_limits(&limits);
    let mut rng = SplitMix64(0x713E);
    let cases: Vec<(Vec2, Vec2, Vec2)> = (0..CASES)
        .map(|_| (in_field(&mut rng), in_disc(&mut rng, 2.0), in_field(&mut rng)))
        .collect();
    // The two planners' batches alternate, so both see the same load on a noisy machine.
    let (mut per_call, mut per_call_before) = (Vec::with_capacity(BATCHES), Vec::with_capacity(BATCHES));
    let mut checksum = 0.0;
    for _ in 0..BATCHES {
        for current in [true, false] {
            let start = Instant::now();
            let mut sum = 0.0;
            for i in 0..CALLS_PER_BATCH {
                let (p0, v0, target) = cases[i % CASES];
                let (p0, v0, target) = (black_box(p0), black_box(v0), black_box(target));
                sum += if current {
                    time_2d(p0, v0, target, black_box(&limits))
                } else {
                    before::time_2d(p0, v0, target, black_box(&old_limits))
                };
            }
            let elapsed = start.elapsed().as_secs_f64() / CALLS_PER_BATCH as f64;
            if current {
                per_call.push(elapsed);
            } else {
                per_call_before.push(elapsed);
            }
            checksum += black_box(sum);
        }
    }
    let per_call = sorted(per_call);
    let per_call_before = sorted(per_call_before);
    println!("## time_2d cost\n");
    println!(
        "{BATCHES} batches of {CALLS_PER_BATCH} calls over {CASES} random cases (default limits, v0 up to \
         2 m/s) for each planner, the batches of the two alternating; std::time::Instant around each \
         batch (checksum {checksum:.3e}).\n"
    );
    println!("| metric | now | before (field frame) | ratio | goal |");
    println!("|---|---|---|---|---|");
    let (now, old) = (quantile(&per_call, 0.5), quantile(&per_call_before, 0.5));
    println!(
        "| time per call, median of batches | {:.0} ns | {:.0} ns | {:.2} | 2000 ns |",
        1e9 * now,
        1e9 * old,
        now / old
    );
    println!(
        "| time per call, fastest / slowest batch | {:.0} / {:.0} ns | {:.0} / {:.0} ns | | |",
        1e9 * per_call[0],
        1e9 * per_call[BATCHES - 1],
        1e9 * per_call_before[0],
        1e9 * per_call_before[BATCHES - 1]
    );
    println!();
}

// ---------------------------------------------------------------------------------------------
// 4. Interception against the 1 ms ground truth

/// The fastest of three timed calls (s): the other two absorb preemption by other processes.
fn cost<T>(mut f: impl FnMut() -> T) -> f64 {
    (0..3)
        .map(|_| {
            let start = Instant::now();
            black_box(f());
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn intercept_section() {
    const CASES: usize = 4000;
    let mut rng = SplitMix64(0x0001_7E2C);
    let (mut errors, mut slack_differences) = (Vec::new(), Vec::new());
    let (mut truth_feasible, mut false_feasible, mut false_infeasible, mut slack_mismatch) = (0, 0, 0, 0);
    let (mut min_costs, mut max_costs) = (Vec::new(), Vec::new());
    // The costs split by outcome (the truth's): what the pruning of slack bounds can rule out
    // differs (see domain::intercept).
    let (mut min_costs_feasible, mut min_costs_infeasible) = (Vec::new(), Vec::new());
    let (mut max_costs_feasible, mut max_costs_infeasible) = (Vec::new(), Vec::new());
    for _ in 0..CASES {
        let q = random_query(&mut rng);
        let GroundTruth {
            min_time: truth_min,
            max_slack: truth_max,
        } = ground_truth(&q);
        let min = min_time_intercept(&q);
        let max = max_slack_intercept(&q);
        let min_cost = cost(|| min_time_intercept(black_box(&q)));
        let max_cost = cost(|| max_slack_intercept(black_box(&q)));
        min_costs.push(min_cost);
        max_costs.push(max_cost);
        if truth_min.is_some() {
            min_costs_feasible.push(min_cost);
        } else {
            min_costs_infeasible.push(min_cost);
        }
        if truth_max.is_some() {
            max_costs_feasible.push(max_cost);
        } else {
            max_costs_infeasible.push(max_cost);
        }
        truth_feasible += usize::from(truth_min.is_some());
        match (min, truth_min) {
            (Some(ours), Some(t)) => errors.push((ours.time - t).abs() / FRAME),
            (Some(_), None) => false_feasible += 1,
            (None, Some(_)) => false_infeasible += 1,
            (None, None) => {}
        }
        match (max, truth_max) {
            (Some(ours), Some(s)) => slack_differences.push(ours.slack - s),
            (None, None) => {}
            _ => slack_mismatch += 1,
        }
    }
    let errors = sorted(errors);
    let slack_differences = sorted(slack_differences);
    let min_costs = sorted(min_costs);
    let max_costs = sorted(max_costs);
    println!("## Interception vs the 1 ms ground truth\n");
    println!(
        "{CASES} random cases (the domain tests' generator): ball anywhere in the 12 x 9 m field, \
         0.1-3 m/s rolling or 0.5-6.5 m/s sliding, half of the robots near the ball's path, \
         random robot velocity (< 2 m/s), orientation, limits (V 2-4 m/s, A 2-5 m/s^2), receive \
         or redirect, 80% with the rotation time, 10% with a horizon of 0.2-3 s; default step \
         (one frame). Ground truth: the same slack on a 1 ms grid, bisected at the first sign \
         change. {truth_feasible} cases are feasible.\n"
    );
    println!("| metric | median | p99 | max |");
    println!("|---|---|---|---|");
    println!(
        "| min-time intercept time error (frames) | {:.1e} | {:.1e} | {:.1e} |",
        quantile(&errors, 0.5),
        quantile(&errors, 0.99),
        quantile(&errors, 1.0)
    );
    println!(
        "| max slack - 1 ms grid max (ms) | {:.3} | {:.3} | {:.3} |",
        1e3 * quantile(&slack_differences, 0.5),
        1e3 * quantile(&slack_differences, 0.99),
        1e3 * quantile(&slack_differences, 1.0)
    );
    println!(
        "| min_time_intercept cost (us, fastest of 3 calls) | {:.0} | {:.0} | {:.0} |",
        1e6 * quantile(&min_costs, 0.5),
        1e6 * quantile(&min_costs, 0.99),
        1e6 * quantile(&min_costs, 1.0)
    );
    println!(
        "| max_slack_intercept cost (us, fastest of 3 calls) | {:.0} | {:.0} | {:.0} |",
        1e6 * quantile(&max_costs, 0.5),
        1e6 * quantile(&max_costs, 0.99),
        1e6 * quantile(&max_costs, 1.0)
    );
    for (name, outcome, costs) in [
        ("min_time_intercept", "feasible", min_costs_feasible),
        ("min_time_intercept", "infeasible", min_costs_infeasible),
        ("max_slack_intercept", "feasible", max_costs_feasible),
        ("max_slack_intercept", "infeasible", max_costs_infeasible),
    ] {
        let costs = sorted(costs);
        println!(
            "| {name} cost, the {} {outcome} cases (us) | {:.0} | {:.0} | {:.0} |",
            costs.len(),
            1e6 * quantile(&costs, 0.5),
            1e6 * quantile(&costs, 0.99),
            1e6 * quantile(&costs, 1.0)
        );
    }
    println!();
    println!("| rate | value |");
    println!("|---|---|");
    println!("| false feasible (min time) | {false_feasible} / {CASES} |");
    println!("| false infeasible (min time) | {false_infeasible} / {CASES} |");
    println!("| max slack feasibility disagrees | {slack_mismatch} / {CASES} |");
    println!(
        "| smallest max slack - grid max (ms; < 0: below the grid's) | {:.4} |",
        1e3 * quantile(&slack_differences, 0.0)
    );
    println!();
}

/// The same limits for the planner before issue 9 item 5.
fn before_limits(limits: &MotionLimits) -> before::MotionLimits {
    before::MotionLimits {
        max_speed: limits.max_speed,
        max_accel: limits.max_accel,
        max_angular_speed: limits.max_angular_speed,
        max_angular_accel: limits.max_angular_accel,
    }
}

/// Quantiles of `T / T_opt - 1` (or of any ratio - 1), as a table row's cells.
fn ratio_cells(values: Vec<f64>) -> String {
    let v = sorted(values);
    format!(
        "{:.3}% | {:.3}% | {:.3}% | {:.3}%",
        100.0 * quantile(&v, 0.5),
        100.0 * quantile(&v, 0.95),
        100.0 * quantile(&v, 0.99),
        100.0 * quantile(&v, 1.0)
    )
}

/// Issue 9 item 5: the planner before (budget split synchronised in the field frame, speed
/// limit per axis) and now, on the distribution of the independent check (2000 field-wide
/// cases and 500 moves under 1 m, v0 up to 3 m/s in any direction, A = 3 m/s^2), against the
/// exact optimum without a speed limit, under rotations of the whole problem, and with the
/// stack's V = 3 m/s.
fn frame_section() {
    let reference = optimum::Reference::new();
    let accel = 3.0;
    let unlimited = MotionLimits {
        max_accel: accel,
        max_speed: f64::INFINITY,
        ..MotionLimits::default()
    };
    let limited = MotionLimits {
        max_accel: accel,
        max_speed: 3.0,
        ..MotionLimits::default()
    };
    let (old_unlimited, old_limited) = (before_limits(&unlimited), before_limits(&limited));
    println!("## CalcMotion2D before / after issue 9 item 5 (planning frame, vector speed limit)\n");
    println!(
        "p0 uniform in the field, target uniform in the field (2000 cases) or within 1 m (500 \
         cases), A = 3 m/s^2; v0 up to 3 m/s in any direction, its magnitude uniform or uniform in \
         the disc (more fast starts). Before: the budget split synchronised in the field frame \
         (the code of commit 7deac84, benches/calc_motion_before.rs); now: in the frames along v0 \
         and along the displacement, the faster plan. Rotation: |T(problem turned by a random \
         angle) - T| in the same cases.\n"
    );
    println!("| cases | v0 | planner | median | p95 | p99 | max | max rotation change |");
    println!("|---|---|---|---|---|---|---|---|");
    let mut limited_rows = Vec::new();
    for (name, seed, cases, near) in [
        ("field-wide", 0x155E_0009u64, 2000, false),
        ("under 1 m", 0x155E_0005, 500, true),
    ] {
        for disc in [false, true] {
            let mut rng = SplitMix64(seed);
            let (mut now, mut old) = (Vec::new(), Vec::new());
            let (mut turned_now, mut turned_old) = (0.0f64, 0.0f64);
            let (mut slower, mut slower_cases) = (Vec::new(), 0);
            while now.len() < cases {
                let p0 = in_field(&mut rng);
                let target = if near {
                    p0 + in_disc(&mut rng, 1.0)
                } else {
                    in_field(&mut rng)
                };
                let v0 = if disc {
                    in_disc(&mut rng, 3.0)
                } else {
                    from_polar(rng.uniform(0.0, 3.0), rng.uniform(-PI, PI))
                };
                let angle = rng.uniform(-PI, PI);
                if (target - p0).norm() < 1e-3 && v0.norm() < 1e-3 {
                    continue;
                }
                let t_now = time_2d(p0, v0, target, &unlimited);
                let t_old = before::time_2d(p0, v0, target, &old_unlimited);
                let opt = reference.solve(p0, v0, target, accel, t_now.min(t_old));
                now.push(t_now / opt.time - 1.0);
                old.push(t_old / opt.time - 1.0);
                let turn = |v: Vec2| domain::geometry::rotate(v, angle);
                let (tp0, tv0, ttarget) = (turn(p0), turn(v0), turn(target));
                turned_now = turned_now.max((time_2d(tp0, tv0, ttarget, &unlimited) - t_now).abs());
                turned_old = turned_old.max((before::time_2d(tp0, tv0, ttarget, &old_unlimited) - t_old).abs());
                // With the stack's speed limit, now against before.
                let ratio = time_2d(p0, v0, target, &limited) / before::time_2d(p0, v0, target, &old_limited) - 1.0;
                slower.push(ratio);
                slower_cases += usize::from(ratio > 0.01);
            }
            let v0_name = if disc {
                "uniform in the disc"
            } else {
                "magnitude uniform"
            };
            println!(
                "| {name} | {v0_name} | before | {} | {turned_old:.1e} s |",
                ratio_cells(old)
            );
            println!(
                "| {name} | {v0_name} | now | {} | {turned_now:.1e} s |",
                ratio_cells(now)
            );
            let sorted_slower = sorted(slower);
            limited_rows.push((name, v0_name, sorted_slower, slower_cases));
        }
    }
    println!("\nGoals: p99 within 5 % field-wide, within 8 % under 1 m.\n");
    println!("With V = 3 m/s (the stack's limits), T_now / T_before - 1 on the same cases (now keeps |v| <= V, before only per axis):\n");
    println!("| cases | v0 | min | median | p99 | max | slower by > 1 % |");
    println!("|---|---|---|---|---|---|---|");
    for (name, v0_name, v, slower_cases) in limited_rows {
        println!(
            "| {name} | {v0_name} | {:.3}% | {:.3}% | {:.3}% | {:.3}% | {slower_cases} / {} |",
            100.0 * quantile(&v, 0.0),
            100.0 * quantile(&v, 0.5),
            100.0 * quantile(&v, 0.99),
            100.0 * quantile(&v, 1.0),
            v.len()
        );
    }
    println!();
}

fn main() {
    println!("# Motion quality\n");
    println!("- machine: {}", machine());
    println!("- date: {}", date());
    println!(
        "- build: {}\n",
        if cfg!(debug_assertions) {
            "debug (numbers of a release build are the ones to quote)"
        } else {
            "release"
        }
    );
    optimum_section();
    frame_section();
    trajectory_section();
    timing_section();
    intercept_section();
}
