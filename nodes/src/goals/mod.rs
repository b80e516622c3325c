//! The built-in goal rules, one file each.

mod and;
mod or;
mod then;
mod while_;

pub use and::And;
pub use or::Or;
pub use then::Then;
pub use while_::While;
