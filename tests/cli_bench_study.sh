# Sourced by the tests of bench's studies (cli_bench_area.sh, cli_bench_scale.sh), which set
# $shadelab, $source_dir, $work and $failed.

# refuse NAME EXPECTED-TEXT ARGS...: `shadelab bench ARGS` exits 2 with one line naming the
# problem, and writes no output folder.
refuse() {
  local name=$1 text=$2; shift 2
  "$shadelab" bench "$@" --out "$work/refused" 2>"$work/err" >/dev/null
  local rc=$?
  if [ $rc -eq 2 ] && grep -q -- "$text" "$work/err" && [ "$(wc -l <"$work/err")" -eq 1 ] && [ ! -e "$work/refused" ]; then
    echo "ok - $name"
  else
    echo "not ok - $name (exit $rc: $(cat "$work/err"))"; failed=1
  fi
}

# report_refuses REPORT STUDY-DIR FILE NAME EXPECTED-TEXT PYTHON-EDIT: a copy of STUDY-DIR whose
# FILE (a JSON object `d`) PYTHON-EDIT changed, or garbage where the edit raises, makes
# tools/REPORT exit 1 with one error line, before it needs its packages (system python3 here).
report_refuses() {
  local report=$1 study=$2 file=$3 name=$4 text=$5 edit=$6 dir=$work/hostile
  rm -rf "$dir" && cp -r "$study" "$dir"
  python3 -c "import json, sys; p = sys.argv[1]; d = json.load(open(p)); $edit; json.dump(d, open(p, 'w'))" \
    "$dir/$file" 2>/dev/null || echo garbage >"$dir/$file"
  python3 "$source_dir/tools/$report" "$dir" >/dev/null 2>"$work/err"
  local rc=$?
  if [ $rc -eq 1 ] && grep -q -- "$text" "$work/err" && [ "$(grep -c "error:" "$work/err")" -eq 1 ]; then
    echo "ok - $report: $name"
  else
    echo "not ok - $report: $name (exit $rc: $(cat "$work/err"))"; failed=1
  fi
}
