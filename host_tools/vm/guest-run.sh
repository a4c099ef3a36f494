#!/bin/busybox sh
# Stage 2 of the vcan VM: PID 1 after switch_root into the host's root, run by the host's
# busybox-static (its applets need no exec). vcan-run copies this file into the job directory
# JOB, next to job.sh (the command: limits, cwd, the caller's environment, exec).
# The command's stdin/stdout/stderr are virtio-serial ports relayed live by vcan-run; the
# "ctl" port carries "ready" and "status N" to the host and signal names from the host.
job=$1

fail() {
    echo "vcan-vm: $*" >/dev/console
    reboot -f
}

for p in /sys/class/virtio-ports/*; do
    read -r name <"$p/name"
    case "$name" in
        stdin|stdout|stderr|ctl) eval "port_$name=/dev/${p##*/}" ;;
    esac
done
[ -n "$port_stdin" ] && [ -n "$port_stdout" ] && [ -n "$port_stderr" ] && [ -n "$port_ctl" ] \
    || fail "virtio-serial ports missing"

exec 9<>"$port_ctl" 0<"$port_stdin" || fail "cannot open the ctl/stdin ports"
# Signal names from the host go to the command's whole process group (it leads its session).
while read -r sig; do
    read -r pid <"$job/pid" && kill -s "$sig" -- "-$pid"
done <&9 &
echo ready >&9

setsid env -i /bin/busybox sh "$job/job.sh" >"$port_stdout" 2>"$port_stderr" 9>&-
echo "status $?" >&9
reboot -f
