#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# plan_cli tests: every bad-input path gives one clear stderr line, the documented exit
# code and leaves no output file behind; good runs write complete outputs whose JSON has
# the contract fields. Run from the project root:  bash tests/cli_test.sh build/plan_cli
set -u
CLI=${1:-build/plan_cli}
case "$CLI" in /*) ;; *) CLI="$PWD/$CLI" ;; esac
MAP=maps/stavanger_north_osm_clean.geojson
T=$(mktemp -d "${TMPDIR:-/tmp}/cli_test.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1: $2"; }

if [ ! -x "$CLI" ]; then
  echo "cli_test: $CLI is not an executable"
  echo "0 passed, 1 failed"
  exit 1
fi

# The paper scenario (maps/scenarios.json) and a point deep on land.
START=3960,-4615,129
GOAL=660,1440
LAND=-2843,1703

# run NAME -- args: runs plan_cli, sets $rc, $out, $err
run() {
  "$CLI" "$@" >"$T/stdout" 2>"$T/stderr"
  rc=$?
  out=$(cat "$T/stdout")
  err=$(cat "$T/stderr")
}

# leftovers: any output file (or .tmp) in $T/o/
leftovers() { ls -A "$T/o" 2>/dev/null | tr '\n' ' '; }

# expect_fail NAME CODE REGEX args...: exit CODE, exactly one stderr line starting
# "plan_cli: " and matching REGEX, no crash, no file in $T/o. Outputs requested into $T/o.
expect_fail() {
  local name=$1 want=$2 re=$3
  shift 3
  rm -rf "$T/o"
  mkdir -p "$T/o"
  run --quiet "$@" --svg "$T/o/m.svg" --csv "$T/o/t.csv"
  local lines
  lines=$(printf '%s\n' "$err" | grep -c .)
  if [ "$rc" -ne "$want" ]; then
    bad "$name" "exit $rc, wanted $want; stderr: $(printf '%s' "$err" | head -c 300)"
  elif [ "$lines" -ne 1 ]; then
    bad "$name" "stderr has $lines lines, wanted 1: $(printf '%s' "$err" | head -c 300)"
  elif ! printf '%s' "$err" | grep -q '^plan_cli: '; then
    bad "$name" "stderr does not start with 'plan_cli: ': $err"
  elif ! printf '%s' "$err" | grep -Eq -- "$re"; then
    bad "$name" "stderr '$err' does not match /$re/"
  elif [ -n "$(leftovers)" ]; then
    bad "$name" "left files behind: $(leftovers)"
  else
    ok "$name (exit $rc: $err)"
  fi
}

# ---- help and version --------------------------------------------------------------
run --help
if [ "$rc" -eq 0 ] && printf '%s' "$out" | grep -q 'usage: plan_cli' &&
   printf '%s' "$out" | grep -q 'exit codes' && printf '%s' "$out" | grep -q 'example'; then
  ok "--help exits 0 with usage, exit codes and an example"
else
  bad "--help" "exit $rc"
fi
for opt in --map --start --goal --start-ll --goal-ll --scenario --roadmap --dd --clearance \
           --tmax --intervals --vessel --budget --steps --quiet --version --csv --geojson \
           --svg --plot --json --ipopt-option; do
  if ! printf '%s' "$out" | grep -q -- "$opt"; then bad "--help lists $opt" "missing"; fi
done
run --version
if [ "$rc" -eq 0 ] && printf '%s' "$out" | grep -Eq '^plan_cli \(skerry\) [0-9]+\.[0-9]+\.[0-9]+$'; then
  ok "--version exits 0: $out"
else
  bad "--version" "exit $rc, '$out'"
fi

# ---- usage errors (exit 2) -------------------------------------------------------------
expect_fail "bad number" 2 "^plan_cli: --dd: 'abc' is not a number$" \
  --map "$MAP" --start "$START" --goal "$GOAL" --dd abc
expect_fail "number with trailing junk" 2 "--clearance: '20m' is not a number" \
  --map "$MAP" --start "$START" --goal "$GOAL" --clearance 20m
expect_fail "non-finite number" 2 "--tmax: 'nan' is not a finite number" \
  --map "$MAP" --start "$START" --goal "$GOAL" --tmax nan
expect_fail "overflowing number" 2 "--budget: '1e999' is not a finite number" \
  --map "$MAP" --start "$START" --goal "$GOAL" --budget 1e999
expect_fail "negative spacing" 2 "--dd: -5 is out of range" \
  --map "$MAP" --start "$START" --goal "$GOAL" --dd -5
expect_fail "bad number in a tuple" 2 "--start: 'x' is not a number" \
  --map "$MAP" --start 3960,x --goal "$GOAL"
expect_fail "tuple with one field" 2 "--goal: '660' must be N,E" \
  --map "$MAP" --start "$START" --goal 660
expect_fail "tuple with four fields" 2 "--goal: '1,2,3,4' must be N,E" \
  --map "$MAP" --start "$START" --goal 1,2,3,4
expect_fail "latitude out of range" 2 "--start-ll: .* is not a latitude,longitude" \
  --map "$MAP" --start-ll 95,5.6 --goal "$GOAL"
expect_fail "steps out of range" 2 "--steps: 4 is out of range" \
  --map "$MAP" --start "$START" --goal "$GOAL" --steps 4
expect_fail "non-integer intervals" 2 "--intervals: '2.5' is not an integer" \
  --map "$MAP" --start "$START" --goal "$GOAL" --intervals 2.5
expect_fail "unknown roadmap" 2 "--roadmap: 'hex' is not voronoi or grid" \
  --map "$MAP" --start "$START" --goal "$GOAL" --roadmap hex
expect_fail "unknown search" 2 "^plan_cli: --search: 'dijkstra' is not astar, theta or best$" \
  --map "$MAP" --start "$START" --goal "$GOAL" --search dijkstra
expect_fail "bad bridges value" 2 "^plan_cli: --bridges: 'yes' is not on or off$" \
  --map "$MAP" --start "$START" --goal "$GOAL" --bridges yes
expect_fail "bad straits value" 2 "^plan_cli: --straits: '1' is not on or off$" \
  --map "$MAP" --start "$START" --goal "$GOAL" --straits 1
expect_fail "unknown Ipopt option" 2 "^plan_cli: --ipopt-option: Ipopt rejected the option 'no_such_option 1'" \
  --map "$MAP" --start "$START" --goal "$GOAL" --ipopt-option no_such_option=1
expect_fail "Ipopt option out of range" 2 "Ipopt rejected the option 'mu_init -1'" \
  --map "$MAP" --start "$START" --goal "$GOAL" --ipopt-option mu_init=-1
expect_fail "Ipopt option without a value" 2 "^plan_cli: --ipopt-option: 'mu_init' is not NAME=VALUE" \
  --map "$MAP" --start "$START" --goal "$GOAL" --ipopt-option mu_init
expect_fail "unknown option" 2 "unknown option '--frobnicate'" \
  --map "$MAP" --start "$START" --goal "$GOAL" --frobnicate 3
expect_fail "stray argument" 2 "unexpected argument 'extra'" \
  --map "$MAP" --start "$START" --goal "$GOAL" extra
expect_fail "missing value" 2 "--dd needs a value" --map "$MAP" --start "$START" --goal "$GOAL" --dd
expect_fail "no map" 2 "--map FILE is required" --start "$START" --goal "$GOAL"
expect_fail "no goal" 2 "--goal is required" --map "$MAP" --start "$START"
expect_fail "csv with step 1 only" 2 "--csv needs --steps 2 or 3" \
  --map "$MAP" --start "$START" --goal "$GOAL" --steps 1

# argument checks with the real limits, before any work; exit 2 writes no --json either
expect_fail "spacing below the planner's 1 m" 2 "^plan_cli: --dd: 0.5 is out of range \\(must be >= 1 and <= 100000\\)$" \
  --map "$MAP" --start "$START" --goal "$GOAL" --dd 0.5 --json "$T/o/j.json"
expect_fail "start equals goal" 2 "start .* and goal .* are 0 m apart; they must be at least 0.1 m apart" \
  --map "$MAP" --start "$START" --goal 3960,-4615 --json "$T/o/j.json"
printf 'base telemetron\nX_max_N 1e300\n' >"$T/thrust.vessel"
expect_fail "absurd thrust limit" 2 "thrust.vessel: thrust limits X -6550..1e\\+300 N.* beyond what plan_cli accepts" \
  --map "$MAP" --start "$START" --goal "$GOAL" --vessel "$T/thrust.vessel" --json "$T/o/j.json"
printf 'base telemetron\nX_max_N 2e6\n' >"$T/accel.vessel"
expect_fail "surge acceleration beyond 2 g" 2 "accel.vessel: full thrust 2e\\+06 N over the surge mass M\\[0\\] = 3980 kg is 502.5.* m/s\\^2, beyond the 20 m/s\\^2 \\(2 g\\)" \
  --map "$MAP" --start "$START" --goal "$GOAL" --vessel "$T/accel.vessel" --json "$T/o/j.json"
# input bytes in messages: escaped, quoted excerpts cut short
long=$(head -c 3000 /dev/zero | tr '\0' 'C')
expect_fail "a 3000-byte argument is cut in the message" 2 "^plan_cli: --dd: 'C{40}\\.\\.\\.' is not a number$" \
  --map "$MAP" --start "$START" --goal "$GOAL" --dd "$long"
expect_fail "control bytes in an argument are escaped" 2 '\\x01\\x1b\[31m' \
  --map "$MAP" --start "$START" --goal "$GOAL" --dd "$(printf 'x\001\033[31m')"
printf '{"type":"FeatureCollection","features":[{"type":"Feature","properties":{},"geometry":{"type":"\001\002%s"}}]}' "$long" >"$T/binary.geojson"
expect_fail "control bytes from a map file are escaped and cut" 3 'binary.geojson: .*"\\x01\\x02C{38}\.\.\.$' \
  --map "$T/binary.geojson" --start 0,0 --goal 1,1

# ---- input file errors (exit 3) -----------------------------------------------------------
expect_fail "missing map file" 3 "no-such-map.geojson: cannot open" \
  --map "$T/no-such-map.geojson" --start 0,0 --goal 1,1
expect_fail "missing text map file" 3 "no-such-map.txt: cannot open" \
  --map "$T/no-such-map.txt" --start 0,0 --goal 1,1
mkdir -p "$T/dir.geojson"
expect_fail "map is a directory" 3 "dir.geojson" --map "$T/dir.geojson" --start 0,0 --goal 1,1
printf '{"type":"FeatureCollection","features":[{"type":"Feature","geometry":' >"$T/trunc.geojson"
expect_fail "truncated GeoJSON" 3 "trunc.geojson" --map "$T/trunc.geojson" --start 0,0 --goal 1,1
printf '' >"$T/empty.geojson"
expect_fail "empty GeoJSON" 3 "empty.geojson" --map "$T/empty.geojson" --start 0,0 --goal 1,1
printf '{"type":"FeatureCollection","features":[{"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[5.6,59.0],[5.61,59.0],["x",59.01],[5.6,59.0]]]}}]}\n' >"$T/badcoord.geojson"
expect_fail "GeoJSON with a non-numeric coordinate" 3 "badcoord.geojson" \
  --map "$T/badcoord.geojson" --start 0,0 --goal 1,1
printf 'this is not\na skerry map\n' >"$T/garbage.map"
expect_fail "map text error names file and line" 3 "garbage.map.*line 1" \
  --map "$T/garbage.map" --start 0,0 --goal 1,1
cat >"$T/square.map" <<'EOF'
skerry-map 1
boundary 4
-1000 -1000
-1000 1000
1000 1000
1000 -1000
land 4
-200 -200
200 -200
200 200
-200 200
EOF
sed 's/^200 200$/200 2x0/' "$T/square.map" >"$T/badnum.map"
expect_fail "map text: bad number names line 10" 3 "badnum.map: line 10: .*2x0" \
  --map "$T/badnum.map" --start -800,-800 --goal 800,800
head -9 "$T/square.map" >"$T/short.map"
expect_fail "map text: too few vertices" 3 "short.map.*line 7.*declares 4" \
  --map "$T/short.map" --start -800,-800 --goal 800,800
printf 'skerry-map 1\nboundary 4\n0 0\n0 100\n100 100\n100 0\nland 4\n10 10\n90 90\n10 90\n90 10\n' >"$T/bowtie.map"
expect_fail "map text: self-intersecting land ring" 3 "bowtie.map" \
  --map "$T/bowtie.map" --start 5,5 --goal 95,95
expect_fail "--geojson on a map without origin" 2 "--geojson needs a map with a WGS84 origin" \
  --map "$T/square.map" --start -800,-800 --goal 800,800 --geojson "$T/o/x.geojson"
expect_fail "unknown scenario" 3 "no-such-scenario" \
  --map "$MAP" --scenario no-such-scenario
expect_fail "missing vessel file" 3 "no-such-vessel.txt: cannot open" \
  --map "$MAP" --start "$START" --goal "$GOAL" --vessel "$T/no-such-vessel.txt"

# ---- start / goal (exit 4) ------------------------------------------------------------------
expect_fail "start on land" 4 "start .* is on land" --map "$MAP" --start "$LAND" --goal "$GOAL"
expect_fail "goal on land" 4 "goal .* is on land" --map "$MAP" --start "$START" --goal "$LAND"
expect_fail "start outside the map" 4 "start .* outside the map" \
  --map "$MAP" --start 90000,0 --goal "$GOAL"

# goal unreachable (exit 1): an island with an enclosed lake, the goal in the lake
cat >"$T/lake.geojson" <<'EOF'
{"type":"FeatureCollection","bbox":[9.99,59.995,10.03,60.015],"features":[{"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[10.0,60.0],[10.02,60.0],[10.02,60.01],[10.0,60.01],[10.0,60.0]],[[10.005,60.0025],[10.005,60.0075],[10.015,60.0075],[10.015,60.0025],[10.005,60.0025]]]}}]}
EOF
expect_fail "goal unreachable" 1 "planning failed: no route from start" \
  --map "$T/lake.geojson" --start 0,-834 --goal 0,0
rm -rf "$T/o"; mkdir -p "$T/o"
run --map "$T/lake.geojson" --start 0,-834 --goal 0,0 --quiet --json "$T/o/l.json" --svg "$T/o/l.svg"
if [ "$rc" -eq 1 ] && grep -q '"status": "no_path"' "$T/o/l.json" 2>/dev/null && [ ! -e "$T/o/l.svg" ]; then
  ok "goal unreachable: --json written with status no_path, no SVG"
else
  bad "goal unreachable with --json" "exit $rc, files: $(leftovers)"
fi
# status_code keeps the numbers of skerry 0.1 (no_path was 8); status_value is the enum
if grep -q '"status_code": 8,' "$T/o/l.json" 2>/dev/null && grep -q '"status_value": -102,' "$T/o/l.json"; then
  ok "no_path: status_code 8 as in 0.1, status_value -102"
else
  bad "no_path status numbers" "$(grep status_ "$T/o/l.json" 2>/dev/null | tr -d '\n')"
fi

# without --quiet the progress lines come first and the error is the last line
rm -rf "$T/o"; mkdir -p "$T/o"
run --map "$MAP" --start "$LAND" --goal "$GOAL" --svg "$T/o/m.svg"
if [ "$rc" -eq 4 ] && printf '%s\n' "$err" | tail -1 | grep -q '^plan_cli: start .* is on land' &&
   [ -z "$(leftovers)" ]; then
  ok "start on land without --quiet: the last stderr line is the error"
else
  bad "start on land without --quiet" "exit $rc, stderr: $(printf '%s' "$err" | tail -c 300)"
fi

# ---- output errors (exit 6) -------------------------------------------------------------------
rm -rf "$T/o"; mkdir -p "$T/o"
run --map "$MAP" --start "$START" --goal "$GOAL" --steps 1 --quiet --svg "$T/o/m.svg" \
  --json "$T/no-such-dir/s.json"
if [ "$rc" -eq 6 ] && [ "$(printf '%s\n' "$err" | grep -c .)" -eq 1 ] && [ -z "$(leftovers)" ]; then
  ok "unwritable output: exit 6, nothing left behind ($err)"
else
  bad "unwritable output" "exit $rc, stderr '$err', left: $(leftovers)"
fi

# outputs to a pipe and through a symlink: written in place / to the target, the pipe
# and the link stay what they are
rm -rf "$T/o"; mkdir -p "$T/o"
mkfifo "$T/o/fifo"
( timeout 30 cat "$T/o/fifo" >"$T/fifo.out" ) &
reader=$!
run --map "$MAP" --start "$START" --goal "$GOAL" --steps 1 --quiet --json "$T/o/fifo"
wait "$reader"
if [ "$rc" -eq 0 ] && [ -p "$T/o/fifo" ] && grep -q '"roadmap": {' "$T/fifo.out"; then
  ok "--json to a FIFO: written through the pipe, the FIFO is kept"
else
  bad "--json to a FIFO" "exit $rc; fifo kept: $([ -p "$T/o/fifo" ] && echo yes || echo no)"
fi
echo old >"$T/target.json"
ln -s "$T/target.json" "$T/o/link.json"
run --map "$MAP" --start "$START" --goal "$GOAL" --steps 1 --quiet --json "$T/o/link.json"
if [ "$rc" -eq 0 ] && [ -L "$T/o/link.json" ] && grep -q '"roadmap": {' "$T/target.json"; then
  ok "--json through a symlink: the target is replaced, the link kept"
else
  bad "--json through a symlink" "exit $rc"
fi

# ---- step-1 search options: the JSON says which search ran as asked -------------------------------
for sb in "astar off" "theta off" "theta on" "best on"; do
  set -- $sb
  run --map "$MAP" --start "$START" --goal "$GOAL" --steps 1 --quiet --search "$1" --bridges "$2" \
    --json -
  want=$1
  [ "$1" = best ] && want='\(astar\|theta\)'
  if [ "$rc" -eq 0 ] && printf '%s' "$out" | grep -q "\"search\": \"$want\"" &&
     { [ "$2" = on ] || printf '%s' "$out" | grep -q '"bridges": 0'; } &&
     { [ "$1" = best ] || printf '%s' "$out" | grep -q '"search_candidates": 0'; }; then
    ok "--search $1 --bridges $2: JSON names the search (no bridges when off)"
  else
    bad "--search $1 --bridges $2" "exit $rc; $(printf '%s' "$out" | grep -E '"search|"bridges')"
  fi
done

run --map "$MAP" --start "$START" --goal "$GOAL" --steps 1 --quiet --straits off --json -
if [ "$rc" -eq 0 ] && printf '%s' "$out" | grep -q '"strait_nodes": 0'; then
  ok "--straits off: the JSON counts no strait nodes"
else
  bad "--straits off" "exit $rc; $(printf '%s' "$out" | grep -E '"strait')"
fi

# ---- good runs ----------------------------------------------------------------------------------
check_json() {  # NAME FILE FIELDS...
  local name=$1 f=$2 miss=""
  shift 2
  for k in "$@"; do grep -q "\"$k\":" "$f" || miss="$miss $k"; done
  if [ -z "$miss" ]; then ok "$name: JSON has $*"; else bad "$name" "JSON lacks$miss"; fi
}
TOP="status status_text total_ms energy_J objective t_max_s intervals verified min_clearance_m goal_error_m memory_bytes"

rm -rf "$T/o"; mkdir -p "$T/o"
run --map "$MAP" --start "$START" --goal "$GOAL" --steps 2 --quiet --json "$T/o/s2.json" \
  --svg "$T/o/s2.svg" --geojson "$T/o/s2.geojson" --csv "$T/o/s2.csv" --plot "$T/o/s2p.svg"
if [ "$rc" -eq 0 ] && [ -z "$err" ]; then
  ok "--steps 2 --quiet: exit 0, silent"
  check_json "--steps 2" "$T/o/s2.json" $TOP kind nodes time_ms length_m refine
  grep -q '"status": "ok"' "$T/o/s2.json" && ok "--steps 2: status ok" || bad "--steps 2" "status not ok"
  grep -q '"refine": {' "$T/o/s2.json" && ok "--steps 2: refine object" || bad "--steps 2" "no refine object"
  grep -q 'OpenStreetMap contributors' "$T/o/s2.svg" && grep -q '</svg>' "$T/o/s2.svg" &&
    ok "--steps 2: SVG complete with the OSM credit" || bad "--steps 2" "SVG incomplete or no credit"
  grep -q '</svg>' "$T/o/s2p.svg" && ok "--steps 2: plot SVG complete" || bad "--steps 2" "plot incomplete"
  [ "$(head -1 "$T/o/s2.csv")" = "t,north,east,heading,u,v,r,X,N,lat,lon" ] && [ "$(wc -l <"$T/o/s2.csv")" -gt 10 ] &&
    ok "--steps 2: CSV header and rows" || bad "--steps 2" "CSV header/rows wrong"
  grep -q '"name":"warm_start"' "$T/o/s2.geojson" && grep -q '"name":"roadmap_path"' "$T/o/s2.geojson" &&
    grep -q '"type":"LineString"' "$T/o/s2.geojson" && ok "--steps 2: GeoJSON LineStrings" ||
    bad "--steps 2" "GeoJSON lacks warm_start/roadmap_path LineStrings"
  # lon/lat near Stavanger: the first coordinate pair
  if grep -Eq '\[5\.[5-8][0-9]*,59\.0[0-9]*\]' "$T/o/s2.geojson"; then ok "--steps 2: GeoJSON in lon/lat"
  else bad "--steps 2" "GeoJSON coordinates not lon/lat near Stavanger"; fi
  ls "$T/o" | grep -q '\.tmp$' && bad "--steps 2" "a .tmp file was left" || ok "--steps 2: no .tmp left"
else
  bad "--steps 2 run" "exit $rc: $(printf '%s' "$err" | tail -c 300)"
fi

# --ipopt-option reaches Ipopt: an iteration cap of 2 stops step 3 after 2 iterations
# (exit 5 if the iterate verifies, 1 if not), and the JSON echoes the option
run --quiet --map "$MAP" --start "$START" --goal "$GOAL" --ipopt-option max_iter=2 \
  --ipopt-option=tol=1e-7 --json -
if { [ "$rc" -eq 5 ] || [ "$rc" -eq 1 ]; } && printf '%s' "$out" | grep -q '"iterations": 2,' &&
   printf '%s' "$out" | grep -q '"ipopt_options": "max_iter 2\\ntol 1e-7\\n"'; then
  ok "--ipopt-option max_iter=2: 2 iterations (exit $rc), options in the JSON"
else
  bad "--ipopt-option max_iter=2" "exit $rc; $(printf '%s' "$out" | grep -E '"iterations"|ipopt_options')"
fi
run --map "$MAP" --start "$START" --goal "$GOAL" --steps 1 --json -
if [ "$rc" -eq 0 ] && printf '%s' "$out" | grep -q '"roadmap": {' && printf '%s' "$err" | grep -q 'step 1'; then
  ok "--steps 1 --json -: JSON on stdout, progress on stderr"
else
  bad "--steps 1 --json -" "exit $rc"
fi

rm -rf "$T/o"; mkdir -p "$T/o"
# --budget 0: the outcome (verified) must not depend on the machine's load
run --map "$MAP" --scenario paper --budget 0 --json "$T/o/s3.json" --svg "$T/o/s3.svg"
if [ "$rc" -eq 0 ] || [ "$rc" -eq 5 ]; then
  ok "--scenario paper (steps 3): exit $rc"
  check_json "--steps 3" "$T/o/s3.json" $TOP kind nodes time_ms length_m iterations solver_status callback_ms
  grep -q '"verified": true' "$T/o/s3.json" && ok "--steps 3: verified" || bad "--steps 3" "not verified"
  grep -q '"backend": "ipopt"' "$T/o/s3.json" && ok "--steps 3: ocp.backend ipopt" || bad "--steps 3" "no ocp.backend ipopt"
  printf '%s' "$err" | grep -q 'step 3' && ok "--steps 3: progress names step 3" || bad "--steps 3" "no step 3 progress"
else
  bad "--scenario paper (steps 3)" "exit $rc: $(printf '%s' "$err" | tail -c 300)"
fi

# the native NLP back end: same scenario, verified, the JSON names it; a bad value fails
rm -rf "$T/o"; mkdir -p "$T/o"
run --map "$MAP" --scenario paper --backend native --budget 0 --json "$T/o/n3.json"
if [ "$rc" -eq 0 ] && grep -q '"verified": true' "$T/o/n3.json" &&
   grep -q '"backend": "native"' "$T/o/n3.json" &&
   printf '%s' "$err" | grep -q 'native iterations (native: optimal solution found)'; then
  ok "--backend native: exit 0, converged, verified, ocp.backend native"
else
  bad "--backend native" "exit $rc: $(printf '%s' "$err" | tail -c 300)"
fi
expect_fail "bad --backend" 2 "--backend: 'mumps' is not ipopt or native" \
  --map "$MAP" --scenario paper --backend mumps

rm -rf "$T/o"; mkdir -p "$T/o"
run --map "$T/square.map" --start -800,-800,45 --goal 800,800 --quiet --budget 0 --json "$T/o/sq.json" \
  --svg "$T/o/sq.svg" --csv "$T/o/sq.csv"
if { [ "$rc" -eq 0 ] || [ "$rc" -eq 5 ]; } && grep -q '"verified": true' "$T/o/sq.json" &&
   ! grep -q 'OpenStreetMap' "$T/o/sq.svg"; then
  ok "text map, steps 3: exit $rc, verified, no OSM credit on a non-OSM map"
else
  bad "text map, steps 3" "exit $rc: $(printf '%s' "$err" | tail -c 300)"
fi

# ---- charts, geo and autopilot outputs (tools/cli_charts.c; docs/charts.md) ----------
rm -rf "$T/o"; mkdir -p "$T/o"
run --map "$MAP" --svg "$T/o/map.svg" --export-map "$T/o/map.txt" --quiet
if [ "$rc" -eq 0 ] && printf '%s' "$out" | grep -q 'extent north' && printf '%s' "$out" | grep -q 'lat 58.95' &&
   grep -q '</svg>' "$T/o/map.svg" && grep -q "59°00.000'N" "$T/o/map.svg" && head -5 "$T/o/map.txt" | grep -q '^skerry-map 1'; then
  ok "map only: extent printed, SVG with graticule, --export-map text"
else
  bad "map only" "exit $rc: $(printf '%s' "$err" | tail -c 300)"
fi
run --map "$T/o/map.txt" --start "$START" --goal "$GOAL" --steps 2 --quiet --json "$T/o/x.json"
if [ "$rc" -eq 0 ] && grep -q '"origin": {' "$T/o/x.json"; then
  ok "--export-map: the exported text map plans, origin kept"
else
  bad "--export-map" "the exported map does not plan: exit $rc: $(printf '%s' "$err" | tail -c 300)"
fi
run --map "$MAP" --start "$START" --goal "$GOAL" --steps 2 --quiet --json "$T/o/ll.json" \
  --mission "$T/o/m.waypoints" --gpx "$T/o/t.gpx" --departure 2026-12-18T12:00:00Z --geojson "$T/o/t.geojson"
if [ "$rc" -eq 0 ] && [ "$(head -1 "$T/o/m.waypoints")" = "QGC WPL 110" ] && grep -q '	178	' "$T/o/m.waypoints" &&
   grep -q '<time>2026-12-18T12:00:00.000Z</time>' "$T/o/t.gpx" && grep -q '"times_s":\[' "$T/o/t.geojson" &&
   grep -q '"start_ll": \[' "$T/o/ll.json" && grep -q '"goal_ll": \[' "$T/o/ll.json"; then
  ok "--mission, --gpx, GeoJSON times, start_ll/goal_ll in the JSON"
else
  bad "--mission/--gpx" "exit $rc: $(printf '%s' "$err" | tail -c 300)"
fi
run --map "$MAP" --start-ll 5.6,59.06 --goal "$GOAL" --steps 1
[ "$rc" -eq 2 ] && printf '%s' "$err" | grep -q 'look swapped' && ok "--start-ll swapped: exit 2, says so" ||
  bad "--start-ll swapped" "exit $rc: $err"
printf '{"type":"FeatureCollection","features":[{"type":"Feature","properties":{},"geometry":{"type":"LineString","coordinates":[[5.7,59.0],[5.8,59.0]]}}]}' >"$T/line.geojson"
printf '{"type":"FeatureCollection","features":[{"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[310000,6540000],[311000,6540000],[311000,6541000],[310000,6540000]]]}}]}' >"$T/proj.geojson"
for r in builtin gdal; do
  run --map "$T/line.geojson" --map-reader $r --svg "$T/o/e.svg"
  [ "$rc" -eq 3 ] && printf '%s' "$err" | grep -q 'coastline' && ok "$r: a LineString map says coastline" ||
    bad "$r LineString" "exit $rc: $err"
  run --map "$T/proj.geojson" --map-reader $r --svg "$T/o/e.svg"
  [ "$rc" -eq 3 ] && printf '%s' "$err" | grep -q 'projected' && ok "$r: projected coordinates say so" ||
    bad "$r projected" "exit $rc: $err"
done
run --map "$MAP" --map-reader gdal --origin 59.025,5.7 --start "$START" --goal "$GOAL" --steps 2 --quiet --json "$T/o/g.json"
[ "$rc" -eq 0 ] && grep -q '"driver": "GeoJSON"' "$T/o/g.json" && ok "--map-reader gdal --origin: plans, chart summary" ||
  bad "--map-reader gdal" "exit $rc: $err"

printf '{"chart":"x","draft_m":1.0,"under_keel_m":0.5,"scenarios":[{"name":"llp","start_ll":[59.060613,5.619357,129],"goal_ll":[59.030935,5.725163]}]}' >"$T/llscen.json"
run --map "$MAP" --scenarios "$T/llscen.json" --scenario llp --steps 2 --quiet --json "$T/o/lls.json"
if [ "$rc" -eq 0 ] && grep -A1 '"start_ll": \[' "$T/o/lls.json" | grep -q '59.0606'; then
  ok "--scenario from a lat/lon (chart) scenarios file"
else
  bad "lat/lon scenarios file" "exit $rc: $err"
fi

run --map "$MAP" --scenario paper --steps 2 --quiet --svg "$T/o/gr.svg" --graticule yes
[ "$rc" -eq 0 ] && grep -q "59.0500°N" "$T/o/gr.svg" && ! grep -q "NOAA" "$T/o/gr.svg" && ok "--graticule yes: plan SVG with lat/lon lines, no chart note" ||
  bad "--graticule" "exit $rc: $err"


# ---- ports/baremetal/map2c on text maps: the generated C compiled with the host's
# compiler against the library (tests/map2c_check.c checks the compiled-in map against
# the text map, the pool against skerry_memsize, and plans the firmware's scenario in
# that pool). The compile line comes from make (tools/chart.mk); by hand:
#   SKERRY_FW_CC="cc -std=c99 -Iinclude -Isrc -Itools" SKERRY_FW_LIBS="build/libskerry.a ..."
MAP2C="$(dirname "$CLI")/map2c"
map2c_case() {   # NAME MAP(for map2c) TEXT(that map as skerry text) SCENARIOS SCENARIO
  local name=$1 src=$2 txt=$3 scen=$4 sc=$5 d="$T/fw_$1" m2 cc
  mkdir -p "$d"
  m2=$("$MAP2C" "$src" "$scen" "$sc" "$d/firmware_map" 2>&1)
  if [ $? -ne 0 ] || [ ! -s "$d/firmware_map.c" ]; then bad "map2c $name" "$m2"; return; fi
  # the counts map2c printed are the text map's own (its boundary/land/hole lines)
  local nv nr pool
  nv=$(printf '%s' "$m2" | sed -n 's/^map2c: \([0-9]*\) vertices.*/\1/p')
  nr=$(printf '%s' "$m2" | sed -n 's/^map2c: [0-9]* vertices, \([0-9]*\) rings.*/\1/p')
  pool=$(printf '%s' "$m2" | sed -n 's/.*pool \([0-9]*\) bytes.*/\1/p')
  local tv tr
  tv=$(awk '$1=="boundary"||$1=="land"||$1=="hole"{n+=$2} END{print n+0}' "$txt")
  tr=$(awk '$1=="boundary"||$1=="land"||$1=="hole"{n++} END{print n+0}' "$txt")
  if [ "$nv" != "$tv" ] || [ "$nr" != "$tr" ] || ! grep -q "#define FW_POOL_BYTES ${pool}u" "$d/firmware_map.h"; then
    bad "map2c $name" "counts $nv/$nr (text map $tv/$tr), pool $pool: $m2"; return
  fi
  if [ -z "${SKERRY_FW_CC:-}" ]; then
    echo "skip map2c $name compile: SKERRY_FW_CC not set (make test sets it)"; ok "map2c $name: $m2"; return
  fi
  # shellcheck disable=SC2086
  cc=$($SKERRY_FW_CC -I"$d" -o "$d/check" tests/map2c_check.c "$d/firmware_map.c" $SKERRY_FW_LIBS 2>&1) ||
    { bad "map2c $name: compile" "$(printf '%s' "$cc" | head -c 400)"; return; }
  local chk
  chk=$("$d/check" "$txt" 2>&1)
  if [ $? -eq 0 ]; then ok "map2c $name: $chk"; else bad "map2c $name: check" "$chk"; fi
}
run --map "$MAP" --export-map "$T/stavanger_north.txt" --quiet
map2c_case bundled "$T/stavanger_north.txt" "$T/stavanger_north.txt" maps/scenarios.json paper

