//! The independent checker of a run's trace against its tree (being built).
