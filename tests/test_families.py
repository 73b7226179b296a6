"""World families (worlds/families.py, issue 36): generated per episode, deterministic per
seed, always solvable, harder as the difficulty grows, and writable as world files."""

import numpy as np
import pytest

from worlds import Simulator, load_world
from worlds.families import FAMILIES, LEVELS, family_world, generate, metrics
from worlds.layout import reachable
from worlds.spec import WorldError
from zenbots.cli import main

WORLD = family_world("clutter")


@pytest.mark.parametrize("family", FAMILIES)
def test_the_generator_is_deterministic_per_seed(family):
    a = generate(family, 0.5, np.random.default_rng(11), WORLD)
    b = generate(family, 0.5, np.random.default_rng(11), WORLD)
    c = generate(family, 0.5, np.random.default_rng(12), WORLD)
    assert a == b and a != c


@pytest.mark.parametrize("family", FAMILIES)
def test_every_generated_layout_is_solvable_by_a_disc_of_the_robots_radius(family):
    for level in LEVELS.values():
        for seed in range(8):
            layout = generate(family, level, np.random.default_rng(seed), WORLD)
            (x, y, _), target = layout.robots[0], layout.target
            assert reachable(WORLD, layout, (x, y), target, 0.037), (family, level, seed)


@pytest.mark.parametrize("family", FAMILIES)
def test_every_episode_of_the_benchmarks_protocol_has_a_layout(family):
    """The generalisation suite's 100 episodes per family and level (its reset seeds, the
    layout stream a reset draws from) each get a layout: no seed exhausts the tries."""
    from agents.evaluate import eval_seed
    from zenbots.generalisation import SEED

    for level in LEVELS.values():
        for i in range(100):
            generate(family, level, np.random.default_rng([eval_seed(SEED, i), 0]), WORLD)


@pytest.mark.parametrize("family", ["clutter", "corridor", "wall_gap", "utrap", "maze"])
def test_a_harder_level_makes_the_way_longer_or_more_blocked(family):
    def score(level):
        ms = [metrics(generate(family, level, np.random.default_rng(s), WORLD), WORLD)
              for s in range(8)]
        return (np.mean([m["path_ratio"] for m in ms]), np.mean([m["blocking"] for m in ms]))
    easy, hard = score(LEVELS["easy"]), score(LEVELS["hard"])
    assert hard[0] > easy[0] or hard[1] > easy[1], (easy, hard)


def test_a_family_world_draws_a_new_layout_each_episode_and_the_same_per_seed():
    from supervisor_env.registration import make
    from supervisor_env.tasks import NavigationTask

    env = make(NavigationTask, "family:wall_gap", "single-process", difficulty="hard",
               max_episode_steps=5)
    try:
        sim = env.unwrapped.simulator
        assert sim.world.randomization.family.difficulty == LEVELS["hard"]
        layouts = []
        for seed in (1, 2, 1):
            env.reset(seed=seed)
            layouts.append(sim.layout)
        assert layouts[0] == layouts[2] and layouts[0] != layouts[1]
        assert {o.def_name for o in sim.layout.obstacles} <= {"WALL_0", "WALL_1"}
    finally:
        env.close()


def test_a_generated_world_file_loads_and_holds_the_generated_layout(tmp_path, capsys):
    out = tmp_path / "maze.toml"
    assert main(["worlds", "generate", "maze", "--seed", "4", "--difficulty", "hard",
                 "--out", str(out)]) == 0
    assert "path" in capsys.readouterr().out
    w = load_world(out)
    expected = generate("maze", LEVELS["hard"], np.random.default_rng(4),
                        family_world("maze"))
    assert not w.randomization.active
    assert [(o.def_name, o.shape) for o in w.obstacles] == \
        [(o.def_name, o.shape) for o in expected.obstacles]
    assert np.allclose([o.position for o in w.obstacles],
                       [o.position for o in expected.obstacles], atol=1e-6)
    png = tmp_path / "maze.png"
    assert main(["render", "--world", str(out), "--out", str(png)]) == 0
    assert png.stat().st_size > 1000
    with Simulator(w) as sim:  # it simulates as any world
        sim.reset(seed=0)
        sim.step()


