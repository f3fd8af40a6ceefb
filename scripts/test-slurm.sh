#!/usr/bin/env bash
# The real-Slurm test of `srt slurm`, for developers and CI (.ci/run): on a throwaway cluster
# on this machine (scripts/slurm-local-cluster.sh: munge, slurmctld, 4 slurmd on loopback),
# renders an SPD scene (scenes/balls.nff) with jittered 3x3 super sampling as 4 and as 7 array
# tasks with `srt slurm --wait` and compares each merged image's bytes with a one-machine
# `srt render` with the same options; then removes two parts and the image and resumes
# (`--resume` reruns those two tasks only), and makes one task fail (a folder in its part's
# place) and checks that --wait names it, exits 4 and a resume after the fix gives the bytes.
#
#   scripts/test-slurm.sh [SRT]    SRT: the srt binary (default target/release/srt, else
#                                  target/debug/srt; build one first: cargo build -p srt-cli)
#
# Needs root (the cluster's daemons run jobs as root) and Debian's slurmctld, slurmd,
# slurm-client and munge, installed with apt-get when missing. Where that cannot be, it says
# "skipped: …" and exits 0. Everything lives in a fresh temporary folder, removed at the end,
# and the daemons are stopped by PID on every exit path.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
# shellcheck source=scripts/slurm-local-cluster.sh
. scripts/slurm-local-cluster.sh

if ! why=$(srt_slurm_available); then
  echo "skipped: the Slurm test needs a local Slurm cluster: $why"
  exit 0
fi
srt=${1:-}
if [ -z "$srt" ]; then
  for candidate in target/release/srt target/debug/srt; do
    if [ -x "$candidate" ]; then
      srt=$candidate
      break
    fi
  done
fi
if [ -z "$srt" ] || [ ! -x "$srt" ]; then
  echo "no srt binary${srt:+ at $srt}: build one (cargo build -p srt-cli) or name it" >&2
  exit 2
fi
srt=$(realpath "$srt")

w=$(mktemp -d "${TMPDIR:-/tmp}/srt-slurm-test.XXXXXX")
export SRT_SLURM_DIR=$w/cluster
cleanup() {
  srt_slurm_down
  rm -rf "$w"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
t0=$SECONDS
srt_slurm_up

scene=$root/scenes/balls.nff
opts=(--size 120x90 --ss 3 --jitter --seed 5)
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
"$srt" render "$scene" "${opts[@]}" --quiet -o "$w/one.png"

# The printed script is valid sh and names the array.
"$srt" slurm "$scene" --tasks 4 -o "$w/printed.png" --print "${opts[@]}" >"$w/submit.sh"
sh -n "$w/submit.sh" || fail "srt slurm --print wrote no valid shell script"
grep -q -- '--array=0-3 ' "$w/submit.sh" || fail "srt slurm --print: no --array=0-3"

for n in 4 7; do
  t=$SECONDS
  "$srt" slurm "$scene" --tasks "$n" -o "$w/tasks$n.png" --wait "${opts[@]}"
  cmp "$w/one.png" "$w/tasks$n.png" || fail "$n tasks: the merged image differs from srt render's"
  echo "ok: $n tasks on Slurm give srt render's bytes ($((SECONDS - t)) s)"
done

# Resume: two parts and the image gone; only those two tasks run again.
parts=$w/tasks7.parts
rm "$parts/part-2-of-7.srtpart" "$parts/part-5-of-7.srtpart" "$w/tasks7.png"
t=$SECONDS
"$srt" slurm "$scene" --tasks 7 -o "$w/tasks7.png" --resume --wait "${opts[@]}" | tee "$w/resume.out"
grep -q '2 of 7 tasks (array 2,5)' "$w/resume.out" || fail "--resume did not rerun exactly tasks 2 and 5"
cmp "$w/one.png" "$w/tasks7.png" || fail "resumed: the merged image differs from srt render's"
echo "ok: --resume reruns the missing parts only and gives srt render's bytes ($((SECONDS - t)) s)"

# A failing task: a folder where part 4 goes, so task 4 cannot write it.
rm "$parts/part-4-of-7.srtpart" "$w/tasks7.png"
mkdir "$parts/part-4-of-7.srtpart"
t=$SECONDS
rc=0
"$srt" slurm "$scene" --tasks 7 -o "$w/tasks7.png" --resume --wait "${opts[@]}" 2>"$w/fail.err" || rc=$?
cat "$w/fail.err"
[ "$rc" = 4 ] || fail "a failed task: srt slurm --wait exited $rc, not 4"
grep -q "task 4 of job [0-9]*: FAILED" "$w/fail.err" || fail "the failed task 4 is not named"
grep -q "task-4.log" "$w/fail.err" || fail "the failed task's log is not named"
if grep -q "merge.log ends" "$w/fail.err"; then fail "the log of an earlier merge is quoted"; fi
[ ! -e "$w/tasks7.png" ] || fail "an image was merged without part 4"
rmdir "$parts/part-4-of-7.srtpart"
"$srt" slurm "$scene" --tasks 7 -o "$w/tasks7.png" --resume --wait "${opts[@]}"
cmp "$w/one.png" "$w/tasks7.png" || fail "resumed after a failure: the merged image differs"
echo "ok: a failed task is named with its log, exit 4; resuming gives srt render's bytes ($((SECONDS - t)) s)"

echo "ok: the Slurm test passed in $((SECONDS - t0)) s"
