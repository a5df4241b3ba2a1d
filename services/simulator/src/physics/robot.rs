//! One omnidirectional robot: its body, and the on-board firmware between the radio and the
//! motors (command latency, watchdog, acceleration and speed limits, the velocity response,
//! wheel slip).

use domain::geometry::{rotate, wrap_angle};
use domain::random::SplitMix64;
use domain::{RobotSpec, Vec2, ROBOT};
use stack_config::TeamColor;
use std::collections::VecDeque;

/// The robots' shape and limits, shared by all robots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotParams {
    /// The shape, the stack's robot's unless a test says otherwise.
    pub body: RobotSpec,
    pub max_speed: f64,
    pub max_accel: f64,
    pub max_angular_speed: f64,
    pub max_angular_accel: f64,
    /// Commands act this many microseconds after they arrive.
    pub command_latency_us: u64,
    /// Without a command for this long the robot brakes (robot-side watchdog).
    pub watchdog_us: u64,
    pub max_kick_speed: f64,
    /// How far in front of the kicker plate a ball still gets kicked (m).
    pub kick_reach: f64,
    /// Time the kicker needs between two kicks.
    pub kicker_recharge_us: u64,
    /// A dribbler catches balls slower than this relative to the robot (m/s).
    pub dribbler_catch_speed: f64,
    /// Time constant of the first-order velocity response to a command (s; 0: at once).
    pub lag_s: f64,
    /// Above this acceleration the wheels slip (m/s^2; infinite: never).
    pub wheel_grip_accel: f64,
    /// A held ball is lost when keeping it would need more than this acceleration pulling it
    /// back or sideways (m/s^2; infinite: never).
    pub dribbler_grip_accel: f64,
}

/// After losing the ball, a dribbler cannot catch it again for this long: the ball bounces
/// off the spinning bar.
pub const DRIBBLER_REGRIP_US: u64 = 100_000;

/// One sigma of the direction error of a velocity change while the wheels slip (rad).
pub const WHEEL_SLIP_DIRECTION_SIGMA: f64 = 0.15;

/// What sets one robot apart from the others of its build (drawn per robot by the simulator).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotTraits {
    /// Its acceleration limit is `RobotParams::max_accel` times this.
    pub accel_factor: f64,
    /// Its command latency is `RobotParams::command_latency_us` plus this (us).
    pub latency_offset_us: i64,
}

impl Default for RobotTraits {
    fn default() -> Self {
        RobotTraits {
            accel_factor: 1.0,
            latency_offset_us: 0,
        }
    }
}

impl Default for RobotParams {
    fn default() -> Self {
        RobotParams {
            body: ROBOT,
            max_speed: 3.5,
            max_accel: 4.0,
            max_angular_speed: 15.0,
            max_angular_accel: 50.0,
            command_latency_us: 15_000,
            watchdog_us: 100_000,
            max_kick_speed: 6.5,
            kick_reach: 0.03,
            kicker_recharge_us: 200_000,
            dribbler_catch_speed: 2.0,
            lag_s: 0.0,
            wheel_grip_accel: f64::INFINITY,
            dribbler_grip_accel: f64::INFINITY,
        }
    }
}

/// The requested motion of a robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotionRequest {
    /// In the robot's frame: forward, left (m/s), counter-clockwise (rad/s).
    Local { forward: f64, left: f64, angular: f64 },
    /// In the field frame (m/s, rad/s).
    Global { vx: f64, vy: f64, angular: f64 },
}

impl Default for MotionRequest {
    fn default() -> Self {
        MotionRequest::Local {
            forward: 0.0,
            left: 0.0,
            angular: 0.0,
        }
    }
}

/// What a robot is told to do: move, and kick or dribble when the ball is there.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ActuatorCommand {
    pub motion: MotionRequest,
    /// Kick when the ball touches the kicker (m/s; 0 = kicker off).
    pub kick_speed: f64,
    /// Elevation of the kick (rad); 0 is a flat kick.
    pub kick_angle: f64,
    /// Dribbler speed (rpm); above 0 holds a ball touching the front.
    pub dribbler_rpm: f64,
}

impl ActuatorCommand {
    pub fn stop() -> ActuatorCommand {
        ActuatorCommand::default()
    }
}

/// A robot's true state and firmware state.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub team: TeamColor,
    pub id: u32,
    /// Absent robots are off the field: not simulated, not seen.
    pub present: bool,
    pub pos: Vec2,
    pub orientation: f64,
    pub vel: Vec2,
    pub angular_vel: f64,
    pub traits: RobotTraits,
    /// Commands received but not yet acting (latency), oldest first, with their due time.
    pending: VecDeque<(u64, ActuatorCommand)>,
    active: ActuatorCommand,
    last_command_us: Option<u64>,
    kicker_ready_us: u64,
    /// The dribbler lost the ball and cannot catch it before this time.
    dribbler_ready_us: u64,
}

