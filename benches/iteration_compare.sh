#!/usr/bin/env bash
# Where a PPO iteration's time goes, at another commit and here, side by side in one run.
#
#   bash benches/iteration_compare.sh [REV] [ROUNDS] [PRESET] [ITERATIONS]
#
# REV (default 409206a, the commit before the learner's speed-up): built in a git worktree under
# target/iteration-compare/ with its own target folder; this working tree's build is the other contender.
# Each round runs REV's `iteration_split` example, then this tree's, so that both see the same machine
# load; the table gives, per part, the median over the rounds and the ratio REV / here. PRESET is cpu
# (default) or paper; ITERATIONS per round (default 3, after one warm-up iteration). A benchmark, not a
# test: run it on a quiet machine (check `uptime`) and read the spread across rounds.
set -euo pipefail
cd "$(dirname "$0")/.."

rev=${1:-409206a}
rounds=${2:-3}
preset=${3:-cpu}
iterations=${4:-3}
work=target/iteration-compare
mkdir -p "$work"

sha=$(git rev-parse --short "$rev")
tree="$work/tree-$sha"
if [ ! -d "$tree" ]; then
    git worktree add --detach -f "$tree" "$sha" > /dev/null
fi
echo "== building $sha (worktree $tree) and this tree"
(cd "$tree" && CARGO_TARGET_DIR="$PWD/../target-$sha" cargo build --quiet --release -p trainer --example iteration_split)
cargo build --quiet --release -p trainer --example iteration_split
before="$work/target-$sha/release/examples/iteration_split"
after=target/release/examples/iteration_split

out="$work/rounds-$preset.txt"
: > "$out"
for r in $(seq 1 "$rounds"); do
    for who in before after; do
        bin=$before
        [ "$who" = after ] && bin=$after
        echo "== round $r: $who ($bin)"
        "$bin" "$preset" "$iterations" | tee /dev/stderr | sed "s/^/$who /" >> "$out"
    done
done

echo
echo "== $preset preset: median of $rounds rounds, $sha vs this tree ($(git rev-parse --short HEAD)$(git diff --quiet || echo '+changes')), $(date -u +%Y-%m-%d), $(nproc) threads"
python3 - "$out" <<'EOF'
import re, statistics, sys
parts = {}
gflops = {}
for line in open(sys.argv[1]):
    who, _, rest = line.partition(" ")
    m = re.match(r"\| (.+?) \| ([0-9.]+) \|", rest)
    if m:
        parts.setdefault(m.group(1), {}).setdefault(who, []).append(float(m.group(2)))
    m = re.match(r"learning arithmetic: ([0-9.]+) GFLOP per iteration, ([0-9.]+) GFLOP/s", rest)
    if m:
        gflops.setdefault(who, []).append(float(m.group(2)))
print("| part | before s | after s | before / after | spread after (min–max) |")
print("|---|---:|---:|---:|---:|")
for name, d in parts.items():
    b, a = statistics.median(d.get("before", [float("nan")])), statistics.median(d.get("after", [float("nan")]))
    lo, hi = min(d.get("after", [0])), max(d.get("after", [0]))
    print(f"| {name} | {b:.3f} | {a:.3f} | {b / a:.2f}× | {lo:.3f}–{hi:.3f} |")
if "after" in gflops:
    print(f"learning arithmetic here: {statistics.median(gflops['after']):.1f} GFLOP/s (median)")
EOF
