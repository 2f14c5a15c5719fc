#!/usr/bin/env bash
# CI for the firmware: the host writes the golden outputs (and fails if the committed file is stale; the control
# step's golden walk is checked by `cargo test -p trainer --test control_step`), the
# firmware (release, and a debug build with overflow checks) runs under QEMU on the Cortex-M4F (mps2-an386)
# and the Cortex-M7 (mps2-an500) and must exit 0, i.e. every output bit-identical to the host's. Every QEMU
# run is under `timeout`: a hang fails. Then the instruction-count benchmark (skipped with a message where
# Debian's QEMU source cannot be fetched). Idempotent; installs what it needs (apt-get, as root or via sudo).
#
#   bash firmware/ci.sh            # FIRMWARE_BENCH=0 to leave out the benchmark
set -euo pipefail
cd "$(dirname "$0")/.."
as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }

echo "== firmware: toolchain and QEMU"
rustup target add thumbv7em-none-eabihf > /dev/null 2>&1 || rustup target add thumbv7em-none-eabihf
if ! command -v qemu-system-arm > /dev/null; then
    as_root apt-get update -qq
    as_root apt-get install -y -qq --no-install-recommends qemu-system-arm > /dev/null
fi
qemu-system-arm --version | head -1

echo "== firmware: host tests of cam-estimator (golden file up to date, estimator against the reference)"
cargo test -p cam-estimator --locked

echo "== firmware: host tests of humanoid-control (packed actor = plain network bit for bit, layouts, refusals)"
cargo test -p humanoid-control --locked
echo "   (the control step against the trainer and the golden walk's freshness: cargo test -p trainer --test control_step)"

echo "== firmware: the estimator, the control step and the policy crate build for thumbv7em (no_std, no alloc)"
cargo build -p cam-estimator -p humanoid-control -p humanoid-policy --release --target thumbv7em-none-eabihf --locked

run_qemu() {  # elf, machine, extra args
    local out status
    set +e
    out=$(timeout 120 qemu-system-arm -machine "$2" $3 -nographic -semihosting-config enable=on,target=native \
        -kernel "$1" 2>&1)
    status=$?
    set -e
    echo "$out" | grep -E '^(case|refusals|control|stack|PASS|FAIL|MISMATCH|HardFault)' || true
    if [ "$status" = 124 ]; then echo "firmware: QEMU $2 timed out (hang)"; return 1; fi
    if [ "$status" != 0 ]; then echo "firmware: QEMU $2 exited $status"; echo "$out" | tail -20; return 1; fi
    echo "$out" | grep -q '^PASS' || { echo "firmware: no PASS line on $2"; return 1; }
}

(
    cd firmware/cortex-m
    for profile in release dev; do
        echo "== firmware: build ($profile)"
        if [ "$profile" = release ]; then cargo build --release --locked; dir=release; else cargo build --locked; dir=debug; fi
        elf=target/thumbv7em-none-eabihf/$dir/cam-firmware
        # A build without the linker script links "successfully" into an empty image: insist on a vector table.
        size -A "$elf" | grep -q '^\.vector_table' || { echo "firmware: $elf has no .vector_table"; exit 1; }
        echo "== firmware ($profile) on mps2-an386 (Cortex-M4F)"
        run_qemu "$elf" mps2-an386 "-cpu cortex-m4"
        echo "== firmware ($profile) on mps2-an500 (Cortex-M7)"
        run_qemu "$elf" mps2-an500 ""
    done
)

if [ "${FIRMWARE_BENCH:-1}" != 0 ]; then
    echo "== firmware: guest instructions per call (QEMU TCG plugin)"
    bash firmware/scripts/bench.sh
fi
echo "== firmware: OK"
