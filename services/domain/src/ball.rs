//! The ball on the carpet: the two-phase (sliding then rolling) model of a flat kick and a
//! simple chip model (algorithms.md section 2, seed section 3.2).
//!
//! A kicked ball slides with deceleration |a_s| until its speed drops to k * v0, then rolls with
//! |a_r| until it stops. Everything has a closed form; nothing allocates. Speeds and distances
//! are along the ball's (straight) path; the 2D functions add the direction.

use crate::geometry::Vec2;
use nalgebra::Vector3;

/// Decelerations are clamped to at least this (m/s^2) so that a zero or NaN configuration gives
/// a very long but finite roll instead of divisions by zero.
const MIN_DECELERATION: f64 = 1e-6;
/// Below this speed (m/s) a ball is treated as at rest (no direction to move in).
const MIN_SPEED: f64 = 1e-9;
/// Bounce limit for chip kicks, in case a configuration never damps the hops below the minimum.
const MAX_HOPS: u32 = 64;

/// Parameters of the two-phase model. Accelerations are negative (decelerations), as in the
/// SSL vision geometry `straight_two_phase` message; their sign is ignored.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallModel {
    /// Acceleration while sliding (m/s^2), e.g. -3.0.
    pub acc_slide: f64,
    /// Acceleration while rolling (m/s^2), e.g. -0.26.
    pub acc_roll: f64,
    /// The ball starts rolling when its speed drops to `k_switch` times the kick speed.
    pub k_switch: f64,
}

impl Default for BallModel {
    /// algorithms.md section 2 tunable defaults.
    fn default() -> Self {
        Self {
            acc_slide: -3.0,
            acc_roll: -0.26,
            k_switch: 0.64,
        }
    }
}

/// What the estimator knows about a moving ball.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum BallPhase {
    /// Still sliding after a kick of this initial speed (m/s): it starts rolling at
    /// `k_switch * kick_speed`. A non-positive or NaN kick speed means "just kicked": the
    /// current speed is taken as the kick speed.
    Sliding { kick_speed: f64 },
    /// Rolling: only the rolling deceleration applies (a ball seen without a kick).
    #[default]
    Rolling,
}

/// The motion of a ball along its straight path from now on: slide from `speed` down to
/// `switch_speed`, then roll to rest. A rolling ball has `switch_speed == speed`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallPath {
    speed: f64,
    switch_speed: f64,
    slide_deceleration: f64,
    roll_deceleration: f64,
}

impl BallPath {
    /// A path from `speed`, switching at `switch_speed`, with positive decelerations.
    /// Invalid values (negative, NaN) are clamped so that the result stays finite.
    pub fn new(speed: f64, switch_speed: f64, slide_deceleration: f64, roll_deceleration: f64) -> Self {
        let speed = speed.max(0.0);
        Self {
            speed,
            switch_speed: switch_speed.max(0.0).min(speed),
            slide_deceleration: slide_deceleration.abs().max(MIN_DECELERATION),
            roll_deceleration: roll_deceleration.abs().max(MIN_DECELERATION),
        }
    }

    /// Speed now (m/s).
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// t_sw = (v - v_sw) / |a_s| (algorithms.md section 2: v0 (k - 1) / a_s for a kick).
    pub fn switch_time(&self) -> f64 {
        (self.speed - self.switch_speed) / self.slide_deceleration
    }

    pub fn switch_speed(&self) -> f64 {
        self.switch_speed
    }

    /// s_sw = (v + v_sw) / 2 * t_sw
    pub fn switch_distance(&self) -> f64 {
        0.5 * (self.speed + self.switch_speed) * self.switch_time()
    }

    /// t_rest = t_sw + v_sw / |a_r|
    pub fn rest_time(&self) -> f64 {
        self.switch_time() + self.switch_speed / self.roll_deceleration
    }

    /// s_total = s_sw + v_sw^2 / (2 |a_r|)
    pub fn total_distance(&self) -> f64 {
        self.switch_distance() + self.switch_speed * self.switch_speed / (2.0 * self.roll_deceleration)
    }

