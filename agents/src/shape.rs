//! Object shapes in the tabletop world, in metres, as parry3d shapes.

use parry3d::shape::{Ball, Cuboid, Cylinder, SharedShape};
use serde::{Deserialize, Serialize};

/// The shape of an object, standing upright on the table (its axis along +z).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObjectShape {
    /// A box with these full sizes along x, y and z.
    Box {
        /// Full size along x, y, z in metres.
        size: [f32; 3],
    },
    /// An upright cylinder.
    Cylinder {
        /// Radius in metres.
        radius: f32,
        /// Full height in metres.
        height: f32,
    },
    /// A ball.
    Ball {
        /// Radius in metres.
        radius: f32,
    },
}

impl ObjectShape {
    /// The height of the shape's top above the table when it stands on it.
    pub fn height(&self) -> f32 {
        match *self {
            ObjectShape::Box { size } => size[2],
            ObjectShape::Cylinder { height, .. } => height,
            ObjectShape::Ball { radius } => 2.0 * radius,
        }
    }

    /// The parry3d shape, centred on its own origin (parry cylinders have their axis along y;
    /// callers rotate them upright with [`ObjectShape::upright`]).
    pub fn to_parry(&self) -> SharedShape {
        match *self {
            ObjectShape::Box { size } => SharedShape::new(Cuboid::new(nalgebra::Vector3::new(
                size[0] / 2.0,
                size[1] / 2.0,
                size[2] / 2.0,
            ))),
            ObjectShape::Cylinder { radius, height } => {
                SharedShape::new(Cylinder::new(height / 2.0, radius))
            }
            ObjectShape::Ball { radius } => SharedShape::new(Ball::new(radius)),
        }
    }

    /// The rotation that stands the parry3d shape upright on the table (+z up).
    pub fn upright(&self) -> nalgebra::UnitQuaternion<f32> {
        match self {
            ObjectShape::Cylinder { .. } => nalgebra::UnitQuaternion::from_axis_angle(
                &nalgebra::Vector3::x_axis(),
                std::f32::consts::FRAC_PI_2,
            ),
            _ => nalgebra::UnitQuaternion::identity(),
        }
    }
}
