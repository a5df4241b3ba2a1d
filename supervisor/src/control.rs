//! The control protocol between `supervisor status|restart|kill|stop` and a running stack: one
//! JSON request line, one JSON response line, over the stack's Unix socket.

use crate::report::StatusReport;
use serde::{Deserialize, Serialize};
use std::io::{BufRead, BufReader, Write};
use std::os::unix::net::UnixStream;
use std::path::Path;
use std::time::Duration;

#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "cmd", rename_all = "lowercase")]
pub enum Request {
    Status,
    /// Hot restart: SIGTERM, then spawn the binary again from disk.
    Restart {
        stage: String,
    },
    /// SIGKILL, to rehearse a crash; the restart policy decides what follows.
    Kill {
        stage: String,
    },
    Stop,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "result", rename_all = "lowercase")]
pub enum Response {
    Status(StatusReport),
    Done { message: String },
    Error { message: String },
}

/// Sends one request to the stack listening on `socket`.
pub fn request(socket: &Path, request: &Request) -> Result<Response, String> {
    let mut stream = UnixStream::connect(socket).map_err(|e| {
        format!(
            "no stack is listening on {} ({e}); is `supervisor run` running with this config?",
            socket.display()
        )
    })?;
    stream
        .set_read_timeout(Some(Duration::from_secs(10)))
        .map_err(|e| e.to_string())?;
    let mut line = serde_json::to_string(request).map_err(|e| e.to_string())?;
    line.push('\n');
    stream.write_all(line.as_bytes()).map_err(|e| e.to_string())?;
    let mut reply = String::new();
    BufReader::new(stream)
        .read_line(&mut reply)
        .map_err(|e| format!("no reply from the stack: {e}"))?;
    serde_json::from_str(&reply).map_err(|e| format!("unreadable reply from the stack: {e}"))
}
