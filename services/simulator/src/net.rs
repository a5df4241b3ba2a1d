//! The simulator on the network: UDP sockets for the camera, referee and control streams, the
//! real-time loop that steps the [`Simulator`] to a clock the caller provides ([`RealTime`]),
//! and the lockstep loop that steps it once per command of our team ([`Lockstep`]).

use crate::simulator::{Simulator, SimulatorSetup};
use anyhow::{bail, Context};
use proto::Message;
use stack_config::{SimulatorConfig, TeamColor};
use std::io::ErrorKind;
use std::net::{Ipv4Addr, SocketAddr, UdpSocket};
use std::os::fd::AsRawFd;
use std::time::{Duration, Instant};

/// Largest datagram accepted on the control sockets.
const MAX_DATAGRAM: usize = 65_536;
/// The wall clock may run ahead of the simulation by at most this much per loop turn; beyond
/// it (a stalled machine) the simulation skips time instead of racing to catch up.
const MAX_CATCH_UP_S: f64 = 0.1;
/// A lockstep wait returns at least this often, so that the caller can look at its stop flag.
const MAX_LOCKSTEP_WAIT: Duration = Duration::from_millis(100);

/// Checks that nothing sent to `target` can leave the machine by accident: loopback, or a
/// multicast group sent on an explicitly configured interface.
pub fn check_target(target: SocketAddr, multicast_interface: Option<Ipv4Addr>) -> anyhow::Result<()> {
    match target.ip() {
        ip if ip.is_loopback() => Ok(()),
        std::net::IpAddr::V4(group) if group.is_multicast() => match multicast_interface {
            Some(_) => Ok(()),
            None => bail!("{target} is multicast but no simulator.multicast_interface is configured"),
        },
        _ => bail!("{target} is neither loopback nor multicast: refusing to send off the machine"),
    }
}

/// One socket per stream.
#[derive(Debug)]
pub struct Sockets {
    sender: UdpSocket,
    blue_control: UdpSocket,
    yellow_control: UdpSocket,
    simulator_control: UdpSocket,
    grsim: Option<UdpSocket>,
    operator: Option<UdpSocket>,
    vision_target: SocketAddr,
    referee_target: SocketAddr,
}

impl Sockets {
    /// Binds the control sockets (nonblocking) and a sender for the outgoing streams.
    pub fn open(config: &SimulatorConfig) -> anyhow::Result<Sockets> {
        check_target(config.vision_target, config.multicast_interface)?;
        check_target(config.referee_target, config.multicast_interface)?;
        let bind = |address: SocketAddr, what: &str| -> anyhow::Result<UdpSocket> {
            let socket = UdpSocket::bind(address).with_context(|| format!("cannot bind {what} on {address}"))?;
            socket.set_nonblocking(true)?;
            Ok(socket)
        };
        let any_multicast = [config.vision_target, config.referee_target]
            .iter()
            .any(|t| t.ip().is_multicast());
        let sender_address = match (any_multicast, config.multicast_interface) {
            (true, Some(interface)) => SocketAddr::from((interface, 0)),
            _ => SocketAddr::from(([127, 0, 0, 1], 0)),
        };
        let sender =
            UdpSocket::bind(sender_address).with_context(|| format!("cannot bind sender on {sender_address}"))?;
        if let (true, Some(interface)) = (any_multicast, config.multicast_interface) {
            set_multicast_interface(&sender, interface)?;
            sender.set_multicast_ttl_v4(1)?;
            sender.set_multicast_loop_v4(true)?;
        }
        Ok(Sockets {
            sender,
            blue_control: bind(config.blue_control_bind, "blue robot control")?,
            yellow_control: bind(config.yellow_control_bind, "yellow robot control")?,
            simulator_control: bind(config.control_bind, "simulator control")?,
            grsim: config
                .grsim_bind
                .map(|address| bind(address, "grSim commands"))
                .transpose()?,
            operator: config
                .operator_bind
                .map(|address| bind(address, "operator requests"))
                .transpose()?,
            vision_target: config.vision_target,
            referee_target: config.referee_target,
        })
    }

    /// Reads every waiting control datagram, applies it and answers the sender.
    pub fn serve_control(&self, simulator: &mut Simulator) -> anyhow::Result<()> {
        self.serve_control_except(simulator, None)
    }

