//! Rigid-body physics at a fixed step: robots, the ball, kicker and dribbler, and every contact
//! (robot-robot, ball-robot, walls, goals). Deterministic: fixed iteration order, and the
//! noise of the realism knobs (kicks, curl, slip) drawn from a seed.

pub mod ball;
pub mod contact;
pub mod robot;

pub use ball::{Ball, BallMotion, BallParams};
pub use robot::{ActuatorCommand, MotionRequest, Robot, RobotParams, RobotTraits};

use contact::{bounce, hull_contact, segment_contact};
use domain::geometry::rotate;
use domain::random::SplitMix64;
use domain::{Field, Vec2};
use stack_config::TeamColor;

/// The physics step. 1 ms keeps a 6.5 m/s ball moving 6.5 mm a step, far less than the ball's
/// radius, so no contact is ever stepped over.
pub const STEP_US: u64 = 1_000;
const STEP_S: f64 = STEP_US as f64 * 1e-6;

/// Everything the physics needs to know besides the state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicsParams {
    pub ball: BallParams,
    pub robot: RobotParams,
    /// Fraction of the normal speed a ball keeps off the boundary walls.
    pub wall_restitution: f64,
    /// ... off the goal walls, whose insides are covered with energy-absorbing material (rules).
    pub goal_restitution: f64,
    /// ... off the round robot hull, off the (damped) front plate, and off the middle of the
    /// front where the dribbler bar and the kicker are (`KICKER_HALF_WIDTH`).
    pub hull_restitution: f64,
    pub front_restitution: f64,
    pub kicker_restitution: f64,
    /// Another robot touching a held ball knocks it out of the dribbler.
    pub held_ball_contested: bool,
    /// One sigma of a kick's relative speed error, and of its direction error (rad).
    pub kick_speed_noise: f64,
    pub kick_direction_noise: f64,
}

impl Default for PhysicsParams {
    fn default() -> Self {
        PhysicsParams {
            ball: BallParams::default(),
            robot: RobotParams::default(),
            wall_restitution: 0.6,
            goal_restitution: 0.05,
            hull_restitution: 0.5,
            front_restitution: 0.2,
            kicker_restitution: 0.2,
            held_ball_contested: false,
            kick_speed_noise: 0.0,
            kick_direction_noise: 0.0,
        }
    }
}

/// How a robot touched the ball.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TouchKind {
    Kick,
    Chip,
    Dribble,
    Bounce,
}

/// A robot touched the ball during a step (the referee's "last toucher").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BallTouch {
    pub team: TeamColor,
    pub id: u32,
    pub kind: TouchKind,
}

/// Half the width of the opening in the front where the dribbler bar and the kicker meet the
/// ball (m).
pub const KICKER_HALF_WIDTH: f64 = 0.025;

/// A robot whose surface moves into a held ball faster than this (m/s) knocks it loose.
const KNOCK_SPEED: f64 = 0.1;

/// The simulated world.
#[derive(Debug, Clone)]
pub struct Physics {
    pub field: Field,
    pub params: PhysicsParams,
    pub ball: Ball,
    /// Blue robots by id, then yellow robots by id.
    pub robots: Vec<Robot>,
    time_us: u64,
    /// Draws the kicks' errors, the curl and the slip.
    noise: SplitMix64,
}

impl Physics {
    pub fn new(field: Field, params: PhysicsParams, robots: Vec<Robot>) -> Physics {
        Physics {
            field,
            params,
            ball: Ball::at_rest(Vec2::zeros()),
            robots,
            time_us: 0,
            noise: SplitMix64::new(0),
        }
    }

    /// The same world with its noise drawn from `seed`.
    pub fn seeded(self, seed: u64) -> Physics {
        Physics {
            noise: SplitMix64::new(seed),
            ..self
        }
    }

    /// Simulation time (microseconds since start).
    pub fn time_us(&self) -> u64 {
        self.time_us
    }

    pub fn robot(&self, team: TeamColor, id: u32) -> Option<&Robot> {
        self.robots.iter().find(|r| r.team == team && r.id == id)
    }

    pub fn robot_mut(&mut self, team: TeamColor, id: u32) -> Option<&mut Robot> {
        self.robots.iter_mut().find(|r| r.team == team && r.id == id)
    }

