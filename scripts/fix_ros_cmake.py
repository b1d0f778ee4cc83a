"""Rewrite the wheel build machine's paths in the ROS 2 pip wheels' CMake export files.

Some installed ``share/*/cmake/*.cmake`` files hard-code ``/opt/python/cp311-cp311/...`` (the
manylinux build image), which makes CMake refuse to configure any interface package. This
rewrites those prefixes to this interpreter's include directory and this venv's site-packages.
Idempotent: a second run finds nothing to change.
"""

import sys
import sysconfig
from pathlib import Path

BUILD_INCLUDE = "/opt/python/cp311-cp311/include/python3.11"
BUILD_SITE = "/opt/python/cp311-cp311/lib/python3.11/site-packages"


def main() -> int:
    prefix = Path(sys.prefix)
    include = sysconfig.get_paths()["include"]
    site = sysconfig.get_paths()["purelib"]
    changed = 0
    for path in (prefix / "share").glob("*/cmake/*.cmake"):
        text = path.read_text()
        if BUILD_INCLUDE in text or BUILD_SITE in text:
            path.write_text(text.replace(BUILD_INCLUDE, include).replace(BUILD_SITE, site))
            changed += 1
    print(f"[setup] ROS cmake fix-up: {changed} file(s) rewritten under {prefix / 'share'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