    /// Like [`Sockets::serve_control`], but leaves the robot control of team `except` waiting.
    fn serve_control_except(&self, simulator: &mut Simulator, except: Option<TeamColor>) -> anyhow::Result<()> {
        let mut buffer = vec![0u8; MAX_DATAGRAM];
        for (socket, team) in [
            (&self.blue_control, TeamColor::Blue),
            (&self.yellow_control, TeamColor::Yellow),
        ] {
            if except == Some(team) {
                continue;
            }
            while let Some((len, from)) = receive(socket, &mut buffer)? {
                match proto::sim::RobotControl::decode(&buffer[..len]) {
                    Ok(control) => {
                        let response = simulator.apply_robot_control(team, &control);
                        reply(socket, &response.encode_to_vec(), from);
                    }
                    Err(e) => tracing::debug!(%from, "undecodable RobotControl: {e}"),
                }
            }
        }
        while let Some((len, from)) = receive(&self.simulator_control, &mut buffer)? {
            match proto::sim::SimulatorCommand::decode(&buffer[..len]) {
                Ok(command) => {
                    let response = simulator.apply_simulator_command(&command);
                    reply(&self.simulator_control, &response.encode_to_vec(), from);
                }
                Err(e) => tracing::debug!(%from, "undecodable SimulatorCommand: {e}"),
            }
        }
        if let Some(socket) = &self.grsim {
            while let Some((len, from)) = receive(socket, &mut buffer)? {
                match proto::grsim::GrSimPacket::decode(&buffer[..len]) {
                    Ok(packet) => simulator.apply_grsim_packet(&packet),
                    Err(e) => tracing::debug!(%from, "undecodable grSim packet: {e}"),
                }
            }
        }
        if let Some(socket) = &self.operator {
            while let Some((len, from)) = receive(socket, &mut buffer)? {
                let text = String::from_utf8_lossy(&buffer[..len]);
                let answer = match crate::OperatorRequest::parse(&text) {
                    Ok(request) => {
                        tracing::info!(?request, "operator request");
                        simulator.operator_request(request);
                        "ok".to_string()
                    }
                    Err(e) => format!("error: {e}"),
                };
                reply(socket, answer.as_bytes(), from);
            }
        }
        Ok(())
    }

    /// The next decodable `RobotControl` waiting on the control socket of `team`, with its
    /// sender (undecodable datagrams before it are dropped).
    fn receive_robot_control(&self, team: TeamColor) -> anyhow::Result<Option<(proto::sim::RobotControl, SocketAddr)>> {
        let socket = self.robot_control(team);
        let mut buffer = vec![0u8; MAX_DATAGRAM];
        while let Some((len, from)) = receive(socket, &mut buffer)? {
            match proto::sim::RobotControl::decode(&buffer[..len]) {
                Ok(control) => return Ok(Some((control, from))),
                Err(e) => tracing::debug!(%from, "undecodable RobotControl: {e}"),
            }
        }
        Ok(None)
    }

    fn robot_control(&self, team: TeamColor) -> &UdpSocket {
        match team {
            TeamColor::Blue => &self.blue_control,
            TeamColor::Yellow => &self.yellow_control,
        }
    }

    /// Sleeps until a control socket has a datagram (or an error) waiting, a signal arrives,
    /// or `timeout` (rounded up to whole milliseconds) has passed.
    fn wait_readable(&self, timeout: Duration) -> anyhow::Result<()> {
        let mut fds: Vec<libc::pollfd> = [&self.blue_control, &self.yellow_control, &self.simulator_control]
            .into_iter()
            .chain(self.grsim.as_ref())
            .chain(self.operator.as_ref())
            .map(|socket| libc::pollfd {
                fd: socket.as_raw_fd(),
                events: libc::POLLIN,
                revents: 0,
            })
            .collect();
        let timeout_ms = timeout.as_nanos().div_ceil(1_000_000).min(i32::MAX as u128) as libc::c_int;
        // SAFETY: `fds` is a live array of `fds.len()` pollfd entries for sockets owned by self.
        let result = unsafe { libc::poll(fds.as_mut_ptr(), fds.len() as libc::nfds_t, timeout_ms) };
        if result < 0 {
            let error = std::io::Error::last_os_error();
            if error.kind() != ErrorKind::Interrupted {
                return Err(error).context("poll on the control sockets");
            }
        }
        Ok(())
    }