impl Robot {
    pub fn new(team: TeamColor, id: u32, pos: Vec2, orientation: f64) -> Robot {
        Robot {
            team,
            id,
            present: true,
            pos,
            orientation,
            vel: Vec2::zeros(),
            angular_vel: 0.0,
            traits: RobotTraits::default(),
            pending: VecDeque::new(),
            active: ActuatorCommand::stop(),
            last_command_us: None,
            kicker_ready_us: 0,
            dribbler_ready_us: 0,
        }
    }

    /// A command arriving at `now_us`; it acts after the command latency.
    pub fn receive(&mut self, command: ActuatorCommand, now_us: u64, params: &RobotParams) {
        let latency = (params.command_latency_us as i64 + self.traits.latency_offset_us).max(0) as u64;
        self.pending.push_back((now_us + latency, command));
    }

    /// The command the firmware executes at `now_us`: the newest due one, or a stop if the
    /// watchdog expired.
    pub fn update_firmware(&mut self, now_us: u64, params: &RobotParams) {
        while let Some(&(due, command)) = self.pending.front() {
            if due > now_us {
                break;
            }
            self.pending.pop_front();
            self.active = command;
            self.last_command_us = Some(due);
        }
        let silent = match self.last_command_us {
            Some(last) => now_us.saturating_sub(last) > params.watchdog_us,
            None => true,
        };
        if silent {
            self.active = ActuatorCommand::stop();
        }
    }

    pub fn active_command(&self) -> &ActuatorCommand {
        &self.active
    }

    /// Forgets all commands (teleport, HALT of a scripted robot).
    pub fn clear_commands(&mut self) {
        self.pending.clear();
        self.active = ActuatorCommand::stop();
    }

    pub fn heading(&self) -> Vec2 {
        Vec2::new(self.orientation.cos(), self.orientation.sin())
    }

    /// A point given in the robot's frame, in field coordinates.
    pub fn to_field(&self, local: Vec2) -> Vec2 {
        self.pos + rotate(local, self.orientation)
    }

    /// A field point in the robot's frame.
    pub fn to_local(&self, point: Vec2) -> Vec2 {
        rotate(point - self.pos, -self.orientation)
    }

    /// Velocity of a body point given in field coordinates (translation plus rotation).
    pub fn velocity_at(&self, point: Vec2) -> Vec2 {
        let r = point - self.pos;
        self.vel + Vec2::new(-r.y, r.x) * self.angular_vel
    }

    pub fn kicker_ready(&self, now_us: u64) -> bool {
        now_us >= self.kicker_ready_us
    }

    pub fn kicker_fired(&mut self, now_us: u64, params: &RobotParams) {
        self.kicker_ready_us = now_us + params.kicker_recharge_us;
    }

    pub fn dribbler_ready(&self, now_us: u64) -> bool {
        now_us >= self.dribbler_ready_us
    }

    pub fn dribbler_lost_ball(&mut self, now_us: u64) {
        self.dribbler_ready_us = now_us + DRIBBLER_REGRIP_US;
    }

    /// Drives the motors for `dt`: velocity toward the commanded one, through the first-order
    /// response, within the robot's limits; above the grip, the wheels slip (`noise` draws
    /// where the change goes then).
    pub fn advance(&mut self, dt: f64, params: &RobotParams, noise: &mut SplitMix64) {
        let (mut target, mut target_angular) = match self.active.motion {
            MotionRequest::Local { forward, left, angular } => {
                (rotate(Vec2::new(forward, left), self.orientation), angular)
            }
            MotionRequest::Global { vx, vy, angular } => (Vec2::new(vx, vy), angular),
        };
        if !(target.x.is_finite() && target.y.is_finite()) {
            target = Vec2::zeros();
        }
        if !target_angular.is_finite() {
            target_angular = 0.0;
        }
        let speed = target.norm();
        if speed > params.max_speed {
            target *= params.max_speed / speed;
        }
        target_angular = target_angular.clamp(-params.max_angular_speed, params.max_angular_speed);

        let response = if params.lag_s > 0.0 {
            1.0 - (-dt / params.lag_s).exp()
        } else {
            1.0
        };
        let old_vel = self.vel;
        let change = (target - self.vel) * response;
        let max_change = params.max_accel * self.traits.accel_factor * dt;
        let change_norm = change.norm();
        let mut change = if change_norm > max_change {
            change * (max_change / change_norm)
        } else {
            change
        };
        let grip = params.wheel_grip_accel * dt;
        let applied = change.norm();
        if applied > grip {
            // Half of what the motors give beyond the grip is lost to the slipping wheels.
            let kept = grip + 0.5 * (applied - grip);
            change = rotate(change * (kept / applied), noise.normal() * WHEEL_SLIP_DIRECTION_SIGMA);
        }
        self.vel += change;
        // Constant acceleration over the step: the mean velocity moves the robot.
        self.pos += (old_vel + self.vel) * (dt / 2.0);

        let old_angular = self.angular_vel;
        let max_angular_change = params.max_angular_accel * dt;
        self.angular_vel +=
            ((target_angular - self.angular_vel) * response).clamp(-max_angular_change, max_angular_change);
        self.orientation = wrap_angle(self.orientation + (old_angular + self.angular_vel) * (dt / 2.0));
    }

