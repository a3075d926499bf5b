#!/usr/bin/env bash
# bench --shard K/N and --merge: a sweep run in 3 shards and merged gives the table of the sweep run
# once (all but timings and dates); bad --shard values and bad --merge inputs fail in one line and
# leave no output behind.
set -u
shadelab=$1
here=$(cd "$(dirname "$0")" && pwd)
source "$here/cli_common.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run_ok() { "$shadelab" bench --quick --no-report "$@" 2>"$work/stderr" >/dev/null || { cat "$work/stderr"; return 1; }; }
check "the sweep in one run" run_ok --out "$work/one"
for k in 1 2 3; do check "shard $k/3" run_ok --shard "$k/3" --out "$work/s$k"; done
check "--merge of the 3 shards" "$shadelab" bench --merge "$work/s1" "$work/s2" "$work/s3" --no-report --out "$work/merged"

same_table() {
  python3 - "$work/one" "$work/merged" <<'PY'
import csv, json, os, sys
one, merged = sys.argv[1:]
# What depends on the clock, not on the sweep: pass times and what is derived from them.
timed = lambda k: k.endswith("_ms") or k in ("total_ms_min", "total_ms_max", "evaluations_per_s", "ceiling_fraction")
def table(d):
    rows = list(csv.DictReader(open(os.path.join(d, "results.csv"))))
    return [{k: v for k, v in r.items() if not timed(k)} for r in rows]
def configs(d):
    j = json.load(open(os.path.join(d, "results.json")))
    return j["parameters"], j["csv_columns"], [{k: v for k, v in c.items() if not timed(k)} for c in j["configurations"]]
a, b = table(one), table(merged)
if len(a) != len(b) or not a: sys.exit(f"{len(a)} rows against {len(b)}")
for x, y in zip(a, b):
    if x != y: sys.exit(f"{x['id']}: " + ", ".join(f"{k}: {x[k]} / {y.get(k)}" for k in x if x[k] != y.get(k)))
if configs(one) != configs(merged): sys.exit("results.json differs beyond the timings")
for r in b:
    for key in ("image", "error_map", "truth_image"):
        if not os.path.isfile(os.path.join(merged, r[key])): sys.exit(f"{r[key]} missing in the merged folder")
PY
}
check "the merged table is the one-run table (but for timings)" same_table

# one line on stderr, a non-zero exit, no output folder
fails_in_one_line() {
  local expect=$1 out=$2
  shift 2
  if "$shadelab" bench "$@" >/dev/null 2>"$work/err"; then echo "succeeded"; return 1; fi
  [ "$(wc -l <"$work/err")" -eq 1 ] || { echo "stderr: $(cat "$work/err")"; return 1; }
  grep -q -- "$expect" "$work/err" || { echo "stderr lacks '$expect': $(cat "$work/err")"; return 1; }
  [ ! -e "$out" ] || { echo "$out was written"; return 1; }
}
for bad in 0/3 4/3 junk 1/0 2/ /3 -1/3 1/3/3; do
  check "--shard $bad is refused" fails_in_one_line "--shard" "$work/bad" --quick --no-report --shard "$bad" --out "$work/bad"
done
check "--merge of a missing folder" fails_in_one_line "$work/nowhere/results.json: cannot read" "$work/bad" \
  --merge "$work/s1" "$work/nowhere" --no-report --out "$work/bad"
check "--merge with a shard missing" fails_in_one_line "shard 3/3 missing" "$work/bad" \
  --merge "$work/s1" "$work/s2" --no-report --out "$work/bad"
check "--merge with a shard twice" fails_in_one_line "shard 2 also given" "$work/bad" \
  --merge "$work/s1" "$work/s2" "$work/s2" --no-report --out "$work/bad"
check "--merge of a whole run" fails_in_one_line "not a shard" "$work/bad" \
  --merge "$work/one" "$work/s2" --no-report --out "$work/bad"
mkdir -p "$work/other"
cp -r "$work/s3/images" "$work/other/"
python3 - "$work/s3/results.json" "$work/other/results.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["parameters"]["frames"] = 5  # a shard of another sweep
json.dump(j, open(sys.argv[2], "w"))
PY
check "--merge of a shard of another sweep" fails_in_one_line "parameters.frames differs" "$work/bad" \
  --merge "$work/s1" "$work/s2" "$work/other" --no-report --out "$work/bad"
echo "{" > "$work/other/results.json"
check "--merge of a malformed results.json" fails_in_one_line "other/results.json: not JSON" "$work/bad" \
  --merge "$work/s1" "$work/s2" "$work/other" --no-report --out "$work/bad"
finish
