"""``zenbots bench``: zenbots against its floors and its peers, side by side in one run.

Every figure is the median over repeats of a block's per-item median, with the spread
(min-max of the block medians). Things that are compared run interleaved, block by
block, so the drift of a shared machine hits both alike; ratios come from those pairs.
"""

from __future__ import annotations

import gc
import os
import platform
import statistics
import subprocess
import sys
import time
from collections.abc import Callable

import numpy as np


def _med(xs: list[float]) -> dict:
    return {"median": statistics.median(xs), "min": min(xs), "max": max(xs), "n": len(xs)}


def _block(fn: Callable[[], float], n: int) -> float:
    """Median seconds of ``n`` calls of ``fn`` (each returns its own duration)."""
    return statistics.median(fn() for _ in range(n))


# --- peers in other processes -----------------------------------------------------------
ECHO = """
import sys
from zenbots.bench import _echo
_echo(sys.argv[1], sys.argv[2])
"""


def _echo(run_id: str, endpoint: str) -> None:
    """The bare zenoh ping-pong peer: echo ping to pong, blocking recv, no zenbots layer.
    It runs as its own interpreter (``ECHO``), so the caller's ``__main__`` is never
    re-imported."""
    import zenoh

    from transport import TransportConfig, ZenohBus
    from transport.liveliness import alive_key

    with ZenohBus(TransportConfig(run_id, connect=(endpoint,))) as bus:
        sub = bus.session.declare_subscriber(f"{bus.prefix}/ping", zenoh.handlers.FifoChannel(16))
        pub = bus._publisher(f"{bus.prefix}/pong")
        bus.token(alive_key(bus.prefix, "echo"))
        while True:
            try:
                data = sub.recv().payload.to_bytes()
            except zenoh.ZError:
                return
            if data == b"quit":
                return
            pub.put(data)


SPIN_US = 1000  # the polling variants' TransportConfig.spin_us

# every sim-to-real effect at once (worlds/effects.py): what a step costs with them all on
EVERY_EFFECT = {
    "latency": {"observation_steps": 3, "observation_jitter_steps": 1, "action_steps": 1,
                "action_jitter_steps": 1, "packet_loss": 0.1, "control_jitter": 0.1},
    "actuators": {"time_constant_s": 0.05, "max_acceleration": 60.0, "dead_band": 0.05,
                  "resolution": 0.00628},
    "sensors": {"noise_scale": 2.0, "bias": 1.0, "dropout": 0.01, "bits": 12,
                "encoder_resolution": 0.00628},
    "dynamics": {"mass": [0.8, 1.2], "floor_friction": [0.5, 1.5],
                 "wheel_friction": [0.8, 1.2], "wheel_radius": [-0.05, 0.05],
                 "axle_length": [-0.05, 0.05], "motor_gain": [0.95, 1.05],
                 "sensor_gain": [0.9, 1.1]}}


def _time_effects(sim) -> tuple[list[float], list[float]]:
    """Time the simulator's effects (worlds.reality) apart from the motor commands a step
    sends anyway: ([their seconds], [the steps' seconds, filled by the caller])."""
    own, total = [0.0], [0.0]
    inside = [False]  # within before_step: only there are the motors' sends subtracted
    reality = sim.reality
    before, after = reality.before_step, reality.after_sense
    motors = {id(r.robot): r.robot.apply_motors for r in reality.robots.values()}

    def timed_before(step, rng):
        t = time.perf_counter()
        inside[0] = True
        try:
            before(step, rng)
        finally:
            inside[0] = False
        own[0] += time.perf_counter() - t

    def timed_after(step):
        t = time.perf_counter()
        after(step)
        own[0] += time.perf_counter() - t

    for r in reality.robots.values():
        send = motors[id(r.robot)]

        def timed_motors(states=None, send=send):
            t = time.perf_counter()
            send(states)
            if inside[0]:
                own[0] -= time.perf_counter() - t  # the baseline sends them too
        r.robot.apply_motors = timed_motors
    reality.before_step, reality.after_sense = timed_before, timed_after
    return own, total


