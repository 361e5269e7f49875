# SLURM clusters (docs/cluster.md): pip install -e '.[slurm]', then
#   snakemake --workflow-profile workflow/profiles/slurm --slurm-status-command squeue
# (a workflow profile: it replaces workflow/profiles/default). Each DNS job asks for its rule's
# threads, mem_mb and runtime (config block `resources`); there are no local rules, so the
# light rules (identification, tables, figures) are submitted too, with the default resources
# below.
executor: slurm
jobs: 100
latency-wait: 60
retries: 1
show-failed-logs: true
rerun-incomplete: true
rerun-triggers: [mtime, params, input, software-env, code]
default-resources:
  mem_mb: 2000
  runtime: 30
  # slurm_account: my_account
  # slurm_partition: compute
# Clusters without an accounting database (sacct unavailable):
# slurm-status-command: squeue
