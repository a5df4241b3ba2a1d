//! The rules' numbers the algorithms obey, named once (ssl-protocols.md "Field dimensions",
//! algorithms.md section 8). Field sizes are in [`crate::Field`], the robot in
//! [`crate::robot::ROBOT`]; what the stages add to these (margins) is theirs.

/// The ball's radius (m): 43 mm diameter.
pub const BALL_RADIUS: f64 = 0.0215;
/// No kick may be faster (m/s).
pub const MAX_KICK_SPEED: f64 = 6.5;
/// During STOP no robot moves faster (m/s).
pub const STOP_MAX_SPEED: f64 = 1.5;
/// During STOP every robot, and during the other team's set piece until its ball is in play
/// every robot of ours, keeps this far from the ball (m, hull to ball).
pub const STOP_BALL_DISTANCE: f64 = 0.5;
/// A set piece's ball is in play once it has moved this far from where it lay (m).
pub const BALL_MOVED_DISTANCE: f64 = 0.05;