# --- the measurements -------------------------------------------------------------------
class Steps:
    """raw, single-process (also with every sim-to-real effect on) and two-process steps of
    nav_all_random (the two-process one authenticated, as every run is, without
    authentication, and with Webots' stepping: one round trip a step; both steppings also
    with waits that poll ``SPIN_US`` before they block), and the zenoh floor."""

    def __init__(self, world: str = "nav_all_random"):
        import zenoh

        from robot_controller.launch import child_environment
        from supervisor_env.registration import make
        from supervisor_env.tasks import NavigationTask
        from transport import TransportConfig, ZenohBus
        from transport.liveliness import Peer
        from worlds import Simulator, load_world
        from worlds.epuck import IR_SENSORS

        big = {"max_episode_steps": 10**9, "terminate_on_collision": False}
        self.sim = Simulator(load_world(world), seed=0)
        self.sim.reset(seed=0)
        self.robot = next(iter(self.sim.robots.values()))
        self.robot.enabled.update([n for n, *_ in IR_SENSORS] + ["touch"])
        self.single = make(NavigationTask, world, "single-process", **big)
        self.effects = make(NavigationTask, world, "single-process", effects=EVERY_EFFECT,
                            **big)
        self.effects_own = _time_effects(self.effects.unwrapped.simulator)
        self.two = make(NavigationTask, world, "two-process", **big)
        self.two_open = make(NavigationTask, world, "two-process",
                             transport=TransportConfig.listener(auth=False), **big)
        self.two_webots = make(NavigationTask, world, "two-process", stepping="webots", **big)
        self.two_spin = make(NavigationTask, world, "two-process",
                             transport=TransportConfig.listener(spin_us=SPIN_US), **big)
        self.two_webots_spin = make(NavigationTask, world, "two-process", stepping="webots",
                                    transport=TransportConfig.listener(spin_us=SPIN_US), **big)
        for env in self.envs:
            env.reset(seed=0)
        self.rng = np.random.default_rng(0)
        cfg = TransportConfig.listener(auth=False)  # raw zenoh round trips: no robot logins
        self.bus = ZenohBus(cfg)
        self.echo = subprocess.Popen([sys.executable, "-c", ECHO, cfg.run_id, cfg.listen[0]],
                                     env=child_environment({}))
        Peer(self.bus, "echo").wait_alive(30)
        self.pong = self.bus.session.declare_subscriber(f"{self.bus.prefix}/pong",
                                                        zenoh.handlers.FifoChannel(16))
        self.ping = self.bus._publisher(f"{self.bus.prefix}/ping")
        while not self.ping.matching_status.matching:
            time.sleep(0.01)
        self.payload = b"0.1234567890123456," * 5  # the size of an action/observation CSV

    def raw(self) -> float:
        """Bare PyBullet: motors, 8 substeps, 8 IR rays, lookup + noise, contact check."""
        import pybullet as pb

        r, sim, rays = self.robot, self.sim, self.robot._ray_groups[0]
        left, right = self.rng.uniform(-6.28, 6.28, 2)
        t = time.perf_counter()
        for name, v in (("left wheel motor", left), ("right wheel motor", right)):
            pb.setJointMotorControl2(r.body, r.motors[name].joint, pb.VELOCITY_CONTROL,
                                     targetVelocity=v, force=0.1, physicsClientId=sim.client)
        pb.stepSimulation(physicsClientId=sim.client)
        hits = pb.rayTestBatch(rays.ray_from, rays.ray_to, parentObjectUniqueId=r.body,
                               parentLinkIndex=-1, physicsClientId=sim.client)
        rays.table(np.array([h[2] * 0.07 for h in hits]), sim.rng)
        sim.in_collision(r)
        return time.perf_counter() - t

    def _env(self, env) -> float:
        a = self.rng.uniform(-1, 1, 2).astype(np.float32)
        t = time.perf_counter()
        env.step(a)
        spent = time.perf_counter() - t
        if env is self.effects:
            self.effects_own[1][0] += spent
        return spent

    def single_step(self) -> float:
        return self._env(self.single)

    def effects_step(self) -> float:
        return self._env(self.effects)

    def effects_share(self) -> float:
        """The effects' own work in the last block, as a share of the steps' time without
        it: their cost on the same states (a side-by-side pair differs in its physics too,
        since the effects change the robot's path)."""
        own, total = self.effects_own
        share = own[0] / max(total[0] - own[0], 1e-12)
        own[0] = total[0] = 0.0
        return share

    def two_step(self) -> float:
        return self._env(self.two)

    def two_open_step(self) -> float:
        return self._env(self.two_open)

    def two_webots_step(self) -> float:
        return self._env(self.two_webots)

    def two_spin_step(self) -> float:
        return self._env(self.two_spin)

    def two_webots_spin_step(self) -> float:
        return self._env(self.two_webots_spin)

    @property
    def envs(self) -> tuple:
        return (self.single, self.effects, self.two, self.two_open, self.two_webots,
                self.two_spin, self.two_webots_spin)

    def rtt(self) -> float:
        t = time.perf_counter()
        self.ping.put(self.payload)
        self.pong.recv()
        return time.perf_counter() - t

    def reset_if_far(self) -> None:
        """Keep the robots inside the arena's interesting part (random walks drift)."""
        for env in self.envs:
            if env.episode_steps > 2000:
                env.reset(seed=env.episode)
        if self.sim.steps > 2000:
            self.sim.reset(seed=self.sim.steps)

    def close(self) -> None:
        self.ping.put(b"quit")
        try:
            self.echo.wait(5)
        except subprocess.TimeoutExpired:
            self.echo.kill()
            self.echo.wait(5)
        self.bus.close()
        for env in self.envs:
            env.close()
        self.sim.close()


