//! One section per pipeline stage.

use crate::{non_negative, positive, positive_int, Violation};
use serde::Deserialize;
use std::net::{Ipv4Addr, SocketAddr};
use std::path::PathBuf;

/// `[vision]`: where SSL-Vision (or the simulator) and the game controller are heard.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VisionConfig {
    /// Local address to bind for `SSL_WrapperPacket`s.
    pub vision_bind: SocketAddr,
    /// A multicast group to join on `vision_bind`'s port (e.g. 224.5.23.2), or none for unicast.
    pub vision_group: Option<Ipv4Addr>,
    /// Local address to bind for `Referee` packets.
    pub referee_bind: SocketAddr,
    pub referee_group: Option<Ipv4Addr>,
    /// The interface (its IPv4 address) on which groups are joined. Required with a group:
    /// multicast on the wrong interface is the most common field failure.
    pub multicast_interface: Option<Ipv4Addr>,
    /// Packets above this size are dropped and counted.
    pub max_packet_bytes: usize,
}

impl Default for VisionConfig {
    fn default() -> Self {
        VisionConfig {
            vision_bind: SocketAddr::from(([127, 0, 0, 1], 10020)),
            vision_group: None,
            referee_bind: SocketAddr::from(([127, 0, 0, 1], 10003)),
            referee_group: None,
            multicast_interface: None,
            max_packet_bytes: 65_000,
        }
    }
}

impl VisionConfig {
    pub(crate) fn validate(&self) -> Result<(), Violation> {
        let group_without_interface = |g: &Option<Ipv4Addr>| g.is_some() && self.multicast_interface.is_none();
        if group_without_interface(&self.vision_group) || group_without_interface(&self.referee_group) {
            return Err(Violation::new(
                "vision.multicast_interface",
                "must be set when a multicast group is configured (the IPv4 address of the interface to join on)",
            ));
        }
        for (key, group) in [
            ("vision.vision_group", self.vision_group),
            ("vision.referee_group", self.referee_group),
        ] {
            if let Some(g) = group {
                if !g.is_multicast() {
                    return Err(Violation::new(key, format!("{g} is not a multicast address")));
                }
            }
        }
        positive_int("vision.max_packet_bytes", self.max_packet_bytes as u64)
    }
}

/// `[estimator]`: fusing cameras into one world per capture instant.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EstimatorConfig {
    /// The vision system's cameras: frames of camera ids from 0 to one below this are fused,
    /// others are rejected (junk, or a second vision system on the network). At most 64.
    pub cameras: u32,
    /// Longest wait for the other cameras of a capture instant after the first one arrived.
    /// Cameras that capture up to this much apart are waited for; the frames of a camera
    /// later than that are fused without a world of their own.
    pub camera_wait_ms: f64,
    /// A camera not heard from for this long no longer holds up a capture instant.
    pub camera_timeout_ms: f64,
    /// A camera's frames are received in order, so between two of them its capture clock
    /// can lead the stack clock by at most the capture interval: a frame period (a simulator
    /// may run faster than real time) plus this jitter (ms). A frame leading more is rejected.
    pub clock_lead_ms: f64,
    /// ... and a frame whose capture clock lags behind the stack clock by more than this since
    /// its camera's previous frame is rejected (ms): delayed beyond use, or from another clock.
    pub clock_lag_ms: f64,
    /// A new capture clock (a vision restart, when the old one went silent) is believed after
    /// this many frames consistent with it, and a camera holds up capture instants once it has
    /// sent this many.
    pub confirm_frames: u32,
    /// Without any camera frame this long, the world is published as stale.
    pub vision_timeout_ms: f64,
    /// Measurement noise of a position detection (m, one sigma).
    pub position_noise_m: f64,
    /// Process noise: unmodelled acceleration of robots (m/s^2, one sigma).
    pub robot_accel_noise: f64,
    /// Process noise of the ball: what the two-phase model does not explain (carpet, spin, a
    /// ball pushed by a robot; m/s^2, one sigma).
    pub ball_accel_noise: f64,
    /// From the publication of a command to the robot acting on it: radio and firmware (ms).
    /// Our robots are predicted with the commands sent, this much later.
    pub command_latency_ms: f64,
    /// The time constant of our robots' first-order velocity response to a command (ms; 0:
    /// they follow within their acceleration limits at once). Our robots are predicted with
    /// it, and motion commands ahead of it.
    pub robot_lag_ms: f64,
    /// From the capture of a camera frame to its reception, at the least (ms): SSL-Vision's
    /// processing and the network.
    pub vision_latency_ms: f64,
    /// Detections further than this from the prediction start a new track instead.
    pub gate_m: f64,
    /// A track is published after this many detections, and dropped after this long unseen.
    pub confirm_detections: u32,
    pub drop_after_ms: f64,
    /// The ball model to predict with (`[estimator.ball_model]`, as `supervisor calibrate`
    /// prints it), in place of the one the vision geometry sends. Unset: the geometry's, else
    /// the defaults.
    pub ball_model: Option<BallModelConfig>,
}

