# All local cores: `mwt run +experiment=X -m hydra/launcher=local runner.shards=2`.
# One worker process per shard, at most one per core (n_jobs: null; set it to choose),
# forked from the launching process on Linux so that it starts with everything imported
# (elsewhere: loky, as hydra/launcher=joblib). Plugin: hydra_plugins/mwt_launchers/.
defaults:
  - mwt_local

n_jobs: null
start_method: auto   # auto (fork on Linux, else loky) | fork | loky