    /// A command from the radio (or the scripted opponent) arriving now.
    pub fn command_robot(&mut self, team: TeamColor, id: u32, command: ActuatorCommand) -> bool {
        let now = self.time_us;
        let params = self.params.robot;
        match self.robot_mut(team, id) {
            Some(robot) => {
                robot.receive(command, now, &params);
                true
            }
            None => false,
        }
    }

    /// Whether the ball touches the robot's dribbler (what `dribbler_ball_contact` reports).
    pub fn dribbler_contact(&self, team: TeamColor, id: u32) -> bool {
        let Some(robot) = self.robot(team, id) else {
            return false;
        };
        if self.ball.held_by() == Some((team, id)) {
            return true;
        }
        robot.present && self.in_front_zone(robot, 0.005)
    }

    /// Advances the world by one step and returns the ball touches of that step.
    pub fn step(&mut self) -> Vec<BallTouch> {
        let start = self.time_us;
        let params = self.params;
        for robot in self.robots.iter_mut().filter(|r| r.present) {
            robot.update_firmware(start, &params.robot);
            robot.advance(STEP_S, &params.robot, &mut self.noise);
        }
        self.separate_robots();
        self.keep_robots_inside_walls();
        self.time_us = start + STEP_US;

        let mut touches = Vec::new();
        if self.ball.held_by().is_some() {
            self.carry_held_ball(&mut touches, Carry::Held);
        } else {
            self.ball.advance(STEP_S, &params.ball);
            self.bounce_ball_off_walls();
            self.ball_robot_contacts(&mut touches);
        }
        touches
    }

    /// Ball in the zone in front of the robot's flat front, up to `reach` beyond touching.
    fn in_front_zone(&self, robot: &Robot, reach: f64) -> bool {
        let p = robot.to_local(self.ball.pos);
        let touching = robot_front_touch_distance(&self.params);
        self.ball.z < self.params.ball.radius
            && p.x >= self.params.robot.body.front_distance
            && p.x <= touching + reach
            && p.y.abs() <= self.params.robot.body.front_half_width()
    }

    fn separate_robots(&mut self) {
        let diameter = 2.0 * self.params.robot.body.radius;
        for i in 0..self.robots.len() {
            for j in i + 1..self.robots.len() {
                let (left, right) = self.robots.split_at_mut(j);
                let (a, b) = (&mut left[i], &mut right[0]);
                if !a.present || !b.present {
                    continue;
                }
                let offset = a.pos - b.pos;
                let distance = offset.norm();
                if distance >= diameter {
                    continue;
                }
                let normal = if distance > 1e-9 {
                    offset / distance
                } else {
                    Vec2::new(1.0, 0.0)
                };
                let push = (diameter - distance) / 2.0;
                a.pos += normal * push;
                b.pos -= normal * push;
                // Equal masses, no bounce: both end with the same normal speed.
                let approach = (a.vel - b.vel).dot(&normal);
                if approach < 0.0 {
                    a.vel -= normal * (approach / 2.0);
                    b.vel += normal * (approach / 2.0);
                }
            }
        }
    }

    fn keep_robots_inside_walls(&mut self) {
        let radius = self.params.robot.body.radius;
        let (wall_x, wall_y) = (self.field.wall_x() - radius, self.field.wall_y() - radius);
        let goal_walls = crate::field::goal_walls(&self.field);
        let half_thickness = crate::field::GOAL_WALL_THICKNESS / 2.0;
        for robot in self.robots.iter_mut().filter(|r| r.present) {
            if robot.pos.x.abs() > wall_x {
                robot.pos.x = wall_x.copysign(robot.pos.x);
                if robot.vel.x * robot.pos.x > 0.0 {
                    robot.vel.x = 0.0;
                }
            }
            if robot.pos.y.abs() > wall_y {
                robot.pos.y = wall_y.copysign(robot.pos.y);
                if robot.vel.y * robot.pos.y > 0.0 {
                    robot.vel.y = 0.0;
                }
            }
            for wall in &goal_walls {
                let contact = segment_contact(robot.pos, wall.a, wall.b, half_thickness);
                if contact.distance < radius {
                    robot.pos = contact.point + contact.normal * radius;
                    robot.vel = bounce(robot.vel, Vec2::zeros(), contact.normal, 0.0);
                }
            }
        }
    }

