#!/bin/bash
# seqsync eval and sweep across the nodes of a Slurm cluster (docs/performance.md, "Evaluation
# across processes"): one MPI rank per node, each using all the cores Slurm gives it (--threads 0).
# Only rank 0 prints and writes; the output equals a single process's byte for byte.
#
#   sbatch examples/sweep/slurm.sbatch
#
#SBATCH --job-name=seqsync-sweep
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=01:00:00
#SBATCH --output=seqsync-sweep-%j.log
set -euo pipefail
# seqsync built with SEQSYNC_BUILD_MPI against the cluster's MPI, installed on a shared file system.
SEQSYNC="${SEQSYNC:-$HOME/seqsync/build/seqsync}"

# With Slurm's PMIx (srun --mpi=list shows what the cluster has):
srun --mpi=pmix "$SEQSYNC" sweep examples/sweep/grid.json --threads "$SLURM_CPUS_PER_TASK" -o "sweep-$SLURM_JOB_ID"
# Or through Open MPI's launcher inside the allocation (it reads the node list from Slurm):
#   mpirun -n "$SLURM_NTASKS" --map-by node "$SEQSYNC" eval --scene box --trials 1000 --seed 3 \
#     --threads "$SLURM_CPUS_PER_TASK" -o "eval-$SLURM_JOB_ID"
