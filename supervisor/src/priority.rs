//! Scheduling priority for the stack: on a field PC that also runs a viewer, a recorder or a
//! build, the 60 Hz loop should win the CPU. The supervisor lowers its own nice value (its
//! children inherit it) and can put a process under the real-time FIFO policy.

/// Why the OS refused a priority.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PriorityError {
    #[error(
        "cannot set nice {nice}: {reason}; the stack runs at nice {current}, and a busy machine can delay it \
         (run as root, grant CAP_SYS_NICE, allow it with RLIMIT_NICE (`ulimit -e`), or set `supervisor.nice = {current}`)"
    )]
    Nice { nice: i32, current: i32, reason: String },
    #[error(
        "cannot put pid {pid} under SCHED_FIFO priority {priority}: {reason} (run as root, grant CAP_SYS_NICE, \
         allow it with RLIMIT_RTPRIO (`ulimit -r`), or remove `realtime_priority`)"
    )]
    Realtime { pid: u32, priority: u8, reason: String },
}

fn current_nice() -> i32 {
    // SAFETY: getpriority(2) reads the calling thread's nice value; errno is cleared first
    // because -1 is a valid nice value.
    unsafe {
        *libc::__errno_location() = 0;
        libc::getpriority(libc::PRIO_PROCESS, 0)
    }
}

/// Lowers this process's nice value to `nice` (never raises it: a supervisor started with
/// `nice -n -15` keeps that). Processes spawned afterwards inherit it. Returns the nice value
/// in force.
pub fn lower_own_nice(nice: i32) -> Result<i32, PriorityError> {
    let current = current_nice();
    if current <= nice {
        return Ok(current);
    }
    // SAFETY: setpriority(2) on the calling thread, which spawns every child.
    let rc = unsafe { libc::setpriority(libc::PRIO_PROCESS, 0, nice) };
    if rc == 0 {
        Ok(nice)
    } else {
        Err(PriorityError::Nice {
            nice,
            current,
            reason: std::io::Error::last_os_error().to_string(),
        })
    }
}

/// Puts a process under SCHED_FIFO with `priority` (1-99).
pub fn set_realtime(pid: u32, priority: u8) -> Result<(), PriorityError> {
    let param = libc::sched_param {
        sched_priority: priority as i32,
    };
    // SAFETY: sched_setscheduler(2) on a child we spawned, with a valid parameter struct.
    let rc = unsafe { libc::sched_setscheduler(pid as i32, libc::SCHED_FIFO, &param) };
    if rc == 0 {
        Ok(())
    } else {
        Err(PriorityError::Realtime {
            pid,
            priority,
            reason: std::io::Error::last_os_error().to_string(),
        })
    }
}