    fn bounce_ball_off_walls(&mut self) {
        let params = self.params;
        let radius = params.ball.radius;
        let ball = &mut self.ball;
        let mut bounced = false;
        let (wall_x, wall_y) = (self.field.wall_x() - radius, self.field.wall_y() - radius);
        if ball.pos.x.abs() > wall_x {
            ball.pos.x = wall_x.copysign(ball.pos.x);
            if ball.vel.x * ball.pos.x > 0.0 {
                ball.vel.x *= -params.wall_restitution;
                bounced = true;
            }
        }
        if ball.pos.y.abs() > wall_y {
            ball.pos.y = wall_y.copysign(ball.pos.y);
            if ball.vel.y * ball.pos.y > 0.0 {
                ball.vel.y *= -params.wall_restitution;
                bounced = true;
            }
        }
        // A ball flying higher than the goal passes over it.
        if ball.z < self.field.goal_height {
            let half_thickness = crate::field::GOAL_WALL_THICKNESS / 2.0;
            for wall in crate::field::goal_walls(&self.field) {
                let contact = segment_contact(ball.pos, wall.a, wall.b, half_thickness);
                if contact.distance < radius {
                    ball.pos = contact.point + contact.normal * radius;
                    ball.vel = bounce(ball.vel, Vec2::zeros(), contact.normal, params.goal_restitution);
                    bounced = true;
                }
            }
        }
        if bounced && !ball.is_airborne() {
            let vel = ball.vel;
            ball.start_sliding(vel, &params.ball);
        }
    }

    fn ball_robot_contacts(&mut self, touches: &mut Vec<BallTouch>) {
        let params = self.params;
        let now = self.time_us;
        for index in 0..self.robots.len() {
            let robot = &self.robots[index];
            if !robot.present || self.ball.z >= params.robot.body.height {
                continue;
            }
            let command = *robot.active_command();
            let (team, id) = (robot.team, robot.id);
            let in_kick_zone = self.in_front_zone(robot, params.robot.kick_reach);
            if command.kick_speed > 0.0 && robot.kicker_ready(now) && in_kick_zone {
                let kind = self.kick(index, command);
                touches.push(BallTouch { team, id, kind });
                continue;
            }
            let robot = &self.robots[index];
            let local_y = robot.to_local(self.ball.pos).y;
            let relative_speed = (self.ball.vel - robot.velocity_at(self.ball.pos)).norm();
            if command.dribbler_rpm > 0.0
                && robot.dribbler_ready(now)
                && self.in_front_zone(robot, 0.01)
                && relative_speed < params.robot.dribbler_catch_speed
            {
                self.ball.motion = BallMotion::Held {
                    team,
                    id,
                    lateral: local_y,
                };
                self.ball.vz = 0.0;
                self.ball.z = 0.0;
                touches.push(BallTouch {
                    team,
                    id,
                    kind: TouchKind::Dribble,
                });
                self.carry_held_ball(touches, Carry::Caught);
                return;
            }
            let local = robot.to_local(self.ball.pos);
            let contact = hull_contact(local, params.robot.body.radius, params.robot.body.front_distance);
            if contact.distance >= params.ball.radius {
                continue;
            }
            let normal = domain::geometry::rotate(contact.normal, robot.orientation);
            let surface_point = robot.to_field(contact.point);
            let surface_velocity = robot.velocity_at(surface_point);
            let restitution = if !contact.on_front {
                params.hull_restitution
            } else if local.y.abs() <= KICKER_HALF_WIDTH {
                params.kicker_restitution
            } else {
                params.front_restitution
            };
            self.ball.pos = surface_point + normal * params.ball.radius;
            let vel = bounce(self.ball.vel, surface_velocity, normal, restitution);
            if self.ball.is_airborne() {
                self.ball.vel = vel;
            } else {
                self.ball.start_sliding(vel, &params.ball);
                self.spin_ball();
            }
            touches.push(BallTouch {
                team,
                id,
                kind: TouchKind::Bounce,
            });
        }
    }

