//! Multicast reception as on a field PC, rehearsed in a private network namespace: the test
//! binary runs itself again in a new user and network namespace (the `unshare -rn` syscalls: a
//! user namespace makes it work unprivileged, no tool is needed), where only a loopback
//! interface exists, so nothing joined or sent here can reach any network. Where no namespace
//! can be made, the tests fail and say why: a test that cannot run does not pass.

use prost::Message;
use proto::vision::{SslDetectionBall, SslDetectionFrame, SslDetectionRobot, SslWrapperPacket};
use std::ffi::CString;
use std::net::{Ipv4Addr, SocketAddr, UdpSocket};
use std::os::fd::AsRawFd;
use std::os::unix::process::CommandExt;
use std::process::Command;
use std::time::Duration;

/// Set in the re-executed test binary: the test runs its body inside the namespace.
const INSIDE: &str = "SSL_TEST_INSIDE_NETWORK_NAMESPACE";
const GROUP: Ipv4Addr = Ipv4Addr::new(224, 5, 23, 2);
const PORT: u16 = 10006;

/// Writes `content` to `path` with raw system calls (safe between fork and exec).
fn write_file(path: &CString, content: &[u8]) -> std::io::Result<()> {
    // SAFETY: open/write/close on a NUL-terminated path and a borrowed buffer.
    unsafe {
        let fd = libc::open(path.as_ptr(), libc::O_WRONLY);
        if fd < 0 {
            return Err(std::io::Error::last_os_error());
        }
        let written = libc::write(fd, content.as_ptr().cast(), content.len());
        libc::close(fd);
        if written != content.len() as isize {
            return Err(std::io::Error::last_os_error());
        }
    }
    Ok(())
}

/// Runs the test `name` of this binary again inside a new user and network namespace and
/// asserts that it ran there and passed.
fn run_in_private_network_namespace(name: &str) {
    let exe = std::env::current_exe().expect("the test binary");
    // Prepared before the fork: the child may not allocate.
    // SAFETY: getuid/getgid have no preconditions.
    let (uid, gid) = unsafe { (libc::getuid(), libc::getgid()) };
    let files = [
        (CString::new("/proc/self/setgroups").unwrap(), b"deny".to_vec()),
        (
            CString::new("/proc/self/uid_map").unwrap(),
            format!("0 {uid} 1").into_bytes(),
        ),
        (
            CString::new("/proc/self/gid_map").unwrap(),
            format!("0 {gid} 1").into_bytes(),
        ),
    ];
    let mut command = Command::new(&exe);
    command
        .args(["--exact", name, "--nocapture", "--test-threads=1"])
        .env(INSIDE, "1");
    // SAFETY: only system calls between fork and exec.
    unsafe {
        command.pre_exec(move || {
            if libc::unshare(libc::CLONE_NEWUSER | libc::CLONE_NEWNET) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            // Root inside the namespace: allowed to configure its own network.
            for (path, content) in &files {
                write_file(path, content)?;
            }
            Ok(())
        });
    }
    let out = command.output().unwrap_or_else(|e| {
        panic!(
            "cannot make a private user and network namespace ({e}); user namespaces may be disabled \
             (sysctl user.max_user_namespaces, kernel.unprivileged_userns_clone)"
        )
    });
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    print!("{stdout}");
    assert!(
        out.status.success(),
        "{name} failed inside the namespace ({}):\n{stdout}\n{stderr}",
        out.status
    );
    // An exact filter that matched nothing would pass too.
    assert!(
        stdout.contains("1 passed"),
        "{name} did not run inside the namespace:\n{stdout}"
    );
}

fn inside() -> bool {
    std::env::var_os(INSIDE).is_some()
}

/// The namespace's loopback interface up (SIOCSIFFLAGS, as `ip link set lo up` does).
fn loopback_for_multicast() {
    // SAFETY: an ioctl on a socket we own, with an `ifreq` we own and whose name is "lo".
    unsafe {
        let socket = libc::socket(libc::AF_INET, libc::SOCK_DGRAM, 0);
        assert!(socket >= 0, "socket: {}", std::io::Error::last_os_error());
        let mut request: libc::ifreq = std::mem::zeroed();
        for (dst, src) in request.ifr_name.iter_mut().zip(b"lo\0") {
            *dst = *src as libc::c_char;
        }
        assert_eq!(
            libc::ioctl(socket, libc::SIOCGIFFLAGS, &mut request),
            0,
            "SIOCGIFFLAGS lo"
        );
        request.ifr_ifru.ifru_flags |= libc::IFF_UP as libc::c_short;
        let up = libc::ioctl(socket, libc::SIOCSIFFLAGS, &request);
        let error = std::io::Error::last_os_error();
        libc::close(socket);
        assert_eq!(up, 0, "bringing lo up in the namespace: {error}");
    }
}

