"""Per-run credentials and access rules for zenoh's user/password authentication and ACL.

A listening supervisor holds the run's secret. Each participant's password is
``HMAC-SHA256(secret, user)``, so a controller is handed its own password and never the
secret: it cannot log in as another robot. The supervisor's session accepts only the
users of its world's robots (zenoh's ``transport/auth/usrpwd`` dictionary) and limits
each one to its own keys (zenoh's ``access_control``): robot ``R`` may publish only
``step/R/cmd`` and ``radio/R`` and declare only ``alive/R``, and it is sent only
``step/R/obs``, the others' radio (not its own key's) and the liveliness tokens. A
session without the credentials is refused at the handshake; it can neither read nor
write anything of the run.
"""

from __future__ import annotations

import hashlib
import hmac
import os
import secrets
import tempfile
from collections.abc import Iterable
from pathlib import Path

SUPERVISOR_USER = "supervisor"


def new_secret() -> str:
    return secrets.token_hex(32)


def robot_user(robot: str) -> str:
    return f"robot-{robot}"


def password(secret: str, user: str) -> str:
    return hmac.new(secret.encode(), user.encode(), hashlib.sha256).hexdigest()


def write_dictionary(secret: str, users: Iterable[str]) -> Path:
    """The ``user:password`` file zenoh checks logins against, readable by this user only
    (the caller deletes it once the session is open)."""
    fd, path = tempfile.mkstemp(prefix="zenbots-users-", suffix=".txt")
    try:
        os.fchmod(fd, 0o600)
        os.write(fd, "".join(f"{u}:{password(secret, u)}\n" for u in users).encode())
    finally:
        os.close(fd)
    return Path(path)


_LIVELINESS = ["liveliness_token", "declare_liveliness_subscriber", "liveliness_query"]


def access_rules(prefix: str, robots: Iterable[str]) -> dict:
    """zenoh's ``access_control`` for a supervisor: deny by default; per robot, its keys."""
    rules = [{"id": "subscribe", "permission": "allow", "flows": ["ingress", "egress"],
              "messages": ["declare_subscriber"], "key_exprs": [f"{prefix}/**"]},
             {"id": "liveliness", "permission": "allow", "flows": ["ingress", "egress"],
              "messages": [*_LIVELINESS[1:], "reply"], "key_exprs": [f"{prefix}/alive/**"]},
             {"id": "see tokens", "permission": "allow", "flows": ["egress"],
              "messages": ["liveliness_token"], "key_exprs": [f"{prefix}/alive/**"]}]
    robots = list(robots)
    subjects, policies = [], []
    for r in robots:
        own = [f"own {r} in", f"own {r} token", f"own {r} out", f"hear radio {r}"]
        # a robot hears the others' radio, not its own key's: what a second session with
        # its login floods there is not sent back to it
        rules.append({"id": own[3], "permission": "allow", "flows": ["egress"],
                      "messages": ["put"], "key_exprs": [
                          f"{prefix}/radio/{n}" for n in ("supervisor", *robots) if n != r]})
        rules += [{"id": own[0], "permission": "allow", "flows": ["ingress"],
                   "messages": ["put"],
                   "key_exprs": [f"{prefix}/step/{r}/cmd", f"{prefix}/radio/{r}"]},
                  {"id": own[1], "permission": "allow", "flows": ["ingress"],
                   "messages": ["liveliness_token"], "key_exprs": [f"{prefix}/alive/{r}"]},
                  {"id": own[2], "permission": "allow", "flows": ["egress"],
                   "messages": ["put"], "key_exprs": [f"{prefix}/step/{r}/obs"]}]
        subjects.append({"id": f"robot {r}", "usernames": [robot_user(r)]})
        policies.append({"id": f"robot {r}", "subjects": [f"robot {r}"],
                         "rules": ["subscribe", "liveliness", "see tokens", *own]})
    return {"enabled": True, "default_permission": "deny", "rules": rules,
            "subjects": subjects, "policies": policies}


def write_credentials(config) -> Path:
    """A robot's login for an external ``zenbots robot --credentials FILE``: its run id,
    endpoints, user and password as JSON, readable by this user only."""
    import json

    folder = Path(tempfile.gettempdir()) / f"zenbots-{os.getuid()}"
    folder.mkdir(mode=0o700, exist_ok=True)
    os.chmod(folder, 0o700)
    fd, path = tempfile.mkstemp(prefix=f"{config.run_id}-{config.user}-", suffix=".json",
                                dir=folder)
    try:
        os.fchmod(fd, 0o600)
        os.write(fd, json.dumps({"run_id": config.run_id, "connect": list(config.connect),
                                 "user": config.user, "password": config.password}).encode())
    finally:
        os.close(fd)
    return Path(path)


def read_credentials(path: str | Path) -> dict:
    """What :func:`write_credentials` wrote; a bad file is named."""
    import json

    try:
        data = json.loads(Path(path).read_text())
        if not (isinstance(data, dict) and all(isinstance(data.get(k), str) for k in
                                               ("run_id", "user", "password"))):
            raise ValueError("expected run_id, user and password")
        return data
    except (OSError, ValueError) as e:
        raise ValueError(f"--credentials {path}: not a zenbots robot login ({e})") from None
