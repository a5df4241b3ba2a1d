//! The value of a pass location (seed section 3.1, algorithms.md section 4):
//! Value(x) = P(receive | x) * P(goal | receive, x), each a product of condition factors,
//! c1..c5 for the reception and c'1..c'4 (`g1..g4` here) for the goal.
//!
//! Every factor is smooth: a logistic in a margin (a time race, a distance) or a prior blended
//! in by one, never a step, so the value has gradients and a sampling search sees which way is
//! better. [`evaluate`] allocates nothing; [`PassSearch`] samples around the previous best each
//! frame, as the seed does, plus a few global samples.

use super::shot::{self, GoalMouth, Shot};
use domain::ball::{BallModel, BallPath, BallPhase, ChipModel};
use domain::calc_motion::{time_2d, time_2d_upper_bound, MotionLimits};
use domain::field::Field;
use domain::geometry::{closest_point_on_segment, cross, Vec2};
use domain::random::SplitMix64;
use domain::rules::MAX_KICK_SPEED;
use domain::{RobotState, ROBOT};

/// Robot centre to ball centre at contact (m): an opponent blocks a ball passing this near.
const CONTACT_DISTANCE: f64 = ROBOT.ball_contact_distance();
/// Upper bound of `PassParams::pass_line_samples`.
const MAX_LINE_SAMPLES: usize = 32;
/// A race won by this many race time scales changes its logistic by at most
/// logistic(-10) = 5e-5: such races are decided by bounds or skipped (the value's only,
/// invisible, steps).
const NEGLIGIBLE_RACE: f64 = 10.0;
/// Bounds of a time this many race time scales apart are as good as the time: the logistic's
/// slope is at most 1/4, so a race changes by at most 5e-5.
const SETTLED_RACE: f64 = 2e-4;
/// Races closer than this many time scales (logistic between 0.007 and 0.993) are refined
/// between the samples.
const OPEN_RACE: f64 = 5.0;
/// Halvings of the sample spacing in that refinement.
const REFINEMENTS: usize = 2;
/// A chip flying over the touch height wins its race by this many race time scales more:
/// logistic(20) = 1 - 2e-9, out of reach.
const HIGH_BALL_RACE: f64 = 2.0 * NEGLIGIBLE_RACE;
/// Once a c2 product falls below this, the remaining opponents are not looked at.
const NEGLIGIBLE_FREE: f64 = 1e-4;
/// Hops of a chip followed before the rest is taken as rolling.
const MAX_CHIP_HOPS: usize = 8;
/// Below this (m) a pass has no direction.
const MIN_PASS_DISTANCE: f64 = 1e-9;

/// The tunable defaults of algorithms.md section 4 (and the softness of each logistic).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassParams {
    /// tau: time scale of the races of c1, c2 and c'1 (s).
    pub race_time_scale: f64,
    /// t_min: the ball must travel at least this long for the receiver to react (s), c3.
    pub min_pass_time: f64,
    /// Softness of c3 (s).
    pub min_pass_time_scale: f64,
    /// d_max: longer passes are inaccurate (m), c4.
    pub max_pass_distance: f64,
    /// Softness of c4 (m).
    pub max_pass_distance_scale: f64,
    /// Keep this far from both defense areas (m), c5.
    pub defense_area_margin: f64,
    /// Keep this far inside the field boundary (m), c5.
    pub boundary_margin: f64,
    /// Keep this far from every teammate (m), c5.
    pub teammate_margin: f64,
    /// Softness of the margins of c5 and of the defense area's edge in c'4 (m).
    pub margin_scale: f64,
    /// p_gmin: c'2 at zero open angle.
    pub min_goal_prior: f64,
    /// theta_max: c'2 is 1 from this open angle on (rad).
    pub full_open_angle: f64,
    /// p_turn: c'3 when the receiver has to turn before shooting.
    pub turn_prior: f64,
    /// A one-touch redirect is possible below this angle between the incoming ball (reversed)
    /// and the shot (rad), c'3.
    pub redirect_angle: f64,
    /// Softness of c'3 around `redirect_angle` (rad).
    pub redirect_angle_scale: f64,
    /// p_out: c'4 outside their defense area.
    pub outside_defense_area_prior: f64,
    /// A chip pass's c2 is multiplied by this (it is less accurate than a flat pass).
    pub chip_prior: f64,
    /// The chip kicker's launch angle above the carpet (rad).
    pub chip_angle: f64,
    /// A chip's first hop lands this fraction of the pass distance away.
    pub chip_first_hop_fraction: f64,
    /// A chip is touchable from this far over the touch height, fully from this far under it
    /// (m).
    pub chip_height_scale: f64,
    /// The chip's flight.
    pub chip_model: ChipModel,
    /// A flat pass is kicked so that it arrives at this speed (m/s)...
    pub receive_speed: f64,
    /// ... but never faster than this (m/s); chips too.
    pub max_kick_speed: f64,
    /// The receiver's shot speed (m/s), c'1.
    pub shot_speed: f64,
    /// Points sampled along the pass line for c2 (besides each opponent's nearest ones).
    pub pass_line_samples: usize,
    /// The ablation: a location's value is c1 alone (who gets there first), the other eight
    /// factors still computed and reported.
    pub c1_only: bool,
}

impl Default for PassParams {
    fn default() -> Self {
        Self {
            race_time_scale: 0.1,
            min_pass_time: 0.3,
            min_pass_time_scale: 0.05,
            max_pass_distance: 6.0,
            max_pass_distance_scale: 0.3,
            defense_area_margin: 0.3,
            boundary_margin: 0.2,
            teammate_margin: 0.5,
            margin_scale: 0.1,
            min_goal_prior: 0.1,
            full_open_angle: 15f64.to_radians(),
            turn_prior: 0.7,
            redirect_angle: 60f64.to_radians(),
            redirect_angle_scale: 5f64.to_radians(),
            outside_defense_area_prior: 0.6,
            chip_prior: 0.6,
            chip_angle: 45f64.to_radians(),
            chip_first_hop_fraction: 0.5,
            chip_height_scale: 0.02,
            chip_model: ChipModel::default(),
            receive_speed: 1.5,
            max_kick_speed: MAX_KICK_SPEED,
            shot_speed: 6.0,
            pass_line_samples: 10,
            c1_only: false,
        }
    }
}

/// What a pass from `ball` to one receiver is weighed against.
#[derive(Clone, Copy, Debug)]
pub struct PassScene<'a> {
    /// The pass origin x0.
    pub ball: Vec2,
    pub receiver: &'a RobotState,
    /// Our robots except the passer and the receiver (c5, and obstacles of the shot).
    pub teammates: &'a [RobotState],
    /// Their robots, the goalkeeper included.
    pub opponents: &'a [RobotState],
    /// The id of their goalkeeper among `opponents` (c'1).
    pub their_keeper: Option<u8>,
    pub field: &'a Field,
    pub ball_model: &'a BallModel,
    pub our_limits: &'a MotionLimits,
    pub their_limits: &'a MotionLimits,
    pub params: &'a PassParams,
}

/// The nine factors, each in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Factors {
    /// No opponent reaches x before the receiver.
    pub c1: f64,
    /// No opponent intercepts the ball on its way (a chip's includes the chip prior).
    pub c2: f64,
    /// The ball travels long enough for the receiver to react.
    pub c3: f64,
    /// The pass is short enough to be accurate.
    pub c4: f64,
    /// x keeps its distance to the defense areas, the boundary and the teammates.
    pub c5: f64,
    /// c'1: the shot from x beats their goalkeeper.
    pub g1: f64,
    /// c'2: the open angle on their goal is wide enough.
    pub g2: f64,
    /// c'3: a one-touch redirect is possible (else the turn prior).
    pub g3: f64,
    /// c'4: x is inside their defense area (else the outside prior).
    pub g4: f64,
}

