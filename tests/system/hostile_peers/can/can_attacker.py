#!/usr/bin/python3
"""Hostile peers for the CAN bridge, written from the cannelloni and SocketCAN documents
(shared/reference/can-canopen.md), not from harc's encoder: every attack is bounded in time
and aimed at loopback only.

cannelloni v2 UDP packet (big-endian): u8 version=2, u8 opcode (0 = DATA), u8 seq, u16 count,
then frames: u32 can_id (SocketCAN flags: EFF 0x80000000, RTR 0x40000000, ERR 0x20000000),
u8 len, data. TCP: "CANNELLONIv1" both ways, then frames back to back.

  can_attacker.py forge BASE SLOTS {unknown|member} {busoff|emcy|both} COUNT INTERVAL_S
  can_attacker.py malformed-then-valid BASE SLOTS          (from a bus slot)
  can_attacker.py udp-zero-flood BASE SLOTS SECONDS         (from a bus slot)
  can_attacker.py tcp-flood PORT SECONDS
Prints one line "sent N ..." at the end; exit 1 if it could not attack at all.
"""
import socket
import struct
import sys
import time

CAN_ERR_FLAG = 0x20000000
CAN_ERR_CRTL = 0x00000004
CAN_ERR_BUSOFF = 0x00000040
CAN_ERR_CRTL_TX_PASSIVE = 0x20


def frame(can_id, data=b""):
    return struct.pack(">IB", can_id, len(data)) + data


def packet(seq, frames, opcode=0):
    return struct.pack(">BBBH", 2, opcode, seq & 0xFF, len(frames)) + b"".join(frames)


def bus_off_frame():
    # 8 data bytes as SocketCAN delivers them: data[1] controller state, data[6] TX errors.
    return frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF | CAN_ERR_CRTL,
                 bytes([0, CAN_ERR_CRTL_TX_PASSIVE, 0, 0, 0, 0, 255, 0]))


def emcy_frame(node, code=0x2310):
    # CiA 301 EMCY: COB-ID 0x080 + node, u16 error code (LE), u8 error register, 5 bytes.
    return frame(0x080 + node, struct.pack("<HB5s", code, 0x03, b"\0" * 5))


def udp_socket(base, slots, member):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    if member:
        # A free slot of the bus range, as any bus node takes one.
        for port in range(base, base + slots):
            try:
                s.bind(("127.0.0.1", port))
                return s
            except OSError:
                continue
        sys.exit("no free slot on the bus")
    # An unknown sender: some ephemeral port outside the range.
    s.bind(("127.0.0.1", 0))
    while base <= s.getsockname()[1] < base + slots:
        s.close()
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.bind(("127.0.0.1", 0))
    return s


def to_all(s, base, slots, data):
    mine = s.getsockname()[1]
    for port in range(base, base + slots):
        if port != mine:
            try:
                s.sendto(data, ("127.0.0.1", port))
            except OSError:
                pass  # ICMP port unreachable from a free slot, or a full buffer


def forge(base, slots, who, kind, count, interval):
    s = udp_socket(base, slots, who == "member")
    sent = 0
    for i in range(count):
        if kind in ("busoff", "both"):
            to_all(s, base, slots, packet(i, [bus_off_frame()]))
            sent += 1
        if kind in ("emcy", "both"):
            to_all(s, base, slots, packet(i, [emcy_frame(1), emcy_frame(2)]))
            sent += 1
        time.sleep(interval)
    print(f"sent {sent} forged packets from port {s.getsockname()[1]}")


def malformed_then_valid(base, slots):
    s = udp_socket(base, slots, True)
    # count = 2: an EMCY from drive 1, then junk where the second frame should be (len 0x3F
    # is impossible for a classic frame).
    bad = struct.pack(">BBBH", 2, 0, 0, 2) + emcy_frame(1) + b"\x00\x00\x07\x01\x3f\xde\xad"
    to_all(s, base, slots, bad)
    time.sleep(1.5)
    to_all(s, base, slots, packet(1, [emcy_frame(1)]))
    print(f"sent 1 malformed and 1 valid packet from port {s.getsockname()[1]}")


def udp_zero_flood(base, slots, seconds):
    s = udp_socket(base, slots, True)
    s.setblocking(False)
    n = (65507 - 5) // 5  # zero-length frames in one maximal datagram
    data = packet(0, [frame(0x7FF)] * n)
    end = time.monotonic() + seconds
    sent = 0
    while time.monotonic() < end:
        for port in range(base, base + slots):
            try:
                s.sendto(data, ("127.0.0.1", port))
                sent += 1
            except OSError:
                pass
    print(f"sent {sent} datagrams of {n} zero-length frames")


def tcp_flood(port, seconds):
    s = socket.create_connection(("127.0.0.1", port), timeout=2)
    s.sendall(b"CANNELLONIv1")
    # Valid heartbeats of node 0x70 (unknown to the bridge), back to back.
    chunk = frame(0x770, b"\x05") * 10000
    end = time.monotonic() + seconds
    sent = 0
    s.settimeout(0.2)
    while time.monotonic() < end:
        try:
            sent += s.send(chunk)
        except socket.timeout:
            continue
        except OSError:
            break
    print(f"sent {sent} bytes of valid frames")


def main(argv):
    cmd = argv[1]
    if cmd == "forge":
        forge(int(argv[2]), int(argv[3]), argv[4], argv[5], int(argv[6]), float(argv[7]))
    elif cmd == "malformed-then-valid":
        malformed_then_valid(int(argv[2]), int(argv[3]))
    elif cmd == "udp-zero-flood":
        udp_zero_flood(int(argv[2]), int(argv[3]), float(argv[4]))
    elif cmd == "tcp-flood":
        tcp_flood(int(argv[2]), float(argv[3]))
    else:
        sys.exit(f"unknown attack {cmd}")


if __name__ == "__main__":
    main(sys.argv)
