#!/usr/bin/env bash
# Checks the README's promise on a minimal Debian 12 root: scripts/test.sh, then
# scripts/demo.sh, run as root inside `chroot ROOT` on a clean copy of the repository.
#
#   scripts/check-fresh-root.sh [options] [ROOT]      (as root)
#
# Without ROOT, a new minimal root is made in a temporary folder (debootstrap --variant=minbase
# bookworm, installed with apt if missing; a few minutes) and removed afterwards. To re-use
# one across checks, prepare ROOT once with:
#   debootstrap --variant=minbase bookworm ROOT http://deb.debian.org/debian
#
# Options:
#   --worktree   copy the working tree (tracked + untracked, not ignored files) instead of a
#                `git clone --no-local` (which holds only committed files): a pre-commit check
#   --in-place   run inside ROOT itself instead of a throw-away copy of it (faster re-runs,
#                but ROOT keeps the installed packages and is no longer fresh)
#   --keep       keep the throw-away copy of ROOT afterwards (printed at the end)
#   --logs DIR   where to write test.log and demo.log (default /tmp/omnidwa-fresh-root.DATE)
#   --ros        scripts/test.sh --ros (the ROS packages, nodes and rostests) instead of
#                scripts/test.sh, and a third step: `roslaunch omnidwa_ros sim.launch` on the
#                default scenario (as fast as it runs), which must end at the goal without a
#                collision (log: ros.log)
# JOBS=N is passed on to the scripts. Exit status 0 iff both scripts succeed.
set -euo pipefail

