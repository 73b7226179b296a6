"""The Table 2 script on a tiny budget: runs, tables, resumable and skipping finished runs."""

import json

import pytest

from conftest import recipe_changes
from zenbots.table2 import RECIPES, WORLDS, main


def test_table2_tiny(tmp_path, capsys):
    args = ["--recipes", "tuned", "--worlds", "nav_random_obstacles", "--seeds", "0", "--steps",
            "200", "--episodes", "2", "--out", str(tmp_path / "runs"), "--results",
            str(tmp_path / "res"), "--generalise"]
    assert main(args) == 0
    data = json.loads((tmp_path / "res" / "table2.json").read_text())
    (row,) = data["rows"]
    assert row["steps"] == 200 and row["episodes"] == 2 and row["eval_set"] == "test"
    assert row["success_rate"] + row["collision_rate"] + row["timeout_rate"] == 1.0
    assert {g["eval_world"] for g in data["generalisation"]} == {"nav_unseen_more",
                                                                 "nav_unseen_large"}
    md = (tmp_path / "res" / "table2.md").read_text()
    assert "| nav_random_obstacles (4) | ✗ | tuned | 1 |" in md
    done = tmp_path / "runs" / "tuned" / "nav_random_obstacles" / "seed0" / "done.json"
    before = done.read_text()
    assert main(args) == 0  # finished runs are skipped, not retrained
    assert done.read_text() == before
    assert len(json.loads((tmp_path / "res" / "table2.json").read_text())["rows"]) == 1
    assert len(WORLDS) == 5 and {"seed", "tuned", "sb3_td3"} <= set(RECIPES)


def test_table2_merge(tmp_path):
    part = {"rows": [{"recipe": "seed", "world": "nav_all_random", "seed": 0, "steps": 10,
                      "wall_s": 60.0, "episodes": 2, "success_rate": 0.5,
                      "collision_rate": 0.5, "timeout_rate": 0.0,
                      "mean_steps_to_target": 100.0, "path_ratio": 1.2, "run": "x"}],
            "generalisation": []}
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    a.write_text(json.dumps(part))
    part["rows"][0]["seed"] = 1
    b.write_text(json.dumps(part))
    assert main(["--merge", str(a), str(b), "--results", str(tmp_path / "m")]) == 0
    md = (tmp_path / "m" / "table2.md").read_text()
    assert "| nav_all_random (5) | ✗ | seed | 2 | 50 % (50 % / 50 %) | 50 % |" in md
    assert "Ablation" not in md
    part["rows"][0]["collision_rate"] = 0.49  # means of two seeds show their half percent
    b.write_text(json.dumps(part))
    assert main(["--merge", str(a), str(b), "--results", str(tmp_path / "m")]) == 0
    assert "| 50 % (50 % / 50 %) | 49.5 % |" in (tmp_path / "m" / "table2.md").read_text()
    part["rows"][0]["eval_set"] = "test"  # a and b were evaluated on "validation" (no key)
    b.write_text(json.dumps(part))
    with pytest.raises(SystemExit, match="different episode sets"):
        main(["--merge", str(a), str(b), "--results", str(tmp_path / "m")])


def test_validation_and_test_episodes_never_meet_nor_meet_training():
    from agents.evaluate import eval_seed, train_seed
    from zenbots.table2 import EVAL_SETS

    sets = {name: {eval_seed(base, i) for i in range(10_000)} for name, base in
            EVAL_SETS.items()}
    assert not sets["validation"] & sets["test"]
    training = {train_seed(s, i) for s in range(5) for i in range(10_000)}
    assert not (sets["validation"] | sets["test"]) & training


def test_ablations_get_their_own_table_beside_tuned(tmp_path):
    def row(recipe, world, success):
        return {"recipe": recipe, "world": world, "seed": 0, "steps": 10, "wall_s": 60.0,
                "episodes": 10, "success_rate": success, "collision_rate": 1 - success,
                "timeout_rate": 0.0, "mean_steps_to_target": 100.0, "path_ratio": 1.1,
                "run": "x"}

    part = tmp_path / "a.json"
    part.write_text(json.dumps({"rows": [row("tuned", "nav_random_obstacles", 0.9),
                                         row("tuned", "nav_all_random", 0.8),
                                         row("tuned-clearance", "nav_random_obstacles", 0.3)],
                                "generalisation": []}))
    assert main(["--merge", str(part), "--results", str(tmp_path / "m")]) == 0
    main_table, ablation = (tmp_path / "m" / "table2.md").read_text().split("Ablation")
    assert "tuned-clearance" not in main_table and "| 90 % (90 %) |" in main_table
    assert "| nav_random_obstacles (4) | ✗ | tuned | 1 | 90 % (90 %) |" in ablation
    assert "| tuned-clearance | 1 | 30 % (30 %) | 70 % |" in ablation
    assert "nav_all_random" not in ablation  # only the worlds that were ablated


