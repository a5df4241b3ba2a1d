//! Constant-velocity Kalman filters for tracking from vision (fixed-size nalgebra matrices, no
//! allocation).
//!
//! Both filters use the white-noise acceleration model: between frames the velocity changes by
//! an unknown acceleration of standard deviation `accel_noise`, which gives the process noise
//! per axis Q = q^2 [[dt^4/4, dt^3/2], [dt^3/2, dt^2]]. Measurements are positions (or angles)
//! with standard deviation `position_noise`. Noises are standard deviations in SI units.
//! Covariance updates use the Joseph form, which stays symmetric positive semi-definite even
//! with rounding at 60 Hz over long runs.

use crate::geometry::{wrap_angle, Vec2};
use nalgebra::{Matrix2, Matrix2x4, Matrix4, Matrix4x2, Vector2, Vector4};

/// Variances are clamped to at least this, so a zero noise never makes the innovation
/// covariance singular.
const MIN_VARIANCE: f64 = 1e-12;

fn variance(std_dev: f64) -> f64 {
    (std_dev * std_dev).max(MIN_VARIANCE)
}

/// Tracks a 2D position and velocity: state (x, y, vx, vy).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionFilter {
    state: Vector4<f64>,
    covariance: Matrix4<f64>,
}

impl PositionFilter {
    /// Standard deviation of the velocity of a newly seen object (m/s): unknown, up to a fast
    /// kick (6.5 m/s is 1.3 sigma).
    pub const INITIAL_VELOCITY_STD: f64 = 5.0;

    /// A filter at `pos`, velocity unknown (zero, with `INITIAL_VELOCITY_STD`).
    pub fn new(pos: Vec2, position_noise: f64) -> Self {
        Self::with_velocity(pos, Vec2::zeros(), position_noise, Self::INITIAL_VELOCITY_STD)
    }

    /// A filter at `pos` moving at `vel`, with the given standard deviations.
    pub fn with_velocity(pos: Vec2, vel: Vec2, position_noise: f64, velocity_noise: f64) -> Self {
        let (p, v) = (variance(position_noise), variance(velocity_noise));
        Self {
            state: Vector4::new(pos.x, pos.y, vel.x, vel.y),
            covariance: Matrix4::from_diagonal(&Vector4::new(p, p, v, v)),
        }
    }

    /// Advances the state by `dt` seconds. A non-positive or non-finite `dt` does nothing
    /// (frames can arrive out of order).
    pub fn predict(&mut self, dt: f64, accel_noise: f64) {
        if !(dt > 0.0 && dt.is_finite()) {
            return;
        }
        let mut transition = Matrix4::identity();
        transition[(0, 2)] = dt;
        transition[(1, 3)] = dt;
        self.state = transition * self.state;

        let q = accel_noise * accel_noise;
        let (dt2, dt3, dt4) = (dt * dt, dt * dt * dt, dt * dt * dt * dt);
        let mut process = Matrix4::zeros();
        for axis in 0..2 {
            let (p, v) = (axis, axis + 2);
            process[(p, p)] = 0.25 * dt4 * q;
            process[(p, v)] = 0.5 * dt3 * q;
            process[(v, p)] = 0.5 * dt3 * q;
            process[(v, v)] = dt2 * q;
        }
        self.covariance = transition * self.covariance * transition.transpose() + process;
    }

    fn observation() -> Matrix2x4<f64> {
        Matrix2x4::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0)
    }

    /// Innovation (measured - predicted) and its covariance S = H P H' + R.
    fn innovation(&self, measured: Vec2, position_noise: f64) -> (Vector2<f64>, Matrix2<f64>) {
        let residual = Vector2::new(measured.x - self.state.x, measured.y - self.state.y);
        let covariance =
            self.covariance.fixed_view::<2, 2>(0, 0).into_owned() + Matrix2::identity() * variance(position_noise);
        (residual, covariance)
    }

    /// Corrects the state with a measured position of standard deviation `position_noise`.
    pub fn update(&mut self, measured: Vec2, position_noise: f64) {
        let (residual, innovation_covariance) = self.innovation(measured, position_noise);
        let Some(inverse) = innovation_covariance.try_inverse() else {
            return;
        };
        let h = Self::observation();
        let gain: Matrix4x2<f64> = self.covariance * h.transpose() * inverse;
        self.state += gain * residual;
        let keep = Matrix4::identity() - gain * h;
        let r = Matrix2::identity() * variance(position_noise);
        self.covariance = keep * self.covariance * keep.transpose() + gain * r * gain.transpose();
    }

    /// The squared Mahalanobis distance of a measurement from the prediction, for gating
    /// (chi-squared with 2 degrees of freedom: 9.21 is the 99% gate). Infinite if undefined.
    pub fn mahalanobis_sq(&self, measured: Vec2, position_noise: f64) -> f64 {
        let (residual, covariance) = self.innovation(measured, position_noise);
        match covariance.try_inverse() {
            Some(inverse) => (residual.transpose() * inverse * residual)[(0, 0)],
            None => f64::INFINITY,
        }
    }

    /// Where the constant-velocity model puts the object `dt` seconds from now (no mutation).
    pub fn predicted_position(&self, dt: f64) -> Vec2 {
        self.position() + self.velocity() * dt
    }

    pub fn position(&self) -> Vec2 {
        Vec2::new(self.state.x, self.state.y)
    }

    pub fn velocity(&self) -> Vec2 {
        Vec2::new(self.state.z, self.state.w)
    }

    /// (x, y, vx, vy)
    pub fn state(&self) -> Vector4<f64> {
        self.state
    }

    pub fn covariance(&self) -> &Matrix4<f64> {
        &self.covariance
    }
}

