#!/bin/sh
# Stage-1 init of the vcan VM: PID 1 from the initramfs (busybox sh).
# Loads the modules, mounts the host's root over 9p, sets up what the command expects of a
# normal system (done here, with the initramfs' busybox, because every exec over 9p under TCG
# costs tenths of a second), then switch_roots to the host root and runs the job's stage 2
# (guest-run.sh, which vcan-run copies into the job directory) with the host's busybox-static.
# Kernel command line words read here:
#   vcanrun.job=DIR             the job directory (host path, visible through the 9p root)
#   vcanrun.mtdram=TOTAL:ERASE  load mtdram with these sizes in KiB (optional)
# The job directory's vm.conf sets: ifaces (space-separated vcan names), hostname.
export PATH=/bin
bb=/bin/busybox
root=/newroot

fail() {
    echo "vcan-vm init: $*" >/dev/console
    $bb reboot -f
}

$bb mount -t proc proc /proc || fail "mount /proc"
$bb mount -t sysfs sysfs /sys || fail "mount /sys"
$bb mount -t devtmpfs devtmpfs /dev || fail "mount /dev"

job=
mtdram=
for word in $($bb cat /proc/cmdline); do
    case "$word" in
        vcanrun.job=*) job=${word#vcanrun.job=} ;;
        vcanrun.mtdram=*) mtdram=${word#vcanrun.mtdram=} ;;
    esac
done
[ -n "$job" ] || fail "no vcanrun.job= on the kernel command line"

for m in $($bb cat /modules/base.order); do
    $bb insmod "/modules/$m.ko" || fail "insmod $m"
done
if [ -n "$mtdram" ]; then
    total=${mtdram%%:*}
    erase=${mtdram##*:}
    for m in $($bb cat /modules/mtd.order); do
        args=
        [ "$m" = mtdram ] && args="total_size=$total erase_size=$erase"
        $bb insmod "/modules/$m.ko" $args || fail "insmod $m $args"
    done
fi

# cache=loose: the guest keeps what it read in its page cache; a file read twice (Python's
# modules, every exec) costs the 9p trip under TCG once (numpy's import: 10 s, then 2 s).
# The price: a host-side change to a file the guest already read is not seen until the next
# boot, and the guest's writes reach the host by write-back (at the latest, the sync of the
# final reboot -f; a VM killed by --timeout may lose its last writes).
$bb mount -t 9p -o trans=virtio,version=9p2000.L,msize=512000,cache=loose \
    hostroot $root || fail "mount of the host root over 9p"
. "$root$job/vm.conf" || fail "cannot read $job/vm.conf"

for d in proc sys dev; do
    $bb mount --move "/$d" "$root/$d" || fail "mount --move /$d"
done
# /dev/shm is a tmpfs because POSIX shm needs a memory filesystem. /tmp stays the host's, so
# files written there (test outputs, traces) reach the host and a cwd under /tmp keeps working.
$bb mkdir -p $root/dev/shm $root/dev/pts $root/dev/mqueue
$bb mount -t tmpfs -o mode=1777,nosuid,nodev shm $root/dev/shm || fail "mount /dev/shm"
$bb mount -t devpts -o gid=5,mode=620,ptmxmode=666 devpts $root/dev/pts || fail "mount /dev/pts"
$bb mount -t mqueue mqueue $root/dev/mqueue || fail "mount /dev/mqueue"
$bb ln -s /proc/self/fd $root/dev/fd
$bb ln -s /proc/self/fd/0 $root/dev/stdin
$bb ln -s /proc/self/fd/1 $root/dev/stdout
$bb ln -s /proc/self/fd/2 $root/dev/stderr
echo "$hostname" >$root/proc/sys/kernel/hostname

# Loopback with a multicast route, so LCM's UDP multicast stays inside the VM.
$bb ip link set lo up multicast on || fail "ip link set lo up"
$bb ip route add 224.0.0.0/4 dev lo || fail "ip route add 224.0.0.0/4 dev lo"
for iface in $ifaces; do
    $bb ip link add dev "$iface" type vcan || fail "ip link add dev $iface type vcan"
    $bb ip link set "$iface" up || fail "ip link set $iface up"
done

[ -r "$root$job/guest-run.sh" ] || fail "job script $job/guest-run.sh not readable"
exec $bb switch_root $root /bin/busybox sh "$job/guest-run.sh" "$job"
