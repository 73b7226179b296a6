"""Where a supervisor listens, from flags, a zenoh file or ZENOH_CONFIG (issue 33): the
file's endpoints, TLS and logins are used as written, ``--listen`` replaces the endpoints,
zenbots adds its per-run logins and rules only where the file has none, and the join
command names the endpoint actually listened on."""

import json
import socket

import pytest

from transport import PeerTimeoutError, TransportConfig
from transport.config import fill_port, reachable, split_endpoint
from zenbots.cli import main

FILE = """{ mode: "peer", listen: { endpoints: ["tcp/127.0.0.1:%d"] },
  scouting: { multicast: { enabled: false } } %s }"""
LOGINS = """, transport: { auth: { usrpwd: { user: "supervisor", password: "pw",
  dictionary_file: "/nonexistent" } } }"""
RULES = """, access_control: { enabled: true, default_permission: "allow" }"""


def zenoh_file(tmp_path, port: int, extra: str = "") -> str:
    path = tmp_path / "z.json5"
    path.write_text(FILE % (port, extra))
    return str(path)


def listen_of(cfg: TransportConfig) -> list:
    zcfg, cleanup = cfg.zenoh_config(["EPUCK"])
    for p in cleanup:
        p.unlink()
    return json.loads(zcfg.get_json("listen/endpoints")), zcfg


def test_zenoh_config_variable_keeps_the_files_endpoints(tmp_path, monkeypatch):
    monkeypatch.setenv("ZENOH_CONFIG", zenoh_file(tmp_path, 7011))
    cfg = TransportConfig.listener()
    assert listen_of(cfg)[0] == ["tcp/127.0.0.1:7011"]  # not a loopback port of zenbots'
    assert cfg.endpoints() == ("tcp/127.0.0.1:7011",)
    assert cfg.connector("EPUCK").connect == ("tcp/127.0.0.1:7011",)
    robot_listen, _ = listen_of(cfg.connector("EPUCK"))
    assert robot_listen == []  # a connector opens no port, whatever the file says


def test_listen_replaces_the_files_endpoints_and_port_0_is_filled(tmp_path):
    cfg = TransportConfig.listener(endpoint="tcp/127.0.0.1:0",
                                   config_file=zenoh_file(tmp_path, 7012))
    (endpoint,) = listen_of(cfg)[0]
    assert endpoint.startswith("tcp/127.0.0.1:") and not endpoint.endswith(":0")
    assert endpoint != "tcp/127.0.0.1:7012"


def test_the_files_logins_and_rules_are_used_as_written(tmp_path):
    own = TransportConfig.listener(config_file=zenoh_file(tmp_path, 7013, LOGINS))
    assert own.secret is None  # the file's logins admit the robots
    _, zcfg = listen_of(own)
    assert json.loads(zcfg.get_json("transport/auth/usrpwd"))["password"] == "pw"
    assert json.loads(zcfg.get_json("access_control"))["enabled"] is False

    bare = TransportConfig.listener(config_file=zenoh_file(tmp_path, 7014))
    assert bare.secret is not None  # none in the file: zenbots' per-run logins and rules
    _, zcfg = listen_of(bare)
    assert json.loads(zcfg.get_json("transport/auth/usrpwd"))["user"] == "supervisor"
    acl = json.loads(zcfg.get_json("access_control"))
    assert acl["enabled"] and acl["default_permission"] == "deny"

    ruled = TransportConfig.listener(config_file=zenoh_file(tmp_path, 7015, RULES))
    _, zcfg = listen_of(ruled)
    assert json.loads(zcfg.get_json("access_control"))["default_permission"] == "allow"


def test_a_wildcard_endpoint_is_joined_by_this_hosts_name():
    assert reachable("tcp/0.0.0.0:7447") == "tcp/127.0.0.1:7447"  # a local child
    remote = reachable("tls/0.0.0.0:7447", remote=True)
    assert remote.endswith(":7447") and "0.0.0.0" not in remote
    assert socket.gethostname() in remote or socket.getfqdn() in remote
    assert reachable("tcp/10.1.2.3:7447", remote=True) == "tcp/10.1.2.3:7447"
    assert fill_port("tcp/10.1.2.3:7447") == "tcp/10.1.2.3:7447"


def test_a_malformed_endpoint_is_named():
    with pytest.raises(ValueError, match="endpoint 'localhost': expected PROTOCOL/HOST:PORT"):
        split_endpoint("localhost")


def test_the_join_command_names_the_endpoint_listened_on(capfd):
    from conftest import nav_two

    cfg = TransportConfig.listener(endpoint="tcp/0.0.0.0:0")
    with pytest.raises(PeerTimeoutError, match="did not join"):  # nobody joins
        nav_two("nav_fixed_empty", transport=cfg, external=True, join_timeout=0.5)
    err = capfd.readouterr().err
    port = cfg.listen[0].rsplit(":", 1)[1]
    assert "waiting for robot 'EPUCK' at tcp/" in err and f":{port}: run" in err
    assert "0.0.0.0" not in err and "--credentials" in err