/// Tracks an orientation and angular velocity: state (theta, omega). The angle is kept in
/// (-pi, pi] and the innovation is wrapped, so a robot turning through +-pi is tracked
/// smoothly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AngleFilter {
    state: Vector2<f64>,
    covariance: Matrix2<f64>,
}

impl AngleFilter {
    /// Standard deviation of the angular velocity of a newly seen robot (rad/s).
    pub const INITIAL_ANGULAR_VELOCITY_STD: f64 = 10.0;

    pub fn new(angle: f64, angle_noise: f64) -> Self {
        Self {
            state: Vector2::new(wrap_angle(angle), 0.0),
            covariance: Matrix2::from_diagonal(&Vector2::new(
                variance(angle_noise),
                variance(Self::INITIAL_ANGULAR_VELOCITY_STD),
            )),
        }
    }

    /// Advances by `dt` seconds (no-op for non-positive or non-finite `dt`).
    pub fn predict(&mut self, dt: f64, angular_accel_noise: f64) {
        if !(dt > 0.0 && dt.is_finite()) {
            return;
        }
        let transition = Matrix2::new(1.0, dt, 0.0, 1.0);
        let q = angular_accel_noise * angular_accel_noise;
        let process = Matrix2::new(
            0.25 * dt.powi(4) * q,
            0.5 * dt.powi(3) * q,
            0.5 * dt.powi(3) * q,
            dt * dt * q,
        );
        self.state = Vector2::new(wrap_angle(self.state.x + self.state.y * dt), self.state.y);
        self.covariance = transition * self.covariance * transition.transpose() + process;
    }

    /// Corrects with a measured angle (any range) of standard deviation `angle_noise`.
    pub fn update(&mut self, measured: f64, angle_noise: f64) {
        let r = variance(angle_noise);
        // The wrapped innovation: 3.1 -> -3.1 is +0.08 rad, not -6.2.
        let residual = wrap_angle(measured - self.state.x);
        let innovation_variance = self.covariance[(0, 0)] + r;
        if innovation_variance.is_nan() || innovation_variance <= 0.0 {
            return;
        }
        let gain = Vector2::new(self.covariance[(0, 0)], self.covariance[(1, 0)]) / innovation_variance;
        self.state = Vector2::new(
            wrap_angle(self.state.x + gain.x * residual),
            self.state.y + gain.y * residual,
        );
        let keep = Matrix2::new(1.0 - gain.x, 0.0, -gain.y, 1.0);
        self.covariance = keep * self.covariance * keep.transpose() + gain * r * gain.transpose();
    }

    /// Squared Mahalanobis distance of a measured angle (wrapped innovation), 1 degree of
    /// freedom (6.63 is the 99% gate).
    pub fn mahalanobis_sq(&self, measured: f64, angle_noise: f64) -> f64 {
        let residual = wrap_angle(measured - self.state.x);
        residual * residual / (self.covariance[(0, 0)] + variance(angle_noise))
    }

    /// The angle `dt` seconds from now, wrapped (no mutation).
    pub fn predicted_angle(&self, dt: f64) -> f64 {
        wrap_angle(self.state.x + self.state.y * dt)
    }

    /// In (-pi, pi].
    pub fn angle(&self) -> f64 {
        self.state.x
    }

    pub fn angular_velocity(&self) -> f64 {
        self.state.y
    }

    /// Same as [`AngleFilter::angular_velocity`] (rad/s).
    pub fn rate(&self) -> f64 {
        self.state.y
    }

