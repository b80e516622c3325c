//! Grasp scoring from geometry (being built).
