use super::{fill, keep_finite, valid, Checked, FrameHeader};
use crate::MAX_ROBOTS;
use domain::RobotCommand;
use iceoryx2::prelude::ZeroCopySend;

#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct RobotCommandFrame {
    pub id: u32,
    pub _reserved: u32,
    pub forward: f64,
    pub left: f64,
    pub angular: f64,
    pub kick_speed: f64,
    pub chip_speed: f64,
    pub dribbler: f64,
}

/// Velocity commands for our robots (motion -> radio), in each robot's own frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("ssl.CommandFrame.v1")]
pub struct CommandFrame {
    pub header: FrameHeader,
    pub count: u32,
    pub _reserved: u32,
    pub robots: [RobotCommandFrame; MAX_ROBOTS],
}

pin_layout!(RobotCommandFrame, size 56, {
    id: 0,
    _reserved: 4,
    forward: 8,
    left: 16,
    angular: 24,
    kick_speed: 32,
    chip_speed: 40,
    dribbler: 48,
});
pin_layout!(CommandFrame, size 32 + 56 * MAX_ROBOTS, { header: 0, count: 24, _reserved: 28, robots: 32 });

impl CommandFrame {
    pub fn new(header: FrameHeader, commands: &[RobotCommand]) -> CommandFrame {
        let mut f = CommandFrame {
            header,
            ..Default::default()
        };
        f.count = fill(&mut f.robots, commands, |c| RobotCommandFrame {
            id: c.id as u32,
            _reserved: 0,
            forward: c.forward,
            left: c.left,
            angular: c.angular,
            kick_speed: c.kick_speed,
            chip_speed: c.chip_speed,
            dribbler: c.dribbler,
        });
        f
    }

    /// The commands with finite numbers only (see `Checked<Vec<RobotCommand>>` for the count
    /// of the others).
    pub fn commands(&self) -> impl Iterator<Item = RobotCommand> + '_ {
        valid(&self.robots, self.count)
            .iter()
            .map(robot_command)
            .filter(|c| command_numbers(c).iter().all(|v| v.is_finite()))
    }
}

fn robot_command(c: &RobotCommandFrame) -> RobotCommand {
    RobotCommand {
        id: c.id.min(u8::MAX as u32) as u8,
        forward: c.forward,
        left: c.left,
        angular: c.angular,
        kick_speed: c.kick_speed,
        chip_speed: c.chip_speed,
        dribbler: c.dribbler,
    }
}

fn command_numbers(c: &RobotCommand) -> [f64; 6] {
    [c.forward, c.left, c.angular, c.kick_speed, c.chip_speed, c.dribbler]
}

impl From<&CommandFrame> for Checked<Vec<RobotCommand>> {
    /// A robot's command with a non-finite number is dropped and counted.
    fn from(f: &CommandFrame) -> Checked<Vec<RobotCommand>> {
        keep_finite(valid(&f.robots, f.count).iter().map(robot_command), command_numbers)
    }
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, ZeroCopySend)]
#[repr(C)]
pub struct RobotFeedbackFrame {
    pub id: u32,
    /// 1 when the robot reports the ball on its dribbler.
    pub ball_contact: u32,
}

/// What the robots (or the simulator) report back (radio -> estimator, strategy).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("ssl.FeedbackFrame.v1")]
pub struct FeedbackFrame {
    pub header: FrameHeader,
    pub count: u32,
    pub _reserved: u32,
    pub robots: [RobotFeedbackFrame; MAX_ROBOTS],
}

pin_layout!(RobotFeedbackFrame, size 8, { id: 0, ball_contact: 4 });
pin_layout!(FeedbackFrame, size 32 + 8 * MAX_ROBOTS, { header: 0, count: 24, _reserved: 28, robots: 32 });

impl FeedbackFrame {
    pub fn new(header: FrameHeader, contacts: &[(u8, bool)]) -> FeedbackFrame {
        let mut f = FeedbackFrame {
            header,
            ..Default::default()
        };
        f.count = fill(&mut f.robots, contacts, |&(id, contact)| RobotFeedbackFrame {
            id: id as u32,
            ball_contact: contact as u32,
        });
        f
    }

    pub fn contacts(&self) -> impl Iterator<Item = (u8, bool)> + '_ {
        valid(&self.robots, self.count)
            .iter()
            .map(|r| (r.id.min(255) as u8, r.ball_contact != 0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_command_with_a_non_finite_number_is_dropped_and_counted() {
        let commands: Vec<RobotCommand> = (0..3)
            .map(|id| RobotCommand {
                forward: 1.0,
                ..RobotCommand::stop(id)
            })
            .collect();
        type Corrupt = fn(&mut CommandFrame);
        let cases: [(&str, Corrupt, Vec<u8>); 4] = [
            ("nothing", |_| {}, vec![0, 1, 2]),
            ("robot 1 forward", |f| f.robots[1].forward = f64::NAN, vec![0, 2]),
            ("robot 0 dribbler", |f| f.robots[0].dribbler = f64::INFINITY, vec![1, 2]),
            (
                "robot 2 kick",
                |f| f.robots[2].kick_speed = f64::NEG_INFINITY,
                vec![0, 1],
            ),
        ];
        for (what, corrupt, kept) in cases {
            let mut frame = CommandFrame::new(FrameHeader::default(), &commands);
            corrupt(&mut frame);
            let read = Checked::<Vec<RobotCommand>>::from(&frame);
            let ids: Vec<u8> = read.value.iter().map(|c| c.id).collect();
            assert_eq!((ids, read.dropped as usize), (kept.clone(), 3 - kept.len()), "{what}");
            let listed: Vec<u8> = frame.commands().map(|c| c.id).collect();
            assert_eq!(listed, kept, "{what}: commands()");
        }
    }
}
