#!/usr/bin/env bash
# Segment-parallel encode as a Slurm job array: task i encodes segment i
# (GOPS_PER_SEGMENT GOPs), and a dependent job joins the segments.
#
#   frames=$(meshwave info --counts walk.pc2 | cut -d" " -f1)
#   n=$(( (frames + 128 * 4 - 1) / (128 * 4) ))
#   jid=$(sbatch --parsable --array=0-$((n - 1)) scripts/cluster/slurm-encode.sbatch walk.pc2 parts/ 4 --quality 70)
#   sbatch --dependency=afterok:$jid --wrap "meshwave concat parts/part-*.mwv -o walk.mwv"
#
# Every task reads the whole input's header data (the header chunks depend on
# the input and the settings only), so the input must be on storage every node sees.
#SBATCH --job-name=meshwave-encode
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --output=meshwave-%A_%a.log
set -euo pipefail
in="$1" parts="$2" per="$3"
shift 3
mw="${MESHWAVE:-meshwave}"
gop=128
args=("$@")
for ((i = 0; i < ${#args[@]}; ++i)); do [ "${args[i]}" = "--gop" ] && gop="${args[i + 1]}"; done
i="${SLURM_ARRAY_TASK_ID:?run as a job array}"
frames=$("$mw" info --counts "$in" | cut -d" " -f1)
a=$((i * gop * per))
b=$((a + gop * per < frames ? a + gop * per : frames))
mkdir -p "$parts"
# concat puts the segments in frame order itself; the padding only keeps listings tidy.
"$mw" encode "$in" -o "$parts/part-$(printf %05d "$i").mwv" --frames "$a:$b" --threads "${SLURM_CPUS_PER_TASK:-2}" \
  --max-memory "${SLURM_MEM_PER_NODE:-4096}M" "$@"
