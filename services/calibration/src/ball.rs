//! The ball model from what the cameras saw: the ball's path through the camera frames, the
//! free runs in it (a kick from rest, then nothing touching the ball), and the two-phase model
//! fitted to each run's distance over time.
//!
//! A run's distance from where it lay is, with the switch from sliding to rolling at time `T`,
//! `s = c0 + c1 (t - T) + a_slide (t - T)^2 / 2` before `T` and the same with `a_roll` after it:
//! linear in (c0, c1, a_slide, a_roll) for a given `T`, so `T` is searched on a grid and the
//! rest solved by least squares. `c1` is the switch speed; the kick speed is the sliding
//! speed where the fitted distance is zero (the kick instant). The model is the median over
//! the runs.

use domain::ball::BallModel;
use domain::vision::CameraDetections;
use domain::Vec2;
use nalgebra::{Matrix4, Vector4};

/// A detection farther than this (m) from the path's last point, plus what the fastest ball
/// covers in the time between, is another ball (or a ghost).
const GATE_M: f64 = 0.05;
const FASTEST_BALL: f64 = 8.0;
/// Unseen this long (s), the path restarts only where a ball is seen twice.
const LOST_S: f64 = 0.1;
/// At rest: the detections of this long (s) within this (m) of their mean.
const REST_S: f64 = 0.25;
const REST_SPREAD_M: f64 = 0.01;
/// A run starts with the first detection this far (m) from where the ball lay, at most this
/// long (s) after it was last seen there (a ball hidden by its kicker reappears a little on).
const RUN_START_M: f64 = 0.03;
const RUN_START_WITHIN_S: f64 = 0.3;
/// The run's direction is taken from its first detection this far (m) from the rest.
const DIRECTION_FROM_M: f64 = 0.15;
/// A run ends at a gap longer than this (s) ...
const RUN_GAP_S: f64 = 0.15;
/// ... at a detection farther off its line than this plus this fraction of the distance (m:
/// a deflection; a ball curls a few per cent) ...
const OFF_LINE_M: f64 = 0.03;
const OFF_LINE_FRACTION: f64 = 0.03;
/// ... at a robot this close (m) once it is this far from where it lay (m; the kicker stands at
/// the rest) ...
const ROBOT_NEAR_M: f64 = 0.2;
const KICKER_ZONE_M: f64 = 0.3;
/// ... or where it goes back by more than this (m).
const BACK_M: f64 = 0.02;
/// Its tail at rest (within this of the last distance, m) is no part of it.
const TAIL_M: f64 = 0.005;
/// A run is fitted when it lasts this long (s) ...
const RUN_MIN_S: f64 = 0.5;
/// ... the switch searched from this long after its first detection to this long before its
/// last (s), on this grid (s), with at least this many detections on either side ...
const SWITCH_MARGIN_FIRST_S: f64 = 0.05;
const SWITCH_MARGIN_LAST_S: f64 = 0.1;
const SWITCH_STEP_S: f64 = 0.002;
const PHASE_MIN_SAMPLES: usize = 5;
/// ... and kept when the fit leaves at most this RMS (m: detection noise, not a chip or a
/// touch).
const FIT_RMS_MAX_M: f64 = 0.008;

/// A ball detection on the ball's path (vision coordinates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallSample {
    /// Capture time (s).
    pub t: f64,
    pub pos: Vec2,
    /// The distance to the nearest robot the same camera saw (m; infinite: none).
    pub robot_distance: f64,
}

/// A ball lying still and then kicked, up to its first touch, bounce or stop.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeRun {
    /// Where it lay.
    pub rest: Vec2,
    /// Its direction from there.
    pub direction: Vec2,
    /// (capture time, distance from the rest along the direction).
    pub samples: Vec<(f64, f64)>,
}

/// The two-phase model fitted to one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunFit {
    pub acc_slide: f64,
    pub acc_roll: f64,
    pub switch_speed: f64,
    pub kick_speed: f64,
    /// The fit's RMS residual (m).
    pub rms: f64,
}

/// The model over all runs, and how much the runs agree.
#[derive(Debug, Clone, PartialEq)]
pub struct BallCalibration {
    pub model: BallModel,
    /// Runs found, and fitted (a fit is left out when a phase is too short or it leaves more
    /// than detection noise).
    pub runs_found: usize,
    pub fits: Vec<RunFit>,
}

impl BallCalibration {
    /// The lines of the stack's configuration that make the estimator predict with the model.
    pub fn config_lines(&self) -> String {
        format!(
            "[estimator.ball_model]\nacc_slide = {:.3}\nacc_roll = {:.4}\nk_switch = {:.3}\n",
            self.model.acc_slide, self.model.acc_roll, self.model.k_switch
        )
    }
}