/// The value of receiving a pass at one point, with what it is made of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassValue {
    /// receive * score.
    pub value: f64,
    /// P(receive | x) = c1 c2 c3 c4 c5.
    pub receive: f64,
    /// P(goal | receive, x) = c'1 c'2 c'3 c'4.
    pub score: f64,
    pub factors: Factors,
    /// The kick speed (m/s): flat, to arrive at the receive speed; a chip's launch speed.
    pub kick_speed: f64,
    /// The ball's travel time from x0 to x (s); infinite when it never gets there.
    pub ball_time: f64,
    /// A chip pass is the better way to get the ball there.
    pub chip: bool,
    /// The best shot from x, past every robot but the receiver.
    pub shot: Option<Shot>,
}

impl PassValue {
    /// The value of a pass that cannot be made (non-finite inputs).
    fn impossible() -> Self {
        Self {
            value: 0.0,
            receive: 0.0,
            score: 0.0,
            factors: Factors::default(),
            kick_speed: 0.0,
            ball_time: f64::INFINITY,
            chip: false,
            shot: None,
        }
    }
}

/// The value of receiving the pass at `x` (seed equation 4, approximated as in 3.1).
pub fn evaluate(scene: &PassScene, x: Vec2) -> PassValue {
    evaluate_above(scene, x, f64::NEG_INFINITY).unwrap_or_else(PassValue::impossible)
}

/// `evaluate`, or `None` as soon as the value is known to be at most `floor`: the cheap
/// factors first (c3 at its larger of the flat and the chip pass, c4, c5, the chance of
/// scoring), then c1, and the interception race c2 (the dearest) last. A search keeping the
/// best of its samples chooses the same with `floor` its best so far.
pub fn evaluate_above(scene: &PassScene, x: Vec2, floor: f64) -> Option<PassValue> {
    let params = scene.params;
    if !(is_finite(x) && is_finite(scene.ball) && is_finite(scene.receiver.pos)) {
        return Some(PassValue::impossible());
    }
    let line = PassLine::new(scene.ball, x);

    let flat_speed = scene
        .ball_model
        .kick_speed_for(line.distance, params.receive_speed)
        .min(params.max_kick_speed)
        .max(0.0);
    let flat = scene.ball_model.kicked(flat_speed);
    let flat_time = flat.time_to_distance(line.distance).unwrap_or(f64::INFINITY);
    let chip_prior = probability(params.chip_prior);
    let chip_option = ChipPass::new(params, line.distance).filter(|chip| chip.arrival_time.is_finite());
    let c3_of = |ball_time: f64| logistic((ball_time - params.min_pass_time) / params.min_pass_time_scale);
    let c4 = logistic((params.max_pass_distance - line.distance) / params.max_pass_distance_scale);
    let c5 = reception_room(scene, x);
    let Scoring {
        shot,
        target,
        g1,
        g2,
        g4,
    } = scoring(scene, x);
    // The angle between the ball's way back (x -> x0) and the shot (x -> target).
    let (back, ahead) = (scene.ball - x, target - x);
    let turn = cross(back, ahead).abs().atan2(back.dot(&ahead));
    let g3 = blend(
        params.turn_prior,
        logistic((params.redirect_angle - turn) / params.redirect_angle_scale),
    );
    let score = g1 * g2 * g3 * g4;
    // c3 grows with the ball's time: the slower of the two passes bounds it.
    let slowest = chip_option
        .as_ref()
        .map_or(flat_time, |chip| chip.arrival_time.max(flat_time));
    let below = |bound: f64| bound <= floor;
    if !params.c1_only && below(c3_of(slowest) * c4 * c5 * score) {
        return None;
    }
    let c1 = reception_race(scene, x);
    let bound = if params.c1_only {
        c1
    } else {
        c1 * c3_of(slowest) * c4 * c5 * score
    };
    if below(bound) {
        return None;
    }

    let flat_c2 = if flat_time.is_finite() {
        interception(scene, &line, PassBall::Flat(&flat), NEGLIGIBLE_FREE)
    } else {
        0.0
    };
    // A chip's c2 is at most its prior: only worth a look when the flat pass is worse, and only
    // until it falls below the flat pass.
    let chip = chip_option.filter(|_| chip_prior > flat_c2);
    let chip_c2 = chip.as_ref().map_or(0.0, |chip| {
        let give_up = (flat_c2 / chip_prior).max(NEGLIGIBLE_FREE);
        chip_prior * interception(scene, &line, PassBall::Chip(chip), give_up)
    });
    let chipped = chip_c2 > flat_c2;
    let (c2, kick_speed, ball_time) = match chip {
        Some(chip) if chipped => (chip_c2, chip.launch_speed, chip.arrival_time),
        _ => (flat_c2, flat_speed, flat_time),
    };
    let c3 = c3_of(ball_time);

    let factors = Factors {
        c1,
        c2,
        c3,
        c4,
        c5,
        g1,
        g2,
        g3,
        g4,
    };
    let receive = c1 * c2 * c3 * c4 * c5;
    Some(PassValue {
        value: if params.c1_only { c1 } else { receive * score },
        receive,
        score,
        factors,
        kick_speed: if kick_speed.is_finite() { kick_speed } else { 0.0 },
        ball_time: if ball_time.is_nan() { f64::INFINITY } else { ball_time },
        chip: chipped,
        shot,
    })
}

/// What scoring from x depends on besides the pass: the best shot (past every robot but the
/// receiver), its target, and the factors c'1, c'2 and c'4.
struct Scoring {
    shot: Option<Shot>,
    target: Vec2,
    g1: f64,
    g2: f64,
    g4: f64,
}

fn scoring(scene: &PassScene, x: Vec2) -> Scoring {
    let params = scene.params;
    let mouth = GoalMouth::their(scene.field);
    let others = scene
        .teammates
        .iter()
        .chain(scene.opponents)
        .filter_map(usable)
        .map(|(pos, _)| pos);
    let shot = shot::best_shot_among(x, &mouth, others, CONTACT_DISTANCE);
    let target = shot.map_or(mouth.middle(), |shot| shot.target);
    let g1 = keeper_race(scene, x, target);
    let open_angle = shot.map_or(0.0, |shot| shot.open_angle);
    let g2 = blend(params.min_goal_prior, smoothstep(open_angle / params.full_open_angle));
    let inside = -signed_distance_to_box(x, their_defense_area(scene.field));
    let g4 = blend(
        params.outside_defense_area_prior,
        logistic(inside / params.margin_scale),
    );
    Scoring {
        shot,
        target,
        g1,
        g2,
        g4,
    }
}

/// The chance of scoring with a shot from `x` by a robot that has the ball there facing the
/// goal (no turn: c'3 is 1): c'1 c'2 c'4, and the shot; none when the goal is covered. The
/// receiver of `scene` is the shooter (it is no obstacle); the pass origin is not used.
pub fn goal_chance(scene: &PassScene, x: Vec2) -> Option<(f64, Shot)> {
    if !is_finite(x) {
        return None;
    }
    let Scoring { shot, g1, g2, g4, .. } = scoring(scene, x);
    shot.map(|shot| (probability(g1 * g2 * g4), shot))
}

/// The straight line of the pass, from x0 to x.
struct PassLine {
    origin: Vec2,
    direction: Vec2,
    distance: f64,
}

impl PassLine {
    fn new(origin: Vec2, target: Vec2) -> Self {
        let offset = target - origin;
        let distance = offset.norm();
        let direction = if distance > MIN_PASS_DISTANCE {
            offset / distance
        } else {
            Vec2::x()
        };
        Self {
            origin,
            direction,
            distance,
        }
    }

    fn point(&self, along: f64) -> Vec2 {
        self.origin + self.direction * along
    }

    /// How far along the line `p` projects, within the line.
    fn along(&self, p: Vec2) -> f64 {
        (p - self.origin).dot(&self.direction).max(0.0).min(self.distance)
    }
}

