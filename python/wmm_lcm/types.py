"""The `wmm` LCM message package, generated from lcm/*.lcm at import time with Debian's
/usr/bin/lcm-gen (the PyPI lcm wheel brings its own lcm-gen, which must not be used). The
generated code is cached under $XDG_CACHE_HOME/wifi_map_merge/lcm_py/<hash of the .lcm files>,
so an edited .lcm file is generated again and stale code is never imported."""

import hashlib
import importlib
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

LCM_GEN = "/usr/bin/lcm-gen"


def types_dir():
    """$WMM_LCM_TYPES_DIR; else lcm/ of the source tree (python/wmm_lcm/types.py), else
    share/wifi_map_merge/lcm of the install prefix (PREFIX/lib/python3/dist-packages/wmm_lcm)."""
    env = os.environ.get("WMM_LCM_TYPES_DIR")
    here = pathlib.Path(__file__).resolve()
    if env:
        candidates = [pathlib.Path(env)]
    else:
        candidates = [here.parents[2] / "lcm"]
        if len(here.parents) > 4:
            candidates.append(here.parents[4] / "share" / "wifi_map_merge" / "lcm")
    for path in candidates:
        if sorted(path.glob("*.lcm")):
            return path
    raise ImportError("wmm_lcm: no .lcm files in %s (set WMM_LCM_TYPES_DIR)"
                      % " or ".join(str(c) for c in candidates))


def _generate():
    sources = sorted(types_dir().glob("*.lcm"))
    digest = hashlib.sha256()
    for source in sources:
        digest.update(source.name.encode() + b"\0" + source.read_bytes())
    cache_root = pathlib.Path(os.environ.get("XDG_CACHE_HOME", pathlib.Path.home() / ".cache"))
    target = cache_root / "wifi_map_merge" / "lcm_py" / digest.hexdigest()[:20]
    if not (target / "wmm" / "__init__.py").exists():
        if not os.access(LCM_GEN, os.X_OK):
            raise ImportError("wmm_lcm: %s is missing (apt-get install liblcm-bin)" % LCM_GEN)
        target.parent.mkdir(parents=True, exist_ok=True)
        scratch = tempfile.mkdtemp(dir=target.parent)
        subprocess.run([LCM_GEN, "--python", "--ppath", scratch] + [str(s) for s in sources],
                       check=True, capture_output=True)
        try:
            os.rename(scratch, target)  # atomic: concurrent imports see all or nothing
        except OSError:
            shutil.rmtree(scratch, ignore_errors=True)  # another process was first
    if str(target) not in sys.path:
        sys.path.insert(0, str(target))
    return importlib.import_module("wmm")


wmm = _generate()
