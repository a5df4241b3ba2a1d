use super::{fill, finite, keep_finite, valid, Checked, FrameHeader};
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

pin_layout!(RobotPlanFrame, size 80, {
    id: 0,
    skill: 4,
    target_x: 8,
    target_y: 16,
    orientation: 24,
    arrival_time: 32,
    kick_target_x: 40,
    kick_target_y: 48,
    kick_speed: 56,
    chip_speed: 64,
    dribbler: 72,
});
pin_layout!(PlanFrame, size 40 + 80 * MAX_ROBOTS, { header: 0, time: 24, count: 32, _reserved: 36, robots: 40 });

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

fn robot_plan(r: &RobotPlanFrame) -> RobotPlan {
    RobotPlan {
        id: r.id.min(u8::MAX as u32) as u8,
        skill: skill_from_code(r.skill),
        target: Vec2::new(r.target_x, r.target_y),
        orientation: r.orientation,
        arrival_time: r.arrival_time,
        kick_target: Vec2::new(r.kick_target_x, r.kick_target_y),
        kick_speed: r.kick_speed,
        chip_speed: r.chip_speed,
        dribbler: r.dribbler,
    }
}

impl From<&PlanFrame> for Checked<Plan> {
    /// A robot's plan with a non-finite number is dropped (motion brakes that robot) and
    /// counted.
    fn from(f: &PlanFrame) -> Checked<Plan> {
        let robots = keep_finite(valid(&f.robots, f.count).iter().map(robot_plan), |r| {
            [
                r.target.x,
                r.target.y,
                r.orientation,
                r.arrival_time,
                r.kick_target.x,
                r.kick_target.y,
                r.kick_speed,
                r.chip_speed,
                r.dribbler,
            ]
        });
        Checked {
            value: Plan {
                time: finite(f.time),
                robots: robots.value,
            },
            dropped: robots.dropped,
        }
    }
}

impl From<&PlanFrame> for Plan {
    /// As `Checked<Plan>`, without the count.
    fn from(f: &PlanFrame) -> Plan {
        Checked::<Plan>::from(f).value
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_robot_plan_with_a_non_finite_number_is_dropped_and_counted() {
        let plan = Plan {
            time: 2.0,
            robots: (0..3)
                .map(|id| RobotPlan {
                    id,
                    skill: Skill::Kick,
                    target: Vec2::new(1.0, id as f64),
                    kick_speed: 3.0,
                    ..RobotPlan::default()
                })
                .collect(),
        };
        type Corrupt = fn(&mut PlanFrame);
        let cases: [(&str, Corrupt, Vec<u8>); 4] = [
            ("nothing", |_| {}, vec![0, 1, 2]),
            ("robot 0 target", |f| f.robots[0].target_y = f64::NAN, vec![1, 2]),
            (
                "robot 1 arrival time",
                |f| f.robots[1].arrival_time = f64::INFINITY,
                vec![0, 2],
            ),
            (
                "robot 2 kick target",
                |f| f.robots[2].kick_target_x = f64::NAN,
                vec![0, 1],
            ),
        ];
        for (what, corrupt, kept) in cases {
            let mut frame = PlanFrame::new(FrameHeader::default(), &plan);
            corrupt(&mut frame);
            let read = Checked::<Plan>::from(&frame);
            let ids: Vec<u8> = read.value.robots.iter().map(|r| r.id).collect();
            assert_eq!((ids, read.dropped as usize), (kept.clone(), 3 - kept.len()), "{what}");
            let unchanged = plan.robots.iter().filter(|r| kept.contains(&r.id));
            assert!(read.value.robots.iter().eq(unchanged), "{what}: the others as sent");
        }
    }
}