    /// Distance travelled after `t` seconds (0 before now, the total after the rest time).
    pub fn distance_at(&self, t: f64) -> f64 {
        let t = t.max(0.0);
        let switch_time = self.switch_time();
        if t < switch_time {
            return self.speed * t - 0.5 * self.slide_deceleration * t * t;
        }
        let roll_time = (t - switch_time).min(self.switch_speed / self.roll_deceleration);
        self.switch_distance() + self.switch_speed * roll_time - 0.5 * self.roll_deceleration * roll_time * roll_time
    }

    /// Speed after `t` seconds.
    pub fn speed_at(&self, t: f64) -> f64 {
        let t = t.max(0.0);
        let switch_time = self.switch_time();
        if t < switch_time {
            self.speed - self.slide_deceleration * t
        } else {
            (self.switch_speed - self.roll_deceleration * (t - switch_time)).max(0.0)
        }
    }

    /// The time to travel `distance`, or `None` if the ball stops before.
    ///
    /// Uses t = 2 s / (v + sqrt(v^2 - 2 |a| s)), the same root as the doc's
    /// (sqrt(v^2 + 2 a s) - v) / a but without its cancellation for short distances.
    pub fn time_to_distance(&self, distance: f64) -> Option<f64> {
        if distance.is_nan() || distance <= 0.0 {
            return Some(0.0);
        }
        let switch_distance = self.switch_distance();
        if distance < switch_distance {
            let root = (self.speed * self.speed - 2.0 * self.slide_deceleration * distance)
                .max(0.0)
                .sqrt();
            return Some(2.0 * distance / (self.speed + root));
        }
        if distance > self.total_distance() {
            return None;
        }
        let rolled = distance - switch_distance;
        if rolled <= 0.0 {
            return Some(self.switch_time());
        }
        let v = self.switch_speed;
        let root = (v * v - 2.0 * self.roll_deceleration * rolled).max(0.0).sqrt();
        Some(self.switch_time() + 2.0 * rolled / (v + root))
    }
}

impl BallModel {
    /// |a_s| (positive, clamped away from zero).
    pub fn slide_deceleration(&self) -> f64 {
        self.acc_slide.abs().max(MIN_DECELERATION)
    }

    /// |a_r| (positive, clamped away from zero).
    pub fn roll_deceleration(&self) -> f64 {
        self.acc_roll.abs().max(MIN_DECELERATION)
    }

    /// k clamped to [0, 1] (NaN -> 0).
    pub fn switch_ratio(&self) -> f64 {
        if self.k_switch > 0.0 {
            self.k_switch.min(1.0)
        } else {
            0.0
        }
    }

    /// The path of a ball just kicked at `v0` (clamped to >= 0).
    pub fn kicked(&self, v0: f64) -> BallPath {
        let v0 = v0.max(0.0);
        BallPath::new(
            v0,
            self.switch_ratio() * v0,
            self.slide_deceleration(),
            self.roll_deceleration(),
        )
    }

    /// The path of a ball now moving at `speed` in the given phase.
    pub fn path(&self, speed: f64, phase: BallPhase) -> BallPath {
        let speed = speed.max(0.0);
        let switch_speed = match phase {
            BallPhase::Rolling => speed,
            BallPhase::Sliding { kick_speed } if kick_speed > 0.0 => self.switch_ratio() * kick_speed,
            BallPhase::Sliding { .. } => self.switch_ratio() * speed,
        };
        BallPath::new(speed, switch_speed, self.slide_deceleration(), self.roll_deceleration())
    }

    /// t_sw = v0 (k - 1) / a_s
    pub fn switch_time(&self, v0: f64) -> f64 {
        self.kicked(v0).switch_time()
    }

    /// v_sw = k v0
    pub fn switch_speed(&self, v0: f64) -> f64 {
        self.kicked(v0).switch_speed()
    }

