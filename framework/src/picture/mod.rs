//! Pictures of runs: timing diagrams and heat maps as SVG (being built).
