# Sourced by the gallery scripts, from the repository root: installs the Debian packages
# they draw with, only those missing (ImageMagick always; gnuplot when the script passes
# "gnuplot"), and builds the felt command.
need=()
command -v montage >/dev/null || need+=(imagemagick)
if [ "${1:-}" = gnuplot ]; then command -v gnuplot >/dev/null || need+=(gnuplot-nox); fi
if [ ${#need[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${need[@]}"
fi
cmake --preset release >/dev/null
cmake --build --preset release --target felt_cli