CHART=
for d in "${SKERRY_CHARTS_DIR:-}" ../shared/charts ../../shared/charts; do
  [ -n "$d" ] && [ -r "$d/US4MD81M/US4MD81M.000" ] && { CHART="$d/US4MD81M/US4MD81M.000"; break; }
done
if [ -n "$CHART" ]; then
  run --map "$CHART" --draft 15 --start-ll 38.68288,-76.400192,91.8 --goal-ll 38.835572,-76.319448 --steps 1
  [ "$rc" -eq 4 ] && printf '%s' "$err" | grep -q 'depth area of 10.9 m' && printf '%s' "$err" | grep -q 'no-go depth 15.50 m' &&
    ok "chart, draft 15 m: exit 4 naming the depth that blocks the start" || bad "chart blocking depth" "exit $rc: $err"
  # a route blocked by depth while both ends lie in water deep enough (18.2 m areas):
  # the message names the depth that blocks it and where
  run --map "$CHART" --draft 17 --start-ll 38.7004083,-76.4304083,0 --goal-ll 38.819978,-76.358239 --steps 1 --quiet \
    --json "$T/blk.json"
  if [ "$rc" -eq 1 ] && printf '%s' "$err" | grep -q 'deepest way from start to goal crosses a depth area of only 10.9 m' &&
     printf '%s' "$err" | grep -Eq 'about 38\.[0-9]{5},-76\.[0-9]{5}' && printf '%s' "$err" | grep -q 'depth blocks the route' &&
     ! printf '%s' "$err" | grep -q 'the \(start\|goal\) lies' &&
     grep -q '"deepest_way_m": 10.9,' "$T/blk.json" && grep -A1 '"deepest_way_m"' "$T/blk.json" | grep -q '"blocks": true'; then
    ok "chart, draft 17 m: exit 1 naming the depth (10.9 m) and the place that block the route, also in the JSON"
  else
    bad "chart route blocked by depth" "exit $rc: $err"
  fi
  # a plan on the chart (s16, step 1): its SVG shades the depth areas under the no-go
  # set, with the depth legend and the NOAA note; the same run's --export-map (with the
  # note) goes to map2c
  SCEN="$(dirname "$(dirname "$CHART")")/scenarios.json"
  NOAA='Source: NOAA ENC data; not an official NOAA ENC. Not for navigation.'
  run --map "$CHART" --draft 2.0 --under-keel 0.5 --scenarios "$SCEN" --scenario s16 --steps 1 --quiet \
    --svg "$T/p16.svg" --export-map "$T/chart.txt" --json "$T/p16.json"
  nd=$(grep -c 'fill-rule="evenodd" stroke="#7aa6cf" stroke-width="0.3"' "$T/p16.svg" 2>/dev/null)
  if [ "$rc" -eq 0 ] && grep -q '</svg>' "$T/p16.svg" && grep -qF "$NOAA" "$T/p16.svg" &&
     grep -q '>no-go (&lt; 2.50 m)<' "$T/p16.svg" && grep -q '>10-20 m<' "$T/p16.svg" && [ "${nd:-0}" -ge 2 ] &&
     grep -qF "# $NOAA" "$T/chart.txt" && grep -q '"route_depth": null' "$T/p16.json"; then
    ok "chart plan SVG: $nd depth areas shaded under the no-go set, depth legend, NOAA note"
  else
    bad "chart plan SVG" "exit $rc, $nd depth areas: $(printf '%s' "$err" | tail -c 300)"
  fi
  if [ "$rc" -eq 0 ]; then map2c_case chart "$T/chart.txt" "$T/chart.txt" "$SCEN" s16
  else bad "chart --export-map" "exit $rc: $err"; fi
else
  echo "skip chart CLI test: US4MD81M not found in \$SKERRY_CHARTS_DIR, ../shared/charts or ../../shared/charts"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
