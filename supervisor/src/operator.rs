//! The practice operator's buttons: a referee request to the built-in simulator's game
//! controller, one text datagram on loopback, answered `ok` or `error: ...`.

use stack_config::StackConfig;
use std::net::UdpSocket;
use std::time::Duration;

/// Sends `request` (e.g. `stop`, `free-kick blue`) to the simulator of this stack.
pub fn press(config: &StackConfig, request: &str) -> Result<(), String> {
    let target = config.simulator.operator_bind.ok_or(
        "this stack's simulator has no operator port: set `simulator.operator_bind` (e.g. \"127.0.0.1:10304\")",
    )?;
    let socket =
        UdpSocket::bind(if target.is_ipv4() { "127.0.0.1:0" } else { "[::1]:0" }).map_err(|e| e.to_string())?;
    socket
        .set_read_timeout(Some(Duration::from_secs(2)))
        .map_err(|e| e.to_string())?;
    socket
        .send_to(request.as_bytes(), target)
        .map_err(|e| format!("cannot reach the simulator at {target}: {e}"))?;
    let mut buffer = [0u8; 512];
    let n = socket
        .recv(&mut buffer)
        .map_err(|e| format!("no answer from the simulator at {target} ({e}): is the stack running?"))?;
    match String::from_utf8_lossy(&buffer[..n]).as_ref() {
        "ok" => Ok(()),
        answer => Err(answer.trim_start_matches("error: ").to_string()),
    }
}
