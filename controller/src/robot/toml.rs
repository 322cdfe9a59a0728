//! Robot model files in TOML (issue 4: "model files in TOML so users bring their own").
//!
//! ```toml
//! name = "my_arm"
//! gravity = [0.0, 0.0, -9.81]          # base frame, m/s² (default)
//! friction = { viscous = true, coulomb = true }   # default: both on
//!
//! [[link]]                              # one table per joint, base to tip
//! d = 0.0
//! a = 1.0
//! alpha = 0.0
//! mass = 1.0
//! com = [-0.5, 0.0, 0.0]                # optional fields: see LinkParams
//! ```

use super::dh::LinkParams;
use super::model::{Friction, Model};
use crate::Error;
use serde::{Deserialize, Serialize};

/// The serde form of a model file (plain data; [`Model::new`] validates it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// Model name.
    pub name: String,
    /// Gravity in the base frame, m/s².
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    /// Friction switch.
    #[serde(default = "default_friction")]
    pub friction: Friction,
    /// Links, base to tip.
    pub link: Vec<LinkParams>,
}

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

fn default_friction() -> Friction {
    Friction::ON
}

impl Model {
    /// Parses and validates a TOML model file (format in [`crate::robot::toml`]).
    ///
    /// # Errors
    /// [`Error::Parse`] for malformed TOML or unknown keys; the errors of [`Model::new`].
    pub fn from_toml_str(text: &str) -> Result<Model, Error> {
        let f: ModelFile = ::toml::from_str(text).map_err(|e| Error::Parse {
            what: "model file",
            message: e.message().to_string(),
        })?;
        Model::new(&f.name, &f.link, f.gravity, f.friction)
    }

    /// This model as a [`ModelFile`] (round-trips through [`Model::from_toml_str`]).
    pub fn to_model_file(&self) -> ModelFile {
        ModelFile {
            name: self.name().to_string(),
            gravity: self.gravity(),
            friction: self.friction(),
            link: self.links().to_vec(),
        }
    }
}

impl Model {
    /// This model as TOML text in the format of [`crate::robot::toml`].
    ///
    /// # Errors
    /// [`Error::Parse`] if serialisation fails (it does not for a validated model).
    pub fn to_toml_string(&self) -> Result<String, Error> {
        ::toml::to_string(&self.to_model_file()).map_err(|e| Error::Parse {
            what: "model file (serialise)",
            message: e.to_string(),
        })
    }
}
