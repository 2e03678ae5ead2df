#!/usr/bin/env bash
# A fuzzing campaign of one target of the checking build (docs/robustness.md):
#   tests/fuzz/campaign.sh TARGET [RUNS]
# TARGET: gmsh, vtk_legacy, vtk_xml, surface, scene, sweep. RUNS: executions (default 1000000), in
# one process (run two campaigns side by side on two cores). The corpus grows in
# build-sanitize/tests/fuzz/corpus/TARGET; findings land in build-sanitize/tests/fuzz/artifacts.
# Needs `./setup.sh --test` (or the checking build's configure and build) first.
# SORO_FUZZ_FORK=N runs N worker processes (libFuzzer -fork=N; RUNS counts all their executions):
# the surface target spends most of its time in page faults of assimp's 1 MiB read buffer, which
# AddressSanitizer maps afresh for every input (about 250 inputs/s on one core here).
# Prints libFuzzer's final figures: executions, coverage (cov: edges, ft: features), corpus.
set -euo pipefail
cd "$(dirname "$0")/../.."
target=${1:?usage: tests/fuzz/campaign.sh TARGET [RUNS]}
runs=${2:-1000000}
build=${SORO_SANITIZE_BUILD_DIR:-build-sanitize}
fuzzer=$build/bin/fuzz_$target
dir=$build/tests/fuzz
[ -x "$fuzzer" ] || { echo "campaign: no $fuzzer (run ./setup.sh --test first)" >&2; exit 2; }
[ -d "$dir/seeds/$target" ] || "$build/bin/fuzz_seed_corpus" . "$dir/seeds" > /dev/null
dict=()
case $target in
  gmsh | vtk_legacy | vtk_xml | sweep) dict=(-dict=tests/fuzz/dict/$target.dict) ;;
  scene) dict=(-dict=$dir/seeds/scene.dict) ;;
esac
mkdir -p "$dir/corpus/$target" "$dir/artifacts"
export OPENBLAS_NUM_THREADS=1 OMP_THREAD_LIMIT=1 LSAN_OPTIONS=suppressions=$PWD/tests/fuzz/lsan.supp
start=$(date +%s)
fork=()
[ -n "${SORO_FUZZ_FORK:-}" ] && fork=(-fork="$SORO_FUZZ_FORK")
"$fuzzer" "${fork[@]}" -runs="$runs" -timeout=1 -rss_limit_mb=2048 "${dict[@]}" \
  -artifact_prefix="$dir/artifacts/$target-" -print_final_stats=1 "$dir/corpus/$target" "$dir/seeds/$target" \
  > "$dir/campaign-$target.log" 2>&1 || status=$?
grep -aE "^#[0-9]+\s+(DONE|INITED)|stat::|INFO: fuzzed for|ERROR|SUMMARY|Test unit written|==[0-9]+==" "$dir/campaign-$target.log" || true
[ ${#fork[@]} -eq 0 ] || grep -aE "^#[0-9]+: cov" "$dir/campaign-$target.log" | tail -1  # fork mode's last figures
echo "campaign $target: $(( $(date +%s) - start )) s, exit status ${status:-0}, log in $dir/campaign-$target.log"
exit "${status:-0}"
