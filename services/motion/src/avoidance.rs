//! Obstacle avoidance by sampled intermediate destinations, after the CMDragons and TIGERs
//! planners: a candidate heads for a waypoint W along the CalcMotion2D trajectory from the
//! robot's state, and at a switch time `ts` re-targets the real destination from the state it
//! has reached then (it never stops at W unless `ts` is the time to reach it). Its total time is
//! `ts` + the CalcMotion2D time from there.
//!
//! Every candidate is checked over `HORIZON` (at rest at the target for `REST_CHECK` only)
//! against discs (other robots predicted at constant velocity and, over `BRAKING_HORIZON`, also
//! braking to rest; the ball when the rules ask), forbidden rectangles (the defense areas) and
//! the walls. A robot's disc grows with the time ahead (`UNCERTAIN_ACCEL`, up to its `growth`):
//! the prediction is less sure further ahead. The fastest candidate that keeps the grown
//! clearances wins, the direct trajectory whenever it does; else the fastest that keeps the
//! base clearances; else the one that overlaps least (the rules first). `keep_clear` is the last
//! safeguard on the command itself: no collision course with a disc within `REACTIVE_TIME`.
//!
//! Bounded and deterministic: at most `MAX_WAYPOINTS` waypoints (the previous frame's choice
//! and its neighbours, the braking point, a fixed grid around the straight path, a few seeded
//! random ones) times `SWITCH_TIMES.len() + 1` switch times (`MAX_CANDIDATES` in all), each
//! checked at `HORIZON / CHECK_STEP` intervals. No clock, no global random source: the random
//! waypoints come from a seed the caller passes.
//!
//! A whole search runs when the caller asks for one (`Scope`): the robots take turns, and in
//! between a robot keeps last frame's detour while it stays free, or else searches the ways by
//! it, its neighbours and the braking point. Half the work a frame, and the dearest frames
//! (several robots jammed in traffic at once, each falling back) cost 0.6 of what they did.
//!
//! Cheap where it can be without changing the choice: the candidates are planned lazily in the
//! order of their time (`Ranking`: a lower bound first, the CalcMotion2D only once the bound is
//! the smallest left), one whose first leg is blocked before its switch is passed over unplanned,
//! a check first tries what blocked the latest ones (`Hints`: a robot, or the walls and areas),
//! a first leg is swept only as far as its switch times ask (`LegSweep`), and a sweep samples a
//! chunk at a time with the discs near that chunk (`Checks`), so a check that hits early stops
//! early. Candidates are planned with `calc_motion_2d_quick` (one frame, synchronised to 1 ms),
//! the direct trajectory with the full `calc_motion_2d`. When nothing keeps the grown
//! clearances, the fallback plans little more than what it sweeps (the fastest
//! `FALLBACK_CANDIDATES` and the ways by the braking point), looks for the base clearances with
//! the same cheap checks, and sweeps the overlaps only when nothing keeps even those, each
//! sweep only while its way can still beat the best (`least_overlap`).

use domain::calc_motion::{
    calc_motion_2d, calc_motion_2d_quick, time_2d_lower_bound, MotionLimits, TargetRegion, Trajectory2D,
};
use domain::geometry::distance_to_segment;
use domain::random::SplitMix64;
use domain::Vec2;
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

/// Trajectories are checked this far into the future (s); further collisions are left to the
/// re-planning of later frames (constant-velocity predictions fade).
pub const HORIZON: f64 = 1.5;
/// Interval between two checked states (s); between them the motion relative to each obstacle
/// is taken as a straight segment (exact for the obstacle, within about a millimetre for us).
pub const CHECK_STEP: f64 = 0.05;
/// After arriving, the rest at the target is checked this long (s).
pub const REST_CHECK: f64 = 0.6;
/// Switch times tried on every waypoint (s), besides the time to reach it. Three switch
/// times, eight grid points and five random waypoints play as well as six, twelve and ten
/// (the closed loop over four motion seeds, `docs/BENCHMARKS.md`) for a third of the work:
/// what the previous frame chose is carried on and refined, so a frame need not find it anew.
pub const SWITCH_TIMES: [f64; 3] = [0.2, 0.5, 1.0];
/// Fixed waypoints in the path's frame: fractions of the way along, metres to each side.
const GRID_ALONG: [f64; 2] = [0.3, 0.7];
const GRID_LATERAL: [f64; 2] = [0.35, 0.9];
/// Seeded random waypoints per robot and frame.
pub const RANDOM_WAYPOINTS: usize = 5;
/// Offsets (along, lateral; m) of the waypoints tried around the previous frame's choice.
const NEIGHBOURS: [(f64, f64); 4] = [(0.0, 0.2), (0.0, -0.2), (0.3, 0.0), (-0.3, 0.0)];
pub const MAX_WAYPOINTS: usize = 2 + 2 * GRID_ALONG.len() * GRID_LATERAL.len() + NEIGHBOURS.len() + RANDOM_WAYPOINTS;
/// Upper bound on the candidates evaluated per robot and frame: the direct trajectory, every
/// waypoint with its switch times and the time to reach it, and the previous choice's switch
/// time.
pub const MAX_CANDIDATES: usize = 1 + MAX_WAYPOINTS * (SWITCH_TIMES.len() + 1) + 1;
/// When no candidate keeps the grown clearances, this many of the fastest (and those by the
/// braking point) are swept for the base clearances and the overlaps.
pub const FALLBACK_CANDIDATES: usize = 64;
/// The path frame of a (nearly) zero-length move still spreads waypoints this far.
const MIN_PATH_LENGTH: f64 = 0.5;
/// The previous frame's choice keeps winning unless another is faster by this much (s):
/// no flipping between two nearly equal detours.
const HYSTERESIS: f64 = 0.02;

/// A disc moving at constant velocity: the robot's centre must stay `radius` from its centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc {
    pub pos: Vec2,
    pub vel: Vec2,
    pub radius: f64,
    /// How much the radius grows with the prediction's uncertainty, at most (m): a robot may
    /// change its velocity by up to `UNCERTAIN_ACCEL`, so `t` s ahead the radius is larger by
    /// `UNCERTAIN_ACCEL t^2 / 2`, up to this.
    pub growth: f64,
    /// A rule (the ball in STOP) rather than a prediction (a robot): when nothing is free,
    /// overlapping it counts before any overlap with a prediction.
    pub rule: bool,
    /// Instead of keeping its velocity, the disc brakes to rest at this deceleration (m/s^2):
    /// the second prediction of a moving robot, which may stop (or turn back) in our way.
    pub brake: Option<f64>,
    /// The prediction is checked up to this time (s from now).
    pub until: f64,
}

/// The acceleration by which another robot may deviate from its constant-velocity prediction
/// (m/s^2): typical SSL robots brake or reverse at 3-4 m/s^2.
pub const UNCERTAIN_ACCEL: f64 = 4.0;
/// Robots faster than this (m/s) are also predicted braking.
pub const BRAKING_PREDICTION_SPEED: f64 = 0.2;
/// ... over this much of the horizon (s): whether a robot stops further ahead is seen in time.
pub const BRAKING_HORIZON: f64 = 0.6;

impl Disc {
    /// A moving robot's two predictions: keeping its velocity, and braking to rest.
    pub fn robot(pos: Vec2, vel: Vec2, radius: f64, growth: f64) -> impl Iterator<Item = Disc> {
        let keeps = Disc {
            pos,
            vel,
            radius,
            growth,
            rule: false,
            brake: None,
            until: f64::INFINITY,
        };
        let brakes = (vel.norm() > BRAKING_PREDICTION_SPEED).then_some(Disc {
            brake: Some(UNCERTAIN_ACCEL),
            until: BRAKING_HORIZON,
            ..keeps
        });
        std::iter::once(keeps).chain(brakes)
    }

    fn at(&self, t: f64) -> Vec2 {
        match self.brake {
            None => self.pos + self.vel * t,
            Some(decel) => {
                let speed = self.vel.norm();
                let t = t.min(speed / decel);
                self.pos + self.vel * (t - 0.5 * decel * t * t / speed.max(1e-9))
            }
        }
    }

    /// The box the disc's centre sweeps over the horizon, grown by its largest radius: no
    /// check can find it outside. A check interval that begins by `until` is checked to its
    /// end, up to `CHECK_STEP` later, so the box reaches that far too.
    fn swept_box(&self) -> (Vec2, Vec2) {
        let reach = Vec2::repeat(self.radius + self.growth);
        let end = self.at((self.until + CHECK_STEP).min(HORIZON));
        (self.pos.inf(&end) - reach, self.pos.sup(&end) + reach)
    }

    /// Whether the disc may come within its (grown) radius of the box (min, max) between the
    /// times `ta` and `tb` (s from now). Its centre moves along a straight line without turning
    /// back, so it stays between its positions at the two times.
    fn may_meet_between(&self, (min, max): (Vec2, Vec2), ta: f64, tb: f64) -> bool {
        if ta > self.until {
            return false;
        }
        let reach = self.radius + self.growth;
        let (a, b) = (self.at(ta), self.at(tb));
        let (lo, hi) = (a.inf(&b), a.sup(&b));
        lo.x - reach <= max.x && hi.x + reach >= min.x && lo.y - reach <= max.y && hi.y + reach >= min.y
    }

    fn radius_at(&self, t: f64, margin: Margin) -> f64 {
        let grown = self.radius + (0.5 * UNCERTAIN_ACCEL * t * t).min(self.growth);
        match margin {
            Margin::Base if !self.rule => self.radius,
            _ => grown,
        }
    }
}

/// Which radius the discs have in a check: grown with the predictions' uncertainty (what the
/// robot should keep), or the base clearance (what it must keep: a prediction's radius, a
/// rule's disc as it is grown, as `Overlap::base_clear` has them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Margin {
    Grown,
    Base,
}

/// Everything a trajectory must keep clear of, with times counted from now.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Obstacles {
    pub discs: Vec<Disc>,
    /// Rectangles (min, max) the centre must not enter.
    pub boxes: Vec<(Vec2, Vec2)>,
    /// The rectangle (min, max) the centre must stay in.
    pub region: Option<(Vec2, Vec2)>,
}