usage() { sed -n '2,18s/^# \{0,1\}//p' "${BASH_SOURCE[0]}"; }
stage() { printf '\n==== %s ====\n' "$*"; }
die() { echo "check-fresh-root: $*" >&2; exit 2; }

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mode=clone in_place=0 keep=0 logs="" root="" ros=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --worktree) mode=worktree ;;
    --in-place) in_place=1 ;;
    --keep) keep=1 ;;
    --ros) ros=1 ;;
    --logs) [[ $# -ge 2 ]] || die "--logs needs a directory"; logs=$2; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) root=$1 ;;
  esac
  shift
done

[[ "$(id -u)" == 0 ]] || die "must run as root (chroot, mount)"
made_root=""
if [[ -z "${root}" ]]; then
  command -v debootstrap >/dev/null 2>&1 || {
    stage "apt-get install debootstrap"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends debootstrap ||
      { apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends debootstrap; } ||
      die "cannot install debootstrap"; }
  mirror=$(sed -n 's/^URIs: *\(http[^ ]*debian\)$/\1/p' /etc/apt/sources.list.d/debian.sources 2>/dev/null | head -n 1)
  mirror=${mirror:-http://deb.debian.org/debian}
  made_root=$(mktemp -d /tmp/omnidwa-bookworm.XXXXXX)
  root=${made_root}
  stage "debootstrap --variant=minbase bookworm ${root} ${mirror}"
  debootstrap --variant=minbase bookworm "${root}" "${mirror}" >"${root}.debootstrap.log" 2>&1 ||
    { tail -n 20 "${root}.debootstrap.log"; rm -rf --one-file-system "${root}"; die "debootstrap failed"; }
  in_place=1  # the new root is itself throw-away
fi
root=$(realpath -m "${root}")
[[ -x "${root}/bin/bash" && -f "${root}/etc/debian_version" ]] ||
  die "${root} is not a Debian root; create it with:
  debootstrap --variant=minbase bookworm ${root} http://deb.debian.org/debian"
! mountpoint -q "${root}/proc" || die "${root}/proc is mounted: is another check running in it?"
[[ -n "${logs}" ]] || logs=/tmp/omnidwa-fresh-root.$(date +%Y%m%d-%H%M%S)
mkdir -p "${logs}"
logs=$(realpath "${logs}")

if [[ ${mode} == clone ]]; then
  git -C "${repo}" rev-parse --verify -q HEAD >/dev/null ||
    die "${repo} has no commits yet: a clone would be empty (use --worktree)"
fi

# ---- the root to run in: a throw-away copy unless --in-place
mounted=()
# shellcheck disable=SC2317  # called from the EXIT trap
cleanup() {
  local i
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    umount "${mounted[i]}" 2>/dev/null || umount -l "${mounted[i]}" || true
  done
  if [[ -n "${work_root:-}" && ${keep} == 0 && -d "${work_root}" ]] &&
     [[ ${in_place} == 0 || "${work_root}" == "${made_root}" ]]; then
    rm -rf --one-file-system "${work_root}"
    if [[ -n "${made_root}" ]]; then rm -f "${made_root}.debootstrap.log"; fi
  fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

if [[ ${in_place} == 1 ]]; then
  work_root=${root}
else
  work_root=${root}.check-$$
  stage "copy ${root} -> ${work_root} (the original stays fresh)"
  cp -a "${root}" "${work_root}"
fi

# ---- the repository: a clean clone (committed files only) or the working tree
dest=${work_root}/root/omnidwa
rm -rf --one-file-system "${dest}"
mkdir -p "${work_root}/root"
if [[ ${mode} == clone ]]; then
  stage "git clone --no-local ${repo} -> ${dest}"
  git clone -q --no-local "${repo}" "${dest}"
  echo "commit $(git -C "${dest}" rev-parse --short HEAD): $(git -C "${dest}" log -1 --format=%s)"
  [[ -z "$(git -C "${repo}" status --porcelain)" ]] ||
    echo "note: ${repo} has uncommitted changes; they are NOT part of this check (see --worktree)"
else
  stage "copy the working tree (git ls-files -co --exclude-standard) -> ${dest}"
  mkdir -p "${dest}"
  while IFS= read -r -d '' f; do
    [[ -e "${repo}/${f}" || -L "${repo}/${f}" ]] || continue  # tracked but deleted
    printf '%s\0' "${f}"
  done < <(git -C "${repo}" ls-files -z -co --exclude-standard) |
    tar -C "${repo}" --null -T - -cf - | tar -C "${dest}" -xf -
  echo "$(find "${dest}" -type f | wc -l) files copied"
fi

# ---- what a real machine has and a bare debootstrap root may lack
[[ -s "${work_root}/etc/resolv.conf" ]] || cp -L /etc/resolv.conf "${work_root}/etc/resolv.conf"
# debootstrap writes no /etc/hosts; an installed Debian has one (ROS resolves `localhost`).
grep -qs '^127\.0\.0\.1[[:space:]].*\blocalhost\b' "${work_root}/etc/hosts" ||
  printf '127.0.0.1\tlocalhost\n::1\tlocalhost ip6-localhost ip6-loopback\n' >>"${work_root}/etc/hosts"
if [[ ${in_place} == 0 && -f /etc/apt/sources.list.d/debian.sources &&
      ! -e "${work_root}/etc/apt/sources.list.d/debian.sources" ]]; then
  # Like an installed Debian 12 (or the debian:bookworm image): main + updates + security.
  cp /etc/apt/sources.list.d/debian.sources "${work_root}/etc/apt/sources.list.d/"
  [[ -f "${work_root}/etc/apt/sources.list" ]] &&
    mv "${work_root}/etc/apt/sources.list" "${work_root}/etc/apt/sources.list.debootstrap"
elif ! grep -qsE '^(deb |URIs:)' "${work_root}"/etc/apt/sources.list \
        "${work_root}"/etc/apt/sources.list.d/*; then
  cp -a /etc/apt/sources.list* "${work_root}/etc/apt/" 2>/dev/null || true
fi
mount -t proc proc "${work_root}/proc"
mounted+=("${work_root}/proc")
if [[ -d "${work_root}/dev/shm" ]] && ! mountpoint -q "${work_root}/dev/shm"; then
  mount -t tmpfs -o mode=1777 shm "${work_root}/dev/shm"
  mounted+=("${work_root}/dev/shm")
fi

# ---- run the two README commands in a clean environment
env_vars=(HOME=/root LANG=C.UTF-8 TERM=dumb
  PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin)
for v in JOBS http_proxy https_proxy no_proxy HTTP_PROXY HTTPS_PROXY NO_PROXY; do
  [[ -n "${!v:-}" ]] && env_vars+=("${v}=${!v}")
done
in_root() { chroot "${work_root}" /usr/bin/env -i "${env_vars[@]}" bash -c "cd /root/omnidwa && $1"; }

declare -A result seconds command label
steps=(test demo)
command[test]=scripts/test.sh label[test]=scripts/test.sh
command[demo]=scripts/demo.sh label[demo]=scripts/demo.sh
if [[ ${ros} == 1 ]]; then
  steps+=(ros)
  command[test]="scripts/test.sh --ros" label[test]="scripts/test.sh --ros" label[ros]="roslaunch sim.launch"
  # The README's ROS promise: after install-deps.sh --ros (run by test.sh --ros) and the build,
  # sim.launch flies the default scenario; with exit_at_end omnidwa_sim (required) ends
  # roslaunch at the goal, and the sim's verdict is in roslaunch's output (output="screen").
  command[ros]="source build/ros/setup.sh && timeout 300 roslaunch omnidwa_ros sim.launch real_time_factor:=0 exit_at_end:=true >/tmp/ros-fly.log 2>&1; cat /tmp/ros-fly.log; grep -q 'reports GoalReached at t=.*collisions 0' /tmp/ros-fly.log"
fi
for step in "${steps[@]}"; do
  stage "chroot: ${label[${step}]} (log: ${logs}/${step}.log)"
  t0=${SECONDS}
  if in_root "set -o pipefail; ${command[${step}]}" >"${logs}/${step}.log" 2>&1; then
    result[${step}]=PASS
  else
    result[${step}]="FAIL (exit $?)"
    echo "---- last 40 lines of ${logs}/${step}.log"
    tail -n 40 "${logs}/${step}.log"
  fi
  seconds[${step}]=$((SECONDS - t0))
  echo "${step}: ${result[${step}]} in ${seconds[${step}]} s"
done

stage "fresh-root check (${mode}, $(cat "${work_root}/etc/debian_version"), ${root})"
status=0
for step in "${steps[@]}"; do
  printf '  %-22s %-14s %5d s   %s\n' "${label[${step}]}" "${result[${step}]}" \
    "${seconds[${step}]}" "${logs}/${step}.log"
  [[ ${result[${step}]} == PASS ]] || status=1
done
[[ ${keep} == 1 && ( ${in_place} == 0 || -n "${made_root}" ) ]] && echo "  root kept at ${work_root}"
exit ${status}
