# Shared by tests/run and tools/main (sourced).

# fmi-sys runs bindgen, which needs libclang and clang's own headers
# (stddef.h): Debian's libclang-dev brings both. A runtime-only libclang1
# is not enough, so look for the development package itself.
has_libclang_dev() {
  if command -v dpkg-query >/dev/null 2>&1; then
    dpkg-query -W -f='${Status}' libclang-dev 2>/dev/null | grep -q "ok installed"
  else
    ls /usr/lib/llvm-*/lib/libclang.so >/dev/null 2>&1
  fi
}

# The shared libpython of interpreter $1, if installed (a pythonfmu FMU needs
# it in the host process: `uaav run` loads it). Prints the path, or nothing.
libpython_of() {
  "$1" - <<'PY'
import os, sysconfig
v = sysconfig.get_config_var
for d in (v("LIBDIR"), "/usr/lib/" + (v("MULTIARCH") or "")):
    for n in (v("INSTSONAME"), v("LDLIBRARY")):
        if d and n and ".so" in n and os.path.isfile(os.path.join(d, n)):
            print(os.path.join(d, n))
            raise SystemExit
PY
}

# fmu-build links the shipped FMU binaries against an old glibc with
# cargo-zigbuild, which needs zig: both are wheels pinned in
# tests/requirements.txt (`cargo-zigbuild`, `ziglang`), installed into
# ./.venv (fmu-build runs .venv/bin/cargo-zigbuild and points it at
# .venv/bin/python for zig). Installs what is missing or at another
# version; run from the repository root.
ensure_zigbuild() {
  [ -x .venv/bin/python ] || python3 -m venv .venv
  local pin have
  for pin in $(grep -iE '^(cargo-zigbuild|ziglang)==' tests/requirements.txt); do
    have=$(.venv/bin/python -c 'import importlib.metadata as m, sys; n = sys.argv[1]; print(n + "==" + m.version(n))' "${pin%%==*}" 2>/dev/null || true)
    if [ "$have" != "$pin" ]; then
      echo "== installing $pin into .venv"
      .venv/bin/python -m pip install -q --disable-pip-version-check "$pin"
    fi
  done
}