/// `HORIZON / CHECK_STEP` intervals and their ends, plus one for rounding.
const MAX_SAMPLES: usize = (HORIZON / CHECK_STEP) as usize + 2;
/// A trajectory is sampled and checked this many intervals at a time: the discs that may come
/// near the chunk's box are found once per chunk, and a check that hits early stops before the
/// rest of the trajectory is sampled.
const CHUNK: usize = 8;

/// The straight motion between two samples: from `a` at time `ta` to `b` at `tb` (s from now).
#[derive(Debug, Clone, Copy)]
struct Stretch {
    ta: f64,
    a: Vec2,
    tb: f64,
    b: Vec2,
}

impl Obstacles {
    /// Relaxes what the robot cannot help: a disc or area it is already inside of only forbids
    /// getting deeper, a wall it already violates is dropped (the legal target leads out), and
    /// a disc next to the target shrinks (and grows less) so that the target stays reachable,
    /// down to `contact`.
    pub fn relax(&mut self, start: Vec2, target: Vec2, contact: f64) {
        for d in &mut self.discs {
            let now = (start - d.pos).norm();
            if now < d.radius {
                d.radius = (now - 0.005).max(0.0);
                d.growth = 0.0;
            }
            let at_target = (target - d.pos).norm();
            if at_target < d.radius {
                d.radius = d.radius.min((at_target - 0.005).max(contact.min(d.radius)));
            }
            d.growth = d.growth.min((at_target - d.radius - 0.005).max(0.0));
        }
        // A box the robot is already in (its margin, usually) only forbids going deeper: its
        // nearest face moves just past the robot. Dropping it would let the robot drift on in.
        for (min, max) in &mut self.boxes {
            if inside(start, (*min, *max)) {
                let depths = [start.x - min.x, max.x - start.x, start.y - min.y, max.y - start.y];
                let nearest = (0..4).min_by(|&i, &j| depths[i].total_cmp(&depths[j])).unwrap_or(0);
                match nearest {
                    0 => min.x = start.x + 0.005,
                    1 => max.x = start.x - 0.005,
                    2 => min.y = start.y + 0.005,
                    _ => max.y = start.y - 0.005,
                }
            }
        }
        self.boxes.retain(|(min, max)| min.x < max.x && min.y < max.y);
        if self.region.is_some_and(|r| !inside(start, r)) {
            self.region = None;
        }
    }

    /// Made ready for many checks (each disc's swept box computed once).
    pub fn checks(&self) -> Checks<'_> {
        Checks {
            obstacles: self,
            swept: self.discs.iter().take(64).map(Disc::swept_box).collect(),
        }
    }

    /// See `Checks::first_hit`.
    pub fn first_hit(&self, trajectory: &Trajectory2D, offset: f64, until: f64, margin: Margin) -> Option<f64> {
        self.checks().first_hit(trajectory, offset, until, margin)
    }

    /// The discs of the mask with their indices: its set bits, then every disc past the 64th.
    fn near_discs<'a>(&'a self, near: &'a Near) -> impl Iterator<Item = (usize, &'a Disc)> + 'a {
        let bits = std::iter::successors((near.0 != 0).then_some(near.0), |m| {
            let rest = m & (m - 1);
            (rest != 0).then_some(rest)
        })
        .map(|m| m.trailing_zeros() as usize);
        bits.chain(64..self.discs.len().max(64)).map(|k| (k, &self.discs[k]))
    }

    /// How deep the stretch gets into the obstacles (m; the robots' grown clearances), and
    /// whether it keeps the base ones.
    fn segment_overlap(&self, stretch: &Stretch, near: &Near) -> Overlap {
        let Stretch { ta, a, tb, b } = *stretch;
        let mut o = Overlap::default();
        if let Some((min, max)) = self.region {
            let outside = (min.x - b.x).max(b.x - max.x).max(min.y - b.y).max(b.y - max.y);
            o.rules = o.rules.max(outside);
        }
        for &(min, max) in &self.boxes {
            if segment_meets_box(a, b, min, max) {
                let depth = (b.x - min.x).min(max.x - b.x).min(b.y - min.y).min(max.y - b.y);
                o.rules = o.rules.max(depth.max(1e-3));
            }
        }
        let step = (b - a).norm();
        for (_, d) in self.near_discs(near).filter(|(_, d)| ta <= d.until) {
            let ra = a - d.at(ta);
            let grown = d.radius_at(0.5 * (ta + tb), Margin::Grown);
            // Every point of the relative segment lies within its length of its start.
            let reach = grown + step + d.vel.norm() * (tb - ta);
            if ra.norm_squared() > reach * reach {
                continue;
            }
            let distance = distance_to_segment(Vec2::zeros(), ra, b - d.at(tb));
            if distance < d.radius {
                o.base_clear = false;
            }
            let depth = grown - distance;
            if d.rule {
                o.rules = o.rules.max(depth);
            } else {
                o.predictions = o.predictions.max(depth);
            }
        }
        o.base_clear &= o.rules <= 0.0;
        o
    }

    /// `segment_overlap` weighted by its urgency (see `Checks::assess`).
    fn weighted_overlap(&self, stretch: &Stretch, near: &Near) -> Overlap {
        let o = self.segment_overlap(stretch, near);
        let urgency = urgency(stretch.ta);
        Overlap {
            rules: o.rules * urgency,
            predictions: o.predictions * urgency,
            ..o
        }
    }

    /// What the stretch touches first: the walls or an area, else the first disc (by index).
    fn segment_hits(&self, stretch: &Stretch, margin: Margin, near: &Near) -> Option<Blocker> {
        if self.area_hit(stretch) {
            return Some(Blocker::Area);
        }
        self.near_discs(near)
            .find(|(_, d)| d.hits(stretch, margin))
            .map(|(k, _)| Blocker::Disc(k))
    }
}

impl Obstacles {
    /// Whether a trajectory starting at `start` is blocked from its start: beyond the walls or
    /// in a forbidden area.
    fn blocked_at(&self, start: Vec2) -> bool {
        self.region.is_some_and(|r| !inside(start, r)) || self.boxes.iter().any(|b| inside(start, *b))
    }

    /// Whether the stretch ends beyond the walls or enters a forbidden area.
    fn area_hit(&self, stretch: &Stretch) -> bool {
        let Stretch { a, b, .. } = *stretch;
        self.region.is_some_and(|r| !inside(b, r))
            || self.boxes.iter().any(|&(min, max)| segment_meets_box(a, b, min, max))
    }
}

/// What a checked interval touched.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Blocker {
    /// The walls or a forbidden area.
    Area,
    /// The disc of this index.
    Disc(usize),
}

impl Disc {
    /// Whether the stretch comes within the disc's radius (as of the margin).
    fn hits(&self, stretch: &Stretch, margin: Margin) -> bool {
        let Stretch { ta, a, tb, b } = *stretch;
        if ta > self.until {
            return false;
        }
        let ra = a - self.at(ta);
        let radius = self.radius_at(0.5 * (ta + tb), margin);
        // Every point of the relative segment lies within its length of its start.
        let reach = radius + (b - a).norm() + self.vel.norm() * (tb - ta);
        if ra.norm_squared() > reach * reach {
            return false;
        }
        distance_to_segment(Vec2::zeros(), ra, b - self.at(tb)) < radius
    }
}

/// What blocked the latest checks of one `choose` (a disc, or the areas and walls), and when
/// (s from now): the many candidates near one another mostly hit the same robot or area at
/// about the same time, so it is tried first (two intervals instead of a sweep).
#[derive(Debug, Clone, Copy, Default)]
pub struct Hints {
    recent: [Option<(Blocker, f64)>; HINTS],
    next: usize,
}

const HINTS: usize = 4;
/// Checked intervals tried per hint (from the one that holds its time on).
const HINT_INTERVALS: usize = 2;

impl Hints {
    fn remember(&mut self, blocker: Blocker, time: f64) {
        if self
            .recent
            .iter()
            .flatten()
            .any(|&(b, t)| b == blocker && (t - time).abs() < CHECK_STEP)
        {
            return;
        }
        self.recent[self.next] = Some((blocker, time));
        self.next = (self.next + 1) % HINTS;
    }
}

/// The obstacles of one robot's frame, ready for the many checks of `choose`: what does not
/// depend on the trajectory checked is computed once.
pub struct Checks<'a> {
    obstacles: &'a Obstacles,
    /// The first 64 discs' swept boxes (`Disc::swept_box`).
    swept: Vec<(Vec2, Vec2)>,
}