/// How free of interception a pass is, for c2: per opponent, the worst point of the line (the
/// min over samples of logistic((t_opp - t_ball) / tau)), multiplied over the opponents as
/// independent threats. Stops once the product falls below `give_up`: it can only fall further.
///
/// t_opp is a lower bound of the opponent's CalcMotion2D time to any point within contact
/// distance of the line point, [`Mover::reach_time`] (pessimistic: an opponent looks a little
/// faster than it is). The samples are spread evenly along the line, plus the line points
/// nearest the opponent and its braking point (a robot standing on the line is caught
/// wherever it stands) and the edges of a chip's flight; open races are refined between
/// samples. An opponent that cannot come near the line until `NEGLIGIBLE_RACE` time scales
/// after the ball's arrival is skipped after one bound.
fn interception(scene: &PassScene, line: &PassLine, ball: PassBall, give_up: f64) -> f64 {
    let params = scene.params;
    let count = params.pass_line_samples.clamp(1, MAX_LINE_SAMPLES);
    let sample_at = |along: f64| ball.at(params, along);
    // The ball's side of the even samples is the same for every opponent.
    let mut even = [LineSample::default(); MAX_LINE_SAMPLES];
    for (k, sample) in even.iter_mut().take(count).enumerate() {
        *sample = sample_at(line.distance * (k + 1) as f64 / count as f64);
    }
    let even = &even[..count];
    let arrival = even[count - 1].time;
    // Where a chip rises out of reach and comes back down into it (where its lift starts):
    // the edges of its flight.
    let edges = match ball {
        PassBall::Chip(chip) => chip.crossings(params.chip_model.touch_height - params.chip_height_scale),
        PassBall::Flat(_) => None,
    }
    .map(|alongs| alongs.map(sample_at));
    let braking = scene.their_limits.max_accel.max(1e-9);
    let mut free = 1.0;
    for (pos, vel) in scene.opponents.iter().filter_map(usable) {
        let threat = Threat {
            mover: Mover::new(pos, vel, scene.their_limits),
            line,
            tau: params.race_time_scale,
        };
        if threat.out_of_reach(arrival) {
            continue;
        }
        let brake_point = pos + vel * (vel.norm() / (2.0 * braking));
        let (stand, stop) = (sample_at(line.along(pos)), sample_at(line.along(brake_point)));
        let [rise, fall] = edges.unwrap_or([stand; 2]);
        let first = [stand, stop, rise, fall];
        let first = if edges.is_some() { &first[..] } else { &first[..2] };
        // The logistic is monotonic: the worst sample is the one with the smallest margin.
        free *= logistic(threat.closest_race(even, first, sample_at));
        if free < give_up {
            break;
        }
    }
    free
}

/// The ball of a pass: a flat kick, or a chip.
#[derive(Clone, Copy, Debug)]
enum PassBall<'a> {
    Flat(&'a BallPath),
    Chip(&'a ChipPass),
}

impl PassBall<'_> {
    /// The ball's side of the line point `along` metres from x0.
    fn at(&self, params: &PassParams, along: f64) -> LineSample {
        match self {
            PassBall::Flat(path) => LineSample {
                along,
                time: path.time_to_distance(along).unwrap_or(f64::INFINITY),
                lift: 0.0,
            },
            PassBall::Chip(chip) => {
                let (time, height) = chip.at(along);
                let over = (height - params.chip_model.touch_height) / (2.0 * params.chip_height_scale);
                LineSample {
                    along,
                    time,
                    lift: HIGH_BALL_RACE * smoothstep(0.5 + over),
                }
            }
        }
    }
}

/// The ball's side of one point of the pass line.
#[derive(Clone, Copy, Debug, Default)]
struct LineSample {
    /// m from x0.
    along: f64,
    /// When the ball gets there (s, infinite if never).
    time: f64,
    /// What a chip's height adds to an opponent's race margin there: 0 under the touch height
    /// less `chip_height_scale`, `HIGH_BALL_RACE` (out of reach) over it plus as much, a
    /// smoothstep between; 0 for a flat pass.
    lift: f64,
}

/// One opponent against the ball along the pass line.
struct Threat<'a> {
    mover: Mover,
    line: &'a PassLine,
    tau: f64,
}

impl Threat<'_> {
    /// The smallest race margin (t_opp - t_ball) / tau + lift over the samples: at the
    /// `first` samples (those nearest the opponent, the edges of a chip's flight), the even
    /// ones, then, where the race is open (within `OPEN_RACE`), halfway to the neighbours of
    /// its closest sample, `REFINEMENTS` times, as the closest race may lie between samples.
    /// Where a chip is out of reach it cannot be caught: no race there.
    fn closest_race(&self, even: &[LineSample], first: &[LineSample], sample_at: impl Fn(f64) -> LineSample) -> f64 {
        // The closest race so far, and where along the line.
        let mut closest = (f64::INFINITY, 0.0);
        let consider = |sample: &LineSample, closest: &mut (f64, f64)| {
            if sample.lift >= HIGH_BALL_RACE {
                return;
            }
            let reach = self.mover.reach_time(self.line.point(sample.along), CONTACT_DISTANCE);
            let race = (reach - sample.time) / self.tau + sample.lift;
            if race < closest.0 {
                *closest = (race, sample.along);
            }
        };
        for sample in first.iter().chain(even) {
            consider(sample, &mut closest);
        }
        if (-OPEN_RACE..OPEN_RACE).contains(&closest.0) {
            let mut step = self.line.distance / even.len() as f64;
            for _ in 0..REFINEMENTS {
                step *= 0.5;
                let along = closest.1;
                for candidate in [along - step, along + step] {
                    consider(&sample_at(candidate.max(0.0).min(self.line.distance)), &mut closest);
                }
            }
        }
        closest.0
    }

    /// Whether the opponent cannot come near the line until `NEGLIGIBLE_RACE` time scales
    /// after `ball_time` (the ball's arrival at x: it is latest there).
    fn out_of_reach(&self, ball_time: f64) -> bool {
        let (start, end) = (self.line.origin, self.line.point(self.line.distance));
        let bound = self.mover.segment_reach_time(start, end, CONTACT_DISTANCE);
        (bound - ball_time) / self.tau > NEGLIGIBLE_RACE
    }
}

/// A chip pass whose first hop lands `chip_first_hop_fraction` of the way, launched at
/// `chip_angle`: its hops in closed form (ChipModel's bounces), then the roll.
#[derive(Clone, Copy, Debug)]
struct ChipPass {
    hops: [Hop; MAX_CHIP_HOPS],
    hop_count: usize,
    /// Where (m along the line) and when (s) the roll starts.
    roll_start: (f64, f64),
    roll: BallPath,
    gravity: f64,
    launch_speed: f64,
    /// When the ball gets to the pass target (s), infinite if it never does.
    arrival_time: f64,
}

#[derive(Clone, Copy, Debug, Default)]
struct Hop {
    start_time: f64,
    start_along: f64,
    speed_xy: f64,
    speed_z: f64,
    airtime: f64,
}

impl ChipPass {
    fn new(params: &PassParams, distance: f64) -> Option<Self> {
        let model = &params.chip_model;
        let gravity = model.gravity.abs().max(1e-6);
        let (sin, cos) = params.chip_angle.sin_cos();
        // The first hop covers v^2 sin(2 angle) / g.
        let first_hop = params.chip_first_hop_fraction * distance;
        let needed = (first_hop * gravity / (2.0 * sin * cos)).sqrt();
        if needed.is_nan() || needed <= 0.0 {
            return None;
        }
        let launch_speed = needed.min(params.max_kick_speed);
        let (mut speed_xy, mut speed_z) = (launch_speed * cos, launch_speed * sin);
        if !(speed_xy > 1e-6 && speed_z > 0.0 && speed_xy.is_finite() && speed_z.is_finite()) {
            return None;
        }
        let mut chip = Self {
            hops: [Hop::default(); MAX_CHIP_HOPS],
            hop_count: 0,
            roll_start: (0.0, 0.0),
            roll: BallPath::new(0.0, 0.0, 1.0, 1.0),
            gravity,
            launch_speed,
            arrival_time: f64::INFINITY,
        };
        let (mut along, mut time) = (0.0, 0.0);
        while chip.hop_count < MAX_CHIP_HOPS && speed_z * speed_z / (2.0 * gravity) >= model.min_hop_height {
            let airtime = model.hop_time(speed_z);
            chip.hops[chip.hop_count] = Hop {
                start_time: time,
                start_along: along,
                speed_xy,
                speed_z,
                airtime,
            };
            along += speed_xy * airtime;
            time += airtime;
            speed_xy *= if chip.hop_count == 0 {
                model.first_bounce_damping_xy
            } else {
                model.later_bounce_damping_xy
            };
            speed_z *= model.bounce_damping_z;
            chip.hop_count += 1;
        }
        let rolling = BallModel {
            acc_roll: model.acc_roll,
            ..BallModel::default()
        };
        chip.roll_start = (along, time);
        chip.roll = rolling.path(speed_xy.abs(), BallPhase::Rolling);
        chip.arrival_time = chip.at(distance).0;
        Some(chip)
    }

