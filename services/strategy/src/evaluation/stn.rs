//! Pass-ahead as a Simple Temporal Network (algorithms.md section 5, seed section 3.2 and its
//! figure 4).
//!
//! A Simple Temporal Network is a set of events with unknown times t[0..n] (event 0 is the
//! origin, "now", at t = 0) and constraints `lo <= t[to] - t[from] <= hi`. As a distance graph
//! (an edge from -> to of weight hi, one to -> from of weight -lo) the all-pairs shortest paths
//! d give the tightest bounds every constraint implies: `-d[j][i] <= t[j] - t[i] <= d[i][j]`.
//! A negative cycle means no assignment satisfies them all. With ~6 events Floyd-Warshall's
//! O(n^3) is a couple of hundred additions, so the network lives in a fixed array.
//!
//! The passer P and the receiver R coordinate so that the ball and R reach the pass target x*
//! at about the same time: P passes ahead to where R will be. The pass network holds P's
//! travel to its kick pose, the line-up before the kick, the ball's travel, R's travel and the
//! window in which R may arrive around the ball. `pass_ahead` schedules it and `choose_kick`
//! picks the kick speed that lets the ball arrive earliest.

use self::pass_event::{BALL_ARRIVES, COUNT, KICK, NOW, PASSER_AT_POSE, RECEIVER_ARRIVES, RECEIVER_LEAVES};
use domain::ball::BallModel;

/// The most events a network holds: the pass network has six, room for a couple more.
pub const MAX_EVENTS: usize = 8;

/// A cycle of total weight above this (s) counts as zero: an equality constraint and the same
/// difference reached through a chain of others (0.1 + 0.2 vs 0.3) disagree by rounding only.
const CONSISTENCY_TOLERANCE: f64 = 1e-9;

/// Two ball arrivals closer than this (s) are a tie between kick speeds.
const ARRIVAL_TIE: f64 = 1e-6;

/// How many kick speeds `choose_kick` tries between the slowest and the fastest allowed.
const KICK_CANDIDATES: usize = 16;

/// An arrival speed may miss its bounds by this (m/s): the ball model's inverse and forward
/// forms agree to rounding only, and the bounds' own kick speeds must stay candidates.
const ARRIVAL_SPEED_TOLERANCE: f64 = 1e-6;

/// A Simple Temporal Network over events `0..events`, event 0 being the origin (now, t = 0).
#[derive(Clone, Debug, PartialEq)]
pub struct Stn {
    events: usize,
    /// `distance[i][j]`: the upper bound on t[j] - t[i] given so far (infinity: none).
    distance: [[f64; MAX_EVENTS]; MAX_EVENTS],
    /// Set by a constraint no schedule can meet or no network of this size can hold (NaN,
    /// `lo = +inf`, an event that does not exist, too many events): `solve` then says None
    /// instead of silently dropping the constraint.
    unsatisfiable: bool,
}

impl Stn {
    /// A network of `events` events with no constraints yet. The origin always exists, so 0
    /// events means 1. More than `MAX_EVENTS` cannot be held: such a network has no schedule.
    pub fn new(events: usize) -> Stn {
        let mut distance = [[f64::INFINITY; MAX_EVENTS]; MAX_EVENTS];
        for (i, row) in distance.iter_mut().enumerate() {
            row[i] = 0.0;
        }
        Stn {
            events: events.clamp(1, MAX_EVENTS),
            distance,
            unsatisfiable: events > MAX_EVENTS,
        }
    }

    /// The number of events, the origin included.
    pub fn events(&self) -> usize {
        self.events
    }

    /// `lo <= t[to] - t[from] <= hi`. `hi` may be +infinity and `lo` -infinity (no bound on that
    /// side). Constraints on the same pair, in either order, intersect.
    pub fn constrain(&mut self, from: usize, to: usize, lo: f64, hi: f64) {
        let impossible = lo.is_nan() || hi.is_nan() || lo == f64::INFINITY || hi == f64::NEG_INFINITY;
        if impossible || from >= self.events || to >= self.events {
            self.unsatisfiable = true;
            return;
        }
        self.distance[from][to] = self.distance[from][to].min(hi);
        self.distance[to][from] = self.distance[to][from].min(-lo);
    }

    /// `t[event] = time` (relative to the origin).
    pub fn fix(&mut self, event: usize, time: f64) {
        self.constrain(0, event, time, time);
    }