impl Checks<'_> {
    /// The start (s from now) of the first checked interval in which `trajectory`, begun
    /// `offset` s from now, touches an obstacle, over its own times `[0, until]`.
    pub fn first_hit(&self, trajectory: &Trajectory2D, offset: f64, until: f64, margin: Margin) -> Option<f64> {
        if self.obstacles.blocked_at(trajectory.position_at(0.0)) {
            return Some(offset);
        }
        self.first_blocker(trajectory, offset, until, margin).map(|(t, _)| t)
    }

    /// When and by what `trajectory` is first blocked (see `first_hit`), after the start.
    fn first_blocker(
        &self,
        trajectory: &Trajectory2D,
        offset: f64,
        until: f64,
        margin: Margin,
    ) -> Option<(f64, Blocker)> {
        let mut hit = None;
        self.sweep(trajectory, offset, until, |s, near| {
            hit = self.obstacles.segment_hits(s, margin, near).map(|b| (s.ta, b));
            hit.is_none()
        });
        hit
    }

    /// Whether `trajectory` touches an obstacle (`first_hit(..).is_some()`), trying what
    /// `hints` holds first (a disc, or the walls and areas), at the interval of this
    /// trajectory's own checks that holds the time it blocked another and at the next one.
    /// `choose` runs these same three steps with the first leg's check between them; the
    /// tests pin them together here against a full sweep.
    #[cfg(test)]
    fn blocked(&self, trajectory: &Trajectory2D, offset: f64, until: f64, margin: Margin, hints: &mut Hints) -> bool {
        self.hinted_hit(trajectory, offset, until, margin, hints)
            || self.obstacles.blocked_at(trajectory.position_at(0.0))
            || self.swept_hit(trajectory, offset, until, margin, hints)
    }

    /// Whether `trajectory` (begun `offset` s from now) keeps the base clearances over its own
    /// times `[0, until]`, interval by interval as `total_overlap(..).base_clear` judges it
    /// (where each interval goes: a start beyond the walls does not count by itself), trying
    /// what `hints` holds first.
    pub fn keeps_base(&self, trajectory: &Trajectory2D, offset: f64, until: f64, hints: &mut Hints) -> bool {
        !(self.hinted_hit(trajectory, offset, until, Margin::Base, hints)
            || self.swept_hit(trajectory, offset, until, Margin::Base, hints))
    }

    /// Whether a whole sweep finds `trajectory` touching an obstacle after its start; what it
    /// met goes into `hints`.
    fn swept_hit(&self, trajectory: &Trajectory2D, offset: f64, until: f64, margin: Margin, hints: &mut Hints) -> bool {
        match self.first_blocker(trajectory, offset, until, margin) {
            Some((time, blocker)) => {
                hints.remember(blocker, time);
                true
            }
            None => false,
        }
    }

    /// Whether `trajectory` touches what `hints` holds, at the interval of its own checks that
    /// holds the time the hint blocked another and at the next one.
    fn hinted_hit(&self, trajectory: &Trajectory2D, offset: f64, until: f64, margin: Margin, hints: &Hints) -> bool {
        let end = until.min(HORIZON);
        for &(blocker, time) in hints.recent.iter().flatten() {
            // The interval that holds the time (a hair early counts as in it: the times are
            // sums of the same steps in another order) and the next one, where most of the
            // candidates that miss the first meet the robot, a step later.
            let steps = ((time - offset) / CHECK_STEP + 1e-9).floor();
            if steps < 0.0 || steps * CHECK_STEP >= end {
                continue;
            }
            let mut ta = steps * CHECK_STEP;
            let mut a = trajectory.position_at(ta);
            for _ in 0..HINT_INTERVALS {
                if ta >= end {
                    break;
                }
                let tb = (ta + CHECK_STEP).min(end);
                let b = trajectory.position_at(tb);
                let stretch = Stretch {
                    ta: offset + ta,
                    a,
                    tb: offset + tb,
                    b,
                };
                let hit = match blocker {
                    Blocker::Disc(k) => self.obstacles.discs[k].hits(&stretch, margin),
                    Blocker::Area => self.obstacles.area_hit(&stretch),
                };
                if hit {
                    return true;
                }
                (ta, a) = (tb, b);
            }
        }
        false
    }

    /// How deep `trajectory` (begun `offset` s from now) gets into the obstacles over its own
    /// times `[0, until]`: per checked interval (its start time and overlap), each weighted by
    /// its urgency (full within `URGENT` s from now, a quarter at the horizon: later frames can
    /// still fix a late one).
    #[cfg(test)]
    fn assess(&self, trajectory: &Trajectory2D, offset: f64, until: f64) -> Vec<(f64, Overlap)> {
        let mut parts = Vec::with_capacity(MAX_SAMPLES);
        self.assess_into(trajectory, offset, until, None, |t, o| parts.push((t, o)));
        parts
    }

    /// The overlap of `trajectory` over its whole checked time (see `assess`), or `None` as
    /// soon as it is known to miss the base clearances and not to beat `bound`.
    pub fn total_overlap(
        &self,
        trajectory: &Trajectory2D,
        offset: f64,
        until: f64,
        bound: Option<ToBeat>,
    ) -> Option<Overlap> {
        let mut total = Overlap::default();
        let complete = self.assess_into(trajectory, offset, until, bound, |_, o| total = total.and(o));
        complete.then_some(total)
    }

    /// Feeds the weighted overlap of every checked interval to `sink`; stops (returning false)
    /// once the running total misses the base clearances and cannot beat `bound`.
    fn assess_into(
        &self,
        trajectory: &Trajectory2D,
        offset: f64,
        until: f64,
        bound: Option<ToBeat>,
        mut sink: impl FnMut(f64, Overlap),
    ) -> bool {
        let mut running = Overlap::default();
        self.sweep(trajectory, offset, until, |s, near| {
            let weighted = self.obstacles.weighted_overlap(s, near);
            sink(s.ta, weighted);
            running = running.and(weighted);
            !bound.is_some_and(|b| !running.base_clear && !b.beaten_by(running))
        })
    }

    /// The overlap of the intervals of the first leg `leg` (begun now, checked over its
    /// times `[0, until]`) that begin before `ts`, as `assess` weighs them; `None` once known
    /// not to beat `best` there. Assessed from where `state`'s earlier questions left off, and
    /// not beyond where the overlap so far stopped being able to beat the best: the best only
    /// gets better, so what could not beat it once never will.
    fn leg_overlap_before(
        &self,
        leg: &Trajectory2D,
        until: f64,
        ts: f64,
        state: &mut LegOverlap,
        best: Overlap,
    ) -> Option<Overlap> {
        if let Some(cursor) = &mut state.cursor {
            let (prefixes, hopeless) = (&mut state.prefixes, &mut state.hopeless_from);
            let complete = self.sweep_on(leg, 0.0, until, ts, cursor, |s, near| {
                let so_far = prefixes.last().map_or_else(Overlap::default, |&(_, o)| o);
                let running = so_far.and(self.obstacles.weighted_overlap(s, near));
                prefixes.push((s.ta, running));
                if !running.base_clear && running.compare(best) == Ordering::Greater {
                    *hopeless = Some(s.ta);
                }
                hopeless.is_none()
            });
            if !complete {
                state.cursor = None;
            }
        }
        if state.hopeless_from.is_some_and(|t| t < ts) {
            return None;
        }
        let assessed = state.prefixes.iter().take_while(|(start, _)| *start < ts).last();
        Some(assessed.map_or_else(Overlap::default, |&(_, o)| o))
    }

    /// Visits the checked intervals of `trajectory` (its own times 0, `CHECK_STEP`, ... up to
    /// `until`, clamped to `HORIZON`; times from now with `offset` added) in order, each with
    /// the discs that may come near its chunk, while `visit` returns true. Whether every
    /// interval was visited.
    fn sweep(
        &self,
        trajectory: &Trajectory2D,
        offset: f64,
        until: f64,
        visit: impl FnMut(&Stretch, &Near) -> bool,
    ) -> bool {
        let mut cursor = Cursor::start(trajectory);
        self.sweep_on(trajectory, offset, until, until, &mut cursor, visit)
    }

    /// `sweep` from `cursor` on, over the intervals that begin before `stop` only; when every
    /// one was visited, the cursor is left where they end, so that a later call goes on from
    /// there with the very same intervals a whole sweep has (after a visit that stops the
    /// sweep, it is at the end of that chunk: do not go on from there). The chunks may fall
    /// elsewhere than a whole sweep's, which changes nothing: the discs near a chunk are all
    /// that may touch any interval in it (`Disc::swept_box`, `Disc::may_meet_between`).
    fn sweep_on(
        &self,
        trajectory: &Trajectory2D,
        offset: f64,
        until: f64,
        stop: f64,
        cursor: &mut Cursor,
        mut visit: impl FnMut(&Stretch, &Near) -> bool,
    ) -> bool {
        let until = until.min(HORIZON);
        let stop = stop.min(until);
        let mut points = [(offset + cursor.t, cursor.point); CHUNK + 1];
        while cursor.t < stop && cursor.samples < MAX_SAMPLES {
            let mut n = 1;
            let (mut min, mut max) = (points[0].1, points[0].1);
            while n <= CHUNK && cursor.t < stop && cursor.samples < MAX_SAMPLES {
                cursor.t = (cursor.t + CHECK_STEP).min(until);
                let p = trajectory.position_at(cursor.t);
                points[n] = (offset + cursor.t, p);
                min = min.inf(&p);
                max = max.sup(&p);
                n += 1;
                cursor.samples += 1;
            }
            cursor.point = points[n - 1].1;
            let near = self.near((min, max), points[0].0, points[n - 1].0);
            for w in points[..n].windows(2) {
                let stretch = Stretch {
                    ta: w[0].0,
                    a: w[0].1,
                    tb: w[1].0,
                    b: w[1].1,
                };
                if !visit(&stretch, &near) {
                    return false;
                }
            }
            points[0] = points[n - 1];
        }
        true
    }

    /// Whether `trajectory` (begun now) first touches an obstacle before `ts` (s), over its
    /// times `[0, until]`: `first_hit(..) < ts`, but swept only as far as `ts` needs, from
    /// where `leg`'s earlier questions left off (the first legs are asked for their switch
    /// times one at a time, and most later ones are never asked).
    fn leg_blocked_before(&self, trajectory: &Trajectory2D, until: f64, ts: f64, leg: &mut LegSweep) -> bool {
        let margin = leg.margin;
        let cursor = match &mut leg.state {
            LegState::Hit(h) => return *h < ts,
            LegState::Clear(cursor) => cursor,
        };
        let mut hit = None;
        self.sweep_on(trajectory, 0.0, until, ts, cursor, |s, near| {
            hit = self.obstacles.segment_hits(s, margin, near).map(|_| s.ta);
            hit.is_none()
        });
        match hit {
            Some(h) => {
                leg.state = LegState::Hit(h);
                h < ts
            }
            None => false,
        }
    }

    /// The discs that may come near the box between the times `ta` and `tb` (a bit per disc;
    /// discs past the 64th are always checked).
    fn near(&self, (min, max): (Vec2, Vec2), ta: f64, tb: f64) -> Near {
        let mut mask = 0u64;
        for (k, (d, swept)) in self.obstacles.discs.iter().zip(&self.swept).enumerate() {
            let overlaps = swept.0.x <= max.x && swept.1.x >= min.x && swept.0.y <= max.y && swept.1.y >= min.y;
            if overlaps && d.may_meet_between((min, max), ta, tb) {
                mask |= 1 << k;
            }
        }
        Near(mask)
    }
}