    /// How far along the line the first hop rises through `height` and comes back down
    /// through it, if it gets over it.
    fn crossings(&self, height: f64) -> Option<[f64; 2]> {
        let hop = self.hops[..self.hop_count].first()?;
        let discriminant = hop.speed_z * hop.speed_z - 2.0 * self.gravity * height;
        (discriminant > 0.0).then(|| {
            let root = discriminant.sqrt();
            [hop.speed_z - root, hop.speed_z + root].map(|vz| hop.speed_xy * vz / self.gravity)
        })
    }

    /// When the ball passes `along` metres along the line (s, infinite if never) and how high
    /// it is then (m).
    fn at(&self, along: f64) -> (f64, f64) {
        for hop in &self.hops[..self.hop_count] {
            let flown = along - hop.start_along;
            if flown < hop.speed_xy * hop.airtime {
                let t = (flown / hop.speed_xy).max(0.0);
                let height = hop.speed_z * t - 0.5 * self.gravity * t * t;
                return (hop.start_time + t, height.max(0.0));
            }
        }
        let (start_along, start_time) = self.roll_start;
        let time = self
            .roll
            .time_to_distance(along - start_along)
            .map_or(f64::INFINITY, |t| start_time + t);
        (time, 0.0)
    }
}

/// A robot's state with the limits of any straight line through it, for cheap lower bounds
/// of its CalcMotion2D times: CalcMotion2D keeps |a| <= A and |v| <= max(V, |v0|) (see
/// calc_motion's `time_2d_lower_bound`), so the projection of its trajectory on any line is a
/// 1D motion within these limits that ends at rest where the 2D one does.
struct Mover {
    pos: Vec2,
    vel: Vec2,
    accel: f64,
    inv_accel: f64,
    speed_cap: f64,
}

impl Mover {
    fn new(pos: Vec2, vel: Vec2, limits: &MotionLimits) -> Self {
        // The clamps of calc_motion's limits: a NaN or zero limit is tiny, not a division by 0.
        let accel = if limits.max_accel > 1e-9 {
            limits.max_accel.min(1e6)
        } else {
            1e-9
        };
        Self {
            pos,
            vel,
            accel,
            inv_accel: 1.0 / accel,
            speed_cap: limits.max_speed.max(vel.norm()).max(1e-9),
        }
    }

    /// A lower bound of the time to come to rest within `radius` of `point`: along the line
    /// toward the point, every such target is at least `distance - radius` away.
    fn reach_time(&self, point: Vec2, radius: f64) -> f64 {
        self.rest_time_beyond(point - self.pos, radius)
    }

    /// [`Mover::reach_time`] for every point of the segment [a, b] at once: along the line
    /// toward the segment's point nearest the robot, every target within `radius` of the
    /// segment is at least `distance - radius` away (the segment is convex).
    fn segment_reach_time(&self, a: Vec2, b: Vec2, radius: f64) -> f64 {
        self.rest_time_beyond(closest_point_on_segment(self.pos, a, b) - self.pos, radius)
    }

    /// The fastest 1D motion, along `offset`, from the robot's speed along it to rest anywhere
    /// at least |offset| - `radius` ahead: when braking alone ends that far, the braking time;
    /// else the time-optimal profile to rest exactly there (algorithms.md section 1: a
    /// triangle, or a trapezoid at the speed cap), which the farther targets only lengthen.
    fn rest_time_beyond(&self, offset: Vec2, radius: f64) -> f64 {
        let length = offset.norm();
        let distance = length - radius;
        if distance.is_nan() || distance <= 0.0 {
            return 0.0;
        }
        let toward = self.vel.dot(&offset) / length;
        let (accel, inv_accel) = (self.accel, self.inv_accel);
        if toward > 0.0 && toward * toward >= 2.0 * accel * distance {
            return toward * inv_accel;
        }
        // The peak speed of a triangle: (peak^2 - toward^2) / 2A + peak^2 / 2A = distance (a
        // speed away from the target first brakes through zero, which the formula includes).
        let peak = (accel * distance + 0.5 * toward * toward).sqrt();
        let cap = self.speed_cap.max(toward.abs());
        if peak <= cap {
            (2.0 * peak - toward) * inv_accel
        } else {
            let cruise = distance - (2.0 * cap * cap - toward * toward) * 0.5 * inv_accel;
            (2.0 * cap - toward) * inv_accel + cruise / cap
        }
    }
}

/// c1 = logistic((t_opp - t_R) / tau), t_opp the smallest CalcMotion2D time of any opponent
/// to x. Exact times only where the race is open: a race won by `NEGLIGIBLE_RACE` time scales
/// changes c1 by less than 5e-5, so where cheap bounds (a lower bound of every time, the upper
/// bound `time_2d_upper_bound`) already show such a margin, the bounds stand in for the times.
/// Otherwise branch and bound: the time only for opponents whose lower bound could still beat
/// the fastest so far.
fn reception_race(scene: &PassScene, x: Vec2) -> f64 {
    let (limits, tau) = (scene.their_limits, scene.params.race_time_scale);
    let Some((receiver_pos, receiver_vel)) = usable(scene.receiver) else {
        return 0.0;
    };
    let race = |opponent: f64, receiver: f64| (opponent - receiver) / tau;
    let bound = |pos: Vec2, vel: Vec2| Mover::new(pos, vel, limits).reach_time(x, 0.0);
    let mut most_promising: Option<(f64, Vec2, Vec2)> = None;
    for (pos, vel) in scene.opponents.iter().filter_map(usable) {
        let lower = bound(pos, vel);
        if most_promising.is_none_or(|(best, _, _)| lower < best) {
            most_promising = Some((lower, pos, vel));
        }
    }
    let receiver_lower = Mover::new(receiver_pos, receiver_vel, scene.our_limits).reach_time(x, 0.0);
    let receiver_upper = time_2d_upper_bound(receiver_pos, receiver_vel, x, scene.our_limits);
    let Some((lowest, first_pos, first_vel)) = most_promising else {
        return logistic(race(f64::INFINITY, receiver_upper));
    };
    if race(lowest, receiver_upper) > NEGLIGIBLE_RACE {
        return logistic(race(lowest, receiver_upper));
    }
    let first_upper = time_2d_upper_bound(first_pos, first_vel, x, limits);
    if race(first_upper, receiver_lower) < -NEGLIGIBLE_RACE {
        return logistic(race(first_upper, receiver_lower));
    }
    let receiver = settled_time(receiver_lower, receiver_upper, tau, || {
        time_2d(receiver_pos, receiver_vel, x, scene.our_limits)
    });
    let mut fastest = settled_time(lowest, first_upper, tau, || time_2d(first_pos, first_vel, x, limits));
    for (pos, vel) in scene.opponents.iter().filter_map(usable) {
        if race(fastest, receiver) < -NEGLIGIBLE_RACE {
            break;
        }
        let lower = bound(pos, vel);
        if lower < fastest && race(lower, receiver) <= NEGLIGIBLE_RACE {
            let upper = time_2d_upper_bound(pos, vel, x, limits);
            fastest = fastest.min(settled_time(lower, upper, tau, || time_2d(pos, vel, x, limits)));
        }
    }
    logistic(race(fastest, receiver))
}

/// A CalcMotion2D time between the bounds `lower` and `upper`: `exact` only when they differ
/// by more than `SETTLED_RACE` time scales `tau` (a robot at rest, where both are exact, never
/// needs it).
fn settled_time(lower: f64, upper: f64, tau: f64, exact: impl FnOnce() -> f64) -> f64 {
    if (upper - lower) / tau <= SETTLED_RACE {
        upper
    } else {
        exact()
    }
}

