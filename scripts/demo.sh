#!/usr/bin/env bash
# Quick start: set up, build, generate an example photo and measure it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
mkdir -p example
./build/camruler synth --out example --count 1 --seed 7 --size 2000x1500
./build/camruler measure example/scene_0000.jpg --annotate example/scene_0000.annotated.jpg --json example/scene_0000.json
echo "Annotated image: example/scene_0000.annotated.jpg  JSON: example/scene_0000.json  truth: example/scene_0000.truth.json"
