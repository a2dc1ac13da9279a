#!/usr/bin/env bash
# One-time setup of the robot's Raspberry Pi (Debian 12 / Raspberry Pi OS bookworm), replacing the
# thesis's setup.sh: workspace, serial device names, PS3 pad over Bluetooth, start at boot.
#   sudo src/rosshaun_common/rosshaun_bringup/robot/setup_robot.sh --mega /dev/ttyACM0 --nano /dev/ttyUSB0
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../../../.." && pwd)"
USER_NAME="${SUDO_USER:-$(id -un)}"
[ "$(id -u)" -eq 0 ] || { echo "run as root (sudo)" >&2; exit 1; }

echo "== workspace"
sudo -u "$USER_NAME" "$ROOT/rosshaun" setup

echo "== serial devices: /dev/rosshaun_mega, /dev/rosshaun_nano"
(set +u; source "$ROOT/devel/setup.bash"; /usr/bin/python3 "$HERE/install_udev_rules" "$@")
usermod -a -G dialout,input "$USER_NAME"

echo "== PS3 pad: the kernel's hid-sony driver + BlueZ's sixaxis plugin replace ps3joy's daemon"
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends bluez
systemctl enable --now bluetooth
echo "   pair once: plug the pad in by USB, answer 'yes' in 'bluetoothctl' when asked to authorize,"
echo "   unplug, press PS. It then appears as /dev/input/js0 (joystick_dev)."

echo "== roslaunch env-loader for starting nodes here from a PC: /opt/rosshaun/env.sh"
install -d /opt/rosshaun
sed -e "s|@ROOT@|$ROOT|g" "$HERE/env.sh" > /opt/rosshaun/env.sh
chmod 755 /opt/rosshaun/env.sh

echo "== start the robot base at boot (rosshaun-robot.service)"
sed -e "s|@ROOT@|$ROOT|g" -e "s|@USER@|$USER_NAME|g" "$HERE/rosshaun-robot.service" \
  > /etc/systemd/system/rosshaun-robot.service
systemctl daemon-reload
systemctl enable rosshaun-robot.service
echo "done. Reboot, or: systemctl start rosshaun-robot"