/// Which discs a check looks at (see `Checks::near`).
struct Near(u64);

/// Where a sweep stands: its trajectory time, how many states it has sampled, and the state
/// at that time.
#[derive(Debug, Clone, Copy)]
struct Cursor {
    t: f64,
    samples: usize,
    point: Vec2,
}

impl Cursor {
    fn start(trajectory: &Trajectory2D) -> Cursor {
        Cursor {
            t: 0.0,
            samples: 1,
            point: trajectory.position_at(0.0),
        }
    }
}

/// How far a first leg is checked, and against which clearances (see
/// `Checks::leg_blocked_before`).
#[derive(Debug, Clone, Copy)]
struct LegSweep {
    margin: Margin,
    state: LegState,
}

#[derive(Debug, Clone, Copy)]
enum LegState {
    /// Clear up to the cursor.
    Clear(Cursor),
    /// First touches an obstacle in the interval that begins at this time (s).
    Hit(f64),
}

impl LegSweep {
    /// Whether it is known, without sweeping on, to touch an obstacle before `ts`.
    fn known_blocked_before(&self, ts: f64) -> bool {
        matches!(self.state, LegState::Hit(h) if h < ts)
    }

    /// Nothing swept yet. Against the grown clearances, hit at once if it starts in an area or
    /// beyond the walls (as `Checks::first_hit` has it); against the base ones, only what
    /// its intervals touch counts (as `Overlap::base_clear` has it).
    fn start(checks: &Checks<'_>, trajectory: &Trajectory2D, margin: Margin) -> LegSweep {
        let cursor = Cursor::start(trajectory);
        let state = if margin == Margin::Grown && checks.obstacles.blocked_at(cursor.point) {
            LegState::Hit(0.0)
        } else {
            LegState::Clear(cursor)
        };
        LegSweep { margin, state }
    }
}

/// How far a first leg's overlaps are known in the least-overlap fallback (see
/// `Checks::leg_overlap_before`).
#[derive(Debug, Clone)]
struct LegOverlap {
    /// Where the assessment goes on from; `None` once it has stopped or reached the end.
    cursor: Option<Cursor>,
    /// Each interval's start with the overlap up to and including it.
    prefixes: Vec<(f64, Overlap)>,
    /// The start of the interval from which on the overlap could no longer beat the best.
    hopeless_from: Option<f64>,
}

impl LegOverlap {
    fn start(leg: &Trajectory2D) -> LegOverlap {
        LegOverlap {
            cursor: Some(Cursor::start(leg)),
            prefixes: Vec::with_capacity(MAX_SAMPLES),
            hopeless_from: None,
        }
    }
}

/// How deep a trajectory gets into what the rules forbid and into the predicted robots' grown
/// clearances (m, weighted by urgency, 0 when clear; compared rules first), and whether it
/// keeps the base clearances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Overlap {
    pub rules: f64,
    pub predictions: f64,
    pub base_clear: bool,
}

impl Default for Overlap {
    fn default() -> Self {
        Overlap {
            rules: 0.0,
            predictions: 0.0,
            base_clear: true,
        }
    }
}

impl Overlap {
    fn and(self, other: Overlap) -> Overlap {
        Overlap {
            rules: self.rules.max(other.rules),
            predictions: self.predictions.max(other.predictions),
            base_clear: self.base_clear && other.base_clear,
        }
    }

    /// Less when `self` is better than `other` (1 mm resolution, the rules first).
    fn compare(self, other: Overlap) -> std::cmp::Ordering {
        let key = |o: Overlap| ((o.rules * 1e3).round() as i64, (o.predictions * 1e3).round() as i64);
        key(self).cmp(&key(other))
    }
}

/// What a candidate of the least-overlap fallback must beat: the best overlap so far, and
/// whether a tie with it loses (the candidate is no faster than the best).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToBeat {
    pub overlap: Overlap,
    pub ties_lose: bool,
}

impl ToBeat {
    /// Whether an overlap can still win: a way's overlap only grows as more of it is swept.
    fn beaten_by(self, overlap: Overlap) -> bool {
        match overlap.compare(self.overlap) {
            Ordering::Less => true,
            Ordering::Equal => !self.ties_lose,
            Ordering::Greater => false,
        }
    }
}

/// Overlaps this soon count fully when nothing is free.
const URGENT: f64 = 0.5;

fn urgency(t: f64) -> f64 {
    if t <= URGENT {
        1.0
    } else {
        1.0 - 0.75 * ((t - URGENT) / (HORIZON - URGENT)).min(1.0)
    }
}

fn inside(p: Vec2, (min, max): (Vec2, Vec2)) -> bool {
    p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y
}

/// Whether the segment [a, b] meets the closed box (Liang-Barsky clipping).
fn segment_meets_box(a: Vec2, b: Vec2, min: Vec2, max: Vec2) -> bool {
    let d = b - a;
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-d.x, a.x - min.x),
        (d.x, max.x - a.x),
        (-d.y, a.y - min.y),
        (d.y, max.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                lo = lo.max(r);
            } else {
                hi = hi.min(r);
            }
            if lo > hi {
                return false;
            }
        }
    }
    true
}

/// The last safeguard against the areas a robot may not enter (rectangles for its centre,
/// `(min, max)`): heading into one, the robot keeps only the velocity across it that it can
/// still brake from at `max_accel` before the edge (after `reaction` s of the old command), so
/// it slides along the edge instead of running in. The trajectories keep further off; this
/// catches what they let through (a detour that failed, a target jumping between frames).
pub fn keep_out(pos: Vec2, velocity: Vec2, boxes: &[(Vec2, Vec2)], max_accel: f64, reaction: f64) -> Vec2 {
    let mut v = velocity;
    for &(min, max) in boxes {
        let nearest = Vec2::new(pos.x.clamp(min.x, max.x), pos.y.clamp(min.y, max.y));
        let outside = pos - nearest;
        let distance = outside.norm();
        if distance < 1e-9 {
            // Inside the margin already: no deeper (out along the nearest face's normal is
            // left to the trajectory, which the relaxed boxes of `Obstacles::relax` lead out).
            let depths = [pos.x - min.x, max.x - pos.x, pos.y - min.y, max.y - pos.y];
            let normals = [-Vec2::x(), Vec2::x(), -Vec2::y(), Vec2::y()];
            let nearest = (0..4).min_by(|&i, &j| depths[i].total_cmp(&depths[j])).unwrap_or(0);
            let inward = -v.dot(&normals[nearest]);
            if inward > 0.0 {
                v += normals[nearest] * inward;
            }
            continue;
        }
        let normal = outside / distance;
        let approach = -v.dot(&normal);
        if approach <= 0.0 {
            continue;
        }
        // The fastest approach that stops within the distance left after the reaction time.
        let allowed = {
            let a = max_accel.max(1e-9);
            // v t + v^2 / 2a = d  =>  v = a (sqrt(t^2 + 2 d / a) - t)
            a * ((reaction * reaction + 2.0 * distance / a).sqrt() - reaction)
        };
        if approach > allowed {
            v += normal * (approach - allowed);
        }
    }
    v
}

/// The last safeguard on a command (a velocity-obstacle step): if, both keeping their
/// velocities, the robot would come within a disc's floor (`contact` for a robot, the radius
/// for a rule) in less than `REACTIVE_TIME`, the relative velocity is turned onto the nearer
/// edge of the collision cone (the smallest change that passes the disc at the floor). Discs
/// are taken in order, once each.
pub fn keep_clear(pos: Vec2, velocity: Vec2, discs: &[Disc], contact: f64) -> Vec2 {
    let mut v = velocity;
    for d in discs.iter().filter(|d| d.brake.is_none()) {
        let to_disc = d.pos - pos;
        let distance = to_disc.norm();
        let floor = if d.rule { d.radius } else { contact };
        let relative = v - d.vel;
        let closing = relative.dot(&to_disc) / distance.max(1e-9);
        if distance <= floor {
            // Inside the floor: get out, at the floor's depth per `REACTIVE_TIME / 4`.
            let away = -to_disc / distance.max(1e-9);
            let needed = (floor - distance) * 4.0 / REACTIVE_TIME;
            if -closing < needed {
                v += away * (needed + closing);
            }
            continue;
        }
        if closing <= 0.0 {
            continue;
        }
        // First time the distance reaches the floor, on straight relative motion; the floor
        // grows with the time it takes, as a robot may not keep its velocity (once, from the
        // time at the base floor).
        let contact_time = |floor: f64| {
            let (a, b, c) = (
                relative.norm_squared(),
                -2.0 * relative.dot(&to_disc),
                distance * distance - floor * floor,
            );
            let discriminant = b * b - 4.0 * a * c;
            (discriminant >= 0.0).then(|| (-b - discriminant.sqrt()) / (2.0 * a))
        };
        let grow = |t: f64| {
            if d.rule {
                0.0
            } else {
                (0.5 * UNCERTAIN_ACCEL * t * t).min(REACTIVE_GROWTH)
            }
        };
        let Some(first) = contact_time(floor) else {
            continue;
        };
        let floor = (floor + grow(first.max(0.0))).min(distance - 1e-6);
        let Some(t) = contact_time(floor) else {
            continue;
        };
        if !(0.0..=REACTIVE_TIME).contains(&t) {
            continue;
        }
        // Onto the nearer cone edge: the direction at half-angle asin(floor / distance) from
        // the disc, on the side of the relative velocity.
        let axis = to_disc / distance;
        let half = (floor / distance).asin();
        let side = if axis.perp(&relative) >= 0.0 { 1.0 } else { -1.0 };
        let (sin, cos) = (half * side).sin_cos();
        let edge = Vec2::new(axis.x * cos - axis.y * sin, axis.x * sin + axis.y * cos);
        let projected = edge * relative.dot(&edge).max(0.0);
        v = d.vel + projected;
    }
    v
}

/// The safeguard acts on collisions predicted within this time (s) ...
pub const REACTIVE_TIME: f64 = 0.5;
/// ... with the floor grown by at most this for the other robot's acceleration (m).
pub const REACTIVE_GROWTH: f64 = 0.04;