    /// Places the robot, at rest unless velocities are given.
    pub fn teleport(&mut self, pos: Vec2, orientation: f64, vel: Vec2, angular_vel: f64) {
        self.pos = pos;
        self.orientation = wrap_angle(orientation);
        self.vel = vel;
        self.angular_vel = angular_vel;
    }
}

/// Converts wheel speeds (m/s at the wheel contact: front right, back right, back left, front
/// left) to a local velocity (least squares over the four wheels), for the usual SSL wheel
/// layout: front wheels at 60 degrees, back wheels at 135 degrees from the forward axis, 8 cm
/// from the centre.
pub fn local_velocity_from_wheels(wheels: [f64; 4]) -> MotionRequest {
    // Wheel axis angles, counter-clockwise from forward: front right, back right, back left,
    // front left. Each wheel drives perpendicular to its axis.
    const ANGLES_DEG: [f64; 4] = [-60.0, -135.0, 135.0, 60.0];
    const CENTRE_DISTANCE: f64 = 0.08;
    // Wheel speed = -sin(a) * forward + cos(a) * left + d * angular; stack the rows into A and
    // solve the normal equations (A^T A) x = A^T w.
    let rows: Vec<[f64; 3]> = ANGLES_DEG
        .iter()
        .map(|a| {
            let a = a.to_radians();
            [-a.sin(), a.cos(), CENTRE_DISTANCE]
        })
        .collect();
    let mut ata = [[0.0; 3]; 3];
    let mut atw = [0.0; 3];
    for (row, w) in rows.iter().zip(wheels) {
        for i in 0..3 {
            atw[i] += row[i] * w;
            for j in 0..3 {
                ata[i][j] += row[i] * row[j];
            }
        }
    }
    let [forward, left, angular] = solve3(ata, atw);
    MotionRequest::Local { forward, left, angular }
}