/// std has no `set_multicast_if_v4`: IP_MULTICAST_IF chooses the interface multicast leaves on.
fn set_multicast_if_v4(socket: &UdpSocket, interface: Ipv4Addr) {
    let address = libc::in_addr {
        s_addr: u32::from_ne_bytes(interface.octets()),
    };
    // SAFETY: the descriptor is a live UDP socket owned by `socket`, and the option value is an
    // `in_addr` whose size is passed along.
    let result = unsafe {
        libc::setsockopt(
            socket.as_raw_fd(),
            libc::IPPROTO_IP,
            libc::IP_MULTICAST_IF,
            (&address as *const libc::in_addr).cast(),
            std::mem::size_of::<libc::in_addr>() as libc::socklen_t,
        )
    };
    assert_eq!(
        result,
        0,
        "IP_MULTICAST_IF {interface}: {}",
        std::io::Error::last_os_error()
    );
}

fn packet() -> SslWrapperPacket {
    SslWrapperPacket {
        detection: Some(SslDetectionFrame {
            frame_number: 42,
            t_capture: 1234.5,
            t_sent: 1234.504,
            camera_id: 3,
            balls: vec![SslDetectionBall {
                confidence: 0.9,
                area: None,
                x: 250.0,
                y: -500.0,
                z: None,
                pixel_x: 0.0,
                pixel_y: 0.0,
            }],
            robots_yellow: vec![],
            robots_blue: vec![SslDetectionRobot {
                confidence: 0.95,
                robot_id: Some(4),
                x: -1500.0,
                y: 750.0,
                orientation: Some(1.0),
                pixel_x: 0.0,
                pixel_y: 0.0,
                height: None,
            }],
            t_capture_camera: None,
        }),
        geometry: None,
        source: None,
    }
}

#[test]
fn a_joined_vision_group_on_loopback_receives_what_is_sent_to_it() {
    if !inside() {
        return run_in_private_network_namespace("a_joined_vision_group_on_loopback_receives_what_is_sent_to_it");
    }
    loopback_for_multicast();
    let bind = SocketAddr::from((Ipv4Addr::UNSPECIFIED, PORT));
    let socket = vision::net::open_socket(bind, Some(GROUP), Some(Ipv4Addr::LOCALHOST)).expect("join on loopback");
    // A second listener on the same group and port (a second stack, a recorder) is allowed.
    let second =
        vision::net::open_socket(bind, Some(GROUP), Some(Ipv4Addr::LOCALHOST)).expect("the group port is shared");
    // The process polls a non-blocking socket; here a timeout bounds the wait instead.
    for s in [&socket, &second] {
        s.set_nonblocking(false).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    }

    let sender = UdpSocket::bind((Ipv4Addr::LOCALHOST, 0)).unwrap();
    set_multicast_if_v4(&sender, Ipv4Addr::LOCALHOST);
    sender.set_multicast_loop_v4(true).unwrap();
    let sent = packet().encode_to_vec();
    sender.send_to(&sent, (GROUP, PORT)).unwrap();

    let mut buffer = vec![0; 65_536];
    let (n, from) = socket
        .recv_from(&mut buffer)
        .expect("the packet sent to the group arrives");
    assert_eq!(from, sender.local_addr().unwrap());
    assert_eq!(&buffer[..n], &sent[..]);
    let mut copy = vec![0; 65_536];
    let (m, _) = second
        .recv_from(&mut copy)
        .expect("the second listener hears the group too");
    assert_eq!(&copy[..m], &sent[..]);
    let decoded = vision::decode_vision(&buffer[..n], 7.0, 65_000).expect("decodes");
    let d = decoded.detection.expect("detections");
    assert_eq!(
        (d.camera_id, d.frame_number, d.t_capture, d.received),
        (3, 42, 1234.5, 7.0)
    );
    assert_eq!(d.balls.len(), 1);
    assert!((d.balls[0].pos - domain::Vec2::new(0.25, -0.5)).norm() < 1e-9);
    assert_eq!(d.blue.len(), 1);
    assert_eq!(d.blue[0].id, 4);
    assert!((d.blue[0].pos - domain::Vec2::new(-1.5, 0.75)).norm() < 1e-9);
    assert!(d.yellow.is_empty());
}

#[test]
fn joining_on_an_interface_that_does_not_exist_names_the_group_and_the_interface() {
    if !inside() {
        return run_in_private_network_namespace(
            "joining_on_an_interface_that_does_not_exist_names_the_group_and_the_interface",
        );
    }
    loopback_for_multicast();
    // No interface of the namespace has this address: the join fails and nothing is sent.
    let missing = Ipv4Addr::new(10, 255, 255, 1);
    let bind = SocketAddr::from((Ipv4Addr::UNSPECIFIED, PORT));
    let error = vision::net::open_socket(bind, Some(GROUP), Some(missing)).expect_err("no such interface");
    let message = error.to_string();
    println!("{message}");
    assert!(
        message.contains("224.5.23.2") && message.contains("10.255.255.1"),
        "the error names the group and the interface: {message}"
    );
}
