# Sourced by the command-line tests: `check NAME COMMAND...` runs COMMAND and counts it; `finish`
# prints the closing line and exits non-zero when any check failed.
passed=0
failed=0

# check NAME COMMAND...: ok when COMMAND succeeds; otherwise the reason is its last output line.
check() {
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
