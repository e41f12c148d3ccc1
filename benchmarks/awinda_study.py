"""The inputs tried (ridge regression per feature set) and the network's learning curve on the Awinda laps.

Reads the `awinda` target's outputs (results/awinda/data/{train,test}, results/awinda/ga/best_genome.yaml);
run `snakemake -c2 awinda` first. Prints both tables (docs/awinda.md quotes them):

    python benchmarks/awinda_study.py [--seeds 3] [overrides ...]
"""

from __future__ import annotations

import argparse

from obstacle_phase import paths as P


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3, help="network seeds per point of the learning curve")
    ap.add_argument("overrides", nargs="*", help="Hydra overrides, e.g. awinda.pre_fraction=0.3")
    a = ap.parse_args(argv)

    import pandas as pd

    from obstacle_phase.config import load_config_object
    from obstacle_phase.model.genome import read_yaml
    from obstacle_phase.realimu.dataset import build_dataset
    from obstacle_phase.realimu.pipeline import _side
    from obstacle_phase.realimu.study import learning_curve, ridge_study

    c = load_config_object(a.overrides)
    cfg = c.awinda
    side = {f"{s}_{k}": getattr(P, f"AWINDA_{k.upper()}").format(side=s) for s in ("train", "test")
            for k in ("sessions", "pairs", "level")}
    tr_s, tr_p, _ = _side(side["train_sessions"], side["train_pairs"])
    te_s, te_p, _ = _side(side["test_sessions"], side["test_pairs"])
    ds, rows = build_dataset({**tr_s, **te_s}, pd.concat([tr_p, te_p], ignore_index=True), cfg)
    pd.set_option("display.width", 200)
    print("inputs tried (ridge, penalty by leave-one-train-test-out CV; held-out tests "
          f"{'+'.join(cfg.test_tests)}):")
    print(ridge_study({**tr_s, **te_s}, rows, ds).round(3).to_string(index=False))
    genome = read_yaml(P.AWINDA_GA_BEST, c.model)
    order = [t for t in cfg.train_tests if (ds.subject == t).any()]
    print(f"\nlearning curve (genome {genome.describe()}, raw network output, {a.seeds} seeds):")
    print(learning_curve(ds, genome, c.model, c.train, c.seed, a.seeds, order).round(3).to_string(index=False))


if __name__ == "__main__":
    main()