/// c5: logistics of the margins to both defense areas, the field boundary and each teammate.
fn reception_room(scene: &PassScene, x: Vec2) -> f64 {
    let params = scene.params;
    let room = |distance: f64, margin: f64| logistic((distance - margin) / params.margin_scale);
    let field = scene.field;
    let boundary = (field.half_length() - x.x.abs()).min(field.half_width() - x.y.abs());
    let mut c5 = room(boundary, params.boundary_margin)
        * room(
            signed_distance_to_box(x, their_defense_area(field)),
            params.defense_area_margin,
        )
        * room(
            signed_distance_to_box(x, our_defense_area(field)),
            params.defense_area_margin,
        );
    for (pos, _) in scene.teammates.iter().filter_map(usable) {
        c5 *= room((x - pos).norm(), params.teammate_margin);
    }
    c5
}

/// c'1: the shot from x (at the shot speed, toward `target`) passes the point where their
/// keeper could block it before the keeper's hull gets there. The block point is the point of
/// the shot segment nearest the keeper; the keeper only needs to come within contact distance.
fn keeper_race(scene: &PassScene, x: Vec2, target: Vec2) -> f64 {
    let keeper = scene
        .their_keeper
        .and_then(|id| scene.opponents.iter().find(|robot| robot.id == id))
        .and_then(usable);
    let Some((pos, vel)) = keeper else {
        return 1.0;
    };
    let block = closest_point_on_segment(pos, x, target);
    let gap = pos - block;
    let gap_length = gap.norm();
    let reach = if gap_length > CONTACT_DISTANCE {
        block + gap * (CONTACT_DISTANCE / gap_length)
    } else {
        pos
    };
    let shot_time = scene
        .ball_model
        .time_to_distance(scene.params.shot_speed, (block - x).norm())
        .unwrap_or(f64::INFINITY);
    let race = |keeper_time: f64| (keeper_time - shot_time) / scene.params.race_time_scale;
    // Cheap bounds first: where they already decide the race, the exact time is not needed.
    let lower = Mover::new(pos, vel, scene.their_limits).reach_time(reach, 0.0);
    if race(lower) > NEGLIGIBLE_RACE {
        return logistic(race(lower));
    }
    let upper = time_2d_upper_bound(pos, vel, reach, scene.their_limits);
    if race(upper) < -NEGLIGIBLE_RACE {
        return logistic(race(upper));
    }
    let tau = scene.params.race_time_scale;
    logistic(race(settled_time(lower, upper, tau, || {
        time_2d(pos, vel, reach, scene.their_limits)
    })))
}

/// An axis-aligned box as (min corner, max corner).
pub(crate) type Box2 = (Vec2, Vec2);

pub(crate) fn their_defense_area(field: &Field) -> Box2 {
    let (x, half) = (field.half_length(), field.defense_width / 2.0);
    (Vec2::new(x - field.defense_depth, -half), Vec2::new(x, half))
}

fn our_defense_area(field: &Field) -> Box2 {
    let (x, half) = (field.half_length(), field.defense_width / 2.0);
    (Vec2::new(-x, -half), Vec2::new(-x + field.defense_depth, half))
}

/// The distance from `p` to the box, negative inside (minus the depth).
pub(crate) fn signed_distance_to_box(p: Vec2, (min, max): Box2) -> f64 {
    let dx = (min.x - p.x).max(p.x - max.x);
    let dy = (min.y - p.y).max(p.y - max.y);
    if dx <= 0.0 && dy <= 0.0 {
        dx.max(dy)
    } else {
        dx.max(0.0).hypot(dy.max(0.0))
    }
}

/// A robot's position and velocity, if its position is known (an unknown velocity is taken
/// as zero).
fn usable(robot: &RobotState) -> Option<(Vec2, Vec2)> {
    let vel = if is_finite(robot.vel) { robot.vel } else { Vec2::zeros() };
    is_finite(robot.pos).then_some((robot.pos, vel))
}

pub(crate) fn is_finite(p: Vec2) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

/// 1 / (1 + e^-z), with NaN (a race between two unknowns) taken as lost: 0.
pub(crate) fn logistic(z: f64) -> f64 {
    if z.is_nan() {
        0.0
    } else {
        1.0 / (1.0 + (-z).exp())
    }
}

/// 3 s^2 - 2 s^3 on s clamped to [0, 1] (NaN -> 0): 0 and 1 with zero slope at the ends, so
/// c'2 reaches exactly 1 at theta_max without a kink.
fn smoothstep(s: f64) -> f64 {
    let s = probability(s);
    s * s * (3.0 - 2.0 * s)
}

/// `p` clamped to [0, 1], NaN -> 0.
fn probability(p: f64) -> f64 {
    if p > 0.0 {
        p.min(1.0)
    } else {
        0.0
    }
}

/// A prior raised toward 1 by `weight` in [0, 1]: prior + (1 - prior) weight.
fn blend(prior: f64, weight: f64) -> f64 {
    let prior = probability(prior);
    prior + (1.0 - prior) * probability(weight)
}

/// How the search samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchParams {
    /// Local samples are uniform in a disc of this radius around the previous best (m).
    pub local_radius: f64,
    pub local_samples: usize,
    /// Samples over the whole field (inside the boundary margin, outside the defense areas).
    pub global_samples: usize,
    /// A sample farther than `local_radius` from the previous best replaces it only if its
    /// value beats the best near it by this fraction (0.1 = 10 %).
    pub jump_gain: f64,
}

impl Default for SearchParams {
    fn default() -> Self {
        Self {
            local_radius: 0.5,
            local_samples: 20,
            global_samples: 8,
            jump_gain: 0.1,
        }
    }
}

/// The seed's random search for the best pass location of one receiver, one step a frame:
/// only locations near the previous best are searched, so the receiver's target does not jump,
/// except for a few global samples that may take over with a clear gain.
#[derive(Clone, Debug)]
pub struct PassSearch {
    best: Option<Vec2>,
    rng: SplitMix64,
    samples: Vec<(Vec2, f64)>,
    /// Skip the samples that cannot beat the step's best (`step_with`).
    prune: bool,
}

impl PassSearch {
    pub fn new(seed: u64) -> Self {
        Self {
            best: None,
            rng: SplitMix64::new(seed),
            samples: Vec::new(),
            prune: true,
        }
    }

    /// The best location so far.
    pub fn best(&self) -> Option<Vec2> {
        self.best
    }

    /// The last step's sampled points and their values (the seed's figure 2, for a viewer):
    /// those evaluated in full, the ones shown unable to beat the step's best being skipped.
    pub fn samples(&self) -> &[(Vec2, f64)] {
        &self.samples
    }

    /// Re-evaluates the previous best, samples around it and over the field, and keeps the
    /// best; `None` only when nothing could be sampled (no samples, a non-finite field).
    pub fn step(&mut self, scene: &PassScene, search: &SearchParams) -> Option<(Vec2, PassValue)> {
        self.step_with(scene, search, true)
    }

