#!/usr/bin/env bash
# Builds benches/pinocchio/bench.cpp against the `pin` wheel's C++ headers and libraries and times Pinocchio on the
# committed robots, writing the table to benches/pinocchio/results.txt.
#
#   benches/pinocchio/run.sh        # uses (or makes, through scripts/pinocchio-reference.sh's pins) the venv
#
# Two builds of the same source, both g++ -O3 -DNDEBUG without -march=native (Rust's default target features):
#   lib     the algorithms as the wheel compiled them: PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION makes the headers
#           declare them extern and libpinocchio_default.so provides them (how a user of the wheel calls them);
#   header  the algorithms instantiated from the headers in bench.cpp itself, with our flags (how Pinocchio's own
#           benchmarks are built).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
HERE="$ROOT/benches/pinocchio"
VENV="${PINOCCHIO_VENV:-/work/venv-robots}"
BUILD="${PINOCCHIO_BUILD:-${CARGO_TARGET_DIR:-$ROOT/target}/pinocchio-bench}"
CXX="${CXX:-g++}"

if [[ ! -x "$VENV/bin/python" ]]; then
    python3 -m venv "$VENV"
fi
# The same pins as scripts/pinocchio-reference.sh. The `pin` wheel runs without C++ headers of its dependencies:
# cmeel-eigen brings Eigen's, cmeel-urdfdom-headers the urdf_model ones its URDF parser's header includes.
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check \
    pin==4.1.0 example-robot-data==6.0.0 cmeel-eigen==3.4.1 cmeel-urdfdom-headers==3.0.0 numpy==2.4.6

SITE="$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
PREFIX="$SITE/cmeel.prefix"
[[ -d "$PREFIX/include/pinocchio" && -d "$PREFIX/include/eigen3" ]] || {
    echo "no Pinocchio or Eigen headers under $PREFIX/include" >&2
    exit 1
}

# The compile definitions of the wheel's CMake targets pinocchio::pinocchio_headers and pinocchio_parsers
# (lib/cmake/pinocchio/pinocchioTargets.cmake).
DEFINES=(-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS
    -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3
    -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0)
FLAGS=(-std=c++17 -O3 -DNDEBUG -w -I"$PREFIX/include" -I"$PREFIX/include/eigen3" -I"$PREFIX/include/urdfdom"
    -I"$PREFIX/include/urdfdom_headers")
LIBS=(-L"$PREFIX/lib" -Wl,-rpath,"$PREFIX/lib" -lpinocchio_parsers -lpinocchio_default -lurdfdom_model
    -lboost_filesystem -lboost_serialization)

mkdir -p "$BUILD"
# A build is redone only when bench.cpp or this script is newer than it: the header-only build takes minutes.
if [[ ! "$BUILD/bench-lib" -nt "$HERE/bench.cpp" || ! "$BUILD/bench-lib" -nt "$HERE/run.sh" ]]; then
    echo "building $BUILD/bench-lib ($("$CXX" --version | head -1))" >&2
    "$CXX" "${FLAGS[@]}" "${DEFINES[@]}" -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION "$HERE/bench.cpp" \
        -o "$BUILD/bench-lib" "${LIBS[@]}"
fi
if [[ ! "$BUILD/bench-header" -nt "$HERE/bench.cpp" || ! "$BUILD/bench-header" -nt "$HERE/run.sh" ]]; then
    echo "building $BUILD/bench-header" >&2
    "$CXX" "${FLAGS[@]}" "${DEFINES[@]}" "$HERE/bench.cpp" -o "$BUILD/bench-header" "${LIBS[@]}"
fi

ROBOTS=(panda="$ROOT/robots/panda/panda.urdf" ur5="$ROOT/robots/ur5/ur5.urdf" kinova="$ROOT/robots/kinova/kinova.urdf")
{
    VERSION="$("$VENV/bin/python" -c 'import pinocchio; print(pinocchio.__version__)')"
    CPU="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
    echo "# Pinocchio $VERSION C++ timings, ns per call (median and fastest of 31 repeats over 64 seeded states)"
    echo "# $(date -u +%Y-%m-%dT%H:%MZ), load average $(cut -d" " -f1-3 /proc/loadavg), $(nproc) cores: $CPU," \
        "$("$CXX" --version | head -1), -O3 -DNDEBUG"
    echo "# build lib: the wheel's compiled algorithms (libpinocchio_default.so)"
    "$BUILD/bench-lib" "${ROBOTS[@]}" --chain 10
    echo "# build header: the algorithms instantiated from the headers with our flags"
    "$BUILD/bench-header" "${ROBOTS[@]}" --chain 10
} | tee "$HERE/results.txt"
