#!/usr/bin/env bash
# Copyright 2026 The sdof_ros authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

# Run the test suite N times from a fresh clone, to show it does not depend on the machine.
#
#   scripts/repeat_suite.sh [-n RUNS] [--load] [--keep]
#
# Clones this repository's HEAD into a temporary directory and runs `make test` there RUNS
# times (3 by default; the first also sets up the virtual environment). With --load, a busy
# loop spins on every core during the runs, as a machine shared with other work would. Each
# run's output goes to <clone>/repeat-<i>.log; the summary says how many runs in a row passed
# and how long each took. Exits 1 if any run failed. Not part of `make test`.
set -euo pipefail

runs=3
load=0
keep=0
while [ $# -gt 0 ]; do
    case "$1" in
        -n) runs="$2"; shift 2 ;;
        --load) load=1; shift ;;
        --keep) keep=1; shift ;;
        -h|--help) sed -n '17,24p' "$0"; exit 0 ;;
        *) echo "error: unknown option $1" >&2; exit 2 ;;
    esac
done

source_dir="$(cd "$(dirname "$0")/.." && pwd)"
clone="$(mktemp -d)"
git clone --quiet "$source_dir" "$clone"
echo "clone of $(git -C "$source_dir" rev-parse --short HEAD) in $clone"

busy=()
cleanup() {
    for pid in "${busy[@]}"; do kill "$pid" 2>/dev/null || true; done
    if [ "$keep" = 0 ] && [ "${failed:-1}" = 0 ]; then rm -rf "$clone"; fi
}
trap cleanup EXIT
if [ "$load" = 1 ]; then
    for _ in $(seq "$(nproc)"); do
        bash -c 'while :; do :; done' &
        busy+=("$!")
    done
    echo "busy loops on $(nproc) cores: ${busy[*]}"
fi

failed=0
clean_in_a_row=0
for i in $(seq "$runs"); do
    start=$(date +%s)
    if make -C "$clone" test > "$clone/repeat-$i.log" 2>&1; then
        clean_in_a_row=$((clean_in_a_row + 1))
        verdict=passed
    else
        failed=1
        clean_in_a_row=0
        verdict="FAILED (see $clone/repeat-$i.log)"
    fi
    summary=$(grep -E '^=+ .*(passed|failed).* =+$' "$clone/repeat-$i.log" | tail -1 || true)
    echo "run $i: $verdict in $(( $(date +%s) - start )) s: $summary"
done
echo "$clean_in_a_row clean runs in a row of $runs$([ "$load" = 1 ] && echo ', under load')"
exit "$failed"
