//! Helpers of the integration tests: build the binaries once, write a stack configuration with
//! its own name (iceoryx2 prefix) and loopback ports, run `supervisor` as users do.

pub mod closed_loop;
pub mod wire;

use std::net::UdpSocket;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Mutex, MutexGuard, Once};
use std::time::{Duration, Instant};

/// Stacks run one at a time: two cores carry one stack and its simulator at 60 Hz.
static ONE_STACK: Mutex<()> = Mutex::new(());
static BUILD: Once = Once::new();

/// The directory of the workspace's binaries (target/<profile>), built on first use.
pub fn bin_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable");
    let dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("target/<profile>/deps")
        .to_path_buf();
    BUILD.call_once(|| {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let release = dir.file_name().is_some_and(|n| n == "release");
        let mut cmd = Command::new(cargo);
        cmd.args(["build", "--workspace", "--bins"]).current_dir(workspace());
        if release {
            cmd.arg("--release");
        }
        let status = cmd.status().expect("cargo runs");
        assert!(status.success(), "building the stage binaries failed");
    });
    dir
}

pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
        .to_path_buf()
}

pub fn supervisor() -> Command {
    Command::new(bin_dir().join("supervisor"))
}

/// Test ports are handed out from here up, below the kernel's ephemeral range (32768-60999 on
/// Linux): a port the kernel gave another socket after we probed it (a relay, a probe of a
/// test running beside this one) once made a stage's bind fail for good.
const TEST_PORTS: std::ops::Range<u16> = 20_000..32_000;
static NEXT_PORT: AtomicU32 = AtomicU32::new(0);

/// A free UDP port on loopback, never one the kernel hands out on its own; each process starts
/// at its own place in the range, so test binaries do not reuse each other's.
pub fn free_port() -> u16 {
    let span = u32::from(TEST_PORTS.end - TEST_PORTS.start);
    let start = (std::process::id() * 97) % span;
    loop {
        let offset = (start + NEXT_PORT.fetch_add(1, Ordering::Relaxed)) % span;
        let port = TEST_PORTS.start + offset as u16;
        if UdpSocket::bind(("127.0.0.1", port)).is_ok() {
            return port;
        }
    }
}

/// CLOCK_MONOTONIC in ns, the stack's clock.
pub fn now_ns() -> u64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: writes into our timespec.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// A test configuration: the default stack with its own name and ports, plus `extra` TOML
/// appended to the sections (e.g. "[process.motion]\nrestart = 'never'").
pub fn config_text(name: &str, process_extra: &[(&str, &str)]) -> String {
    let (vision, referee, blue, yellow, control) = (free_port(), free_port(), free_port(), free_port(), free_port());
    let operator = free_port();
    let process = |stage: &str| {
        let extra = process_extra
            .iter()
            .filter(|(s, _)| *s == stage)
            .map(|(_, e)| format!("{e}\n"))
            .collect::<String>();
        let heartbeat = if stage == "simulator" {
            "heartbeat = false\n"
        } else {
            ""
        };
        format!("[process.{stage}]\n{heartbeat}{extra}\n")
    };
    let processes: String = ["simulator", "vision", "estimator", "strategy", "motion", "radio"]
        .iter()
        .map(|s| process(s))
        .collect();
    format!(
        "[stack]\nname = \"{name}\"\nteam_color = \"blue\"\n\n[supervisor]\ncontrol_socket = \"/tmp/ssl-stack-test/{name}.sock\"\n\n{processes}\
         [vision]\nvision_bind = \"127.0.0.1:{vision}\"\nreferee_bind = \"127.0.0.1:{referee}\"\n\n\
         [radio]\ntarget = \"127.0.0.1:{blue}\"\n\n\
         [simulator]\nvision_target = \"127.0.0.1:{vision}\"\nreferee_target = \"127.0.0.1:{referee}\"\n\
         blue_control_bind = \"127.0.0.1:{blue}\"\nyellow_control_bind = \"127.0.0.1:{yellow}\"\ncontrol_bind = \"127.0.0.1:{control}\"\n\
         operator_bind = \"127.0.0.1:{operator}\"\n"
    )
}

/// Writes a file into the test's own scratch directory.
pub fn scratch_file(name: &str, file: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join("ssl-stack-tests").join(name);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(file);
    std::fs::write(&path, text).unwrap();
    path
}

/// A stack run by `supervisor run` for a test.
pub struct Stack {
    pub name: String,
    pub config: PathBuf,
    pub summary: PathBuf,
    child: Child,
    _one_at_a_time: MutexGuard<'static, ()>,
}

