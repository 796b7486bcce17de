#!/usr/bin/env bash
# Memory check of both FMU libraries: tests/valgrind/driver.c under valgrind memcheck, on the
# binaries of build/fmus/*.fmu. Exits non-zero on any definite or indirect leak, invalid access,
# use of uninitialized memory, or FMI call with an unexpected result.
#   tests/valgrind/run.sh [cycles|reload|all]   (default all)
#   cycles: CYCLES (100) cycles with PLANT_STEPS (200) / CONTROLLER_STEPS (20) steps each, both
#           libraries loaded once (see driver.c)
#   reload: RELOADS (3) loads and unloads of both libraries with a short run each
#   FMU_DIR (build/fmus): where the FMUs are
# Installs valgrind with apt-get if it is missing (CI), and fails loudly if it cannot.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
fmus="${FMU_DIR:-$root/build/fmus}"
mode="${1:-all}"

fail() { echo "tests/valgrind/run.sh: FAILED: $*" >&2; exit 2; }
case "$mode" in cycles|reload|all) ;; *) fail "unknown mode '$mode' (cycles, reload or all)" ;; esac

if ! command -v valgrind >/dev/null 2>&1; then
    echo "tests/valgrind/run.sh: valgrind not found, installing it (apt-get install -y valgrind)" >&2
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    { $sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq valgrind; } >&2 \
        || fail "valgrind is missing and could not be installed"
    command -v valgrind >/dev/null 2>&1 || fail "valgrind still missing after apt-get install"
fi
command -v gcc >/dev/null 2>&1 || fail "gcc is missing"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for fmu in BimanualPlant GannController; do
    [ -f "$fmus/$fmu.fmu" ] || fail "$fmus/$fmu.fmu missing: run ./run build"
    mkdir "$work/$fmu"
    if command -v unzip >/dev/null 2>&1; then
        unzip -q "$fmus/$fmu.fmu" -d "$work/$fmu"
    else
        python3 -m zipfile -e "$fmus/$fmu.fmu" "$work/$fmu"
    fi
done
gcc -std=c11 -O1 -g -Wall -Wextra -Werror -o "$work/driver" "$here/driver.c" -ldl -lm

memcheck() {
    echo "== valgrind: driver $1" >&2
    valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect \
        --errors-for-leak-kinds=definite,indirect --error-exitcode=1 --num-callers=30 \
        "$work/driver" "$1" "$work/BimanualPlant" "$work/GannController" "${@:2}"
}
status=0
if [ "$mode" != reload ]; then
    memcheck cycles "${CYCLES:-100}" "${PLANT_STEPS:-200}" "${CONTROLLER_STEPS:-20}" || status=1
fi
if [ "$mode" != cycles ]; then
    memcheck reload "${RELOADS:-3}" || status=1
fi
[ "$status" -eq 0 ] && echo "tests/valgrind/run.sh: $mode: no leak, no memory error" || echo "tests/valgrind/run.sh: $mode: FAILED" >&2
exit "$status"
