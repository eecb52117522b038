# Root config of `mwt run` (see docs/runner.md). Typed by mwt.runner.config.StudyConf.
# A study = instances x solver settings (grid) x seeds; records go to <base>/<experiment>/runs/.
defaults:
  - study_schema
  - instance: uniform
  - solver: greedy
  - override hydra/sweeper: mwt  # plans every distinct job of a -m sweep before any runs
  - _self_

name: default          # the study: records in <base>/<name>/runs/
base: ${oc.env:MWT_EXPERIMENTS,experiments}
weight: euclidean      # euclidean | squared
repeats: 1             # seeds seed0 .. seed0+repeats-1 (stochastic solvers only)
seed0: 0
seeds: null            # or an explicit list, e.g. [0, 7, 42]
grid: {}               # solver parameter -> list of values (Cartesian product)
parts: {}              # optional union of sub-studies (see conf/experiment/qin1997.yaml)

runner:
  force: false
  retry_failed: true
  shard: 0
  shards: 1
  steal: true         # a shard done with its runs takes over others' unstarted ones
  progress: true
  fsync: false
  dry_run: false
  stale: error         # stored runs of another solver version: error | rerun | keep
  instance_cache: null # per-instance precomputations a solver keeps per process (null: its default)

hydra:
  # Deterministic folders (no timestamps): rerunning a study resumes it.
  run:
    dir: ${base}/${name}/hydra/run
  sweep:
    dir: ${base}/${name}/hydra/multirun
    subdir: ${hydra.job.num}
  sweeper:
    params:
      # With -m, one job per shard: `-m runner.shards=2 hydra/launcher=joblib` uses 2 cores.
      runner.shard: range(${runner.shards})
  job:
    chdir: false
  help:
    app_name: mwt run
    header: |-
      mwt run: parameter studies of MWT solvers (docs/runner.md).
        mwt run +experiment=dorzan2012_smoke            a paper protocol (also: dorzan2012, qin1997[_smoke])
        mwt run solver=aco instance=collection instance.ids=[LD40-1] +grid.beta=[1.0,5.0] repeats=5 name=mine
        mwt run +experiment=dorzan2012 -m hydra/launcher=local runner.shards=2    all local cores
        mwt run +experiment=dorzan2012 -m hydra/launcher=slurm runner.shards=64   a SLURM job array
        --force reruns stored runs, --dry-run only plans; records: <base>/<name>/runs/, mwt.load_runs(name)
    footer: |-
      Exit status: 0 if every run is stored as ok, 1 if a run failed or the config is invalid, 2 for a bad name.
  callbacks:
    check_study_name:  # first: before Hydra creates <base>/<name>/hydra/
      _target_: mwt.runner.callbacks.CheckStudyName
    study_summary:
      _target_: mwt.runner.callbacks.StudySummary
