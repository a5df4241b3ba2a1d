//! The event loop: a WaitSet over the stage's inputs, sockets, deadlines and timers.

use crate::ports::{Frame, Input};
use crate::{clock, Runtime, RuntimeError};
use iceoryx2::port::listener::Listener;
use iceoryx2::prelude::{
    CallbackProgression, FileDescriptor, FileDescriptorBased, SynchronousMultiplexing, WaitSetBuilder,
};
use iceoryx2::service::ipc::Service;
use iceoryx2::waitset::WaitSetRunResult;
use ipc_types::{StageState, StatusFrame};
use std::os::fd::{AsRawFd, RawFd};
use std::time::Duration;

/// How often a stage publishes its heartbeat.
pub const HEARTBEAT_PERIOD: Duration = Duration::from_millis(50);

/// What woke the stage. `E` is the stage's own closed enum of inputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wake<E> {
    /// New frames on an input, or a readable socket.
    Input(E),
    /// An input with a deadline stayed silent for longer than its deadline.
    Missed(E),
    /// The time the stage asked to be woken at has come.
    Timer,
}

/// A stage: a value stepped with the current time and its newest inputs.
pub trait Stage {
    type Event: Copy;
    /// Called once before the loop; returns the time (ns) of a first [`Wake::Timer`], if any.
    fn start(&mut self, _now_ns: u64) -> Option<u64> {
        None
    }
    /// Handles a wake-up at monotonic time `now_ns`. Returns the time (ns) at which the stage
    /// wants a [`Wake::Timer`] if nothing else wakes it first; `None` keeps a pending timer.
    fn on_wake(&mut self, wake: Wake<Self::Event>, now_ns: u64) -> Option<u64>;
    /// Fills the stage's counters into its heartbeat and says how it is doing.
    fn status(&self, status: &mut StatusFrame) -> StageState;
    /// Called once after SIGTERM/SIGINT, before the process exits.
    fn on_shutdown(&mut self, _now_ns: u64) {}
}

trait Wakeable {
    fn listener(&self) -> &Listener<Service>;
    fn acknowledge(&self);
}

impl<T: Frame> Wakeable for Input<T> {
    fn listener(&self) -> &Listener<Service> {
        &self.listener
    }
    fn acknowledge(&self) {
        Input::acknowledge(self)
    }
}

enum Source<'a> {
    Input(&'a dyn Wakeable),
    Socket(RawFd),
}

/// Something the stage sleeps on, tagged with the stage's event value.
pub struct Wait<'a, E> {
    source: Source<'a>,
    event: E,
    deadline: Option<Duration>,
}

impl<'a, E: Copy> Wait<'a, E> {
    /// Wake when frames arrive on `input`.
    pub fn input<T: Frame>(input: &'a Input<T>, event: E) -> Self {
        Wait {
            source: Source::Input(input),
            event,
            deadline: None,
        }
    }

    /// Wake when `socket` is readable.
    pub fn socket(socket: &'a impl AsRawFd, event: E) -> Self {
        Wait {
            source: Source::Socket(socket.as_raw_fd()),
            event,
            deadline: None,
        }
    }

    /// Also wake with [`Wake::Missed`] when nothing arrived for `deadline`.
    pub fn with_deadline(mut self, deadline: Duration) -> Self {
        self.deadline = Some(deadline);
        self
    }
}

/// A socket's descriptor as the WaitSet wants it (borrowed, not closed on drop).
#[derive(Debug)]
struct SocketFd(FileDescriptor);
impl FileDescriptorBased for SocketFd {
    fn file_descriptor(&self) -> &FileDescriptor {
        &self.0
    }
}
impl SynchronousMultiplexing for SocketFd {}

enum Fired {
    Heartbeat,
    Event(usize),
    Missed(usize),
}

