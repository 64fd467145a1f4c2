"""The README and the guide say what runs: every ``python -m humanoid_rl...`` command in their code
blocks parses as written (Hydra overrides compose; argparse flags parse), and every repository path
they name exists. A renamed flag, config key or file breaks this test, not a newcomer's hour."""

from __future__ import annotations

import argparse
import importlib
import re
import shlex
import sys

import pytest

from humanoid_rl import PROJECT_ROOT
from humanoid_rl.config import compose_command_line, compose_config

DOCS = ("README.md", "docs/guide.md")
# the repository's own top-level entries, not what commands write beside them (runs/, exported/, ...)
WRITTEN_HERE = {"runs", "outputs", "multirun", "exported", "__pycache__"}
TOP_LEVEL = sorted(
    p.name
    for p in PROJECT_ROOT.iterdir()
    if not p.name.startswith(".") and p.name not in WRITTEN_HERE and not p.name.endswith(".egg-info")
)
# commands whose arguments are Hydra overrides of a primary config (conf/<name>.yaml)
CHECKPOINT_COMMANDS = {"evaluate": "evaluate", "play": "play", "view": "view", "export": "export"}


def _code_blocks(text: str) -> list[str]:
    return re.findall(r"```[a-z]*\n(.*?)```", text, re.S)


def documented_commands() -> list[tuple[str, str, list[str]]]:
    """(doc, module, arguments) of every ``python -m humanoid_rl.<module> ...`` line in a code block;
    continued lines are joined, comments dropped, ``<placeholders>`` filled with a word."""
    out = []
    for doc in DOCS:
        for block in _code_blocks((PROJECT_ROOT / doc).read_text()):
            for line in block.replace("\\\n", " ").splitlines():
                line = re.sub(r"\s#.*$", "", line).strip()
                m = re.match(r"(?:torchrun .*?-m|python -m) (humanoid_rl(?:\.\w+)*)(.*)$", line)
                if m:
                    args = shlex.split(re.sub(r"<[^>]+>", "X", m[2]))
                    out.append((doc, m[1], args))
    return out


def documented_paths() -> list[tuple[str, str]]:
    """(doc, path) of every path under one of the repository's top-level entries that the doc names,
    in inline code or a code block; paths a command writes (``--out X``, ``out=X``, ``-> X``) excepted."""
    pattern = r"(?<![\w/.-])((?:" + "|".join(map(re.escape, TOP_LEVEL)) + r")(?:/[\w.-]+)*/?)"
    out = set()
    for doc in DOCS:
        text = (PROJECT_ROOT / doc).read_text()
        written = set(re.findall(r"(?:--out |out=|output=|-> )(\S+)", text))
        spans = set(re.findall(r"`([^`\s]+)`", text))
        for block in _code_blocks(text):
            spans |= set(re.findall(pattern, block))
        for span in spans:
            if re.fullmatch(r"[\w./-]+", span) and span.split("/")[0] in TOP_LEVEL and span not in written:
                out.add((doc, span))
    return sorted(out)


def test_the_docs_name_commands_and_paths():
    """The extraction itself finds what the docs hold (so the tests below cannot pass on nothing)."""
    modules = {m for _, m, _ in documented_commands()}
    assert {"humanoid_rl.train", "humanoid_rl.evaluate", "humanoid_rl.clips", "humanoid_rl.view"} <= modules
    assert ("README.md", "pretrained/ppo_walk.pt") in documented_paths()


@pytest.mark.parametrize(("doc", "path"), documented_paths())
def test_a_documented_path_exists(doc, path):
    assert (PROJECT_ROOT / path).exists(), f"{doc} names {path}, which is not in the repository"


def _first_job(args: list[str]) -> list[str]:
    """A sweep's overrides (``--multirun a=1,2``) as its first job's (``a=1``); others as they are."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    if not {"--multirun", "-m"} & set(args):
        return args
    args = [a for a in args if a not in ("--multirun", "-m")]
    out = []
    for text, override in zip(args, OverridesParser.create().parse_overrides(args)):
        if override.is_sweep_override():
            text = f"{override.get_key_element()}={next(override.sweep_string_iterator())}"
        out.append(text)
    return out


class _Parsed(Exception):
    """Raised with the namespace once a command's argument parser has accepted its arguments."""


def _argparse_only(module: str, args: list[str], monkeypatch) -> argparse.Namespace:
    """Run ``module.main`` until its argument parser has parsed ``args``, and stop there."""
    parse = argparse.ArgumentParser.parse_args

    def parse_and_stop(self, a=None, namespace=None):
        raise _Parsed(parse(self, a, namespace))

    monkeypatch.setattr(argparse.ArgumentParser, "parse_args", parse_and_stop)
    monkeypatch.setattr(sys, "argv", [module, *args])
    with pytest.raises(_Parsed) as parsed:
        importlib.import_module(module).main()
    return parsed.value.args[0]


@pytest.mark.parametrize(("doc", "module", "args"), documented_commands())
def test_a_documented_command_parses(doc, module, args, monkeypatch):
    name = module.removeprefix("humanoid_rl.")
    try:
        if name == "train":
            compose_config(_first_job(args), return_hydra_config=True)
        elif name in CHECKPOINT_COMMANDS:
            compose_command_line(args, config_name=CHECKPOINT_COMMANDS[name])
        else:
            _argparse_only(module, args, monkeypatch)
    except (Exception, SystemExit) as e:  # noqa: BLE001 - any failure is the doc's error, said with its line
        pytest.fail(f"{doc}: `python -m {module} {' '.join(args)}` does not parse: {type(e).__name__}: {e}")
