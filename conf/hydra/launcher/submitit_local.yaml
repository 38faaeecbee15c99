# The cluster code path run on this machine: submitit's local executor (CI exercises it).
defaults:
  - submitit_local
timeout_min: 30
cpus_per_task: 1
tasks_per_node: 1
nodes: 1
