//! `[simulator]`: the built-in simulator (owned by the simulator crate's authors; add fields here).

use crate::{non_negative, positive, RefereeRules, TeamColor, Violation};
use serde::Deserialize;
use std::net::{Ipv4Addr, SocketAddr};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum Division {
    A,
    B,
}

/// How far the simulated truth departs from the stack's own models (`[simulator] preset`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// The truth follows the stack's models exactly: for the tests that need exact truth.
    #[default]
    Ideal,
    /// Robots, ball and kicker as on a real field (`Realism::realistic`).
    Realistic,
}

/// How the scripted opponent spreads its robots over the seed's tactics (`[simulator]
/// opponent`); each robot's tactic is published as truth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Personality {
    /// A keeper, one primary defender, one attacker and markers for the rest; one robot forms
    /// the wall at the rivals' free kicks.
    #[default]
    Balanced,
    /// Every field robot not at the ball marks a rival: no primary defender.
    Marking,
    /// No marking: the keeper, the attacker and the rest spread along the defense area.
    Zonal,
    /// Like `balanced` in play, three in the wall at the rivals' free kicks.
    WallHeavy,
    /// Two at the ball (the attacker and a presser marking the rival nearest to it), one
    /// primary defender, markers for the rest.
    Aggressive,
}

impl Personality {
    pub const ALL: [Personality; 5] = [
        Personality::Balanced,
        Personality::Marking,
        Personality::Zonal,
        Personality::WallHeavy,
        Personality::Aggressive,
    ];

    /// The name in the configuration and on the arena's command line.
    pub fn name(self) -> &'static str {
        match self {
            Personality::Balanced => "balanced",
            Personality::Marking => "marking",
            Personality::Zonal => "zonal",
            Personality::WallHeavy => "wall-heavy",
            Personality::Aggressive => "aggressive",
        }
    }

    pub fn from_name(name: &str) -> Option<Personality> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }
}

/// The truth's departures from the stack's models, in the robots, the ball and the kicker.
/// Every draw comes from the simulator's seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Realism {
    /// Time constant of a robot's first-order velocity response to its command (ms; 0: the
    /// velocity follows at once, within the acceleration limit).
    pub robot_lag_ms: f64,
    /// Each robot's acceleration limit is `robot_max_accel` times a factor drawn per robot
    /// from [1 - spread, 1 + spread]: some robots are weaker than the planner assumes.
    pub robot_accel_spread: f64,
    /// Each robot's command latency is `command_latency_ms` plus an offset drawn per robot
    /// from [-spread, +spread] (ms).
    pub command_latency_spread_ms: f64,
    /// Above this acceleration the wheels slip (m/s^2; infinite: never): half of the excess is
    /// lost and the direction of the change wanders (`WHEEL_SLIP_DIRECTION_SIGMA`).
    pub wheel_grip_accel: f64,
    /// The ball's sliding and rolling decelerations and its switch fraction are each the
    /// configured value times a factor drawn per game from [1 - spread, 1 + spread].
    pub ball_model_spread: f64,
    /// A ball on the ground curls: a sideways acceleration (m/s^2) drawn per kick or bounce
    /// from [-curl, +curl].
    pub ball_curl: f64,
    /// One sigma of the kick speed's relative error.
    pub kick_speed_noise: f64,
    /// One sigma of the kick direction's error (degrees).
    pub kick_direction_noise_deg: f64,
    /// Each camera captures on its own clock, with its own phase (as real SSL-Vision cameras
    /// do); otherwise all capture at the same instants.
    pub asynchronous_cameras: bool,
    /// Each camera's frame rate is `camera_rate_hz` off by a factor drawn per camera from
    /// [-spread, +spread] parts per million: their phases drift against each other.
    pub camera_rate_spread_ppm: f64,
    /// The ball is hidden from a camera whose line of sight to it passes through a robot.
    pub ball_occlusion: bool,
    /// The robot's top covers its dribbler this far beyond the front plate (m): a ball held
    /// there is seen only by cameras ahead of the front plate (by none once the cover reaches
    /// over the ball's centre, 21.5 mm). Acts with `ball_occlusion`.
    pub dribbler_cover_m: f64,
    /// Probability that a camera frame holds a ghost ball somewhere in its view.
    pub ghost_ball_probability: f64,
    /// The dribbler loses a held ball that would need more than this acceleration (m/s^2)
    /// pulling it back or sideways (braking, turning, bumps); infinite: never.
    pub dribbler_grip_accel: f64,
    /// Another robot touching a held ball knocks it loose (and its dribbler may take it).
    pub held_ball_contested: bool,
    /// The ball bounces off the dribbler bar (the middle of the front) softer than off the rest
    /// of the front plate, and off the round side harder, instead of one value for the front.
    pub restitution_by_location: bool,
}