    /// The tightest windows, or None if no assignment satisfies every constraint.
    pub fn solve(&self) -> Option<Schedule> {
        if self.unsatisfiable {
            return None;
        }
        let n = self.events;
        let mut distance = self.distance;
        // The textbook recurrence d_k[i][j] = min(d_k-1[i][j], d_k-1[i][k] + d_k-1[k][j]): the row
        // of `via` and each row's entry at `via` are read before that row is updated.
        for via in 0..n {
            let via_row = distance[via];
            for row in distance[..n].iter_mut() {
                let to_via = row[via];
                if to_via == f64::INFINITY {
                    continue;
                }
                for (bound, &onwards) in row[..n].iter_mut().zip(&via_row[..n]) {
                    let through = to_via + onwards;
                    if through < *bound {
                        *bound = through;
                    }
                }
            }
        }
        // A negative cycle shows as a negative distance from an event to itself. The negated
        // comparison also rejects NaN, which only the overflow of huge finite bounds can make.
        let consistent = (0..n).all(|i| distance[i][i] >= -CONSISTENCY_TOLERANCE)
            && distance[..n].iter().all(|row| row[..n].iter().all(|d| !d.is_nan()));
        consistent.then_some(Schedule { events: n, distance })
    }
}

/// The solved network: the tightest bounds on every difference of event times.
///
/// Every event at its earliest time is a consistent assignment (and so is every event at its
/// latest). The earliest time of event i is -d[i][0], minus the shortest path from i back to
/// the origin, i.e. the shortest-path distance from the origin in the reversed graph. For any
/// constraint t[j] - t[i] <= w (an edge i -> j of weight w) the triangle inequality of shortest
/// paths gives d[i][0] <= w + d[j][0], which is exactly -d[j][0] - (-d[i][0]) <= w: the
/// earliest times satisfy it. The latest times d[0][i] satisfy it by d[0][j] <= d[0][i] + w.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    events: usize,
    distance: [[f64; MAX_EVENTS]; MAX_EVENTS],
}

impl Schedule {
    /// The number of events, the origin included.
    pub fn events(&self) -> usize {
        self.events
    }

    /// The tightest `(lo, hi)` with `lo <= t[to] - t[from] <= hi`; None for an event that does
    /// not exist.
    pub fn between(&self, from: usize, to: usize) -> Option<(f64, f64)> {
        if from >= self.events || to >= self.events {
            return None;
        }
        Some((negated(self.distance[to][from]), self.distance[from][to]))
    }

    /// The event's window relative to the origin: `(-d[event][0], d[0][event])`.
    pub fn window(&self, event: usize) -> Option<(f64, f64)> {
        self.between(0, event)
    }

    /// The low end of the event's window (-infinity when nothing bounds it from below).
    pub fn earliest(&self, event: usize) -> Option<f64> {
        self.window(event).map(|(lo, _)| lo)
    }

    /// The high end of the event's window (+infinity when nothing bounds it from above).
    pub fn latest(&self, event: usize) -> Option<f64> {
        self.window(event).map(|(_, hi)| hi)
    }
}

/// -x without the negative zero that plain negation makes of a zero distance (a schedule that
/// reads "-0 s" in a viewer).
fn negated(x: f64) -> f64 {
    0.0 - x
}

/// The events of the pass network (seed figure 4).
pub mod pass_event {
    /// Now: the origin.
    pub const NOW: usize = 0;
    /// The passer P reaches its kick pose.
    pub const PASSER_AT_POSE: usize = 1;
    /// P kicks.
    pub const KICK: usize = 2;
    /// The ball arrives at the pass target x*.
    pub const BALL_ARRIVES: usize = 3;
    /// The receiver R leaves its place.
    pub const RECEIVER_LEAVES: usize = 4;
    /// R arrives at x*.
    pub const RECEIVER_ARRIVES: usize = 5;
    /// The number of events.
    pub const COUNT: usize = 6;
}

/// The durations and windows of a pass (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassTimes {
    /// P's CalcMotion2D time to its kick pose.
    pub passer_to_kick_pose: f64,
    /// From reaching the pose to the kick, e.g. 0.1 s to line up.
    pub kick_delay: f64,
    /// The ball's time to x* at the chosen kick speed.
    pub ball_travel: f64,
    /// R's CalcMotion2D time to x*.
    pub receiver_travel: f64,
    /// R may arrive at most this long before the ball, e.g. 0.3 s: it waits out of sight no
    /// longer.
    pub receiver_early: f64,
    /// R may arrive at most this long after the ball, ~0 (0.0-0.05).
    pub receiver_late: f64,
    /// T_f: the kick must happen within this of now; infinity when unlimited (e.g. a free
    /// kick's remaining time).
    pub search_limit: f64,
}

