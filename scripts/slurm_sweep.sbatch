#!/bin/bash
# Runs an ecodrive sweep on a Slurm cluster: one MPI rank per job slot, one core per rank
# (a training run is single-threaded at the paper's E = 1; evaluations use eval.threads).
#
#   sbatch scripts/slurm_sweep.sbatch configs/sweeps/paper.yaml runs/sweeps/paper
#   sbatch --ntasks=15 scripts/slurm_sweep.sbatch configs/sweeps/seeds_lr_grid.yaml runs/sweeps/lr_grid
#
# Ranks take the next unfinished job as they become free (file-based claims in OUT/.sweep/,
# so OUT must be on a file system every node mounts). If the allocation ends or a node dies,
# resubmit the same command: finished jobs are skipped and interrupted training runs resume
# from their newest checkpoint (Slurm sends SIGTERM first: running trainings then write a
# checkpoint and the sweep exits 143). Build with MPI (scripts/setup.sh installs OpenMPI);
# `srun` works when the cluster's Slurm has PMIx (srun --mpi=pmix); otherwise OpenMPI's
# `mpirun` reads the allocation itself.
#SBATCH --job-name=ecodrive-sweep
#SBATCH --ntasks=7
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --signal=TERM@120
#SBATCH --output=ecodrive-sweep-%j.log
set -euo pipefail
sweep=${1:?usage: sbatch scripts/slurm_sweep.sbatch SWEEP.yaml OUT_DIR}
out=${2:?usage: sbatch scripts/slurm_sweep.sbatch SWEEP.yaml OUT_DIR}
cd "${SLURM_SUBMIT_DIR:-.}"
export OPENBLAS_NUM_THREADS=1
if srun --mpi=list 2>/dev/null | grep -q pmix; then
  srun --mpi=pmix build/bin/ecodrive sweep "$sweep" --out "$out"
else
  mpirun -n "${SLURM_NTASKS:-1}" build/bin/ecodrive sweep "$sweep" --out "$out"
fi