/// `[estimator.ball_model]`: the two-phase ball model (algorithms.md section 2).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallModelConfig {
    /// Acceleration while sliding and while rolling (m/s^2, negative).
    pub acc_slide: f64,
    pub acc_roll: f64,
    /// The ball starts rolling at this fraction of its kick speed.
    pub k_switch: f64,
}

impl BallModelConfig {
    fn validate(&self) -> Result<(), Violation> {
        for (key, value) in [
            ("estimator.ball_model.acc_slide", self.acc_slide),
            ("estimator.ball_model.acc_roll", self.acc_roll),
        ] {
            if !(value.is_finite() && value < 0.0) {
                return Err(Violation::new(
                    key,
                    format!("must be negative (a deceleration), got {value}"),
                ));
            }
        }
        if !(self.k_switch > 0.0 && self.k_switch < 1.0) {
            return Err(Violation::new(
                "estimator.ball_model.k_switch",
                format!("must be in (0, 1), got {}", self.k_switch),
            ));
        }
        Ok(())
    }
}

impl Default for EstimatorConfig {
    fn default() -> Self {
        EstimatorConfig {
            // The largest SSL-Vision setups; the built-in simulator has 4.
            cameras: 8,
            camera_wait_ms: 6.0,
            camera_timeout_ms: 500.0,
            clock_lead_ms: 5.0,
            clock_lag_ms: 500.0,
            confirm_frames: 5,
            vision_timeout_ms: 100.0,
            position_noise_m: 0.003,
            robot_accel_noise: 6.0,
            ball_accel_noise: 1.0,
            // The built-in simulator's `command_latency_ms` and `vision_latency_ms`.
            command_latency_ms: 15.0,
            robot_lag_ms: 0.0,
            vision_latency_ms: 4.0,
            gate_m: 0.5,
            confirm_detections: 3,
            drop_after_ms: 300.0,
            ball_model: None,
        }
    }
}

impl EstimatorConfig {
    pub(crate) fn validate(&self) -> Result<(), Violation> {
        if !(1..=64).contains(&self.cameras) {
            return Err(Violation::new("estimator.cameras", "must be between 1 and 64"));
        }
        positive("estimator.camera_wait_ms", self.camera_wait_ms)?;
        positive("estimator.camera_timeout_ms", self.camera_timeout_ms)?;
        non_negative("estimator.clock_lead_ms", self.clock_lead_ms)?;
        positive("estimator.clock_lag_ms", self.clock_lag_ms)?;
        positive_int("estimator.confirm_frames", u64::from(self.confirm_frames))?;
        positive("estimator.vision_timeout_ms", self.vision_timeout_ms)?;
        positive("estimator.position_noise_m", self.position_noise_m)?;
        positive("estimator.robot_accel_noise", self.robot_accel_noise)?;
        positive("estimator.ball_accel_noise", self.ball_accel_noise)?;
        non_negative("estimator.command_latency_ms", self.command_latency_ms)?;
        non_negative("estimator.robot_lag_ms", self.robot_lag_ms)?;
        non_negative("estimator.vision_latency_ms", self.vision_latency_ms)?;
        positive("estimator.gate_m", self.gate_m)?;
        positive("estimator.drop_after_ms", self.drop_after_ms)?;
        self.ball_model.as_ref().map_or(Ok(()), BallModelConfig::validate)
    }
}

/// Which strategy plays (`[strategy] policy`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Policy {
    /// Plays that assign tactics for each game situation, passing with pass-ahead.
    #[default]
    Playbook,
    /// The first strategy, stateless: the nearest robot shoots, fixed lanes, no passes.
    Baseline,
}

