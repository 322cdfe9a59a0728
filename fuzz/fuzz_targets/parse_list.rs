//! The LIST and number parsers of the `bks` flags: `parse_list` (every LIST flag), `parse_x`
//! (`--x`, range-checked) and the std parsers clap applies to scalar flags. Invariants: no
//! panic; an accepted list is non-empty, bounded and finite; `--x` values lie in [0, 1].
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(v) = bks_validation::cli::common::parse_list("--x", text) {
        assert!(!v.is_empty() && v.len() <= bks_validation::limits::MAX_LIST_ITEMS);
        assert!(v.iter().all(|x| x.is_finite()));
    }
    if let Ok(v) = bks_validation::cli::approx::parse_x(text) {
        assert!(v.iter().all(|x| (0.0..=1.0).contains(x)));
    }
    let _ = text.parse::<f64>();
    let _ = text.parse::<usize>();
    let _ = text.parse::<u8>();
});
