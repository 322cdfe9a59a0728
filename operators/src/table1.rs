//! Table 1 of the paper as a procedure (SPEC §2.4). Work in progress.
