//! The `--samples` CSV reader (`t,f` rows, header, comments), through the same entry point as
//! `bks approx --samples` after the bounded read, then the interpolant and a small operator on
//! it. Invariants: no panic; accepted samples give finite interpolant values on [0, 1].
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(s) = bks_validation::cli::approx::samples_from_text(text, "fuzz.csv") {
        for x in [0.0, 0.3, 1.0] {
            if let Ok(v) = s.value(x) {
                assert!(v.is_finite(), "interpolant {v} at {x}");
            }
        }
        if let Ok(op) = bks_operators::Operator::new(bks_operators::OperatorSpec::Bk { n: 4 }) {
            if let Ok(p) = op.prepare(&s) {
                let _ = p.eval(0.5);
            }
        }
    }
});
