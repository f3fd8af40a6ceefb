#!/usr/bin/env bash
# Installs libsrt (static and shared), srt.h and srt.pc under PREFIX (default /usr/local):
#   bash crates/srt-capi/install.sh [PREFIX] [--features single]
# Afterwards: cc prog.c $(pkg-config --cflags --libs srt)   (PKG_CONFIG_PATH=PREFIX/lib/pkgconfig
# if PREFIX is not a standard place), or statically:
#   cc -static prog.c $(pkg-config --static --cflags --libs srt)
# The shared library is installed as libsrt.so.VERSION with its SONAME and libsrt.so as links.
# Outside /usr and /usr/local, srt.pc adds -Wl,-rpath so programs find it without
# LD_LIBRARY_PATH; in those two, run ldconfig (done here when run as root).
# SRT_LIB_DIR=DIR installs the libraries already built in DIR instead of building them.
# It also installs the original SRT's headers (include/srt-compat) and srt-compat.pc:
#   cc old.c $(pkg-config --cflags --libs srt-compat)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
prefix=${1:-/usr/local}
shift || true
mkdir -p "$prefix" && prefix=$(cd "$prefix" && pwd)
if [ -n "${SRT_LIB_DIR:-}" ]; then
  target=$SRT_LIB_DIR
else
  cargo build --release -p srt-capi --manifest-path "$root/Cargo.toml" "$@"
  target=${CARGO_TARGET_DIR:-$root/target}/release
fi
version=$(sed -n 's/^version = "\(.*\)"/\1/p' "$root/Cargo.toml" | head -n 1)
install -d "$prefix/lib/pkgconfig" "$prefix/include"
install -m 644 "$target/libsrt.a" "$prefix/lib/"
# The SONAME build.rs gives the library: libsrt.so.MAJOR, or libsrt.so.0.MINOR before 1.0.
case "$version" in
  0.*) soname=libsrt.so.0.$(echo "$version" | cut -d. -f2) ;;
  *) soname=libsrt.so.$(echo "$version" | cut -d. -f1) ;;
esac
install -m 755 "$target/libsrt.so" "$prefix/lib/libsrt.so.$version"
if [ "$soname" != "libsrt.so.$version" ]; then ln -sf "libsrt.so.$version" "$prefix/lib/$soname"; fi
ln -sf "$soname" "$prefix/lib/libsrt.so"
install -m 644 "$here/include/srt.h" "$prefix/include/"
case "$prefix" in
  /usr | /usr/ | /usr/local | /usr/local/) rpath= ;;
  *) rpath='-Wl,-rpath,${libdir} ' ;;
esac
sed -e "s|@PREFIX@|$prefix|" -e "s|@VERSION@|$version|" -e "s|@RPATH@|$rpath|" \
  "$here/srt.pc.in" > "$prefix/lib/pkgconfig/srt.pc"
install -d "$prefix/include/srt-compat/SDL"
install -m 644 "$here"/include/compat/*.h "$prefix/include/srt-compat/"
install -m 644 "$here/include/compat/SDL/SDL.h" "$prefix/include/srt-compat/SDL/"
sed -e "s|@PREFIX@|$prefix|" -e "s|@VERSION@|$version|" "$here/srt-compat.pc.in" > "$prefix/lib/pkgconfig/srt-compat.pc"
case " $* " in
  *single*) sed -i 's|^Cflags: .*|& -DSRT_SINGLE|' "$prefix/lib/pkgconfig/srt.pc" ;;
esac
if [ -z "$rpath" ]; then
  if [ "$(id -u)" = 0 ] && command -v ldconfig >/dev/null; then ldconfig; else
    echo "run ldconfig (as root) so that programs find $prefix/lib/libsrt.so"; fi
fi
echo "installed libsrt, srt.h, srt.pc, the compatibility headers and srt-compat.pc under $prefix"
