#!/usr/bin/env bash
# bench-compare: our generated Rust vs the CasADi C of our exported graphs vs Pinocchio 4.1, on the
# humanoid, f64, one call: median ns per call and callgrind instructions per call, in one table
# (printed, and written to target/bench-compare/table.md). See benches/compare/README.md.
#
#   bash benches/compare/run.sh
#
# Environment: BENCH_COMPARE_ROUNDS (timing rounds, default 5), BENCH_COMPARE_JOBS (parallel builds
# and callgrind runs, default nproc), BENCH_COMPARE_NO_CALLGRIND=1 (skip the counts),
# BENCH_COMPARE_CARGO_EXAMPLE=1 (build time_ours with `cargo build -p benchmarks --example`),
# BENCH_COMPARE_NO_BATCH=1 (skip the SIMD batch: its build takes about a minute), BENCH_COMPARE_NO_PLACEMENT=1 (skip
# the spread over output positions), BENCH_COMPARE_PLACEMENT_STEP (its step in bytes, default 128).
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
OUT=$ROOT/target/bench-compare
RES=$OUT/results
LOGS=$OUT/logs
URDF=robots/humanoid.urdf
ROUNDS=${BENCH_COMPARE_ROUNDS:-5}
JOBS=${BENCH_COMPARE_JOBS:-$(nproc)}
FUNCS=(centroidal_map centroidal_map_time_variation centroidal_map_and_time_variation
    centroidal_momentum center_of_mass mass_matrix rnea aba)
T_START=$SECONDS
mkdir -p "$OUT" "$LOGS"
rm -rf "$RES"
mkdir -p "$RES"
: > "$RES/status.tsv"

