//! The open angle on a goal (algorithms.md section 4, "Open angle on the goal"): every obstacle
//! is a disc (robot radius + ball radius, so that a ball centre passing outside every disc
//! passes every robot) whose shadow on the goal mouth, as seen from the shooter, is the part of
//! the mouth that a straight shot could not reach past it. What the union of the shadows leaves
//! open are the open intervals; the widest one gives the shot target and the open angle
//! theta_g of the seed's c'2.
//!
//! A goal mouth is just a segment between two posts, so the same code serves shots on their
//! goal and, for defense, the view of an attacker on ours. Nothing here allocates except
//! [`open_intervals`], which returns a `Vec` for callers that want every interval.

use domain::field::Field;
use domain::geometry::Vec2;

/// A shooter nearer than this to the goal line (m), or behind it, sees the mouth edge-on or
/// from the back: no shot.
const MIN_DEPTH: f64 = 1e-6;
/// Shadows held at once. More (far more robots than a game has) are merged conservatively:
/// the narrowest gap between two shadows is closed, so an overflow never opens a false gap.
const SHADOW_CAPACITY: usize = 32;

/// The goal mouth between two posts on the goal line. `left` and `right` are as seen from the
/// field, looking into the goal: the order tells which side of the line the field is on, so a
/// shooter behind the line has no shot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoalMouth {
    pub left: Vec2,
    pub right: Vec2,
}

impl GoalMouth {
    /// Their goal, at x = +length/2: facing it from the field, +y is on the left.
    pub fn their(field: &Field) -> Self {
        let x = field.half_length();
        let half = field.goal_width / 2.0;
        Self {
            left: Vec2::new(x, half),
            right: Vec2::new(x, -half),
        }
    }

    /// Our goal, at x = -length/2: facing it from the field, -y is on the left.
    pub fn ours(field: &Field) -> Self {
        let x = -field.half_length();
        let half = field.goal_width / 2.0;
        Self {
            left: Vec2::new(x, -half),
            right: Vec2::new(x, half),
        }
    }

    /// The centre of the mouth.
    pub fn middle(&self) -> Vec2 {
        0.5 * (self.left + self.right)
    }
}

/// A part of the mouth that no obstacle shadows, from `start` (the end nearer the left post)
/// to `end`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpenInterval {
    pub start: Vec2,
    pub end: Vec2,
    /// The angle the interval subtends at the shooter (rad).
    pub angle: f64,
    /// The point of the interval on the bisector of that angle, where to aim: kick errors are
    /// angular, so the bisector keeps the largest error margin to both edges (the middle of
    /// the segment would be nearer the edge that is nearer the shooter).
    pub middle: Vec2,
}

/// The best shot on a mouth: at the middle of its widest open interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shot {
    /// Where to aim: the angular middle of the widest open interval.
    pub target: Vec2,
    /// The angle of the widest open interval (rad): theta_g.
    pub open_angle: f64,
    /// The angles of every open interval, summed (rad).
    pub total_open_angle: f64,
    /// The angle between the posts, as seen from the shooter (rad).
    pub mouth_angle: f64,
}

/// Every open interval of `mouth` as seen from `from`, left to right, past obstacle discs of
/// `radius` (the robot radius plus the ball radius) centred at `obstacles`. Empty when the
/// mouth is covered or the shooter sees it edge-on or from behind.
pub fn open_intervals(from: Vec2, mouth: &GoalMouth, obstacles: &[Vec2], radius: f64) -> Vec<OpenInterval> {
    let mut intervals = Vec::new();
    if let Some(view) = View::new(from, mouth) {
        let shadows = Shadows::cast(&view, obstacles.iter().copied(), radius);
        shadows.for_each_gap(&view, |start, end| intervals.push(view.interval(start, end)));
    }
    intervals
}