    /// s_sw = (v0 + v_sw) / 2 * t_sw
    pub fn switch_distance(&self, v0: f64) -> f64 {
        self.kicked(v0).switch_distance()
    }

    /// t_rest = t_sw - v_sw / a_r
    pub fn rest_time(&self, v0: f64) -> f64 {
        self.kicked(v0).rest_time()
    }

    /// s_total = s_sw - v_sw^2 / (2 a_r)
    pub fn total_distance(&self, v0: f64) -> f64 {
        self.kicked(v0).total_distance()
    }

    /// Time for a ball kicked at `v0` to travel `distance`; `None` = it never gets there.
    pub fn time_to_distance(&self, v0: f64, distance: f64) -> Option<f64> {
        self.kicked(v0).time_to_distance(distance)
    }

    /// Distance travelled `t` seconds after a kick at `v0`.
    pub fn distance_at(&self, v0: f64, t: f64) -> f64 {
        self.kicked(v0).distance_at(t)
    }

    /// Speed `t` seconds after a kick at `v0`.
    pub fn speed_at(&self, v0: f64, t: f64) -> f64 {
        self.kicked(v0).speed_at(t)
    }

    /// The kick speed for the ball to arrive at `distance` with `arrival_speed` (both clamped
    /// to >= 0; zero arrival speed = stop exactly there). Not limited to the 6.5 m/s rule.
    ///
    /// Still sliding on arrival: v0 = sqrt(ve^2 - 2 a_s s). Otherwise (algorithms.md section 2)
    /// v0^2 = (a_s ve^2 - 2 a_s a_r s) / (a_s k^2 - a_r k^2 + a_r), written below with the
    /// positive decelerations: |a_s| (ve^2 + 2 |a_r| s) / (|a_s| k^2 + |a_r| (1 - k^2)).
    pub fn kick_speed_for(&self, distance: f64, arrival_speed: f64) -> f64 {
        let arrival = arrival_speed.max(0.0);
        if distance.is_nan() || distance <= 0.0 {
            return arrival;
        }
        let (slide, roll, k) = (self.slide_deceleration(), self.roll_deceleration(), self.switch_ratio());
        let sliding = (arrival * arrival + 2.0 * slide * distance).sqrt();
        // Arriving at or above the switch speed means the ball is still sliding there.
        if arrival >= k * sliding {
            return sliding;
        }
        let numerator = slide * (arrival * arrival + 2.0 * roll * distance);
        let denominator = slide * k * k + roll * (1.0 - k * k);
        (numerator / denominator).sqrt()
    }

    /// The ball's position and velocity `t` seconds from now. A rolling ball follows the
    /// rolling phase only; a sliding ball switches at k times its kick speed.
    pub fn predict(&self, pos: Vec2, vel: Vec2, phase: BallPhase, t: f64) -> (Vec2, Vec2) {
        let speed = vel.norm();
        if speed.is_nan() || speed <= MIN_SPEED {
            return (pos, Vec2::zeros());
        }
        let direction = vel / speed;
        let path = self.path(speed, phase);
        (pos + direction * path.distance_at(t), direction * path.speed_at(t))
    }

    /// Where the ball comes to rest.
    pub fn stop_point(&self, pos: Vec2, vel: Vec2, phase: BallPhase) -> Vec2 {
        let speed = vel.norm();
        if speed.is_nan() || speed <= MIN_SPEED {
            return pos;
        }
        pos + vel / speed * self.path(speed, phase).total_distance()
    }
}

/// The chip-kick model (algorithms.md section 2, all tunable defaults): ballistic hops of
/// 2 vz / g, damped at each bounce, then a roll.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChipModel {
    /// m/s^2
    pub gravity: f64,
    /// Horizontal speed factor at the first bounce.
    pub first_bounce_damping_xy: f64,
    /// Horizontal speed factor at later bounces.
    pub later_bounce_damping_xy: f64,
    /// Vertical speed factor at every bounce.
    pub bounce_damping_z: f64,
    /// The ball stops hopping when a hop would be lower than this (m), then rolls.
    pub min_hop_height: f64,
    /// A robot can touch the ball below this height (m): the robot's.
    pub touch_height: f64,
    /// Acceleration of the final roll (m/s^2, negative).
    pub acc_roll: f64,
}

