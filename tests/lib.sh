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
