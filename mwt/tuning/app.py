"""``mwt tune`` and ``mwt validate-tuning``: the Hydra app over ``conf/tuning.yaml``
(entry point only; the work is in :func:`mwt.tuning.task.run_tuning`).

Examples::

    mwt tune +tune=aco_smoke
    mwt tune +tune=aco_ld n_workers=2 validate=true
    mwt validate-tuning +tune=aco_ld
    mwt tune +tune=aco_ld storage.url=postgresql+psycopg://mwt@db-host/mwt   (any machine)
    mwt tune +tune=aco_ld storage.url=journal -m hydra/launcher=slurm worker='range(16)'

Exit status: 0 when the study has its n_trials (and the validation ran, if
asked), 2 for an invalid config (nothing runs), 1 otherwise.
"""

from __future__ import annotations

import sys

import hydra
from omegaconf import DictConfig

from mwt.runner.config import CONF_DIR
from mwt.tuning.config import register_configs
from mwt.tuning.space import TuneConfigError

register_configs()

EXIT_INVALID = 2


def _invalid(e: Exception) -> SystemExit:
    print(f"mwt tune: {e}\nno trial was run.", file=sys.stderr, flush=True)
    return SystemExit(EXIT_INVALID)


def task(cfg: DictConfig) -> dict[str, object]:
    """The Hydra task: one tuning launch (its workers, outputs, validation)."""
    from mwt.tuning.task import run_tuning

    try:
        summary = run_tuning(cfg)
    except TuneConfigError as e:
        raise _invalid(e) from None
    print(summary.text(), flush=True)
    if not summary.ok:
        raise SystemExit(1)
    return {"name": cfg.name}


hydra_entry = hydra.main(version_base="1.3", config_path=str(CONF_DIR), config_name="tuning")(task)


def _precheck(args: list[str]) -> int | None:
    """Compose the config once with the compose API, so that a config error (a
    misspelt key, a wrong type, an unknown +tune) exits 2 like any invalid
    config. Multirun sweeps and Hydra's own flags are left to Hydra."""
    if any(a.startswith("-") for a in args):
        return None
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    try:
        with initialize_config_dir(str(CONF_DIR), version_base="1.3"):
            compose("tuning", overrides=args)
    except Exception as e:  # composition errors: Hydra's and OmegaConf's
        msg = str(e).strip()
        hint = ""
        if "tune" in msg and "Could not find" in msg:
            hint = " (the shipped configs are in conf/tune/)"
        print(f"mwt tune: invalid config: {msg}{hint}\nno trial was run.", file=sys.stderr)
        return EXIT_INVALID
    finally:
        GlobalHydra.instance().clear()
    return None


def main(argv: list[str] | None = None, prog: str = "mwt tune") -> int:
    """Run the app with ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    args = list(sys.argv[1:] if argv is None else argv)
    multirun = [a for a in args if a in ("-m", "--multirun")]
    args = multirun[:1] + [a for a in args if a not in ("-m", "--multirun")]
    code = _precheck(args)
    if code is not None:
        return code
    saved = sys.argv
    sys.argv = [prog, *args]
    try:
        hydra_entry()
    except SystemExit as e:
        if e.code is None:
            return 0
        return e.code if isinstance(e.code, int) else 1
    finally:
        sys.argv = saved
    return 0


def validate_main(argv: list[str] | None = None) -> int:
    """``mwt validate-tuning``: the held-out validation of a finished tuning study."""
    args = list(sys.argv[1:] if argv is None else argv)
    return main([*args, "mode=validate"], prog="mwt validate-tuning")


if __name__ == "__main__":
    from mwt.tuning.app import main as _main

    sys.exit(_main())
