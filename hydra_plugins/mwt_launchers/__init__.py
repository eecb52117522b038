"""mwt's Hydra plugins (found by Hydra's scan of the ``hydra_plugins`` namespace).

* ``hydra/launcher=local``: joblib worker processes forked from the launching
  process (:mod:`.local_launcher`).
* ``hydra/sweeper=mwt``: Hydra's basic sweeper that plans each distinct job
  before launching any, once rather than once per shard (:mod:`.shard_sweeper`).
"""