@pytest.mark.parametrize("argv, message", [
    (["train", "--world", "nav_fixed_empty", "--out", "X", "--listen", "tcp/7447"],
     "endpoint 'tcp/7447': expected PROTOCOL/HOST:PORT"),
    (["train", "--world", "nav_fixed_empty", "--out", "X", "--listen", "tcp/0.0.0.0:0",
      "--scheme", "single-process"], "drop --scheme single-process"),
    (["train", "--world", "nav_fixed_empty", "--out", "X", "--config", "missing.json5"],
     "zenoh config missing.json5: no such file"),
    (["train", "--world", "nav_fixed_empty", "--out", "X", "--external", "--envs", "2"],
     "trains one env; drop --envs"),
])
def test_host_flags_that_cannot_work_are_named(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "X").exists()  # nothing written


def test_the_docs_python_route_trains_with_the_robot_joining_by_its_printed_command(
        tmp_path):
    """docs/another-host.md's Python block, on loopback and shortened: it trains while the
    robot joins with the command the supervisor printed."""
    import re
    import subprocess
    import sys
    from pathlib import Path

    from transport.config import free_loopback_port

    doc = (Path(__file__).resolve().parents[1] / "docs" / "another-host.md").read_text()
    code = re.search(r"\*\*By Python\*\*.*?```python\n(.*?)```", doc, re.S).group(1)
    port = free_loopback_port()
    for old, new in [('"tls/sim.lab:7447"', f'"tcp/127.0.0.1:{port}"'),
                     ('config_file="supervisor.json5"', "config_file=None"),
                     ("total_steps=8000", "total_steps=300"), ("eval_every=4000", "eval_every=200"),
                     ("eval_episodes=5", "eval_episodes=1"),
                     ('Path("runs/far-py")', f'Path({str(tmp_path / "run")!r})')]:
        assert old in code, old
        code = code.replace(old, new)
    sup = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
    robot = None
    try:
        line = ""
        while "zenbots robot" not in line:
            line = sup.stderr.readline()
            assert line, "the supervisor printed no join command"
        robot = subprocess.Popen([sys.executable, "-m", "zenbots", *line.split()[1:],
                                  "--timeout", "60"], stderr=subprocess.PIPE, text=True)
        out, err = sup.communicate(timeout=240)
        assert sup.returncode == 0, err
        assert out.split()[0] == "300"  # the summary's steps
        _, robot_err = robot.communicate(timeout=60)
        assert robot.returncode == 0 and "the simulation ended" in robot_err, robot_err
    finally:
        for p in (sup, robot):
            if p is not None and p.poll() is None:
                p.kill()
                p.wait(10)


def serve_and_join(argv: list[str], cwd, world: str) -> tuple:
    """Start ``zenbots ARGV``, which waits for a robot; join it with the command it prints.
    Returns (its exit code, its stdout, its stderr)."""
    import subprocess
    import sys

    sup = subprocess.Popen([sys.executable, "-m", "zenbots", *argv], cwd=cwd,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    robot = None
    try:
        lines = []
        while not lines or "zenbots robot" not in lines[-1]:
            lines.append(sup.stderr.readline())
            assert lines[-1], "".join(lines)
        args = lines[-1].split()[2:]
        assert args[args.index("--world") + 1].endswith(world)
        robot = subprocess.Popen([sys.executable, "-m", "zenbots", "robot", *args,
                                  "--timeout", "60"], cwd=cwd, stderr=subprocess.PIPE,
                                 text=True)
        out, err = sup.communicate(timeout=200)
        _, robot_err = robot.communicate(timeout=60)
        assert robot.returncode == 0, robot_err
        return sup.returncode, out, "".join(lines) + err
    finally:
        for p in (sup, robot):
            if p is not None and p.poll() is None:
                p.kill()
                p.wait(10)


def test_run_and_eval_serve_a_robot_that_joins_by_the_printed_command(tmp_path):
    from pathlib import Path

    from zenbots.cli import main

    src = Path(__file__).resolve().parents[1] / "worlds" / "data" / "nav_fixed_empty.toml"
    (tmp_path / "w.toml").write_text(src.read_text().replace(
        'controller = "robot_controller', 'external = true\ncontroller = "robot_controller', 1))
    code, out, err = serve_and_join(["run", "w.toml", "--listen", "tcp/0.0.0.0:0", "--",
                                     "--episodes", "1"], tmp_path, "w.toml")
    assert code == 0 and "episode 0: 600 steps" in out, err

    assert main(["train", "--world", "nav_fixed_empty", "--scheme", "single-process",
                 "--steps", "60", "--warmup", "30", "--eval-every", "0", "--out",
                 str(tmp_path / "run"), "--quiet"]) == 0
    code, out, err = serve_and_join(["eval", "--run", "run", "--episodes", "1", "--json",
                                     "--scheme", "two-process", "--listen",
                                     "tcp/127.0.0.1:0", "--external"], tmp_path,
                                    "nav_fixed_empty.toml")
    assert code == 0, err
    assert json.loads(out)["episodes"] == 1