impl Realism {
    /// No departure at all.
    pub const IDEAL: Realism = Realism {
        robot_lag_ms: 0.0,
        robot_accel_spread: 0.0,
        command_latency_spread_ms: 0.0,
        wheel_grip_accel: f64::INFINITY,
        ball_model_spread: 0.0,
        ball_curl: 0.0,
        kick_speed_noise: 0.0,
        kick_direction_noise_deg: 0.0,
        asynchronous_cameras: false,
        camera_rate_spread_ppm: 0.0,
        ball_occlusion: false,
        dribbler_cover_m: 0.0,
        ghost_ball_probability: 0.0,
        dribbler_grip_accel: f64::INFINITY,
        held_ball_contested: false,
        restitution_by_location: false,
    };

    /// As SSL teams report their robots and balls: a 50 ms velocity response, acceleration
    /// limits 30 % either side (with the default 4 m/s^2: 2.8-5.2, the planner assumes 3),
    /// 10-20 ms command latency around the default 15, wheels slipping above 3.5 m/s^2, a
    /// ball model 20 % off the configured one, up to 0.02 m/s^2 of curl, kicks 3 % and 1.5
    /// degrees off; cameras on their own clocks (100 ppm apart), the ball hidden behind robots
    /// and under a 20 mm dribbler cover, a ghost ball in one camera frame of 500; a dribbler
    /// that holds the ball through 3 m/s^2 and loses it to a touch.
    pub const REALISTIC: Realism = Realism {
        robot_lag_ms: 50.0,
        robot_accel_spread: 0.3,
        command_latency_spread_ms: 5.0,
        wheel_grip_accel: 3.5,
        ball_model_spread: 0.2,
        ball_curl: 0.02,
        kick_speed_noise: 0.03,
        kick_direction_noise_deg: 1.5,
        asynchronous_cameras: true,
        camera_rate_spread_ppm: 100.0,
        ball_occlusion: true,
        dribbler_cover_m: 0.02,
        ghost_ball_probability: 0.002,
        dribbler_grip_accel: 3.0,
        held_ball_contested: true,
        restitution_by_location: true,
    };
}

