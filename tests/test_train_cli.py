"""The training workflow through the command line: train, eval, render, plot, Ctrl-C, resume."""

import json
import os
import signal
import struct
import subprocess
import sys
import time

import pytest
from PIL import Image

from agents.checkpoint import latest_checkpoint, load_checkpoint
from agents.metrics import read_metrics
from zenbots.cli import main

SHORT = ["--world", "nav_random_empty", "--steps", "400", "--warmup", "150", "--seed", "2",
         "--eval-every", "200", "--eval-episodes", "1", "--checkpoint-every", "200",
         "--max-episode-steps", "100", "--log-every", "100", "--quiet"]


def tfrecords(path) -> list[bytes]:
    """The records of a TensorBoard event file (length-prefixed, CRC-framed)."""
    data, out, i = path.read_bytes(), [], 0
    while i < len(data):
        (n,) = struct.unpack_from("<Q", data, i)
        out.append(data[i + 12:i + 12 + n])
        i += 12 + n + 4
    return out


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs") / "demo"
    assert main(["train", *SHORT, "--out", str(out)]) == 0  # two-process by default
    return out


def test_train_writes_checkpoint_metrics_and_events(run):
    ck = load_checkpoint(latest_checkpoint(run))
    assert ck["step"] == 400 and ck["buffer"]["size"] == 400
    spec = json.loads((run / "run.json").read_text())
    assert spec["scheme"] == "two-process" and spec["env"] == {"max_episode_steps": 100}
    assert spec["ddpg"]["warmup_steps"] == 150 and spec["train"]["total_steps"] == 400
    rows = read_metrics(run)
    kinds = {r["kind"] for r in rows}
    assert kinds == {"episode", "train", "eval"}
    assert sum(r["kind"] == "eval" for r in rows) == 2
    events = list((run / "tensorboard").glob("events.out.tfevents.*"))
    records = b"".join(tfrecords(events[0]))
    assert b"episode/ret" in records and b"train/critic_loss" in records
    assert b"eval/success_rate" in records