class Robots:
    """A single-process env step of each bundled robot, and one camera frame."""

    WORLDS = {"epuck_step_us": "nav_all_random", "lidar_bot_step_us": "lidar_nav",
              "arm_step_us": "arm_reach"}

    def __init__(self):
        from zenbots.runs import make_env

        self.envs = {k: make_env(w, "single-process", max_episode_steps=10**9).unwrapped
                     for k, w in self.WORLDS.items()}
        self.rng = np.random.default_rng(0)
        for env in self.envs.values():
            env.reset(seed=0)
        self.cam = self.envs["lidar_bot_step_us"].simulator.robots["BOT"]
        self.cam_reader = next(fn for names, fn in self.cam._readers if names == ["camera"])

    def step(self, key: str) -> float:
        env = self.envs[key]
        a = self.rng.uniform(-1, 1, env.action_space.shape).astype(np.float32)
        t = time.perf_counter()
        _, _, terminated, _, _ = env.step(a)
        dt = time.perf_counter() - t
        if terminated or env.episode_steps > 300:
            env.reset(seed=env.episode)
        return dt

    def camera(self) -> float:
        """One 64 x 48 RGB frame of the lidar robot's camera (PyBullet's tiny renderer)."""
        t = time.perf_counter()
        self.cam_reader(self.rng)
        return time.perf_counter() - t

    def close(self) -> None:
        for env in self.envs.values():
            env.close()


def _sb3_ddpg(env, warmup: int, seed: int = 0):
    from stable_baselines3 import DDPG as SB3DDPG
    from stable_baselines3.common.noise import OrnsteinUhlenbeckActionNoise
    from torch import nn

    from agents.presets import preset

    c = preset("seed_literal")  # plain MLPs, as SB3's: a like-for-like update
    noise = OrnsteinUhlenbeckActionNoise(np.zeros(2), np.full(2, c.ou_sigma), theta=c.ou_theta,
                                         dt=1.0)
    return SB3DDPG("MlpPolicy", env, learning_rate=c.actor_lr, buffer_size=c.buffer_size,
                   learning_starts=warmup, batch_size=c.batch_size, tau=c.tau, gamma=c.gamma,
                   train_freq=1, gradient_steps=1, action_noise=noise, seed=seed, device="cpu",
                   policy_kwargs={"net_arch": {"pi": list(c.actor_hidden),
                                               "qf": [*c.critic_hidden, *c.critic_head]},
                                  "activation_fn": nn.LeakyReLU}, verbose=0)