impl Runtime {
    /// Runs the stage until SIGTERM/SIGINT. Never busy-waits: between wake-ups the process
    /// sleeps in the WaitSet.
    pub fn run<S: Stage>(&self, waits: &[Wait<'_, S::Event>], stage: &mut S) -> Result<(), RuntimeError> {
        let waitset = WaitSetBuilder::new()
            .create::<Service>()
            .map_err(|e| RuntimeError::ipc("create waitset", e))?;
        let sockets: Vec<Option<SocketFd>> = waits
            .iter()
            .map(|w| match w.source {
                Source::Socket(fd) => FileDescriptor::non_owning_new(fd).map(SocketFd),
                Source::Input(_) => None,
            })
            .collect();
        let mut guards = Vec::with_capacity(waits.len());
        for (wait, socket) in waits.iter().zip(&sockets) {
            let guard = match (&wait.source, socket, wait.deadline) {
                (Source::Input(i), _, Some(d)) => waitset.attach_deadline(i.listener(), d),
                (Source::Input(i), _, None) => waitset.attach_notification(i.listener()),
                (Source::Socket(_), Some(fd), Some(d)) => waitset.attach_deadline(fd, d),
                (Source::Socket(_), Some(fd), None) => waitset.attach_notification(fd),
                (Source::Socket(fd), None, _) => {
                    return Err(RuntimeError::Ipc(format!("invalid socket descriptor {fd}")))
                }
            }
            .map_err(|e| RuntimeError::ipc("attach to waitset", e))?;
            guards.push(guard);
        }
        let heartbeat = waitset
            .attach_interval(HEARTBEAT_PERIOD)
            .map_err(|e| RuntimeError::ipc("attach heartbeat", e))?;

        let mut state = StageState::Starting;
        self.publish_status(state, |_| {});
        let mut timer: Option<u64> = stage.start(clock::now_ns());
        let mut fired = Vec::with_capacity(waits.len() + 1);
        let mut orphaned = false;
        loop {
            let now = clock::now_ns();
            if timer.is_some_and(|t| now >= t) {
                timer = stage.on_wake(Wake::Timer, now);
            }
            let timeout = timer.map_or(Duration::MAX, |t| {
                Duration::from_nanos(t.saturating_sub(clock::now_ns()))
            });
            fired.clear();
            let result = waitset
                .wait_and_process_once_with_timeout(
                    |id| {
                        if id.has_event_from(&heartbeat) {
                            fired.push(Fired::Heartbeat);
                        }
                        for (i, guard) in guards.iter().enumerate() {
                            if id.has_event_from(guard) {
                                fired.push(Fired::Event(i));
                            } else if id.has_missed_deadline(guard) {
                                fired.push(Fired::Missed(i));
                            }
                        }
                        CallbackProgression::Continue
                    },
                    timeout,
                )
                .map_err(|e| RuntimeError::ipc("wait", e))?;
            for f in &fired {
                let now = clock::now_ns();
                let wanted = match *f {
                    Fired::Heartbeat => {
                        if self.orphaned() {
                            tracing::warn!("the supervisor is gone: stopping");
                            orphaned = true;
                        }
                        self.publish_status(state, |s| state = stage.status(s));
                        None
                    }
                    Fired::Event(i) => {
                        if let Source::Input(input) = &waits[i].source {
                            input.acknowledge();
                        }
                        stage.on_wake(Wake::Input(waits[i].event), now)
                    }
                    Fired::Missed(i) => stage.on_wake(Wake::Missed(waits[i].event), now),
                };
                if let Some(t) = wanted {
                    timer = Some(timer.map_or(t, |old| old.min(t)));
                }
            }
            match result {
                WaitSetRunResult::TerminationRequest | WaitSetRunResult::StopRequest => break,
                WaitSetRunResult::Interrupt | WaitSetRunResult::AllEventsHandled if orphaned => break,
                WaitSetRunResult::Interrupt | WaitSetRunResult::AllEventsHandled => {}
            }
        }
        stage.on_shutdown(clock::now_ns());
        self.publish_status(StageState::Stopping, |s| {
            stage.status(s);
        });
        Ok(())
    }
}