/// When each event of a pass happens, relative to now (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassSchedule {
    pub reach_pose: f64,
    pub kick: f64,
    pub ball_arrives: f64,
    pub receiver_leaves: f64,
    pub receiver_arrives: f64,
}

/// The network of seed figure 4, or None when a duration is negative or NaN (no motion takes
/// negative time; an infinite one, a ball that never arrives, makes the network unsatisfiable).
pub fn pass_network(times: &PassTimes) -> Option<Stn> {
    let durations = [
        times.passer_to_kick_pose,
        times.kick_delay,
        times.ball_travel,
        times.receiver_travel,
    ];
    if !durations.iter().all(|&d| d >= 0.0) {
        return None;
    }
    let inf = f64::INFINITY;
    let mut network = Stn::new(COUNT);
    network.constrain(NOW, PASSER_AT_POSE, times.passer_to_kick_pose, inf);
    network.constrain(PASSER_AT_POSE, KICK, times.kick_delay, inf);
    network.constrain(KICK, BALL_ARRIVES, times.ball_travel, times.ball_travel);
    network.constrain(NOW, RECEIVER_LEAVES, 0.0, inf);
    // R may take longer than its fastest motion (it can slow down), never less.
    network.constrain(RECEIVER_LEAVES, RECEIVER_ARRIVES, times.receiver_travel, inf);
    network.constrain(
        BALL_ARRIVES,
        RECEIVER_ARRIVES,
        -times.receiver_early,
        times.receiver_late,
    );
    network.constrain(NOW, KICK, -inf, times.search_limit);
    Some(network)
}

/// Schedules a pass: None if the network is inconsistent (choose another x* or kick speed).
///
/// P's events and the ball happen at their earliest times. R is the exception: it leaves as
/// late as the plan allows, so that it reveals x* to the opponents as late as possible. With
/// the ball fixed at its earliest arrival, R aims to arrive together with it (the point of its
/// window nearest to the ball's arrival: later when it cannot make it sooner) and leaves at
/// the latest time that still gets it there: ball arrival - receiver_travel, never before now.
pub fn pass_ahead(times: &PassTimes) -> Option<PassSchedule> {
    let mut network = pass_network(times)?;
    let earliest = network.solve()?;
    let reach_pose = earliest.earliest(PASSER_AT_POSE)?;
    let kick = earliest.earliest(KICK)?;
    let ball_arrives = earliest.earliest(BALL_ARRIVES)?;

    // Fixing these at their earliest keeps the network consistent (see `Schedule`): what is
    // left are R's windows given the ball.
    network.fix(PASSER_AT_POSE, reach_pose);
    network.fix(KICK, kick);
    network.fix(BALL_ARRIVES, ball_arrives);
    let (arrive_lo, arrive_hi) = network.solve()?.window(RECEIVER_ARRIVES)?;
    // max/min rather than clamp: rounding may leave lo a hair above hi, where clamp panics.
    let receiver_arrives = ball_arrives.max(arrive_lo).min(arrive_hi);

    network.fix(RECEIVER_ARRIVES, receiver_arrives);
    let receiver_leaves = network.solve()?.latest(RECEIVER_LEAVES)?;
    Some(PassSchedule {
        reach_pose,
        kick,
        ball_arrives,
        receiver_leaves,
        receiver_arrives,
    })
}

/// What a kick speed is chosen from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KickChoice<'a> {
    /// From the ball (x0) to the pass target x* (m).
    pub distance: f64,
    pub ball_model: &'a BallModel,
    /// e.g. 1.0 m/s: slower passes die or get intercepted.
    pub min_arrival_speed: f64,
    /// e.g. 2.5 m/s: faster ones bounce off the dribbler.
    pub max_arrival_speed: f64,
    /// 6.5 m/s by the rules.
    pub max_kick_speed: f64,
    /// The pass's times; `ball_travel` is ignored: it follows from the kick speed chosen.
    pub times: PassTimes,
}

