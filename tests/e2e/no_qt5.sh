#!/bin/sh
# Qt 5 and Qt 6 cannot share a process, and Debian 12's VTK Qt module is built for Qt 5
# (DESIGN.md section 4): no executable of the build may load libQt5. Usage: no_qt5.sh BIN_DIR
# (at least lithoscan and lithoscan-cli must be there, so that the check cannot pass on nothing).
bin="$1"
status=0
for required in lithoscan lithoscan-cli lithoscan-gantry-sim; do
  [ -x "$bin/$required" ] || { echo "missing executable: $bin/$required"; status=1; }
done
for exe in "$bin"/*; do
  [ -x "$exe" ] && [ -f "$exe" ] || continue
  if ldd "$exe" 2>/dev/null | grep -q 'libQt5'; then
    echo "$exe loads Qt 5:"; ldd "$exe" | grep libQt5; status=1
  fi
done
[ $status -eq 0 ] && echo "no executable in $bin loads Qt 5"
exit $status