/// The widest open interval (by angle) of `mouth` as seen from `from`; `None` when the mouth
/// is covered, or `from` is degenerate (on the goal line, behind it, not finite).
pub fn best_shot(from: Vec2, mouth: &GoalMouth, obstacles: &[Vec2], radius: f64) -> Option<Shot> {
    best_shot_among(from, mouth, obstacles.iter().copied(), radius)
}

/// [`best_shot`] over obstacles from any iterator (robots' positions chained from several
/// lists), without allocating.
pub fn best_shot_among<I>(from: Vec2, mouth: &GoalMouth, obstacles: I, radius: f64) -> Option<Shot>
where
    I: IntoIterator<Item = Vec2>,
{
    let view = View::new(from, mouth)?;
    let shadows = Shadows::cast(&view, obstacles, radius);
    let mut widest: Option<(f64, f64, f64)> = None;
    let mut total_open_angle = 0.0;
    shadows.for_each_gap(&view, |start, end| {
        let angle = view.angle_between(start, end);
        total_open_angle += angle;
        if widest.is_none_or(|(_, _, best)| angle > best) {
            widest = Some((start, end, angle));
        }
    });
    let (start, end, open_angle) = widest?;
    Some(Shot {
        target: view.interval(start, end).middle,
        open_angle,
        total_open_angle,
        mouth_angle: view.angle_between(view.left_lateral, view.right_lateral),
    })
}

/// The mouth in the shooter's frame: `lateral` runs along the mouth from the left post to the
/// right one, `forward` from the shooter toward the goal line, at distance `depth`. A point p
/// has the coordinates ((p - from) . lateral, (p - from) . forward).
struct View {
    from: Vec2,
    lateral: Vec2,
    forward: Vec2,
    depth: f64,
    left_lateral: f64,
    right_lateral: f64,
    /// Unit normals (lateral, depth) of the rays to the left and right posts, pointing out of
    /// the wedge between them: every shot lies in that wedge.
    left_outward: (f64, f64),
    right_outward: (f64, f64),
}

impl View {
    fn new(from: Vec2, mouth: &GoalMouth) -> Option<Self> {
        let along = mouth.right - mouth.left;
        let width = along.norm();
        if !(width > 0.0 && width.is_finite() && from.x.is_finite() && from.y.is_finite()) {
            return None;
        }
        let lateral = along / width;
        // Facing the goal, `left` is on the left: the lateral axis (left to right) turned
        // counter-clockwise by 90 degrees points into the goal.
        let forward = Vec2::new(-lateral.y, lateral.x);
        let depth = (mouth.left - from).dot(&forward);
        if !(depth > MIN_DEPTH && depth.is_finite()) {
            return None;
        }
        let left_lateral = (mouth.left - from).dot(&lateral);
        let right_lateral = left_lateral + width;
        let (left_ray, right_ray) = (left_lateral.hypot(depth), right_lateral.hypot(depth));
        Some(Self {
            from,
            lateral,
            forward,
            depth,
            left_lateral,
            right_lateral,
            left_outward: (-depth / left_ray, left_lateral / left_ray),
            right_outward: (depth / right_ray, -right_lateral / right_ray),
        })
    }

    /// The angle at the shooter between the mouth points at lateral coordinates `start` and
    /// `end` (start <= end): atan2 of the cross and dot products of the two directions, one
    /// atan2 instead of two.
    fn angle_between(&self, start: f64, end: f64) -> f64 {
        let depth = self.depth;
        (depth * (end - start)).atan2(depth * depth + start * end)
    }

    fn point(&self, lateral: f64) -> Vec2 {
        self.from + self.lateral * lateral + self.forward * self.depth
    }

    fn interval(&self, start: f64, end: f64) -> OpenInterval {
        // The bisector is the sum of the unit directions to both ends; where it meets the line.
        let depth = self.depth;
        let (to_start, to_end) = (
            (start * start + depth * depth).sqrt(),
            (end * end + depth * depth).sqrt(),
        );
        let (lateral, forward) = (start / to_start + end / to_end, depth / to_start + depth / to_end);
        // Rounding must not move the aim point out of its interval.
        let middle = (depth * lateral / forward).max(start).min(end);
        OpenInterval {
            start: self.point(start),
            end: self.point(end),
            angle: self.angle_between(start, end),
            middle: self.point(middle),
        }
    }

