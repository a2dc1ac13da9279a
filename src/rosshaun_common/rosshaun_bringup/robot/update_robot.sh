#!/usr/bin/env bash
# Update the robot's software (the thesis's update.sh): pull, rebuild, restart the base.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../../.." && pwd)"
git -C "$ROOT" pull --ff-only
"$ROOT/rosshaun" setup
if systemctl is-enabled --quiet rosshaun-robot.service 2>/dev/null; then
  sudo systemctl restart rosshaun-robot.service
fi
