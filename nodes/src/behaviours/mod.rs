//! The built-in behaviours, one file each.

mod hold;
mod pick_and_place;

pub use hold::Hold;
pub use pick_and_place::{fitness, PickAndPlace, Weights, HOVER};
