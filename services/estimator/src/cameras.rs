//! Which camera frames can be real: every camera's clock, and what a new frame is to it.
//!
//! - A camera's clock is where its newest frame stands: its capture time and its reception on
//!   the stack clock. The camera's next frame is captured at least half a frame period later,
//!   and between the two the capture clock cannot lead the stack clock by more than the capture
//!   interval (frames of one camera are received in order), so by at most a frame period plus
//!   `clock_lead_ms` of jitter (a period because a simulator may run faster than real time),
//!   nor lag behind it by more than `clock_lag_ms` (a stall of the vision stage). Anything else
//!   (a capture time from the future or from the past, a camera id beyond the configured ones)
//!   cannot come from that camera and is rejected.
//! - A camera's frames are used once it has sent `confirm_frames` in a row on its clock (and
//!   again after a silence of `camera_timeout_ms`); then it also holds up capture instants. A
//!   new camera's clock must agree with the other cameras'. So a copy of a real frame now and
//!   then with another camera id is never used.
//! - A second frame of a camera's newest instant is a copy (nothing new: dropped), or holds
//!   the newest one and more (the newest was a truncated copy: it is replaced), or is its twin
//!   with something changed: then the estimator keeps the one closer to what the tracks
//!   predicted (a changed bit moves a detection, a changed time moves them all).
//! - Another clock is believed after `confirm_frames` frames in a row consistent with it while
//!   the camera's own clock heard nothing (the vision system restarted: its clock went back). A
//!   clock that also disagrees with the other cameras' needs all of them silent since (a
//!   restart of the whole vision system, which resets the tracks), so a second vision source on
//!   the network never takes over from ours, and one odd packet never resets anything.

use domain::vision::CameraDetections;

/// Clocks that may be on their way to replace a camera's, per camera: enough that a flood of
/// junk, each with its own clock, does not push out a real one before it is confirmed.
const CANDIDATES: usize = 8;
/// Frames confirm a clock only in a row: a gap of more than this many frame periods starts the
/// count again.
const GAP_PERIODS: f64 = 3.0;

/// The limits of what a camera's clock can do, from the configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Limits {
    /// The cameras' frame period (s).
    pub period: f64,
    /// Camera ids are below this.
    pub cameras: u32,
    /// Jitter allowed beyond a frame period when the capture clock leads (s).
    pub lead: f64,
    /// How far the capture clock may lag behind the stack clock between two frames (s).
    pub lag: f64,
    /// Frames in a row that confirm a clock.
    pub confirm: u32,
    /// A camera silent this long (s) is confirmed anew.
    pub timeout: f64,
}

/// Why a camera frame was not used.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum Rejected {
    #[error("camera {0} is beyond the configured cameras")]
    UnknownCamera(u32),
    #[error("camera {camera}: capture time {seconds} s before its newest frame")]
    Older { camera: u32, seconds: f64 },
    #[error("camera {camera}: capture clock {seconds} s ahead of the stack clock since its newest frame")]
    Ahead { camera: u32, seconds: f64 },
    #[error("camera {camera}: capture clock {seconds} s behind the stack clock since its newest frame")]
    Lagging { camera: u32, seconds: f64 },
    #[error("camera {0}: a capture clock that the other cameras do not share")]
    OtherClock(u32),
    #[error("camera {0}: a copy of a frame already used")]
    Duplicate(u32),
    #[error("camera {0}: a twin of a frame of the same instant, further from the tracks")]
    Conflict(u32),
    /// Not junk: a camera's first frames, before its clock is confirmed.
    #[error("camera {0}: clock not confirmed yet")]
    Unconfirmed(u32),
}

/// A capture clock: where its newest frame stands.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Clock {
    /// Capture time of the newest frame (vision clock, s).
    t: f64,
    /// Its reception (stack clock, s).
    received: f64,
    /// Frames in a row on this clock, and whether they once were `confirm` in a row (since
    /// the last silence).
    run: u32,
    confirmed: bool,
    /// Stack time (s) the clock's first frame was pushed at, and its newest.
    since: f64,
    heard: f64,
}

/// What a frame is to a clock.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Relation {
    /// The clock's next frame.
    Next,
    /// Within half a period of the newest frame: of the same instant.
    SameInstant,
    /// Captured before the newest frame (by this much, s).
    Older(f64),
    /// The capture clock led the stack clock by this much (s) since the newest frame.
    Ahead(f64),
    /// ... or lagged behind it.
    Lagging(f64),
    /// A camera's first frame, off the other cameras' clock.
    OtherClock,
}

