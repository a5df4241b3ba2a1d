use super::{fill, finite, valid, FrameHeader};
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

const _: () = assert!(core::mem::size_of::<RobotCommandFrame>() == 56);
const _: () = assert!(core::mem::size_of::<CommandFrame>() == 24 + 8 + 56 * MAX_ROBOTS);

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

    pub fn commands(&self) -> impl Iterator<Item = RobotCommand> + '_ {
        valid(&self.robots, self.count).iter().map(|c| RobotCommand {
            id: c.id.min(u8::MAX as u32) as u8,
            forward: finite(c.forward),
            left: finite(c.left),
            angular: finite(c.angular),
            kick_speed: finite(c.kick_speed),
            chip_speed: finite(c.chip_speed),
            dribbler: finite(c.dribbler),
        })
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

const _: () = assert!(core::mem::size_of::<FeedbackFrame>() == 24 + 8 + 8 * MAX_ROBOTS);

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