/// Cramer's rule for a 3x3 system; a singular system gives zeros (no motion).
fn solve3(m: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(m);
    if d.abs() < 1e-12 {
        return [0.0; 3];
    }
    let mut out = [0.0; 3];
    for (column, value) in out.iter_mut().enumerate() {
        let mut replaced = m;
        for row in 0..3 {
            replaced[row][column] = b[row];
        }
        *value = det(replaced) / d;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot() -> Robot {
        Robot::new(TeamColor::Blue, 0, Vec2::zeros(), 0.0)
    }

    #[test]
    fn commands_act_after_the_latency_and_stop_after_the_watchdog() {
        let params = RobotParams::default();
        let mut r = robot();
        let go = ActuatorCommand {
            kick_speed: 3.0,
            ..ActuatorCommand::default()
        };
        r.receive(go, 1_000, &params);
        let acts = 1_000 + params.command_latency_us;
        r.update_firmware(acts - 1, &params);
        assert_eq!(r.active_command().kick_speed, 0.0);
        r.update_firmware(acts, &params);
        assert_eq!(r.active_command().kick_speed, 3.0);
        r.update_firmware(acts + params.watchdog_us, &params);
        assert_eq!(r.active_command().kick_speed, 3.0);
        r.update_firmware(acts + 1 + params.watchdog_us, &params);
        assert_eq!(r.active_command().kick_speed, 0.0);
    }

    #[test]
    fn a_local_command_is_turned_by_the_orientation() {
        let params = RobotParams::default();
        let mut r = robot();
        r.orientation = std::f64::consts::FRAC_PI_2;
        let forward = MotionRequest::Local {
            forward: 1.0,
            left: 0.0,
            angular: 0.0,
        };
        for step in 0..1000 {
            r.receive(
                ActuatorCommand {
                    motion: forward,
                    ..ActuatorCommand::default()
                },
                step * 1000,
                &params,
            );
            r.update_firmware(step * 1000, &params);
            r.advance(0.001, &params, &mut SplitMix64::new(1));
        }
        assert!(r.vel.x.abs() < 1e-9 && (r.vel.y - 1.0).abs() < 1e-9, "{:?}", r.vel);
    }

    /// Drives `robot` toward `target` (field frame, m/s) for `seconds` in 1 ms steps.
    fn drive(robot: &mut Robot, target: Vec2, seconds: f64, params: &RobotParams) {
        let mut noise = SplitMix64::new(3);
        let command = ActuatorCommand {
            motion: MotionRequest::Global {
                vx: target.x,
                vy: target.y,
                angular: 0.0,
            },
            ..ActuatorCommand::default()
        };
        robot.active = command;
        robot.last_command_us = Some(0);
        for _ in 0..(seconds * 1000.0).round() as usize {
            robot.advance(0.001, params, &mut noise);
        }
    }

    #[test]
    fn the_velocity_follows_a_step_through_the_configured_lag() {
        // A small step, which the acceleration limit does not cut: 1 - 1/e of it after one
        // time constant with the lag, all of it within the step without.
        let step = Vec2::new(0.1, 0.0);
        let lagging = RobotParams {
            lag_s: 0.05,
            ..RobotParams::default()
        };
        let mut r = robot();
        drive(&mut r, step, 0.05, &lagging);
        assert!((r.vel.x / 0.1 - (1.0 - (-1.0f64).exp())).abs() < 0.01, "{:?}", r.vel);
        let mut r = robot();
        drive(&mut r, step, 0.05, &RobotParams::default());
        assert!((r.vel.x - 0.1).abs() < 1e-12, "{:?}", r.vel);
    }

    #[test]
    fn each_robot_accelerates_within_its_own_limit_and_slips_above_the_grip() {
        let params = RobotParams::default();
        // (acceleration factor, grip, the speed after 0.2 s, whether it stays on course)
        let cases = [
            (1.0, f64::INFINITY, 0.8, true),
            (0.7, f64::INFINITY, 0.56, true),
            (1.3, f64::INFINITY, 1.04, true),
            // 4 m/s^2 asked, 3 held: 3.5 m/s^2 achieved, in a wandering direction.
            (1.0, 3.0, 0.7, false),
        ];
        for (accel_factor, grip, speed, straight) in cases {
            let mut r = robot();
            r.traits.accel_factor = accel_factor;
            let params = RobotParams {
                wheel_grip_accel: grip,
                ..params
            };
            drive(&mut r, Vec2::new(3.0, 0.0), 0.2, &params);
            assert!(
                (r.vel.norm() - speed).abs() < 0.01,
                "{accel_factor} {grip}: {:?}",
                r.vel
            );
            assert_eq!(r.vel.y.abs() < 1e-12, straight, "{accel_factor} {grip}: {:?}", r.vel);
        }
    }

    #[test]
    fn a_robots_latency_offset_moves_when_its_commands_act() {
        let params = RobotParams::default();
        for offset in [-5_000, 0, 5_000] {
            let mut r = robot();
            r.traits.latency_offset_us = offset;
            let kick = ActuatorCommand {
                kick_speed: 3.0,
                ..ActuatorCommand::default()
            };
            r.receive(kick, 0, &params);
            let acts = (params.command_latency_us as i64 + offset) as u64;
            r.update_firmware(acts - 1, &params);
            assert_eq!(r.active_command().kick_speed, 0.0, "{offset}");
            r.update_firmware(acts, &params);
            assert_eq!(r.active_command().kick_speed, 3.0, "{offset}");
        }
    }

    #[test]
    fn wheel_speeds_of_a_pure_motion_are_inverted() {
        for (forward, left, angular) in [(1.0, 0.0, 0.0), (0.0, -0.5, 0.0), (0.3, 0.2, 2.0)] {
            let wheels = [-60.0f64, -135.0, 135.0, 60.0].map(|a: f64| {
                let a = a.to_radians();
                -a.sin() * forward + a.cos() * left + 0.08 * angular
            });
            let MotionRequest::Local {
                forward: f,
                left: l,
                angular: w,
            } = local_velocity_from_wheels(wheels)
            else {
                panic!("local expected");
            };
            assert!((f - forward).abs() < 1e-9 && (l - left).abs() < 1e-9 && (w - angular).abs() < 1e-9);
        }
    }
}
