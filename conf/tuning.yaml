# Root config of `mwt tune +tune=<name>` (docs/tuning.md). Typed by mwt.tuning.config.TuneConf.
# A tuning study = a search space over one solver's parameters, evaluated by racing
# on training instances x seeds; the Optuna study and the run records live in <base>/<name>/.
defaults:
  - tuning_schema
  - instance: collection
  - solver: aco
  - _self_

name: ???              # set by the tune config (+tune=<name>)
base: ${oc.env:MWT_EXPERIMENTS,experiments}
weight: euclidean      # euclidean | squared
repeats: 2             # seeds per instance: seed0 .. seed0+repeats-1 (or an explicit `seeds`)
seed0: 0
seeds: null
budget: {}             # per-run budget, e.g. {cycles: 200} (ACO) or {generations: 500} (GA)
space: {}              # parameter -> {low, high, log, step} | {choices}, optional `when`
enqueue: []            # settings tried first, e.g. the papers'

objective:
  reference: optimum   # optimum (certified) | delaunay
  exact_time_limit: null

sampler:
  name: tpe            # tpe | cmaes | random | qmc | grid
  seed: 0
  # keyword arguments of each Optuna sampler, used when it is the chosen one
  tpe: {}              # defaults here: multivariate, group, constant_liar
  cmaes: {}
  random: {}
  qmc: {}              # default here: scramble
  grid: {}

pruner:
  name: wilcoxon       # wilcoxon | median | successive_halving | none
  wilcoxon: {}         # e.g. {p_threshold: 0.1, n_startup_steps: 8}
  median: {}           # e.g. {n_startup_trials: 5, n_warmup_steps: 8}
  successive_halving: {}
  none: {}

storage:
  url: null            # null: sqlite:///<base>/<name>/optuna.db; journal; journal:PATH; an RDB URL
  heartbeat_interval: 10
  grace_period: null
  max_retry: 1

n_trials: 100          # of the whole study: a rerun (or another machine) runs only the missing
n_workers: 1           # local worker processes
worker: 0              # launch index when several launches join one study (seed offset)
progress: true
instance_cache: null   # precomputations the solver keeps per worker; null: one per training instance
mode: tune             # tune | validate
validate: false

validation:
  instance:
    kind: collection
    name: LD
  repeats: 30
  seed0: 0
  settings: {}
  budget: null

outputs:
  solver_dir: null     # null: conf/solver/tuned/ of this checkout
  reports: reports
  plots: true

hydra:
  run:
    dir: ${base}/${name}/hydra/tune
  sweep:
    dir: ${base}/${name}/hydra/tune-multirun
    subdir: ${hydra.job.num}
  job:
    chdir: false
  help:
    app_name: mwt tune
    header: |-
      mwt tune: Optuna tuning studies of the MWT solvers (docs/tuning.md).
        mwt tune +tune=aco_smoke                         a tuning study in under a minute
        mwt tune +tune=aco_ld n_workers=2                both cores; rerun to resume
        mwt tune +tune=aco_ld validate=true              then the held-out validation
        mwt validate-tuning +tune=aco_ld                 only the validation
        mwt tune +tune=aco_ld storage.url=postgresql+psycopg://user@host/db   join from any machine
    footer: |-
      Exit status: 0 when the study has its n_trials, 2 for an invalid config (nothing runs), 1 otherwise.