    /// `step`; with `prune` off every sample is evaluated in full (the same choice, dearer).
    fn step_with(&mut self, scene: &PassScene, search: &SearchParams, prune: bool) -> Option<(Vec2, PassValue)> {
        self.samples.clear();
        self.prune = prune;
        let previous = self.best.filter(|&p| is_finite(p));
        let radius = search.local_radius.max(0.0);
        let mut near: Option<(Vec2, PassValue)> = None;
        let mut far: Option<(Vec2, PassValue)> = None;
        let mut global_samples = search.global_samples;
        match previous {
            Some(center) => {
                self.consider(scene, center, &mut near, f64::NEG_INFINITY);
                for _ in 0..search.local_samples {
                    let offset = self.point_in_disc(radius);
                    self.consider(
                        scene,
                        scene.field.clamp(center + offset, 0.0),
                        &mut near,
                        f64::NEG_INFINITY,
                    );
                }
            }
            // Nothing to stay near: every sample is global.
            None => global_samples += search.local_samples,
        }
        let jump = 1.0 + search.jump_gain.max(0.0);
        for _ in 0..global_samples {
            let point = self.point_on_field(scene);
            let is_near = previous.is_some_and(|center| (point - center).norm() <= radius);
            if is_near {
                self.consider(scene, point, &mut near, f64::NEG_INFINITY);
            } else {
                // A far point is taken only with the jump margin over the near best.
                let floor = near.map_or(f64::NEG_INFINITY, |(_, n)| n.value * jump);
                self.consider(scene, point, &mut far, floor);
            }
        }
        let chosen = match (near, far) {
            (Some(near), Some(far)) if far.1.value > near.1.value * jump => far,
            (Some(near), _) => near,
            (None, far) => far?,
        };
        if !is_finite(chosen.0) {
            return None;
        }
        self.best = Some(chosen.0);
        Some(chosen)
    }

    /// Evaluates `point` and keeps it if it beats `best` (and `floor`); a point shown unable
    /// to is skipped before its dearest factors are computed, and is not among the samples.
    fn consider(&mut self, scene: &PassScene, point: Vec2, best: &mut Option<(Vec2, PassValue)>, floor: f64) {
        let floor = match best {
            _ if !self.prune => f64::NEG_INFINITY,
            Some((_, current)) => current.value.max(floor),
            None => floor,
        };
        let Some(value) = evaluate_above(scene, point, floor) else {
            return;
        };
        self.samples.push((point, value.value));
        if best.is_none_or(|(_, current)| value.value > current.value) {
            *best = Some((point, value));
        }
    }

    /// Uniform in the disc of `radius` around the origin.
    fn point_in_disc(&mut self, radius: f64) -> Vec2 {
        let distance = radius * self.rng.unit().sqrt();
        let angle = self.rng.uniform(0.0, std::f64::consts::TAU);
        Vec2::new(distance * angle.cos(), distance * angle.sin())
    }

    /// Uniform on the field inside the boundary margin, pushed out of the defense areas.
    fn point_on_field(&mut self, scene: &PassScene) -> Vec2 {
        let (field, params) = (scene.field, scene.params);
        let half_length = (field.half_length() - params.boundary_margin).max(0.0);
        let half_width = (field.half_width() - params.boundary_margin).max(0.0);
        let point = Vec2::new(
            self.rng.uniform(-half_length, half_length),
            self.rng.uniform(-half_width, half_width),
        );
        field.outside_defense_areas(point, params.defense_area_margin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot(id: u8, x: f64, y: f64) -> RobotState {
        RobotState {
            id,
            pos: Vec2::new(x, y),
            ..RobotState::default()
        }
    }

    /// An owned scene to build variations of: the ball at the centre, the receiver at
    /// (1.5, 1.0), nobody else, Division B (their defense area x in [3.5, 4.5], |y| <= 1).
    #[derive(Clone)]
    struct Setup {
        ball: Vec2,
        receiver: RobotState,
        teammates: Vec<RobotState>,
        opponents: Vec<RobotState>,
        keeper: Option<u8>,
        field: Field,
        ball_model: BallModel,
        limits: MotionLimits,
        params: PassParams,
    }

    impl Setup {
        fn new() -> Self {
            Self {
                ball: Vec2::zeros(),
                receiver: robot(1, 1.5, 1.0),
                teammates: vec![],
                opponents: vec![],
                keeper: None,
                field: Field::division_b(),
                ball_model: BallModel::default(),
                limits: MotionLimits::default(),
                params: PassParams::default(),
            }
        }

        fn ball(mut self, x: f64, y: f64) -> Self {
            self.ball = Vec2::new(x, y);
            self
        }

        fn opponent(mut self, x: f64, y: f64) -> Self {
            self.opponents.push(robot(10 + self.opponents.len() as u8, x, y));
            self
        }

        fn keeper(mut self, x: f64, y: f64) -> Self {
            self.opponents.push(robot(0, x, y));
            self.keeper = Some(0);
            self
        }

        fn teammate(mut self, x: f64, y: f64) -> Self {
            self.teammates.push(robot(2 + self.teammates.len() as u8, x, y));
            self
        }

        fn scene(&self) -> PassScene<'_> {
            PassScene {
                ball: self.ball,
                receiver: &self.receiver,
                teammates: &self.teammates,
                opponents: &self.opponents,
                their_keeper: self.keeper,
                field: &self.field,
                ball_model: &self.ball_model,
                our_limits: &self.limits,
                their_limits: &self.limits,
                params: &self.params,
            }
        }

        fn at(&self, x: f64, y: f64) -> PassValue {
            evaluate(&self.scene(), Vec2::new(x, y))
        }
    }

    /// One factor is lower for `worse` than for `better`, by at least `gap`.
    struct Direction {
        name: &'static str,
        factor: fn(&Factors) -> f64,
        worse: (Setup, (f64, f64)),
        better: (Setup, (f64, f64)),
        gap: f64,
    }

    fn check_directions(cases: &[Direction]) {
        for case in cases {
            let worse = case.worse.0.at(case.worse.1 .0, case.worse.1 .1);
            let better = case.better.0.at(case.better.1 .0, case.better.1 .1);
            let (w, b) = ((case.factor)(&worse.factors), (case.factor)(&better.factors));
            assert!(w + case.gap < b, "{}: {w} vs {b}\n{worse:?}\n{better:?}", case.name);
        }
    }

    #[test]
    fn each_reception_factor_points_the_right_way() {
        let base = Setup::new;
        check_directions(&[
            Direction {
                name: "c1: an opponent nearer x than the receiver",
                factor: |f| f.c1,
                worse: (base().opponent(2.2, 1.0), (2.0, 1.0)),
                better: (base().opponent(-3.0, -2.0), (2.0, 1.0)),
                gap: 0.8,
            },
            Direction {
                name: "c2: an opponent on the pass line rather than beside it",
                factor: |f| f.c2,
                worse: (base().opponent(1.5, 0.0), (3.0, 0.0)),
                better: (base().opponent(1.5, 2.5), (3.0, 0.0)),
                gap: 0.8,
            },
            Direction {
                name: "c2: an opponent nearer the line",
                factor: |f| f.c2,
                worse: (base().opponent(1.5, 0.4), (3.0, 0.0)),
                better: (base().opponent(1.5, 0.7), (3.0, 0.0)),
                gap: 0.05,
            },
            Direction {
                name: "c3: a very short pass",
                factor: |f| f.c3,
                worse: (base(), (0.3, 0.0)),
                better: (base(), (2.0, 0.0)),
                gap: 0.8,
            },
            Direction {
                name: "c4: beyond d_max",
                factor: |f| f.c4,
                worse: (base().ball(-3.0, -2.0), (3.0, 2.0)),
                better: (base().ball(-3.0, -2.0), (0.0, 0.0)),
                gap: 0.8,
            },
            Direction {
                name: "c5: near the boundary",
                factor: |f| f.c5,
                worse: (base(), (1.0, 2.95)),
                better: (base(), (1.0, 1.5)),
                gap: 0.5,
            },
            Direction {
                name: "c5: near their defense area",
                factor: |f| f.c5,
                worse: (base(), (3.3, 0.0)),
                better: (base(), (2.0, 0.0)),
                gap: 0.5,
            },
            Direction {
                name: "c5: near our defense area",
                factor: |f| f.c5,
                worse: (base(), (-3.4, 0.5)),
                better: (base(), (-2.0, 0.5)),
                gap: 0.5,
            },
            Direction {
                name: "c5: near a teammate",
                factor: |f| f.c5,
                worse: (base().teammate(1.0, 1.2), (1.0, 1.0)),
                better: (base().teammate(1.0, 1.2), (1.0, -1.0)),
                gap: 0.5,
            },
        ]);
    }

    #[test]
    fn each_goal_factor_points_the_right_way() {
        let base = Setup::new;
        let wall = || base().opponent(3.4, -0.2).opponent(3.4, 0.0).opponent(3.4, 0.2);
        check_directions(&[
            Direction {
                name: "c'1: their keeper close to the shot line",
                factor: |f| f.g1,
                worse: (base().keeper(4.3, 0.2), (1.0, 1.0)),
                better: (base().keeper(0.0, -2.5), (1.0, 1.0)),
                gap: 0.5,
            },
            Direction {
                name: "c'1: their keeper farther from the shot line",
                factor: |f| f.g1,
                worse: (base().keeper(4.3, 0.5), (2.5, 0.0)),
                better: (base().keeper(4.3, 1.5), (2.5, 0.0)),
                gap: 0.01,
            },
            Direction {
                name: "c'2: the goal blocked",
                factor: |f| f.g2,
                worse: (wall(), (2.5, 0.0)),
                better: (base(), (2.5, 0.0)),
                gap: 0.8,
            },
            Direction {
                name: "c'2: in front of an open goal rather than in the corner",
                factor: |f| f.g2,
                worse: (base(), (4.3, 2.8)),
                better: (base(), (2.5, 0.0)),
                gap: 0.8,
            },
            Direction {
                name: "c'3: a one-touch redirect",
                factor: |f| f.g3,
                worse: (base().ball(-2.0, 0.0), (2.0, 0.0)),
                better: (base().ball(3.5, 1.5), (2.0, 0.0)),
                gap: 0.25,
            },
            Direction {
                name: "c'4: inside their defense area",
                factor: |f| f.g4,
                worse: (base(), (2.0, 0.0)),
                better: (base(), (4.0, 0.0)),
                gap: 0.35,
            },
        ]);
        // The priors where the factors bottom out.
        let params = PassParams::default();
        let far = base().at(2.0, 0.0);
        assert!((far.factors.g4 - params.outside_defense_area_prior).abs() < 1e-6);
        let behind = base().ball(-2.0, 0.0).at(2.0, 0.0);
        assert!((behind.factors.g3 - params.turn_prior).abs() < 1e-6);
        let corner = base().at(4.3, 2.8);
        assert!(corner.factors.g2 < params.min_goal_prior + 0.05);
        // Beyond theta_max, c'2 is exactly 1; no keeper, c'1 is exactly 1.
        let open = base().at(2.5, 0.0);
        assert_eq!((open.factors.g2, open.factors.g1), (1.0, 1.0));
    }

    #[test]
    fn a_chip_goes_over_a_blocker_close_to_the_passer() {
        let blocked = Setup::new().opponent(0.4, 0.0);
        let value = blocked.at(3.0, 0.0);
        assert!(value.chip, "{value:?}");
        let params = PassParams::default();
        assert!(value.factors.c2 > 0.9 * params.chip_prior, "{value:?}");
        assert!(value.factors.c2 <= params.chip_prior);
        assert!(value.kick_speed > 0.0 && value.kick_speed <= params.max_kick_speed);
        // A blocker close to the receiver is under the chip's descent: the chip does not help.
        let late = Setup::new().opponent(2.6, 0.0).at(3.0, 0.0);
        assert!(late.factors.c2 < 0.2, "{late:?}");
        // With nobody in the way the flat pass wins.
        let free = Setup::new().at(3.0, 0.0);
        assert!(!free.chip && free.factors.c2 > 0.999, "{free:?}");
    }

    #[test]
    fn the_flat_pass_arrives_at_the_receive_speed() {
        let setup = Setup::new();
        let model = BallModel::default();
        for x in [1.0, 2.0, 3.5, 5.0] {
            let value = setup.at(x, 0.0);
            assert!(!value.chip);
            let expected = model.time_to_distance(value.kick_speed, x).unwrap();
            assert!((value.ball_time - expected).abs() < 1e-12);
            assert!((model.speed_at(value.kick_speed, value.ball_time) - 1.5).abs() < 1e-6);
        }
    }

    #[test]
    fn the_chip_pass_follows_the_chip_model() {
        let params = PassParams::default();
        let model = params.chip_model;
        for distance in [1.0, 3.0, 6.0, 12.0] {
            let chip = ChipPass::new(&params, distance).unwrap();
            let (sin, cos) = params.chip_angle.sin_cos();
            let velocity = Vec2::new(chip.launch_speed * cos, 0.0);
            for i in 0..=40 {
                let along = distance * i as f64 / 40.0;
                let (time, height) = chip.at(along);
                let state = model.predict(Vec2::zeros(), velocity, chip.launch_speed * sin, time);
                assert!((state.position.x - along).abs() < 1e-6, "{distance} {along}: {state:?}");
                assert!(
                    (state.position.z - height).abs() < 1e-6,
                    "{distance} {along}: {state:?}"
                );
            }
            assert!((chip.arrival_time - chip.at(distance).0).abs() < 1e-12);
        }
        // The first hop lands halfway, until the kick speed limit caps it.
        let chip = ChipPass::new(&params, 3.0).unwrap();
        assert!((chip.hops[0].speed_xy * chip.hops[0].airtime - 1.5).abs() < 1e-9);
        assert_eq!(ChipPass::new(&params, 12.0).unwrap().launch_speed, MAX_KICK_SPEED);
        assert!(ChipPass::new(&params, 0.0).is_none());
    }

    /// A random finite-or-not number: mostly in [lo, hi), sometimes NaN, infinite or huge.
    fn odd_number(rng: &mut SplitMix64, lo: f64, hi: f64) -> f64 {
        match rng.below(40) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 1e300,
            _ => rng.uniform(lo, hi),
        }
    }