/// `[simulator.realism]`: keys that replace the preset's values.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RealismOverrides {
    pub robot_lag_ms: Option<f64>,
    pub robot_accel_spread: Option<f64>,
    pub command_latency_spread_ms: Option<f64>,
    pub wheel_grip_accel: Option<f64>,
    pub ball_model_spread: Option<f64>,
    pub ball_curl: Option<f64>,
    pub kick_speed_noise: Option<f64>,
    pub kick_direction_noise_deg: Option<f64>,
    pub asynchronous_cameras: Option<bool>,
    pub camera_rate_spread_ppm: Option<f64>,
    pub ball_occlusion: Option<bool>,
    pub dribbler_cover_m: Option<f64>,
    pub ghost_ball_probability: Option<f64>,
    pub dribbler_grip_accel: Option<f64>,
    pub held_ball_contested: Option<bool>,
    pub restitution_by_location: Option<bool>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulatorConfig {
    /// How far the truth departs from the stack's models (`ideal` or `realistic`) ...
    pub preset: Preset,
    /// ... and the keys of it set otherwise (`[simulator.realism]`).
    pub realism: RealismOverrides,
    /// Where camera packets (`SSL_WrapperPacket`) are sent.
    pub vision_target: SocketAddr,
    /// Where referee packets are sent.
    pub referee_target: SocketAddr,
    /// The interface (its IPv4 address) multicast targets are sent on. Required when a target
    /// is a multicast group: nothing may leave the machine by accident.
    pub multicast_interface: Option<Ipv4Addr>,
    /// Robot control for the blue and yellow teams (simulation protocol), bound locally.
    pub blue_control_bind: SocketAddr,
    pub yellow_control_bind: SocketAddr,
    /// Simulator control (`SimulatorCommand`: teleport), bound locally.
    pub control_bind: SocketAddr,
    /// grSim legacy commands (`grSim_Packet`, usually 127.0.0.1:20011), bound locally if set.
    pub grsim_bind: Option<SocketAddr>,
    /// The practice operator's buttons (`supervisor referee stop`, ...), bound locally if set.
    pub operator_bind: Option<SocketAddr>,
    pub division: Division,
    pub robots_per_team: u8,
    pub cameras: u8,
    pub camera_rate_hz: f64,
    /// Width of the strip that two neighbouring cameras both see (m).
    pub camera_overlap_m: f64,
    /// Height of the cameras above the carpet (m): a flying ball is seen displaced by parallax.
    pub camera_height_m: f64,
    /// Camera 0 carries the geometry in every this many of its frames.
    pub geometry_interval_frames: u32,
    /// One sigma of the Gaussian position noise of detections (m).
    pub noise_m: f64,
    /// One sigma of the Gaussian orientation noise of robot detections (rad).
    pub orientation_noise_rad: f64,
    /// Probability that a detection is missed in a camera frame.
    pub miss_probability: f64,
    /// Delay between capture and sending of a camera frame (ms).
    pub vision_latency_ms: f64,
    /// Robot limits: the simulated motors follow commands within these.
    pub robot_max_speed: f64,
    pub robot_max_accel: f64,
    pub robot_max_angular_speed: f64,
    pub robot_max_angular_accel: f64,
    /// Delay between receiving a robot command and the robot acting on it (ms).
    pub command_latency_ms: f64,
    /// A robot that got no command for this long brakes to a standstill (ms).
    pub robot_watchdog_ms: f64,
    /// Kick speeds above this are clamped (m/s, 6.5 by the rules).
    pub max_kick_speed: f64,
    /// Ball model (`straight_two_phase`, also sent in the geometry): deceleration while sliding
    /// and rolling (m/s^2, negative) and the fraction of the kick speed at which rolling starts.
    pub ball_acc_slide: f64,
    pub ball_acc_roll: f64,
    pub ball_k_switch: f64,
    /// Chip model (`chip_fixed_loss`): speed kept at each bounce.
    pub chip_damping_xy_first_hop: f64,
    pub chip_damping_xy_other_hops: f64,
    pub chip_damping_z: f64,
    /// The team that takes the first kickoff.
    pub first_kickoff: TeamColor,
    pub blue_team_name: String,
    pub yellow_team_name: String,
    /// Time from PREPARE_KICKOFF to NORMAL_START (s).
    pub kickoff_delay_s: f64,
    /// Time the built-in referee stays in STOP after a goal or a ball out (s).
    pub stop_duration_s: f64,
    /// A kickoff or free kick not taken within this time becomes FORCE_START (s).
    pub free_kick_timeout_s: f64,
    /// Referee packets are repeated at this rate (and sent on every change).
    pub referee_rate_hz: f64,
    /// The built-in referee's rules (`[simulator.referee]`).
    pub referee: RefereeRules,
    /// Whether the team that is not `stack.team_color` is played by the built-in scripted
    /// opponent ...
    pub scripted_opponent: bool,
    /// ... and how it defends.
    pub opponent: Personality,
    pub seed: u64,
    /// Lockstep: instead of following the wall clock, the binary advances the simulation by one
    /// camera period (1 / `camera_rate_hz`) for every `RobotControl` packet of our team, so
    /// the game runs as fast as the stack answers (integration tests, statistics).
    pub lockstep: bool,
    /// In lockstep, the simulation steps anyway once no command came for this long (ms of wall
    /// time), so that a missing or restarting team never stalls the game.
    pub lockstep_timeout_ms: f64,
}