    /// The shadow of the disc at `center` of `radius` on the goal line, as an interval of
    /// lateral coordinates (possibly infinite), or `None` when it casts none.
    ///
    /// A line point P is shadowed when the segment from the shooter to P meets the disc. That
    /// set is an interval (the disc is convex), the central projection of the part of the disc
    /// between the shooter's depth and the line, so its ends are among: the tangent points of
    /// the disc (when they lie in that strip), the disc's chord on the goal line (a robot on
    /// the line), and infinity on the disc's side when the disc reaches back to the shooter's
    /// depth (a robot beside the shooter, whose near points project ever farther out).
    fn shadow(&self, center: Vec2, radius: f64) -> Option<(f64, f64)> {
        let relative = center - self.from;
        let (lateral, depth) = (relative.dot(&self.lateral), relative.dot(&self.forward));
        let (radius_sq, distance_sq) = (radius * radius, relative.norm_squared());
        if !(distance_sq.is_finite() && lateral.is_finite() && depth.is_finite()) {
            return None;
        }
        // Wholly outside the wedge of shots (the common case, cheaply): no shadow.
        let outside = |(normal_lateral, normal_depth): (f64, f64)| lateral * normal_lateral + depth * normal_depth;
        if outside(self.left_outward) > radius || outside(self.right_outward) > radius {
            return None;
        }
        if distance_sq <= radius_sq {
            return Some((f64::NEG_INFINITY, f64::INFINITY));
        }
        if depth + radius <= 0.0 || depth - radius >= self.depth {
            return None;
        }
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut include = |value: f64| {
            lo = lo.min(value);
            hi = hi.max(value);
        };
        let beyond = self.depth - depth;
        if beyond.abs() <= radius {
            let half_chord = (radius_sq - beyond * beyond).max(0.0).sqrt();
            include(lateral - half_chord);
            include(lateral + half_chord);
        }
        if depth.abs() < radius {
            include(if lateral > 0.0 {
                f64::INFINITY
            } else {
                f64::NEG_INFINITY
            });
        }
        // Tangent points: the centre turned by +-alpha (sin alpha = r / d) and scaled to the
        // tangent length t = sqrt(d^2 - r^2), i.e. by t / d = cos alpha.
        let distance = distance_sq.sqrt();
        let (sin, cos) = (radius / distance, (distance_sq - radius_sq).sqrt() / distance);
        for sign in [1.0, -1.0] {
            let tangent_lateral = cos * (lateral * cos - sign * depth * sin);
            let tangent_depth = cos * (sign * lateral * sin + depth * cos);
            if tangent_depth > 0.0 && tangent_depth <= self.depth {
                include(self.depth * tangent_lateral / tangent_depth);
            }
        }
        (lo <= hi).then_some((lo, hi))
    }
}

/// The shadows on one mouth, clipped to it, in a fixed buffer.
struct Shadows {
    intervals: [(f64, f64); SHADOW_CAPACITY],
    len: usize,
}

impl Shadows {
    fn cast<I: IntoIterator<Item = Vec2>>(view: &View, obstacles: I, radius: f64) -> Self {
        // NaN and negative radii count as points (f64::max ignores a NaN operand).
        let radius = radius.max(0.0);
        let mut shadows = Shadows {
            intervals: [(0.0, 0.0); SHADOW_CAPACITY],
            len: 0,
        };
        for obstacle in obstacles {
            if let Some((lo, hi)) = view.shadow(obstacle, radius) {
                let (lo, hi) = (lo.max(view.left_lateral), hi.min(view.right_lateral));
                if lo < hi {
                    shadows.push(lo, hi);
                }
            }
        }
        shadows.merge();
        shadows
    }

