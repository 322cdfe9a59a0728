//! Robot models: standard-DH links ([`dh`]), the immutable [`Model`] ([`model`]), the
//! preallocated workspace [`Data`] ([`data`]), presets ([`presets`]) and TOML model files
//! ([`toml`]).

pub mod data;
pub mod dh;
pub mod model;
pub mod presets;
pub mod toml;

pub use data::Data;
pub use dh::LinkParams;
pub use model::{Friction, Model, MAX_DOF};
pub use toml::ModelFile;