def test_a_world_file_declares_a_family(tmp_path):
    import tomllib

    from worlds.loader import parse_world

    data = tomllib.loads(load_world("nav_all_random").path.read_text())
    data["randomize"] = {"family": {"name": "corridor", "difficulty": "easy"}}
    data.pop("obstacle")
    w = parse_world(data, "f.toml")
    assert w.randomization.family.name == "corridor"
    assert w.randomization.family.difficulty == LEVELS["easy"]
    data["randomize"]["family"]["difficulty"] = "brutal"
    with pytest.raises(WorldError, match="f.toml: randomize.family.difficulty: got 'brutal'"):
        parse_world(data, "f.toml")
    data["randomize"] = {"family": {"name": "spiral"}}
    with pytest.raises(WorldError, match="randomize.family.name: got 'spiral'; expected one"):
        parse_world(data, "f.toml")
    data["randomize"] = {"family": {"name": "maze"}, "robot": {"x": [0, 0.1], "y": [0, 0.1]}}
    with pytest.raises(WorldError, match="randomize.robot: given with randomize.family"):
        parse_world(data, "f.toml")


def test_bad_families_and_difficulties_are_named(capsys):
    with pytest.raises(WorldError, match="family:spiral: family 'spiral': expected one of"):
        load_world("family:spiral")
    with pytest.raises(ValueError, match="difficulty 1.5: expected a number in"):
        family_world("maze", 1.5)
    assert main(["worlds", "generate", "spiral", "--out", "x.toml"]) == 2
    assert "unknown family; expected one of clutter" in capsys.readouterr().err
    from supervisor_env.registration import make
    from supervisor_env.tasks import NavigationTask

    with pytest.raises(ValueError, match="world 'nav_all_random' generates no layouts"):
        make(NavigationTask, "nav_all_random", "single-process", difficulty=0.5)


def test_mixed_weights_shift_the_draw_and_without_them_the_draw_is_as_ever():
    from worlds.families import _picker

    drawn = FAMILIES[:-1]
    uniform, ever = _picker((), np.random.default_rng(5)), np.random.default_rng(5)
    assert [uniform() for _ in range(200)] == [drawn[int(ever.integers(len(drawn)))]
                                               for _ in range(200)]
    pick = _picker((("maze", 2.0),), np.random.default_rng(6))
    names = [pick() for _ in range(6000)]
    assert abs(names.count("maze") / 6000 - 2 / 6) < 0.03
    assert all(abs(names.count(f) / 6000 - 1 / 6) < 0.03 for f in drawn if f != "maze")
    again = _picker((("maze", 2.0),), np.random.default_rng(6))
    assert [again() for _ in range(6000)] == names  # the same per seed
    never = _picker((("maze", 0.0), ("utrap", 0.0)), np.random.default_rng(7))
    assert not {"maze", "utrap"} & {never() for _ in range(2000)}
    with pytest.raises(ValueError, match="spiral not among clutter"):
        _picker((("spiral", 1.0),), np.random.default_rng(0))
    a = generate("mixed", 0.5, np.random.default_rng(3), WORLD, (("maze", 5.0),))
    b = generate("mixed", 0.5, np.random.default_rng(3), WORLD, (("maze", 5.0),))
    assert a == b


def test_a_world_file_weighs_the_mixed_familys_draw_and_bad_weights_are_named():
    import tomllib

    from worlds.loader import parse_world

    data = tomllib.loads(load_world("nav_all_random").path.read_text())
    data.pop("obstacle")
    data["randomize"] = {"family": {"name": "mixed", "weights": {"maze": 2, "corridor": 0.5}}}
    w = parse_world(data, "f.toml")
    assert w.randomization.family.weights == (("corridor", 0.5), ("maze", 2.0))
    for weights, message in (
            ({"spiral": 1}, r"randomize.family.weights.spiral: unknown key"),
            ({"maze": -1}, r"randomize.family.weights.maze: got -1; expected a number >= 0"),
            ({"maze": "lots"}, r"randomize.family.weights.maze: got 'lots'"),
            ({f: 0 for f in FAMILIES[:-1]}, r"randomize.family.weights: every family weighs 0")):
        data["randomize"]["family"]["weights"] = weights
        with pytest.raises(WorldError, match=message):
            parse_world(data, "f.toml")
    data["randomize"] = {"family": {"name": "maze", "weights": {"maze": 2}}}
    with pytest.raises(WorldError, match="randomize.family.weights: given for family 'maze'"):
        parse_world(data, "f.toml")
    bundled = load_world("map_nav_mixed_sweep_maze")
    assert (bundled.randomization.family.name, bundled.randomization.family.weights) == (
        "mixed", (("maze", 2.0),))
    from supervisor_env.registration import with_difficulty

    hard = with_difficulty(bundled, "hard").randomization.family  # as a curriculum sets it
    assert (hard.difficulty, hard.weights) == (LEVELS["hard"], (("maze", 2.0),))
