#!/usr/bin/env bash
# Installs what the viewer's browser tests need: Debian's `chromium` (headless, software WebGL).
# Run as root or with sudo; a machine without it fails here with the package named.
set -euo pipefail
if command -v chromium > /dev/null; then
    exit 0
fi
echo "installing chromium from Debian's packages (the 3D viewer's browser tests need it)"
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
if ! { $SUDO apt-get update -qq && $SUDO apt-get install -y -qq chromium; }; then
    echo "error: could not install Debian's package \`chromium\` with apt-get" >&2
    exit 1
fi
command -v chromium > /dev/null || { echo "error: \`chromium\` is not on PATH after apt-get install chromium" >&2; exit 1; }
