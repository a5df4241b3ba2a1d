use super::geometry::plausible;
use super::{fill, finite, flag, keep_finite, valid, Checked, FieldFrame, FrameHeader};
use crate::MAX_ROBOTS;
use domain::ball::{BallModel, BallPhase};
use domain::game::TeamGame;
use domain::world::Kick;
use domain::{BallState, RobotState, Situation, Team, Vec2, World};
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

/// The newest kick the estimator detected. `team` 0 none (no kick yet), 1 ours, 2 theirs,
/// 3 nobody near; `flags` bit 0 chip, bit 1 confirmed.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct KickFrame {
    pub team: u8,
    pub id: u8,
    pub flags: u8,
    pub _reserved: [u8; 5],
    pub time: f64,
    pub detected: f64,
    pub origin_x: f64,
    pub origin_y: f64,
    pub speed: f64,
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
    /// The robots we may have on the field, 0 unknown.
    pub our_max_robots: u8,
    pub indirect_free_kick: u8,
    pub _reserved: [u8; 2],
    pub designated_x: f64,
    pub designated_y: f64,
}

/// The estimated world (estimator -> strategy, motion), team-relative: we attack +x. v3: the
/// field as in `GeometryFrame.v2`; v4: the robots we may field, the indirect free kick, the
/// newest kick and who has the ball.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("ssl.WorldFrame.v4")]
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
    pub kick: KickFrame,
    /// The robot the ball lies on the front of: team 0 none, 1 ours, 2 theirs.
    pub possession_team: u8,
    pub possession_id: u8,
    pub _reserved3: [u8; 6],
    pub ours: [RobotFrame; MAX_ROBOTS],
    pub theirs: [RobotFrame; MAX_ROBOTS],
}

pin_layout!(RobotFrame, size 56, {
    id: 0,
    _reserved: 4,
    x: 8,
    y: 16,
    vx: 24,
    vy: 32,
    orientation: 40,
    angular_vel: 48,
});
pin_layout!(BallFrame, size 56, {
    visible: 0,
    sliding: 4,
    x: 8,
    y: 16,
    z: 24,
    vx: 32,
    vy: 40,
    kick_speed: 48,
});
pin_layout!(BallModelFrame, size 24, { acc_slide: 0, acc_roll: 8, k_switch: 16 });
pin_layout!(TeamGameFrame, size 40, {
    situation: 0,
    ours: 1,
    our_goalkeeper: 2,
    their_goalkeeper: 3,
    command_counter: 4,
    our_score: 8,
    their_score: 12,
    has_designated_position: 16,
    our_max_robots: 20,
    indirect_free_kick: 21,
    _reserved: 22,
    designated_x: 24,
    designated_y: 32,
});
pin_layout!(KickFrame, size 48, {
    team: 0,
    id: 1,
    flags: 2,
    _reserved: 3,
    time: 8,
    detected: 16,
    origin_x: 24,
    origin_y: 32,
    speed: 40,
});
pin_layout!(WorldFrame, size 320 + 2 * 56 * MAX_ROBOTS, {
    header: 0,
    time: 24,
    our_color: 32,
    our_goal_on_negative_x: 33,
    stale: 34,
    _reserved: 35,
    our_count: 36,
    their_count: 40,
    _reserved2: 44,
    ball: 48,
    ball_model: 104,
    game: 128,
    field: 168,
    kick: 264,
    possession_team: 312,
    possession_id: 313,
    _reserved3: 314,
    ours: 320,
    theirs: 320 + 56 * MAX_ROBOTS,
});

fn team_code(team: Option<Team>) -> u8 {
    match team {
        None => 0,
        Some(Team::Ours) => 1,
        Some(Team::Theirs) => 2,
    }
}

fn team_from_code(code: u8) -> Option<Team> {
    match code {
        1 => Some(Team::Ours),
        2 => Some(Team::Theirs),
        _ => None,
    }
}

fn kick_frame(k: &Kick) -> KickFrame {
    KickFrame {
        team: k.robot.map_or(3, |(team, _)| team_code(Some(team))),
        id: k.robot.map_or(0, |(_, id)| id),
        flags: flag(k.chip) | (flag(k.confirmed) << 1),
        _reserved: [0; 5],
        time: k.time,
        detected: k.detected,
        origin_x: k.origin.x,
        origin_y: k.origin.y,
        speed: k.speed,
    }
}

