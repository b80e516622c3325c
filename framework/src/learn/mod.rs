//! Learning task trees from demonstrations (being built).