/// A chosen way to the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Choice {
    /// `None`: the direct trajectory.
    pub waypoint: Option<Vec2>,
    /// When the robot re-targets the destination (s from now); 0 for the direct trajectory.
    pub switch_time: f64,
    /// Predicted time to the destination (s).
    pub total_time: f64,
    /// Whether the choice keeps (at least) the base clearances over the checked time (else it
    /// is the one that overlaps least).
    pub free: bool,
    /// The velocity the choice asks for `lead` from now, and its acceleration then.
    pub velocity: Vec2,
    pub acceleration: Vec2,
}

/// The problem of one robot in one frame.
#[derive(Debug, Clone, Copy)]
pub struct Request<'a> {
    pub pos: Vec2,
    pub vel: Vec2,
    pub target: Vec2,
    pub limits: &'a MotionLimits,
    pub obstacles: &'a Obstacles,
    /// The control period: last frame's switch time is this much nearer now.
    pub dt: f64,
    /// The command asks for the velocity the trajectory has this far ahead (s).
    pub lead: f64,
    /// Last frame's choice for this robot, if it was a detour.
    pub previous: Option<(Vec2, f64)>,
    /// How far this frame's search looks (`Scope`); without a previous choice it is whole.
    pub scope: Scope,
    pub seed: u64,
}

/// How far one frame's search for a detour looks. A whole search costs tens of microseconds a
/// robot, most of it spent proving the faster ways blocked, and mostly finds last frame's way
/// again (it is carried on: `NEIGHBOURS`, `HYSTERESIS`); so the robots take turns (the caller
/// rotates them) and in between each keeps or repairs its way. The direct trajectory is tried
/// first either way: a path that clears is taken at once.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scope {
    /// Every waypoint: last frame's choice and its neighbours, the braking point, the grid
    /// around the straight path and the random ones.
    Whole,
    /// Last frame's choice, a frame on, while it keeps the grown clearances; else the fastest
    /// free way by it, its neighbours or the braking point; else a whole search.
    Local,
    /// As `Local`, but with nothing free by last frame's choice (which kept no clearance
    /// either), the best of the ways by it: a robot jammed in traffic waits for its turn at
    /// the whole search (the dearest frames were several jammed robots searching everything).
    Jammed,
}

/// Chooses the fastest collision-free way to the target (the direct trajectory whenever it is
/// free), or, when every candidate touches something, the one that overlaps least; over the
/// ways `request.scope` asks for.
pub fn choose(request: &Request<'_>) -> Choice {
    let Request {
        pos,
        vel,
        target,
        limits,
        obstacles,
        lead,
        ..
    } = *request;
    let direct = calc_motion_2d(pos, vel, target, limits);
    let checks = obstacles.checks();
    if checks
        .first_hit(&direct, 0.0, checked_time(0.0, &direct), Margin::Grown)
        .is_none()
    {
        return Ways::direct_choice(&direct, lead, true);
    }
    let Some(previous) = request.previous.filter(|_| request.scope != Scope::Whole) else {
        return search(request, &checks, &direct, &waypoints(request));
    };
    if let Some(kept) = kept_detour(request, &checks, &direct, previous) {
        return kept;
    }
    let local = local_waypoints(request, previous);
    if request.scope == Scope::Jammed {
        return search(request, &checks, &direct, &local);
    }
    search_free(request, &checks, &direct, &local)
        .unwrap_or_else(|| search(request, &checks, &direct, &waypoints(request)))
}

/// The fastest way via `waypoints` (index 0 last frame's choice, index 1 the braking point)
/// that keeps the grown clearances; else the fastest that keeps the base ones; else the one
/// that overlaps least. The direct trajectory is known not to keep the grown clearances.
fn search(request: &Request<'_>, checks: &Checks<'_>, direct: &Trajectory2D, waypoints: &[Vec2]) -> Choice {
    let legs = first_legs(request, waypoints);
    let ways = Ways::of(request, direct, waypoints, &legs);
    let mut ranking = Ranking::new(&legs, request);
    if let Some(choice) = first_free(checks, &mut ranking, &ways) {
        return choice;
    }
    let fallback = ranking.into_fallback(FALLBACK_CANDIDATES);

    // Else the fastest that keeps the base clearances (the direct trajectory first), found
    // with the cheap checks that stop at the first interval that misses them (and try what
    // missed them last first); the first legs once per waypoint, as far as the switches ask.
    let mut hints = Hints::default();
    if checks.keeps_base(direct, 0.0, checked_time(0.0, direct), &mut hints) {
        return Ways::direct_choice(direct, request.lead, true);
    }
    let mut base_sweeps: Vec<Option<LegSweep>> = vec![None; legs.len()];
    let keeps_base = |c: &Candidate, sweeps: &mut [Option<LegSweep>], hints: &mut Hints| {
        let leg = &legs[c.waypoint];
        let sweep = sweeps[c.waypoint].get_or_insert_with(|| LegSweep::start(checks, leg, Margin::Base));
        !checks.leg_blocked_before(leg, leg.duration().min(HORIZON), c.switch, sweep)
            && (c.switch >= HORIZON || checks.keeps_base(&c.second, c.switch, checked_time(c.switch, &c.second), hints))
    };
    if let Some(c) = fallback.iter().find(|c| keeps_base(c, &mut base_sweeps, &mut hints)) {
        return Choice {
            free: true,
            ..ways.choice(c.waypoint, c.switch, &c.second)
        };
    }
    // Else, nothing keeping even the base clearances (an execution error left no margin, or a
    // robot does not keep its velocity), the way that overlaps least.
    least_overlap(checks, &ways, &fallback, request.previous.is_some())
}

/// `search` without its fallbacks: the fastest way via `waypoints` that keeps the grown
/// clearances, if one does.
fn search_free(
    request: &Request<'_>,
    checks: &Checks<'_>,
    direct: &Trajectory2D,
    waypoints: &[Vec2],
) -> Option<Choice> {
    let legs = first_legs(request, waypoints);
    let ways = Ways::of(request, direct, waypoints, &legs);
    first_free(checks, &mut Ranking::new(&legs, request), &ways)
}

/// The first legs: the trajectories from the robot's state to rest at each waypoint.
fn first_legs(request: &Request<'_>, waypoints: &[Vec2]) -> Vec<Trajectory2D> {
    waypoints
        .iter()
        .map(|&w| calc_motion_2d_quick(request.pos, request.vel, w, request.limits))
        .collect()
}

/// Last frame's detour (`previous`), its switch a frame nearer, if it still keeps the grown
/// clearances: the candidate a whole search gives last frame's choice, checked as
/// `first_free` checks one (less the hints, which only change the work).
fn kept_detour(
    request: &Request<'_>,
    checks: &Checks<'_>,
    direct: &Trajectory2D,
    (waypoint, switch): (Vec2, f64),
) -> Option<Choice> {
    let switch = switch - request.dt;
    if switch <= 0.0 {
        return None;
    }
    let leg = calc_motion_2d_quick(request.pos, request.vel, waypoint, request.limits);
    let mut sweep = LegSweep::start(checks, &leg, Margin::Grown);
    if checks.leg_blocked_before(&leg, leg.duration().min(HORIZON), switch, &mut sweep) {
        return None;
    }
    let (p, v) = leg.state_at(switch);
    let second = calc_motion_2d_quick(p, v, request.target, request.limits);
    if switch < HORIZON
        && checks
            .first_hit(&second, switch, checked_time(switch, &second), Margin::Grown)
            .is_some()
    {
        return None;
    }
    let ways = Ways {
        direct,
        waypoints: &[waypoint],
        legs: &[leg],
        lead: request.lead,
    };
    Some(Choice {
        free: true,
        ..ways.choice(0, switch, &second)
    })
}

/// The fastest candidate of `ranking` that keeps the grown clearances.
fn first_free(checks: &Checks<'_>, ranking: &mut Ranking<'_>, ways: &Ways<'_>) -> Option<Choice> {
    // Whether a candidate keeps the grown clearances: its first leg up to the switch and its
    // second leg. What blocked the latest candidates is tried on the second leg first, as
    // most are blocked there; then the first leg, swept once per waypoint and only as far as
    // the switch times asked so far; then the rest of the second leg. A candidate whose first
    // leg is already known to be blocked before its switch is passed over unplanned.
    let (legs, obstacles) = (ways.legs, checks.obstacles);
    let mut leg_sweeps: Vec<Option<LegSweep>> = vec![None; legs.len()];
    let mut hints = Hints::default();
    // The fastest candidate that keeps the grown clearances wins.
    while let Some(candidate) =
        ranking.next(&mut |i, ts| leg_sweeps[i].is_some_and(|sweep| sweep.known_blocked_before(ts)))
    {
        let Candidate {
            waypoint,
            switch,
            ref second,
            ..
        } = *candidate;
        let until = checked_time(switch, second);
        let second_checked = switch >= HORIZON;
        if !second_checked && checks.hinted_hit(second, switch, until, Margin::Grown, &hints) {
            continue;
        }
        let leg = &legs[waypoint];
        let sweep = leg_sweeps[waypoint].get_or_insert_with(|| LegSweep::start(checks, leg, Margin::Grown));
        if checks.leg_blocked_before(leg, leg.duration().min(HORIZON), switch, sweep) {
            continue;
        }
        // The rest of `Checks::blocked`, the hints tried already.
        let free = second_checked
            || !(obstacles.blocked_at(second.position_at(0.0))
                || checks.swept_hit(second, switch, until, Margin::Grown, &mut hints));
        if free {
            return Some(Choice {
                free: true,
                ..ways.choice(waypoint, switch, second)
            });
        }
    }
    None
}

/// The ways of one `choose`: the direct trajectory, the waypoints and their first legs.
struct Ways<'a> {
    direct: &'a Trajectory2D,
    waypoints: &'a [Vec2],
    legs: &'a [Trajectory2D],
    /// See `Request::lead`.
    lead: f64,
}

