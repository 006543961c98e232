"""The build compiles the engine's numba kernels into the package's __pycache__
(:mod:`cobot_drake.pomdp.compiled`), so the first solve or run of an installed package waits no
compilation on the machine that built it. numba keys its cache on the source's content, the
machine and its own version, so elsewhere the first use compiles them as before. A failure here
only warns; COBOT_DRAKE_NO_PRECOMPILE=1 skips it."""

import os
import subprocess
import sys

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildWithCompiledKernels(build_py):
    def run(self):
        super().run()
        if os.environ.get("COBOT_DRAKE_NO_PRECOMPILE") or self.editable_mode:
            return  # an editable install compiles in its checkout on first use
        env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}  # the package's own __pycache__
        # the package just built, then what this build sees (pip's isolated build environment included)
        env["PYTHONPATH"] = os.pathsep.join([os.path.abspath(self.build_lib)] + [p for p in sys.path if p])
        print("compiling the engine's kernels into the package (a minute or so) ...", flush=True)
        try:
            subprocess.run([sys.executable, "-m", "cobot_drake.pomdp.compiled"], env=env, check=True, timeout=1800,
                           cwd=self.build_lib)
        except (OSError, subprocess.SubprocessError) as exc:
            print(f"warning: the kernels were not compiled while building ({exc}); the first use compiles them",
                  file=sys.stderr)


setup(cmdclass={"build_py": BuildWithCompiledKernels})