impl Default for SimulatorConfig {
    fn default() -> Self {
        SimulatorConfig {
            preset: Preset::Ideal,
            realism: RealismOverrides::default(),
            vision_target: SocketAddr::from(([127, 0, 0, 1], 10020)),
            referee_target: SocketAddr::from(([127, 0, 0, 1], 10003)),
            multicast_interface: None,
            blue_control_bind: SocketAddr::from(([127, 0, 0, 1], 10301)),
            yellow_control_bind: SocketAddr::from(([127, 0, 0, 1], 10302)),
            control_bind: SocketAddr::from(([127, 0, 0, 1], 10300)),
            grsim_bind: None,
            operator_bind: None,
            division: Division::B,
            robots_per_team: 6,
            cameras: 4,
            camera_rate_hz: 60.0,
            camera_overlap_m: 0.2,
            camera_height_m: 4.0,
            geometry_interval_frames: 10,
            noise_m: 0.002,
            orientation_noise_rad: 0.01,
            miss_probability: 0.02,
            vision_latency_ms: 4.0,
            robot_max_speed: 3.5,
            // Above motion's planning limit (3 m/s^2) so that feedback has headroom.
            robot_max_accel: 4.0,
            robot_max_angular_speed: 15.0,
            robot_max_angular_accel: 50.0,
            // Real robots act 10-30 ms after the command is sent (radio, firmware, motors).
            command_latency_ms: 15.0,
            robot_watchdog_ms: 100.0,
            max_kick_speed: 6.5,
            ball_acc_slide: -3.0,
            ball_acc_roll: -0.26,
            ball_k_switch: 0.64,
            chip_damping_xy_first_hop: 0.8,
            chip_damping_xy_other_hops: 0.85,
            chip_damping_z: 0.47,
            first_kickoff: TeamColor::Blue,
            blue_team_name: "Blue".into(),
            yellow_team_name: "Yellow".into(),
            kickoff_delay_s: 2.0,
            stop_duration_s: 2.0,
            free_kick_timeout_s: 10.0,
            referee_rate_hz: 10.0,
            referee: RefereeRules::default(),
            scripted_opponent: true,
            opponent: Personality::Balanced,
            seed: 1,
            lockstep: false,
            lockstep_timeout_ms: 50.0,
        }
    }
}

impl SimulatorConfig {
    /// The preset's departures with the keys of `[simulator.realism]` in their place.
    pub fn realism(&self) -> Realism {
        let base = match self.preset {
            Preset::Ideal => Realism::IDEAL,
            Preset::Realistic => Realism::REALISTIC,
        };
        let o = &self.realism;
        Realism {
            robot_lag_ms: o.robot_lag_ms.unwrap_or(base.robot_lag_ms),
            robot_accel_spread: o.robot_accel_spread.unwrap_or(base.robot_accel_spread),
            command_latency_spread_ms: o.command_latency_spread_ms.unwrap_or(base.command_latency_spread_ms),
            wheel_grip_accel: o.wheel_grip_accel.unwrap_or(base.wheel_grip_accel),
            ball_model_spread: o.ball_model_spread.unwrap_or(base.ball_model_spread),
            ball_curl: o.ball_curl.unwrap_or(base.ball_curl),
            kick_speed_noise: o.kick_speed_noise.unwrap_or(base.kick_speed_noise),
            kick_direction_noise_deg: o.kick_direction_noise_deg.unwrap_or(base.kick_direction_noise_deg),
            asynchronous_cameras: o.asynchronous_cameras.unwrap_or(base.asynchronous_cameras),
            camera_rate_spread_ppm: o.camera_rate_spread_ppm.unwrap_or(base.camera_rate_spread_ppm),
            ball_occlusion: o.ball_occlusion.unwrap_or(base.ball_occlusion),
            dribbler_cover_m: o.dribbler_cover_m.unwrap_or(base.dribbler_cover_m),
            ghost_ball_probability: o.ghost_ball_probability.unwrap_or(base.ghost_ball_probability),
            dribbler_grip_accel: o.dribbler_grip_accel.unwrap_or(base.dribbler_grip_accel),
            held_ball_contested: o.held_ball_contested.unwrap_or(base.held_ball_contested),
            restitution_by_location: o.restitution_by_location.unwrap_or(base.restitution_by_location),
        }
    }

