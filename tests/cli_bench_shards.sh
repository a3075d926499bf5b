#!/usr/bin/env bash
# bench --shard K/N and --merge: a sweep run in 3 shards and merged gives the table of the sweep run
# once (all but timings and dates); bad --shard values and bad --merge inputs fail in one line and
# leave no output behind.
set -u
shadelab=$(realpath "$1")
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

# A shard's results.json tampered with: refused in one line naming the file (and the row and field
# where there is one), nothing written, nothing created beside --out or outside it.
# tampered NAME EXPECT PYTHON: $work/t is shard 3 with PYTHON applied to its results.json as `j`.
tampered() {
  local name=$1 expect=$2 code=$3
  rm -rf "$work/t" "$work/escape.png" "$work/bad"
  cp -r "$work/s3" "$work/t"
  python3 - "$work/t/results.json" "$code" <<'PY' || { echo "not ok - $name: the tampering failed"; failed=$((failed + 1)); return; }
import json, sys
path, code = sys.argv[1:]
j = json.load(open(path))
rows = j["configurations"]
exec(code)
open(path, "w").write(json.dumps(j) if not isinstance(j, str) else j)
PY
  check "$name" fails_in_one_line "$expect" "$work/bad" --merge "$work/s1" "$work/s2" "$work/t" --no-report --out "$work/bad"
  check "$name: nothing outside --out" test ! -e "$work/escape.png"
}
tampered "a shard count of 0" "t/results.json: parameters.shard.count: is 0" 'j["parameters"]["shard"]["count"] = 0'
tampered "a shard count of 2^40" "parameters.shard.count: is 1099511627776" 'j["parameters"]["shard"]["count"] = 2**40'
tampered "a shard index above its count" "parameters.shard.index: is 4" 'j["parameters"]["shard"]["index"] = 4'
tampered "a sweep size of 0" "parameters.sweep_size: is 0" 'j["parameters"]["sweep_size"] = 0'
for bad in '"../escape.png"' '"/etc/hostname"' '""' '"."' '"images"' '"images/"' '"images/../../escape.png"' '"images/.."' '7'; do
  tampered "image $bad" "configurations\[0\] (.*).image: is $bad" "rows[0][\"image\"] = json.loads('$bad')"
done
tampered "an error map outside images/" "error_map: is \"../escape.png\"" 'rows[-1]["error_map"] = "../escape.png"'
tampered "a truth image outside images/" "truth_image: is \"/etc/hostname\"" 'rows[-1]["truth_image"] = "/etc/hostname"'
tampered "a fractional index" "index: is 2.5" 'rows[0]["index"] = 2.5'
tampered "a negative index" "index: is -1" 'rows[0]["index"] = -1'
tampered "an index past the sweep" "is not below the sweep's size" 'rows[0]["index"] = j["parameters"]["sweep_size"] + 2'
tampered "an extra column" "has the field \"extra\"" 'rows[0]["extra"] = 1'
tampered "a missing column" "lacks the field \"rmse\"" 'del rows[0]["rmse"]'
tampered "two rows with one id" "id: \"$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["configurations"][0]["id"])' "$work/s3/results.json")\" is also" \
  'rows.append(dict(rows[0])); rows[-1]["index"] = 0'
sweep_size=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["parameters"]["sweep_size"])' "$work/s3/results.json")
tampered "a shard with a row missing" "the shards hold $((sweep_size - 1)) of the sweep's $sweep_size configurations" 'rows.pop()'
tampered "two rows with one index" "index: .* is also configurations\[0\]" 'rows.append(dict(rows[0])); rows[-1]["id"] = "other"'
tampered "a string where a number goes" "configurations\[0\] (.*).lights: is \"many\", not a whole number" 'rows[0]["lights"] = "many"'
tampered "a pass time that is not one" "total_ms: is 3, not" 'rows[0]["total_ms"] = 3'
tampered "a NaN-like string" "rmse: is \"NaN\", not a finite number" 'rows[0]["rmse"] = "NaN"'
tampered "other csv_columns" "csv_columns: are not this shadelab's" 'j["csv_columns"] = j["csv_columns"][:-1]'
tampered "no machine" "machine: missing" 'del j["machine"]'
tampered "a machine without a commit" "machine: lacks \"commit\"" 'del j["machine"]["commit"]'
tampered "another commit" "made by commit 0000000, .*s1/results.json by " 'j["machine"]["commit"] = "0000000"'
tampered "other contents of a scene file" "the contents of assets/many_lights.json (fnv1a64:.* against fnv1a64:0000000000000000) differ from .*s1/results.json" \
  'j["sources"][1]["files"][0]["hash"] = "fnv1a64:0000000000000000"'
tampered "no sources" "records no sources" 'del j["sources"]'
tampered "a field nested 200000 deep (a parser or dump that recurses overflows the stack)" \
  "nest deeper than 256 levels" 'rows[0]["lights"] = "NEST"; j = json.dumps(j).replace("\"NEST\"", "[" * 200000 + "]" * 200000)'
