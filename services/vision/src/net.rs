//! The one piece of I/O in the library: opening the UDP sockets the process reads, so that the
//! multicast join (the most common failure on a field PC) is tested as the process does it.

use std::io;
use std::net::{Ipv4Addr, SocketAddr, UdpSocket};

/// Binds a non-blocking socket and joins its multicast `group` on `interface` (the IPv4 address
/// of the network interface), with an error that names both when the join fails. Without a
/// group the socket is a plain unicast one; a group without an interface is refused, since the
/// kernel's choice of interface is the usual reason for a silent vision stage.
pub fn open_socket(bind: SocketAddr, group: Option<Ipv4Addr>, interface: Option<Ipv4Addr>) -> io::Result<UdpSocket> {
    let socket =
        bind_socket(bind, group.is_some()).map_err(|e| io::Error::new(e.kind(), format!("cannot bind {bind}: {e}")))?;
    match (group, interface) {
        (Some(group), Some(interface)) => {
            socket.join_multicast_v4(&group, &interface).map_err(|e| {
                io::Error::new(
                    e.kind(),
                    format!("cannot join multicast group {group} on interface {interface}: {e}"),
                )
            })?;
        }
        (Some(group), None) => {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("multicast group {group} on {bind} needs an interface (multicast_interface)"),
            ));
        }
        (None, _) => {}
    }
    socket.set_nonblocking(true)?;
    Ok(socket)
}

/// A multicast listener shares its port (SO_REUSEADDR): two stacks on one machine, or a stack
/// and a log recorder, all hear the same group. A unicast port stays exclusive, so that two
/// processes configured onto one port fail loudly instead of splitting the packets.
fn bind_socket(bind: SocketAddr, shared: bool) -> io::Result<UdpSocket> {
    if !shared {
        return UdpSocket::bind(bind);
    }
    let socket = socket2::Socket::new(socket2::Domain::for_address(bind), socket2::Type::DGRAM, None)?;
    socket.set_reuse_address(true)?;
    socket.bind(&bind.into())?;
    Ok(socket.into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_unicast_socket_needs_no_interface_and_does_not_block() {
        let socket = open_socket(SocketAddr::from((Ipv4Addr::LOCALHOST, 0)), None, None).unwrap();
        let mut buffer = [0; 16];
        let e = socket.recv_from(&mut buffer).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::WouldBlock);
    }

    #[test]
    fn a_group_without_an_interface_is_refused_with_its_name() {
        let group = Ipv4Addr::new(224, 5, 23, 2);
        let e = open_socket(SocketAddr::from((Ipv4Addr::LOCALHOST, 0)), Some(group), None).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        assert!(e.to_string().contains("224.5.23.2"), "{e}");
    }

    #[test]
    fn a_bind_failure_names_the_address() {
        let taken = UdpSocket::bind((Ipv4Addr::LOCALHOST, 0)).unwrap();
        let address = taken.local_addr().unwrap();
        let e = open_socket(address, None, None).unwrap_err();
        assert!(e.to_string().contains(&address.to_string()), "{e}");
    }
}