/// The ball model from the camera frames of a recording: `None` without a run to fit.
pub fn calibrate(frames: &[CameraDetections]) -> Option<BallCalibration> {
    let runs = free_runs(&ball_path(frames));
    let fits: Vec<RunFit> = runs.iter().filter_map(fit_run).collect();
    if fits.is_empty() {
        return None;
    }
    let model = BallModel {
        acc_slide: median(fits.iter().map(|f| f.acc_slide)),
        acc_roll: median(fits.iter().map(|f| f.acc_roll)),
        k_switch: median(fits.iter().map(|f| f.switch_speed / f.kick_speed)),
    };
    Some(BallCalibration {
        model,
        runs_found: runs.len(),
        fits,
    })
}

/// The ball's path: in capture-time order, the detection nearest to where the path was, when
/// a ball could have got there; after the ball was lost, where one is seen twice.
pub fn ball_path(frames: &[CameraDetections]) -> Vec<BallSample> {
    let mut order: Vec<&CameraDetections> = frames.iter().collect();
    order.sort_by(|a, b| a.t_capture.total_cmp(&b.t_capture));
    let mut path: Vec<BallSample> = Vec::new();
    let mut sighting: Option<(f64, Vec2)> = None;
    for frame in order {
        let t = frame.t_capture;
        let reach = |from: Vec2, since: f64, to: Vec2| (to - from).norm() <= GATE_M + FASTEST_BALL * (t - since);
        let last = path.last().copied();
        let lost = last.is_none_or(|l| t - l.t > LOST_S);
        let follows = |p: Vec2| match (lost, last, sighting) {
            (false, Some(l), _) => reach(l.pos, l.t, p),
            (true, _, Some((since, at))) => t > since && reach(at, since, p),
            _ => false,
        };
        let anchor = if lost {
            sighting.map(|s| s.1)
        } else {
            last.map(|l| l.pos)
        };
        let chosen = frame
            .balls
            .iter()
            .map(|b| b.pos)
            .filter(|&p| follows(p))
            .min_by(|a, b| {
                let d = |p: &Vec2| anchor.map_or(0.0, |x| (p - x).norm());
                d(a).total_cmp(&d(b))
            });
        match chosen {
            Some(pos) => {
                sighting = None;
                let robot_distance = frame
                    .blue
                    .iter()
                    .chain(&frame.yellow)
                    .map(|r| (r.pos - pos).norm())
                    .fold(f64::INFINITY, f64::min);
                path.push(BallSample { t, pos, robot_distance });
            }
            None if lost => {
                if let Some(first) = frame.balls.iter().max_by(|a, b| a.confidence.total_cmp(&b.confidence)) {
                    sighting = Some((t, first.pos));
                }
            }
            None => {}
        }
    }
    path
}

/// The free runs in the ball's path.
pub fn free_runs(path: &[BallSample]) -> Vec<FreeRun> {
    let mut runs = Vec::new();
    let mut i = 0;
    while i < path.len() {
        let Some((rest, last_at_rest)) = at_rest(path, i) else {
            i += 1;
            continue;
        };
        // The first detection away from the rest starts the run, if soon enough.
        let mut j = last_at_rest + 1;
        while j < path.len() && (path[j].pos - rest).norm() < RUN_START_M {
            j += 1;
        }
        if j >= path.len() {
            break;
        }
        if path[j].t - path[j - 1].t > RUN_START_WITHIN_S {
            i = j;
            continue;
        }
        let (run, end) = follow(path, rest, j);
        if let Some(run) = run {
            runs.push(run);
        }
        i = end.max(j);
    }
    runs
}

/// Whether the ball rests from detection `i` on: the mean position and the index of the last
/// detection at rest.
fn at_rest(path: &[BallSample], i: usize) -> Option<(Vec2, usize)> {
    let start = path[i];
    let mut end = i;
    let mut sum = Vec2::zeros();
    while end < path.len() && (path[end].pos - start.pos).norm() <= REST_SPREAD_M {
        sum += path[end].pos;
        end += 1;
    }
    let last = end - 1;
    (path[last].t - start.t >= REST_S).then(|| (sum / (end - i) as f64, last))
}

