use super::geometry::plausible;
use super::{fill, finite, flag, valid, FieldFrame, FrameHeader};
use crate::MAX_ROBOTS;
use domain::ball::{BallModel, BallPhase};
use domain::game::TeamGame;
use domain::{BallState, RobotState, Situation, Vec2, World};
use iceoryx2::prelude::ZeroCopySend;

#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct RobotFrame {
    pub id: u32,
    pub _reserved: u32,
    pub x: f64,
    pub y: f64,
    pub vx: f64,
    pub vy: f64,
    pub orientation: f64,
    pub angular_vel: f64,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct BallFrame {
    pub visible: u32,
    /// 0 rolling, 1 sliding after a kick of `kick_speed`.
    pub sliding: u32,
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub vx: f64,
    pub vy: f64,
    /// The initial speed of the kick a sliding ball is slowing down from (m/s).
    pub kick_speed: f64,
}

/// The two-phase ball model in use (accelerations negative, as in the geometry message).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct BallModelFrame {
    pub acc_slide: f64,
    pub acc_roll: f64,
    pub k_switch: f64,
}

impl From<&BallModel> for BallModelFrame {
    fn from(m: &BallModel) -> Self {
        BallModelFrame {
            acc_slide: m.acc_slide,
            acc_roll: m.acc_roll,
            k_switch: m.k_switch,
        }
    }
}

impl From<&BallModelFrame> for BallModel {
    /// An implausible model (a zeroed or corrupt frame) reads as the defaults.
    fn from(f: &BallModelFrame) -> Self {
        let model = BallModel {
            acc_slide: f.acc_slide,
            acc_roll: f.acc_roll,
            k_switch: f.k_switch,
        };
        if plausible(&model) {
            model
        } else {
            BallModel::default()
        }
    }
}

/// The game from our side; `situation` numbers [`Situation`] variants, `ours` their team flag.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct TeamGameFrame {
    pub situation: u8,
    pub ours: u8,
    pub our_goalkeeper: u8,
    pub their_goalkeeper: u8,
    pub command_counter: u32,
    pub our_score: u32,
    pub their_score: u32,
    pub has_designated_position: u32,
    pub _reserved: u32,
    pub designated_x: f64,
    pub designated_y: f64,
}

/// The estimated world (estimator -> strategy, motion), team-relative: we attack +x. v3: the
/// field as in `GeometryFrame.v2`.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("ssl.WorldFrame.v3")]
pub struct WorldFrame {
    pub header: FrameHeader,
    /// Stack time (s) at which the state holds.
    pub time: f64,
    /// 0 blue, 1 yellow.
    pub our_color: u8,
    /// 1 when our goal is at -x in vision coordinates (the frame is not mirrored).
    pub our_goal_on_negative_x: u8,
    pub stale: u8,
    pub _reserved: u8,
    pub our_count: u32,
    pub their_count: u32,
    pub _reserved2: u32,
    pub ball: BallFrame,
    pub ball_model: BallModelFrame,
    pub game: TeamGameFrame,
    pub field: FieldFrame,
    pub ours: [RobotFrame; MAX_ROBOTS],
    pub theirs: [RobotFrame; MAX_ROBOTS],
}

const _: () = assert!(core::mem::size_of::<RobotFrame>() == 56);
const _: () = assert!(core::mem::size_of::<TeamGameFrame>() == 40);
const _: () = assert!(core::mem::size_of::<BallFrame>() == 56);
const _: () = assert!(core::mem::size_of::<BallModelFrame>() == 24);
const _: () = assert!(core::mem::size_of::<WorldFrame>() == 24 + 8 + 16 + 56 + 24 + 40 + 96 + 2 * 56 * MAX_ROBOTS);

fn situation_code(s: Situation) -> (u8, u8) {
    use Situation::*;
    match s {
        Halt => (0, 0),
        Stop => (1, 0),
        Play => (2, 0),
        PrepareKickoff { ours } => (3, flag(ours)),
        Kickoff { ours } => (4, flag(ours)),
        PreparePenalty { ours } => (5, flag(ours)),
        Penalty { ours } => (6, flag(ours)),
        FreeKick { ours } => (7, flag(ours)),
        BallPlacement { ours } => (8, flag(ours)),
        Timeout => (9, 0),
    }
}

fn situation_from_code(code: u8, ours: u8) -> Situation {
    use Situation::*;
    let ours = ours != 0;
    match code {
        0 => Halt,
        2 => Play,
        3 => PrepareKickoff { ours },
        4 => Kickoff { ours },
        5 => PreparePenalty { ours },
        6 => Penalty { ours },
        7 => FreeKick { ours },
        8 => BallPlacement { ours },
        9 => Timeout,
        // 1, and anything a newer writer might add: the safe reading.
        _ => Stop,
    }
}

fn robot_frame(r: &RobotState) -> RobotFrame {
    RobotFrame {
        id: r.id as u32,
        _reserved: 0,
        x: r.pos.x,
        y: r.pos.y,
        vx: r.vel.x,
        vy: r.vel.y,
        orientation: r.orientation,
        angular_vel: r.angular_vel,
    }
}

fn robot_state(r: &RobotFrame) -> RobotState {
    RobotState {
        id: r.id.min(u8::MAX as u32) as u8,
        pos: Vec2::new(finite(r.x), finite(r.y)),
        vel: Vec2::new(finite(r.vx), finite(r.vy)),
        orientation: finite(r.orientation),
        angular_vel: finite(r.angular_vel),
    }
}

/// Colour and side of the team a world frame is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WorldIdentity {
    pub our_color: domain::game::Color,
    pub our_goal_on_negative_x: bool,
}