    /// Fires the kicker of robot `index` at the ball in front of it.
    fn kick(&mut self, index: usize, command: ActuatorCommand) -> TouchKind {
        let params = self.params;
        let now = self.time_us;
        let robot = &mut self.robots[index];
        robot.kicker_fired(now, &params.robot);
        // The firmware clamps what it is asked for; the kicker's own scatter comes after.
        let speed = command.kick_speed.min(params.robot.max_kick_speed)
            * (1.0 + params.kick_speed_noise * self.noise.normal()).max(0.0);
        let lateral = robot.to_local(self.ball.pos).y;
        let heading = rotate(robot.heading(), params.kick_direction_noise * self.noise.normal());
        self.ball.pos = robot.to_field(Vec2::new(robot_front_touch_distance(&params), lateral));
        self.ball.z = 0.0;
        // The kick leaves along the heading at the kick speed, whatever the robot's own motion:
        // the firmware's kick speed is the ball's speed.
        if command.kick_angle > 0.0 {
            let (sin, cos) = command.kick_angle.min(std::f64::consts::FRAC_PI_2).sin_cos();
            self.ball.start_flying(heading * (speed * cos), speed * sin);
            self.spin_ball();
            TouchKind::Chip
        } else {
            self.ball.vz = 0.0;
            self.ball.start_sliding(heading * speed, &params.ball);
            self.spin_ball();
            TouchKind::Kick
        }
    }

    /// Moves a held ball with its robot; releases it when the dribbler stops or kicks it, when
    /// keeping it would need more grip than the dribbler has, or when another robot knocks it
    /// out (`held_ball_contested`).
    fn carry_held_ball(&mut self, touches: &mut Vec<BallTouch>, carry: Carry) {
        let params = self.params;
        let now = self.time_us;
        let BallMotion::Held { team, id, lateral } = self.ball.motion else {
            return;
        };
        let Some(index) = self
            .robots
            .iter()
            .position(|r| r.team == team && r.id == id && r.present)
        else {
            self.ball.motion = BallMotion::Rolling;
            return;
        };
        let robot = &self.robots[index];
        let command = *robot.active_command();
        // The dribbler's spin pulls the ball toward the middle of the front.
        let lateral = lateral * 0.98;
        let held_at = robot.to_field(Vec2::new(robot_front_touch_distance(&params), lateral));
        let held_vel = robot.velocity_at(held_at);
        if carry == Carry::Held && self.slips_out(index, held_vel) {
            // The ball goes on as it went; the robot turns or brakes away from it.
            let vel = self.ball.vel;
            self.ball.pos += vel * STEP_S;
            self.ball.start_sliding(vel, &params.ball);
            self.robots[index].dribbler_lost_ball(now);
            return;
        }
        self.ball.motion = BallMotion::Held { team, id, lateral };
        self.ball.pos = held_at;
        self.ball.vel = held_vel;
        if params.held_ball_contested {
            if let Some(touch) = self.knock_out_of_dribbler(index) {
                touches.push(touch);
                return;
            }
        }
        let robot = &self.robots[index];
        if command.kick_speed > 0.0 && robot.kicker_ready(now) {
            let kind = self.kick(index, command);
            touches.push(BallTouch { team, id, kind });
        } else if command.dribbler_rpm <= 0.0 {
            let vel = self.ball.vel;
            self.ball.start_sliding(vel, &params.ball);
        } else {
            touches.push(BallTouch {
                team,
                id,
                kind: TouchKind::Dribble,
            });
        }
    }

    /// Whether robot `index`'s dribbler lets go of the ball rather than change its velocity to
    /// `held_vel` in one step: the front plate pushes the ball forward without limit, but
    /// pulling it back or sideways takes the dribbler's grip.
    fn slips_out(&self, index: usize, held_vel: Vec2) -> bool {
        let grip = self.params.robot.dribbler_grip_accel;
        if !grip.is_finite() {
            return false;
        }
        let robot = &self.robots[index];
        let accel = rotate((held_vel - self.ball.vel) / STEP_S, -robot.orientation);
        (-accel.x).max(0.0).hypot(accel.y) > grip
    }