    /// Sends the camera and referee packets that are due.
    pub fn send_due(&self, simulator: &mut Simulator) {
        for packet in simulator.camera_packets() {
            self.send(&packet.encode_to_vec(), self.vision_target);
        }
        if let Some(packet) = simulator.referee_packet() {
            self.send(&packet.encode_to_vec(), self.referee_target);
        }
    }

    fn send(&self, bytes: &[u8], target: SocketAddr) {
        // A receiver that is not up yet refuses loopback datagrams: that is not an error here.
        if let Err(e) = self.sender.send_to(bytes, target) {
            if e.kind() != ErrorKind::ConnectionRefused {
                tracing::debug!(%target, "send failed: {e}");
            }
        }
    }
}

fn receive(socket: &UdpSocket, buffer: &mut [u8]) -> anyhow::Result<Option<(usize, SocketAddr)>> {
    loop {
        match socket.recv_from(buffer) {
            Ok(received) => return Ok(Some(received)),
            Err(e) if e.kind() == ErrorKind::WouldBlock => return Ok(None),
            // An earlier reply to a closed port comes back as an error on Linux: skip it.
            Err(e) if e.kind() == ErrorKind::ConnectionRefused || e.kind() == ErrorKind::Interrupted => continue,
            Err(e) => return Err(e).context("receive on a control socket"),
        }
    }
}

fn reply(socket: &UdpSocket, bytes: &[u8], to: SocketAddr) {
    if let Err(e) = socket.send_to(bytes, to) {
        tracing::debug!(%to, "reply failed: {e}");
    }
}

/// std has no IP_MULTICAST_IF: the outgoing interface of multicast is set with setsockopt.
fn set_multicast_interface(socket: &UdpSocket, interface: Ipv4Addr) -> anyhow::Result<()> {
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
    if result != 0 {
        return Err(std::io::Error::last_os_error()).context(format!("cannot send multicast on {interface}"));
    }
    Ok(())
}

/// The simulator running against a clock: each turn serves the control sockets, steps the
/// simulation up to the clock (scaled by the requested simulation speed) and sends what is due.
pub struct RealTime {
    pub simulator: Simulator,
    sockets: Sockets,
    last_wall: Option<f64>,
}

impl RealTime {
    pub fn open(setup: SimulatorSetup) -> anyhow::Result<RealTime> {
        let sockets = Sockets::open(&setup.simulator)?;
        let seed = setup.simulator.seed;
        Ok(RealTime {
            simulator: Simulator::new(setup, seed),
            sockets,
            last_wall: None,
        })
    }

    /// One turn at wall-clock time `wall` (s, monotonic, any origin).
    pub fn turn(&mut self, wall: f64) -> anyhow::Result<()> {
        self.sockets.serve_control(&mut self.simulator)?;
        let elapsed = self.last_wall.map_or(0.0, |last| (wall - last).max(0.0));
        self.last_wall = Some(wall);
        let scaled = elapsed * self.simulator.simulation_speed();
        if scaled > MAX_CATCH_UP_S {
            tracing::warn!(
                behind_s = scaled,
                "the simulation fell behind the clock; skipping ahead"
            );
        }
        self.simulator.step(scaled.min(MAX_CATCH_UP_S));
        self.sockets.send_due(&mut self.simulator);
        Ok(())
    }
}

/// What the lockstep loop does next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LockstepAction {
    /// A command of our team arrived: apply it, then step one camera period.
    StepOnCommand,
    /// No command came within the timeout: step one camera period without one.
    StepOnTimeout,
    /// Wait at most this long for a command.
    Wait(Duration),
}

/// The lockstep decision, given the wall time since the last step and whether a command of our
/// team is waiting: a command steps at once, and so does the lapse of `timeout` without one.
pub fn lockstep_action(since_last_step: Duration, command_arrived: bool, timeout: Duration) -> LockstepAction {
    if command_arrived {
        LockstepAction::StepOnCommand
    } else if since_last_step >= timeout {
        LockstepAction::StepOnTimeout
    } else {
        LockstepAction::Wait(timeout - since_last_step)
    }
}

