#!/usr/bin/env bash
# check_loaded_libraries.sh ADVROAD
# `advroad --help` and `advroad kernel --help` must not load SUMO, Ipopt or OpenCV
# (the dynamic loader's own report, LD_DEBUG=libs); `advroad run --help` must, so the
# check is known to see them.
set -u
advroad=$1
heavy='libsumocpp|libtracicpp|libipopt|libopencv'
loaded() { LD_DEBUG=libs "$advroad" "$@" 2>&1 >/dev/null | grep -Eo 'calling init: [^ ]+' | grep -Eo '[^/]+$' | sort -u; }
status=0
for args in "--help" "kernel --help"; do
  # shellcheck disable=SC2086
  libs=$(loaded $args)
  if [[ -z $libs ]]; then
    echo "advroad $args: LD_DEBUG=libs reported no library"
    status=1
  elif grep -Eq "$heavy" <<<"$libs"; then
    echo "advroad $args loads: $(grep -E "$heavy" <<<"$libs" | tr '\n' ' ')"
    status=1
  else
    echo "ok: advroad $args loads $(wc -l <<<"$libs") libraries: $(tr '\n' ' ' <<<"$libs")"
  fi
done
if ! loaded run --help | grep -q libsumocpp; then
  echo "advroad run --help does not load libsumocpp: the check does not see the loads"
  status=1
fi
exit $status
