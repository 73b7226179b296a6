"""``zenbots bench --quick --json``: every key there, every figure positive."""

import json
import subprocess
import sys
from pathlib import Path

KEYS = ("raw_step_us", "single_process_step_us", "single_process_effects_step_us",
        "two_process_step_us",
        "two_process_no_auth_step_us", "two_process_webots_step_us",
        "two_process_spin_step_us", "two_process_webots_spin_step_us", "zenoh_rtt_us",
        "epuck_step_us", "lidar_bot_step_us", "arm_step_us", "camera_frame_us",
        "ddpg_update_us", "sb3_ddpg_update_us", "train_steps_per_s", "sb3_train_steps_per_s",
        "vector_lockstep_steps_per_s", "vector_sync_steps_per_s")
RATIOS = ("single_over_raw", "effects_over_single", "effects_own_share", "two_over_raw",
          "auth_cost",
          "webots_over_lockstep", "spin_over_blocking", "webots_spin_over_blocking",
          "ddpg_speedup_vs_sb3",
          "train_speedup_vs_sb3", "vector_lockstep_over_sync")


def test_bench_quick_json(tmp_path):
    out = tmp_path / "bench.json"
    r = subprocess.run([sys.executable, "-m", "zenbots", "bench", "--quick", "--json", "--out",
                        str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    result = json.loads(r.stdout)
    assert json.loads(out.read_text()) == result
    for key in KEYS:
        v = result[key]
        assert 0 < v["min"] <= v["median"] <= v["max"], key
    for key in RATIOS:
        assert result["ratios"][key] > 0, key
    assert len(result["targets"]) == 7 and result["machine"]["cores"] >= 1
    # sanity between figures: a step over zenoh costs more than one without it
    assert result["two_process_step_us"]["median"] > result["single_process_step_us"]["median"]


def test_a_regenerated_results_table_keeps_the_hand_written_sections(tmp_path):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))
    try:
        from planners_table import write_keeping_prose
    finally:
        sys.path.pop(0)
    md = tmp_path / "t.md"
    write_keeping_prose(md, ["# T", "", "| a |", "|---|", "| 1 |"])  # a new file
    assert md.read_text() == "# T\n\n| a |\n|---|\n| 1 |\n"
    md.write_text(md.read_text() + "\n## Notes\n\nwritten by hand\n")
    write_keeping_prose(md, ["# T", "", "| a |", "|---|", "| 2 |"])
    assert md.read_text() == "# T\n\n| a |\n|---|\n| 2 |\n\n## Notes\n\nwritten by hand\n"


def test_every_bench_script_describes_itself_with_its_whole_first_paragraph():
    """``--help`` shows the docstring's first paragraph; its first line alone stops mid-sentence."""
    bench = Path(__file__).resolve().parent.parent / "bench"
    scripts = [p for p in sorted(bench.glob("*.py")) if "ArgumentParser(" in p.read_text()]
    assert len(scripts) >= 15
    cut = [p.name for p in scripts if "description=summary(__doc__)" not in p.read_text()]
    assert cut == []