impl<'a> Ways<'a> {
    fn of(
        request: &Request<'_>,
        direct: &'a Trajectory2D,
        waypoints: &'a [Vec2],
        legs: &'a [Trajectory2D],
    ) -> Ways<'a> {
        Ways {
            direct,
            waypoints,
            legs,
            lead: request.lead,
        }
    }

    fn direct_choice(direct: &Trajectory2D, lead: f64, free: bool) -> Choice {
        Choice {
            waypoint: None,
            switch_time: 0.0,
            total_time: direct.duration(),
            free,
            velocity: direct.velocity_at(lead),
            acceleration: direct.acceleration_at(lead),
        }
    }

    /// The way by waypoint `i`, switching at `ts` to `second` (not known to be free).
    fn choice(&self, i: usize, ts: f64, second: &Trajectory2D) -> Choice {
        let (trajectory, t) = if ts > self.lead {
            (&self.legs[i], self.lead)
        } else {
            (second, self.lead - ts)
        };
        Choice {
            waypoint: Some(self.waypoints[i]),
            switch_time: ts,
            total_time: ts + second.duration(),
            free: false,
            velocity: trajectory.velocity_at(t),
            acceleration: trajectory.acceleration_at(t),
        }
    }
}

/// Of the direct trajectory and the `fallback` candidates, the first in `fallback` that keeps
/// the base clearances (should one do, by a last-bit difference from the base checks), else
/// the way that gets least into what the rules forbid, then least into the predicted robots'
/// grown clearances, an overlap soon weighing more than a late one; ties go to the faster,
/// then to the earlier in `fallback`. The command's safeguard (`keep_clear`) then takes out an
/// imminent collision course. The first legs are assessed once per waypoint, as far as the
/// switches ask; every sweep stops once it cannot beat the best. With `previous_first`, the
/// candidates of last frame's choice (waypoint 0) are swept first, which changes nothing but
/// the work: they are mostly still the best, and the sweeps after them stop sooner.
fn least_overlap(checks: &Checks<'_>, ways: &Ways<'_>, fallback: &[Candidate], previous_first: bool) -> Choice {
    let direct_overlap = checks
        .total_overlap(ways.direct, 0.0, checked_time(0.0, ways.direct), None)
        .unwrap_or_default();
    let mut order: Vec<usize> = (0..fallback.len()).collect();
    if previous_first {
        order.sort_by_key(|&k| fallback[k].waypoint != 0);
    }
    let mut leg_overlaps: Vec<Option<LegOverlap>> = vec![None; ways.legs.len()];
    // The best so far with its place (0 for the direct trajectory, k + 1 for `fallback[k]`).
    let mut best = (direct_overlap, Ways::direct_choice(ways.direct, ways.lead, false), 0);
    let mut first_clear: Option<(usize, Choice)> = None;
    for k in order {
        let place = k + 1;
        if first_clear.is_some_and(|(clear, _)| clear < place) {
            continue;
        }
        let Candidate {
            waypoint: i,
            switch: ts,
            ref second,
            ..
        } = fallback[k];
        let leg = &ways.legs[i];
        let leg_overlap = leg_overlaps[i].get_or_insert_with(|| LegOverlap::start(leg));
        let Some(mut overlap) = checks.leg_overlap_before(leg, leg.duration().min(HORIZON), ts, leg_overlap, best.0)
        else {
            continue;
        };
        let choice = ways.choice(i, ts, second);
        let after_best = choice.total_time.total_cmp(&best.1.total_time).then(place.cmp(&best.2));
        // Overlaps tie often (most ways share the overlap of the first intervals, when the
        // robot starts within another's grown clearance): one after the best in (time,
        // place) then loses as soon as it ties.
        let to_beat = ToBeat {
            overlap: best.0,
            ties_lose: after_best == Ordering::Greater,
        };
        if !overlap.base_clear && !to_beat.beaten_by(overlap) {
            continue;
        }
        if ts < HORIZON {
            match checks.total_overlap(second, ts, checked_time(ts, second), Some(to_beat)) {
                Some(o) => overlap = overlap.and(o),
                None => continue,
            }
        }
        if overlap.base_clear {
            first_clear = Some((place, Choice { free: true, ..choice }));
            continue;
        }
        if overlap.compare(best.0).then(after_best) == Ordering::Less {
            best = (overlap, choice, place);
        }
    }
    first_clear.map_or(best.1, |(_, choice)| choice)
}

/// A way via a waypoint: its first leg up to the switch time, then the second leg from there.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    /// What it is ranked by (s): its total time, less `HYSTERESIS` for last frame's choice.
    total: f64,
    waypoint: usize,
    switch: f64,
    second: Trajectory2D,
}

impl Candidate {
    fn key(&self) -> Key {
        Key(self.total, self.waypoint, self.switch)
    }
}

/// What candidates are ordered by: (time or its bound, waypoint, switch time). Faster first;
/// ties by waypoint, then switch time.
#[derive(Debug, Clone, Copy)]
struct Key(f64, usize, f64);

impl PartialEq for Key {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Key {}

impl PartialOrd for Key {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Key {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0
            .total_cmp(&other.0)
            .then(self.1.cmp(&other.1))
            .then(self.2.total_cmp(&other.2))
    }
}

/// A planned candidate in the heap (keys are unique: the index never decides).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Planned {
    key: Key,
    index: usize,
}

/// The candidates in the order of their total time, each planned only when the order needs
/// it: until then it waits with a lower bound of its time (`time_2d_lower_bound`: three 1D
/// solves instead of a CalcMotion2D), and it is planned once that bound is the smallest left.
/// The order is that of planning every candidate and sorting, but when an early one is free,
/// most are never planned.
struct Ranking<'a> {
    legs: &'a [Trajectory2D],
    target: Vec2,
    limits: &'a MotionLimits,
    /// Not planned yet, the smallest bound first.
    waiting: BinaryHeap<Reverse<Waiting>>,
    /// Planned, not handed out yet: (key, index into `store`), the smallest key first.
    planned: BinaryHeap<Reverse<Planned>>,
    /// The planned candidates (their trajectories are too large to move about in the heap).
    store: Vec<Candidate>,
    /// Handed out, in order (indices into `store`).
    ranked: Vec<usize>,
    /// Passed over unplanned (their first leg is blocked before the switch).
    passed: Vec<Waiting>,
}

impl<'a> Ranking<'a> {
    fn new(legs: &'a [Trajectory2D], request: &Request<'a>) -> Ranking<'a> {
        let mut waiting = Vec::with_capacity(MAX_CANDIDATES);
        for (i, leg) in legs.iter().enumerate() {
            let reach = leg.duration();
            let previous_switch = request
                .previous
                .filter(|_| i == 0)
                .map(|(_, ts)| ts - request.dt)
                .filter(|ts| *ts > 0.0);
            let switches = SWITCH_TIMES
                .iter()
                .copied()
                .filter(|&ts| ts < reach)
                .chain(std::iter::once(reach))
                .map(|ts| (ts, false))
                .chain(previous_switch.map(|ts| (ts, true)));
            for (ts, previous) in switches {
                let (p, v) = leg.state_at(ts);
                let region = TargetRegion::around_segment(p, request.target, request.target, 0.0);
                let bound = ts + time_2d_lower_bound(v, &region, request.limits) - hysteresis(previous);
                waiting.push(Reverse(Waiting {
                    key: Key(bound, i, ts),
                    previous,
                }));
            }
        }
        Ranking {
            legs,
            target: request.target,
            limits: request.limits,
            waiting: BinaryHeap::from(waiting),
            planned: BinaryHeap::with_capacity(MAX_CANDIDATES),
            store: Vec::with_capacity(MAX_CANDIDATES),
            ranked: Vec::with_capacity(MAX_CANDIDATES),
            passed: Vec::with_capacity(MAX_CANDIDATES),
        }
    }

    fn plan(&self, waiting: Waiting) -> Candidate {
        let Waiting {
            key: Key(_, i, ts),
            previous,
        } = waiting;
        let (p, v) = self.legs[i].state_at(ts);
        let second = calc_motion_2d_quick(p, v, self.target, self.limits);
        Candidate {
            total: ts + second.duration() - hysteresis(previous),
            waypoint: i,
            switch: ts,
            second,
        }
    }

    /// The fastest candidate not handed out yet, passing over (unplanned) those for which
    /// `pass(waypoint, switch time)` holds.
    fn next(&mut self, pass: &mut dyn FnMut(usize, f64) -> bool) -> Option<&Candidate> {
        while let Some(&Reverse(waiting)) = self.waiting.peek() {
            if self.planned.peek().is_some_and(|p| waiting.key > p.0.key) {
                break;
            }
            self.waiting.pop();
            self.plan_or_pass(waiting, pass);
        }
        let Reverse(fastest) = self.planned.pop()?;
        self.ranked.push(fastest.index);
        Some(&self.store[fastest.index])
    }

    fn plan_or_pass(&mut self, waiting: Waiting, pass: &mut dyn FnMut(usize, f64) -> bool) {
        let Key(_, i, ts) = waiting.key;
        if pass(i, ts) {
            self.passed.push(waiting);
            return;
        }
        let candidate = self.plan(waiting);
        self.planned.push(Reverse(Planned {
            key: candidate.key(),
            index: self.store.len(),
        }));
        self.store.push(candidate);
    }

    /// What the fallback sweeps: the first `count` candidates in order (those passed over
    /// included), then every later way by the braking point (waypoint 1), in order. Planned on
    /// the way: these, and the few whose bounds came before the last of the first `count`.
    fn into_fallback(mut self, count: usize) -> Vec<Candidate> {
        // Those passed over wait again, to be planned when their bounds come up.
        let ranked_before = std::mem::take(&mut self.ranked);
        let passed = std::mem::take(&mut self.passed);
        self.waiting.extend(passed.into_iter().map(Reverse));
        // Hand out until `count` of the known ones come before every one not handed out.
        while let Some(last) = self.next(&mut |_, _| false).map(Candidate::key) {
            let earlier = ranked_before.iter().filter(|&&k| self.store[k].key() < last).count();
            if self.ranked.len() + earlier >= count {
                break;
            }
        }
        let mut known: Vec<Candidate> = ranked_before
            .iter()
            .chain(&self.ranked)
            .map(|&k| self.store[k])
            .collect();
        known.sort_by_key(Candidate::key);
        let later = known.split_off(count.min(known.len()));
        let unplanned: Vec<Waiting> = self
            .waiting
            .iter()
            .map(|w| w.0)
            .filter(|w| w.key.1 == BRAKING_WAYPOINT)
            .collect();
        let mut braking: Vec<Candidate> = later
            .into_iter()
            .chain(self.planned.iter().map(|p| self.store[p.0.index]))
            .filter(|c| c.waypoint == BRAKING_WAYPOINT)
            .chain(unplanned.into_iter().map(|w| self.plan(w)))
            .collect();
        braking.sort_by_key(Candidate::key);
        known.extend(braking);
        known
    }
}

