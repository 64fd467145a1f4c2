"""The entry points' imports of the stack with the garbage collector paused (``humanoid_rl.startup``),
checked in a fresh interpreter that has imported nothing heavy (a freeze in a test worker would
keep whatever that worker holds)."""

from __future__ import annotations

import json
import subprocess
import sys

from humanoid_rl import PROJECT_ROOT

CHECK = r"""
import gc, json, sys
sys.path.insert(0, sys.argv[1])
from humanoid_rl.startup import heavy_imports

seen = {"enabled_before": gc.isenabled(), "frozen_before": gc.get_freeze_count()}
with heavy_imports():
    seen["enabled_inside"] = gc.isenabled()
    import fresh_module  # new: what it made is frozen
seen["enabled_after"], seen["frozen_after"] = gc.isenabled(), gc.get_freeze_count()
with heavy_imports():
    import fresh_module  # loaded already: nothing new to freeze
seen["frozen_again"] = gc.get_freeze_count()
try:
    with heavy_imports():
        import no_such_module_here
except ImportError:
    seen["enabled_after_a_failed_import"] = gc.isenabled()
gc.disable()  # a caller that had turned the collector off: it stays off, new modules or not
with heavy_imports():
    import second_module
seen["off_stays_off"] = not gc.isenabled()
print(json.dumps(seen))
"""


def test_heavy_imports_pause_the_collector_and_freeze_only_what_new_modules_made(tmp_path):
    (tmp_path / "fresh_module.py").write_text("OBJECTS = [[i] for i in range(10_000)]\n")
    (tmp_path / "second_module.py").write_text("VALUE = 1\n")
    out = subprocess.run(
        [sys.executable, "-c", CHECK, str(tmp_path)], capture_output=True, text=True, check=True, cwd=PROJECT_ROOT
    )
    seen = json.loads(out.stdout.strip().splitlines()[-1])
    assert seen["enabled_before"] and not seen["enabled_inside"] and seen["enabled_after"]
    assert seen["frozen_after"] >= seen["frozen_before"] + 10_000  # the module's lists, left out of collections
    assert seen["frozen_again"] == seen["frozen_after"]
    assert seen["enabled_after_a_failed_import"] and seen["off_stays_off"]
