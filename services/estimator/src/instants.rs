//! Capture instants: which camera frames make one world, and the order they are fused in.
//!
//! - An instant holds one frame of every camera. A camera's frames follow each other instant
//!   by instant: its next frame belongs to the instant after the one of its previous frame (or
//!   later, by the frame periods between the two), so cameras skewed by any part of a period,
//!   and packets arriving in any order, still make one world per instant.
//! - An instant is closed, and its world published, when every camera waited for has
//!   reported, when a camera reports its next frame before, or `camera_wait_ms` after it was
//!   opened; then its frames are fused each at its own capture time, in time order.
//! - A frame of an instant that is closed already (late) is fused without a world of its own:
//!   the next world holds it. The last few closed instants keep the state before them and their
//!   frames, so that a late frame is fused in time order, and a frame found to be a truncated
//!   copy or the wrong one of two twins afterwards is replaced, by fusing them anew.

use domain::vision::CameraDetections;
use std::collections::VecDeque;

/// Closed instants kept for fusing anew: 4 frame periods.
const KEPT: usize = 4;
/// The clock offset rises by this much a frame (s) when no frame is faster, so that it follows
/// a vision clock that runs slower than ours.
const CLOCK_CREEP: f64 = 1e-5;

/// An instant waiting for its cameras.
#[derive(Debug, Clone)]
struct Open {
    index: u64,
    t_min: f64,
    /// Stack time (s) of its first frame.
    opened: f64,
    /// Cameras that reported (bit set), the frames of withdrawn ones excluded from `frames`.
    reported: u64,
    frames: Vec<CameraDetections>,
}

/// A closed instant: the state before it was fused, and its frames in the order fused.
#[derive(Debug, Clone)]
struct Closed<S> {
    index: u64,
    before: S,
    frames: Vec<CameraDetections>,
}

/// Where a camera's newest frame went: its instant and capture time.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Placed {
    index: u64,
    t: f64,
}

/// The state a frame was fused into.
pub(crate) enum Before<'a, S> {
    /// None yet: its instant is open, the current state.
    Open,
    /// The state before its closed instant.
    Closed(&'a S),
    /// Its instant is no longer kept: the frame cannot be taken out again.
    Gone,
}

/// What the caller does next.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Flush {
    /// An instant was closed (its earliest capture time, vision clock, s): publish the world
    /// now.
    pub publish: Option<f64>,
    /// An instant waits for more cameras: call `poll` at this stack time (s) at the latest.
    pub wait_until: Option<f64>,
}

/// The fused state, and how a frame is fused into it.
pub(crate) struct Fusion<'a, S, F: FnMut(&mut S, &CameraDetections)> {
    pub state: &'a mut S,
    pub fuse: F,
}

impl<S, F: FnMut(&mut S, &CameraDetections)> Fusion<'_, S, F> {
    fn fuse(&mut self, frame: &CameraDetections) {
        (self.fuse)(self.state, frame);
    }
}

/// The instants of the vision stream, over a fused state `S`.
#[derive(Debug, Clone)]
pub(crate) struct Instants<S> {
    period: f64,
    wait: f64,
    open: Option<Open>,
    closed: VecDeque<Closed<S>>,
    /// Index and earliest capture time of the newest closed instant.
    last: Option<(u64, f64)>,
    cameras: Vec<Option<Placed>>,
    /// Stack time minus capture time, the least seen over the frames of instants no longer
    /// kept (those cannot be replaced any more): maps capture times onto the stack clock.
    offset: Option<f64>,
    /// Instants closed since start, and frames that came after theirs was.
    pub count: u64,
    pub late: u64,
}

impl<S: Clone> Instants<S> {
    /// `period`: the cameras' frame period; `wait`: how long an instant waits for its cameras
    /// (s); `cameras`: how many camera ids there are.
    pub fn new(period: f64, wait: f64, cameras: u32) -> Instants<S> {
        Instants {
            period,
            wait,
            open: None,
            closed: VecDeque::with_capacity(KEPT + 1),
            last: None,
            cameras: vec![None; cameras as usize],
            offset: None,
            count: 0,
            late: 0,
        }
    }