impl Default for ChipModel {
    fn default() -> Self {
        Self {
            gravity: 9.81,
            first_bounce_damping_xy: 0.8,
            later_bounce_damping_xy: 0.85,
            bounce_damping_z: 0.47,
            min_hop_height: 0.01,
            touch_height: crate::ROBOT.height,
            acc_roll: BallModel::default().acc_roll,
        }
    }
}

/// A chipped ball at some instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChipState {
    /// (x, y, height), m.
    pub position: Vector3<f64>,
    /// m/s
    pub velocity: Vector3<f64>,
    /// Bounces so far.
    pub bounces: u32,
    /// Done hopping: on the ground, rolling or at rest.
    pub rolling: bool,
}

impl ChipModel {
    fn gravity(&self) -> f64 {
        self.gravity.abs().max(MIN_DECELERATION)
    }

    /// Whether a hop with vertical launch speed `vz` is high enough to count.
    fn hops(&self, vz: f64, bounces: u32) -> bool {
        bounces < MAX_HOPS && vz * vz / (2.0 * self.gravity()) >= self.min_hop_height
    }

    /// Airtime of one hop: 2 vz / g.
    pub fn hop_time(&self, vz: f64) -> f64 {
        2.0 * vz.max(0.0) / self.gravity()
    }

    /// When the ball stops hopping and starts rolling (s after the kick).
    pub fn roll_start_time(&self, vz: f64) -> f64 {
        let mut vz = vz.max(0.0);
        let (mut time, mut bounces) = (0.0, 0);
        while self.hops(vz, bounces) {
            time += self.hop_time(vz);
            vz *= self.bounce_damping_z;
            bounces += 1;
        }
        time
    }

    /// The ball's 3D state `t` seconds after a chip from `pos` (on the ground) with horizontal
    /// velocity `vel_xy` and vertical launch speed `vz`.
    pub fn predict(&self, pos: Vec2, vel_xy: Vec2, vz: f64, t: f64) -> ChipState {
        let g = self.gravity();
        let mut remaining = t.max(0.0);
        let (mut xy, mut v, mut vz) = (pos, vel_xy, vz.max(0.0));
        let mut bounces = 0;
        while self.hops(vz, bounces) {
            let airtime = self.hop_time(vz);
            if remaining < airtime {
                let p = xy + v * remaining;
                let height = vz * remaining - 0.5 * g * remaining * remaining;
                return ChipState {
                    position: Vector3::new(p.x, p.y, height.max(0.0)),
                    velocity: Vector3::new(v.x, v.y, vz - g * remaining),
                    bounces,
                    rolling: false,
                };
            }
            remaining -= airtime;
            xy += v * airtime;
            v *= if bounces == 0 {
                self.first_bounce_damping_xy
            } else {
                self.later_bounce_damping_xy
            };
            vz *= self.bounce_damping_z;
            bounces += 1;
        }
        // Rolling only: the spin is gone after the bounces.
        let roll = BallModel {
            acc_roll: self.acc_roll,
            ..BallModel::default()
        };
        let (p, rolled_v) = roll.predict(xy, v, BallPhase::Rolling, remaining);
        ChipState {
            position: Vector3::new(p.x, p.y, 0.0),
            velocity: Vector3::new(rolled_v.x, rolled_v.y, 0.0),
            bounces,
            rolling: true,
        }
    }

    /// Whether a robot can touch the ball in this state (below `touch_height`).
    pub fn touchable(&self, state: &ChipState) -> bool {
        state.position.z < self.touch_height
    }

