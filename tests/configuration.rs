//! Bad configuration is a one-line error naming the file and the key, with exit code 2; the
//! default configuration sends nothing off the machine.

use integration_tests::{config_text, scratch_file, supervisor, workspace};

/// Runs `supervisor run` on a broken variant of a good configuration.
fn check(name: &str, edit: impl Fn(String) -> String, key: &str) {
    let text = edit(config_text(&format!("bad_{name}"), &[]));
    let path = scratch_file(&format!("bad_{name}"), "stack.toml", &text);
    let out = supervisor()
        .args(["run", "--duration", "1", "--config"])
        .arg(&path)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{name}: one line expected, got {stderr}");
    assert!(
        lines[0].contains(&path.display().to_string()),
        "{name}: names the file: {stderr}"
    );
    assert!(lines[0].contains(key), "{name}: names `{key}`: {stderr}");
}

#[test]
fn an_unknown_key_is_named() {
    check(
        "unknown_key",
        |t| t.replace("[radio]\n", "[radio]\nrate_hx = 60\n"),
        "rate_hx",
    );
}

#[test]
fn a_wrong_type_is_named_with_its_section() {
    check(
        "wrong_type",
        |t| t.replace("[radio]\n", "[radio]\nrate_hz = \"fast\"\n"),
        "radio.rate_hz",
    );
}

#[test]
fn a_missing_binary_is_named() {
    check(
        "missing_binary",
        |t| {
            t.replace(
                "[process.strategy]\n",
                "[process.strategy]\nbinary = \"no-such-strategy\"\n",
            )
        },
        "process.strategy.binary",
    );
}

#[test]
fn zero_and_negative_rates_are_refused() {
    check(
        "zero_rate",
        |t| t.replace("[radio]\n", "[radio]\nrate_hz = 0\n"),
        "radio.rate_hz",
    );
    check(
        "negative_rate",
        |t| t.replace("[stack]\n", "[stack]\nframe_rate_hz = -60.0\n"),
        "stack.frame_rate_hz",
    );
}

#[test]
fn the_default_configuration_stays_on_loopback() {
    let path = workspace().join("config/sim.toml");
    let config = stack_config::load(&path).expect("config/sim.toml loads");
    for (key, addr) in config.destinations() {
        assert!(addr.ip().is_loopback(), "{key} = {addr} would leave the machine");
    }
    assert!(config.vision.vision_bind.ip().is_loopback());
    assert!(
        config.vision.vision_group.is_none() && config.vision.referee_group.is_none(),
        "no multicast by default"
    );
}

#[test]
fn the_test_configurations_stay_on_loopback() {
    let config = stack_config::parse(&config_text("loopback_check", &[]), std::path::Path::new("test.toml")).unwrap();
    for (key, addr) in config.destinations() {
        assert!(addr.ip().is_loopback(), "{key} = {addr}");
    }
}

#[test]
fn negative_latencies_are_refused() {
    check(
        "negative_latency",
        |t| format!("{t}\n[estimator]\ncommand_latency_ms = -5.0\n"),
        "estimator.command_latency_ms",
    );
}

#[test]
fn the_field_configuration_loads_with_its_latencies() {
    let path = workspace().join("config/field.toml");
    let config = stack_config::load(&path).expect("config/field.toml loads");
    assert!(config.estimator.command_latency_ms > 0.0 && config.estimator.vision_latency_ms > 0.0);
}