/// The simulator driven by our team (`simulator.lockstep`): every `RobotControl` packet of our
/// team advances the simulation by one camera period, and so does `lockstep_timeout_ms` of wall
/// time without one. Camera and referee packets go out as soon as they are due in simulation
/// time; the requested simulation speed is not used.
pub struct Lockstep {
    pub simulator: Simulator,
    sockets: Sockets,
    our_team: TeamColor,
    /// One camera period (s of simulation time).
    period: f64,
    timeout: Duration,
    last_step: Instant,
    steps_on_command: u64,
    steps_on_timeout: u64,
}

impl Lockstep {
    pub fn open(setup: SimulatorSetup) -> anyhow::Result<Lockstep> {
        let sockets = Sockets::open(&setup.simulator)?;
        let config = &setup.simulator;
        let period = 1.0 / config.camera_rate_hz;
        let timeout = Duration::try_from_secs_f64(config.lockstep_timeout_ms * 1e-3).unwrap_or(Duration::MAX);
        let (seed, our_team) = (config.seed, setup.our_team);
        Ok(Lockstep {
            simulator: Simulator::new(setup, seed),
            sockets,
            our_team,
            period,
            timeout,
            last_step: Instant::now(),
            steps_on_command: 0,
            steps_on_timeout: 0,
        })
    }

    /// The simulation time of one step (s): one camera period.
    pub fn period(&self) -> f64 {
        self.period
    }

    pub fn timeout(&self) -> Duration {
        self.timeout
    }

    /// Steps taken for a command of our team so far.
    pub fn steps_on_command(&self) -> u64 {
        self.steps_on_command
    }

    /// Steps taken because no command came within the timeout so far.
    pub fn steps_on_timeout(&self) -> u64 {
        self.steps_on_timeout
    }

    /// One turn: serves the inputs that do not step (the other team, simulator control,
    /// grSim), then either takes one command of our team and steps, steps on the timeout, or
    /// sleeps until input arrives (at most until the timeout, and never long). Returns what it
    /// did.
    pub fn turn(&mut self) -> anyhow::Result<LockstepAction> {
        self.sockets
            .serve_control_except(&mut self.simulator, Some(self.our_team))?;
        let command = self.sockets.receive_robot_control(self.our_team)?;
        let action = lockstep_action(self.last_step.elapsed(), command.is_some(), self.timeout);
        match action {
            LockstepAction::Wait(remaining) => self.sockets.wait_readable(remaining.min(MAX_LOCKSTEP_WAIT))?,
            LockstepAction::StepOnCommand | LockstepAction::StepOnTimeout => {
                if let Some((control, from)) = command {
                    let response = self.simulator.apply_robot_control(self.our_team, &control);
                    reply(
                        self.sockets.robot_control(self.our_team),
                        &response.encode_to_vec(),
                        from,
                    );
                    self.steps_on_command += 1;
                } else {
                    self.steps_on_timeout += 1;
                }
                self.simulator.step(self.period);
                self.sockets.send_due(&mut self.simulator);
                self.last_step = Instant::now();
            }
        }
        Ok(action)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIMEOUT: Duration = Duration::from_millis(50);

    #[test]
    fn a_command_steps_at_once_whatever_the_time() {
        for since in [
            Duration::ZERO,
            Duration::from_millis(10),
            TIMEOUT,
            Duration::from_secs(100),
        ] {
            assert_eq!(lockstep_action(since, true, TIMEOUT), LockstepAction::StepOnCommand);
        }
    }

    #[test]
    fn without_a_command_it_waits_for_the_rest_of_the_timeout() {
        assert_eq!(
            lockstep_action(Duration::ZERO, false, TIMEOUT),
            LockstepAction::Wait(TIMEOUT)
        );
        assert_eq!(
            lockstep_action(Duration::from_millis(20), false, TIMEOUT),
            LockstepAction::Wait(Duration::from_millis(30))
        );
    }

    #[test]
    fn without_a_command_it_steps_once_the_timeout_has_passed() {
        assert_eq!(lockstep_action(TIMEOUT, false, TIMEOUT), LockstepAction::StepOnTimeout);
        assert_eq!(
            lockstep_action(Duration::from_secs(3), false, TIMEOUT),
            LockstepAction::StepOnTimeout
        );
    }
}
