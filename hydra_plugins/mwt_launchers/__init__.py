"""mwt's Hydra plugins (found by Hydra's scan of the ``hydra_plugins`` namespace).

* ``hydra/launcher=local``: joblib worker processes forked from the launching
  process (:mod:`.local_launcher`).
* ``hydra/sweeper=mwt``: Hydra's basic sweeper that checks each distinct job
  config once, not once per shard (:mod:`.shard_sweeper`).
"""
