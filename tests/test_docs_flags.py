"""Every ``zenbots COMMAND --flag`` written in the docs, the README, the example folders
and the zenoh configs names a command and a flag that exist (issue 33: a config's comment
named ``--zenoh-config``, which does not)."""

import contextlib
import importlib
import io
import re
from pathlib import Path

import pytest

from zenbots.cli import OWN_PARSERS, build_parser

ROOT = Path(__file__).resolve().parents[1]
FILES = sorted([ROOT / "README.md", ROOT / "Makefile", *(ROOT / "docs").rglob("*.md"),
                *(ROOT / "docs" / "zenoh").glob("*.json5"), *(ROOT / "examples").rglob("*.md"),
                *(ROOT / "examples").rglob("*.sh")])
COMMAND = re.compile(r"zenbots ([a-z][a-z0-9-]*)\b([^\n`|;]*)")
FLAG = re.compile(r"(?<![\w-])--[a-z][a-z0-9-]*")


def help_text(command: str) -> str:
    if command in OWN_PARSERS:
        out = io.StringIO()
        with contextlib.redirect_stdout(out), pytest.raises(SystemExit):
            importlib.import_module(OWN_PARSERS[command]).main(["--help"])
        return out.getvalue()
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    return sub.choices[command].format_help()


def written_commands() -> list[tuple[str, str, str]]:
    """(file:line, command, its flags text) for every zenbots command line in the files."""
    found = []
    for path in FILES:
        text = re.sub(r"\\\n\s*", " ", path.read_text())  # shell line continuations
        for n, line in enumerate(text.splitlines(), 1):
            for m in COMMAND.finditer(line):
                found.append((f"{path.relative_to(ROOT)}:{n}", m.group(1), m.group(2)))
    return found


def test_the_docs_name_commands_and_flags_that_exist():
    commands = {a.dest: a for a in build_parser()._actions if a.dest == "command"}
    known = set(commands["command"].choices)
    helps: dict[str, str] = {}
    wrong = []
    seen = 0
    for where, command, rest in written_commands():
        if command not in known:
            continue  # prose ("zenbots is"), not a command line
        seen += 1
        if command not in helps:
            helps[command] = help_text(command)
        for flag in FLAG.findall(rest.split(" -- ")[0]):  # after --: the program's own
            if not re.search(rf"(?<![\w-]){re.escape(flag)}(?![\w-])", helps[command]):
                wrong.append(f"{where}: zenbots {command} has no {flag}")
    assert seen > 30  # the scan found the docs' command lines
    assert not wrong, "\n".join(wrong)


def test_the_scan_catches_a_flag_that_does_not_exist():
    assert "--zenoh-config" not in help_text("train")
    assert "--listen" in help_text("train") and "--config" in help_text("train")


def test_every_key_that_eval_json_prints_is_documented(tmp_path, capsys):
    """docs/training.md's table of ``eval --json`` keys, against what a real run prints."""
    import json

    from zenbots.cli import main

    run = tmp_path / "run"
    assert main(["train", "--world", "nav_fixed_empty", "--scheme", "single-process",
                 "--steps", "60", "--warmup", "30", "--eval-every", "0", "--out", str(run),
                 "--max-episode-steps", "30", "--quiet"]) == 0
    capsys.readouterr()
    assert main(["eval", "--run", str(run), "--episodes", "1", "--json"]) == 0
    keys = set(json.loads(capsys.readouterr().out))
    doc = (ROOT / "docs" / "training.md").read_text()
    table = doc[doc.index("`eval --json` prints"):]
    table = table[:table.index("\n\n", table.index("| key |"))]
    documented = set(re.findall(r"`([a-z_]+)`", table))
    assert keys <= documented, keys - documented
    assert "contact_rate" in keys
