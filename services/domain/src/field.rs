//! Field dimensions, team-relative: our goal is at -x, theirs at +x.

use crate::Vec2;

/// Thickness of the goal walls (m).
pub const GOAL_WALL_THICKNESS: f64 = 0.02;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    /// Playing area between the goal lines (m).
    pub length: f64,
    /// Playing area between the touch lines (m).
    pub width: f64,
    pub goal_width: f64,
    pub goal_depth: f64,
    pub goal_height: f64,
    /// Run-off beyond the touch lines, up to the boundary wall (m).
    pub boundary_width: f64,
    /// Run-off beyond the goal lines, up to the boundary wall (m).
    pub boundary_width_goal_line: f64,
    /// Defense area: depth from the goal line, width along it (m).
    pub defense_depth: f64,
    pub defense_width: f64,
    pub center_circle_radius: f64,
    pub line_thickness: f64,
    /// From a goal's centre to the penalty mark in front of it (m).
    pub goal_center_to_penalty_mark: f64,
}

impl Default for Field {
    fn default() -> Self {
        Field::division_b()
    }
}

impl Field {
    pub fn division_a() -> Field {
        Field {
            length: 12.0,
            width: 9.0,
            goal_width: 1.8,
            boundary_width_goal_line: 0.6,
            defense_depth: 1.8,
            defense_width: 3.6,
            goal_center_to_penalty_mark: 8.0,
            ..Field::common()
        }
    }

    pub fn division_b() -> Field {
        Field {
            length: 9.0,
            width: 6.0,
            goal_width: 1.0,
            boundary_width_goal_line: 0.3,
            defense_depth: 1.0,
            defense_width: 2.0,
            goal_center_to_penalty_mark: 6.0,
            ..Field::common()
        }
    }

    /// What both divisions share.
    fn common() -> Field {
        Field {
            length: 0.0,
            width: 0.0,
            goal_width: 0.0,
            goal_depth: 0.18,
            goal_height: 0.16,
            boundary_width: 0.3,
            boundary_width_goal_line: 0.0,
            defense_depth: 0.0,
            defense_width: 0.0,
            center_circle_radius: 0.5,
            line_thickness: 0.01,
            goal_center_to_penalty_mark: 0.0,
        }
    }

    pub fn half_length(&self) -> f64 {
        self.length / 2.0
    }

    pub fn half_width(&self) -> f64 {
        self.width / 2.0
    }

    /// The boundary walls stand at |x| = `wall_x()` ...
    pub fn wall_x(&self) -> f64 {
        self.half_length() + self.boundary_width_goal_line
    }

    /// ... and |y| = `wall_y()`.
    pub fn wall_y(&self) -> f64 {
        self.half_width() + self.boundary_width
    }

    /// The walls of the goal on the side of `sign` (-1: ours, +1: theirs) as segments along
    /// their middles, `GOAL_WALL_THICKNESS` thick: the two side walls (whose field ends are
    /// the posts) and the back wall.
    pub fn goal_walls(&self, sign: f64) -> [(Vec2, Vec2); 3] {
        let front = sign * self.half_length();
        let back = sign * (self.half_length() + self.goal_depth);
        let half = self.goal_width / 2.0;
        [
            (Vec2::new(front, half), Vec2::new(back, half)),
            (Vec2::new(front, -half), Vec2::new(back, -half)),
            (Vec2::new(back, -half), Vec2::new(back, half)),
        ]
    }

    pub fn our_goal(&self) -> Vec2 {
        Vec2::new(-self.length / 2.0, 0.0)
    }

    pub fn their_goal(&self) -> Vec2 {
        Vec2::new(self.length / 2.0, 0.0)
    }

    /// Inside the playing area, shrunk by `margin` (negative: grown).
    pub fn contains(&self, p: Vec2, margin: f64) -> bool {
        p.x.abs() <= self.length / 2.0 - margin && p.y.abs() <= self.width / 2.0 - margin
    }

    /// Inside our defense area grown by `margin`.
    pub fn in_our_defense_area(&self, p: Vec2, margin: f64) -> bool {
        p.x <= -self.length / 2.0 + self.defense_depth + margin && p.y.abs() <= self.defense_width / 2.0 + margin
    }

    /// Inside their defense area grown by `margin`.
    pub fn in_their_defense_area(&self, p: Vec2, margin: f64) -> bool {
        self.in_our_defense_area(Vec2::new(-p.x, p.y), margin)
    }

    /// Clamps a point into the playing area shrunk by `margin`.
    pub fn clamp(&self, p: Vec2, margin: f64) -> Vec2 {
        let hx = (self.length / 2.0 - margin).max(0.0);
        let hy = (self.width / 2.0 - margin).max(0.0);
        Vec2::new(p.x.clamp(-hx, hx), p.y.clamp(-hy, hy))
    }

    /// Moves a point out of both defense areas grown by `margin`, to the nearest edge.
    pub fn outside_defense_areas(&self, p: Vec2, margin: f64) -> Vec2 {
        let mut q = p;
        let edge_x = self.length / 2.0 - self.defense_depth - margin;
        let edge_y = self.defense_width / 2.0 + margin;
        if q.x.abs() > edge_x && q.y.abs() < edge_y {
            let to_front = q.x.abs() - edge_x;
            let to_side = edge_y - q.y.abs();
            if to_front <= to_side {
                q.x = edge_x * q.x.signum();
            } else {
                q.y = edge_y * if q.y >= 0.0 { 1.0 } else { -1.0 };
            }
        }
        q
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defense_areas_are_mirrored_and_points_are_pushed_out() {
        let f = Field::division_b();
        assert!(f.in_our_defense_area(Vec2::new(-4.2, 0.3), 0.0));
        assert!(!f.in_our_defense_area(Vec2::new(4.2, 0.3), 0.0));
        assert!(f.in_their_defense_area(Vec2::new(4.2, 0.3), 0.0));
        let out = f.outside_defense_areas(Vec2::new(-4.0, 0.1), 0.1);
        assert!(!f.in_our_defense_area(out, 0.05), "{out:?}");
        assert_eq!(f.outside_defense_areas(Vec2::new(0.0, 0.0), 0.1), Vec2::new(0.0, 0.0));
    }

    #[test]
    fn division_sizes_follow_the_rules() {
        let a = Field::division_a();
        assert_eq!(
            (a.length, a.width, a.goal_width, a.defense_width),
            (12.0, 9.0, 1.8, 3.6)
        );
        assert_eq!((a.wall_x(), a.wall_y()), (6.6, 4.8));
        let b = Field::division_b();
        assert_eq!((b.length, b.width, b.goal_width, b.defense_width), (9.0, 6.0, 1.0, 2.0));
        assert_eq!((b.wall_x(), b.wall_y()), (4.8, 3.3));
        for f in [a, b] {
            assert_eq!((f.goal_depth, f.goal_height, f.center_circle_radius), (0.18, 0.16, 0.5));
        }
    }
}