class Learners:
    """One zenbots DDPG update against one SB3 DDPG update; both training loops."""

    def __init__(self, world: str = "nav_random_empty", warmup: int = 300):
        import tempfile

        import torch

        from agents.metrics import NullMetrics
        from agents.presets import preset
        from agents.train import TrainConfig, Trainer
        from zenbots.runs import make_env

        torch.set_num_threads(1)
        cfg = preset("seed_literal").replace(warmup_steps=warmup)
        self.tmp = tempfile.TemporaryDirectory()
        self.trainer = Trainer(lambda: make_env(world, "single-process"), self.tmp.name, cfg,
                               TrainConfig(10**9, seed=0, eval_every=0, checkpoint_every=10**9),
                               progress=False)
        self.trainer._build()
        self.trainer.metrics = NullMetrics()
        self.trainer._start_episode()
        for _ in range(warmup + 10):
            self.trainer._one_step()
        self.sb3_env = make_env(world, "single-process")
        self.sb3 = _sb3_ddpg(self.sb3_env, warmup)
        self.sb3.learn(total_timesteps=warmup + 10)
        torch.set_num_threads(1)  # SB3 may change it

    def update(self) -> float:
        t, a = time.perf_counter(), self.trainer
        a.agent.update(*a.buffer.sample(a.cfg.batch_size))
        return time.perf_counter() - t

    def sb3_update(self) -> float:
        t = time.perf_counter()
        self.sb3.train(gradient_steps=1, batch_size=64)
        return time.perf_counter() - t

    def train_block(self, n: int) -> float:
        """Steps per second of zenbots' training loop (env step + update) over ``n``."""
        t = time.perf_counter()
        for _ in range(n):
            self.trainer._one_step()
        return n / (time.perf_counter() - t)

    def sb3_train_block(self, n: int) -> float:
        t = time.perf_counter()
        self.sb3.learn(total_timesteps=n, reset_num_timesteps=False)
        return n / (time.perf_counter() - t)

    def close(self) -> None:
        self.trainer.close()
        self.sb3_env.close()
        self.tmp.cleanup()


class Vectors:
    """N two-process envs: the lockstep vector env against gymnasium's SyncVectorEnv over
    the same envs (one after the other), env steps per second."""

    def __init__(self, n: int, world: str = "nav_all_random"):
        import gymnasium as gym

        from zenbots.vector import env_fns, make_vec

        kw = {"world": world, "scheme": "two-process", "max_episode_steps": 400}
        self.n = n
        self.lock = make_vec("zenbots/EpuckNavigation-v0", n, **kw)
        self.sync = gym.vector.SyncVectorEnv(env_fns("zenbots/EpuckNavigation-v0", n, **kw))
        self.lock.reset(seed=0)
        self.sync.reset(seed=0)
        self.rng = np.random.default_rng(0)

    def rate(self, vec, steps: int) -> float:
        t = time.perf_counter()
        for _ in range(steps):
            vec.step(self.rng.uniform(-1, 1, (self.n, 2)).astype(np.float32))
        return steps * self.n / (time.perf_counter() - t)

    def close(self) -> None:
        self.lock.close()
        self.sync.close()


MEMORY_PROBE = """
import resource, numpy as np
from agents.presets import preset
from agents.train import TrainConfig, Trainer
from zenbots.runs import make_env
import tempfile
tr = Trainer(lambda: make_env("nav_random_empty", "single-process"), tempfile.mkdtemp(),
             preset("seed").replace(warmup_steps=50), TrainConfig(10**9, eval_every=0,
             checkpoint_every=10**9), progress=False)
tr._build()
from agents.metrics import NullMetrics
tr.metrics = NullMetrics()
tr._start_episode()
for _ in range(100):
    tr._one_step()
b, rng = tr.buffer, np.random.default_rng(0)
n = b.capacity
for name in ("obs", "next_obs", "act"):  # fill every slot: the pages are really committed
    arr = getattr(b, name)
    arr[:] = rng.random(arr.shape, dtype=np.float32)
b.rew[:] = rng.random(n, dtype=np.float32)
b.term[:] = 0
b.size, b.ptr = n, 0
for _ in range(200):
    tr._one_step()
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, b.nbytes)
tr.close()
"""