impl Clock {
    fn start(frame: &CameraDetections, now: f64, limits: &Limits) -> Clock {
        Clock {
            t: frame.t_capture,
            received: frame.received,
            run: 1,
            confirmed: limits.confirm <= 1,
            since: now,
            heard: now,
        }
    }

    fn relation(&self, frame: &CameraDetections, limits: &Limits) -> Relation {
        let dt = frame.t_capture - self.t;
        let dr = frame.received - self.received;
        if dt.abs() < 0.5 * limits.period {
            Relation::SameInstant
        } else if dt < 0.0 {
            Relation::Older(-dt)
        } else if dt - dr > limits.period + limits.lead {
            Relation::Ahead(dt - dr)
        } else if dr - dt > limits.lag {
            Relation::Lagging(dr - dt)
        } else {
            Relation::Next
        }
    }

    /// Whether a frame of another camera fits this clock: captured no more than a period
    /// before its newest frame (cameras may be skewed by up to a period), and neither leading
    /// nor lagging more than a camera's own next frame could.
    fn agrees(&self, frame: &CameraDetections, limits: &Limits) -> bool {
        let dt = frame.t_capture - self.t;
        let lead = dt - (frame.received - self.received);
        dt >= -(limits.period + limits.lead) && lead <= limits.period + limits.lead && -lead <= limits.lag
    }

    fn take(&mut self, frame: &CameraDetections, now: f64, limits: &Limits) {
        if now - self.heard > limits.timeout {
            self.confirmed = false;
        }
        let gap = frame.t_capture - self.t > GAP_PERIODS * limits.period;
        self.run = if gap { 1 } else { self.run.saturating_add(1) };
        self.confirmed |= self.run >= limits.confirm;
        self.t = frame.t_capture;
        self.received = frame.received;
        self.heard = now;
    }
}

/// One camera: its clock, the clocks that might replace it, and its newest frame.
#[derive(Debug, Clone, Default)]
struct Camera {
    clock: Option<Clock>,
    candidates: Vec<Clock>,
    newest: Option<CameraDetections>,
}

/// What an admitted frame is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Admission {
    /// The camera's next frame.
    Next,
    /// The first frame of a new clock for every camera: the vision system restarted, and
    /// everything known about the old clock is gone.
    Restart,
    /// A frame of the camera's newest instant that holds the newest frame and more: it takes
    /// its place.
    Replaces,
    /// A frame of the camera's newest instant that differs from it: the one further from the
    /// tracks is to be dropped ([`Cameras::newest`] is the other).
    Twin,
}

/// Every camera's clock, and the newest frame of the confirmed cameras (the vision system's
/// clock).
#[derive(Debug, Clone)]
pub(crate) struct Cameras {
    limits: Limits,
    cameras: Vec<Camera>,
    vision: Option<Clock>,
}

/// `a`'s detections are all in `b` (same camera and capture time).
fn within(a: &CameraDetections, b: &CameraDetections) -> bool {
    a.camera_id == b.camera_id
        && a.t_capture == b.t_capture
        && a.balls.iter().all(|x| b.balls.contains(x))
        && a.blue.iter().all(|x| b.blue.contains(x))
        && a.yellow.iter().all(|x| b.yellow.contains(x))
}

impl Cameras {
    pub fn new(limits: Limits) -> Cameras {
        Cameras {
            limits,
            cameras: vec![Camera::default(); limits.cameras as usize],
            vision: None,
        }
    }