    /// The time intervals [start, end) after the kick during which the ball is below
    /// `touch_height`, in order; the last one ends at infinity (the roll).
    pub fn touchable_windows(&self, vz: f64) -> TouchWindows {
        TouchWindows {
            model: *self,
            hop_start: 0.0,
            vz: vz.max(0.0),
            bounces: 0,
            window_start: None,
            done: false,
        }
    }
}

/// Iterator over the low (touchable) intervals of a chip, see
/// [`ChipModel::touchable_windows`].
#[derive(Clone, Debug)]
pub struct TouchWindows {
    model: ChipModel,
    hop_start: f64,
    vz: f64,
    bounces: u32,
    /// Start of the window still open from the end of the previous hop.
    window_start: Option<f64>,
    done: bool,
}

impl Iterator for TouchWindows {
    type Item = (f64, f64);

    fn next(&mut self) -> Option<(f64, f64)> {
        let model = self.model;
        let g = model.gravity();
        let height = model.touch_height;
        while !self.done {
            if !model.hops(self.vz, self.bounces) {
                self.done = true;
                return Some((self.window_start.unwrap_or(self.hop_start), f64::INFINITY));
            }
            let (vz, hop_start) = (self.vz, self.hop_start);
            let airtime = model.hop_time(vz);
            self.hop_start += airtime;
            self.vz *= model.bounce_damping_z;
            self.bounces += 1;
            let discriminant = vz * vz - 2.0 * g * height;
            if discriminant > 0.0 {
                // Rises through the touch height after `climb` (the smaller root of
                // vz t - g t^2 / 2 = h, in the cancellation-free form) and comes back down at
                // airtime - climb: the window closes and a new one opens.
                let climb = 2.0 * height / (vz + discriminant.sqrt());
                let start = self.window_start.take().unwrap_or(hop_start);
                self.window_start = Some(hop_start + airtime - climb);
                return Some((start, hop_start + climb));
            }
            // A low hop: the whole hop is touchable, the window stays open.
            self.window_start.get_or_insert(hop_start);
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ball kicked at v0, integrated with semi-implicit Euler steps of `dt`.
    struct Integrated {
        /// (time, distance, speed) every `stride` steps.
        samples: Vec<(f64, f64, f64)>,
        rest_time: f64,
        total_distance: f64,
    }

    fn integrate(model: &BallModel, v0: f64, dt: f64) -> Integrated {
        let switch_speed = model.k_switch * v0;
        let (mut t, mut s, mut v) = (0.0, 0.0, v0);
        let mut samples = Vec::new();
        let mut step = 0u64;
        while v > 0.0 {
            if step.is_multiple_of(1000) {
                samples.push((t, s, v));
            }
            let sliding = v > switch_speed;
            let accel = if sliding { model.acc_slide } else { model.acc_roll };
            let next_v = v + accel * dt;
            if sliding && next_v <= switch_speed {
                // Split the step at the switch so its error does not dominate.
                let partial = (v - switch_speed) / -accel;
                s += 0.5 * (v + switch_speed) * partial;
                t += partial;
                v = switch_speed;
            } else if next_v <= 0.0 {
                // Last partial step to rest.
                let partial = v / -accel;
                s += 0.5 * v * partial;
                t += partial;
                v = 0.0;
            } else {
                v = next_v;
                s += v * dt;
                t += dt;
            }
            step += 1;
        }
        Integrated {
            samples,
            rest_time: t,
            total_distance: s,
        }
    }

    fn relative_error(value: f64, reference: f64) -> f64 {
        (value - reference).abs() / reference.abs().max(1e-12)
    }

    #[test]
    fn closed_forms_match_numerical_integration() {
        let model = BallModel::default();
        for &v0 in &[0.3, 1.0, 2.5, 4.0, 6.5] {
            let sim = integrate(&model, v0, 1e-5);
            assert!(relative_error(model.rest_time(v0), sim.rest_time) < 1e-3, "v0 {v0}");
            assert!(
                relative_error(model.total_distance(v0), sim.total_distance) < 1e-3,
                "v0 {v0}"
            );
            for &(t, s, v) in sim.samples.iter().skip(1) {
                assert!(relative_error(model.distance_at(v0, t), s) < 1e-3, "v0 {v0} t {t}");
                // Speeds near rest are tiny: compare to the kick speed.
                assert!((model.speed_at(v0, t) - v).abs() < 1e-3 * v0, "v0 {v0} t {t}");
                // Time from distance is ill-conditioned near rest (dt = ds / v): compare it
                // while the ball still moves at 5% of its kick speed.
                let time = model.time_to_distance(v0, s).expect("reachable");
                if v > 0.05 * v0 {
                    assert!(relative_error(time, t) < 1e-3, "v0 {v0} s {s}: {time} vs {t}");
                }
            }
        }
    }

    #[test]
    fn closed_forms_match_the_formulas_of_the_doc() {
        let model = BallModel::default();
        let (a_s, a_r, k) = (-3.0, -0.26, 0.64);
        let v0 = 5.0;
        let t_sw = v0 * (k - 1.0) / a_s;
        let v_sw = k * v0;
        let s_sw = (v0 + v_sw) / 2.0 * t_sw;
        assert!((model.switch_time(v0) - t_sw).abs() < 1e-12);
        assert!((model.switch_speed(v0) - v_sw).abs() < 1e-12);
        assert!((model.switch_distance(v0) - s_sw).abs() < 1e-12);
        assert!((model.rest_time(v0) - (t_sw - v_sw / a_r)).abs() < 1e-12);
        assert!((model.total_distance(v0) - (s_sw - v_sw * v_sw / (2.0 * a_r))).abs() < 1e-12);
        // The doc's time-to-distance forms in both phases.
        let s = 0.5 * s_sw;
        let doc = ((v0 * v0 + 2.0 * a_s * s).sqrt() - v0) / a_s;
        assert!((model.time_to_distance(v0, s).unwrap() - doc).abs() < 1e-12);
        let s = s_sw + 3.0;
        let doc = t_sw + ((v_sw * v_sw + 2.0 * a_r * (s - s_sw)).sqrt() - v_sw) / a_r;
        assert!((model.time_to_distance(v0, s).unwrap() - doc).abs() < 1e-12);
        // Beyond the total distance: never.
        assert_eq!(model.time_to_distance(v0, model.total_distance(v0) + 1e-6), None);
        let at_rest = model.time_to_distance(v0, model.total_distance(v0)).unwrap();
        assert!((at_rest - model.rest_time(v0)).abs() < 1e-6);
    }

    #[test]
    fn kick_speed_inverts_distance_and_time() {
        let model = BallModel::default();
        let mut seed = 0x2014_u64;
        let mut unit = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut sliding, mut rolling) = (0, 0);
        for _ in 0..10_000 {
            let distance = 0.05 + 9.0 * unit();
            let arrival = 6.0 * unit() * unit();
            let v0 = model.kick_speed_for(distance, arrival);
            assert!(v0.is_finite() && v0 >= arrival);
            let t = model.time_to_distance(v0, distance).expect("arrives");
            let speed = model.speed_at(v0, t);
            assert!((speed - arrival).abs() < 1e-6, "{distance} {arrival}: {speed}");
            assert!((model.distance_at(v0, t) - distance).abs() < 1e-6);
            if t < model.switch_time(v0) {
                sliding += 1;
            } else {
                rolling += 1;
            }
        }
        assert!(sliding > 100 && rolling > 100, "{sliding} {rolling}");
        // Stopping exactly on the spot: the total distance inverts the kick speed.
        let v0 = model.kick_speed_for(3.0, 0.0);
        assert!((model.total_distance(v0) - 3.0).abs() < 1e-9);
    }

    #[test]
    fn no_nan_for_zero_negative_or_invalid_inputs() {
        let models = [
            BallModel::default(),
            BallModel {
                acc_slide: 0.0,
                acc_roll: 0.0,
                k_switch: 0.0,
            },
            BallModel {
                acc_slide: f64::NAN,
                acc_roll: 2.0,
                k_switch: 1.5,
            },
        ];
        for model in models {
            for v0 in [0.0, -1.0, f64::NAN, 3.0] {
                let values = [
                    model.switch_time(v0),
                    model.switch_speed(v0),
                    model.switch_distance(v0),
                    model.rest_time(v0),
                    model.total_distance(v0),
                    model.distance_at(v0, 1.0),
                    model.distance_at(v0, -1.0),
                    model.speed_at(v0, 0.5),
                    model.time_to_distance(v0, 0.0).unwrap(),
                    model.time_to_distance(v0, -2.0).unwrap(),
                    model.kick_speed_for(v0, 0.0),
                    model.kick_speed_for(2.0, v0),
                ];
                for value in values {
                    assert!(!value.is_nan(), "{model:?} v0 {v0}: {values:?}");
                }
                if let Some(t) = model.time_to_distance(v0, 0.5) {
                    assert!(!t.is_nan());
                }
            }
            let (p, v) = model.predict(Vec2::new(1.0, 2.0), Vec2::zeros(), BallPhase::Rolling, 1.0);
            assert_eq!((p, v), (Vec2::new(1.0, 2.0), Vec2::zeros()));
            let stop = model.stop_point(
                Vec2::zeros(),
                Vec2::new(1.0, 0.0),
                BallPhase::Sliding { kick_speed: f64::NAN },
            );
            assert!(stop.x.is_finite() && stop.x > 0.0);
        }
        // A resting ball never gets anywhere.
        let model = BallModel::default();
        assert_eq!(model.time_to_distance(0.0, 0.1), None);
        assert_eq!(model.rest_time(0.0), 0.0);
    }

    #[test]
    fn rolling_ball_follows_the_rolling_phase_only() {
        let model = BallModel::default();
        let vel = Vec2::new(0.6, -0.8); // 1 m/s
        let (p, v) = model.predict(Vec2::zeros(), vel, BallPhase::Rolling, 2.0);
        let expected = 1.0 * 2.0 - 0.5 * 0.26 * 4.0;
        assert!((p.norm() - expected).abs() < 1e-12);
        assert!((p.normalize() - vel).norm() < 1e-12);
        assert!((v.norm() - (1.0 - 0.26 * 2.0)).abs() < 1e-12);
        let stop = model.stop_point(Vec2::zeros(), vel, BallPhase::Rolling);
        assert!((stop.norm() - 1.0 / (2.0 * 0.26)).abs() < 1e-12);
        // Long after it stops: at the stop point, at rest.
        let (p, v) = model.predict(Vec2::zeros(), vel, BallPhase::Rolling, 100.0);
        assert!((p - stop).norm() < 1e-12 && v == Vec2::zeros());
    }

    #[test]
    fn sliding_ball_with_known_kick_speed_continues_the_kick() {
        let model = BallModel::default();
        let kick = 5.0;
        let direction = Vec2::new(0.0, 1.0);
        let start = Vec2::new(-1.0, 0.5);
        for &elapsed in &[0.0, 0.2, 0.5] {
            // The ball as seen `elapsed` after the kick, still sliding (t_sw = 0.6 s).
            let pos = start + direction * model.distance_at(kick, elapsed);
            let vel = direction * model.speed_at(kick, elapsed);
            let phase = BallPhase::Sliding { kick_speed: kick };
            for &t in &[0.05, 0.3, 1.0, 4.0, 30.0] {
                let (p, v) = model.predict(pos, vel, phase, t);
                let expected = start + direction * model.distance_at(kick, elapsed + t);
                assert!((p - expected).norm() < 1e-9, "{elapsed} {t}");
                assert!((v.norm() - model.speed_at(kick, elapsed + t)).abs() < 1e-9);
            }
            let stop = model.stop_point(pos, vel, phase);
            assert!((stop - (start + direction * model.total_distance(kick))).norm() < 1e-9);
        }
        // A "sliding" ball already below its switch speed just rolls.
        let (p, _) = model.predict(
            Vec2::zeros(),
            Vec2::new(1.0, 0.0),
            BallPhase::Sliding { kick_speed: 5.0 },
            1.0,
        );
        assert!((p.x - (1.0 - 0.13)).abs() < 1e-12);
    }

    #[test]
    fn chip_hops_then_rolls() {
        let chip = ChipModel::default();
        let g = 9.81;
        let (pos, vel, vz) = (Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0), 4.0);
        let airtime = 2.0 * vz / g;
        assert!((chip.hop_time(vz) - airtime).abs() < 1e-12);
        // The apex of the first hop.
        let apex = chip.predict(pos, vel, vz, airtime / 2.0);
        assert!((apex.position.z - vz * vz / (2.0 * g)).abs() < 1e-12);
        assert!((apex.position.x - 2.0 * airtime / 2.0).abs() < 1e-12);
        assert!(apex.velocity.z.abs() < 1e-12 && !apex.rolling);
        // Just after the first bounce: horizontal speed * 0.8, vertical * 0.47.
        let after = chip.predict(pos, vel, vz, airtime + 1e-9);
        assert_eq!(after.bounces, 1);
        assert!((after.velocity.x - 1.6).abs() < 1e-9);
        assert!((after.velocity.z - 0.47 * vz).abs() < 1e-6);
        // Hop heights: 0.815, 0.18, 0.040, 0.0089 (< 10 mm): three hops, then rolling.
        let roll_start = chip.roll_start_time(vz);
        let expected = airtime * (1.0 + 0.47 + 0.47 * 0.47);
        assert!((roll_start - expected).abs() < 1e-12);
        let rolled = chip.predict(pos, vel, vz, roll_start + 0.5);
        assert!(rolled.rolling && rolled.bounces == 3 && rolled.position.z == 0.0);
        let landing_x = 2.0 * airtime * (1.0 + 0.8 * 0.47 + 0.8 * 0.85 * 0.47 * 0.47);
        let roll_speed = 2.0 * 0.8 * 0.85 * 0.85;
        let rolled_x = landing_x + roll_speed * 0.5 - 0.5 * 0.26 * 0.25;
        assert!((rolled.position.x - rolled_x).abs() < 1e-9);
        assert!((rolled.velocity.x - (roll_speed - 0.26 * 0.5)).abs() < 1e-9);
        // A chip too weak to hop just rolls.
        let flat = chip.predict(pos, vel, 0.1, 1.0);
        assert!(flat.rolling && flat.bounces == 0);
    }