    /// Another robot driving into the ball held by robot `index` knocks it loose: it bounces
    /// off that robot, and the holder's dribbler cannot catch it at once. A robot that only
    /// stands in the way blocks the ball without taking it.
    fn knock_out_of_dribbler(&mut self, index: usize) -> Option<BallTouch> {
        let params = self.params;
        let body = params.robot.body;
        let (holder_team, holder_id) = (self.robots[index].team, self.robots[index].id);
        let ball = self.ball.pos;
        let (robot, normal, surface_velocity) = self
            .robots
            .iter()
            .filter(|r| r.present && (r.team, r.id) != (holder_team, holder_id))
            .find_map(|r| {
                let contact = hull_contact(r.to_local(ball), body.radius, body.front_distance);
                let normal = rotate(contact.normal, r.orientation);
                let surface_velocity = r.velocity_at(r.to_field(contact.point));
                let driving_in = surface_velocity.dot(&normal) > KNOCK_SPEED;
                (contact.distance < params.ball.radius && driving_in).then_some((r, normal, surface_velocity))
            })?;
        let touch = BallTouch {
            team: robot.team,
            id: robot.id,
            kind: TouchKind::Bounce,
        };
        let vel = bounce(self.ball.vel, surface_velocity, normal, params.hull_restitution);
        self.ball.start_sliding(vel, &params.ball);
        self.spin_ball();
        self.robots[index].dribbler_lost_ball(self.time_us);
        Some(touch)
    }

    /// The curl a kick or a bounce off a robot leaves the ball with.
    fn spin_ball(&mut self) {
        let curl = self.params.ball.curl;
        self.ball.curl = if curl > 0.0 {
            self.noise.uniform(-curl, curl)
        } else {
            0.0
        };
    }

    /// Places the ball (a teleport): it is released from any dribbler.
    pub fn teleport_ball(&mut self, pos: Vec2, z: f64, vel: Vec2, vz: f64, roll: bool) {
        let mut ball = Ball::at_rest(pos);
        if z > 0.0 || vz > 0.0 {
            ball.z = z.max(0.0);
            ball.start_flying(vel, vz);
        } else if roll {
            ball.vel = vel;
        } else {
            ball.start_sliding(vel, &self.params.ball);
        }
        self.ball = ball;
    }
}

/// Whether the ball was held before this step, or caught in it (its velocity then is still the
/// free ball's).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Carry {
    Held,
    Caught,
}

/// Distance from a robot's centre to the centre of a ball touching its front.
pub fn robot_front_touch_distance(params: &PhysicsParams) -> f64 {
    params.robot.body.front_distance + params.ball.radius
}

#[cfg(test)]
mod tests {
    use super::*;
    use stack_config::Division;
    use std::f64::consts::PI;

    fn world(robots: Vec<Robot>) -> Physics {
        Physics::new(
            crate::field::for_division(Division::B),
            PhysicsParams::default(),
            robots,
        )
    }

    fn run(physics: &mut Physics, steps: usize) -> Vec<BallTouch> {
        (0..steps).flat_map(|_| physics.step()).collect()
    }

    #[test]
    fn robots_that_overlap_are_pushed_apart() {
        let a = Robot::new(TeamColor::Blue, 0, Vec2::new(0.0, 0.0), 0.0);
        let b = Robot::new(TeamColor::Yellow, 0, Vec2::new(0.1, 0.0), 0.0);
        let mut physics = world(vec![a, b]);
        physics.step();
        let gap = (physics.robots[0].pos - physics.robots[1].pos).norm();
        assert!((gap - 0.18).abs() < 1e-9, "{gap}");
    }

    #[test]
    fn a_ball_bounces_off_the_boundary_wall() {
        let mut physics = world(vec![]);
        physics.teleport_ball(Vec2::new(0.0, 3.0), 0.0, Vec2::new(0.0, 2.0), 0.0, false);
        run(&mut physics, 300);
        assert!(physics.ball.vel.y < 0.0, "{:?}", physics.ball.vel);
        assert!(physics.ball.pos.y <= physics.field.wall_y() - physics.params.ball.radius + 1e-12);
    }

    #[test]
    fn a_ball_in_the_goal_stays_behind_the_goal_line() {
        let mut physics = world(vec![]);
        physics.teleport_ball(Vec2::new(4.0, 0.0), 0.0, Vec2::new(5.0, 0.0), 0.0, false);
        run(&mut physics, 2000);
        let p = physics.ball.pos;
        assert!(p.x > 4.5 && p.x < 4.68 && p.y.abs() < 0.5, "{p:?}");
    }

