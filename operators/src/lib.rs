//! # bks-operators
//!
//! Bernstein-family positive linear operators (SPEC §2) as a basis × functional product.
