//! The ball on its own: the two-phase ground model (slide, then roll) and chip flight with
//! bounces. Each phase has a constant acceleration, so every fixed step is integrated exactly,
//! split at the instants where a phase ends (switch to rolling, rest, touchdown).

use domain::Vec2;
use stack_config::TeamColor;

/// Ball constants; decelerations are negative, as in `straight_two_phase`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallParams {
    pub radius: f64,
    pub acc_slide: f64,
    pub acc_roll: f64,
    /// Rolling starts when the speed drops to this fraction of the speed the slide began with.
    pub k_switch: f64,
    pub gravity: f64,
    pub damping_xy_first_hop: f64,
    pub damping_xy_other_hops: f64,
    pub damping_z: f64,
    /// A bounce lower than this ends the hopping: the ball rolls.
    pub min_hop_height: f64,
    /// The largest sideways acceleration of a curling ball (m/s^2; see `Ball::curl`).
    pub curl: f64,
}

/// Below this speed a curling ball turns no faster than at it (m/s): the sideways
/// acceleration fades with the speed instead of spinning a slow ball round.
const CURL_FULL_SPEED: f64 = 0.5;

impl Default for BallParams {
    fn default() -> Self {
        BallParams {
            radius: domain::rules::BALL_RADIUS,
            acc_slide: -3.0,
            acc_roll: -0.26,
            k_switch: 0.64,
            gravity: 9.81,
            damping_xy_first_hop: 0.8,
            damping_xy_other_hops: 0.85,
            damping_z: 0.47,
            min_hop_height: 0.01,
            curl: 0.0,
        }
    }
}

/// Which motion law the ball follows right now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BallMotion {
    /// On the ground, sliding until the speed drops to `switch_speed`.
    Sliding { switch_speed: f64 },
    /// On the ground, rolling (or at rest).
    Rolling,
    /// In the air after a chip; `bounces` so far.
    Flying { bounces: u32 },
    /// Held by a robot's dribbler: the robot moves it, `lateral` (m) off the middle of its front.
    Held { team: TeamColor, id: u32, lateral: f64 },
}

/// The true ball state. `z` is the height of the ball's bottom above the carpet (0 on the ground).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball {
    pub pos: Vec2,
    pub z: f64,
    pub vel: Vec2,
    pub vz: f64,
    pub motion: BallMotion,
    /// Sideways acceleration on the ground (m/s^2, positive to the left of its motion), from
    /// the spin a kick or a bounce gave it.
    pub curl: f64,
}

impl Ball {
    pub fn at_rest(pos: Vec2) -> Ball {
        Ball {
            pos,
            z: 0.0,
            vel: Vec2::zeros(),
            vz: 0.0,
            motion: BallMotion::Rolling,
            curl: 0.0,
        }
    }

    /// Gives a ball on the ground a new velocity, as a kick or a bounce off a robot does: it
    /// slides first, and rolls from `k_switch` times this speed on.
    pub fn start_sliding(&mut self, vel: Vec2, params: &BallParams) {
        self.vel = vel;
        self.motion = BallMotion::Sliding {
            switch_speed: params.k_switch * vel.norm(),
        };
    }

    /// Throws the ball into the air (a chip kick, or a teleport with a vertical speed).
    pub fn start_flying(&mut self, vel: Vec2, vz: f64) {
        self.vel = vel;
        self.vz = vz;
        self.motion = BallMotion::Flying { bounces: 0 };
    }

    pub fn is_airborne(&self) -> bool {
        matches!(self.motion, BallMotion::Flying { .. })
    }

    pub fn held_by(&self) -> Option<(TeamColor, u32)> {
        match self.motion {
            BallMotion::Held { team, id, .. } => Some((team, id)),
            _ => None,
        }
    }

    /// Advances a free ball by `dt` seconds (a held ball is moved by its robot instead).
    pub fn advance(&mut self, dt: f64, params: &BallParams) {
        match self.motion {
            BallMotion::Held { .. } => {}
            BallMotion::Flying { .. } => self.advance_flying(dt, params),
            BallMotion::Sliding { .. } | BallMotion::Rolling => self.advance_on_ground(dt, params),
        }
    }

    fn advance_on_ground(&mut self, dt: f64, params: &BallParams) {
        let mut remaining = dt;
        while remaining > 0.0 {
            let speed = self.vel.norm();
            if speed <= 0.0 {
                self.vel = Vec2::zeros();
                return;
            }
            let direction = self.vel / speed;
            let (deceleration, phase_end_speed) = match self.motion {
                BallMotion::Sliding { switch_speed } => (-params.acc_slide, switch_speed.min(speed)),
                _ => (-params.acc_roll, 0.0),
            };
            let time_to_phase_end = (speed - phase_end_speed) / deceleration;
            let phase_ends = time_to_phase_end <= remaining;
            let t = if phase_ends { time_to_phase_end } else { remaining };
            let new_speed = if phase_ends {
                phase_end_speed
            } else {
                speed - deceleration * t
            };
            self.pos += direction * ((speed + new_speed) / 2.0 * t);
            self.vel = direction * new_speed;
            if self.curl != 0.0 && new_speed > 0.0 {
                // Sideways: the path bends by curl t^2 / 2, the velocity turns by curl t / v.
                let left = Vec2::new(-direction.y, direction.x);
                let curl = self.curl * (new_speed / CURL_FULL_SPEED).min(1.0);
                self.pos += left * (0.5 * curl * t * t);
                self.vel = domain::geometry::rotate(self.vel, curl * t / new_speed.max(CURL_FULL_SPEED));
            }
            remaining -= t;
            if phase_ends {
                match self.motion {
                    BallMotion::Sliding { .. } => self.motion = BallMotion::Rolling,
                    _ => {
                        self.vel = Vec2::zeros();
                        return;
                    }
                }
            }
        }
    }

