//! # bks-observer-tuning
//!
//! The one-knob α-β-γ observer (SPEC §3).
