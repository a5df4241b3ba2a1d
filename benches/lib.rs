//! Benchmarks of the stack. `cargo bench -p benches` runs them all:
//! - `pipeline_latency`: the whole stack against the built-in simulator, end-to-end latency
//!   and radio timing, printed as a table;
//! - `algorithms`: criterion timings of CalcMotion2D and an estimator update.