    #[test]
    fn chip_touchable_windows_agree_with_the_height() {
        let chip = ChipModel::default();
        for &vz in &[0.0, 0.5, 1.5, 3.0, 4.0, 6.0] {
            let windows: Vec<(f64, f64)> = chip.touchable_windows(vz).collect();
            assert!(windows.last().unwrap().1.is_infinite());
            for pair in windows.windows(2) {
                assert!(pair[0].1 < pair[1].0, "{vz}: ordered and disjoint");
            }
            let end = chip.roll_start_time(vz) + 0.2;
            let steps = 20_000;
            for i in 0..steps {
                let t = end * i as f64 / steps as f64;
                let state = chip.predict(Vec2::zeros(), Vec2::new(1.0, 1.0), vz, t);
                let inside = windows.iter().any(|&(a, b)| t >= a && t < b);
                // Skip samples within a hair of a window edge.
                let near_edge = windows
                    .iter()
                    .any(|&(a, b)| (t - a).abs() < 1e-9 || (t - b).abs() < 1e-9);
                if !near_edge {
                    assert_eq!(chip.touchable(&state), inside, "vz {vz} t {t}");
                }
            }
        }
        // A high chip is out of reach around its apex.
        let windows: Vec<_> = ChipModel::default().touchable_windows(4.0).collect();
        assert!(windows.len() >= 3);
        assert_eq!(windows[0].0, 0.0);
    }
}