/// The kick of a frame, unless there is none or a number of it is not finite.
fn kick(f: &KickFrame) -> Option<Kick> {
    let numbers = [f.time, f.detected, f.origin_x, f.origin_y, f.speed];
    if f.team == 0 || !numbers.iter().all(|v| v.is_finite()) {
        return None;
    }
    Some(Kick {
        time: f.time,
        detected: f.detected,
        origin: Vec2::new(f.origin_x, f.origin_y),
        speed: f.speed,
        robot: team_from_code(f.team).map(|team| (team, f.id)),
        chip: f.flags & 1 != 0,
        confirmed: f.flags & 2 != 0,
    })
}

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
        pos: Vec2::new(r.x, r.y),
        vel: Vec2::new(r.vx, r.vy),
        orientation: r.orientation,
        angular_vel: r.angular_vel,
    }
}

fn robots(list: &[RobotFrame; MAX_ROBOTS], count: u32) -> Checked<Vec<RobotState>> {
    keep_finite(valid(list, count).iter().map(robot_state), |r| {
        [r.pos.x, r.pos.y, r.vel.x, r.vel.y, r.orientation, r.angular_vel]
    })
}

/// The ball, unless it is not visible or a number of its state is not finite (then counted).
fn ball_state(b: &BallFrame) -> Checked<Option<BallState>> {
    let visible = (b.visible != 0).then(|| BallState {
        pos: Vec2::new(b.x, b.y),
        vel: Vec2::new(b.vx, b.vy),
        z: b.z,
        phase: if b.sliding != 0 {
            // A non-finite kick speed is a defined value, "just kicked" (see `BallPhase`).
            BallPhase::Sliding {
                kick_speed: finite(b.kick_speed),
            }
        } else {
            BallPhase::Rolling
        },
    });
    let kept = keep_finite(visible, |b| [b.pos.x, b.pos.y, b.vel.x, b.vel.y, b.z]);
    Checked {
        value: kept.value.into_iter().next(),
        dropped: kept.dropped,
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
                our_max_robots: g.our_max_robots,
                indirect_free_kick: flag(g.indirect_free_kick),
                _reserved: [0; 2],
                designated_x: g.designated_position.map_or(0.0, |p| p.x),
                designated_y: g.designated_position.map_or(0.0, |p| p.y),
            },
            field: (&world.field).into(),
            ball_model: (&world.ball_model).into(),
            kick: world.last_kick.as_ref().map(kick_frame).unwrap_or_default(),
            possession_team: team_code(world.possession.map(|(team, _)| team)),
            possession_id: world.possession.map_or(0, |(_, id)| id),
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

impl From<&WorldFrame> for Checked<World> {
    /// Robots and the ball with a non-finite number are dropped and counted.
    fn from(f: &WorldFrame) -> Checked<World> {
        let g = &f.game;
        let ball = ball_state(&f.ball);
        let (ours, theirs) = (robots(&f.ours, f.our_count), robots(&f.theirs, f.their_count));
        Checked {
            value: World {
                time: finite(f.time),
                ball: ball.value,
                ours: ours.value,
                theirs: theirs.value,
                game: TeamGame {
                    situation: situation_from_code(g.situation, g.ours),
                    command_counter: g.command_counter,
                    our_score: g.our_score,
                    their_score: g.their_score,
                    our_goalkeeper: g.our_goalkeeper,
                    their_goalkeeper: g.their_goalkeeper,
                    // A non-finite position is none: no made-up spot at the centre.
                    designated_position: (g.has_designated_position != 0)
                        .then(|| Vec2::new(g.designated_x, g.designated_y))
                        .filter(|p| p.x.is_finite() && p.y.is_finite()),
                    our_max_robots: g.our_max_robots,
                    indirect_free_kick: g.indirect_free_kick != 0,
                },
                field: (&f.field).into(),
                ball_model: (&f.ball_model).into(),
                stale: f.stale != 0,
                last_kick: kick(&f.kick),
                possession: team_from_code(f.possession_team).map(|team| (team, f.possession_id)),
            },
            dropped: ball.dropped + ours.dropped + theirs.dropped,
        }
    }
}

impl From<&WorldFrame> for World {
    /// As `Checked<World>`, without the count (for observers; stages count).
    fn from(f: &WorldFrame) -> World {
        Checked::<World>::from(f).value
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
    fn kicks_possession_and_the_robot_count_survive_the_frame() {
        let identity = WorldIdentity {
            our_color: domain::game::Color::Yellow,
            our_goal_on_negative_x: false,
        };
        let kick = |robot| Kick {
            time: 3.25,
            detected: 3.3,
            origin: Vec2::new(-1.0, 0.5),
            speed: 4.5,
            robot,
            chip: true,
            confirmed: false,
        };
        for (last_kick, possession) in [
            (None, None),
            (Some(kick(Some((Team::Ours, 4)))), Some((Team::Theirs, 9))),
            (Some(kick(Some((Team::Theirs, 0)))), Some((Team::Ours, 0))),
            (Some(kick(None)), None),
        ] {
            let world = World {
                last_kick,
                possession,
                game: domain::game::TeamGame {
                    our_max_robots: 5,
                    indirect_free_kick: true,
                    ..Default::default()
                },
                ..World::default()
            };
            let back = World::from(&WorldFrame::new(FrameHeader::default(), &world, identity));
            assert_eq!((back.last_kick, back.possession), (last_kick, possession));
            assert_eq!((back.game.our_max_robots, back.game.indirect_free_kick), (5, true));
        }
        // A kick with a non-finite time is none.
        let world = World {
            last_kick: Some(kick(None)),
            ..World::default()
        };
        let mut frame = WorldFrame::new(FrameHeader::default(), &world, identity);
        frame.kick.time = f64::NAN;
        assert_eq!(World::from(&frame).last_kick, None);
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

    fn scene() -> World {
        let robot = |id: u8, x: f64| RobotState {
            id,
            pos: Vec2::new(x, 0.5),
            vel: Vec2::new(0.2, 0.0),
            ..RobotState::default()
        };
        World {
            ball: Some(BallState {
                pos: Vec2::new(0.3, -0.2),
                ..BallState::default()
            }),
            ours: vec![robot(0, -1.0), robot(1, -2.0)],
            theirs: vec![robot(4, 1.0), robot(5, 2.0)],
            ..World::default()
        }
    }

    /// What is left of a frame (whether the ball, our ids, their ids) and how many were dropped.
    type Left = (bool, Vec<u8>, Vec<u8>, u32);

    /// Corrupts numbers of the frame of `scene()`, then reads it.
    fn read_with(corrupt: impl Fn(&mut WorldFrame)) -> Left {
        let identity = WorldIdentity {
            our_color: domain::game::Color::Blue,
            our_goal_on_negative_x: true,
        };
        let mut frame = WorldFrame::new(FrameHeader::default(), &scene(), identity);
        corrupt(&mut frame);
        let read = Checked::<World>::from(&frame);
        let ids = |list: &[RobotState]| list.iter().map(|r| r.id).collect();
        let w = &read.value;
        (w.ball.is_some(), ids(&w.ours), ids(&w.theirs), read.dropped)
    }

    #[test]
    fn a_non_finite_number_drops_that_robot_or_ball_and_counts_it() {
        type Corrupt = fn(&mut WorldFrame);
        let cases: [(&str, Corrupt, Left); 8] = [
            ("nothing", |_| {}, (true, vec![0, 1], vec![4, 5], 0)),
            ("ball x", |f| f.ball.x = f64::NAN, (false, vec![0, 1], vec![4, 5], 1)),
            (
                "ball vy",
                |f| f.ball.vy = f64::INFINITY,
                (false, vec![0, 1], vec![4, 5], 1),
            ),
            (
                "ball z",
                |f| f.ball.z = f64::NEG_INFINITY,
                (false, vec![0, 1], vec![4, 5], 1),
            ),
            (
                "our robot 1 x",
                |f| f.ours[1].x = f64::NAN,
                (true, vec![0], vec![4, 5], 1),
            ),
            (
                "our robot 0 orientation",
                |f| f.ours[0].orientation = f64::NAN,
                (true, vec![1], vec![4, 5], 1),
            ),
            (
                "their robot 4 spin",
                |f| f.theirs[0].angular_vel = f64::INFINITY,
                (true, vec![0, 1], vec![5], 1),
            ),
            (
                "two robots and the ball",
                |f| {
                    f.ball.y = f64::NAN;
                    f.ours[0].vx = f64::NAN;
                    f.theirs[1].y = f64::NAN;
                },
                (false, vec![1], vec![4], 3),
            ),
        ];
        for (what, corrupt, expect) in cases {
            assert_eq!(read_with(corrupt), expect, "{what}");
        }
    }

    #[test]
    fn a_non_finite_placement_position_reads_as_none() {
        let mut world = scene();
        world.game.designated_position = Some(Vec2::new(1.0, 2.0));
        let identity = WorldIdentity {
            our_color: domain::game::Color::Blue,
            our_goal_on_negative_x: true,
        };
        let mut frame = WorldFrame::new(FrameHeader::default(), &world, identity);
        assert_eq!(World::from(&frame).game.designated_position, Some(Vec2::new(1.0, 2.0)));
        frame.game.designated_y = f64::NAN;
        assert_eq!(World::from(&frame).game.designated_position, None);
    }
}
