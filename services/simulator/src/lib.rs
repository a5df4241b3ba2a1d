pub mod cameras;
pub mod field;
pub mod opponent;
pub mod physics;
pub mod referee;
