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
    for (section, expected) in cases {
        let key = error_key(section);
        match expected {
            None => assert_eq!(key, None, "{section}"),
            Some(k) => assert!(
                key.as_deref().is_some_and(|key| key.starts_with(k)),
                "{section}: {key:?}"
            ),
        }
    }
    let defaults = EstimatorConfig::default();
    assert_eq!((defaults.cameras, defaults.confirm_frames), (8, 5));
}
