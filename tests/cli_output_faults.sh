#!/usr/bin/env bash
# Faults while `shadelab render` replaces an --out folder: kill -9 at each stage, failed renames
# (injected through the test-only SHADELAB_TEST_COMMIT_FAULT of src/io/output_dir.cpp), a full
# filesystem, two runs at once, user folders named like shadelab's own. After each, --out holds
# the old output or the new one, complete and from one run: never neither, never a mix.
#
# Small images, one light and no validation layer keep it fast: validation is cli_render's job,
# here only the files matter.
#
# usage: cli_output_faults.sh SHADELAB
set -u

if [ $# -ne 1 ]; then
    echo "usage: $0 SHADELAB" >&2
    exit 2
fi
shadelab=$1
unset VK_INSTANCE_LAYERS

work=$(mktemp -d "${TMPDIR:-/tmp}/shadelab_cli_output_faults.XXXXXX") || exit 2
mnt=""
cleanup() {
    [ -n "$mnt" ] && umount "$mnt"
    rm -rf "$work"
}
trap cleanup EXIT
err="$work/stderr.txt"

. "$(dirname "$0")/cli_common.sh"  # check, finish

# render OUT WxH [ARGS...]: a render that must succeed.
render() {
    local out=$1 size=$2
    shift 2
    timeout -k 10 120 "$shadelab" render --lights 1 --size "$size" "$@" --out "$out" >/dev/null 2>"$err" </dev/null
    local rc=$?
    [ $rc -eq 0 ] && return 0
    echo "exit status $rc: $(tail -n 1 "$err")"
    return 1
}

# fails OUT NEEDLE WxH [ARGS...]: a render that must fail cleanly: exit status 1..123, the last
# line on stderr (the error; a progress line may come before it) holding NEEDLE.
fails() {
    local out=$1 needle=$2 size=$3
    shift 3
    timeout -k 10 120 "$shadelab" render --lights 1 --size "$size" "$@" --out "$out" >/dev/null 2>"$err" </dev/null
    local rc=$?
    if [ $rc -eq 0 ] || [ $rc -ge 124 ]; then
        echo "exit status $rc, expected a failure: $(tail -n 1 "$err")"
        return 1
    fi
    if ! tail -n 1 "$err" | grep -qF -- "$needle"; then
        echo "the error does not name '$needle': $(paste -sd'|' "$err")"
        return 1
    fi
}

# refused OUT NEEDLE WxH [ARGS...]: like fails, and refused before rendering: stderr is one line.
refused() {
    fails "$@" || return 1
    [ "$(wc -l <"$err")" -eq 1 ] && return 0
    echo "stderr is not one line: $(paste -sd'|' "$err")"
    return 1
}

# complete DIR WxH: DIR holds every contract file as a non-empty regular file, nothing else but
# shadelab's marker, and all five files are of one render: each says WxH, and the JSON parses.
complete() {
    python3 - "$1" "$2" <<'EOF'
import json, os, struct, sys
d, size = sys.argv[1], sys.argv[2]
want = tuple(int(v) for v in size.split("x"))
names = ["color.exr", "aov.exr", "color.png", "scene.json", "timings.json"]
if not os.path.isdir(d):
    sys.exit(f"{d}: no such folder")
extra = sorted(set(os.listdir(d)) - set(names) - {".shadelab-output"})
if extra:
    sys.exit(f"{d}: holds {extra}")
for n in names:
    p = os.path.join(d, n)
    if os.path.islink(p) or not os.path.isfile(p) or os.path.getsize(p) == 0:
        sys.exit(f"{p}: missing or empty")
def exr_size(p):
    data = open(p, "rb").read()
    key = b"dataWindow\0box2i\0"
    at = data.index(key) + len(key) + 4
    x0, y0, x1, y1 = struct.unpack_from("<4i", data, at)
    return (x1 - x0 + 1, y1 - y0 + 1)
png = open(os.path.join(d, "color.png"), "rb").read(24)
t = json.load(open(os.path.join(d, "timings.json")))
s = json.load(open(os.path.join(d, "scene.json")))
sizes = {
    "color.exr": exr_size(os.path.join(d, "color.exr")),
    "aov.exr": exr_size(os.path.join(d, "aov.exr")),
    "color.png": struct.unpack(">II", png[16:24]),
    "timings.json": (t["width"], t["height"]),
    "scene.json": tuple(s["camera"]["size"]),
}
wrong = {n: v for n, v in sizes.items() if tuple(v) != want}
if wrong:
    sys.exit(f"{d}: expected {size}, got {wrong}")
EOF
}

# clean DIR: nothing named DIR.shadelab-* (staging, old output, lock) is left beside DIR.
clean() {
    local left
    left=$(compgen -G "$1.shadelab-*")
    [ -z "$left" ] && return 0
    echo "left behind: $left"
    return 1
}

# complete_but_notes DIR: DIR is the old 64x36 output and the user's notes.txt.
complete_but_notes() {
    [ "$(cat "$1/notes.txt")" = "mine" ] || { echo "notes.txt changed"; return 1; }
    mkdir -p "$work/without-notes" && cp "$1"/* "$1"/.shadelab-output "$work/without-notes/" 2>/dev/null
    rm -f "$work/without-notes/notes.txt"
    complete "$work/without-notes" 64x36
}

# whole DIR WxH: DIR is complete and nothing is left beside it.
whole() { complete "$1" "$2" && clean "$1"; }

# with_fault FAULT COMMAND...: COMMAND with the test-only fault injection of the commit set.
with_fault() {
    local fault=$1
    shift
    SHADELAB_TEST_COMMIT_FAULT=$fault "$@"
}

# kill_when GLOB COMMAND...: runs COMMAND and kills it with SIGKILL the moment a path matches
# GLOB; fails when COMMAND ends first, so the stage was not reached.
kill_when() {
    python3 - "$@" <<'EOF'
import glob, signal, subprocess, sys, time
pattern, command = sys.argv[1], sys.argv[2:]
process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
while process.poll() is None:
    if glob.glob(pattern):
        process.send_signal(signal.SIGKILL)
        process.wait()
        sys.exit(0)
    time.sleep(0.001)  # the stage may last only milliseconds
sys.exit(f"exit status {process.returncode} before {pattern} appeared")
EOF
}

# wait_for GLOB PID: returns once a path matches GLOB, fails when PID ends first.
wait_for() {
    while ! compgen -G "$1" >/dev/null; do
        kill -0 "$2" 2>/dev/null || { echo "process $2 ended before $1 appeared"; return 1; }
        sleep 0.01
    done
}

out="$work/out"
new_render=("$shadelab" render --lights 1 --size 80x45 --out "$out")

check "render into a new --out (64x36)" render "$out" 64x36
check "  complete (64x36), nothing beside it" whole "$out" 64x36

# kill -9 at each stage: the old output stays, whole.
check "kill -9 once the staging folder exists, before any file" kill_when "$out.shadelab-partial*" "${new_render[@]}"
check "  old output complete (64x36)" complete "$out" 64x36
check "kill -9 while color.exr is written" kill_when "$out.shadelab-partial*/color.exr*" \
    "$shadelab" render --lights 1 --size 320x180 --out "$out"
check "  old output complete (64x36)" complete "$out" 64x36

# Failed renames (EIO injected): the run fails naming the error, the old output is back in place,
# and the killed runs' staging folders are gone (dead owners, lock free).
check "EIO moving the old output aside fails the run" \
    with_fault aside-eio fails "$out" "Input/output error" 80x45
check "  old output complete (64x36), nothing beside it" whole "$out" 64x36
check "EIO moving the new output into place fails the run" \
    with_fault commit-eio fails "$out" "Input/output error" 80x45
check "  old output complete (64x36), nothing beside it" whole "$out" 64x36

# kill -9 between the two renames: the old output waits aside, and the next run puts it back,
# even one that fails after claiming the folder.
{ SHADELAB_TEST_COMMIT_FAULT=kill-between-renames "${new_render[@]}" >/dev/null 2>&1 </dev/null; } 2>/dev/null
rc=$?  # (the braces keep bash's "Killed" notice out of the log)
check "kill -9 between the renames (exit status $rc, expected 137)" test $rc -eq 137
check "  the old output waits whole at .shadelab-old" complete "$out.shadelab-old" 64x36
check "the next run (--device no-such-gpu, failing) puts the old output back" \
    fails "$out" no-such-gpu 64x36 --device no-such-gpu
check "  old output complete (64x36), nothing beside it" whole "$out" 64x36

# Two runs at once into one --out: the second is refused at once, the first commits whole.
"${new_render[@]}" >/dev/null 2>"$work/first.txt" </dev/null &
first=$!
check "first run has claimed --out" wait_for "$out.shadelab-partial*" $first
check "second run into the same --out is refused" refused "$out" "another shadelab run" 64x36
wait $first
rc=$?
check "first run succeeds (exit status $rc)" test $rc -eq 0
check "  its output complete (80x45), nothing beside it" whole "$out" 80x45

# A full filesystem: a small tmpfs, where the test may mount one.
small="$work/small"
mkdir "$small"
if mount -t tmpfs -o size=256k shadelab-test "$small" 2>/dev/null; then
    mnt=$small
    check "render into a 256 KiB tmpfs (64x36)" render "$small/out" 64x36
    check "a render too large for it fails" fails "$small/out" "No space left on device" 320x180
    check "  old output complete (64x36), nothing beside it" \
        whole "$small/out" 64x36
    check "a first render too large for it fails" fails "$small/first" "No space left on device" 320x180
    check "  and leaves nothing" bash -c "[ -z \"\$(ls -A '$small' | grep -vx out)\" ] || ls -A '$small'"
else
    echo "ok - # SKIP full filesystem: cannot mount a tmpfs here (needs root and mount permission)"
fi

# A user's folders named like shadelab's own are never deleted.
user="$work/user"
mkdir "$user.shadelab-old" "$user.shadelab-partial-mine"
echo "my thesis" >"$user.shadelab-old/thesis.txt"
echo "my thesis" >"$user.shadelab-partial-mine/thesis.txt"
check "a user's folder at --out's .shadelab-old is refused" refused "$user" "$user.shadelab-old" 64x36
rm -r "$user.shadelab-old"
check "a user's folder at .shadelab-partial-mine is no obstacle" render "$user" 64x36
check "  output complete (64x36)" complete "$user" 64x36
check "  the user's .shadelab-partial-mine is intact" \
    test "$(cat "$user.shadelab-partial-mine/thesis.txt" 2>&1)" = "my thesis"

# A run killed between creating its staging folder and marking it leaves an empty, unmarked folder:
# the next run removes it (an empty folder holds nothing of anyone's).
mkdir "$user.shadelab-partial-99999-0badf00d"
check "an empty unmarked staging folder of a killed run" render "$user" 64x36
check "  is removed by the next run" test ! -e "$user.shadelab-partial-99999-0badf00d"

# A killed run's marked staging folder whose pid now names a live process (the kernel reuses pids
# and thread ids): the lock, not the pid, says its run is dead, and the next run removes it.
mkdir "$user.shadelab-partial-$$-0badcafe"
echo "pid $$" >"$user.shadelab-partial-$$-0badcafe/.shadelab-output"
echo "half an image" >"$user.shadelab-partial-$$-0badcafe/color.exr"
check "a killed run's staging folder whose pid is alive again" render "$user" 64x36
check "  is removed by the next run" test ! -e "$user.shadelab-partial-$$-0badcafe"

# A link (even a dangling one) at the lock file's name is not followed: refused, its target not made.
ln -s "$work/lock-target" "$work/linked.shadelab-lock"
check "a link at --out's lock file is refused" refused "$work/linked" "is a link, which shadelab does not follow" 64x36
check "  its target was not created" test ! -e "$work/lock-target"

# A run that fails after claiming --out removes the parent folders it created for it.
check "a failing run into a new --out three folders deep" fails "$work/made/for/it/out" no-such-gpu 64x36 \
    --device no-such-gpu
check "  leaves none of the three" test ! -e "$work/made"

# A file put into --out during the run: the finished output is not thrown away but kept, named.
dropped="$work/dropped"
check "a first render into --out" render "$dropped" 64x36
"$shadelab" render --lights 1 --size 640x360 --out "$dropped" >/dev/null 2>"$work/dropped.txt" </dev/null &
running=$!
check "a second run has claimed --out" wait_for "$dropped.shadelab-partial*" $running
echo "mine" >"$dropped/notes.txt"
wait $running
rc=$?
check "  it fails (exit status $rc), as --out now holds a user's file" test $rc -ne 0
kept=$(sed -n 's/.*the finished output is kept in \(.*\))$/\1/p' "$work/dropped.txt")
check "  and names where its finished output is kept" test -n "$kept"
check "  which is complete (640x360)" complete "$kept" 640x360
check "  the user's file and the old output stay" complete_but_notes "$dropped"

# SIGINT and SIGTERM during a bench: the staging folder and the lock file go with the run.
# signal_when GLOB SIGNAL COMMAND...: sends SIGNAL once GLOB matches; succeeds when COMMAND then
# ends by that signal.
signal_when() {
    python3 - "$@" <<'EOF'
import glob, signal, subprocess, sys, time
pattern, name, command = sys.argv[1], sys.argv[2], sys.argv[3:]
sig = getattr(signal, name)
process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
while process.poll() is None and not glob.glob(pattern):
    time.sleep(0.005)
if process.poll() is not None:
    sys.exit(f"exit status {process.returncode} before {pattern} appeared")
process.send_signal(sig)
rc = process.wait(timeout=60)
if rc != -sig:
    sys.exit(f"exit status {rc}, expected to end by {name}")
EOF
}
for sig in SIGINT SIGTERM; do
    bench_out="$work/bench-$sig"
    check "$sig during a bench ends it" signal_when "$bench_out.shadelab-partial*/images/*" $sig \
        "$shadelab" bench --quick --no-report --out "$bench_out"
    check "  and leaves nothing beside --out" clean "$bench_out"
    check "  nor --out" test ! -e "$bench_out"
done

finish