def test_eval_json_keys(run, capsys):
    assert main(["eval", "--run", str(run), "--episodes", "2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("episodes", "success_rate", "collision_rate", "timeout_rate", "mean_return",
                "mean_episode_steps"):
        assert key in out
    assert out["episodes"] == 2 and out["success_rate"] + out["collision_rate"] + out[
        "timeout_rate"] <= 1.0 + 1e-9


def test_eval_of_the_best_checkpoint(run, tmp_path, capsys):
    """``--checkpoint best``: the policy of the best periodic evaluation, or a clear error
    for a run that had none."""
    assert main(["eval", "--run", str(run), "--checkpoint", "best", "--episodes", "1",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["checkpoint"].endswith("best.pt") and out["trained_steps"] in (200, 400)
    bare = tmp_path / "bare"
    assert main(["train", "--world", "nav_random_empty", "--steps", "60", "--warmup", "60",
                 "--eval-every", "0", "--scheme", "single-process", "--quiet",
                 "--out", str(bare)]) == 0
    capsys.readouterr()
    assert main(["eval", "--run", str(bare), "--checkpoint", "best"]) == 2
    assert "no best.pt" in capsys.readouterr().err


def test_plot_and_render(run, tmp_path):
    png, gif = tmp_path / "curves.png", tmp_path / "episode.gif"
    assert main(["plot", "--run", str(run), "--out", str(png)]) == 0
    assert main(["render", "--run", str(run), "--out", str(gif)]) == 0
    assert Image.open(png).size[0] > 500
    img = Image.open(gif)
    assert img.n_frames > 20 and img.size == (320, 320)


def test_bad_invocations_are_named(run, tmp_path, capsys):
    assert main(["train", *SHORT, "--out", str(run)]) == 2
    assert "already holds a run; continue it with --resume" in capsys.readouterr().err
    assert main(["train", "--resume", str(run), "--world", "nav_fixed_empty"]) == 2
    assert "--world is fixed by the run" in capsys.readouterr().err
    assert main(["eval", "--run", str(tmp_path / "nothing")]) == 2
    assert "no run.json" in capsys.readouterr().err
    assert main(["train", "--world", "nav_nowhere", "--out", str(tmp_path / "x")]) == 2
    assert "no such world file or bundled world" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()  # nothing written for a bad world


def test_train_with_a_recipe_records_its_task_options(tmp_path, capsys):
    from zenbots.recipes import RECIPES

    out = tmp_path / "r"
    args = ["train", *SHORT, "--scheme", "single-process", "--recipe", "tuned"]
    assert main([*args, "--out", str(out)]) == 0
    spec = json.loads((out / "run.json").read_text())
    assert spec["preset"] == "tuned"
    assert spec["env"] == {**RECIPES["tuned"]["env"], "max_episode_steps": 100}
    assert load_checkpoint(latest_checkpoint(out))["ddpg"]["twin_critics"] is True
    assert main([*args, "--out", str(tmp_path / "x"), "--preset", "seed"]) == 2
    assert "--recipe tuned sets the preset" in capsys.readouterr().err
    assert main([*args[:-1], "sb3_td3", "--out", str(tmp_path / "y")]) == 2
    err = capsys.readouterr().err
    assert "--recipe 'sb3_td3': expected one of seed, seed_literal, tuned," in err


@pytest.mark.parametrize("how", ["ctrl-c", "kill"])
def test_ctrl_c_saves_stops_the_robot_and_resumes(tmp_path, how):
    """Ctrl-C (SIGINT to the whole group) or ``kill PID`` (SIGTERM to the trainer alone)
    saves a checkpoint, stops the robot's process and resumes from it."""
    out = tmp_path / "interrupted"
    cmd = [sys.executable, "-m", "zenbots", "train", *SHORT[:-1], "--steps", "100000",
           "--eval-every", "0", "--out", str(out)]
    # a terminal's foreground job takes SIGINT; a shell's background job (this suite run
    # with &) would hand the trainer an ignored SIGINT, so restore it as a terminal has it
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        for line in proc.stderr:  # progress lines
            if line.startswith("step 400/"):
                break
        if how == "ctrl-c":
            os.killpg(proc.pid, signal.SIGINT)  # what a terminal's Ctrl-C does: the group
        else:
            os.kill(proc.pid, signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert "interrupted, checkpoint saved" in err and "Traceback" not in err
    ck = load_checkpoint(latest_checkpoint(out))
    assert ck["step"] >= 400
    deadline = time.monotonic() + 10  # the controller process is gone too (zombies of the
    while time.monotonic() < deadline:  # exited group are reaped by init within a second)
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.1)
    else:
        pytest.fail("processes of the training run outlived it")
    assert main(["train", "--resume", str(out), "--steps", str(ck["step"] + 50), "--quiet"]) == 0
    assert load_checkpoint(latest_checkpoint(out))["step"] == ck["step"] + 50


def test_resume_keeps_an_ablation_recipes_settings(tmp_path, capsys):
    """run.json holds every setting: a resumed ablation (agent overrides, --warmup) goes on
    with exactly them, and flags that would contradict the run are refused."""
    out = tmp_path / "ablation"
    args = ["train", "--world", "nav_random_empty", "--scheme", "single-process", "--steps",
            "160", "--warmup", "60", "--eval-every", "0", "--checkpoint-every", "80",
            "--max-episode-steps", "50", "--quiet"]
    assert main([*args, "--recipe", "tuned-n_step", "--out", str(out)]) == 0
    first = json.loads((out / "run.json").read_text())
    assert first["recipe"] == "tuned-n_step" and first["ddpg"]["n_step"] == 1
    assert first["ddpg"]["warmup_steps"] == 60 and first["ddpg"]["twin_critics"] is True
    assert first["train"]["checkpoint_every"] == 80 and first["train"]["eval_every"] == 0
    assert main(["train", "--resume", str(out), "--steps", "200", "--quiet"]) == 0
    again = json.loads((out / "run.json").read_text())
    assert again == {**first, "train": {**first["train"], "total_steps": 200}}
    ck = load_checkpoint(latest_checkpoint(out))
    assert ck["step"] == 200 and ck["ddpg"]["n_step"] == 1 and ck["ddpg"]["warmup_steps"] == 60
    for flag in (["--warmup", "10"], ["--recipe", "tuned"], ["--eval-every", "5"],
                 ["--max-episode-steps", "9"]):
        assert main(["train", "--resume", str(out), *flag]) == 2
        assert f"{flag[0]} is fixed by the run" in capsys.readouterr().err
    obs_norm = tmp_path / "obs_norm"
    assert main([*args, "--recipe", "tuned+obs_norm", "--out", str(obs_norm)]) == 0
    assert main(["train", "--resume", str(obs_norm), "--steps", "200", "--quiet"]) == 0
    ck = load_checkpoint(latest_checkpoint(obs_norm))
    assert ck["ddpg"]["obs_norm"] is True and ck["step"] == 200
    assert main(["eval", "--run", str(obs_norm), "--episodes", "1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["episodes"] == 1


def test_eval_reports_path_metrics_and_takes_a_step_limit(run, capsys):
    assert main(["eval", "--run", str(run), "--episodes", "2", "--json",
                 "--max-episode-steps", "5"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert "mean_steps_to_target" in out and "path_ratio" in out
    assert out["mean_episode_steps"] <= 5 and out["timeout_rate"] + out["success_rate"] + \
        out["collision_rate"] == pytest.approx(1.0)


def test_a_recipe_with_an_episode_budget_trains_to_it(tmp_path):
    """seed's budget is episodes (the report's loop); --episodes sets one for any run."""
    out = tmp_path / "e"
    args = ["train", "--world", "nav_fixed_empty", "--scheme", "single-process", "--recipe",
            "seed", "--episodes", "2", "--max-episode-steps", "40", "--eval-every", "0",
            "--quiet", "--out", str(out)]
    assert main(args) == 0
    spec = json.loads((out / "run.json").read_text())
    assert spec["train"]["total_episodes"] == 2 and spec["env"]["threshold"] == 0.12
    summary = json.loads((out / "summary.json").read_text())
    assert summary["episodes"] == 2 and summary["steps"] <= 80
