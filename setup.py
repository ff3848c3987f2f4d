"""Builds the extension gyrodrift._gyrodrift with the project's CMake (for
`pip install .`; pyproject.toml has the metadata). Only libgyro and the
module are built, for the interpreter running this script, in Release.

Environment: CMAKE (the cmake program, default: the one on PATH),
CMAKE_BUILD_PARALLEL_LEVEL (jobs, default 2), CMAKE_ARGS (more -D options).
"""
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def project_version():
    text = (ROOT / "CMakeLists.txt").read_text()
    return re.search(r"project\(gyro-drift\s+VERSION\s+([0-9.]+)", text).group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        cmake = os.environ.get("CMAKE") or shutil.which("cmake")
        if not cmake:
            raise RuntimeError("gyrodrift needs CMake >= 3.25 to build (apt-get install cmake)")
        build = Path(self.build_temp).resolve() / "cmake"
        args = [cmake, "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                "-DGYRO_PYTHON=ON", "-DGYRO_BUILD_APPS=OFF", "-DGYRO_BUILD_TESTS=OFF",
                "-DGYRO_BUILD_FIRMWARE=OFF", "-DGYRO_BUILD_BENCH=OFF", "-DGYRO_INSTALL=OFF",
                f"-DGYRO_PYTHON3={sys.executable}"]
        if shutil.which("ninja"):
            args += ["-G", "Ninja"]
        try:  # pybind11's CMake files from the pybind11 package (PyPI's or Debian's), when importable
            import pybind11
            args.append(f"-Dpybind11_DIR={pybind11.get_cmake_dir()}")
        except ImportError:
            pass
        args += shlex.split(os.environ.get("CMAKE_ARGS", ""))
        subprocess.check_call(args)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        subprocess.check_call([cmake, "--build", str(build), "--target", "_gyrodrift", "-j", jobs])
        built = sorted((build / "python" / "gyrodrift").glob("_gyrodrift*.so"))
        if not built:
            raise RuntimeError(f"the build made no _gyrodrift module in {build / 'python' / 'gyrodrift'}")
        out = Path(self.get_ext_fullpath(ext.name))
        out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], out)


setup(
    version=project_version(),
    packages=["gyrodrift"],
    package_dir={"gyrodrift": "python/gyrodrift"},
    package_data={"gyrodrift": ["*.pyi", "py.typed"]},
    ext_modules=[Extension("gyrodrift._gyrodrift", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
