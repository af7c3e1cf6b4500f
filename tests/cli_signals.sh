#!/usr/bin/env bash
# cli_signals.sh: a signal while the outputs are written leaves nothing behind. run, compare, fit,
# material fit and sweep are each held at output time by a slow fake gnuplot first in PATH (it
# records its pid and sleeps); SIGINT or SIGTERM then must end the program by that signal, kill
# gnuplot, and leave no output, no NAME.tmp-XXXXXX and no directory it made. Then a full disk
# (a 16 KiB tmpfs, where unshare can mount one): run, compare and sweep say "No space left on
# device" and name the file.
# Usage: cli_signals.sh SETAE SRCDIR
set -u
SETAE=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
M=$SRC/models

mkdir "$T/bin"
cat >"$T/bin/gnuplot" <<'GP'
#!/bin/sh
echo $$ >"$GP_PID"
exec sleep 60
GP
chmod +x "$T/bin/gnuplot"

# A background job of a script starts with SIGINT ignored: env gives the program the default
# actions back (as a terminal's foreground job has them).
if env --default-signal=INT true 2>/dev/null; then
  DFL=(env --default-signal=INT,TERM)
else
  DFL=()
  echo "note: env --default-signal not available; SIGINT cases run with SIGINT as inherited" >&2
fi

# the data for fit: Q(t) of the scene's unloading
S=$M/schapery_standard_solid.ini
"$SETAE" run "$S" --out "$T/run.csv" >/dev/null || fail "run for the fit data"
awk -F, 'NR > 1 && $1 > 20.0001 && $1 > last { print $1 "," $4; last = $1 }
  BEGIN { print "t,Q" }' "$T/run.csv" >"$T/q.csv"

# held NAME SIGNAL COMMAND...: the command, its outputs in $T/o, gets SIGNAL once gnuplot runs
held() {
  local what=$1 sig=$2
  shift 2
  rm -rf "$T/o" "$T/gp.pid"
  mkdir "$T/o"
  GP_PID=$T/gp.pid PATH="$T/bin:$PATH" "${DFL[@]}" "$SETAE" "$@" >"$T/held.out" 2>"$T/held.err" &
  local pid=$! k
  for k in $(seq 1 600); do
    [ -s "$T/gp.pid" ] && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.05
  done
  if [ ! -s "$T/gp.pid" ]; then
    fail "$what: gnuplot never started ($(cat "$T/held.err"))"
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    return
  fi
  kill -"$sig" "$pid"
  wait "$pid" 2>/dev/null
  local rc=$? want
  want=$((128 + $(kill -l "$sig")))
  [ $rc -eq $want ] || fail "$what: SIG$sig: exit code $rc, want $want ($(cat "$T/held.err"))"
  local gp
  gp=$(cat "$T/gp.pid")
  if kill -0 "$gp" 2>/dev/null; then
    fail "$what: SIG$sig: gnuplot (pid $gp) still runs"
    kill -KILL "$gp" 2>/dev/null
  fi
  local left
  left=$(cd "$T/o" && find . -mindepth 1 | tr '\n' ' ')
  [ -z "$left" ] || fail "$what: SIG$sig: left behind: $left"
}

D=$SRC/tests/inputs/scene_discrete_slp.ini
for sig in INT TERM; do
  held "run" $sig run "$D" --out "$T/o/h.csv" --pillars-at 0.5 --pillars-out "$T/o/p.csv"
  held "compare" $sig compare "$M/winkler_slp.ini" "$M/slp_standard_solid.ini" --out-dir "$T/o/cmp"
  held "fit" $sig fit "$S" "$T/q.csv" --vary adhesion.p_c --start 0.08 --plot "$T/o/fit.png" \
    --out "$T/o/fitted.ini"
  held "material fit" $sig material fit "$M/materials/dma_example.csv" --out "$T/o/fit.ini" \
    --plot "$T/o/fit.png"
  held "sweep" $sig sweep "$M/winkler_slp.ini" --vary protocol.V=0.01,0.02 --out "$T/o/map.csv" \
    --plot "$T/o/map.png"
done
held "sweep" HUP sweep "$M/winkler_slp.ini" --vary protocol.V=0.01,0.02 --out "$T/o/map.csv" \
  --plot "$T/o/map.png"

# ---- a full disk
if unshare -rm true 2>/dev/null; then
  NS=(unshare -rm)
elif unshare -m true 2>/dev/null; then
  NS=(unshare -m)
else
  NS=()
fi
if [ ${#NS[@]} -gt 0 ] && "${NS[@]}" sh -c "mount -t tmpfs -o size=16k tmpfs '$T/bin'" 2>/dev/null; then
  mkdir "$T/full"
  cat >"$T/full.sh" <<FULL
mount -t tmpfs -o size=16k tmpfs "$T/full" || exit 99
F=$T/full
"$SETAE" run "$M/winkler_slp.ini" --out "\$F/a.csv" >/dev/null 2>"$T/full_run.err"; echo "run \$?"
"$SETAE" compare "$M/winkler_slp.ini" "$M/slp_standard_solid.ini" --out-dir "\$F/cmp" >/dev/null 2>"$T/full_cmp.err"; echo "compare \$?"
"$SETAE" sweep "$M/winkler_slp.ini" --vary protocol.V=0.01:0.04:300 --out "\$F/m.csv" >/dev/null 2>"$T/full_sweep.err"; echo "sweep \$?"
echo "left \$(ls -A "\$F" | tr '\n' ' ')"
FULL
  PATH="$T/none:$PATH" "${NS[@]}" bash "$T/full.sh" >"$T/full.out" 2>&1
  [ -n "${VERBOSE:-}" ] && cat "$T/full.out" "$T"/full_*.err >&2
  grep -q "^run 2$" "$T/full.out" || fail "full disk: run: $(cat "$T/full.out")"
  grep -q "^compare 2$" "$T/full.out" || fail "full disk: compare: $(cat "$T/full.out")"
  grep -q "^sweep 2$" "$T/full.out" || fail "full disk: sweep: $(cat "$T/full.out")"
  grep -q "^left $" "$T/full.out" || fail "full disk: $(grep '^left' "$T/full.out")"
  grep -q "a.csv: cannot write: No space left on device" "$T/full_run.err" ||
    fail "full disk: run says '$(cat "$T/full_run.err")'"
  grep -q "cmp/.*csv: cannot write: No space left on device" "$T/full_cmp.err" ||
    fail "full disk: compare says '$(cat "$T/full_cmp.err")'"
  grep -q "m.csv: .*No space left on device" "$T/full_sweep.err" ||
    fail "full disk: sweep says '$(cat "$T/full_sweep.err")'"
else
  echo "note: no tmpfs can be mounted here (unshare); the full-disk cases are covered by test_output_full" >&2
fi

if [ $fails -ne 0 ]; then
  echo "$fails failure(s)" >&2
  exit 1
fi
echo "all cli signal checks passed"
