#!/bin/sh
# Stage 2 of the vcan VM: PID 1 after switch_root into the host's root (the host's /bin/sh).
# vcan-run copies this file into the job directory JOB and writes there:
#   vm.conf  shell assignments: ifaces (space-separated interface names), hostname
#   job.sh   the command: the caller's environment, limits, cwd, then `exec CMD...`
# The command's stdin/stdout/stderr are virtio-serial ports relayed live by vcan-run; the
# "ctl" port carries "ready" and "status N" to the host and signal names from the host.
job=$1
export PATH=/usr/sbin:/usr/bin:/sbin:/bin

say() { echo "vcan-vm: $*" >/dev/console; }
halt() { /bin/busybox poweroff -f; sleep 10; }
fail() { say "$*"; halt; }

. "$job/vm.conf" || fail "cannot read $job/vm.conf"

# /dev is the initramfs' devtmpfs: add what a normal system has. /dev/shm is a tmpfs because
# POSIX shm needs a memory filesystem; /tmp stays the host's so files written there (test
# outputs, traces) are visible to the host afterwards and a cwd under /tmp keeps working.
mkdir -p /dev/shm /dev/pts /dev/mqueue
mount -t tmpfs -o mode=1777,nosuid,nodev shm /dev/shm || fail "mount /dev/shm"
mount -t devpts -o gid=5,mode=620,ptmxmode=666 devpts /dev/pts || fail "mount /dev/pts"
mount -t mqueue mqueue /dev/mqueue || fail "mount /dev/mqueue"
ln -sf /proc/self/fd /dev/fd
ln -sf /proc/self/fd/0 /dev/stdin
ln -sf /proc/self/fd/1 /dev/stdout
ln -sf /proc/self/fd/2 /dev/stderr
printf '%s\n' "$hostname" >/proc/sys/kernel/hostname

# Loopback with a multicast route, so LCM's UDP multicast stays inside the VM.
ip link set lo up multicast on || fail "ip link set lo up"
ip route add 224.0.0.0/4 dev lo || fail "ip route add 224.0.0.0/4 dev lo"
for iface in $ifaces; do
    ip link add dev "$iface" type vcan || fail "ip link add dev $iface type vcan"
    ip link set "$iface" up || fail "ip link set $iface up"
done

for p in /sys/class/virtio-ports/*; do
    name=$(cat "$p/name")
    case "$name" in
        stdin|stdout|stderr|ctl) eval "port_$name=/dev/${p##*/}" ;;
    esac
done
[ -n "$port_stdin" ] && [ -n "$port_stdout" ] && [ -n "$port_stderr" ] && [ -n "$port_ctl" ] \
    || fail "virtio-serial ports missing"

exec 9<>"$port_ctl" 0<"$port_stdin" || fail "cannot open the ctl/stdin ports"
# Signal names from the host go to the command's whole process group (it leads its session).
while read -r sig; do
    pid=$(cat "$job/pid" 2>/dev/null) && kill -s "$sig" -- "-$pid"
done <&9 &
printf 'ready\n' >&9

setsid env -i /bin/sh "$job/job.sh" >"$port_stdout" 2>"$port_stderr" 9>&-
printf 'status %d\n' "$?" >&9
halt
