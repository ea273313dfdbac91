#!/usr/bin/env bash
# The command line as a user meets it: every subcommand on small inputs (its
# outputs and exit code), the error contract, the shell injection, outputs
# replaced all or none, visible figure failures and no orphaned Python.
# Usage: cli_test.sh CLI SRC WORK [SECTION...]   (sections: contract commands study figures)
set -u
CLI=$1 SRC=$2 WORK=$3
shift 3
SECTIONS=${*:-contract commands study figures}
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
passed=0 failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*"; }
check() { local what=$1; shift; if "$@"; then ok; else bad "$what"; fi; }
scene=$SRC/examples/simple_scene

# expect_error NAME NEEDLE CMD...: exit 1 and exactly one stderr line "coexplore: error: ...NEEDLE...".
expect_error() {
  local name=$1 needle=$2; shift 2
  "$@" >"$name.out" 2>"$name.err"
  local rc=$? lines
  lines=$(wc -l <"$name.err")
  if [ "$rc" -eq 1 ] && [ "$lines" -eq 1 ] && grep -q "^coexplore: error: .*$needle" "$name.err"; then ok
  else bad "$name: rc $rc, $lines lines: $(head -c 300 "$name.err")"; fi
}
# expect_ok NAME CMD...: exit 0.
expect_ok() {
  local name=$1; shift
  if "$@" >"$name.out" 2>"$name.err"; then ok; else bad "$name: rc $?: $(tail -c 300 "$name.err")"; fi
}

tiny_study() {  # tiny_study FILE: one environment and objective, two seeds of 2 s
  printf 'study: {environments: [single_wall], objectives: [oavi], seeds: 2, duration_s: 2}\n' >"$1"
}

if [[ $SECTIONS == *contract* ]]; then
  # Parse errors of the command-line library keep the contract: one line, exit 1.
  expect_error missing_human "--human is required" "$CLI" map --config "$scene/config.yaml" --out m
  expect_error unknown_option "not expected: --bogus" "$CLI" map --config "$scene/config.yaml" \
    --human "$scene/human.yaml" --out m --bogus
  expect_error unknown_command "unknown command 'explode' (commands: map, heatmap, trial, study, world, replay)" "$CLI" explode
  expect_error no_command "A subcommand is required" "$CLI"
  expect_error seed_word "--seed: expected a whole number >= 0, got 'abc'" "$CLI" trial --env single_wall \
    --objective oavi --seed abc --out t
  expect_error seed_negative "got '-1'" "$CLI" trial --env single_wall --objective oavi --seed -1 --out t
  expect_error duration_word "--duration: expected a positive number, got 'soon'" "$CLI" trial --env single_wall \
    --objective oavi --duration soon --out t
  expect_error duration_zero "--duration: expected a positive number, got '0'" "$CLI" trial --env single_wall \
    --objective oavi --duration 0 --out t
  expect_error jobs_word "--jobs: expected a whole number >= 0, got 'many'" "$CLI" study --jobs many --out s
  expect_error merge_nothing "dirs is required" "$CLI" study merge --out m
  expect_error cave_negative "bad cave seed in 'cave:-1'" "$CLI" world --env cave:-1 --out w
  expect_error bad_objective "nbv" "$CLI" trial --env single_wall --objective nbv --out t
  check "nothing written by failed commands" test ! -e m -a ! -e t -a ! -e s -a ! -e w
  # --help still prints the usage and exits 0, for the tool and each command.
  for cmd in "" map heatmap world trial study "study merge"; do
    # shellcheck disable=SC2086
    if "$CLI" $cmd --help >help.out 2>help.err && grep -qi "usage" help.out && [ ! -s help.err ]; then ok
    else bad "--help of '$cmd'"; fi
  done
  # The grid lying away from the observation: an error, not an empty map.
  sed 's/min: \[-1.5, -6.0, -0.9\]/min: [100, 100, 100]/; s/max: \[10.5, 6.0, 3.9\]/max: [110, 110, 110]/' \
    "$scene/config.yaml" >far.yaml
  expect_error far_grid "lies outside the map" "$CLI" map --config far.yaml --human "$scene/human.yaml" --out far
  # A folder where cells.ply goes: the map fails before replacing any output.
  "$CLI" map --config "$scene/config.yaml" --human "$scene/human.yaml" --out D >/dev/null 2>&1
  echo '{"old": true}' >D/stats.json && rm D/cells.ply && mkdir D/cells.ply
  before=$(cksum <D/map.bt)
  expect_error map_folder_in_the_way "cannot write D/cells.ply: Is a directory" "$CLI" map \
    --config "$scene/config.yaml" --human "$scene/human.yaml" --robot "$scene/robot.yaml" --out D
  check "map.bt untouched" test "$before" = "$(cksum <D/map.bt)"
  check "stats.json untouched" grep -q old D/stats.json
  check "no temporaries left in D" test -z "$(find D -name '.*.tmp-*')"
fi

if [[ $SECTIONS == *commands* ]]; then
  expect_ok heatmap "$CLI" heatmap --out hm
  for f in csqmi roi_csqmi oavi roi map; do check "heatmap $f.csv and .png" test -s "hm/$f.csv" -a -s "hm/$f.png"; done
  check "heatmap CSV is 100 x 100" test "$(wc -l <hm/oavi.csv)" -eq 100
  expect_ok world "$CLI" world --env single_wall --out w
  check "world.ply is a PLY" test "$(head -c 4 w/world.ply)" = "ply"
  check "world.png is a PNG" test "$(head -c 4 w/world.png | tail -c 3)" = "PNG"
  expect_ok trial "$CLI" trial --env single_wall --objective oavi --seed 3 --duration 3 --out t
  for f in timeseries.csv summary.json map.bt map.ply trajectory.ply; do check "trial $f" test -s "t/$f"; done
  check "trial series: a header and t = 0..3" test "$(wc -l <t/timeseries.csv)" -eq 5
  check "trial summary: seed 3, 3 s" /usr/bin/python3 -c "import json,sys; s=json.load(open('t/summary.json'));
