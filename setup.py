"""Ships the top-level conf/ inside the wheel as auglab/conf (Hydra needs the files)."""
import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildPyWithConf(build_py):
    def run(self):
        super().run()
        src = Path(__file__).parent / "conf"
        dst = Path(self.build_lib) / "auglab" / "conf"
        if src.is_dir():
            shutil.copytree(src, dst, dirs_exist_ok=True)


setup(cmdclass={"build_py": BuildPyWithConf})
