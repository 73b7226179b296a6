"""The multi-host configs of docs/zenoh, exercised on loopback: TLS with user/password,
a wrong password refused, and a zenoh router relaying between client-mode sessions."""

import multiprocessing as mp
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import nav_two
from transport import PeerTimeoutError, TransportConfig
from transport.config import free_loopback_port

DOCS = Path(__file__).resolve().parents[1] / "docs" / "zenoh"
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))
SPAWN = mp.get_context("spawn")


def render(name: str, tmp: Path, **subs) -> Path:
    """A docs config with its placeholders filled in for this machine."""
    import netns_train

    return netns_train.render(name, tmp, subs)


def robot_cli(run_id: str, config: Path, timeout: float = 30) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "zenbots", "robot", "--world",
                             "nav_fixed_empty", "--run-id", run_id, "--config", str(config),
                             "--timeout", str(timeout)], stderr=subprocess.PIPE, text=True)


def drive(env) -> float:
    obs, _ = env.reset(seed=0)
    for _ in range(30):
        obs, *_ = env.step(np.array([1.0, 0.0], np.float32))
    return float(obs[8])


@pytest.fixture
def tls(tmp_path):
    if shutil.which("openssl") is None:
        pytest.skip("openssl is needed to make the test certificates")
    subprocess.run(["sh", str(DOCS / "make-certs.sh"), "localhost", str(tmp_path / "certs")],
                   check=True, capture_output=True)
    shutil.copy(DOCS / "credentials.txt", tmp_path / "credentials.txt")
    port = str(free_loopback_port())
    subs = {"/etc/zenbots": str(tmp_path), "SUPERVISOR_HOST": "localhost",
            "0.0.0.0:7447": f"127.0.0.1:{port}", "localhost:7447": f"localhost:{port}"}
    return (render("supervisor.json5", tmp_path, **subs),
            render("robot.json5", tmp_path, **subs), tmp_path)


def join_and_drive(cfg: TransportConfig, robot_cfg: Path) -> None:
    """An external robot joins the supervisor with its config, drives, and ends cleanly."""
    robot = robot_cli(cfg.run_id, robot_cfg)
    try:  # a peer whose endpoint is not up yet keeps retrying, so the robot may start first
        env = nav_two("nav_fixed_empty", transport=cfg, external=True,
                                        join_timeout=60)
        try:
            assert drive(env) < 0.69
        finally:
            env.close()
        _, err = robot.communicate(timeout=20)
    finally:
        robot.kill()
    assert robot.returncode == 0 and "the simulation ended" in err, err


def test_robot_joins_over_tls_with_user_and_password(tls):
    sup_cfg, robot_cfg, _ = tls
    join_and_drive(TransportConfig("tlsrun", config_file=str(sup_cfg)), robot_cfg)


def test_a_wrong_password_is_refused(tls):
    sup_cfg, robot_cfg, tmp = tls
    bad = tmp / "bad.json5"
    bad.write_text(robot_cfg.read_text().replace('password: "change-me"', 'password: "nope"'))
    cfg = TransportConfig("tlsbad", config_file=str(sup_cfg))
    robot = robot_cli(cfg.run_id, bad, timeout=4)
    try:
        with pytest.raises(PeerTimeoutError, match="did not join within 4 s"):
            nav_two("nav_fixed_empty", transport=cfg, external=True,
                                      join_timeout=4)
        _, err = robot.communicate(timeout=20)
    finally:
        robot.kill()
    assert robot.returncode == 2 and "user/password" in err, err


def _router(config: str, ready, stop) -> None:
    import zenoh

    with zenoh.open(zenoh.Config.from_file(config)):
        ready.set()
        stop.wait(60)


def test_a_router_relays_between_client_sessions(tmp_path):
    port = str(free_loopback_port())
    router_cfg = render("router.json5", tmp_path, **{"0.0.0.0:7447": f"127.0.0.1:{port}"})
    client_cfg = render("router-client.json5", tmp_path,
                        **{"ROUTER_HOST:7447": f"127.0.0.1:{port}"})
    ready, stop = SPAWN.Event(), SPAWN.Event()
    router = SPAWN.Process(target=_router, args=(str(router_cfg), ready, stop), daemon=True)
    router.start()
    try:
        assert ready.wait(20)
        join_and_drive(TransportConfig("viarouter", config_file=str(client_cfg)), client_cfg)
    finally:
        stop.set()
        router.join(10)
