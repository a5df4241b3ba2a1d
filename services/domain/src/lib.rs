//! The pure domain of the stack: geometry, the field, the robot, the rules' numbers, the game
//! state, the world model and the algorithms on them (CalcMotion2D, the ball model, filters).
//! No I/O, no IPC, no clock: time is always passed in, in seconds.

pub mod ball;
pub mod calc_motion;
pub mod debug;
pub mod field;
pub mod firmware;
pub mod game;
pub mod geometry;
pub mod intercept;
pub mod intercept_truth;
pub mod kalman;
pub mod random;
pub mod robot;
pub mod rules;
pub mod vision;
pub mod world;

pub use field::Field;
pub use game::{BallInPlay, GameState, RefereeCommand, Situation};
pub use geometry::Vec2;
pub use robot::{RobotSpec, ROBOT};
pub use world::{BallState, Plan, RobotCommand, RobotPlan, RobotState, Skill, Team, World};
