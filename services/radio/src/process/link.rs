//! Where the radio process's packets go: a UDP socket or a serial port's device file.
//!
//! Part of the process adapter, not of the radio logic: only the adapter does I/O.

use stack_config::{RadioBackend, RadioConfig};
use std::fs::{File, OpenOptions};
use std::io::{self, Write};
use std::net::UdpSocket;
use std::os::unix::fs::OpenOptionsExt;
use std::path::Path;

/// The open output of the configured backend.
#[derive(Debug)]
pub enum Link {
    /// `simulation`, `grsim` and `bridge`: connected to `radio.target`; feedback comes back here.
    Udp(UdpSocket),
    /// `serial`: the device file, write-only.
    Serial(File),
}

impl Link {
    pub fn open(config: &RadioConfig) -> io::Result<Link> {
        match config.backend {
            RadioBackend::Simulation | RadioBackend::Grsim | RadioBackend::Bridge => open_udp(config),
            RadioBackend::Serial => {
                // Validation makes `serial` come with a device; an empty path fails to open.
                let device = config.serial_device.as_deref().unwrap_or(Path::new(""));
                open_serial(device).map(Link::Serial)
            }
        }
    }

    /// Sends one packet. Never blocks: a full output buffer is an error, the packet is lost.
    pub fn send(&self, bytes: &[u8]) -> io::Result<()> {
        match self {
            Link::Udp(socket) => socket.send(bytes).map(|_| ()),
            Link::Serial(file) => {
                let mut port: &File = file;
                let written = port.write(bytes)?;
                if written < bytes.len() {
                    // The rest of the frame is lost; the robots' decoder resynchronises on the
                    // next start byte and the checksum rejects the torn frame.
                    return Err(io::Error::new(
                        io::ErrorKind::WriteZero,
                        format!("short write: {written} of {} bytes", bytes.len()),
                    ));
                }
                Ok(())
            }
        }
    }

    /// The socket feedback arrives on, for the UDP backends.
    pub fn feedback_socket(&self) -> Option<&UdpSocket> {
        match self {
            Link::Udp(socket) => Some(socket),
            Link::Serial(_) => None,
        }
    }

    /// Where packets go, for the log.
    pub fn describe(&self, config: &RadioConfig) -> String {
        match self {
            Link::Udp(_) => format!("UDP to {}", config.target),
            Link::Serial(_) => format!(
                "serial port {}",
                config.serial_device.as_deref().unwrap_or(Path::new("")).display()
            ),
        }
    }
}

fn open_udp(config: &RadioConfig) -> io::Result<Link> {
    let socket = UdpSocket::bind(if config.target.is_ipv4() { "0.0.0.0:0" } else { "[::]:0" })?;
    socket
        .connect(config.target)
        .map_err(|e| io::Error::new(e.kind(), format!("radio target {}: {e}", config.target)))?;
    socket.set_nonblocking(true)?;
    Ok(Link::Udp(socket))
}

