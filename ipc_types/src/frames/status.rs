use super::FrameHeader;
use iceoryx2::prelude::ZeroCopySend;

/// Number of buckets of a [`LatencyHistogram`]: eight per octave from 1 µs to about 65 ms.
pub const LATENCY_BUCKETS: usize = 128;
const BUCKETS_PER_OCTAVE: f64 = 8.0;

/// A log-scale latency histogram that can be merged across restarts and read for percentiles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ZeroCopySend)]
#[repr(C)]
pub struct LatencyHistogram {
    pub counts: [u32; LATENCY_BUCKETS],
    pub max_ns: u64,
    pub total: u64,
}

impl Default for LatencyHistogram {
    fn default() -> Self {
        LatencyHistogram {
            counts: [0; LATENCY_BUCKETS],
            max_ns: 0,
            total: 0,
        }
    }
}

impl LatencyHistogram {
    fn bucket(ns: u64) -> usize {
        let us = (ns as f64 / 1000.0).max(1.0);
        ((us.log2() * BUCKETS_PER_OCTAVE) as usize).min(LATENCY_BUCKETS - 1)
    }

    /// Upper edge of a bucket in nanoseconds.
    fn bucket_upper_ns(i: usize) -> u64 {
        (2f64.powf((i + 1) as f64 / BUCKETS_PER_OCTAVE) * 1000.0) as u64
    }

    pub fn record(&mut self, ns: u64) {
        let i = Self::bucket(ns);
        self.counts[i] = self.counts[i].saturating_add(1);
        self.max_ns = self.max_ns.max(ns);
        self.total += 1;
    }

    pub fn merge(&mut self, other: &LatencyHistogram) {
        for (a, b) in self.counts.iter_mut().zip(other.counts.iter()) {
            *a = a.saturating_add(*b);
        }
        self.max_ns = self.max_ns.max(other.max_ns);
        self.total += other.total;
    }

    /// The `q`-quantile (0..=1) in nanoseconds, as the upper edge of its bucket (at most 9%
    /// above the true value), never above the observed maximum. None when empty.
    pub fn quantile_ns(&self, q: f64) -> Option<u64> {
        let total: u64 = self.counts.iter().map(|&c| c as u64).sum();
        if total == 0 {
            return None;
        }
        let rank = ((q.clamp(0.0, 1.0) * total as f64).ceil() as u64).max(1);
        let mut seen = 0;
        for (i, &c) in self.counts.iter().enumerate() {
            seen += c as u64;
            if seen >= rank {
                return Some(Self::bucket_upper_ns(i).min(self.max_ns));
            }
        }
        Some(self.max_ns)
    }
}