    /// Judges a frame pushed at stack time `now`. An admitted frame is the camera's newest
    /// (a withdrawing one only marks the newest as dropped).
    pub fn admit(&mut self, frame: &CameraDetections, now: f64) -> Result<Admission, Rejected> {
        let id = frame.camera_id;
        let limits = self.limits;
        let Some(camera) = self.cameras.get_mut(id as usize) else {
            return Err(Rejected::UnknownCamera(id));
        };
        let relation = match (&camera.clock, &self.vision) {
            (Some(clock), _) => clock.relation(frame, &limits),
            (None, Some(vision)) if !vision.agrees(frame, &limits) => Relation::OtherClock,
            (None, _) => Relation::Next,
        };
        let unconfirmed = |camera: &Camera| !camera.clock.is_some_and(|c| c.confirmed);
        let admission = match relation {
            Relation::Next => {
                match &mut camera.clock {
                    Some(clock) => clock.take(frame, now, &limits),
                    None => camera.clock = Some(Clock::start(frame, now, &limits)),
                }
                Admission::Next
            }
            Relation::SameInstant => match &camera.newest {
                None => return Err(Rejected::Conflict(id)),
                Some(newest) if within(frame, newest) => return Err(Rejected::Duplicate(id)),
                _ if unconfirmed(camera) => return Err(Rejected::Unconfirmed(id)),
                Some(newest) if within(newest, frame) => Admission::Replaces,
                // The caller judges, and replaces the newest if this one wins.
                Some(_) => return Ok(Admission::Twin),
            },
            Relation::Older(seconds) => self
                .candidate(frame, now)
                .ok_or(Rejected::Older { camera: id, seconds })?,
            Relation::Ahead(seconds) => self
                .candidate(frame, now)
                .ok_or(Rejected::Ahead { camera: id, seconds })?,
            Relation::Lagging(seconds) => self
                .candidate(frame, now)
                .ok_or(Rejected::Lagging { camera: id, seconds })?,
            Relation::OtherClock => self.candidate(frame, now).ok_or(Rejected::OtherClock(id))?,
        };
        let camera = &mut self.cameras[id as usize];
        camera.newest = Some(frame.clone());
        if unconfirmed(camera) {
            return Err(Rejected::Unconfirmed(id));
        }
        match &mut self.vision {
            Some(vision) => vision.take(frame, now, &limits),
            None => self.vision = Some(Clock::start(frame, now, &limits)),
        }
        Ok(admission)
    }

    /// Follows the clock a frame that does not fit its camera's clock may start or continue;
    /// returns the admission once that clock is believed.
    fn candidate(&mut self, frame: &CameraDetections, now: f64) -> Option<Admission> {
        let limits = self.limits;
        let camera = &mut self.cameras[frame.camera_id as usize];
        let fitting = camera
            .candidates
            .iter()
            .position(|c| c.relation(frame, &limits) == Relation::Next);
        let index = match fitting {
            Some(i) => {
                camera.candidates[i].take(frame, now, &limits);
                i
            }
            None if camera.candidates.len() < CANDIDATES => {
                camera.candidates.push(Clock::start(frame, now, &limits));
                camera.candidates.len() - 1
            }
            None => {
                // Out with the shortest run, the oldest of those.
                let weakest = (0..camera.candidates.len())
                    .min_by(|&a, &b| {
                        let (a, b) = (&camera.candidates[a], &camera.candidates[b]);
                        a.run.cmp(&b.run).then(a.heard.total_cmp(&b.heard))
                    })
                    .unwrap_or(0);
                camera.candidates[weakest] = Clock::start(frame, now, &limits);
                weakest
            }
        };
        let candidate = camera.candidates[index];
        let own_silent = camera.clock.is_none_or(|c| c.heard < candidate.since);
        if !candidate.confirmed || !own_silent {
            return None;
        }
        let shared = self.vision.as_ref().is_none_or(|v| v.agrees(frame, &limits));
        let everyone_silent = self.vision.as_ref().is_none_or(|v| v.heard < candidate.since);
        let admission = if shared {
            Admission::Next
        } else if everyone_silent {
            // Forget every camera: their clocks and frames belong to the old vision clock.
            self.cameras.iter_mut().for_each(|c| *c = Camera::default());
            self.vision = None;
            Admission::Restart
        } else {
            return None;
        };
        let camera = &mut self.cameras[frame.camera_id as usize];
        camera.clock = Some(candidate);
        camera.candidates.clear();
        Some(admission)
    }

    /// Camera `id`'s newest frame.
    pub fn newest(&self, id: u32) -> Option<&CameraDetections> {
        self.cameras.get(id as usize)?.newest.as_ref()
    }

    /// A twin won over the camera's newest frame: it is the newest now, and its clock's.
    pub fn replace_newest(&mut self, frame: &CameraDetections) {
        if let Some(camera) = self.cameras.get_mut(frame.camera_id as usize) {
            camera.newest = Some(frame.clone());
            if let Some(clock) = &mut camera.clock {
                (clock.t, clock.received) = (frame.t_capture, frame.received);
            }
        }
    }

    /// The cameras that hold up capture instants at stack time `now`, as a bit set: confirmed,
    /// and heard within the camera timeout.
    pub fn waited(&self, now: f64) -> u64 {
        self.cameras
            .iter()
            .enumerate()
            .filter(|(_, c)| {
                c.clock
                    .is_some_and(|c| c.confirmed && now - c.heard < self.limits.timeout)
            })
            .fold(0, |set, (id, _)| set | 1 << id)
    }
}