impl Stack {
    pub fn start(name: &str, process_extra: &[(&str, &str)], duration_s: f64) -> Stack {
        Stack::start_with(name, process_extra, duration_s, &[])
    }

    /// Starts a stack with extra `supervisor run` arguments (e.g. `--record-log FILE`).
    pub fn start_with(name: &str, process_extra: &[(&str, &str)], duration_s: f64, run_args: &[&str]) -> Stack {
        Stack::start_config(name, &config_text(name, process_extra), duration_s, run_args)
    }

    /// Starts a stack from a whole configuration text (made with [`config_text`] and edited).
    pub fn start_config(name: &str, text: &str, duration_s: f64, run_args: &[&str]) -> Stack {
        let guard = ONE_STACK.lock().unwrap_or_else(|e| e.into_inner());
        let config = scratch_file(name, "stack.toml", text);
        let summary = config.with_file_name("summary.json");
        let _ = std::fs::remove_file(&summary);
        let child = supervisor()
            .args(["run", "--config"])
            .arg(&config)
            .args(["--duration", &duration_s.to_string(), "--summary-json"])
            .arg(&summary)
            .args(run_args)
            .env("RUST_LOG", "warn")
            .stdout(Stdio::null())
            .spawn()
            .expect("supervisor starts");
        let stack = Stack {
            name: name.into(),
            config,
            summary,
            child,
            _one_at_a_time: guard,
        };
        stack.wait_for("the radio to send fresh commands", Duration::from_secs(30), |s| {
            stage(s, "radio")["state"] == "running" && stage(s, "motion")["frames"].as_u64().unwrap_or(0) > 0
        });
        stack
    }

    /// The supervisor's pid.
    pub fn supervisor_pid(&self) -> u32 {
        self.child.id()
    }

    /// SIGKILLs the supervisor (its stages are then on their own) and reaps it.
    pub fn kill_supervisor(&mut self) {
        // SAFETY: SIGKILL to our own child.
        unsafe { libc::kill(self.child.id() as i32, libc::SIGKILL) };
        let _ = self.child.wait();
    }

    /// Runs `supervisor ARGS --config <this stack>` as a second process.
    pub fn cli(&self, args: &[&str]) -> Output {
        supervisor()
            .args(args)
            .arg("--config")
            .arg(&self.config)
            .output()
            .expect("supervisor cli runs")
    }

    pub fn status(&self) -> Option<serde_json::Value> {
        let out = self.cli(&["status", "--json"]);
        out.status
            .success()
            .then(|| serde_json::from_slice(&out.stdout).expect("status --json is JSON"))
    }

    /// Polls the status until `done` holds; panics with the last status after `timeout`.
    pub fn wait_for(
        &self,
        what: &str,
        timeout: Duration,
        done: impl Fn(&serde_json::Value) -> bool,
    ) -> serde_json::Value {
        let start = Instant::now();
        let mut last = None;
        while start.elapsed() < timeout {
            if let Some(s) = self.status() {
                if done(&s) {
                    return s;
                }
                last = Some(s);
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        panic!("timed out waiting for {what}; last status: {last:#?}");
    }

    /// Stops the stack with `supervisor stop` and returns the summary it wrote.
    pub fn stop(mut self) -> serde_json::Value {
        let out = self.cli(&["stop"]);
        assert!(out.status.success(), "stop: {}", String::from_utf8_lossy(&out.stderr));
        let status = self.child.wait().expect("supervisor exits");
        assert!(status.success(), "supervisor exit: {status:?}");
        serde_json::from_str(&std::fs::read_to_string(&self.summary).expect("summary written")).unwrap()
    }

    /// The stack's files in /dev/shm.
    pub fn shm_files(&self) -> usize {
        let prefix = format!("ssl_{}_", self.name);
        std::fs::read_dir("/dev/shm").map_or(0, |d| {
            d.filter_map(Result::ok)
                .filter(|e| e.file_name().to_string_lossy().starts_with(&prefix))
                .count()
        })
    }
}

impl Drop for Stack {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            // SAFETY: SIGTERM to our own child: it stops its stages in order.
            unsafe { libc::kill(self.child.id() as i32, libc::SIGTERM) };
            let _ = self.child.wait();
        }
    }
}

/// One stage's entry of a status report.
pub fn stage<'a>(status: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    status["stages"]
        .as_array()
        .and_then(|a| a.iter().find(|s| s["stage"] == name))
        .unwrap_or(&serde_json::Value::Null)
}

pub fn pid(status: &serde_json::Value, name: &str) -> Option<u64> {
    stage(status, name)["pid"].as_u64()
}
