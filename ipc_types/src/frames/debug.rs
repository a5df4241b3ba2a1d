use super::{finite, FrameHeader};
use crate::MAX_ROBOTS;
use domain::debug::{
    Block, DefenseShown, GuardShown, OpponentTactic, PassShown, Role, ShotShown, StrategyDebug, TacticOdds, TacticShown,
};
use domain::Vec2;
use iceoryx2::prelude::ZeroCopySend;

/// Most pass-location samples a debug frame carries (the rest are left out).
pub const MAX_PASS_SAMPLES: usize = 256;

#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct RoleFrame {
    pub id: u8,
    /// [`Role`] as numbered by `role_code`, and its slot.
    pub role: u8,
    pub slot: u8,
    pub _reserved: u8,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct PassFrame {
    pub passer: u8,
    pub receiver: u8,
    pub chip: u8,
    pub kicked: u8,
    pub _reserved: u32,
    pub target_x: f64,
    pub target_y: f64,
    pub kick_speed: f64,
    pub value: f64,
    pub kick_at: f64,
    pub ball_arrives: f64,
    pub receiver_leaves: f64,
    pub receiver_arrives: f64,
    pub kicked_at: f64,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct ShotFrame {
    pub from_x: f64,
    pub from_y: f64,
    pub target_x: f64,
    pub target_y: f64,
    pub open_angle: f64,
    pub total_open_angle: f64,
    pub chance: f64,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct PassSampleFrame {
    pub x: f64,
    pub y: f64,
    pub value: f64,
}

/// One opponent's tactic odds (seed 4.1) and the tactic detected.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct TacticFrame {
    pub id: u8,
    /// 0 none, 1 goalkeeper, 2 primary defense, 3 mark (of `marked`), 4 wall.
    pub detected: u8,
    /// Our robot the best mark follows, `NO_ROBOT` for none.
    pub marked: u8,
    pub _reserved: [u8; 5],
    pub goalkeeper: f64,
    pub primary_defense: f64,
    pub mark: f64,
    pub wall: f64,
}

/// `TacticFrame::marked` when no robot of ours is marked.
pub const NO_ROBOT: u8 = u8::MAX;

/// Most secondary defenders' spots a debug frame carries: a shot and a pass guard for each
/// opponent.
pub const MAX_GUARDS: usize = 2 * MAX_ROBOTS;

/// The open-play defense's first-level threat (seed 5.1).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct ThreatFrame {
    pub x: f64,
    pub y: f64,
    /// 1 when the frame has a defense (open play).
    pub present: u8,
    /// The opponent about to receive an imminent pass, `NO_ROBOT` when the threat is the ball.
    pub receiver: u8,
    pub _reserved: [u8; 2],
    pub guard_count: u32,
}

/// One secondary defender's spot (seed 5.2).
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct GuardFrame {
    /// The opponent guarded, `NO_ROBOT` for a ball-line marker's spot.
    pub opponent: u8,
    /// 0 none, 1 its shot, 2 the pass to it.
    pub block: u8,
    /// Our robot sent there, `NO_ROBOT` for none.
    pub robot: u8,
    /// 1 for the held task.
    pub held: u8,
    pub _reserved: u32,
    pub x: f64,
    pub y: f64,
}

/// What strategy decided besides the plan (strategy -> viewers), team-relative: roles, the
/// pass under way and its schedule, the pass locations sampled, the attacker's shot, each
/// opponent's tactic, the threats to our goal and their guards. v2: the tactics; v3: the
/// threats.
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("ssl.StrategyDebugFrame.v3")]
pub struct StrategyDebugFrame {
    pub header: FrameHeader,
    /// World time the decisions were made for.
    pub time: f64,
    pub role_count: u32,
    pub sample_count: u32,
    pub has_pass: u32,
    pub has_shot: u32,
    pub tactic_count: u32,
    pub _reserved: u32,
    pub roles: [RoleFrame; MAX_ROBOTS],
    pub pass: PassFrame,
    pub shot: ShotFrame,
    pub samples: [PassSampleFrame; MAX_PASS_SAMPLES],
    pub tactics: [TacticFrame; MAX_ROBOTS],
    pub threat: ThreatFrame,
    pub guards: [GuardFrame; MAX_GUARDS],
}