sys.exit(not (s['seed'] == 3 and s['duration_s'] == 3 and s['env'] == 'single_wall' and s['collisions'] == 0))"
fi

if [[ $SECTIONS == *study* ]]; then
  tiny_study tiny.yaml
  # The shell injection: a quote in --out reaches no shell, and the figures are drawn.
  evil="out';touch PWNED;'x"
  expect_ok study_quote "$CLI" study --config tiny.yaml --out "$evil" --jobs 2
  check "no shell ran the --out" test ! -e PWNED
  for f in trials.csv summary.json curves.csv report.md fig_entropy_single_wall.png fig_trajectories.png; do
    check "study $f" test -s "$evil/$f"
  done
  check "study: 2 trial rows" test "$(wc -l <"$evil/trials.csv")" -eq 3
  # Shards and their merge, into a quoted --out too.
  expect_ok shard1 "$CLI" study --config tiny.yaml --out sh1 --shard 1/2 --jobs 1
  expect_ok shard2 "$CLI" study --config tiny.yaml --out sh2 --shard 2/2 --jobs 1
  expect_ok merge "$CLI" study merge sh1 sh2 --out "m$evil"
  check "merge: no shell ran the --out" test ! -e PWNED
  check "merged trials.csv equals the unsharded one (but plan_ms and wall_s)" \
    test "$(cut -d, -f1-9 "m$evil/trials.csv")" = "$(cut -d, -f1-9 "$evil/trials.csv")"
  expect_error merge_other "holds a different study" "$CLI" study merge sh1 "$SRC/docs/results/paper_hw" --out m2
  check "a refused merge writes nothing" test ! -e m2
  # A user's world YAML from a folder outside the repository, run from elsewhere.
  mkdir -p own/worlds && printf 'v 0 0 0.1\nv 10 0 0.1\nv 10 8 0.1\nv 0 8 0.1\nv 4 4 0.1\nv 6 4 0.1\nv 6 4 2\nv 4 4 2\n%s\n' \
    'f 1 2 3
f 1 3 4
f 5 6 7
f 5 7 8' >own/worlds/room.obj
  printf 'name: my_room\nmesh: room.obj\nbox: {min: [0, 0, 0], max: [10, 8, 3]}\nhuman: {position: [5, 2, 1.6], yaw: 1.5708}\nhuman_range: 6\n' \
    >own/worlds/room.yaml
  printf 'study: {environments: [worlds/room.yaml], objectives: [roi_csqmi, oavi], seeds: 1, duration_s: 2}\n' >own/study.yaml
  expect_ok own_world "$CLI" study --config own/study.yaml --out own_out --jobs 2
  check "own world: trials under its name" test -s own_out/trials/my_room/oavi/seed_000/summary.json
  check "own world: in the report" grep -q '^### my_room' own_out/report.md
  check "own world: its groups hold the trials" grep -q '^| oavi | 1 |' own_out/report.md
  check "own world: its figure" test -s own_out/fig_entropy_my_room.png
  # A study that fails validation writes nothing; fixed, the same --out works.
  printf 'study: {environments: [nowhere], objectives: [oavi], seeds: 1, duration_s: 2}\n' >unknown.yaml
  expect_error unknown_env "study.environments: 'nowhere' is neither a built-in environment" "$CLI" study \
    --config unknown.yaml --out fixme
  check "unknown environment: no study.json" test ! -e fixme
  expect_ok fixed "$CLI" study --config tiny.yaml --out fixme --jobs 2
fi

if [[ $SECTIONS == *figures* ]]; then
  tiny_study tiny.yaml
  # A figure script that fails is an error (the report is still written).
  "$CLI" study --config tiny.yaml --out fig --jobs 2 >/dev/null 2>&1
  rm -f fig/fig_trajectories.png && mkdir fig/fig_trajectories.png
  expect_error figures_fail "drawing the figures of fig failed (the report and tables are written): .*study_figures.py: /usr/bin/python3 exited with status 1: IsADirectoryError" "$CLI" study --config tiny.yaml --out fig
  check "report still written" test -s fig/report.md
  # Killing the command kills the figure script it runs.
  printf 'import os, sys, time\nopen(sys.argv[1] + "/python.pid", "w").write(str(os.getpid()))\ntime.sleep(120)\n' >sleeper.py
  mkdir -p hk
  "$CLI" heatmap --out hk --plot-script sleeper.py >/dev/null 2>&1 &
  cli_pid=$!
  for _ in $(seq 600); do [ -s hk/python.pid ] && break; sleep 0.1; done
  py=$(cat hk/python.pid 2>/dev/null)
  kill -9 "$cli_pid" 2>/dev/null
  wait "$cli_pid" 2>/dev/null
  for _ in $(seq 50); do kill -0 "$py" 2>/dev/null || break; sleep 0.1; done
  if [ -n "$py" ] && ! kill -0 "$py" 2>/dev/null; then ok; else bad "figure script $py outlived its killed command"; kill -9 "$py" 2>/dev/null; fi
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