# ---------------------------------------------------------------------------------------------
# Stages run in a subshell with `set -e` (which is not in force inside `if` / `||`), log to
# $LOGS/NAME.log, and are recorded in results/status.tsv; a failed stage disables what needs it
# and the run goes on.
declare -A OK
note() { printf '%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$4" >> "$RES/status.tsv"; }
stage() {
    local name=$1 t0=$SECONDS rc
    shift
    echo "== $name"
    set +e
    (set -euo pipefail; "$@") > "$LOGS/$name.log" 2>&1
    rc=$?
    set -e
    if [ $rc -eq 0 ]; then
        OK[$name]=1
        note "$name" ok $((SECONDS - t0)) ""
        echo "   ok ($((SECONDS - t0)) s)"
    else
        OK[$name]=
        local why
        why=$(grep -v '^\s*$' "$LOGS/$name.log" | tail -n 1 | cut -c1-200)
        note "$name" failed $((SECONDS - t0)) "$why"
        echo "!! $name FAILED (exit $rc, $((SECONDS - t0)) s); last lines of $LOGS/$name.log:"
        tail -n 15 "$LOGS/$name.log" | sed 's/^/   | /'
    fi
}
ok() { [ -n "${OK[$1]:-}" ]; }
skip() { note "$1" skipped 0 "$2"; echo "== $1: skipped ($2)"; }

# ---------------------------------------------------------------------------------------------
# 1. Python venv (pin for the model dump and the headers, casadi for the C), Eigen headers.
venv() {
    if [ ! -x .venv/bin/python ]; then
        python3 -m venv .venv
        .venv/bin/pip install --quiet --disable-pip-version-check -r tests/pinocchio/requirements.txt
    fi
    .venv/bin/python -c "import pinocchio" 2>/dev/null ||
        .venv/bin/pip install --quiet --disable-pip-version-check -r tests/pinocchio/requirements.txt
    .venv/bin/python -c "import casadi" 2>/dev/null ||
        .venv/bin/pip install --quiet --disable-pip-version-check -r tests/casadi/requirements.txt
    local sp
    sp=$(.venv/bin/python -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")
    [ -f "$sp/cmeel.prefix/include/pinocchio/config.hpp" ] || { echo "no Pinocchio headers in $sp/cmeel.prefix"; exit 1; }
    local eigen=""
    for d in "$sp/cmeel.prefix/include/eigen3" "$sp/casadi/include/eigen3"; do
        [ -f "$d/Eigen/Core" ] && { eigen=$d; break; }
    done
    if [ -z "$eigen" ]; then
        .venv/bin/pip install --quiet --disable-pip-version-check cmeel-eigen
        eigen=$sp/cmeel.prefix/include/eigen3
        [ -f "$eigen/Eigen/Core" ] || { echo "no Eigen headers after pip install cmeel-eigen"; exit 1; }
    fi
    [ -f "$sp/casadi/include/casadi/casadi.hpp" ] && [ -f "$sp/casadi/libcasadi.so" ] ||
        { echo "no CasADi C++ headers / libcasadi.so in $sp/casadi"; exit 1; }
    printf 'PIN_INC=%s\nEIGEN_INC=%s\nCASADI_DIR=%s\n' "$sp/cmeel.prefix/include" "$eigen" "$sp/casadi" > "$OUT/paths.env"
    cat "$OUT/paths.env"
}
stage venv venv
PIN_INC= EIGEN_INC= CASADI_DIR=
if ok venv; then source "$OUT/paths.env"; fi
MAKE=(make --no-print-directory -f "$ROOT/benches/compare/Makefile" "OUT=$OUT" "PIN_INC=$PIN_INC" "EIGEN_INC=$EIGEN_INC"
    "CASADI_DIR=$CASADI_DIR")

# 2. Pinocchio: the model as numbers (pin's URDF parser, in Python), then the C++ build in the
#    background (minutes of g++ the first time; make reuses it afterwards).
pinocchio_model() {
    .venv/bin/python benches/compare/dump_model.py "$URDF" "$OUT/model.txt.new"
    if cmp -s "$OUT/model.txt.new" "$OUT/model.txt"; then rm "$OUT/model.txt.new"; else mv "$OUT/model.txt.new" "$OUT/model.txt"; fi
}
# Background builds: a make per job, so that one failing does not take the other with it.
# pinocchio-build: the Pinocchio harness (native, v3); pincasadi-gen-build: the generator of CasADi C
# from Pinocchio's templates on casadi::SX (pinocchio_casadi_gen.cpp, ≈ 3 min of g++).
declare -A BG_PID BG_T0
background() {
    local name=$1
    shift
    echo "== $name (background: make $*; log $LOGS/$name.log)"
    BG_T0[$name]=$SECONDS
    (
        t0=$SECONDS
        rc=0
        "${MAKE[@]}" "$@" > "$LOGS/$name.log" 2>&1 || rc=$?
        echo $((SECONDS - t0)) > "$OUT/$name.seconds"
        exit $rc
    ) &
    BG_PID[$name]=$!
}
# Waits for a background build; sets OK[name] like a stage.
await() {
    local name=$1 rc s why
    [ -n "${BG_PID[$name]:-}" ] || return 0
    echo "== $name: waiting for the background build"
    set +e
    wait "${BG_PID[$name]}"
    rc=$?
    set -e
    s=$(cat "$OUT/$name.seconds" 2> /dev/null || echo $((SECONDS - ${BG_T0[$name]})))
    if [ $rc -eq 0 ]; then
        OK[$name]=1
        note "$name" ok "$s" ""
        echo "   ok ($s s, in the background)"
    else
        OK[$name]=
        why=$(grep -E 'error|Error|Killed|fatal' "$LOGS/$name.log" | head -n 1 | cut -c1-200)
        note "$name" failed "$s" "${why:-make exited $rc}"
        echo "!! $name FAILED (exit $rc); first errors in $LOGS/$name.log:"
        grep -E -m 10 'error|Error|Killed|fatal' "$LOGS/$name.log" | sed 's/^/   | /' || true
    fi
}
if ok venv; then
    stage pinocchio-model pinocchio_model
    background pinocchio-build -j"$JOBS" pinocchio-native pinocchio-v3
    background pincasadi-gen-build pinocchio-casadi-gen
else
    skip pinocchio-model "no venv"
fi

rust_build() {
    local variant=$1 cpu=$2 features=$3 td=$OUT/rust-$1
    if [ -n "${BENCH_COMPARE_CARGO_EXAMPLE:-}" ]; then
        RUSTFLAGS="-C target-cpu=$cpu" cargo build --release -p benchmarks --example time_ours --target-dir "$td" \
            ${features:+--features "humanoid-dynamics/$features"}
        cp "$td/release/examples/time_ours" "$td/time_ours"
    else
        RUSTFLAGS="-C target-cpu=$cpu" cargo build --release -p humanoid-dynamics --target-dir "$td" \
            ${features:+--features "$features"}
        local rlib=$td/release/libhumanoid_dynamics.rlib
        if [ ! -x "$td/time_ours" ] || [ "$rlib" -nt "$td/time_ours" ] ||
            [ benches/examples/time_ours.rs -nt "$td/time_ours" ]; then
            rustc --edition 2021 --crate-type bin --crate-name time_ours -C opt-level=3 -C codegen-units=16 \
                -C target-cpu="$cpu" -L "dependency=$td/release/deps" --extern "humanoid_dynamics=$rlib" \
                benches/examples/time_ours.rs -o "$td/time_ours"
        fi
    fi
    "$td/time_ours" list > /dev/null
}
stage rust-native rust_build native native fma
stage rust-v3 rust_build v3 x86-64-v3 fma
if [ -z "${BENCH_COMPARE_NO_CALLGRIND:-}" ]; then stage rust-v3-plain rust_build v3-plain x86-64-v3 ""; fi

# 3b. The SIMD batch (features simd + fma, -C target-cpu=native: AVX2 f32x8 lanes where the CPU has
#     them): benches/examples/time_batch.rs, A_G + dA_G over 4096 environments, f32, one core.
batch_build() {
    local td=$OUT/rust-batch
    RUSTFLAGS="-C target-cpu=native" cargo build --release -p humanoid-dynamics --target-dir "$td" --features simd,fma
    local rlib=$td/release/libhumanoid_dynamics.rlib
    if [ ! -x "$td/time_batch" ] || [ "$rlib" -nt "$td/time_batch" ] ||
        [ benches/examples/time_batch.rs -nt "$td/time_batch" ]; then
        rustc --edition 2021 --crate-type bin --crate-name time_batch -C opt-level=3 -C codegen-units=16 \
            -C target-cpu=native -L "dependency=$td/release/deps" --extern "humanoid_dynamics=$rlib" \
            benches/examples/time_batch.rs -o "$td/time_batch"
    fi
    "$td/time_batch" check
}
if [ -z "${BENCH_COMPARE_NO_BATCH:-}" ]; then stage batch-build batch_build; else skip batch-build "BENCH_COMPARE_NO_BATCH set"; fi

# 4. CasADi C of our exported graphs (tests/casadi/run.sh checks it against xtask eval and compiles
#    it with gcc -O3 -march=native -c); copied to casadi-c only where it changed, so that make
#    recompiles only that.
casadi_build() {
    local new=$OUT/casadi-c-new
    rm -rf "$new"
    bash tests/casadi/run.sh --c-out "$new" --functions "$(IFS=,; echo "${FUNCS[*]}")"
    mkdir -p "$OUT/casadi-c"
    "${MAKE[@]}" "$OUT/casadi-native/flags" "$OUT/casadi-v3/flags"
    local f
    for f in "${FUNCS[@]}"; do
        if ! cmp -s "$new/$f.c" "$OUT/casadi-c/$f.c"; then
            cp "$new/$f.c" "$new/$f.h" "$OUT/casadi-c/"
            # the check's object is `gcc -O3 -march=native -c`: the native build's, reuse it
            if [ "$(${CC:-gcc} --version | head -n 1)" = "$(gcc --version | head -n 1)" ]; then
                cp "$new/$f.o" "$OUT/casadi-native/$f.o"
            fi
        fi
    done
    "${MAKE[@]}" -j"$JOBS" casadi-native casadi-v3
}
if ok venv; then stage casadi casadi_build; else skip casadi "no venv"; fi

await pinocchio-build
PIN_OK=
ok pinocchio-build && ok pinocchio-model && PIN_OK=1

# CasADi C of Pinocchio's algorithms (its templates on casadi::SX, then cse), same names, inputs
# and outputs as the C of our graphs; timed by the same casadi_bench.c. ops.tsv: their flops.
pincasadi_build() {
    local new=$OUT/pin-casadi-c-new f
    rm -rf "$new"
    mkdir -p "$new" "$OUT/pin-casadi-c"
    "$OUT/pinocchio-casadi-gen/pinocchio_casadi_gen" "$OUT/model.txt" "$new"
    "${MAKE[@]}" "$OUT/pincasadi-native/flags" "$OUT/pincasadi-v3/flags"
    for f in "${FUNCS[@]}"; do
        cmp -s "$new/$f.c" "$OUT/pin-casadi-c/$f.c" || cp "$new/$f.c" "$new/$f.h" "$OUT/pin-casadi-c/"
    done
    cp "$new/ops.tsv" "$RES/pincasadi_ops.tsv"
    "${MAKE[@]}" -j"$JOBS" pincasadi-native pincasadi-v3
}
await pincasadi-gen-build
if ok pincasadi-gen-build && ok pinocchio-model; then stage pincasadi pincasadi_build; else skip pincasadi "no generator"; fi

declare -A BIN
ok rust-native && BIN[ours.native]="$OUT/rust-native/time_ours"
ok rust-v3 && BIN[ours.v3]="$OUT/rust-v3/time_ours"
ok rust-v3-plain && BIN[ours_plain.v3]="$OUT/rust-v3-plain/time_ours"
ok casadi && BIN[casadi.native]="$OUT/casadi-native/casadi_bench" && BIN[casadi.v3]="$OUT/casadi-v3/casadi_bench"
ok pincasadi && BIN[pincasadi.native]="$OUT/pincasadi-native/casadi_bench" &&
    BIN[pincasadi.v3]="$OUT/pincasadi-v3/casadi_bench"
if [ -n "$PIN_OK" ]; then
    BIN[pinocchio.native]="$OUT/pinocchio-native/pinocchio_bench $OUT/model.txt"
    BIN[pinocchio.v3]="$OUT/pinocchio-v3/pinocchio_bench $OUT/model.txt"
fi
IMPLS=()
for impl in ours casadi pincasadi pinocchio; do [ -n "${BIN[$impl.native]:-}" ] && IMPLS+=("$impl"); done

# 5. Same values: outputs at state 0 of each harness (native builds), compared in table.py.
check() {
    local impl bad=0
    for impl in "${IMPLS[@]}"; do
        ${BIN[$impl.native]} check > "$RES/check_$impl.json" || { echo "check failed: $impl"; bad=1; }
    done
    exit $bad
}
stage check check

# 6. Timing: nothing else of ours runs now; ROUNDS rounds, the three harnesses interleaved (one
#    that fails is reported and the others go on).
# measure FILE LABEL COMMAND...: COMMAND's output into FILE, echoed after LABEL; when it fails, says so, removes
# FILE and returns 1 (the caller goes on with the next measurement).
measure() {
    local file=$1 label=$2
    shift 2
    if "$@" > "$file"; then
        echo "$label: $(cat "$file")"
    else
        echo "$label: FAILED"
        rm -f "$file"
        return 1
    fi
}
timing() {
    local r impl bad=0
    cat /proc/loadavg > "$RES/load_before.txt"
    for r in $(seq 1 "$ROUNDS"); do
        for impl in "${IMPLS[@]}"; do
            # shellcheck disable=SC2086 # BIN[…] is a command line (Pinocchio's takes the model file)
            measure "$RES/time_${impl}_r$r.json" "round $r $impl" ${BIN[$impl.native]} time || bad=1
        done
    done
    if ok batch-build; then
        for r in $(seq 1 "$ROUNDS"); do
            measure "$RES/batch_r$r.json" "round $r batch" "$OUT/rust-batch/time_batch" time || bad=1
        done
    fi
    cat /proc/loadavg > "$RES/load_after.txt"
    exit $bad
}
stage timing timing

# 6b. Placement: the same native builds, one fresh process per position of the outputs on the heap
#     (BENCH_OUT_PAD = 0, STEP, …, < 4096 bytes allocated just before them), the implementations alternated.
#     table.py reports each function's spread over the positions. Pinocchio (outputs in its Data) is left out.
placement() {
    local n impl bad=0 step=${BENCH_COMPARE_PLACEMENT_STEP:-128}
    for n in $(seq 0 "$step" 4095); do
        for impl in ours casadi pincasadi; do
            [ -n "${BIN[$impl.native]:-}" ] || continue
            measure "$RES/placement_${impl}_p$n.json" "pad $n $impl" env BENCH_OUT_PAD="$n" ${BIN[$impl.native]} time ||
                bad=1
        done
    done
    exit $bad
}
if [ -n "${BENCH_COMPARE_NO_PLACEMENT:-}" ]; then skip placement "BENCH_COMPARE_NO_PLACEMENT set"; else stage placement placement; fi

# 7. Instructions per call: callgrind on the x86-64-v3 builds, N = 1000 and 2000 calls.
callgrind_runs() {
    command -v valgrind > /dev/null || { echo "valgrind not found (apt-get install valgrind)"; exit 1; }
    local jobs=$RES/callgrind_jobs.txt impl f n
    : > "$jobs"
    for impl in "${IMPLS[@]}" ours_plain; do
        [ -n "${BIN[$impl.v3]:-}" ] || continue
        for f in $(${BIN[$impl.v3]} list); do
            for n in 1000 2000; do
                echo "$impl $f $n ${BIN[$impl.v3]}" >> "$jobs"
            done
        done
    done
    : > "$RES/callgrind.tsv"
    rm -rf "$OUT/callgrind"
    mkdir -p "$OUT/callgrind"
    # each job line: impl function N binary [args]
    xargs -P "$JOBS" -L 1 bash benches/compare/callgrind_one.sh "$RES/callgrind.tsv" "$OUT/callgrind" < "$jobs"
    wc -l < "$RES/callgrind.tsv"
}
if [ -n "${BENCH_COMPARE_NO_CALLGRIND:-}" ]; then skip callgrind "BENCH_COMPARE_NO_CALLGRIND set"; else stage callgrind callgrind_runs; fi

# 8. The table.
note total ok $((SECONDS - T_START)) ""
table_rc=0
python3 benches/compare/table.py "$RES" "$OUT/table.md" || table_rc=$?
[ $table_rc -eq 0 ] || note table failed 0 "table.py exited $table_rc (3: outputs disagree with ours)"
echo
echo "table: $OUT/table.md; logs: $LOGS; total $((SECONDS - T_START)) s"
# exit status 1 if any stage failed (the table above says which and why)
if grep -q $'\tfailed\t' "$RES/status.tsv"; then
    echo "bench-compare: failed stages: $(awk -F '\t' '$2 == "failed" { printf "%s ", $1 }' "$RES/status.tsv")"
    exit 1
fi
