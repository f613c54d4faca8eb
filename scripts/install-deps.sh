#!/usr/bin/env bash
# Installs libptv's build and test dependencies from Debian 12 packages (run as root).
# OpenCV comes as component packages: the libopencv-dev meta-package drags in VTK and Qt.
# The Python module (python/) is built for Debian's python3 with pybind11-dev; its tests use
# python3-pytest and python3-h5py (and python3-meshio, python3-mdanalysis: the export readers); `pip install .` (pyproject.toml) needs python3-venv,
# python3-pip, python3-setuptools and python3-wheel for the offline install its test does.
# The API reference (`--target docs`) needs doxygen, not
# installed here because the default build does not make it.
#   --fuzz    also clang and libFuzzer, for scripts/fuzz.sh
#   --lammps  also LAMMPS and Open MPI, for bench/dem_vs_lammps (lmp; mpirun for 2 ranks) and
#             the DemVsLammps validation; the build and the default tests do not need them
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  libeigen3-dev libhdf5-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  gnuplot-nox fonts-dejavu-core
  python3-dev pybind11-dev python3-numpy python3-pandas python3-pytest python3-h5py
  python3-venv python3-pip python3-setuptools python3-wheel
  snakemake                 # campaigns (workflow/Snakefile, tests/workflow)
  slurm-wlm munge           # tests/workflow: the Slurm profile through a one-node Slurm on localhost
  libjpeg62-turbo-dev
  python3-tqdm              # the Python module's progress bars (optional: logging without it)
  chromium                  # tests/python/test_report.py: the HTML report in a headless browser
  python3-meshio python3-mdanalysis   # tests/python/test_export_readers.py: the .vtu and xyz exports read by their readers
  libexpat1-dev             # .cihx headers through a real XML parser (libptv/io)
  universal-ctags           # scripts/long-functions.sh: functions over 80 lines
)
for flag in "$@"; do
  case "$flag" in
    --fuzz) packages+=(clang-14 libclang-rt-14-dev) ;;
    --lammps) packages+=(lammps openmpi-bin) ;;
    *) echo "install-deps: unknown option '$flag' (--fuzz, --lammps)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all packages present" >&2
fi
