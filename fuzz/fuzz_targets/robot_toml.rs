//! Robot model TOML files as `bks dynamics --robot FILE` loads them (parse located by span,
//! `Model::new` errors located at their `[[link]]`), then one inverse-dynamics call at rest.
//! Invariants: no panic; every error names the file and is one line.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = std::path::Path::new("fuzz.toml");
    match bks_validation::cli::dynamics::robot_from_text(text, path) {
        Ok(model) => {
            let n = model.dof();
            let mut d = bks_controller::Data::new(&model);
            let z = vec![0.0; n];
            let mut tau = vec![0.0; n];
            let _ = bks_controller::dynamics::rnea(&model, &mut d, &z, &z, &z, &mut tau);
        }
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.starts_with("fuzz.toml"), "{msg}");
            assert!(!msg.contains('\n'), "{msg}");
        }
    }
});