    fn push(&mut self, lo: f64, hi: f64) {
        if self.len == SHADOW_CAPACITY {
            self.merge();
        }
        if self.len == SHADOW_CAPACITY {
            self.close_narrowest_gap();
        }
        self.intervals[self.len] = (lo, hi);
        self.len += 1;
    }

    /// Sorts the shadows and merges the overlapping ones, in place.
    fn merge(&mut self) {
        let intervals = &mut self.intervals[..self.len];
        intervals.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let mut merged = 0;
        for i in 0..intervals.len() {
            let (lo, hi) = intervals[i];
            if merged > 0 && lo <= intervals[merged - 1].1 {
                intervals[merged - 1].1 = intervals[merged - 1].1.max(hi);
            } else {
                intervals[merged] = (lo, hi);
                merged += 1;
            }
        }
        self.len = merged;
    }

    /// On sorted, disjoint shadows: joins the two neighbours with the smallest gap.
    fn close_narrowest_gap(&mut self) {
        let Some(narrowest) = (1..self.len).min_by(|&a, &b| {
            let gap = |i: usize| self.intervals[i].0 - self.intervals[i - 1].1;
            gap(a).total_cmp(&gap(b))
        }) else {
            return;
        };
        self.intervals[narrowest - 1].1 = self.intervals[narrowest].1;
        self.intervals.copy_within(narrowest + 1..self.len, narrowest);
        self.len -= 1;
    }