def memory() -> dict:
    """Peak RSS of a training process whose 1e6 buffer is full (filled synthetically, then
    200 training steps), measured in a fresh process."""
    out = subprocess.run([sys.executable, "-c", MEMORY_PROBE], capture_output=True, text=True,
                         timeout=600, check=True).stdout.split()
    return {"peak_rss_mb": int(out[-2]) / 1024, "buffer_mb": int(out[-1]) / 2**20,
            "how": "measured: a training process (single-process nav_random_empty, seed "
                   "preset) with its 1e6 buffer filled to capacity, then 200 training steps"}


def _version(dist: str) -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(dist)
    except PackageNotFoundError:
        return "?"


def machine() -> dict:
    import torch

    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            names = [line.split(":", 1)[1].strip() for line in f if line.startswith("model name")]
        cpu = names[0] if names else cpu
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(),
            "torch": torch.__version__, "zenoh": _version("eclipse-zenoh"),
            "torch_threads": torch.get_num_threads()}


def run(quick: bool = False, log: Callable[[str], None] = print) -> dict:
    """All the figures; ``quick`` takes under a minute, the full run about five."""
    reps = 3 if quick else 7
    n_step, n_rtt, n_upd = (150, 300, 40) if quick else (600, 1000, 150)
    n_train = 100 if quick else 600
    out: dict = {"quick": quick, "machine": machine()}
    t0 = time.monotonic()
    log("steps: raw PyBullet, single-process, two-process, bare zenoh ping-pong (interleaved)")
    s = Steps()
    try:
        raw, single, effects, two, two_open, webots, rtt = [], [], [], [], [], [], []
        spin, webots_spin, shares = [], [], []
        for _ in range(reps):
            raw.append(_block(s.raw, n_step) * 1e6)
            single.append(_block(s.single_step, n_step) * 1e6)
            effects.append(_block(s.effects_step, n_step) * 1e6)
            shares.append(s.effects_share())
            two.append(_block(s.two_step, n_step) * 1e6)
            two_open.append(_block(s.two_open_step, n_step) * 1e6)
            webots.append(_block(s.two_webots_step, n_step) * 1e6)
            spin.append(_block(s.two_spin_step, n_step) * 1e6)
            webots_spin.append(_block(s.two_webots_spin_step, n_step) * 1e6)
            rtt.append(_block(s.rtt, n_rtt) * 1e6)
            s.reset_if_far()
        gc.collect()
    finally:
        s.close()
    out.update(raw_step_us=_med(raw), single_process_step_us=_med(single),
               single_process_effects_step_us=_med(effects),
               two_process_step_us=_med(two), two_process_no_auth_step_us=_med(two_open),
               two_process_webots_step_us=_med(webots), two_process_spin_step_us=_med(spin),
               two_process_webots_spin_step_us=_med(webots_spin), zenoh_rtt_us=_med(rtt))
    log("robots: a single-process step of each bundled robot, one camera frame")
    rb = Robots()
    try:
        per = {k: [] for k in (*Robots.WORLDS, "camera_frame_us")}
        for _ in range(reps):
            for k in Robots.WORLDS:
                per[k].append(_block(lambda k=k: rb.step(k), n_step) * 1e6)
            per["camera_frame_us"].append(_block(rb.camera, max(n_step // 10, 10)) * 1e6)
    finally:
        rb.close()
    out.update({k: _med(v) for k, v in per.items()})
    log("learners: zenbots DDPG against Stable-Baselines3 DDPG (interleaved)")
    lr = Learners()
    try:
        upd, sb3_upd, tr, sb3_tr = [], [], [], []
        for _ in range(reps):
            upd.append(_block(lr.update, n_upd) * 1e6)
            sb3_upd.append(_block(lr.sb3_update, n_upd) * 1e6)
            tr.append(lr.train_block(n_train))
            sb3_tr.append(lr.sb3_train_block(n_train))
    finally:
        lr.close()
    out.update(ddpg_update_us=_med(upd), sb3_ddpg_update_us=_med(sb3_upd),
               train_steps_per_s=_med(tr), sb3_train_steps_per_s=_med(sb3_tr))
    n_vec = 2 if quick else 4
    log(f"vectors: {n_vec} two-process envs, lockstep against SyncVectorEnv (interleaved)")
    vc = Vectors(n_vec)
    try:
        lock, sync = [], []
        for _ in range(reps):
            lock.append(vc.rate(vc.lock, n_step // 4))
            sync.append(vc.rate(vc.sync, n_step // 4))
    finally:
        vc.close()
    out.update(vector_lockstep_steps_per_s=_med(lock), vector_sync_steps_per_s=_med(sync),
               vector_envs=n_vec)
    if not quick:
        log("memory: a training process with a full 1e6 buffer")
        out["memory"] = memory()
    m = {k: v["median"] for k, v in out.items() if isinstance(v, dict) and "median" in v}
    pair = lambda a, b: statistics.median(x / y for x, y in zip(a, b, strict=True))  # noqa: E731
    out["ratios"] = {
        "single_over_raw": pair(single, raw),
        "effects_over_single": pair(effects, single),
        "effects_own_share": statistics.median(shares),
        "two_over_raw": pair(two, raw),
        "auth_cost": pair(two, two_open),
        "webots_over_lockstep": pair(webots, two),
        "spin_over_blocking": pair(spin, two),
        "webots_spin_over_blocking": pair(webots_spin, webots),
        "ddpg_speedup_vs_sb3": pair(sb3_upd, upd),
        "train_speedup_vs_sb3": pair(tr, sb3_tr),
        "vector_lockstep_over_sync": pair(lock, sync),
    }
    floor1, floor2 = (m["raw_step_us"] + k * m["zenoh_rtt_us"] for k in (1, 2))
    out["targets"] = {
        "single_over_raw <= 1.10": out["ratios"]["single_over_raw"] <= 1.10,
        "effects_own_share <= 0.05": out["ratios"]["effects_own_share"] <= 0.05,
        "two_process_step_us <= raw_step_us + 2 zenoh_rtt_us": m["two_process_step_us"] <= floor2,
        "two_process_webots_step_us <= raw_step_us + zenoh_rtt_us":
            m["two_process_webots_step_us"] <= floor1,
        "auth_cost <= 1.10": out["ratios"]["auth_cost"] <= 1.10,
        "ddpg_speedup_vs_sb3 >= 1.5": out["ratios"]["ddpg_speedup_vs_sb3"] >= 1.5,
        "train_speedup_vs_sb3 >= 1.2": out["ratios"]["train_speedup_vs_sb3"] >= 1.2,
    }
    out["wall_s"] = time.monotonic() - t0
    return out


def format_table(r: dict) -> str:
    rows = [f"zenbots bench{' --quick' if r['quick'] else ''}: {r['machine']['cpu']}, "
            f"{r['machine']['cores']} cores, Python {r['machine']['python']}, torch "
            f"{r['machine']['torch']}, zenoh {r['machine']['zenoh']} ({r['wall_s']:.0f} s)",
            f"{'key':<28} {'median':>10} {'min':>10} {'max':>10}"]
    for k, v in r.items():
        if isinstance(v, dict) and "median" in v:
            rows.append(f"{k:<28} {v['median']:>10.1f} {v['min']:>10.1f} {v['max']:>10.1f}")
    if "memory" in r:
        rows.append(f"{'peak_rss_mb':<28} {r['memory']['peak_rss_mb']:>10.0f}   "
                    f"(buffer {r['memory']['buffer_mb']:.0f} MB; {r['memory']['how']})")
    rows.append("ratios: " + ", ".join(f"{k} {v:.2f}" for k, v in r["ratios"].items()))
    rows += [f"  {'met ' if ok else 'MISSED'} {k}" for k, ok in r["targets"].items()]
    return "\n".join(rows)