    /// Adds a camera's next frame, pushed at stack time `now`; `waited` is the set of cameras
    /// instants wait for (bits by id).
    pub fn add<F>(&mut self, frame: CameraDetections, now: f64, waited: u64, fusion: &mut Fusion<S, F>) -> Flush
    where
        F: FnMut(&mut S, &CameraDetections),
    {
        let id = frame.camera_id as usize;
        let t = frame.t_capture;
        let half = 0.5 * self.period;
        let next_index = self.last.map_or(0, |(i, _)| i + 1);
        // The instant the camera's own sequence puts this frame in.
        let expected = self.cameras[id].map(|p| {
            p.index
                .saturating_add(((t - p.t) / self.period).round().max(1.0) as u64)
        });
        let mut publish = None;
        let index = match &self.open {
            Some(open) => {
                let (open_index, t_min) = (open.index, open.t_min);
                if open.reported & 1 << id != 0 {
                    // The camera's next frame: the open instant is over.
                    publish = self.close(fusion);
                    let index = expected.unwrap_or(0).max(open_index + 1);
                    self.open_with(index, frame, now);
                    index
                } else {
                    match (expected, self.last) {
                        (Some(e), _) if e >= open_index => self.join(frame),
                        (Some(e), _) => self.late(e, frame, fusion),
                        // A camera's first frame: by its time.
                        (None, Some((last, _))) if t < t_min - half => self.late(last, frame, fusion),
                        (None, _) => self.join(frame),
                    }
                }
            }
            None => match (expected, self.last) {
                (Some(e), _) if e < next_index => self.late(e, frame, fusion),
                (Some(e), _) => {
                    self.open_with(e, frame, now);
                    e
                }
                // A camera's first frame: of the newest closed instant if captured within a period
                // after its earliest frame (cameras may be skewed by up to a period).
                (None, Some((last, t_min))) if t - t_min < self.period => self.late(last, frame, fusion),
                (None, _) => {
                    self.open_with(next_index, frame, now);
                    next_index
                }
            },
        };
        self.cameras[id] = Some(Placed { index, t });
        if self.open.as_ref().is_some_and(|o| waited & !o.reported == 0) {
            publish = self.close(fusion).or(publish);
        }
        self.flush(publish)
    }

    /// Closes the open instant if its wait is over at stack time `now`, or every camera
    /// waited for (`waited`) has reported.
    pub fn poll<F>(&mut self, now: f64, waited: u64, fusion: &mut Fusion<S, F>) -> Flush
    where
        F: FnMut(&mut S, &CameraDetections),
    {
        let due = self
            .open
            .as_ref()
            .is_some_and(|o| now >= o.opened + self.wait || waited & !o.reported == 0);
        let publish = if due { self.close(fusion) } else { None };
        self.flush(publish)
    }

    /// Stack time minus capture time (s), once an instant is settled.
    pub fn offset(&self) -> Option<f64> {
        self.offset
    }

    /// Whether an instant waits for cameras.
    pub fn pending(&self) -> bool {
        self.open.is_some()
    }

    /// Replaces the camera's newest frame by `frame`, of the same instant.
    pub fn replace<F>(&mut self, frame: CameraDetections, fusion: &mut Fusion<S, F>)
    where
        F: FnMut(&mut S, &CameraDetections),
    {
        let id = frame.camera_id;
        self.edit(id, fusion, |frames| {
            if let Some(f) = frames.iter_mut().find(|f| f.camera_id == id) {
                *f = frame;
            }
        });
    }

