#!/usr/bin/env bash
# Installs libsrt (static and shared), srt.h and srt.pc under PREFIX (default /usr/local):
#   bash crates/srt-capi/install.sh [PREFIX] [--features single]
# Afterwards: cc prog.c $(pkg-config --cflags --libs srt)   (PKG_CONFIG_PATH=PREFIX/lib/pkgconfig
# if PREFIX is not a standard place). It also installs the original SRT's headers
# (include/srt-compat) and srt-compat.pc: cc old.c $(pkg-config --cflags --libs srt-compat).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
prefix=${1:-/usr/local}
shift || true
cargo build --release -p srt-capi --manifest-path "$root/Cargo.toml" "$@"
target=${CARGO_TARGET_DIR:-$root/target}/release
version=$(sed -n 's/^version = "\(.*\)"/\1/p' "$root/Cargo.toml" | head -n 1)
install -d "$prefix/lib/pkgconfig" "$prefix/include"
install -m 644 "$target/libsrt.a" "$prefix/lib/"
install -m 755 "$target/libsrt.so" "$prefix/lib/"
install -m 644 "$here/include/srt.h" "$prefix/include/"
sed -e "s|@PREFIX@|$prefix|" -e "s|@VERSION@|$version|" "$here/srt.pc.in" > "$prefix/lib/pkgconfig/srt.pc"
install -d "$prefix/include/srt-compat/SDL"
install -m 644 "$here"/include/compat/*.h "$prefix/include/srt-compat/"
install -m 644 "$here/include/compat/SDL/SDL.h" "$prefix/include/srt-compat/SDL/"
sed -e "s|@PREFIX@|$prefix|" -e "s|@VERSION@|$version|" "$here/srt-compat.pc.in" > "$prefix/lib/pkgconfig/srt-compat.pc"
case " $* " in
  *single*) sed -i 's|^Cflags: .*|& -DSRT_SINGLE|' "$prefix/lib/pkgconfig/srt.pc" ;;
esac
echo "installed libsrt, srt.h, srt.pc, the compatibility headers and srt-compat.pc under $prefix"
