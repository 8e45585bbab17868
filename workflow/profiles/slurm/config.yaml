# Example Snakemake profile for a SLURM cluster (Snakemake 7.21's built-in SLURM executor).
# The workflow does not change: from the repository root, on a login node whose file system the
# compute nodes share,
#   snakemake --profile workflow/profiles/slurm --config problems=LIST out=DIR
# Each problem is one sbatch job (rule `problem`: scripts/adapt on one input); the summary runs on
# the login node (a local rule). Copy this folder and set your account and partition first; every
# key is a Snakemake command-line option without its leading dashes (docs/scale.md).
slurm: true
jobs: 100                  # sbatch jobs in the queue at once
latency-wait: 60           # seconds to wait for a job's output to appear on the shared file system
rerun-incomplete: true     # after a killed run: redo the jobs that were running (docs/scale.md)
keep-going: true           # a job lost to the cluster (node failure, time limit) does not stop the others
max-status-checks-per-second: 1
default-resources:
  - slurm_account=CHANGE-ME   # sbatch -A
  - slurm_partition=CHANGE-ME # sbatch -p
  - runtime=30                # minutes (sbatch -t), per problem
  - mem_mb=4000               # MiB (sbatch --mem), per problem
set-threads:
  - problem=2              # regions meshed in parallel inside a problem (adapt -j); sbatch --cpus-per-task
