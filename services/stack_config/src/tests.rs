use super::*;

/// A configuration with `section` appended; returns the key its error names, if any.
fn error_key(section: &str) -> Option<String> {
    let text = format!("[stack]\nname = \"t\"\nteam_color = \"blue\"\n\n{section}\n");
    parse(&text, Path::new("test.toml")).err().map(|e| {
        let key = e.key().unwrap_or_default().to_string();
        assert!(e.to_string().starts_with("test.toml: "), "{e}");
        key
    })
}

/// Each (section, the key its error names, none if the configuration is good).
fn check_keys(cases: &[(&str, Option<&str>)]) {
    for &(section, expected) in cases {
        let key = error_key(section);
        match expected {
            None => assert_eq!(key, None, "{section}"),
            Some(k) => assert!(
                key.as_deref().is_some_and(|key| key.starts_with(k)),
                "{section}: {key:?}"
            ),
        }
    }
}

#[test]
fn the_estimators_camera_keys_are_checked_and_named() {
    // (section, the key named, none if the configuration is good)
    let cases = [
        ("", None),
        (
            "[estimator]\ncameras = 4\nclock_lead_ms = 0\nclock_lag_ms = 250\nconfirm_frames = 3",
            None,
        ),
        ("[estimator]\ncameras = 0", Some("estimator.cameras")),
        ("[estimator]\ncameras = 65", Some("estimator.cameras")),
        ("[estimator]\ncameras = -1", Some("estimator.cameras")),
        ("[estimator]\nclock_lead_ms = -1.0", Some("estimator.clock_lead_ms")),
        ("[estimator]\nclock_lag_ms = 0.0", Some("estimator.clock_lag_ms")),
        ("[estimator]\nconfirm_frames = 0", Some("estimator.confirm_frames")),
        ("[estimator]\ncamera = 4", Some("estimator")),
    ];
    check_keys(&cases);
    let defaults = EstimatorConfig::default();
    assert_eq!((defaults.cameras, defaults.confirm_frames), (8, 5));
}

#[test]
fn the_realism_preset_and_its_keys_are_checked_and_named() {
    let cases = [
        ("[simulator]\npreset = \"realistic\"", None),
        (
            "[simulator]\npreset = \"ideal\"\n[simulator.realism]\nball_curl = 0.05",
            None,
        ),
        ("[simulator.realism]\nwheel_grip_accel = inf", None),
        ("[simulator]\npreset = \"real\"", Some("simulator.preset")),
        ("[simulator.realism]\nrobot_lag = 50", Some("simulator.realism")),
        (
            "[simulator.realism]\nrobot_accel_spread = 1.0",
            Some("simulator.realism.robot_accel_spread"),
        ),
        (
            "[simulator.realism]\nball_model_spread = -0.1",
            Some("simulator.realism.ball_model_spread"),
        ),
        (
            "[simulator.realism]\nrobot_lag_ms = -5",
            Some("simulator.realism.robot_lag_ms"),
        ),
        (
            "[simulator.realism]\nwheel_grip_accel = 0",
            Some("simulator.realism.wheel_grip_accel"),
        ),
        (
            "[simulator.realism]\nasynchronous_cameras = true\nball_occlusion = false",
            None,
        ),
        (
            "[simulator.realism]\nasynchronous_cameras = 1",
            Some("simulator.realism"),
        ),
        (
            "[simulator.realism]\ncamera_rate_spread_ppm = 5000",
            Some("simulator.realism.camera_rate_spread_ppm"),
        ),
        (
            "[simulator.realism]\ndribbler_cover_m = 0.1",
            Some("simulator.realism.dribbler_cover_m"),
        ),
        (
            "[simulator.realism]\nghost_ball_probability = 1.0",
            Some("simulator.realism.ghost_ball_probability"),
        ),
        (
            "[simulator.realism]\ndribbler_grip_accel = -1",
            Some("simulator.realism.dribbler_grip_accel"),
        ),
        (
            "[estimator.ball_model]\nacc_slide = -2.8\nacc_roll = -0.3\nk_switch = 0.6",
            None,
        ),
        (
            "[estimator.ball_model]\nacc_slide = 2.8\nacc_roll = -0.3\nk_switch = 0.6",
            Some("estimator.ball_model.acc_slide"),
        ),
        (
            "[estimator.ball_model]\nacc_slide = -2.8\nacc_roll = -0.3\nk_switch = 1.2",
            Some("estimator.ball_model.k_switch"),
        ),
        (
            "[estimator.ball_model]\nacc_slide = -2.8\nacc_roll = -0.3",
            Some("estimator.ball_model"),
        ),
        // The latency may not go below zero for any robot.
        (
            "[simulator]\ncommand_latency_ms = 4\n[simulator.realism]\ncommand_latency_spread_ms = 5",
            Some("simulator.realism.command_latency_spread_ms"),
        ),
    ];
    check_keys(&cases);
}

