#!/bin/sh
# Builds the Pinocchio side of the same-minute comparison (see README.md in this folder).
# Installs Pinocchio 4.1.0 (C++ headers and libraries in its cmeel wheel) and Eigen 3.4.1 from
# PyPI into ./venv on first use. `sh build.sh` builds bench_base and bench_native (header-only),
# `sh build.sh lib` bench_lib (the wheel's precompiled instantiations).
set -e
cd "$(dirname "$0")"
[ -x venv/bin/pip ] || { python3 -m venv venv && venv/bin/pip install -q "pin==4.1.0" "cmeel-eigen==3.4.1"; }
P=$(venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/cmeel.prefix
INC="-I$P/include -I$P/include/eigen3"
COMMON="-std=c++17 -O3 -DNDEBUG -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_FUSION_INVOKE_MAX_ARITY=12"
[ "$1" = lib ] || g++ $COMMON -march=x86-64 $INC bench.cpp -o bench_base
[ "$1" = lib ] || g++ $COMMON -march=native $INC bench.cpp -o bench_native
if [ "$1" = lib ]; then
g++ $COMMON -march=x86-64 -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION -DUSE_LIB $INC bench.cpp -o bench_lib -L$P/lib -lpinocchio_default -Wl,-rpath,$P/lib
fi