    #[test]
    fn a_kick_leaves_along_the_heading_at_the_clamped_speed() {
        let heading = 0.3f64;
        let robot = Robot::new(TeamColor::Blue, 2, Vec2::zeros(), heading);
        let mut physics = world(vec![robot]);
        let front = robot_front_touch_distance(&physics.params) + 0.005;
        physics.teleport_ball(
            Vec2::new(heading.cos(), heading.sin()) * front,
            0.0,
            Vec2::zeros(),
            0.0,
            true,
        );
        physics.command_robot(
            TeamColor::Blue,
            2,
            ActuatorCommand {
                kick_speed: 9.0,
                ..ActuatorCommand::default()
            },
        );
        // The kick acts after the command latency.
        let steps = (physics.params.robot.command_latency_us / 1000) as usize + 5;
        let touches = run(&mut physics, steps);
        assert_eq!(touches.first().map(|t| t.kind), Some(TouchKind::Kick));
        let v = physics.ball.vel;
        assert!((v.y.atan2(v.x) - heading).abs() < 1e-9);
        assert!(v.norm() <= 6.5 && v.norm() > 6.4, "{}", v.norm());
    }

    /// The ball's velocity as it leaves a 4 m/s kick along +x, with the noise from `seed`.
    fn kicked(params: PhysicsParams, seed: u64) -> Vec2 {
        let robot = Robot::new(TeamColor::Blue, 0, Vec2::zeros(), 0.0);
        let mut physics = Physics::new(crate::field::for_division(Division::B), params, vec![robot]).seeded(seed);
        let front = robot_front_touch_distance(&physics.params) + 0.005;
        physics.teleport_ball(Vec2::new(front, 0.0), 0.0, Vec2::zeros(), 0.0, true);
        let kick = ActuatorCommand {
            kick_speed: 4.0,
            ..ActuatorCommand::default()
        };
        physics.command_robot(TeamColor::Blue, 0, kick);
        for _ in 0..100 {
            if physics.step().iter().any(|t| t.kind == TouchKind::Kick) {
                return physics.ball.vel;
            }
        }
        panic!("no kick");
    }

    #[test]
    fn kicks_scatter_in_speed_and_direction_by_the_configured_sigmas() {
        let noisy = PhysicsParams {
            kick_speed_noise: 0.03,
            kick_direction_noise: 1.5f64.to_radians(),
            ..PhysicsParams::default()
        };
        let kicks: Vec<Vec2> = (0..400).map(|seed| kicked(noisy, seed)).collect();
        let sigma = |values: Vec<f64>| {
            let mean = values.iter().sum::<f64>() / values.len() as f64;
            let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / values.len() as f64;
            (mean, variance.sqrt())
        };
        let (speed, speed_sigma) = sigma(kicks.iter().map(|v| v.norm() / 4.0).collect());
        let (angle, angle_sigma) = sigma(kicks.iter().map(|v| v.y.atan2(v.x).to_degrees()).collect());
        assert!(
            (speed - 1.0).abs() < 0.005 && (speed_sigma / 0.03 - 1.0).abs() < 0.15,
            "{speed} {speed_sigma}"
        );
        assert!(
            angle.abs() < 0.3 && (angle_sigma / 1.5 - 1.0).abs() < 0.15,
            "{angle} {angle_sigma}"
        );
        // Without the knobs every kick is the same.
        assert_eq!(kicked(PhysicsParams::default(), 1), kicked(PhysicsParams::default(), 2));
        assert_eq!(kicked(PhysicsParams::default(), 1), Vec2::new(4.0, 0.0));
    }

    #[test]
    fn a_chip_kick_flies_over_a_robot_in_the_way() {
        let kicker = Robot::new(TeamColor::Blue, 0, Vec2::zeros(), 0.0);
        let blocker = Robot::new(TeamColor::Yellow, 0, Vec2::new(1.0, 0.0), 0.0);
        let mut physics = world(vec![kicker, blocker]);
        let front = robot_front_touch_distance(&physics.params);
        physics.teleport_ball(Vec2::new(front, 0.0), 0.0, Vec2::zeros(), 0.0, true);
        let chip = ActuatorCommand {
            kick_speed: 4.0,
            kick_angle: 45f64.to_radians(),
            ..ActuatorCommand::default()
        };
        physics.command_robot(TeamColor::Blue, 0, chip);
        let touches = run(&mut physics, 1500);
        assert!(touches.iter().all(|t| t.team == TeamColor::Blue), "{touches:?}");
        assert!(physics.ball.pos.x > 1.2, "{:?}", physics.ball.pos);
    }

