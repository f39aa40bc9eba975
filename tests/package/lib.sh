# Shared by the package tests (sourced after SRC and BUILD are set): a fresh install prefix and
# running an installed binary with the source and build trees hidden.
fail() { echo "FAIL: $*"; exit 1; }
if [[ $(id -u) -ne 0 ]] || ! unshare -m true 2> /dev/null; then
  echo "SKIP: needs root for a private mount namespace (unshare -m)"; exit 77
fi
WORK=$(mktemp -d /var/tmp/hdrive-package.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
PREFIX=$WORK/prefix
cmake --install "$BUILD" --prefix "$PREFIX" > "$WORK/install.log" || { cat "$WORK/install.log"; fail "cmake --install"; }

# hidden COMMAND...: runs COMMAND in a private mount namespace with an empty read-only tmpfs over
# the source tree and the build tree, so anything it reads from them fails.
hidden() {
  unshare -m --propagation private bash -c '
    src=$1 build=$2; shift 2
    mount -t tmpfs -o ro,size=1m none "$src"
    [[ -d $build/bin ]] && mount -t tmpfs -o ro,size=1m none "$build"
    [[ -z $(ls -A "$src") ]] || { echo "source tree still visible"; exit 3; }
    cd /
    exec "$@"' hidden "$SRC" "$BUILD" "$@"
}
