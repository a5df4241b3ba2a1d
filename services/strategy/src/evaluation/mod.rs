//! What the plays and tactics weigh their choices with, on domain types only (no frames, no
//! IPC, no clock): the open angle on a goal (`shot`), the value of a pass location (`pass`, seed
//! section 3.1), the pass-ahead schedule as a Simple Temporal Network (`stn`, seed 3.2) and the
//! tactic each opponent runs (`tactics`, seed 4.1) and the threats to our goal (`threats`, seed 5).

pub mod pass;
pub mod shot;
pub mod stn;
pub mod tactics;
pub mod threats;
