#!/usr/bin/env bash
# Writes a policy crate (the layout `trainer export --firmware` writes) with the paper's network size — both
# actors 3×256 (leg 49→256→256→256→10, arm 41→256→256→256→8) — and pseudo-random weights, for the instruction
# count and flash size of the paper-size control step (firmware/scripts/bench.sh with FIRMWARE_BENCH_PAPER=1).
# The values do not matter to the count: the actor's arithmetic is branch-free.
#
#   bash firmware/scripts/paper_size_policy.sh DIR
set -euo pipefail
dir=$1
mkdir -p "$dir/src"
cat > "$dir/Cargo.toml" <<'TOML'
[package]
name = "humanoid-policy"
version = "0.1.0"
edition = "2021"
publish = false
description = "Paper-size actors with pseudo-random weights, for the firmware benchmark only"

[dependencies]
TOML
array() {  # name, length, seed, amplitude
    awk -v name="$1" -v n="$2" -v seed="$3" -v amp="$4" 'BEGIN {
        printf "    pub static %s: [f32; %d] = [", name, n; x = seed
        for (i = 0; i < n; i++) { x = (x * 1103515245 + 12345) % 2147483648; printf "%s%.6f", (i ? ", " : ""), amp * (x / 2147483648 - 0.5) }
        print "];" }'
}
module() {  # name, inputs, outputs
    local i=$2 o=$3 h=256
    local params=$(( i * h + h + 2 * (h * h + h) + h * o + o ))
    echo "#[rustfmt::skip]"
    echo "pub mod $1 {"
    echo "    pub const PRESENT: bool = true;"
    echo "    pub const SIZES: [usize; 5] = [$i, $h, $h, $h, $o];"
    array OBS_MEAN "$i" 7 0.2
    awk -v n="$i" 'BEGIN { printf "    pub static OBS_SCALE: [f32; %d] = [", n; for (k = 0; k < n; k++) printf "%s1.0", (k ? ", " : ""); print "];" }'
    array PARAMS "$params" 11 0.12
    echo "}"
}
{
    echo "//! Paper-size actors (3×256) with pseudo-random weights: firmware benchmark only (not a trained policy)."
    echo "#![no_std]"
    echo 'pub const VARIANT: &str = "paper-size benchmark (random weights)";'
    echo "pub const ITERATION: usize = 0;"
    echo "pub const ACTION_SCALE: f32 = 1.0;"
    echo "pub const STEP_PERIOD: u32 = 18;"
    echo "pub const POLICY_DT: f32 = 0.02;"
    echo "pub const DEFAULT_JOINT_POS: [f32; 18] = [0.0; 18];"
    module leg 49 10
    module arm 41 8
} > "$dir/src/lib.rs"