/// The run from `rest` starting at detection `first`, and the index after it.
fn follow(path: &[BallSample], rest: Vec2, first: usize) -> (Option<FreeRun>, usize) {
    let mut direction: Option<Vec2> = None;
    let mut samples: Vec<(f64, f64)> = Vec::new();
    let mut k = first;
    while k < path.len() {
        let sample = path[k];
        let offset = sample.pos - rest;
        if k > first && sample.t - path[k - 1].t > RUN_GAP_S {
            break;
        }
        let along = match direction {
            Some(u) => {
                let s = offset.dot(&u);
                let off_line = (offset - u * s).norm();
                let back = samples.last().is_some_and(|&(_, last)| s < last - BACK_M);
                let touched = sample.robot_distance < ROBOT_NEAR_M && offset.norm() > KICKER_ZONE_M;
                if off_line > OFF_LINE_M + OFF_LINE_FRACTION * s || back || touched {
                    break;
                }
                s
            }
            None => {
                if offset.norm() >= DIRECTION_FROM_M {
                    direction = Some(offset.normalize());
                }
                offset.norm()
            }
        };
        samples.push((sample.t, along));
        k += 1;
    }
    // Its tail at rest is no part of it.
    if let Some(&(_, last)) = samples.last() {
        while samples.len() > 1 && samples[samples.len() - 2].1 >= last - TAIL_M {
            samples.pop();
        }
    }
    let long_enough = samples.len() > 1 && samples[samples.len() - 1].0 - samples[0].0 >= RUN_MIN_S;
    let run = match direction {
        Some(direction) if long_enough => Some(FreeRun {
            rest,
            direction,
            samples,
        }),
        _ => None,
    };
    (run, k)
}

/// The two-phase model fitted to one run, if both phases show and the fit is good.
pub fn fit_run(run: &FreeRun) -> Option<RunFit> {
    let samples = &run.samples;
    let (t_first, t_last) = (samples.first()?.0, samples.last()?.0);
    let coarse = best_switch(
        samples,
        (t_first + SWITCH_MARGIN_FIRST_S, t_last - SWITCH_MARGIN_LAST_S),
        SWITCH_STEP_S,
    )?;
    // Finer around the best of the grid.
    let best = best_switch(
        samples,
        (coarse.1 - SWITCH_STEP_S, coarse.1 + SWITCH_STEP_S),
        SWITCH_STEP_S / 10.0,
    )
    .filter(|fine| fine.0 < coarse.0)
    .unwrap_or(coarse);
    let (sse, _, c) = best;
    let (c0, c1, acc_slide, acc_roll) = (c[0], c[1], c[2], c[3]);
    let rms = (sse / samples.len() as f64).sqrt();
    if !(acc_slide < acc_roll && acc_roll < 0.0 && c1 > 0.0 && c0 > 0.0) || rms > FIT_RMS_MAX_M {
        return None;
    }
    // The kick instant: where the sliding parabola is back at the rest (before the switch).
    let tau = (-c1 + (c1 * c1 - 2.0 * acc_slide * c0).sqrt()) / acc_slide;
    let kick_speed = c1 + acc_slide * tau;
    Some(RunFit {
        acc_slide,
        acc_roll,
        switch_speed: c1,
        kick_speed,
        rms,
    })
}

/// The switch time in `span` (on a grid of `step`, both phases with enough detections) whose
/// least squares leave the smallest sum of squares: (that sum, the switch, the coefficients).
fn best_switch(samples: &[(f64, f64)], span: (f64, f64), step: f64) -> Option<(f64, f64, Vector4<f64>)> {
    let mut best: Option<(f64, f64, Vector4<f64>)> = None;
    let mut switch = span.0;
    while switch <= span.1 {
        let before = samples.iter().filter(|s| s.0 < switch).count();
        if before >= PHASE_MIN_SAMPLES && samples.len() - before >= PHASE_MIN_SAMPLES {
            if let Some((sse, c)) = least_squares(samples, switch) {
                if best.is_none_or(|(b, _, _)| sse < b) {
                    best = Some((sse, switch, c));
                }
            }
        }
        switch += step;
    }
    best
}

/// Least squares of (c0, c1, a_slide, a_roll) with the switch at `switch`: the sum of squared
/// residuals and the coefficients.
fn least_squares(samples: &[(f64, f64)], switch: f64) -> Option<(f64, Vector4<f64>)> {
    let row = |t: f64| {
        let tau = t - switch;
        let half_square = 0.5 * tau * tau;
        if tau < 0.0 {
            Vector4::new(1.0, tau, half_square, 0.0)
        } else {
            Vector4::new(1.0, tau, 0.0, half_square)
        }
    };
    let mut normal = Matrix4::zeros();
    let mut rhs = Vector4::zeros();
    for &(t, s) in samples {
        let x = row(t);
        normal += x * x.transpose();
        rhs += x * s;
    }
    let c = normal.lu().solve(&rhs)?;
    let sse = samples.iter().map(|&(t, s)| (row(t).dot(&c) - s).powi(2)).sum();
    Some((sse, c))
}