    pub fn covariance(&self) -> &Matrix2<f64> {
        &self.covariance
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::angle_diff;
    use crate::random::SplitMix64;
    use std::f64::consts::PI;

    const DT: f64 = 1.0 / 60.0;

    #[test]
    fn converges_on_a_noisy_constant_velocity_track() {
        let mut rng = SplitMix64(42);
        let noise = 0.003; // 3 mm, typical SSL vision
        let accel_noise = 0.5;
        let start = Vec2::new(-3.0, 1.0);
        let velocity = Vec2::new(1.5, -0.8);
        let mut filter = PositionFilter::new(start, noise);
        let mut worst_velocity_error = 0.0f64;
        let (mut filter_sq, mut raw_sq, mut converged) = (0.0, 0.0, 0);
        let (mut gate_sum, mut gate_count) = (0.0, 0);
        for frame in 1..=300 {
            let t = frame as f64 * DT;
            let truth = start + velocity * t;
            let measured = truth + Vec2::new(rng.normal(), rng.normal()) * noise;
            filter.predict(DT, accel_noise);
            if frame > 60 {
                gate_sum += filter.mahalanobis_sq(measured, noise);
                gate_count += 1;
            }
            filter.update(measured, noise);
            // After 2 s the estimate has converged.
            if frame > 120 {
                worst_velocity_error = worst_velocity_error.max((filter.velocity() - velocity).norm());
                filter_sq += (filter.position() - truth).norm_squared();
                raw_sq += (measured - truth).norm_squared();
                converged += 1;
            }
        }
        // Velocity within 5 cm/s on every frame after 2 s (about 3.5 cm/s worst here).
        assert!(worst_velocity_error < 0.05, "velocity error {worst_velocity_error}");
        // Filtering beats raw vision by a clear margin (about 0.45 of its RMS error here).
        let filter_rms = (filter_sq / converged as f64).sqrt();
        let raw_rms = (raw_sq / converged as f64).sqrt();
        assert!(filter_rms < 0.6 * raw_rms, "RMS {filter_rms} vs raw {raw_rms}");
        // The innovations are consistent with the covariance: chi-squared, 2 dof, mean 2.
        let mean = gate_sum / gate_count as f64;
        assert!((1.5..2.5).contains(&mean), "mean Mahalanobis^2 {mean}");
        // Covariance stays symmetric.
        let p = filter.covariance();
        assert!((p - p.transpose()).abs().max() < 1e-15);
    }

    #[test]
    fn prediction_does_not_mutate_and_gate_rejects_outliers() {
        let mut filter = PositionFilter::with_velocity(Vec2::new(1.0, 2.0), Vec2::new(2.0, 0.0), 0.002, 0.01);
        let before = filter;
        let ahead = filter.predicted_position(0.5);
        assert_eq!(filter, before);
        assert!((ahead - Vec2::new(2.0, 2.0)).norm() < 1e-12);
        filter.predict(DT, 1.0);
        let expected = Vec2::new(1.0 + 2.0 * DT, 2.0);
        assert!(filter.mahalanobis_sq(expected, 0.002) < 1e-12);
        assert!(filter.mahalanobis_sq(expected + Vec2::new(0.001, 0.0), 0.002) < 9.21);
        assert!(filter.mahalanobis_sq(expected + Vec2::new(0.5, 0.0), 0.002) > 1e3);
        // A non-positive or NaN dt is ignored.
        let snapshot = filter;
        filter.predict(-0.1, 1.0);
        filter.predict(f64::NAN, 1.0);
        assert_eq!(filter, snapshot);
        // A zero noise does not break the update.
        filter.update(expected, 0.0);
        assert!(filter.position().x.is_finite());
    }

    #[test]
    fn angle_filter_tracks_across_the_pi_boundary() {
        let mut rng = SplitMix64(7);
        let noise = 0.01;
        let omega = 3.0;
        let start = 2.5;
        let mut filter = AngleFilter::new(start, noise);
        let mut crossings = 0;
        let mut previous_truth = start;
        for frame in 1..=240 {
            let truth = wrap_angle(start + omega * frame as f64 * DT);
            if (truth - previous_truth).abs() > PI {
                crossings += 1;
            }
            previous_truth = truth;
            let measured = wrap_angle(truth + noise * rng.normal());
            filter.predict(DT, 2.0);
            filter.update(measured, noise);
            let angle = filter.angle();
            assert!(angle > -PI && angle <= PI);
            if frame > 30 {
                let error = angle_diff(angle, truth).abs();
                assert!(error < 0.02, "frame {frame}: error {error}");
                let omega_error = (filter.angular_velocity() - omega).abs();
                assert!(omega_error < 0.3, "frame {frame}: omega error {omega_error}");
            }
            if frame > 120 {
                assert!((filter.angular_velocity() - omega).abs() < 0.15);
            }
        }
        // 4 s at 3 rad/s goes around almost twice.
        assert!(crossings >= 1, "{crossings}");
    }

    #[test]
    fn angle_innovation_is_wrapped() {
        let mut filter = AngleFilter::new(3.1, 0.05);
        // -3.1 is 0.083 rad ahead of 3.1, not 6.2 rad behind.
        assert!(filter.mahalanobis_sq(-3.1, 0.05) < 2.0);
        filter.update(-3.1, 0.05);
        let moved = angle_diff(filter.angle(), 3.1);
        assert!(moved > 0.0 && moved < 0.084, "{moved}");
        assert!(filter.angular_velocity().abs() < 1e-9 || filter.angular_velocity() > 0.0);
        assert!((filter.predicted_angle(0.0) - filter.angle()).abs() < 1e-15);
        assert_eq!(filter.rate(), filter.angular_velocity());
    }
}