/// How pass locations are valued (`[strategy] pass_value`): the seed's nine factors, or the
/// first alone (the ablation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PassValue {
    #[default]
    Full,
    C1Only,
}

/// How open play defends (`[strategy] defense`): against the seed's threats (section 5), or
/// on the ball's line to our goal with markers goal-side of the nearest opponents (the
/// ablation: a ball-following defense).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Defense {
    #[default]
    Threats,
    BallLine,
}

/// `[strategy.threats]`: the threat-based defense's constants (seed 5).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThreatConfig {
    /// c of the seed's risk of receiving (equation 6): how much a robot off the ball's way
    /// is discounted.
    pub receive_risk_c: f64,
    /// A pass is imminent when the best opponent's risk of receiving is above this (negative:
    /// minus about the seconds the ball needs to reach it straight on).
    pub imminent_risk: f64,
    /// ... and the ball rolls at least this fast (m/s), not toward our goal.
    pub pass_min_speed: f64,
    /// Opponents within this (m) of our goal line rank first among the second-level threats.
    pub near_goal_m: f64,
    /// An opponent's open angle on our goal counts up to this (rad); wider ones rank equal.
    pub open_angle_enough_rad: f64,
    /// Our reaction to an opponent's move (s: vision, the frame, the radio, the motors): a
    /// robot guarding a shot stands where the opponent's move in this time keeps the shot
    /// blocked.
    pub reaction_s: f64,
}

impl Default for ThreatConfig {
    fn default() -> Self {
        ThreatConfig {
            receive_risk_c: 10.0,
            imminent_risk: -1.5,
            pass_min_speed: 0.5,
            near_goal_m: 4.5,
            open_angle_enough_rad: 0.15,
            reaction_s: 0.1,
        }
    }
}

impl ThreatConfig {
    fn validate(&self) -> Result<(), Violation> {
        non_negative("strategy.threats.receive_risk_c", self.receive_risk_c)?;
        if !self.imminent_risk.is_finite() || self.imminent_risk >= 0.0 {
            return Err(Violation::new(
                "strategy.threats.imminent_risk",
                "must be negative and finite",
            ));
        }
        positive("strategy.threats.pass_min_speed", self.pass_min_speed)?;
        positive("strategy.threats.near_goal_m", self.near_goal_m)?;
        positive("strategy.threats.open_angle_enough_rad", self.open_angle_enough_rad)?;
        non_negative("strategy.threats.reaction_s", self.reaction_s)
    }
}

/// `[strategy]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StrategyConfig {
    pub policy: Policy,
    /// Our goalkeeper when the referee does not name one.
    pub default_goalkeeper: u8,
    /// Speed of a shot on goal (m/s, at most 6.5 by the rules).
    pub shot_speed: f64,
    /// A robot keeps its role until another is this much sooner there (s): no swapping back
    /// and forth between two robots at similar distances.
    pub role_hysteresis_s: f64,
    /// In open play we shoot once the chance of scoring is at least this (0..1) ...
    pub shot_threshold: f64,
    /// ... and at least this once an opponent is about to take the ball from us (0..1).
    pub pressed_shot_threshold: f64,
    /// A pass is made when its value is at least this (0..1) and above the shot's chance.
    pub pass_threshold: f64,
    /// Pass-ahead: the passer and the receiver scheduled so that the ball and the receiver
    /// arrive together (false: the receiver goes at once, the ablation).
    pub pass_ahead: bool,
    pub pass_value: PassValue,
    pub defense: Defense,
    pub threats: ThreatConfig,
    /// Seeds the pass-location searches: the same seed and worlds give the same plans.
    pub seed: u64,
}

impl Default for StrategyConfig {
    fn default() -> Self {
        StrategyConfig {
            policy: Policy::default(),
            default_goalkeeper: 0,
            shot_speed: 5.0,
            role_hysteresis_s: 0.3,
            shot_threshold: 0.15,
            pressed_shot_threshold: 0.05,
            pass_threshold: 0.02,
            pass_ahead: true,
            pass_value: PassValue::default(),
            defense: Defense::default(),
            threats: ThreatConfig::default(),
            seed: 1,
        }
    }
}

