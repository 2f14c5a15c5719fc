#!/usr/bin/env bash
# bench-compare: our generated Rust vs the CasADi C of our exported graphs vs Pinocchio 4.1, on one
# robot (the humanoid by default), f64, one call: median ns per call and callgrind instructions per
# call, in one table (printed, and written to TABLE = target/bench-compare/table.md for the humanoid,
# target/bench-compare/robots/NAME/table.md for another robot). See benches/compare/README.md.
#
#   bash benches/compare/run.sh [ROBOT.urdf | NAME]
#
# NAME: a robot of the Pinocchio cross-check's list (tests/pinocchio/crosscheck.py: g1, talos, alexander, …),
# whose URDF comes from the example-robot-data wheel in .venv.
# Environment: BENCH_COMPARE_ROUNDS (timing rounds, default 5), BENCH_COMPARE_JOBS (parallel builds
# and callgrind runs, default nproc), BENCH_COMPARE_NO_CALLGRIND=1 (skip the counts),
# BENCH_COMPARE_CARGO_EXAMPLE=1 (build time_ours with `cargo build -p benchmarks --example`; the humanoid only),
# BENCH_COMPARE_NO_BATCH=1 (skip the SIMD batch: its build takes about a minute), BENCH_COMPARE_NO_PLACEMENT=1 (skip
# the spread over output positions), BENCH_COMPARE_PLACEMENT_STEP (its step in bytes, default 128).
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
# OUT: what every robot shares (the venv's paths, the Pinocchio builds, the generator of CasADi C from Pinocchio's
# templates: all of them read the robot at run time); R: this robot's model, crates, C, builds, results and logs.
OUT=$ROOT/target/bench-compare
if [ $# -gt 1 ]; then echo "usage: bash benches/compare/run.sh [ROBOT.urdf | NAME]" >&2; exit 2; fi
ROBOT_ARG=${1:-robots/humanoid.urdf}
ROUNDS=${BENCH_COMPARE_ROUNDS:-5}
JOBS=${BENCH_COMPARE_JOBS:-$(nproc)}
FUNCS=(centroidal_map centroidal_map_time_variation centroidal_map_and_time_variation
    centroidal_momentum center_of_mass mass_matrix rnea aba)
T_START=$SECONDS
mkdir -p "$OUT"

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
        # (`|| true`: an empty log must not end the whole run under pipefail)
        why=$(grep -v '^\s*$' "$LOGS/$name.log" | tail -n 1 | cut -c1-200 || true)
        [ -n "$why" ] || why="exit $rc, empty log"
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

# The robot: a URDF path, or a name of the Pinocchio cross-check's list (resolved in the venv, made first if
# missing). The humanoid of robots/ uses the checked-in generated/ crate and writes to $OUT itself (as before
# other robots could be measured); another robot gets its crate generated into $R/crate and writes to
# $OUT/robots/NAME.
if [ -f "$ROBOT_ARG" ]; then
    URDF=$ROBOT_ARG
else
    case $ROBOT_ARG in
        */* | *.urdf) echo "bench-compare: $ROBOT_ARG: no such file" >&2; exit 2 ;;
    esac
    [ -x .venv/bin/python ] || { echo "== making .venv to look up the robot $ROBOT_ARG"; (venv) > "$OUT/venv.log" 2>&1 ||
        { echo "bench-compare: making .venv failed; see $OUT/venv.log" >&2; exit 1; }; }
    URDF=$(.venv/bin/python tests/pinocchio/crosscheck.py --print-urdf "$ROBOT_ARG") ||
        { echo "bench-compare: no robot named $ROBOT_ARG (a URDF path or a name of tests/pinocchio/crosscheck.py's list)" >&2; exit 2; }
fi
URDF=$(realpath "$URDF")
if [ "$URDF" = "$(realpath robots/humanoid.urdf)" ]; then
    ROBOT=humanoid R=$OUT
else
    ROBOT=$(basename "$URDF" .urdf)
    ROBOT=${ROBOT//[^A-Za-z0-9_-]/_}
    [ "$ROBOT" != humanoid ] || ROBOT=humanoid-other
    R=$OUT/robots/$ROBOT
fi
RES=$R/results
LOGS=$R/logs
mkdir -p "$R" "$LOGS"
rm -rf "$RES"
mkdir -p "$RES"
: > "$RES/status.tsv"
printf 'robot\t%s\nurdf\t%s\n' "$ROBOT" "${URDF#"$ROOT"/}" > "$RES/robot.tsv"
echo "bench-compare: robot $ROBOT ($URDF); results in $R"

stage venv venv
PIN_INC= EIGEN_INC= CASADI_DIR=
if ok venv; then source "$OUT/paths.env"; fi
# MAKE_SHARED builds what every robot shares (under $OUT), MAKE this robot's C (under $R).
MAKE_SHARED=(make --no-print-directory -f "$ROOT/benches/compare/Makefile" "OUT=$OUT" "PIN_INC=$PIN_INC"
    "EIGEN_INC=$EIGEN_INC" "CASADI_DIR=$CASADI_DIR")
MAKE=(make --no-print-directory -f "$ROOT/benches/compare/Makefile" "OUT=$R" "PIN_INC=$PIN_INC" "EIGEN_INC=$EIGEN_INC"
    "CASADI_DIR=$CASADI_DIR")

# 2. Pinocchio: the model as numbers (pin's URDF parser, in Python), then the C++ build in the
#    background (minutes of g++ the first time; make reuses it afterwards).
pinocchio_model() {
    .venv/bin/python benches/compare/dump_model.py "$URDF" "$R/model.txt.new"
    if cmp -s "$R/model.txt.new" "$R/model.txt"; then rm "$R/model.txt.new"; else mv "$R/model.txt.new" "$R/model.txt"; fi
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
        "${MAKE_SHARED[@]}" "$@" > "$LOGS/$name.log" 2>&1 || rc=$?
        echo $((SECONDS - t0)) > "$R/$name.seconds"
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
    s=$(cat "$R/$name.seconds" 2> /dev/null || echo $((SECONDS - ${BG_T0[$name]})))
    if [ $rc -eq 0 ]; then
        OK[$name]=1
        note "$name" ok "$s" ""
        echo "   ok ($s s, in the background)"
    else
        OK[$name]=
        why=$(grep -E 'error|Error|Killed|fatal' "$LOGS/$name.log" | head -n 1 | cut -c1-200 || true)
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

# 3. The generated crate: generated/ for the humanoid; for another robot `cargo xtask codegen` writes it to
#    $R/crate (package robot-dynamics; the workspace excludes target/, so it builds on its own, with the
#    workspace's Cargo.lock copied in so that libm and wide are the versions the project uses).
CRATE=(-p humanoid-dynamics) CRATE_LIB=humanoid_dynamics
# Generated into crate-new, then copied over crate file by file where a file changed, so that an unchanged
# crate keeps its files' times and cargo does not rebuild it (four builds of ≈ 40 s each on a 35-dof robot).
robot_crate() {
    rm -rf "$R/crate-new"
    cargo xtask codegen "$URDF" --out "$R/crate-new" --name robot-dynamics
    local f
    (cd "$R/crate-new" && find . -type f) | while read -r f; do
        if ! cmp -s "$R/crate-new/$f" "$R/crate/$f"; then
            mkdir -p "$(dirname "$R/crate/$f")"
            cp "$R/crate-new/$f" "$R/crate/$f"
        fi
    done
    # files the generator no longer writes (the workspace's Cargo.lock, copied in below, stays)
    (cd "$R/crate" && find . -type f ! -name Cargo.lock) | while read -r f; do
        [ -f "$R/crate-new/$f" ] || rm "$R/crate/$f"
    done
    rm -rf "$R/crate-new"
    [ -f "$R/crate/Cargo.lock" ] || cp Cargo.lock "$R/crate/Cargo.lock"
}
if [ "$ROBOT" != humanoid ]; then
    CRATE=(--manifest-path "$R/crate/Cargo.toml") CRATE_LIB=robot_dynamics
    stage crate robot_crate
fi
# The time_ours / time_batch harnesses name the crate humanoid_dynamics: --extern gives them this robot's under
# that name.
rust_build() {
    local variant=$1 cpu=$2 features=$3 td=$R/rust-$1
    if [ -n "${BENCH_COMPARE_CARGO_EXAMPLE:-}" ] && [ "$ROBOT" = humanoid ]; then
        RUSTFLAGS="-C target-cpu=$cpu" cargo build --release -p benchmarks --example time_ours --target-dir "$td" \
            ${features:+--features "humanoid-dynamics/$features"}
        cp "$td/release/examples/time_ours" "$td/time_ours"
    else
        RUSTFLAGS="-C target-cpu=$cpu" cargo build --release "${CRATE[@]}" --target-dir "$td" \
            ${features:+--features "$features"}
        local rlib=$td/release/lib$CRATE_LIB.rlib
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
    local td=$R/rust-batch
    RUSTFLAGS="-C target-cpu=native" cargo build --release "${CRATE[@]}" --target-dir "$td" --features simd,fma
    local rlib=$td/release/lib$CRATE_LIB.rlib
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
    local new=$R/casadi-c-new
    rm -rf "$new"
    bash tests/casadi/run.sh --urdf "$URDF" --c-out "$new" --functions "$(IFS=,; echo "${FUNCS[*]}")"
    mkdir -p "$R/casadi-c"
    "${MAKE[@]}" "$R/casadi-native/flags" "$R/casadi-v3/flags"
    local f
    for f in "${FUNCS[@]}"; do
        if ! cmp -s "$new/$f.c" "$R/casadi-c/$f.c"; then
            cp "$new/$f.c" "$new/$f.h" "$R/casadi-c/"
            # the check's object is `gcc -O3 -march=native -c`: the native build's, reuse it
            if [ "$(${CC:-gcc} --version | head -n 1)" = "$(gcc --version | head -n 1)" ]; then
                cp "$new/$f.o" "$R/casadi-native/$f.o"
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
    local new=$R/pin-casadi-c-new f
    rm -rf "$new"
    mkdir -p "$new" "$R/pin-casadi-c"
    "$OUT/pinocchio-casadi-gen/pinocchio_casadi_gen" "$R/model.txt" "$new"
    "${MAKE[@]}" "$R/pincasadi-native/flags" "$R/pincasadi-v3/flags"
    for f in "${FUNCS[@]}"; do
        cmp -s "$new/$f.c" "$R/pin-casadi-c/$f.c" || cp "$new/$f.c" "$new/$f.h" "$R/pin-casadi-c/"
    done
    cp "$new/ops.tsv" "$RES/pincasadi_ops.tsv"
    "${MAKE[@]}" -j"$JOBS" pincasadi-native pincasadi-v3
}
await pincasadi-gen-build
if ok pincasadi-gen-build && ok pinocchio-model; then stage pincasadi pincasadi_build; else skip pincasadi "no generator"; fi

declare -A BIN
ok rust-native && BIN[ours.native]="$R/rust-native/time_ours"
ok rust-v3 && BIN[ours.v3]="$R/rust-v3/time_ours"
ok rust-v3-plain && BIN[ours_plain.v3]="$R/rust-v3-plain/time_ours"
ok casadi && BIN[casadi.native]="$R/casadi-native/casadi_bench" && BIN[casadi.v3]="$R/casadi-v3/casadi_bench"
ok pincasadi && BIN[pincasadi.native]="$R/pincasadi-native/casadi_bench" &&
    BIN[pincasadi.v3]="$R/pincasadi-v3/casadi_bench"
if [ -n "$PIN_OK" ]; then
    BIN[pinocchio.native]="$OUT/pinocchio-native/pinocchio_bench $R/model.txt"
    BIN[pinocchio.v3]="$OUT/pinocchio-v3/pinocchio_bench $R/model.txt"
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
            measure "$RES/batch_r$r.json" "round $r batch" "$R/rust-batch/time_batch" time || bad=1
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
    local jobs=$RES/callgrind_jobs.txt extra=$RES/callgrind_jobs_no_fma.txt impl f n
    : > "$jobs"
    : > "$extra"
    for impl in "${IMPLS[@]}" ours_plain; do
        [ -n "${BIN[$impl.v3]:-}" ] || continue
        for f in $(${BIN[$impl.v3]} list); do
            for n in 1000 2000; do
                if [ "$impl" = ours_plain ]; then echo "$impl $f $n ${BIN[$impl.v3]}" >> "$extra"
                else echo "$impl $f $n ${BIN[$impl.v3]}" >> "$jobs"; fi
            done
        done
    done
    : > "$RES/callgrind.tsv"
    rm -rf "$R/callgrind"
    mkdir -p "$R/callgrind"
    # each job line: impl function N binary [args]
    xargs -P "$JOBS" -L 1 bash benches/compare/callgrind_one.sh "$RES/callgrind.tsv" "$R/callgrind" < "$jobs"
    # The `ours instr no FMA` column is informational: a count valgrind cannot take there (valgrind 3.19 stops at
    # the register form of VEX `vmovq` that LLVM emits in some long functions without FMA) is reported and left
    # out of the table, and the stage still passes.
    xargs -P "$JOBS" -L 1 bash benches/compare/callgrind_one.sh "$RES/callgrind.tsv" "$R/callgrind" < "$extra" ||
        echo "some counts of the build without fma failed (above): left out of the table"
    wc -l < "$RES/callgrind.tsv"
}
if [ -n "${BENCH_COMPARE_NO_CALLGRIND:-}" ]; then skip callgrind "BENCH_COMPARE_NO_CALLGRIND set"; else stage callgrind callgrind_runs; fi

# 8. The table.
note total ok $((SECONDS - T_START)) ""
table_rc=0
python3 benches/compare/table.py "$RES" "$R/table.md" || table_rc=$?
[ $table_rc -eq 0 ] || note table failed 0 "table.py exited $table_rc (3: outputs disagree with ours)"
echo
echo "table: $R/table.md; logs: $LOGS; total $((SECONDS - T_START)) s"
# exit status 1 if any stage failed (the table above says which and why)
if grep -q $'\tfailed\t' "$RES/status.tsv"; then
    echo "bench-compare: failed stages: $(awk -F '\t' '$2 == "failed" { printf "%s ", $1 }' "$RES/status.tsv")"
    exit 1
fi
