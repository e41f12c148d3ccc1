# Run the same DAG on a SLURM cluster through snakemake-executor-plugin-slurm:
#   snakemake --workflow-profile workflow/profiles/slurm all
# Every rule declares mem_mb and runtime (minutes) and its threads; the plugin turns them into sbatch --mem,
# --time and --cpus-per-task. The chunked noise sweep (noise_chunk, one job per chunk of sigma levels), the
# trained seeds and their exports fan out as separate jobs.
#
# Site settings: account and partition. Without an account the plugin tries to guess one from `sacct` and
# submits without -A when it finds none, which is what a cluster without accounting needs. A cluster that
# requires an account or a partition gets them on the command line,
#   --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION
# or uncommented below. Checked on a single-node SLURM 22.05 without an accounting database (.ci/slurm_test.sh).
executor: slurm
# jobs in the queue at once
jobs: 64
# Job states are polled with squeue, which every SLURM has: sacct needs an accounting database (slurmdbd), and
# without one it reports no job and the run waits forever after its first job. squeue sees a finished job for
# MinJobAge seconds (SLURM's default 300); the plugin itself falls back to sacct when MinJobAge is shorter
# than 3 x slurm-init-seconds-before-status-checks. With accounting, `slurm-status-command: sacct` works too.
# docs/cluster.md has the rest.
slurm-status-command: squeue
# first status check this long after a submission, s (the plugin's default is 40; a job of this workflow
# takes seconds to minutes)
slurm-init-seconds-before-status-checks: 10
# slurm-no-account: true          # never pass -A (the flag has no effect in plugin 2.8: no account given and
#                                 # none guessed already submits without one)
# slurm-logdir: results/logs/slurm   # sbatch's own logs (default .snakemake/slurm_logs)
# slurm-keep-successful-logs: true
# shared file systems can show outputs late on the submit host
latency-wait: 60
# a job killed by the scheduler (time limit, preemption) leaves incomplete outputs: rerun them
rerun-incomplete: true
# a failing job stops the run after the running ones finish, like a local run
keep-going: false
printshellcmds: true
# cpus_per_task is not set here: each job asks for its rule's threads (ga_search: 2)
default-resources:
  mem_mb: 1000
  runtime: 30
  # slurm_account: ACCOUNT
  # slurm_partition: PARTITION
