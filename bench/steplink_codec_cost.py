"""What the step link's JSON costs per step: encoding, and decoding with validation, of a
typical e-puck command and reply, beside msgpack's pack and unpack of the same reply.

    .venv/bin/python bench/steplink_codec_cost.py
"""

from __future__ import annotations

from timing import median_us

from supervisor_env.world_host import WorldHost
from transport.steplink import check_command, check_reply, decode_message, encode_message
from worlds import Simulator, load_world


def main() -> None:
    sim = Simulator(load_world("nav_all_random"), seed=0)
    sim.reset(seed=0)
    host = WorldHost(sim)
    host.round({"EPUCK": {"enable": {f"ps{i}": 32 for i in range(8)} | {"touch": 32}}}, 32)
    motors = {"left wheel motor": [None, 1.2345678901234],
              "right wheel motor": [None, -2.345678901234]}
    obs = host.round({"EPUCK": {"motors": motors}}, 32)["EPUCK"]
    reply = {"kind": "step", "e": 3, "s": 1234, "k": 5678, "t": 12.345, "obs": obs}
    cmd = {"e": 3, "s": 1234, "ms": 32, "cmd": {"motors": motors}}
    rb, cb = encode_message(reply), encode_message(cmd)
    parts = {
        "encode reply": median_us(lambda: encode_message(reply), n=5000),
        "decode + check reply": median_us(lambda: check_reply(
            decode_message(rb, "k", ("e", "s", "kind")), "k"), n=5000),
        "encode command": median_us(lambda: encode_message(cmd), n=5000),
        "decode + check command": median_us(lambda: check_command(
            decode_message(cb, "k", ("e", "s")), "k", 32, 10_000), n=5000),
    }
    print(f"reply {len(rb)} bytes, command {len(cb)} bytes (JSON)")
    for k, v in parts.items():
        print(f"  {k:<24} {v:6.1f} us")
    print(f"  {'JSON per step':<24} {sum(parts.values()):6.1f} us")
    try:
        import msgpack
    except ImportError:
        return
    packed = msgpack.packb(reply)
    pack, unpack = (median_us(lambda: msgpack.packb(reply), n=5000),
                    median_us(lambda: msgpack.unpackb(packed), n=5000))
    print(f"  msgpack pack reply       {pack:6.1f} us")
    print(f"  msgpack unpack reply     {unpack:6.1f} us")
    sim.close()


if __name__ == "__main__":
    main()
