//! Agent capability profiles (being built).