    #[test]
    fn the_dribbler_holds_the_ball_while_the_robot_turns() {
        let robot = Robot::new(TeamColor::Yellow, 1, Vec2::zeros(), 0.0);
        let mut physics = world(vec![robot]);
        let front = robot_front_touch_distance(&physics.params);
        physics.teleport_ball(Vec2::new(front + 0.005, 0.0), 0.0, Vec2::zeros(), 0.0, true);
        let turn = ActuatorCommand {
            motion: MotionRequest::Local {
                forward: 0.0,
                left: 0.0,
                angular: 2.0,
            },
            dribbler_rpm: 3000.0,
            ..ActuatorCommand::default()
        };
        for _ in 0..50 {
            physics.command_robot(TeamColor::Yellow, 1, turn);
            run(&mut physics, 10);
        }
        assert_eq!(physics.ball.held_by(), Some((TeamColor::Yellow, 1)));
        assert!(physics.dribbler_contact(TeamColor::Yellow, 1));
        let robot = &physics.robots[0];
        let offset = physics.ball.pos - robot.pos;
        assert!(robot.orientation > 0.5, "turned {}", robot.orientation);
        assert!((offset.y.atan2(offset.x) - robot.orientation).abs() < 0.05);
        physics.command_robot(TeamColor::Yellow, 1, ActuatorCommand::stop());
        run(&mut physics, 20);
        assert_eq!(physics.ball.held_by(), None);
    }

    #[test]
    fn a_robot_driving_into_the_ball_pushes_it() {
        let robot = Robot::new(TeamColor::Blue, 0, Vec2::new(-0.5, 0.0), 0.0);
        let mut physics = world(vec![robot]);
        let drive = ActuatorCommand {
            motion: MotionRequest::Global {
                vx: 1.0,
                vy: 0.0,
                angular: 0.0,
            },
            ..ActuatorCommand::default()
        };
        let mut touched = false;
        for _ in 0..100 {
            physics.command_robot(TeamColor::Blue, 0, drive);
            touched |= run(&mut physics, 10).iter().any(|t| t.kind == TouchKind::Bounce);
        }
        assert!(touched);
        assert!(physics.ball.pos.x > 0.1, "{:?}", physics.ball.pos);
    }

    /// A dribbling command: field-frame velocity and turn rate, dribbler on.
    fn dribbling(vx: f64, angular: f64) -> ActuatorCommand {
        ActuatorCommand {
            motion: MotionRequest::Global { vx, vy: 0.0, angular },
            dribbler_rpm: 3000.0,
            ..ActuatorCommand::default()
        }
    }

    /// Yellow 1 at (-2, 0) facing +x collects the ball, drives it forward at 1 m/s, then
    /// follows `manoeuvre` (a command per 10 ms, by index) for a second. Whether it held the
    /// ball all through, and where the ball is relative to the robot at the end.
    fn dribble(grip: f64, manoeuvre: impl Fn(usize) -> ActuatorCommand) -> (bool, Vec2) {
        let robot = Robot::new(TeamColor::Yellow, 1, Vec2::new(-2.0, 0.0), 0.0);
        let mut physics = world(vec![robot]);
        physics.params.robot.dribbler_grip_accel = grip;
        // A real robot's smooth response (the realistic preset's): a command stepped down
        // gently is followed gently.
        physics.params.robot.lag_s = 0.05;
        let front = robot_front_touch_distance(&physics.params);
        physics.teleport_ball(Vec2::new(-2.0 + front + 0.005, 0.0), 0.0, Vec2::zeros(), 0.0, true);
        for i in 0..50 {
            // Up to 1 m/s within the carry acceleration.
            physics.command_robot(TeamColor::Yellow, 1, dribbling((i as f64 * 0.015).min(1.0), 0.0));
            run(&mut physics, 10);
        }
        for _ in 0..30 {
            physics.command_robot(TeamColor::Yellow, 1, dribbling(1.0, 0.0));
            run(&mut physics, 10);
        }
        assert_eq!(physics.ball.held_by(), Some((TeamColor::Yellow, 1)), "collected");
        let mut held = true;
        for i in 0..100 {
            physics.command_robot(TeamColor::Yellow, 1, manoeuvre(i));
            for _ in 0..10 {
                physics.step();
                held &= physics.ball.held_by().is_some();
            }
        }
        let robot = &physics.robots[0];
        (held, robot.to_local(physics.ball.pos))
    }