/// Radio's output counters, cumulative since that radio process started.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, ZeroCopySend)]
#[repr(C)]
pub struct RadioCounters {
    /// Packets sent to the robots (new, repeated and stop).
    pub ticks: u64,
    /// Sends of a new command frame.
    pub fresh: u64,
    /// Sends that repeated the newest command because no new one came in time.
    pub repeats: u64,
    /// Sends of stop commands because the newest command was too old (or there was none).
    pub stops: u64,
    /// Sends of a non-stop command older than the command timeout: must stay 0.
    pub stale_sent: u64,
    /// Longest time between two consecutive sends.
    pub max_gap_ns: u64,
    /// Monotonic time since which radio has been sending stops (0: it is not).
    pub stopping_since_ns: u64,
    /// Monotonic time of the last send.
    pub last_send_ns: u64,
    /// Vision packet received -> radio packet sent, for new command frames.
    pub latency: LatencyHistogram,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum StageState {
    Starting = 0,
    /// Inputs arrive and outputs are published.
    Running = 1,
    /// An input has missed its deadline; the stage runs on its fallback.
    Degraded = 2,
    Stopping = 3,
}

impl StageState {
    pub fn from_code(code: u32) -> StageState {
        match code {
            0 => StageState::Starting,
            1 => StageState::Running,
            2 => StageState::Degraded,
            _ => StageState::Stopping,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            StageState::Starting => "starting",
            StageState::Running => "running",
            StageState::Degraded => "degraded",
            StageState::Stopping => "stopping",
        }
    }
}

/// A stage's heartbeat (stage -> supervisor), published a few times a second.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ZeroCopySend)]
#[repr(C)]
#[type_name("ssl.StatusFrame.v1")]
pub struct StatusFrame {
    pub header: FrameHeader,
    pub pid: u32,
    /// [`StageState`] code.
    pub state: u32,
    /// Monotonic time the stage process started (ns).
    pub started_ns: u64,
    /// Output frames published since start.
    pub frames: u64,
    /// Inputs that missed their deadline since start.
    pub missed_deadlines: u64,
    /// Malformed or rejected inputs since start (bad packets, NaN).
    pub rejected: u64,
    /// Latest origin-to-publish latency of this stage's output (ns).
    pub last_latency_ns: u64,
    pub radio: RadioCounters,
}

// The layout is the type name's promise: a reordered or resized field must bump the version.
const _: () = {
    use core::mem::{offset_of, size_of};
    assert!(size_of::<LatencyHistogram>() == 4 * LATENCY_BUCKETS + 16);
    assert!(offset_of!(LatencyHistogram, counts) == 0);
    assert!(offset_of!(LatencyHistogram, max_ns) == 4 * LATENCY_BUCKETS);
    assert!(offset_of!(LatencyHistogram, total) == 4 * LATENCY_BUCKETS + 8);

    assert!(size_of::<RadioCounters>() == 64 + 4 * LATENCY_BUCKETS + 16);
    assert!(offset_of!(RadioCounters, ticks) == 0);
    assert!(offset_of!(RadioCounters, fresh) == 8);
    assert!(offset_of!(RadioCounters, repeats) == 16);
    assert!(offset_of!(RadioCounters, stops) == 24);
    assert!(offset_of!(RadioCounters, stale_sent) == 32);
    assert!(offset_of!(RadioCounters, max_gap_ns) == 40);
    assert!(offset_of!(RadioCounters, stopping_since_ns) == 48);
    assert!(offset_of!(RadioCounters, last_send_ns) == 56);
    assert!(offset_of!(RadioCounters, latency) == 64);

    assert!(size_of::<StatusFrame>() == 24 + 48 + 64 + 4 * LATENCY_BUCKETS + 16);
    assert!(offset_of!(StatusFrame, header) == 0);
    assert!(offset_of!(StatusFrame, pid) == 24);
    assert!(offset_of!(StatusFrame, state) == 28);
    assert!(offset_of!(StatusFrame, started_ns) == 32);
    assert!(offset_of!(StatusFrame, frames) == 40);
    assert!(offset_of!(StatusFrame, missed_deadlines) == 48);
    assert!(offset_of!(StatusFrame, rejected) == 56);
    assert!(offset_of!(StatusFrame, last_latency_ns) == 64);
    assert!(offset_of!(StatusFrame, radio) == 72);
};

impl Default for StatusFrame {
    fn default() -> Self {
        StatusFrame {
            header: FrameHeader::default(),
            pid: 0,
            state: StageState::Starting as u32,
            started_ns: 0,
            frames: 0,
            missed_deadlines: 0,
            rejected: 0,
            last_latency_ns: 0,
            radio: RadioCounters::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_are_within_a_bucket_of_the_truth() {
        let mut h = LatencyHistogram::default();
        for us in 1..=1000u64 {
            h.record(us * 1000);
        }
        let p50 = h.quantile_ns(0.5).unwrap() as f64;
        assert!((500_000.0..=500_000.0 * 1.1).contains(&p50), "{p50}");
        assert_eq!(h.quantile_ns(1.0), Some(1_000_000));
        assert_eq!(LatencyHistogram::default().quantile_ns(0.5), None);
        let mut merged = LatencyHistogram::default();
        merged.merge(&h);
        merged.merge(&h);
        assert_eq!(merged.total, 2000);
        assert_eq!(merged.quantile_ns(0.5), h.quantile_ns(0.5));
    }
}
