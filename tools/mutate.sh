#!/usr/bin/env bash
# Mutation testing: plants each bug of tools/mutants.txt, one at a time, in a scratch copy of the
# tree (build-mutate/tree), rebuilds it incrementally (build-mutate/build), runs the whole suite
# (ctest on lavapipe with validation on, as tools/test.sh does) and reports which bugs the suite
# missed. The repository itself is never written, and the scratch copy is put back after every
# mutant, on Ctrl-C too. Not part of CI: each mutant costs an incremental build plus the suite.
#
# usage: tools/mutate.sh [--mutants FILE] [--timeout SECONDS] [--jobs N] [--no-baseline] [ID...]
#   ID...            only these mutants (default: all, in file order)
#   --mutants FILE   default tools/mutants.txt
#   --timeout S      per mutant, for the suite (default 1800); a suite that times out counts as
#                    a kill (a hang is a failure a user would see)
#   --jobs N         ctest -j (default 2)
#   --no-baseline    skip the unmutated run (which must pass, or every mutant would look killed)
# Environment: MUTATE_DIR (default build-mutate) holds the tree, the build, logs/ and results.txt.
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

mutants=tools/mutants.txt
timeout_s=1800
jobs=2
baseline=1
ids=()
while [ $# -gt 0 ]; do
    case $1 in
        --mutants) mutants=$2; shift 2 ;;
        --timeout) timeout_s=$2; shift 2 ;;
        --jobs) jobs=$2; shift 2 ;;
        --no-baseline) baseline=0; shift ;;
        -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
        -*) echo "mutate: unknown flag $1" >&2; exit 2 ;;
        *) ids+=("$1"); shift ;;
    esac
done
mutants=$(realpath "$mutants")

work=$(realpath -m "${MUTATE_DIR:-build-mutate}")
tree=$work/tree
build=$work/build
logs=$work/logs
save=$work/planted.json  # the mutated file's original, while one is planted
helper=(python3 "$root/tools/mutate.py")
mkdir -p "$tree" "$logs"

# Whatever happens (a failed build, Ctrl-C, a kill), the planted mutant is taken out again.
restore() { "${helper[@]}" restore "$tree" "$save"; }
# run COMMAND...: in its own process group, waited for with `wait`, which a signal interrupts at
# once (bash runs no trap while a foreground command runs, and none at all when that command
# handles Ctrl-C itself, as ninja and ctest do); stop() then ends the whole group.
child=
exec 3>&2  # the trap runs inside run()'s redirections: its message goes to the real stderr
run() {
    setsid "$@" &
    child=$!
    wait "$child"
    local rc=$?
    child=
    return $rc
}
stop() {
    [ -n "$child" ] && kill -TERM -- "-$child" 2>/dev/null && wait "$child"
    restore
    echo "mutate: interrupted; $tree is restored" >&3
    exit 130
}
trap stop INT TERM
trap restore EXIT
restore  # a mutant left by a run that was killed with SIGKILL

bash tools/setup.sh
"${helper[@]}" sync "$root" "$tree" || exit 2
"${helper[@]}" check "$mutants" "$tree" || exit 2
list=$("${helper[@]}" list "$mutants" "${ids[@]}") || exit 2

# The build type of tools/build.sh without its debug information (-g): the same code, compiled
# and linked faster; one file per translation unit (no unity build), so that a mutant recompiles
# its file alone. Configured every run (quick on an existing tree), so an older tree gets it too.
cmake -S "$tree" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHADELAB_UNITY_BUILD=OFF \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -DNDEBUG" >"$logs/configure.log" 2>&1 ||
    { echo "mutate: cmake failed, see $logs/configure.log" >&2; exit 2; }

export VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
export VK_INSTANCE_LAYERS=VK_LAYER_KHRONOS_validation

# The slowest tests (seconds each) run last: a mutant that a fast test kills never waits for them.
slow='^LightCountLimits[.]EveryMethod'
# mutants_apply checks tools/mutants.txt against an unmutated tree: with a bug planted, that bug's
# original line is gone, so it fails for every mutant and would count as the kill (it did, for
# four mutants, until 2026-12-15). It is not run here; ctest runs it in CI.
skip='^mutants_apply$'

# suite LOG: builds, then runs every test; 0 = all passed, 1 = a test failed or timed out,
# 2 = the build failed. Stops at the first failure: one is enough to kill a mutant.
suite() {
    local log=$1 stage
    run cmake --build "$build" >"$log" 2>&1 || return 2
    for stage in fast slow; do
        local selection=(-E "$slow|$skip")
        [ $stage = slow ] && selection=(-R "$slow")
        # Without cost data ctest runs the tests in the order they are declared, not the slowest
        # (or last run's failures) first: the same order for every mutant.
        rm -f "$build/Testing/Temporary/CTestCostData.txt"
        run timeout -k 30 "$timeout_s" ctest --test-dir "$build" -j "$jobs" --timeout 600 --stop-on-failure \
            --output-on-failure "${selection[@]}" >>"$log" 2>&1 || return 1
    done
    return 0
}

start=$(date +%s)
if [ $baseline -eq 1 ]; then
    echo "mutate: baseline (unmutated tree) ..."
    suite "$logs/baseline.log"
    rc=$?
    if [ $rc -ne 0 ]; then
        echo "mutate: the unmutated suite fails (rc $rc); see $logs/baseline.log" >&2
        exit 2
    fi
    echo "mutate: baseline passes ($(( $(date +%s) - start )) s)"
fi

results=$work/results.txt
: >"$results"
killed=0 survived=0 stillborn=0 total=0
survivors=()
for id in $list; do
    t0=$(date +%s)
    "${helper[@]}" apply "$mutants" "$id" "$tree" "$save" || exit 2
    suite "$logs/$id.log"
    rc=$?
    restore
    case $rc in
        0) verdict=SURVIVED; survived=$((survived + 1)); survivors+=("$id") ;;
        1) verdict=killed; killed=$((killed + 1))
           # The first test that failed, for the record.
           failed=$(grep -m1 -oE '[0-9]+ - [^ ]+ \((Failed|Timeout|SEGFAULT|Subprocess aborted|Exception)' "$logs/$id.log")
           verdict="killed ($failed)" ;;
        *) verdict="did not build"; stillborn=$((stillborn + 1)) ;;
    esac
    [ $rc -ne 2 ] && total=$((total + 1))
    line="$id: $verdict [$(( $(date +%s) - t0 )) s] - $("${helper[@]}" describe "$mutants" "$id")"
    echo "$line" | tee -a "$results"
done
# Build the unmutated tree again so that build-mutate ends as the tree is.
run cmake --build "$build" >"$logs/final-build.log" 2>&1

echo
echo "mutation score: $killed killed of $total ($(( total ? 100 * killed / total : 0 ))%)," \
     "$survived survived, $stillborn did not build; $(( $(date +%s) - start )) s" | tee -a "$results"
[ ${#survivors[@]} -gt 0 ] && echo "survivors: ${survivors[*]}" | tee -a "$results"
echo "results: $results, logs: $logs/"
[ $survived -eq 0 ]
