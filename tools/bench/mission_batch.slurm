#!/usr/bin/env bash
# The mission benchmark as a Slurm job array: one task per start, each an independent
# process addressed by its seed, as tools/bench/mission_batch.sh runs them with GNU parallel
# on one machine. Submit from the repository root after building:
#   sbatch --array=0-99 tools/bench/mission_batch.slurm hrp5p oracle
#   sbatch --array=0-9 --gres=gpu:1 tools/bench/mission_batch.slurm hrp2kai real
# Each task writes runs/PROFILE-SEED/ (its report, summary.json); tabulate afterwards with
#   cat runs/*/summary.json
#SBATCH --job-name=vkloco-mission
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
#SBATCH --output=runs/slurm-%A_%a.log
set -euo pipefail
profile=${1:-hrp5p}
perception=${2:-oracle}
seed=${SLURM_ARRAY_TASK_ID:?run this script with sbatch --array}
# The real perception's tasks share one enriched map: give them a shared cache folder.
export VKLOCO_CACHE_DIR=${VKLOCO_CACHE_DIR:-$PWD/runs/cache}
exec build/release/tools/vkloco mission assets/missions/bobbin.json --profile "$profile" \
  --perception "$perception" --seed "$seed" --out "runs/$profile-$seed" --overwrite