/// A candidate waiting to be planned, with the lower bound of its time in its key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Waiting {
    key: Key,
    /// Whether it is last frame's choice.
    previous: bool,
}

/// The waypoint where braking now ends (see `waypoints`).
const BRAKING_WAYPOINT: usize = 1;

/// What last frame's choice is ahead by.
fn hysteresis(previous: bool) -> f64 {
    if previous {
        HYSTERESIS
    } else {
        0.0
    }
}

/// How long a trajectory begun `offset` s from now is checked: to the horizon, but at rest at
/// the target only for `REST_CHECK` (long enough to step aside from a robot coming at it; a
/// later prediction would only delay the arrival for a collision no way to the target avoids).
fn checked_time(offset: f64, trajectory: &Trajectory2D) -> f64 {
    (HORIZON - offset).min(trajectory.duration() + REST_CHECK).max(0.0)
}

/// The waypoints of a local search: last frame's choice, the braking point, the choice's
/// neighbours (the first two in the places `waypoints` gives them).
fn local_waypoints(request: &Request<'_>, (previous, _): (Vec2, f64)) -> Vec<Vec2> {
    let (dir, normal) = path_axes(request);
    let mut points = Vec::with_capacity(2 + NEIGHBOURS.len());
    points.push(previous);
    points.push(braking_point(request));
    points.extend(
        NEIGHBOURS
            .iter()
            .map(|&(along, lateral)| previous + dir * along + normal * lateral),
    );
    points
}

/// The straight path's direction and its normal (+x for a zero-length path).
fn path_axes(request: &Request<'_>) -> (Vec2, Vec2) {
    let path = request.target - request.pos;
    let length = path.norm();
    let dir = if length > 1e-6 {
        path / length
    } else {
        Vec2::new(1.0, 0.0)
    };
    (dir, Vec2::new(-dir.y, dir.x))
}

/// Where braking now ends: the way out when everything ahead is blocked.
fn braking_point(request: &Request<'_>) -> Vec2 {
    let accel = request.limits.max_accel.max(1e-6);
    request.pos + request.vel * (request.vel.norm() / (2.0 * accel))
}

