#!/bin/sh
# Runs every fuzz target for SECS seconds (default 600), one at a time, at the lowest priority,
# from the seeds in seeds/<target> into the scratch corpus corpus/<target>. Logs in fuzz/logs/.
#   fuzz/run.sh 600                      # all five targets, 10 min each
#   TARGETS=expression fuzz/run.sh 60    # one target
# Needs cargo-fuzz (`cargo install cargo-fuzz`); RUSTC_BOOTSTRAP=1 lets it use the nightly-only
# flags on a stable toolchain. --sanitizer none: safe Rust needs no ASan, and it runs 2-3x faster.
set -eu
cd "$(dirname "$0")/.."
SECS=${1:-600}
mkdir -p fuzz/logs
for t in ${TARGETS:-expression scenario_toml robot_toml samples_csv parse_list}; do
    mkdir -p "fuzz/corpus/$t"
    echo "$(date -u +%FT%TZ) start $t ${SECS}s" >> fuzz/logs/summary.txt
    if RUSTC_BOOTSTRAP=1 nice -n 19 cargo fuzz run --sanitizer none "$t" "fuzz/corpus/$t" "fuzz/seeds/$t" -- \
        -max_total_time="$SECS" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
        -print_final_stats=1 > "fuzz/logs/$t.log" 2>&1; then
        status=ok
    else
        status="exit $?"
    fi
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "fuzz/logs/$t.log" | grep -o '[0-9]*$' || true)
    echo "$(date -u +%FT%TZ) end $t: $status, executions ${execs:-?}, corpus $(ls "fuzz/corpus/$t" | wc -l)" >> fuzz/logs/summary.txt
done