    fn validate_realism(&self) -> Result<(), Violation> {
        let r = self.realism();
        non_negative("simulator.realism.robot_lag_ms", r.robot_lag_ms)?;
        spread("simulator.realism.robot_accel_spread", r.robot_accel_spread)?;
        spread("simulator.realism.ball_model_spread", r.ball_model_spread)?;
        non_negative(
            "simulator.realism.command_latency_spread_ms",
            r.command_latency_spread_ms,
        )?;
        if r.command_latency_spread_ms > self.command_latency_ms {
            return Err(Violation::new(
                "simulator.realism.command_latency_spread_ms",
                format!(
                    "must be at most simulator.command_latency_ms ({}), got {}",
                    self.command_latency_ms, r.command_latency_spread_ms
                ),
            ));
        }
        if r.wheel_grip_accel.is_nan() || r.wheel_grip_accel <= 0.0 {
            return Err(Violation::new(
                "simulator.realism.wheel_grip_accel",
                format!("must be positive (inf: never slips), got {}", r.wheel_grip_accel),
            ));
        }
        non_negative("simulator.realism.ball_curl", r.ball_curl)?;
        non_negative("simulator.realism.kick_speed_noise", r.kick_speed_noise)?;
        non_negative("simulator.realism.kick_direction_noise_deg", r.kick_direction_noise_deg)?;
        // Beyond 1000 ppm a camera would slip a frame against the others every 17 s or sooner.
        within(
            "simulator.realism.camera_rate_spread_ppm",
            r.camera_rate_spread_ppm,
            0.0..=1000.0,
        )?;
        within("simulator.realism.dribbler_cover_m", r.dribbler_cover_m, 0.0..=0.05)?;
        spread("simulator.realism.ghost_ball_probability", r.ghost_ball_probability)?;
        if r.dribbler_grip_accel.is_nan() || r.dribbler_grip_accel <= 0.0 {
            return Err(Violation::new(
                "simulator.realism.dribbler_grip_accel",
                format!("must be positive (inf: never lost), got {}", r.dribbler_grip_accel),
            ));
        }
        Ok(())
    }