    fn odd_robot(rng: &mut SplitMix64, id: u8) -> RobotState {
        RobotState {
            id,
            pos: Vec2::new(odd_number(rng, -5.5, 5.5), odd_number(rng, -3.5, 3.5)),
            vel: Vec2::new(odd_number(rng, -3.0, 3.0), odd_number(rng, -3.0, 3.0)),
            orientation: odd_number(rng, -4.0, 4.0),
            angular_vel: 0.0,
        }
    }

    fn random_setup(rng: &mut SplitMix64) -> Setup {
        let mut setup = Setup::new();
        setup.ball = Vec2::new(odd_number(rng, -4.5, 4.5), odd_number(rng, -3.0, 3.0));
        setup.receiver = odd_robot(rng, 1);
        setup.teammates = (0..rng.below(10)).map(|i| odd_robot(rng, 2 + i as u8)).collect();
        setup.opponents = (0..rng.below(12)).map(|i| odd_robot(rng, i as u8)).collect();
        setup.keeper = rng.chance(0.7).then(|| rng.byte() % 12);
        if rng.chance(0.1) {
            setup.params.race_time_scale = odd_number(rng, -0.1, 0.3);
            setup.params.turn_prior = odd_number(rng, -1.0, 2.0);
            setup.params.chip_angle = odd_number(rng, -1.0, 2.0);
            setup.params.pass_line_samples = rng.below(100);
            setup.limits.max_accel = odd_number(rng, -1.0, 5.0);
            setup.ball_model.acc_slide = odd_number(rng, -5.0, 1.0);
        }
        setup
    }

    #[test]
    fn every_factor_is_a_finite_probability_on_random_scenes() {
        let mut rng = SplitMix64::new(2014);
        for _ in 0..1000 {
            let setup = random_setup(&mut rng);
            let x = Vec2::new(odd_number(&mut rng, -5.0, 5.0), odd_number(&mut rng, -3.5, 3.5));
            let value = evaluate(&setup.scene(), x);
            let f = value.factors;
            for p in [
                f.c1,
                f.c2,
                f.c3,
                f.c4,
                f.c5,
                f.g1,
                f.g2,
                f.g3,
                f.g4,
                value.value,
                value.receive,
                value.score,
            ] {
                assert!((0.0..=1.0).contains(&p), "{p} at {x:?}: {value:?}");
            }
            assert!(value.kick_speed.is_finite() && value.kick_speed >= 0.0, "{value:?}");
            assert!(value.ball_time >= 0.0, "{value:?}");
            if let Some(shot) = value.shot {
                assert!(shot.open_angle.is_finite() && is_finite(shot.target), "{shot:?}");
            }
            // The search on the same scenes: no panic, a finite point and a probability.
            let mut search = PassSearch::new(rng.next_u64());
            search.best = rng.chance(0.5).then_some(x);
            let few = SearchParams {
                local_samples: 3,
                global_samples: 2,
                ..SearchParams::default()
            };
            if let Some((point, found)) = search.step(&setup.scene(), &few) {
                assert!(
                    is_finite(point) && (0.0..=1.0).contains(&found.value),
                    "{point:?} {found:?}"
                );
            }
        }
    }

