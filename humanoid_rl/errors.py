"""The project's error for input it cannot use, and how the commands report it.

Every loader of a file from elsewhere (clips, BVH and DeepMimic motions, robot yamls and their
URDF/MJCF, checkpoints, an exported ``policy.json``) raises an :class:`InputError` (or one of its
subclasses: ``ClipError``, ``RobotError``, ``CheckpointError``, ``ConfigError``, ``PolicyFileError``) whose message
names the file, the field or value and what was expected. At the command line such an error is
that one line and exit status 2 (:func:`reported`); ``HUMANOID_RL_TRACEBACK=1`` shows its
traceback too. Any other exception is a bug and keeps its traceback.
"""

from __future__ import annotations

import functools
import os
import sys

__all__ = ["ConfigError", "InputError", "RobotError", "reported"]

EXIT_STATUS = 2


class InputError(ValueError):
    """A file or value from outside that cannot be used; the message says which and what was expected."""


class ConfigError(InputError):
    """A config value (a Hydra override, a yaml of conf/) or a command's option that cannot be used."""


class RobotError(InputError):
    """A robot yaml or its URDF/MJCF that cannot be used."""


def reported(main=None, *, also: tuple[type[Exception], ...] = ()):
    """Wrap a command's ``main``: an :class:`InputError` becomes ``error: <message>`` on stderr and exit
    status 2, without a traceback unless ``HUMANOID_RL_TRACEBACK`` is set. ``also``: further error types
    to report so (the standalone deploy controller's ``PolicyFileError``, which cannot import this)."""

    def wrap(fn):
        @functools.wraps(fn)
        def wrapper(*args, **kwargs):
            try:
                return fn(*args, **kwargs)
            except (InputError, *also) as e:
                if os.environ.get("HUMANOID_RL_TRACEBACK"):
                    raise
                print(f"error: {e}", file=sys.stderr)
                raise SystemExit(EXIT_STATUS) from None

        return wrapper

    return wrap if main is None else wrap(main)
