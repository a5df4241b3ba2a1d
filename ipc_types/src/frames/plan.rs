use super::{fill, finite, valid, FrameHeader};
use crate::MAX_ROBOTS;
use domain::{Plan, RobotPlan, Skill, Vec2};
use iceoryx2::prelude::ZeroCopySend;

#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct RobotPlanFrame {
    pub id: u32,
    /// [`Skill`] as numbered by `skill_code`.
    pub skill: u32,
    pub target_x: f64,
    pub target_y: f64,
    pub orientation: f64,
    pub arrival_time: f64,
    pub kick_target_x: f64,
    pub kick_target_y: f64,
    pub kick_speed: f64,
    pub chip_speed: f64,
    pub dribbler: f64,
}

/// Strategy's plan (strategy -> motion), team-relative.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("ssl.PlanFrame.v1")]
pub struct PlanFrame {
    pub header: FrameHeader,
    /// World time the plan was made for.
    pub time: f64,
    pub count: u32,
    pub _reserved: u32,
    pub robots: [RobotPlanFrame; MAX_ROBOTS],
}

const _: () = assert!(core::mem::size_of::<RobotPlanFrame>() == 80);
const _: () = assert!(core::mem::size_of::<PlanFrame>() == 24 + 16 + 80 * MAX_ROBOTS);

fn skill_code(s: Skill) -> u32 {
    match s {
        Skill::Stop => 0,
        Skill::GoTo => 1,
        Skill::Kick => 2,
        Skill::Intercept => 3,
        Skill::Receive => 4,
        Skill::Dribble => 5,
    }
}

fn skill_from_code(code: u32) -> Skill {
    match code {
        1 => Skill::GoTo,
        2 => Skill::Kick,
        3 => Skill::Intercept,
        4 => Skill::Receive,
        5 => Skill::Dribble,
        _ => Skill::Stop,
    }
}

impl PlanFrame {
    pub fn new(header: FrameHeader, plan: &Plan) -> PlanFrame {
        let mut f = PlanFrame {
            header,
            time: plan.time,
            ..Default::default()
        };
        f.count = fill(&mut f.robots, &plan.robots, |r| RobotPlanFrame {
            id: r.id as u32,
            skill: skill_code(r.skill),
            target_x: r.target.x,
            target_y: r.target.y,
            orientation: r.orientation,
            arrival_time: r.arrival_time,
            kick_target_x: r.kick_target.x,
            kick_target_y: r.kick_target.y,
            kick_speed: r.kick_speed,
            chip_speed: r.chip_speed,
            dribbler: r.dribbler,
        });
        f
    }
}

impl From<&PlanFrame> for Plan {
    fn from(f: &PlanFrame) -> Plan {
        Plan {
            time: finite(f.time),
            robots: valid(&f.robots, f.count)
                .iter()
                .map(|r| RobotPlan {
                    id: r.id.min(u8::MAX as u32) as u8,
                    skill: skill_from_code(r.skill),
                    target: Vec2::new(finite(r.target_x), finite(r.target_y)),
                    orientation: finite(r.orientation),
                    arrival_time: finite(r.arrival_time),
                    kick_target: Vec2::new(finite(r.kick_target_x), finite(r.kick_target_y)),
                    kick_speed: finite(r.kick_speed),
                    chip_speed: finite(r.chip_speed),
                    dribbler: finite(r.dribbler),
                })
                .collect(),
        }
    }
}
