//! The simulated field in absolute vision coordinates (m): `domain::Field`'s dimensions, and
//! what only the physics needs besides them: the goals as solid walls of some thickness, and
//! the defense areas on either side.

use domain::{Field, Vec2};
use stack_config::Division;

pub use domain::field::GOAL_WALL_THICKNESS;

/// The field of a division, as the rules give it.
pub fn for_division(division: Division) -> Field {
    match division {
        Division::A => Field::division_a(),
        Division::B => Field::division_b(),
    }
}

/// A solid wall segment (a goal post, side or back wall).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallSegment {
    pub a: Vec2,
    pub b: Vec2,
}

/// The goal walls of both goals: for each goal two side walls (whose field ends are the posts)
/// and the back wall.
pub fn goal_walls(field: &Field) -> [WallSegment; 6] {
    let [a, b, c] = field.goal_walls(1.0);
    let [d, e, f] = field.goal_walls(-1.0);
    [a, b, c, d, e, f].map(|(a, b)| WallSegment { a, b })
}

/// Inside the defense area on the side of `sign` (+1: positive x), grown by `margin`; it ends
/// at the goal line (plus `margin`).
pub fn in_defense_area(field: &Field, p: Vec2, sign: f64, margin: f64) -> bool {
    let x = p.x * sign;
    x >= field.half_length() - field.defense_depth - margin
        && x <= field.half_length() + margin
        && p.y.abs() <= field.defense_width / 2.0 + margin
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_division_has_its_field() {
        assert_eq!(for_division(Division::A), Field::division_a());
        assert_eq!(for_division(Division::B), Field::division_b());
    }

    #[test]
    fn defense_areas_are_at_both_ends() {
        let b = Field::division_b();
        assert!(in_defense_area(&b, Vec2::new(4.0, 0.5), 1.0, 0.0));
        assert!(!in_defense_area(&b, Vec2::new(4.0, 0.5), -1.0, 0.0));
        assert!(in_defense_area(&b, Vec2::new(-3.6, -0.9), -1.0, 0.0));
        assert!(!in_defense_area(&b, Vec2::new(-3.4, 0.0), -1.0, 0.0));
        assert!(
            !in_defense_area(&b, Vec2::new(4.6, 0.0), 1.0, 0.0),
            "behind the goal line"
        );
    }

    #[test]
    fn goal_walls_surround_the_goal_mouth() {
        let walls = goal_walls(&Field::division_b());
        let back = walls[2];
        assert_eq!(back.a.x, 4.5 + 0.18);
        assert_eq!((back.a.y, back.b.y), (-0.5, 0.5));
        assert!(walls[3..].iter().all(|w| w.a.x < 0.0 && w.b.x < 0.0));
    }
}