impl StrategyConfig {
    pub(crate) fn validate(&self) -> Result<(), Violation> {
        positive("strategy.shot_speed", self.shot_speed)?;
        if self.shot_speed > 6.5 {
            return Err(Violation::new("strategy.shot_speed", "must be at most 6.5 m/s (rules)"));
        }
        non_negative("strategy.role_hysteresis_s", self.role_hysteresis_s)?;
        for (key, value) in [
            ("strategy.shot_threshold", self.shot_threshold),
            ("strategy.pressed_shot_threshold", self.pressed_shot_threshold),
            ("strategy.pass_threshold", self.pass_threshold),
        ] {
            if !(0.0..=1.0).contains(&value) {
                return Err(Violation::new(key, "must be a probability between 0 and 1"));
            }
        }
        self.threats.validate()
    }
}

/// `[motion]`: the robots' limits and how long a plan or world stays usable.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotionConfig {
    pub max_speed: f64,
    pub max_accel: f64,
    pub max_angular_speed: f64,
    pub max_angular_accel: f64,
    /// While strategy is silent the last plan is executed this long, then the robots brake.
    pub plan_timeout_ms: f64,
    /// Gain of the position feedback on top of the planned velocity (1/s).
    pub position_gain: f64,
    /// How many robots with a detour search every way to their target each frame, in turns;
    /// the others keep their detour while it stays free or search near it. More than the
    /// robots on the field: every robot, every frame (about twice motion's work a frame).
    pub whole_searches_per_frame: usize,
}

impl Default for MotionConfig {
    fn default() -> Self {
        MotionConfig {
            max_speed: 3.0,
            max_accel: 3.0,
            max_angular_speed: 4.0 * std::f64::consts::PI,
            // Braking from the full angular speed takes 0.4 s: a turn from any start settles
            // within a second (at 4 pi rad/s^2 the braking alone took one).
            max_angular_accel: 30.0,
            plan_timeout_ms: 1000.0,
            position_gain: 2.0,
            whole_searches_per_frame: 1,
        }
    }
}