tampered "not an object" "not a shadelab bench results.json" 'j = "[1, 2]"'
tampered "a top-level null" "not a shadelab bench results.json" 'j = "null"'

# An image that is a link: not followed, not copied.
rm -rf "$work/t" "$work/bad"
cp -r "$work/s3" "$work/t"
image=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["configurations"][0]["image"])' "$work/t/results.json")
rm "$work/t/$image"
ln -s /etc/hostname "$work/t/$image"
check "an image that is a link" fails_in_one_line "is not a regular file (a link is not followed)" "$work/bad" \
  --merge "$work/s1" "$work/s2" "$work/t" --no-report --out "$work/bad"
rm -rf "$work/t/images"
mkdir -p "$work/elsewhere"
cp -r "$work/s3/images" "$work/elsewhere/"
ln -s "$work/elsewhere/images" "$work/t/images"
check "an images/ that is a link" fails_in_one_line "is missing or a link" "$work/bad" \
  --merge "$work/s1" "$work/s2" "$work/t" --no-report --out "$work/bad"

# Another device: merged, and said (results.json's machine.differs and a warning), not hidden.
rm -rf "$work/t" "$work/differs"
cp -r "$work/s3" "$work/t"
python3 - "$work/t/results.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["machine"]["device"] = "Another GPU"
json.dump(j, open(sys.argv[1], "w"))
PY
merges_and_says_so() {
  "$shadelab" bench --merge "$work/s1" "$work/s2" "$work/t" --no-report --out "$work/differs" 2>"$work/err" || { cat "$work/err"; return 1; }
  grep -q "warning: shards ran on different machines.*3/3 ran on device Another GPU" "$work/err" || { cat "$work/err"; return 1; }
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1]))["machine"]["differs"]; sys.exit(0 if d and "Another GPU" in d else 1)' \
    "$work/differs/results.json"
}
check "shards of two devices merge, and say so" merges_and_says_so

# compare: why it fails when the two share no configuration.
python3 - "$work/s1/results.json" "$work/t/results.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
for r in j["configurations"]: r["id"] = "renamed/" + r["id"]
json.dump(j, open(sys.argv[2], "w"))
PY
compare_says_why() {
  if "$shadelab" bench --compare "$work/s1/results.json" "$work/t/results.json" >/dev/null 2>"$work/err"; then return 1; fi
  grep -q "no configuration id of .*t/results.json is in .*s1/results.json" "$work/err" || { cat "$work/err"; return 1; }
}
check "--compare with nothing in common says why" compare_says_why
python3 - "$work/t/results.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["configurations"][0]["lights"] = "x"
json.dump(j, open(sys.argv[1], "w"))
PY
check "--compare of a tampered file names the row and field" fails_in_one_line \
  't/results.json: configurations\[0\] (renamed/.*).lights: is "x"' "$work/bad" \
  --compare "$work/s1/results.json" "$work/t/results.json"

# The same value twice in a list would make two rows of one id.
for flag in "--lights 16,16" "--error 0.05,0.05" "--tessellation 8,8" "--cutoff 0,0" "--methods flat,flat" \
  "--scenes default,default"; do
  check "$flag is refused" fails_in_one_line "is given twice" "$work/bad" --quick --no-report $flag --out "$work/bad"
done

# The report runs with an argument vector, never a shell: an --out holding quotes and a ';' reaches
# the interpreter as one argument, and runs nothing. A report that fails says so in words, and that
# the results were written. (SHADELAB_REPORT_PYTHON: a stand-in interpreter that records its
# arguments and exits 3.)
cat >"$work/fake-python" <<'SH'
#!/usr/bin/env bash
printf '%s\n' "$#" "$@" >"$FAKE_PYTHON_LOG"
exit 3
SH
chmod +x "$work/fake-python"
report_by_argv() {
  local out="$work/x';touch INJECTED;'"
  (cd "$work" && FAKE_PYTHON_LOG="$work/argv.txt" SHADELAB_REPORT_PYTHON="$work/fake-python" \
    "$shadelab" bench --merge "$work/s1" "$work/s2" "$work/s3" --out "$out" >/dev/null 2>"$work/err")
  local rc=$?
  [ $rc -ne 0 ] || { echo "exit status 0 though the report failed"; return 1; }
  [ ! -e "$work/INJECTED" ] || { echo "the --out ran a command"; return 1; }
  [ "$(sed -n 1p "$work/argv.txt")" = 2 ] && [ "$(sed -n 3p "$work/argv.txt")" = "$out" ] ||
    { echo "the interpreter got: $(paste -sd'|' "$work/argv.txt")"; return 1; }
  grep -q "wrote .*/results.csv and results.json, but tools/report.py exited with status 3" "$work/err" ||
    { echo "stderr: $(cat "$work/err")"; return 1; }
  [ -f "$out/results.json" ] || { echo "results.json missing"; return 1; }
}
check "the report: an argument vector, its failure in words" report_by_argv
finish
