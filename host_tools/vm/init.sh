#!/bin/sh
# Stage-1 init of the vcan VM (runs from the initramfs, busybox sh, as PID 1).
# Loads the modules, mounts the host's root over 9p and switch_roots into it, where the job's
# stage-2 script (guest-run.sh, copied into the job directory by vcan-run) takes over.
# Kernel command line words read here:
#   vcanrun.job=DIR           the job directory (host path, visible through the 9p root)
#   vcanrun.mtdram=TOTAL:ERASE  load mtdram with these sizes in KiB (optional)
export PATH=/bin
bb=/bin/busybox

fail() {
    echo "vcan-vm init: $*" >/dev/console
    $bb poweroff -f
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
    for m in $($bb cat /modules/mtd.order); do
        if [ "$m" = mtdram ]; then
            $bb insmod /modules/mtdram.ko "total_size=${mtdram%%:*}" "erase_size=${mtdram##*:}" \
                || fail "insmod mtdram total_size=${mtdram%%:*} erase_size=${mtdram##*:}"
        else
            $bb insmod "/modules/$m.ko" || fail "insmod $m"
        fi
    done
fi

$bb mount -t 9p -o trans=virtio,version=9p2000.L,msize=512000,cache=loose \
    hostroot /newroot || fail "mount of the host root over 9p"
for d in proc sys dev; do
    $bb mount --move "/$d" "/newroot/$d" || fail "mount --move /$d"
done
[ -r "/newroot$job/guest-run.sh" ] || fail "job script $job/guest-run.sh not readable"
exec $bb switch_root /newroot /bin/sh "$job/guest-run.sh" "$job"