impl MotionConfig {
    pub(crate) fn validate(&self) -> Result<(), Violation> {
        positive("motion.max_speed", self.max_speed)?;
        positive("motion.max_accel", self.max_accel)?;
        positive("motion.max_angular_speed", self.max_angular_speed)?;
        positive("motion.max_angular_accel", self.max_angular_accel)?;
        positive("motion.plan_timeout_ms", self.plan_timeout_ms)?;
        positive("motion.position_gain", self.position_gain)?;
        if self.whole_searches_per_frame == 0 {
            return Err(Violation::new("motion.whole_searches_per_frame", "must be at least 1"));
        }
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RadioBackend {
    /// The simulation protocol (`RobotControl`, ports 10301 blue / 10302 yellow).
    Simulation,
    /// grSim's legacy `grSim_Packet` (port 20011).
    Grsim,
    /// Real robots: the compact radio frame (docs/radio-link.md) by UDP to `target`, a base
    /// station on the field network.
    Bridge,
    /// Real robots: the compact radio frame written to `serial_device`, a base station on a
    /// serial port that `stty` has configured beforehand.
    Serial,
}

/// `[radio]`: where commands go and the stream's timing.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RadioConfig {
    pub backend: RadioBackend,
    /// Where UDP backends send (unused by `serial`).
    pub target: SocketAddr,
    /// The serial port of the `serial` backend, e.g. `/dev/ttyUSB0`; required by it, unused by
    /// the others. Prefer a `/dev/serial/by-id/...` path: it survives replugging the adapter.
    pub serial_device: Option<PathBuf>,
    /// The floor: with no new command for a period and `repeat_margin_ms`, the newest one is
    /// repeated (or stops are sent) at this rate.
    pub rate_hz: f64,
    /// How late a new command may be before the floor repeats the old one (ms): more than the
    /// jitter of the command stream, so that a repeat never goes out just before a new command
    /// (4 ms was too little on a 2-core VM: 7-15 of 310 packets were such repeats, 1-3 at 8 ms).
    /// A stalled stream is still repeated within 25 ms.
    pub repeat_margin_ms: f64,
    /// A command older than this is never sent; stop commands are sent instead.
    pub command_timeout_ms: f64,
    /// Kick speed limit (m/s): 6.5 by the rules.
    pub max_kick_speed: f64,
    pub max_speed: f64,
    pub max_angular_speed: f64,
    /// Robot ids that receive stop commands even before any command named them.
    pub robot_ids: Vec<u8>,
}

impl Default for RadioConfig {
    fn default() -> Self {
        RadioConfig {
            backend: RadioBackend::Simulation,
            target: SocketAddr::from(([127, 0, 0, 1], 10301)),
            serial_device: None,
            rate_hz: 60.0,
            repeat_margin_ms: 8.0,
            command_timeout_ms: 100.0,
            max_kick_speed: 6.5,
            max_speed: 3.5,
            max_angular_speed: 4.0 * std::f64::consts::PI,
            robot_ids: (0..6).collect(),
        }
    }
}

impl RadioConfig {
    pub(crate) fn validate(&self) -> Result<(), Violation> {
        positive("radio.rate_hz", self.rate_hz)?;
        non_negative("radio.repeat_margin_ms", self.repeat_margin_ms)?;
        positive("radio.command_timeout_ms", self.command_timeout_ms)?;
        positive("radio.max_kick_speed", self.max_kick_speed)?;
        if self.max_kick_speed > 6.5 {
            return Err(Violation::new(
                "radio.max_kick_speed",
                "must be at most 6.5 m/s (rules)",
            ));
        }
        positive("radio.max_speed", self.max_speed)?;
        positive("radio.max_angular_speed", self.max_angular_speed)?;
        if let Some(id) = self.robot_ids.iter().find(|&&id| id >= 16) {
            return Err(Violation::new(
                "radio.robot_ids",
                format!("robot id {id} is not below 16"),
            ));
        }
        let has_device = self.serial_device.as_ref().is_some_and(|d| !d.as_os_str().is_empty());
        if self.backend == RadioBackend::Serial && !has_device {
            return Err(Violation::new(
                "radio.serial_device",
                "must be set with backend = \"serial\" (the serial port's device file, e.g. /dev/ttyUSB0)",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod radio_config_tests {
    use super::*;
    use std::path::Path;

    /// A whole stack file whose `[radio]` section is `radio`.
    fn stack_with_radio(radio: &str) -> String {
        format!("[stack]\nname = \"t\"\nteam_color = \"blue\"\n\n[radio]\n{radio}\n")
    }

    fn parse_radio(radio: &str) -> Result<RadioConfig, crate::ConfigError> {
        crate::parse(&stack_with_radio(radio), Path::new("field.toml")).map(|c| c.radio)
    }

    #[test]
    fn serial_without_a_device_is_an_error_naming_radio_serial_device() {
        let error = parse_radio("backend = \"serial\"").unwrap_err();
        assert_eq!(error.key(), Some("radio.serial_device"));
        let line = error.to_string();
        assert!(
            line.contains("field.toml") && line.contains("radio.serial_device"),
            "{line}"
        );
    }

    #[test]
    fn serial_with_an_empty_device_is_an_error_naming_radio_serial_device() {
        let error = parse_radio("backend = \"serial\"\nserial_device = \"\"").unwrap_err();
        assert_eq!(error.key(), Some("radio.serial_device"));
    }

    #[test]
    fn serial_with_a_device_parses() {
        let radio = parse_radio("backend = \"serial\"\nserial_device = \"/dev/ttyUSB0\"").unwrap();
        assert_eq!(radio.backend, RadioBackend::Serial);
        assert_eq!(radio.serial_device.as_deref(), Some(Path::new("/dev/ttyUSB0")));
    }

    #[test]
    fn bridge_parses_and_needs_no_device() {
        let radio = parse_radio("backend = \"bridge\"\ntarget = \"127.0.0.1:10010\"").unwrap();
        assert_eq!(radio.backend, RadioBackend::Bridge);
        assert_eq!(radio.serial_device, None);
    }

    #[test]
    fn backend_names_are_kebab_case_and_unknown_ones_are_named() {
        for (name, backend) in [
            ("simulation", RadioBackend::Simulation),
            ("grsim", RadioBackend::Grsim),
            ("bridge", RadioBackend::Bridge),
            ("serial", RadioBackend::Serial),
        ] {
            let device = if backend == RadioBackend::Serial {
                "\nserial_device = \"/dev/ttyACM0\""
            } else {
                ""
            };
            assert_eq!(
                parse_radio(&format!("backend = \"{name}\"{device}")).unwrap().backend,
                backend
            );
        }
        let error = parse_radio("backend = \"Serial\"").unwrap_err();
        assert_eq!(error.key(), Some("radio.backend"));
    }

    #[test]
    fn the_default_radio_section_needs_no_device() {
        assert_eq!(RadioConfig::default().validate(), Ok(()));
    }
}
