//! The motion process: on every world frame, the newest plan becomes velocity commands.

use crate::{control, Inputs, MotionState};
use domain::{Plan, World};
use ipc_types::{Checked, CommandFrame, PlanFrame, StageId, StageState, StatusFrame, Topic, WorldFrame};
use runtime::{clock, Input, Output, Runtime, RuntimeError, Stage, Wait, Wake};
use stack_config::MotionConfig;

pub fn main() -> std::process::ExitCode {
    runtime::main(StageId::Motion, run)
}

#[derive(Debug, Clone, Copy)]
enum Source {
    World,
}

fn run(rt: &Runtime) -> Result<(), RuntimeError> {
    let world = rt.subscribe::<WorldFrame>(Topic::World)?;
    let plan = rt.subscribe::<PlanFrame>(Topic::Plan)?;
    let mut stage = MotionStage {
        config: rt.config.motion.clone(),
        dt: 1.0 / rt.config.stack.frame_rate_hz,
        command_latency: rt.config.estimator.command_latency_ms * 1e-3,
        robot_lag: rt.config.estimator.robot_lag_ms * 1e-3,
        world: &world,
        plans: &plan,
        plan: None,
        commands: rt.publish(Topic::Commands)?,
        plan_stale: false,
        last_latency_ns: 0,
        rejected: 0,
        state: MotionState::default(),
    };
    // Motion wakes on worlds only: strategy is off the latency-critical path.
    rt.run(&[Wait::input(&world, Source::World)], &mut stage)
}

struct MotionStage<'a> {
    config: MotionConfig,
    dt: f64,
    /// `estimator.command_latency_ms` and `estimator.robot_lag_ms`, in seconds.
    command_latency: f64,
    robot_lag: f64,
    world: &'a Input<WorldFrame>,
    plans: &'a Input<PlanFrame>,
    /// The newest plan and the time it arrived.
    plan: Option<(Plan, u64)>,
    commands: Output<CommandFrame>,
    plan_stale: bool,
    last_latency_ns: u64,
    /// Robots, balls and robot plans left out of the inputs for a non-finite number.
    rejected: u64,
    state: MotionState,
}

impl Stage for MotionStage<'_> {
    type Event = Source;

    fn on_wake(&mut self, wake: Wake<Source>, now_ns: u64) -> Option<u64> {
        let Wake::Input(Source::World) = wake else { return None };
        if let Some(p) = self.plans.latest() {
            let plan = Checked::<Plan>::from(&p);
            self.rejected += u64::from(plan.dropped);
            self.plan = Some((plan.value, now_ns));
        }
        let frame = self.world.latest()?;
        let timeout_ns = (self.config.plan_timeout_ms * 1e6) as u64;
        let fresh_plan = self
            .plan
            .as_ref()
            .filter(|(_, at)| now_ns.saturating_sub(*at) <= timeout_ns)
            .map(|(p, _)| p);
        let stale = fresh_plan.is_none() && self.plan.is_some();
        if stale && !self.plan_stale {
            tracing::warn!("no plan within {} ms: braking", self.config.plan_timeout_ms);
        }
        self.plan_stale = stale;
        let Checked { value: world, dropped } = Checked::<World>::from(&frame);
        self.rejected += u64::from(dropped);
        let commands = control(
            &mut self.state,
            Inputs {
                world: &world,
                plan: fresh_plan,
                dt: self.dt,
                command_latency: self.command_latency,
                robot_lag: self.robot_lag,
            },
            &self.config,
        );
        self.commands
            .publish(frame.header.origin_ns, |h| CommandFrame::new(h, &commands));
        self.last_latency_ns = clock::now_ns().saturating_sub(frame.header.origin_ns);
        None
    }

    fn status(&self, status: &mut StatusFrame) -> StageState {
        status.frames = self.commands.published();
        status.rejected = self.rejected;
        status.last_latency_ns = self.last_latency_ns;
        match (self.commands.published(), self.plan_stale || self.plan.is_none()) {
            (0, _) => StageState::Starting,
            (_, true) => StageState::Degraded,
            _ => StageState::Running,
        }
    }
}