#[test]
fn the_referees_rules_are_checked_and_named() {
    let cases = [
        (
            "[simulator.referee]
half_duration_s = 60
halftime_s = 5
ball_placement = \"automatic\"
\
             placement_time_s = 20
fouls_per_yellow_card = 2
yellow_placed_ball = true",
            Some("simulator.referee"),
        ),
        (
            "[simulator.referee]
half_duration_s = 60
ball_placement = \"teams\"
yellow_places_ball = false
\
             fouls = false
timeouts = 2
timeout_total_s = 60
penalty_time_s = 8
no_progress_s = 12",
            None,
        ),
        (
            "[simulator.referee]
ball_placement = \"robots\"",
            Some("simulator.referee"),
        ),
        (
            "[simulator.referee]
half_duration_s = 0",
            Some("simulator.referee.half_duration_s"),
        ),
        (
            "[simulator.referee]
placement_time_s = -1",
            Some("simulator.referee.placement_time_s"),
        ),
        (
            "[simulator.referee]
fouls_per_yellow_card = 0",
            Some("simulator.referee.fouls_per_yellow_card"),
        ),
        (
            "[simulator.referee]
yellow_card_s = 0",
            Some("simulator.referee.yellow_card_s"),
        ),
    ];
    check_keys(&cases);
    let rules = RefereeRules::default();
    assert_eq!(
        (
            rules.half_duration_s,
            rules.placement_time_s,
            rules.fouls_per_yellow_card,
            rules.yellow_card_s
        ),
        (300.0, 30.0, 3, 120.0)
    );
}

#[test]
fn the_realism_keys_replace_the_presets_values() {
    let text = "[stack]\nname = \"t\"\nteam_color = \"blue\"\n\n[simulator]\npreset = \"realistic\"\n\n\
                [simulator.realism]\nrobot_lag_ms = 30\n";
    let config = parse(text, Path::new("test.toml")).expect("parses");
    let realism = config.simulator.realism();
    assert_eq!(realism.robot_lag_ms, 30.0);
    assert_eq!(
        Realism {
            robot_lag_ms: Realism::REALISTIC.robot_lag_ms,
            ..realism
        },
        Realism::REALISTIC
    );
    assert_eq!(SimulatorConfig::default().realism(), Realism::IDEAL);
}

#[test]
fn the_defense_and_its_threat_keys_are_checked_and_named() {
    let cases = [
        ("[strategy]\ndefense = \"ball-line\"", None),
        (
            "[strategy]\ndefense = \"threats\"\n[strategy.threats]\nreceive_risk_c = 5.0\nimminent_risk = -2.0",
            None,
        ),
        ("[strategy]\ndefense = \"zone\"", Some("strategy")),
        (
            "[strategy.threats]\nimminent_risk = 0.5",
            Some("strategy.threats.imminent_risk"),
        ),
        (
            "[strategy.threats]\nreceive_risk_c = -1.0",
            Some("strategy.threats.receive_risk_c"),
        ),
        (
            "[strategy.threats]\npass_min_speed = 0.0",
            Some("strategy.threats.pass_min_speed"),
        ),
        (
            "[strategy.threats]\nreaction_s = -0.1",
            Some("strategy.threats.reaction_s"),
        ),
        ("[strategy.threats]\nreaction = 0.1", Some("strategy")),
    ];
    check_keys(&cases);
    let parsed = parse(
        "[stack]\nname = \"t\"\nteam_color = \"blue\"\n[strategy]\ndefense = \"ball-line\"\n",
        Path::new("test.toml"),
    )
    .unwrap();
    assert_eq!(parsed.strategy.defense, Defense::BallLine);
    assert_eq!(StrategyConfig::default().defense, Defense::Threats);
}

#[test]
fn motion_searches_at_least_one_robot_a_frame_and_the_key_is_named() {
    let cases = [
        ("[motion]\nwhole_searches_per_frame = 3", None),
        (
            "[motion]\nwhole_searches_per_frame = 0",
            Some("motion.whole_searches_per_frame"),
        ),
        (
            "[motion]\nwhole_searches_per_frame = -1",
            Some("motion.whole_searches_per_frame"),
        ),
    ];
    check_keys(&cases);
    assert_eq!(MotionConfig::default().whole_searches_per_frame, 1);
}
