//! Convergence (SPEC §2.3).
