# Local parallel sweeps: one job per core (joblib / loky processes).
defaults:
  - joblib
n_jobs: -1
backend: loky
verbose: 5        # joblib prints "Done k out of n" as jobs finish
