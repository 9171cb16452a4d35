#!/usr/bin/env bash
# The whole GPU check in one run, for any machine with a CUDA GPU and nvcc (no SUMO needed):
# configure + build (CUDA on, SUMO off), the unit and gpu-labelled tests, compute-sanitizer memcheck and
# racecheck, and the benchmark of every backend on the paper grid (the MPC's use, tables off, and with the
# full tables) plus batched solves. Results go to $OUT (default out/gpu), at most 8 files: machine.txt,
# build.log (configure + build), ctest.log, sanitizers.log, bench.txt (every bench, batch and replay run,
# with the CUDA time breakdown), bench.json (their JSON, one object keyed by run), summary.txt and, with
# ECO_GPU_NCU=1, ncu.txt.
#
#   bash tools/gpu_check.sh            # everything
#   ECO_GPU_QUICK=1 bash tools/gpu_check.sh   # fewer bench problems (a smoke run)
#   ECO_GPU_ALL_TESTS=1 bash tools/gpu_check.sh   # build everything and run the CPU tests there too
#   ECO_GPU_BENCH_ONLY=1 bash tools/gpu_check.sh  # the benchmarks alone (no tests, no sanitizers)
#   ECO_GPU_COMPARE="base=DIR ..." bash tools/gpu_check.sh   # also bench other versions of gpu/ on this card
#                                   (default: each folder of .deps/gpu-variants/, by its name)
#   ECO_GPU_NCU=1 bash tools/gpu_check.sh   # also each kernel's time (Nsight Compute) -> ncu.txt
#   ECO_GPU_REPLAY_BACKENDS=cuda bash tools/gpu_check.sh   # replay on these backends (default: cuda cpu-parallel)
#
# ECO_GPU_COMPARE: each DIR holds the files of another gpu/ folder (say the last commit's:
# `git archive HEAD~1 gpu | tar -x -C DIR --strip-components=1`, kept in an ignored folder that the run
# carries); a copy of this tree with it is built alongside, and its 200-problem CUDA bench runs next to this
# tree's, twice, interleaved: timings from another machine or card do not compare.
#
# What the machine lacks of ecodrive's Debian libraries (Boost.Program_options, Highway, nlohmann-json, pugixml,
# OpenSSL) comes from the .deb files carried in .deps/debs/: tools/gpu_deps.sh says which and how to fetch them.
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-out/gpu}
mkdir -p "$OUT"
build=build/gpu-check
quick=${ECO_GPU_QUICK:-0}
bench_only=${ECO_GPU_BENCH_ONLY:-0}

{
  date -u
  nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv 2>&1
  nvcc --version | tail -2
  lscpu | grep -E 'Model name|^CPU\(s\)'
  g++ --version | head -1
} > "$OUT/machine.txt" 2>&1
cat "$OUT/machine.txt"

source tools/gpu_deps.sh

