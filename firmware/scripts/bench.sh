#!/usr/bin/env bash
# Guest instructions per call of the onboard estimator on QEMU's Cortex-M4F (mps2-an386) and Cortex-M7
# (mps2-an500), counted by a TCG plugin, and the stack high-water marks the firmware measures itself.
#
#   bash firmware/scripts/bench.sh            # builds what it needs, prints the tables
#
# 1. installs qemu-system-arm if missing (apt-get; sudo only when not root);
# 2. fetches Debian's source of the installed QEMU (a private deb-src list, nothing in /etc/apt changes) and
#    builds firmware/scripts/region.c against its plugin header (API v1) into firmware/cortex-m/target/plugin/;
#    where that is impossible it says so and exits 0 (the bit-exact check in firmware/ci.sh does not need it);
# 3. builds the firmware (release) and runs it once per board with one region pair per kernel:
#    per call = (insns of the ITERS_B-call region − insns of the ITERS_A-call region) / (ITERS_B − ITERS_A).
# These are instructions, not cycles: TCG has no timing model.
set -euo pipefail
cd "$(dirname "$0")/../cortex-m"
FW=$PWD
PLUGIN_DIR=$FW/target/plugin
mkdir -p "$PLUGIN_DIR"
as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }

if ! command -v qemu-system-arm > /dev/null; then
    as_root apt-get update -qq
    as_root apt-get install -y -qq --no-install-recommends qemu-system-arm > /dev/null
fi

# --- the plugin, against the matching QEMU source
if [ ! -f "$PLUGIN_DIR/libregion.so" ] || [ "$PLUGIN_DIR/libregion.so" -ot ../scripts/region.c ]; then
    src_version=$(dpkg-query -W -f='${source:Version}' qemu-system-arm 2>/dev/null || true)
    if [ -z "$src_version" ]; then
        echo "bench: SKIPPED: qemu-system-arm is not a Debian package here, so its matching source cannot be fetched"
        exit 0
    fi
    header=$PLUGIN_DIR/qemu-src/include/qemu/qemu-plugin.h
    if [ ! -f "$header" ]; then
        apt_dir=$PLUGIN_DIR/apt
        mkdir -p "$apt_dir/lists/partial"
        . /etc/os-release
        printf 'deb-src http://deb.debian.org/debian %s main\ndeb-src http://deb.debian.org/debian-security %s-security main\n' \
            "$VERSION_CODENAME" "$VERSION_CODENAME" > "$apt_dir/sources.list"
        apt_opts=(-o "Dir::Etc::SourceList=$apt_dir/sources.list" -o Dir::Etc::SourceParts=/dev/null
                  -o "Dir::State::Lists=$apt_dir/lists" -o Debug::NoDropPrivs=1)
        if ! (cd "$apt_dir" && apt-get "${apt_opts[@]}" update -qq && \
              apt-get "${apt_opts[@]}" source --download-only -qq "qemu=$src_version") > "$apt_dir/log" 2>&1; then
            echo "bench: SKIPPED: could not fetch the Debian source qemu=$src_version (log: $apt_dir/log)"
            exit 0
        fi
        orig=$(find "$apt_dir" -maxdepth 1 -name 'qemu_*.orig.tar.xz' -print -quit)
        tar -xJf "$orig" -C "$apt_dir" --wildcards '*/include/qemu/qemu-plugin.h'
        mkdir -p "$(dirname "$header")"
        cp "$(find "$apt_dir" -path '*/include/qemu/qemu-plugin.h' -print -quit)" "$header"
    fi
    gcc -O2 -shared -fPIC -I "$(dirname "$header")" ../scripts/region.c -o "$PLUGIN_DIR/libregion.so"
fi

# --- the firmware
cargo build --release --locked --quiet
ELF=$FW/target/thumbv7em-none-eabihf/release/cam-firmware
sym() { nm "$1" | awk -v n="$2" '$3 == n { print "0x" $1 }'; }
iters_a=$(grep -o 'ITERS_A: u32 = [0-9]*' src/bench.rs | grep -o '[0-9]*$')
iters_b=$(grep -o 'ITERS_B: u32 = [0-9]*' src/bench.rs | grep -o '[0-9]*$')
# kernel name in the report -> marker stem in src/bench.rs
kernels=(cam_estimate:cam_estimate centroidal_map:centroidal_map reference_cam:reference_cam
         cam_estimate_and_reference:joint cam_rate:cam_rate
         generated::centroidal_momentum:gen_momentum generated::centroidal_map:gen_map
         control_step:control_step "control_step: observe":observe "control_step: leg actor":leg_actor)
