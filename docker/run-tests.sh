#!/usr/bin/env bash
# Build the image and run the whole test suite in it (./rosshaun test), results in ./results.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
docker build -f docker/Dockerfile -t rosshaun:latest .
docker run --rm -v "$PWD/results:/rosshaun/results" rosshaun:latest ./rosshaun test "$@"
