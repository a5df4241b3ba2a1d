//! The stack's one clock: CLOCK_MONOTONIC, shared by every process on the machine, so frame
//! timestamps taken in one stage can be compared in another.

/// Monotonic time in nanoseconds.
pub fn now_ns() -> u64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes into the timespec we own; CLOCK_MONOTONIC always exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// Monotonic time in seconds, the unit of the domain algorithms.
pub fn ns_to_s(ns: u64) -> f64 {
    ns as f64 * 1e-9
}

pub fn s_to_ns(s: f64) -> u64 {
    (s.max(0.0) * 1e9) as u64
}
