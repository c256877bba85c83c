#!/usr/bin/env python3
"""A link between two network namespaces that can lose and delay packets, for kernels without
netem (`tc qdisc add ... netem` answers "Specified qdisc kind is unknown" where sch_netem is not
built, as on the Firecracker kernel the suite was tested on). It joins two TUN devices that the
caller made, one in each namespace (`ip -n NS tuntap add dev NAME mode tun`, addresses and up), and
carries every IP packet from one to the other. Off (the start), it forwards each at once. After
SIGUSR1 each packet, in each direction, is dropped with probability --loss and the others are
delivered --delay seconds after they arrived, in order; SIGUSR2 turns that off again (packets
already delayed still arrive when due). The drops come from a seeded generator (--seed), so a
test's loss pattern is the same each run. Ends on SIGINT or SIGTERM, printing what it carried.

    lossy_link.py NS_PATH_A TUN_A NS_PATH_B TUN_B [--loss 0.1] [--delay 0.05] [--seed 28]
"""

import argparse
import ctypes
import fcntl
import heapq
import os
import random
import select
import signal
import struct
import sys
import time

TUNSETIFF = 0x400454CA
IFF_TUN = 0x0001
IFF_NO_PI = 0x1000
CLONE_NEWNET = 0x40000000

libc = ctypes.CDLL(None, use_errno=True)


def enter(ns_path):
    fd = os.open(ns_path, os.O_RDONLY)
    try:
        if libc.setns(fd, CLONE_NEWNET) != 0:
            raise OSError(ctypes.get_errno(), "setns into %s failed" % ns_path)
    finally:
        os.close(fd)


def attach(ns_path, name, home):
    """The file descriptor of TUN device name in the namespace at ns_path."""
    enter(ns_path)
    tun = os.open("/dev/net/tun", os.O_RDWR)
    fcntl.ioctl(tun, TUNSETIFF, struct.pack("16sH", name.encode(), IFF_TUN | IFF_NO_PI))
    enter(home)
    return tun


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("ns_a")
    parser.add_argument("tun_a")
    parser.add_argument("ns_b")
    parser.add_argument("tun_b")
    parser.add_argument("--loss", type=float, default=0.1)
    parser.add_argument("--delay", type=float, default=0.05)
    parser.add_argument("--seed", type=int, default=28)
    args = parser.parse_args(argv)
    home = "/proc/self/ns/net"
    home_fd = os.open(home, os.O_RDONLY)
    home_path = "/proc/%d/fd/%d" % (os.getpid(), home_fd)
    a = attach(args.ns_a, args.tun_a, home_path)
    b = attach(args.ns_b, args.tun_b, home_path)
    other = {a: b, b: a}
    state = {"impaired": False, "stop": False}
    signal.signal(signal.SIGUSR1, lambda *_: state.update(impaired=True))
    signal.signal(signal.SIGUSR2, lambda *_: state.update(impaired=False))
    signal.signal(signal.SIGINT, lambda *_: state.update(stop=True))
    signal.signal(signal.SIGTERM, lambda *_: state.update(stop=True))
    rng = random.Random(args.seed)
    queue = []  # (due, sequence, destination, packet)
    last_due = {a: 0.0, b: 0.0}  # per destination: packets keep their order
    counts = {"carried": 0, "dropped": 0, "delayed": 0}
    sequence = 0
    print("lossy_link: %s <-> %s ready (loss %.3f, delay %.3f s when impaired)" % (args.tun_a, args.tun_b, args.loss,
                                                                                   args.delay), flush=True)
    while not state["stop"]:
        now = time.monotonic()
        while queue and queue[0][0] <= now:
            _, _, destination, packet = heapq.heappop(queue)
            os.write(destination, packet)
            counts["carried"] += 1
        timeout = max(0.0, queue[0][0] - now) if queue else 0.5
        try:
            ready, _, _ = select.select([a, b], [], [], timeout)
        except InterruptedError:
            continue
        for source in ready:
            packet = os.read(source, 65536)
            destination = other[source]
            if state["impaired"]:
                if rng.random() < args.loss:
                    counts["dropped"] += 1
                    continue
                due = max(time.monotonic() + args.delay, last_due[destination])
                counts["delayed"] += 1
            elif queue:
                due = max(time.monotonic(), last_due[destination])
            else:
                os.write(destination, packet)
                counts["carried"] += 1
                continue
            last_due[destination] = due
            heapq.heappush(queue, (due, sequence, destination, packet))
            sequence += 1
    print("lossy_link: %(carried)d packets carried (%(delayed)d of them delayed), %(dropped)d dropped" % counts,
          flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