def test_each_ablation_changes_one_ingredient_of_tuned():
    # tuned+map is tuned's very options for the mapping e-puck: its ingredient is its world
    assert RECIPES["tuned+map"] == RECIPES["tuned"]
    changed = {name: recipe_changes(name, "tuned") for name in RECIPES
               if name.startswith("tuned") and name not in ("tuned", "tuned+map")}
    assert changed == {
        "tuned-history": {"history"}, "tuned-n_step": {"agent.n_step"},
        "tuned-body_clearance": {"clearance_from"}, "tuned-clearance": {"clearance"},
        "tuned-td3": {"agent.twin_critics", "agent.target_noise", "agent.policy_delay"},
        "tuned-layer_norm": {"agent.critic_layer_norm"}, "tuned-forward_only": {"reverse"},
        "tuned-linear_ir": {"ir_obs"}, "tuned-progress": {"reward"},
        "tuned+obs_norm": {"agent.obs_norm"}, "tuned+smooth": {"smooth"},
        "tuned+sb3_noise": {"agent.gaussian_sigma"}, "tuned+sb3_batch": {"agent.batch_size"},
        "tuned+warmup2000": {"agent.warmup_steps"}, "tuned+warmup1000": {"agent.warmup_steps"},
        "tuned+dr": {"effects"}, "tuned+dr_mild": {"effects"},
        "tuned+map+hurry": {"time_penalty"}, "tuned+map+stall": {"stall_obs"},
        "tuned+map+stall+follow": {"stall_obs", "prior"},
        "tuned+map+stall+shield": {"stall_obs", "shield"},
        "tuned+map+stall+tof_shield": {"stall_obs", "tof_obs", "shield"},
        "tuned+map+stall+sweep_shield": {"stall_obs", "tof_obs", "sweep_obs", "shield"},
        "tuned+map+stall+sweep_cruise": {"stall_obs", "tof_obs", "sweep_obs", "shield"},
        "tuned+map+stall+sweep_cruise+smooth": {"stall_obs", "tof_obs", "sweep_obs", "shield",
                                                "smooth"}}
    assert (RECIPES["tuned+map+stall+sweep_cruise"]["env"]
            == {**RECIPES["tuned+map+stall+sweep_shield"]["env"], "shield": "cruise+ir+tof+sweep"})
    assert (RECIPES["tuned+map+stall+sweep_cruise+smooth"]["env"]
            == {**RECIPES["tuned+map+stall+sweep_cruise"]["env"],
                "smooth": RECIPES["tuned+smooth"]["env"]["smooth"]})
    assert RECIPES["sb3_td3"]["env"] == RECIPES["tuned"]["env"]  # the anchor's very env


def test_an_interrupted_run_keeps_its_wall_clock_for_the_resume(tmp_path, monkeypatch):
    import time

    from agents.train import Trainer
    from zenbots.table2 import train_one

    def stopped(self, resume=False, **kw):
        time.sleep(0.3)  # trained a while, then Ctrl-C
        return {"steps": 10, "episodes": 0, "interrupted": True}
    monkeypatch.setattr(Trainer, "run", stopped)
    run_dir = tmp_path / "run"
    with pytest.raises(KeyboardInterrupt):
        train_one("tuned", "nav_random_empty", 0, 200, run_dir)
    first = json.loads((run_dir / "wall.json").read_text())["wall_s"]
    assert first >= 0.3 and not (run_dir / "done.json").exists()
    with pytest.raises(KeyboardInterrupt):
        train_one("tuned", "nav_random_empty", 0, 200, run_dir)
    assert json.loads((run_dir / "wall.json").read_text())["wall_s"] >= first + 0.3