impl Default for StrategyDebugFrame {
    fn default() -> Self {
        StrategyDebugFrame {
            header: FrameHeader::default(),
            time: 0.0,
            role_count: 0,
            sample_count: 0,
            has_pass: 0,
            has_shot: 0,
            tactic_count: 0,
            _reserved: 0,
            roles: [RoleFrame::default(); MAX_ROBOTS],
            pass: PassFrame::default(),
            shot: ShotFrame::default(),
            samples: [PassSampleFrame::default(); MAX_PASS_SAMPLES],
            tactics: [TacticFrame::default(); MAX_ROBOTS],
            threat: ThreatFrame::default(),
            guards: [GuardFrame::default(); MAX_GUARDS],
        }
    }
}

pin_layout!(RoleFrame, size 4, { id: 0, role: 1, slot: 2, _reserved: 3 });
pin_layout!(PassFrame, size 80, {
    passer: 0,
    receiver: 1,
    chip: 2,
    kicked: 3,
    _reserved: 4,
    target_x: 8,
    target_y: 16,
    kick_speed: 24,
    value: 32,
    kick_at: 40,
    ball_arrives: 48,
    receiver_leaves: 56,
    receiver_arrives: 64,
    kicked_at: 72,
});
pin_layout!(ShotFrame, size 56, {
    from_x: 0,
    from_y: 8,
    target_x: 16,
    target_y: 24,
    open_angle: 32,
    total_open_angle: 40,
    chance: 48,
});
pin_layout!(PassSampleFrame, size 24, { x: 0, y: 8, value: 16 });
pin_layout!(TacticFrame, size 40, {
    id: 0,
    detected: 1,
    marked: 2,
    _reserved: 3,
    goalkeeper: 8,
    primary_defense: 16,
    mark: 24,
    wall: 32,
});
pin_layout!(ThreatFrame, size 24, {
    x: 0,
    y: 8,
    present: 16,
    receiver: 17,
    _reserved: 18,
    guard_count: 20,
});
pin_layout!(GuardFrame, size 24, {
    opponent: 0,
    block: 1,
    robot: 2,
    held: 3,
    _reserved: 4,
    x: 8,
    y: 16,
});
pin_layout!(StrategyDebugFrame, size 56 + 4 * MAX_ROBOTS + 80 + 56 + 24 * MAX_PASS_SAMPLES + 40 * MAX_ROBOTS + 24 + 24 * MAX_GUARDS, {
    header: 0,
    time: 24,
    role_count: 32,
    sample_count: 36,
    has_pass: 40,
    has_shot: 44,
    tactic_count: 48,
    _reserved: 52,
    roles: 56,
    pass: 56 + 4 * MAX_ROBOTS,
    shot: 56 + 4 * MAX_ROBOTS + 80,
    samples: 56 + 4 * MAX_ROBOTS + 136,
    tactics: 56 + 4 * MAX_ROBOTS + 136 + 24 * MAX_PASS_SAMPLES,
    threat: 56 + 4 * MAX_ROBOTS + 136 + 24 * MAX_PASS_SAMPLES + 40 * MAX_ROBOTS,
    guards: 56 + 4 * MAX_ROBOTS + 136 + 24 * MAX_PASS_SAMPLES + 40 * MAX_ROBOTS + 24,
});

fn tactic_code(tactic: Option<OpponentTactic>) -> (u8, u8) {
    match tactic {
        None => (0, NO_ROBOT),
        Some(OpponentTactic::Goalkeeper) => (1, NO_ROBOT),
        Some(OpponentTactic::PrimaryDefense) => (2, NO_ROBOT),
        Some(OpponentTactic::Mark(id)) => (3, id),
        Some(OpponentTactic::Wall) => (4, NO_ROBOT),
    }
}

