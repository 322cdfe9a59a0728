//! # bks-validation
//!
//! The closed-loop validation suite of the bks toolkit (SPEC §5) and the `bks` command-line
//! tool (DESIGN §3). Each `bks` subcommand lives in its own module under [`cli`]; the binary in
//! `src/main.rs` only parses the command line and maps every error to exit status 2 with one line
//! on stderr.

pub mod cli;
