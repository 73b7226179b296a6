from pathlib import Path

from supervisor_env import make

here = Path(__file__).parent
env = make("task:MyTask", here / "world.toml", scheme="two-process", max_episode_steps=300)
# env = make("task:MyTask", here / "world.toml", scheme="single-process")  # one process
obs, info = env.reset(seed=0)
for _ in range(100):
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    if terminated or truncated:
        obs, info = env.reset()
env.close()
print("done", obs)