    /// The state the camera's newest frame was fused into.
    pub fn before(&self, id: u32) -> Before<'_, S> {
        let Some(placed) = self.cameras.get(id as usize).copied().flatten() else {
            return Before::Gone;
        };
        if self.open.as_ref().is_some_and(|o| o.index == placed.index) {
            return Before::Open;
        }
        match self.closed.iter().find(|c| c.index == placed.index) {
            Some(closed) => Before::Closed(&closed.before),
            None => Before::Gone,
        }
    }

    fn flush(&self, publish: Option<f64>) -> Flush {
        Flush {
            publish,
            wait_until: self.open.as_ref().map(|o| o.opened + self.wait),
        }
    }

    fn open_with(&mut self, index: u64, frame: CameraDetections, now: f64) {
        self.open = Some(Open {
            index,
            t_min: frame.t_capture,
            opened: now,
            reported: 1 << frame.camera_id,
            frames: vec![frame],
        });
    }

    fn join(&mut self, frame: CameraDetections) -> u64 {
        let open = self.open.as_mut().expect("an open instant");
        open.t_min = open.t_min.min(frame.t_capture);
        open.reported |= 1 << frame.camera_id;
        open.frames.push(frame);
        open.index
    }

    /// Fuses the open instant's frames in time order; returns its earliest capture time.
    fn close<F>(&mut self, fusion: &mut Fusion<S, F>) -> Option<f64>
    where
        F: FnMut(&mut S, &CameraDetections),
    {
        let mut open = self.open.take()?;
        open.frames.sort_by(|a, b| a.t_capture.total_cmp(&b.t_capture));
        let before = fusion.state.clone();
        for f in &open.frames {
            fusion.fuse(f);
        }
        self.closed.push_back(Closed {
            index: open.index,
            before,
            frames: open.frames,
        });
        if self.closed.len() > KEPT {
            let settled = self.closed.pop_front().into_iter().flat_map(|c| c.frames);
            for delay in settled.map(|f| f.received - f.t_capture) {
                self.offset = Some(self.offset.map_or(delay, |o| (o + CLOCK_CREEP).min(delay)));
            }
        }
        self.last = Some((open.index, open.t_min));
        self.count += 1;
        Some(open.t_min)
    }

    /// A frame of closed instant `index`: fused in its time order if the instant is kept,
    /// else now (it is older than anything kept).
    fn late<F>(&mut self, index: u64, frame: CameraDetections, fusion: &mut Fusion<S, F>) -> u64
    where
        F: FnMut(&mut S, &CameraDetections),
    {
        self.late += 1;
        match self.closed.iter().position(|c| c.index == index) {
            Some(k) => {
                let frames = &mut self.closed[k].frames;
                let at = frames.partition_point(|f| f.t_capture <= frame.t_capture);
                frames.insert(at, frame);
                self.fuse_again(k, fusion);
            }
            None => {
                fusion.fuse(&frame);
                // Fused after the newest kept instant, and so again if that one is.
                if let Some(newest) = self.closed.back_mut() {
                    newest.frames.push(frame);
                }
            }
        }
        index
    }

    /// Changes the frames of the instant that holds the camera's newest frame.
    fn edit<F>(&mut self, id: u32, fusion: &mut Fusion<S, F>, change: impl FnOnce(&mut Vec<CameraDetections>))
    where
        F: FnMut(&mut S, &CameraDetections),
    {
        let Some(placed) = self.cameras.get(id as usize).copied().flatten() else {
            return;
        };
        if let Some(open) = self.open.as_mut().filter(|o| o.index == placed.index) {
            change(&mut open.frames);
            if let Some(t_min) = open.frames.iter().map(|f| f.t_capture).reduce(f64::min) {
                open.t_min = t_min;
            }
        } else if let Some(k) = self.closed.iter().position(|c| c.index == placed.index) {
            change(&mut self.closed[k].frames);
            self.fuse_again(k, fusion);
        }
    }

    /// Fuses the kept instants anew from the `k`-th on.
    fn fuse_again<F>(&mut self, k: usize, fusion: &mut Fusion<S, F>)
    where
        F: FnMut(&mut S, &CameraDetections),
    {
        *fusion.state = self.closed[k].before.clone();
        for closed in self.closed.iter_mut().skip(k) {
            closed.before = fusion.state.clone();
            for f in &closed.frames {
                fusion.fuse(f);
            }
        }
    }
}