/// The waypoints of one request: the previous choice first, then a fixed grid around the
/// straight path, then seeded random ones.
pub(crate) fn waypoints(request: &Request<'_>) -> Vec<Vec2> {
    let (dir, normal) = path_axes(request);
    let span = (request.target - request.pos).norm().max(MIN_PATH_LENGTH);
    let at = |along: f64, lateral: f64| request.pos + dir * (along * span) + normal * lateral;
    let mut points = Vec::with_capacity(MAX_WAYPOINTS);
    // Index 0 is the previous choice (or, without one, the grid's first point twice: the
    // slot keeps the indices stable and a duplicate costs only a cheap, identical check).
    points.push(request.previous.map_or(at(GRID_ALONG[0], GRID_LATERAL[0]), |(w, _)| w));
    points.push(braking_point(request));
    for &along in &GRID_ALONG {
        for &lateral in &GRID_LATERAL {
            points.push(at(along, lateral));
            points.push(at(along, -lateral));
        }
    }
    // Around the previous choice, to refine it from frame to frame.
    if let Some((w, _)) = request.previous {
        for (along, lateral) in NEIGHBOURS {
            points.push(w + dir * along + normal * lateral);
        }
    }
    let mut rng = SplitMix64::new(request.seed);
    for _ in 0..RANDOM_WAYPOINTS {
        let along = rng.uniform(-0.2, 1.2);
        let lateral = rng.uniform(-2.0, 2.0);
        points.push(at(along, lateral));
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;
    use domain::random::SplitMix64;

    /// A crowded scene: `n` robots within 2 m of the origin, moving at up to 2.5 m/s.
    fn crowd(rng: &mut SplitMix64, n: usize) -> Obstacles {
        let discs = (0..n)
            .flat_map(|_| {
                let pos = Vec2::new(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
                let vel = Vec2::new(rng.uniform(-2.5, 2.5), rng.uniform(-2.5, 2.5));
                Disc::robot(pos, vel, 0.23, 0.06)
            })
            .collect();
        Obstacles {
            discs,
            ..Obstacles::default()
        }
    }

    fn request<'a>(rng: &mut SplitMix64, limits: &'a MotionLimits, obstacles: &'a Obstacles) -> Request<'a> {
        Request {
            pos: Vec2::new(rng.uniform(-2.5, 2.5), rng.uniform(-2.5, 2.5)),
            vel: Vec2::new(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)),
            target: Vec2::new(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)),
            limits,
            obstacles,
            dt: 1.0 / 60.0,
            lead: 0.02,
            previous: (rng.uniform(0.0, 1.0) < 0.5).then(|| (Vec2::new(rng.uniform(-1.0, 1.0), 0.5), 0.4)),
            scope: Scope::Whole,
            seed: rng.next_u64(),
        }
    }

    /// What `Ranking` must hand out: every candidate planned, sorted.
    fn planned_and_sorted(legs: &[Trajectory2D], request: &Request<'_>) -> Vec<(usize, f64, f64)> {
        let ranking = Ranking::new(legs, request);
        let mut all: Vec<Candidate> = ranking.waiting.iter().map(|w| ranking.plan(w.0)).collect();
        all.sort_by_key(Candidate::key);
        all.iter().map(|c| (c.waypoint, c.switch, c.total)).collect()
    }

    #[test]
    fn the_ranking_plans_lazily_in_the_order_of_planning_everything() {
        let limits = MotionLimits::default();
        let mut rng = SplitMix64::new(9);
        let obstacles = Obstacles::default();
        let brief = |c: &Candidate| (c.waypoint, c.switch, c.total);
        for _ in 0..200 {
            let request = request(&mut rng, &limits, &obstacles);
            let legs: Vec<Trajectory2D> = waypoints(&request)
                .iter()
                .map(|&w| calc_motion_2d_quick(request.pos, request.vel, w, &limits))
                .collect();
            let expected = planned_and_sorted(&legs, &request);
            // Handed out one by one ...
            let mut ranking = Ranking::new(&legs, &request);
            let mut handed = Vec::new();
            while let Some(c) = ranking.next(&mut |_, _| false) {
                handed.push(brief(c));
            }
            assert_eq!(handed, expected);
            // ... and with some passed over unplanned, then the fallback's: the first ones
            // of all (those passed over included), then the later ones by the braking point.
            for count in [10, 40, expected.len()] {
                let mut ranking = Ranking::new(&legs, &request);
                let mut first = Vec::new();
                for _ in 0..20 {
                    let Some(c) = ranking.next(&mut |i, _| i % 3 == 0) else {
                        break;
                    };
                    first.push(brief(c));
                }
                let kept: Vec<_> = expected
                    .iter()
                    .filter(|c| c.0 % 3 != 0)
                    .take(first.len())
                    .copied()
                    .collect();
                assert_eq!(first, kept);
                let fallback: Vec<_> = ranking.into_fallback(count).iter().map(brief).collect();
                let (head, tail) = expected.split_at(count.min(expected.len()));
                let braking = tail.iter().filter(|c| c.0 == BRAKING_WAYPOINT);
                let wanted: Vec<_> = head.iter().chain(braking).copied().collect();
                assert_eq!(fallback, wanted, "the fallback's {count}");
            }
        }
    }

    #[test]
    fn the_discs_near_an_interval_include_every_disc_that_touches_it() {
        // A robot at 4 m/s predicted braking (checked until 0.6 s): it is met in the interval
        // that begins at 0.6 s, beyond where it is at 0.6 s.
        let obstacles = Obstacles {
            discs: Disc::robot(Vec2::zeros(), Vec2::new(4.0, 0.0), 0.23, 0.06).collect(),
            ..Obstacles::default()
        };
        let stretch = Stretch {
            ta: 0.6,
            a: Vec2::new(1.99, 0.1),
            tb: 0.65,
            b: Vec2::new(2.0, 0.0),
        };
        assert!(obstacles.discs[1].hits(&stretch, Margin::Grown));
        let near = obstacles
            .checks()
            .near((stretch.a.inf(&stretch.b), stretch.a.sup(&stretch.b)), 0.6, 0.65);
        assert!(near.0 & 0b10 != 0, "the braking prediction is near");
        // And at random.
        let mut rng = SplitMix64::new(12);
        let mut touching = 0;
        for _ in 0..200 {
            let obstacles = crowd(&mut rng, 6);
            let checks = obstacles.checks();
            for _ in 0..50 {
                // Intervals of a trajectory begun at a switch time begin anywhere.
                let ta = rng.uniform(0.0, HORIZON - CHECK_STEP);
                let tb = ta + CHECK_STEP;
                // Around where one of the discs is at the interval's end, so that many touch.
                let k = (rng.uniform(0.0, obstacles.discs.len() as f64) as usize).min(obstacles.discs.len() - 1);
                let around = obstacles.discs[k].at(tb);
                let a = around + Vec2::new(rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4));
                let b = a + Vec2::new(rng.uniform(-0.15, 0.15), rng.uniform(-0.15, 0.15));
                let stretch = Stretch { ta, a, tb, b };
                let near = checks.near((a.inf(&b), a.sup(&b)), ta, tb);
                for (k, d) in obstacles.discs.iter().enumerate() {
                    if d.hits(&stretch, Margin::Grown) {
                        touching += 1;
                        assert!(
                            near.0 & (1 << k) != 0,
                            "disc {k} {d:?} touches {stretch:?} but is not near it"
                        );
                    }
                }
            }
        }
        assert!(touching > 500, "{touching} touches");
    }

    /// The fallback's first search (the cheap checks against the base clearances) agrees with
    /// the overlaps it used to take them from, for whole trajectories and for first legs up to
    /// a switch, with the walls, an area and a rule's disc in the scene.
    #[test]
    fn the_base_clearance_checks_agree_with_the_overlaps() {
        let limits = MotionLimits::default();
        let mut rng = SplitMix64::new(29);
        let (mut kept, mut missed, mut legs_kept, mut legs_missed) = (0, 0, 0, 0);
        for _ in 0..150 {
            let mut obstacles = crowd(&mut rng, 8);
            if rng.uniform(0.0, 1.0) < 0.3 {
                obstacles.boxes.push((Vec2::new(-0.5, -0.5), Vec2::new(0.3, 0.2)));
            }
            if rng.uniform(0.0, 1.0) < 0.3 {
                obstacles.region = Some((Vec2::new(-2.3, -2.3), Vec2::new(2.3, 2.3)));
            }
            if rng.uniform(0.0, 1.0) < 0.3 {
                obstacles.discs.push(Disc {
                    pos: Vec2::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)),
                    vel: Vec2::zeros(),
                    radius: 0.5,
                    // Grown (no rule disc grows in `lib.rs` today): the base clearance keeps a
                    // rule's disc grown, as `Overlap::base_clear` does.
                    growth: 0.3,
                    rule: true,
                    brake: None,
                    until: f64::INFINITY,
                });
            }
            let checks = obstacles.checks();
            let mut hints = Hints::default();
            for _ in 0..10 {
                let request = request(&mut rng, &limits, &obstacles);
                let trajectory = calc_motion_2d(request.pos, request.vel, request.target, &limits);
                let offset = rng.uniform(0.0, 0.8);
                let until = checked_time(offset, &trajectory);
                let overlap = checks
                    .total_overlap(&trajectory, offset, until, None)
                    .unwrap_or_default();
                assert_eq!(
                    checks.keeps_base(&trajectory, offset, until, &mut hints),
                    overlap.base_clear
                );
                if overlap.base_clear {
                    kept += 1;
                } else {
                    missed += 1;
                }
                let until = trajectory.duration().min(HORIZON);
                let parts = checks.assess(&trajectory, 0.0, until);
                let mut sweep = LegSweep::start(&checks, &trajectory, Margin::Base);
                for _ in 0..4 {
                    let ts = rng.uniform(0.0, until * 1.1);
                    let before = parts
                        .iter()
                        .take_while(|(start, _)| *start < ts)
                        .fold(Overlap::default(), |o, (_, p)| o.and(*p));
                    assert_eq!(
                        checks.leg_blocked_before(&trajectory, until, ts, &mut sweep),
                        !before.base_clear,
                        "at {ts}"
                    );
                    if before.base_clear {
                        legs_kept += 1;
                    } else {
                        legs_missed += 1;
                    }
                }
            }
        }
        assert!(kept > 100 && missed > 100, "{kept} kept, {missed} missed");
        assert!(
            legs_kept > 300 && legs_missed > 300,
            "{legs_kept} legs kept, {legs_missed} missed"
        );
    }

    #[test]
    fn a_first_leg_swept_as_far_as_each_switch_needs_agrees_with_a_full_sweep() {
        let limits = MotionLimits::default();
        let mut rng = SplitMix64::new(11);
        let (mut blocked, mut free) = (0, 0);
        for _ in 0..100 {
            let mut obstacles = crowd(&mut rng, 8);
            if rng.uniform(0.0, 1.0) < 0.2 {
                obstacles.boxes.push((Vec2::new(-0.5, -0.5), Vec2::new(0.3, 0.2)));
            }
            let checks = obstacles.checks();
            for _ in 0..10 {
                let request = request(&mut rng, &limits, &obstacles);
                let leg = calc_motion_2d(request.pos, request.vel, request.target, &limits);
                let until = leg.duration().min(HORIZON);
                let full = checks.first_hit(&leg, 0.0, until, Margin::Grown);
                let mut sweep = LegSweep::start(&checks, &leg, Margin::Grown);
                // Asked in any order, as the ranking asks.
                for _ in 0..8 {
                    let ts = rng.uniform(0.0, until * 1.1);
                    let expected = full.is_some_and(|h| h < ts);
                    assert_eq!(
                        checks.leg_blocked_before(&leg, until, ts, &mut sweep),
                        expected,
                        "at {ts}"
                    );
                    if expected {
                        blocked += 1;
                    } else {
                        free += 1;
                    }
                }
            }
        }
        assert!(blocked > 500 && free > 500, "{blocked} blocked, {free} free");
    }

    /// The least-overlap choice had plainly: every candidate in order, swept whole; the first
    /// that keeps the base clearances, else the least by (overlap, time).
    fn least_overlap_plainly(checks: &Checks<'_>, ways: &Ways<'_>, fallback: &[Candidate]) -> Choice {
        let whole = |t: &Trajectory2D, offset: f64| {
            checks
                .total_overlap(t, offset, checked_time(offset, t), None)
                .unwrap_or_default()
        };
        let mut best = (
            whole(ways.direct, 0.0),
            Ways::direct_choice(ways.direct, ways.lead, false),
        );
        for c in fallback {
            let leg = &ways.legs[c.waypoint];
            let mut overlap = checks
                .assess(leg, 0.0, leg.duration().min(HORIZON))
                .iter()
                .take_while(|(start, _)| *start < c.switch)
                .fold(Overlap::default(), |o, (_, p)| o.and(*p));
            if c.switch < HORIZON {
                overlap = overlap.and(whole(&c.second, c.switch));
            }
            let choice = ways.choice(c.waypoint, c.switch, &c.second);
            if overlap.base_clear {
                return Choice { free: true, ..choice };
            }
            let better = overlap
                .compare(best.0)
                .then(choice.total_time.total_cmp(&best.1.total_time));
            if better == Ordering::Less {
                best = (overlap, choice);
            }
        }
        best.1
    }

    #[test]
    fn the_bounded_least_overlap_search_chooses_what_sweeping_everything_chooses() {
        let limits = MotionLimits::default();
        let mut rng = SplitMix64::new(31);
        let (mut direct, mut detour, mut clear) = (0, 0, 0);
        for _ in 0..60 {
            // Crowded enough that often no way keeps even the base clearances.
            let crowd = crowd(&mut rng, 24);
            for _ in 0..5 {
                let drawn = request(&mut rng, &limits, &crowd);
                let mut obstacles = crowd.clone();
                // Half the time a robot about to run into ours, which no way avoids: the ways
                // then tie often, and the faster wins.
                if rng.uniform(0.0, 1.0) < 0.5 {
                    let away = Vec2::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)).normalize();
                    obstacles.discs.insert(
                        0,
                        Disc::robot(drawn.pos + away * 0.35, -away * 2.0, 0.23, 0.06)
                            .next()
                            .unwrap(),
                    );
                }
                obstacles.relax(drawn.pos, drawn.target, 0.18);
                let request = Request {
                    obstacles: &obstacles,
                    ..drawn
                };
                let checks = obstacles.checks();
                let waypoints = waypoints(&request);
                let legs: Vec<Trajectory2D> = waypoints
                    .iter()
                    .map(|&w| calc_motion_2d_quick(request.pos, request.vel, w, &limits))
                    .collect();
                let fallback = Ranking::new(&legs, &request).into_fallback(FALLBACK_CANDIDATES);
                let direct_trajectory = calc_motion_2d(request.pos, request.vel, request.target, &limits);
                let ways = Ways {
                    direct: &direct_trajectory,
                    waypoints: &waypoints,
                    legs: &legs,
                    lead: request.lead,
                };
                let expected = least_overlap_plainly(&checks, &ways, &fallback);
                let chosen = least_overlap(&checks, &ways, &fallback, request.previous.is_some());
                assert_eq!(chosen, expected);
                match expected {
                    Choice { free: true, .. } => clear += 1,
                    Choice { waypoint: None, .. } => direct += 1,
                    _ => detour += 1,
                }
            }
        }
        // A detour and a clear way each win often, the direct trajectory now and then.
        assert!(
            direct > 0 && detour > 100 && clear > 50,
            "{direct} direct, {detour} detours, {clear} clear"
        );
    }

    #[test]
    fn a_check_tried_with_hints_first_agrees_with_a_full_sweep() {
        let limits = MotionLimits::default();
        let mut rng = SplitMix64::new(10);
        let (mut blocked, mut free) = (0, 0);
        for _ in 0..100 {
            let mut obstacles = crowd(&mut rng, 8);
            // Sometimes an area and walls too: their hits are hinted as well.
            if rng.uniform(0.0, 1.0) < 0.3 {
                obstacles.boxes.push((Vec2::new(-0.5, -0.5), Vec2::new(0.3, 0.2)));
                obstacles.region = Some((Vec2::new(-2.5, -2.0), Vec2::new(2.5, 2.0)));
            }
            let checks = obstacles.checks();
            let mut hints = Hints::default();
            for _ in 0..20 {
                let request = request(&mut rng, &limits, &obstacles);
                let offset = rng.uniform(0.0, 1.0);
                let trajectory = calc_motion_2d(request.pos, request.vel, request.target, &limits);
                let until = checked_time(offset, &trajectory);
                let margin = if rng.uniform(0.0, 1.0) < 0.5 {
                    Margin::Grown
                } else {
                    Margin::Base
                };
                let full = checks.first_hit(&trajectory, offset, until, margin).is_some();
                assert_eq!(checks.blocked(&trajectory, offset, until, margin, &mut hints), full);
                if full {
                    blocked += 1;
                } else {
                    free += 1;
                }
            }
        }
        // Both answers are exercised.
        assert!(blocked > 200 && free > 200, "{blocked} blocked, {free} free");
    }
}