fn tactic_from_code(code: u8, marked: u8) -> Option<OpponentTactic> {
    match code {
        1 => Some(OpponentTactic::Goalkeeper),
        2 => Some(OpponentTactic::PrimaryDefense),
        3 => Some(OpponentTactic::Mark(marked)),
        4 => Some(OpponentTactic::Wall),
        _ => None,
    }
}

fn role_code(role: Role) -> (u8, u8) {
    match role {
        Role::Goalkeeper => (0, 0),
        Role::Attacker => (1, 0),
        Role::Receiver => (2, 0),
        Role::Placer => (3, 0),
        Role::Defender(i) => (4, i),
        Role::Wall(i) => (5, i),
        Role::Marker(i) => (6, i),
        Role::Supporter(i) => (7, i),
        Role::Formation(i) => (8, i),
        Role::Off(i) => (9, i),
    }
}

fn role_from_code(code: u8, slot: u8) -> Option<Role> {
    Some(match code {
        0 => Role::Goalkeeper,
        1 => Role::Attacker,
        2 => Role::Receiver,
        3 => Role::Placer,
        4 => Role::Defender(slot),
        5 => Role::Wall(slot),
        6 => Role::Marker(slot),
        7 => Role::Supporter(slot),
        8 => Role::Formation(slot),
        9 => Role::Off(slot),
        _ => return None,
    })
}

impl StrategyDebugFrame {
    pub fn new(header: FrameHeader, time: f64, debug: &StrategyDebug) -> StrategyDebugFrame {
        let mut f = StrategyDebugFrame {
            header,
            time,
            ..Default::default()
        };
        for (slot, &(id, role)) in f.roles.iter_mut().zip(&debug.roles) {
            let (code, index) = role_code(role);
            *slot = RoleFrame {
                id,
                role: code,
                slot: index,
                _reserved: 0,
            };
        }
        f.role_count = debug.roles.len().min(MAX_ROBOTS) as u32;
        for (slot, &(p, value)) in f.samples.iter_mut().zip(&debug.pass_samples) {
            *slot = PassSampleFrame { x: p.x, y: p.y, value };
        }
        f.sample_count = debug.pass_samples.len().min(MAX_PASS_SAMPLES) as u32;
        if let Some(p) = &debug.pass {
            f.has_pass = 1;
            f.pass = PassFrame {
                passer: p.passer,
                receiver: p.receiver,
                chip: p.chip as u8,
                kicked: p.kicked_at.is_some() as u8,
                _reserved: 0,
                target_x: p.target.x,
                target_y: p.target.y,
                kick_speed: p.kick_speed,
                value: p.value,
                kick_at: p.kick_at,
                ball_arrives: p.ball_arrives,
                receiver_leaves: p.receiver_leaves,
                receiver_arrives: p.receiver_arrives,
                kicked_at: p.kicked_at.unwrap_or(0.0),
            };
        }
        for (slot, t) in f.tactics.iter_mut().zip(&debug.tactics) {
            let (detected, marked) = tactic_code(t.detected);
            *slot = TacticFrame {
                id: t.id,
                detected,
                marked: if detected == 3 {
                    marked
                } else {
                    t.odds.marked.unwrap_or(NO_ROBOT)
                },
                _reserved: [0; 5],
                goalkeeper: t.odds.goalkeeper,
                primary_defense: t.odds.primary_defense,
                mark: t.odds.mark,
                wall: t.odds.wall,
            };
        }
        f.tactic_count = debug.tactics.len().min(MAX_ROBOTS) as u32;
        if let Some(d) = &debug.defense {
            f.threat = ThreatFrame {
                x: d.threat.x,
                y: d.threat.y,
                present: 1,
                receiver: d.receiver.unwrap_or(NO_ROBOT),
                _reserved: [0; 2],
                guard_count: d.guards.len().min(MAX_GUARDS) as u32,
            };
            for (slot, g) in f.guards.iter_mut().zip(&d.guards) {
                let (opponent, block) = match g.guarded {
                    None => (NO_ROBOT, 0),
                    Some((id, Block::Shot)) => (id, 1),
                    Some((id, Block::Pass)) => (id, 2),
                };
                *slot = GuardFrame {
                    opponent,
                    block,
                    robot: g.robot.unwrap_or(NO_ROBOT),
                    held: g.held as u8,
                    _reserved: 0,
                    x: g.pos.x,
                    y: g.pos.y,
                };
            }
        }
        if let Some(s) = &debug.shot {
            f.has_shot = 1;
            f.shot = ShotFrame {
                from_x: s.from.x,
                from_y: s.from.y,
                target_x: s.target.x,
                target_y: s.target.y,
                open_angle: s.open_angle,
                total_open_angle: s.total_open_angle,
                chance: s.chance,
            };
        }
        f
    }
}

