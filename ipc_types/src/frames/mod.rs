//! Fixed-layout frames. Every frame begins with a [`FrameHeader`].

/// Pins a frame type's layout: its size and the offset of every one of its fields (the list
/// must name them all: the destructuring below has no `..`). A field reordered, resized or
/// added fails to compile here, which is when the frame's version is bumped.
macro_rules! pin_layout {
    ($t:ident, size $size:expr, { $($field:ident: $offset:expr),+ $(,)? }) => {
        const _: () = {
            assert!(core::mem::size_of::<$t>() == $size);
            $(assert!(core::mem::offset_of!($t, $field) == $offset);)+
            #[allow(dead_code)]
            fn every_field_is_pinned(frame: &$t) {
                let $t { $($field: _),+ } = frame;
            }
        };
    };
}

mod camera;
mod command;
mod debug;
mod game_state;
mod geometry;
mod plan;
mod status;
mod world;

pub use camera::{BallDetectionFrame, CameraFrame, RobotDetectionFrame};
pub use command::{CommandFrame, FeedbackFrame, RobotCommandFrame, RobotFeedbackFrame};
pub use debug::{
    GuardFrame, PassFrame, PassSampleFrame, RoleFrame, ShotFrame, StrategyDebugFrame, TacticFrame, ThreatFrame,
    MAX_GUARDS, MAX_PASS_SAMPLES,
};
pub use game_state::GameStateFrame;
pub use geometry::{FieldFrame, GeometryFrame};
pub use plan::{PlanFrame, RobotPlanFrame};
pub use status::{LatencyHistogram, RadioCounters, StageState, StatusFrame, LATENCY_BUCKETS};
pub use world::{BallFrame, BallModelFrame, RobotFrame, TeamGameFrame, WorldFrame, WorldIdentity};

use iceoryx2::prelude::ZeroCopySend;

/// Identity and timing of a frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, ZeroCopySend)]
#[repr(C)]
pub struct FrameHeader {
    /// Counts the publisher's frames from 1; restarts at 1 when the stage restarts.
    pub seq: u64,
    /// Monotonic time (ns, CLOCK_MONOTONIC) at which the vision packet this frame descends from
    /// was received: the start of the end-to-end latency.
    pub origin_ns: u64,
    /// Monotonic time (ns) at which this frame was published.
    pub publish_ns: u64,
}

pin_layout!(FrameHeader, size 24, { seq: 0, origin_ns: 8, publish_ns: 16 });

/// A frame read from another process in domain terms, without the robots and balls that
/// carried a non-finite number (a corrupt frame: no plausible robot at the centre instead):
/// `dropped` counts them, and the reading stage adds it to its status `rejected` counter.
#[derive(Debug, Clone, PartialEq)]
pub struct Checked<T> {
    pub value: T,
    pub dropped: u32,
}

/// Keeps the items whose numbers are all finite, counting the others.
pub(crate) fn keep_finite<U, const N: usize>(
    items: impl IntoIterator<Item = U>,
    numbers: impl Fn(&U) -> [f64; N],
) -> Checked<Vec<U>> {
    let mut dropped = 0;
    let value = items
        .into_iter()
        .filter(|item| {
            let finite = numbers(item).iter().all(|v| v.is_finite());
            dropped += u32::from(!finite);
            finite
        })
        .collect();
    Checked { value, dropped }
}

/// The processes of a stack, as numbered in status frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum StageId {
    Vision = 0,
    Estimator = 1,
    Strategy = 2,
    Motion = 3,
    Radio = 4,
}

impl StageId {
    pub const ALL: [StageId; 5] = [
        StageId::Vision,
        StageId::Estimator,
        StageId::Strategy,
        StageId::Motion,
        StageId::Radio,
    ];

    pub fn name(self) -> &'static str {
        match self {
            StageId::Vision => "vision",
            StageId::Estimator => "estimator",
            StageId::Strategy => "strategy",
            StageId::Motion => "motion",
            StageId::Radio => "radio",
        }
    }

    pub fn from_name(name: &str) -> Option<StageId> {
        StageId::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// Copies up to `N` items into a fixed array, returning the count written.
pub(crate) fn fill<T: Copy, U, const N: usize>(
    dst: &mut [T; N],
    src: impl IntoIterator<Item = U>,
    f: impl Fn(U) -> T,
) -> u32 {
    let mut n = 0;
    for (slot, item) in dst.iter_mut().zip(src) {
        *slot = f(item);
        n += 1;
    }
    n
}

/// Reads a count written by another process, never trusting it beyond the capacity.
pub(crate) fn valid<T, const N: usize>(items: &[T; N], count: u32) -> &[T] {
    &items[..(count as usize).min(N)]
}

pub(crate) fn flag(b: bool) -> u8 {
    b as u8
}

/// Replaces a non-finite number from another process by zero: NaN never reaches an algorithm.
pub(crate) fn finite(v: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        0.0
    }
}