compare_names=()
compare_pids=()
# Without ECO_GPU_COMPARE, every folder of .deps/gpu-variants/ (ignored, carried with .deps) is compared.
if [[ -z ${ECO_GPU_COMPARE:-} ]]; then
  for dir in .deps/gpu-variants/*/; do
    [[ -d $dir ]] && ECO_GPU_COMPARE+="${ECO_GPU_COMPARE:+ }$(basename "$dir")=${dir%/}"
  done
fi
for spec in ${ECO_GPU_COMPARE:-}; do
  name=${spec%%=*}
  src=/tmp/eco-compare/$name
  rm -rf "$src" && mkdir -p "$src"
  for f in $(ls -A | grep -vx -e build -e .git -e .deps -e out); do cp -r "$f" "$src/"; done
  rm -rf "$src/gpu" && cp -r "${spec#*=}" "$src/gpu"
  (cmake -S "$src" -B "$src/build" -DCMAKE_BUILD_TYPE=Release -DECO_ENABLE_SUMO=OFF "${dep_args[@]}" &&
     cmake --build "$src/build" -j"$(nproc)" --target ecodrive) > "$src.log" 2>&1 &
  compare_names+=("$name")
  compare_pids+=($!)
done

set -e
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DECO_ENABLE_SUMO=OFF "${dep_args[@]}" > "$OUT/build.log" 2>&1 \
  || { tail -30 "$OUT/build.log"; exit 1; }
grep 'ecodrive:' "$OUT/build.log"
targets=(ecodrive test_cuda_equivalence test_cuda_selection test_cuda_corridor_dp)
[[ ${ECO_GPU_ALL_TESTS:-0} == 1 ]] && targets=(all)
cmake --build "$build" -j"$(nproc)" --target "${targets[@]}" >> "$OUT/build.log" 2>&1 \
  || { grep -E 'error' -A3 "$OUT/build.log" | head -60; exit 1; }
grep -E 'registers|spill' "$OUT/build.log" | sort | uniq -c | head -20 || true
set +e
compare_bins=()
for i in "${!compare_names[@]}"; do
  name=${compare_names[$i]}
  if wait "${compare_pids[$i]}"; then
    compare_bins+=("$name=/tmp/eco-compare/$name/build/tools/ecodrive")
  else
    echo "gpu_check: compare $name did not build:"; tail -20 "/tmp/eco-compare/$name.log"
  fi
done

status=0
json_dir=$(mktemp -d)  # one JSON per run, merged into bench.json at the end
trap 'rm -rf "$json_dir"' EXIT

bench=$build/tools/ecodrive

n=30
[[ $quick == 1 ]] && n=10
export ECO_CUDA_PROFILE=1  # the CUDA solver prints where a solve's time goes
{
  echo "== bench --grid paper (tables off: the MPC's use)"
  "$bench" bench --grid paper --backend cuda,cpu-parallel,cpu-serial --problems $n --json "$json_dir/paper.json" 2>&1 \
    || status=1
  for run in 1 2; do
    echo "== bench --grid paper --backend cuda --problems 200 (run $run)"
    "$bench" bench --grid paper --backend cuda --problems 200 --json "$json_dir/paper_cuda200_$run.json" 2>&1 \
      || status=1
    for cmp in "${compare_bins[@]}"; do
      echo "== compare ${cmp%%=*} (run $run): bench --grid paper --backend cuda --problems 200"
      "${cmp#*=}" bench --grid paper --backend cuda --problems 200 \
        --json "$json_dir/compare_${cmp%%=*}_paper_cuda200_$run.json" 2>&1 || status=1
    done
  done
  echo "== bench --grid paper --backend cuda --problems 200 --full-tables"
  "$bench" bench --grid paper --backend cuda --problems 200 --full-tables \
    --json "$json_dir/paper_cuda200_full_tables.json" 2>&1 || status=1
  for k in 1 8 64; do
    echo "== bench --grid paper --backend cuda --problems 64 --batch $k"
    "$bench" bench --grid paper --backend cuda --problems 64 --batch $k --json "$json_dir/batch_$k.json" 2>&1 \
      | tail -3 || status=1
  done
  # A recorded co-simulation (`ecodrive run --controller dp-mpc --record-mpc FILE` on a machine with SUMO),
  # re-solved here: the same horizons on the GPU and on all CPU cores.
  for rec in ${ECO_MPC_RECORDS:-out/*.mpc}; do
    [[ -f $rec ]] || continue
    for b in ${ECO_GPU_REPLAY_BACKENDS:-cuda cpu-parallel}; do
      echo "== mpc-replay --record $rec --backend $b"
      "$bench" mpc-replay --record "$rec" --backend $b --json "$json_dir/replay_$(basename "$rec" .mpc)_$b.json" 2>&1 \
        | tail -4 || status=1
    done
  done
} > "$OUT/bench.txt" 2>&1  # not through a pipe: the block must run in this shell to set status
cat "$OUT/bench.txt"
grep -q 'cuda profile' "$OUT/bench.txt" || status=1

: > "$OUT/ctest.log"
: > "$OUT/sanitizers.log"
if [[ $bench_only != 1 ]]; then
  if [[ ${ECO_GPU_ALL_TESTS:-0} == 1 ]]; then  # the CPU suite too (CI runs it anyway)
    ctest --test-dir "$build" --output-on-failure -j4 -LE gpu >> "$OUT/ctest.log" 2>&1 || status=1
    tail -5 "$OUT/ctest.log"
  fi
  ctest --test-dir "$build" --output-on-failure -V -L gpu >> "$OUT/ctest.log" 2>&1 || status=1
  grep -E '^\S*[0-9]+: (full route|120 random|bench sequence|corridor DP|bench run)|tests passed|Failed|FAILED|Passed|Skipped' \
    "$OUT/ctest.log" | head -40

  # Sanitizers (after the timings: they are the slow part): memcheck on the paper-grid bench (tables off, the
  # default) and on the tables-off test (the host-layer copy), racecheck (much slower: it tracks every
  # shared-memory access) on the coarse grid, which runs the same kernels with fewer blocks, with the tables off
  # and on, and on one paper-grid problem; both on the corridor DP's kernel (urban's recorded solves).
  {
    echo "== memcheck: bench --grid paper --problems 2"
    compute-sanitizer --tool memcheck --error-exitcode 9 "$bench" bench --grid paper --backend cuda --problems 2 2>&1 \
      || status=1
    echo "== memcheck: test_cuda_equivalence --gtest_filter=*TablesOff*"
    compute-sanitizer --tool memcheck --error-exitcode 9 "$build/tests/test_cuda_equivalence" \
      --gtest_filter='*TablesOff*' 2>&1 || status=1
    for tables in "" --full-tables; do
      echo "== racecheck: bench --grid coarse --problems 2 $tables"
      compute-sanitizer --tool racecheck --racecheck-report all --error-exitcode 9 "$bench" bench --grid coarse \
        --backend cuda --problems 2 $tables 2>&1 || status=1
    done
    echo "== racecheck: bench --grid paper --problems 1"
    timeout 90 compute-sanitizer --tool racecheck --racecheck-report all --error-exitcode 9 "$bench" bench \
      --grid paper --backend cuda --problems 1 2>&1 || status=1
    for tool in memcheck racecheck; do  # the corridor DP's kernel on urban's recorded solves
      echo "== $tool: test_cuda_corridor_dp --gtest_filter=*UrbanSolves*"
      timeout 120 compute-sanitizer --tool $tool --error-exitcode 9 "$build/tests/test_cuda_corridor_dp" \
        --gtest_filter='*UrbanSolves*' 2>&1 || status=1
    done
  } > "$OUT/sanitizers.log"
  grep -E '^== |ERROR SUMMARY|RACECHECK SUMMARY|PASSED|FAILED' "$OUT/sanitizers.log"
fi

{
  echo "{"
  sep=""
  for f in "$json_dir"/*.json; do
    [[ -f $f ]] || continue
    printf '%s"%s": ' "$sep" "$(basename "$f" .json)"
    cat "$f"
    sep=","
  done
  echo "}"
} > "$OUT/bench.json"

{
  cat "$OUT/machine.txt"
  grep -E 'tests passed|Failed|FAILED|Skipped' "$OUT/ctest.log" | head -20
  grep -E '^== |ERROR SUMMARY|RACECHECK SUMMARY' "$OUT/sanitizers.log"
  grep -E '^== |^cuda |cuda profile|tables returned' "$OUT/bench.txt"
  echo "gpu_check: status $status"
} > "$OUT/summary.txt"

# Each kernel's time on the device, one launch after another (Nsight Compute serialises them: no overlap of
# programmatic dependent launches), over a bench of 2 problems, for this tree and the first compare; then
# where the relax kernel's warps wait.
if [[ ${ECO_GPU_NCU:-0} == 1 ]] && command -v ncu > /dev/null; then
  {
    for cmp in "this=$bench" "${compare_bins[@]:0:1}"; do
      echo "== ncu ${cmp%%=*}: gpu__time_duration per kernel, bench --grid paper --backend cuda --problems 2"
      ncu --metrics gpu__time_duration.sum "${cmp#*=}" bench --grid paper --backend cuda --problems 2 2>&1 \
        | grep -E '^  [a-zA-Z].*\(|gpu__time_duration' | sed -E 's/\(anonymous namespace\):://; s/^  ([^(]*)\(.*/  \1/'
    done
    echo "== ncu this: relaxKernel of the second solve's tenth step"
    ncu --section SpeedOfLight --section Occupancy --section LaunchStats --section WarpStateStats \
      --section SchedulerStats -k regex:relaxKernel --launch-skip 28 --launch-count 1 "$bench" bench --grid paper \
      --backend cuda --problems 2 2>&1 | grep -vE '^==PROF==|^\s*$'
    echo "== ncu this: forwardKernel of the second solve"
    ncu --section SpeedOfLight --section WarpStateStats --section SchedulerStats -k regex:forwardKernel \
      --launch-skip 1 --launch-count 1 "$bench" bench --grid paper --backend cuda --problems 2 2>&1 \
      | grep -vE '^==PROF==|^\s*$'
  } > "$OUT/ncu.txt" 2>&1
fi

echo "gpu_check: status $status"
exit $status
