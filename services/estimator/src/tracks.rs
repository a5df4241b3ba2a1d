//! Filtered tracks of robots, and the mirroring into team-relative coordinates.

use crate::commands::{CommandHistory, CommandModel, Kinematics};
use domain::kalman::{AngleFilter, PositionFilter};
use domain::vision::RobotDetection;
use domain::{BallState, RobotState, Vec2};
use stack_config::EstimatorConfig;

/// Orientation measurement noise (rad, one sigma) and angular process noise (rad/s^2).
const ANGLE_NOISE: f64 = 0.02;
const ANGULAR_ACCEL_NOISE: f64 = 20.0;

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
    /// Fuses one camera frame's detections, captured at `t`; returns how many were rejected.
    /// A camera that reports an id twice has mistaken a pattern: only the detection nearest
    /// the track is used. Detections older than a track's state are left out: the track has
    /// been fused past them (time order).
    pub fn update(&mut self, t: f64, detections: &[RobotDetection], cfg: &EstimatorConfig) -> u64 {
        let mut rejected = 0;
        let mut chosen: [Option<&RobotDetection>; 16] = [None; 16];
        for d in detections {
            let Some(slot) = chosen.get_mut(usize::from(d.id)) else {
                continue;
            };
            let track = self.tracks[usize::from(d.id)].as_ref();
            let distance = |d: &RobotDetection| {
                track.map_or(-d.confidence, |tr| {
                    (tr.position.predicted_position((t - tr.t).max(0.0)) - d.pos).norm()
                })
            };
            *slot = match *slot {
                Some(other) => {
                    rejected += 1;
                    Some(if distance(d) < distance(other) { d } else { other })
                }
                None => Some(d),
            };
        }
        for (slot, d) in self.tracks.iter_mut().zip(chosen) {
            let Some(d) = d else { continue };
            match slot {
                Some(track) if t < track.t => {}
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

    /// Confirmed robots seen within `drop_after` (s), predicted to capture time `t`: with
    /// their commands when given and available, else with their filtered velocities.
    pub fn states<'a>(
        &'a self,
        t: f64,
        drop_after: f64,
        confirm: u32,
        commands: Option<Commanded<'a>>,
    ) -> impl Iterator<Item = RobotState> + 'a {
        self.tracks.iter().enumerate().filter_map(move |(id, track)| {
            let track = track.as_ref()?;
            if track.detections < confirm || t - track.last_seen > drop_after {
                return None;
            }
            let id = id as u8;
            let dt = (t - track.t).max(0.0);
            let start = Kinematics {
                pos: track.position.position(),
                vel: track.position.velocity(),
                orientation: track.angle.angle(),
                angular_vel: track.angle.rate(),
            };
            let commanded = commands.and_then(|c| c.history.predict(id, start, (track.t, t), (c.offset, c.model)));
            let k = commanded.unwrap_or(Kinematics {
                pos: track.position.predicted_position(dt),
                orientation: domain::geometry::wrap_angle(start.orientation + start.angular_vel * dt),
                ..start
            });
            Some(RobotState {
                id,
                pos: k.pos,
                vel: k.vel,
                orientation: k.orientation,
                angular_vel: k.angular_vel,
            })
        })
    }

    /// Robot `id`'s position and orientation predicted to capture time `t`, if tracked.
    pub fn predicted(&self, id: u8, t: f64) -> Option<(Vec2, f64)> {
        let track = self.tracks.get(usize::from(id))?.as_ref()?;
        let dt = (t - track.t).max(0.0);
        let orientation = track.angle.angle() + track.angle.rate() * dt;
        Some((track.position.predicted_position(dt), orientation))
    }

    /// The filtered velocity of robot `id` (vision coordinates).
    pub fn velocity(&self, id: u8) -> Option<Vec2> {
        Some(self.tracks.get(usize::from(id))?.as_ref()?.position.velocity())
    }

    /// The filtered orientation of robot `id` (vision coordinates).
    pub fn orientation(&self, id: u8) -> Option<f64> {
        Some(self.tracks.get(usize::from(id))?.as_ref()?.angle.angle())
    }

    /// The robot nearest to `p` within `within` (m), by id.
    pub fn nearest(&self, p: Vec2, within: f64) -> Option<(u8, f64)> {
        self.tracks
            .iter()
            .enumerate()
            .filter_map(|(id, track)| Some((id as u8, (track.as_ref()?.position.position() - p).norm())))
            .filter(|&(_, d)| d <= within)
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}

/// What predicting with commands needs: our robots' commands, how they act, and the clock
/// offset (stack time = capture time + offset).
#[derive(Debug, Clone, Copy)]
pub struct Commanded<'a> {
    pub history: &'a CommandHistory,
    pub model: &'a CommandModel,
    pub offset: f64,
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
