//! Moments (SPEC §2.3).