fn median(values: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use domain::ball::BallPhase;
    use domain::vision::BallDetection;

    /// A camera frame at `t` with balls at `balls`.
    fn frame(t: f64, balls: &[Vec2]) -> CameraDetections {
        CameraDetections {
            t_capture: t,
            balls: balls
                .iter()
                .map(|&pos| BallDetection {
                    pos,
                    z: 0.0,
                    confidence: 0.9,
                })
                .collect(),
            ..CameraDetections::default()
        }
    }

    /// Frames of a ball resting at the origin for 0.5 s, then kicked along +x at `speed` by
    /// `model`, seen at 60 Hz with `noise` (a deterministic zig-zag, m), for `seconds`.
    fn kicked(model: &BallModel, speed: f64, noise: f64, seconds: f64) -> Vec<CameraDetections> {
        let t_kick = 0.5 + 0.004;
        (0..(seconds * 60.0) as usize)
            .map(|k| {
                let t = k as f64 / 60.0;
                let pos = if t < t_kick {
                    Vec2::zeros()
                } else {
                    let phase = BallPhase::Sliding { kick_speed: speed };
                    model.predict(Vec2::zeros(), Vec2::new(speed, 0.0), phase, t - t_kick).0
                };
                let wiggle = if k % 2 == 0 { noise } else { -noise };
                frame(t, &[pos + Vec2::new(wiggle, wiggle)])
            })
            .collect()
    }

    #[test]
    fn one_clean_kick_gives_back_its_model() {
        let truth = BallModel {
            acc_slide: -3.4,
            acc_roll: -0.22,
            k_switch: 0.7,
        };
        let calibration = calibrate(&kicked(&truth, 4.0, 0.0, 4.0)).expect("a run");
        assert_eq!((calibration.runs_found, calibration.fits.len()), (1, 1));
        let m = calibration.model;
        assert!((m.acc_slide / truth.acc_slide - 1.0).abs() < 0.01, "{m:?}");
        assert!((m.acc_roll / truth.acc_roll - 1.0).abs() < 0.01, "{m:?}");
        assert!((m.k_switch / truth.k_switch - 1.0).abs() < 0.01, "{m:?}");
        let fit = calibration.fits[0];
        assert!((fit.kick_speed - 4.0).abs() < 0.04, "{fit:?}");
        let lines = calibration.config_lines();
        assert!(lines.starts_with("[estimator.ball_model]\nacc_slide = -3.4"), "{lines}");
        assert_eq!(lines.lines().count(), 4);
    }

    #[test]
    fn a_ball_that_only_rolls_or_is_never_kicked_gives_nothing() {
        let still: Vec<CameraDetections> = (0..120).map(|k| frame(k as f64 / 60.0, &[Vec2::zeros()])).collect();
        assert!(calibrate(&still).is_none());
        // One phase only: a ball that switches to rolling at once.
        let rolling = BallModel {
            k_switch: 0.999,
            ..BallModel::default()
        };
        assert!(calibrate(&kicked(&rolling, 2.0, 0.0, 3.0)).is_none());
    }

    #[test]
    fn ghosts_do_not_take_the_path() {
        let mut frames = kicked(&BallModel::default(), 3.0, 0.001, 3.0);
        // A ghost in every tenth frame, 1.5 m to the side.
        for (k, f) in frames.iter_mut().enumerate().filter(|(k, _)| k % 10 == 0) {
            let ghost = Vec2::new(k as f64 * 0.01, 1.5);
            f.balls.insert(
                0,
                BallDetection {
                    pos: ghost,
                    z: 0.0,
                    confidence: 0.95,
                },
            );
        }
        let path = ball_path(&frames);
        assert!(path.iter().all(|s| s.pos.y.abs() < 0.01), "a ghost on the path");
        assert_eq!(calibrate(&frames).map(|c| c.fits.len()), Some(1));
    }

    #[test]
    fn a_run_ends_where_the_ball_is_deflected() {
        let mut frames = kicked(&BallModel::default(), 3.0, 0.0, 3.0);
        // From 1.5 s the ball goes off sideways.
        for f in frames.iter_mut().filter(|f| f.t_capture > 1.5) {
            let p = f.balls[0].pos;
            f.balls[0].pos = Vec2::new(p.x, (f.t_capture - 1.5) * 1.0);
        }
        let runs = free_runs(&ball_path(&frames));
        assert_eq!(runs.len(), 1);
        let last = runs[0].samples.last().unwrap().0;
        assert!((1.5..1.65).contains(&last), "{last}");
    }
}
