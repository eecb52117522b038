# All local cores: `mwt run +experiment=X -m hydra/launcher=local runner.shards=2`.
# One joblib worker per shard (n_jobs follows runner.shards), forked from the launching
# process on Linux so that it starts with everything imported (elsewhere: loky, as
# hydra/launcher=joblib). Plugin: hydra_plugins/mwt_launchers/local_launcher.py.
defaults:
  - mwt_local

n_jobs: ${runner.shards}
