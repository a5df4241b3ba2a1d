//! Running the `simulator` binary in tests: configuration files, spawning, reading its log and
//! waiting for it with a timeout (a hung process fails the test instead of hanging it).

use std::io::{BufRead, BufReader};
use std::net::UdpSocket;
use std::path::PathBuf;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::mpsc;
use std::time::Duration;

pub const BINARY: &str = env!("CARGO_BIN_EXE_simulator");
pub const TIMEOUT: Duration = Duration::from_secs(10);

/// A stack file with every stage and the given `[simulator]` section, in the temp directory.
pub fn config_file(name: &str, simulator_section: &str) -> PathBuf {
    let text = format!("[stack]\nname = \"simtest\"\nteam_color = \"blue\"\n\n[simulator]\n{simulator_section}\n");
    let path = std::env::temp_dir().join(format!("simulator-test-{}-{name}.toml", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path
}

/// The binary with `config`, logging at `rust_log` to a pipe.
pub fn spawn_logging(config: &PathBuf, rust_log: &str) -> Child {
    Command::new(BINARY)
        .env("SSL_STACK_CONFIG", config)
        .env("RUST_LOG", rust_log)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the simulator binary starts")
}

pub fn spawn(config: &PathBuf) -> Child {
    spawn_logging(config, "warn")
}

/// Waits for the child in a thread, so that a hung process fails the test instead of hanging it.
pub fn wait_with_timeout(child: Child) -> (ExitStatus, String) {
    let pid = child.id();
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let output = child.wait_with_output();
        let _ = tx.send(output);
    });
    match rx.recv_timeout(TIMEOUT) {
        Ok(output) => {
            let output = output.unwrap();
            (output.status, String::from_utf8_lossy(&output.stderr).into_owned())
        }
        Err(_) => {
            kill(pid, libc::SIGKILL);
            panic!("the simulator did not exit within {TIMEOUT:?}");
        }
    }
}

/// Sends `signal` to our own child.
pub fn kill(pid: u32, signal: libc::c_int) {
    // SAFETY: signalling our own child by its pid.
    unsafe { libc::kill(pid as i32, signal) };
}

/// The lines the child writes to stderr, read in a thread (the child's stderr is taken).
pub fn log_lines(child: &mut Child) -> mpsc::Receiver<String> {
    let stderr = child.stderr.take().expect("stderr is piped");
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines() {
            let Ok(line) = line else { break };
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    rx
}

/// Reads log lines until one contains `needle` (returns it), failing after [`TIMEOUT`].
pub fn wait_for_line(lines: &mpsc::Receiver<String>, needle: &str) -> String {
    let deadline = std::time::Instant::now() + TIMEOUT;
    let mut seen = Vec::new();
    loop {
        let left = deadline.saturating_duration_since(std::time::Instant::now());
        match lines.recv_timeout(left) {
            Ok(line) if line.contains(needle) => return line,
            Ok(line) => seen.push(line),
            Err(_) => panic!("no log line with `{needle}` within {TIMEOUT:?}; got {seen:#?}"),
        }
    }
}

pub fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port()
}
