//! The strategy process: the newest world in, a plan out (and what it decided, for viewers). Off the latency-critical path: motion
//! always uses the newest plan, so a slow or restarting strategy only delays decisions.

use crate::Strategy;
use domain::World;
use ipc_types::{Checked, PlanFrame, StageId, StageState, StatusFrame, StrategyDebugFrame, Topic, WorldFrame};
use runtime::{Input, Output, Runtime, RuntimeError, Stage, Wait, Wake};

pub fn main() -> std::process::ExitCode {
    runtime::main(StageId::Strategy, run)
}

#[derive(Debug, Clone, Copy)]
enum Source {
    World,
}

fn run(rt: &Runtime) -> Result<(), RuntimeError> {
    let world = rt.subscribe::<WorldFrame>(Topic::World)?;
    let mut stage = StrategyStage {
        strategy: Strategy::for_stack(&rt.config, rt.config.strategy.seed),
        world: &world,
        plan: rt.publish(Topic::Plan)?,
        debug: rt.publish(Topic::StrategyDebug)?,
        last_latency_ns: 0,
        rejected: 0,
    };
    rt.run(&[Wait::input(&world, Source::World)], &mut stage)
}

struct StrategyStage<'a> {
    strategy: Strategy,
    world: &'a Input<WorldFrame>,
    plan: Output<PlanFrame>,
    debug: Output<StrategyDebugFrame>,
    last_latency_ns: u64,
    /// Robots and balls left out of the worlds for a non-finite number.
    rejected: u64,
}

impl Stage for StrategyStage<'_> {
    type Event = Source;

    fn on_wake(&mut self, wake: Wake<Source>, _now_ns: u64) -> Option<u64> {
        match wake {
            Wake::Input(Source::World) => {
                // Skip to the newest world: planning on an old one is wasted work.
                if let Some(frame) = self.world.latest() {
                    let world = Checked::<World>::from(&frame);
                    self.rejected += u64::from(world.dropped);
                    let now = world.value.time;
                    let (plan, debug) = self.strategy.step(&world.value, now);
                    self.plan.publish(frame.header.origin_ns, |h| PlanFrame::new(h, &plan));
                    self.debug.publish(frame.header.origin_ns, |h| {
                        StrategyDebugFrame::new(h, plan.time, &debug)
                    });
                    self.last_latency_ns = runtime::clock::now_ns().saturating_sub(frame.header.origin_ns);
                }
            }
            Wake::Missed(_) | Wake::Timer => {}
        }
        None
    }

    fn status(&self, status: &mut StatusFrame) -> StageState {
        status.frames = self.plan.published();
        status.rejected = self.rejected;
        status.last_latency_ns = self.last_latency_ns;
        if self.plan.published() == 0 {
            StageState::Starting
        } else {
            StageState::Running
        }
    }
}
