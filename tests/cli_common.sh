# Sourced by the command-line tests: `check NAME COMMAND...` runs COMMAND and counts it; `finish`
# prints the closing line and exits non-zero when any check failed.
passed=0
failed=0
# A script split over several ctest tests that run side by side takes a part "K/N": it then runs
# every N-th check from the K-th (the checks must not depend on each other's files).
part_k=1
part_n=1
check_index=0
check_part() {
    [[ $1 =~ ^([0-9]+)/([0-9]+)$ ]] && ((BASH_REMATCH[1] >= 1 && BASH_REMATCH[1] <= BASH_REMATCH[2])) ||
        { echo "not a part K/N: $1" >&2; exit 2; }
    part_k=${BASH_REMATCH[1]}
    part_n=${BASH_REMATCH[2]}
}

# check NAME COMMAND...: ok when COMMAND succeeds; otherwise the reason is its last output line.
check() {
    check_index=$((check_index + 1))
    (((check_index - 1) % part_n == part_k - 1)) || return 0
    local name=$1
    shift
    local output
    if output=$("$@" 2>&1); then
        echo "ok - $name"
        passed=$((passed + 1))
    else
        echo "not ok - $name: $(printf '%s\n' "$output" | tail -n 1)"
        failed=$((failed + 1))
    fi
}

finish() {
    echo "$passed passed, $failed failed"
    [ $failed -eq 0 ]
    exit
}
