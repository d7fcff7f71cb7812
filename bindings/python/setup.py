"""Builds meshwave's Python module with CMake (the repository's top-level
project, -DMESHWAVE_BUILD_PYTHON=ON) and packages it with meshwave/__init__.py.

Offline, with what Debian ships:
    python3 -m venv --system-site-packages venv
    venv/bin/pip install --no-build-isolation ./bindings/python
"""
import os
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        out_dir = Path(self.get_ext_fullpath(ext.name)).resolve().parent
        build_dir = Path(self.build_temp).resolve() / "cmake"
        build_dir.mkdir(parents=True, exist_ok=True)
        jobs = str(os.cpu_count() or 2)
        subprocess.check_call([
            "cmake", "-S", str(ROOT), "-B", str(build_dir), "-G", "Ninja",
            "-DCMAKE_BUILD_TYPE=Release", "-DMESHWAVE_BUILD_PYTHON=ON",
            "-DMESHWAVE_BUILD_TESTS=OFF", "-DMESHWAVE_BUILD_BENCH=OFF", "-DMESHWAVE_BUILD_CLI=OFF",
            f"-DPython3_EXECUTABLE={sys.executable}",
            f"-DMESHWAVE_PYTHON_OUTPUT_DIR={out_dir}",
        ])
        subprocess.check_call(["cmake", "--build", str(build_dir), "--target", "_meshwave", "-j", jobs])


setup(
    name="meshwave",
    version="0.1.0",
    description="Compression of mesh animations: spatio-temporal wavelets, progressive streams",
    packages=["meshwave"],
    package_data={"meshwave": ["py.typed", "__init__.pyi"]},
    ext_modules=[Extension("meshwave._meshwave", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
    install_requires=["numpy"],
    zip_safe=False,
)