    #[test]
    fn a_dribbled_ball_is_lost_braking_or_turning_harder_than_the_grip() {
        // Braking at the robot's 4 m/s^2: the ball runs on ahead (sliding at 3 m/s^2, it is
        // soon caught again in front of the stopped robot).
        assert!(!dribble(3.0, |_| dribbling(0.0, 0.0)).0);
        // Braking at 1 m/s^2 ...
        let gently = |i: usize| dribbling((1.0 - i as f64 * 0.01).max(0.0), 0.0);
        assert!(dribble(3.0, gently).0);
        // ... or pushing on at the full 4 m/s^2 (the front plate pushes): kept.
        assert!(dribble(3.0, |_| dribbling(2.5, 0.0)).0);
        // Turning at 6 rad/s: the ball flies off sideways.
        let (held, ball) = dribble(3.0, |_| dribbling(1.0, 6.0));
        assert!(!held && ball.norm() > 0.2, "{held} {ball:?}");
        // A dribbler of infinite grip keeps it through all of it.
        assert!(dribble(f64::INFINITY, |_| dribbling(0.0, 0.0)).0);
        assert!(dribble(f64::INFINITY, |_| dribbling(1.0, 6.0)).0);
    }

    /// Yellow 1 holds the ball at the origin's front; blue 0 comes at it head on with its
    /// dribbler on, backing off once it has the ball. Who holds the ball after a second.
    fn contest(contested: bool) -> Option<(TeamColor, u32)> {
        let holder = Robot::new(TeamColor::Yellow, 1, Vec2::zeros(), 0.0);
        let challenger = Robot::new(TeamColor::Blue, 0, Vec2::new(0.4, 0.0), PI);
        let mut physics = world(vec![challenger, holder]);
        physics.params.held_ball_contested = contested;
        let front = robot_front_touch_distance(&physics.params);
        physics.teleport_ball(Vec2::new(front + 0.003, 0.0), 0.0, Vec2::zeros(), 0.0, true);
        for _ in 0..100 {
            let has_it = physics.ball.held_by() == Some((TeamColor::Blue, 0));
            physics.command_robot(TeamColor::Yellow, 1, dribbling(0.0, 0.0));
            physics.command_robot(TeamColor::Blue, 0, dribbling(if has_it { 0.5 } else { -0.5 }, 0.0));
            run(&mut physics, 10);
        }
        physics.ball.held_by()
    }

    #[test]
    fn a_held_ball_is_knocked_loose_by_another_robot_and_taken_by_its_dribbler() {
        assert_eq!(contest(true), Some((TeamColor::Blue, 0)));
        assert_eq!(contest(false), Some((TeamColor::Yellow, 1)));
    }

    /// The speed a ball at 2 m/s keeps off a resting robot at the origin facing +x, hitting
    /// it head on at `lateral` (m) off its centre line from the front, or from its side.
    fn rebound(params: PhysicsParams, lateral: f64, from_front: bool) -> f64 {
        let robot = Robot::new(TeamColor::Blue, 0, Vec2::zeros(), 0.0);
        let mut physics = Physics::new(crate::field::for_division(Division::B), params, vec![robot]);
        let (pos, vel) = if from_front {
            (Vec2::new(0.3, lateral), Vec2::new(-2.0, 0.0))
        } else {
            (Vec2::new(0.0, 0.3), Vec2::new(0.0, -2.0))
        };
        physics.teleport_ball(pos, 0.0, vel, 0.0, true);
        for _ in 0..200 {
            if physics.step().iter().any(|t| t.kind == TouchKind::Bounce) {
                return physics.ball.vel.norm();
            }
        }
        panic!("no bounce");
    }

    #[test]
    fn the_ball_bounces_off_the_dribbler_bar_the_front_plate_and_the_side_differently() {
        let located = PhysicsParams {
            kicker_restitution: 0.1,
            front_restitution: 0.4,
            hull_restitution: 0.6,
            ..PhysicsParams::default()
        };
        let (bar, plate, side) = (
            rebound(located, 0.0, true),
            rebound(located, 0.04, true),
            rebound(located, 0.0, false),
        );
        assert!(bar < plate && plate < side, "{bar} {plate} {side}");
        // The ball keeps about the restitution's share (rolling decelerates it a little).
        assert!((bar / 2.0 - 0.1).abs() < 0.02, "{bar}");
        // With one value for the whole front, where it hits on the front does not matter.
        let uniform = PhysicsParams::default();
        assert_eq!(rebound(uniform, 0.0, true), rebound(uniform, 0.04, true));
    }
}