    /// Calls `gap(start, end)` for every open interval, left to right (after `merge`).
    fn for_each_gap<F: FnMut(f64, f64)>(&self, view: &View, mut gap: F) {
        let mut cursor = view.left_lateral;
        for &(lo, hi) in &self.intervals[..self.len] {
            if lo > cursor {
                gap(cursor, lo);
            }
            cursor = cursor.max(hi);
        }
        if cursor < view.right_lateral {
            gap(cursor, view.right_lateral);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use domain::geometry::angle_diff;
    use domain::rules::BALL_RADIUS;
    use domain::ROBOT;

    const RADIUS: f64 = ROBOT.radius + BALL_RADIUS;
    const EPS: f64 = 1e-9;

    /// A shooter, obstacles and a mouth (Division B: their goal at x = 4.5, posts at y = +-0.5).
    struct Scene {
        from: Vec2,
        obstacles: Vec<Vec2>,
        mouth: GoalMouth,
    }

    fn their(from: (f64, f64), obstacles: &[(f64, f64)]) -> Scene {
        Scene {
            from: Vec2::new(from.0, from.1),
            obstacles: obstacles.iter().map(|&(x, y)| Vec2::new(x, y)).collect(),
            mouth: GoalMouth::their(&Field::division_b()),
        }
    }

    /// The expected open intervals, left to right, each as the direction angles (rad,
    /// counter-clockwise from +x, at the shooter) of its two ends; and which one is widest.
    struct Expect {
        open: Vec<(f64, f64)>,
        widest: Option<usize>,
    }

    fn direction(from: Vec2, p: Vec2) -> f64 {
        (p.y - from.y).atan2(p.x - from.x)
    }

    fn on_goal_line(mouth: &GoalMouth, p: Vec2) -> bool {
        let along = mouth.right - mouth.left;
        let t = (p - mouth.left).dot(&along) / along.norm_squared();
        (domain::geometry::cross(along, p - mouth.left)).abs() < EPS && (-EPS..=1.0 + EPS).contains(&t)
    }

    fn check(scene: &Scene, expect: &Expect) {
        let intervals = open_intervals(scene.from, &scene.mouth, &scene.obstacles, RADIUS);
        assert_eq!(intervals.len(), expect.open.len(), "{intervals:?}");
        let mut total = 0.0;
        for (interval, &(start, end)) in intervals.iter().zip(&expect.open) {
            let (a, b) = (
                direction(scene.from, interval.start),
                direction(scene.from, interval.end),
            );
            assert!(
                angle_diff(a, start).abs() < EPS && angle_diff(b, end).abs() < EPS,
                "{interval:?} vs {start} {end}"
            );
            assert!((interval.angle - angle_diff(a, b).abs()).abs() < EPS, "{interval:?}");
            // The aim point is on the bisector.
            let middle = direction(scene.from, interval.middle);
            assert!(
                angle_diff(middle, a + 0.5 * angle_diff(b, a)).abs() < EPS,
                "{interval:?}"
            );
            for p in [interval.start, interval.end, interval.middle] {
                assert!(on_goal_line(&scene.mouth, p), "{p:?} not on the mouth");
            }
            total += interval.angle;
        }
        let shot = best_shot(scene.from, &scene.mouth, &scene.obstacles, RADIUS);
        match (shot, expect.widest) {
            (None, None) => {}
            (Some(shot), Some(widest)) => {
                let interval = &intervals[widest];
                assert!((shot.target - interval.middle).norm() < EPS, "{shot:?}");
                assert!((shot.open_angle - interval.angle).abs() < EPS);
                assert!((shot.total_open_angle - total).abs() < EPS);
                let posts = angle_diff(
                    direction(scene.from, scene.mouth.left),
                    direction(scene.from, scene.mouth.right),
                );
                let posts = posts.abs();
                assert!((shot.mouth_angle - posts).abs() < EPS, "{shot:?} {posts}");
            }
            (shot, widest) => panic!("best shot {shot:?}, expected interval {widest:?}"),
        }
    }

    /// The half-angle of the posts from (2.5, y = 0): atan(0.5 / 2).
    fn post() -> f64 {
        0.25f64.atan()
    }

    /// The tangent half-angle of a disc at distance `d`.
    fn tangent(d: f64) -> f64 {
        (RADIUS / d).asin()
    }

    #[test]
    fn no_obstacles_leave_the_whole_mouth_open() {
        check(
            &their((2.5, 0.0), &[]),
            &Expect {
                open: vec![(post(), -post())],
                widest: Some(0),
            },
        );
        let shot = best_shot(
            Vec2::new(2.5, 0.0),
            &GoalMouth::their(&Field::division_b()),
            &[],
            RADIUS,
        )
        .unwrap();
        assert!((shot.mouth_angle - 2.0 * post()).abs() < EPS);
        assert!((shot.target - Vec2::new(4.5, 0.0)).norm() < EPS);
        // Off-axis, the posts subtend the difference of their directions.
        let (left, right) = ((0.5f64 - 1.0).atan2(2.0), (-0.5f64 - 1.0).atan2(2.0));
        check(
            &their((2.5, 1.0), &[]),
            &Expect {
                open: vec![(left, right)],
                widest: Some(0),
            },
        );
    }

    #[test]
    fn an_obstacle_in_the_middle_leaves_two_symmetric_intervals() {
        let alpha = tangent(1.0);
        check(
            &their((2.5, 0.0), &[(3.5, 0.0)]),
            &Expect {
                open: vec![(post(), alpha), (-alpha, -post())],
                widest: Some(0),
            },
        );
        let intervals = open_intervals(
            Vec2::new(2.5, 0.0),
            &GoalMouth::their(&Field::division_b()),
            &[Vec2::new(3.5, 0.0)],
            RADIUS,
        );
        assert!((intervals[0].angle - (post() - alpha)).abs() < EPS);
        assert!((intervals[0].angle - intervals[1].angle).abs() < EPS);
        // The inner ends lie where the tangents meet the goal line: y = +-2 tan(alpha).
        assert!((intervals[0].end.y - 2.0 * alpha.tan()).abs() < EPS);
    }

    #[test]
    fn an_obstacle_next_to_the_shooter_covers_the_goal() {
        let closed = Expect {
            open: vec![],
            widest: None,
        };
        // Its tangent cone (asin(0.1115 / 0.2) = 34 degrees) is wider than the mouth.
        check(&their((2.5, 0.0), &[(2.7, 0.0)]), &closed);
        // A disc containing the shooter shadows everything.
        check(&their((2.5, 0.0), &[(2.55, 0.05)]), &closed);
    }

    #[test]
    fn obstacles_behind_the_shooter_or_the_goal_line_cast_no_shadow() {
        let open = Expect {
            open: vec![(post(), -post())],
            widest: Some(0),
        };
        check(&their((2.5, 0.0), &[(2.0, 0.0), (2.3, 0.1)]), &open);
        check(&their((2.5, 0.0), &[(4.7, 0.0), (4.5 + RADIUS + 1e-6, 0.3)]), &open);
    }

    #[test]
    fn a_robot_straddling_the_goal_line_shadows_its_chord() {
        // Centre 5 cm behind the line: its tangent points are behind the line too, so the
        // shadow is the chord y = +-sqrt(r^2 - 0.05^2).
        let half_chord = (RADIUS * RADIUS - 0.05 * 0.05).sqrt();
        let edge = half_chord.atan2(2.0);
        check(
            &their((2.5, 0.0), &[(4.55, 0.0)]),
            &Expect {
                open: vec![(post(), edge), (-edge, -post())],
                widest: Some(0),
            },
        );
    }

    #[test]
    fn a_robot_beside_the_shooter_shadows_out_to_its_side() {
        // At (0.1, 0.12) from the shooter: its cone runs from 4.6 degrees past +90 degrees, so
        // the mouth is shadowed from there to the left post.
        let (x, y) = (0.1f64, 0.12f64);
        let lower = y.atan2(x) - tangent(x.hypot(y));
        check(
            &their((2.5, 0.0), &[(2.5 + x, y)]),
            &Expect {
                open: vec![(lower, -post())],
                widest: Some(0),
            },
        );
    }

    #[test]
    fn overlapping_shadows_merge() {
        let d = 1.0f64.hypot(0.05);
        let (center, alpha) = (0.05f64.atan2(1.0), tangent(d));
        check(
            &their((2.5, 0.0), &[(3.5, 0.05), (3.5, -0.05)]),
            &Expect {
                open: vec![(post(), center + alpha), (-(center + alpha), -post())],
                widest: Some(0),
            },
        );
        // The same shadow twice, and one inside another, change nothing.
        check(
            &their((2.5, 0.0), &[(3.5, 0.05), (3.5, -0.05), (3.5, 0.05), (3.5, 0.0)]),
            &Expect {
                open: vec![(post(), center + alpha), (-(center + alpha), -post())],
                widest: Some(0),
            },
        );
    }

    #[test]
    fn the_widest_interval_is_chosen() {
        let (center, alpha) = (0.1f64.atan2(1.0), tangent(1.0f64.hypot(0.1)));
        check(
            &their((2.5, 0.0), &[(3.5, 0.1)]),
            &Expect {
                open: vec![(post(), center + alpha), (center - alpha, -post())],
                widest: Some(1),
            },
        );
        // Three intervals: the middle one is widest.
        let (outer, inner) = (0.2f64.atan2(1.5), tangent(1.5f64.hypot(0.2)));
        check(
            &their((2.5, 0.0), &[(4.0, 0.2), (4.0, -0.2)]),
            &Expect {
                open: vec![
                    (post(), outer + inner),
                    (outer - inner, -(outer - inner)),
                    (-(outer + inner), -post()),
                ],
                widest: Some(1),
            },
        );
    }

    #[test]
    fn our_goal_is_seen_from_our_side() {
        let field = Field::division_b();
        let scene = Scene {
            from: Vec2::new(-2.5, 0.0),
            obstacles: vec![],
            mouth: GoalMouth::ours(&field),
        };
        // Facing -x, the left post (y = -0.5) is at direction pi + atan(0.25) wrapped.
        let left = (-0.5f64).atan2(-2.0);
        let right = 0.5f64.atan2(-2.0);
        check(
            &scene,
            &Expect {
                open: vec![(left, right)],
                widest: Some(0),
            },
        );
        let intervals = open_intervals(scene.from, &scene.mouth, &[], RADIUS);
        assert!((intervals[0].start - scene.mouth.left).norm() < EPS);
        assert!((intervals[0].angle - 2.0 * post()).abs() < EPS);
    }

    #[test]
    fn degenerate_shooters_have_no_shot() {
        let mouth = GoalMouth::their(&Field::division_b());
        for from in [
            Vec2::new(4.5, 2.0),
            Vec2::new(4.5, 0.0),
            Vec2::new(5.0, 0.0),
            Vec2::new(f64::NAN, 0.0),
            Vec2::new(f64::INFINITY, 0.0),
        ] {
            assert_eq!(best_shot(from, &mouth, &[], RADIUS), None, "{from:?}");
            assert!(open_intervals(from, &mouth, &[], RADIUS).is_empty());
        }
        let point = GoalMouth {
            left: Vec2::new(4.5, 0.0),
            right: Vec2::new(4.5, 0.0),
        };
        assert_eq!(best_shot(Vec2::zeros(), &point, &[], RADIUS), None);
        // Non-finite obstacles and radii do not panic; a NaN obstacle casts no shadow.
        let from = Vec2::new(2.5, 0.0);
        let odd = [Vec2::new(f64::NAN, 0.0), Vec2::new(f64::INFINITY, f64::NEG_INFINITY)];
        assert!((best_shot(from, &mouth, &odd, RADIUS).unwrap().open_angle - 2.0 * post()).abs() < EPS);
        for radius in [f64::NAN, -1.0, 0.0, f64::INFINITY, 1e300] {
            let _ = best_shot(from, &mouth, &[Vec2::new(3.5, 0.0)], radius);
        }
    }

    #[test]
    fn more_obstacles_than_the_buffer_never_open_a_false_gap() {
        let mouth = GoalMouth::their(&Field::division_b());
        let from = Vec2::new(-4.0, 0.0);
        // 60 tiny, disjoint shadows along the mouth; the buffer holds 32, so some gaps close.
        let obstacles: Vec<Vec2> = (0..60)
            .map(|i| Vec2::new(4.4, -0.49 + i as f64 * 0.98 / 59.0))
            .collect();
        let many = open_intervals(from, &mouth, &obstacles, 0.002);
        assert!(!many.is_empty() && many.len() <= 61);
        // Every open interval really is open: no obstacle's disc is nearer its middle's ray.
        for interval in &many {
            for obstacle in &obstacles {
                let distance = domain::geometry::distance_to_segment(*obstacle, from, interval.middle);
                assert!(distance >= 0.002 - 1e-12, "{interval:?} {obstacle:?}");
            }
        }
    }

    #[test]
    fn random_scenes_agree_with_ray_casting() {
        let mouth = GoalMouth::their(&Field::division_b());
        let mut rng = domain::random::SplitMix64::new(31);
        for _ in 0..300 {
            let from = Vec2::new(rng.uniform(-1.0, 4.4), rng.uniform(-2.5, 2.5));
            let obstacles: Vec<Vec2> = (0..rng.below(6))
                .map(|_| Vec2::new(rng.uniform(from.x - 0.5, 4.8), rng.uniform(-1.5, 1.5)))
                .collect();
            let intervals = open_intervals(from, &mouth, &obstacles, RADIUS);
            // A fine grid of mouth points: open exactly where no segment to it meets a disc.
            for i in 0..=400 {
                let p = mouth.left + (mouth.right - mouth.left) * (i as f64 / 400.0);
                let blocked = obstacles
                    .iter()
                    .map(|o| domain::geometry::distance_to_segment(*o, from, p) - RADIUS)
                    .fold(f64::INFINITY, f64::min);
                let y_in = |iv: &OpenInterval| p.y <= iv.start.y + 1e-9 && p.y >= iv.end.y - 1e-9;
                let inside = intervals.iter().any(y_in);
                if blocked.abs() > 1e-6 {
                    assert_eq!(inside, blocked > 0.0, "{from:?} {obstacles:?} {p:?}");
                }
            }
        }
    }
}
