//! The simulated field in absolute vision coordinates (m): the playing area, the run-off up to
//! the boundary walls, the goals as solid walls, and the defense areas.

use domain::Vec2;
use stack_config::Division;

/// Dimensions of one division's field (rules, between line centres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldGeometry {
    pub length: f64,
    pub width: f64,
    /// Run-off beyond the touch lines, up to the boundary wall.
    pub boundary_width: f64,
    /// Run-off beyond the goal lines, up to the boundary wall.
    pub boundary_width_goal_line: f64,
    pub goal_width: f64,
    pub goal_depth: f64,
    pub goal_height: f64,
    /// Thickness of the goal walls.
    pub goal_wall_thickness: f64,
    pub defense_depth: f64,
    pub defense_width: f64,
    pub center_circle_radius: f64,
    pub line_thickness: f64,
    pub goal_center_to_penalty_mark: f64,
}

/// A solid wall segment (a goal post, side or back wall).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallSegment {
    pub a: Vec2,
    pub b: Vec2,
}

impl FieldGeometry {
    pub fn for_division(division: Division) -> FieldGeometry {
        match division {
            Division::A => FieldGeometry {
                length: 12.0,
                width: 9.0,
                boundary_width: 0.3,
                boundary_width_goal_line: 0.6,
                goal_width: 1.8,
                defense_depth: 1.8,
                defense_width: 3.6,
                goal_center_to_penalty_mark: 8.0,
                ..Self::common()
            },
            Division::B => FieldGeometry {
                length: 9.0,
                width: 6.0,
                boundary_width: 0.3,
                boundary_width_goal_line: 0.3,
                goal_width: 1.0,
                defense_depth: 1.0,
                defense_width: 2.0,
                goal_center_to_penalty_mark: 6.0,
                ..Self::common()
            },
        }
    }

    fn common() -> FieldGeometry {
        FieldGeometry {
            length: 0.0,
            width: 0.0,
            boundary_width: 0.0,
            boundary_width_goal_line: 0.0,
            goal_width: 0.0,
            goal_depth: 0.18,
            goal_height: 0.16,
            goal_wall_thickness: 0.02,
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

    /// The boundary walls stand at |x| = wall_x and |y| = wall_y.
    pub fn wall_x(&self) -> f64 {
        self.half_length() + self.boundary_width_goal_line
    }

    pub fn wall_y(&self) -> f64 {
        self.half_width() + self.boundary_width
    }

    /// Centre of the goal on the side of `sign` (+1: positive x).
    pub fn goal_center(&self, sign: f64) -> Vec2 {
        Vec2::new(sign * self.half_length(), 0.0)
    }

    /// The goal walls of both goals: for each goal two side walls (whose field ends are the
    /// posts) and the back wall.
    pub fn goal_walls(&self) -> [WallSegment; 6] {
        let wall = |sign: f64| {
            let front = sign * self.half_length();
            let back = sign * (self.half_length() + self.goal_depth);
            let half = self.goal_width / 2.0;
            [
                WallSegment {
                    a: Vec2::new(front, half),
                    b: Vec2::new(back, half),
                },
                WallSegment {
                    a: Vec2::new(front, -half),
                    b: Vec2::new(back, -half),
                },
                WallSegment {
                    a: Vec2::new(back, -half),
                    b: Vec2::new(back, half),
                },
            ]
        };
        let [a, b, c] = wall(1.0);
        let [d, e, f] = wall(-1.0);
        [a, b, c, d, e, f]
    }

    /// Inside the defense area on the side of `sign`, grown by `margin`.
    pub fn in_defense_area(&self, p: Vec2, sign: f64, margin: f64) -> bool {
        let x = p.x * sign;
        x >= self.half_length() - self.defense_depth - margin
            && x <= self.half_length() + margin
            && p.y.abs() <= self.defense_width / 2.0 + margin
    }

    /// Inside the playing area (lines included), grown by `margin`.
    pub fn in_playing_area(&self, p: Vec2, margin: f64) -> bool {
        p.x.abs() <= self.half_length() + margin && p.y.abs() <= self.half_width() + margin
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn division_sizes_follow_the_rules() {
        let a = FieldGeometry::for_division(Division::A);
        assert_eq!((a.length, a.width, a.goal_width), (12.0, 9.0, 1.8));
        assert_eq!(a.wall_x(), 6.6);
        let b = FieldGeometry::for_division(Division::B);
        assert_eq!((b.length, b.width, b.goal_width, b.defense_width), (9.0, 6.0, 1.0, 2.0));
        assert_eq!((b.wall_x(), b.wall_y()), (4.8, 3.3));
    }

    #[test]
    fn defense_areas_are_at_both_ends() {
        let b = FieldGeometry::for_division(Division::B);
        assert!(b.in_defense_area(Vec2::new(4.0, 0.5), 1.0, 0.0));
        assert!(!b.in_defense_area(Vec2::new(4.0, 0.5), -1.0, 0.0));
        assert!(b.in_defense_area(Vec2::new(-3.6, -0.9), -1.0, 0.0));
        assert!(!b.in_defense_area(Vec2::new(-3.4, 0.0), -1.0, 0.0));
    }

    #[test]
    fn goal_walls_surround_the_goal_mouth() {
        let b = FieldGeometry::for_division(Division::B);
        let walls = b.goal_walls();
        let back = walls[2];
        assert_eq!(back.a.x, 4.5 + 0.18);
        assert_eq!((back.a.y, back.b.y), (-0.5, 0.5));
        assert!(walls[3..].iter().all(|w| w.a.x < 0.0 && w.b.x < 0.0));
    }
}