/// The kick speed (m/s) and the schedule of the pass, or None when no speed in the bounds
/// reaches x* in a consistent plan.
///
/// The candidates are `KICK_CANDIDATES` speeds evenly from the one that arrives at
/// `min_arrival_speed` to the one that arrives at `max_arrival_speed`, the latter capped at
/// `max_kick_speed`. Each gets its ball travel time from the ball model and its schedule from
/// `pass_ahead`; the schedule whose ball arrives earliest wins, a tie going to the faster kick.
///
/// Why: the pass is over, and x* can be shot from, when the ball arrives. When P is the slow
/// one the kick time is fixed by P, so a faster kick is an earlier arrival. When R is the slow
/// one the ball's arrival is fixed by R (the network makes P wait rather than have the ball
/// wait at x*), so many speeds tie; the faster kick then leaves the ball the shortest time in
/// flight, where its path shows the opponents x* and they can intercept it. Since the arrival
/// never gets later as the kick gets faster, this is the fastest kick that keeps the plan
/// consistent: the scan matters when T_f cannot cover the wait a fast kick needs, and a slower
/// kick, kicked sooner, is chosen instead.
pub fn choose_kick(choice: &KickChoice) -> Option<(f64, PassSchedule)> {
    // Each comparison is false for NaN, so a NaN anywhere here is not valid.
    let valid = choice.distance > 0.0
        && choice.distance.is_finite()
        && choice.max_arrival_speed.is_finite()
        && choice.min_arrival_speed <= choice.max_arrival_speed
        && choice.max_kick_speed > 0.0;
    if !valid {
        return None;
    }
    // A negative floor is no floor: the ball may arrive at any speed down to rest.
    let (min_arrival, max_arrival) = (choice.min_arrival_speed.max(0.0), choice.max_arrival_speed);
    let model = choice.ball_model;
    let slowest = model.kick_speed_for(choice.distance, min_arrival);
    let fastest = model
        .kick_speed_for(choice.distance, max_arrival)
        .min(choice.max_kick_speed);
    // False for NaN too (a broken ball model).
    let room_between = slowest <= fastest;
    if !room_between {
        return None;
    }

    let mut best: Option<(f64, PassSchedule)> = None;
    // From the fastest down, replacing only on a strictly earlier arrival: ties keep the faster.
    for step in 0..KICK_CANDIDATES {
        let fraction = step as f64 / (KICK_CANDIDATES - 1) as f64;
        let speed = fastest - (fastest - slowest) * fraction;
        let path = model.kicked(speed);
        let Some(ball_travel) = path.time_to_distance(choice.distance) else {
            continue;
        };
        let arrival_speed = path.speed_at(ball_travel);
        let in_bounds = arrival_speed >= min_arrival - ARRIVAL_SPEED_TOLERANCE
            && arrival_speed <= max_arrival + ARRIVAL_SPEED_TOLERANCE;
        if !in_bounds {
            continue;
        }
        let times = PassTimes {
            ball_travel,
            ..choice.times
        };
        let Some(schedule) = pass_ahead(&times) else {
            continue;
        };
        let earlier = best.is_none_or(|(_, kept)| schedule.ball_arrives < kept.ball_arrives - ARRIVAL_TIE);
        if earlier {
            best = Some((speed, schedule));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f64 = f64::INFINITY;
    const TOLERANCE: f64 = 1e-9;

    /// `(from, to, lo, hi)`
    type Constraint = (usize, usize, f64, f64);

    fn network(events: usize, constraints: &[Constraint]) -> Stn {
        let mut stn = Stn::new(events);
        for &(from, to, lo, hi) in constraints {
            stn.constrain(from, to, lo, hi);
        }
        stn
    }

    fn close(a: f64, b: f64) -> bool {
        a == b || (a - b).abs() < TOLERANCE
    }

    fn assert_windows(schedule: &Schedule, windows: &[(f64, f64)]) {
        for (event, &(lo, hi)) in windows.iter().enumerate() {
            let (got_lo, got_hi) = schedule.window(event).unwrap();
            assert!(
                close(got_lo, lo) && close(got_hi, hi),
                "event {event}: ({got_lo}, {got_hi}) vs ({lo}, {hi})"
            );
        }
    }

    fn satisfies(times: &[f64], constraints: &[Constraint]) -> bool {
        constraints.iter().all(|&(from, to, lo, hi)| {
            let difference = times[to] - times[from];
            difference >= lo - TOLERANCE && difference <= hi + TOLERANCE
        })
    }

    #[test]
    fn consistent_network_is_scheduled_at_its_earliest_times() {
        // t1 in [1, 3]; t2 - t1 >= 2; t2 <= 4; t3 = t2 + 0.5; t3 - t1 <= 2.8; t3 >= 4.
        // By hand: t3 >= 4 pushes t2 >= 3.5 and t1 >= t3 - 2.8 >= 1.2; t2 <= 4 caps t1 <= 2 and
        // t3 <= 4.5.
        let constraints = [
            (0, 1, 1.0, 3.0),
            (1, 2, 2.0, INF),
            (0, 2, -INF, 4.0),
            (2, 3, 0.5, 0.5),
            (1, 3, -INF, 2.8),
            (0, 3, 4.0, INF),
        ];
        let schedule = network(4, &constraints).solve().expect("consistent");
        assert_windows(&schedule, &[(0.0, 0.0), (1.2, 2.0), (3.5, 4.0), (4.0, 4.5)]);
        let earliest: Vec<f64> = (0..4).map(|i| schedule.earliest(i).unwrap()).collect();
        let latest: Vec<f64> = (0..4).map(|i| schedule.latest(i).unwrap()).collect();
        assert!(satisfies(&earliest, &constraints), "{earliest:?}");
        assert!(satisfies(&latest, &constraints), "{latest:?}");
        // The implied bound on a pair no constraint names directly: t2 - t1 in [2, 2.3].
        let (lo, hi) = schedule.between(1, 2).unwrap();
        assert!(close(lo, 2.0) && close(hi, 2.3), "{lo} {hi}");
        assert_eq!(schedule.earliest(4), None);
        assert_eq!(schedule.between(0, 7), None);
    }

    #[test]
    fn earliest_and_latest_assignments_satisfy_every_constraint() {
        // Random networks on six events: whenever one is consistent, both extreme assignments
        // meet all of its constraints (the argument on `Schedule`).
        let mut seed = 0x5717_u64;
        let mut unit = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut consistent = 0;
        for _ in 0..2000 {
            let mut constraints = Vec::new();
            for _ in 0..7 {
                let from = (unit() * 6.0) as usize;
                let to = (unit() * 6.0) as usize;
                let lo = if unit() < 0.2 { -INF } else { 4.0 * unit() - 1.0 };
                let hi = if unit() < 0.3 { INF } else { lo.max(-1.0) + 3.0 * unit() };
                constraints.push((from, to, lo, hi));
            }
            let Some(schedule) = network(6, &constraints).solve() else {
                continue;
            };
            consistent += 1;
            let earliest: Vec<f64> = (0..6).map(|i| schedule.earliest(i).unwrap()).collect();
            let latest: Vec<f64> = (0..6).map(|i| schedule.latest(i).unwrap()).collect();
            // An unbounded side reads +-infinity: a bound, not a time. Check the finite ones.
            if earliest.iter().all(|t| t.is_finite()) {
                assert!(satisfies(&earliest, &constraints), "{constraints:?} {earliest:?}");
            }
            if latest.iter().all(|t| t.is_finite()) {
                assert!(satisfies(&latest, &constraints), "{constraints:?} {latest:?}");
            }
        }
        assert!(consistent > 200, "{consistent}");
    }

    #[test]
    fn inconsistent_networks_are_rejected() {
        let cases: &[(&str, &[Constraint])] = &[
            ("lo above hi", &[(0, 1, 2.0, 1.0)]),
            (
                "lo above hi down a chain",
                &[(0, 1, 1.0, 1.0), (1, 2, 1.0, 1.0), (0, 2, 0.0, 1.5)],
            ),
            ("a - b >= 1 and b - a >= 0", &[(0, 1, 1.0, INF), (1, 0, 0.0, INF)]),
            (
                "a cycle of three",
                &[(1, 2, 1.0, INF), (2, 3, 1.0, INF), (3, 1, -1.5, INF)],
            ),
            ("an event before itself", &[(2, 2, 0.5, 1.0)]),
            ("no upper bound at all", &[(0, 1, 0.0, f64::NEG_INFINITY)]),
            ("no lower bound at all", &[(0, 1, INF, INF)]),
            ("an event that does not exist", &[(0, 9, 0.0, 1.0)]),
        ];
        for (name, constraints) in cases {
            assert_eq!(network(4, constraints).solve(), None, "{name}");
        }
        // Rounding is not inconsistency: 0.1 + 0.2 against an exact 0.3.
        let rounding = [(0, 1, 0.1, 0.1), (1, 2, 0.2, 0.2), (0, 2, 0.3, 0.3)];
        assert!(network(3, &rounding).solve().is_some());
    }

    #[test]
    fn constraints_on_the_same_pair_intersect() {
        let cases: &[(&[Constraint], (f64, f64))] = &[
            (&[(0, 1, 1.0, 5.0), (0, 1, 2.0, 8.0)], (2.0, 5.0)),
            // The reverse direction: t0 - t1 >= -4 is t1 <= 4.
            (&[(0, 1, 1.0, 5.0), (0, 1, 2.0, 8.0), (1, 0, -4.0, INF)], (2.0, 4.0)),
            (&[(0, 1, -INF, 3.0), (0, 1, 3.0, INF)], (3.0, 3.0)),
        ];
        for (constraints, window) in cases {
            let schedule = network(2, constraints).solve().expect("consistent");
            assert_windows(&schedule, &[(0.0, 0.0), *window]);
        }
        assert_eq!(network(2, &[(0, 1, 1.0, 2.0), (1, 0, -0.5, 0.5)]).solve(), None);
    }

    #[test]
    fn infinite_bounds_leave_windows_open() {
        let constraints = [(0, 1, 1.0, INF), (0, 2, -INF, 3.0), (1, 3, 0.5, INF), (4, 3, 1.0, 1.0)];
        let schedule = network(6, &constraints).solve().expect("consistent");
        assert_windows(
            &schedule,
            &[(0.0, 0.0), (1.0, INF), (-INF, 3.0), (1.5, INF), (0.5, INF), (-INF, INF)],
        );
    }

    #[test]
    fn invalid_inputs_give_none_not_a_panic() {
        for bad in [f64::NAN, INF, f64::NEG_INFINITY, f64::MAX, -f64::MAX] {
            let constraints = [(0, 1, bad, bad), (1, 2, bad, 1.0), (2, 0, -1.0, bad), (0, 2, bad, bad)];
            let result = network(3, &constraints).solve();
            if let Some(schedule) = result {
                for i in 0..3 {
                    let (lo, hi) = schedule.window(i).unwrap();
                    assert!(!lo.is_nan() && !hi.is_nan());
                }
            }
        }
        assert_eq!(network(3, &[(0, 1, f64::NAN, 1.0)]).solve(), None);
        assert_eq!(network(3, &[(0, 1, 0.0, f64::NAN)]).solve(), None);
        // Too many events for the solver; none at all still has the origin.
        assert_eq!(Stn::new(MAX_EVENTS + 1).solve(), None);
        let origin_only = Stn::new(0).solve().expect("the origin alone");
        assert_eq!(origin_only.events(), 1);
        assert_eq!(origin_only.window(0), Some((0.0, 0.0)));
    }

    fn pass(passer: f64, receiver: f64) -> PassTimes {
        PassTimes {
            passer_to_kick_pose: passer,
            kick_delay: 0.1,
            ball_travel: 0.8,
            receiver_travel: receiver,
            receiver_early: 0.3,
            receiver_late: 0.05,
            search_limit: INF,
        }
    }

    fn assert_pass(schedule: &PassSchedule, expected: [f64; 5]) {
        let got = [
            schedule.reach_pose,
            schedule.kick,
            schedule.ball_arrives,
            schedule.receiver_leaves,
            schedule.receiver_arrives,
        ];
        for (got, expected) in got.iter().zip(expected) {
            assert!(close(*got, expected), "{schedule:?} vs {expected:?}");
        }
    }

    /// The schedule meets every constraint of its network.
    fn assert_plan_keeps_the_rules(times: &PassTimes, schedule: &PassSchedule) {
        let s = schedule;
        assert!(s.reach_pose >= times.passer_to_kick_pose - TOLERANCE);
        assert!(s.kick - s.reach_pose >= times.kick_delay - TOLERANCE);
        assert!(close(s.ball_arrives - s.kick, times.ball_travel));
        assert!(s.receiver_leaves >= -TOLERANCE);
        assert!(s.receiver_arrives - s.receiver_leaves >= times.receiver_travel - TOLERANCE);
        let lead = s.receiver_arrives - s.ball_arrives;
        assert!(lead >= -times.receiver_early - TOLERANCE && lead <= times.receiver_late + TOLERANCE);
        assert!(s.kick <= times.search_limit + TOLERANCE);
    }

    #[test]
    fn pass_ahead_schedules() {
        let cases = [
            // Slow receiver (2 s): the ball may arrive at most 0.05 s before R, at 1.95 s, so P
            // kicks at 1.15 s, not at its earliest 0.6 s; R leaves now and arrives at 2 s.
            ("slow receiver", pass(0.5, 2.0), [0.5, 1.15, 1.95, 0.0, 2.0]),
            // Slow passer: the ball arrives at 1.5 + 0.1 + 0.8 = 2.4 s; R (0.7 s) leaves as late
            // as it can, at 2.4 - 0.7 = 1.7 s, and arrives with the ball.
            ("slow passer", pass(1.5, 0.7), [1.5, 1.6, 2.4, 1.7, 2.4]),
            // Both take exactly as long: no one waits.
            ("in step", pass(0.6, 1.5), [0.6, 0.7, 1.5, 0.0, 1.5]),
        ];
        for (name, times, expected) in cases {
            let schedule = pass_ahead(&times).unwrap_or_else(|| panic!("{name}"));
            assert_pass(&schedule, expected);
            assert_plan_keeps_the_rules(&times, &schedule);
        }
        let slow_receiver = pass_ahead(&pass(0.5, 2.0)).unwrap();
        assert!(slow_receiver.kick > 0.5 + 0.1 + 0.1);
        let slow_passer = pass_ahead(&pass(1.5, 0.7)).unwrap();
        assert!(slow_passer.receiver_leaves > 0.0);
    }

    #[test]
    fn search_limit_bounds_the_kick() {
        // The slow receiver makes P kick at 1.15 s.
        let limited = |limit| PassTimes {
            search_limit: limit,
            ..pass(0.5, 2.0)
        };
        assert_eq!(pass_ahead(&limited(1.0)), None);
        assert_eq!(pass_ahead(&limited(-1.0)), None);
        let just = pass_ahead(&limited(1.2)).expect("room to kick");
        assert_pass(&just, [0.5, 1.15, 1.95, 0.0, 2.0]);
        // The passer alone can be too slow for T_f.
        assert_eq!(
            pass_ahead(&PassTimes {
                search_limit: 0.55,
                ..pass(0.5, 0.1)
            }),
            None
        );
    }

    #[test]
    fn pass_ahead_rejects_invalid_times() {
        let base = pass(0.5, 1.0);
        let fields: [fn(&mut PassTimes) -> &mut f64; 7] = [
            |t| &mut t.passer_to_kick_pose,
            |t| &mut t.kick_delay,
            |t| &mut t.ball_travel,
            |t| &mut t.receiver_travel,
            |t| &mut t.receiver_early,
            |t| &mut t.receiver_late,
            |t| &mut t.search_limit,
        ];
        for (index, field) in fields.iter().enumerate() {
            let mut times = base;
            *field(&mut times) = f64::NAN;
            assert_eq!(pass_ahead(&times), None, "NaN in field {index}");
        }
        for (index, field) in fields.iter().take(4).enumerate() {
            let mut times = base;
            *field(&mut times) = -0.1;
            assert_eq!(pass_ahead(&times), None, "negative duration in field {index}");
            *field(&mut times) = INF;
            assert_eq!(pass_ahead(&times), None, "infinite duration in field {index}");
        }
        // R must arrive early and late at once: no window.
        let no_window = PassTimes {
            receiver_early: -0.2,
            receiver_late: -0.3,
            ..base
        };
        assert_eq!(pass_ahead(&no_window), None);
    }

    fn kick_choice(model: &BallModel, distance: f64, times: PassTimes) -> KickChoice<'_> {
        KickChoice {
            distance,
            ball_model: model,
            min_arrival_speed: 1.0,
            max_arrival_speed: 2.5,
            max_kick_speed: 6.5,
            times,
        }
    }

    fn assert_good_kick(choice: &KickChoice, speed: f64, schedule: &PassSchedule) {
        let path = choice.ball_model.kicked(speed);
        let travel = path.time_to_distance(choice.distance).expect("arrives");
        let arrival_speed = path.speed_at(travel);
        assert!(
            arrival_speed >= choice.min_arrival_speed - 1e-6 && arrival_speed <= choice.max_arrival_speed + 1e-6,
            "{speed}: arrives at {arrival_speed}"
        );
        assert!(speed <= choice.max_kick_speed);
        let times = PassTimes {
            ball_travel: travel,
            ..choice.times
        };
        assert_plan_keeps_the_rules(&times, schedule);
    }

    #[test]
    fn choose_kick_lands_in_the_arrival_bounds_and_the_receiver_window() {
        let model = BallModel::default();
        let fastest = model.kick_speed_for(3.0, 2.5);
        for (passer, receiver) in [(1.5, 0.7), (0.3, 0.5), (0.2, 3.0)] {
            // NaN: ignored, the choice sets it.
            let times = PassTimes {
                ball_travel: f64::NAN,
                receiver_late: 0.0,
                ..pass(passer, receiver)
            };
            let choice = kick_choice(&model, 3.0, times);
            let (speed, schedule) = choose_kick(&choice).expect("a pass");
            assert_good_kick(&choice, speed, &schedule);
            // Unlimited T_f: the fastest allowed kick arrives earliest (or ties with R).
            assert!(close(speed, fastest), "{passer} {receiver}: {speed} vs {fastest}");
        }
    }

    #[test]
    fn choose_kick_slows_down_when_the_search_limit_cannot_cover_the_wait() {
        let model = BallModel::default();
        let (slowest, fastest) = (model.kick_speed_for(3.0, 1.0), model.kick_speed_for(3.0, 2.5));
        let travel = |speed| model.time_to_distance(speed, 3.0).unwrap();
        // R needs 3 s; the ball must not arrive earlier, so a kick at v leaves at 3 - travel(v):
        // later for faster kicks. T_f halfway between the two extremes' kick times.
        let limit = 3.0 - 0.5 * (travel(slowest) + travel(fastest));
        let times = PassTimes {
            receiver_late: 0.0,
            search_limit: limit,
            ..pass(0.2, 3.0)
        };
        let choice = kick_choice(&model, 3.0, times);
        let (speed, schedule) = choose_kick(&choice).expect("a slower kick fits");
        assert_good_kick(&choice, speed, &schedule);
        assert!(speed > slowest && speed < fastest, "{slowest} < {speed} < {fastest}");
        assert!(close(schedule.ball_arrives, 3.0), "{schedule:?}");
        // The next faster candidate would have kicked after T_f.
        let step = (fastest - slowest) / (KICK_CANDIDATES - 1) as f64;
        assert!(3.0 - travel(speed + step) > limit);
        // No room at all: even the slowest kick comes too late.
        let no_room = KickChoice {
            times: PassTimes {
                search_limit: 3.0 - travel(slowest) - 0.01,
                ..times
            },
            ..choice
        };
        assert_eq!(choose_kick(&no_room), None);
    }

    #[test]
    fn choose_kick_respects_the_kick_speed_limit() {
        let model = BallModel::default();
        let times = pass(1.0, 1.0);
        let capped = KickChoice {
            max_kick_speed: 3.0,
            ..kick_choice(&model, 3.0, times)
        };
        let (speed, schedule) = choose_kick(&capped).expect("3 m/s still arrives fast enough");
        assert!(close(speed, 3.0));
        assert_good_kick(&capped, speed, &schedule);
        // 40 m needs about 6.9 m/s to arrive at 1 m/s: beyond the rules.
        assert_eq!(choose_kick(&kick_choice(&model, 40.0, times)), None);
    }

    #[test]
    fn choose_kick_rejects_invalid_choices() {
        let model = BallModel::default();
        let times = pass(0.5, 1.0);
        let base = kick_choice(&model, 3.0, times);
        let cases = [
            KickChoice {
                distance: f64::NAN,
                ..base
            },
            KickChoice { distance: 0.0, ..base },
            KickChoice { distance: -1.0, ..base },
            KickChoice { distance: INF, ..base },
            KickChoice {
                min_arrival_speed: f64::NAN,
                max_arrival_speed: f64::NAN,
                ..base
            },
            KickChoice {
                max_arrival_speed: f64::NAN,
                ..base
            },
            KickChoice {
                min_arrival_speed: f64::NAN,
                ..base
            },
            KickChoice {
                min_arrival_speed: 3.0,
                ..base
            },
            KickChoice {
                max_kick_speed: f64::NAN,
                ..base
            },
            KickChoice {
                max_kick_speed: 0.0,
                ..base
            },
            KickChoice {
                times: PassTimes {
                    receiver_travel: f64::NAN,
                    ..times
                },
                ..base
            },
        ];
        for (index, choice) in cases.iter().enumerate() {
            assert_eq!(choose_kick(choice), None, "case {index}");
        }
        // A broken ball model gives some answer or none, never a panic or NaN times.
        let broken = BallModel {
            acc_slide: f64::NAN,
            acc_roll: f64::NAN,
            k_switch: f64::NAN,
        };
        if let Some((speed, schedule)) = choose_kick(&kick_choice(&broken, 3.0, times)) {
            assert!(speed.is_finite() && schedule.ball_arrives.is_finite());
        }
    }
}