/// Opens the device write-only. Baud rate and raw mode are `stty`'s job beforehand
/// (docs/radio-link.md), not this process's.
fn open_serial(device: &Path) -> io::Result<File> {
    OpenOptions::new()
        .write(true)
        // Non-blocking: a stalled port (flow control, a hung adapter) must cost a lost frame,
        // not the 60 Hz loop. No controlling terminal: the port is a data line, and a hangup
        // on it must not signal the process.
        .custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY)
        .open(device)
        .map_err(|e| io::Error::new(e.kind(), format!("radio serial device {}: {e}", device.display())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::decode_frame;
    use crate::Encoder;
    use domain::RobotCommand;
    use std::io::Read;
    use std::path::PathBuf;

    /// A regular file standing in for the serial device, removed on drop.
    struct ScratchDevice(PathBuf);

    impl ScratchDevice {
        fn new(name: &str) -> ScratchDevice {
            let path = std::env::temp_dir().join(format!("radio-link-{}-{name}", std::process::id()));
            File::create(&path).unwrap();
            ScratchDevice(path)
        }
    }

    impl Drop for ScratchDevice {
        fn drop(&mut self) {
            let _ = std::fs::remove_file(&self.0);
        }
    }

    fn serial_config(device: &Path) -> RadioConfig {
        RadioConfig {
            backend: RadioBackend::Serial,
            serial_device: Some(device.to_path_buf()),
            ..RadioConfig::default()
        }
    }

    #[test]
    fn the_serial_backend_writes_decodable_frames_to_the_device_file() {
        let device = ScratchDevice::new("frames");
        let config = serial_config(&device.0);
        let link = Link::open(&config).unwrap();
        assert!(
            link.feedback_socket().is_none(),
            "no feedback is read from a serial port"
        );
        let mut encoder = Encoder::new(&config, false);
        let command = RobotCommand {
            id: 4,
            forward: 1.25,
            left: -0.5,
            angular: 3.0,
            kick_speed: 2.0,
            ..RobotCommand::default()
        };
        let first = encoder.encode(&[command], 0.0);
        let second = encoder.encode(&[RobotCommand::stop(4)], 0.0);
        link.send(&first).unwrap();
        link.send(&second).unwrap();

        let written = std::fs::read(&device.0).unwrap();
        assert_eq!(
            written.len(),
            first.len() + second.len(),
            "frames are written back to back"
        );
        let (a, b) = written.split_at(first.len());
        let (a, b) = (decode_frame(a).unwrap(), decode_frame(b).unwrap());
        assert_eq!((a.sequence, b.sequence), (0, 1));
        let robot = a.robots[0];
        assert_eq!(robot.id, 4);
        assert_eq!(
            (robot.forward_mm_s, robot.left_mm_s, robot.angular_mrad_s),
            (1250, -500, 3000)
        );
        assert_eq!(robot.kick_speed, 40);
        assert!(robot.kick_armed);
        assert_eq!(
            b.robots[0],
            crate::frame::RobotEntry {
                id: 4,
                ..Default::default()
            }
        );
    }

    #[test]
    fn a_missing_serial_device_is_an_error_naming_it() {
        let config = serial_config(Path::new("/nonexistent/radio-link-test-tty"));
        let error = Link::open(&config).unwrap_err();
        assert!(
            error.to_string().contains("/nonexistent/radio-link-test-tty"),
            "{error}"
        );
    }

    #[test]
    fn the_bridge_backend_sends_frames_by_udp_and_reads_feedback_there() {
        let base_station = UdpSocket::bind("127.0.0.1:0").unwrap();
        let config = RadioConfig {
            backend: RadioBackend::Bridge,
            target: base_station.local_addr().unwrap(),
            ..RadioConfig::default()
        };
        let link = Link::open(&config).unwrap();
        assert!(link.feedback_socket().is_some());
        let mut encoder = Encoder::new(&config, false);
        link.send(&encoder.encode(&[RobotCommand::stop(2)], 0.0)).unwrap();
        let mut buffer = [0; 256];
        base_station
            .set_read_timeout(Some(std::time::Duration::from_secs(5)))
            .unwrap();
        let n = base_station.recv(&mut buffer).unwrap();
        let frame = decode_frame(&buffer[..n]).unwrap();
        assert_eq!(frame.robots.len(), 1);
        assert_eq!(frame.robots[0].id, 2);
    }

    /// A pseudo-terminal: the master end plays the base station, the slave is the "serial port".
    struct PseudoTerminal {
        master: File,
        slave: PathBuf,
    }

    impl PseudoTerminal {
        fn open() -> PseudoTerminal {
            use std::ffi::CStr;
            use std::os::fd::FromRawFd;
            // SAFETY: plain libc calls on a descriptor this function owns; `name` is a buffer
            // ptsname_r fills with a NUL-terminated path.
            unsafe {
                let fd = libc::posix_openpt(libc::O_RDWR | libc::O_NOCTTY);
                assert!(fd >= 0, "posix_openpt: {}", io::Error::last_os_error());
                let master = File::from_raw_fd(fd);
                assert_eq!(libc::grantpt(fd), 0);
                assert_eq!(libc::unlockpt(fd), 0);
                let mut name = [0 as libc::c_char; 128];
                assert_eq!(libc::ptsname_r(fd, name.as_mut_ptr(), name.len()), 0);
                let slave = PathBuf::from(CStr::from_ptr(name.as_ptr()).to_str().unwrap());
                PseudoTerminal { master, slave }
            }
        }

        /// What `stty raw` does, so bytes pass unchanged (no newline translation).
        fn make_raw(&self) {
            use std::os::fd::AsRawFd;
            let slave = OpenOptions::new()
                .read(true)
                .write(true)
                .custom_flags(libc::O_NOCTTY)
                .open(&self.slave)
                .unwrap();
            // SAFETY: termios is plain data; the descriptor is open for the whole block.
            unsafe {
                let mut termios: libc::termios = std::mem::zeroed();
                assert_eq!(libc::tcgetattr(slave.as_raw_fd(), &mut termios), 0);
                libc::cfmakeraw(&mut termios);
                assert_eq!(libc::tcsetattr(slave.as_raw_fd(), libc::TCSANOW, &termios), 0);
            }
        }
    }

    #[test]
    fn frames_cross_a_raw_terminal_unchanged() {
        let pty = PseudoTerminal::open();
        pty.make_raw();
        let config = serial_config(&pty.slave);
        let link = Link::open(&config).unwrap();
        // 0x0A (a newline) in the body: a terminal left cooked would send it as 0D 0A.
        let command = RobotCommand {
            id: 10,
            forward: 0.01,
            ..RobotCommand::default()
        };
        let frame = Encoder::new(&config, false).encode(&[command], 0.0);
        assert!(frame.contains(&0x0A));
        link.send(&frame).unwrap();
        let mut received = vec![0; frame.len()];
        (&pty.master).read_exact(&mut received).unwrap();
        assert_eq!(received, frame);
    }

    #[test]
    fn a_serial_port_that_stops_draining_fails_sends_instead_of_blocking() {
        let pty = PseudoTerminal::open();
        pty.make_raw();
        let config = serial_config(&pty.slave);
        let link = Link::open(&config).unwrap();
        let frame = Encoder::new(&config, false).encode(&[RobotCommand::stop(1); 16], 0.0);
        // Nobody reads the master end: the terminal's buffer fills and the sends must fail
        // (would block, or a short write) rather than stall the caller.
        let failed_after = (0..100_000).find(|_| link.send(&frame).is_err());
        assert!(failed_after.is_some(), "a full port never reported an error");
    }
}