    #[test]
    fn the_line_samples_agree_with_dense_sampling() {
        // c2 from the default samples against 32 of them, on random scenes of a few moving
        // opponents: the nearest points, the chip's edges and the refinement catch the races
        // between the samples.
        let mut rng = SplitMix64::new(9);
        let (mut worst, mut total) = (0.0f64, 0.0);
        let scenes = 1000;
        for _ in 0..scenes {
            let mut setup = Setup::new().ball(rng.uniform(-4.0, 4.0), rng.uniform(-2.8, 2.8));
            for _ in 0..1 + rng.below(6) {
                let mut opponent = robot(10, rng.uniform(-4.0, 4.3), rng.uniform(-2.8, 2.8));
                opponent.vel = Vec2::new(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5));
                setup.opponents.push(opponent);
            }
            let x = (rng.uniform(-4.3, 4.3), rng.uniform(-2.8, 2.8));
            let mut dense = setup.clone();
            dense.params.pass_line_samples = 32;
            let error = (setup.at(x.0, x.1).factors.c2 - dense.at(x.0, x.1).factors.c2).abs();
            worst = worst.max(error);
            total += error;
        }
        assert!(
            worst < 0.1 && total / (scenes as f64) < 1e-3,
            "worst {worst}, mean {}",
            total / scenes as f64
        );
    }

    #[test]
    fn the_value_is_continuous_across_a_blocker() {
        // Small steps of x past an opponent near the line change the value little: no cliffs.
        let setup = Setup::new().opponent(1.5, 0.5).keeper(4.3, 0.0);
        let mut previous = setup.at(3.0, -1.0).value;
        for i in 1..=400 {
            let y = -1.0 + 2.5 * i as f64 / 400.0;
            let value = setup.at(3.0, y).value;
            assert!((value - previous).abs() < 0.05, "y {y}: {previous} -> {value}");
            previous = value;
        }
    }

    /// Runs `steps` search steps and returns the last result.
    fn search(search: &mut PassSearch, setup: &Setup, params: &SearchParams, steps: usize) -> (Vec2, PassValue) {
        let mut last = None;
        for _ in 0..steps {
            last = search.step(&setup.scene(), params);
        }
        last.expect("a sample")
    }

    #[test]
    fn the_search_climbs_from_a_corner_to_the_open_goal() {
        // A cross from their left wing with nobody else on the field: in front of the empty
        // goal the receiver has the full open angle and a one-touch redirect, so the value
        // reaches its known maximum there, p_out (c'4 outside their defense area, every other
        // factor 1); in our far corner nothing is good.
        let setup = Setup::new().ball(4.0, 2.0);
        let maximum = setup.params.outside_defense_area_prior;
        let start = Vec2::new(-4.0, -2.7);
        let mut pass_search = PassSearch::new(7);
        pass_search.best = Some(start);
        let start_value = evaluate(&setup.scene(), start).value;
        let (best, value) = search(&mut pass_search, &setup, &SearchParams::default(), 60);
        assert!(
            start_value < 0.05 && value.value > 0.97 * maximum,
            "{start_value} -> {value:?}"
        );
        assert!(value.factors.g2 > 0.999 && value.factors.g3 > 0.99, "{value:?}");
        assert!(
            best.x > 0.0 && !setup.field.in_their_defense_area(best, 0.3),
            "{best:?}"
        );
        // The previous best is always evaluated; the samples that cannot beat the best are
        // skipped.
        let shown = pass_search.samples().len();
        assert!((1..=1 + 20 + 8).contains(&shown), "{shown}");
        // Deterministic: the same seed gives the same answer.
        let mut again = PassSearch::new(7);
        again.best = Some(start);
        assert_eq!(search(&mut again, &setup, &SearchParams::default(), 60).0, best);
        // Without a previous best, every sample is global.
        let mut fresh = PassSearch::new(3);
        fresh
            .step_with(&setup.scene(), &SearchParams::default(), false)
            .unwrap();
        assert_eq!(fresh.samples().len(), 28);
        // Nothing to sample: no answer.
        let none = SearchParams {
            local_samples: 0,
            global_samples: 0,
            ..SearchParams::default()
        };
        assert!(PassSearch::new(1).step(&setup.scene(), &none).is_none());
    }

    /// Skipping the samples whose bound cannot beat the best changes nothing but the work: on
    /// scenes with opponents, from a start and from nothing, step after step, the pruned search
    /// and one evaluating every sample in full choose the same location with the same value,
    /// and the samples it shows are the full search's with their full values.
    #[test]
    fn the_pruned_search_chooses_what_evaluating_every_sample_chooses() {
        let scenes = [
            Setup::new()
                .ball(-1.0, 0.5)
                .keeper(4.3, 0.0)
                .opponent(1.0, 1.0)
                .opponent(2.5, -0.5),
            Setup::new()
                .ball(2.0, -1.5)
                .keeper(4.3, 0.2)
                .opponent(3.0, 0.0)
                .teammate(0.0, 1.0),
            Setup::new()
                .ball(0.0, 0.0)
                .opponent(0.5, 0.5)
                .opponent(2.0, 2.0)
                .opponent(3.5, -1.0),
        ];
        let mut pruned_total = 0;
        for (k, setup) in scenes.iter().enumerate() {
            for start in [None, Some(Vec2::new(1.0, -1.0))] {
                let mut pruned = PassSearch::new(11 + k as u64);
                pruned.best = start;
                let mut full = pruned.clone();
                for _ in 0..20 {
                    let a = pruned.step_with(&setup.scene(), &SearchParams::default(), true);
                    let b = full.step_with(&setup.scene(), &SearchParams::default(), false);
                    assert_eq!(a, b, "scene {k}, start {start:?}");
                    assert!(pruned.samples().iter().all(|s| full.samples().contains(s)));
                    pruned_total += full.samples().len() - pruned.samples().len();
                }
            }
        }
        // And it does skip work.
        assert!(pruned_total > 0);
    }

    #[test]
    fn the_search_does_not_jump_to_a_barely_better_far_point() {
        // An opponent in front of the goal, a little above the axis: the best points (back
        // passes, then one-touch shots past it) lie on both sides, the lower ones about 8 %
        // better, 3 m from the upper ones.
        let mut setup = Setup::new().opponent(2.9, 0.08);
        setup.receiver = robot(1, 1.5, 0.0);
        let params = SearchParams::default();
        let local = SearchParams {
            global_samples: 0,
            ..params
        };
        let settle = |start: Vec2, seed: u64| {
            let mut settled = PassSearch::new(seed);
            settled.best = Some(start);
            let (best, value) = search(&mut settled, &setup, &local, 40);
            (settled, best, value.value)
        };
        let (upper, upper_best, upper_value) = settle(Vec2::new(-0.7, 1.8), 11);
        let (_, lower_best, lower_value) = settle(Vec2::new(-0.5, -1.2), 12);
        assert!(
            upper_best.y > 1.0 && lower_best.y < -0.6,
            "{upper_best:?} {lower_best:?}"
        );
        let gain = lower_value / upper_value - 1.0;
        assert!(gain > 0.02 && gain < params.jump_gain, "gain {gain}");
        // With the hysteresis the upper search stays up; without, it jumps down.
        let mut sticky = upper.clone();
        let (best, _) = search(&mut sticky, &setup, &params, 100);
        assert!(best.y > 1.0, "{best:?}");
        let eager = SearchParams {
            jump_gain: 0.0,
            ..params
        };
        let mut jumpy = upper.clone();
        let (best, _) = search(&mut jumpy, &setup, &eager, 100);
        assert!(best.y < -0.6, "{best:?}");
    }
}
