#!/usr/bin/env bash
# One instruction count for benches/compare/run.sh:
#   callgrind_one.sh RESULT_TSV WORK_DIR IMPL FUNCTION N BINARY [ARGS...]
# runs `BINARY [ARGS...] count FUNCTION N` under callgrind and appends
# "IMPL FUNCTION N Ir Ir_libm" (tab-separated) to RESULT_TSV, where Ir is the whole run's instruction
# count and Ir_libm the part spent in the maths library (glibc's libm.so, whose lines callgrind_annotate
# names by source file under ./math/, or the Rust libm crate).
set -euo pipefail
tsv=$1 work=$2 impl=$3 f=$4 n=$5
shift 5
out=$work/$impl.$f.$n.callgrind
log=$out.log
rc=0
valgrind --tool=callgrind --callgrind-out-file="$out" "$@" count "$f" "$n" > /dev/null 2> "$log" || rc=$?
ir=$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' "$log")
if [ $rc -ne 0 ] || [ -z "$ir" ]; then
    # valgrind's own diagnosis (e.g. "unhandled instruction bytes", "Illegal opcode") and its exit status
    why=$(grep -m 1 -E 'unhandled instruction|Illegal|signal|error' "$log" || tail -n 1 "$log")
    echo "callgrind failed: $impl $f $n ($*): exit $rc: $why" >&2
    rm -f "$out"
    exit 1
fi
rm -f "$log"
lm=$(callgrind_annotate --threshold=100 "$out" 2>/dev/null |
    awk '/\.\/math\/|libm\.so|libm::/ { gsub(/,/, "", $1); s += $1 } END { print s + 0 }')
rm -f "$out"
printf '%s\t%s\t%s\t%s\t%s\n' "$impl" "$f" "$n" "$ir" "$lm" >> "$tsv"
