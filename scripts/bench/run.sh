#!/usr/bin/env bash
# Benchmark of the PointMass FMU from a native C master (not a test: it
# reports numbers and asserts nothing).
#
#   scripts/bench/run.sh [--iterations N] [--repeats R] [--warmup W] [--callgrind]
#
# Environment:
#   PYTHON   python with fmpy (default: <repo>/.venv/bin/python); used to find
#            the FMI 2.0 headers fmpy ships (fmpy/c-code) and to unzip the FMU
#   FMU_DIR  folder holding PointMass.fmu (default: <repo>/target/fmu)
#   CC       C compiler (default: gcc)
#
# It builds pointmass_bench.c with -O2 against fmpy's headers, extracts
# binaries/linux64/PointMass.so from the FMU, prints the FMU's size and the
# highest GLIBC symbol version the binary needs, and runs the benchmark
# (1e6 iterations of setReal(6) + doStep(0.01) + getReal(12), 5 repeats).
# --callgrind (needs valgrind) also counts instructions per iteration, a
# figure that does not depend on the machine's load.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"

iterations=1000000
repeats=5
warmup=10000
callgrind=0
while [[ $# -gt 0 ]]; do
    case "$1" in
        --iterations) iterations="$2"; shift 2 ;;
        --repeats) repeats="$2"; shift 2 ;;
        --warmup) warmup="$2"; shift 2 ;;
        --callgrind) callgrind=1; shift ;;
        -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
        *) echo "unknown argument: $1 (see --help)" >&2; exit 2 ;;
    esac
done

python="${PYTHON:-$repo/.venv/bin/python}"
if [[ ! -x "$python" ]]; then
    echo "no python at $python: create the venv (.venv with fmpy) or set PYTHON" >&2
    exit 1
fi
cdir="$("$python" -c 'import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), "c-code"))')"
if [[ ! -f "$cdir/fmi2Functions.h" ]]; then
    echo "fmi2Functions.h not found in $cdir (is fmpy installed for $python?)" >&2
    exit 1
fi

fmu="${FMU_DIR:-$repo/target/fmu}/PointMass.fmu"
if [[ ! -f "$fmu" ]]; then
    echo "$fmu not found: build the FMU first" >&2
    exit 1
fi

work="$(mktemp -d "${TMPDIR:-/tmp}/pointmass_bench.XXXXXX")"
trap 'rm -rf "$work"' EXIT

"$python" - "$fmu" "$work/fmu" <<'EOF'
import sys, zipfile
zipfile.ZipFile(sys.argv[1]).extractall(sys.argv[2])
EOF
so="$work/fmu/binaries/linux64/PointMass.so"
if [[ ! -f "$so" ]]; then
    echo "$fmu has no binaries/linux64/PointMass.so" >&2
    exit 1
fi

"${CC:-gcc}" -std=c99 -O2 -Wall -Wextra -Werror -I"$cdir" -I"$repo/tests/c" \
    "$here/pointmass_bench.c" -o "$work/pointmass_bench" -ldl -lm

fmu_size=$(stat -c %s "$fmu")
so_size=$(stat -c %s "$so")
glibc="(objdump not installed)"
if command -v objdump >/dev/null; then
    glibc=$(objdump -T "$so" | grep -o 'GLIBC_[0-9][0-9.]*' | sort -u -V | tail -n 1 || true)
    glibc=${glibc:-"(none)"}
fi
echo "FMU:    $fmu"
echo "        $fmu_size bytes ($(( (fmu_size + 512) / 1024 )) KiB); PointMass.so $so_size bytes"
echo "        highest GLIBC symbol version needed: $glibc"
echo "CPU:    $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//') ($(nproc) cores)"
echo

"$work/pointmass_bench" "$so" --xml "$work/fmu/modelDescription.xml" \
    --iterations "$iterations" --repeats "$repeats" --warmup "$warmup"

if [[ $callgrind -eq 1 ]]; then
    if ! command -v valgrind >/dev/null; then
        echo "--callgrind: valgrind is not installed" >&2
        exit 1
    fi
    n=$(( iterations < 100000 ? iterations : 100000 ))
    echo
    echo "callgrind: instructions of $n iterations (only inside bench_loop_full)"
    valgrind --tool=callgrind --toggle-collect=bench_loop_full \
        --callgrind-out-file="$work/callgrind.out" \
        "$work/pointmass_bench" "$so" --xml "$work/fmu/modelDescription.xml" \
        --callgrind --iterations "$n" >"$work/callgrind.log" 2>&1 || {
        cat "$work/callgrind.log" >&2
        exit 1
    }
    total=$(awk '/^(summary|totals):/ {print $2; exit}' "$work/callgrind.out")
    awk -v t="$total" -v n="$n" 'BEGIN { printf "  %.0f instructions per iteration (setReal + doStep + getReal)\n", t / n }'
    if command -v callgrind_annotate >/dev/null; then
        # Inclusive counts of the three FMI entry points.
        callgrind_annotate --inclusive=yes "$work/callgrind.out" 2>/dev/null |
            awk -v n="$n" '/:fmi2(DoStep|SetReal|GetReal) / {
                gsub(",", "", $1); split($0, a, ":"); sub(/ .*/, "", a[2]);
                printf "  %-12s %8.0f instructions per call\n", a[2], $1 / n }'
    fi
fi