    pub(crate) fn validate(&self) -> Result<(), Violation> {
        self.validate_realism()?;
        self.referee.validate()?;
        positive("simulator.camera_rate_hz", self.camera_rate_hz)?;
        if !(1..=8).contains(&self.cameras) {
            return Err(Violation::new("simulator.cameras", "must be between 1 and 8"));
        }
        if !(1..=11).contains(&self.robots_per_team) {
            return Err(Violation::new("simulator.robots_per_team", "must be between 1 and 11"));
        }
        if !(0.0..1.0).contains(&self.miss_probability) {
            return Err(Violation::new("simulator.miss_probability", "must be in [0, 1)"));
        }
        if !(self.noise_m >= 0.0 && self.vision_latency_ms >= 0.0) {
            return Err(Violation::new(
                "simulator.noise_m",
                "noise and latency must not be negative",
            ));
        }
        non_negative("simulator.orientation_noise_rad", self.orientation_noise_rad)?;
        non_negative("simulator.camera_overlap_m", self.camera_overlap_m)?;
        non_negative("simulator.command_latency_ms", self.command_latency_ms)?;
        positive("simulator.camera_height_m", self.camera_height_m)?;
        if self.geometry_interval_frames == 0 {
            return Err(Violation::new(
                "simulator.geometry_interval_frames",
                "must be positive, got 0",
            ));
        }
        positive("simulator.robot_max_speed", self.robot_max_speed)?;
        positive("simulator.robot_max_accel", self.robot_max_accel)?;
        positive("simulator.robot_max_angular_speed", self.robot_max_angular_speed)?;
        positive("simulator.robot_max_angular_accel", self.robot_max_angular_accel)?;
        positive("simulator.robot_watchdog_ms", self.robot_watchdog_ms)?;
        positive("simulator.max_kick_speed", self.max_kick_speed)?;
        if self.max_kick_speed > 6.5 {
            return Err(Violation::new(
                "simulator.max_kick_speed",
                "must be at most 6.5 m/s (rules)",
            ));
        }
        negative("simulator.ball_acc_slide", self.ball_acc_slide)?;
        negative("simulator.ball_acc_roll", self.ball_acc_roll)?;
        fraction("simulator.ball_k_switch", self.ball_k_switch)?;
        fraction("simulator.chip_damping_xy_first_hop", self.chip_damping_xy_first_hop)?;
        fraction("simulator.chip_damping_xy_other_hops", self.chip_damping_xy_other_hops)?;
        fraction("simulator.chip_damping_z", self.chip_damping_z)?;
        positive("simulator.kickoff_delay_s", self.kickoff_delay_s)?;
        positive("simulator.stop_duration_s", self.stop_duration_s)?;
        positive("simulator.free_kick_timeout_s", self.free_kick_timeout_s)?;
        positive("simulator.referee_rate_hz", self.referee_rate_hz)?;
        positive("simulator.lockstep_timeout_ms", self.lockstep_timeout_ms)?;
        for (key, target) in [
            ("simulator.vision_target", self.vision_target),
            ("simulator.referee_target", self.referee_target),
        ] {
            self.check_stays_on_machine(key, target)?;
        }
        Ok(())
    }

    /// A target must be loopback, or a multicast group sent on an explicitly chosen interface.
    fn check_stays_on_machine(&self, key: &str, target: SocketAddr) -> Result<(), Violation> {
        let ip = target.ip();
        if ip.is_loopback() {
            return Ok(());
        }
        if ip.is_multicast() {
            if !ip.is_ipv4() {
                return Err(Violation::new(key, "only IPv4 multicast groups are supported"));
            }
            if self.multicast_interface.is_none() {
                return Err(Violation::new(
                    key,
                    "a multicast target needs simulator.multicast_interface (the IPv4 address of the interface to send on)",
                ));
            }
            return Ok(());
        }
        Err(Violation::new(
            key,
            format!("{target} is neither loopback nor multicast"),
        ))
    }
}

fn negative(key: &str, value: f64) -> Result<(), Violation> {
    if value.is_finite() && value < 0.0 {
        Ok(())
    } else {
        Err(Violation::new(
            key,
            format!("must be a negative number (a deceleration), got {value}"),
        ))
    }
}

fn fraction(key: &str, value: f64) -> Result<(), Violation> {
    if value.is_finite() && value > 0.0 && value <= 1.0 {
        Ok(())
    } else {
        Err(Violation::new(key, format!("must be in (0, 1], got {value}")))
    }
}

fn within(key: &str, value: f64, range: std::ops::RangeInclusive<f64>) -> Result<(), Violation> {
    if range.contains(&value) {
        Ok(())
    } else {
        Err(Violation::new(
            key,
            format!("must be in [{}, {}], got {value}", range.start(), range.end()),
        ))
    }
}

/// A fraction in [0, 1): a spread around 1, or a probability that is not certainty.
fn spread(key: &str, value: f64) -> Result<(), Violation> {
    if (0.0..1.0).contains(&value) {
        Ok(())
    } else {
        Err(Violation::new(key, format!("must be in [0, 1), got {value}")))
    }
}
