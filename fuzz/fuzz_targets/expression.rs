//! The `--function` front end: the length/depth bounds, evalexpr's parser and the evaluation
//! at a few points, exactly as `bks approx` and `bks table1` call them. Invariants: no panic,
//! no stack overflow, no hang (libFuzzer's -timeout); an accepted expression is finite at 0.5.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(e) = bks_validation::cli::approx::Expr::parse(text) {
        assert!(e.eval(0.5).is_finite());
        for x in [0.0, 0.25, 1.0] {
            let _ = e.eval(x);
        }
    }
});
