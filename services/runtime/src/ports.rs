//! Typed publish-subscribe ports with the event service beside them.

use crate::RuntimeError;
use iceoryx2::node::Node;
use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::{ServiceName, ZeroCopySend};
use iceoryx2::service::ipc::Service;
use ipc_types::frames::FrameHeader;
use ipc_types::Topic;
use std::cell::Cell;
use std::fmt::Debug;
use std::time::Duration;

/// A frame type that can travel on a topic.
pub trait Frame: Debug + Copy + ZeroCopySend + 'static {}
impl<T: Debug + Copy + ZeroCopySend + 'static> Frame for T {}

// Enough for a restart or two before the supervisor's cleanup frees a dead process's slots.
const MAX_PUBLISHERS: usize = 4;
const MAX_SUBSCRIBERS: usize = 12;
const MAX_NODES: usize = 24;
const OPEN_ATTEMPTS: u32 = 20;

/// Retries an open: a concurrent cleanup of a dead process can leave a service briefly
/// half-removed ("corrupted" or "marked for destruction").
fn with_retry<T, E: Debug>(what: &str, mut open: impl FnMut() -> Result<T, E>) -> Result<T, RuntimeError> {
    let mut last = None;
    for attempt in 0..OPEN_ATTEMPTS {
        match open() {
            Ok(v) => return Ok(v),
            Err(e) => {
                last = Some(e);
                std::thread::sleep(Duration::from_millis(2 << attempt.min(5)));
            }
        }
    }
    Err(RuntimeError::ipc(what, last))
}

fn service_name(topic: Topic) -> Result<ServiceName, RuntimeError> {
    ServiceName::new(&topic.service_name()).map_err(|e| RuntimeError::ipc("service name", e))
}

fn open_event(
    node: &Node<Service>,
    topic: Topic,
) -> Result<iceoryx2::service::port_factory::event::PortFactory<Service>, RuntimeError> {
    let name = service_name(topic)?;
    with_retry("open event service", || {
        node.service_builder(&name)
            .event()
            .max_notifiers(MAX_PUBLISHERS)
            .max_listeners(MAX_SUBSCRIBERS)
            .max_nodes(MAX_NODES)
            .open_or_create()
    })
}

fn open_pubsub<T: Frame>(
    node: &Node<Service>,
    topic: Topic,
) -> Result<iceoryx2::service::port_factory::publish_subscribe::PortFactory<Service, T, ()>, RuntimeError> {
    let name = service_name(topic)?;
    with_retry("open publish-subscribe service", || {
        node.service_builder(&name)
            .publish_subscribe::<T>()
            .history_size(1)
            .subscriber_max_buffer_size(topic.subscriber_buffer())
            .subscriber_max_borrowed_samples(2)
            .enable_safe_overflow(true)
            .max_publishers(MAX_PUBLISHERS)
            .max_subscribers(MAX_SUBSCRIBERS)
            .max_nodes(MAX_NODES)
            .open_or_create()
    })
}

/// A subscription: frames plus the listener that wakes the stage when they arrive.
pub struct Input<T: Frame> {
    pub topic: Topic,
    subscriber: Subscriber<Service, T, ()>,
    pub(crate) listener: Listener<Service>,
    received: Cell<u64>,
}

impl<T: Frame> Input<T> {
    /// Consumes the pending wake-ups of the listener (so the WaitSet sleeps again).
    pub(crate) fn acknowledge(&self) {
        let _ = self.listener.try_wait(|_| {});
    }

    /// Every pending frame, oldest first.
    pub fn drain(&self, mut f: impl FnMut(&T)) {
        loop {
            match self.subscriber.receive() {
                Ok(Some(sample)) => {
                    self.received.set(self.received.get() + 1);
                    f(sample.payload());
                }
                Ok(None) => break,
                Err(e) => {
                    tracing::warn!(topic = ?self.topic, "receive failed: {e:?}");
                    break;
                }
            }
        }
    }

    /// The newest pending frame, dropping older ones.
    pub fn latest(&self) -> Option<T> {
        let mut newest = None;
        self.drain(|f| newest = Some(*f));
        newest
    }

    /// Frames received since start.
    pub fn received(&self) -> u64 {
        self.received.get()
    }
}

/// A publisher with the notifier that wakes the subscribers.
pub struct Output<T: Frame> {
    pub topic: Topic,
    publisher: Publisher<Service, T, ()>,
    notifier: Notifier<Service>,
    seq: Cell<u64>,
}

impl<T: Frame> Output<T> {
    /// Publishes the frame built from its header (sequence number and times filled in) and
    /// wakes the subscribers. Failures are logged: a consumer's trouble never stops a producer.
    pub fn publish(&self, origin_ns: u64, build: impl FnOnce(FrameHeader) -> T) -> u64 {
        let seq = self.seq.get() + 1;
        self.seq.set(seq);
        let header = FrameHeader {
            seq,
            origin_ns,
            publish_ns: crate::clock::now_ns(),
        };
        let frame = build(header);
        match self.publisher.loan_uninit() {
            Ok(sample) => {
                if let Err(e) = sample.write_payload(frame).send() {
                    tracing::warn!(topic = ?self.topic, "send failed: {e:?}");
                }
            }
            Err(e) => tracing::warn!(topic = ?self.topic, "loan failed: {e:?}"),
        }
        if let Err(e) = self.notifier.notify() {
            tracing::debug!(topic = ?self.topic, "notify failed: {e:?}");
        }
        seq
    }

    /// Frames published since start.
    pub fn published(&self) -> u64 {
        self.seq.get()
    }
}

pub(crate) fn open_input<T: Frame>(node: &Node<Service>, topic: Topic) -> Result<Input<T>, RuntimeError> {
    let service = open_pubsub::<T>(node, topic)?;
    let subscriber = with_retry("create subscriber", || service.subscriber_builder().create())?;
    let listener = with_retry("create listener", || {
        open_event(node, topic)?
            .listener_builder()
            .create()
            .map_err(|e| RuntimeError::ipc("listener", e))
    })?;
    Ok(Input {
        topic,
        subscriber,
        listener,
        received: Cell::new(0),
    })
}

pub(crate) fn open_output<T: Frame>(node: &Node<Service>, topic: Topic) -> Result<Output<T>, RuntimeError> {
    let service = open_pubsub::<T>(node, topic)?;
    let publisher = with_retry("create publisher", || service.publisher_builder().create())?;
    let notifier = with_retry("create notifier", || {
        open_event(node, topic)?
            .notifier_builder()
            .create()
            .map_err(|e| RuntimeError::ipc("notifier", e))
    })?;
    Ok(Output {
        topic,
        publisher,
        notifier,
        seq: Cell::new(0),
    })
}