impl From<&StrategyDebugFrame> for StrategyDebug {
    /// Counts beyond the capacity are read as the capacity, unknown roles and non-finite
    /// samples are left out (a viewer draws what it can).
    fn from(f: &StrategyDebugFrame) -> StrategyDebug {
        let roles = f.roles[..(f.role_count as usize).min(MAX_ROBOTS)]
            .iter()
            .filter_map(|r| role_from_code(r.role, r.slot).map(|role| (r.id, role)))
            .collect();
        let pass_samples = f.samples[..(f.sample_count as usize).min(MAX_PASS_SAMPLES)]
            .iter()
            .filter(|s| s.x.is_finite() && s.y.is_finite() && s.value.is_finite())
            .map(|s| (Vec2::new(s.x, s.y), s.value))
            .collect();
        let p = &f.pass;
        let pass = (f.has_pass != 0).then(|| PassShown {
            passer: p.passer,
            receiver: p.receiver,
            target: Vec2::new(finite(p.target_x), finite(p.target_y)),
            kick_speed: finite(p.kick_speed),
            chip: p.chip != 0,
            value: finite(p.value),
            kick_at: finite(p.kick_at),
            ball_arrives: finite(p.ball_arrives),
            receiver_leaves: finite(p.receiver_leaves),
            receiver_arrives: finite(p.receiver_arrives),
            kicked_at: (p.kicked != 0).then(|| finite(p.kicked_at)),
        });
        let s = &f.shot;
        let shot = (f.has_shot != 0).then(|| ShotShown {
            from: Vec2::new(finite(s.from_x), finite(s.from_y)),
            target: Vec2::new(finite(s.target_x), finite(s.target_y)),
            open_angle: finite(s.open_angle),
            total_open_angle: finite(s.total_open_angle),
            chance: finite(s.chance),
        });
        let tactics = f.tactics[..(f.tactic_count as usize).min(MAX_ROBOTS)]
            .iter()
            .map(|t| TacticShown {
                id: t.id,
                odds: TacticOdds {
                    goalkeeper: finite(t.goalkeeper),
                    primary_defense: finite(t.primary_defense),
                    mark: finite(t.mark),
                    marked: (t.marked != NO_ROBOT).then_some(t.marked),
                    wall: finite(t.wall),
                },
                detected: tactic_from_code(t.detected, t.marked),
            })
            .collect();
        let t = &f.threat;
        let defense = (t.present != 0).then(|| DefenseShown {
            threat: Vec2::new(finite(t.x), finite(t.y)),
            receiver: (t.receiver != NO_ROBOT).then_some(t.receiver),
            guards: f.guards[..(t.guard_count as usize).min(MAX_GUARDS)]
                .iter()
                .map(|g| GuardShown {
                    pos: Vec2::new(finite(g.x), finite(g.y)),
                    guarded: match g.block {
                        1 => Some((g.opponent, Block::Shot)),
                        2 => Some((g.opponent, Block::Pass)),
                        _ => None,
                    },
                    robot: (g.robot != NO_ROBOT).then_some(g.robot),
                    held: g.held != 0,
                })
                .collect(),
        });
        StrategyDebug {
            roles,
            pass,
            pass_samples,
            shot,
            tactics,
            defense,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_strategy_debug_survives_the_frame() {
        let debug = StrategyDebug {
            roles: vec![
                (0, Role::Goalkeeper),
                (3, Role::Attacker),
                (4, Role::Receiver),
                (5, Role::Defender(1)),
                (6, Role::Supporter(2)),
                (7, Role::Off(0)),
            ],
            pass: Some(PassShown {
                passer: 3,
                receiver: 4,
                target: Vec2::new(1.5, -2.0),
                kick_speed: 3.2,
                chip: false,
                value: 0.4,
                kick_at: 10.25,
                ball_arrives: 11.0,
                receiver_leaves: 10.5,
                receiver_arrives: 10.9,
                kicked_at: Some(10.3),
            }),
            pass_samples: vec![(Vec2::new(1.0, 1.0), 0.25), (Vec2::new(-2.0, 0.5), 0.0)],
            shot: Some(ShotShown {
                from: Vec2::new(2.0, 0.0),
                target: Vec2::new(4.5, 0.3),
                open_angle: 0.2,
                total_open_angle: 0.3,
                chance: 0.6,
            }),
            tactics: vec![
                TacticShown {
                    id: 0,
                    odds: TacticOdds {
                        goalkeeper: 0.9,
                        marked: Some(3),
                        mark: 0.1,
                        ..TacticOdds::default()
                    },
                    detected: Some(OpponentTactic::Goalkeeper),
                },
                TacticShown {
                    id: 4,
                    odds: TacticOdds {
                        mark: 0.7,
                        marked: Some(6),
                        wall: 0.2,
                        ..TacticOdds::default()
                    },
                    detected: Some(OpponentTactic::Mark(6)),
                },
                TacticShown {
                    id: 5,
                    odds: TacticOdds::default(),
                    detected: None,
                },
                TacticShown {
                    id: 6,
                    odds: TacticOdds {
                        primary_defense: 0.8,
                        ..TacticOdds::default()
                    },
                    detected: Some(OpponentTactic::PrimaryDefense),
                },
                TacticShown {
                    id: 7,
                    odds: TacticOdds {
                        wall: 0.6,
                        ..TacticOdds::default()
                    },
                    detected: Some(OpponentTactic::Wall),
                },
            ],
            defense: Some(DefenseShown {
                threat: Vec2::new(-1.0, 0.5),
                receiver: Some(4),
                guards: vec![
                    GuardShown {
                        pos: Vec2::new(-2.0, 1.0),
                        guarded: Some((5, Block::Shot)),
                        robot: Some(6),
                        held: true,
                    },
                    GuardShown {
                        pos: Vec2::new(-1.5, 0.0),
                        guarded: Some((5, Block::Pass)),
                        robot: None,
                        held: false,
                    },
                    GuardShown {
                        pos: Vec2::new(-3.0, -1.0),
                        guarded: None,
                        robot: Some(2),
                        held: false,
                    },
                ],
            }),
        };
        let frame = StrategyDebugFrame::new(FrameHeader::default(), 9.0, &debug);
        // The guards' codes as the frame documents them.
        let guards: Vec<(u8, u8, u8, u8)> = frame.guards[..3]
            .iter()
            .map(|g| (g.opponent, g.block, g.robot, g.held))
            .collect();
        assert_eq!(guards, [(5, 1, 6, 1), (5, 2, NO_ROBOT, 0), (NO_ROBOT, 0, 2, 0)]);
        // The codes as the frame documents them (a swap both ways would round-trip).
        let codes: Vec<(u8, u8)> = frame.tactics[..5].iter().map(|t| (t.detected, t.marked)).collect();
        assert_eq!(codes, [(1, 3), (3, 6), (0, NO_ROBOT), (2, NO_ROBOT), (4, NO_ROBOT)]);
        assert_eq!(StrategyDebug::from(&frame), debug);
        // Samples beyond the capacity are left out, not wrapped.
        let many = StrategyDebug {
            pass_samples: vec![(Vec2::new(0.0, 0.0), 1.0); MAX_PASS_SAMPLES + 10],
            ..StrategyDebug::default()
        };
        let frame = StrategyDebugFrame::new(FrameHeader::default(), 9.0, &many);
        assert_eq!(StrategyDebug::from(&frame).pass_samples.len(), MAX_PASS_SAMPLES);
    }
}
