//! Filtered tracks of robots and the ball.

use domain::ball::{BallModel, BallPhase};
use domain::kalman::{AngleFilter, PositionFilter};
use domain::vision::{BallDetection, RobotDetection};
use domain::{BallState, RobotState, Vec2};
use stack_config::EstimatorConfig;

/// Orientation measurement noise (rad, one sigma) and angular process noise (rad/s^2).
const ANGLE_NOISE: f64 = 0.02;
const ANGULAR_ACCEL_NOISE: f64 = 20.0;
/// A ball not seen for this long is searched anew among all candidates.
const BALL_REACQUIRE_S: f64 = 0.1;

#[derive(Debug, Clone)]
struct RobotTrack {
    position: PositionFilter,
    angle: AngleFilter,
    /// Capture time of the filter state.
    t: f64,
    last_seen: f64,
    detections: u32,
}

/// One team's robots, by id.
#[derive(Debug, Clone, Default)]
pub struct RobotTracks {
    tracks: [Option<RobotTrack>; 16],
}

impl RobotTracks {
    /// Fuses all detections of one capture instant `t`; returns how many were rejected.
    pub fn update<'a>(
        &mut self,
        t: f64,
        detections: impl Iterator<Item = &'a RobotDetection>,
        cfg: &EstimatorConfig,
    ) -> u64 {
        let mut rejected = 0;
        for d in detections {
            let Some(slot) = self.tracks.get_mut(d.id as usize) else {
                continue;
            };
            match slot {
                Some(track) => {
                    if t > track.t {
                        track.position.predict(t - track.t, cfg.robot_accel_noise);
                        track.angle.predict(t - track.t, ANGULAR_ACCEL_NOISE);
                        track.t = t;
                    }
                    let lost = t - track.last_seen > cfg.drop_after_ms * 1e-3;
                    if lost {
                        *slot = Some(RobotTrack::new(d, t, cfg));
                    } else if (track.position.position() - d.pos).norm() > cfg.gate_m {
                        rejected += 1;
                    } else {
                        track.position.update(d.pos, cfg.position_noise_m);
                        if let Some(o) = d.orientation {
                            track.angle.update(o, ANGLE_NOISE);
                        }
                        track.last_seen = t;
                        track.detections = track.detections.saturating_add(1);
                    }
                }
                None => *slot = Some(RobotTrack::new(d, t, cfg)),
            }
        }
        rejected
    }

    /// Confirmed robots seen within `drop_after` (s), predicted to capture time `t`.
    pub fn states(&self, t: f64, drop_after: f64, confirm: u32) -> impl Iterator<Item = RobotState> + '_ {
        self.tracks.iter().enumerate().filter_map(move |(id, track)| {
            let track = track.as_ref()?;
            if track.detections < confirm || t - track.last_seen > drop_after {
                return None;
            }
            let dt = (t - track.t).max(0.0);
            Some(RobotState {
                id: id as u8,
                pos: track.position.predicted_position(dt),
                vel: track.position.velocity(),
                orientation: domain::geometry::wrap_angle(track.angle.angle() + track.angle.rate() * dt),
                angular_vel: track.angle.rate(),
            })
        })
    }
}

impl RobotTrack {
    fn new(d: &RobotDetection, t: f64, cfg: &EstimatorConfig) -> RobotTrack {
        RobotTrack {
            position: PositionFilter::new(d.pos, cfg.position_noise_m),
            angle: AngleFilter::new(d.orientation.unwrap_or(0.0), ANGLE_NOISE),
            t,
            last_seen: t,
            detections: 1,
        }
    }
}

/// The ball: one track, fed by the candidate nearest to its prediction.
#[derive(Debug, Clone, Default)]
pub struct BallTrack {
    filter: Option<PositionFilter>,
    t: f64,
    last_seen: f64,
    z: f64,
}

impl BallTrack {
    pub fn update<'a>(
        &mut self,
        t: f64,
        candidates: impl Iterator<Item = &'a BallDetection>,
        cfg: &EstimatorConfig,
    ) -> u64 {
        let candidates: Vec<&BallDetection> = candidates.collect();
        if candidates.is_empty() {
            return 0;
        }
        let reacquire = self.filter.is_none() || t - self.last_seen > BALL_REACQUIRE_S;
        if reacquire {
            let best = candidates
                .iter()
                .max_by(|a, b| a.confidence.total_cmp(&b.confidence))
                .expect("not empty");
            self.filter = Some(PositionFilter::new(best.pos, cfg.position_noise_m));
            self.t = t;
            self.last_seen = t;
            self.z = best.z;
            return 0;
        }
        let filter = self.filter.as_mut().expect("checked above");
        if t > self.t {
            filter.predict(t - self.t, cfg.ball_accel_noise);
            self.t = t;
        }
        let mut rejected = 0;
        let predicted = filter.position();
        for c in &candidates {
            if (c.pos - predicted).norm() <= cfg.gate_m {
                filter.update(c.pos, cfg.position_noise_m);
                self.last_seen = t;
                self.z = c.z;
            } else {
                rejected += 1;
            }
        }
        rejected
    }

    /// The ball predicted to capture time `t` with the two-phase model, if seen lately.
    pub fn state(&self, t: f64, drop_after: f64, model: &BallModel) -> Option<BallState> {
        let filter = self.filter.as_ref()?;
        if t - self.last_seen > drop_after {
            return None;
        }
        let dt = (t - self.t).max(0.0);
        let (pos, vel) = model.predict(filter.position(), filter.velocity(), BallPhase::Rolling, dt);
        Some(BallState { pos, vel, z: self.z })
    }
}

/// Vision coordinates to team-relative ones: a half-turn when our goal is at +x.
pub mod mirror {
    use super::*;

    pub fn point(p: Vec2, mirrored: bool) -> Vec2 {
        if mirrored {
            -p
        } else {
            p
        }
    }

    pub fn robot(r: RobotState, mirrored: bool) -> RobotState {
        if !mirrored {
            return r;
        }
        RobotState {
            pos: -r.pos,
            vel: -r.vel,
            orientation: domain::geometry::wrap_angle(r.orientation + std::f64::consts::PI),
            ..r
        }
    }

    pub fn ball(b: BallState, mirrored: bool) -> BallState {
        if mirrored {
            BallState {
                pos: -b.pos,
                vel: -b.vel,
                ..b
            }
        } else {
            b
        }
    }
}
