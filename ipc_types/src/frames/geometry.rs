use super::{finite, FrameHeader};
use domain::ball::BallModel;
use domain::Field;
use iceoryx2::prelude::ZeroCopySend;

/// [`Field`], field for field.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct FieldFrame {
    pub length: f64,
    pub width: f64,
    pub goal_width: f64,
    pub goal_depth: f64,
    pub goal_height: f64,
    pub boundary_width: f64,
    pub boundary_width_goal_line: f64,
    pub defense_depth: f64,
    pub defense_width: f64,
    pub center_circle_radius: f64,
    pub line_thickness: f64,
    pub goal_center_to_penalty_mark: f64,
}

pin_layout!(FieldFrame, size 96, {
    length: 0,
    width: 8,
    goal_width: 16,
    goal_depth: 24,
    goal_height: 32,
    boundary_width: 40,
    boundary_width_goal_line: 48,
    defense_depth: 56,
    defense_width: 64,
    center_circle_radius: 72,
    line_thickness: 80,
    goal_center_to_penalty_mark: 88,
});

/// Field geometry and ball model (vision -> all), metres. v2: the goal height, the run-off
/// behind the goal lines, the line thickness and the penalty mark.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
#[type_name("ssl.GeometryFrame.v2")]
pub struct GeometryFrame {
    pub header: FrameHeader,
    pub field: FieldFrame,
    /// 1 when the vision system sent `straight_two_phase`.
    pub has_ball_model: u32,
    pub _reserved: u32,
    pub acc_slide: f64,
    pub acc_roll: f64,
    pub k_switch: f64,
}

pin_layout!(GeometryFrame, size 152, {
    header: 0,
    field: 24,
    has_ball_model: 120,
    _reserved: 124,
    acc_slide: 128,
    acc_roll: 136,
    k_switch: 144,
});

impl From<&Field> for FieldFrame {
    fn from(f: &Field) -> FieldFrame {
        FieldFrame {
            length: f.length,
            width: f.width,
            goal_width: f.goal_width,
            goal_depth: f.goal_depth,
            goal_height: f.goal_height,
            boundary_width: f.boundary_width,
            boundary_width_goal_line: f.boundary_width_goal_line,
            defense_depth: f.defense_depth,
            defense_width: f.defense_width,
            center_circle_radius: f.center_circle_radius,
            line_thickness: f.line_thickness,
            goal_center_to_penalty_mark: f.goal_center_to_penalty_mark,
        }
    }
}

impl From<&FieldFrame> for Field {
    /// A frame with a non-positive size (none received yet) reads as the Division B field.
    fn from(f: &FieldFrame) -> Field {
        if !(f.length.is_finite() && f.length > 0.0 && f.width.is_finite() && f.width > 0.0) {
            return Field::default();
        }
        Field {
            length: f.length,
            width: f.width,
            goal_width: finite(f.goal_width),
            goal_depth: finite(f.goal_depth),
            goal_height: finite(f.goal_height),
            boundary_width: finite(f.boundary_width),
            boundary_width_goal_line: finite(f.boundary_width_goal_line),
            defense_depth: finite(f.defense_depth),
            defense_width: finite(f.defense_width),
            center_circle_radius: finite(f.center_circle_radius),
            line_thickness: finite(f.line_thickness),
            goal_center_to_penalty_mark: finite(f.goal_center_to_penalty_mark),
        }
    }
}

impl GeometryFrame {
    pub fn new(header: FrameHeader, field: &Field, model: Option<&BallModel>) -> GeometryFrame {
        let mut frame = GeometryFrame {
            header,
            field: field.into(),
            ..Default::default()
        };
        if let Some(m) = model {
            frame.has_ball_model = 1;
            frame.acc_slide = m.acc_slide;
            frame.acc_roll = m.acc_roll;
            frame.k_switch = m.k_switch;
        }
        frame
    }

    pub fn field(&self) -> Field {
        (&self.field).into()
    }

    /// The vision system's ball model, when it sent a plausible one.
    pub fn ball_model(&self) -> Option<BallModel> {
        let model = BallModel {
            acc_slide: self.acc_slide,
            acc_roll: self.acc_roll,
            k_switch: self.k_switch,
        };
        (self.has_ball_model != 0 && plausible(&model)).then_some(model)
    }
}

/// Decelerations negative and finite (`-inf < 0.0` holds, and an infinite deceleration makes
/// the model NaN), the switch ratio within (0, 1).
pub(crate) fn plausible(model: &BallModel) -> bool {
    model.acc_slide.is_finite()
        && model.acc_roll.is_finite()
        && model.acc_slide < 0.0
        && model.acc_roll < 0.0
        && model.k_switch > 0.0
        && model.k_switch < 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_divisions_fields_survive_the_frame() {
        for field in [Field::division_a(), Field::division_b()] {
            let frame = GeometryFrame::new(FrameHeader::default(), &field, None);
            assert_eq!(frame.field(), field);
        }
    }
}
