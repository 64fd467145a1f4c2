"""The main job: ``python -m humanoid_rl.train +experiment=ppo`` (or vpg, ppo_alive, vpg_alive).

Hydra composes ``conf/``; this file only turns the composed config into plain values and hands
them to :class:`humanoid_rl.agents.Trainer`. Sweeps: ``--multirun reward.w_imitation=0.1,0.5``
or ``+experiment=ppo_line_search``. Data-parallel: ``torchrun --nproc_per_node=K -m
humanoid_rl.train ...``.
"""

from __future__ import annotations

import atexit
import gc
import logging

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from humanoid_rl.config import CONFIG_DIR, register_resolvers
from humanoid_rl.errors import reported
from humanoid_rl.startup import heavy_imports

register_resolvers()


@hydra.main(config_path=str(CONFIG_DIR), config_name="config", version_base="1.3")
@reported
def main(cfg: DictConfig) -> float:
    with heavy_imports():
        import warp as wp

        from humanoid_rl.agents import Trainer
        from humanoid_rl.evaluation.figures import plot_training

    wp.config.log_level = wp.LOG_WARNING
    logging.getLogger("humanoid_rl").setLevel(logging.INFO)
    plain = OmegaConf.to_container(cfg, resolve=True)
    trainer = Trainer(plain, HydraConfig.get().runtime.output_dir)
    if plain["train"].get("walk_test_every") and trainer.dist.is_main:
        from humanoid_rl.evaluation.periodic import PeriodicWalkingTest

        trainer.walk_test = PeriodicWalkingTest(plain, device=str(trainer.device))
    metrics = trainer.train()
    if trainer.dist.is_main:
        plot_training(trainer.run_dir)  # reward.png, losses.png into <run>/figures
        if plain["train"].get("evaluate"):
            from humanoid_rl.evaluate import evaluate

            best = trainer.run_dir / "checkpoints" / "best.pt"
            if not best.is_file():  # a run continued from a last.pt alone that has not beaten its record yet
                logging.getLogger("humanoid_rl.train").warning("no %s: the walking test takes last.pt", best)
                best = best.with_name("last.pt")
            m = evaluate(str(best), device=str(trainer.device), eval_cfg=plain["eval"], output=trainer.run_dir / "eval")
            logging.getLogger("humanoid_rl.train").info(
                "walking test of %s: walking %s, fall rate %.2f, survival %.1f s",
                best,
                m["walking"],
                m["fall_rate"],
                m["mean_survival_s"],
            )
    return float(metrics.get("episode/return_best", float("nan")))  # what a sweeper would optimize


if __name__ == "__main__":
    # The interpreter's last garbage collection walks every object torch, Warp and Newton made: 3.2 s
    # of a core after a run's end (2026-12-24). Frozen objects are left out of it; registered before
    # the run, this runs last of the exit handlers, after the loggers' and TensorBoard's.
    atexit.register(gc.freeze)
    main()