region_args() {  # elf -> the plugin's arguments, one region per marker pair
    local args="" k stem r s e
    for k in "${kernels[@]}"; do
        stem=${k##*:}
        for r in a b; do
            s=$(sym "$1" "bench_${stem}_${r}_start"); e=$(sym "$1" "bench_${stem}_${r}_end")
            [ -n "$s" ] && [ -n "$e" ] || { echo "bench: marker bench_${stem}_${r}_* missing in $1" >&2; return 1; }
            args+=",r=${stem}_${r}:$s:$e"
        done
    done
    echo "$args"
}

run_board() {  # board, cpu args, label, ELF [, "nocheck": the image's golden check is expected to fail]
    local log=$PLUGIN_DIR/region-$1.log out=$PLUGIN_DIR/stdout-$1.txt ELF=$4 args
    args=$(region_args "$ELF")
    rm -f "$log"
    timeout 120 qemu-system-arm -machine "$1" $2 -nographic -semihosting-config enable=on,target=native \
        -plugin "$PLUGIN_DIR/libregion.so$args" -d plugin -D "$log" -kernel "$ELF" > "$out" || [ "${5:-}" = nocheck ]
    echo
    echo "### $3 (QEMU $1), f32, release: guest instructions per call"
    echo
    echo "| function | insns/call | FP arith | FP ld/st/mov | other |"
    echo "|---|---:|---:|---:|---:|"
    for k in "${kernels[@]}"; do
        name=${k%:*}; stem=${k##*:}
        a=$(grep "^region ${stem}_a " "$log"); b=$(grep "^region ${stem}_b " "$log")
        field() { echo "$1" | tr ' ' '\n' | awk -F= -v f="$2" '$1 == f { print $2 }'; }
        per() { echo $(( ($(field "$b" "$1") - $(field "$a" "$1")) / (iters_b - iters_a) )); }
        [ "$(field "$a" ends)" = 1 ] && [ "$(field "$b" ends)" = 1 ] || { echo "bench: region $stem not hit once"; exit 1; }
        echo "| \`$name\` | $(per insns) | $(per fp_arith) | $(per fp_ldst_mov) | $(per other) |"
    done
    echo
    echo "stack high-water mark per call (bytes, painted):"
    grep '^stack ' "$out" | sed 's/^stack /  /'
    [ "${5:-}" = nocheck ] || grep -q '^PASS' "$out" || { echo "bench: the firmware's bit-exact check failed on $1"; cat "$out"; exit 1; }
}
run_board mps2-an386 "-cpu cortex-m4" "Cortex-M4F" "$ELF"
run_board mps2-an500 "" "Cortex-M7, the same ELF" "$ELF"
# The same firmware compiled for the Cortex-M7 (scheduling, double-precision FPU assumed): its own target dir.
# RUSTFLAGS replaces the config's rustflags, so the linker script is named again.
RUSTFLAGS="-C link-arg=-Tlink.x -C target-cpu=cortex-m7" CARGO_TARGET_DIR=$FW/target/m7 \
    cargo build --release --locked --quiet
run_board mps2-an500 "" "Cortex-M7, built with -C target-cpu=cortex-m7" "$FW/target/m7/thumbv7em-none-eabihf/release/cam-firmware"
flash_report() {  # ELF
    echo
    echo "flash (bytes) of the policy's weights, from the symbol table:"
    nm -S -t d --size-sort "$1" | awk '/humanoid_policy/ { n = $2 + 0; total += n } END { print "  weights " total }'
    size -A "$1" | awk '$1 == ".text" || $1 == ".rodata" { print "  image " $1 " " $2 }'
}
flash_report "$ELF"

# The paper's network size (both actors 3×256) with pseudo-random weights: a copy of the firmware linked against
# that policy crate, 4 MiB of flash (the mps2 boards' code RAM; no 1 MiB part holds it). Its golden check fails by
# construction (other weights); only the counts, the stack and the sizes are read.
if [ "${FIRMWARE_BENCH_PAPER:-0}" = 1 ]; then
    P=$FW/target/paper-size
    rm -rf "$P" && mkdir -p "$P/fw"
    bash ../scripts/paper_size_policy.sh "$P/policy"
    # (no .cargo copy: $P lies under this folder, whose .cargo/config.toml applies to it as well)
    cp -r Cargo.toml Cargo.lock build.rs src "$P/fw/"
    sed 's/LENGTH = 1024K/LENGTH = 4096K/' memory.x > "$P/fw/memory.x"
    root=$(cd .. && pwd)
    sed -i -e "s|path = \"../estimator\"|path = \"$root/estimator\"|" -e "s|path = \"../control\"|path = \"$root/control\"|" \
        -e "s|path = \"../policy\"|path = \"$P/policy\"|" -e "s|path = \"../../generated\"|path = \"$root/../generated\"|" "$P/fw/Cargo.toml"
    (cd "$P/fw" && CARGO_TARGET_DIR=$P/target cargo build --release --quiet)
    PELF=$P/target/thumbv7em-none-eabihf/release/cam-firmware
    run_board mps2-an386 "-cpu cortex-m4" "Cortex-M4F, paper-size actors (3×256, random weights)" "$PELF" nocheck
    flash_report "$PELF"
fi

echo
echo "Goals (M4F, f32): cam_estimate <= 4000, centroidal_map (A_G) <= 8000 instructions; stack <= 4096 bytes;"
echo "control_step (CPU-preset networks) <= 300000 instructions, stack <= 8192 bytes."