    fn advance_flying(&mut self, dt: f64, params: &BallParams) {
        let g = params.gravity;
        let mut remaining = dt;
        loop {
            let BallMotion::Flying { bounces } = self.motion else {
                return;
            };
            // Positive root of z + vz t - g t^2 / 2 = 0.
            let time_to_touchdown = (self.vz + (self.vz * self.vz + 2.0 * g * self.z.max(0.0)).sqrt()) / g;
            if time_to_touchdown > remaining {
                self.fly(remaining, g);
                return;
            }
            self.fly(time_to_touchdown, g);
            remaining -= time_to_touchdown;
            self.z = 0.0;
            let damping_xy = if bounces == 0 {
                params.damping_xy_first_hop
            } else {
                params.damping_xy_other_hops
            };
            self.vel *= damping_xy;
            self.vz = -self.vz * params.damping_z;
            if self.vz * self.vz / (2.0 * g) < params.min_hop_height {
                self.vz = 0.0;
                self.motion = BallMotion::Rolling;
                self.advance_on_ground(remaining, params);
                return;
            }
            self.motion = BallMotion::Flying { bounces: bounces + 1 };
        }
    }

    fn fly(&mut self, t: f64, g: f64) {
        self.pos += self.vel * t;
        self.z += self.vz * t - g * t * t / 2.0;
        self.vz -= g * t;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(ball: &mut Ball, seconds: f64, params: &BallParams) {
        let steps = (seconds / 0.001).round() as usize;
        for _ in 0..steps {
            ball.advance(0.001, params);
        }
    }

    #[test]
    fn a_sliding_ball_switches_to_rolling_at_k_times_its_kick_speed() {
        let params = BallParams::default();
        let mut ball = Ball::at_rest(Vec2::zeros());
        ball.start_sliding(Vec2::new(4.0, 0.0), &params);
        // t_sw = v0 (k - 1) / a_s = 4 * 0.36 / 3 = 0.48 s.
        run(&mut ball, 0.47, &params);
        assert!(matches!(ball.motion, BallMotion::Sliding { .. }));
        run(&mut ball, 0.02, &params);
        assert_eq!(ball.motion, BallMotion::Rolling);
        assert!((ball.vel.x - (0.64 * 4.0 - 0.26 * 0.01)).abs() < 1e-9, "{}", ball.vel.x);
    }

    #[test]
    fn a_rolling_ball_comes_to_rest_and_stays() {
        let params = BallParams::default();
        let mut ball = Ball::at_rest(Vec2::zeros());
        ball.vel = Vec2::new(0.0, -0.52);
        run(&mut ball, 2.5, &params);
        // s = v^2 / (2 |a_r|) = 0.52^2 / 0.52 = 0.52 m.
        assert_eq!(ball.vel, Vec2::zeros());
        assert!((ball.pos.y + 0.52).abs() < 1e-9, "{}", ball.pos.y);
    }

    #[test]
    fn a_curling_ball_bends_toward_its_curl_and_a_plain_one_runs_straight() {
        let params = BallParams::default();
        for curl in [0.02, 0.0, -0.02] {
            let mut ball = Ball::at_rest(Vec2::zeros());
            ball.start_sliding(Vec2::new(3.0, 0.0), &params);
            ball.curl = curl;
            run(&mut ball, 1.0, &params);
            // Fast all along: curl t^2 / 2 sideways, 1 cm after a second.
            assert!((ball.pos.y - 0.5 * curl).abs() < 0.002, "{curl}: {:?}", ball.pos);
            assert_eq!(ball.pos.y == 0.0, curl == 0.0, "{curl}: {:?}", ball.pos);
        }
    }

    #[test]
    fn a_chip_lands_after_the_ballistic_flight_time_and_then_hops_lower() {
        let params = BallParams::default();
        let mut ball = Ball::at_rest(Vec2::zeros());
        ball.start_flying(Vec2::new(2.0, 0.0), 3.0);
        let flight = 2.0 * 3.0 / params.gravity;
        run(&mut ball, flight - 0.002, &params);
        assert!(ball.z > 0.0 && ball.motion == BallMotion::Flying { bounces: 0 });
        run(&mut ball, 0.004, &params);
        assert_eq!(ball.motion, BallMotion::Flying { bounces: 1 });
        assert!((ball.vel.x - 1.6).abs() < 1e-12);
        assert!((ball.vz - (3.0 * 0.47 - params.gravity * 0.002)).abs() < 0.01);
        // Hops: 3.0 -> 1.41 -> 0.66 -> 0.31 (4.9 mm high: the ball rolls from there).
        run(&mut ball, 1.0, &params);
        assert_eq!(ball.motion, BallMotion::Rolling);
        assert_eq!((ball.z, ball.vz), (0.0, 0.0));
        let expected_xy = 2.0 * 0.8 * 0.85 * 0.85;
        assert!(ball.vel.x < expected_xy && ball.vel.x > expected_xy - 0.26);
    }
}