impl WorldFrame {
    pub fn new(header: FrameHeader, world: &World, identity: WorldIdentity) -> WorldFrame {
        let (situation, ours) = situation_code(world.game.situation);
        let g = &world.game;
        let mut f = WorldFrame {
            header,
            time: world.time,
            our_color: (identity.our_color == domain::game::Color::Yellow) as u8,
            our_goal_on_negative_x: flag(identity.our_goal_on_negative_x),
            stale: flag(world.stale),
            game: TeamGameFrame {
                situation,
                ours,
                our_goalkeeper: g.our_goalkeeper,
                their_goalkeeper: g.their_goalkeeper,
                command_counter: g.command_counter,
                our_score: g.our_score,
                their_score: g.their_score,
                has_designated_position: g.designated_position.is_some() as u32,
                _reserved: 0,
                designated_x: g.designated_position.map_or(0.0, |p| p.x),
                designated_y: g.designated_position.map_or(0.0, |p| p.y),
            },
            field: (&world.field).into(),
            ball_model: (&world.ball_model).into(),
            ..Default::default()
        };
        if let Some(b) = &world.ball {
            let (sliding, kick_speed) = match b.phase {
                BallPhase::Sliding { kick_speed } => (1, kick_speed),
                BallPhase::Rolling => (0, 0.0),
            };
            f.ball = BallFrame {
                visible: 1,
                sliding,
                x: b.pos.x,
                y: b.pos.y,
                z: b.z,
                vx: b.vel.x,
                vy: b.vel.y,
                kick_speed,
            };
        }
        f.our_count = fill(&mut f.ours, &world.ours, robot_frame);
        f.their_count = fill(&mut f.theirs, &world.theirs, robot_frame);
        f
    }

    pub fn identity(&self) -> WorldIdentity {
        WorldIdentity {
            our_color: if self.our_color == 1 {
                domain::game::Color::Yellow
            } else {
                domain::game::Color::Blue
            },
            our_goal_on_negative_x: self.our_goal_on_negative_x != 0,
        }
    }
}

impl From<&WorldFrame> for World {
    fn from(f: &WorldFrame) -> World {
        let g = &f.game;
        World {
            time: finite(f.time),
            ball: (f.ball.visible != 0).then(|| BallState {
                pos: Vec2::new(finite(f.ball.x), finite(f.ball.y)),
                vel: Vec2::new(finite(f.ball.vx), finite(f.ball.vy)),
                z: finite(f.ball.z),
                phase: if f.ball.sliding != 0 {
                    // A non-finite kick speed reads as "just kicked" (see `BallPhase`).
                    BallPhase::Sliding {
                        kick_speed: finite(f.ball.kick_speed),
                    }
                } else {
                    BallPhase::Rolling
                },
            }),
            ours: valid(&f.ours, f.our_count).iter().map(robot_state).collect(),
            theirs: valid(&f.theirs, f.their_count).iter().map(robot_state).collect(),
            game: TeamGame {
                situation: situation_from_code(g.situation, g.ours),
                command_counter: g.command_counter,
                our_score: g.our_score,
                their_score: g.their_score,
                our_goalkeeper: g.our_goalkeeper,
                their_goalkeeper: g.their_goalkeeper,
                designated_position: (g.has_designated_position != 0)
                    .then(|| Vec2::new(finite(g.designated_x), finite(g.designated_y))),
            },
            field: (&f.field).into(),
            ball_model: (&f.ball_model).into(),
            stale: f.stale != 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_situation_survives_the_frame() {
        use Situation::*;
        let all = [
            Halt,
            Stop,
            Play,
            PrepareKickoff { ours: true },
            Kickoff { ours: false },
            PreparePenalty { ours: true },
            Penalty { ours: false },
            FreeKick { ours: true },
            BallPlacement { ours: false },
            Timeout,
        ];
        for s in all {
            let (code, ours) = situation_code(s);
            assert_eq!(situation_from_code(code, ours), s);
        }
    }

    fn through_the_frame(ball: BallState, model: BallModel) -> World {
        let world = World {
            ball: Some(ball),
            ball_model: model,
            ..World::default()
        };
        World::from(&WorldFrame::new(
            FrameHeader::default(),
            &world,
            WorldIdentity {
                our_color: domain::game::Color::Blue,
                our_goal_on_negative_x: true,
            },
        ))
    }

    #[test]
    fn the_ball_phase_and_model_survive_the_frame() {
        let model = BallModel {
            acc_slide: -2.5,
            acc_roll: -0.3,
            k_switch: 0.7,
        };
        for phase in [BallPhase::Rolling, BallPhase::Sliding { kick_speed: 5.5 }] {
            let ball = BallState {
                pos: Vec2::new(1.0, -2.0),
                vel: Vec2::new(3.0, 0.5),
                z: 0.0,
                phase,
            };
            let world = through_the_frame(ball, model);
            assert_eq!(world.ball, Some(ball));
            assert_eq!(world.ball_model, model);
        }
    }

    #[test]
    fn a_corrupt_ball_model_reads_as_the_defaults() {
        let ball = BallState::default();
        for bad in [f64::NAN, f64::NEG_INFINITY, 0.0, 1.5] {
            let model = BallModel {
                acc_slide: bad,
                acc_roll: -0.3,
                k_switch: bad,
            };
            assert_eq!(through_the_frame(ball, model).ball_model, BallModel::default());
        }
        let sliding = BallState {
            phase: BallPhase::Sliding { kick_speed: f64::NAN },
            ..ball
        };
        let read = through_the_frame(sliding, BallModel::default()).ball.unwrap();
        assert_eq!(
            read.phase,
            BallPhase::Sliding { kick_speed: 0.0 },
            "NaN reads as just kicked"
        );
    }
}
